"""Offset geometry for the demo (seed ch. 8): ``demo_offset(doc)``, the dented profile offset inward (with its
cusps and loops, untrimmed and trimmed) and outward (``python -m cagd_wb demo``).
"""


def demo_offset(doc):
    """The dented profile, its inward offset with cusps and loops, the trimmed offset and an outer one (the
    objects made, as :func:`cagd_wb.features.offset.make_offset_demo` returns them)."""
    # dented_sketch moves from cagd_wb.features.offset into this module (the offset refactor of issue 12):
    # then this import goes
    from cagd_wb.features.offset import dented_sketch, make_offset
    sketch = dented_sketch(doc, "OffsetDemoProfile")
    loops = make_offset(doc, [(sketch, [])], distance=-10.0, tolerance=1e-3, trim=False, name="OffsetWithLoops")
    loops.Label = "Offset with loops and cusps"
    trimmed = make_offset(doc, [(sketch, [])], distance=-10.0, tolerance=1e-3, trim=True, name="OffsetTrimmed")
    trimmed.Label = "Offset trimmed"
    outer = make_offset(doc, [(sketch, [])], distance=5.0, tolerance=1e-3, trim=True, name="OffsetOutside")
    outer.Label = "Offset outside"
    doc.recompute()
    return [sketch, loops, trimmed, outer]

"""Offset geometry for the demo (seed ch. 8): ``demo_offset(doc)``, the dented profile offset inward (with its
cusps and loops, untrimmed and trimmed) and outward (``python -m cagd_wb demo``).
"""


def demo_offset(doc):
    """The dented profile, its inward offset with cusps and loops, the trimmed offset and an outer one."""
    # the profile and the demo's objects are built by cagd_wb.features.offset today; they move into this module
    # with dented_sketch in the offset refactor of issue 12
    from cagd_wb.features.offset import make_offset_demo
    return make_offset_demo(doc)

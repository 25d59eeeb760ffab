"""Interval geometry for the demo (seed ch. 12-13): ``demo_interval(doc)`` builds a tolerance band around a
Bézier edge and a check of an edge that leaves it (``python -m cagd_wb demo``).
"""


def demo_interval(doc):
    """A tolerance zone around a Bézier edge, and the check of an edge that leaves it (marked in red)."""
    from cagd_wb.features import interval as feat
    src, probe = feat.demo_edges(doc, "Demo")
    doc.recompute()
    band = feat.make_band(doc, (src, "Edge1"), tolerance=0.05, zone=2.0, name="DemoToleranceBand")
    doc.recompute()
    feat.make_check(doc, band, (probe, "Edge1"), name="DemoCheckInBand")
    doc.recompute()

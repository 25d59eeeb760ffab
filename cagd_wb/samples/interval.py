"""Interval geometry for the demo (seed ch. 12-13): ``demo_interval(doc)`` builds a tolerance band around a
Bézier edge and a check of an edge that leaves it (``python -m cagd_wb demo``); ``band_edges(doc)`` the two
edges it uses (also the tests').
"""
from cagd_wb.occ.freecad import import_freecad


def demo_interval(doc):
    """A tolerance zone around a Bézier edge, and the check of an edge that leaves it (marked in red)."""
    from cagd_wb.features import interval as feat
    src, probe = band_edges(doc, "Demo")
    doc.recompute()
    band = feat.make_band(doc, (src, "Edge1"), tolerance=0.05, zone=2.0, name="DemoToleranceBand")
    doc.recompute()
    feat.make_check(doc, band, (probe, "Edge1"), name="DemoCheckInBand")
    doc.recompute()


def band_edges(doc, prefix="Band"):
    """Two Part::Feature Bézier edges: a source and a probe that follows it and then leaves its band."""
    FreeCAD, Part = import_freecad()
    V = FreeCAD.Vector
    base = Part.BezierCurve()
    base.setPoles([V(0, 0, 0), V(25, 50, 0), V(60, -25, 0), V(95, 40, 0), V(120, 5, 0)])
    src = doc.addObject("Part::Feature", f"{prefix}Source")
    src.Shape = base.toShape()
    other = Part.BezierCurve()
    other.setPoles([V(0, 0.5, 0), V(25, 50.5, 0), V(60, -16, 0), V(95, 37.5, 0), V(120, 5.2, 0)])
    probe = doc.addObject("Part::Feature", f"{prefix}Probe")
    probe.Shape = other.toShape()
    return src, probe

"""Curve geometry for the demo (seed ch. 2-6): ``demo_curves(doc)`` builds a Bézier curve with its control
polygon and comb, a B-spline linked to point objects (with its comb), and a rational quarter circle (comb teeth
all equal) (``python -m cagd_wb demo``).
"""
import math

from cagd_wb.occ.freecad import import_freecad


def demo_curves(doc):
    """Bézier + control polygon + comb; B-spline linked to point objects + comb; rational quarter circle + comb."""
    from cagd_wb.features import curves
    bez = curves.make_bezier(doc, points=[(0, 0, 0), (15, 40, 0), (45, -25, 0), (70, 30, 0), (90, 5, 0)])
    doc.recompute()
    curves.make_comb(doc, (bez, "Edge1"), density=96)
    FreeCAD, _ = import_freecad()
    pts = []
    for i, (x, y) in enumerate([(0, -60), (20, -30), (35, -75), (55, -35), (75, -70), (90, -45)]):
        v = doc.addObject("Part::Vertex", f"DemoPoint{i}")
        v.X, v.Y = float(x), float(y)
        pts.append((v, "Vertex1"))
    doc.recompute()
    spl = curves.make_bspline(doc, vertices=pts)
    doc.recompute()
    curves.make_comb(doc, (spl, "Edge1"), density=120)
    r = 25.0
    w = math.sqrt(0.5)
    arc = curves.make_bezier(doc, points=[(110 + r, -20, 0), (110 + r, -20 + r, 0), (110, -20 + r, 0)],
                             weights=[1.0, w, 1.0], name="QuarterCircle")
    arc.Label = "Rational quarter circle"
    doc.recompute()
    curves.make_comb(doc, (arc, "Edge1"), scale=r * r * 0.4, density=24)

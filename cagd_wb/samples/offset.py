"""Offset sample geometry (demos, checks and tests): the dented closed profile whose inward offsets have cusps
and loops, as a kernel B-spline and as a FreeCAD sketch."""
import numpy as np

from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.occ import to_part


def dented_profile(dent=1.0):
    """A closed periodic cubic B-spline with two dents (counter-clockwise): the trimming test profile."""
    ang = np.linspace(0, 2 * np.pi, 9)[:-1]
    r = np.array([3, dent, 3, 3, 3, dent, 3, 3])
    return BSplineCurve.periodic_from(3, np.stack([r * np.cos(ang), r * np.sin(ang)], axis=1))


def dented_sketch(doc, name="OffsetProfile", dent=10.0, radius=30.0):
    """A sketch in ``doc`` holding one closed periodic B-spline with two dents (counter-clockwise), in mm."""
    base = dented_profile(dent / radius)
    pts = base.points * (radius / 3.0)
    scaled = BSplineCurve(base.degree, base.knots, pts, None, periodic=True)
    sketch = doc.addObject("Sketcher::SketchObject", name)
    sketch.addGeometry(to_part(scaled, three_d=True), False)
    doc.recompute()
    return sketch

"""Intersection geometry for demos, checks and tests (seed ch. 7): a sketch whose curves cross and touch, and the
demo document.

- ``crossing_sketch(doc, name, tangent)``: two B-spline curves crossing five times and (``tangent``) a line
  touching the second one at its highest point.
- ``demo_intersect(doc)``: the intersection feature on every pair of that sketch's edges
  (``python -m cagd_wb demo``).
"""
import numpy as np

from cagd_wb.core.roots import bernstein_roots
from cagd_wb.occ import from_part
from cagd_wb.occ.freecad import import_freecad


def crossing_sketch(doc, name="IntersectSketch", tangent=True):
    """A sketch with two B-spline curves crossing five times and (``tangent``) a line touching the second one.

    Edges: 1 a cubic wave (7 poles, 4 pieces), 2 a cubic with one piece, 3 the tangent line.
    """
    FreeCAD, Part = import_freecad()
    V = FreeCAD.Vector
    sketch = doc.addObject("Sketcher::SketchObject", name)
    a = Part.BSplineCurve()
    a.buildFromPoles([V(12.5 * i, 0 if i in (0, 6) else (25 if i % 2 else -25), 0) for i in range(7)], False, 3)
    sketch.addGeometry(a, False)
    b = Part.BSplineCurve()
    b.buildFromPoles([V(0, 12, 0), V(25, -20, 0), V(50, 30, 0), V(75, -8, 0)])
    sketch.addGeometry(b, False)
    if tangent:
        # The horizontal line touching curve 2 at its highest point (found by the kernel, exact to rounding).
        cb = from_part(b)
        bz = cb.to_bezier()[0] if hasattr(cb, "to_bezier") else cb
        dy = np.diff(bz.points[:, 1]) * bz.degree
        u = bernstein_roots(dy)
        ys = bz.evaluate(u)[:, 1]
        k = int(np.argmax(ys))
        x0, y0 = bz.evaluate(float(u[k])).reshape(-1)[:2]
        sketch.addGeometry(Part.LineSegment(V(x0 - 15, y0, 0), V(x0 + 15, y0, 0)), False)
    doc.recompute()
    return sketch


def demo_intersect(doc):
    """A sketch with two B-spline curves crossing five times and a line tangent to one of them; the
    intersection feature on every pair of its edges (crossings as red dots, the tangency as a magenta diamond)."""
    from cagd_wb.features.intersect import make_intersect
    sketch = crossing_sketch(doc, "IntersectDemoSketch", tangent=True)
    obj = make_intersect(doc, [(sketch, [])], name="IntersectDemo")
    obj.Label = "Intersection points"
    doc.recompute()
    view = getattr(sketch, "ViewObject", None)
    if view is not None:  # the GUI is up: show the curves under their points, in a colour that reads on white
        view.Visibility = True
        view.LineColor = (0.1, 0.3, 0.85)
        view.LineWidth = 2.0
    return [sketch, obj]

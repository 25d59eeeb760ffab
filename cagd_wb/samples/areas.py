"""Area geometry for demos and tests: ``slot_sketch(doc)``, a closed slot around a hole in a tilted plane."""
import numpy as np


def slot_sketch(doc, name="AreaProfile"):
    """A closed sketch: a rounded slot (two lines, two arcs) around a circular hole, in a tilted plane."""
    import FreeCAD
    import Part
    import Sketcher  # noqa: F401  (registers Sketcher::SketchObject)
    V = FreeCAD.Vector
    sk = doc.addObject("Sketcher::SketchObject", name)
    sk.Placement = FreeCAD.Placement(V(10, 5, 2), FreeCAD.Rotation(V(1, 0, 0), 20))
    r = 15.0
    sk.addGeometry(Part.LineSegment(V(0, -r, 0), V(40, -r, 0)))
    sk.addGeometry(Part.ArcOfCircle(Part.Circle(V(40, 0, 0), V(0, 0, 1), r), -np.pi / 2, np.pi / 2))
    sk.addGeometry(Part.LineSegment(V(40, r, 0), V(0, r, 0)))
    sk.addGeometry(Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), r), np.pi / 2, 3 * np.pi / 2))
    sk.addGeometry(Part.Circle(V(30, 0, 0), V(0, 0, 1), 6.0))
    doc.recompute()
    return sk

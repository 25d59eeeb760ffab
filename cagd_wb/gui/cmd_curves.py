"""Curve commands: Bézier and B-spline curves from selected vertices, a curvature comb on a selected edge.

Each command echoes a ``cagd_wb.features.curves.make_*`` call (so it replays as a macro) inside a
transaction, recomputes, and opens the object's task panel: OK commits the one transaction, Cancel aborts it
and the document is as it was. With the wrong selection it says what to select and changes nothing.
"""
from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.gui import commands
from cagd_wb.gui.commands import CreateCommand, links_expr

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD curves")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "Curves")]
ORDER = 10


def _single_vertex(obj):
    shape = getattr(obj, "Shape", None)
    return shape is not None and not shape.isNull() and len(shape.Vertexes) == 1 and not shape.Edges


def selected_vertices(minimum):
    """``[(obj, "VertexN"), ...]`` in pick order; raises SelectionError saying what to select."""
    links = []
    for obj, sub in complete_selection():
        if sub.startswith("Vertex"):
            links.append((obj, sub))
        elif not sub and _single_vertex(obj):
            links.append((obj, "Vertex1"))
        else:
            what = sub or obj.Label
            raise SelectionError(f"{what} is not a vertex; select only vertices (or point objects), in the order "
                                 "of the control points")
    if len(links) < minimum:
        raise SelectionError(f"select at least {minimum} vertices (Ctrl+click, in the order of the control "
                             f"points); {len(links)} selected")
    return links


def selected_edge():
    """``(obj, "EdgeN")`` of the one selected edge (or of an object that has a single edge)."""
    picked = complete_selection()
    if len(picked) != 1:
        raise SelectionError(f"select one edge (of a Part object, a sketch or a CAGD curve); {len(picked)} "
                             "items selected")
    obj, sub = picked[0]
    if sub.startswith("Edge"):
        return obj, sub
    shape = getattr(obj, "Shape", None)
    if not sub and shape is not None and not shape.isNull() and len(shape.Edges) == 1:
        return obj, "Edge1"
    raise SelectionError(f"{sub or obj.Label} is not an edge; select one edge (of a Part object, a sketch or a "
                         "CAGD curve)")


def prepare_points(doc, coords, prefix):
    """Point objects ``<prefix><i>`` at ``coords``, selected in order (test set-up)."""
    made = []
    for i, (x, y, z) in enumerate(coords):
        p = doc.addObject("Part::Vertex", f"{prefix}{i}")
        p.X, p.Y, p.Z = float(x), float(y), float(z)
        made.append(p)
    commands.select(doc, *[(p, "Vertex1") for p in made])
    return made


class VertexCurveCommand(CreateCommand):
    """A curve whose control points are the selected vertices, in pick order."""

    def arguments(self, doc):
        return f"vertices={links_expr(selected_vertices(2))}"


class BezierCurveCommand(VertexCurveCommand):
    NAME = "CAGD_BezierCurve"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_BezierCurve", "Bézier curve")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_BezierCurve",
                                "Bézier curve whose control points are the selected vertices, in pick order.\n"
                                "The control polygon is drawn; the points stay linked to the vertices.")

    MODULE, MAKE, TITLE = "cagd_wb.features.curves", "make_bezier", "Bézier curve"

    @classmethod
    def prepare_test(cls, doc):
        prepare_points(doc, [(0, 0, 0), (10, 25, 0), (35, 25, 0), (45, 0, 0)], "BezierPoint")


class BSplineCurveCommand(VertexCurveCommand):
    NAME = "CAGD_BSplineCurve"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_BSplineCurve", "B-spline curve")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_BSplineCurve",
                                "Clamped cubic B-spline (lower degree for fewer points) whose control points are\n"
                                "the selected vertices, in pick order. Degree and knots are properties.")

    MODULE, MAKE, TITLE = "cagd_wb.features.curves", "make_bspline", "B-spline curve"

    @classmethod
    def prepare_test(cls, doc):
        """Vertices of a sketch (a Sketcher polyline), selected in order."""
        import FreeCAD
        import Part
        sketch = doc.addObject("Sketcher::SketchObject", "BSplineSketch")
        pts = [FreeCAD.Vector(x, y, 0) for x, y in [(0, 0), (10, 20), (25, -5), (40, 20), (50, 0)]]
        for a, b in zip(pts[:-1], pts[1:]):
            sketch.addGeometry(Part.LineSegment(a, b), False)
        doc.recompute()
        order = []
        for p in pts:  # the sketch's vertex numbering is topological: find each point's vertex
            for i, v in enumerate(sketch.Shape.Vertexes):
                if (v.Point - p).Length < 1e-9:
                    order.append((sketch, f"Vertex{i + 1}"))
                    break
        commands.select(doc, *order)


class CurvatureCombCommand(CreateCommand):
    NAME = "CAGD_CurvatureComb"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_CurvatureComb", "Curvature comb")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_CurvatureComb",
                                "Curvature comb of the selected edge (any Part or Sketcher edge, or a CAGD curve):\n"
                                "teeth proportional to the curvature, redrawn when the edge changes.")

    MODULE, MAKE, TITLE = "cagd_wb.features.curves", "make_comb", "Curvature comb"

    def arguments(self, doc):
        return commands.link_expr(*selected_edge())

    @classmethod
    def prepare_test(cls, doc):
        """An arc and a Bézier edge in a sketch; the Bézier edge is selected."""
        import FreeCAD
        import Part
        sketch = doc.addObject("Sketcher::SketchObject", "CombSketch")
        arc = Part.ArcOfCircle(Part.Circle(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), 20), 0.0, 2.0)
        sketch.addGeometry(arc, False)
        spline = Part.BSplineCurve()
        spline.buildFromPoles([FreeCAD.Vector(30, 0, 0), FreeCAD.Vector(40, 30, 0), FreeCAD.Vector(60, -20, 0),
                               FreeCAD.Vector(70, 10, 0)])
        sketch.addGeometry(spline, False)
        commands.select(doc, (sketch, "Edge2"))


COMMANDS = [BezierCurveCommand, BSplineCurveCommand, CurvatureCombCommand]

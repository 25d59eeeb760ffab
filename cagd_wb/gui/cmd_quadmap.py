"""Quad-map commands (seed ch. 21): a birational quad from four vertices or a quad face, and points mapped
into its unit square and back.

Each command echoes a ``cagd_wb.features.quadmap.make_*`` call (so it replays as a macro) inside one
transaction, recomputes and opens the new object's task panel (``cagd_wb.gui.taskpanels.quadmap``): OK commits
the transaction, Cancel aborts it. A failed recompute aborts the transaction and reports the object's message.
With the wrong selection it says what to select and changes nothing.
"""
from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.features.base import is_proxy
from cagd_wb.gui import commands
from cagd_wb.gui.cmd_curves import prepare_points
from cagd_wb.gui.commands import CreateCommand, link_expr, links_expr, obj_expr

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD quad maps")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "Quad maps")]
ORDER = 50


class BirationalQuadCommand(CreateCommand):
    NAME = "CAGD_BirationalQuad"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_BirationalQuad", "Birational quad")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_BirationalQuad",
                                "Select four vertices in the order Q00, Q10, Q01, Q11 (or one quad face).\n"
                                "Makes a rational bilinear patch whose weights satisfy (21.6): both families of\n"
                                "isoparameter lines are pencils and the inverse map is rational linear.")

    MODULE, MAKE, TITLE = "cagd_wb.features.quadmap", "make_quad", "Birational quad"

    def arguments(self, doc):
        picked = complete_selection()
        faces = [(o, s) for o, s in picked if s.startswith("Face")]
        verts = [(o, s) for o, s in picked if s.startswith("Vertex")]
        if len(faces) == 1 and not verts:
            return f"face={link_expr(*faces[0])}"
        if len(verts) == 4 and not faces:
            return f"vertices={links_expr(verts)}"
        raise SelectionError("select four vertices in the order Q00, Q10, Q01, Q11, or one quad face "
                             f"({len(verts)} vertices and {len(faces)} faces selected)")

    @classmethod
    def prepare_test(cls, doc):
        """The seed's Fig. 21.1 quad as four point objects, selected in order."""
        prepare_points(doc, [(5.0 * x, 5.0 * y, 0.0) for x, y in [(0, 0), (12, 0), (8, 6), (12, 4)]], "QuadCorner")


class MapPointsCommand(CreateCommand):
    NAME = "CAGD_MapPoints"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_MapPoints", "Map points through a quad")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_MapPoints",
                                "Select a birational quad, then vertices or a sketch: they are mapped into the\n"
                                "unit square by the rational linear inverse (drawn beside the quad) and back.")

    MODULE, MAKE, TITLE = "cagd_wb.features.quadmap", "make_map_points", "Map points"

    def arguments(self, doc):
        picked = complete_selection()
        quads = [o for o, _ in picked if is_proxy(o, "CAGD::BirationalQuad")]
        others = [(o, s) for o, s in picked if not is_proxy(o, "CAGD::BirationalQuad")]
        if len(quads) != 1 or not others:
            raise SelectionError("select one birational quad and the vertices or sketch to map "
                                 f"({len(quads)} quads and {len(others)} other items selected)")
        return f"{obj_expr(quads[0])}, {links_expr(others)}"

    @classmethod
    def prepare_test(cls, doc):
        """A birational quad and a sketch (a triangle inside it), both selected."""
        import FreeCAD
        import Part
        from cagd_wb.features import quadmap
        quad = quadmap.make_quad(doc, corners=[(0, 0), (60, 0), (40, 30), (60, 20)], name="MapQuad")
        sketch = doc.addObject("Sketcher::SketchObject", "MapSketch")
        pts = [FreeCAD.Vector(x, y, 0) for x, y in [(10, 3), (50, 5), (45, 18), (10, 3)]]
        for a, b in zip(pts[:-1], pts[1:]):
            sketch.addGeometry(Part.LineSegment(a, b), False)
        commands.select(doc, quad, sketch)


COMMANDS = [BirationalQuadCommand, MapPointsCommand]

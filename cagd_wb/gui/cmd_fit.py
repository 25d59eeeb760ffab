"""Fitting commands (seed ch. 10-11, issue 17): ``CAGD_Interpolate``, ``CAGD_Approximate``, ``CAGD_Fair``.

Each takes the selected vertices (in pick order), sketches (their points) or Points-workbench clouds, echoes a
``cagd_wb.features.fit.make_*`` call (a macro replays it) inside one transaction, recomputes and opens the
fit's task panel (degree, parametrization, tolerance, the proven bound and the pole count beside OCC's): OK
commits, Cancel removes the new object. With nothing suitable selected it says what to select.
"""
from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.gui import commands
from cagd_wb.gui.commands import BaseCommand, doc_expr

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD fitting")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "Fitting")]
ORDER = 60

WHAT = "select vertices (in order), a sketch with points, or a point cloud"


def selected_sources():
    """``[(obj, sub)]`` of the selection: vertices, or whole sketches / clouds / point objects."""
    from cagd_wb.occ.toolkit import is_cloud, is_sketch
    picked = complete_selection()
    if not picked:
        raise SelectionError(WHAT)
    out = []
    for obj, sub in picked:
        if sub and not sub.startswith("Vertex"):
            raise SelectionError(f"{obj.Label}.{sub} is not a vertex; {WHAT}")
        if not sub and not (is_cloud(obj) or is_sketch(obj)):
            shape = getattr(obj, "Shape", None)
            if shape is None or shape.isNull() or not shape.Vertexes or shape.Edges:
                raise SelectionError(f"{obj.Label} is not a point source; {WHAT}")
        out.append((obj, sub))
    return out


def _sources_expr(doc, sources):
    return "[" + ", ".join(f"({doc_expr(doc)}.getObject({o.Name!r}), {s!r})" for o, s in sources) + "]"


class _FitCommand(BaseCommand):
    MAKE = None
    TITLE = None

    def arguments(self, doc, sources):
        return ""

    def run(self, doc):
        sources = selected_sources()
        code = (f"cagd_wb.features.fit.{self.MAKE}({doc_expr(doc)}, {_sources_expr(doc, sources)}"
                f"{self.arguments(doc, sources)})")
        return commands.create_in_transaction(doc, self.TITLE, "cagd_wb.features.fit", code)[0]


def _tolerance(sources):
    from cagd_wb.features.fit import default_tolerance
    return default_tolerance(sources)


class InterpolateCommand(_FitCommand):
    NAME = "CAGD_Interpolate"
    ICON = "CAGD_Interpolate"
    MAKE = "make_interpolate"
    TITLE = "Interpolate"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Interpolate", "Interpolate points")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Interpolate",
                                "A B-spline through every selected point (vertices in order, a sketch's points\n"
                                "or a point cloud); chord, centripetal or uniform parameters. Shows the\n"
                                "deviation whiskers and OCC's pole count for the same points.")

    @classmethod
    def prepare_test(cls, doc):
        import FreeCADGui as Gui
        from cagd_wb.features.fit import demo_vertices
        links = demo_vertices(doc, "InterpTestV")
        doc.recompute()
        Gui.Selection.clearSelection()
        for obj, sub in links:
            Gui.Selection.addSelection(doc.Name, obj.Name, sub)


class ApproximateCommand(_FitCommand):
    NAME = "CAGD_Approximate"
    ICON = "CAGD_Approximate"
    MAKE = "make_approximate"
    TITLE = "Approximate"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Approximate", "Approximate points")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Approximate",
                                "A B-spline within a tolerance of the selected points, with few poles and a\n"
                                "proven bound on the largest distance; beside it OCC's approximate (same\n"
                                "degree and tolerance): its pole count and measured distance.")

    def arguments(self, doc, sources):
        return f", tolerance={_tolerance(sources)!r}"

    @classmethod
    def prepare_test(cls, doc):
        import FreeCADGui as Gui
        from cagd_wb.features.fit import demo_points
        cloud = demo_points(doc, "ApproxTestCloud", count=150, noise=0.05)
        doc.recompute()
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, cloud.Name)


class FairCommand(_FitCommand):
    NAME = "CAGD_Fair"
    ICON = "CAGD_Fair"
    MAKE = "make_fair"
    TITLE = "Fair"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Fair", "Fair points")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Fair",
                                "A faired B-spline of the selected points (seed 11.7): the bending energy is\n"
                                "minimized while the curve interpolates the points (tolerance 0) or stays\n"
                                "within the tolerance; the curvature combs before and after are shown.")

    def arguments(self, doc, sources):
        # a tolerance of 2 % of the points' extent: the energy can smooth the points' wiggles
        return f", weight=1e-2, tolerance={float(f'{20 * _tolerance(sources):.2g}')!r}"

    @classmethod
    def prepare_test(cls, doc):
        import FreeCADGui as Gui
        from cagd_wb.features.fit import demo_point_sketch
        sk = demo_point_sketch(doc, "FairTestSketch")
        doc.recompute()
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, sk.Name)


COMMANDS = [InterpolateCommand, ApproximateCommand, FairCommand]

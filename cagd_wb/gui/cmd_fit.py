"""Fitting commands (seed ch. 10-11, issue 17): ``CAGD_Interpolate``, ``CAGD_Approximate``, ``CAGD_Fair``.

Each takes the selected vertices (in pick order), sketches (their points) or Points-workbench clouds, echoes a
``cagd_wb.features.fit.make_*`` call (a macro replays it) inside one transaction, recomputes and opens the
fit's task panel (degree, parametrization, tolerance, the proven bound and the pole count beside OCC's): OK
commits, Cancel removes the new object. With nothing suitable selected it says what to select.
"""
from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.gui import commands
from cagd_wb.gui.commands import CreateCommand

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


class FitCommand(CreateCommand):
    """The points of the selection, then the options of :meth:`options`."""

    def options(self, sources):
        return ""

    def arguments(self, doc):
        sources = selected_sources()
        return f"{commands.links_expr(sources)}{self.options(sources)}"


def _tolerance(sources):
    from cagd_wb.features.fit import default_tolerance
    return default_tolerance(sources)


class InterpolateCommand(FitCommand):
    NAME = "CAGD_Interpolate"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Interpolate", "Interpolate points")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Interpolate",
                                "A B-spline through every selected point (vertices in order, a sketch's points\n"
                                "or a point cloud); chord, centripetal or uniform parameters. Shows the\n"
                                "deviation whiskers and OCC's pole count for the same points.")

    MODULE, MAKE, TITLE = "cagd_wb.features.fit", "make_interpolate", "Interpolate"

    @classmethod
    def prepare_test(cls, doc):
        from cagd_wb.samples.fit import wave_vertices
        commands.select(doc, *wave_vertices(doc, "InterpTestV"))


class ApproximateCommand(FitCommand):
    NAME = "CAGD_Approximate"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Approximate", "Approximate points")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Approximate",
                                "A B-spline within a tolerance of the selected points, with few poles and a\n"
                                "proven bound on the largest distance; beside it OCC's approximate (same\n"
                                "degree and tolerance): its pole count and measured distance.")

    MODULE, MAKE, TITLE = "cagd_wb.features.fit", "make_approximate", "Approximate"

    def options(self, sources):
        return f", tolerance={_tolerance(sources)!r}"

    @classmethod
    def prepare_test(cls, doc):
        from cagd_wb.samples.fit import wave_cloud
        commands.select(doc, wave_cloud(doc, "ApproxTestCloud", count=150, noise=0.05))


class FairCommand(FitCommand):
    NAME = "CAGD_Fair"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Fair", "Fair points")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Fair",
                                "A faired B-spline of the selected points (seed 11.7): the bending energy is\n"
                                "minimized while the curve interpolates the points (tolerance 0) or stays\n"
                                "within the tolerance; the curvature combs before and after are shown.")

    MODULE, MAKE, TITLE = "cagd_wb.features.fit", "make_fair", "Fair"

    def options(self, sources):
        # a tolerance of 2 % of the points' extent: the energy can smooth the points' wiggles
        return f", weight=1e-2, tolerance={float(f'{20 * _tolerance(sources):.2g}')!r}"

    @classmethod
    def prepare_test(cls, doc):
        from cagd_wb.samples.fit import point_sketch
        commands.select(doc, point_sketch(doc, "FairTestSketch"))


COMMANDS = [InterpolateCommand, ApproximateCommand, FairCommand]

"""Intersection command: ``CAGD_Intersect`` on two selected edges or a sketch (seed ch. 7, issue 7).

Echoes a ``cagd_wb.features.intersect.make_intersect`` call (a macro can replay it) inside a transaction,
recomputes and opens the intersection's task panel: OK commits the one transaction, Cancel aborts it. With
nothing suitable selected it says what to select and changes nothing.
"""
from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.gui import commands
from cagd_wb.gui.commands import CreateCommand

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD intersections")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "Intersections")]
ORDER = 50

WHAT = "select two edges (Ctrl+click), or one sketch whose edges cross each other"


def _edge_count(obj):
    shape = getattr(obj, "Shape", None)
    if shape is None or shape.isNull():
        return 0
    return len(shape.Edges)


def selected_source():
    """``[(obj, [subs])]``: two picked edges (grouped by object), or one whole object with several edges."""
    picked = complete_selection()
    if not picked:
        raise SelectionError(WHAT)
    if len(picked) == 1 and not picked[0][1]:
        obj = picked[0][0]
        if _edge_count(obj) < 2:
            raise SelectionError(f"{obj.Label} has {_edge_count(obj)} edge(s); {WHAT}")
        return [(obj, [])]
    edges = []
    for obj, sub in picked:
        if sub and not sub.startswith("Edge"):
            raise SelectionError(f"{obj.Label}.{sub} is not an edge; {WHAT}")
        if not sub and _edge_count(obj) != 1:
            raise SelectionError(f"{obj.Label} has {_edge_count(obj)} edges; pick the edges themselves: {WHAT}")
        edges.append((obj, sub or "Edge1"))
    if len(edges) != 2:
        raise SelectionError(f"{len(edges)} edges selected; {WHAT}")
    return commands.group_by_object(edges)


class IntersectCommand(CreateCommand):
    NAME = "CAGD_Intersect"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Intersect", "Curve intersection")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Intersect",
                                "Intersection points of two selected edges, or of every pair of a sketch's edges\n"
                                "(Bézier clipping and three other methods): both parameters of every point,\n"
                                "tangencies marked and reported once, checked against OCC's intersectCC.")

    MODULE, MAKE, TITLE = "cagd_wb.features.intersect", "make_intersect", "Intersection"

    def arguments(self, doc):
        return commands.links_expr(selected_source())

    @classmethod
    def prepare_test(cls, doc):
        """A sketch with two B-spline curves crossing five times; its first two edges are selected."""
        from cagd_wb.samples.intersect import crossing_sketch
        sketch = crossing_sketch(doc, "IntersectTestSketch", tangent=False)
        commands.select(doc, (sketch, "Edge1"), (sketch, "Edge2"))


COMMANDS = [IntersectCommand]

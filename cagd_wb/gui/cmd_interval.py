"""Tolerance band commands (seed ch. 12-13, issue 3): ``CAGD_ToleranceBand`` and ``CAGD_CheckInBand``.

Both echo a ``cagd_wb.features.interval`` call (a macro can replay it) inside a transaction, recompute and open
the new object's task panel: OK commits the one transaction, Cancel aborts it. With a wrong selection they say
what to select and change nothing.
"""
from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.features.base import is_proxy
from cagd_wb.gui import commands
from cagd_wb.gui.commands import CreateCommand, link_expr, obj_expr

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD tolerances")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "Tolerances")]
ORDER = 30


def _edge_of(obj, sub):
    if sub.startswith("Edge"):
        return obj, sub
    shape = getattr(obj, "Shape", None)
    if not sub and shape is not None and not shape.isNull() and len(shape.Edges) == 1:
        return obj, "Edge1"
    raise SelectionError(f"{sub or obj.Label} is not an edge; select one edge")


def _default_tolerance(obj, sub):
    shape = obj.getSubObject(sub)
    size = max(shape.BoundBox.DiagonalLength, 1e-3)
    return float(f"{size * 1e-3:.1g}")


class ToleranceBandCommand(CreateCommand):
    NAME = "CAGD_ToleranceBand"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_ToleranceBand", "Tolerance band")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_ToleranceBand",
                                "A certified band around the selected edge: interval Bézier pieces whose boxes\n"
                                "provably hold the edge (in floating point), each box within the tolerance;\n"
                                "optionally grown into a tolerance zone. Draws the envelope and the center curve.")

    MODULE, MAKE, TITLE = "cagd_wb.features.interval", "make_band", "Tolerance band"

    def run(self, doc):
        picked = complete_selection()
        if not picked:
            raise SelectionError("select one edge to put a tolerance band around (or several: one band each)")
        lines = []  # one band an edge; the panel edits the first, OK commits (Cancel removes) them all
        for item in picked:
            obj, sub = _edge_of(*item)
            tol = _default_tolerance(obj, sub)
            lines.append(self.call(doc, f"{link_expr(obj, sub)}, tolerance={tol!r}, zone={10 * tol!r}"))
        return self.create(doc, lines)[0]

    @classmethod
    def prepare_test(cls, doc):
        from cagd_wb.samples.interval import band_edges
        src, _ = band_edges(doc, "BandTest")
        commands.select(doc, (src, "Edge1"))


class CheckInBandCommand(CreateCommand):
    NAME = "CAGD_CheckInBand"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_CheckInBand", "Check in band")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_CheckInBand",
                                "Select a tolerance band and another edge: does the edge lie inside the band?\n"
                                "Where it leaves, the exit points are marked and the distance is reported.")

    MODULE, MAKE, TITLE = "cagd_wb.features.interval", "make_check", "Check in band"

    def arguments(self, doc):
        picked = complete_selection()
        bands = [o for o, _ in picked if is_proxy(o, "CAGD::ToleranceBand")]
        others = [(o, s) for o, s in picked if not is_proxy(o, "CAGD::ToleranceBand")]
        if len({b.Name for b in bands}) != 1 or len(others) != 1:
            raise SelectionError("select one tolerance band and one edge to check against it")
        return f"{obj_expr(bands[0])}, {link_expr(*_edge_of(*others[0]))}"

    def run(self, doc):
        made = super().run(doc)
        commands.tell_user(f"{made.Label}: {made.Verdict}", "message" if made.Inside else "warning")
        return made

    @classmethod
    def prepare_test(cls, doc):
        from cagd_wb.features import interval as fi
        from cagd_wb.samples.interval import band_edges
        src, probe = band_edges(doc, "CheckTest")
        doc.recompute()
        band = fi.make_band(doc, (src, "Edge1"), tolerance=0.05, zone=2.0)
        commands.select(doc, band, (probe, "Edge1"))


COMMANDS = [ToleranceBandCommand, CheckInBandCommand]

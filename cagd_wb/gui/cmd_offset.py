"""Offset command: ``CAGD_Offset`` on selected edges, a wire or a sketch (seed ch. 8, issue 4).

Echoes a ``cagd_wb.features.offset.make_offset`` call (a macro can replay it) inside a transaction,
recomputes and opens the offset's task panel: OK commits the one transaction, Cancel aborts it. With nothing
suitable selected it says what to select and changes nothing.
"""
from cagd_wb.compat import QT_TRANSLATE_NOOP
from cagd_wb.gui import commands
from cagd_wb.gui.commands import CreateCommand

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD offsets")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "Offsets")]
ORDER = 40


def selected_source():
    """``[(obj, [subs])]``: picked edges grouped by object, or whole objects (sketches, wires) with edges."""
    return commands.grouped_selection("Edge", "Edges", "edges, a wire or a sketch",
                                      empty="select edges, a wire or a sketch to offset")


class OffsetCommand(CreateCommand):
    NAME = "CAGD_Offset"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Offset", "Offset curve")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Offset",
                                "Exact offset of the selected edges, wire or sketch (B-splines too), approximated\n"
                                "by a B-spline with a proven error bound; cusps marked, loops trimmed, corners\n"
                                "joined by arcs, miters or extensions.")

    MODULE, MAKE, TITLE = "cagd_wb.features.offset", "make_offset", "Offset"

    def arguments(self, doc):
        return f"{commands.links_expr(selected_source())}, distance=-10.0"

    @classmethod
    def prepare_test(cls, doc):
        """A sketch with a dented closed B-spline (its inward offset has cusps and loops), selected."""
        from cagd_wb.samples.offset import dented_sketch
        commands.select(doc, dented_sketch(doc, "OffsetTestProfile"))


COMMANDS = [OffsetCommand]

"""Area and moments command (seed ch. 20, issue 17): ``CAGD_Areas`` on a face or a closed sketch.

Echoes ``cagd_wb.features.areas.make_region`` (a macro replays it) inside one transaction, recomputes, writes
the figures (proven area, centroid, second moments beside OCC's, with the differences) to the Report view and
opens the panel: OK commits, Cancel removes the object. With nothing suitable selected it says what to select.
"""
from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.gui import commands
from cagd_wb.gui.commands import CreateCommand

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD shapes")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "Areas")]
ORDER = 64

WHAT = "select a planar face or a closed sketch"


class AreasCommand(CreateCommand):
    NAME = "CAGD_Areas"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Areas", "Area and moments")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Areas",
                                "Area, centroid and second moments of the selected planar face or closed sketch\n"
                                "with proven error bounds, beside OCC's Area, CenterOfMass and MatrixOfInertia.")

    MODULE, MAKE, TITLE = "cagd_wb.features.areas", "make_region", "Area and moments"

    def arguments(self, doc):
        picked = complete_selection()
        if len(picked) != 1:
            raise SelectionError(WHAT)
        obj, sub = picked[0]
        if sub and not sub.startswith("Face"):
            raise SelectionError(f"{obj.Label}.{sub} is not a face; {WHAT}")
        shape = getattr(obj, "Shape", None)
        if shape is None or shape.isNull() or not (shape.Faces or shape.Edges):
            raise SelectionError(f"{obj.Label} has no faces or edges; {WHAT}")
        return commands.link_expr(obj, sub)

    def run(self, doc):
        made = super().run(doc)
        commands.tell_user(f"{made.Label}: area {made.Area:.10g} ± {made.AreaBound:.2g} "
                           f"(OCC {made.OccArea:.10g})", "message")
        return made

    @classmethod
    def prepare_test(cls, doc):
        from cagd_wb.samples.areas import slot_sketch
        commands.select(doc, slot_sketch(doc, "AreasTestProfile"))


COMMANDS = [AreasCommand]

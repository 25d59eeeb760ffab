"""Offset command: ``CAGD_Offset`` on selected edges, a wire or a sketch (seed ch. 8, issue 4).

Echoes a ``cagd_wb.features.offset.make_offset`` call (a macro can replay it) inside a transaction,
recomputes and opens the offset's task panel: OK commits the one transaction, Cancel aborts it. With nothing
suitable selected it says what to select and changes nothing.
"""
from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.gui import commands
from cagd_wb.gui.commands import BaseCommand, doc_expr

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD offsets")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "Offsets")]
ORDER = 40


def selected_source():
    """``[(obj, [subs])]``: picked edges grouped by object, or whole objects (sketches, wires) with edges."""
    picked = complete_selection()
    if not picked:
        raise SelectionError("select edges, a wire or a sketch to offset")
    groups = {}
    order = []
    for obj, sub in picked:
        shape = getattr(obj, "Shape", None)
        if sub and not sub.startswith("Edge"):
            raise SelectionError(f"{obj.Label}.{sub} is not an edge; select edges, a wire or a sketch")
        if not sub and (shape is None or shape.isNull() or not shape.Edges):
            raise SelectionError(f"{obj.Label} has no edges; select edges, a wire or a sketch")
        if obj.Name not in groups:
            groups[obj.Name] = (obj, [])
            order.append(obj.Name)
        if sub:
            groups[obj.Name][1].append(sub)
    return [groups[n] for n in order]


class OffsetCommand(BaseCommand):
    NAME = "CAGD_Offset"
    ICON = "CAGD_Offset"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Offset", "Offset curve")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Offset",
                                "Exact offset of the selected edges, wire or sketch (B-splines too), approximated\n"
                                "by a B-spline with a proven error bound; cusps marked, loops trimmed, corners\n"
                                "joined by arcs, miters or extensions.")

    def run(self, doc):
        source = selected_source()
        items = ", ".join(f"({doc_expr(doc)}.getObject({o.Name!r}), {subs!r})" for o, subs in source)
        code = f"cagd_wb.features.offset.make_offset({doc_expr(doc)}, [{items}], distance=-10.0)"
        return commands.create_in_transaction(doc, "Offset", "cagd_wb.features.offset", code)[0]

    @classmethod
    def prepare_test(cls, doc):
        """A sketch with a dented closed B-spline (its inward offset has cusps and loops), selected."""
        import FreeCADGui as Gui
        from cagd_wb.samples.offset import dented_sketch
        sketch = dented_sketch(doc, "OffsetTestProfile")
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, sketch.Name)


COMMANDS = [OffsetCommand]

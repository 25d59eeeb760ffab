"""Free-form deformation command (seed ch. 14, issue 17): ``CAGD_FFD`` on a selected Part object.

Echoes ``cagd_wb.features.ffd.make_ffd`` (a macro replays it) inside one transaction, recomputes and opens the
lattice's task panel (degrees, lattice points in a table, a dragger on the current point): OK commits, Cancel
removes the lattice. With nothing suitable selected it says what to select.
"""
from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.gui import commands
from cagd_wb.gui.commands import CreateCommand

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD shapes")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "Deformation")]
ORDER = 62


class FFDCommand(CreateCommand):
    NAME = "CAGD_FFD"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_FFD", "Free-form deformation")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_FFD",
                                "A Bézier lattice around the selected shape: move or drag its points and the\n"
                                "shape deforms exactly (its faces and edges become B-splines of higher degree).")

    MODULE, MAKE, TITLE = "cagd_wb.features.ffd", "make_ffd", "Free-form deformation"

    def arguments(self, doc):
        picked = complete_selection()
        objs = []
        for obj, _ in picked:
            shape = getattr(obj, "Shape", None)
            if shape is None or shape.isNull() or not (shape.Faces or shape.Edges):
                raise SelectionError(f"{obj.Label} has no faces or edges; select a Part object to deform")
            if obj.Name not in [o.Name for o in objs]:
                objs.append(obj)
        if len(objs) != 1:
            raise SelectionError("select one Part object (a solid, a face, a sketch) to deform")
        return commands.obj_expr(objs[0])

    @classmethod
    def prepare_test(cls, doc):
        cyl = doc.addObject("Part::Cylinder", "FFDTestCylinder")
        cyl.Radius, cyl.Height = 10.0, 30.0
        commands.select(doc, cyl)


COMMANDS = [FFDCommand]

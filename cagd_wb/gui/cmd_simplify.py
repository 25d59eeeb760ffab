"""``CAGD_TSplineSimplify`` (issue 16): a selected B-spline face (of any Part object, a STEP model's say) or
T-spline becomes a T-spline with a fraction of the control points, within a proven tolerance.

The command echoes one ``cagd_wb.features.tspline_simplify.make_simplified`` call in a transaction and opens
the simplify panel (tolerance, before/after counts, proven bound) inside it: OK commits one undo step, Cancel
removes the new object. A face that is not a B-spline is named in the Report view and the command offers to
convert it with ``toBSpline()`` (``ConvertToBSpline``).

The view provider (:class:`cagd_wb.gui.viewproviders.tspline.ViewProviderTSplineSimplify`) is the T-spline's
(net, T-junctions marked, dragging); double-click opens the simplify panel, the context menu also opens the
control-net panel of T-splines.
"""
from cagd_wb import compat
from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.gui import commands
from cagd_wb.gui.commands import CreateCommand

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD T-splines")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "T-splines")]
ORDER = 61
SPLINE_TYPES = ("Part::GeomBSplineSurface", "Part::GeomBezierSurface")


def _is_tspline(obj):
    return getattr(getattr(obj, "Proxy", None), "TYPE", None) in ("CAGD::TSpline", "CAGD::TSplineSimplify")


def ask_conversion(label, kind, answer=None):
    """Ask whether to convert the face ``label`` of type ``kind`` with toBSpline(); ``answer`` (tests) skips
    the question."""
    if answer is not None:
        return bool(answer)
    import FreeCADGui as Gui
    _, _, QtWidgets = compat.qt()
    box = QtWidgets.QMessageBox
    text = compat.translate("CAGD", f"{label} is a {kind} face, not a B-spline.\nConvert it with toBSpline() "
                                    "(exact for planes, cylinders, cones, ...) and simplify that?")
    buttons = getattr(box, "StandardButton", box)  # PySide6 keeps them there; PySide2 also on the class
    return box.question(Gui.getMainWindow(), "Simplify T-spline", text, buttons.Yes | buttons.No) == buttons.Yes


class TSplineSimplifyCommand(CreateCommand):
    NAME = "CAGD_TSplineSimplify"
    ICON = "CAGD_TSplineSimplify"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_TSplineSimplify", "Simplify to a T-spline")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_TSplineSimplify",
                                "Select a B-spline face (of a STEP model, say) or a T-spline: makes a T-spline\n"
                                "with far fewer control points within a proven tolerance (T-junctions where\n"
                                "the surface has detail); an editable T-spline linked to the face.")

    MODULE, MAKE, TITLE = "cagd_wb.features.tspline_simplify", "make_simplified", "Simplify T-spline"
    test_answer = None  # set by tests: the answer to the toBSpline question (no modal dialog)

    def run(self, doc):
        picked = complete_selection()
        if len(picked) != 1:
            raise SelectionError(f"select one B-spline face or one T-spline ({len(picked)} items selected)")
        obj, sub = picked[0]
        convert = False
        if _is_tspline(obj) and not sub:
            source = commands.obj_expr(obj)
        elif sub.startswith("Face"):
            source = f"({commands.obj_expr(obj)}, {sub!r})"
            kind = obj.getSubObject(sub).Surface.TypeId
            if kind not in SPLINE_TYPES:
                kind = kind.split("::")[-1].replace("Geom", "")
                commands.tell_user(f"{self.NAME}: {obj.Label}.{sub} is a {kind}, not a B-spline face; "
                                   "it can be converted with toBSpline()")
                answer, type(self).test_answer = type(self).test_answer, None
                convert = ask_conversion(f"{obj.Label}.{sub}", kind, answer)
                if not convert:
                    return
        else:
            raise SelectionError(f"select a B-spline face or a T-spline; {obj.Label}.{sub or '(object)'} is neither")
        self.create(doc, self.call(doc, source + (", convert=True" if convert else "")))

    @classmethod
    def prepare_test(cls, doc):
        """A dense bicubic B-spline face with two bumps (16 x 16 control points, 50 mm), selected."""
        import FreeCADGui as Gui
        import numpy as np
        from cagd_wb.occ import to_part
        from cagd_wb.samples.simplify import bump_surface
        feat = doc.addObject("Part::Feature", "SimplifySourceFace")
        feat.Shape = to_part(bump_surface(np.random.default_rng(7), 16, radius=0.08, size=50.0)).toShape()
        doc.recompute()
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, feat.Name, "Face1")


COMMANDS = [TSplineSimplifyCommand]

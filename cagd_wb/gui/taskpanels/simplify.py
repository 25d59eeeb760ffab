"""Task panel of the simplified T-spline (issue 16): the tolerance, before/after control-point counts and the
proven bound, a preview of the new net in the 3D view (T-junctions marked by the view provider).

The tolerance spin box recomputes when editing finishes (Enter, the arrows, leaving the box): simplifying a
dense face takes seconds, so not on every keystroke. OK is one undoable transaction; Cancel restores the
object (or removes it when the command just created it).
"""
from cagd_wb import compat
from cagd_wb.gui.taskpanels import TransactionPanel


def _tr(text):
    return compat.translate("CAGD", text)


def counts_text(obj):
    """``"1600 -> 183 control points (11.4%), 12 T-junctions; proven bound 0.0012 mm (tolerance 0.0014)"``."""
    n_in, n_out = int(obj.InputCount), int(obj.ControlPointCount)
    share = f" ({n_out / n_in:.1%})" if n_in else ""
    bound = f"{obj.Bound:.3g} mm" if obj.Bound >= 0 else _tr("none (an edit changed the knot lines)")
    return (f"{n_in} \u2192 {n_out} {_tr('control points')}{share}, {obj.TJunctionCount} {_tr('T-junctions')}\n"
            f"{_tr('proven bound')} {bound} ({_tr('tolerance')} {obj.Tolerance:.3g} mm)")


class SimplifyPanel(TransactionPanel):
    TITLE = "Simplify T-spline"
    ICON = "CAGD_TSpline"

    def build_form(self):
        _, _, QtWidgets = compat.qt()
        o = self.obj
        form = QtWidgets.QWidget()
        layout = QtWidgets.QFormLayout(form)
        src = o.Source[0].Label if o.Source and o.Source[0] is not None else _tr("(nothing)")
        sub = ", ".join(o.Source[1]) if o.Source and o.Source[1] else ""
        layout.addRow(_tr("Source"), QtWidgets.QLabel(f"{src} {sub}".strip()))
        self.tolerance = QtWidgets.QDoubleSpinBox()
        self.tolerance.setDecimals(6)
        self.tolerance.setRange(1e-6, 1e6)
        self.tolerance.setSingleStep(max(float(o.Tolerance) / 2, 1e-6))
        self.tolerance.setValue(float(o.Tolerance))
        self.tolerance.setKeyboardTracking(False)
        self.tolerance.setToolTip(_tr("largest distance between the face and the T-spline (mm), proven"))
        self.tolerance.valueChanged.connect(lambda v: self.on_change("Tolerance", float(v)))
        layout.addRow(_tr("Tolerance (mm)"), self.tolerance)
        self.add_info_rows(layout)
        self.show_info()
        return form

    def info_text(self):
        o = self.obj
        text = counts_text(o)
        if not o.Reached and o.Message:
            text += "\n" + o.Message
        return text

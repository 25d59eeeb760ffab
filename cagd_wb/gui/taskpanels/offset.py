"""Task panel of ``CAGD::Offset``: distance, tolerance, join, trimming; shows the proven bound, the cusps and
the deviation of the exact offset from Part.OffsetCurve. Every change previews at once (live recompute)."""
from cagd_wb import compat
from cagd_wb.gui.taskpanels import TransactionPanel


def _tr(text):
    return compat.translate("CAGD", text)


class OffsetPanel(TransactionPanel):
    TITLE = "Offset"
    ICON = "CAGD_Offset"

    def build_form(self):
        _, _, QtWidgets = compat.qt()
        form = QtWidgets.QWidget()
        layout = QtWidgets.QFormLayout(form)
        names = []
        for obj, subs in self.obj.Source:
            names.append(f"{obj.Label} {', '.join(subs)}".strip())
        layout.addRow(_tr("Source"), QtWidgets.QLabel("; ".join(names) or _tr("(nothing)")))
        self.distance = QtWidgets.QDoubleSpinBox()
        self.distance.setDecimals(4)
        self.distance.setRange(-1e6, 1e6)
        self.distance.setValue(float(self.obj.Distance))
        self.distance.setToolTip(_tr("positive: on the right of the direction of travel"))
        self.distance.valueChanged.connect(lambda v: self.on_change("Distance", float(v)))
        layout.addRow(_tr("Distance"), self.distance)
        self.tolerance = QtWidgets.QDoubleSpinBox()
        self.tolerance.setDecimals(8)
        self.tolerance.setRange(1e-8, 10.0)
        self.tolerance.setValue(float(self.obj.Tolerance))
        self.tolerance.setToolTip(_tr("proven bound of the distance to the exact offset"))
        self.tolerance.valueChanged.connect(lambda v: self.on_change("Tolerance", float(v)))
        layout.addRow(_tr("Tolerance"), self.tolerance)
        self.join = QtWidgets.QComboBox()
        joins = list(self.obj.getEnumerationsOfProperty("Join"))
        self.join.addItems(joins)
        self.join.setCurrentIndex(joins.index(self.obj.Join))
        self.join.setToolTip(_tr("how gaps at corners are closed"))
        self.join.currentIndexChanged.connect(lambda i: self.on_change("Join", joins[i]))
        layout.addRow(_tr("Join"), self.join)
        self.trim = QtWidgets.QCheckBox(_tr("Remove loops and self-intersections"))
        self.trim.setChecked(bool(self.obj.Trim))
        self.trim.toggled.connect(lambda b: self.on_change("Trim", bool(b)))
        layout.addRow(self.trim)
        self.add_info_rows(layout)
        self.show_info()
        return form

    def info_text(self):
        o = self.obj
        return (f"{_tr('Proven error bound')}: {o.ErrorBound:.3g}\n"
                f"{_tr('Cusps')}: {len(o.CuspPoints)}    {_tr('Poles')}: {o.Poles}\n"
                f"{_tr('Deviation of the exact offset from Part.OffsetCurve')}: {o.DeviationOCC:.3g}")


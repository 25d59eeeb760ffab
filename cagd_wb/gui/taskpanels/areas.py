"""Task panel of ``CAGD::RegionProperties``: the tolerance, and the figures beside OCC's with the differences."""
from cagd_wb import compat
from cagd_wb.gui.taskpanels import TransactionPanel


def _tr(text):
    return compat.translate("CAGD", text)


class RegionPanel(TransactionPanel):
    TITLE = "Area and moments"
    ICON = "CAGD_Areas"

    def build_form(self):
        _, _, QtWidgets = compat.qt()
        form = QtWidgets.QWidget()
        layout = QtWidgets.QFormLayout(form)
        src = self.obj.Source
        name = f"{src[0].Label} {', '.join(src[1])}".strip() if src else _tr("(nothing)")
        layout.addRow(_tr("Region"), QtWidgets.QLabel(name))
        self.tolerance = QtWidgets.QDoubleSpinBox()
        self.tolerance.setDecimals(12)
        self.tolerance.setRange(1e-12, 1.0)
        self.tolerance.setValue(float(self.obj.Tolerance))
        self.tolerance.setToolTip(_tr("bound on the error of the area"))
        self.tolerance.valueChanged.connect(lambda v: self.on_change("Tolerance", float(v)))
        layout.addRow(_tr("Tolerance"), self.tolerance)
        self.add_info_rows(layout)
        self.show_info()
        return form

    def info_text(self):
        return self.obj.Summary

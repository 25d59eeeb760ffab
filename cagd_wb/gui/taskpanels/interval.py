"""Task panels of the tolerance band features: live preview, OK one transaction, Cancel restores everything."""
from cagd_wb import compat
from cagd_wb.gui.taskpanels import TransactionPanel


def _tr(text):
    return compat.translate("CAGD", text)


class ToleranceBandPanel(TransactionPanel):
    TITLE = "Tolerance band"
    ICON = "CAGD_ToleranceBand"

    def build_form(self):
        _, _, QtWidgets = compat.qt()
        form = QtWidgets.QWidget()
        layout = QtWidgets.QFormLayout(form)
        src = self.obj.Source
        name = f"{src[0].Label} {', '.join(src[1])}".strip() if src else _tr("(nothing)")
        layout.addRow(_tr("Edge"), QtWidgets.QLabel(name))
        self.tolerance = QtWidgets.QDoubleSpinBox()
        self.tolerance.setDecimals(6)
        self.tolerance.setRange(1e-6, 1e4)
        self.tolerance.setValue(float(self.obj.Tolerance))
        self.tolerance.setToolTip(_tr("largest diagonal of a box of the certified enclosure"))
        self.tolerance.valueChanged.connect(lambda v: self.on_change("Tolerance", float(v)))
        layout.addRow(_tr("Tolerance"), self.tolerance)
        self.zone = QtWidgets.QDoubleSpinBox()
        self.zone.setDecimals(6)
        self.zone.setRange(0.0, 1e4)
        self.zone.setValue(float(self.obj.Zone))
        self.zone.setToolTip(_tr("every box grows by this much on each side (a tolerance zone)"))
        self.zone.valueChanged.connect(lambda v: self.on_change("Zone", float(v)))
        layout.addRow(_tr("Zone"), self.zone)
        self.degree = QtWidgets.QComboBox()
        degrees = list(self.obj.getEnumerationsOfProperty("Degree"))
        self.degree.addItems(degrees)
        self.degree.setCurrentIndex(degrees.index(self.obj.Degree))
        self.degree.setToolTip(_tr("degree of the interval Bézier pieces (4: the seed's quartic Hermite form)"))
        self.degree.currentIndexChanged.connect(lambda i: self.on_change("Degree", degrees[i]))
        layout.addRow(_tr("Degree"), self.degree)
        self.add_info_rows(layout)
        self.show_info()
        return form

    def info_text(self):
        o = self.obj
        kind = _tr("planar band") if o.Planar else _tr("3-D band")
        return (f"{kind}: {o.Pieces} {_tr('pieces')}\n"
                f"{_tr('Proven largest box diagonal')}: {o.MaxWidth:.4g}")


class CheckInBandPanel(TransactionPanel):
    TITLE = "Check in band"
    ICON = "CAGD_CheckInBand"

    def build_form(self):
        _, _, QtWidgets = compat.qt()
        form = QtWidgets.QWidget()
        layout = QtWidgets.QFormLayout(form)
        band = self.obj.Band
        layout.addRow(_tr("Band"), QtWidgets.QLabel(band.Label if band is not None else _tr("(nothing)")))
        probe = self.obj.Probe
        name = f"{probe[0].Label} {', '.join(probe[1])}".strip() if probe else _tr("(nothing)")
        layout.addRow(_tr("Probe"), QtWidgets.QLabel(name))
        self.samples = QtWidgets.QSpinBox()
        self.samples.setRange(16, 100000)
        self.samples.setValue(int(self.obj.Samples))
        self.samples.setToolTip(_tr("probe samples classified against the band"))
        self.samples.valueChanged.connect(lambda v: self.on_change("Samples", int(v)))
        layout.addRow(_tr("Samples"), self.samples)
        self.add_info_rows(layout)
        self.show_info()
        return form

    def info_text(self):
        return self.obj.Verdict

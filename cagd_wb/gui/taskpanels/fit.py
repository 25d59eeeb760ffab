"""Task panel of the fitting features: degree, parametrization, tolerance (and fairing weight), live preview;
the info row shows the proven bound and the pole count beside OCC's for the same task."""
from cagd_wb import compat
from cagd_wb.gui.taskpanels import TransactionPanel


def _tr(text):
    return compat.translate("CAGD", text)


class FitPanel(TransactionPanel):
    TITLE = "Fit"

    def build_form(self):
        _, _, QtWidgets = compat.qt()
        self.ICON = getattr(self.obj.Proxy, "ICON", self.ICON)
        o = self.obj
        form = QtWidgets.QWidget()
        layout = QtWidgets.QFormLayout(form)
        names = sorted({lnk[0].Label for lnk in o.Sources if lnk and lnk[0] is not None})
        layout.addRow(_tr("Points of"), QtWidgets.QLabel(", ".join(names) or _tr("(nothing)")))
        self.degree = QtWidgets.QSpinBox()
        self.degree.setRange(1 if "Weight" not in o.PropertiesList else 2, 9)
        self.degree.setValue(int(o.Degree))
        self.degree.setToolTip(_tr("polynomial degree of the B-spline"))
        self.degree.valueChanged.connect(lambda v: self.on_change("Degree", int(v)))
        layout.addRow(_tr("Degree"), self.degree)
        self.parametrization = QtWidgets.QComboBox()
        choices = list(o.getEnumerationsOfProperty("Parametrization"))
        self.parametrization.addItems(choices)
        self.parametrization.setCurrentIndex(choices.index(o.Parametrization))
        self.parametrization.setToolTip(_tr("parameters of the points: chord length, centripetal or uniform"))
        self.parametrization.currentIndexChanged.connect(lambda i: self.on_change("Parametrization", choices[i]))
        layout.addRow(_tr("Parametrization"), self.parametrization)
        self.tolerance = None
        if "Tolerance" in o.PropertiesList:
            self.tolerance = QtWidgets.QDoubleSpinBox()
            self.tolerance.setDecimals(6)
            self.tolerance.setRange(0.0 if "Weight" in o.PropertiesList else 1e-6, 1e4)
            self.tolerance.setValue(float(o.Tolerance))
            self.tolerance.setToolTip(_tr("every point within this distance of the curve, proven"
                                          + (" (0: interpolate)" if "Weight" in o.PropertiesList else "")))
            self.tolerance.valueChanged.connect(lambda v: self.on_change("Tolerance", float(v)))
            layout.addRow(_tr("Tolerance"), self.tolerance)
        self.weight = None
        if "Weight" in o.PropertiesList:
            self.weight = QtWidgets.QDoubleSpinBox()
            self.weight.setDecimals(8)
            self.weight.setRange(0.0, 1e6)
            self.weight.setValue(float(o.Weight))
            self.weight.setToolTip(_tr("fairing weight: larger is smoother (11.7)"))
            self.weight.valueChanged.connect(lambda v: self.on_change("Weight", float(v)))
            layout.addRow(_tr("Fairing weight"), self.weight)
        self.add_info_rows(layout)
        self.show_info()
        return form

    def info_text(self):
        o = self.obj
        occ = f"{o.OccPoles} {_tr('poles')}, {_tr('largest distance')} {o.OccDistance:.3g} ({_tr('measured')})" \
            if o.OccPoles >= 0 else _tr("OCC gave up")
        return (f"{o.PointCount} {_tr('points')}: {o.Poles} {_tr('poles')}, "
                f"{_tr('proven bound')} {o.Bound:.3g}\n{_tr('OCC')}: {occ}")

"""Task panel of the fitting features: degree, parametrization, tolerance (and fairing weight), live preview;
the info row shows the proven bound and the pole count beside OCC's for the same task."""
from cagd_wb.gui.taskpanels.base import TransactionPanel, tr


class FitPanel(TransactionPanel):
    TITLE = "Fit"

    def add_rows(self, layout):
        self.ICON = getattr(self.obj.Proxy, "ICON", self.ICON)
        o = self.obj
        fairing = "Weight" in o.PropertiesList
        names = sorted({lnk[0].Label for lnk in o.Sources if lnk and lnk[0] is not None})
        self.text_row(layout, "Points of", ", ".join(names) or tr("(nothing)"))
        self.degree = self.int_row(layout, "Degree", 2 if fairing else 1, 9, "polynomial degree of the B-spline")
        self.parametrization = self.choice_row(layout, "Parametrization",
                                               "parameters of the points: chord length, centripetal or uniform")
        self.tolerance = None
        if "Tolerance" in o.PropertiesList:
            self.tolerance = self.float_row(layout, "Tolerance", 0.0 if fairing else 1e-6, 1e4, 6,
                                            "every point within this distance of the curve, proven"
                                            + (" (0: interpolate)" if fairing else ""))
        self.weight = None
        if fairing:
            self.weight = self.float_row(layout, "Weight", 0.0, 1e6, 8, "fairing weight: larger is smoother (11.7)",
                                         label="Fairing weight")

    def info_text(self):
        o = self.obj
        occ = f"{o.OccPoles} {tr('poles')}, {tr('largest distance')} {o.OccDistance:.3g} ({tr('measured')})" \
            if o.OccPoles >= 0 else tr("OCC gave up")
        return (f"{o.PointCount} {tr('points')}: {o.Poles} {tr('poles')}, "
                f"{tr('proven bound')} {o.Bound:.3g}\n{tr('OCC')}: {occ}")

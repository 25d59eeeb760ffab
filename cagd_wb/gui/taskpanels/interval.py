"""Task panels of the tolerance band features: live preview, OK one transaction, Cancel restores everything."""
from cagd_wb.gui.taskpanels.base import TransactionPanel, link_text, tr


class ToleranceBandPanel(TransactionPanel):
    TITLE = "Tolerance band"
    ICON = "CAGD_ToleranceBand"

    def add_rows(self, layout):
        self.text_row(layout, "Edge", link_text(self.obj.Source))
        self.tolerance = self.float_row(layout, "Tolerance", 1e-6, 1e4, 6,
                                        "largest diagonal of a box of the certified enclosure")
        self.zone = self.float_row(layout, "Zone", 0.0, 1e4, 6,
                                   "every box grows by this much on each side (a tolerance zone)")
        self.degree = self.choice_row(layout, "Degree",
                                      "degree of the interval Bézier pieces (4: the seed's quartic Hermite form)")

    def info_text(self):
        o = self.obj
        kind = tr("planar band") if o.Planar else tr("3-D band")
        return (f"{kind}: {o.Pieces} {tr('pieces')}\n"
                f"{tr('Proven largest box diagonal')}: {o.MaxWidth:.4g}")


class CheckInBandPanel(TransactionPanel):
    TITLE = "Check in band"
    ICON = "CAGD_CheckInBand"

    def add_rows(self, layout):
        self.text_row(layout, "Band", link_text(self.obj.Band))
        self.text_row(layout, "Probe", link_text(self.obj.Probe))
        self.samples = self.int_row(layout, "Samples", 16, 100000, "probe samples classified against the band")

    def info_text(self):
        return self.obj.Verdict

"""Task panel of ``CAGD::RegionProperties``: the tolerance, and the figures beside OCC's with the differences."""
from cagd_wb.gui.taskpanels.base import TransactionPanel, link_text


class RegionPanel(TransactionPanel):
    TITLE = "Area and moments"
    ICON = "CAGD_Areas"

    def add_rows(self, layout):
        self.text_row(layout, "Region", link_text(self.obj.Source))
        self.tolerance = self.float_row(layout, "Tolerance", 1e-12, 1.0, 12, "bound on the error of the area")

    def info_text(self):
        return self.obj.Summary

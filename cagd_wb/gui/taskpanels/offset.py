"""Task panel of ``CAGD::Offset``: distance, tolerance, join, trimming; shows the proven bound, the cusps and
the deviation of the exact offset from Part.OffsetCurve. Every change previews at once (live recompute)."""
from cagd_wb.gui.taskpanels.base import TransactionPanel, link_text, tr


class OffsetPanel(TransactionPanel):
    TITLE = "Offset"
    ICON = "CAGD_Offset"

    def add_rows(self, layout):
        self.text_row(layout, "Source", link_text(self.obj.Source))
        self.distance = self.float_row(layout, "Distance", -1e6, 1e6, 4,
                                       "positive: on the right of the direction of travel")
        self.tolerance = self.float_row(layout, "Tolerance", 1e-8, 10.0, 8,
                                        "proven bound of the distance to the exact offset")
        self.join = self.choice_row(layout, "Join", "how gaps at corners are closed")
        self.trim = self.check_row(layout, "Trim", "Remove loops and self-intersections")

    def info_text(self):
        o = self.obj
        return (f"{tr('Proven error bound')}: {o.ErrorBound:.3g}\n"
                f"{tr('Cusps')}: {len(o.CuspPoints)}    {tr('Poles')}: {o.Poles}\n"
                f"{tr('Deviation of the exact offset from Part.OffsetCurve')}: {o.DeviationOCC:.3g}")

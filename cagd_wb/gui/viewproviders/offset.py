"""View provider of ``CAGD::Offset``: the offset is drawn by Part; cusps are marked with red crosses.

The ``ShowCusps`` view property toggles the markers (``SoMarkerSet``, sized in screen pixels); double-click
opens the offset's task panel.
"""
from cagd_wb.gui.coin import ALERT_RGB, CURVE_RGB
from cagd_wb.gui.viewproviders.base import ViewProviderMarkedPoints, marker_size, toggle

OFFSET_RGB = (0.0, 0.55, 0.25)


class ViewProviderOffset(ViewProviderMarkedPoints):
    PANEL = "cagd_wb.gui.taskpanels.offset:OffsetPanel"
    VIEW_PROPERTIES = [toggle("ShowCusps", "mark the cusps of the offset"), marker_size("CuspSize", "a cusp")]
    POINTS, SHOW, SIZE, RGB = "CuspPoints", "ShowCusps", "CuspSize", ALERT_RGB
    REFRESH_ON = ("CuspPoints", "Shape")
    DEFAULTS = {"LineWidth": 2.5, "LineColor": OFFSET_RGB, "PointSize": 1.0}


__all__ = ["ViewProviderOffset", "CURVE_RGB"]

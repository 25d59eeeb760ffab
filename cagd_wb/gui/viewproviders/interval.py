"""View providers of the tolerance band features (issue 3).

- :class:`ViewProviderToleranceBand`: Part draws the envelope (§12.2.4); Coin overlays the center curve
  (12.23) as a dashed line (``ShowCenter``) and sampled boxes ``[P](t)`` of a planar band (``ShowBoxes``).
- :class:`ViewProviderCheckInBand`: Part draws the probe's parts outside the band (thick red), or the whole
  probe in green when it lies inside; Coin marks the exit points with crosses sized in screen pixels (``MarkerSize``).

Double-click opens the object's task panel.
"""
from cagd_wb.gui import coin
from cagd_wb.gui.viewproviders.base import ViewProviderBase, ViewProviderMarkedPoints, marker_size, toggle

BAND_RGB = (0.2, 0.4, 0.75)
CENTER_RGB = (0.1, 0.1, 0.1)
BOX_RGB = (0.55, 0.7, 0.9)
OUT_RGB = (0.85, 0.0, 0.0)
IN_RGB = (0.1, 0.6, 0.1)


def box_index(corners):
    """Line-set indices of closed quadrilaterals, four corners each."""
    return [i for k in range(0, corners - 3, 4) for i in (k, k + 1, k + 2, k + 3, k, -1)]


class ViewProviderToleranceBand(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.interval:ToleranceBandPanel"
    VIEW_PROPERTIES = [toggle("ShowCenter", "draw the center curve of the band"),
                       toggle("ShowBoxes", "draw sampled boxes [P](t) of a planar band")]
    REFRESH_ON = ("CenterPoints", "BoxCorners", "Shape")
    DEFAULTS = {"LineColor": BAND_RGB, "LineWidth": 2.0, "PointSize": 1.0}

    def build(self, vobj):
        self.center = coin.Lines(CENTER_RGB, 1.5, coin.DOTTED)
        self.boxes = coin.Lines(BOX_RGB, 1.0)
        self.center_coords, self.box_lines = self.center.coords, self.boxes.lines
        self.center_switch = coin.overlay(vobj, *self.center.nodes)
        self.box_switch = coin.overlay(vobj, *self.boxes.nodes)

    def draw(self):
        obj = self.Object
        pts = coin.xyz(getattr(obj, "CenterPoints", []))
        self.center.set(coin.polyline_index(len(pts)), pts)
        corners = coin.xyz(getattr(obj, "BoxCorners", []))
        self.boxes.set(box_index(len(corners)), corners)
        coin.show(self.center_switch, self.shown("ShowCenter"))
        coin.show(self.box_switch, self.shown("ShowBoxes"))


class ViewProviderCheckInBand(ViewProviderMarkedPoints):
    PANEL = "cagd_wb.gui.taskpanels.interval:CheckInBandPanel"
    VIEW_PROPERTIES = [toggle("ShowExits", "mark where the probe leaves the band"),
                       marker_size("MarkerSize", "an exit")]
    POINTS, SHOW, SIZE, RGB = "ExitPoints", "ShowExits", "MarkerSize", OUT_RGB
    REFRESH_ON = ("ExitPoints", "Shape")
    DEFAULTS = {"LineColor": OUT_RGB, "LineWidth": 4.0, "PointColor": OUT_RGB, "PointSize": 6.0}

    def updateData(self, obj, prop):
        super().updateData(obj, prop)
        if prop == "Inside":
            # Outside parts red; a probe that lies inside is drawn whole, in green.
            self.ViewObject.LineColor = IN_RGB if obj.Inside else OUT_RGB

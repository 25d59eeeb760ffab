"""View provider of ``CAGD::Intersect``: crossings as red dots, tangencies as magenta diamonds in a square frame.

Part draws the compound of vertices (kept small); the Coin overlay marks every point in screen pixels
(``MarkerSize``): a crossing with a filled circle, a tangency (``Tangent`` true, multiplicity >= 2) with a
filled diamond framed by a square in another colour; ``ShowMarkers`` toggles them. Double-click opens the
intersection's task panel.
"""
from cagd_wb.gui import coin
from cagd_wb.gui.viewproviders.base import ViewProviderBase, marker_size, toggle

CROSSING_RGB = (0.85, 0.0, 0.0)
TANGENT_RGB = (0.75, 0.0, 0.75)


class ViewProviderIntersect(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.intersect:IntersectPanel"
    VIEW_PROPERTIES = [toggle("ShowMarkers", "mark crossings (dots) and tangencies (diamonds)"),
                       marker_size("MarkerSize", "a crossing (tangencies are drawn larger)", hi=13)]
    REFRESH_ON = ("Points", "Tangent", "Shape")
    DEFAULTS = {"PointSize": 1.0, "PointColor": CROSSING_RGB}

    def build(self, vobj):
        size = int(vobj.MarkerSize)
        self.crossing = coin.Markers(CROSSING_RGB, "CIRCLE_FILLED", size)
        self.tangent = coin.Markers(TANGENT_RGB, "DIAMOND_FILLED", size)
        # A square frame around the diamond (FreeCAD 0.20 has markers up to 9 px only: then it frames it exactly).
        self.frame = coin.Markers(TANGENT_RGB, "SQUARE_LINE", min(size + 4, 15), coords=self.tangent.coords)
        self.crossings, self.tangents, self.rings = self.crossing.markers, self.tangent.markers, self.frame.markers
        self.switch = coin.overlay(vobj, coin.group(*self.crossing.nodes),
                                   coin.group(*self.tangent.nodes, self.rings))

    def draw(self):
        obj = self.Object
        pts = coin.xyz(getattr(obj, "Points", []))
        tan = list(getattr(obj, "Tangent", []))
        if len(tan) != len(pts):
            tan = [False] * len(pts)
        size = int(getattr(self.ViewObject, "MarkerSize", 9))
        for markers, flag in ((self.crossing, False), (self.tangent, True), (self.frame, True)):
            markers.set([p for p, g in zip(pts, tan) if g == flag])
            markers.resize(size if markers is not self.frame else min(size + 4, 15))
        coin.show(self.switch, self.shown("ShowMarkers") and pts)

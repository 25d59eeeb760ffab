"""View providers of the curve features: the control polygon of a curve and the curvature comb.

- :class:`ViewProviderControlPolygon` (Bézier and B-spline curves): the curve is drawn by Part as usual;
  an overlay (``SoCoordinate3`` + ``SoIndexedLineSet`` + ``SoMarkerSet``, markers in screen pixels) shows
  the control polygon, toggled by the ``ShowControlPolygon`` view property.
- :class:`ViewProviderComb`: a "Comb" display mode drawing the teeth and, stronger, their envelope.
"""
from cagd_wb.gui import coin
from cagd_wb.gui.coin import CURVE_RGB, POINT_RGB, POLYGON_RGB
from cagd_wb.gui.viewproviders.base import ViewProviderBase, ViewProviderDisplayMode, marker_size, toggle

TOOTH_RGB = (0.30, 0.60, 0.02)    # green
ENVELOPE_RGB = (0.0, 0.35, 0.0)   # dark green


class ViewProviderControlPolygon(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.curves:ControlPointsPanel"
    VIEW_PROPERTIES = [toggle("ShowControlPolygon", "draw the control polygon and its points"),
                       marker_size("ControlPointSize", "the control points")]
    REFRESH_ON = ("Points", "Shape")
    DEFAULTS = {"LineWidth": 3.0, "LineColor": CURVE_RGB, "PointSize": 1.0}

    def build(self, vobj):
        self.net = coin.Net(POLYGON_RGB, POINT_RGB, vobj.ControlPointSize)
        self.coords, self.lines, self.markers = self.net.coords, self.net.lines, self.net.markers
        self.switch = coin.overlay(vobj, *self.net.nodes)

    def control_points(self):
        return coin.xyz(getattr(self.Object, "Points", []))

    def net_index(self, count):
        """Line-set indices of the control net of ``count`` points (a polygon; subclasses draw others)."""
        return coin.polyline_index(count)

    def draw(self):
        pts = self.control_points()
        self.net.set(pts, self.net_index(len(pts)))
        self.net.resize(self.ViewObject.ControlPointSize)
        coin.show(self.switch, self.shown("ShowControlPolygon"))


class ViewProviderComb(ViewProviderDisplayMode):
    PANEL = "cagd_wb.gui.taskpanels.curves:CombPanel"
    MODE = "Comb"
    VIEW_PROPERTIES = [toggle("ShowEnvelope", "draw the line through the tooth tips")]
    REFRESH_ON = ("Shape",)

    def build(self, vobj):
        self.coords = coin.coin().SoCoordinate3()
        self.comb = coin.Lines(TOOTH_RGB, 1.0, coords=self.coords)
        self.tips = coin.Lines(ENVELOPE_RGB, 2.0, coords=self.coords)
        self.teeth, self.envelope = self.comb.lines, self.tips.lines
        self.envelope_switch = coin.switch_of(*self.tips.nodes)
        self.add_mode(vobj, coin.group(coin.unpickable(), self.coords, *self.comb.nodes, self.envelope_switch))

    def comb_lines(self):
        """``(teeth, tips)`` from the feature's shape: tooth segments and the envelope's points."""
        shape = getattr(self.Object, "Shape", None)
        if shape is None or shape.isNull() or not shape.SubShapes:
            return [], []
        parts = shape.SubShapes
        teeth = [(e.Vertexes[0].Point, e.Vertexes[-1].Point) for e in parts[0].Edges]
        tips = []
        if len(parts) > 1 and parts[1].Edges:  # the envelope: a polygon wire, edges in order
            edges = parts[1].Edges
            tips = [edges[0].Vertexes[0].Point] + [e.Vertexes[-1].Point for e in edges]
        return teeth, tips

    def draw(self):
        teeth, tips = self.comb_lines()
        coin.set_points(self.coords, [tuple(p) for seg in teeth for p in seg] + [tuple(p) for p in tips])
        self.comb.set(coin.pairs_index(len(teeth)))
        self.tips.set(coin.polyline_index(len(tips), start=2 * len(teeth)))
        coin.show(self.envelope_switch, getattr(self.ViewObject, "ShowEnvelope", True))

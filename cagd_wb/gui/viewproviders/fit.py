"""View provider of the fitting features (issue 17): deviation whiskers, the points, and fairing's combs.

Part draws the fitted B-spline. Coin overlays (built in ``attach``, which also runs on restore, refreshed in
``updateData``):

- the **whiskers**: one segment a point, from its foot ``C(t_k)`` on the curve through the point, coloured by
  its deviation from green (0) through yellow to red (the proven ``Bound``); ``WhiskerScale`` magnifies them
  (0: automatically, so that the longest is 4 % of the curve's size; a deviation of 1e-3 mm is invisible
  otherwise) (``ShowWhiskers``);
- the points as markers sized in screen pixels (``ShowPoints``, ``PointMarkerSize``);
- for ``CAGD::Fair`` the curvature comb of the unfaired fit (grey) and of the faired curve (green), with the
  same scale, so before and after compare tooth by tooth (``ShowCombs``).
"""
import numpy as np

from cagd_wb.features.base import Prop
from cagd_wb.gui import coin
from cagd_wb.gui.viewproviders.base import ViewProviderBase, marker_size, toggle

FIT_RGB = (0.10, 0.30, 0.85)
POINTS_RGB = (0.15, 0.15, 0.15)
BEFORE_RGB = (0.55, 0.55, 0.55)
AFTER_RGB = (0.20, 0.62, 0.05)
#: whisker colour ramp: deviation 0 -> green, Bound/2 -> yellow, Bound -> red
RAMP = np.array([[0.1, 0.65, 0.1], [0.95, 0.8, 0.0], [0.85, 0.0, 0.0]])


def ramp(x):
    """Colours of values ``x`` in [0, 1] on :data:`RAMP` (piecewise linear)."""
    return coin.ramp(RAMP, x)


def whisker_segments(points, feet, scale):
    """``(segments (2n, 3), deviations (n,))``: from each foot through its point, ``scale`` times as long."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    f = np.asarray(feet, dtype=float).reshape(-1, 3)
    if p.shape != f.shape:
        return np.zeros((0, 3)), np.zeros(0)
    dev = np.linalg.norm(p - f, axis=1)
    tips = f + scale * (p - f)
    return np.stack([f, tips], axis=1).reshape(-1, 3), dev


def auto_scale(points, feet, fraction=0.04):
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    f = np.asarray(feet, dtype=float).reshape(-1, 3)
    if not len(p) or p.shape != f.shape:
        return 1.0
    dev = np.linalg.norm(p - f, axis=1).max()
    size = float(np.ptp(p, axis=0).max()) or 1.0
    return max(1.0, fraction * size / dev) if dev > 0 else 1.0


def _xyz(vectors):
    return np.array([(v.x, v.y, v.z) for v in vectors], dtype=float).reshape(-1, 3)


class ViewProviderFit(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.fit:FitPanel"
    VIEW_PROPERTIES = [
        toggle("ShowWhiskers", "draw the deviation of each point as a whisker coloured by its size"),
        Prop("App::PropertyFloat", "WhiskerScale", "CAGD",
             "whisker magnification (0: the longest whisker is 4 % of the curve's size)", 0.0),
        toggle("ShowPoints", "draw the fitted points"),
        marker_size("PointMarkerSize", "the points", default=7),
        toggle("ShowCombs", "draw the curvature combs before (grey) and after (green) fairing")]
    REFRESH_ON = ("Points", "Feet", "Bound", "CombBefore", "CombAfter", "Shape")
    DEFAULTS = {"LineWidth": 2.5, "LineColor": FIT_RGB, "PointSize": 1.0}

    def view_properties(self, vobj):
        """``ShowCombs`` only where there are combs (``CAGD::Fair``)."""
        fair = "CombAfter" in vobj.Object.PropertiesList
        return [p for p in self.VIEW_PROPERTIES if fair or p.name != "ShowCombs"]

    def build(self, vobj):
        c = coin.coin()
        # whiskers: one colour a segment
        self.whisker_coords = c.SoCoordinate3()
        self.whisker_material = c.SoMaterial()
        binding = c.SoMaterialBinding()
        binding.value = c.SoMaterialBinding.PER_PART
        self.whiskers = c.SoIndexedLineSet()
        self.whisker_switch = coin.overlay(vobj, self.whisker_coords, coin.line_style(2.0), self.whisker_material,
                                           binding, self.whiskers)
        self.points = coin.Markers(POINTS_RGB, "CIRCLE_FILLED", vobj.PointMarkerSize)
        self.markers = self.points.markers
        self.point_switch = coin.overlay(vobj, *self.points.nodes)
        # combs (fairing): the teeth and the line through the tooth tips, on one coordinate node
        self.comb_nodes = []
        for rgb, width in ((BEFORE_RGB, 1.0), (AFTER_RGB, 1.5)):
            teeth = coin.Lines(rgb, width)
            env = c.SoIndexedLineSet()
            self.comb_nodes.append((teeth.coords, teeth.lines, env, coin.overlay(vobj, *teeth.nodes, env)))

    def whisker_scale(self):
        scale = float(getattr(self.ViewObject, "WhiskerScale", 0.0) or 0.0)
        if scale > 0:
            return scale
        return auto_scale(_xyz(self.Object.Points), _xyz(self.Object.Feet))

    def draw(self):
        obj = self.Object
        pts, feet = _xyz(getattr(obj, "Points", [])), _xyz(getattr(obj, "Feet", []))
        seg, dev = whisker_segments(pts, feet, self.whisker_scale())
        coin.set_points(self.whisker_coords, seg)
        coin.set_index(self.whiskers, coin.pairs_index(len(dev)))
        bound = float(getattr(obj, "Bound", 0.0)) or (float(dev.max()) if dev.size else 1.0) or 1.0
        colours = [tuple(map(float, c)) for c in ramp(dev / bound)] if dev.size else [(0.1, 0.65, 0.1)]
        self.whisker_material.diffuseColor.setValues(0, len(colours), colours)
        self.whisker_material.diffuseColor.setNum(len(colours))
        self.points.set(pts)
        self.points.resize(self.ViewObject.PointMarkerSize)
        for name, (coords, teeth, env, _) in zip(("CombBefore", "CombAfter"), self.comb_nodes):
            segs = _xyz(getattr(obj, name, []))
            n = len(segs) // 2
            coin.set_points(coords, segs)
            coin.set_index(teeth, coin.pairs_index(n))
            coin.set_index(env, [2 * i + 1 for i in range(n)] + [-1] if n >= 2 else [])
        vis = bool(self.ViewObject.Visibility)
        coin.show(self.whisker_switch, self.shown("ShowWhiskers"))
        coin.show(self.point_switch, self.shown("ShowPoints"))
        for *_, switch in self.comb_nodes:
            coin.show(switch, vis and getattr(self.ViewObject, "ShowCombs", False))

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

from cagd_wb import compat
from cagd_wb.gui.viewproviders import ViewProviderBase

FIT_RGB = (0.10, 0.30, 0.85)
POINTS_RGB = (0.15, 0.15, 0.15)
BEFORE_RGB = (0.55, 0.55, 0.55)
AFTER_RGB = (0.20, 0.62, 0.05)
#: whisker colour ramp: deviation 0 -> green, Bound/2 -> yellow, Bound -> red
RAMP = np.array([[0.1, 0.65, 0.1], [0.95, 0.8, 0.0], [0.85, 0.0, 0.0]])


def _coin():
    from pivy import coin
    return coin


def ramp(x):
    """Colours of values ``x`` in [0, 1] on :data:`RAMP` (piecewise linear)."""
    x = np.clip(np.asarray(x, dtype=float), 0.0, 1.0) * (len(RAMP) - 1)
    i = np.minimum(x.astype(int), len(RAMP) - 2)
    f = (x - i)[:, None]
    return RAMP[i] * (1 - f) + RAMP[i + 1] * f


def _overlay(vobj, children):
    coin = _coin()
    switch = coin.SoSwitch()
    sep = coin.SoSeparator()
    pick = coin.SoPickStyle()
    pick.style = coin.SoPickStyle.UNPICKABLE  # overlays: clicks go to the curve
    sep.addChild(pick)
    for node in children:
        sep.addChild(node)
    switch.addChild(sep)
    vobj.RootNode.addChild(switch)
    return switch


def _set_points(coords, pts):
    pts = [tuple(map(float, p)) for p in pts]
    coords.point.setValues(0, len(pts), pts)
    coords.point.setNum(len(pts))


def _set_index(lines, index):
    lines.coordIndex.setValues(0, len(index), index)
    lines.coordIndex.setNum(len(index))


def _pairs_index(count):
    idx = []
    for i in range(count):
        idx += [2 * i, 2 * i + 1, -1]
    return idx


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

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.LineWidth = 2.5
        vobj.LineColor = FIT_RGB
        vobj.PointSize = 1.0

    def add_properties(self, vobj):
        props = vobj.PropertiesList
        if "ShowWhiskers" not in props:
            vobj.addProperty("App::PropertyBool", "ShowWhiskers", "CAGD",
                             "draw the deviation of each point as a whisker coloured by its size")
            vobj.ShowWhiskers = True
        if "WhiskerScale" not in props:
            vobj.addProperty("App::PropertyFloat", "WhiskerScale", "CAGD",
                             "whisker magnification (0: the longest whisker is 4 % of the curve's size)")
            vobj.WhiskerScale = 0.0
        if "ShowPoints" not in props:
            vobj.addProperty("App::PropertyBool", "ShowPoints", "CAGD", "draw the fitted points")
            vobj.ShowPoints = True
        if "PointMarkerSize" not in props:
            vobj.addProperty("App::PropertyIntegerConstraint", "PointMarkerSize", "CAGD",
                             "marker size of the points in screen pixels")
            vobj.PointMarkerSize = (7, 5, 15, 2)
        if "ShowCombs" not in props and "CombAfter" in vobj.Object.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowCombs", "CAGD",
                             "draw the curvature combs before (grey) and after (green) fairing")
            vobj.ShowCombs = True

    def attach(self, vobj):
        super().attach(vobj)
        coin = _coin()
        # whiskers: one colour a segment
        self.whisker_coords = coin.SoCoordinate3()
        wstyle = coin.SoDrawStyle()
        wstyle.lineWidth = 2.0
        self.whisker_material = coin.SoMaterial()
        binding = coin.SoMaterialBinding()
        binding.value = coin.SoMaterialBinding.PER_PART
        self.whiskers = coin.SoIndexedLineSet()
        self.whisker_switch = _overlay(vobj, [self.whisker_coords, wstyle, self.whisker_material, binding,
                                              self.whiskers])
        # points
        self.point_coords = coin.SoCoordinate3()
        pcolor = coin.SoBaseColor()
        pcolor.rgb = POINTS_RGB
        self.markers = coin.SoMarkerSet()
        self.markers.markerIndex = compat.marker_index("CIRCLE_FILLED", vobj.PointMarkerSize)
        self.point_switch = _overlay(vobj, [self.point_coords, pcolor, self.markers])
        # combs (fairing)
        self.comb_nodes = []
        for rgb, width in ((BEFORE_RGB, 1.0), (AFTER_RGB, 1.5)):
            coords = coin.SoCoordinate3()
            style = coin.SoDrawStyle()
            style.lineWidth = width
            color = coin.SoBaseColor()
            color.rgb = rgb
            teeth = coin.SoIndexedLineSet()
            env = coin.SoIndexedLineSet()  # the line through the tooth tips
            sw = _overlay(vobj, [coords, style, color, teeth, env])
            self.comb_nodes.append((coords, teeth, env, sw))
        self.refresh()

    def whisker_scale(self):
        scale = float(getattr(self.ViewObject, "WhiskerScale", 0.0) or 0.0)
        if scale > 0:
            return scale
        return auto_scale(_xyz(self.Object.Points), _xyz(self.Object.Feet))

    def refresh(self):
        if not hasattr(self, "whisker_coords"):
            return
        obj = self.Object
        pts, feet = _xyz(getattr(obj, "Points", [])), _xyz(getattr(obj, "Feet", []))
        seg, dev = whisker_segments(pts, feet, self.whisker_scale())
        _set_points(self.whisker_coords, seg)
        _set_index(self.whiskers, _pairs_index(len(dev)))
        bound = float(getattr(obj, "Bound", 0.0)) or (float(dev.max()) if dev.size else 1.0) or 1.0
        colours = [tuple(map(float, c)) for c in ramp(dev / bound)] if dev.size else [(0.1, 0.65, 0.1)]
        self.whisker_material.diffuseColor.setValues(0, len(colours), colours)
        self.whisker_material.diffuseColor.setNum(len(colours))
        _set_points(self.point_coords, pts)
        self.markers.numPoints = len(pts)
        for name, (coords, teeth, env, _) in zip(("CombBefore", "CombAfter"), self.comb_nodes):
            segs = _xyz(getattr(obj, name, []))
            n = len(segs) // 2
            _set_points(coords, segs)
            _set_index(teeth, _pairs_index(n))
            tips = [2 * i + 1 for i in range(n)]
            _set_index(env, tips + [-1] if n >= 2 else [])
        self.update_switches()

    def update_switches(self):
        vobj = self.ViewObject
        vis = bool(vobj.Visibility)
        self.whisker_switch.whichChild = 0 if vis and getattr(vobj, "ShowWhiskers", True) else -1
        self.point_switch.whichChild = 0 if vis and getattr(vobj, "ShowPoints", True) else -1
        for _, _, _, sw in self.comb_nodes:
            sw.whichChild = 0 if vis and getattr(vobj, "ShowCombs", False) else -1

    def updateData(self, obj, prop):
        if prop in ("Points", "Feet", "Bound", "CombBefore", "CombAfter", "Shape"):
            self.refresh()

    def onChanged(self, vobj, prop):
        if not hasattr(self, "whisker_switch"):
            return
        if prop in ("Visibility", "ShowWhiskers", "ShowPoints", "ShowCombs"):
            self.update_switches()
        elif prop == "WhiskerScale":
            self.refresh()
        elif prop == "PointMarkerSize":
            self.markers.markerIndex = compat.marker_index("CIRCLE_FILLED", vobj.PointMarkerSize)

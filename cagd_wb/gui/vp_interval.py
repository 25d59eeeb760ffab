"""View providers of the tolerance band features (issue 3).

- :class:`ViewProviderToleranceBand`: Part draws the envelope (§12.2.4); Coin overlays the center curve
  (12.23) as a dashed line (``ShowCenter``) and sampled boxes ``[P](t)`` of a planar band (``ShowBoxes``).
- :class:`ViewProviderCheckInBand`: Part draws the probe's parts outside the band (thick red), or the whole
  probe in green when it lies inside; Coin marks the exit points with crosses sized in screen pixels (``MarkerSize``).

Nodes are built in ``attach`` (which also runs on restore) and refreshed in ``updateData``; double-click opens
the object's task panel.
"""
from cagd_wb import compat
from cagd_wb.gui.viewproviders import ViewProviderBase

BAND_RGB = (0.2, 0.4, 0.75)
CENTER_RGB = (0.1, 0.1, 0.1)
BOX_RGB = (0.55, 0.7, 0.9)
OUT_RGB = (0.85, 0.0, 0.0)
IN_RGB = (0.1, 0.6, 0.1)


def _coin():
    from pivy import coin
    return coin


def _overlay(vobj, children):
    coin = _coin()
    switch = coin.SoSwitch()
    sep = coin.SoSeparator()
    pick = coin.SoPickStyle()
    pick.style = coin.SoPickStyle.UNPICKABLE  # overlays: clicks go to the shape
    sep.addChild(pick)
    for node in children:
        sep.addChild(node)
    switch.addChild(sep)
    vobj.RootNode.addChild(switch)
    return switch


def _set_points(coords, pts):
    coords.point.setValues(0, len(pts), pts)
    coords.point.setNum(len(pts))


class ViewProviderToleranceBand(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.interval:ToleranceBandPanel"

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.LineColor = BAND_RGB
        vobj.LineWidth = 2.0
        vobj.PointSize = 1.0

    def add_properties(self, vobj):
        if "ShowCenter" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowCenter", "CAGD", "draw the center curve of the band")
            vobj.ShowCenter = True
        if "ShowBoxes" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowBoxes", "CAGD", "draw sampled boxes [P](t) of a planar band")
            vobj.ShowBoxes = True

    def attach(self, vobj):
        super().attach(vobj)
        coin = _coin()
        self.center_coords = coin.SoCoordinate3()
        style = coin.SoDrawStyle()
        style.lineWidth = 1.5
        style.linePattern = 0x00FF
        color = coin.SoBaseColor()
        color.rgb = CENTER_RGB
        self.center_line = coin.SoLineSet()
        self.center_switch = _overlay(vobj, [self.center_coords, style, color, self.center_line])
        self.box_coords = coin.SoCoordinate3()
        bstyle = coin.SoDrawStyle()
        bstyle.lineWidth = 1.0
        bcolor = coin.SoBaseColor()
        bcolor.rgb = BOX_RGB
        self.box_lines = coin.SoIndexedLineSet()
        self.box_switch = _overlay(vobj, [self.box_coords, bstyle, bcolor, self.box_lines])
        self.refresh()

    def refresh(self):
        if not hasattr(self, "center_coords"):
            return
        obj = self.Object
        pts = [(v.x, v.y, v.z) for v in getattr(obj, "CenterPoints", [])]
        _set_points(self.center_coords, pts)
        self.center_line.numVertices.setValues(0, 1, [len(pts)] if len(pts) >= 2 else [0])
        corners = [(v.x, v.y, v.z) for v in getattr(obj, "BoxCorners", [])]
        _set_points(self.box_coords, corners)
        index = []
        for k in range(0, len(corners) - 3, 4):
            index += [k, k + 1, k + 2, k + 3, k, -1]
        self.box_lines.coordIndex.setValues(0, len(index), index)
        self.box_lines.coordIndex.setNum(len(index))
        self.update_switches()

    def update_switches(self):
        vobj = self.ViewObject
        vis = bool(vobj.Visibility)
        self.center_switch.whichChild = 0 if vis and getattr(vobj, "ShowCenter", True) else -1
        self.box_switch.whichChild = 0 if vis and getattr(vobj, "ShowBoxes", True) else -1

    def updateData(self, obj, prop):
        if prop in ("CenterPoints", "BoxCorners", "Shape"):
            self.refresh()

    def onChanged(self, vobj, prop):
        if not hasattr(self, "center_switch"):
            return
        if prop in ("Visibility", "ShowCenter", "ShowBoxes"):
            self.update_switches()


class ViewProviderCheckInBand(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.interval:CheckInBandPanel"

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.LineColor = OUT_RGB
        vobj.LineWidth = 4.0
        vobj.PointColor = OUT_RGB
        vobj.PointSize = 6.0

    def add_properties(self, vobj):
        if "ShowExits" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowExits", "CAGD", "mark where the probe leaves the band")
            vobj.ShowExits = True
        if "MarkerSize" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyIntegerConstraint", "MarkerSize", "CAGD", "exit marker size in pixels")
            vobj.MarkerSize = (9, 5, 15, 2)

    def attach(self, vobj):
        super().attach(vobj)
        coin = _coin()
        self.coords = coin.SoCoordinate3()
        color = coin.SoBaseColor()
        color.rgb = OUT_RGB
        self.markers = coin.SoMarkerSet()
        self.markers.markerIndex = compat.marker_index("CROSS", vobj.MarkerSize)
        self.switch = _overlay(vobj, [self.coords, color, self.markers])
        self.refresh()

    def refresh(self):
        if not hasattr(self, "coords"):
            return
        pts = [(v.x, v.y, v.z) for v in getattr(self.Object, "ExitPoints", [])]
        _set_points(self.coords, pts)
        self.markers.numPoints = len(pts)
        shown = bool(self.ViewObject.Visibility and getattr(self.ViewObject, "ShowExits", True))
        self.switch.whichChild = 0 if shown and pts else -1

    def updateData(self, obj, prop):
        if prop in ("ExitPoints", "Shape"):
            self.refresh()
        if prop == "Inside":
            # Outside parts red; a probe that lies inside is drawn whole, in green.
            self.ViewObject.LineColor = IN_RGB if obj.Inside else OUT_RGB

    def onChanged(self, vobj, prop):
        if not hasattr(self, "switch"):
            return
        if prop in ("Visibility", "ShowExits"):
            self.refresh()
        elif prop == "MarkerSize":
            self.markers.markerIndex = compat.marker_index("CROSS", vobj.MarkerSize)

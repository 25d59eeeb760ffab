"""View provider of ``CAGD::Offset``: the offset is drawn by Part; cusps are marked with red crosses.

The ``ShowCusps`` view property toggles the markers (``SoMarkerSet``, sized in screen pixels); double-click
opens the offset's task panel. Built in ``attach`` (which also runs on restore), refreshed in ``updateData``.
"""
from cagd_wb import compat
from cagd_wb.gui.viewproviders import CURVE_RGB, ViewProviderBase

CUSP_RGB = (0.85, 0.0, 0.0)
OFFSET_RGB = (0.0, 0.55, 0.25)


class ViewProviderOffset(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.offset:OffsetPanel"

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.LineWidth = 2.5
        vobj.LineColor = OFFSET_RGB
        vobj.PointSize = 1.0

    def add_properties(self, vobj):
        if "ShowCusps" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowCusps", "CAGD", "mark the cusps of the offset")
            vobj.ShowCusps = True
        if "CuspSize" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyIntegerConstraint", "CuspSize", "CAGD", "cusp marker size in pixels")
            vobj.CuspSize = (9, 5, 15, 2)

    def attach(self, vobj):
        super().attach(vobj)
        from pivy import coin
        self.switch = coin.SoSwitch()
        sep = coin.SoSeparator()
        pick = coin.SoPickStyle()
        pick.style = coin.SoPickStyle.UNPICKABLE
        self.coords = coin.SoCoordinate3()
        color = coin.SoBaseColor()
        color.rgb = CUSP_RGB
        self.markers = coin.SoMarkerSet()
        self.markers.markerIndex = compat.marker_index("CROSS", vobj.CuspSize)
        for node in (pick, self.coords, color, self.markers):
            sep.addChild(node)
        self.switch.addChild(sep)
        vobj.RootNode.addChild(self.switch)
        self.refresh()

    def refresh(self):
        if not hasattr(self, "coords"):
            return
        pts = [(v.x, v.y, v.z) for v in getattr(self.Object, "CuspPoints", [])]
        self.coords.point.setValues(0, len(pts), pts)
        self.coords.point.setNum(len(pts))
        self.markers.numPoints = len(pts)
        shown = bool(self.ViewObject.Visibility and getattr(self.ViewObject, "ShowCusps", True))
        self.switch.whichChild = 0 if shown and pts else -1

    def updateData(self, obj, prop):
        if prop in ("CuspPoints", "Shape"):
            self.refresh()

    def onChanged(self, vobj, prop):
        if not hasattr(self, "switch"):
            return
        if prop in ("Visibility", "ShowCusps"):
            self.refresh()
        elif prop == "CuspSize":
            self.markers.markerIndex = compat.marker_index("CROSS", vobj.CuspSize)


__all__ = ["ViewProviderOffset", "CURVE_RGB"]

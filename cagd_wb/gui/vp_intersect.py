"""View provider of ``CAGD::Intersect``: crossings as red dots, tangencies as magenta diamonds in a square frame.

Part draws the compound of vertices (kept small); the Coin overlay marks every point in screen pixels
(``MarkerSize``): a crossing with a filled circle, a tangency (``Tangent`` true, multiplicity >= 2) with a
filled diamond framed by a square in another colour; ``ShowMarkers`` toggles them. Built in ``attach`` (which
also runs on restore), refreshed in ``updateData``; double-click opens the intersection's task panel.
"""
from cagd_wb import compat
from cagd_wb.gui.viewproviders import ViewProviderBase

CROSSING_RGB = (0.85, 0.0, 0.0)
TANGENT_RGB = (0.75, 0.0, 0.75)


class ViewProviderIntersect(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.intersect:IntersectPanel"

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.PointSize = 1.0
        vobj.PointColor = CROSSING_RGB

    def add_properties(self, vobj):
        if "ShowMarkers" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowMarkers", "CAGD",
                             "mark crossings (dots) and tangencies (diamonds)")
            vobj.ShowMarkers = True
        if "MarkerSize" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyIntegerConstraint", "MarkerSize", "CAGD",
                             "marker size of a crossing in pixels (tangencies are drawn larger)")
            vobj.MarkerSize = (9, 5, 13, 2)

    def attach(self, vobj):
        super().attach(vobj)
        from pivy import coin
        self.switch = coin.SoSwitch()
        sep = coin.SoSeparator()
        pick = coin.SoPickStyle()
        pick.style = coin.SoPickStyle.UNPICKABLE
        sep.addChild(pick)
        self.groups = {}
        for key, rgb in (("crossing", CROSSING_RGB), ("tangent", TANGENT_RGB)):
            group = coin.SoSeparator()
            coords = coin.SoCoordinate3()
            color = coin.SoBaseColor()
            color.rgb = rgb
            markers = [coin.SoMarkerSet()] + ([coin.SoMarkerSet()] if key == "tangent" else [])
            for node in [coords, color] + markers:
                group.addChild(node)
            sep.addChild(group)
            self.groups[key] = (coords, markers)
        self.crossings = self.groups["crossing"][1][0]
        self.tangents, self.rings = self.groups["tangent"][1]
        self.set_marker_styles(vobj)
        self.switch.addChild(sep)
        vobj.RootNode.addChild(self.switch)
        self.refresh()

    def set_marker_styles(self, vobj):
        size = int(getattr(vobj, "MarkerSize", 9))
        self.crossings.markerIndex = compat.marker_index("CIRCLE_FILLED", size)
        self.tangents.markerIndex = compat.marker_index("DIAMOND_FILLED", size)
        # A square frame around the diamond (FreeCAD 0.20 has markers up to 9 px only: then it frames it exactly).
        self.rings.markerIndex = compat.marker_index("SQUARE_LINE", min(size + 4, 15))

    def refresh(self):
        if not hasattr(self, "switch"):
            return
        obj = self.Object
        pts = [(v.x, v.y, v.z) for v in getattr(obj, "Points", [])]
        tan = list(getattr(obj, "Tangent", []))
        if len(tan) != len(pts):
            tan = [False] * len(pts)
        for key, flag in (("crossing", False), ("tangent", True)):
            coords, markers = self.groups[key]
            sel = [p for p, g in zip(pts, tan) if g == flag]
            coords.point.setValues(0, len(sel), sel)
            coords.point.setNum(len(sel))
            for m in markers:
                m.numPoints = len(sel)
        shown = bool(self.ViewObject.Visibility and getattr(self.ViewObject, "ShowMarkers", True))
        self.switch.whichChild = 0 if shown and pts else -1

    def updateData(self, obj, prop):
        if prop in ("Points", "Tangent", "Shape"):
            self.refresh()

    def onChanged(self, vobj, prop):
        if not hasattr(self, "switch"):
            return
        if prop in ("Visibility", "ShowMarkers"):
            self.refresh()
        elif prop == "MarkerSize":
            self.set_marker_styles(vobj)

"""View provider of ``CAGD::FFD`` (issue 17): the deformed shape and the lattice net.

Part draws the deformed shape. A Coin overlay (``ShowLattice``) draws the lattice: its points as markers in
screen pixels and the net lines along each of the three directions (``SoCoordinate3`` + ``SoIndexedLineSet`` +
``SoMarkerSet``). While the task panel is open, one lattice point (the panel's current row) carries a
``SoDragPointDragger``: dragging it moves that point and the shape follows when the drag ends.
"""
from cagd_wb import compat
from cagd_wb.gui.viewproviders import ViewProviderBase

NET_RGB = (0.85, 0.35, 0.0)
MARK_RGB = (0.75, 0.0, 0.0)
SHAPE_RGB = (0.45, 0.65, 0.85)


def _coin():
    from pivy import coin
    return coin


def net_index(degrees):
    """Line-set indices of the lattice net: rows along i, j and k of a flat (i, j, k)-ordered point list."""
    l, m, n = (int(d) for d in degrees)

    def flat(i, j, k):
        return (i * (m + 1) + j) * (n + 1) + k

    idx = []
    for j in range(m + 1):
        for k in range(n + 1):
            idx += [flat(i, j, k) for i in range(l + 1)] + [-1]
    for i in range(l + 1):
        for k in range(n + 1):
            idx += [flat(i, j, k) for j in range(m + 1)] + [-1]
    for i in range(l + 1):
        for j in range(m + 1):
            idx += [flat(i, j, k) for k in range(n + 1)] + [-1]
    return idx


class ViewProviderFFD(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.ffd:FFDPanel"

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.ShapeColor = SHAPE_RGB
        vobj.LineColor = (0.1, 0.1, 0.1)

    def add_properties(self, vobj):
        if "ShowLattice" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowLattice", "CAGD", "draw the lattice net and its points")
            vobj.ShowLattice = True
        if "LatticeMarkerSize" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyIntegerConstraint", "LatticeMarkerSize", "CAGD",
                             "marker size of the lattice points in screen pixels")
            vobj.LatticeMarkerSize = (9, 5, 15, 2)

    def attach(self, vobj):
        super().attach(vobj)
        coin = _coin()
        self.switch = coin.SoSwitch()
        sep = coin.SoSeparator()
        pick = coin.SoPickStyle()
        pick.style = coin.SoPickStyle.UNPICKABLE
        self.coords = coin.SoCoordinate3()
        style = coin.SoDrawStyle()
        style.lineWidth = 1.5
        style.linePattern = 0x0F0F
        color = coin.SoBaseColor()
        color.rgb = NET_RGB
        self.lines = coin.SoIndexedLineSet()
        mcolor = coin.SoBaseColor()
        mcolor.rgb = MARK_RGB
        self.markers = coin.SoMarkerSet()
        self.markers.markerIndex = compat.marker_index("CIRCLE_FILLED", vobj.LatticeMarkerSize)
        for node in (pick, self.coords, style, color, self.lines, mcolor, self.markers):
            sep.addChild(node)
        self.switch.addChild(sep)
        vobj.RootNode.addChild(self.switch)
        self.dragger_root = coin.SoSeparator()  # holds the dragger while the panel is open
        vobj.RootNode.addChild(self.dragger_root)
        self.dragger = None
        self.refresh()

    def refresh(self):
        if not hasattr(self, "coords"):
            return
        obj = self.Object
        pts = [(v.x, v.y, v.z) for v in getattr(obj, "LatticePoints", [])]
        self.coords.point.setValues(0, len(pts), pts)
        self.coords.point.setNum(len(pts))
        degs = (obj.DegreeU, obj.DegreeV, obj.DegreeW)
        want = (degs[0] + 1) * (degs[1] + 1) * (degs[2] + 1)
        index = net_index(degs) if len(pts) == want and min(degs) >= 1 else []
        self.lines.coordIndex.setValues(0, len(index), index)
        self.lines.coordIndex.setNum(len(index))
        self.markers.numPoints = len(pts)
        vobj = self.ViewObject
        self.switch.whichChild = 0 if vobj.Visibility and getattr(vobj, "ShowLattice", True) else -1

    # --- dragging one lattice point ---------------------------------------------------------------
    def show_dragger(self, index, on_drop):
        """Put a dragger on lattice point ``index``; ``on_drop(index, (x, y, z))`` runs when a drag ends."""
        coin = _coin()
        self.hide_dragger()
        pts = list(self.Object.LatticePoints)
        if not 0 <= index < len(pts):
            return None
        p = pts[index]
        dragger = coin.SoDragPointDragger()
        dragger.translation.setValue(p.x, p.y, p.z)

        def finished(_data, d):
            t = d.translation.getValue()
            on_drop(index, (t[0], t[1], t[2]))

        dragger.addFinishCallback(finished, None)
        # no transform above the dragger: its translation is then the point itself, in document coordinates
        self.dragger_root.addChild(dragger)
        self.dragger = dragger
        self.dragger_index = index
        self._finished = finished  # keeps the callback alive; tests call it to simulate a drop
        return dragger

    def hide_dragger(self):
        if getattr(self, "dragger", None) is not None:
            self.dragger_root.removeAllChildren()
            self.dragger = None

    def updateData(self, obj, prop):
        if prop in ("LatticePoints", "DegreeU", "DegreeV", "DegreeW", "Shape"):
            self.refresh()

    def onChanged(self, vobj, prop):
        if not hasattr(self, "switch"):
            return
        if prop in ("Visibility", "ShowLattice"):
            self.refresh()
        elif prop == "LatticeMarkerSize":
            self.markers.markerIndex = compat.marker_index("CIRCLE_FILLED", vobj.LatticeMarkerSize)

    def claimChildren(self):
        src = getattr(self.Object, "Source", None)
        return [src] if src is not None else []

"""View provider of ``CAGD::FFD`` (issue 17): the deformed shape and the lattice net.

Part draws the deformed shape. A Coin overlay (``ShowLattice``) draws the lattice: its points as markers in
screen pixels and the net lines along each of the three directions (``SoCoordinate3`` + ``SoIndexedLineSet`` +
``SoMarkerSet``). While the task panel is open, one lattice point (the panel's current row) carries a
``SoDragPointDragger``: dragging it moves that point and the shape follows when the drag ends.
"""
from cagd_wb.gui import coin
from cagd_wb.gui.viewproviders.base import ViewProviderBase, marker_size, toggle

NET_RGB = (0.85, 0.35, 0.0)
MARK_RGB = (0.75, 0.0, 0.0)
SHAPE_RGB = (0.45, 0.65, 0.85)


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
    VIEW_PROPERTIES = [toggle("ShowLattice", "draw the lattice net and its points"),
                       marker_size("LatticeMarkerSize", "the lattice points")]
    REFRESH_ON = ("LatticePoints", "DegreeU", "DegreeV", "DegreeW", "Shape")
    DEFAULTS = {"ShapeColor": SHAPE_RGB, "LineColor": (0.1, 0.1, 0.1)}

    def build(self, vobj):
        self.net = coin.Net(NET_RGB, MARK_RGB, vobj.LatticeMarkerSize)
        self.coords, self.lines, self.markers = self.net.coords, self.net.lines, self.net.markers
        self.switch = coin.overlay(vobj, *self.net.nodes)
        self.dragger_root = coin.group()  # holds the dragger while the panel is open
        vobj.RootNode.addChild(self.dragger_root)
        self.dragger = None

    def draw(self):
        obj = self.Object
        pts = coin.xyz(getattr(obj, "LatticePoints", []))
        degs = (obj.DegreeU, obj.DegreeV, obj.DegreeW)
        want = (degs[0] + 1) * (degs[1] + 1) * (degs[2] + 1)
        self.net.set(pts, net_index(degs) if len(pts) == want and min(degs) >= 1 else [])
        self.net.resize(self.ViewObject.LatticeMarkerSize)
        coin.show(self.switch, self.shown("ShowLattice"))

    # --- dragging one lattice point ---------------------------------------------------------------
    def show_dragger(self, index, on_drop):
        """Put a dragger on lattice point ``index``; ``on_drop(index, (x, y, z))`` runs when a drag ends."""
        self.hide_dragger()
        pts = list(self.Object.LatticePoints)
        if not 0 <= index < len(pts):
            return None
        p = pts[index]
        dragger = coin.coin().SoDragPointDragger()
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

    def claimChildren(self):
        src = getattr(self.Object, "Source", None)
        return [src] if src is not None else []

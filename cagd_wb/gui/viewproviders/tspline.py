"""View provider of the T-spline feature: the surface (Part's faces) and its T-mesh control net.

The overlay (``ShowNet``) draws the control net: edges between control points (``SoIndexedLineSet``),
control points as markers and T-junctions as larger purple markers (as in the seed's Fig. 15.10.b), all in
screen pixels; the T-junctions are drawn on top (``SoAnnotation``), so they show at any zoom and through
the surface. While the task panel edits the net, a Coin ``SoDragPointDragger`` sits on the chosen control
point: dragging it moves the point live (the feature only re-multiplies the Bézier nets, §15.7).
"""
from cagd_wb import compat
from cagd_wb.errors import CagdError
from cagd_wb.features.base import message_of, report
from cagd_wb.features.tspline import export_json, export_tsm
from cagd_wb.gui import coin
from cagd_wb.gui.coin import POINT_RGB, POLYGON_RGB as NET_RGB
from cagd_wb.gui.viewproviders.base import ViewProviderBase, marker_size, toggle

TJUNCTION_RGB = (0.55, 0.0, 0.75)  # purple T-junctions
SURFACE_RGB = (0.62, 0.78, 0.93)


class ViewProviderTSpline(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.tspline:TSplinePanel"
    VIEW_PROPERTIES = [toggle("ShowNet", "draw the T-mesh control net"),
                       marker_size("ControlPointSize", "the control points", default=7)]
    REFRESH_ON = ("Points", "Edges", "Shape")
    DEFAULTS = {"ShapeColor": SURFACE_RGB, "Transparency": 25}  # the net behind the surface stays readable

    def build(self, vobj):
        self.control_net = coin.Net(NET_RGB, POINT_RGB, vobj.ControlPointSize, pattern=None)
        net = self.control_net
        self.coords, self.lines, self.markers = net.coords, net.lines, net.markers
        self.tjunctions = coin.Markers(TJUNCTION_RGB, "DIAMOND_FILLED", 15)
        self.tj_markers = self.tjunctions.markers
        # drawn after the surface without depth test: always visible
        self.tj_sep = coin.group(*self.tjunctions.nodes, kind="SoAnnotation")
        self.switch = coin.overlay(vobj, *net.nodes, self.tj_sep)
        self.dragger_sep = None
        self.dragger = None

    # --- the net ---------------------------------------------------------------------------------
    def net(self):
        """``(points, edges, t_junction_numbers)`` of the feature, from its properties."""
        obj = self.Object
        pts = [(v.x, v.y, v.z) for v in getattr(obj, "Points", [])]
        flat = list(getattr(obj, "Edges", []))
        edges = [(flat[2 * i], flat[2 * i + 1]) for i in range(len(flat) // 2)]
        tj = []
        try:
            tj = [int(k) for k in obj.Proxy.tspline(obj).mesh.t_junctions()]
        except Exception:  # an invalid mesh still shows its net; the feature reports the error
            tj = []
        return pts, edges, tj

    def draw(self):
        pts, edges, tj = self.net()
        self.control_net.set(pts, [i for a, b in edges if 0 <= a < len(pts) and 0 <= b < len(pts)
                                   for i in (a, b, -1)])
        self.control_net.resize(self.ViewObject.ControlPointSize)
        tpts = [pts[k] for k in tj if k < len(pts)]
        self.tjunctions.set(tpts)
        self.tjunction_count = len(tpts)
        coin.show(self.switch, self.shown("ShowNet"))

    def updateData(self, obj, prop):
        super().updateData(obj, prop)
        if prop in self.REFRESH_ON:
            self.follow_dragger()

    # --- dragging a control point -----------------------------------------------------------------
    def show_dragger(self, k, on_move):
        """Put a dragger on control point ``k``; ``on_move(k, (x, y, z))`` is called while it is dragged."""
        self.hide_dragger()
        pts = self.net()[0]
        if not 0 <= k < len(pts):
            return None
        self.dragger = coin.coin().SoDragPointDragger()
        self.dragger_sep = coin.group(self.dragger)
        self.dragger.translation.setValue(*pts[k])
        self.dragger_index = k
        self._dragging = False

        def moved(_data, dragger):
            if self._dragging:
                return
            v = dragger.translation.getValue()
            self._dragging = True
            try:
                on_move(self.dragger_index, (v[0], v[1], v[2]))
            finally:
                self._dragging = False

        self._drag_cb = moved
        self.dragger.addMotionCallback(moved, None)
        self.ViewObject.RootNode.addChild(self.dragger_sep)
        return self.dragger

    def follow_dragger(self):
        if self.dragger is None or getattr(self, "_dragging", False):
            return
        pts = self.net()[0]
        if 0 <= self.dragger_index < len(pts):
            self.dragger.translation.setValue(*pts[self.dragger_index])

    def hide_dragger(self):
        if getattr(self, "dragger_sep", None) is not None:
            self.ViewObject.RootNode.removeChild(self.dragger_sep)
        self.dragger_sep = None
        self.dragger = None

    def setupContextMenu(self, vobj, menu):
        import FreeCADGui as Gui
        edit = menu.addAction(compat.translate("CAGD", "Edit control net / insert control points"))
        edit.triggered.connect(lambda: Gui.ActiveDocument.setEdit(vobj.Object, 0))
        export = menu.addAction(compat.translate("CAGD", "Export T-mesh (.json)…"))
        export.triggered.connect(lambda: self.export_dialog(vobj.Object))
        tsm = menu.addAction(compat.translate("CAGD", "Export T-Splines (.tsm)…"))
        tsm.triggered.connect(lambda: self.export_tsm_dialog(vobj.Object))

    def export_dialog(self, obj):
        import FreeCADGui as Gui
        _, _, QtWidgets = compat.qt()
        path, _ = QtWidgets.QFileDialog.getSaveFileName(Gui.getMainWindow(), "Export T-mesh", obj.Label + ".json",
                                                        "cagd-tmesh (*.json)")
        if path:
            export_json(obj, path)

    def export_tsm_dialog(self, obj):
        import FreeCADGui as Gui
        _, _, QtWidgets = compat.qt()
        path, _ = QtWidgets.QFileDialog.getSaveFileName(Gui.getMainWindow(), "Export T-Splines", obj.Label + ".tsm",
                                                        "T-Splines TS0200 (*.tsm)")
        if path:
            try:
                export_tsm(obj, path)
            except CagdError as exc:  # e.g. an unclamped mesh: a message, not a traceback
                report("error", f"{obj.Label}: {message_of(exc)}")

    def unsetEdit(self, vobj, mode=0):
        self.hide_dragger()
        return super().unsetEdit(vobj, mode)


class ViewProviderTSplineSimplify(ViewProviderTSpline):
    """The T-spline's view (net, T-junctions, dragger); double-click opens the simplify panel."""

    PANEL = "cagd_wb.gui.taskpanels.simplify:SimplifyPanel"

    def setupContextMenu(self, vobj, menu):
        import FreeCADGui as Gui
        obj = vobj.Object
        for text, slot in (("Simplify: tolerance…", lambda: Gui.ActiveDocument.setEdit(obj, 0)),
                           ("Edit control net / insert control points", lambda: self.edit_net(obj)),
                           ("Export T-mesh (.json)…", lambda: self.export_dialog(obj))):
            menu.addAction(compat.translate("CAGD", text)).triggered.connect(slot)

    def edit_net(self, obj):
        """The control-net panel of T-splines on this object (its own transaction)."""
        import FreeCADGui as Gui
        from cagd_wb.gui import commands
        from cagd_wb.gui.taskpanels.tspline import TSplinePanel
        if not Gui.Control.activeDialog():
            commands.show_panel(TSplinePanel(obj))

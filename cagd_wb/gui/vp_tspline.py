"""View provider of the T-spline feature: the surface (Part's faces) and its T-mesh control net.

The overlay (``ShowNet``) draws the control net: edges between control points (``SoIndexedLineSet``),
control points as markers and T-junctions as larger purple markers (as in the seed's Fig. 15.10.b), all in
screen pixels; the T-junctions are drawn on top (``SoAnnotation``), so they show at any zoom and through
the surface. While the task panel edits the net, a Coin ``SoDragPointDragger`` sits on the chosen control
point: dragging it moves the point live (the feature only re-multiplies the Bézier nets, §15.7).
"""
from cagd_wb import compat
from cagd_wb.gui.viewproviders import ViewProviderBase

NET_RGB = (0.96, 0.47, 0.0)      # orange net
POINT_RGB = (0.8, 0.0, 0.0)      # red control points
TJUNCTION_RGB = (0.55, 0.0, 0.75)  # purple T-junctions
SURFACE_RGB = (0.62, 0.78, 0.93)


def _coin():
    from pivy import coin
    return coin


def _set_points(coords, pts):
    coords.point.setValues(0, len(pts), pts)
    coords.point.setNum(len(pts))


class ViewProviderTSpline(ViewProviderBase):
    PANEL = "cagd_wb.gui.tspline_panels:TSplinePanel"

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.ShapeColor = SURFACE_RGB
        vobj.Transparency = 25  # the net behind the surface stays readable

    def add_properties(self, vobj):
        if "ShowNet" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowNet", "CAGD", "draw the T-mesh control net")
            vobj.ShowNet = True
        if "ControlPointSize" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyIntegerConstraint", "ControlPointSize", "CAGD",
                             "marker size of the control points in screen pixels")
            vobj.ControlPointSize = (7, 5, 15, 2)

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
        color = coin.SoBaseColor()
        color.rgb = NET_RGB
        self.lines = coin.SoIndexedLineSet()
        pcolor = coin.SoBaseColor()
        pcolor.rgb = POINT_RGB
        self.markers = coin.SoMarkerSet()
        self.markers.markerIndex = compat.marker_index("CIRCLE_FILLED", vobj.ControlPointSize)
        self.tj_sep = coin.SoAnnotation()  # drawn after the surface without depth test: always visible
        self.tj_coords = coin.SoCoordinate3()
        tcolor = coin.SoBaseColor()
        tcolor.rgb = TJUNCTION_RGB
        self.tj_markers = coin.SoMarkerSet()
        self.tj_markers.markerIndex = compat.marker_index("DIAMOND_FILLED", 15)
        for node in (self.tj_coords, tcolor, self.tj_markers):
            self.tj_sep.addChild(node)
        for node in (pick, self.coords, style, color, self.lines, pcolor, self.markers, self.tj_sep):
            sep.addChild(node)
        self.switch.addChild(sep)
        vobj.RootNode.addChild(self.switch)
        self.dragger_sep = None
        self.dragger = None
        self.refresh()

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

    def refresh(self):
        if not hasattr(self, "coords"):
            return
        pts, edges, tj = self.net()
        _set_points(self.coords, pts)
        idx = []
        for a, b in edges:
            if 0 <= a < len(pts) and 0 <= b < len(pts):
                idx += [a, b, -1]
        self.lines.coordIndex.setValues(0, len(idx), idx)
        self.lines.coordIndex.setNum(len(idx))
        self.markers.numPoints = len(pts)
        tpts = [pts[k] for k in tj if k < len(pts)]
        _set_points(self.tj_coords, tpts)
        self.tj_markers.numPoints = len(tpts)
        self.tjunction_count = len(tpts)
        self.update_switch()

    def update_switch(self):
        vobj = self.ViewObject
        shown = bool(vobj.Visibility and getattr(vobj, "ShowNet", True))
        self.switch.whichChild = 0 if shown else -1

    def updateData(self, obj, prop):
        if prop in ("Points", "Edges", "Shape"):
            self.refresh()
            self.follow_dragger()

    def onChanged(self, vobj, prop):
        if not hasattr(self, "switch"):
            return
        if prop in ("Visibility", "ShowNet"):
            self.update_switch()
        elif prop == "ControlPointSize":
            self.markers.markerIndex = compat.marker_index("CIRCLE_FILLED", vobj.ControlPointSize)

    # --- dragging a control point -----------------------------------------------------------------
    def show_dragger(self, k, on_move):
        """Put a dragger on control point ``k``; ``on_move(k, (x, y, z))`` is called while it is dragged."""
        coin = _coin()
        self.hide_dragger()
        pts = self.net()[0]
        if not 0 <= k < len(pts):
            return None
        self.dragger_sep = coin.SoSeparator()
        self.dragger = coin.SoDragPointDragger()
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
        self.dragger_sep.addChild(self.dragger)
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
        from cagd_wb.features.tspline import export_json
        _, _, QtWidgets = compat.qt()
        path, _ = QtWidgets.QFileDialog.getSaveFileName(Gui.getMainWindow(), "Export T-mesh", obj.Label + ".json",
                                                        "cagd-tmesh (*.json)")
        if path:
            export_json(obj, path)

    def export_tsm_dialog(self, obj):
        import FreeCADGui as Gui
        from cagd_wb.features.tspline import export_tsm
        _, _, QtWidgets = compat.qt()
        path, _ = QtWidgets.QFileDialog.getSaveFileName(Gui.getMainWindow(), "Export T-Splines", obj.Label + ".tsm",
                                                        "T-Splines TS0200 (*.tsm)")
        if path:
            from cagd_wb.errors import CagdError
            from cagd_wb.features.base import message_of, report
            try:
                export_tsm(obj, path)
            except CagdError as exc:  # e.g. an unclamped mesh: a message, not a traceback
                report("error", f"{obj.Label}: {message_of(exc)}")

    def unsetEdit(self, vobj, mode=0):
        self.hide_dragger()
        return super().unsetEdit(vobj, mode)

"""View providers of the quad-map features (seed ch. 21).

- :class:`ViewProviderBirationalQuad`: the rational patch drawn by Part as usual, plus an overlay of the two
  pencils of isoparameter lines (s-lines blue, t-lines green), their thin extensions to the axis points, and
  the axis points A_s, A_t as markers (screen-pixel size); ``ShowPencils`` toggles it.
- :class:`ViewProviderMapPoints`: the default Part look, in the pencil colours.

Both open their task panel (``cagd_wb.gui.taskpanels.quadmap``) on double-click (``setEdit`` mode 0) and, through
``edit_new``, right after the command created them (``ViewProviderBase`` implements the three).
- :class:`ViewProviderWarpedImage`: the warped PNG drawn as a texture on the image rectangle (mode "Image").
"""
from cagd_wb import compat
from cagd_wb.gui.viewproviders import ViewProviderBase

S_RGB = (0.10, 0.30, 0.85)      # s-pencil: blue
T_RGB = (0.10, 0.55, 0.05)      # t-pencil: green
AXIS_RGB = (0.85, 0.0, 0.0)     # axis points: red
EXT_RGB = (0.55, 0.55, 0.55)    # extensions to the axis points: grey


def _coin():
    from pivy import coin
    return coin


def _set_points(coords, pts):
    coords.point.setValues(0, len(pts), pts)
    coords.point.setNum(len(pts))


class ViewProviderBirationalQuad(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.quadmap:QuadPanel"
    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.ShapeColor = (0.93, 0.86, 0.62)
        vobj.Transparency = 30

    def add_properties(self, vobj):
        if "ShowPencils" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowPencils", "CAGD",
                             "draw the pencils of isoparameter lines and the axis points")
            vobj.ShowPencils = True
        if "ShowExtensions" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowExtensions", "CAGD",
                             "extend the isoparameter lines to their axis points")
            vobj.ShowExtensions = True

    def attach(self, vobj):
        super().attach(vobj)
        coin = _coin()
        self.switch = coin.SoSwitch()
        root = coin.SoSeparator()
        pick = coin.SoPickStyle()
        pick.style = coin.SoPickStyle.UNPICKABLE
        root.addChild(pick)
        self.families = []
        for rgb in (S_RGB, T_RGB):
            sep = coin.SoSeparator()
            coords, style, color = coin.SoCoordinate3(), coin.SoDrawStyle(), coin.SoBaseColor()
            style.lineWidth = 2.0
            color.rgb = rgb
            lines = coin.SoIndexedLineSet()
            ext_sep = coin.SoSeparator()
            ext_style, ext_color = coin.SoDrawStyle(), coin.SoBaseColor()
            ext_style.lineWidth = 1.0
            ext_style.linePattern = 0x0F0F
            ext_color.rgb = EXT_RGB
            ext_lines = coin.SoIndexedLineSet()
            for node in (ext_style, ext_color, ext_lines):
                ext_sep.addChild(node)
            for node in (coords, style, color, lines, ext_sep):
                sep.addChild(node)
            root.addChild(sep)
            self.families.append((coords, lines, ext_lines))
        axis_sep = coin.SoSeparator()
        self.axis_coords, axis_color = coin.SoCoordinate3(), coin.SoBaseColor()
        axis_color.rgb = AXIS_RGB
        self.axis_markers = coin.SoMarkerSet()
        self.axis_markers.markerIndex = compat.marker_index("CIRCLE_FILLED", 11)
        for node in (self.axis_coords, axis_color, self.axis_markers):
            axis_sep.addChild(node)
        root.addChild(axis_sep)
        self.switch.addChild(root)
        vobj.RootNode.addChild(self.switch)
        self.refresh()

    def refresh(self):
        if not hasattr(self, "switch"):
            return
        obj = self.Object
        count = max(2, int(getattr(obj, "Isolines", 2)))
        ext_on = bool(getattr(self.ViewObject, "ShowExtensions", True))
        for (coords, lines, ext_lines), prop in zip(self.families, ("PencilS", "PencilT")):
            pts = [(v.x, v.y, v.z) for v in getattr(obj, prop, [])]
            _set_points(coords, pts)
            iso = min(count, len(pts) // 2)
            idx = [i for k in range(iso) for i in (2 * k, 2 * k + 1, -1)]
            lines.coordIndex.setValues(0, len(idx), idx)
            lines.coordIndex.setNum(len(idx))
            ext = [i for k in range(iso, len(pts) // 2) for i in (2 * k, 2 * k + 1, -1)] if ext_on else []
            ext_lines.coordIndex.setValues(0, len(ext), ext)
            ext_lines.coordIndex.setNum(len(ext))
        finite = list(getattr(obj, "AxisFinite", []) or [])
        axes = [(v.x, v.y, v.z) for v, ok in zip((obj.AxisS, obj.AxisT), finite) if ok]
        _set_points(self.axis_coords, axes)
        self.axis_markers.numPoints = len(axes)
        self.switch.whichChild = 0 if (self.ViewObject.Visibility and self.ViewObject.ShowPencils) else -1

    def updateData(self, obj, prop):
        if prop in ("PencilS", "PencilT", "AxisFinite", "Shape"):
            self.refresh()

    def onChanged(self, vobj, prop):
        if prop in ("Visibility", "ShowPencils", "ShowExtensions"):
            self.refresh()


class ViewProviderMapPoints(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.quadmap:MapPointsPanel"
    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.LineColor = T_RGB
        vobj.PointColor = AXIS_RGB
        vobj.PointSize = 6.0
        vobj.LineWidth = 2.0


class ViewProviderWarpedImage(ViewProviderBase):
    MODE = "Image"

    def attach(self, vobj):
        super().attach(vobj)
        coin = _coin()
        root = coin.SoSeparator()
        hints = coin.SoShapeHints()
        hints.vertexOrdering = coin.SoShapeHints.COUNTERCLOCKWISE
        self.texture = coin.SoTexture2()
        self.texture.model = coin.SoTexture2.REPLACE
        self.coords = coin.SoCoordinate3()
        tc = coin.SoTextureCoordinate2()
        tc.point.setValues(0, 4, [(0, 0), (1, 0), (1, 1), (0, 1)])
        binding = coin.SoTextureCoordinateBinding()
        binding.value = coin.SoTextureCoordinateBinding.PER_VERTEX
        face = coin.SoFaceSet()
        face.numVertices.setValue(4)
        for node in (hints, self.texture, self.coords, tc, binding, face):
            root.addChild(node)
        vobj.addDisplayMode(root, self.MODE)
        self.refresh()

    def getDisplayModes(self, vobj):
        return [self.MODE]

    def getDefaultDisplayMode(self):
        return self.MODE

    def setDisplayMode(self, mode):
        return mode

    def refresh(self):
        if not hasattr(self, "coords"):
            return
        shape = getattr(self.Object, "Shape", None)
        if shape is None or shape.isNull() or not shape.Faces:
            return
        verts = [v.Point for v in shape.Faces[0].OuterWire.OrderedVertexes]
        _set_points(self.coords, [(v.x, v.y, v.z) for v in verts[:4]])
        path = getattr(self.Object, "OutputFile", "")
        if path:
            self.texture.filename = ""  # force a reload of a rewritten file
            self.texture.filename = path

    def updateData(self, obj, prop):
        if prop in ("Shape", "OutputFile"):
            self.refresh()

"""View providers of the quad-map features (seed ch. 21).

- :class:`ViewProviderBirationalQuad`: the rational patch drawn by Part as usual, plus an overlay of the two
  pencils of isoparameter lines (s-lines blue, t-lines green), their thin extensions to the axis points, and
  the axis points A_s, A_t as markers (screen-pixel size); ``ShowPencils`` toggles it.
- :class:`ViewProviderMapPoints`: the default Part look, in the pencil colours.

Both open their task panel (``cagd_wb.gui.taskpanels.quadmap``) on double-click (``setEdit`` mode 0) and, through
``edit_new``, right after the command created them (``ViewProviderBase`` implements the three).
- :class:`ViewProviderWarpedImage`: the warped PNG drawn as a texture on the image rectangle (mode "Image").
"""
from cagd_wb.gui import coin
from cagd_wb.gui.coin import DASHED
from cagd_wb.gui.viewproviders.base import ViewProviderBase, ViewProviderDisplayMode, toggle

S_RGB = (0.10, 0.30, 0.85)      # s-pencil: blue
T_RGB = (0.10, 0.55, 0.05)      # t-pencil: green
AXIS_RGB = (0.85, 0.0, 0.0)     # axis points: red
EXT_RGB = (0.55, 0.55, 0.55)    # extensions to the axis points: grey


class ViewProviderBirationalQuad(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.quadmap:QuadPanel"
    VIEW_PROPERTIES = [toggle("ShowPencils", "draw the pencils of isoparameter lines and the axis points"),
                       toggle("ShowExtensions", "extend the isoparameter lines to their axis points")]
    REFRESH_ON = ("PencilS", "PencilT", "AxisFinite", "Shape")
    DEFAULTS = {"ShapeColor": (0.93, 0.86, 0.62), "Transparency": 30}

    def build(self, vobj):
        self.families = []
        groups = []
        for rgb in (S_RGB, T_RGB):
            lines = coin.Lines(rgb, 2.0)
            ext = coin.Lines(EXT_RGB, 1.0, DASHED, coords=lines.coords)
            groups.append(coin.group(*lines.nodes, coin.group(*ext.nodes)))
            self.families.append((lines.coords, lines.lines, ext.lines))
        self.axes = coin.Markers(AXIS_RGB, "CIRCLE_FILLED", 11)
        self.axis_coords, self.axis_markers = self.axes.coords, self.axes.markers
        self.switch = coin.overlay(vobj, *groups, coin.group(*self.axes.nodes))

    def draw(self):
        obj = self.Object
        count = max(2, int(getattr(obj, "Isolines", 2)))
        ext_on = bool(getattr(self.ViewObject, "ShowExtensions", True))
        for (coords, lines, ext_lines), prop in zip(self.families, ("PencilS", "PencilT")):
            pts = coin.xyz(getattr(obj, prop, []))
            coin.set_points(coords, pts)
            iso = min(count, len(pts) // 2)
            coin.set_index(lines, coin.pairs_index(iso))
            coin.set_index(ext_lines, coin.pairs_index(len(pts) // 2 - iso, first=iso) if ext_on else [])
        finite = list(getattr(obj, "AxisFinite", []) or [])
        self.axes.set([(v.x, v.y, v.z) for v, ok in zip((obj.AxisS, obj.AxisT), finite) if ok])
        coin.show(self.switch, self.shown("ShowPencils"))


class ViewProviderMapPoints(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.quadmap:MapPointsPanel"
    DEFAULTS = {"LineColor": T_RGB, "PointColor": AXIS_RGB, "PointSize": 6.0, "LineWidth": 2.0}


class ViewProviderWarpedImage(ViewProviderDisplayMode):
    MODE = "Image"
    REFRESH_ON = ("Shape", "OutputFile")

    def build(self, vobj):
        c = coin.coin()
        hints = c.SoShapeHints()
        hints.vertexOrdering = c.SoShapeHints.COUNTERCLOCKWISE
        self.texture = c.SoTexture2()
        self.texture.model = c.SoTexture2.REPLACE
        self.coords = c.SoCoordinate3()
        tc = c.SoTextureCoordinate2()
        tc.point.setValues(0, 4, [(0, 0), (1, 0), (1, 1), (0, 1)])
        binding = c.SoTextureCoordinateBinding()
        binding.value = c.SoTextureCoordinateBinding.PER_VERTEX
        face = c.SoFaceSet()
        face.numVertices.setValue(4)
        self.add_mode(vobj, coin.group(hints, self.texture, self.coords, tc, binding, face))

    def draw(self):
        shape = getattr(self.Object, "Shape", None)
        if shape is None or shape.isNull() or not shape.Faces:
            return
        verts = [v.Point for v in shape.Faces[0].OuterWire.OrderedVertexes]
        coin.set_points(self.coords, coin.xyz(verts[:4]))
        path = getattr(self.Object, "OutputFile", "")
        if path:
            self.texture.filename = ""  # force a reload of a rewritten file
            self.texture.filename = path

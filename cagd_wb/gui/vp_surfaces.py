"""View providers of the surface tools (issue 18): analysis maps, the triangular net, Loop, Gordon, continuity.

- :class:`ViewProviderSurfaceAnalysis`: one ``SoIndexedFaceSet`` of the analysis mesh with per-vertex normals.
  Curvature modes colour it per vertex (one ``SoMaterial``, ``PER_VERTEX_INDEXED`` binding: Coin sends one
  array to OpenGL, so a 100k-triangle map rotates like any shaded shape) and draw a legend beside it: a colour
  bar with ``SoText2`` labels (the mode and the values at its ends). Zebra stripes and isophotes are a
  repeating 1-D texture (``SoTexture2``) indexed by the angle between the normal and the feature's
  ``Direction``: crisp bands whatever the mesh size. A ``SoPolygonOffset`` keeps the map in front of the
  analysed face where both are shown.
- :class:`ViewProviderTriangularNet`: the patch is drawn by Part; an overlay draws its triangular control
  net (lines parallel to the three edges) and the control points.
- :class:`ViewProviderLoop`, :class:`ViewProviderGordon`: icons and the usual Mesh/Part display.
- :class:`ViewProviderContinuity`: the common edge drawn thick in the colour of its order (C0 red, C1
  orange, C2 green, C3 and up blue) with an ``SoText2`` label ``C<n>`` at its middle.

Coin nodes are built in ``attach`` (which runs on restore) and refreshed in ``updateData``.
"""
import numpy as np

from cagd_wb.gui.viewproviders import ViewProviderBase, ViewProviderControlPolygon

ORDER_RGB = {-1: (0.5, 0.0, 0.0), 0: (0.85, 0.0, 0.0), 1: (0.95, 0.55, 0.0), 2: (0.1, 0.6, 0.1)}
HIGH_ORDER_RGB = (0.1, 0.3, 0.85)
TEXT_RGB = (0.05, 0.05, 0.05)
DEGENERATE_RGB = (0.6, 0.6, 0.6)

#: Colour scale from blue (low) through cyan, green and yellow to red (high).
SCALE = np.array([[0.0, 0.0, 0.9], [0.0, 0.75, 0.95], [0.1, 0.8, 0.1], [0.95, 0.9, 0.0], [0.9, 0.0, 0.0]])
TEXELS = 64


def _coin():
    from pivy import coin
    return coin


def colour_scale(values, lo, hi):
    """``(N, 3)`` RGB of ``values`` on the scale from ``lo`` to ``hi`` (clipped; NaN grey; lo == hi: middle)."""
    values = np.asarray(values, dtype=float)
    span = hi - lo
    x = np.full(values.shape, 0.5) if not span > 0 else np.clip((values - lo) / span, 0.0, 1.0)
    x = np.where(np.isfinite(values), x, 0.5)
    pos = x * (len(SCALE) - 1)
    i = np.minimum(pos.astype(int), len(SCALE) - 2)
    f = (pos - i)[:, None]
    rgb = SCALE[i] * (1 - f) + SCALE[i + 1] * f
    rgb[~np.isfinite(values)] = DEGENERATE_RGB
    return rgb


def stripe_image(kind):
    """``TEXELS`` grey levels of one period: half black, half white (zebra) or a thin dark line (isophotes)."""
    if kind == "Zebra":
        return [0] * (TEXELS // 2) + [255] * (TEXELS // 2)
    return [40] * 3 + [235] * (TEXELS - 6) + [40] * 3


class ViewProviderSurfaceAnalysis(ViewProviderBase):
    MODE = "Analysis"

    def attach(self, vobj):
        super().attach(vobj)
        coin = _coin()
        root = coin.SoSeparator()
        hints = coin.SoShapeHints()
        hints.vertexOrdering = coin.SoShapeHints.COUNTERCLOCKWISE
        hints.shapeType = coin.SoShapeHints.UNKNOWN_SHAPE_TYPE  # two-sided lighting
        offset = coin.SoPolygonOffset()
        offset.factor, offset.units = -1.0, -1.0
        self.coords = coin.SoCoordinate3()
        self.normals = coin.SoNormal()
        nbind = coin.SoNormalBinding()
        nbind.value = coin.SoNormalBinding.PER_VERTEX_INDEXED
        self.material = coin.SoMaterial()
        self.mbind = coin.SoMaterialBinding()
        self.texture_switch = coin.SoSwitch()
        tex_group = coin.SoGroup()
        self.texture = coin.SoTexture2()
        self.texture.wrapS = coin.SoTexture2.REPEAT
        self.texture.wrapT = coin.SoTexture2.REPEAT
        self.texture.model = coin.SoTexture2.MODULATE
        self.texcoords = coin.SoTextureCoordinate2()
        tbind = coin.SoTextureCoordinateBinding()
        tbind.value = coin.SoTextureCoordinateBinding.PER_VERTEX_INDEXED
        for node in (self.texture, self.texcoords, tbind):
            tex_group.addChild(node)
        self.texture_switch.addChild(tex_group)
        self.faces = coin.SoIndexedFaceSet()
        for node in (hints, offset, self.coords, self.normals, nbind, self.material, self.mbind,
                     self.texture_switch, self.faces):
            root.addChild(node)
        self.legend_switch = coin.SoSwitch()
        self.legend = coin.SoSeparator()
        self.legend_switch.addChild(self.legend)
        root.addChild(self.legend_switch)
        vobj.addDisplayMode(root, self.MODE)
        self.refresh()

    def getDisplayModes(self, vobj):
        return [self.MODE]

    def getDefaultDisplayMode(self):
        return self.MODE

    def setDisplayMode(self, mode):
        return mode

    def mesh(self):
        proxy = getattr(self.Object, "Proxy", None)
        return proxy.analysis(self.Object) if proxy is not None else None

    def refresh(self):
        if not hasattr(self, "faces"):
            return
        from cagd_wb.features import surface_analysis as fa
        obj = self.Object
        mesh = self.mesh()
        if mesh is None or not len(mesh["triangles"]):
            self.faces.coordIndex.setNum(0)
            self.legend_switch.whichChild = -1
            return
        v = mesh["vertices"].astype(np.float32)
        n = mesh["normals"].astype(np.float32)
        self.coords.point.setNum(len(v))
        self.coords.point.setValues(0, len(v), v)
        self.normals.vector.setNum(len(n))
        self.normals.vector.setValues(0, len(n), n)
        idx = np.hstack([mesh["triangles"], -np.ones((len(mesh["triangles"]), 1), dtype=np.int64)])
        idx = idx.astype(np.int32).ravel()
        self.faces.coordIndex.setNum(len(idx))
        self.faces.coordIndex.setValues(0, len(idx), idx)
        coin = _coin()
        if obj.Mode in fa.CURVATURE_MODES:
            values = fa.curvature_values(mesh, obj.Mode)
            rgb = colour_scale(values, obj.RangeMin, obj.RangeMax).astype(np.float32)
            self.material.diffuseColor.setNum(len(rgb))
            self.material.diffuseColor.setValues(0, len(rgb), rgb)
            self.material.ambientColor.setValue(0.2, 0.2, 0.2)
            self.material.specularColor.setValue(0.0, 0.0, 0.0)
            self.mbind.value = coin.SoMaterialBinding.PER_VERTEX_INDEXED
            self.texture_switch.whichChild = -1
            self.build_legend(mesh, obj)
            self.legend_switch.whichChild = 0
        else:
            self.material.diffuseColor.setNum(1)
            self.material.diffuseColor.setValue(1.0, 1.0, 1.0)
            self.mbind.value = coin.SoMaterialBinding.OVERALL
            d = obj.Proxy.direction(obj) if np.linalg.norm([obj.Direction.x, obj.Direction.y,
                                                              obj.Direction.z]) > 0 else np.array([0, 0, 1.0])
            angle = np.degrees(np.arccos(np.clip(mesh["normals"] @ d, -1.0, 1.0)))
            period = 2 * obj.StripeWidth if obj.Mode == "Zebra" else obj.IsophoteStep
            s = (angle / max(period, 1e-9)).astype(np.float32)
            st = np.stack([s, np.zeros_like(s)], axis=1)
            self.texcoords.point.setNum(len(st))
            self.texcoords.point.setValues(0, len(st), st)
            image = stripe_image(obj.Mode)
            self.texture.image.setValue(coin.SbVec2s(TEXELS, 1), 1, bytes(image))
            self.texture_switch.whichChild = 0
            self.legend_switch.whichChild = -1

    def build_legend(self, mesh, obj):
        """A vertical colour bar right of the mesh's box, labelled with the mode and the range's ends."""
        coin = _coin()
        self.legend.removeAllChildren()
        v = mesh["vertices"]
        lo_pt, hi_pt = v.min(axis=0), v.max(axis=0)
        size = float(np.linalg.norm(hi_pt - lo_pt)) or 1.0
        x0 = hi_pt[0] + 0.08 * size
        width = 0.04 * size
        y0, y1 = lo_pt[1], hi_pt[1] if hi_pt[1] > lo_pt[1] else lo_pt[1] + 0.5 * size
        z = hi_pt[2]
        steps = 16
        ys = np.linspace(y0, y1, steps + 1)
        pts = [(x, float(y), z) for y in ys for x in (x0, x0 + width)]
        vals = np.linspace(0.0, 1.0, steps + 1)
        rgb = colour_scale(np.repeat(vals, 2), 0.0, 1.0)
        light = coin.SoLightModel()
        light.model = coin.SoLightModel.BASE_COLOR
        coords = coin.SoCoordinate3()
        coords.point.setValues(0, len(pts), pts)
        mat = coin.SoMaterial()
        mat.diffuseColor.setValues(0, len(rgb), rgb.astype(np.float32))
        bind = coin.SoMaterialBinding()
        bind.value = coin.SoMaterialBinding.PER_VERTEX
        strip = coin.SoQuadMesh()
        strip.verticesPerColumn = steps + 1
        strip.verticesPerRow = 2
        for node in (light, coords, mat, bind, strip):
            self.legend.addChild(node)
        labels = [(y1, f"{obj.Mode}: max {obj.RangeMax:.4g}"), (y0, f"min {obj.RangeMin:.4g}")]
        for y, text in labels:
            sep = coin.SoSeparator()
            colour = coin.SoBaseColor()
            colour.rgb = TEXT_RGB
            where = coin.SoTranslation()
            where.translation = (x0 + 1.5 * width, float(y), z)
            label = coin.SoText2()
            label.string = text
            for node in (colour, where, label):
                sep.addChild(node)
            self.legend.addChild(sep)

    def updateData(self, obj, prop):
        # ``Bound`` is the last result a recompute sets (every recompute sets it): one refresh a recompute,
        # not one per result property, each of which would resend the whole mesh to Coin.
        if prop == "Bound":
            self.refresh()


class ViewProviderTriangularNet(ViewProviderControlPolygon):
    """The control net of a triangular patch: points ``(i, j, k)`` joined to their neighbours along the edges."""

    PANEL = None

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.LineColor = (0.1, 0.1, 0.1)
        vobj.LineWidth = 1.0
        vobj.ShapeColor = (0.45, 0.65, 0.9)

    def refresh(self):
        if not hasattr(self, "coords"):
            return
        from cagd_wb.core.triangular import triangle_indices
        pts = self.control_points()
        self.coords.point.setValues(0, len(pts), pts)
        self.coords.point.setNum(len(pts))
        n = int(round((np.sqrt(8 * len(pts) + 1) - 3) / 2)) if pts else 0
        index = []
        if pts and (n + 1) * (n + 2) // 2 == len(pts):
            where = {tuple(t): k for k, t in enumerate(triangle_indices(n))}
            for (i, j, k), a in where.items():
                for di, dj, dk in ((1, 0, -1), (0, 1, -1), (1, -1, 0)):
                    b = where.get((i + di, j + dj, k + dk))
                    if b is not None:
                        index += [a, b, -1]
        self.lines.coordIndex.setValues(0, len(index), index)
        self.lines.coordIndex.setNum(len(index))
        self.markers.numPoints = len(pts)
        self.update_switch()


class ViewProviderLoop(ViewProviderBase):
    """A Loop subdivision: FreeCAD's mesh display; the source mesh is hidden by the command."""


class ViewProviderGordon(ViewProviderBase):
    """A Gordon surface: Part's display, in a colour that differs from the curves'."""

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.ShapeColor = (0.55, 0.75, 0.95)
        vobj.LineColor = (0.1, 0.1, 0.3)


class ViewProviderIsocurves(ViewProviderBase):
    """Isocurves: Part's display of the edges, drawn thicker in a colour that reads over the face."""

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.LineColor = (0.1, 0.35, 0.8)
        vobj.LineWidth = 2.0


class ViewProviderContinuity(ViewProviderBase):
    """The common edge in the colour of its C^n order, with a ``C<n>`` label."""

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.LineWidth = 6.0
        vobj.PointSize = 1.0

    def attach(self, vobj):
        super().attach(vobj)
        coin = _coin()
        self.switch = coin.SoSwitch()
        sep = coin.SoSeparator()
        self.colour = coin.SoBaseColor()
        self.where = coin.SoTranslation()
        self.label = coin.SoText2()
        for node in (self.colour, self.where, self.label):
            sep.addChild(node)
        self.switch.addChild(sep)
        vobj.RootNode.addChild(self.switch)
        self.refresh()

    def order_colour(self):
        return ORDER_RGB.get(int(self.Object.Order), HIGH_ORDER_RGB)

    def refresh(self):
        if not hasattr(self, "switch"):
            return
        obj = self.Object
        shape = getattr(obj, "Shape", None)
        if shape is None or shape.isNull() or not shape.Edges:
            self.switch.whichChild = -1
            return
        edge = shape.Edges[0]
        mid = edge.valueAt(0.5 * (edge.FirstParameter + edge.LastParameter))
        rgb = self.order_colour()
        self.colour.rgb = TEXT_RGB
        self.where.translation = (mid.x, mid.y, mid.z)
        self.label.string = f"  C{int(obj.Order)}"
        self.switch.whichChild = 0
        vobj = self.ViewObject
        if tuple(round(c, 3) for c in vobj.LineColor[:3]) != tuple(round(c, 3) for c in rgb):
            vobj.LineColor = rgb

    def updateData(self, obj, prop):
        if prop in ("Order", "Shape"):
            self.refresh()


__all__ = ["ViewProviderSurfaceAnalysis", "ViewProviderTriangularNet", "ViewProviderLoop", "ViewProviderGordon",
           "ViewProviderContinuity", "colour_scale"]

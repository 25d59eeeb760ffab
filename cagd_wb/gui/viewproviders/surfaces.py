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

from cagd_wb.core.triangular import triangle_indices
from cagd_wb.features import surface_analysis as fa
from cagd_wb.gui import coin
from cagd_wb.gui.viewproviders.base import ViewProviderBase, ViewProviderDisplayMode
from cagd_wb.gui.viewproviders.curves import ViewProviderControlPolygon

ORDER_RGB = {-1: (0.5, 0.0, 0.0), 0: (0.85, 0.0, 0.0), 1: (0.95, 0.55, 0.0), 2: (0.1, 0.6, 0.1)}
HIGH_ORDER_RGB = (0.1, 0.3, 0.85)
TEXT_RGB = (0.05, 0.05, 0.05)
DEGENERATE_RGB = (0.6, 0.6, 0.6)

#: Colour scale from blue (low) through cyan, green and yellow to red (high).
SCALE = np.array([[0.0, 0.0, 0.9], [0.0, 0.75, 0.95], [0.1, 0.8, 0.1], [0.95, 0.9, 0.0], [0.9, 0.0, 0.0]])
TEXELS = 64
LEGEND_STEPS = 16


def colour_scale(values, lo, hi):
    """``(N, 3)`` RGB of ``values`` on the scale from ``lo`` to ``hi`` (clipped; NaN grey; lo == hi: middle)."""
    values = np.asarray(values, dtype=float)
    span = hi - lo
    x = np.full(values.shape, 0.5) if not span > 0 else np.clip((values - lo) / span, 0.0, 1.0)
    rgb = coin.ramp(SCALE, np.where(np.isfinite(values), x, 0.5))
    rgb[~np.isfinite(values)] = DEGENERATE_RGB
    return rgb


def stripe_image(kind):
    """``TEXELS`` grey levels of one period: half black, half white (zebra) or a thin dark line (isophotes)."""
    if kind == "Zebra":
        return [0] * (TEXELS // 2) + [255] * (TEXELS // 2)
    return [40] * 3 + [235] * (TEXELS - 6) + [40] * 3


def stripe_coordinates(mesh, direction, period):
    """``(N, 2)`` texture coordinates: the angle between each normal and ``direction``, in ``period`` units."""
    angle = np.degrees(np.arccos(np.clip(mesh["normals"] @ direction, -1.0, 1.0)))
    s = (angle / max(period, 1e-9)).astype(np.float32)
    return np.stack([s, np.zeros_like(s)], axis=1)


def legend_geometry(vertices):
    """``(x0, width, y0, y1, z)`` of the colour bar right of the box of ``vertices``."""
    lo_pt, hi_pt = vertices.min(axis=0), vertices.max(axis=0)
    size = float(np.linalg.norm(hi_pt - lo_pt)) or 1.0
    y1 = hi_pt[1] if hi_pt[1] > lo_pt[1] else lo_pt[1] + 0.5 * size
    return hi_pt[0] + 0.08 * size, 0.04 * size, lo_pt[1], y1, hi_pt[2]


class ViewProviderSurfaceAnalysis(ViewProviderDisplayMode):
    MODE = "Analysis"
    # ``Bound`` is the last result a recompute sets (every recompute sets it): one refresh a recompute,
    # not one per result property, each of which would resend the whole mesh to Coin.
    REFRESH_ON = ("Bound",)

    def build(self, vobj):
        c = coin.coin()
        hints = c.SoShapeHints()
        hints.vertexOrdering = c.SoShapeHints.COUNTERCLOCKWISE
        hints.shapeType = c.SoShapeHints.UNKNOWN_SHAPE_TYPE  # two-sided lighting
        offset = c.SoPolygonOffset()
        offset.factor, offset.units = -1.0, -1.0
        self.coords = c.SoCoordinate3()
        self.normals = c.SoNormal()
        nbind = c.SoNormalBinding()
        nbind.value = c.SoNormalBinding.PER_VERTEX_INDEXED
        self.material = c.SoMaterial()
        self.mbind = c.SoMaterialBinding()
        self.texture = c.SoTexture2()
        self.texture.wrapS = c.SoTexture2.REPEAT
        self.texture.wrapT = c.SoTexture2.REPEAT
        self.texture.model = c.SoTexture2.MODULATE
        self.texcoords = c.SoTextureCoordinate2()
        tbind = c.SoTextureCoordinateBinding()
        tbind.value = c.SoTextureCoordinateBinding.PER_VERTEX_INDEXED
        self.texture_switch = coin.group(coin.group(self.texture, self.texcoords, tbind, kind="SoGroup"),
                                         kind="SoSwitch")
        self.faces = c.SoIndexedFaceSet()
        self.legend = c.SoSeparator()
        self.legend_switch = coin.group(self.legend, kind="SoSwitch")
        self.add_mode(vobj, coin.group(hints, offset, self.coords, self.normals, nbind, self.material, self.mbind,
                                       self.texture_switch, self.faces, self.legend_switch))

    def mesh(self):
        proxy = getattr(self.Object, "Proxy", None)
        return proxy.analysis(self.Object) if proxy is not None else None

    def draw(self):
        obj = self.Object
        mesh = self.mesh()
        if mesh is None or not len(mesh["triangles"]):
            self.faces.coordIndex.setNum(0)
            coin.show(self.legend_switch, False)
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
        if obj.Mode in fa.CURVATURE_MODES:
            self.draw_colours(mesh, obj)
        else:
            self.draw_stripes(mesh, obj)

    def draw_colours(self, mesh, obj):
        """Curvature modes: one colour a vertex, and the legend."""
        c = coin.coin()
        values = fa.curvature_values(mesh, obj.Mode)
        rgb = colour_scale(values, obj.RangeMin, obj.RangeMax).astype(np.float32)
        self.material.diffuseColor.setNum(len(rgb))
        self.material.diffuseColor.setValues(0, len(rgb), rgb)
        self.material.ambientColor.setValue(0.2, 0.2, 0.2)
        self.material.specularColor.setValue(0.0, 0.0, 0.0)
        self.mbind.value = c.SoMaterialBinding.PER_VERTEX_INDEXED
        coin.show(self.texture_switch, False)
        self.build_legend(mesh, obj)
        coin.show(self.legend_switch, True)

    def draw_stripes(self, mesh, obj):
        """Zebra and isophotes: white material, the stripe texture indexed by the angle to ``Direction``."""
        c = coin.coin()
        self.material.diffuseColor.setNum(1)
        self.material.diffuseColor.setValue(1.0, 1.0, 1.0)
        self.mbind.value = c.SoMaterialBinding.OVERALL
        d = obj.Proxy.direction(obj) if np.linalg.norm([obj.Direction.x, obj.Direction.y,
                                                          obj.Direction.z]) > 0 else np.array([0, 0, 1.0])
        period = 2 * obj.StripeWidth if obj.Mode == "Zebra" else obj.IsophoteStep
        st = stripe_coordinates(mesh, d, period)
        self.texcoords.point.setNum(len(st))
        self.texcoords.point.setValues(0, len(st), st)
        self.texture.image.setValue(c.SbVec2s(TEXELS, 1), 1, bytes(stripe_image(obj.Mode)))
        coin.show(self.texture_switch, True)
        coin.show(self.legend_switch, False)

    def build_legend(self, mesh, obj):
        """A vertical colour bar right of the mesh's box, labelled with the mode and the range's ends."""
        c = coin.coin()
        self.legend.removeAllChildren()
        x0, width, y0, y1, z = legend_geometry(mesh["vertices"])
        ys = np.linspace(y0, y1, LEGEND_STEPS + 1)
        pts = [(x, float(y), z) for y in ys for x in (x0, x0 + width)]
        rgb = colour_scale(np.repeat(np.linspace(0.0, 1.0, LEGEND_STEPS + 1), 2), 0.0, 1.0)
        light = c.SoLightModel()
        light.model = c.SoLightModel.BASE_COLOR
        coords = c.SoCoordinate3()
        coin.set_points(coords, pts)
        mat = c.SoMaterial()
        mat.diffuseColor.setValues(0, len(rgb), rgb.astype(np.float32))
        bind = c.SoMaterialBinding()
        bind.value = c.SoMaterialBinding.PER_VERTEX
        strip = c.SoQuadMesh()
        strip.verticesPerColumn = LEGEND_STEPS + 1
        strip.verticesPerRow = 2
        for node in (light, coords, mat, bind, strip):
            self.legend.addChild(node)
        labels = [(y1, f"{obj.Mode}: max {obj.RangeMax:.4g}"), (y0, f"min {obj.RangeMin:.4g}")]
        for y, text in labels:
            self.legend.addChild(coin.Label(TEXT_RGB, (x0 + 1.5 * width, float(y), z), text).node)


def triangle_net_index(count):
    """Line-set indices of the triangular net of ``count`` points ``(i, j, k)``, ``i + j + k = n``: each
    point joined to its neighbours along the three edge directions (none when ``count`` is not triangular)."""
    n = int(round((np.sqrt(8 * count + 1) - 3) / 2)) if count else 0
    if not count or (n + 1) * (n + 2) // 2 != count:
        return []
    where = {tuple(t): k for k, t in enumerate(triangle_indices(n))}
    index = []
    for (i, j, k), a in where.items():
        for di, dj, dk in ((1, 0, -1), (0, 1, -1), (1, -1, 0)):
            b = where.get((i + di, j + dj, k + dk))
            if b is not None:
                index += [a, b, -1]
    return index


class ViewProviderTriangularNet(ViewProviderControlPolygon):
    """The control net of a triangular patch: points ``(i, j, k)`` joined to their neighbours along the edges."""

    PANEL = None
    DEFAULTS = {**ViewProviderControlPolygon.DEFAULTS, "LineColor": (0.1, 0.1, 0.1), "LineWidth": 1.0,
                "ShapeColor": (0.45, 0.65, 0.9)}

    def net_index(self, count):
        return triangle_net_index(count)


class ViewProviderLoop(ViewProviderBase):
    """A Loop subdivision: FreeCAD's mesh display; the source mesh is hidden by the command."""


class ViewProviderGordon(ViewProviderBase):
    """A Gordon surface: Part's display, in a colour that differs from the curves'."""

    DEFAULTS = {"ShapeColor": (0.55, 0.75, 0.95), "LineColor": (0.1, 0.1, 0.3)}


class ViewProviderIsocurves(ViewProviderBase):
    """Isocurves: Part's display of the edges, drawn thicker in a colour that reads over the face."""

    DEFAULTS = {"LineColor": (0.1, 0.35, 0.8), "LineWidth": 2.0}


class ViewProviderContinuity(ViewProviderBase):
    """The common edge in the colour of its C^n order, with a ``C<n>`` label."""

    REFRESH_ON = ("Order", "Shape")
    DEFAULTS = {"LineWidth": 6.0, "PointSize": 1.0}

    def build(self, vobj):
        self.text = coin.Label(TEXT_RGB)
        self.label = self.text.text
        self.switch = coin.group(self.text.node, kind="SoSwitch")
        vobj.RootNode.addChild(self.switch)

    def order_colour(self):
        return ORDER_RGB.get(int(self.Object.Order), HIGH_ORDER_RGB)

    def draw(self):
        obj = self.Object
        shape = getattr(obj, "Shape", None)
        if shape is None or shape.isNull() or not shape.Edges:
            coin.show(self.switch, False)
            return
        edge = shape.Edges[0]
        mid = edge.valueAt(0.5 * (edge.FirstParameter + edge.LastParameter))
        self.text.set((mid.x, mid.y, mid.z), f"  C{int(obj.Order)}")
        coin.show(self.switch, True)
        rgb = self.order_colour()
        vobj = self.ViewObject
        if tuple(round(c, 3) for c in vobj.LineColor[:3]) != tuple(round(c, 3) for c in rgb):
            vobj.LineColor = rgb


__all__ = ["ViewProviderSurfaceAnalysis", "ViewProviderTriangularNet", "ViewProviderLoop", "ViewProviderGordon",
           "ViewProviderContinuity", "colour_scale"]

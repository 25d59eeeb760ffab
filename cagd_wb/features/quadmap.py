"""Quad-map features (seed ch. 21): a birational quad, points mapped through it, a warped image.

- ``CAGD::BirationalQuad``: four corners (linked vertices in the order Q00, Q10, Q01, Q11, a linked quad face,
  or stored ``Corners``) in any plane; three weights chosen, the fourth solved by (21.6). The shape is the
  rational 1x1 ``Part.BezierSurface`` face; the view provider draws the two pencils of isoparameter lines and
  the axis points (21.3).
- ``CAGD::QuadMapPoints``: selected vertices or the edges of a sketch mapped into the unit square by the
  rational linear inverse (21.8)-(21.11), drawn in a square beside the quad, and back (forward (21.2)).
- ``CAGD::WarpedImage``: a PNG texture warped onto a quad or a small C⁰ quad mesh (§21.5) by inverse mapping
  each output pixel; the warped PNG is drawn on the quad's bounding rectangle.

Geometry comes from :mod:`cagd_wb.core.quadmap`; every Part shape (the surface, polygons, vertices) from
:mod:`cagd_wb.occ.shapes`; PNG files are read and written by :mod:`cagd_wb.png`. Use the ``make_*`` functions
(what the GUI commands echo); the demo's texture is :func:`cagd_wb.samples.quadmap.checker_texture`.
"""
import os
import tempfile

import numpy as np

from cagd_wb.core import quadmap as qm
from cagd_wb.core.validate import MAX_BYTES, as_count, as_real, check_budget
from cagd_wb.errors import CagdError, GeometryError
from cagd_wb.features.base import Prop, ProxyBase, report
from cagd_wb.occ import shapes
from cagd_wb.png import read_png, write_png

VP_MODULE = "cagd_wb.gui.viewproviders.quadmap"
CORNER_CHOICES = ["auto", "Q00", "Q10", "Q01", "Q11"]

#: Hard limits of the count properties, enforced in ``execute`` (the task panels' spin boxes use the same).
MAX_ISOLINES = 500          # isoparameter lines per family (4 points each, and Coin nodes in the view)
MAX_SAMPLES = 10000         # samples per edge of QuadMapPoints
MAX_MAP_POINTS = 1_000_000  # all mapped points of one QuadMapPoints (edges x Samples), checked before sampling
MIN_RESOLUTION, MAX_RESOLUTION = 16, 2048  # pixels along the warped image's longer side (peak ~1.4 GB at 2048)


def renamed(exc, names):
    """The same error class with the kernel's argument name replaced by the property the user must fix:
    ``names`` maps a message prefix (``"corners"``) to a property (``"Corners"``)."""
    text = str(exc)
    for arg, prop in names.items():
        if text.startswith(arg + ":"):
            return type(exc)(prop + ":" + text[len(arg) + 1:])
    return exc


# --- planes: the quad may lie in any plane ---------------------------------------------------------
class PlaneFrame:
    """An orthonormal frame of the plane through ``points`` (3-D): ``to_local`` / ``to_world``.

    The normal is ``normal`` when given (a face's own plane), else the direction of least spread of the points
    (the last right singular vector of the centred points), which does not depend on the order of the points
    nor on the plane's orientation. Its sign is fixed (z > 0, else y > 0, else x > 0) so that a plane parallel
    to XY keeps world x and y as local coordinates. ``name`` is the property that the messages name."""

    def __init__(self, points, tol=1e-9, normal=None, name="Corners"):
        p = np.asarray(points, dtype=float)
        if p.ndim != 2 or p.shape[1] != 3 or len(p) < 3 or not np.all(np.isfinite(p)):
            raise GeometryError(f"{name}: needs at least 3 finite 3-D points, got {p.tolist()}")
        self.origin = p.mean(axis=0)
        d = p - self.origin
        size = float(np.max(np.ptp(p, axis=0)))
        if not size > 0:
            raise GeometryError(f"{name}: all points coincide at {p[0].tolist()}")
        if normal is None:
            _, sv, vt = np.linalg.svd(d / size)
            if sv[1] <= 1e-12 * sv[0]:
                raise GeometryError(f"{name}: the points are collinear; they span no plane")
            n = vt[2]
        else:
            n = np.asarray(normal, dtype=float)
        n = n / np.linalg.norm(n)
        for k in (2, 1, 0):  # a sign that does not depend on the points' order
            if abs(n[k]) > 1e-12:
                n = n if n[k] > 0 else -n
                break
        if abs(n[2]) >= 1 - 1e-15:
            n = np.array([0.0, 0.0, 1.0])
            e1 = np.array([1.0, 0.0, 0.0])
        else:
            e1 = np.cross([0.0, 0.0, 1.0], n)
            e1 /= np.linalg.norm(e1)
        self.normal, self.e1, self.e2 = n, e1, np.cross(n, e1)
        off = np.abs(d @ n)
        if off.max() > tol * size:
            k = int(np.argmax(off))
            corner = f"Q{qm.CORNERS[k]}" if len(p) == 4 else str(k)
            raise GeometryError(f"{name}: the corners are not in one plane: corner {corner} is {off.max():.3g} mm "
                                f"off their mean plane (tolerance {tol * size:.3g} mm)")
        self.z = 0.0

    def to_local(self, points):
        d = np.asarray(points, dtype=float).reshape(-1, 3) - self.origin
        return np.stack([d @ self.e1, d @ self.e2], axis=1)

    def to_world(self, points2):
        q = np.asarray(points2, dtype=float).reshape(-1, 2)
        return self.origin + q[:, :1] * self.e1 + q[:, 1:2] * self.e2


def face_corners(face, name="Source"):
    """The four corners of a quad face in the order Q00, Q10, Q01, Q11 (outer wire Q00 -> Q10 -> Q11 -> Q01)."""
    verts = [v.Point for v in face.OuterWire.OrderedVertexes]
    if len(verts) != 4:
        raise GeometryError(f"{name}: the face has {len(verts)} vertices; a quad face has 4")
    p = np.array([[v.x, v.y, v.z] for v in verts])
    return p[[0, 1, 3, 2]]


def face_normal(face, name="Source"):
    """The normal of a planar face's own plane (any orientation); refuses a curved face."""
    normal = shapes.plane_normal(face)
    if normal is None:
        raise GeometryError(f"{name}: the face is not planar ({type(face.Surface).__name__}); a quad map needs a "
                            "plane")
    return normal


# --- the birational quad ---------------------------------------------------------------------------
class BirationalQuadProxy(ProxyBase):
    TYPE = "CAGD::BirationalQuad"
    ICON = "CAGD_BirationalQuad"
    VIEW_PROVIDER = VP_MODULE + ":ViewProviderBirationalQuad"
    PROPERTIES = [
        Prop("App::PropertyLinkSubListGlobal", "Source", "Quad",
             "four vertices in the order Q00, Q10, Q01, Q11, or one quad face; empty: the stored Corners"),
        Prop("App::PropertyVectorList", "Corners", "Quad", "Q00, Q10, Q01, Q11 (follow Source when linked)"),
        Prop("App::PropertyEnumeration", "FreeCorner", "Weights",
             "the corner whose weight (21.6) solves; auto: a collinear middle corner, else the concave one, else Q01",
             "auto", choices=CORNER_CHOICES),
        Prop("App::PropertyFloatList", "ChosenWeights", "Weights",
             "w00, w10, w01, w11: the three not solved are used as given", [1.0, 1.0, 1.0, 1.0]),
        Prop("App::PropertyFloatList", "Weights", "Result", "w00, w10, w01, w11 satisfying (21.6)", None, 1),
        Prop("App::PropertyString", "Kind", "Result", "convex, concave, twisted or collinear3", "", 1),
        Prop("App::PropertyFloat", "Rho", "Result", "rho of (21.6)", 0.0, 1),
        Prop("App::PropertyVector", "AxisS", "Result", "axis point A_s of the s-pencil (21.3), if finite", None, 1),
        Prop("App::PropertyVector", "AxisT", "Result", "axis point A_t of the t-pencil (21.3), if finite", None, 1),
        Prop("App::PropertyBoolList", "AxisFinite", "Result", "whether A_s and A_t are finite points", None, 1),
        Prop("App::PropertyInteger", "Isolines", "Display", "isoparameter lines drawn per family", 9),
        Prop("App::PropertyVectorList", "PencilS", "Display", "segment end points of the s-pencil", None, 2),
        Prop("App::PropertyVectorList", "PencilT", "Display", "segment end points of the t-pencil", None, 2),
    ]

    def corners3(self, obj, with_normal=False):
        """``(4, 3)`` world corners from Source (vertices or a face) or the stored Corners; with
        ``with_normal``, also the face's own normal (None for vertices and stored corners)."""
        if obj.Source:
            try:
                pts, normal = self._source_corners(obj)
            except CagdError as exc:
                text = str(exc)
                raise type(exc)(text if text.startswith("Source:") else f"Source: {text}") from None
        else:
            pts, normal = shapes.points_of_vectors(obj.Corners), None
            if pts.shape != (4, 3):
                raise GeometryError(f"Corners: a quad needs 4 corners (Q00, Q10, Q01, Q11), got {len(pts)}")
            if not np.all(np.isfinite(pts)):
                raise GeometryError(f"Corners: corner {int(np.argwhere(~np.isfinite(pts))[0][0])} is not finite")
        return (pts, normal) if with_normal else pts

    def _source_corners(self, obj):
        """Corners (and a face's normal) of the linked Source, stored into Corners when they changed."""
        normal = None
        links = [(o, s) for o, subs in obj.Source for s in (subs or [""])]
        if len(links) == 1 and (links[0][1].startswith("Face") or not links[0][1]):
            o, s = links[0]
            if not s and (o is None or not getattr(o, "Shape", None) or not o.Shape.Faces):
                raise GeometryError("Source: link one quad face or four vertices (Q00, Q10, Q01, Q11)")
            face = shapes.sub_shape(o, s) if s else o.Shape.Faces[0]
            pts = face_corners(face)
            normal = face_normal(face)
        else:
            pts = shapes.linked_points(links)
            if pts.shape != (4, 3):
                raise GeometryError(f"Source: a quad needs 4 vertices (Q00, Q10, Q01, Q11), got {len(pts)}")
        stored = shapes.points_of_vectors(obj.Corners)
        if stored.shape != pts.shape or not np.array_equal(stored, pts):
            obj.Corners = shapes.vectors(pts)
        return pts, normal

    def frame(self, obj):
        """``(world corners (4, 3), PlaneFrame)``: a face's own plane, else the plane of the corners."""
        pts, normal = self.corners3(obj, with_normal=True)
        return pts, PlaneFrame(pts, normal=normal, name="Source" if obj.Source else "Corners")

    def chosen_weights(self, obj, free):
        """The three chosen weights (the solved one, index ``free``, is ignored): finite, named on error."""
        chosen = [float(x) for x in (list(obj.ChosenWeights) or [1.0] * 4)]
        if len(chosen) != 4:
            raise GeometryError(f"ChosenWeights: needs 4 values (w00, w10, w01, w11), got {len(chosen)}")
        for i, w in enumerate(chosen):
            if i != free and not np.isfinite(w):
                raise GeometryError(f"ChosenWeights: w{qm.CORNERS[i]} is {w}; weights must be finite")
        return chosen

    def quad(self, obj):
        """``(BirationalQuad in local plane coordinates, PlaneFrame)``."""
        pts, frame = self.frame(obj)
        local = frame.to_local(pts)
        where = "Source" if obj.Source else "Corners"
        try:
            free = qm.default_free_corner(local) if obj.FreeCorner == "auto" else qm.CORNERS.index(obj.FreeCorner[1:])
        except CagdError as exc:
            raise renamed(exc, {"corners": where}) from None
        chosen = self.chosen_weights(obj, free)
        try:
            return qm.BirationalQuad(local, chosen, solve=free), frame
        except CagdError as exc:
            raise renamed(exc, {"corners": where, "weights": "ChosenWeights", "solve": "FreeCorner"}) from None

    def build(self, obj):
        isolines = as_count(obj.Isolines, "Isolines", 2, MAX_ISOLINES)
        quad, frame = self.quad(obj)
        self._results(obj, quad, frame, isolines)
        pts = self.corners3(obj)
        if np.all(quad.weights > 0) or np.all(quad.weights < 0):
            # the plane's own poles: (Q00, Q01), (Q10, Q11) in OCC's (u, v) order
            return shapes.surface_face(quad.to_bezier_surface(), poles=pts[[0, 2, 1, 3]].reshape(2, 2, 3))
        report("warning", f"{obj.Label}: a {quad.kind} quad has weights {quad.weights.tolist()}, which a rational "
                          "Bézier patch cannot hold; the shape is its outline only")
        return shapes.polygon(pts[[0, 1, 3, 2, 0]])

    def _results(self, obj, quad, frame, isolines):
        w = [float(x) for x in quad.weights]
        if list(obj.Weights) != w:
            obj.Weights = w
        if obj.Kind != quad.kind:
            obj.Kind = quad.kind
        obj.Rho = float(quad.rho) if np.isfinite(quad.rho) else 0.0
        finite = []
        for name, a in zip(("AxisS", "AxisT"), quad.axis_points()):
            size = float(np.max(np.ptp(quad.corners, axis=0)))
            centre = quad.centre
            # finite when the axis point lies within 1e12 sizes of the quad (a[:2] - a[2] c is its offset)
            ok = abs(a[2]) * 1e12 * size > np.linalg.norm(a[:2] - a[2] * centre)
            finite.append(bool(ok))
            if ok:
                setattr(obj, name, shapes.vectors(frame.to_world(a[:2] / a[2]))[0])
        obj.AxisFinite = finite
        segs_s, segs_t = pencil_segments(quad, isolines)
        obj.PencilS = shapes.vectors(frame.to_world(segs_s))
        obj.PencilT = shapes.vectors(frame.to_world(segs_t))


def pencil_segments(quad, count):
    """End points ``(2k, 2)`` of ``count`` isoparameter lines of each family inside the square's image, then the
    extensions from each line's nearer end to its axis point (when finite): ``(s_pencil, t_pencil)``."""
    u = np.linspace(0.0, 1.0, as_count(count, "Isolines", 2, MAX_ISOLINES))
    a_s, a_t = quad.axis_points()
    out = []
    for axis, line in ((a_s, quad.s_isoline), (a_t, quad.t_isoline)):
        segs = []
        for x in u:
            segs.extend(line(x, 2))
        size = float(np.max(np.ptp(quad.corners, axis=0)))
        centre = quad.centre
        # the axis point within 50 sizes of the quad (a far axis would swamp the view); relative, no division
        if abs(axis[2]) * 50 * size > np.linalg.norm(axis[:2] - axis[2] * centre):
            ap = axis[:2] / axis[2]
            for x in u:
                a, b = line(x, 2)
                near = a if np.linalg.norm(a - ap) < np.linalg.norm(b - ap) else b
                segs.extend([near, ap])
        out.append(np.array(segs))
    return out[0], out[1]


def make_quad(doc, vertices=None, face=None, corners=None, weights=None, free="auto", name="BirationalQuad"):
    """A birational quad from linked ``vertices`` ``[(obj, "Vertex1"), ...]`` (Q00, Q10, Q01, Q11), a linked
    ``face`` ``(obj, "Face1")``, or stored ``corners`` (4 points, 2-D or 3-D)."""
    obj = BirationalQuadProxy.create(doc, name, label="Birational quad")
    if vertices:
        obj.Source = [(o, [s or "Vertex1"]) for o, s in vertices]
        obj.Corners = shapes.vectors(shapes.linked_points([(o, s or "Vertex1") for o, s in vertices]))
    elif face is not None:
        o, s = face if isinstance(face, (tuple, list)) else (face, "Face1")
        obj.Source = [(o, [s or "Face1"])]
    else:
        c = np.asarray(corners, dtype=float)
        if c.ndim == 2 and c.shape[1] == 2:
            c = np.hstack([c, np.zeros((len(c), 1))])
        obj.Corners = shapes.vectors(c)
    if weights is not None:
        obj.ChosenWeights = [float(w) for w in weights]
    obj.FreeCorner = free
    return obj


# --- mapping points into the unit square and back --------------------------------------------------
class QuadMapPointsProxy(ProxyBase):
    TYPE = "CAGD::QuadMapPoints"
    ICON = "CAGD_MapPoints"
    VIEW_PROVIDER = VP_MODULE + ":ViewProviderMapPoints"
    PROPERTIES = [
        Prop("App::PropertyLink", "Quad", "Map", "the CAGD birational quad"),
        Prop("App::PropertyLinkSubListGlobal", "Points", "Map",
             "vertices (or edges, sampled) mapped into the unit square"),
        Prop("App::PropertyLinkListGlobal", "Objects", "Map",
             "whole objects (a sketch) whose edges are sampled and mapped into the unit square"),
        Prop("App::PropertyInteger", "Samples", "Map", "samples per edge", 48),
        Prop("App::PropertyFloat", "SquareSize", "Display", "edge length of the drawn unit square (0: the quad's size)",
             0.0),
        Prop("App::PropertyVector", "SquareOrigin", "Display",
             "lower left corner of the drawn square in the quad's plane coordinates (None: beside the quad)"),
        Prop("App::PropertyBool", "SquarePlaced", "Display", "SquareOrigin was set", False, 2),
        Prop("App::PropertyVectorList", "Parameters", "Result", "(s, t, 0) of every mapped point", None, 1),
        Prop("App::PropertyFloat", "RoundTrip", "Result", "max |forward(inverse(P)) - P| (mm)", 0.0, 1),
        Prop("App::PropertyInteger", "Singular", "Result", "points on the singular line (no unique pre-image)", 0, 1),
    ]

    def groups(self, obj):
        """Point groups (world ``(n, 3)``) of the linked items: single vertices, or polylines along edges.
        ``Samples`` is checked against :data:`MAX_SAMPLES`, and edges x Samples against :data:`MAX_MAP_POINTS`
        before any edge is sampled."""
        n = as_count(obj.Samples, "Samples", 2, MAX_SAMPLES)
        items = [("Points", o, subs) for o, subs in obj.Points] + [("Objects", o, [""]) for o in obj.Objects]
        shapes_of = []
        for prop, o, subs in items:
            for s in (subs or [""]):
                if s.startswith("Vertex"):
                    shapes_of.append((prop, o, s, None))
                    continue
                try:
                    shape = shapes.sub_shape(o, s) if s else o.Shape
                except CagdError as exc:
                    raise type(exc)(f"{prop}: {exc}") from None
                shapes_of.append((prop, o, s, shape))
        n_edges = sum(len(shape.Edges) for *_, shape in shapes_of if shape is not None)
        check_budget(n_edges * n, MAX_MAP_POINTS, f"Samples: {n_edges} edges x {n} samples", unit="points")
        groups = []
        for prop, o, s, shape in shapes_of:
            if shape is None:
                try:
                    groups.append(("point", shapes.linked_points([(o, s)])))
                except CagdError as exc:
                    raise type(exc)(f"{prop}: {exc}") from None
                continue
            for e in shape.Edges:
                groups.append(("curve", np.array([[p.x, p.y, p.z] for p in e.discretize(n)])))
            if not shape.Edges:
                groups.extend(("point", np.array([[v.X, v.Y, v.Z]])) for v in shape.Vertexes)
        if not groups:
            raise GeometryError("Points, Objects: nothing to map; link vertices or edges in Points, a sketch in "
                                "Objects")
        return groups

    def square(self, obj, quad):
        """``(origin, side)`` of the drawn unit square, in the quad's plane coordinates, from SquareSize (0: the
        quad's size) and SquareOrigin (when SquarePlaced); nonsense values are refused by name."""
        size = float(np.max(np.ptp(quad.corners, axis=0)))
        side = as_real(obj.SquareSize, "SquareSize", lo=0.0, hi=1e6 * size)
        side = side or size
        if obj.SquarePlaced:
            origin = np.array([as_real(obj.SquareOrigin.x, "SquareOrigin.x"),
                               as_real(obj.SquareOrigin.y, "SquareOrigin.y")])
        else:
            origin = np.array([quad.corners[:, 0].max() + 0.25 * size, quad.corners[:, 1].min()])
        return origin, side

    def build(self, obj):
        quad, frame = _linked_quad(obj)
        origin, side = self.square(obj, quad)
        groups = self.groups(obj)
        params, edges, worst, singular = [], [], 0.0, 0
        square = origin + side * np.array([(0, 0), (1, 0), (1, 1), (0, 1), (0, 0)], float)
        edges.append(shapes.polygon(frame.to_world(square)))
        for kind, pts in groups:
            local = frame.to_local(pts)
            st, flag = quad.inverse(local, return_singular=True)
            singular += int(flag.sum())
            good = ~flag & np.all(np.isfinite(st), axis=1)
            back = quad.forward(*st[good].T)
            if good.any():
                worst = max(worst, float(np.max(np.abs(back - local[good]))))
            params.extend(np.hstack([st, np.zeros((len(st), 1))]))
            in_square = frame.to_world(origin + side * st[good])
            if kind == "curve" and good.sum() >= 2:
                edges.append(shapes.polygon(in_square))
                edges.append(shapes.polygon(frame.to_world(back)))
            else:
                edges.extend(shapes.vertices(in_square))
                edges.extend(shapes.vertices(frame.to_world(back)))
        obj.Parameters = shapes.vectors(np.nan_to_num(np.array(params), nan=0.0))
        obj.RoundTrip = worst
        obj.Singular = singular
        if singular:
            report("warning", f"{obj.Label}: {singular} point(s) lie on the singular line (§21.3) and have no "
                              "unique pre-image; they are left out")
        return shapes.compound(edges)


def _linked_quad(obj):
    """The birational quad that ``obj.Quad`` links, ``(BirationalQuad, PlaneFrame)``; named errors."""
    if obj.Quad is None or not isinstance(getattr(obj.Quad, "Proxy", None), BirationalQuadProxy):
        raise GeometryError("Quad: must link a CAGD birational quad")
    if obj.Quad is obj:
        raise GeometryError("Quad: links the object itself")
    try:
        return obj.Quad.Proxy.quad(obj.Quad)
    except CagdError as exc:
        raise type(exc)(f"Quad: {obj.Quad.Label}: {exc}") from None


def make_map_points(doc, quad, points, name="QuadMapPoints"):
    """Map ``points`` (``[(obj, "Vertex1"), (sketch, ""), ...]``) through the birational quad object ``quad``."""
    obj = QuadMapPointsProxy.create(doc, name, label="Quad-mapped points")
    obj.Quad = quad
    obj.Points = [(o, [s]) for o, s in points if s]
    obj.Objects = [o for o, s in points if not s]
    return obj


# --- image warping ---------------------------------------------------------------------------------
class WarpedImageProxy(ProxyBase):
    TYPE = "CAGD::WarpedImage"
    ICON = "CAGD_BirationalQuad"
    SCHEMA_VERSION = 2
    VIEW_PROVIDER = VP_MODULE + ":ViewProviderWarpedImage"
    PROPERTIES = [
        Prop("App::PropertyLink", "Quad", "Warp", "a CAGD birational quad (or leave empty and give a mesh)"),
        Prop("App::PropertyVectorList", "MeshVertices", "Warp", "vertices of a grid quad mesh (rows x cols quads)"),
        Prop("App::PropertyIntegerList", "MeshQuads", "Warp", "4 vertex indices per quad, Q00, Q10, Q01, Q11"),
        Prop("App::PropertyInteger", "MeshColumns", "Warp", "quads per row of the texture layout", 1),
        Prop("App::PropertyFileIncluded", "ImageFile", "Warp",
             "the PNG texture (8-bit RGB or RGBA), kept inside the document file"),
        Prop("App::PropertyInteger", "Resolution", "Warp", "pixels along the longer side of the warped image", 400),
        Prop("App::PropertyString", "OutputFile", "Result", "the warped PNG (written beside the texture)", "", 1),
        Prop("App::PropertyFloatList", "Rectangle", "Result", "xmin, ymin, xmax, ymax of the image (mm)", None, 1),
    ]

    def migrate_2(self, obj):
        """Schema 1 kept the texture as an outside path (App::PropertyFile): include the file itself."""
        if obj.getTypeIdOfProperty("ImageFile") != "App::PropertyFileIncluded":
            path = obj.ImageFile
            obj.removeProperty("ImageFile")
            p = next(p for p in self.PROPERTIES if p.name == "ImageFile")
            obj.addProperty(p.type, p.name, p.group, p.tooltip)
            if path and os.path.exists(path):
                obj.ImageFile = path

    def raster(self, obj, corners):
        """``(bbox, (H, W))`` of the warped image: Resolution pixels along the longer side, checked against
        :data:`MAX_RESOLUTION` and the warp's memory estimate (:func:`cagd_wb.core.quadmap.warp_bytes`)
        before anything is allocated."""
        res = as_count(obj.Resolution, "Resolution", MIN_RESOLUTION, MAX_RESOLUTION)
        lo, hi = corners.min(axis=0), corners.max(axis=0)
        ext = hi - lo
        shape = (max(2, int(round(res * ext[1] / ext.max()))), max(2, int(round(res * ext[0] / ext.max()))))
        check_budget(qm.warp_bytes(shape, 4), MAX_BYTES, f"Resolution: a warp of {shape[0]} x {shape[1]} pixels")
        return (lo[0], lo[1], hi[0], hi[1]), shape

    def mesh(self, obj):
        """``(QuadMesh on plane coordinates, PlaneFrame, uv)`` from MeshVertices, MeshQuads and MeshColumns."""
        verts = shapes.points_of_vectors(obj.MeshVertices)
        if len(verts) < 4:
            raise GeometryError("MeshVertices: give a Quad, or at least 4 MeshVertices and MeshQuads")
        frame = PlaneFrame(verts, name="MeshVertices")
        local = frame.to_local(verts)
        if len(obj.MeshQuads) == 0 or len(obj.MeshQuads) % 4:
            raise GeometryError(f"MeshQuads: needs 4 vertex indices a quad, got {len(obj.MeshQuads)} indices")
        quads = np.array(obj.MeshQuads, dtype=np.int64).reshape(-1, 4)
        try:
            mesh = qm.QuadMesh(local, quads)
        except CagdError as exc:
            raise renamed(exc, {"vertices": "MeshVertices", "quads": "MeshQuads"}) from None
        cols = as_count(obj.MeshColumns, "MeshColumns", 1, len(quads))
        rows = -(-len(quads) // cols)
        uv = np.array([[[(k // rows) / cols, (k % rows) / rows], [(k // rows + 1) / cols, (k % rows + 1) / rows]]
                       for k in range(len(quads))])
        return mesh, frame, uv

    def build(self, obj):
        if not obj.ImageFile or not os.path.exists(obj.ImageFile):
            raise GeometryError(f"ImageFile: {obj.ImageFile!r} does not exist")
        if obj.Quad is not None:
            quad, frame = _linked_quad(obj)
            corners = quad.corners
            bbox, shape = self.raster(obj, corners)
            tex = read_png(obj.ImageFile)
            img = qm.warp_image(quad, tex, bbox, shape)
        else:
            mesh, frame, uv = self.mesh(obj)
            corners = mesh.vertices
            bbox, shape = self.raster(obj, corners)
            tex = read_png(obj.ImageFile)
            img = qm.warp_image_mesh(mesh, tex, bbox, shape, uv)
        lo, hi = corners.min(axis=0), corners.max(axis=0)
        if img.shape[2] == 3:
            alpha = (img.sum(axis=2) > 0) * 255.0
            img = np.concatenate([img, alpha[..., None]], axis=2)
        out = os.path.join(_output_folder(obj), f"{obj.Name}_warped.png")
        write_png(out, np.clip(np.round(img), 0, 255).astype(np.uint8))
        if obj.OutputFile != out:
            obj.OutputFile = out
        obj.Rectangle = [float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])]
        rect = frame.to_world(np.array([(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]), (lo[0], hi[1]),
                                        (lo[0], lo[1])]))
        return shapes.polygon_face(rect)


def _output_folder(obj):
    folder = os.path.dirname(obj.Document.FileName) if obj.Document.FileName else ""
    if not folder or not os.access(folder, os.W_OK):
        folder = os.path.join(tempfile.gettempdir(), "cagd_wb_images")
    os.makedirs(folder, exist_ok=True)
    return folder


def make_warped_image(doc, image_file, quad=None, mesh=None, resolution=400, name="WarpedImage"):
    """Warp ``image_file`` onto the birational quad object ``quad``, or onto ``mesh = (vertices, quads,
    columns)`` (a grid of quads whose texture rectangles are laid out in ``columns`` columns)."""
    obj = WarpedImageProxy.create(doc, name, label="Warped image")
    obj.ImageFile = image_file
    obj.Resolution = int(resolution)
    if quad is not None:
        obj.Quad = quad
    else:
        v, f, cols = mesh
        v = np.asarray(v, dtype=float)
        if v.shape[1] == 2:
            v = np.hstack([v, np.zeros((len(v), 1))])
        obj.MeshVertices = shapes.vectors(v)
        obj.MeshQuads = [int(i) for i in np.asarray(f).ravel()]
        obj.MeshColumns = int(cols)
    return obj

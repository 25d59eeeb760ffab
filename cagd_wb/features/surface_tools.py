"""Surface tools of issue 18 (items 4-7) as FreeCAD objects.

- ``CAGD::TriangularPatch`` (seed 002, §15.9.2): a triangular Bézier patch whose control points follow
  linked vertices (``Vertices``, in the order ``[(i, j, n-i-j) for i in range(n+1) for j in range(n+1-i)]``)
  or are stored (``Points``); optional ``Weights``. Its shape is the exact degenerate tensor-product form
  (``TriangularBezier.to_tensor``) as a ``Part.BezierSurface`` face; the view provider draws the control net.
- ``CAGD::LoopSubdivision`` (seed 002): a ``Mesh::FeaturePython`` holding ``Levels`` Loop steps of the
  linked ``Source`` mesh (``Beta`` rule; ``Limit`` pushes the vertices to their exact limit positions). A
  non-manifold source (an edge of more than two triangles) is refused in one line naming the edge.
- ``CAGD::Gordon``: the B-spline surface through a network of linked ``Curves`` (edges or whole sketches,
  in any order and direction: :func:`cagd_wb.core.network.sort_network` finds the two families);
  ``UsedTolerance`` is the intersection tolerance the construction used, ``MaxGap`` the largest gap found.
- ``CAGD::Isocurves``: exact isocurves of a linked face's surface as edges (``Direction`` u, v or both,
  ``Count`` a direction, evenly spaced over the face's parameter box).
- ``CAGD::Continuity`` (§15.5): the C^n order of two faces (``FaceA``, ``FaceB``) across their common edge,
  ``Order`` and the relative ``Deviations`` of each cross-derivative order; its shape is the common edge,
  which the view provider colours by the order.

Messages name the property to fix. Geometry comes from :mod:`cagd_wb.core` through :mod:`cagd_wb.occ`.
"""
import numpy as np

from cagd_wb.core import loop
from cagd_wb.core.gordon import gordon
from cagd_wb.core.network import sort_network
from cagd_wb.core.surface_edges import join_continuity
from cagd_wb.core.triangular import TriangularBezier
from cagd_wb.errors import CagdError, GeometryError, SelectionError
from cagd_wb.features.base import Prop, ProxyBase, sub_links
from cagd_wb.features.curves import ControlPointCurve
from cagd_wb.occ import shapes, to_part

VP = "cagd_wb.gui.viewproviders.surfaces:"
BETAS = ["loop", "warren", "alternative"]

#: Hard maximum of ``Levels``: each level has four times the triangles of the one before.
MAX_LEVELS = 6


def _part():
    from cagd_wb.occ.freecad import import_freecad
    return import_freecad()


# --- triangular patch -------------------------------------------------------------------------------
class TriangularPatchProxy(ControlPointCurve):
    TYPE = "CAGD::TriangularPatch"
    ICON = "CAGD_TriangularPatch"
    VIEW_PROVIDER = VP + "ViewProviderTriangularNet"
    PROPERTIES = ControlPointCurve.PROPERTIES + [
        Prop("App::PropertyInteger", "Degree", "Result", "degree n of the patch ((n+1)(n+2)/2 control points)", 0, 1),
    ]

    def patch(self, obj):
        """The kernel's :class:`TriangularBezier` of this object."""
        pts = self.control_points(obj)
        source = "Vertices" if obj.Vertices else "Points"
        try:
            return TriangularBezier(pts, self.weights(obj, len(pts)))
        except CagdError as exc:
            raise type(exc)(f"{source}: {exc}") from None

    def build(self, obj):
        patch = self.patch(obj)
        if obj.Degree != patch.degree:
            obj.Degree = int(patch.degree)
        try:
            return to_part(patch.to_tensor()).toShape()
        except GeometryError as exc:  # OCC's limit on Bézier degrees
            raise GeometryError(f"{'Vertices' if obj.Vertices else 'Points'}: {exc}") from None


def make_triangular(doc, vertices=None, points=None, weights=None, name="TriangularPatch"):
    """A triangular Bézier patch from linked ``vertices`` or stored ``points`` (the documented order)."""
    import FreeCAD
    obj = TriangularPatchProxy.create(doc, name, label="Triangular patch")
    if vertices:
        links = [(o, s) for o, s in vertices]
        obj.Vertices = links
        pts = shapes.linked_points(links)
    else:
        pts = np.asarray(points if points is not None else [], dtype=float).reshape(-1, 3)
    obj.Points = [FreeCAD.Vector(*map(float, p)) for p in pts]
    if weights is not None:
        obj.Weights = [float(w) for w in weights]
    return obj


# --- Loop subdivision -------------------------------------------------------------------------------
class LoopSubdivisionProxy(ProxyBase):
    TYPE = "CAGD::LoopSubdivision"
    ICON = "CAGD_LoopSubdivide"
    OBJECT_TYPE = "Mesh::FeaturePython"
    VIEW_PROVIDER = VP + "ViewProviderLoop"
    PROPERTIES = [
        Prop("App::PropertyLink", "Source", "Subdivision", "the mesh object subdivided"),
        Prop("App::PropertyInteger", "Levels", "Subdivision",
             f"Loop steps (each makes four triangles of one; 0 to {MAX_LEVELS})", 2, lo=0, hi=MAX_LEVELS),
        Prop("App::PropertyEnumeration", "Beta", "Subdivision",
             "vertex mask weight: loop (Loop's), warren (3/(8n)), alternative (3/(n(n+2)))", "loop", choices=BETAS),
        Prop("App::PropertyBool", "Limit", "Subdivision", "move every vertex to its exact limit position", False),
        Prop("App::PropertyInteger", "Facets", "Result", "triangles of the result", 0, 1),
    ]

    def build(self, obj):
        from cagd_wb.occ import surfaces
        src = obj.Source
        if src is None or not hasattr(src, "Mesh"):
            raise SelectionError("Source: link a mesh object (Mesh::Feature)")
        v, f = surfaces.mesh_arrays(src.Mesh, "Source")
        try:
            v, f = loop.subdivide(v, f, int(obj.Levels), beta=obj.Beta)
            if obj.Limit:
                v = loop.limit_positions(v, f, beta=obj.Beta)
        except CagdError as exc:
            raise type(exc)(f"Source: {exc}".replace("\n", " ")) from None
        obj.Mesh = surfaces.to_mesh(v, f)
        if obj.Facets != f.shape[0]:
            obj.Facets = int(f.shape[0])
        return None


def make_loop(doc, source, levels=2, beta="loop", limit=False, name="LoopSubdivision"):
    """``levels`` Loop steps of the mesh object ``source``."""
    obj = LoopSubdivisionProxy.create(doc, name, label=f"Loop subdivision of {source.Label}")
    obj.Source = source
    obj.Levels = int(levels)
    obj.Beta = beta
    obj.Limit = bool(limit)
    return obj


# --- Gordon surface ---------------------------------------------------------------------------------
class GordonProxy(ProxyBase):
    TYPE = "CAGD::Gordon"
    ICON = "CAGD_Gordon"
    VIEW_PROVIDER = VP + "ViewProviderGordon"
    PROPERTIES = [
        Prop("App::PropertyLinkSubListGlobal", "Curves", "Network",
             "the network's edges (or whole sketches), both directions, any order"),
        Prop("App::PropertyInteger", "Degree", "Network", "skinning degree across the curves (1 to 9)", 3,
             lo=1, hi=9),
        Prop("App::PropertyFloat", "Tolerance", "Network",
             "largest gap allowed where curves meet (mm); 0: 1e-7 of the network's diagonal", 0.0, lo=0.0),
        Prop("App::PropertyFloat", "UsedTolerance", "Result", "the intersection tolerance used (mm)", 0.0, 1),
        Prop("App::PropertyFloat", "MaxGap", "Result", "the largest gap between curves that meet (mm)", 0.0, 1),
        Prop("App::PropertyString", "Network", "Result", "the curves of each direction, in order", "", 1),
    ]

    def surface(self, obj):
        edges = shapes.linked_edges(obj.Curves, "Curves")
        curves = []
        for label, e in edges:
            try:
                curves.append(shapes.edge_nurbs(e))
            except GeometryError as exc:
                raise GeometryError(f"Curves: {label}: {exc}") from None
        labels = [label for label, _ in edges]
        try:
            cu, cv, nu, nv = sort_network(curves, labels)
        except CagdError as exc:
            raise type(exc)(f"Curves: {exc}") from None
        try:
            tol = float(obj.Tolerance) or None
            surf, info = gordon(cu, cv, tol=tol, degree=int(obj.Degree), return_info=True)
        except CagdError as exc:
            text = str(exc)
            for family, names in (("u_curves", nu), ("v_curves", nv)):
                for k in range(len(names) - 1, -1, -1):  # curves[12] before curves[1]
                    text = text.replace(f"{family}[{k}]", names[k])
            raise type(exc)(f"Curves: {text}") from None
        return surf, info, nu, nv

    def build(self, obj):
        surf, info, nu, nv = self.surface(obj)
        results = {"UsedTolerance": float(info["tol"]), "MaxGap": float(info["max_gap"]),
                   "Network": f"u: {', '.join(nu)}; v: {', '.join(nv)}"}
        for name, value in results.items():
            if getattr(obj, name) != value:
                setattr(obj, name, value)
        return to_part(surf).toShape()


def make_gordon(doc, curves, name="Gordon"):
    """The Gordon surface through ``curves = [(obj, ["Edge1", ...]), ...]`` (objects: all their edges)."""
    obj = GordonProxy.create(doc, name, label="Gordon surface")
    obj.Curves = sub_links(curves)
    return obj


# --- continuity across a common edge ----------------------------------------------------------------
def _face(link, prop):
    if not link or link[0] is None:
        raise SelectionError(f"{prop}: no face is linked; link a face")
    obj, subs = link
    subs = [s for s in (subs if isinstance(subs, (list, tuple)) else [subs]) if s]
    sh = shapes.sub_shape(obj, subs[0] if subs else "", prop)
    if sh.ShapeType != "Face":
        faces = sh.Faces
        if len(faces) != 1:
            raise SelectionError(f"{prop}: {obj.Label} has {len(faces)} faces; link one of them")
        sh = faces[0]
    return sh


def common_edge(fa, fb, tol):
    """The edge of ``fa`` that lies on ``fb``'s boundary (samples within ``tol``), or raise."""
    for ea in fa.Edges:
        pts = ea.discretize(Number=9)
        for eb in fb.Edges:
            if all(eb.distToShape(_part()[1].Vertex(p))[0] <= tol for p in pts):
                return ea
    raise GeometryError("FaceB: the two faces have no common edge")


class ContinuityProxy(ProxyBase):
    TYPE = "CAGD::Continuity"
    ICON = "CAGD_Continuity"
    VIEW_PROVIDER = VP + "ViewProviderContinuity"
    PROPERTIES = [
        Prop("App::PropertyLinkSub", "FaceA", "Continuity", "the first face"),
        Prop("App::PropertyLinkSub", "FaceB", "Continuity", "the second face, sharing an edge with the first"),
        Prop("App::PropertyFloat", "Tolerance", "Continuity",
             "relative tolerance of the derivative comparison (1e-12 to 0.1)", 1e-9, lo=1e-12, hi=0.1,
             error=GeometryError),
        Prop("App::PropertyInteger", "Order", "Result", "n of the C^n join (-1: not even C0)", -1, 1),
        Prop("App::PropertyFloatList", "Deviations", "Result",
             "relative difference of the k-th cross derivatives, k = 0, 1, ...", [], 1),
        Prop("App::PropertyString", "Verdict", "Result", "the join's continuity in words", "", 1),
    ]

    def order(self, obj):
        """``(n, deviations, edge)``: the smallest C^n order over the Bézier patch pairs along the edge."""
        from cagd_wb.occ import surfaces
        fa, fb = _face(obj.FaceA, "FaceA"), _face(obj.FaceB, "FaceB")
        size = max(fa.BoundBox.DiagonalLength, fb.BoundBox.DiagonalLength)
        edge = common_edge(fa, fb, 1e-7 * size)
        pts = np.array([[p.x, p.y, p.z] for p in edge.discretize(Number=9)])
        pairs = []
        for prop, face in (("FaceA", fa), ("FaceB", fb)):
            surf, _ = surfaces.face_surface(face, prop)
            side = surfaces.edge_side(surf, pts)
            if side is None:
                raise GeometryError(f"{prop}: the common edge is not a boundary of its surface's parameter box")
            try:
                pairs.append((side, surfaces.side_patches(surf, side)))
            except GeometryError as exc:
                raise GeometryError(f"{prop}: {exc}") from None
        (sa, pa), (sb, pb) = pairs
        if len(pa) != len(pb):
            raise GeometryError(f"FaceB: {len(pb)} Bézier patches along the edge, FaceA has {len(pa)}; the C^n "
                                "conditions need the same knots along the edge")
        order, devs = None, None
        for a in pa:
            mid_a = _side_middle(a.points, sa)
            b = min(pb, key=lambda q: np.linalg.norm(_side_middle(q.points, sb) - mid_a))
            n, d = join_continuity(a, b, sa, sb, tol=float(obj.Tolerance))
            if order is None or n < order:
                order = n
            devs = d if devs is None else [max(x, y) for x, y in zip(devs, d)] + devs[len(d):]
        return order, devs, edge

    def build(self, obj):
        n, devs, edge = self.order(obj)
        if obj.Order != n:
            obj.Order = int(n)
        obj.Deviations = [float(d) for d in devs]
        shown = ", ".join(f"{d:.2g}" for d in devs[: n + 2])
        verdict = f"C{n} across the common edge (deviations of the cross derivatives: {shown})"
        if obj.Verdict != verdict:
            obj.Verdict = verdict
        return edge.copy()


def _side_middle(points, side):
    rows = {"s0": points[0], "s1": points[-1], "t0": points[:, 0], "t1": points[:, -1]}[side]
    return rows.mean(axis=0)


def make_continuity(doc, face_a, face_b, name="Continuity"):
    """The C^n order across the common edge of ``face_a = (obj, "Face1")`` and ``face_b``."""
    obj = ContinuityProxy.create(doc, name, label="Continuity")
    for prop, (src, sub) in (("FaceA", face_a), ("FaceB", face_b)):
        setattr(obj, prop, (src, [sub] if sub else []))
    return obj


MAX_ISOCURVES = 500  # a direction: each is one exact B-spline edge


class IsocurvesProxy(ProxyBase):
    TYPE = "CAGD::Isocurves"
    ICON = "CAGD_Isocurves"
    VIEW_PROVIDER = VP + "ViewProviderIsocurves"
    PROPERTIES = [
        Prop("App::PropertyLinkSub", "Source", "Isocurves", "the face whose surface's isocurves are drawn"),
        Prop("App::PropertyEnumeration", "Direction", "Isocurves",
             "u: curves along u at fixed v; v: along v at fixed u; both", choices=["both", "u", "v"]),
        Prop("App::PropertyInteger", "Count", "Isocurves",
             f"isocurves a direction, boundaries included (2 to {MAX_ISOCURVES})", 9, lo=2, hi=MAX_ISOCURVES),
    ]

    def build(self, obj):
        _, Part = _part()
        from cagd_wb.occ import surfaces
        face = _face(obj.Source, "Source")
        edges = surfaces.isocurve_edges(face, str(obj.Direction), int(obj.Count), "Source")
        return Part.Compound(edges)


def make_isocurves(doc, face, direction="both", count=9, name="Isocurves"):
    """Isocurves of ``face = (obj, "Face1")``: ``count`` a direction, ``direction`` "u", "v" or "both"."""
    obj = IsocurvesProxy.create(doc, name, label="Isocurves")
    src, sub = face
    obj.Source = (src, [sub] if sub else [])
    obj.Direction = str(direction)
    obj.Count = int(count)
    return obj

"""Faces and meshes between Part/Mesh and the kernel (issue 18's FreeCAD side).

- :func:`face_surface`: any Part face (plane, cylinder, B-spline, a STEP import's, a T-spline feature's) as
  a kernel :class:`BSplineSurface` over the face's own parameter box, with the face it lives on (the face's
  exact NURBS form from ``BRepBuilderAPI_NurbsConvert`` when the surface is not a B-spline already).
- :func:`analyse_face`: the certified tessellation of that surface (:func:`cagd_wb.core.tessellate.tessellate`)
  with unit normals and the curvatures ``(K, H, k1, k2)`` at every vertex (§15.9); triangles outside a
  trimmed face (a hole, a disc on a plane) are dropped.
- :func:`mesh_arrays` / :func:`to_mesh`: ``Mesh.Mesh`` <-> ``(V, F)`` numpy arrays, indices kept.
- :func:`face_bezier_patches`: the polynomial Bézier patches of a face's B-spline surface along one of its
  boundaries, for the C^n check of :func:`cagd_wb.core.surface_edges.join_continuity` (§15.5).
"""
import numpy as np

from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineSurface
from cagd_wb.core.surface_curvature import surface_curvatures
from cagd_wb.core.tessellate import tessellate
from cagd_wb.errors import GeometryError
from cagd_wb.occ import from_part
from cagd_wb.occ.freecad import import_freecad

#: Largest vertex count of an analysis mesh (about 2 x this many triangles, a few seconds of curvatures).
MAX_VERTICES = 400_000


def face_surface(face, name="Face"):
    """``(surface, nurbs_face)``: the kernel B-spline surface of ``face`` restricted to its parameter box, and
    the Part face whose parameters it shares (``face`` itself when its surface is a B-spline or Bézier)."""
    _, Part = import_freecad()
    if face is None or face.isNull() or face.ShapeType != "Face":
        raise GeometryError(f"{name}: not a face")
    geom, host = face.Surface, face
    if not isinstance(geom, (Part.BSplineSurface, Part.BezierSurface)):
        try:
            host = face.toNurbs().Faces[0]
            geom = host.Surface
        except Exception as exc:  # OCC refuses some surfaces (offsets of offsets)
            raise GeometryError(f"{name}: its {type(face.Surface).__name__} has no NURBS form: {exc}") from exc
    u0, u1, v0, v1 = host.ParameterRange
    if isinstance(geom, Part.BSplineSurface) and (geom.isUPeriodic() or geom.isVPeriodic()):
        geom = geom.copy()  # the same surface with clamped knots: one code path for the tessellation
        if geom.isUPeriodic():
            geom.setUNotPeriodic()
        if geom.isVPeriodic():
            geom.setVNotPeriodic()
    surf = from_part(geom)
    if isinstance(surf, BezierSurface):
        surf = bezier_as_bspline(surf)
    (a, b), (c, d) = surf.domain
    if u0 > a + 1e-12 or u1 < b - 1e-12 or v0 > c + 1e-12 or v1 < d - 1e-12:
        geom = geom.copy()
        geom.segment(u0, u1, v0, v1)
        surf = from_part(geom)
        if isinstance(surf, BezierSurface):
            surf = bezier_as_bspline(surf)
    return surf, host


def bezier_as_bspline(patch):
    """The same surface as a :class:`BSplineSurface` on [0, 1]^2 (Bézier knots)."""
    m, n = patch.points.shape[0] - 1, patch.points.shape[1] - 1
    ku = np.r_[np.zeros(m + 1), np.ones(m + 1)]
    kv = np.r_[np.zeros(n + 1), np.ones(n + 1)]
    return BSplineSurface(m, n, ku, kv, patch.points, patch.weights)


def uv_loops(host, samples_per_edge=48):
    """The boundary wires of ``host`` as closed polygons in its parameter plane (edge samples projected)."""
    loops = []
    for wire in host.Wires:
        count = max(64, samples_per_edge * len(wire.Edges))
        pts = wire.discretize(Number=count)
        loops.append(np.array([host.Surface.parameter(p) for p in pts], dtype=float))
    return loops


def is_natural(host, loops):
    """True when every boundary sample lies on the parameter box: the face is its whole box, nothing trimmed."""
    u0, u1, v0, v1 = host.ParameterRange
    tol = 1e-7 * max(u1 - u0, v1 - v0)
    for uv in loops:
        u, v = uv[:, 0], uv[:, 1]
        on = (np.abs(u - u0) <= tol) | (np.abs(u - u1) <= tol) | (np.abs(v - v0) <= tol) | (np.abs(v - v1) <= tol)
        if not on.all():
            return False
    return True


def inside_loops(points, loops):
    """Even-odd rule: mask of the 2-D ``points`` inside the region bounded by the closed polygons ``loops``."""
    inside = np.zeros(len(points), dtype=bool)
    x, y = points[:, 0][:, None], points[:, 1][:, None]
    for uv in loops:
        a, b = uv, np.roll(uv, -1, axis=0)
        ax, ay, bx, by = a[:, 0][None], a[:, 1][None], b[:, 0][None], b[:, 1][None]
        for lo in range(0, len(points), 4096):  # (4096, edges) at a time: bounded memory
            sl = slice(lo, lo + 4096)
            straddle = (ay > y[sl]) != (by > y[sl])
            with np.errstate(divide="ignore", invalid="ignore"):
                xc = ax + (y[sl] - ay) * (bx - ax) / (by - ay)
            inside[sl] ^= (np.sum(straddle & (x[sl] < xc), axis=1) % 2).astype(bool)
    return inside


def analyse_face(face, tol, name="Face", cells=16):
    """Dict of ``vertices (N, 3)``, ``triangles (T, 3)``, ``normals (N, 3)``, ``K``, ``H``, ``k1``, ``k2``
    ``(N,)``, ``degenerate (N,)`` (zero normal: a pole), ``bound`` (the certified chordal bound, <= tol) for one
    face; normals point out of the solid
    (the face's orientation), and H follows them."""
    surf, host = face_surface(face, name)
    verts, tris, bound, uv = tessellate(surf, tol, cells=cells, return_params=True)
    if verts.shape[0] > MAX_VERTICES:
        raise GeometryError(f"{name}: the analysis mesh would have {verts.shape[0]} vertices (more than "
                            f"{MAX_VERTICES}); raise the tolerance")
    loops = uv_loops(host)
    if not is_natural(host, loops):
        tris = tris[inside_loops(uv[tris].mean(axis=1), loops)]
    d = surf.derivatives(uv[:, 0], uv[:, 1], order=1)
    normal = np.cross(d[1, 0], d[0, 1])
    length = np.linalg.norm(normal, axis=1)
    # A zero normal (a pole, a collapsed edge): curvature there is a 0/0, reported as degenerate. Measured
    # against the largest |S_u| |S_v| of the face: a pole's vanishing tangent is rounding noise (1e-16) there.
    scale = float((np.linalg.norm(d[1, 0], axis=1) * np.linalg.norm(d[0, 1], axis=1)).max())
    degenerate = ~(length > 1e-8 * scale)
    normal = normal / np.where(length > 0, length, 1.0)[:, None]
    K, H, k1, k2 = surface_curvatures(surf, uv[:, 0], uv[:, 1])
    if face.Orientation == "Reversed":
        normal, H, k1, k2, tris = -normal, -H, -k2, -k1, tris[:, ::-1]
    return {"vertices": verts, "triangles": tris, "normals": normal, "K": K, "H": H, "k1": k1, "k2": k2,
            "bound": bound, "degenerate": degenerate | ~np.isfinite(K) | ~np.isfinite(H)}


def mesh_arrays(mesh, name="Mesh"):
    """``(V (n, 3), F (m, 3))`` of a ``Mesh.Mesh``, indices as the mesh stores them."""
    points, facets = mesh.Topology
    if not facets:
        raise GeometryError(f"{name}: the mesh has no triangles")
    v = np.array([[p.x, p.y, p.z] for p in points], dtype=float)
    f = np.array(facets, dtype=np.int64).reshape(-1, 3)
    return v, f


def to_mesh(vertices, faces):
    """A ``Mesh.Mesh`` with these points and triangles (indices kept)."""
    FreeCAD, _ = import_freecad()
    import Mesh
    pts = [FreeCAD.Vector(*map(float, p)) for p in np.asarray(vertices, dtype=float)]
    tri = [tuple(int(i) for i in t) for t in np.asarray(faces)]
    return Mesh.Mesh((pts, tri))


# --- C^n across a common edge (§15.5) --------------------------------------------------------------
SIDES = ("s0", "s1", "t0", "t1")


def _boundary_points(surf, side, count=7):
    (a, b), (c, d) = surf.domain
    t = np.linspace(0.0, 1.0, count)
    if side in ("s0", "s1"):
        u = np.full(count, a if side == "s0" else b)
        v = c + t * (d - c)
    else:
        u = a + t * (b - a)
        v = np.full(count, c if side == "t0" else d)
    return surf.evaluate(u, v)


def edge_side(surf, points):
    """Which boundary (``"s0"`` u = min, ``"s1"``, ``"t0"`` v = min, ``"t1"``) of ``surf`` passes through every
    point of ``points`` (samples of the common edge), or ``None``: the side whose dense samples come closest,
    when that is within their own spacing (a point on the side is at most half a spacing from a sample)."""
    best, gap, spacing = None, np.inf, 0.0
    for side in SIDES:
        dense = _boundary_points(surf, side, 513)
        dist = np.linalg.norm(points[:, None, :] - dense[None, :, :], axis=2).min(axis=1).max()
        if dist < gap:
            best, gap = side, dist
            spacing = float(np.linalg.norm(np.diff(dense, axis=0), axis=1).max())
    return best if gap <= spacing else None


def side_patches(surf, side):
    """The polynomial Bézier patches of ``surf`` that touch boundary ``side``, ordered along it."""
    if surf.is_rational:
        raise GeometryError("rational surfaces are not supported: the C^n conditions are for polynomial patches")
    (a, b), (c, d) = surf.domain
    out = []
    for (u0, u1), (v0, v1), h in surf.to_bezier():
        pts = h[..., :-1]
        on = {"s0": u0 == a, "s1": u1 == b, "t0": v0 == c, "t1": v1 == d}[side]
        if on:
            out.append(((v0 if side in ("s0", "s1") else u0), BezierSurface(pts)))
    return [p for _, p in sorted(out, key=lambda x: x[0])]


def box_mesh(size=10.0):
    """A closed 12-triangle cube mesh of edge ``size`` (``Mesh.createBox`` needs the mesh module's GUI set-up)."""
    corners = [(size * x, size * y, size * z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    return to_mesh(corners, tris)


def isocurve_edges(face, direction, count, name="Face"):
    """Exact isocurves of ``face``'s surface as Part edges: ``count`` curves ``u -> S(u, v_k)`` (direction
    ``"u"``), ``v -> S(u_k, v)`` (``"v"``) or both, at parameters evenly spaced over the face's parameter box,
    the two boundary values included (:func:`cagd_wb.core.surface_edges.isocurve`: the surface's columns
    blended by the basis at the fixed parameter; same degree and knots as the surface in the free direction).

    The curves span the surface's parameter box: on a trimmed face (a hole) they cross the trimmed region.
    """
    from cagd_wb.core.surface_edges import isocurve
    from cagd_wb.occ import to_edge
    surf, _ = face_surface(face, name)
    (a, b), (c, d) = surf.domain
    edges = []
    for free in ("u", "v") if direction == "both" else (direction,):
        lo, hi = (c, d) if free == "u" else (a, b)
        for value in np.linspace(lo, hi, int(count)):
            edges.append(to_edge(isocurve(surf, free, float(value))))
    return edges

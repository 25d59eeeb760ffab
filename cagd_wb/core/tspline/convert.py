"""T-spline <-> B-spline conversion, classification and the suitability checks (seed §15.7.6).

``to_bspline`` computes the matrix ``M_(1,n)`` of §15.7.4 from the T-spline space into the tensor-product
space with every knot line extended across the domain (all index columns and rows): each blending
function's local knot vector is refined into the global one by (15.14)-(15.17), and (15.23) gives the
B-spline control points in homogeneous coordinates.
"""
import numpy as np

from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineSurface
from cagd_wb.core.tspline.blend import refine_1d
from cagd_wb.core.tspline.positive import positive_weights
from cagd_wb.errors import DegreeError, GeometryError
from cagd_wb.core.tspline.tmesh import DOWN, LEFT, RIGHT, UP


def _used_lines(vectors, n, degree):
    """Index lines that some local knot vector uses (lines crossed by no edge carry no knot), plus the
    domain lines ``degree`` and ``n-1-degree``."""
    used = np.union1d(np.unique(vectors), [degree, n - 1 - degree])
    return used


def _refine_rows(vectors, used, values):
    """For each local index vector: the global function numbers (positions in ``used``) and coefficients."""
    cache = {}
    rows = []
    pos = {int(x): k for k, x in enumerate(used.tolist())}
    for vec in map(tuple, vectors.tolist()):
        r = cache.get(vec)
        if r is None:
            lo, hi = pos[vec[0]], pos[vec[-1]]
            target = [int(x) for x in used[lo:hi + 1]]
            d = refine_1d(vec, target, values)
            r = (np.array([lo + k for k in d], dtype=np.int64), np.array(list(d.values())))
            cache[vec] = r
        rows.append(r)
    return rows


def bspline_matrix(ts):
    """``M_(1,n)`` as COO arrays ``(bspline_index, tspline_index, value)``, the grid shape and the knots.

    The B-spline space has every used knot line extended across the domain; its function ``(c, r)``
    lives on ``U[c .. c+p+1]`` x ``V[r .. r+q+1]``. Cached per topology.
    """
    topo = ts.topology_cache
    if "M" in topo:
        return topo["M"]
    sv, tv = ts.index_vectors
    p, q = ts.degree
    us = _used_lines(sv, ts.knots_s.size, p)
    ut = _used_lines(tv, ts.knots_t.size, q)
    rs = _refine_rows(sv, us, ts.knots_s)
    rt = _refine_rows(tv, ut, ts.knots_t)
    nu, nv = us.size - p - 1, ut.size - q - 1
    I, J, V = [], [], []
    for k, ((cs, vs), (ct, vt)) in enumerate(zip(rs, rt)):
        I.append((cs[:, None] * nv + ct[None, :]).ravel())
        J.append(np.full(cs.size * ct.size, k))
        V.append((vs[:, None] * vt[None, :]).ravel())
    out = (np.concatenate(I), np.concatenate(J), np.concatenate(V)), (nu, nv), (ts.knots_s[us], ts.knots_t[ut])
    topo["M"] = out
    return out


def extended_shape(ts):
    """``(nu, nv)``: the control-point grid of :func:`bspline_matrix`'s space (every used knot line extended),
    without building the matrix."""
    if "M" in ts.topology_cache:
        return ts.topology_cache["M"][1]
    sv, tv = ts.index_vectors
    p, q = ts.degree
    return (_used_lines(sv, ts.knots_s.size, p).size - p - 1, _used_lines(tv, ts.knots_t.size, q).size - q - 1)


def to_bspline(ts):
    """One exact B-spline surface (rational when the weights require it) with all knot lines extended."""
    (I, J, V), (nu, nv), (ku, kv) = bspline_matrix(ts)
    hp = ts.homogeneous()
    h = np.zeros((nu * nv, 4))
    np.add.at(h, I, V[:, None] * hp[J])
    h = h.reshape(nu, nv, 4)
    p, q = ts.degree
    ku, kv, h = positive_weights(p, q, ku, kv, h, "to_bspline")  # item 3 of issue 13: exact knot insertion
    w = h[..., 3]
    rational = not np.allclose(w, 1.0, rtol=0, atol=1e-13)
    pts = h[..., :3] / w[..., None]
    p, q = ts.degree
    return BSplineSurface(p, q, np.array(ku), np.array(kv), pts, w if rational else None)


def from_bspline(surface, cls):
    """The T-spline (of class ``cls``, a :class:`.surface.TSpline`) whose T-mesh is the full grid of a
    (non-periodic, odd-degree) B-spline surface."""
    p, q = surface.degree_u, surface.degree_v
    if p % 2 == 0 or q % 2 == 0:
        raise DegreeError(f"B-spline degrees ({p}, {q}): T-splines here need odd degrees")
    if getattr(surface, "periodic_u", False) or getattr(surface, "periodic_v", False):
        raise GeometryError("periodic B-spline surfaces cannot become a T-mesh here; make them non-periodic first")
    pts = np.asarray(surface.points, dtype=float)
    if pts.shape[2] != 3:
        raise GeometryError(f"the B-spline surface must be 3-D, got dimension {pts.shape[2]}")
    nu, nv = pts.shape[:2]
    hs, ht = (p + 1) // 2, (q + 1) // 2
    ii, jj = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    anchors = np.stack([ii.ravel() + hs, jj.ravel() + ht], axis=1)
    vid = np.arange(nu * nv).reshape(nu, nv)
    edges = np.concatenate([np.stack([vid[:-1].ravel(), vid[1:].ravel()], 1),
                            np.stack([vid[:, :-1].ravel(), vid[:, 1:].ravel()], 1)])
    w = None if surface.weights is None else np.asarray(surface.weights, dtype=float).ravel()
    return cls((p, q), surface.knots_u, surface.knots_v, anchors, pts.reshape(-1, 3), w, edges)


def to_bezier_patches(ts):
    """``[(BezierSurface, (s0, s1), (t0, t1))]``, one rational or polynomial patch per element; an element
    with a Bézier weight <= 0 (while the denominator is positive) is split by knot insertion first."""
    ext = ts.extraction
    nets = ts.nets
    na, nb = ext.shape
    p, q = ts.degree
    out = []
    for a in range(na):
        for b in range(nb):
            h = nets[a * nb + b]
            s0, s1 = float(ext.su[a]), float(ext.su[a + 1])
            t0, t1 = float(ext.tu[b]), float(ext.tu[b + 1])
            if np.all(h[..., 3] > 0):
                out.append(_bezier(h, (s0, s1), (t0, t1)))
                continue
            ku = np.r_[[s0] * (p + 1), [s1] * (p + 1)]
            kv = np.r_[[t0] * (q + 1), [t1] * (q + 1)]
            ku, kv, H = positive_weights(p, q, ku, kv, h, f"element [{s0:g}, {s1:g}] x [{t0:g}, {t1:g}]")
            srf = BSplineSurface(p, q, ku, kv, H[..., :3] / H[..., 3:], H[..., 3])
            out.extend(_bezier(hp, su, tv) for su, tv, hp in srf.to_bezier())
    return out


def _bezier(h, s, t):
    w = h[..., 3]
    pts = h[..., :3] / w[..., None]
    rational = not np.allclose(w, 1.0, rtol=0, atol=1e-13)
    return BezierSurface(pts, w if rational else None), s, t


def _dense_m(ts):
    (I, J, V), (nu, nv), _ = bspline_matrix(ts)
    m = np.zeros((nu * nv, ts.count))
    np.add.at(m, (I, J), V)
    return m


def classify(ts, tol=1e-10):
    """``"standard"`` when the rows of ``M_(1,n)`` sum to 1 (the blending functions sum to one),
    ``"semi-standard"`` when some other positive weights make ``M w = 1``, else ``"non-standard"`` (§15.7.6)."""
    # the blending functions sum to one exactly when the Bézier coefficients of their sum are all one on every
    # element (Bernstein partition of unity): the extraction answers this without M_(1,n)
    ones = ts.extraction.nets(np.ones((ts.count, 1)))
    if np.allclose(ones, 1.0, rtol=0, atol=tol):
        return "standard"
    m = _dense_m(ts)
    m = m[np.any(m != 0, axis=1)]
    if np.allclose(m.sum(axis=1), 1.0, rtol=0, atol=tol):
        return "standard"
    w, *_ = np.linalg.lstsq(m, np.ones(m.shape[0]), rcond=None)
    if np.allclose(m @ w, 1.0, rtol=0, atol=tol) and np.all(w > 0):
        return "semi-standard"
    return "non-standard"


def is_linearly_independent(ts, tol=1e-10):
    """True when the blending functions are linearly independent: ``M_(1,n)`` has full column rank."""
    m = _dense_m(ts)
    sv = np.linalg.svd(m, compute_uv=False)
    return bool(sv.size >= ts.count and sv[-1] > tol * sv[0])


def extensions(ts):
    """T-junction extensions in index space: ``(horizontal, vertical)`` lists of ``(line, lo, hi)``.

    A T-junction missing its edge in one direction is extended by the face extension ((p+1)/2 crossings
    in the missing direction) and the edge extension ((p-1)/2 crossings in the opposite one)."""
    mesh = ts.mesh
    sv, tv = ts.index_vectors
    hs, ht = mesh.h
    i0, i1, j0, j1 = mesh.bounds
    flags = mesh.all_flags()
    a, b = mesh.ij[:, 0], mesh.ij[:, 1]
    inner = (a != i0) & (a != i1) & (b != j0) & (b != j1)
    # per vertex in order: the extensions of the missing directions (up, down / right, left)
    ver = _segments(inner, flags, ((UP, a, tv[:, 1], tv[:, 2 * ht]), (DOWN, a, tv[:, 0], tv[:, 2 * ht - 1])))
    hor = _segments(inner, flags, ((RIGHT, b, sv[:, 1], sv[:, 2 * hs]), (LEFT, b, sv[:, 0], sv[:, 2 * hs - 1])))
    return hor, ver


def _segments(inner, flags, sides):
    """``[(line, lo, hi)]`` of the inner vertices that lack the edge of each side, vertex by vertex (the order
    of the former per-vertex loop)."""
    rows = []
    for order, (bit, line, lo, hi) in enumerate(sides):
        k = np.nonzero(inner & ((flags & bit) == 0))[0]
        rows.append(np.stack([k, np.full(k.size, order), line[k], lo[k], hi[k]], axis=1))
    allr = np.concatenate(rows)
    allr = allr[np.lexsort((allr[:, 1], allr[:, 0]))]
    return [tuple(int(x) for x in r[2:]) for r in allr.tolist()]


def is_analysis_suitable(ts):
    """True when no horizontal T-junction extension meets a vertical one (closed segments)."""
    hor, ver = extensions(ts)
    if not hor or not ver:
        return True
    h = np.asarray(hor)
    v = np.asarray(ver)
    hit = ((h[:, None, 1] <= v[None, :, 0]) & (v[None, :, 0] <= h[:, None, 2]) &
           (v[None, :, 1] <= h[:, None, 0]) & (h[:, None, 0] <= v[None, :, 2]))
    return not bool(hit.any())

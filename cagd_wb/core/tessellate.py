"""Certified tessellation of polynomial surfaces (seed §15.4.2): triangles within a proven chordal distance.

Over a parameter rectangle of sides ``ds x dt`` split into two triangles, the piecewise linear interpolant L
of a surface r satisfies (§15.4.2, Filip et al. 1986)

    ``max |r - L| <= (M1 ds^2 + 2 M2 ds dt + M3 dt^2) / 8``,

with ``M1, M2, M3`` bounds of ``|r_ss|, |r_st|, |r_tt|`` there; for a Bézier net they are the second
differences of (15.6). :func:`tessellate` applies it per *cell*: every Bézier patch of the surface (one a
knot-span pair) is split into ``cells x cells`` sub-patches by de Casteljau and (15.6) bounds each one's
second derivatives. Every cell row gets one u-count and every cell column one v-count
(:func:`allocate_counts`: the fewest lines, greedily, that bring every cell under ``tol``), so the parameter
lines run straight through the whole domain: no T-junctions, no cracks, and dense sampling only where the
control net bends. (:func:`sampling_numbers` is the seed's single-patch rule, Case 1-3.) The bound returned
is the largest cell bound at the counts used plus the rounding of evaluating the vertices; it is ``<= tol``.

For triangular patches (:class:`TriangularBezier`) the same bound holds on the uniform barycentric grid of
step h: each grid triangle is half of an ``h x h`` square in ``(u, v)``, and ``M_uu, M_uv, M_vv`` come
from the net's second differences along ``e0 - e2`` and ``e1 - e2``.

Rational tensor-product surfaces (§15.4 Remark 2 calls their second-derivative bounds "very difficult") get
effective M's from their homogeneous cell nets (:func:`rational_bounds`): the interpolation errors of the
polynomials ``w (r - c)`` and ``w``, plus a term from the weight variation across a triangle, over the
smallest weight. Rational triangular patches are refused.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineSurface
from cagd_wb.core.triangular import TriangularBezier, triangle_indices
from cagd_wb.core.tspline import TSpline
from cagd_wb.core.tspline.convert import to_bspline
from cagd_wb.core.validate import as_count, as_tolerance, check_array_size
from cagd_wb.errors import GeometryError

EPS = np.finfo(float).eps


def second_difference_bounds(net):
    """``(M1, M2, M3)`` of (15.6) for a polynomial Bézier net ``(m+1, n+1, dim)`` on ``[0, 1]^2``."""
    m, n = net.shape[0] - 1, net.shape[1] - 1
    m1 = m2 = m3 = 0.0
    if m >= 2:
        m1 = m * (m - 1) * np.linalg.norm(net[2:] - 2 * net[1:-1] + net[:-2], axis=-1).max()
    if m >= 1 and n >= 1:
        m2 = m * n * np.linalg.norm(net[1:, 1:] - net[1:, :-1] - net[:-1, 1:] + net[:-1, :-1], axis=-1).max()
    if n >= 2:
        m3 = n * (n - 1) * np.linalg.norm(net[:, 2:] - 2 * net[:, 1:-1] + net[:, :-2], axis=-1).max()
    return float(m1), float(m2), float(m3)


def chordal_bound(m1, m2, m3, ds, dt):
    """The §15.4.2 bound ``(M1 ds^2 + 2 M2 ds dt + M3 dt^2) / 8`` (arrays broadcast)."""
    return (m1 * ds * ds + 2.0 * m2 * ds * dt + m3 * dt * dt) / 8.0


def sampling_numbers(m1, m2, m3, tol):
    """``(n_s, n_t)``: the seed's Case 1-3 step sizes (§15.4.2) rounded up to whole counts.

    Case 1 as printed divides by M2; solving ``2 M2 dt + M3 dt^2 = 8 tol`` gives the division by M3 used here.
    """
    if m1 > 0 and m3 > 0:
        k = math.sqrt(m3 / m1)
        dt = math.sqrt(8 * tol / (m1 * k * k + 2 * m2 * k + m3))
        ds = k * dt
    elif m3 > 0:
        ds, dt = 1.0, (math.sqrt(m2 * m2 + 8 * m3 * tol) - m2) / m3
    elif m1 > 0:
        dt, ds = 1.0, (math.sqrt(m2 * m2 + 8 * m1 * tol) - m2) / m1
    elif m2 > 0:
        ds = dt = math.sqrt(4 * tol / m2)
    else:
        ds = dt = 1.0
    ns, nt = max(1, math.ceil(1.0 / min(ds, 1.0))), max(1, math.ceil(1.0 / min(dt, 1.0)))
    # 1/ds rounded: make sure the counts really meet the bound.
    while chordal_bound(m1, m2, m3, 1.0 / ns, 1.0 / nt) > tol:
        ns, nt = ns + 1, nt + 1
    return ns, nt


def allocate_counts(m, target):
    """Sampling counts per cell row ``ns`` and cell column ``nt`` with every cell's bound ``<= target``.

    ``m[i, j] = (M1, M2, M3)`` of cell (i, j) in its own parameters. The counts start at what the pure
    second derivatives alone demand (``ns >= sqrt(M1 / (8 target))`` along the row, likewise nt), then the
    worst cell gets one more line in the direction that lowers its bound most per triangle added (a row of
    cells costs ``sum(nt)`` more quads, a column ``sum(ns)``) until no cell exceeds the target. The loop
    ends: every step raises a count, and a cell is satisfied once both its counts reach its own
    ``ceil(sqrt((M1 + 2 M2 + M3) / (8 target)))``; the array budget caps the counts before that. Rows and
    columns stay straight through the domain, so the mesh has no cracks.
    """
    m1, m2, m3 = m[..., 0], m[..., 1], m[..., 2]
    ns = np.maximum(1, np.ceil(np.sqrt(m1.max(axis=1) / (8 * target)))).astype(np.int64)
    nt = np.maximum(1, np.ceil(np.sqrt(m3.max(axis=0) / (8 * target)))).astype(np.int64)
    # Refuse before working: 2 sum(ns) sum(nt) triangles at least, and ns_i nt_j >= M2 / (4 target).
    least = max(2.0 * ns.sum() * nt.sum(), 2.0 * float(m2.max()) / (4 * target))
    check_array_size((int(min(least, 2 ** 62)), 3), "tessellate: the triangles (raise tol)", itemsize=8)
    while True:
        bound = chordal_bound(m1, m2, m3, 1.0 / ns[:, None], 1.0 / nt[None, :])
        i, j = np.unravel_index(np.argmax(bound), bound.shape)
        if bound[i, j] <= target:
            return ns, nt
        # One more line (or 1/16 more where counts are large: the loop stays short, the mesh near-minimal).
        add_s, add_t = max(1, int(ns[i]) // 16), max(1, int(nt[j]) // 16)
        b_row = chordal_bound(m1[i, j], m2[i, j], m3[i, j], 1.0 / (ns[i] + add_s), 1.0 / nt[j])
        b_col = chordal_bound(m1[i, j], m2[i, j], m3[i, j], 1.0 / ns[i], 1.0 / (nt[j] + add_t))
        if (bound[i, j] - b_row) / (add_s * nt.sum()) >= (bound[i, j] - b_col) / (add_t * ns.sum()):
            ns[i] += add_s
        else:
            nt[j] += add_t
        check_array_size((2 * int(ns.sum()) * int(nt.sum()), 3), "tessellate: the triangles (raise tol)",
                         itemsize=8)


def _rounding_allowance(points, p, q, weights=None):
    """What evaluating a vertex and splitting the nets may add: convex combinations of ~(p+q+2)^2 terms
    (homogeneous ones for rational surfaces, whose projection scales the error by max w / min w)."""
    rho = 1.0 if weights is None else float(weights.max() / weights.min())
    return 64.0 * (p + q + 2) ** 2 * EPS * float(np.abs(points).max()) * rho


def rational_bounds(hnet):
    """Effective ``(M1, M2, M3)`` of a rational cell from its homogeneous net ``(m+1, n+1, 4)``.

    With ``r = R/w`` and T the linear interpolant of a triangle's vertices r_k at barycentric weights l_k,
    for any centre c:
    ``w (r - T) = e[R - c w] - (T - c) e[w] + sum_k l_k (w_k - wbar)(r_k - T)``, where ``e[f]`` is the
    linear-interpolation error of the polynomial f (bounded by (15.6) and §15.4.2) and ``wbar`` the
    mid-range of the w_k. With ``rho >= |P_ij - c|`` (the cell lies in the hull of its points),
    ``W_s = m max|w_(i+1)j - w_ij|`` (a bound of |w_s|), ``G_s = (m max|Q_(i+1)j - Q_ij| + rho W_s) / w_min``
    (a bound of |r_s|, Q = w (P - c)), likewise in t, and ``w >= w_min``:
    ``|r - T| <= (M1' ds^2 + 2 M2' ds dt + M3' dt^2) / 8`` with
    ``M1' = (M1[Q] + rho M1[w] + 4 W_s G_s) / w_min``, ``M2' = (M2[Q] + rho M2[w] + 2 (W_s G_t + W_t G_s)) / w_min``,
    ``M3' = (M3[Q] + rho M3[w] + 4 W_t G_t) / w_min``.
    """
    w = hnet[..., 3]
    pts = hnet[..., :3] / w[..., None]
    c = 0.5 * (pts.reshape(-1, 3).max(axis=0) + pts.reshape(-1, 3).min(axis=0))
    rho = float(np.linalg.norm(pts - c, axis=-1).max())
    q = w[..., None] * (pts - c)
    m, n = w.shape[0] - 1, w.shape[1] - 1
    w_min = float(w.min())
    mq = second_difference_bounds(q)
    mw = second_difference_bounds(w[..., None])
    ws = m * float(np.abs(np.diff(w, axis=0)).max()) if m else 0.0
    wt = n * float(np.abs(np.diff(w, axis=1)).max()) if n else 0.0
    gs = (m * float(np.linalg.norm(np.diff(q, axis=0), axis=-1).max()) + rho * ws) / w_min if m else 0.0
    gt = (n * float(np.linalg.norm(np.diff(q, axis=1), axis=-1).max()) + rho * wt) / w_min if n else 0.0
    return ((mq[0] + rho * mw[0] + 4 * ws * gs) / w_min,
            (mq[1] + rho * mw[1] + 2 * (ws * gt + wt * gs)) / w_min,
            (mq[2] + rho * mw[2] + 4 * wt * gt) / w_min)


def _cell_nets(net, cells):
    """The ``cells x cells`` sub-nets of a Bézier net (de Casteljau in s, then in t)."""
    cuts = np.arange(1, cells) / cells
    out = []
    for piece in bn.subdivide_many(net, cuts):
        row = bn.subdivide_many(np.swapaxes(piece, 0, 1), cuts)
        out.append([np.swapaxes(r, 0, 1) for r in row])
    return out


def _as_bspline(surface):
    if isinstance(surface, TSpline):
        # One exact B-spline with all knot lines extended, on the same parameters (tspline.convert).
        return to_bspline(surface)
    if isinstance(surface, BezierSurface):
        m, n = surface.degree
        ku = np.r_[np.zeros(m + 1), np.ones(m + 1)]
        kv = np.r_[np.zeros(n + 1), np.ones(n + 1)]
        return BSplineSurface(m, n, ku, kv, surface.points, surface.weights)
    return surface


def tessellate(surface, tol, cells=8, return_params=False):
    """``(vertices, triangles, bound)``: triangles within ``bound <= tol`` of a surface (§15.4.2).

    ``surface``: :class:`BSplineSurface`, :class:`BezierSurface` or :class:`TSpline` (polynomial or
    rational; a T-spline through its exact B-spline form) or a polynomial :class:`TriangularBezier`, 3-D.
    ``cells``: sub-patches per knot span and direction that carry their own curvature bound.
    ``bound`` bounds ``|S(s, t) - L(s, t)|`` over every triangle, L the linear interpolant of its vertices
    at their parameters (so it also bounds the distance from each triangle to the surface).
    With ``return_params`` also the vertices' parameters: ``(V, 2)`` (u, v), or ``(V, 3)`` barycentric.
    """
    if isinstance(surface, TriangularBezier):
        return _tessellate_triangle(surface, tol, return_params)
    surf = _as_bspline(surface)
    if not isinstance(surf, BSplineSurface):
        raise GeometryError("surface: tessellate takes a BSplineSurface, BezierSurface, TSpline or "
                            f"TriangularBezier, got {type(surface).__name__}")
    if surf.dim != 3:
        raise GeometryError(f"surface: must be 3-D, got dimension {surf.dim}")
    cells = as_count(cells, "cells", 1, 64)
    p, q = surf.degree_u, surf.degree_v
    allowance = _rounding_allowance(surf.points, p, q, surf.weights)
    tol = as_tolerance(tol, "tol", floor=2 * allowance,
                       why="the rounding of evaluating the surface's vertices")
    target = (tol - allowance) / (1 + 64 * EPS)   # so that the bound below, rounded up, stays <= tol
    patches = surf.to_bezier()
    bu = np.unique([pt[0][0] for pt in patches] + [pt[0][1] for pt in patches])
    bv = np.unique([pt[1][0] for pt in patches] + [pt[1][1] for pt in patches])
    nsu, nsv = (bu.size - 1) * cells, (bv.size - 1) * cells
    m = np.zeros((nsu, nsv, 3))
    for (u0, _), (v0, _), h in patches:
        i0 = int(np.searchsorted(bu, u0)) * cells
        j0 = int(np.searchsorted(bv, v0)) * cells
        nets = _cell_nets(h if surf.is_rational else h[..., :-1], cells)
        for a, row in enumerate(nets):
            for b, net in enumerate(row):
                m[i0 + a, j0 + b] = rational_bounds(net) if surf.is_rational else second_difference_bounds(net)
    ns, nt = allocate_counts(m, target)
    cell_bound = chordal_bound(m[..., 0], m[..., 1], m[..., 2], 1.0 / ns[:, None], 1.0 / nt[None, :])
    total = (int(ns.sum()) + 1) * (int(nt.sum()) + 1)
    check_array_size((2 * total, 3), "tessellate: the triangles (raise tol)", itemsize=8)
    u = _breaks(bu, cells, ns)
    v = _breaks(bv, cells, nt)
    verts = surf.evaluate_grid(u, v).reshape(-1, 3)
    tris = grid_triangles(u.size, v.size)
    # (1 + 64 eps): the bound's own arithmetic rounds too.
    bound = float(cell_bound.max()) * (1 + 64 * EPS) + allowance
    if return_params:
        uu, vv = np.meshgrid(u, v, indexing="ij")
        return verts, tris, bound, np.stack([uu.ravel(), vv.ravel()], axis=1)
    return verts, tris, bound


def _breaks(knots, cells, counts):
    """Parameter lines: each span cut into ``cells`` equal cells, cell c into ``counts[c]`` equal steps."""
    edges = np.concatenate([np.linspace(a, b, cells + 1)[:-1] for a, b in zip(knots[:-1], knots[1:])] + [knots[-1:]])
    parts = [np.linspace(edges[c], edges[c + 1], int(counts[c]) + 1)[:-1] for c in range(edges.size - 1)]
    return np.concatenate(parts + [edges[-1:]])


def grid_triangles(nu, nv):
    """Two triangles a grid cell, split along the diagonal from (i+1, j) to (i, j+1) as in §15.4.2."""
    i, j = np.meshgrid(np.arange(nu - 1), np.arange(nv - 1), indexing="ij")
    a = (i * nv + j).ravel()
    b, c, d = a + nv, a + nv + 1, a + 1
    return np.concatenate([np.stack([a, b, d], 1), np.stack([c, d, b], 1)])


def triangle_grid(k):
    """Triangles of the barycentric grid of step 1/k, vertices ordered ``(i, j)`` for i, then j <= k - i.

    Upright ``(i, j), (i+1, j), (i, j+1)`` and, where it fits, inverted ``(i+1, j+1), (i, j+1), (i+1, j)``,
    both counter-clockwise in (u, v) = (i/k, j/k).
    """
    start = np.concatenate([[0], np.cumsum(k + 1 - np.arange(k + 1))])      # row of (i, 0)

    def row(a, b):
        return start[a] + b

    width = k - np.arange(k)                                                   # upright triangles in row i
    ii = np.repeat(np.arange(k), width)
    jj = np.arange(ii.size) - np.repeat(np.concatenate([[0], np.cumsum(width)[:-1]]), width)
    up = np.stack([row(ii, jj), row(ii + 1, jj), row(ii, jj + 1)], axis=1)
    inv = ii + jj + 1 < k
    a, b = ii[inv], jj[inv]
    down = np.stack([row(a + 1, b + 1), row(a, b + 1), row(a + 1, b)], axis=1)
    return np.concatenate([up, down]).astype(np.int64)


def triangle_second_bounds(patch):
    """``(M_uu, M_uv, M_vv)`` over the whole triangle from the net's second differences (u along e0 - e2)."""
    n = patch.degree
    if n < 2:
        return 0.0, 0.0, 0.0
    p = patch.points
    idx = patch.index
    rows = triangle_indices(n - 2)
    duu = [p[idx(i + 2, j)] - 2 * p[idx(i + 1, j)] + p[idx(i, j)] for i, j, _ in rows]
    duv = [p[idx(i + 1, j + 1)] - p[idx(i + 1, j)] - p[idx(i, j + 1)] + p[idx(i, j)] for i, j, _ in rows]
    dvv = [p[idx(i, j + 2)] - 2 * p[idx(i, j + 1)] + p[idx(i, j)] for i, j, _ in rows]
    f = n * (n - 1)
    return tuple(f * float(np.linalg.norm(np.array(d), axis=1).max()) for d in (duu, duv, dvv))


def _tessellate_triangle(patch, tol, return_params):
    if patch.is_rational:
        raise GeometryError("surface: rational surfaces have no control-net bound on their second derivatives "
                            "(§15.4 Remark 2); tessellate takes polynomial ones")
    if patch.dim != 3:
        raise GeometryError(f"surface: must be 3-D, got dimension {patch.dim}")
    n = patch.degree
    allowance = _rounding_allowance(patch.points, n, n)
    tol = as_tolerance(tol, "tol", floor=2 * allowance, why="the rounding of evaluating the patch's vertices")
    m1, m2, m3 = triangle_second_bounds(patch)
    target = (tol - allowance) / (1 + 64 * EPS)
    k = 1
    # One step h for both directions (the barycentric grid): the smallest k with bound(1/k) <= target.
    s = m1 + 2 * m2 + m3
    if s > 0:
        k = max(1, math.ceil(math.sqrt(s / (8 * target))))
        while chordal_bound(m1, m2, m3, 1.0 / k, 1.0 / k) > target:
            k += 1
    check_array_size((k * k, 3), "tessellate: the triangles (raise tol)", itemsize=8)
    ij = np.array([(i, j) for i in range(k + 1) for j in range(k + 1 - i)])
    bary = np.column_stack([ij[:, 0] / k, ij[:, 1] / k, (k - ij[:, 0] - ij[:, 1]) / k])
    bary[:, 2] = np.clip(1.0 - bary[:, 0] - bary[:, 1], 0.0, None)
    verts = patch.evaluate(bary)
    tris = triangle_grid(k)
    bound = chordal_bound(m1, m2, m3, 1.0 / k, 1.0 / k) * (1 + 64 * EPS) + allowance
    if return_params:
        return verts, tris, float(bound), bary
    return verts, tris, float(bound)


def nearest_distances(surface, points, uv0, iterations=12):
    """Distances from ``points`` ``(N, 3)`` to a parametric surface, by Gauss-Newton from the guesses ``uv0``.

    A measuring tool (for meshes made elsewhere, such as OCC's): each point descends to the nearest foot
    point near its guess, parameters clamped to the domain. The result is the distance to that foot point,
    so it is at least the true distance to the surface and equal to it when the guess lies in the right
    basin (as the barycentric interpolation of a triangle's vertex parameters does for fine meshes).
    """
    surf = _as_bspline(surface)
    x = np.asarray(points, dtype=float)
    uv = np.array(uv0, dtype=float, copy=True)
    iterations = as_count(iterations, "iterations", 0, 100)
    (a, b), (c, d) = surf.domain
    uv[:, 0] = np.clip(uv[:, 0], a, b)
    uv[:, 1] = np.clip(uv[:, 1], c, d)
    for _ in range(iterations):
        der = surf.derivatives(uv[:, 0], uv[:, 1], 1)
        r = x - der[0, 0]
        su, sv = der[1, 0], der[0, 1]
        g11, g12, g22 = (np.einsum("ij,ij->i", p, q) for p, q in ((su, su), (su, sv), (sv, sv)))
        r1, r2 = np.einsum("ij,ij->i", su, r), np.einsum("ij,ij->i", sv, r)
        det = g11 * g22 - g12 * g12
        ok = det > 0
        du = np.where(ok, (g22 * r1 - g12 * r2) / np.where(ok, det, 1.0), 0.0)
        dv = np.where(ok, (g11 * r2 - g12 * r1) / np.where(ok, det, 1.0), 0.0)
        uv[:, 0] = np.clip(uv[:, 0] + du, a, b)
        uv[:, 1] = np.clip(uv[:, 1] + dv, c, d)
    return np.linalg.norm(x - surf.evaluate(uv[:, 0], uv[:, 1]), axis=1)

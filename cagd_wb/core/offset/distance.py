"""Exact distances from points to planar Bézier and B-spline curves (foot points, ch. 9 root finding).

Public: :func:`distance_to_curve`, :func:`distances_to_curve` (many points, batched), :func:`polyval`.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.offset.base import base_pieces, extract_homogeneous, mul, planar, poly_add, roots01
from cagd_wb.core.validate import as_array
from cagd_wb.errors import GeometryError


def distance_to_curve(curve, point):
    """Smallest distance from ``point`` to a planar Bézier or B-spline curve (exact foot points).

    Foot points solve ``(P(u) - Q) . P'(u) = 0``; for a rational piece the numerator
    ``(H - Q w) . (H'w - Hw')`` (degree 3n-1) is used. Roots come from the Bernstein root finder.
    """
    q = as_array(point, "point", ndim=1)
    if q.size not in (2, 3):
        raise GeometryError(f"point: expected 2 or 3 coordinates, got {q.size}")
    return float(distances_to_curve(curve, q[None, :2])[0])


def distances_to_curve(curve, points, below=None):
    """:func:`distance_to_curve` for many points (M, 2) at once: ``(M,)`` exact distances.

    ``below`` (optional): only whether each distance is at least ``below`` is wanted. Then a point whose
    samples already come nearer than ``below`` and a piece whose box lies at ``below`` or farther are not
    solved: a returned distance under ``below`` is an upper bound of the true one (a point of the curve
    nearer than ``below``), one at or above it means the true distance is at least ``below`` (it is not
    always the exact value), so ``result >= below`` decides as the exact distances do.

    The Bézier pieces are extracted once; a piece is solved for a point only when the distance to its
    control points' bounding box (a lower bound: the convex hull property, weights > 0) is within the best
    distance found so far from samples of the curve (an upper bound), so a point usually solves one or two
    pieces of a long B-spline instead of all of them.
    """
    q = as_array(points, "points", ndim=2)
    if q.shape[1] not in (2, 3):
        raise GeometryError(f"points: expected 2 or 3 coordinates a point, got {q.shape[1]}")
    q = q[:, :2]
    curve = planar(curve)[0]
    H = extract_homogeneous(curve)[0] if isinstance(curve, BSplineCurve) else curve.homogeneous()[None]
    pts = H[:, :, :2] / H[:, :, 2:]
    lo, hi = pts.min(axis=1), pts.max(axis=1)
    us = np.linspace(0.0, 1.0, 9)
    sh = np.einsum("uk,skd->sud", bn.basis(H.shape[1] - 1, us), H)
    samples = (sh[:, :, :2] / sh[:, :, 2:]).reshape(-1, 2)
    best = np.empty(len(q))
    for s0 in range(0, len(q), 256):
        qq = q[s0:s0 + 256]
        best[s0:s0 + 256] = np.sqrt(((qq[:, None, :] - samples[None]) ** 2).sum(axis=2).min(axis=1))
    gap = np.maximum(np.maximum(lo[None] - q[:, None], q[:, None] - hi[None]), 0.0)
    lower = np.sqrt((gap ** 2).sum(axis=2))                  # (M, pieces)
    if below is None:
        mm, kk = np.nonzero(lower <= best[:, None])
    else:   # a piece with box distance >= below cannot bring the distance under below
        mm, kk = np.nonzero((lower < below) & (best[:, None] >= below))
    if curve.weights is None or np.ptp(curve.weights) == 0:
        # All pairs at once (a piece pruned here has distance >= its box's, above the samples' best).
        dist, ok = _foot_distances(pts, kk, q[mm])
        np.minimum.at(best, mm[ok], dist[ok])
        mm, kk = mm[~ok], kk[~ok]
    pieces = base_pieces(curve) if mm.size else []      # the exact piece by piece solve, where still needed
    for m, k in zip(mm, kk):
        best[m] = min(best[m], _piece_distance(pieces[k], q[m]))
    return best


def _power_matrix(n):
    """``M`` with ``a = M b``: power-basis coefficients of a degree-n Bernstein polynomial on [0, 1]
    (``a_k = C(n, k) sum_i (-1)^(k-i) C(k, i) b_i``, §2.15)."""
    m = np.zeros((n + 1, n + 1))
    for k in range(n + 1):
        for i in range(k + 1):
            m[k, i] = math.comb(n, k) * math.comb(k, i) * (-1) ** (k - i)
    return m


def _foot_distances(points, piece, q):
    """Distances from ``q[j]`` (J, 2) to polynomial Bézier pieces ``points[piece[j]]`` ((K, n+1, 2)) in one
    batch: the foot-point condition ``(P(u) - q) . P'(u) = 0`` in power form (degree 2n - 1), its roots as
    the eigenvalues of stacked companion matrices, one Newton step on them, and the ends u = 0, 1.

    Every candidate is a point of the piece, so the minimum is never below the true distance; every real
    root in [0, 1] is a candidate (eigenvalues near the real axis are kept, their real part clipped), so it
    is the true distance to rounding. Returns ``(distances, ok)``: ``ok`` False where the leading
    coefficient is too small for a companion matrix (those go through :func:`_piece_distance`).
    """
    n = points.shape[1] - 1
    a = np.einsum("ki,sid->skd", _power_matrix(n), points)[piece]      # (J, n+1, 2)
    r = a.copy()
    r[:, 0] -= q
    da = a[:, 1:] * np.arange(1, n + 1)[None, :, None]                 # P' in power form
    deg = 2 * n - 1
    f = np.zeros((piece.size, deg + 1))
    for i in range(n + 1):
        for j in range(n):
            f[:, i + j] += np.einsum("jd,jd->j", r[:, i], da[:, j])
    top = f[:, -1]
    ok = np.abs(top) > 1e-9 * np.abs(f).max(axis=1)
    cand = [np.zeros((piece.size, 1)), np.ones((piece.size, 1))]
    if deg >= 1 and ok.any():
        comp = np.zeros((piece.size, deg, deg))
        comp[:, 1:, :-1] = np.eye(deg - 1)[None]
        comp[:, :, -1] = -f[:, :-1] / np.where(ok, top, 1.0)[:, None]
        ev = np.linalg.eigvals(np.where(ok[:, None, None], comp, 0.0))
        near = (np.abs(ev.imag) < 0.1) & (ev.real > -0.1) & (ev.real < 1.1)
        u = np.clip(np.where(near, ev.real, 0.0), 0.0, 1.0)
        fu = polyval(f, u)
        dfu = polyval(f[:, 1:] * np.arange(1, deg + 1)[None], u)
        step = np.where(dfu != 0, fu / np.where(dfu != 0, dfu, 1.0), 0.0)
        cand += [u, np.clip(u - step, 0.0, 1.0)]
    u = np.concatenate(cand, axis=1)                                   # (J, C)
    pts = np.stack([polyval(a[:, :, 0], u), polyval(a[:, :, 1], u)], axis=2)
    dist = np.sqrt(((pts - q[:, None, :]) ** 2).sum(axis=2)).min(axis=1)
    return dist, ok | (deg < 1)


def polyval(c, u):
    """Horner's rule for power-basis rows ``c`` (J, k) at parameters ``u`` (J, C)."""
    out = np.broadcast_to(c[:, -1:], u.shape).copy()
    for j in range(c.shape[1] - 2, -1, -1):
        out = out * u + c[:, j:j + 1]
    return out


def _piece_distance(piece, q):
    h = piece.h
    rel = [h[:, 0] - q[0] * h[:, 2], h[:, 1] - q[1] * h[:, 2]]
    f = poly_add(mul(rel[0], piece.D[0]), mul(rel[1], piece.D[1]))
    us = np.concatenate([[0.0, 1.0], roots01(f) if np.abs(f).max() > 0 else []])
    pts = bn.project(bn.evaluate(h, us))
    return float(np.linalg.norm(pts - q, axis=1).min())



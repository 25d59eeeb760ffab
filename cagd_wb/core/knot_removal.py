"""Knot removal (seed §11.1, example 4): fewer knots, the curve kept within a proven tolerance.

Removing one copy of the knot ``u`` from the knot vector ``k`` gives the reduced vector ``k'``. Knot insertion
of ``u`` into a curve on ``k'`` (Boehm, §6.7) is linear, ``P = A Q``: the points before the affected block are
copied, those after it shifted by one, and the ``p - s + 1`` points in between (``s`` the multiplicity of
``u``) are blends ``P_j = (1 - a_j) Q_(j-1) + a_j Q_j``. That block has one equation more than unknowns, so a
removal is exact exactly when the block is consistent (the knot was inserted); otherwise the ``Q`` solve it in
the least-squares sense (smaller residuals than solving from both ends inwards, Tiller's algorithm).

The bound
---------
Insert ``u`` back into the reduced curve: it lies on ``k`` again with points ``A Q``, so the difference of the
two curves is the B-spline on ``k`` with control points ``P - A Q``. B-splines are nonnegative and sum to one,
so ``max_t |C(t) - C'(t)| <= max_j |P_j - (A Q)_j|`` (convex hull). The residual is computed in interval
arithmetic (:class:`cagd_wb.core.interval.Interval`) from the float ``Q``, so the bound holds for the curves
exactly as stored. For rational curves the residual is homogeneous, ``D = H - H'``, and
``C - C' = (D_xyz - C' D_w) / W`` gives ``|C - C'| <= max|D| (1 + max|P'|) / min w`` (Piegl-Tiller (5.30)).
Several removals add their bounds (triangle inequality).
"""
import numpy as np

from cagd_wb.core.bspline import BSplineCurve, BSplineSurface
from cagd_wb.core.interval import Interval
from cagd_wb.core.validate import as_count, as_real, as_tolerance
from cagd_wb.errors import KnotVectorError


def _remove_once(k, p, h, u):
    """One copy of ``u`` out of knots ``k`` for homogeneous points ``h`` (n, ...): ``(k', Q, residual)``.

    With ``i`` the last index of ``k'`` with ``k'_i <= u`` and ``s`` the multiplicity of ``u`` in ``k'``,
    insertion reads ``P_j = Q_j`` (j <= i-p), ``P_j = Q_(j-1)`` (j >= i-s+1) and the blends
    ``P_j = (1 - a_j) Q_(j-1) + a_j Q_j`` for j = i-p+1..i-s: p-s equations in the p-s-1 unknowns
    ``Q_(i-p+1)..Q_(i-s-1)``, solved by least squares. ``residual`` bounds ``max_j |P_j - (A Q)_j|``.
    """
    idx = int(np.flatnonzero(k == u)[-1])
    kr = np.delete(k, idx)
    s = int(np.sum(kr == u))
    i = int(np.searchsorted(kr, u, side="right") - 1)
    rows = np.arange(i - p + 1, i - s + 1)
    unknown = np.arange(i - p + 1, i - s)
    n = h.shape[0]
    shape = h.shape[1:]
    flat = h.reshape(n, -1)
    q = np.empty((n - 1, flat.shape[1]))
    q[: i - p + 1] = flat[: i - p + 1]
    q[i - s:] = flat[i - s + 1:]
    a = (u - kr[rows]) / (kr[rows + p] - kr[rows])
    mat = np.zeros((rows.size, unknown.size))
    rhs = flat[rows].copy()
    for r, j in enumerate(rows):
        for qi, coef in ((j - 1, 1.0 - a[r]), (j, a[r])):
            if unknown.size and unknown[0] <= qi <= unknown[-1]:
                mat[r, qi - unknown[0]] += coef
            else:
                rhs[r] -= coef * q[qi]
    if unknown.size:
        q[unknown] = np.linalg.lstsq(mat, rhs, rcond=None)[0]
    res = _block_residual(kr, p, u, rows, flat, q)
    return kr, q.reshape((n - 1,) + shape), res


def _block_residual(kr, p, u, rows, flat, q):
    """Upper bound of ``max_j |P_j - ((1 - a_j) Q_(j-1) + a_j Q_j)|`` over the block, outward rounded."""
    lo, hi = kr[rows], kr[rows + p]
    a = (Interval(u) - Interval(lo)) / (Interval(hi) - Interval(lo))
    a = a[:, None]
    diff = Interval(flat[rows]) - ((1.0 - a) * Interval(q[rows - 1]) + a * Interval(q[rows]))
    return float((diff * diff).sum(axis=1).sqrt().hi.max())


def _check_knot(k, p, u, domain, name="u"):
    u = as_real(u, name, error=KnotVectorError)
    a, b = domain
    if not a < u < b:
        raise KnotVectorError(f"{name}: {u:g} is not an interior knot (domain [{a:g}, {b:g}])")
    mult = int(np.sum(k == u))
    if mult == 0:
        raise KnotVectorError(f"{name}: {u:g} is not a knot of this B-spline")
    return u, mult


def _euclidean_factor(weights, points):
    """``(1 + max|P'|) / min w``: homogeneous residual to Euclidean distance for rational curves (5.30)."""
    if weights is None:
        return 1.0
    return (1.0 + float(np.abs(points).max())) / float(np.min(weights))


def _exact_tol(points, weights, num):
    """What rounding explains: 64 ulps of the coordinates a removal (a few roundings in each of the p blends
    of Boehm's algorithm and in the least-squares solve), times the rational factor of (5.30)."""
    scale = 1.0 + float(np.abs(points).max())
    factor = 1.0 if weights is None else scale / float(np.min(weights))
    return 64 * np.finfo(float).eps * scale * factor * num


def remove_knot(curve, u, num=1, tol=None):
    """Remove the interior knot ``u`` up to ``num`` times from a :class:`BSplineCurve` within ``tol``.

    Returns ``(curve, removed, bound)``: the reduced curve, how many copies went (0..num, stopping at the
    first that would exceed ``tol`` in total), and a proven bound on ``max_t |C(t) - C'(t)|``.
    ``tol=None`` allows only what rounding explains (the removal is exact: the knot was inserted).
    """
    k, p = curve.knots, curve.degree
    u, mult = _check_knot(k, p, u, curve.domain)
    num = as_count(num, "num", minimum=1, maximum=mult)
    tol = _exact_tol(curve.points, curve.weights, num) if tol is None else as_tolerance(tol, "tol")
    h = curve.homogeneous()
    total, removed = 0.0, 0
    out = curve
    for _ in range(num):
        kr, q, res = _remove_once(k, p, h, u)
        w = None if curve.weights is None else q[:, -1]
        if w is not None and np.any(w <= 0):
            break
        pts = q[:, :-1] if w is None else q[:, :-1] / w[:, None]
        # (5.30) divides by the weight function of the curve before this step (h's last column), which is
        # at least its smallest weight; the new weights enter through max|P'| only, min taken too for safety.
        step = res * _euclidean_factor(w if w is None else min(float(w.min()), float(h[:, -1].min())), pts)
        if total + step > tol:
            break
        total += step
        removed += 1
        k, h = kr, q
        out = BSplineCurve(p, kr, pts, w)
    return out, removed, total


def remove_knots(curve, tol):
    """Remove every interior knot copy that fits into the budget ``tol`` (greedy, cheapest first).

    Returns ``(curve, removed, bound)`` with ``bound`` the proven total deviation (sum of the steps).
    """
    tol = as_tolerance(tol, "tol")
    total, removed = 0.0, 0
    while True:
        a, b = curve.domain
        cands = np.unique(curve.knots[(curve.knots > a) & (curve.knots < b)])
        best = None
        for u in cands:
            c, r, step = remove_knot(curve, float(u), 1, tol - total)
            if r and (best is None or step < best[1]):
                best = (c, step)
        if best is None:
            return curve, removed, total
        curve, total, removed = best[0], total + best[1], removed + 1


def _surface_remove(surface, u, num, tol, axis):
    """Remove a u (axis 0) or v (axis 1) knot from a surface: one least-squares solve for all rows at once."""
    name = "u" if axis == 0 else "v"
    k = surface.knots_u if axis == 0 else surface.knots_v
    p = surface.degree_u if axis == 0 else surface.degree_v
    dom = surface.domain[axis]
    u, mult = _check_knot(k, p, u, dom, name)
    num = as_count(num, "num", minimum=1, maximum=mult)
    tol = _exact_tol(surface.points, surface.weights, num) if tol is None else as_tolerance(tol, "tol")
    h = surface.homogeneous()
    if axis == 1:
        h = np.swapaxes(h, 0, 1)
    total, removed, out = 0.0, 0, surface
    wmin = None if surface.weights is None else float(surface.weights.min())  # None: polynomial
    for _ in range(num):
        kr, q, res = _remove_once(k, p, h, u)
        w = q[..., -1]
        if surface.is_rational and np.any(w <= 0):
            break
        pts = q[..., :-1] if not surface.is_rational else q[..., :-1] / w[..., None]
        factor = 1.0 if wmin is None else \
            (1.0 + float(np.abs(pts).max())) / min(float(h[..., -1].min()), float(w.min()))
        if total + res * factor > tol:
            break
        total += res * factor
        removed += 1
        k, h = kr, q
        pts_s = pts if axis == 0 else np.swapaxes(pts, 0, 1)
        w_s = None if not surface.is_rational else (w if axis == 0 else np.swapaxes(w, 0, 1))
        ku, kv = (kr, surface.knots_v) if axis == 0 else (surface.knots_u, kr)
        out = BSplineSurface(surface.degree_u, surface.degree_v, ku, kv, pts_s, w_s)
    return out, removed, total


def remove_knot_u(surface, u, num=1, tol=None):
    """Remove the interior u knot ``u`` up to ``num`` times from a :class:`BSplineSurface`.

    Returns ``(surface, removed, bound)`` as :func:`remove_knot` does.
    """
    return _surface_remove(surface, u, num, tol, 0)


def remove_knot_v(surface, v, num=1, tol=None):
    """Remove the interior v knot ``v`` up to ``num`` times from a :class:`BSplineSurface`.

    Returns ``(surface, removed, bound)`` as :func:`remove_knot` does.
    """
    return _surface_remove(surface, v, num, tol, 1)


def require_removed(result, num, u, tol, name="u"):
    """The reduced object of ``result`` when all ``num`` copies went, else a :class:`KnotVectorError`."""
    obj, removed, bound = result
    if removed < num:
        raise KnotVectorError(f"{name}: knot {u:g} can be removed {removed} of {num} times within "
                              f"tol = {tol if tol is not None else 'rounding'}; the next removal would "
                              f"move the {'curve' if isinstance(obj, BSplineCurve) else 'surface'} further")
    return obj

"""Positive weights for exact B-spline and Bézier forms of a T-spline (issue 13, item 3).

A T-spline whose denominator ``sum_i w_i B_i`` (15.7) is positive on the domain can still give a B-spline
or Bézier coefficient with weight <= 0 (a tensor function that no blending function covers). Knot insertion
(Boehm, §6.7) is exact and its coefficients converge to the values of the function over ever shorter spans,
so inserting knots in the support of such a coefficient makes every weight positive after finitely many
steps. Only where the denominator itself is <= 0 does that fail, and then :class:`GeometryError` says where.
"""
import numpy as np

from cagd_wb.core.bspline import BSplineCurve, BSplineSurface
from cagd_wb.errors import ConvergenceError, GeometryError

MAX_INSERTIONS = 200  # knots added to one patch before giving up (each halves a span of a bad coefficient)


def _insert(degree, knots, H, x):
    """Knot ``x`` into the first axis of the homogeneous net ``H`` (a curve of dimension H[0].size)."""
    n = H.shape[0]
    c = BSplineCurve(degree, knots, H.reshape(n, -1)).insert_knot(float(x))
    return np.asarray(c.knots, dtype=float), np.asarray(c.points, dtype=float).reshape((-1,) + H.shape[1:])


def _split_point(knots, degree, i):
    """Midpoint of the widest nonempty span in the support ``[knots[i], knots[i+p+1]]``."""
    k = knots[i:i + degree + 2]
    w = np.diff(k)
    m = int(np.argmax(w))
    return 0.5 * (k[m] + k[m + 1]) if w[m] > 0 else None


def denominator_check(p, q, ku, kv, H, i, j):
    """Raise :class:`GeometryError` when the denominator is <= 0 somewhere in the support of coefficient
    ``(i, j)`` (sampled on a 9 x 9 grid over each nonempty span)."""
    w = H[..., 3]
    srf = BSplineSurface(p, q, ku, kv, np.zeros(w.shape + (1,)) + w[..., None])  # polynomial: the denominator
    su = np.unique(ku[i:i + p + 2])
    sv = np.unique(kv[j:j + q + 2])
    (u0, u1), (v0, v1) = srf.domain
    us = np.unique(np.concatenate([np.linspace(a, b, 9) for a, b in zip(su[:-1], su[1:])]))
    vs = np.unique(np.concatenate([np.linspace(a, b, 9) for a, b in zip(sv[:-1], sv[1:])]))
    us, vs = us[(us >= u0) & (us <= u1)], vs[(vs >= v0) & (vs <= v1)]
    if us.size == 0 or vs.size == 0:
        return
    U, V = np.meshgrid(us, vs, indexing="ij")
    d = srf.evaluate(U.ravel(), V.ravel())[:, 0]
    if d.min() <= 0:
        k = int(np.argmin(d))
        raise GeometryError(f"the denominator of (15.7) is {d[k]:.3g} <= 0 at (s, t) = ({U.ravel()[k]:g}, "
                            f"{V.ravel()[k]:g}): no knot insertion can give positive weights there")


def positive_weights(p, q, ku, kv, H, where="patch"):
    """``(ku, kv, H)`` with knots inserted until every weight ``H[..., 3]`` is > 0 (same surface)."""
    ku, kv, H = np.asarray(ku, dtype=float), np.asarray(kv, dtype=float), np.asarray(H, dtype=float)
    for _ in range(MAX_INSERTIONS):
        w = H[..., 3]
        bad = np.argwhere(w <= 0)
        if bad.size == 0:
            return ku, kv, H
        i, j = (int(x) for x in bad[0])
        denominator_check(p, q, ku, kv, H, i, j)
        x = _split_point(ku, p, i)
        y = _split_point(kv, q, j)
        if x is None and y is None:
            raise GeometryError(f"{where}: control point ({i}, {j}) has weight {w[i, j]:g} and an empty support")
        if x is not None:
            ku, H = _insert(p, ku, H, x)
        if y is not None:
            kv, Ht = _insert(q, kv, np.swapaxes(H, 0, 1), y)
            H = np.swapaxes(Ht, 0, 1)
    raise ConvergenceError(f"{where}: weights still <= 0 after {MAX_INSERTIONS} knot insertions")

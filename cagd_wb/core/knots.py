"""Knot vectors and the B-spline basis (seed ch. 6): validation, clamped knots, the Cox-de Boor recurrence
(§6.2) and its derivatives, knot intervals (§6.6), knot insertion in homogeneous coordinates (§6.9) and the
blossom of one segment (§6.11).

The low-level layer under :class:`cagd_wb.core.bspline.BSplineCurve` and
:class:`cagd_wb.core.bspline_surface.BSplineSurface`; every name here is re-exported by
:mod:`cagd_wb.core.bspline`.
"""

import numpy as np

from cagd_wb.core.validate import (
    as_array,
    as_count,
    as_degree,
    as_interval,
    as_order,
    as_points,
    as_real,
    as_weights,
    check_array_size,
)
from cagd_wb.errors import GeometryError, KnotVectorError

EPS = np.finfo(float).eps



def validate_points(points, min_rows=1, name="points"):
    """Control points ``(n+1, dim)`` (:func:`cagd_wb.core.validate.as_points`)."""
    return as_points(points, name, min_rows=min_rows)


def validate_weights(weights, count, name="weights"):
    """Positive finite weights (:func:`cagd_wb.core.validate.as_weights`)."""
    return as_weights(weights, count, name)


# --- knot vectors ---------------------------------------------------------------------------------
def validate_knots(knots, degree, count, what="knots"):
    """Check a full knot vector for ``count`` control points of ``degree``; names the first fault."""
    degree = as_degree(degree, "degree", minimum=1)
    k = as_array(knots, what, finite=False)
    if k.ndim != 1:
        raise KnotVectorError(f"{what}: must be one-dimensional, got shape {k.shape}")
    if count < degree + 1:
        raise GeometryError(f"degree {degree} needs at least {degree + 1} control points, got {count}")
    if k.size != count + degree + 1:
        raise KnotVectorError(f"{what}: has {k.size} knots; {count} control points of degree {degree} "
                              f"need {count + degree + 1}")
    if not np.all(np.isfinite(k)):
        raise KnotVectorError(f"{what}: knot {int(np.argwhere(~np.isfinite(k))[0][0])} is not finite")
    dec = np.flatnonzero(np.diff(k) < 0)
    if dec.size:
        i = int(dec[0]) + 1
        raise KnotVectorError(f"{what}: decreases at index {i} ({k[i]:g} < {k[i - 1]:g})")
    if k[degree] >= k[count]:
        raise KnotVectorError(f"{what}: has an empty domain [t_{degree}, t_{count}]")
    # A knot of multiplicity > p+1 inside would break the curve into unrelated pieces.
    vals, mult = np.unique(k, return_counts=True)
    if np.any(mult > degree + 1):
        bad = vals[np.argmax(mult > degree + 1)]
        raise KnotVectorError(f"{what}: knot {bad:g} has multiplicity {mult.max()} > degree + 1 = {degree + 1}")
    return k


def clamped_knots(degree, count, interior=None, domain=(0.0, 1.0)):
    """Clamped knot vector (Bézier end conditions, §6.6) with uniform or given interior knots."""
    degree = as_degree(degree, "degree", minimum=1)
    count = as_count(count, "count", degree + 1, error=GeometryError)
    a, b = _domain(domain)
    if interior is not None:
        interior = as_array(interior, "interior", ndim=1)
    if interior is None:
        interior = np.linspace(a, b, count - degree + 1)[1:-1]
    return np.concatenate([np.full(degree + 1, a), np.asarray(interior, float), np.full(degree + 1, b)])


def _domain(domain, name="domain"):
    return as_interval(domain, name)


def find_span(knots, degree, u):
    """Index ``i`` with ``t_i <= u < t_(i+1)`` in ``[p, n]`` (the last span includes the domain's end)."""
    knots = np.asarray(knots)
    n = knots.size - degree - 2
    span = np.clip(np.searchsorted(knots, u, side="right") - 1, degree, n)
    # At the domain's end (and only there) the span found can be empty; take the last nonempty one.
    empty = knots[span] == knots[span + 1]
    if np.any(empty):
        back = np.clip(np.searchsorted(knots, u, side="left") - 1, degree, n)
        span = np.where(empty, back, span)
    return span


def basis_funs(knots, degree, span, u):
    """Nonzero basis functions ``N_(span-p..span),p(u)``, shape ``(len(u), p+1)`` (Cox-de Boor, §6.14.3)."""
    u = np.atleast_1d(np.asarray(u, dtype=float))
    span = np.atleast_1d(span)
    m = u.size
    n = np.zeros((m, degree + 1))
    n[:, 0] = 1.0
    left = np.empty((m, degree + 1))
    right = np.empty((m, degree + 1))
    for j in range(1, degree + 1):
        left[:, j] = u - knots[span + 1 - j]
        right[:, j] = knots[span + j] - u
        saved = np.zeros(m)
        for r in range(j):
            # N/denom could overflow on a tiny span; right/denom and left/denom lie in [0, 1].
            denom = right[:, r + 1] + left[:, j - r]
            nz = denom != 0
            a = np.divide(right[:, r + 1], denom, out=np.zeros(m), where=nz)
            b = np.divide(left[:, j - r], denom, out=np.zeros(m), where=nz)
            nr = n[:, r].copy()
            n[:, r] = saved + a * nr
            saved = b * nr
        n[:, j] = saved
    return n


def ders_basis_funs(knots, degree, span, u, k):
    """Basis functions and their derivatives up to order k: shape ``(k+1, len(u), p+1)``.

    The derivative of a B-spline basis function is a difference of lower-degree ones (§6.10); orders
    above the degree are zero (the array is allocated, so k is bounded by the memory limit).
    """
    k = as_order(k, "k")
    u = np.atleast_1d(np.asarray(u, dtype=float))
    check_array_size((k + 1, u.size, degree + 1), "ders_basis_funs")
    span = np.atleast_1d(span)
    m, p = u.size, degree
    ndu = np.zeros((p + 1, p + 1, m))
    ndu[0, 0] = 1.0
    left = np.empty((p + 1, m))
    right = np.empty((p + 1, m))
    for j in range(1, p + 1):
        left[j] = u - knots[span + 1 - j]
        right[j] = knots[span + j] - u
        saved = np.zeros(m)
        for r in range(j):
            ndu[j, r] = right[r + 1] + left[j - r]
            nz = ndu[j, r] != 0
            a = np.divide(right[r + 1], ndu[j, r], out=np.zeros(m), where=nz)
            b = np.divide(left[j - r], ndu[j, r], out=np.zeros(m), where=nz)
            ndu[r, j] = saved + a * ndu[r, j - 1]
            saved = b * ndu[r, j - 1]
        ndu[j, j] = saved
    ders = np.zeros((k + 1, m, p + 1))
    for j in range(p + 1):
        ders[0, :, j] = ndu[j, p]
    for r in range(p + 1):
        s1, s2 = 0, 1
        a = np.zeros((2, p + 1, m))
        a[0, 0] = 1.0
        for kk in range(1, min(k, p) + 1):
            d = np.zeros(m)
            rk, pk = r - kk, p - kk
            if r >= kk:
                a[s2, 0] = np.divide(a[s1, 0], ndu[pk + 1, rk], out=np.zeros(m), where=ndu[pk + 1, rk] != 0)
                d = a[s2, 0] * ndu[rk, pk]
            j1 = 1 if rk >= -1 else -rk
            j2 = kk - 1 if r - 1 <= pk else p - r
            for j in range(j1, j2 + 1):
                den = ndu[pk + 1, rk + j]
                a[s2, j] = np.divide(a[s1, j] - a[s1, j - 1], den, out=np.zeros(m), where=den != 0)
                d += a[s2, j] * ndu[rk + j, pk]
            if r <= pk:
                a[s2, kk] = np.divide(-a[s1, kk - 1], ndu[pk + 1, r], out=np.zeros(m), where=ndu[pk + 1, r] != 0)
                d += a[s2, kk] * ndu[r, pk]
            ders[kk, :, r] = d
            s1, s2 = s2, s1
    fac = float(p)
    for kk in range(1, k + 1):
        ders[kk] *= fac
        fac *= p - kk
    return ders


def basis_matrix(knots, degree, count, u, k=0):
    """Dense matrix of the k-th derivatives of all ``count`` basis functions at ``u``: ``(len(u), count)``."""
    k = as_order(k, "k")
    u = np.atleast_1d(np.asarray(u, dtype=float))
    check_array_size((u.size, count), "basis_matrix")
    if k > degree:
        return np.zeros((u.size, count))
    span = find_span(knots, degree, u)
    vals = ders_basis_funs(knots, degree, span, u, k)[k] if k else basis_funs(knots, degree, span, u)
    out = np.zeros((u.size, count))
    cols = span[:, None] - degree + np.arange(degree + 1)[None, :]
    np.put_along_axis(out, cols, vals, axis=1)
    return out


def knot_intervals(knots):
    """Knot-interval form (§6.13): the differences ``d_i = t_(i+1) - t_i``."""
    return np.diff(as_array(knots, "knots", ndim=1))


def knots_from_intervals(intervals, start=0.0):
    """The knot vector whose knot intervals are ``intervals`` (§6.13), starting at ``start``."""
    d = as_array(intervals, "intervals", ndim=1)
    if np.any(d < 0):
        raise KnotVectorError(f"intervals: knot interval {int(np.argmax(d < 0))} is negative")
    return as_real(start, "start") + np.concatenate([[0.0], np.cumsum(d)])


def insert_homogeneous(knots, degree, ctrl, u, r):
    """Boehm knot insertion (§6.7) of ``u`` r times into homogeneous control points ``ctrl`` (any trailing shape)."""
    k = np.asarray(knots, dtype=float)
    p = degree
    for _ in range(r):
        s = int(np.sum(k == u))
        if s >= p:
            raise KnotVectorError(f"r: knot {u:g} already has multiplicity {s}; a B-spline of degree {p} "
                                  f"allows at most {p}")
        i = int(np.searchsorted(k, u, side="right") - 1)
        # New points Q_j = (1-a_j) P_(j-1) + a_j P_j, a_j = (u - t_j)/(t_(j+p) - t_j), j = i-p+1..i-s;
        # P_0..P_(i-p) and P_(i-s)..P_n are kept.
        j = np.arange(i - p + 1, i - s + 1)
        alpha = (u - k[j]) / (k[j + p] - k[j])
        alpha = alpha.reshape((-1,) + (1,) * (ctrl.ndim - 1))
        new = (1 - alpha) * ctrl[j - 1] + alpha * ctrl[j]
        ctrl = np.concatenate([ctrl[: i - p + 1], new, ctrl[i - s:]], axis=0)
        k = np.insert(k, i + 1, u)
    return k, ctrl


def widest_span(knots, degree, lo, hi):
    """The nonempty span of the domain overlapping [lo, hi] the most (the widest if none overlaps).

    Blossoms may be evaluated through any span a control point influences, but a short span makes the
    de Boor steps extrapolate with factors of (span width)^-1: the widest one is the stable choice.
    """
    k = np.asarray(knots)
    n = k.size - degree - 2
    s = np.arange(degree, n + 1)
    overlap = np.minimum(k[s + 1], hi) - np.maximum(k[s], lo)
    width = k[s + 1] - k[s]
    score = np.where(width > 0, np.where(overlap > 0, overlap, -1.0 / (1.0 + width)), -np.inf)
    return int(s[np.argmax(score)])


def blossom_segment(knots, degree, ctrl, span, args):
    """Blossom (§6.11) of the polynomial segment on ``[t_span, t_(span+1)]`` at the p arguments ``args``.

    The de Boor recursion with a different argument on each level: level r uses ``args[r-1]``.
    """
    p = degree
    d = ctrl[span - p: span + 1].astype(float).copy()
    for r in range(1, p + 1):
        u = args[r - 1]
        for j in range(p, r - 1, -1):
            i = span - p + j
            den = knots[i + p - r + 1] - knots[i]
            a = 0.0 if den == 0 else (u - knots[i]) / den
            d[j] = (1 - a) * d[j - 1] + a * d[j]
    return d[p]



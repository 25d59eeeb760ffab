"""Intersections to the last bit: error-free transformations, compensated de Casteljau, Newton polishing.

The seed's error model (13.5) says that each floating point operation is exact up to a factor ``1 + eta[i]``.
The rounding error of a sum or a product is itself a floating point number and can be computed exactly
(Knuth's ``TwoSum``, Dekker's ``TwoProduct``). Carrying those errors through de Casteljau's algorithm (2.4)
gives the *compensated* de Casteljau algorithm (Jiang, Li, Luo, Zhang, "Accurate evaluation of polynomials in
Bernstein form", 2010; after Graillat, Langlois, Louvet's compensated Horner scheme): its value is as accurate as if
it had been computed in twice the working precision and then rounded, i.e. the error is
``eps |p(t)| + O(eps^2) sum |b_i| B_i(t)`` instead of ``O(eps) sum |b_i| B_i(t)`` (13.6)-(13.8).

At a transversal intersection the residual ``c1(s) - c2(t)`` passes through zero; in plain double its rounding
noise ``~ eps * size`` moves the Newton root by ``eps * size / (|c'| sin(angle))``: 1e4 ULP at a shallow crossing
of 1e-4 rad. With the compensated residual the noise is ``~ eps^2 * size * cond`` and Newton's method lands
within about one ULP of the exact root (:func:`polish`).

Public names: :func:`two_sum`, :func:`two_product`, :func:`compensated_de_casteljau`, :func:`homogeneous_residual`,
:func:`polish`, :func:`polish_on_end`, :func:`residual_norm`.
"""
import numpy as np

from cagd_wb.core.intersect.layout import evaluate_d1

#: Veltkamp's splitting constant 2^27 + 1 for Dekker's TwoProduct without a fused multiply-add.
_SPLIT = 134217729.0


def two_sum(a, b):
    """``(x, y)`` with ``x = fl(a + b)`` and ``x + y = a + b`` exactly (Knuth's TwoSum, 6 flops)."""
    x = a + b
    z = x - a
    y = (a - (x - z)) + (b - z)
    return x, y


def _split(a):
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def two_product(a, b):
    """``(x, y)`` with ``x = fl(a * b)`` and ``x + y = a * b`` exactly (Dekker's TwoProduct; no underflow or
    overflow assumed, i.e. ``|a b| < 1e300`` and not subnormal)."""
    x = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    y = al * bl - (((x - ah * bh) - al * bh) - ah * bl)
    return x, y


def compensated_de_casteljau(b, t):
    """Compensated de Casteljau: ``(value, error)`` of the Bernstein polynomials ``b`` (n+1, ...) at ``t``.

    ``b`` holds coefficients along axis 0 (further axes are independent polynomials, e.g. coordinates or a
    stack); ``t`` broadcasts against ``b[0]``. ``value + error`` is the polynomial's value to about twice the
    working precision; ``value`` alone is plain de Casteljau (2.4). ``1 - t`` is split exactly by TwoSum,
    so parameters near 1 lose nothing either.
    """
    b = np.asarray(b, dtype=float)
    t = np.asarray(t, dtype=float)
    r, rho = two_sum(1.0, -t)  # 1 - t = r + rho exactly
    t = t[None]  # broadcasts against b[0]
    r, rho = r[None], rho[None]
    val = b + 0.0 * t
    err = np.zeros_like(val)
    for _ in range(b.shape[0] - 1):  # one level of (2.4) at a time, every i at once
        s, p1 = two_product(r, val[:-1])
        v, p2 = two_product(t, val[1:])
        x, sig = two_sum(s, v)
        err = (p1 + p2 + sig + rho * val[:-1]) + r * err[:-1] + t * err[1:]
        val = x
    return val[0], err[0]


def _dd_product(ah, al, bh, bl):
    x, y = two_product(ah, bh)
    return x, y + (ah * bl + al * bh)


def homogeneous_residual(h1, h2, s, t):
    """``F = X1(s) W2(t) - X2(t) W1(s)`` (2, k) to about twice the working precision, as ``(hi, lo)``.

    ``h1``, ``h2`` are homogeneous control points ``(n+1, 3)`` (``w x, w y, w``); ``F`` vanishes exactly where
    the rational curves meet, and for polynomial curves it is ``c1(s) - c2(t)``.
    """
    v1, e1 = compensated_de_casteljau(h1[:, :, None], np.asarray(s, float)[None, :])
    v2, e2 = compensated_de_casteljau(h2[:, :, None], np.asarray(t, float)[None, :])
    polynomial = np.all(h1[:, 2] == 1.0) and np.all(h2[:, 2] == 1.0)
    if polynomial:
        hi, lo = two_sum(v1[:2], -v2[:2])
        return hi, lo + (e1[:2] - e2[:2])
    a_h, a_l = _dd_product(v1[:2], e1[:2], v2[2:3], e2[2:3])
    b_h, b_l = _dd_product(v2[:2], e2[:2], v1[2:3], e1[2:3])
    hi, lo = two_sum(a_h, -b_h)
    return hi, lo + (a_l - b_l)


def _point_and_tangent(h, u):
    """Cartesian points (2, k), first derivatives (2, k) and weights (k,) of the homogeneous Bézier ``h`` at
    ``u`` (k,) (:func:`~cagd_wb.core.intersect.layout.evaluate_d1` on k copies of the curve)."""
    return evaluate_d1(np.broadcast_to(h.T[:, :, None], h.T.shape + (u.size,)), u)


def polish(h1, h2, s, t, steps=6):
    """Newton's method on ``c1(s) = c2(t)`` with the compensated residual: ``(s, t)`` arrays, kept in [0, 1].

    The Jacobian is the plain double one (its error only slows convergence); the residual is
    :func:`homogeneous_residual` divided by ``W1 W2``, which is ``c1(s) - c2(t)`` where they meet. Iterates
    until the step no longer moves either parameter (at most ``steps`` times). Candidates with parallel
    tangents (a singular Jacobian) are left as they are. (:func:`polish_stack` with one pair.)
    """
    s = np.array(s, dtype=float, copy=True).ravel()
    t = np.array(t, dtype=float, copy=True).ravel()
    H1 = np.broadcast_to(h1, (s.size,) + h1.shape)
    H2 = np.broadcast_to(h2, (s.size,) + h2.shape)
    return polish_stack(H1, H2, s, t, np.zeros(s.size, dtype=int), steps)


def residual_norm(h1, h2, s, t):
    """``|c1(s) - c2(t)|`` (k,) from the compensated residual."""
    hi, lo = homogeneous_residual(h1, h2, s, t)
    _, _, w1 = _point_and_tangent(h1, np.asarray(s, float).ravel())
    _, _, w2 = _point_and_tangent(h2, np.asarray(t, float).ravel())
    return np.hypot(*((hi + lo) / (w1 * w2)))


def polish_on_end(h_end, h_other, u_end, v, steps=6):
    """The parameter ``v`` of the point of ``h_other`` that meets the end ``u_end`` (0.0 or 1.0) of ``h_end``:
    Gauss-Newton on ``c_end(u_end) = c_other(v)`` with ``u_end`` held exact (compensated residual).

    Returns ``(v, distance)``; the distance says whether the end really lies on the other curve.
    """
    v = np.array([v], dtype=float)
    u = np.array([u_end], dtype=float)
    for _ in range(steps):
        hi, lo = homogeneous_residual(h_other, h_end, v, u)
        x, d, w = _point_and_tangent(h_other, v)
        _, _, we = _point_and_tangent(h_end, u)
        f = (hi + lo) / (w * we)
        dd = float(d[0, 0] ** 2 + d[1, 0] ** 2)
        if dd <= 0:
            break
        nv = np.clip(v - (d[0] * f[0] + d[1] * f[1]) / dd, 0.0, 1.0)
        if np.array_equal(nv, v):
            break
        v = nv
    return float(v[0]), float(residual_norm(h_other, h_end, v, u)[0])


def _stack_values(H, u):
    """Compensated values ``(value, error)`` (3, k) of the homogeneous pieces ``H`` (k, n+1, 3), each at its u."""
    return compensated_de_casteljau(H.transpose(1, 2, 0), u[None, :])


def _stack_point_and_tangent(H, u):
    """:func:`_point_and_tangent` with a piece per parameter: ``H`` (k, n+1, 3), ``u`` (k,)."""
    return evaluate_d1(H.transpose(2, 1, 0), u)


def polish_stack(H1, H2, s, t, group, steps=6):
    """:func:`polish` of many piece pairs at once: candidate i on the pieces ``H1[i]``, ``H2[i]`` (stacks of
    homogeneous control points ``(k, n+1, 3)``, ``(k, m+1, 3)``); ``group`` (k,) numbers the pairs, candidates
    of one pair consecutive. Each candidate gets what :func:`polish` of its pair gives: the arithmetic is the
    same element by element, the singular-Jacobian threshold is taken over the pair's candidates, and a
    candidate that stops moving stays where it is (a step from the same point is the same step), so running
    on until the last pair stops changes nothing."""
    s = np.array(s, dtype=float, copy=True).ravel()
    t = np.array(t, dtype=float, copy=True).ravel()
    group = np.asarray(group)
    starts = np.flatnonzero(np.concatenate([[True], group[1:] != group[:-1]])) if group.size else group
    poly = np.all(H1[:, :, 2] == 1.0, axis=1) & np.all(H2[:, :, 2] == 1.0, axis=1)
    for _ in range(steps):
        v1, e1 = _stack_values(H1, s)
        v2, e2 = _stack_values(H2, t)
        p_hi, p_lo = two_sum(v1[:2], -v2[:2])
        p_lo = p_lo + (e1[:2] - e2[:2])
        a_h, a_l = _dd_product(v1[:2], e1[:2], v2[2:3], e2[2:3])
        b_h, b_l = _dd_product(v2[:2], e2[:2], v1[2:3], e1[2:3])
        r_hi, r_lo = two_sum(a_h, -b_h)
        r_lo = r_lo + (a_l - b_l)
        hi, lo = np.where(poly, p_hi, r_hi), np.where(poly, p_lo, r_lo)
        x1, d1, w1 = _stack_point_and_tangent(H1, s)
        x2, d2, w2 = _stack_point_and_tangent(H2, t)
        f = (hi + lo) / (w1 * w2)
        det = -d1[0] * d2[1] + d2[0] * d1[1]
        m1 = np.maximum.reduceat(np.abs(d1).max(axis=0), starts)
        m2 = np.maximum.reduceat(np.abs(d2).max(axis=0), starts)
        size = np.repeat(m1 * m2, np.diff(np.concatenate([starts, [s.size]])))
        ok = np.abs(det) > 1e-300 * (1.0 + size)
        sd = np.where(ok, det, 1.0)
        ds = (-f[0] * d2[1] + d2[0] * f[1]) / sd
        dt = (d1[0] * f[1] - d1[1] * f[0]) / sd
        ns = np.clip(np.where(ok, s - ds, s), 0.0, 1.0)
        nt = np.clip(np.where(ok, t - dt, t), 0.0, 1.0)
        if np.array_equal(ns, s) and np.array_equal(nt, t):
            break
        s, t = ns, nt
    return s, t

"""Interval polynomial approximants (seed §12.3): enclosures of a function from its end data and a derivative bound.

- :func:`hermite_boxes` (12.49)-(12.52), (12.64): the one Hermite construction, vectorized over any number of
  pieces; :func:`hermite_interval` is its single-piece form, with the special cases :func:`linear_interval`
  (12.59) and :func:`hermite_quartic` (12.63); the certified bands of :mod:`.band` build every piece with it.
- :func:`lagrange_interval` (12.42)/(12.43).
- :func:`bernstein_derivative_bounds` (12.69).
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.interval.arith import Interval, interval_const, iv, stack
from cagd_wb.core.interval.bernstein import iv_elevate, iv_evaluate, iv_multiply, round_up
from cagd_wb.core.interval.bezier import IntervalBezier
from cagd_wb.core.validate import MAX_DEGREE, as_array, as_order
from cagd_wb.errors import DomainError, GeometryError


def bernstein_derivative_bounds(coeffs, r):
    """(12.69): ``n!/(n-r)! [min_k Delta^r p_k, max_k Delta^r p_k]`` bounds ``f^(r)`` on [0, 1], rigorously.

    ``coeffs``: Bernstein coefficients (n+1,) or (n+1, dim), floats or an Interval. Returns an Interval of
    shape () or (dim,). Zero when r > n.
    """
    c = iv(coeffs, "coeffs") if not isinstance(coeffs, Interval) else coeffs
    r = as_order(r, "r", maximum=MAX_DEGREE)
    if c.ndim == 0:
        raise GeometryError("coeffs: expected at least one Bernstein coefficient (an array), got a number")
    n = c.shape[0] - 1
    if r > n:
        z = np.zeros(c.shape[1:])
        return Interval.trusted(z, z.copy())
    d = c
    for _ in range(r):
        d = d[1:] - d[:-1]
    scale = float(math.perm(n, r))
    return Interval.hull_of(d * scale, axis=0)


def hermite_interval(left, right, bound, h=1.0):
    """Symmetric Hermite interval polynomial (12.49)-(12.52) of degree N = n+1 = 2m+2 on [0, 1].

    ``left[j]`` and ``right[j]`` (j = 0..m) are f^(j) at the ends of a parameter interval of length h
    (floats or Intervals, shape (m+1,) or (m+1, dim)); ``bound`` encloses f^(N) on it. Returns the
    IntervalBezier of degree N on [0, 1] that contains f(t0 + u h) for u in [0, 1]: the interpolant (12.51)
    elevated once, plus the remainder (12.52) on the middle coefficient only (12.64).
    """
    L = iv(left) if not isinstance(left, Interval) else left
    R = iv(right) if not isinstance(right, Interval) else right
    if L.shape != R.shape:
        raise GeometryError(f"left and right data must have one shape, got {L.shape} and {R.shape}")
    scalar = L.ndim == 1
    if scalar:
        L, R = L.reshape(-1, 1), R.reshape(-1, 1)
    hh = iv(h)
    bnd = iv(bound) if not isinstance(bound, Interval) else bound
    boxes = hermite_boxes([L[j] for j in range(L.shape[0])], [R[j] for j in range(R.shape[0])],
                          bnd.reshape(-1), hh)
    return IntervalBezier.from_interval(boxes)


def hermite_boxes(left, right, bound, h):
    """(12.51) + (12.52): the control boxes of the symmetric Hermite interval polynomials of degree N = 2m+2.

    ``left[j]``, ``right[j]`` (j = 0..m): Intervals, f^(j) at the two ends of each parameter interval; ``bound``
    encloses f^(N) there; ``h`` (an Interval) the interval lengths. All broadcast to one shape S (one entry a piece
    and coordinate). Returns an Interval of shape (N+1,) + S: the Hermite interpolant of degree N-1 in Bernstein
    form, elevated once, plus the remainder on the middle box only (12.64).
    """
    m = len(left) - 1
    n = 2 * m + 1
    N = n + 1
    # Derivatives with respect to the local parameter u in [0, 1]: f^(j) h^j.
    Lu = [left[j] * (h ** j) for j in range(m + 1)]
    Ru = [right[j] * (h ** j) for j in range(m + 1)]
    b = [None] * (n + 1)
    for k in range(m + 1):
        accl, accr = None, None
        for j in range(k + 1):
            # Bernstein coefficient from Taylor data: C(k, j) (n-j)!/n! f^(j) (power-to-Bernstein, §3.3).
            cst = interval_const(math.comb(k, j) * math.factorial(n - j), math.factorial(n))
            tl = cst * Lu[j]
            tr = cst * Ru[j] * float((-1) ** j)
            accl = tl if accl is None else accl + tl
            accr = tr if accr is None else accr + tr
        b[k], b[n - k] = accl, accr
    coef = iv_elevate(stack(b))
    # Remainder t^(m+1) (t-1)^(m+1) f^(N)/N! = (-1)^(m+1) B_(m+1)^N / C(N, m+1) f^(N)/N!  (12.52).
    kappa = interval_const((-1) ** (m + 1), math.comb(N, m + 1) * math.factorial(N))
    rem = bound * (h ** N) * kappa
    mid = coef[m + 1] + rem
    lo, hi = coef.lo.copy(), coef.hi.copy()
    lo[m + 1], hi[m + 1] = mid.lo, mid.hi
    return Interval.trusted(lo, hi)


def linear_interval(f0, f1, d2):
    """(12.57)-(12.59): the quadratic interval polynomial from the end values and ``[f'']``."""
    return hermite_interval(stack([iv(f0)]), stack([iv(f1)]), d2)


def hermite_quartic(f0, df0, f1, df1, d4, h=1.0):
    """(12.62)-(12.63): the quartic interval polynomial from end values, end derivatives and ``[f^(4)]``."""
    return hermite_interval(stack([iv(f0), iv(df0)]), stack([iv(f1), iv(df1)]), d4, h)


def lagrange_interval(nodes, values, bound, a=None, b=None):
    """(12.42)-(12.43): degree n+1 interval polynomial on [a, b] from n+1 nodes and ``[f^(n+1)]``.

    ``values`` (n+1,) or (n+1, dim) at ``nodes``; ``bound`` encloses f^(n+1) on [a, b]. The Lagrange
    interpolant is formed in Bernstein form by solving the collocation system in floating point; its
    rounding is certified through the interval residuals ``r_k = f_k - F(t_k)``, spread by a rigorous bound
    of the Lebesgue function (interval Bernstein coefficients of the Lagrange basis, convex hull), which
    is added to every coefficient. The remainder ``prod (t - t_k)`` is expanded exactly in interval
    Bernstein form (a product of linear interval polynomials). Returns an IntervalBezier on [0, 1]
    (``u = (t - a)/(b - a)``).
    """
    x = as_array(nodes, "nodes", ndim=1)
    f = as_array(values, "values")
    if f.shape[:1] != x.shape:
        raise GeometryError(f"values: expected {x.size} rows (one a node), got shape {f.shape}")
    f = f.reshape(len(x), -1)
    n = len(x) - 1
    a = float(x.min()) if a is None else float(a)
    b = float(x.max()) if b is None else float(b)
    if not (b > a) or np.any(np.diff(np.sort(x)) <= 0):
        raise GeometryError("Lagrange nodes must be distinct and the interval nondegenerate")
    if np.any(x < a) or np.any(x > b):
        raise DomainError("Lagrange nodes must lie in [a, b]")
    ab = iv(b) - iv(a)
    u = (iv(x) - a) / ab                                   # interval local nodes
    M = bn.basis(n, u.mid())
    coeff = np.linalg.solve(M, f)                            # float interpolant, degree n
    cif = iv(coeff)
    resid = iv(f) - iv_evaluate(cif, u)                    # (n+1, dim) rigorous residuals
    rmax = resid.mag().max(axis=0)
    # Lebesgue function bound: sum_k |L_k(u)| <= sum_k max|coefficients of L_k| (convex hull), with the
    # float L_k coefficients corrected by their own residual the same way (|error| <= cond * u; doubled).
    linv = np.linalg.inv(M)
    leb = np.abs(linv).max(axis=0).sum() * 2.0 + 1.0
    err = round_up(rmax * leb)
    cif = cif.widen(err)
    # Remainder: [f^(n+1)]/(n+1)! prod (t - t_k) = [f^(n+1)] (b-a)^(n+1)/(n+1)! prod (u - u_k).
    prod = stack([0.0 - u[0], 1.0 - u[0]]).reshape(2, 1)
    for k in range(1, n + 1):
        prod = iv_multiply(prod, stack([0.0 - u[k], 1.0 - u[k]]).reshape(2, 1))
    scale = (ab ** (n + 1)) * interval_const(1, math.factorial(n + 1))
    bnd = iv(bound) if not isinstance(bound, Interval) else bound
    rem = prod * (bnd.reshape(1, -1) * scale)                # (n+2, dim)
    total = iv_elevate(cif) + rem
    return IntervalBezier.from_interval(total)


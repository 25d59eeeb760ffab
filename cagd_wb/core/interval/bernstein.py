"""Low-level API: Bernstein machinery on interval coefficients (seed ch. 12), for the interval layer's own modules.

As dhermes/bezier's ``hazmat`` package, these functions trust their input: shapes are not checked, intervals are
:class:`~cagd_wb.core.interval.arith.Interval` values built by rigorous operations, and the stacked Bézier layout
``(M, n+1, d)`` (M curves, n+1 control boxes, d coordinates) is the caller's. Every result is still an enclosure in
floating point. Validated entry points are :class:`~cagd_wb.core.interval.bezier.IntervalBezier`,
:func:`~cagd_wb.core.interval.band.approximate` and the approximants.

- :func:`interval_basis` (12.7), :func:`max_basis`, :func:`eval_rounding`;
- :func:`iv_de_casteljau_split` (12.19)-(12.20), :func:`iv_elevate`, :func:`iv_hodograph` (§12.2.5),
  :func:`iv_multiply` (§9.3), :func:`iv_evaluate` (12.29), :func:`iv_evaluate_rows`;
- :func:`real_roots_01`: roots of a float Bernstein polynomial on [0, 1] (the envelope's tangency cuts).

The coercion :func:`iv`, :func:`stack` and the rounding steps :func:`round_down`/:func:`round_up` are re-exported
from :mod:`.arith` and :mod:`.rounding` for the same callers.
"""
import math

import numpy as np

from cagd_wb.core.interval.arith import Interval, interval_const, iv, stack, stack_cols
from cagd_wb.core.interval.rounding import round_down, round_up
from cagd_wb.core.roots import bernstein_roots
from cagd_wb.core.validate import as_degree

__all__ = ["interval_basis", "eval_rounding", "max_basis", "iv_de_casteljau_split", "iv_elevate", "iv_hodograph",
           "iv_multiply", "iv_evaluate", "iv_evaluate_rows", "real_roots_01", "iv", "stack", "round_down",
           "round_up"]


def interval_basis(n, t):
    """Rigorous enclosures of ``B_k^n(t)`` (12.7), shape ``(len(t), n+1)``, for any real (or interval) t.

    Triangular recurrence ``B_k^n = (1-t) B_k^(n-1) + t B_(k-1)^(n-1)`` in interval arithmetic.
    """
    n = as_degree(n, "n")
    t = iv(t, "t")
    t = t.reshape(-1, 1) if t.ndim <= 1 else t
    s = 1.0 - t
    m = t.shape[0]
    lo = np.zeros((m, n + 1))
    hi = np.zeros((m, n + 1))
    lo[:, 0] = 1.0
    hi[:, 0] = 1.0
    b = Interval.trusted(lo[:, :1], hi[:, :1])
    for j in range(1, n + 1):
        zero = Interval.trusted(np.zeros((m, 1)), np.zeros((m, 1)))
        left = stack_cols([b, zero])   # B_k^(j-1), k = 0..j (last is 0)
        right = stack_cols([zero, b])  # B_(k-1)^(j-1)
        b = s * left + t * right
    return b


def eval_rounding(n, size):
    """Upper bound of the extra width that outward rounding adds when a degree-n interval curve with
    coefficients of magnitude <= ``size`` is evaluated on [0, 1] (basis recurrence, products, the
    rigorous sum): about ``(n+2)^2`` ulps of ``size``; we allow eight times that."""
    return 8.0 * (n + 2) ** 2 * 2.0 ** -52 * np.asarray(size, dtype=float) + 1e-300


def max_basis(n):
    """Upper bounds of ``max_[0,1] B_k^n`` = ``C(n,k) (k/n)^k (1-k/n)^(n-k)``, rounded up generously."""
    if n == 0:
        return np.ones(1)
    k = np.arange(n + 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        v = np.array([math.comb(n, i) * (i / n) ** i * (1 - i / n) ** (n - i) for i in k])
    return v * (1 + 1e-12) + 1e-300


def iv_de_casteljau_split(ctrl, t):
    """Interval de Casteljau (12.19)-(12.20) at t (float array (M,) or scalar) on ctrl (M, n+1, d).

    Uses the affine map (1-t) P0 + t P1 (12.22), whose width for t in [0, 1] is (1-t) e0 + t e1: no
    ballooning inside [0, 1] (§12.2.3). Returns (left, right), each (M, n+1, d).
    """
    n = ctrl.shape[1] - 1
    t = iv(np.asarray(t, dtype=float)).reshape(-1, 1, 1)
    s = 1.0 - t
    left_lo, left_hi = np.empty_like(ctrl.lo), np.empty_like(ctrl.hi)
    right_lo, right_hi = np.empty_like(ctrl.lo), np.empty_like(ctrl.hi)
    pts = ctrl
    left_lo[:, 0], left_hi[:, 0] = pts.lo[:, 0], pts.hi[:, 0]
    right_lo[:, n], right_hi[:, n] = pts.lo[:, n], pts.hi[:, n]
    for j in range(1, n + 1):
        pts = s * pts[:, :-1] + t * pts[:, 1:]
        left_lo[:, j], left_hi[:, j] = pts.lo[:, 0], pts.hi[:, 0]
        right_lo[:, n - j], right_hi[:, n - j] = pts.lo[:, -1], pts.hi[:, -1]
    return Interval.trusted(left_lo, left_hi), Interval.trusted(right_lo, right_hi)


def iv_elevate(ctrl):
    """Degree elevation by one of interval coefficients (n+1, ...) -> (n+2, ...): rigorous constants."""
    n = ctrl.shape[0] - 1
    rows = []
    for i in range(n + 2):
        a = interval_const(i, n + 1)
        if i == 0:
            rows.append(ctrl[0])
        elif i == n + 1:
            rows.append(ctrl[n])
        else:
            rows.append(a * ctrl[i - 1] + (1.0 - a) * ctrl[i])
    return stack(rows)


def iv_hodograph(ctrl):
    """``n (P_(k+1) - P_k)`` (§12.2.5) along axis 0; a degree-0 input gives one zero row."""
    n = ctrl.shape[0] - 1
    if n == 0:
        z = np.zeros((1,) + ctrl.shape[1:])
        return Interval.trusted(z, z.copy())
    return (ctrl[1:] - ctrl[:-1]) * float(n)


def iv_multiply(a, b):
    """Product of two interval Bernstein polynomials (§9.3) along axis 0 (shapes (m+1, ...), (n+1, ...))."""
    m, n = a.shape[0] - 1, b.shape[0] - 1
    out = []
    for k in range(m + n + 1):
        acc = None
        for i in range(max(0, k - n), min(m, k) + 1):
            c = interval_const(math.comb(m, i) * math.comb(n, k - i), math.comb(m + n, k))
            term = c * (a[i] * b[k - i])
            acc = term if acc is None else acc + term
        out.append(acc)
    return stack(out)


def iv_evaluate(ctrl, t):
    """``sum [P_k] [B_k(t)]`` for ctrl (n+1, d) at t (N,) (float or Interval): Interval (N, d).

    The exact set of (12.29) for every real t (each [P_k] appears once), up to rounding, which is
    enclosed: the result is rigorous inside and outside [0, 1].
    """
    n = ctrl.shape[0] - 1
    b = interval_basis(n, t)                          # (N, n+1)
    terms = [b[:, k:k + 1] * ctrl[k:k + 1] for k in range(n + 1)]
    return stack(terms, axis=0).sum(axis=0)


def iv_evaluate_rows(ctrl, t, basis=None):
    """:func:`iv_evaluate` with one curve per parameter: ctrl (N, n+1, d) (the stacked Bézier layout), t (N,)
    (float or Interval): Interval (N, d), row i the box of curve i at t_i (the same operations per box).
    ``basis``: ``interval_basis(n, t)`` when the caller has it already (t is then ignored)."""
    n = ctrl.shape[1] - 1
    b = interval_basis(n, t) if basis is None else basis    # (N, n+1)
    terms = [b[:, k:k + 1] * ctrl[:, k] for k in range(n + 1)]
    return stack(terms, axis=0).sum(axis=0)




def real_roots_01(coeffs):
    """Sorted real roots in [0, 1] of the float Bernstein polynomial ``coeffs`` (n+1,), by
    :func:`cagd_wb.core.roots.bernstein_roots` (§9.2); none for the zero polynomial (no cut is needed where a
    coordinate of the hodograph vanishes identically)."""
    c = np.asarray(coeffs, dtype=float)
    if not np.any(c):
        return np.array([])
    return bernstein_roots(c)

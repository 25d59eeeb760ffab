"""Points and tangents of a tensor-product rational Bézier patch in O(mn) operations (seed ch. 16).

(16.13): ``P(s, t) = (1-s)(1-t) P^00 + s(1-t) P^10 + (1-s)t P^01 + st P^11`` with the four homogeneous
sub-patches of degree (m-1, n-1) (16.14)-(16.17). Each is evaluated by the nested multiplication (16.20) in
``u = s/(1-s)``, ``v = t/(1-t)`` (for s or t above 1/2 in ``(1-s)/s`` with reversed coefficients, (16.10)), so
its value is off by a factor common to all four, which neither the projection nor the tangent ratio sees.
The tangents follow (16.18)-(16.19) with the magnitude of (16.6): with ``A = (1-t) P^00 + t P^01`` and
``B = (1-t) P^10 + t P^11``, ``p_s = m A_w B_w / P_w^2 (Pi(B) - Pi(A))``; ``p_t`` likewise.
"""
import math

import numpy as np

from cagd_wb.core.bezier import check_domain
from cagd_wb.core.validate import as_array, as_weights
from cagd_wb.errors import DegreeError, GeometryError


def _scaled_horner(coef, x):
    """``sum_i coef[i] x^i`` by nested multiplication (16.8), vectorized: coef ``(k+1, ...)``, x ``(N,)``."""
    out = np.broadcast_to(coef[-1], (x.size,) + coef.shape[1:]).copy()
    shape = (x.size,) + (1,) * (coef.ndim - 1)
    xx = x.reshape(shape)
    for c in coef[-2::-1]:
        out = out * xx + c
    return out


def _pseudo_power(h, s):
    """``Q(s) / (1-s)^k`` (s <= 1/2) or ``Q(s) / s^k`` (s > 1/2) of Bernstein coefficients h along axis 0."""
    k = h.shape[0] - 1
    binom = np.array([math.comb(k, i) for i in range(k + 1)], dtype=float).reshape((-1,) + (1,) * (h.ndim - 1))
    hat = binom * h
    low = s <= 0.5
    out = np.empty((s.size,) + h.shape[1:])
    if low.any():
        out[low] = _scaled_horner(hat, s[low] / (1.0 - s[low]))
    if (~low).any():
        out[~low] = _scaled_horner(hat[::-1], (1.0 - s[~low]) / s[~low])
    return out


def _sub_patch(h, s, t):
    """The degree (m-1, n-1) patch ``h`` at (s, t) up to a factor shared by all sub-patches: ``(N, 4)``."""
    rows = _pseudo_power(h, s)                      # (N, n, 4): per point, the row polynomial in t
    k = rows.shape[1] - 1
    binom = np.array([math.comb(k, j) for j in range(k + 1)], dtype=float)[None, :, None]
    hat = binom * rows
    low = t <= 0.5
    coef = np.where(low[:, None, None], hat, hat[:, ::-1])
    x = np.where(low, t / np.where(low, 1.0 - t, 1.0), (1.0 - t) / np.where(low, 1.0, t))
    acc = coef[:, -1]
    for j in range(k - 1, -1, -1):
        acc = acc * x[:, None] + coef[:, j]
    return acc


def points_and_tangents(points, s, t, weights=None):
    """``(p, p_s, p_t)`` of the patch with ``points`` ``(m+1, n+1, 3)`` (and ``weights``) at the pairs (s, t).

    Each array ``(N, 3)``; O(mn) operations a point (ch. 16).
    """
    p = as_array(points, "points", ndim=3)
    if p.shape[2] != 3:
        raise GeometryError(f"points: must have shape (m+1, n+1, 3), got {p.shape}")
    m, n = p.shape[0] - 1, p.shape[1] - 1
    if m < 1 or n < 1:
        raise DegreeError(f"points: a patch needs degree >= 1 in both directions, got ({m}, {n})")
    w = np.ones(p.shape[:2]) if weights is None else as_weights(weights, p.shape[:2])
    h = np.concatenate([p * w[..., None], w[..., None]], axis=2)
    s = np.atleast_1d(check_domain(s, 0.0, 1.0, "s")).ravel()
    t = np.atleast_1d(check_domain(t, 0.0, 1.0, "t")).ravel()
    if s.shape != t.shape:
        raise GeometryError(f"s and t must have equal lengths, got {s.size} and {t.size}")
    p00 = _sub_patch(h[:-1, :-1], s, t)
    p10 = _sub_patch(h[1:, :-1], s, t)
    p01 = _sub_patch(h[:-1, 1:], s, t)
    p11 = _sub_patch(h[1:, 1:], s, t)
    s_, t_ = s[:, None], t[:, None]
    a = (1 - t_) * p00 + t_ * p01          # (16.18): the s-tangent's two ends
    b = (1 - t_) * p10 + t_ * p11
    c = (1 - s_) * p00 + s_ * p10          # (16.19): the t-tangent's two ends
    d = (1 - s_) * p01 + s_ * p11
    pt = (1 - s_) * a + s_ * b             # (16.13)
    pw = pt[:, 3:]
    point = pt[:, :3] / pw
    ps = m * a[:, 3:] * b[:, 3:] / pw ** 2 * (b[:, :3] / b[:, 3:] - a[:, :3] / a[:, 3:])   # (16.6)
    ptt = n * c[:, 3:] * d[:, 3:] / pw ** 2 * (d[:, :3] / d[:, 3:] - c[:, :3] / c[:, 3:])
    return point, ps, ptt

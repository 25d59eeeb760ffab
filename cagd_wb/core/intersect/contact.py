"""Order of contact of two curves at a common point (§7.1: an intersection of multiplicity k + 1).

Near a common point with tangent direction T both curves are graphs over T: ``y = f(x)`` and ``y = g(x)`` in the
frame (T, N). Their order of contact is k when ``h = g - f`` has a root of multiplicity ``k + 1`` there. The
Taylor coefficients of f and g follow from the curves' derivatives (hodographs, §2.7, of the homogeneous
control points; X/W divided as power series) by series reversion of ``x(u)``. The multiplicity is read off the
Taylor polynomial of h by Pellet's theorem: if for some radius rho

    |h_m| rho^m > sum_{j != m} |h_j| rho^j,

then h has exactly m roots in the disc of radius rho. The smallest such m over radii from 1e-7 to
``CLUSTER_RADIUS`` (in the normalized units of the unit box) is the size of the root cluster at the point; a
tangency located only to eps^(1/(k+1)) (its conditioning limit) still gives m = k + 1, since the lower
coefficients are then of the size of that error's powers.

Public names: :func:`taylor`, :func:`graph_taylor`, :func:`contact_order`, ``MAX_ORDER``, ``CLUSTER_RADIUS``.
"""
import math

import numpy as np
from numpy.polynomial import polynomial as npoly

#: Highest contact order told apart (higher orders are reported as MAX_ORDER).
MAX_ORDER = 6
#: Largest radius (unit-box units) of the root cluster that counts as one contact.
CLUSTER_RADIUS = 5e-2


def _de_casteljau(h, u):
    pts = h
    for _ in range(h.shape[0] - 1):
        pts = pts[:-1] + u * (pts[1:] - pts[:-1])
    return pts[0]


def taylor(h, u, order):
    """Taylor coefficients ``(order+1, 2)`` at ``u`` of the rational Bézier curve with homogeneous control
    points ``h`` (n+1, 3): ``X^(j)(u) / j! = C(n, j) sum_i Delta^j h_i B_i^(n-j)(u)`` (§2.7), then X/W."""
    n = h.shape[0] - 1
    hom = np.zeros((order + 1, 3))
    d = h.astype(float)
    for j in range(min(order, n) + 1):
        hom[j] = math.comb(n, j) * _de_casteljau(d, u)
        d = np.diff(d, axis=0)
    x = np.zeros((order + 1, 2))
    w = hom[:, 2]
    for k in range(order + 1):
        x[k] = (hom[k, :2] - sum(w[j] * x[k - j] for j in range(1, k + 1))) / w[0]
    return x


def _truncate(p, order):
    out = np.zeros(order + 1)
    p = np.asarray(p)[:order + 1]
    out[:p.size] = p
    return out


def _compose(p, q, order):
    """Coefficients of ``p(q(x))`` truncated at ``order`` (Horner on series)."""
    acc = np.zeros(order + 1)
    for c in p[::-1]:
        acc = _truncate(npoly.polymul(acc, q), order)
        acc[0] += c
    return acc


def _revert(a, order):
    """The series ``u(x)`` with ``a(u(x)) = x``, for ``a[0] = 0, a[1] != 0`` (one order gained per pass)."""
    u = np.zeros(order + 1)
    u[1] = 1.0 / a[1]
    rest = a.copy()
    rest[:2] = 0.0
    for _ in range(order):
        u = -_compose(rest, u, order) / a[1]
        u[1] += 1.0 / a[1]
    return u


def graph_taylor(h, u, origin, frame, order):
    """Taylor coefficients ``(order+1,)`` of the curve as a graph ``y(x)`` over the frame's first axis, at
    ``x = 0`` of the frame with origin ``origin`` (the curve passes near it at ``u``)."""
    c = taylor(h, u, order)
    rel = c.copy()
    rel[0] -= origin
    a, b = rel @ frame[0], rel @ frame[1]
    a0 = a[0]
    a = a.copy()
    a[0] = 0.0
    v = _revert(a, order)              # u - u0 as a series in xi = x - a0
    y = _compose(b, v, order)          # y as a series in xi
    shift = np.array([-a0, 1.0])       # xi = x - a0
    return _compose(y, shift, order)


def cluster_size(hc, radii=None):
    """The smallest m with ``|h_m| rho^m > sum_{j != m} |h_j| rho^j`` for some rho (Pellet), or ``len(hc) - 1``."""
    if radii is None:
        radii = np.logspace(-7, math.log10(CLUSTER_RADIUS), 60)
    a = np.abs(hc)
    powers = radii[:, None] ** np.arange(a.size)[None, :]
    terms = powers * a[None, :]
    total = terms.sum(axis=1)
    for m in range(1, a.size - 1):
        if np.any(terms[:, m] > total - terms[:, m]):
            return m
    return a.size - 2


def contact_order(hp, hq, s, t):
    """Order of contact (0 transversal, k >= 1 tangent) of the Bézier pieces ``hp``, ``hq`` (normalized
    homogeneous control points) at the common point ``(s, t)``; at most ``MAX_ORDER``."""
    order = MAX_ORDER + 2
    tp = taylor(hp, s, 1)
    tq = taylor(hq, t, 1)
    d = tp[1] if np.hypot(*tp[1]) >= np.hypot(*tq[1]) else tq[1] * np.sign(tq[1] @ tp[1] or 1.0)
    ln = math.hypot(*d)
    if ln == 0.0:
        return MAX_ORDER
    T = d / ln
    frame = np.array([T, [-T[1], T[0]]])
    origin = 0.5 * (tp[0] + tq[0])
    if abs(tp[1] @ T) <= 1e-3 * ln or abs(tq[1] @ T) <= 1e-3 * ln:
        return 0  # one curve crosses the other's tangent steeply: no graph over T, a transversal point
    hc = graph_taylor(hq, t, origin, frame, order) - graph_taylor(hp, s, origin, frame, order)
    return min(cluster_size(hc) - 1, MAX_ORDER)

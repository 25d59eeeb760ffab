"""Bernstein polynomials and the algorithms on their coefficients (seed ch. 2, 3, 4, 9.3).

Coefficients are arrays of shape ``(n+1,)`` (scalar polynomials) or ``(n+1, dim)`` (curves); every
function works on both. Parameters are scalars or arrays; results gain a leading axis of the
parameter's length. Everything here is polynomial: rational curves use these functions on homogeneous
coordinates (see :func:`homogeneous`).

Every public function validates its arguments through :mod:`cagd_wb.core.validate` (finite real
coefficients, finite parameters, integer orders and counts, degrees up to ``MAX_DEGREE``) and raises a
:mod:`cagd_wb.errors` exception that names the argument.
"""
import math

import numpy as np

from cagd_wb.core.validate import (MAX_DEGREE, as_array, as_count, as_degree, as_order, as_params, as_real,
                                   as_weights, check_array_size, check_budget)
from cagd_wb.errors import DegreeError, GeometryError


def binomials(n):
    """Row ``n`` of Pascal's triangle as floats: ``[C(n, 0), ..., C(n, n)]`` (n <= MAX_DEGREE)."""
    n = as_degree(n, "n")
    return np.array([math.comb(n, i) for i in range(n + 1)], dtype=float)


def as_coefficients(coeffs, name="coeffs", min_rows=1, max_degree=MAX_DEGREE):
    """Validate Bernstein coefficients: a finite real array of shape ``(n+1, ...)`` with n <= ``max_degree``."""
    c = as_array(coeffs, name)
    if c.ndim < 1 or c.shape[0] < min_rows:
        raise GeometryError(f"{name}: must have shape (n+1,) or (n+1, dim) with at least {min_rows} "
                            f"row{'s' if min_rows != 1 else ''}, got {c.shape}")
    if max_degree is not None and c.shape[0] - 1 > max_degree:
        raise DegreeError(f"{name}: degree {c.shape[0] - 1} is above the maximum {max_degree}")
    return c


#: Work bound of one evaluation call, in basis operations (len(t) times n^2): about a second of numpy.
MAX_EVAL_WORK = 4e9
#: Work bound of :func:`forward_difference` in Python-level steps (steps times n).
MAX_STEP_WORK = 2e6


def _params(t, name="t"):
    return as_params(t, name)


def _check_work(count, n, what):
    check_budget(float(count) * max(n, 1) ** 2, MAX_EVAL_WORK, what, unit="basis operations")


def _check_result(rows, t, c, what):
    """Refuse a result array of ``len(t)`` x ``rows`` x trailing shape above the memory limit."""
    check_array_size((t.size, rows) + tuple(c.shape[1:]), what)


def basis(n, t):
    """Bernstein basis ``B_i^n(t) = C(n,i) (1-t)^(n-i) t^i`` (2.2), shape ``(len(t), n+1)``.

    Computed by the triangular recurrence ``B_i^n = (1-t) B_i^(n-1) + t B_(i-1)^(n-1)``, which is
    the de Casteljau algorithm run on unit coefficients: stable for all t in [0, 1].
    """
    n = as_degree(n, "n")
    t, _ = _params(t)
    check_array_size((t.size, n + 1), "basis")
    _check_work(t.size, n, "basis")
    b = np.zeros((t.size, n + 1))
    b[:, 0] = 1.0
    s = 1.0 - t
    for j in range(1, n + 1):
        prev = b[:, :j].copy()
        b[:, 0] = s * prev[:, 0]
        b[:, 1:j] = s[:, None] * prev[:, 1:j] + t[:, None] * prev[:, :j - 1]
        b[:, j] = t * prev[:, j - 1]
    return b


def basis_derivatives(n, t, k=1):
    """k-th derivative of every ``B_i^n`` at ``t``, shape ``(len(t), n+1)``.

    Uses ``d/dt B_i^n = n (B_(i-1)^(n-1) - B_i^(n-1))`` (the hodograph rule of §2.7) k times; for
    ``k > n`` every derivative is zero (returned without work).
    """
    n = as_degree(n, "n")
    k = as_order(k, "k")
    t, _ = _params(t)
    if k > n:
        check_array_size((t.size, n + 1), "basis_derivatives")
        return np.zeros((t.size, n + 1))
    b = basis(n - k, t)
    # Apply the difference operator k times to the identity: d^k B_i^n = n!/(n-k)! sum_j (-1)^(k-j) C(k,j) B_(i-j)^(n-k)
    out = np.zeros((b.shape[0], n + 1))
    scale = math.perm(n, k)
    for j in range(k + 1):
        c = (-1) ** (k - j) * math.comb(k, j) * scale
        out[:, j:j + n - k + 1] += c * b
    return out


def de_casteljau(coeffs, t):
    """Evaluate by the de Casteljau algorithm (2.4) at every t: shape ``(len(t), dim)`` or ``(len(t),)``."""
    c = as_coefficients(coeffs)
    t, scalar = _params(t)
    _check_result(c.shape[0], t, c, "de_casteljau")
    _check_work(t.size * max(1, int(np.prod(c.shape[1:]))), c.shape[0] - 1, "de_casteljau")
    pts = np.broadcast_to(c, (t.size,) + c.shape).copy()
    tt = t.reshape((-1,) + (1,) * c.ndim)
    for j in range(1, c.shape[0]):
        pts = pts[:, :-1] + tt * (pts[:, 1:] - pts[:, :-1])
    out = pts[:, 0]
    return out[0] if scalar else out


def evaluate(coeffs, t):
    """Evaluate a polynomial in Bernstein form at all t through the basis matrix (fast path).

    Equal to :func:`de_casteljau` to rounding; used for large parameter arrays.
    """
    c = as_coefficients(coeffs)
    t, scalar = _params(t)
    out = basis(c.shape[0] - 1, t) @ c
    return out[0] if scalar else out


def horner(coeffs, t):
    """Horner's algorithm in Bernstein form (§3.2), vectorized over t.

    ``p(t) = (1-t)^n * sum_i C(n,i) p_i (t/(1-t))^i``, run on whichever of ``t`` and ``1-t`` is
    larger in magnitude so that the ratio stays bounded (the seed's remark for t near 1).
    """
    c = as_coefficients(coeffs)
    n = c.shape[0] - 1
    t, scalar = _params(t)
    cb = c * binomials(n).reshape((-1,) + (1,) * (c.ndim - 1))
    s = 1.0 - t
    near0 = np.abs(t) <= np.abs(s)
    out = np.empty((t.size,) + c.shape[1:])
    for mask, u, v, coef in ((near0, t, s, cb), (~near0, s, t, cb[::-1])):
        if not mask.any():
            continue
        uu, vv = u[mask], v[mask]
        ratio = (uu / vv).reshape((-1,) + (1,) * (c.ndim - 1))
        acc = np.broadcast_to(coef[n], (uu.size,) + c.shape[1:]).copy()
        for i in range(n - 1, -1, -1):
            acc = acc * ratio + coef[i]
        out[mask] = acc * (vv ** n).reshape((-1,) + (1,) * (c.ndim - 1))
    return out[0] if scalar else out


def subdivide(coeffs, t):
    """Split at ``t`` by de Casteljau (2.4): ``(left, right)`` over [0, t] and [t, 1], each reparametrized to [0, 1].

    Works for any finite real t (t outside [0, 1] extrapolates).
    """
    c = as_coefficients(coeffs)
    t = as_real(t, "t")
    n = c.shape[0] - 1
    left = np.empty_like(c)
    right = np.empty_like(c)
    pts = c.copy()
    left[0], right[n] = pts[0], pts[n]
    for j in range(1, n + 1):
        pts = pts[:-1] + t * (pts[1:] - pts[:-1])
        left[j] = pts[0]
        right[n - j] = pts[-1]
    return left, right


def subdivide_many(coeffs, ts):
    """Split at every parameter of the increasing array ``ts`` in (0, 1): ``len(ts)+1`` pieces on [0, 1] each."""
    ts = np.atleast_1d(as_params(ts, "ts")[0]).ravel()
    if ts.size and (np.any(np.diff(ts) <= 0) or ts[0] <= 0 or ts[-1] >= 1):
        raise GeometryError("ts: subdivision parameters must increase strictly inside (0, 1)")
    rest = as_coefficients(coeffs)
    check_array_size((ts.size + 1,) + rest.shape, "subdivide_many")
    pieces, start = [], 0.0
    for t in ts:
        left, rest = subdivide(rest, (t - start) / (1.0 - start))
        pieces.append(left)
        start = t
    pieces.append(rest)
    return pieces


def segment(coeffs, a, b):
    """Coefficients of the piece over [a, b] reparametrized to [0, 1] (any finite a, b; a > b reverses)."""
    c = as_coefficients(coeffs)
    a, b = as_real(a, "a"), as_real(b, "b")
    # Blossom P(u_1..u_n) with u's in {a, b}: the i-th coefficient is P(a^(n-i), b^i).
    n = c.shape[0] - 1
    out = np.empty_like(c)
    for i in range(n + 1):
        out[i] = _blossom(c, [a] * (n - i) + [b] * i)
    return out


def blossom(coeffs, us):
    """Polar form (§6.1) of a degree-n polynomial at the n arguments ``us``: de Casteljau with one parameter a level."""
    pts = as_coefficients(coeffs)
    us = np.atleast_1d(as_params(us, "us")[0]).ravel()
    if us.size != pts.shape[0] - 1:
        raise DegreeError(f"us: blossom of degree {pts.shape[0] - 1} takes {pts.shape[0] - 1} arguments, "
                          f"got {us.size}")
    return _blossom(pts, us)


def _blossom(pts, us):
    for u in us:
        pts = pts[:-1] + u * (pts[1:] - pts[:-1])
    return pts[0]


def elevation_matrix(n, r=1):
    """Matrix ``E`` with ``elevate(P, r) == E @ P``: shape ``(n+r+1, n+1)``, entries C(n,j)C(r,i-j)/C(n+r,i) (§2.4).

    The elevated degree ``n + r`` is at most ``MAX_DEGREE``.
    """
    n = as_degree(n, "n")
    r = as_order(r, "r", maximum=MAX_DEGREE - n)
    e = np.zeros((n + r + 1, n + 1))
    for i in range(n + r + 1):
        for j in range(max(0, i - r), min(n, i) + 1):
            e[i, j] = math.comb(n, j) * math.comb(r, i - j) / math.comb(n + r, i)
    return e


def elevate(coeffs, r=1):
    """Degree elevation by ``r`` (§2.4): same polynomial, ``r`` more coefficients (degree n + r <= MAX_DEGREE)."""
    c = as_coefficients(coeffs)
    n = c.shape[0] - 1
    r = as_count(r, "r", 0, error=DegreeError)
    if n + r > MAX_DEGREE:
        raise DegreeError(f"r: elevating degree {n} by {r} exceeds MAX_DEGREE = {MAX_DEGREE}")
    return elevation_matrix(n, r) @ c


def product_matrix_entry(m, n, i, j):
    """``integral_0^1 B_i^m B_j^n dt = C(m,i) C(n,j) / (C(m+n, i+j) (m+n+1))``."""
    m, n = as_degree(m, "m"), as_degree(n, "n")
    i, j = as_count(i, "i", 0, m), as_count(j, "j", 0, n)
    return _product_entry(m, n, i, j)


def _product_entry(m, n, i, j):
    return math.comb(m, i) * math.comb(n, j) / (math.comb(m + n, i + j) * (m + n + 1))


def gram_matrix(m, n):
    """``G[i, j] = integral_0^1 B_i^m(t) B_j^n(t) dt``, shape ``(m+1, n+1)``."""
    m, n = as_degree(m, "m"), as_degree(n, "n")
    return np.array([[_product_entry(m, n, i, j) for j in range(n + 1)] for i in range(m + 1)])


def reduce_degree(coeffs, r=1):
    """Least-squares degree reduction by ``r``: the degree n-r polynomial nearest in L2 on [0, 1].

    Minimizes ``integral |Q(t) - P(t)|^2 dt`` through the normal equations ``G_mm Q = G_mn P`` with
    Bernstein Gram matrices; exact when P was elevated from degree n-r. Returns ``(Q, l2_error)``.
    """
    c = as_coefficients(coeffs)
    n = c.shape[0] - 1
    r = as_order(r, "r")
    m = n - r
    if m < 0:
        raise DegreeError(f"r: cannot reduce degree {n} by {r}")
    q = np.linalg.solve(gram_matrix(m, m), gram_matrix(m, n) @ c)
    diff = elevate(q, r) - c
    gnn = gram_matrix(n, n)
    err2 = np.einsum("i...,ij,j...->...", diff, gnn, diff)
    return q, float(np.sqrt(np.sum(np.maximum(err2, 0.0))))


def hodograph(coeffs, k=1):
    """Coefficients of the k-th derivative (§2.7): ``n (P_(i+1) - P_i)`` applied k times, degree n-k.

    For ``k > n`` the derivative is the zero constant, one row of zeros (returned without work).
    """
    c = as_coefficients(coeffs)
    k = as_order(k, "k")
    if k > c.shape[0] - 1:
        return np.zeros((1,) + c.shape[1:])
    for _ in range(k):
        c = (c.shape[0] - 1) * np.diff(c, axis=0)
    return c


def power_to_bernstein(a):
    """Power coefficients ``sum a_i t^i`` to Bernstein coefficients (§3.3): ``p_k = sum_{i<=k} C(k,i)/C(n,i) a_i``."""
    a = as_coefficients(a, "a")
    n = a.shape[0] - 1
    m = np.array([[math.comb(k, i) / math.comb(n, i) if i <= k else 0.0 for i in range(n + 1)]
                  for k in range(n + 1)])
    return m @ a


def bernstein_to_power(p):
    """Bernstein coefficients to power coefficients (§3.3): ``a_i = C(n,i) sum_{k<=i} (-1)^(i-k) C(i,k) p_k``."""
    p = as_coefficients(p, "p")
    n = p.shape[0] - 1
    m = np.array([[math.comb(n, i) * (-1) ** (i - k) * math.comb(i, k) if k <= i else 0.0 for k in range(n + 1)]
                  for i in range(n + 1)])
    return m @ p


def multiply(a, b):
    """Product of two polynomials in Bernstein form (§9.3), degree m+n.

    ``c_k = sum_{i+j=k} C(m,i) C(n,j) / C(m+n,k) a_i b_j``. With curves (2-D arrays) the product is
    taken coordinate by coordinate, and a scalar polynomial times a curve scales it.
    """
    a = as_coefficients(a, "a")
    b = as_coefficients(b, "b")
    m, n = a.shape[0] - 1, b.shape[0] - 1
    if m + n > MAX_DEGREE:
        raise DegreeError(f"b: the product of degrees {m} and {n} exceeds MAX_DEGREE = {MAX_DEGREE}")
    try:
        np.broadcast_shapes(a.shape[1:], b.shape[1:])
    except ValueError:
        raise GeometryError(f"b: shape {b.shape} does not match a's shape {a.shape}") from None
    sa = a * binomials(m).reshape((-1,) + (1,) * (a.ndim - 1))
    sb = b * binomials(n).reshape((-1,) + (1,) * (b.ndim - 1))
    shape = np.broadcast_shapes(a.shape[1:], b.shape[1:])
    c = np.zeros((m + n + 1,) + shape)
    for i in range(m + 1):
        c[i:i + n + 1] += sa[i] * sb
    return c / binomials(m + n).reshape((-1,) + (1,) * len(shape))


def integral(coeffs):
    """Antiderivative (§2.16) with ``q(0) = 0``: ``q_i = sum_{j<i} p_j / (n+1)`` (2.19), degree n+1."""
    p = as_coefficients(coeffs)
    n = p.shape[0] - 1
    q = np.zeros((n + 2,) + p.shape[1:])
    q[1:] = np.cumsum(p, axis=0) / (n + 1)
    return q


def definite_integral(coeffs):
    """``integral_0^1 p(t) dt``: the average of the coefficients (2.20)."""
    p = as_coefficients(coeffs)
    return p.sum(axis=0) / p.shape[0]


def _stirling2(n):
    """Stirling numbers of the second kind ``S[i][k]`` for i, k <= n, as exact integers."""
    s = [[0] * (n + 1) for _ in range(n + 1)]
    s[0][0] = 1
    for i in range(1, n + 1):
        for k in range(1, i + 1):
            s[i][k] = k * s[i - 1][k] + s[i - 1][k - 1]
    return s


def forward_difference(coeffs, steps):
    """Evaluate at ``t = 0, 1/steps, ..., 1`` by forward differencing (ch. 4): ``steps+1`` values.

    The starting differences come from the power coefficients ``a_i`` (§3.3) and step ``d = 1/steps``:
    ``Delta^k p(0) = sum_(i>=k) a_i d^i k! S(i, k)`` with Stirling numbers S of the second kind (the
    closed form of the seed's difference table). Taking them from sampled values instead would start
    ``Delta^n`` with an absolute error of about ``2^n eps``, which the n nested sums amplify by
    ``C(steps, n)``. After the start each value costs n additions.
    """
    c = as_coefficients(coeffs)
    n = c.shape[0] - 1
    steps = as_count(steps, "steps", 1)
    check_array_size((steps + 1,) + c.shape[1:], "forward_difference")
    check_budget(float(steps) * max(n, 1), MAX_STEP_WORK, "steps", unit="difference steps")
    a = bernstein_to_power(c)
    s2 = _stirling2(n)
    d = np.zeros_like(a)
    for k in range(n + 1):
        for i in range(k, n + 1):
            d[k] = d[k] + a[i] * (float(math.factorial(k) * s2[i][k]) * (1.0 / steps) ** i)
    out = np.empty((steps + 1,) + c.shape[1:])
    out[0] = d[0]
    for s in range(1, steps + 1):
        for k in range(n):
            d[k] = d[k] + d[k + 1]
        out[s] = d[0]
    return out


def homogeneous(points, weights=None):
    """Homogeneous coordinates ``(P_i w_i, w_i)``, shape ``(n+1, dim+1)``; weights default to 1."""
    p = as_array(points, "points", ndim=2)
    w = np.ones(p.shape[0]) if weights is None else as_weights(weights, p.shape[0])
    return np.hstack([p * w[:, None], w[:, None]])


def project(h):
    """Cartesian points from homogeneous ones (divide by the last coordinate)."""
    h = as_array(h, "h")
    if h.ndim < 1 or h.shape[-1] < 2:
        raise GeometryError(f"h: homogeneous points need at least 2 coordinates, got shape {h.shape}")
    if np.any(h[..., -1] == 0):
        raise GeometryError("h: a homogeneous point has weight 0 (a point at infinity)")
    return h[..., :-1] / h[..., -1:]

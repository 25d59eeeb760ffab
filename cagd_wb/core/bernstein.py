"""Bernstein polynomials and the algorithms on their coefficients (seed ch. 2, 3, 4, 9.3).

Coefficients are arrays of shape ``(n+1,)`` (scalar polynomials) or ``(n+1, dim)`` (curves); every
function works on both. Parameters are scalars or arrays; results gain a leading axis of the
parameter's length. Everything here is polynomial: rational curves use these functions on homogeneous
coordinates (see :func:`homogeneous`).
"""
import math

import numpy as np

from cagd_wb.errors import DegreeError, GeometryError


def binomials(n):
    """Row ``n`` of Pascal's triangle as floats: ``[C(n, 0), ..., C(n, n)]``."""
    return np.array([math.comb(n, i) for i in range(n + 1)], dtype=float)


def as_coefficients(coeffs, name="coefficients"):
    """Validate Bernstein coefficients: a finite array with at least one row."""
    c = np.asarray(coeffs, dtype=float)
    if c.ndim not in (1, 2) or c.shape[0] < 1:
        raise GeometryError(f"{name} must have shape (n+1,) or (n+1, dim), got {c.shape}")
    bad = ~np.isfinite(c)
    if bad.any():
        raise GeometryError(f"{name} contain a non-finite value at row {int(np.argwhere(bad)[0][0])}")
    return c


def _params(t):
    t = np.asarray(t, dtype=float)
    return np.atleast_1d(t), t.ndim == 0


def basis(n, t):
    """Bernstein basis ``B_i^n(t) = C(n,i) (1-t)^(n-i) t^i`` (2.2), shape ``(len(t), n+1)``.

    Computed by the triangular recurrence ``B_i^n = (1-t) B_i^(n-1) + t B_(i-1)^(n-1)``, which is
    the de Casteljau algorithm run on unit coefficients: stable for all t in [0, 1].
    """
    if n < 0:
        raise DegreeError(f"degree must be >= 0, got {n}")
    t, _ = _params(t)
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

    Uses ``d/dt B_i^n = n (B_(i-1)^(n-1) - B_i^(n-1))`` (the hodograph rule of §2.7) k times.
    """
    if k > n:
        return np.zeros((np.atleast_1d(t).size, n + 1))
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
    c = np.asarray(coeffs, dtype=float)
    t, scalar = _params(t)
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
    c = np.asarray(coeffs, dtype=float)
    t, scalar = _params(t)
    out = basis(c.shape[0] - 1, t) @ c
    return out[0] if scalar else out


def horner(coeffs, t):
    """Horner's algorithm in Bernstein form (§3.2), vectorized over t.

    ``p(t) = (1-t)^n * sum_i C(n,i) p_i (t/(1-t))^i``, run on whichever of ``t`` and ``1-t`` is
    larger in magnitude so that the ratio stays bounded (the seed's remark for t near 1).
    """
    c = np.asarray(coeffs, dtype=float)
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

    Works for any real t (t outside [0, 1] extrapolates).
    """
    c = np.asarray(coeffs, dtype=float)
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
    ts = np.asarray(ts, dtype=float)
    if ts.size and (np.any(np.diff(ts) <= 0) or ts[0] <= 0 or ts[-1] >= 1):
        raise GeometryError("subdivision parameters must increase strictly inside (0, 1)")
    pieces, rest, start = [], np.asarray(coeffs, dtype=float), 0.0
    for t in ts:
        left, rest = subdivide(rest, (t - start) / (1.0 - start))
        pieces.append(left)
        start = t
    pieces.append(rest)
    return pieces


def segment(coeffs, a, b):
    """Coefficients of the piece over [a, b] reparametrized to [0, 1] (any real a != b; a > b reverses)."""
    c = np.asarray(coeffs, dtype=float)
    # Blossom P(u_1..u_n) with u's in {a, b}: the i-th coefficient is P(a^(n-i), b^i).
    n = c.shape[0] - 1
    out = np.empty_like(c)
    for i in range(n + 1):
        out[i] = blossom(c, [a] * (n - i) + [b] * i)
    return out


def blossom(coeffs, us):
    """Polar form (§6.1) of a degree-n polynomial at the n arguments ``us``: de Casteljau with one parameter a level."""
    pts = np.asarray(coeffs, dtype=float)
    if len(us) != pts.shape[0] - 1:
        raise DegreeError(f"blossom of degree {pts.shape[0] - 1} takes {pts.shape[0] - 1} arguments, got {len(us)}")
    for u in us:
        pts = pts[:-1] + u * (pts[1:] - pts[:-1])
    return pts[0]


def elevation_matrix(n, r=1):
    """Matrix ``E`` with ``elevate(P, r) == E @ P``: shape ``(n+r+1, n+1)``, entries C(n,j)C(r,i-j)/C(n+r,i) (§2.4)."""
    e = np.zeros((n + r + 1, n + 1))
    for i in range(n + r + 1):
        for j in range(max(0, i - r), min(n, i) + 1):
            e[i, j] = math.comb(n, j) * math.comb(r, i - j) / math.comb(n + r, i)
    return e


def elevate(coeffs, r=1):
    """Degree elevation by ``r`` (§2.4): same polynomial, ``r`` more coefficients."""
    c = np.asarray(coeffs, dtype=float)
    if r < 0:
        raise DegreeError(f"elevation amount must be >= 0, got {r}")
    return elevation_matrix(c.shape[0] - 1, r) @ c


def product_matrix_entry(m, n, i, j):
    """``integral_0^1 B_i^m B_j^n dt = C(m,i) C(n,j) / (C(m+n, i+j) (m+n+1))``."""
    return math.comb(m, i) * math.comb(n, j) / (math.comb(m + n, i + j) * (m + n + 1))


def gram_matrix(m, n):
    """``G[i, j] = integral_0^1 B_i^m(t) B_j^n(t) dt``, shape ``(m+1, n+1)``."""
    return np.array([[product_matrix_entry(m, n, i, j) for j in range(n + 1)] for i in range(m + 1)])


def reduce_degree(coeffs, r=1):
    """Least-squares degree reduction by ``r``: the degree n-r polynomial nearest in L2 on [0, 1].

    Minimizes ``integral |Q(t) - P(t)|^2 dt`` through the normal equations ``G_mm Q = G_mn P`` with
    Bernstein Gram matrices; exact when P was elevated from degree n-r. Returns ``(Q, l2_error)``.
    """
    c = np.asarray(coeffs, dtype=float)
    n = c.shape[0] - 1
    m = n - r
    if m < 0 or r < 0:
        raise DegreeError(f"cannot reduce degree {n} by {r}")
    q = np.linalg.solve(gram_matrix(m, m), gram_matrix(m, n) @ c)
    diff = elevate(q, r) - c
    gnn = gram_matrix(n, n)
    err2 = np.einsum("i...,ij,j...->...", diff, gnn, diff)
    return q, float(np.sqrt(np.sum(np.maximum(err2, 0.0))))


def hodograph(coeffs, k=1):
    """Coefficients of the k-th derivative (§2.7): ``n (P_(i+1) - P_i)`` applied k times, degree n-k."""
    c = np.asarray(coeffs, dtype=float)
    for _ in range(k):
        n = c.shape[0] - 1
        if n == 0:
            return np.zeros((1,) + c.shape[1:])
        c = n * np.diff(c, axis=0)
    return c


def power_to_bernstein(a):
    """Power coefficients ``sum a_i t^i`` to Bernstein coefficients (§3.3): ``p_k = sum_{i<=k} C(k,i)/C(n,i) a_i``."""
    a = np.asarray(a, dtype=float)
    n = a.shape[0] - 1
    m = np.array([[math.comb(k, i) / math.comb(n, i) if i <= k else 0.0 for i in range(n + 1)]
                  for k in range(n + 1)])
    return m @ a


def bernstein_to_power(p):
    """Bernstein coefficients to power coefficients (§3.3): ``a_i = C(n,i) sum_{k<=i} (-1)^(i-k) C(i,k) p_k``."""
    p = np.asarray(p, dtype=float)
    n = p.shape[0] - 1
    m = np.array([[math.comb(n, i) * (-1) ** (i - k) * math.comb(i, k) if k <= i else 0.0 for k in range(n + 1)]
                  for i in range(n + 1)])
    return m @ p


def multiply(a, b):
    """Product of two polynomials in Bernstein form (§9.3), degree m+n.

    ``c_k = sum_{i+j=k} C(m,i) C(n,j) / C(m+n,k) a_i b_j``. With curves (2-D arrays) the product is
    taken coordinate by coordinate, and a scalar polynomial times a curve scales it.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    m, n = a.shape[0] - 1, b.shape[0] - 1
    sa = a * binomials(m).reshape((-1,) + (1,) * (a.ndim - 1))
    sb = b * binomials(n).reshape((-1,) + (1,) * (b.ndim - 1))
    shape = np.broadcast_shapes(a.shape[1:], b.shape[1:])
    c = np.zeros((m + n + 1,) + shape)
    for i in range(m + 1):
        c[i:i + n + 1] += sa[i] * sb
    return c / binomials(m + n).reshape((-1,) + (1,) * len(shape))


def integral(coeffs):
    """Antiderivative (§2.16) with ``q(0) = 0``: ``q_i = sum_{j<i} p_j / (n+1)`` (2.19), degree n+1."""
    p = np.asarray(coeffs, dtype=float)
    n = p.shape[0] - 1
    q = np.zeros((n + 2,) + p.shape[1:])
    q[1:] = np.cumsum(p, axis=0) / (n + 1)
    return q


def definite_integral(coeffs):
    """``integral_0^1 p(t) dt``: the average of the coefficients (2.20)."""
    p = np.asarray(coeffs, dtype=float)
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
    c = np.asarray(coeffs, dtype=float)
    n = c.shape[0] - 1
    if steps < 1:
        raise GeometryError(f"forward differencing needs at least one step, got {steps}")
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
    p = np.asarray(points, dtype=float)
    w = np.ones(p.shape[0]) if weights is None else np.asarray(weights, dtype=float)
    return np.hstack([p * w[:, None], w[:, None]])


def project(h):
    """Cartesian points from homogeneous ones (divide by the last coordinate)."""
    h = np.asarray(h, dtype=float)
    return h[..., :-1] / h[..., -1:]

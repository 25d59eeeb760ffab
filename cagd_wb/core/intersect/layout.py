"""The stacked array layout of the intersection engines: the package's low-level API.

A *stack* holds K Bézier curves of one degree n as an array ``(d, n+1, K)``: coordinate, control point, curve.
``d`` is 2 for polynomial curves (x, y) and 3 for homogeneous ones (w x, w y, w; §3.4, weights > 0). The curve
index is the last, contiguous axis, so every step of de Casteljau's algorithm (2.4), of a clip or of a Newton
step runs on contiguous rows of K values: a round of Bézier clipping costs the same few dozen numpy calls
whatever K is. Every engine of :mod:`cagd_wb.core.intersect` (clipping, batch, tangencies, Newton) works on
this layout; :func:`to_stack` turns the usual ``(K, n+1, d)`` arrays into it.

Contract: functions take and return stacks in this layout and never modify their inputs, except where a
docstring says "overwrites". Parameters ``u`` are arrays ``(K,)`` (one value per curve) unless stated.

Public names: :func:`to_stack`, :func:`de_casteljau_left`, :func:`de_casteljau_right`, :func:`segment`,
:func:`halves`, :func:`bernstein_rows`, :func:`binomial_scaled`, :func:`evaluate_d1`, :func:`evaluate_d2`,
:func:`cross`, :func:`sine`, :func:`fan_clip`, :func:`fat_lines`, :func:`cone`, :func:`rational_cone`,
:func:`at_most_one`, :func:`cones_apart`, :func:`chord_start`, ``CONE_LIMIT``.
"""
import math

import numpy as np

__all__ = ["to_stack", "de_casteljau_left", "de_casteljau_right", "segment", "halves", "bernstein_rows",
           "binomial_scaled", "evaluate_d1", "evaluate_d2", "cross", "sine", "fan_clip", "fat_lines", "cone",
           "rational_cone", "at_most_one", "cones_apart", "chord_start", "CONE_LIMIT"]

#: Largest half-angle of a hodograph cone for the batch's one-crossing test (:func:`at_most_one`): uniqueness
#: needs only < pi/2 (a convex cone); the limit keeps Newton's start from the sub-pair's centre good.
CONE_LIMIT = 1.5

_COLS = {}
_BINOMS = {}


def to_stack(H):
    """The stack ``(d, n+1, K)`` (contiguous) of an array of K curves ``(K, n+1, d)``."""
    return np.ascontiguousarray(np.asarray(H).transpose(2, 1, 0))


def _col(m):
    xs = _COLS.get(m)
    if xs is None:
        xs = _COLS[m] = np.linspace(0.0, 1.0, m)[:, None]
    return xs


def _binoms(n):
    b = _BINOMS.get(n)
    if b is None:
        b = _BINOMS[n] = [float(math.comb(n, i)) for i in range(n + 1)]
    return b


# --- de Casteljau (2.4): left and right parts, segments, halves ------------------------------------------
def _de_casteljau_part(C, u, tmp, right):
    """The levels of de Casteljau's algorithm (2.4) at u on one work array: the left part (first points of the
    levels) on ``[0, u]``, or the right part (last points) on ``[u, 1]``, which works in C itself."""
    n = C.shape[1] - 1
    tmp = np.empty_like(C) if tmp is None else tmp
    out = np.empty_like(C)
    work = C if right else C.copy()
    end = n if right else 0
    out[:, end] = C[:, end]
    for j in range(1, n + 1):
        m = n + 1 - j
        w, t = work[:, :m], tmp[:, :m]
        np.subtract(work[:, 1:m + 1], w, out=t)
        t *= u
        w += t
        out[:, n - j if right else j] = work[:, m - 1 if right else 0]
    return out


def de_casteljau_left(C, u, tmp=None):
    """Left parts on ``[0, u]`` of the stack C (de Casteljau, 2.4), on one work array (``tmp``: scratch space
    of C's shape, allocated when None)."""
    return _de_casteljau_part(C, u, tmp, right=False)


def de_casteljau_right(C, u, tmp=None):
    """Right parts on ``[u, 1]`` of the stack C; overwrites C."""
    return _de_casteljau_part(C, u, tmp, right=True)


def segment(C, a, b, skip_ends=False):
    """The pieces over ``[a, b]`` of the curves of the stack ``C``, reparametrized to [0, 1]: de Casteljau (2.4)
    at b, then the right part of that at ``a / b``.

    With ``skip_ends`` the columns with ``b = 1`` (or ``a = 0``) skip the first (second) pass when they are
    many (a clip often keeps one end); the first pass at ``b = 1`` is the identity only up to rounding, so a
    column's result then depends on its neighbours: engines whose pairs must not depend on the rest of the
    stack leave it off."""
    if not skip_ends:
        out = de_casteljau_left(C, b)
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(b > 0, a / b, 0.0)
        return de_casteljau_right(out, r)
    J = C.shape[2]
    out = C.copy()
    cut = b < 1.0
    cols = np.flatnonzero(cut) if cut.sum() < 0.8 * J else None
    if cols is None:
        out = de_casteljau_left(C, b)
    elif cols.size:
        out[:, :, cols] = de_casteljau_left(C[:, :, cols], b[cols])
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(b > 0, a / b, 0.0)
    cut = r > 0.0
    cols = np.flatnonzero(cut) if cut.sum() < 0.8 * J else None
    if cols is None:
        return de_casteljau_right(out, r)
    if cols.size:
        out[:, :, cols] = de_casteljau_right(out[:, :, cols], r[cols])
    return out


def halves(C):
    """``(left, right)``: the halves on ``[0, 1/2]`` and ``[1/2, 1]`` of every curve of the stack (2.4 at 1/2,
    exact up to the rounding of the midpoints)."""
    n = C.shape[1] - 1
    left = np.empty_like(C)
    right = np.empty_like(C)
    pts = C
    left[:, 0], right[:, n] = C[:, 0], C[:, n]
    for j in range(1, n + 1):
        pts = 0.5 * (pts[:, :-1] + pts[:, 1:])
        left[:, j] = pts[:, 0]
        right[:, n - j] = pts[:, -1]
    return left, right


# --- evaluation -------------------------------------------------------------------------------------------
def bernstein_rows(C, u, scaled=False):
    """Values ``(d, K)`` of the stack ``C`` at ``u`` ((K,) or (d, K)): sum c_i C(n,i) u^i (1-u)^(n-i) by the
    nested scheme without division, O(n) rows instead of de Casteljau's O(n^2); on [0, 1] its rounding error
    is of the size of de Casteljau's. ``scaled``: C holds ``C(n,i) c_i`` already (:func:`binomial_scaled`, for
    many evaluations of one stack)."""
    n = C.shape[1] - 1
    if n == 0:
        return C[:, 0] + 0.0 * u
    s = 1.0 - u
    acc = C[:, 0] * s
    un = u
    if scaled:
        for i in range(1, n):
            acc = (acc + un * C[:, i]) * s
            un = un * u
    else:
        bc = _binoms(n)
        for i in range(1, n):
            acc = (acc + (bc[i] * un) * C[:, i]) * s
            un = un * u
    return acc + un * C[:, n]


def binomial_scaled(C):
    """The stack with coefficients ``C(n,i) c_i`` (for :func:`bernstein_rows` with ``scaled``)."""
    n = C.shape[1] - 1
    return C * np.array(_binoms(n))[:, None]


def evaluate_d1(C, u):
    """``(x, dx, w)``: Cartesian points ``(2, K)``, first derivatives ``(2, K)`` and weights ``(K,)`` of every
    curve of the homogeneous stack ``C`` (3, n+1, K) at its own ``u`` (de Casteljau to the last level, whose
    difference is the derivative, §2.7; quotient rule for X/W)."""
    pts = C
    n = C.shape[1] - 1
    for _ in range(n - 1):
        pts = pts[:, :-1] + u * (pts[:, 1:] - pts[:, :-1])
    h = pts[:, 0] + u * (pts[:, 1] - pts[:, 0])
    dh = n * (pts[:, 1] - pts[:, 0])
    w = h[2:3]
    x = h[:2] / w
    dx = (dh[:2] - x * dh[2:3]) / w
    return x, dx, w[0]


def evaluate_d2(C, u):
    """``(x, x', x'')`` ``(2, K)`` each: points, first and second derivatives of the homogeneous stack at u."""
    n = C.shape[1] - 1
    pts = C
    for _ in range(max(n - 2, 0)):
        pts = pts[:, :-1] + u * (pts[:, 1:] - pts[:, :-1])
    if n == 1:
        h = pts[:, 0] + u * (pts[:, 1] - pts[:, 0])
        d1 = pts[:, 1] - pts[:, 0]
        d2 = np.zeros_like(d1)
    else:
        a = pts[:, 0] + u * (pts[:, 1] - pts[:, 0])
        b = pts[:, 1] + u * (pts[:, 2] - pts[:, 1])
        h = a + u * (b - a)
        d1 = n * (b - a)
        d2 = n * (n - 1) * (pts[:, 2] - 2 * pts[:, 1] + pts[:, 0])
    w, w1, w2 = h[2:3], d1[2:3], d2[2:3]
    x = h[:2] / w
    x1 = (d1[:2] - x * w1) / w
    x2 = (d2[:2] - 2 * x1 * w1 - x * w2) / w
    return x, x1, x2


def cross(a, b):
    """The cross product ``a_x b_y - a_y b_x`` of vectors along axis 0."""
    return a[0] * b[1] - a[1] * b[0]


def sine(dx, dy):
    """``|sin|`` of the angle between the vectors ``dx``, ``dy`` (2, K) (0 where one of them vanishes)."""
    return np.abs(cross(dx, dy)) / np.maximum(np.hypot(dx[0], dx[1]) * np.hypot(dy[0], dy[1]), 1e-300)


# --- clipping and cones -----------------------------------------------------------------------------------
def fan_clip(y):
    """The clip of §7.7.8 on the columns of ``y`` (m, R): the range ``(lo, hi)`` of u where the explicit curve
    ``(i/(m-1), y_i)`` can reach ``y <= 0``.

    From ``E_0`` (above the axis) the lines ``E_0 E_i`` fan out; the steepest one bounds the convex hull from
    below, so where it meets the axis is a safe left clip (the seed's V_i), likewise from ``E_n`` on the right.
    O(n) per column instead of the exact hull's O(n^2), and equal to it in most cases (Fig. 7.13). Columns
    with every ``y_i > 0`` give no meaningful range: test ``(y <= 0).any(axis=0)``.
    """
    m = y.shape[0]
    xs = _col(m)
    y0 = y[:1]
    yn = y[-1:]
    with np.errstate(divide="ignore", invalid="ignore"):
        left = np.where(y[1:] < y0, xs[1:] * (y0 / (y0 - y[1:])), np.inf).min(axis=0)
        right = np.where(y[:-1] < yn, 1.0 - (1.0 - xs[:-1]) * (yn / (yn - y[:-1])), -np.inf).max(axis=0)
    return np.where(y0[0] <= 0, 0.0, left), np.where(yn[0] <= 0, 1.0, right)


def _cone_about(d, u):
    """``(centre angle, half-width)`` of the directions ``d`` (2, m, K) about the chords ``u`` (2, K) (pi where
    they are not all inside the open half-plane ahead of the chord; zero vectors add no direction).

    Inside that half-plane a direction's angle to the chord grows with its slope ``cross / dot`` (the tangent of
    the angle), so only the two extreme slopes need an arctangent."""
    ln = np.hypot(u[0], u[1])
    u = u / np.where(ln > 0, ln, 1.0)
    crs = u[0] * d[1] - u[1] * d[0]
    dot = d[0] * u[0] + d[1] * u[1]
    zero = (d[0] == 0) & (d[1] == 0)
    ahead = np.all((dot > 0) | zero, axis=0) & (ln > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = crs / dot
    lo = np.arctan(np.where(zero, np.inf, slope).min(axis=0))
    hi = np.arctan(np.where(zero, -np.inf, slope).max(axis=0))
    alpha = np.arctan2(u[1], u[0])
    return alpha + 0.5 * (lo + hi), np.where(ahead, 0.5 * (hi - lo), np.pi)


def cone(C):
    """The tightest cone about the chord holding the hodograph vectors (§2.7) of each curve of the polynomial
    stack ``C`` (2 or more rows, the first two x and y): ``(centre angle, half-width)``."""
    return _cone_about(C[:2, 1:] - C[:2, :-1], C[:2, -1] - C[:2, 0])


_PRODUCTS = {}


def rational_cone(H):
    """:func:`cone` of the homogeneous stack ``H`` (3, n+1, K) (weights > 0): the tangent of ``X / W`` has the
    direction of ``X'W - XW'``, whose Bernstein coefficients of degree 2n - 1 (products of Bernstein
    polynomials, ``C(n-1, i) C(n, j) / C(2n-1, i+j)``) hold it in their cone; about the Cartesian chord."""
    n = H.shape[1] - 1
    T = _PRODUCTS.get(n)
    if T is None:
        T = np.zeros((2 * n, n, n + 1))
        for i in range(n):
            for j in range(n + 1):
                T[i + j, i, j] = math.comb(n - 1, i) * math.comb(n, j) / math.comb(2 * n - 1, i + j)
        T = _PRODUCTS[n] = T.reshape(2 * n, n * (n + 1))
    X, W = H[:2], H[2]
    dX, dW = X[:, 1:] - X[:, :-1], W[1:] - W[:-1]
    D = dX[:, :, None] * W[None, None] - X[:, None] * dW[None, :, None]  # (2, n, n+1, K): i, j
    N = np.matmul(T, D.reshape(2, n * (n + 1), -1))
    return _cone_about(N, X[:, -1] / W[-1] - X[:, 0] / W[0])


def at_most_one(A, B, limit=CONE_LIMIT, rational=False):
    """True where the sub-curves ``A[..., k]``, ``B[..., k]`` can meet at most once (a sound test).

    If the cones (:func:`cone`; :func:`rational_cone` for homogeneous stacks with ``rational``) of A's and B's
    tangents, as sets of lines (directions mod pi), are disjoint, two common points would give parallel chords
    ``A(s2) - A(s1) = B(t2) - B(t1)`` from the two cones: impossible. ``limit`` bounds each half-width
    (uniqueness needs only < pi/2, a convex cone; a smaller limit keeps Newton's start from the sub-pair's
    centre good)."""
    cone_of = rational_cone if rational else cone
    return cones_apart(*cone_of(A), *cone_of(B), limit)


def cones_apart(ca, aa, cb, ab, limit):
    """:func:`at_most_one` from the cones ``(centre, half-width)`` of :func:`cone`."""
    gap = np.mod(ca - cb + 0.5 * np.pi, np.pi) - 0.5 * np.pi  # the angle between the centre lines
    return (aa < limit) & (ab < limit) & (aa + ab < np.abs(gap) - 1e-9)


def chord_start(A, B):
    """``(s, t)``: where the chords of the curves of the stacks A and B cross (clipped onto [0, 1]; 1/2 where
    they are parallel), a start for Newton's method on sub-pairs that meet once and are nearly straight."""
    if A.shape[0] == 3:
        p0, p1, q0, q1 = A[:2, 0] / A[2, 0], A[:2, -1] / A[2, -1], B[:2, 0] / B[2, 0], B[:2, -1] / B[2, -1]
    else:
        p0, p1, q0, q1 = A[:2, 0], A[:2, -1], B[:2, 0], B[:2, -1]
    d1, d2, r = p1 - p0, q1 - q0, q0 - p0
    den = cross(d1, d2)
    ok = den != 0
    den = np.where(ok, den, 1.0)
    s = np.where(ok, cross(r, d2) / den, 0.5)
    t = np.where(ok, cross(r, d1) / den, 0.5)
    return np.minimum(np.maximum(s, 0.0), 1.0), np.minimum(np.maximum(t, 0.0), 1.0)


def fat_lines(S, delta, tight=True):
    """The fat line (7.6) parallel to the chord of every curve of the Cartesian stack ``S`` (2, n+1, J): unit
    normal ``(a, b)``, offset ``c`` (distance ``a x + b y + c``) and band ``[dmin, dmax]``.

    For degree 2 or 3 the chord's end distances vanish and the band is the tighter one of Sederberg and
    Nishita (1990): ``d_1 / 2`` for a quadratic; for a cubic 3/4 of the extreme inner distance when
    ``d_1 d_2 > 0`` (``B_1 + B_2 <= 3/4``), else 4/9 (``max B_1 = 4/9``).
    """
    x0, y0 = S[0, 0], S[1, 0]
    dx, dy = S[0, -1] - x0, S[1, -1] - y0
    ln = np.hypot(dx, dy)
    closed = ln <= 1e-9
    if closed.any():  # a closed piece: any direction gives a valid (if wide) fat line
        ln = np.where(closed, 1.0, ln)
        dx = np.where(closed, 0.0, dx)
        dy = np.where(closed, -1.0, dy)
    a = -dy / ln
    b = dx / ln
    c = -(a * x0 + b * y0)
    d = a * S[0] + b * S[1] + c
    n = S.shape[1] - 1
    if tight and n in (2, 3):
        e = np.maximum(np.abs(d[0]), np.abs(d[-1])) + delta  # the end distances vanish up to rounding
        if n == 2:
            dmin = 0.5 * np.minimum(d[1], 0.0) - e
            dmax = 0.5 * np.maximum(d[1], 0.0) + e
        else:
            f = np.where(d[1] * d[2] > 0, 0.75, 4.0 / 9.0)
            dmin = f * np.minimum(np.minimum(d[1], d[2]), 0.0) - e
            dmax = f * np.maximum(np.maximum(d[1], d[2]), 0.0) + e
        if closed.any():
            dmin = np.where(closed, d.min(axis=0) - delta, dmin)
            dmax = np.where(closed, d.max(axis=0) + delta, dmax)
    else:
        dmin = d.min(axis=0) - delta
        dmax = d.max(axis=0) + delta
    return a, b, c, dmin, dmax

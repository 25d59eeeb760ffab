"""Triangular Bézier patches, polynomial and rational (seed 002 "Triangular Bézier Surfaces"; 000 §15.9.2).

A patch of degree n has the ``(n+1)(n+2)/2`` control points ``P_ijk``, ``i + j + k = n``, stored in the order
``[(i, j, n-i-j) for i in range(n+1) for j in range(n+1-i)]``, and is

    ``p(u, v, w) = sum B^n_ijk(u, v, w) P_ijk``,  ``B^n_ijk = n!/(i! j! k!) u^i v^j w^k``  (15.58),

in barycentric coordinates ``(u, v, w)``, ``u + v + w = 1`` (``bary[:, 0]`` pairs with i). Rational patches
work in homogeneous coordinates ``(w_ijk P_ijk, w_ijk)``, so one code path serves both.

Everything goes through the blossom: one barycentric de Casteljau step with argument ``a`` maps the net of
degree m to degree m-1 by ``b'_ijk = a_0 b_(i+1)jk + a_1 b_i(j+1)k + a_2 b_ij(k+1)``. The same n steps at
one point evaluate; steps with a direction (coordinates summing to 0) give directional derivatives; steps
with the corners of a sub-triangle give its control net (subdivision).
"""
import math

import numpy as np

from cagd_wb.core import surface_curvature
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.rational import surface_derivatives
from cagd_wb.core.validate import MAX_DEGREE, as_array, as_order, as_points, as_weights
from cagd_wb.errors import DomainError, GeometryError

# Barycentric rows are accepted when they sum to 1 within this many ulps (1 - u - v rounds once or twice).
_SUM_ULPS = 16


def triangle_indices(n):
    """The multi-indices ``(i, j, k)`` of degree n in storage order."""
    return [(i, j, n - i - j) for i in range(n + 1) for j in range(n + 1 - i)]


def degree_from_count(count, name="points"):
    """The degree n with ``(n+1)(n+2)/2 == count``, or :class:`GeometryError`."""
    n = int(round((math.sqrt(8 * count + 1) - 3) / 2))
    if n < 0 or (n + 1) * (n + 2) // 2 != count:
        raise GeometryError(f"{name}: a triangular patch has (n+1)(n+2)/2 points (1, 3, 6, 10, ...), got {count}")
    if n > MAX_DEGREE:
        raise GeometryError(f"{name}: degree {n} is above the limit {MAX_DEGREE}")
    return n


def check_barycentric(bary, name="bary", extrapolate=False):
    """``(array (N, 3), was_single)``: rows summing to 1; outside the triangle only with ``extrapolate``."""
    b = as_array(bary, name)
    single = b.ndim == 1
    b = np.atleast_2d(b)
    if b.ndim != 2 or b.shape[1] != 3:
        raise DomainError(f"{name}: barycentric coordinates must have shape (N, 3) or (3,), got {np.shape(bary)}")
    s = b.sum(axis=1)
    off = np.abs(s - 1.0) > _SUM_ULPS * np.finfo(float).eps * np.maximum(1.0, np.abs(b).max(axis=1))
    if off.any():
        r = int(np.flatnonzero(off)[0])
        raise DomainError(f"{name}: row {r} sums to {s[r]!r}, barycentric coordinates sum to 1")
    if not extrapolate:
        neg = b < -_SUM_ULPS * np.finfo(float).eps
        if neg.any():
            r = int(np.flatnonzero(neg.any(axis=1))[0])
            c = int(np.flatnonzero(neg[r])[0])
            raise DomainError(f"{name}: row {r} {tuple(float(x) for x in b[r])} lies outside the triangle "
                              f"(coordinate {c} is {b[r, c]:g} < 0); pass extrapolate=True to evaluate there")
    return b, single


def _direction(d, name):
    a = as_array(d, name)
    if a.shape != (3,):
        raise DomainError(f"{name}: a direction has 3 barycentric components, got shape {a.shape}")
    if abs(a.sum()) > _SUM_ULPS * np.finfo(float).eps * max(1.0, np.abs(a).max()):
        raise DomainError(f"{name}: a direction's barycentric components sum to 0, these sum to {a.sum():g}")
    if not np.any(a):
        raise DomainError(f"{name}: the direction is zero")
    return a


class TriangularBezier:
    """A triangular Bézier patch of degree n (15.58); ``weights`` of shape ``(N,)`` make it rational."""

    def __init__(self, points, weights=None):
        p = as_points(points, "points")
        self._n = degree_from_count(p.shape[0])
        self._points = p
        self._weights = None if weights is None else as_weights(weights, p.shape[0])
        self._points.flags.writeable = False
        if self._weights is not None:
            self._weights.flags.writeable = False

    points = property(lambda self: self._points)
    weights = property(lambda self: self._weights, doc="The weights, or ``None`` when polynomial.")
    degree = property(lambda self: self._n)
    dim = property(lambda self: self._points.shape[1])
    is_rational = property(lambda self: self._weights is not None)

    def index(self, i, j):
        """Row of ``P_(i, j, n-i-j)`` in :attr:`points`."""
        return i * (self._n + 1) - i * (i - 1) // 2 + j

    def homogeneous(self):
        w = np.ones(self._points.shape[0]) if self._weights is None else self._weights
        return np.hstack([self._points * w[:, None], w[:, None]])

    def _ctrl(self):
        return self._points if self._weights is None else self.homogeneous()

    def _dense(self, ctrl=None):
        """The net as a dense ``(n+1, n+1, 1, D)`` array ``C[i, j] = b_(i, j, n-i-j)`` (zero where i+j > n)."""
        ctrl = self._ctrl() if ctrl is None else ctrl
        n = self._n
        c = np.zeros((n + 1, n + 1, 1, ctrl.shape[1]))
        for r, (i, j, _) in enumerate(triangle_indices(n)):
            c[i, j, 0] = ctrl[r]
        return c

    def _from_h(self, h):
        if self._weights is None:
            return TriangularBezier(h[:, :-1])
        return TriangularBezier(h[:, :-1] / h[:, -1:], h[:, -1])

    # --- the blossom ---------------------------------------------------------------------------
    def blossom(self, args):
        """The (homogeneous, when rational) blossom at the n barycentric arguments ``args``.

        ``args`` is a list of n arrays, each ``(M, 3)`` or ``(3,)``; returns ``(M, D)``. One de Casteljau
        step per argument, vectorized over the M points.
        """
        if len(args) != self._n:
            raise GeometryError(f"args: the blossom of a degree-{self._n} patch takes {self._n} arguments, "
                                f"got {len(args)}")
        args = [np.atleast_2d(np.asarray(a, dtype=float)) for a in args]
        m = max([a.shape[0] for a in args] + [1])
        width = self._ctrl().shape[1]
        # The dense levels hold (n+1)^2 points per parameter: work in chunks of about 32 MiB.
        chunk = max(1, (1 << 22) // ((self._n + 1) ** 2 * width))
        out = np.empty((m, width))
        base = self._dense()
        for lo in range(0, m, chunk):
            c = base
            for a in args:
                a = a if a.shape[0] == 1 else a[lo:lo + chunk]
                # b'_ij = a0 b_(i+1)j + a1 b_i(j+1) + a2 b_ij; entries with i + j > level are never read.
                c = (a[:, 0, None] * c[1:, :-1] + a[:, 1, None] * c[:-1, 1:] + a[:, 2, None] * c[:-1, :-1])
            out[lo:lo + chunk] = c[0, 0]
        return out

    # --- evaluation ----------------------------------------------------------------------------
    def evaluate(self, bary, extrapolate=False):
        """Points at barycentric ``bary`` ``(N, 3)`` by de Casteljau: ``(N, dim)`` (``(dim,)`` for one row)."""
        b, single = check_barycentric(bary, "bary", extrapolate)
        out = self.blossom([b] * self._n) if self._n else np.repeat(self._ctrl()[:1], b.shape[0], axis=0)
        if self._weights is not None:
            out = out[:, :-1] / out[:, -1:]
        return out[0] if single else out

    def bernstein(self, bary, extrapolate=False):
        """The basis ``B^n_ijk(bary)`` in storage order: ``(N, (n+1)(n+2)/2)`` (15.58)."""
        b, _ = check_barycentric(bary, "bary", extrapolate)
        n = self._n
        cols = []
        for i, j, k in triangle_indices(n):
            coef = math.factorial(n) / (math.factorial(i) * math.factorial(j) * math.factorial(k))
            cols.append(coef * b[:, 0] ** i * b[:, 1] ** j * b[:, 2] ** k)
        return np.stack(cols, axis=1)

    def evaluate_bernstein(self, bary, extrapolate=False):
        """Points by the direct Bernstein sum (15.58); the reference for :meth:`evaluate`."""
        b, single = check_barycentric(bary, "bary", extrapolate)
        out = self.bernstein(b, extrapolate=True) @ self._ctrl()
        if self._weights is not None:
            out = out[:, :-1] / out[:, -1:]
        return out[0] if single else out

    def derivatives(self, bary, order=1, directions=((1.0, 0.0, -1.0), (0.0, 1.0, -1.0)), extrapolate=False):
        """``D[k, l]``: the k-th derivative along ``directions[0]`` and l-th along ``directions[1]``, k + l <= order.

        Shape ``(order+1, order+1, N, dim)`` (entries with k + l > order zero), the layout of
        :meth:`BSplineSurface.derivatives`. The default directions make ``D[1, 0] = dp/du`` and
        ``D[0, 1] = dp/dv`` with ``w = 1 - u - v`` (seed 002). Homogeneous derivative
        ``n!/(n-k-l)! * blossom(bary^(n-k-l), d1^k, d2^l)``; rational ones by the quotient rule.
        """
        b, _ = check_barycentric(bary, "bary", extrapolate)
        order = as_order(order, "order")
        d1, d2 = (_direction(d, f"directions[{i}]") for i, d in enumerate(directions))
        n = self._n
        width = self._ctrl().shape[1]
        out = np.zeros((order + 1, order + 1, b.shape[0], width))
        for k in range(order + 1):
            for l in range(order + 1 - k):
                if k + l > n:
                    continue
                args = [b] * (n - k - l) + [d1] * k + [d2] * l
                scale = math.factorial(n) / math.factorial(n - k - l)
                out[k, l] = scale * self.blossom(args)
        if self._weights is not None:
            return surface_derivatives(out)
        return out

    def directional_derivative(self, bary, direction, k=1, extrapolate=False):
        """The k-th derivative along the barycentric ``direction`` (components summing to 0): ``(N, dim)``."""
        d = self.derivatives(bary, k, (direction, direction), extrapolate)
        single = np.ndim(bary) == 1
        return d[k, 0][0] if single else d[k, 0]

    def normal(self, bary, extrapolate=False):
        """Unit normals ``p_u x p_v / |p_u x p_v|`` (seed 002, Definition 43 for triangles), 3-D patches."""
        if self.dim != 3:
            raise GeometryError(f"normal: the patch must be 3-D, it has dimension {self.dim}")
        d = self.derivatives(bary, 1, extrapolate=extrapolate)
        nrm = np.cross(d[1, 0], d[0, 1])
        length = np.linalg.norm(nrm, axis=1, keepdims=True)
        if np.any(length == 0):
            r = int(np.flatnonzero(length[:, 0] == 0)[0])
            raise GeometryError(f"bary: the patch has no normal at row {r} (p_u x p_v = 0)")
        out = nrm / length
        return out[0] if np.ndim(bary) == 1 else out

    def curvatures(self, bary, extrapolate=False):
        """``(K, H, k1, k2)`` at ``bary`` from the derivatives in ``(u, v)`` (§15.9), 3-D patches."""
        if self.dim != 3:
            raise GeometryError(f"curvatures: the patch must be 3-D, it has dimension {self.dim}")
        d = self.derivatives(bary, 2, extrapolate=extrapolate)
        return surface_curvature.curvatures_from_derivatives(d[1, 0], d[0, 1], d[2, 0], d[1, 1], d[0, 2])

    def corner_curvatures(self):
        """``(K, H)`` at the corner ``P_(0,0,n)`` by the control-net formulas (15.59), (15.60)."""
        return surface_curvature.triangular_corner_curvatures(self._points, self._n, self._weights)

    # --- operations ----------------------------------------------------------------------------
    def restrict(self, corners, extrapolate=False):
        """The patch over the sub-triangle with barycentric ``corners`` ``(3, 3)``: exact, same degree.

        Its control points are blossom values ``b_ijk = blossom(q0^i, q1^j, q2^k)`` (the blossom's
        reparametrization property), computed for all of them in one vectorized pass.
        """
        q, _ = check_barycentric(corners, "corners", extrapolate)
        if q.shape[0] != 3:
            raise DomainError(f"corners: a sub-triangle has 3 corners, got {q.shape[0]}")
        n = self._n
        if n == 0:
            return self
        idx = np.array(triangle_indices(n))
        args = []
        for r in range(n):
            pick = np.where(r < idx[:, 0], 0, np.where(r < idx[:, 0] + idx[:, 1], 1, 2))
            args.append(q[pick])
        h = self.blossom(args)
        if self._weights is None:
            return TriangularBezier(h)
        return TriangularBezier(h[:, :-1] / h[:, -1:], h[:, -1])

    def subdivide(self, bary):
        """Split at the point ``bary`` into three patches over ``(p, e1, e2)``, ``(e0, p, e2)``, ``(e0, e1, p)``."""
        b, _ = check_barycentric(bary, "bary")
        if b.shape[0] != 1:
            raise DomainError(f"bary: subdivide splits at one point, got {b.shape[0]}")
        e = np.eye(3)
        return tuple(self.restrict(np.vstack([b[0] if r == c else e[r] for r in range(3)])) for c in range(3))

    def split4(self):
        """Midpoint subdivision into four patches: three at the corners, the middle one last."""
        e = np.eye(3)
        m01, m12, m02 = (e[0] + e[1]) / 2, (e[1] + e[2]) / 2, (e[0] + e[2]) / 2
        return (self.restrict([e[0], m01, m02]), self.restrict([m01, e[1], m12]),
                self.restrict([m02, m12, e[2]]), self.restrict([m12, m02, m01]))

    def elevate(self, r=1):
        """Degree elevation by r: ``b'_ijk = (i b_(i-1)jk + j b_i(j-1)k + k b_ij(k-1)) / (n+1)`` per step."""
        r = as_order(r, "r", maximum=MAX_DEGREE)
        patch = self
        for _ in range(r):
            n = patch.degree
            h = patch.homogeneous()
            out = []
            for i, j, k in triangle_indices(n + 1):
                acc = np.zeros(h.shape[1])
                if i:
                    acc += i * h[patch.index(i - 1, j)]
                if j:
                    acc += j * h[patch.index(i, j - 1)]
                if k:
                    acc += k * h[patch.index(i, j)]
                out.append(acc / (n + 1))
            patch = patch._from_h(np.array(out))
        return patch

    def to_tensor(self):
        """The same surface as a degenerate tensor-product Bézier patch of degree ``(n, n)`` (exact).

        The map ``(s, t) -> (u, v, w) = (s, t(1-s), (1-s)(1-t))`` sends the unit square onto the triangle,
        collapsing the edge ``s = 1`` to the corner ``u = 1``; ``tensor(s, t) = triangle(u, v, w)``. Being
        bilinear, it composes into the bi-blossom
        ``Q_ab = sum_c C(a, c) C(n-a, b-c) / C(n, b) * b_(a, b-c, n-a-b+c)`` (the average over how the
        t-arguments pair with the s-arguments; the corners (1, 0) and (1, 1) of the square both go to e0).
        """
        n = self._n
        if n == 0:
            raise GeometryError("to_tensor: a degree-0 patch is a point, not a surface")
        h = self.homogeneous()
        q = np.zeros((n + 1, n + 1, h.shape[1]))
        for a in range(n + 1):
            for b in range(n + 1):
                for c in range(max(0, a + b - n), min(a, b) + 1):
                    coef = math.comb(a, c) * math.comb(n - a, b - c) / math.comb(n, b)
                    q[a, b] += coef * h[self.index(a, b - c)]
        if self._weights is None:
            return BezierSurface(q[..., :-1])
        return BezierSurface(q[..., :-1] / q[..., -1:], q[..., -1])

    @staticmethod
    def tensor_to_barycentric(s, t):
        """``(u, v, w)`` of the tensor-product parameters ``(s, t)`` of :meth:`to_tensor`: ``(N, 3)``."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.stack([s, t * (1 - s), (1 - s) * (1 - t)], axis=1)

"""Tensor-product Bézier surface patches (seed §15.1-15.3), polynomial or rational.

``S(s, t) = sum_ij B_i^m(s) B_j^n(t) P_ij`` (15.1) on [0, 1]^2; rational patches weight each point and
are evaluated in homogeneous coordinates. Points have shape ``(m+1, n+1, dim)``.
"""
import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import check_domain
from cagd_wb.core.bspline import MAX_RATIONAL_ORDER, unit_normals
from cagd_wb.core.rational import surface_derivatives
from cagd_wb.core.validate import MAX_DEGREE, as_array, as_order, as_real, as_weights, check_array_size
from cagd_wb.errors import DegreeError, DomainError, GeometryError


class BezierSurface:
    """A Bézier patch of degree ``(m, n)``; ``weights`` of shape ``(m+1, n+1)`` make it rational."""

    def __init__(self, points, weights=None):
        p = as_array(points, "points", finite=False)
        if p.ndim != 3 or p.shape[0] < 2 or p.shape[1] < 2 or p.shape[2] < 1:
            raise GeometryError(f"points: patch control points must have shape (m+1, n+1, dim) with m, n >= 1, "
                                f"got {p.shape}")
        if max(p.shape[:2]) - 1 > MAX_DEGREE:
            raise DegreeError(f"points: degree {(p.shape[0] - 1, p.shape[1] - 1)} is above MAX_DEGREE = {MAX_DEGREE}")
        if not np.all(np.isfinite(p)):
            i, j = np.argwhere(~np.isfinite(p).all(axis=2))[0]
            raise GeometryError(f"points: control point ({i}, {j}) is not finite (non-finite coordinate)")
        self._points = p
        self._weights = None if weights is None else as_weights(weights, p.shape[:2], "weights")
        self._points.flags.writeable = False
        if self._weights is not None:
            self._weights.flags.writeable = False

    points = property(lambda self: self._points)
    weights = property(lambda self: self._weights)
    is_rational = property(lambda self: self._weights is not None)
    degree = property(lambda self: (self._points.shape[0] - 1, self._points.shape[1] - 1))
    dim = property(lambda self: self._points.shape[2])

    def homogeneous(self):
        w = np.ones(self._points.shape[:2]) if self._weights is None else self._weights
        return np.concatenate([self._points * w[..., None], w[..., None]], axis=2)

    def _ctrl(self):
        return self._points if self._weights is None else self.homogeneous()

    def evaluate(self, s, t):
        """Points at the pairs ``(s[i], t[i])`` (15.1): shape ``(N, dim)``."""
        scalar = np.ndim(s) == 0 and np.ndim(t) == 0
        s, t = self._st(s, t)
        m, n = self.degree
        out = np.einsum("ki,kj,ijd->kd", bn.basis(m, s), bn.basis(n, t), self._ctrl())
        if self._weights is not None:
            out = out[:, :-1] / out[:, -1:]
        return out[0] if scalar else out

    def derivatives(self, s, t, order=1):
        """``D[k, l] = d^(k+l) S / ds^k dt^l`` for ``k + l <= order``: shape ``(order+1, order+1, N, dim)`` (§15.3)."""
        order = as_order(order, "order", maximum=MAX_DEGREE if self._weights is None else MAX_RATIONAL_ORDER)
        s, t = self._st(s, t)
        m, n = self.degree
        ctrl = self._ctrl()
        check_array_size((order + 1, order + 1, s.size, ctrl.shape[2]), "derivatives")
        out = np.zeros((order + 1, order + 1, s.size, ctrl.shape[2]))
        rational = self._weights is not None
        for k in range(order + 1 if rational else min(order, m) + 1):  # higher polynomial ones are 0
            bs = bn.basis_derivatives(m, s, k)
            for l in range(order + 1 - k if rational else min(order - k, n) + 1):
                out[k, l] = np.einsum("ki,kj,ijd->kd", bs, bn.basis_derivatives(n, t, l), ctrl)
        return surface_derivatives(out) if self._weights is not None else out

    def _st(self, s, t):
        s = np.atleast_1d(check_domain(s, 0.0, 1.0, "s")).ravel()
        t = np.atleast_1d(check_domain(t, 0.0, 1.0, "t")).ravel()
        if s.shape != t.shape:
            raise GeometryError(f"t: s and t must have equal lengths, got {s.size} and {t.size}")
        return s, t

    def normal(self, s, t):
        """Unit normals ``S_s x S_t`` normalized (§15.3); the zero vector where ``S_s x S_t = 0`` (a degenerate
        corner or collapsed edge), never NaN (:func:`cagd_wb.core.bspline.unit_normals`)."""
        if self.dim != 3:
            raise GeometryError(f"points: normals need a 3-D patch, got dimension {self.dim}")
        d = self.derivatives(s, t, 1)
        return unit_normals(d[1, 0], d[0, 1])

    def subdivide_s(self, s):
        """Split at ``s`` with de Casteljau on every column (§15.2): two patches (0 < s < 1)."""
        s = _split_parameter(s, "s")
        h = self.homogeneous()
        left, right = bn.subdivide(h, s)
        return self._from_h(left), self._from_h(right)

    def subdivide_t(self, t):
        """Split at ``t`` with de Casteljau on every row (§15.2): two patches (0 < t < 1)."""
        t = _split_parameter(t, "t")
        h = np.swapaxes(self.homogeneous(), 0, 1)
        left, right = bn.subdivide(h, t)
        return self._from_h(np.swapaxes(left, 0, 1)), self._from_h(np.swapaxes(right, 0, 1))

    def _from_h(self, h):
        if self._weights is None:
            return BezierSurface(h[..., :-1])
        return BezierSurface(h[..., :-1] / h[..., -1:], h[..., -1])


def _split_parameter(x, name):
    x = as_real(x, name, error=DomainError)
    if not 0.0 < x < 1.0:
        raise DomainError(f"{name}: a split parameter must lie in (0, 1), got {x:g}")
    return x

"""Timmer's parametric cubic, Ball's (rational) cubic and Overhauser (Catmull-Rom) curves (seed ch. 5).

Each is a cubic with its own blending functions ``f_i(t)`` on [0, 1]; each converts exactly to a cubic
Bézier curve: the Bernstein coefficients of ``f_i`` form a 4 x 4 matrix ``C`` and the Bézier points are
``P_j = sum_i C[i, j] Q_i`` (for the rational Ball cubic the same map acts on homogeneous points).

- Timmer (§5.1): ``f = ((1-2t)(1-t)^2, 4t(1-t)^2, 4t^2(1-t), (2t-1)t^2)``; the curve passes through the
  midpoint of ``Q_1 Q_2`` at t = 1/2, and ``Q_1 = (P_0 + 3 P_1)/4``, ``Q_2 = (P_3 + 3 P_2)/4``.
- Ball (§5.2): ``f = ((1-t)^2, 2t(1-t)^2, 2t^2(1-t), t^2)``; with ``Q_1 = Q_2`` a quadratic (a conic when
  rational).
- Overhauser (§5.3): ``f = (-t/2 + t^2 - t^3/2, 1 - 5t^2/2 + 3t^3/2, t/2 + 2t^2 - 3t^3/2, -t^2/2 + t^3/2)``;
  a string of segments through ``Q_1 .. Q_(k-2)``, C1 with ``P'(0) = (Q_2 - Q_0)/2``.
"""
import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.validate import as_params, as_points, as_weights
from cagd_wb.errors import DomainError, GeometryError

#: Power coefficients (constant term first) of each family's blending functions, one row per f_i.
TIMMER = np.array([[1, -4, 5, -2], [0, 4, -8, 4], [0, 0, 4, -4], [0, 0, -1, 2]], dtype=float)
BALL = np.array([[1, -2, 1, 0], [0, 2, -4, 2], [0, 0, 2, -2], [0, 0, 1, 0]], dtype=float)
OVERHAUSER = np.array([[0, -0.5, 1, -0.5], [1, 0, -2.5, 1.5], [0, 0.5, 2, -1.5], [0, 0, -0.5, 0.5]])


def to_bezier_matrix(power_rows):
    """``C[i, j]``: the Bernstein coefficients of blending function i (Bézier point j = sum_i C[i, j] Q_i)."""
    return np.array([bn.power_to_bernstein(row) for row in np.asarray(power_rows, dtype=float)])


def blend(power_rows, t):
    """The blending functions at t: shape ``(len(t), 4)``."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    return np.vander(t, 4, increasing=True) @ np.asarray(power_rows, dtype=float).T


class _Cubic:
    ROWS = None

    def __init__(self, points, weights=None):
        self._points = as_points(points, "points", min_rows=4)
        if self._points.shape[0] != 4:
            raise GeometryError(f"points: a {type(self).__name__} has 4 control points, got {self._points.shape[0]}")
        self._weights = None if weights is None else as_weights(weights, 4)
        self._points.flags.writeable = False

    points = property(lambda self: self._points)
    weights = property(lambda self: self._weights)

    def evaluate(self, t):
        """Points from the blending functions themselves (not through the Bézier form)."""
        u, scalar = as_params(t)
        if np.any((u < 0) | (u > 1)):
            raise DomainError(f"t: {u[(u < 0) | (u > 1)][0]:g} is outside [0, 1]")
        f = blend(self.ROWS, u)
        if self._weights is None:
            out = f @ self._points
        else:
            fw = f * self._weights
            out = (fw @ self._points) / fw.sum(axis=1, keepdims=True)
        return out[0] if scalar else out

    def to_bezier(self):
        """The same curve as a cubic :class:`BezierCurve` (exact up to rounding of the 4 x 4 map)."""
        c = to_bezier_matrix(self.ROWS)
        w = np.ones(4) if self._weights is None else self._weights
        h = c.T @ np.hstack([self._points * w[:, None], w[:, None]])
        if self._weights is None:
            return BezierCurve(h[:, :-1])
        if np.any(h[:, -1] <= 0):
            raise GeometryError("weights: the Bézier form would have a weight <= 0 (not a positive rational Bézier)")
        return BezierCurve(h[:, :-1] / h[:, -1:], h[:, -1])


class TimmerCurve(_Cubic):
    """Timmer's parametric cubic (§5.1)."""
    ROWS = TIMMER

    def __init__(self, points):
        super().__init__(points)

    @classmethod
    def from_bezier(cls, curve):
        """The Timmer points of a polynomial cubic Bézier curve.

        ``Q_1 = (P_0 + 3 P_1)/4`` and ``Q_2 = (P_3 + 3 P_2)/4`` (the seed's example in §5.1).
        """
        if not isinstance(curve, BezierCurve) or curve.degree != 3 or curve.is_rational:
            raise GeometryError("curve: expected a polynomial cubic BezierCurve")
        p = curve.points
        return cls([p[0], (p[0] + 3 * p[1]) / 4, (p[3] + 3 * p[2]) / 4, p[3]])


class BallCurve(_Cubic):
    """Ball's cubic (§5.2), rational when weights are given (conics with ``Q_1 = Q_2``)."""
    ROWS = BALL


class OverhauserCurve:
    """A string of Overhauser (Catmull-Rom) segments (§5.3) through ``points[1:-1]``; t in [0, k - 3]."""

    def __init__(self, points):
        self._points = as_points(points, "points", min_rows=4)
        self._points.flags.writeable = False

    points = property(lambda self: self._points)
    segments = property(lambda self: self._points.shape[0] - 3)

    def evaluate(self, t):
        u, scalar = as_params(t)
        s = self.segments
        if np.any((u < 0) | (u > s)):
            raise DomainError(f"t: {u[(u < 0) | (u > s)][0]:g} is outside [0, {s}]")
        i = np.minimum(np.floor(u).astype(int), s - 1)
        f = blend(OVERHAUSER, u - i)
        idx = i[:, None] + np.arange(4)
        out = np.einsum("mj,mjd->md", f, self._points[idx])
        return out[0] if scalar else out

    def to_bezier(self):
        """One cubic :class:`BezierCurve` per segment, segment i on [i, i + 1]."""
        c = to_bezier_matrix(OVERHAUSER)
        return [BezierCurve(c.T @ self._points[i:i + 4], interval=(float(i), float(i + 1)))
                for i in range(self.segments)]

    def to_bspline(self):
        """The whole string as one C1 cubic :class:`BSplineCurve` (interior knots of multiplicity 2)."""
        pieces = self.to_bezier()
        pts = np.vstack([pieces[0].points] + [p.points[1:] for p in pieces[1:]])
        s = self.segments
        knots = np.concatenate([np.zeros(4), np.repeat(np.arange(1, s, dtype=float), 3), np.full(4, float(s))])
        curve = BSplineCurve(3, knots, pts)
        for u in range(1, s):  # C1 joints: one copy of each knot goes exactly (to rounding)
            curve = curve.remove_knot(float(u), 1, tol=1e-9 * (1 + float(np.abs(pts).max())))
        return curve

"""Timmer, Ball and Overhauser curves (seed ch. 5): blending functions, exact Bézier forms, the seed's facts."""
import numpy as np
import pytest

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.classic_cubics import BallCurve, OverhauserCurve, TimmerCurve
from cagd_wb.errors import DomainError, GeometryError

EPS = np.finfo(float).eps
Q = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 2.5], [4.0, 0.0]])
T = np.linspace(0, 1, 21)
# A 4 x 4 conversion with entries <= 4 applied to coordinates <= 4, then de Casteljau: a few dozen ulps.
TOL = 64 * EPS * 4


@pytest.mark.parametrize("cls", [TimmerCurve, BallCurve])
def test_bezier_form_is_the_same_curve(cls):
    c = cls(Q)
    assert np.abs(c.to_bezier().evaluate(T) - c.evaluate(T)).max() <= TOL


def test_timmer_passes_through_the_midpoint_and_the_seed_conversion():
    c = TimmerCurve(Q)
    assert np.abs(c.evaluate(0.5) - 0.5 * (Q[1] + Q[2])).max() <= TOL
    b = c.to_bezier()
    # The seed's example: Q_1 = (P_0 + 3 P_1)/4 and Q_2 = (P_3 + 3 P_2)/4.
    assert np.abs((b.points[0] + 3 * b.points[1]) / 4 - Q[1]).max() <= TOL
    assert np.abs((b.points[3] + 3 * b.points[2]) / 4 - Q[2]).max() <= TOL
    back = TimmerCurve.from_bezier(b)
    assert np.abs(back.points - Q).max() <= TOL


def test_ball_with_equal_middle_points_is_a_quadratic():
    q = np.array([Q[0], Q[1], Q[1], Q[3]])
    quad = BezierCurve([Q[0], Q[1], Q[3]])
    assert np.abs(BallCurve(q).evaluate(T) - quad.evaluate(T)).max() <= TOL


def test_rational_ball_quarter_circle():
    w = np.sqrt(0.5)
    c = BallCurve([[1, 0], [1, 1], [1, 1], [0, 1]], [1, w, w, 1])
    for curve in (c, c.to_bezier()):
        assert np.abs(np.linalg.norm(curve.evaluate(T), axis=1) - 1).max() <= 8 * EPS


def test_overhauser_interpolates_and_has_the_seed_slopes():
    pts = np.array([[0, 0], [1, 1], [2, 0.5], [3, 2], [4, 1.0], [5, 0]])
    c = OverhauserCurve(pts)
    assert np.abs(c.evaluate(np.arange(4.0)) - pts[1:5]).max() <= TOL
    for seg in c.to_bezier():
        a, b = seg.interval
        i = int(a)
        assert np.abs(seg.derivative(a) - 0.5 * (pts[i + 2] - pts[i])).max() <= TOL
        assert np.abs(seg.derivative(b) - 0.5 * (pts[i + 3] - pts[i + 1])).max() <= TOL
        t = np.linspace(a, b, 7)
        assert np.abs(seg.evaluate(t) - c.evaluate(t)).max() <= TOL
    s = c.to_bspline()
    assert s.points.shape[0] == 3 * c.segments + 1 - (c.segments - 1)
    t = np.linspace(0, c.segments, 31)
    assert np.abs(s.evaluate(t) - c.evaluate(t)).max() <= 1e-12


def test_bad_input():
    with pytest.raises(GeometryError, match="points: a TimmerCurve has 4 control points, got 5"):
        TimmerCurve(np.zeros((5, 2)))
    with pytest.raises(GeometryError, match="points: must have shape"):
        OverhauserCurve(np.zeros((3, 2)))
    with pytest.raises(DomainError, match="t: 1.5 is outside"):
        BallCurve(Q).evaluate(1.5)
    with pytest.raises(GeometryError, match="weights: weight 1 is -1"):
        BallCurve(Q, [1, -1, 1, 1])

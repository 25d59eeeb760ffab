"""BezierCurve (seed ch. 2): evaluation, subdivision, elevation, derivatives, curvature, arcs, continuity."""
import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from cagd_wb.core.bezier import BezierCurve, circle_arcs, circular_arc
from cagd_wb.errors import DomainError, GeometryError
from strategies import params, points, weights


@st.composite
def curves(draw, rational=None):
    p = draw(points())
    rat = draw(st.booleans()) if rational is None else rational
    w = draw(weights(p.shape[0])) if rat else None
    return BezierCurve(p, w)


def scale(c):
    return 1.0 + np.abs(c.points).max()


@given(curves(), st.lists(params, min_size=1, max_size=8))
def test_rational_with_unit_weights_is_polynomial(c, ts):
    if c.is_rational:
        return
    r = BezierCurve(c.points, np.ones(c.degree + 1))
    assert np.allclose(r.evaluate(ts), c.evaluate(ts), atol=1e-12 * scale(c))


@given(curves(), params, st.lists(params, min_size=1, max_size=8))
def test_subdivide_leaves_curve_unchanged(c, tau, ts):
    tau = min(max(tau, 0.01), 0.99)
    left, right = c.subdivide(tau)
    ts = np.asarray(ts)
    assert left.interval == (0.0, tau) and right.interval == (tau, 1.0)
    assert np.allclose(left.evaluate(tau * ts), c.evaluate(tau * ts), atol=1e-10 * scale(c))
    tr = tau + (1 - tau) * ts
    assert np.allclose(right.evaluate(tr), c.evaluate(tr), atol=1e-10 * scale(c))


@given(curves(), st.integers(1, 3), st.lists(params, min_size=1, max_size=8))
def test_elevate_leaves_curve_unchanged(c, r, ts):
    e = c.elevate(r)
    assert e.degree == c.degree + r
    assert np.allclose(e.evaluate(ts), c.evaluate(ts), atol=1e-11 * scale(c))


@given(curves(), st.lists(params, min_size=1, max_size=8), st.data())
def test_affine_invariance(c, ts, data):
    a = data.draw(st.lists(st.floats(-3, 3), min_size=c.dim * c.dim, max_size=c.dim * c.dim))
    a = np.array(a).reshape(c.dim, c.dim)
    b = np.arange(c.dim, dtype=float)
    moved = c.transform(a, b)
    assert np.allclose(moved.evaluate(ts), c.evaluate(ts) @ a.T + b, atol=1e-10 * scale(c) * (1 + np.abs(a).max()))


@given(curves(), st.lists(st.floats(0.05, 0.95), min_size=1, max_size=5))
def test_derivative_matches_difference_quotient(c, ts):
    h = 1e-6
    ts = np.asarray(ts)
    fd = (c.evaluate(ts + h) - c.evaluate(ts - h)) / (2 * h)
    d = c.derivative(ts)
    assert np.allclose(d, fd, rtol=1e-4, atol=1e-4 * scale(c) * max(1.0, np.abs(d).max()))


@given(curves(), st.floats(2.0, 9.0), st.floats(-3, 3))
def test_reparametrize_interval(c, length, start):
    r = c.reparametrize(start, start + length)
    s = start + length * np.array([0.0, 0.3, 1.0])
    assert np.allclose(r.evaluate(s), c.evaluate([0.0, 0.3, 1.0]))
    # d/ds = d/dt / length (chain rule, §2.2)
    assert np.allclose(r.derivative(s) * length, c.derivative([0.0, 0.3, 1.0]), atol=1e-9 * scale(c))


@given(curves(), st.floats(0.2, 5.0), st.lists(params, min_size=1, max_size=5))
def test_rational_reparametrization_keeps_the_point_set(c, b, us):
    r = c.rational_reparametrize(b)
    us = np.asarray(us)
    t = b * us / ((1 - us) + b * us)  # §2.13
    assert np.allclose(r.evaluate(us), c.evaluate(t), atol=1e-10 * scale(c))


def test_endpoint_curvature_example_2_9_3():
    c = BezierCurve([[0, 0], [4, 3], [0, 5]], [1, 2, 4])
    assert c.endpoint_curvature(0) == pytest.approx(2 / 25)
    assert abs(c.curvature(0.0)) == pytest.approx(2 / 25)
    assert abs(c.curvature(1.0)) == pytest.approx(c.endpoint_curvature(1))


@given(curves(), st.sampled_from([0, 1]))
def test_endpoint_formulas_2_11_to_2_13(c, end):
    if c.degree < 2 or np.linalg.norm(c.points[1] - c.points[0]) < 1e-3 or \
            np.linalg.norm(c.points[-2] - c.points[-1]) < 1e-3:
        return
    t = float(end)
    d = c.derivatives(t, 2)[:, 0]
    d1, d2 = c.endpoint_derivatives(end)
    s = scale(c) * (1 + np.abs(d).max())
    assert np.allclose(d1, d[1], atol=1e-9 * s)
    assert np.allclose(d2, d[2], atol=1e-8 * s)
    # The cross product in |P' x P''| / |P'|^3 cancels: its rounding is relative to |P''| / |P'|^2.
    natural = np.linalg.norm(d[2]) / np.linalg.norm(d[1]) ** 2
    assert abs(c.curvature(t)) == pytest.approx(c.endpoint_curvature(end), rel=1e-6, abs=1e-12 * (1 + natural))


@given(st.floats(0.1, 10), st.floats(-3, 3), st.floats(0.05, 3.0))
def test_circular_arcs_are_exact(r, a, sweep):
    arc = circular_arc([1.0, -2.0], r, a, a + sweep)
    t = np.linspace(0, 1, 17)
    assert np.allclose(np.linalg.norm(arc.evaluate(t) - [1.0, -2.0], axis=1), r, rtol=1e-13)
    assert np.allclose(np.abs(arc.curvature(t)), 1 / r, rtol=1e-9)
    assert arc.arc_length() == pytest.approx(r * sweep, rel=1e-11)


def test_full_circle_by_pieces():
    pieces = circle_arcs([0, 0], 2.0, 0, 2 * math.pi)
    assert len(pieces) == 3
    assert sum(p.arc_length() for p in pieces) == pytest.approx(4 * math.pi, rel=1e-12)


@given(curves())
def test_bounding_box_contains_curve_and_is_tight(c):
    lo, hi = c.bounding_box()
    t = np.linspace(0, 1, 2001)
    p = c.evaluate(t)
    s = scale(c)
    assert np.all(p >= lo - 1e-9 * s) and np.all(p <= hi + 1e-9 * s)
    # Tight: each face of the box is touched (to the sampling's resolution).
    speed = np.abs(c.derivative(t)).max()
    assert np.all(p.min(axis=0) <= lo + speed * 1e-3 + 1e-9 * s)
    assert np.all(p.max(axis=0) >= hi - speed * 1e-3 - 1e-9 * s)


def test_bounding_box_with_a_tiny_coordinate_near_an_end_root():
    """Found by `make fuzz`: the y-derivative has a double root at t = 0 and a root near t = 4.7e-156, where
    the deflated evaluation divided by u^2 (1-u)^0, which underflows to 0 (ZeroDivisionError)."""
    c = BezierCurve([[0.0, 0.0, 0.0]] * 5 + [[0.0, 9.448652818862489e-157, 0.0], [0.0, -1.0, 0.0]],
                    [1.0] * 7)
    lo, hi = c.bounding_box()
    p = c.evaluate(np.linspace(0, 1, 2001))
    assert np.all(p >= lo) and np.all(p <= hi)
    assert lo[1] == pytest.approx(-1.0) and hi[1] >= 0.0


def test_curvature_comb_teeth():
    c = BezierCurve([[0, 0], [1, 2], [3, -1], [4, 1]])
    base, tips, k = c.curvature_comb(teeth=41, length=2.0)
    lengths = np.linalg.norm(tips - base, axis=1)
    assert lengths.max() == pytest.approx(2.0)
    assert np.allclose(lengths, 2.0 * np.abs(k) / np.abs(k).max())
    # Teeth point away from the centre of curvature: opposite to the curvature vector.
    d = c.derivatives(np.linspace(0, 1, 41), 2)
    sign = np.sign(d[1][:, 0] * d[2][:, 1] - d[1][:, 1] * d[2][:, 0])
    normal_left = np.stack([-d[1][:, 1], d[1][:, 0]], axis=1)
    assert np.all(np.sum((tips - base) * normal_left, axis=1) * sign <= 1e-12)


def test_continuity_of_subdivided_pieces_and_a_kink():
    c = BezierCurve([[0, 0], [1, 2], [3, -1], [4, 1]])
    left, right = c.subdivide(0.4)
    assert left.continuity(right) == {"C": 3, "G": 2}
    kink = BezierCurve([right.points[0], right.points[0] + [1, 5], [9, 9], [10, 10]], interval=(0.4, 1.0))
    assert left.continuity(kink) == {"C": 0, "G": 0}
    scaled = BezierCurve(right.points, interval=(0.4, 2.0))  # same tangent direction, other speed
    got = left.continuity(scaled)
    assert got["C"] == 0 and got["G"] >= 1


def test_arc_length_of_a_line_and_of_a_cubic():
    line = BezierCurve([[0, 0], [1, 1], [2, 2], [3, 3]])
    assert line.arc_length() == pytest.approx(3 * math.sqrt(2), rel=1e-13)
    c = BezierCurve([[0, 0], [1, 2], [3, -1], [4, 1]])
    t = np.linspace(0, 1, 200001)
    ref = np.sum(np.linalg.norm(np.diff(c.evaluate(t), axis=0), axis=1))
    assert c.arc_length() == pytest.approx(ref, rel=1e-9)


def test_least_squares_reduction():
    c = BezierCurve([[0, 0], [1, 2], [3, -1], [4, 1]])
    e = c.elevate(2)
    r, err = e.reduce(2)
    assert np.allclose(r.points, c.points) and err < 1e-12


def test_bad_input():
    with pytest.raises(GeometryError, match="non-finite"):
        BezierCurve([[0, 0], [np.nan, 1]])
    with pytest.raises(GeometryError, match="weight 1"):
        BezierCurve([[0, 0], [1, 1], [2, 0]], [1, -1, 1])
    with pytest.raises(GeometryError, match="at least 2"):
        BezierCurve([[0, 0]])
    with pytest.raises(DomainError, match="outside the domain"):
        BezierCurve([[0, 0], [1, 1]]).evaluate(1.5)
    with pytest.raises(DomainError):
        BezierCurve([[0, 0], [1, 1]], interval=(1, 1))

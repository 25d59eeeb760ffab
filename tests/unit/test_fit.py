"""Fitting (seed ch. 11): interpolation through every point, certified approximation, fairing, bad input."""
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from cagd_wb.core import fit
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.errors import ConvergenceError, DegreeError, GeometryError, ToleranceError
from strategies import examples

EPS = np.finfo(float).eps


@st.composite
def polylines(draw, n_min=4, n_max=30):
    """Points whose chords have lengths in [0.1, 1] and turn by less than 120 degrees: chord ratios <= 10 keep
    the collocation matrices well conditioned (the test checks the condition number it relies on)."""
    n = draw(st.integers(n_min, n_max))
    dim = draw(st.sampled_from([2, 3]))
    ang = draw(hnp.arrays(np.float64, (n - 1, 2), elements=st.floats(-1.0, 1.0)))
    length = draw(hnp.arrays(np.float64, (n - 1,), elements=st.floats(0.1, 1.0)))
    heading = np.cumsum(ang, axis=0)
    steps = np.c_[np.cos(heading[:, 0]) * np.cos(heading[:, 1]), np.sin(heading[:, 0]) * np.cos(heading[:, 1]),
                  np.sin(heading[:, 1])][:, :dim]
    steps = steps / np.linalg.norm(steps, axis=1, keepdims=True) * length[:, None]
    return np.vstack([np.zeros(dim), np.cumsum(steps, axis=0)])


def spiral(m=200):
    t = np.linspace(0, 1, m)
    return np.c_[np.cos(3 * t) * (1 + t), np.sin(5 * t), 0.3 * t ** 2]


def collocation_condition(curve, u):
    from cagd_wb.core.bspline import basis_matrix
    a = basis_matrix(curve.knots, curve.degree, curve.points.shape[0], u)
    return np.linalg.cond(a)


# --- parametrization ------------------------------------------------------------------------------
def test_parametrizations_of_section_11_3_1():
    q = np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 5.0], [3.0, 14.0]])
    assert np.array_equal(fit.parameters(q, "uniform"), np.linspace(0, 1, 4))
    # Chords 5, 1, 9 of total 15; their square roots sqrt5, 1, 3.
    assert np.allclose(fit.parameters(q, "chord"), [0, 5 / 15, 6 / 15, 1], rtol=0, atol=2 * EPS)
    s = np.sqrt(5) + 1 + 3
    assert np.allclose(fit.parameters(q, "centripetal"), [0, np.sqrt(5) / s, (np.sqrt(5) + 1) / s, 1],
                       rtol=0, atol=4 * EPS)


# --- interpolation --------------------------------------------------------------------------------
@given(polylines(), st.integers(1, 5), st.sampled_from(fit.PARAMETRIZATIONS))
@examples(40)
def test_interpolate_passes_through_every_point(q, p, kind):
    if q.shape[0] < p + 1:
        return
    c = fit.interpolate(q, p, kind)
    u = fit.parameters(q, kind)
    scale = np.abs(q).max() + 1
    # The 1e-12. After one refinement step the residual is a few ulps of scale times the
    # collocation matrix's condition number, below 1e3 for chord ratios <= 10 (asserted: what the bound uses).
    assert collocation_condition(c, u) < 1e3
    assert np.abs(c.evaluate(u) - q).max() <= 1e-12 * scale
    assert c.points.shape[0] == q.shape[0] and c.degree == p


@given(polylines(n_min=2, n_max=12), st.sampled_from(fit.PARAMETRIZATIONS))
@examples(30)
def test_interpolate_with_end_tangents(q, kind):
    d = q.shape[1]
    tan = np.eye(d)[:2]
    c = fit.interpolate(q, 3, kind, tangents=tan)
    u = fit.parameters(q, kind)
    length = np.linalg.norm(np.diff(q, axis=0), axis=1).sum()
    scale = np.abs(q).max() + 1
    # Same 1e-12 as above; the derivative rows scale like (count / knot span), count <= 14, span >= 1/100.
    assert np.abs(c.evaluate(u) - q).max() <= 1e-12 * scale
    assert np.abs(c.derivative(np.array([0.0, 1.0])) - length * tan).max() <= 1e-10 * scale * length


def test_interpolate_with_a_tangent_at_every_point():
    q = spiral(12)
    tan = np.gradient(q, axis=0)
    tan /= np.linalg.norm(tan, axis=1, keepdims=True)
    c = fit.interpolate(q, 3, "chord", tangents=tan)
    u = fit.parameters(q)
    length = np.linalg.norm(np.diff(q, axis=0), axis=1).sum()
    assert c.points.shape[0] == 24
    assert np.abs(c.evaluate(u) - q).max() <= 1e-12 * 3
    assert np.abs(c.derivative(u) - length * tan).max() <= 1e-10 * length


def test_interpolating_a_cubic_reproduces_it():
    """Points on one cubic at the averaged knots' own parameters: the interpolant is that cubic."""
    u = np.linspace(0, 1, 7) ** 1.3
    cubic = BSplineCurve(3, [0, 0, 0, 0, 1, 1, 1, 1], [[0, 0], [1, 2], [3, 3], [4, 0]])
    q = cubic.evaluate(u)
    c = fit.interpolate(q, 3, "uniform")
    t = fit.parameters(q, "uniform")
    assert np.abs(c.evaluate(t) - q).max() <= 1e-12 * 5


# --- approximation --------------------------------------------------------------------------------
@pytest.mark.parametrize("tol", [1e-2, 1e-3, 1e-4, 1e-5])
def test_approximate_bound_is_within_tol(tol):
    q = spiral()
    c, bound = fit.approximate(q, tol)
    assert bound <= tol
    assert c.degree == 3
    # The ends are interpolated.
    assert np.array_equal(c.points[0], q[0]) and np.array_equal(c.points[-1], q[-1])
    # The bound is an upper bound on the true distance. The nearest of dense samples (step h) lies within
    # max|C'| h / 2 of the true foot, so its distance minus that is a lower bound on the true distance.
    t = np.linspace(0, 1, 20001)
    s = c.evaluate(t)
    near = np.array([np.linalg.norm(s - x, axis=1).min() for x in q])
    speed = np.linalg.norm(c.derivative(t), axis=1).max()
    assert near.max() - speed * (t[1] - t[0]) / 2 <= bound


def test_distance_bound_encloses_the_exact_distance():
    """Exact rational de Boor at the float parameters: the exact distance is below the bound."""
    q = spiral(40)
    c, bound = fit.approximate(q, 1e-3)
    t, _ = fit.project(c, q, fit.parameters(q))
    ub = fit.distance_bound(c, q, t)
    k = [Fraction(x) for x in c.knots]
    p = c.degree
    for i in range(0, q.shape[0], 3):
        x = Fraction(float(t[i]))
        s = int(np.clip(np.searchsorted(c.knots, t[i], side="right") - 1, p, c.points.shape[0] - 1))
        d = [[Fraction(float(v)) for v in c.points[j]] for j in range(s - p, s + 1)]
        for r in range(1, p + 1):
            for j in range(p, r - 1, -1):
                ii = s - p + j
                a = (x - k[ii]) / (k[ii + p - r + 1] - k[ii])
                d[j] = [(1 - a) * d[j - 1][e] + a * d[j][e] for e in range(3)]
        exact2 = sum((Fraction(float(q[i, e])) - d[p][e]) ** 2 for e in range(3))
        assert exact2 <= Fraction(float(ub[i])) ** 2


@given(polylines(n_min=8, n_max=40), st.sampled_from(fit.PARAMETRIZATIONS), st.sampled_from([1e-1, 1e-2]))
@examples(20)
def test_approximate_random_points(q, kind, tol):
    c, bound = fit.approximate(q, tol, 3, kind)
    assert bound <= tol
    assert c.points.shape[0] <= q.shape[0]


def test_approximate_refuses_too_few_poles():
    with pytest.raises(ConvergenceError, match="max_poles"):
        fit.approximate(spiral(), 1e-6, max_poles=6)


def test_least_squares_with_fairing_lowers_the_energy():
    q = spiral(60) + 0.01 * np.sin(np.arange(60) * 2.1)[:, None]
    u = fit.parameters(q)
    k = np.concatenate([np.zeros(4), np.linspace(0, 1, 20)[1:-1], np.ones(4)])
    m = fit.fairing_matrix(k, 3, k.size - 4)
    energy = [np.trace(fit.least_squares(q, u, k, 3, fairing=c).T @ m @ fit.least_squares(q, u, k, 3, fairing=c))
              for c in (0.0, 1e-6, 1e-4)]
    assert energy[0] > energy[1] > energy[2]


def test_fairing_matrix_is_exact_for_a_quadratic():
    """integral of (B_i'')^2 for the cubic Bernstein basis on [0, 1]: second derivatives 6(1-t), 6(2-... )."""
    k = np.array([0, 0, 0, 0, 1, 1, 1, 1.0])
    m = fit.fairing_matrix(k, 3, 4)
    # B_0'' = 6(1-t), integral 36/3 = 12; B_0'' B_3'' = 36 t (1-t), integral 6.
    assert np.isclose(m[0, 0], 12.0, rtol=8 * EPS) and np.isclose(m[0, 3], 6.0, rtol=8 * EPS)


def test_fair_interpolating_keeps_points_and_end_tangents_and_lowers_energy():
    q = spiral(15) + 0.02 * np.sin(np.arange(15) * 2.1)[:, None]
    c0, b0 = fit.fair(q, 0.0)
    c1, b1 = fit.fair(q, 1.0)
    u = fit.parameters(q)
    ref = fit.interpolate(q)
    for c, b in ((c0, b0), (c1, b1)):
        # The KKT system's rounding: its condition number (~1e8 here) times eps, times the scale 3.
        assert b <= 1e-7
        assert np.abs(c.evaluate(u) - q).max() <= 1e-7
        assert np.abs(c.derivative(np.array([0.0, 1.0])) - ref.derivative(np.array([0.0, 1.0]))).max() <= 1e-6
    m = fit.fairing_matrix(c1.knots, 3, c1.points.shape[0])
    assert np.trace(c1.points.T @ m @ c1.points) <= np.trace(c0.points.T @ m @ c0.points) * (1 + 1e-9)


def test_fair_within_tol_is_proven():
    q = spiral(80) + 0.003 * np.sin(np.arange(80) * 2.1)[:, None]
    c, bound = fit.fair(q, 1e-2, tol=5e-3)
    assert bound <= 5e-3


# --- bad input ------------------------------------------------------------------------------------
def test_too_few_points():
    with pytest.raises(GeometryError, match="points: degree 3 needs at least 4 points"):
        fit.interpolate([[0, 0], [1, 0], [2, 1]], 3)
    with pytest.raises(GeometryError, match="points: degree 3 needs at least 4"):
        fit.approximate([[0, 0], [1, 0], [2, 1]], 1e-3)


def test_repeated_point_is_named():
    q = [[0, 0], [1, 0], [2, 1], [2, 1], [3, 0]]
    with pytest.raises(GeometryError, match="point 3 repeats point 2"):
        fit.interpolate(q, 3)
    with pytest.raises(GeometryError, match="point 3 repeats point 2"):
        fit.approximate(q, 1e-3)


def test_nan_point_is_named():
    with pytest.raises(GeometryError, match="points: non-finite coordinate at row 2"):
        fit.interpolate([[0, 0], [1, 0], [np.nan, 1], [3, 0]], 3)


@pytest.mark.parametrize("tol", [0.0, -1e-3, np.nan, np.inf, None])
def test_bad_tol(tol):
    with pytest.raises(ToleranceError, match="tol"):
        fit.approximate(spiral(20), tol)


def test_tol_below_rounding():
    with pytest.raises(ToleranceError, match="tol: .* below what double precision can certify"):
        fit.approximate(spiral(20), 1e-15)


def test_bad_degree_and_parametrization():
    with pytest.raises(DegreeError, match="degree"):
        fit.interpolate(spiral(10), 0)
    with pytest.raises(GeometryError, match="parametrization: must be one of"):
        fit.interpolate(spiral(10), 3, "arc")


def test_bad_tangents():
    with pytest.raises(GeometryError, match="tangents: give 2"):
        fit.interpolate(spiral(10), 3, tangents=np.ones((3, 3)))
    with pytest.raises(GeometryError, match="tangents: have 2 coordinates"):
        fit.interpolate(spiral(10), 3, tangents=np.ones((2, 2)))


@pytest.mark.parametrize("p", [1, 2, 4, 5])
def test_approximate_other_degrees_planar(p):
    q = spiral(120)[:, :2]
    c, bound = fit.approximate(q, 1e-3, p)
    assert c.degree == p and bound <= 1e-3 and c.points.shape[0] < 120


def test_approximate_a_line_needs_no_knots():
    t = np.linspace(0, 1, 50)
    c, bound = fit.approximate(np.c_[t, 2 * t + 1], 1e-6)
    assert c.points.shape[0] == 4 and bound <= 1e-6


def test_approximate_few_points_and_noise():
    q = spiral(6)
    c, bound = fit.approximate(q, 1e-9)
    assert bound <= 1e-9 and c.points.shape[0] <= 6
    noisy = spiral(150) + 1e-3 * np.random.default_rng(1).normal(size=(150, 3))
    c, bound = fit.approximate(noisy, 5e-3)
    assert bound <= 5e-3 and c.points.shape[0] < 20

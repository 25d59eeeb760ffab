"""Fitting (seed ch. 11): interpolation through every point, certified approximation, fairing, bad input."""
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from cagd_wb.core import fit
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.errors import ConvergenceError, DegreeError, DomainError, GeometryError, ToleranceError
from strategies import examples

EPS = np.finfo(float).eps


@st.composite
def polylines(draw, n_min=4, n_max=30):
    """Points whose chords have lengths in [0.1, 1] and turn by less than 120 degrees (chord ratios <= 10).

    That does not bound the collocation matrices' condition number (make fuzz found 1898 at degree 5), so the
    interpolation test's bound is a rounding count times the measured control points, not a condition bound."""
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
def interpolation_bound(c, q):
    """What rounding allows for ``|C(u_k) - Q_k|`` after :func:`fit.interpolate`'s refinement step.

    The collocation rows hold p + 1 non-negative basis values summing to 1, so ``|A||x| <= max|P|``. One step of
    fixed-precision iterative refinement makes the solve componentwise backward stable (Skeel 1980; Higham,
    *Accuracy and Stability*, Thm. 12.3): ``|Q - A x| <= gamma_(p+2) (max|P| + max|Q|)``. Evaluating C(u_k)
    (Bernstein sum of p + 1 terms of a Bezier piece extracted by <= 2p convex knot insertions) adds at most
    ``(3p + 1) eps max|P|``. Together: ``(4p + 3) eps (max|P| + max|Q|)``; 4(p + 1) rounds it up. It does not
    depend on the condition number (that only enters through max|P|, which is measured).
    """
    return 4 * (c.degree + 1) * EPS * (np.abs(c.points).max() + np.abs(q).max())


@given(polylines(), st.integers(1, 5), st.sampled_from(fit.PARAMETRIZATIONS))
@examples(40)
def test_interpolate_passes_through_every_point(q, p, kind):
    if q.shape[0] < p + 1:
        return
    c = fit.interpolate(q, p, kind)
    u = fit.parameters(q, kind)
    # The residual bound is derived from a rounding count (see interpolation_bound); it used to assume a
    # collocation condition number below 1e3, which make fuzz disproved (test_interpolate_fuzz_condition_1898).
    assert np.abs(c.evaluate(u) - q).max() <= interpolation_bound(c, q)
    assert c.points.shape[0] == q.shape[0] and c.degree == p


def test_interpolate_fuzz_condition_1898():
    """Found by make fuzz: the property test asserted ``cond(A) < 1e3`` for chord ratios <= 10, and this
    quintic through one chord of length 1 and four of 0.109375 (ratio 9.1) has ``cond_2(A) = 1898``. The claim
    was false, the interpolant is fine: its residual is half an ulp, inside the derived rounding bound."""
    q = np.array([[0.0, 0.0], [1.0, 0.0], [1.109375, 0.0], [1.21875, 0.0], [1.328125, 0.0], [1.4375, 0.0]])
    c = fit.interpolate(q, 5, "chord")
    u = fit.parameters(q, "chord")
    assert collocation_condition(c, u) > 1e3  # the input really is the one that broke the old assertion
    assert np.abs(c.evaluate(u) - q).max() <= interpolation_bound(c, q)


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


# Found by make fuzz (test_approximate_random_points, chord, tol 0.1): a polyline that runs out and doubles back
# on itself. The squared-distance refit's normal equations were exactly singular in floating point (feet on two
# knots 3.3e-6 apart, although the feet pass the Schoenberg-Whitney test) and numpy's LinAlgError escaped.
# Now that refit ends the correction rounds and the best certified round stands.
FOLDED_POLYLINE = np.array([
    [0.0, 0.0], [1.0, -0.0], [2.0, 2.2250738585072014e-308], [3.0, 6.675221575521604e-308],
    [4.0, 1.3350443151043208e-307], [4.753675711996999, 2.0058379649268504e-307],
    [5.293978017865138, 0.8414709848078965], [5.83428873841611, 1.6829365665506608],
    [6.180087598489056, 2.22147453718457], [6.7203983190400285, 3.0629401189273344],
    [6.990553679315514, 3.4836729097987167], [7.530864399866487, 4.325138491541481],
    [7.847337865106672, 4.818005870265568], [8.387648585657644, 5.659471452008333],
    [8.567752159174635, 5.939959979255921], [9.108062879725606, 6.781425560998685],
    [9.648373600276578, 7.62289114274145], [9.702404672331676, 7.707037700915726],
    [9.882508245848667, 7.987526228163314], [10.422818966399639, 8.828991809906078],
    [10.96312968695061, 9.670457391648842], [11.503440407501582, 10.511922973391606],
    [12.043751128052554, 11.35338855513437], [11.503440407501582, 10.511922973391606],
    [10.96312968695061, 9.670457391648842], [10.422818966399639, 8.828991809906078],
    [9.882508245848667, 7.987526228163314], [9.82847717379357, 7.903379669989038],
    [9.774446101738471, 7.8192331118147615], [10.314756822289443, 8.660698693557526],
    [10.855067542840414, 9.502164275300292], [11.395378263391386, 10.343629857043055]])


def test_approximate_fuzz_folded_polyline():
    c, bound = fit.approximate(FOLDED_POLYLINE, 0.1, 3, "chord")
    assert bound <= 0.1
    assert c.points.shape[0] <= FOLDED_POLYLINE.shape[0]
    # the ends are interpolated: the end poles are the end points (clamped knots, exact)
    assert np.array_equal(c.points[[0, -1]], FOLDED_POLYLINE[[0, -1]])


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


def test_distance_bound_and_least_squares_validate():
    q = spiral(10)
    c = fit.interpolate(q)
    with pytest.raises(GeometryError, match="params: expected 10 parameters"):
        fit.distance_bound(c, q, np.linspace(0, 1, 9))
    with pytest.raises(DomainError, match="params: 1.5 is outside the domain"):
        fit.distance_bound(c, q, np.r_[np.linspace(0, 1, 9), 1.5])
    with pytest.raises(GeometryError, match="points: points must have 3 coordinates"):
        fit.distance_bound(c, q[:, :2], np.linspace(0, 1, 10))
    with pytest.raises(GeometryError, match="params: expected 10"):
        fit.least_squares(q, np.linspace(0, 1, 4), c.knots, 3)


def test_fair_curvature_variation_order_3():
    q = spiral(15) + 0.02 * np.sin(np.arange(15) * 2.1)[:, None]
    c0, _ = fit.fair(q, 0.0, order=3)
    c1, b1 = fit.fair(q, 1.0, order=3)
    m = fit.fairing_matrix(c1.knots, 3, c1.points.shape[0], order=3)
    assert b1 <= 1e-7
    assert np.trace(c1.points.T @ m @ c1.points) <= np.trace(c0.points.T @ m @ c0.points) * (1 + 1e-9)
    with pytest.raises(DegreeError, match="order: must be <= 3"):
        fit.fair(q, 1.0, order=4)

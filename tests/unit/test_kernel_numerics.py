"""Right answers, never NaN (issue 11): bounding boxes of high-degree curves, scale-invariant curvature, and the
one rule for cusps and zero-length legs (:func:`cagd_wb.core.bezier.frenet`)."""
import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from strategies import examples
from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve, frenet
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface

EPS = np.finfo(float).eps


# --- bounding boxes -------------------------------------------------------------------------------------
def _box_checks(c, samples=8001):
    """The box encloses a dense sample and is no looser than the sample by more than the sampling error."""
    lo, hi = c.bounding_box()
    t = np.linspace(0.0, 1.0, samples)
    x = c.evaluate(t)
    n = c.degree
    size = np.abs(c.points).max()
    # Enclosure: the sample and the box's extreme values are both evaluated with the basis matrix, whose
    # rounding is at most about (n+1) eps times the largest |P_i| (sum of n+1 products, weights <= 1 each);
    # 4x that allows for the rounding of the extremum parameter itself (the value is stationary there).
    rounding = 4 * (n + 1) * EPS * size
    assert np.all(x >= lo - rounding) and np.all(x <= hi + rounding)
    # Tightness: the box lies inside the control points' range (convex hull property)...
    assert np.all(lo >= c.points.min(axis=0) - rounding) and np.all(hi <= c.points.max(axis=0) + rounding)
    if c.is_rational:
        return lo, hi
    # ...and within the sampling error of the sample: at the true extremum x' = 0, so a sample at distance
    # <= h/2 differs by at most max|x''| (h/2)^2 / 2, with max|x''| <= n (n-1) max|Delta^2 P_i| (§2.7).
    h = 1.0 / (samples - 1)
    d2 = n * (n - 1) * np.abs(np.diff(c.points, 2, axis=0)).max(axis=0)
    sampling = d2 * (h / 2) ** 2 / 2 + rounding
    assert np.all(lo >= x.min(axis=0) - sampling) and np.all(hi <= x.max(axis=0) + sampling)
    return lo, hi


@pytest.mark.parametrize("degree", [40, 60])
def test_bounding_box_of_high_degree_curves_encloses_and_is_tight(degree):
    # The case: random unit curves of degree 40 lost up to 0.073 with power-basis roots.
    # (with these seeds 2 of 3 curves at degree 40 and at 60 were up to 0.32 outside the old box)
    rng = np.random.default_rng(degree)
    for _ in range(3):
        _box_checks(BezierCurve(rng.uniform(-1, 1, (degree + 1, 2))))


def test_bounding_box_of_high_degree_rational_curves_encloses():
    rng = np.random.default_rng(3)
    for degree in (20, 40):
        pts = rng.uniform(-1, 1, (degree + 1, 2))
        _box_checks(BezierCurve(pts, rng.uniform(0.5, 2.0, degree + 1)))


def test_bounding_box_above_the_root_degree_falls_back_to_the_hull():
    # Degree 300 > ROOT_MAX_DEGREE + 1: the control points' range, still an enclosure.
    rng = np.random.default_rng(5)
    c = BezierCurve(rng.uniform(-1, 1, (301, 2)))
    lo, hi = c.bounding_box()
    assert np.array_equal(lo, c.points.min(axis=0)) and np.array_equal(hi, c.points.max(axis=0))


@given(st.integers(0, 2 ** 32 - 1))
@examples(4)
def test_bounding_box_property(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 46))
    _box_checks(BezierCurve(rng.uniform(-1, 1, (n + 1, int(rng.integers(2, 4))))), samples=2001)


# --- curvature under scaling ----------------------------------------------------------------------------
PARABOLA = np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]])
T = np.linspace(0.0, 1.0, 9)


@pytest.mark.parametrize("s", [1e-300, 1e-160, 1e-100, 1e100, 1e200, 1e300])
def test_curvature_of_a_scaled_parabola(s):
    # curvature(s C) = curvature(C) / s. The scaled points carry one rounding each (relative eps/2), and
    # the parabola's curvature is a well-conditioned function of them (condition ~ a few units for this
    # symmetric example), then one more rounding for the product with s: 8 eps covers it.
    ref = BezierCurve(PARABOLA).curvature(T)
    k = BezierCurve(PARABOLA * s).curvature(T)
    assert np.all(np.isfinite(k))
    assert np.allclose(k * s, ref, rtol=8 * EPS, atol=0)
    e_ref = BezierCurve(PARABOLA).endpoint_curvature(0)
    assert BezierCurve(PARABOLA * s).endpoint_curvature(0) * s == pytest.approx(e_ref, rel=8 * EPS, abs=0)
    spline = BSplineCurve.from_bezier(BezierCurve(PARABOLA * s))
    assert np.allclose(spline.curvature(T) * s, ref, rtol=8 * EPS, atol=0)


@given(st.lists(st.tuples(st.integers(-10, 10), st.integers(-10, 10)), min_size=3, max_size=8),
       st.integers(-1000, 1000), st.booleans())
@examples(40)
def test_curvature_scales_exactly_by_powers_of_two(pts, k, rational):
    # Scaling by 2**k is exact, and the kernel normalizes by powers of two: the results agree to the bit
    # (as long as the scaled curvature is a normal number).
    p = np.array(pts, dtype=float)
    assume(np.ptp(p, axis=0).max() > 0)
    w = np.linspace(1.0, 2.0, p.shape[0]) if rational else None
    c, sc = BezierCurve(p, w), BezierCurve(np.ldexp(p, k), w)
    t = np.linspace(0.05, 0.95, 7)  # inner parameters: away from possible zero legs at the ends
    ref = c.curvature(t)
    fin = np.isfinite(ref) & (ref != 0)
    ok = fin & (np.abs(ref) * 2.0 ** -k > 1e-290) & (np.abs(ref) * 2.0 ** -k < 1e290)
    got = sc.curvature(t)
    assert not np.any(np.isnan(got))
    assert np.array_equal(got[ok], np.ldexp(ref[ok], -k))
    assert np.array_equal(got[ref == 0], ref[ref == 0])


# --- the cusp rule ------------------------------------------------------------------------------------
CUSP = BezierCurve([[-1, 1], [1, -1], [-1, -1], [1, 1]])      # P'(1/2) = 0, P'' = (0, 12), P''' = (48, 0)
ZERO_LEG = BezierCurve([[0, 0], [0, 0], [1, 0], [1, 1]])       # P0 = P1: P''(0) = 6 (1, 0), P''' = 6 (-2, 1)
FLAT_LEG = BezierCurve([[0, 0], [0, 0], [1, 0], [2, 0], [3, 1]])  # j = 2, P''' parallel, m = 4 = 2j


def test_cusp_is_an_infinite_limit_with_the_right_sign():
    t, n, k = CUSP.frame(0.5)
    assert np.array_equal(t, [0.0, 1.0])          # leaves along P''(1/2) = (0, 12)
    assert k == -np.inf                           # and bends towards P''' = +x: a right turn
    assert np.array_equal(n, [-1.0, 0.0])         # planar normal: T turned left
    assert CUSP.curvature(0.5 + 1e-6) < -1e5      # the limit the rule names
    grid = np.linspace(0, 1, 2001)                # 0.5 is on the grid
    for a in CUSP.frame(grid):
        assert not np.any(np.isnan(a))


def test_zero_length_leg_with_a_cubic_term_is_infinite():
    t, n, k = ZERO_LEG.frame(0.0)
    assert np.array_equal(t, [1.0, 0.0]) and k == np.inf
    assert ZERO_LEG.curvature(1e-8) > 1e3                     # kappa ~ 1/sqrt(x): diverges as t -> 0
    assert ZERO_LEG.endpoint_curvature(0) == np.inf            # (2.13) does not apply: the rule does
    tn = ZERO_LEG.frame(1e-9)[0]
    assert np.allclose(tn, t, atol=1e-8)                       # the tangent is the limit


def test_zero_length_leg_with_m_equal_2j_has_a_finite_limit():
    # P''(0) = 12 (1, 0), P'''(0) = 24 (-1, 0) parallel, P''''(0) = 24 (1, 1): normal part 24.
    # kappa -> 2 (2!)^2 / 4! * 24 / 12^2 = 1/18.
    k0 = FLAT_LEG.curvature(0.0)
    assert k0 == pytest.approx(1 / 18, rel=4 * EPS)
    assert FLAT_LEG.endpoint_curvature(0) == pytest.approx(1 / 18, rel=4 * EPS)
    # And it is the limit: kappa(h) - kappa(0) = O(h), so the error drops tenfold from h = 1e-3 to 1e-4.
    e3, e4 = abs(FLAT_LEG.curvature(1e-3) - k0), abs(FLAT_LEG.curvature(1e-4) - k0)
    assert 0.05 < e4 / e3 < 0.2


def test_straight_and_point_curves_have_zero_curvature():
    line = BezierCurve([[0, 0], [0, 0], [1, 1], [2, 2]])
    t, n, k = line.frame(0.0)
    assert k == 0.0 and np.allclose(t, [math.sqrt(0.5)] * 2)
    point = BezierCurve([[1, 2], [1, 2], [1, 2]])
    t, n, k = point.frame(np.linspace(0, 1, 5))
    assert not np.any(t) and not np.any(n) and not np.any(k)
    base, tips, kappa = point.curvature_comb(teeth=5)
    assert np.array_equal(base, tips) and not np.any(kappa)


def test_the_end_uses_the_limit_from_the_left():
    # Reversing a planar curve flips the sign of its curvature: curvature at t1 of C is -curvature at 0 of
    # the reverse, also at a zero-length leg.
    rev = ZERO_LEG.reverse()
    assert rev.curvature(1.0) == -ZERO_LEG.curvature(0.0)
    assert np.array_equal(rev.frame(1.0)[0], -ZERO_LEG.frame(0.0)[0])
    assert FLAT_LEG.reverse().curvature(1.0) == pytest.approx(-FLAT_LEG.curvature(0.0), rel=4 * EPS)


def test_rational_and_3d_zero_legs():
    r = BezierCurve(ZERO_LEG.points, [1.0, 2.0, 0.5, 1.0])
    t, n, k = r.frame(0.0)
    assert np.allclose(t, [1.0, 0.0], atol=1e-15) and k == np.inf
    c3 = BezierCurve(np.hstack([ZERO_LEG.points, np.zeros((4, 1))]))
    t, n, k = c3.frame(0.0)
    assert k == np.inf and np.array_equal(t, [1.0, 0.0, 0.0]) and np.array_equal(n, [0.0, 1.0, 0.0])


def test_comb_at_a_cusp_has_a_zero_tooth_and_no_nan():
    base, tips, kappa = CUSP.curvature_comb(teeth=21, length=2.0)
    assert not np.any(np.isnan(tips)) and not np.any(np.isnan(kappa))
    assert kappa[10] == np.inf and np.array_equal(base[10], tips[10])
    finite = np.isfinite(kappa)
    lengths = np.linalg.norm(tips - base, axis=1)
    assert lengths[finite].max() == pytest.approx(2.0, rel=4 * EPS)


def test_bspline_follows_the_same_rule():
    for c in (CUSP, ZERO_LEG, FLAT_LEG):
        s = BSplineCurve.from_bezier(c)
        t = np.array([0.0, 0.25, 0.5, 1.0])
        ours, ref = s.frame(t), c.frame(t)
        for a, b in zip(ours, ref):
            assert not np.any(np.isnan(a))
            assert np.allclose(a, b, rtol=1e-12, atol=0, equal_nan=False) or np.array_equal(a, b)


def test_frenet_without_higher_derivatives_treats_them_as_zero():
    # With only P' = 0 and P'' given, the rule sees j = 2 and no normal part: straight, kappa 0.
    t, n, k = frenet([[[0.0, 0.0]], [[2.0, 0.0]]])
    assert k[0] == 0.0 and np.array_equal(t[0], [1.0, 0.0])
    t, n, k = frenet([[[0.0, 0.0]], [[2.0, 0.0]], [[0.0, 3.0]]])
    assert k[0] == np.inf


def test_surface_normals_at_a_collapsed_edge_are_zero_not_nan():
    pts = np.array([[[0, 0, 0], [0, 0, 0]], [[1, 0, 0], [1, 1, 0]]], dtype=float)  # edge u=0 is one point
    s = BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], pts)
    n = s.normal([0.0, 0.5], [0.5, 0.5])
    assert np.array_equal(n[0], [0.0, 0.0, 0.0]) and np.allclose(n[1], [0, 0, 1])
    big = BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], pts * 1e300)
    assert np.allclose(big.normal([0.5], [0.5]), [[0, 0, 1]])


def test_derivatives_of_the_hodograph_agree_with_bernstein():
    # The cusp rule evaluates hodographs up to the degree; they match bn.hodograph at the cusp.
    d = CUSP.derivatives(0.5, 3)[:, 0]
    assert np.array_equal(d[1], [0.0, 0.0]) and np.allclose(d[2], [0, 12]) and np.allclose(d[3], [48, 0])
    assert np.allclose(bn.hodograph(CUSP.points, 3)[0], [48, 0])


@given(st.lists(st.tuples(st.integers(-10, 10), st.integers(-10, 10)), min_size=6, max_size=6),
       st.integers(-1000, 1000))
@examples(20)
def test_bspline_curvature_scales_exactly_by_powers_of_two(pts, k):
    # As for Bézier curves: the kernel's normalization is by powers of two, so 2**k scaling is bit-exact.
    p = np.array(pts, dtype=float)
    assume(np.ptp(p, axis=0).max() > 0)
    knots = [0, 0, 0, 0, 0.3, 0.7, 1, 1, 1, 1]
    c, sc = BSplineCurve(3, knots, p), BSplineCurve(3, knots, np.ldexp(p, k))
    t = np.linspace(0.05, 0.95, 7)
    ref, got = c.curvature(t), sc.curvature(t)
    ok = np.isfinite(ref) & (np.abs(ref) * 2.0 ** -k > 1e-290) & (np.abs(ref) * 2.0 ** -k < 1e290)
    assert not np.any(np.isnan(got))
    assert np.array_equal(got[ok], np.ldexp(ref[ok], -k))
    assert np.array_equal(got[ref == 0], ref[ref == 0])

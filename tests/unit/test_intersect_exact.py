"""Intersections to the last bit (issue 15): exact answers where they exist, <= 4 ULP on transversal hits against
ground truth in exact rational arithmetic (exact_truth.py), tangencies of contact order 1-4 found once.

Accuracy targets. A transversal hit polished with the compensated residual (cagd_wb.core.intersect.exact) has
a residual error of about eps^2 * sum|b_i| B_i (twice the working precision, then rounded), which moves the
root by far less than one ULP even at a crossing of 1e-4 rad; what is left is the rounding of s and t
themselves (1/2 ULP each) and of Newton's last step (one more ULP): 4 ULP is the issue's allowance and what the
tests assert. Contact of order k: see test_tangency_of_order_k.
"""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, strategies as st
from numpy.polynomial import polynomial as npoly

from exact_truth import Pair, casteljau, ulps
from strategies import examples
from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.intersect import METHODS, exact_points, intersections
from cagd_wb.core.intersect.exact import compensated_de_casteljau
from fractions import Fraction

EPS = np.finfo(float).eps
ULP_LIMIT = 4


def integer_points(draw, n, scale):
    return np.array(draw(st.lists(st.tuples(st.integers(-scale, scale), st.integers(-scale, scale)),
                                  min_size=n + 1, max_size=n + 1)), dtype=float)


def crossing_angle(P, Q, s, t):
    dp = BezierCurve(P).derivative(s).reshape(-1)
    dq = BezierCurve(Q).derivative(t).reshape(-1)
    return abs(dp[0] * dq[1] - dp[1] * dq[0]) / (np.hypot(*dp) * np.hypot(*dq))


def certified_ulps(P, Q, res):
    """Worst ULP distance of every reported transversal hit from its certified exact root."""
    pair = Pair(P, Q)
    worst = 0.0
    for (s, t), k in zip(res.params, res.contact):
        if k:
            continue
        root = pair.certify(s, t)
        assert root is not None, f"no certified simple root at {(s, t)}"
        worst = max(worst, ulps(s, root[0]), ulps(t, root[1]))
    return worst


@st.composite
def shallow_pairs(draw):
    """P with integer control points; Q = P + (a i - b) w, so that Q(t) - P(t) = (n a t - b) w: they cross at
    s = t = b / (n a) exactly, at an angle set by the dyadic vector w = d 2^-e (down to 1e-4 rad)."""
    n = draw(st.integers(1, 10))
    P = integer_points(draw, n, 1024)
    a = draw(st.integers(1, 4))
    b = draw(st.integers(1, n * a - 1)) if n * a > 1 else 0
    assume(0 < b < n * a)
    d = np.array(draw(st.tuples(st.integers(-8, 8), st.integers(-8, 8))), dtype=float)
    assume(np.any(d))
    e = draw(st.integers(0, 14))
    w = d * 2.0 ** -e
    Q = P + (a * np.arange(n + 1) - b)[:, None] * w
    t0 = Fraction(b, n * a)
    return P, Q, t0


# Shallow crossings are filtered to angles >= 1e-4 rad and degenerate polygons dropped: allow the filtering.
@examples(110, deadline=None, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(shallow_pairs())
def test_shallow_crossings_within_4_ulp(case):
    P, Q, t0 = case
    assume(np.ptp(P, axis=0).max() > 0)
    angle = crossing_angle(P, Q, float(t0), float(t0))
    assume(1e-4 <= angle)
    res = intersections(BezierCurve(P), BezierCurve(Q))
    exact = Pair(P, Q)
    assert exact.F(t0, t0) == (0, 0)
    mine = [i for i, (s, t) in enumerate(res.params) if abs(s - float(t0)) <= 1e-6 and abs(t - float(t0)) <= 1e-6]
    assert len(mine) == 1, f"the constructed crossing at {float(t0)} (angle {angle:.2g}) is reported once"
    s, t = res.params[mine[0]]
    assert ulps(s, t0) <= ULP_LIMIT and ulps(t, t0) <= ULP_LIMIT
    assert certified_ulps(P, Q, res) <= ULP_LIMIT


@examples(90, deadline=None, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(st.integers(1, 10), st.integers(1, 10), st.integers(0, 2 ** 32 - 1), st.sampled_from([0, 6, 20]))
def test_random_dyadic_pairs_within_4_ulp(n, m, seed, shift):
    """Random crossing pairs (integer control points scaled by 2^-shift, so dyadic): every transversal hit is
    within 4 ULP of a certified exact root."""
    rng = np.random.default_rng(seed)
    P = np.column_stack([np.sort(rng.integers(0, 64, n + 1)), rng.integers(-32, 33, n + 1)]) * 2.0 ** -shift
    Q = np.column_stack([rng.integers(0, 64, m + 1), np.sort(rng.integers(-32, 33, m + 1))]) * 2.0 ** -shift
    assume(np.ptp(P, axis=0).max() > 0 and np.ptp(Q, axis=0).max() > 0)
    res = intersections(BezierCurve(P), BezierCurve(Q))
    assume(len(res) and not res.tangent.any() and not res.overlaps)
    for (s, t), k in zip(res.params, res.contact):
        assume(crossing_angle(P, Q, s, t) >= 1e-6)  # a near-tangency is not a transversal hit
    assert certified_ulps(P, Q, res) <= ULP_LIMIT


def test_compensated_de_casteljau_is_twice_as_accurate():
    """Against exact evaluation: error <= eps |p| + (n eps)^2 sum|b_i| B_i (the compensated bound), where plain
    de Casteljau is off by up to n eps sum|b_i| B_i."""
    rng = np.random.default_rng(7)
    n = 10
    b = rng.normal(size=n + 1)
    ts = np.array([0.1, 1 / 3, 0.5, 0.77, 1 - 2 ** -30])
    val, err = compensated_de_casteljau(b[:, None], ts)
    for k, t in enumerate(ts):
        exact = casteljau([Fraction(x) for x in b], Fraction(t))
        cond = sum(abs(x) * math.comb(n, i) * t ** i * (1 - t) ** (n - i) for i, x in enumerate(b))
        got = Fraction(val[k]) + Fraction(err[k])
        assert abs(float(got - exact)) <= EPS * abs(float(exact)) + (n * EPS) ** 2 * cond


def test_shared_ends_are_exact():
    """Bit-equal ends give the exact parameters 0 and 1, flagged exact, however the curves run elsewhere."""
    rng = np.random.default_rng(3)
    for _ in range(20):
        P = rng.integers(-50, 50, (5, 2)) / 8.0
        Q = rng.integers(-50, 50, (4, 2)) / 8.0
        Q[0] = P[-1]
        res = intersections(BezierCurve(P), BezierCurve(Q))
        at = [i for i, (s, t) in enumerate(res.params) if s == 1.0 and t == 0.0]
        assert len(at) == 1 and res.exact[at[0]] and res.accuracy[at[0]] == 0.0
        assert not np.any((np.abs(res.params[:, 0] - 1) < 1e-6) & (np.abs(res.params[:, 1]) < 1e-6)
                          & ~((res.params[:, 0] == 1) & (res.params[:, 1] == 0)))


def test_end_on_the_other_curve_is_exact():
    """The end of one curve placed exactly on the other at t = 1/2 (a dyadic point: integer points / 2^n):
    the hit is (0, 1/2) bit for bit."""
    rng = np.random.default_rng(5)
    for n in range(1, 8):
        Q = rng.integers(-64, 64, (n + 1, 2)).astype(float)
        q = [casteljau([Fraction(x) for x in Q[:, c]], Fraction(1, 2)) for c in range(2)]
        assert all(float(v) == v for v in q)
        P = rng.integers(-64, 64, (4, 2)).astype(float)
        P[0] = [float(v) for v in q]
        P[1] = P[0] + [rng.integers(1, 20), rng.integers(30, 60)]  # leave Q transversally
        res = intersections(BezierCurve(P), BezierCurve(Q))
        at = [i for i, (s, t) in enumerate(res.params) if s == 0.0]
        assert len(at) == 1 and res.params[at[0], 1] == 0.5 and res.exact[at[0]]


def test_interpolated_bspline_control_point_is_exact():
    """A B-spline passes through P_i at a knot of multiplicity p (§6.3): a line ending there hits at that knot."""
    p = 3
    knots = np.array([0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2], dtype=float)
    pts = np.array([[0, 0], [1, 3], [2, -1], [3, 2], [4, 5], [5, -2], [6, 1]], dtype=float)
    bs = BSplineCurve(p, knots, pts)
    assert any(u == 1.0 and np.array_equal(x, [3.0, 2.0]) for u, x in exact_points(bs))
    line = BezierCurve([[3.0, 2.0], [3.5, 9.0]])
    res = intersections(bs, line)
    at = [i for i, (s, t) in enumerate(res.params) if t == 0.0]
    assert len(at) == 1 and res.params[at[0], 0] == 1.0 and res.exact[at[0]]


def graph(pw, deg, rot):
    pw = np.concatenate([pw, np.zeros(deg + 1 - len(pw))])
    pts = np.column_stack([np.linspace(0, 1, deg + 1), bn.power_to_bernstein(pw)])
    c, s = math.cos(rot), math.sin(rot)
    return BezierCurve(pts @ np.array([[c, s], [-s, c]]))


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("k", [1, 2, 3, 4])
@pytest.mark.parametrize("crossing", [None, 0.75, 0.2])
def test_tangency_of_order_k(k, crossing, method):
    """g = f + c (x - x0)^(k+1) [(x - x1)] touches f with contact order k at x0 (and crosses it at x1).

    Reported once with its order, by every method (each routes its stalled boxes or candidate clusters through
    the shared contact regions of cagd_wb.core.intersect.tangency). Accuracy: every method centres the contact
    in the band where the curves stay within the rounding band (100 delta, delta = 64 eps times the unit box)
    of each other, i.e. where c' |u|^(k+1) <= 6400 eps (c' >= c |x0 - x1| >= 0.28 here, or c), so the centre of
    that band is known to rho = (6400 eps / c')^(1/(k+1)): the stated accuracy eps^(1/(k+1)) up to that
    constant."""
    rng = np.random.default_rng(k)
    f = rng.uniform(-0.5, 0.5, 4)
    x0, c = 0.4, 0.8
    d = npoly.polypow([-x0, 1.0], k + 1)
    if crossing is not None:
        d = npoly.polymul(d, [-crossing, 1.0])
    g = npoly.polyadd(f, c * d)
    deg = max(len(f), len(g)) - 1
    # Implicitization takes a first curve of degree <= 5 (§7.4): f is a cubic, so curve 1 is f at its own degree
    # (graph() spaces x evenly, so the curve and its parametrization are the same at any degree).
    res = intersections(graph(f, 3 if method == "implicit" else deg, 0.3), graph(g, deg, 0.3), method=method)
    cprime = c * (abs(x0 - crossing) if crossing is not None else 1.0)
    rho = (6400 * EPS / cprime) ** (1.0 / (k + 1))
    tangent = np.flatnonzero(res.tangent)
    assert tangent.size == 1 and res.contact[tangent[0]] == k
    assert abs(res.params[tangent[0], 0] - x0) <= rho and abs(res.params[tangent[0], 1] - x0) <= rho
    assert res.accuracy[tangent[0]] == pytest.approx(EPS ** (1.0 / (k + 1)))
    crossings = np.flatnonzero(~res.tangent)
    assert crossings.size == (0 if crossing is None else 1)
    if crossing is not None:
        assert abs(res.params[crossings[0], 0] - crossing) <= 1e-12


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("roots", [(0.4, 0.45), (0.4, 0.5, 0.6), (0.4, 0.41)])
def test_clustered_tangencies(roots, method):
    """g = f + 5 prod (x - x_i)^2: a simple tangency (order 1) at each x_i, reported once each, by every method
    (the box methods meet humps only 3e-9 high between the contacts at 0.4 and 0.41)."""
    f = np.random.default_rng(1).uniform(-0.5, 0.5, 4)
    d = np.array([1.0])
    for r in roots:
        d = npoly.polymul(d, npoly.polypow([-r, 1.0], 2))
    g = npoly.polyadd(f, 5 * d)
    first = 3 if method == "implicit" else len(g) - 1  # curve 1 of degree <= 5 for implicitization (§7.4)
    res = intersections(graph(f, first, 0.2), graph(g, len(g) - 1, 0.2), method=method)
    assert len(res) == len(roots) and np.all(res.contact == 1)
    # Order 1 between humps as low as 5 (0.005)^4 = 3e-9: rho = (6400 eps / (5 min gap^2))^(1/2) per the above.
    gap = min(np.diff(roots)) if len(roots) > 1 else 1.0
    rho = math.sqrt(6400 * EPS / (5 * gap ** 2))
    assert np.all(np.abs(res.params[:, 0] - np.array(roots)) <= rho)


def test_shared_end_of_a_smooth_joint_is_a_tangency():
    """Two pieces of a G1 wire: their shared end is exact and a tangency of order >= 1."""
    a = BezierCurve([[0, 0], [1, 2], [3, -1], [3.0, 0.25], [4, 1.5]])
    b = BezierCurve([[4, 1.5], [5, 2.75], [7, 0.0]])
    res = intersections(a, b)
    assert len(res) == 1 and res.exact[0] and res.contact[0] >= 1 and tuple(res.params[0]) == (1.0, 0.0)

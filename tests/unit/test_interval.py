"""Interval arithmetic (12.1)-(12.5), (13.5) and interval Bézier curves (§12.2), against exact rationals."""
import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import given, strategies as st

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.interval import (Interval, IntervalBezier, bernstein_derivative_bounds, hermite_interval,
                                   hermite_quartic, interval_basis, iv_e, iv_pi, lagrange_interval,
                                   linear_interval)
from cagd_wb.errors import DomainError, GeometryError

fl = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
small = st.floats(-10, 10, allow_nan=False, allow_infinity=False)


def _pair(draw_a, draw_b):
    return (min(draw_a, draw_b), max(draw_a, draw_b))


def _in(iv, x):
    lo, hi = float(iv.lo), float(iv.hi)
    return (lo == -math.inf or Fraction(lo) <= x) and (hi == math.inf or x <= Fraction(hi))


def _exact(fn, t):
    """Samples of fn at the float parameters t, computed with 40 digits and rounded once (monotone)."""
    mpmath.mp.dps = 40
    return np.array([float(fn(mpmath.mpf(float(x)))) for x in t])


@given(fl, fl, fl, fl, st.floats(0, 1), st.floats(0, 1))
def test_operations_enclose_exact_results(a, b, c, d, s, r):
    (a, b), (c, d) = _pair(a, b), _pair(c, d)
    x = Fraction(a) + (Fraction(b) - Fraction(a)) * Fraction(s)
    y = Fraction(c) + (Fraction(d) - Fraction(c)) * Fraction(r)
    u, v = Interval(a, b), Interval(c, d)
    assert _in(u + v, x + y)
    assert _in(u - v, x - y)
    assert _in(u * v, x * y)
    assert _in(u * 3.7, x * Fraction(3.7))
    assert _in(1.3 - u, Fraction(1.3) - x)
    if c == d == 0:
        with pytest.raises(DomainError, match="divi"):   # [0, 0] divisor: the empty set (IEEE 1788)
            u / v
    elif y != 0:
        assert _in(u / v, x / y)   # divisors holding 0 give 1788 half-lines or the entire line


def test_rounding_is_outward():
    s = Interval(0.1) + Interval(0.2)
    assert _in(s, Fraction(0.1) + Fraction(0.2)) and s.hi > s.lo
    third = Interval(1.0) / 3.0
    assert Fraction(float(third.lo)) < Fraction(1, 3) < Fraction(float(third.hi))
    # (12.33): interval operations are not reversible.
    z = (Interval(1, 2) + Interval(3, 4)) - Interval(3, 4)
    assert z.lo <= 0 and z.hi >= 3


@given(st.lists(fl, min_size=1, max_size=40))
def test_sum_encloses_exact_sum(xs):
    iv = Interval(np.array(xs)).sum()
    assert _in(iv, sum(Fraction(x) for x in xs))


@given(small, st.floats(0, 7))
def test_cos_sin_exp_enclose(a, w):
    b = a + w
    iv = Interval(a, b)
    mpmath.mp.dps = 40
    xs = [mpmath.mpf(a) + (mpmath.mpf(b) - mpmath.mpf(a)) * k / 16 for k in range(17)]
    # Interior extrema: multiples of pi in [a, b].
    for k in range(math.floor(a / math.pi) - 1, math.ceil(b / math.pi) + 2):
        x = k * mpmath.pi
        if a <= x <= b:
            xs.append(x)
    c, s = iv.cos(), iv.sin()
    for x in xs:
        assert c.lo <= mpmath.cos(x) <= c.hi
        assert s.lo <= mpmath.sin(x) <= s.hi
    e = Interval(min(a, 5), min(b, 6)).exp()
    assert e.lo <= mpmath.exp(mpmath.mpf(min(a, 5))) and mpmath.exp(mpmath.mpf(min(b, 6))) <= e.hi


def test_centered_form_and_scalar_distributivity():
    # (12.21) and (12.5): alpha([u] + [v]) = alpha [u] + alpha [v].
    u, v = Interval(1.0, 2.0), Interval(-3.0, 0.5)
    assert np.isclose(u.mid(), 1.5) and u.rad() >= 0.5
    left, right = 2.5 * (u + v), 2.5 * u + 2.5 * v
    assert abs(left.lo - right.lo) < 1e-14 and abs(left.hi - right.hi) < 1e-14
    # (12.24): alpha [i] + beta [i] = (|alpha| + |beta|) [i].
    i = Interval(-1.0, 1.0)
    w = -2.0 * i + 3.0 * i
    assert w.lo == pytest.approx(-5.0) and w.hi == pytest.approx(5.0)


def test_invalid_intervals():
    with pytest.raises(GeometryError):
        Interval(2.0, 1.0)
    with pytest.raises(GeometryError):
        Interval(np.nan)
    with pytest.raises(GeometryError):
        IntervalBezier(np.zeros((3, 2)), -np.ones((3, 2)))
    with pytest.raises(GeometryError):
        IntervalBezier(np.full((3, 2), np.nan), np.ones((3, 2)))


# --- seed examples ---------------------------------------------------------------------------------
def test_example_1_exp():
    """(12.65): e^t with [F_4,2] = [97 + 48e, 96 + 49e]/144 and width (e-1)/720."""
    e = iv_e()
    ib = hermite_quartic(1.0, 1.0, e, e, Interval(1.0).hull(e))
    lo, hi = ib.lo[:, 0], ib.hi[:, 0]
    assert lo[1] <= 1.25 <= hi[1] and lo[3] <= 0.75 * math.e <= hi[3]
    assert lo[2] <= (97 + 48 * math.e) / 144 <= lo[2] + 1e-13
    assert hi[2] - 1e-13 <= (96 + 49 * math.e) / 144 <= hi[2]
    assert round(lo[2], 4) == 1.5797 and round(hi[2], 4) == 1.5916
    w = ib.width()[0]
    assert (math.e - 1) / 720 <= w <= (math.e - 1) / 720 * (1 + 1e-10)
    t = np.linspace(0, 1, 1001)
    assert ib.contains(_exact(mpmath.exp, t)[:, None], t).all()


def test_example_2_sine():
    """(12.66): sin(pi t/2), [F_4,2] = [192(6+pi), 192(6+pi)+pi^4]/2304, width pi^4/11520."""
    pi = iv_pi()
    ib = hermite_quartic(0.0, pi / 2, 1.0, 0.0, Interval(0.0).hull(pi ** 4 / 16))
    lo, hi = ib.lo[:, 0], ib.hi[:, 0]
    assert lo[2] <= 192 * (6 + math.pi) / 2304 <= hi[2]
    assert hi[2] >= (192 * (6 + math.pi) + math.pi ** 4) / 2304 >= hi[2] - 1e-13
    assert (round(lo[2], 4), round(hi[2], 4)) == (0.7618, 0.8041)
    assert lo[1] <= math.pi / 8 <= hi[1]
    w = ib.width()[0]
    assert math.pi ** 4 / 11520 <= w <= math.pi ** 4 / 11520 * (1 + 1e-10)
    t = np.linspace(0, 1, 1001)
    assert ib.contains(_exact(lambda x: mpmath.sin(mpmath.pi * x / 2), t)[:, None], t).all()


def test_example_3_quarter_circle():
    """(12.78)-(12.79): the quartic interval quarter circle and its 0.0079 error bound at t = 0.5."""
    pi = iv_pi()
    d4 = Interval(0.0).hull(pi ** 4 / 16)   # both coordinates' fourth derivatives lie in [0, pi^4/16]
    f0, df0 = Interval(np.array([1.0, 0.0])), stack2(Interval(0.0), pi / 2)
    f1, df1 = Interval(np.array([0.0, 1.0])), stack2(-pi / 2, Interval(0.0))
    ib = hermite_interval(stack_rows(f0, df0), stack_rows(f1, df1), stack2(d4, d4))
    assert np.allclose(ib.center()[1], [1, math.pi / 8]) and np.allclose(ib.center()[3], [math.pi / 8, 1])
    assert np.allclose(np.round(ib.lo[2], 4), [0.7618, 0.7618]) and np.allclose(np.round(ib.hi[2], 4), [0.8041, 0.8041])
    bound = math.comb(4, 2) * (ib.hi[2, 0] - ib.lo[2, 0]) / 2 * 0.5 ** 4   # (12.79)
    assert round(bound, 4) == 0.0079
    # The center curve deviates from the circle by at most that bound, and the boxes hold the circle.
    t = np.linspace(0, 1, 2001)
    circle = np.column_stack([_exact(lambda x: mpmath.cospi(x / 2), t), _exact(lambda x: mpmath.sinpi(x / 2), t)])
    center = ib.center_curve().evaluate(t)
    assert np.abs(center - circle).max() <= bound + 1e-12
    assert ib.contains(circle, t).all()


def stack2(a, b):
    from cagd_wb.core.interval import stack
    return stack([a, b])


def stack_rows(a, b):
    from cagd_wb.core.interval import stack
    return stack([a, b])


def test_linear_interval_12_59():
    # f = e^t: f'' in [1, e]; [F_2,1] = (2 f0 + 2 f1 - [f''])/4.
    e = iv_e()
    ib = linear_interval(1.0, e, Interval(1.0).hull(e))
    assert ib.lo[1, 0] <= (2 + 2 * math.e - math.e) / 4 <= ib.lo[1, 0] + 1e-13
    t = np.linspace(0, 1, 501)
    assert ib.contains(_exact(mpmath.exp, t)[:, None], t).all()


def test_lagrange_interval_12_42():
    nodes = np.array([0.0, 0.2, 0.55, 1.0])
    ib = lagrange_interval(nodes, np.exp(nodes), Interval(1.0).hull(iv_e()))
    t = np.linspace(0, 1, 1001)
    assert ib.contains(_exact(mpmath.exp, t)[:, None], t).all()
    assert ib.degree == 4 and ib.width()[0] < 0.01


def test_derivative_bounds_12_69():
    p = np.array([0.0, 2.0, -1.0, 3.0, 0.5])
    for r in range(1, 5):
        b = bernstein_derivative_bounds(p, r)
        d = BezierCurve(np.column_stack([np.linspace(0, 1, 5), p])).derivative(np.linspace(0, 1, 301), r)[:, 1]
        assert b.lo <= d.min() + 1e-12 and d.max() - 1e-12 <= b.hi


# --- interval Bézier curves --------------------------------------------------------------------------
@st.composite
def interval_curves(draw, n_max=7):
    n = draw(st.integers(1, n_max))
    dim = draw(st.sampled_from([2, 3]))
    seed = draw(st.integers(0, 2 ** 31))
    r = np.random.default_rng(seed)
    c = r.normal(size=(n + 1, dim))
    e = r.uniform(0, 0.3, size=(n + 1, dim)) * (r.uniform(size=(n + 1, dim)) < 0.8)
    return IntervalBezier(c - e, c + e), r


def _members(ib, r, count=8):
    u = r.uniform(size=(count,) + ib.lo.shape)
    return [ib.lo + (ib.hi - ib.lo) * x for x in u] + [ib.lo, ib.hi]


@given(interval_curves())
def test_evaluate_contains_member_curves_inside_and_outside(data):
    ib, r = data
    t = np.concatenate([np.linspace(0, 1, 41), [-0.7, -0.1, 1.05, 1.9]])
    lo, hi = ib.evaluate(t)
    for pts in _members(ib, r):
        p = BezierCurve(np.vstack([pts, pts]) if len(pts) == 1 else pts).evaluate(t, extrapolate=True)
        assert np.all((lo <= p + 0) & (p <= hi))
    # (12.27)-(12.28): outside [0, 1] the error is sum e_k |B_k(t)|, growing away from [0, 1].
    w = hi - lo
    e = ib.error()
    for tt, ww in zip(t, w):
        b = np.abs(interval_basis(ib.degree, np.array([tt])).mid()[0])
        assert np.all(ww >= 2 * (b @ e) * (1 - 1e-9) - 1e-12)
        assert np.all(ww <= 2 * (b @ e) * (1 + 1e-9) + 1e-12)


@given(interval_curves())
def test_width_12_10(data):
    ib, _ = data
    t = np.linspace(0, 1, 4001)
    lo, hi = ib.evaluate(t)
    w = hi - lo
    area = ((w[1:] + w[:-1]) * np.diff(t)[:, None] / 2).sum(axis=0)   # trapezoid rule (np.trapz is gone in numpy 2)
    assert np.allclose(ib.width(), area, rtol=1e-5, atol=1e-8)
    assert np.all((hi - lo).max(axis=0) <= ib.max_box_width() * (1 + 1e-12) + 1e-15)


@given(interval_curves(), st.floats(0.05, 0.95))
def test_subdivide_no_ballooning(data, s):
    ib, r = data
    left, right = ib.subdivide(s)
    u = np.linspace(0, 1, 21)
    for piece, t in ((left, s * u), (right, s + (1 - s) * u)):
        lo_p, hi_p = piece.evaluate(u)
        lo, hi = ib.evaluate(t)
        # Same box up to rounding (§12.2.3), and still enclosing.
        size = 1 + np.abs(ib.lo).max() + np.abs(ib.hi).max()
        assert np.allclose(lo_p, lo, atol=1e-12 * size) and np.allclose(hi_p, hi, atol=1e-12 * size)
        assert np.all(lo_p <= hi_p)
        for pts in _members(ib, r, 3):
            # Members are evaluated in floating point at the rounded parameter t: allow that rounding.
            p = BezierCurve(pts if len(pts) > 1 else np.vstack([pts, pts])).evaluate(t)
            assert np.all((lo_p <= p + 1e-13 * size) & (p - 1e-13 * size <= hi_p))


@given(interval_curves())
def test_elevate_and_hodograph_enclose(data):
    ib, r = data
    el = ib.elevate(2)
    assert el.degree == ib.degree + 2
    hod = ib.hodograph()
    t = np.linspace(0, 1, 31)
    lo, hi = el.evaluate(t)
    hlo, hhi = hod.evaluate(t)
    for pts in _members(ib, r, 4):
        c = BezierCurve(pts)
        p = c.evaluate(t)
        assert np.all((lo <= p) & (p <= hi))
        d = c.derivative(t)
        assert np.all((hlo <= d + 1e-12) & (d - 1e-12 <= hhi))


@given(interval_curves(n_max=5))
def test_contains_curve(data):
    ib, r = data
    inside = BezierCurve(_members(ib, r, 1)[0]).elevate(1)
    res = ib.contains_curve(inside)
    assert res[0] in (True, None)   # members touching the boundary may be undecided, never "outside"
    c = ib.center()
    shifted = BezierCurve(c + (ib.hi - ib.lo).max() + 0.5)
    res = ib.contains_curve(shifted)
    assert res[0] is False and 0 <= res[1] <= 1 and res[2] > 0


def test_contains_curve_rational_and_center():
    c = np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]])
    ib = IntervalBezier(c - 0.1, c + 0.1)
    assert ib.contains_curve(BezierCurve(c))[0] is True
    # A rational curve with the same control points bulges towards P_1 and leaves the band.
    assert ib.contains_curve(BezierCurve(c, [1.0, 4.0, 1.0]))[0] is False
    assert ib.contains_curve(BezierCurve(c, [1.0, 1.02, 1.0]))[0] is True


def test_envelope_closed_and_on_region():
    r = np.random.default_rng(5)
    c = np.array([[0, 0], [1, 2], [3, -1], [4, 1.0]])
    e = r.uniform(0.05, 0.15, size=c.shape)
    ib = IntervalBezier(c - e, c + e)
    loop = ib.envelope()
    ends = [(s.evaluate(s.interval[0]), s.evaluate(s.interval[1])) for s in loop]
    for (a0, a1), (b0, b1) in zip(ends, ends[1:] + ends[:1]):
        assert np.allclose(a1, b0, atol=1e-12)
    # Every envelope point lies on the boundary of some box [P](t) (it is a corner or box edge point),
    # and its distance to the union of the boxes is 0.
    t = np.linspace(0, 1, 4001)
    lo, hi = ib.evaluate(t)
    for s in loop:
        p = s.evaluate(np.linspace(*s.interval, 9))
        gap = np.maximum(np.maximum(lo[None] - p[:, None], p[:, None] - hi[None]), 0)
        assert np.linalg.norm(gap, axis=2).min(axis=1).max() < 2e-3
    with pytest.raises(GeometryError):
        IntervalBezier(np.zeros((3, 3)), np.ones((3, 3))).envelope()


# --- IEEE 1788 rigour: every operation encloses the exact result (mpmath at 80 digits as ground truth) ------
from strategies import examples  # noqa: E402

#: Any double, huge, tiny (subnormal) and infinite included: end points of 1788 intervals.
anyf = st.floats(allow_nan=False, allow_infinity=True, width=64)


@st.composite
def intervals(draw):
    a, b = sorted([draw(anyf), draw(anyf)])
    if a == math.inf:          # [+inf, +inf] and [-inf, -inf] are not intervals (sets of reals)
        a = b = 1e308
    if b == -math.inf:
        a = b = -1e308
    return a, b


def _points_of(a, b, s):
    """Exact (Fraction) members of [a, b]: the finite end points and one interior point."""
    lo = Fraction(a) if math.isfinite(a) else (Fraction(min(b, 0.0)) - Fraction(10) ** 300 if math.isfinite(b)
                                               else Fraction(-3))
    hi = Fraction(b) if math.isfinite(b) else (Fraction(max(a, 0.0)) + Fraction(10) ** 300 if math.isfinite(a)
                                               else Fraction(7))
    return [lo, hi, lo + (hi - lo) * Fraction(s)]


def _encl(iv, x):
    """``x`` (Fraction or mpmath number) lies in the Interval ``iv`` (0-d)."""
    lo, hi = float(iv.lo), float(iv.hi)
    assert not (math.isnan(lo) or math.isnan(hi))
    if isinstance(x, Fraction):
        return (lo == -math.inf or Fraction(lo) <= x) and (hi == math.inf or x <= Fraction(hi))
    return (lo == -math.inf or mpmath.mpf(lo) <= x) and (hi == math.inf or x <= mpmath.mpf(hi))


@examples(200)
@given(intervals(), intervals(), st.floats(0, 1), st.floats(0, 1))
def test_arithmetic_encloses_exact_results_with_infinities_zeros_and_extremes(p, q, s, r):
    u, v = Interval(*p), Interval(*q)
    for op in (u + v, u - v, u * v):
        assert not (np.isnan(op.lo) or np.isnan(op.hi))
    for x in _points_of(*p, s):
        for y in _points_of(*q, r):
            assert _encl(u + v, x + y) and _encl(u - v, x - y) and _encl(u * v, x * y)
            if q == (0.0, 0.0):
                continue
            if y != 0:
                assert _encl(u / v, x / y)


@examples(200)
@given(intervals(), st.floats(0, 1), st.one_of(st.integers(-12, 12), st.floats(-6, 6, allow_nan=False)))
def test_powers_enclose_exact_results(p, s, k):
    mpmath.mp.dps = 80
    u = Interval(*p)
    real = not float(k).is_integer()
    if real and p[1] < 0 or (real and k < 0 and p[1] <= 0) or (k < 0 and p == (0.0, 0.0)):
        with pytest.raises(DomainError, match="empty"):
            u ** k
        return
    res = u ** k
    assert not (np.isnan(res.lo) or np.isnan(res.hi))
    for x in _points_of(*p, s):
        if real and x < 0 or (k < 0 and x == 0):
            continue   # outside the domain: 1788 drops it
        exact = mpmath.power(mpmath.mpf(x.numerator) / x.denominator, k if not real else mpmath.mpf(k))
        assert _encl(res, exact), (p, k, float(x), res)


@examples(200)
@given(intervals(), st.floats(0, 1))
def test_exp_log_sqrt_enclose_exact_results(p, s):
    mpmath.mp.dps = 80
    u = Interval(*p)
    e = u.exp()
    assert not (np.isnan(e.lo) or np.isnan(e.hi)) and e.lo >= 0
    for x in _points_of(*p, s):
        xm = mpmath.mpf(x.numerator) / x.denominator
        assert _encl(e, mpmath.exp(xm))
    if p[1] < 0:
        with pytest.raises(DomainError, match="sqrt"):
            u.sqrt()
    else:
        r = u.sqrt()
        for x in _points_of(*p, s):
            if x >= 0:
                assert _encl(r, mpmath.sqrt(mpmath.mpf(x.numerator) / x.denominator))
    if p[1] <= 0:
        with pytest.raises(DomainError, match="log"):
            u.log()
    else:
        g = u.log()
        for x in _points_of(*p, s):
            if x > 0:
                assert _encl(g, mpmath.log(mpmath.mpf(x.numerator) / x.denominator))


def test_1788_special_cases():
    inf = math.inf
    z = Interval(-inf, inf) * Interval(0.0, 0.0)
    assert (float(z.lo), float(z.hi)) == (0.0, 0.0)
    d = Interval(1.0, inf) - Interval(1.0, inf)
    assert (float(d.lo), float(d.hi)) == (-inf, inf)
    assert float((Interval(1.0, 2.0) / Interval(-1.0, 1.0)).lo) == -inf
    half = Interval(1.0, 2.0) / Interval(0.0, 4.0)
    assert float(half.hi) == inf and 0 < float(half.lo) <= 0.25
    big = Interval(1.0, 1000.0).exp()
    assert float(big.hi) == inf and float(big.lo) <= math.e
    assert Interval(-inf, inf).mid() == 0.0 and Interval(3.0, inf).mid() == np.finfo(float).max
    c = Interval(0.0, inf).cos()
    assert (float(c.lo), float(c.hi)) == (-1.0, 1.0)


def test_real_powers_from_the_issue():
    # sqrt(2) and 4^1.5 = 8: the old code truncated the exponent to an integer ([1, 1] and [1, 4]).
    r = Interval(1.0, 2.0) ** 0.5
    assert r.lo <= 1.0 and Fraction(float(r.hi)) ** 2 >= 2 and float(r.hi) < 1.4142136
    q = Interval(1.0, 4.0) ** 1.5
    assert q.lo <= 1.0 and 8.0 <= q.hi < 8.0 + 1e-13
    # The 1788 domain restriction: the negative part of [-1, 4] is dropped for a real power.
    h = Interval(-1.0, 4.0) ** 0.5
    assert h.lo == 0.0 and 2.0 <= h.hi < 2.0 + 1e-14

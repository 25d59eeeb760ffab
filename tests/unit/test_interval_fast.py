"""The interval package's low-level pieces: FastInterval and the rounding steps, the one Hermite construction, the
envelope's root finder, and the re-exports of the former modules."""
from fractions import Fraction

import numpy as np
import pytest

import cagd_wb.core.interval as pkg
import cagd_wb.core.interval_approx as former
from cagd_wb.core import bernstein as bn
from cagd_wb.core.interval import FastInterval, Interval, hermite_boxes, hermite_interval, round_down, round_up
from cagd_wb.core.interval.bernstein import real_roots_01
from cagd_wb.core.roots import from_roots

EPS = 2.0 ** -52


def _pairs(rng, size):
    """Random finite intervals of mixed signs and magnitudes 1e-3 ... 1e3 (lo <= hi), two operands."""
    def one():
        a = rng.normal(size=size) * 10.0 ** rng.uniform(-3, 3, size)
        b = a + np.abs(rng.normal(size=size)) * 10.0 ** rng.uniform(-3, 3, size)
        a[:5], b[:5] = 0.0, np.array([0.0, 1.0, 2.5, 3.0, 7.0])     # degenerate and touching zero
        return a, b
    return one(), one()


def _exact(x):
    return Fraction(float(x))


def test_round_down_and_up_are_the_neighbouring_doubles():
    x = np.array([1.0, -3.5, 1e-310, 0.0, 1e308, -2.0 ** -1074])
    lo, hi = round_down(x), round_up(x)
    assert np.all(lo < x) and np.all(x < hi)
    # Adjacent: nothing lies between (one step back returns x).
    assert np.array_equal(np.nextafter(lo, np.inf), x) and np.array_equal(np.nextafter(hi, -np.inf), x)


@pytest.mark.parametrize("op", ["add", "sub", "mul"])
def test_fast_interval_encloses_the_exact_results(op):
    rng = np.random.default_rng(3)
    (a, b), (c, d) = _pairs(rng, 300)
    x, y = FastInterval(a, b), FastInterval(c, d)
    r = {"add": x + y, "sub": x - y, "mul": x * y}[op]
    for i in range(a.size):
        ends = [(_exact(p), _exact(q)) for p in (a[i], b[i]) for q in (c[i], d[i])]
        vals = [{"add": p + q, "sub": p - q, "mul": p * q}[op] for p, q in ends]
        # The exact set is [min, max] of the end point combinations (12.3): it must lie inside the result.
        assert _exact(r.lo[i]) <= min(vals) and max(vals) <= _exact(r.hi[i])


@pytest.mark.parametrize("op", ["add", "sub", "mul", "neg", "radd", "rsub", "rmul"])
def test_fast_interval_has_the_bounds_of_interval_on_finite_data(op):
    """On finite data the lean variant rounds exactly as :class:`Interval` does (the same one-ulp steps)."""
    rng = np.random.default_rng(4)
    (a, b), (c, d) = _pairs(rng, 500)
    fx, fy, ix, iy = FastInterval(a, b), FastInterval(c, d), Interval(a, b), Interval(c, d)
    k = 1.7
    f = {"add": lambda x, y: x + y, "sub": lambda x, y: x - y, "mul": lambda x, y: x * y, "neg": lambda x, y: -x,
         "radd": lambda x, y: k + x, "rsub": lambda x, y: k - x, "rmul": lambda x, y: k * x}[op]
    got, want = f(fx, fy), f(ix, iy)
    assert np.array_equal(got.lo, want.lo) and np.array_equal(got.hi, want.hi)


def test_fast_interval_sqr_encloses_squares_and_is_zero_based_across_zero():
    rng = np.random.default_rng(5)
    (a, b), _ = _pairs(rng, 300)
    x = FastInterval(a, b)
    s = x.sqr()
    prod = x * x
    for i in range(a.size):
        sq = [_exact(a[i]) ** 2, _exact(b[i]) ** 2]
        low = Fraction(0) if a[i] <= 0 <= b[i] else min(sq)
        assert _exact(s.lo[i]) <= low and max(sq) <= _exact(s.hi[i])
    assert np.all(s.lo >= prod.lo) and np.all(s.hi <= prod.hi)     # never wider than x * x
    assert np.all(s.lo[(a <= 0) & (b >= 0)] == 0.0)


def test_fast_interval_sqrt_encloses_the_root_of_the_nonnegative_part():
    rng = np.random.default_rng(6)
    (a, b), _ = _pairs(rng, 300)
    b = np.abs(b)
    r = FastInterval(a, b).sqrt()
    for i in range(a.size):
        # lo <= sqrt(max(a, 0)) and hi >= sqrt(b), exactly (the root is monotone); lo may step below 0 (no clamp).
        lo, hi = _exact(r.lo[i]), _exact(r.hi[i])
        assert (lo <= 0 or lo ** 2 <= max(_exact(a[i]), Fraction(0))) and hi >= 0 and hi ** 2 >= _exact(b[i])


def test_fast_interval_is_unchecked_with_a_shared_degenerate_array():
    lo = np.array([1.0, -2.0, 3.0])
    x = FastInterval(lo)
    assert x.hi is x.lo                         # the degenerate interval shares its array, as offset's kernel did
    y = FastInterval([3.0, 1.0], [1.0, 2.0])    # lo > hi is the caller's to exclude: kept as given
    assert y.lo[0] == 3.0 and y.hi[0] == 1.0
    part = FastInterval(lo, lo + 1.0)[1:]
    assert np.array_equal(part.lo, lo[1:]) and np.array_equal(part.hi, lo[1:] + 1.0)
    assert np.array_equal(FastInterval([-3.0, 1.0], [2.0, 4.0]).mag(), [3.0, 4.0])


def test_hermite_boxes_of_many_pieces_are_the_single_piece_hermite_intervals():
    """One Hermite construction: the band's vectorized call gives every piece the boxes of hermite_interval."""
    rng = np.random.default_rng(7)
    P, dim, m = 5, 2, 2                                    # degree N = 2m + 2 = 6
    L = rng.normal(size=(m + 1, P, dim))
    R = rng.normal(size=(m + 1, P, dim))
    bound = rng.normal(size=(P, dim))
    bound = Interval(bound - 0.5, bound + 0.5)
    h = rng.uniform(0.1, 2.0, P)
    boxes = hermite_boxes([Interval(L[j]) for j in range(m + 1)], [Interval(R[j]) for j in range(m + 1)],
                          bound, Interval(h).reshape(-1, 1))
    for p in range(P):
        one = hermite_interval(L[:, p], R[:, p], bound[p], h[p])
        assert np.array_equal(one.lo, boxes.lo[:, p]) and np.array_equal(one.hi, boxes.hi[:, p])


def test_envelope_roots_are_the_bernstein_roots_within_their_conditioning():
    """Wilkinson-like: 12 roots in [0, 1]; each found within rtol sum|c| / |p'(r)| (the root finder's own
    rounding, rtol = 4 (n+1) eps, over the slope at the root), where the power basis would lose digits."""
    roots = np.arange(1, 13) / 13.0
    c = from_roots(roots)
    found = real_roots_01(c)
    assert found.size == roots.size
    n = c.size - 1
    slope = np.abs(bn.evaluate(n * np.diff(c), roots))
    tol = 4 * (n + 1) * EPS * np.abs(c).sum() / slope * 4       # 4: the polish and the evaluation error
    assert np.all(np.abs(found - roots) <= tol)
    assert real_roots_01(np.zeros(4)).size == 0                 # a vanishing coordinate needs no cut


def test_package_and_former_module_export_the_same_objects():
    from cagd_wb.core.interval import band, providers, spline
    for name in pkg.__all__:
        assert getattr(pkg, name) is not None
    for name in former.__all__:
        assert getattr(former, name) is getattr(pkg, name)
    assert former.approximate is band.approximate and former.IntervalSpline is spline.IntervalSpline
    assert former.Spans is providers.Spans and former.LineProvider is providers.LineProvider

"""Bernstein root finding (seed ch. 9): accuracy at the conditioning limit, multiplicities, both methods."""
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, strategies as st

from cagd_wb.core import bernstein as bn
from cagd_wb.core.roots import (bernstein_roots, compensated_de_casteljau, condition_bound, from_roots,
                                hull_clip, sign_changes)
from cagd_wb.errors import ConvergenceError, DomainError, GeometryError

EPS = np.finfo(float).eps
METHODS = ["subdivide", "hull"]


def exact_from_roots(roots):
    """Bernstein coefficients on [0, 1] of prod (t - r) in exact rational arithmetic (§9.3, §9.4)."""
    c = [Fraction(1)]
    for r in roots:
        a = [-r, 1 - r]
        m = len(c) - 1
        c = [sum(math.comb(m, i) * c[i] * a[k - i] for i in range(max(0, k - 1), min(m, k) + 1)) / math.comb(m + 1, k)
             for k in range(m + 2)]
    return c


def exact_eval(c, t):
    n = len(c) - 1
    return sum(math.comb(n, i) * ci * (1 - t) ** (n - i) * t ** i for i, ci in enumerate(c))


def test_wilkinson_20_within_3e_10():
    exact = [Fraction(k, 20) for k in range(1, 21)]
    c = np.array([float(x) for x in exact_from_roots(exact)])
    for method in METHODS:
        r = bernstein_roots(c, method=method)
        assert r.size == 20
        assert np.abs(r - np.arange(1, 21) / 20).max() <= 3e-10


def test_wilkinson_within_twice_the_conditioning_limit():
    """Each root is within 2x of eps sum|c_i|B_i(r) / |p'(r)|: what rounding the coefficients alone does."""
    exact = [Fraction(k, 20) for k in range(1, 21)]
    ce = exact_from_roots(exact)
    c = np.array([float(x) for x in ce])
    r = bernstein_roots(c)
    d = bn.hodograph(c)
    for k, rk in enumerate(r):
        true = float(exact[k])
        limit = EPS * condition_bound(c, true)[0] / abs(bn.de_casteljau(d, true))
        assert abs(rk - true) <= 2 * limit, (k, rk - true, limit)
    # The rounded coefficients themselves move root k by dp(r)/p'(r): our answer follows that motion.
    for k, rk in enumerate(r):
        rt = exact[k]
        dp = exact_eval([Fraction(float(x)) for x in ce], rt)
        dd = exact_eval([Fraction(float(x)) for x in bn.hodograph(np.array([float(x) for x in ce]))], rt)
        moved = float(rt - dp / dd)
        assert abs(rk - moved) <= 0.5 * abs(rk - float(rt)) + 1e-13


def test_multiple_roots_reported_once_with_multiplicity():
    c = from_roots([0.2, 0.6, 0.6, 0.9, 0.9, 0.9])
    r, m = bernstein_roots(c, multiplicities=True)
    assert list(m) == [1, 2, 3]
    assert np.allclose(r, [0.2, 0.6, 0.9], atol=1e-5)
    assert abs(r[0] - 0.2) <= 1e-14
    r, m = bernstein_roots(c, multiplicities=True, method="hull")
    assert list(m) == [1, 2, 3]
    assert np.allclose(r, [0.2, 0.6, 0.9], atol=1e-4)


def test_end_roots_deflated():
    c = from_roots([0.0, 0.0, 0.25, 1.0])
    for method in METHODS:
        r, m = bernstein_roots(c, multiplicities=True, method=method)
        assert list(m) == [2, 1, 1]
        assert np.allclose(r, [0, 0.25, 1], atol=1e-14)


def test_double_root_of_square():
    # (t - 1/2)^2 = 1/4 B0 - 1/4 B1 + 1/4 B2: one root, multiplicity 2 (the tangency of §7.3.1).
    r, m = bernstein_roots([0.25, -0.25, 0.25], multiplicities=True)
    assert list(m) == [2] and abs(r[0] - 0.5) <= 1e-15


def test_interval_mapping():
    c = from_roots([2.5, 3.25], interval=(2.0, 4.0))
    r = bernstein_roots(c, interval=(2.0, 4.0))
    assert np.allclose(r, [2.5, 3.25], atol=1e-14)


def test_seed_example_7_3():
    # g(t) of §7.3: x = 2t - 1, y = 8t^2 - 9t + 1 on the unit circle, g = 64t^4 - 144t^3 + 101t^2 - 22t + 1,
    # roots .06118, .28147, .90735 and 1.
    r = bernstein_roots(bn.power_to_bernstein(np.array([1.0, -22.0, 101.0, -144.0, 64.0])))
    assert np.allclose(r, [0.06118, 0.28147, 0.90735, 1.0], atol=5e-6)
    assert r[-1] == 1.0


@given(st.integers(0, 2 ** 32 - 1), st.sampled_from(METHODS))
def test_random_simple_roots(seed, method):
    rng = np.random.default_rng(seed)
    roots = np.sort(rng.integers(1, 1000, size=rng.integers(1, 9)) / 1000)
    if roots.size > 1 and np.diff(roots).min() < 1e-3:
        roots = roots[np.concatenate([[True], np.diff(roots) >= 1e-3])]
    c = from_roots(roots)
    r = bernstein_roots(c, method=method)
    assert r.size == roots.size
    d = bn.hodograph(c)
    for rk, tk in zip(r, roots):
        # A generous multiple of the conditioning limit; the sharp 2x test is the Wilkinson one.
        lim = EPS * condition_bound(c, tk)[0] / abs(bn.de_casteljau(d, tk))
        assert abs(rk - tk) <= 64 * lim + 1e-15


@given(st.integers(0, 2 ** 32 - 1))
def test_random_polynomials_agree_with_sign_changes(seed):
    rng = np.random.default_rng(seed)
    c = np.round(rng.uniform(-10, 10, size=rng.integers(2, 13)), int(rng.integers(0, 6)))
    c[rng.random(c.size) < 0.2] = 0.0
    if not np.any(c):
        return
    r = bernstein_roots(c)
    assert np.all(np.diff(r) > 0) and np.all((r >= 0) & (r <= 1))
    # Between consecutive reported roots and the ends, a dense sample sees no extra sign change.
    ts = np.linspace(0, 1, 2001)
    v = compensated_de_casteljau(c, ts)
    bounds = np.concatenate([[0.0], r, [1.0]])
    for lo, hi in zip(bounds[:-1], bounds[1:]):
        inner = v[(ts > lo + 1e-6) & (ts < hi - 1e-6)]
        inner = inner[np.abs(inner) > 1e-9 * np.abs(c).max()]
        assert sign_changes(inner) == 0
    # Every reported root is a zero of the polynomial to the conditioning limit.
    slope = np.abs(bn.evaluate(bn.hodograph(c), r)) if c.size > 1 else np.zeros_like(r)
    assert np.all(np.abs(compensated_de_casteljau(c, r)) <= 1e-9 * condition_bound(c, r) + 2 * slope * np.spacing(r)
                  + 1e-300)


def test_hull_clip_matches_hull():
    y = np.array([[1.0, -2.0, 3.0, 1.0]])
    lo, hi = hull_clip(y)
    # segments (0,1) and (1,2),(1,3) cross y=0: leftmost 1/9 ... from (0,1)-(1/3,-2): x = 1/9
    assert abs(lo[0] - 1 / 9) < 1e-15
    assert abs(hi[0] - (1 / 3 + (2 / 3) * 2 / 3)) < 1e-15  # (1/3,-2)-(1,1): x = 1/3 + 2/3*2/3
    lo, hi = hull_clip(np.array([[1.0, 2.0]]))
    assert lo[0] == np.inf and hi[0] == -np.inf


def test_bad_input():
    with pytest.raises(GeometryError, match="identically zero"):
        bernstein_roots([0.0, 0.0, 0.0])
    with pytest.raises(GeometryError, match="non-finite"):
        bernstein_roots([1.0, np.nan, 2.0])
    with pytest.raises(DomainError):
        bernstein_roots([1.0, -1.0], interval=(1.0, 1.0))
    with pytest.raises(GeometryError, match="unknown root method"):
        bernstein_roots([1.0, -1.0], method="magic")
    with pytest.raises(ConvergenceError, match="work bound"):
        bernstein_roots(from_roots(np.arange(1, 21) / 20), max_work=3)
    assert bernstein_roots([2.0]).size == 0

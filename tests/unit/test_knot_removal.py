"""Knot removal (seed §11.1 example 4): exact after insertion, proven bound otherwise, surfaces, bad input."""
import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from cagd_wb.core import knot_removal as kr
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface, clamped_knots
from cagd_wb.errors import GeometryError, KnotVectorError, ToleranceError
from strategies import coords, examples, weights

EPS = np.finfo(float).eps


@st.composite
def curves(draw, rational=None):
    p = draw(st.integers(1, 5))
    n = draw(st.integers(p + 1, p + 6))
    dim = draw(st.sampled_from([2, 3]))
    pts = draw(hnp.arrays(np.float64, (n, dim), elements=coords))
    rat = draw(st.booleans()) if rational is None else rational
    return BSplineCurve(p, clamped_knots(p, n), pts, draw(weights(n)) if rat else None)


def deviation(a, b, m=4001):
    t = np.linspace(*a.domain, m)
    return np.linalg.norm(a.evaluate(t) - b.evaluate(t), axis=1).max()


@given(curves(), st.floats(0.05, 0.95), st.integers(1, 3))
@examples(40)
def test_removing_an_inserted_knot_is_exact(c, u, r):
    if np.any(np.abs(c.knots - u) < 1e-3):
        return
    r = min(r, c.degree)
    d = c.insert_knot(u, r)
    e = d.remove_knot(u, r)
    assert e.knots.size == c.knots.size
    # The default tol accepted it, so the proven deviation from d (= c) is within what rounding explains;
    # the sampled deviation adds the evaluation's own rounding (a few ulps of the scale).
    scale = 1 + np.abs(c.points).max()
    assert deviation(c, e) <= kr._exact_tol(c.points, c.weights, r) + 16 * EPS * scale


@given(curves(rational=False), st.floats(0.05, 0.95), st.floats(1e-6, 1e-1))
@examples(40)
def test_bound_holds_after_a_perturbation(c, u, delta):
    if np.any(np.abs(c.knots - u) < 1e-3):
        return
    d = c.insert_knot(u, 1)
    pts = d.points.copy()
    j = int(np.searchsorted(d.knots, u, side="right")) - 2  # a point of the blended block
    pts[j] += delta
    d = BSplineCurve(d.degree, d.knots, pts)
    e, removed, bound = kr.remove_knot(d, u, 1, tol=10.0)
    assert removed == 1
    # The sampled deviation is below the true maximum, which the proven bound dominates.
    assert deviation(d, e) <= bound
    # The perturbation of one control point by delta moves the curve by at most delta (sqrt(dim) delta as a
    # vector), and the least-squares removal does at most twice as badly as keeping the perturbed point
    # (the block residual of the unperturbed solution is delta).
    assert bound <= 2 * np.sqrt(d.dim) * delta + 1e-12 * (1 + np.abs(pts).max())


@given(curves(rational=True))
@examples(25)
def test_rational_bound_holds(c):
    a, b = c.domain
    u = 0.5 * (a + b)
    if np.any(c.knots == u):
        return
    d = c.insert_knot(u, 1)
    e, removed, bound = kr.remove_knot(d, u, 1, tol=1e3)
    if removed:
        assert deviation(d, e) <= bound


def test_partial_removal_and_the_error():
    c = BSplineCurve(3, clamped_knots(3, 6), [[0, 0], [1, 2], [2, -1], [3, 3], [4, 0], [5, 1]])
    u = float(c.knots[4])
    d = c.insert_knot(u, 1)
    out, removed, bound = kr.remove_knot(d, u, 2, tol=1e-9)
    assert removed == 1 and bound <= 1e-9
    with pytest.raises(KnotVectorError, match="u: knot .* can be removed 1 of 2 times"):
        d.remove_knot(u, 2, tol=1e-9)


def test_remove_knots_greedy_keeps_the_budget():
    c = BSplineCurve(3, clamped_knots(3, 5), [[0, 0], [1, 2], [2, -1], [3, 3], [4, 0]])
    d = c.refine([0.2, 0.3, 0.7, 0.9])
    e, removed, bound = kr.remove_knots(d, 1e-9)
    assert removed == 4 and bound <= 1e-9
    assert e.points.shape[0] == 5


def test_surface_removal_u_and_v():
    rng = np.random.default_rng(7)
    s = BSplineSurface(3, 2, clamped_knots(3, 5), clamped_knots(2, 4), rng.normal(size=(5, 4, 3)))
    t = s.insert_knot_u(0.3, 2).insert_knot_v(0.6, 1)
    back = t.remove_knot_u(0.3, 2).remove_knot_v(0.6)
    assert np.abs(back.points - s.points).max() <= 64 * EPS * (1 + np.abs(s.points).max())
    bumped = t.points.copy()
    bumped[2, 1] += 1e-5
    t2 = BSplineSurface(3, 2, t.knots_u, t.knots_v, bumped)
    out, removed, bound = kr.remove_knot_u(t2, 0.3, 1, tol=1e-3)
    uu, vv = np.meshgrid(np.linspace(0, 1, 60), np.linspace(0, 1, 60))
    dev = np.linalg.norm(out.evaluate(uu.ravel(), vv.ravel()) - t2.evaluate(uu.ravel(), vv.ravel()), axis=1).max()
    assert removed == 1 and dev <= bound <= 1e-3


def test_rational_surface_removal():
    rng = np.random.default_rng(3)
    s = BSplineSurface(2, 2, clamped_knots(2, 4), clamped_knots(2, 3), rng.normal(size=(4, 3, 3)),
                       rng.uniform(0.5, 2.0, (4, 3)))
    back = s.insert_knot_v(0.4).remove_knot_v(0.4)
    assert np.abs(back.points - s.points).max() <= 1e3 * EPS * (1 + np.abs(s.points).max())
    assert np.abs(back.weights - s.weights).max() <= 1e3 * EPS * 2


def test_bad_input():
    c = BSplineCurve(3, clamped_knots(3, 6), np.arange(12.0).reshape(6, 2))
    with pytest.raises(KnotVectorError, match="u: 0.4 is not a knot"):
        c.remove_knot(0.4)
    with pytest.raises(KnotVectorError, match="u: 0 is not an interior knot"):
        c.remove_knot(0.0)
    with pytest.raises(KnotVectorError, match="u: must be finite"):
        c.remove_knot(np.nan)
    with pytest.raises(ToleranceError, match="tol"):
        c.remove_knot(float(c.knots[4]), 1, tol=-1.0)
    with pytest.raises(GeometryError, match="num: must be <= 1"):
        c.remove_knot(float(c.knots[4]), 2)
    s = BSplineSurface(2, 2, clamped_knots(2, 4), clamped_knots(2, 3), np.zeros((4, 3, 3)))
    with pytest.raises(KnotVectorError, match="v: 0.5 is not a knot"):
        s.remove_knot_v(0.5)

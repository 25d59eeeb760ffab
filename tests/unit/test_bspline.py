"""B-spline curves and surfaces (seed ch. 6): basis, de Boor, blossoms, knot insertion, extraction, elevation."""
import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bspline import (BSplineCurve, BSplineSurface, basis_matrix, clamped_knots, knot_intervals,
                                  knots_from_intervals)
from cagd_wb.errors import DegreeError, DomainError, GeometryError, KnotVectorError
from strategies import coords, knot_vectors, weights

EPS = np.finfo(float).eps


@st.composite
def bsplines(draw, rational=None, clamped=None):
    p = draw(st.integers(1, 5))
    n = draw(st.integers(p + 1, p + 7))
    dim = draw(st.sampled_from([2, 3]))
    cl = draw(st.booleans()) if clamped is None else clamped
    k = draw(knot_vectors(p, n, clamped=cl))
    pts = draw(hnp.arrays(np.float64, (n, dim), elements=coords))
    rat = draw(st.booleans()) if rational is None else rational
    w = draw(weights(n)) if rat else None
    return BSplineCurve(p, k, pts, w)


def params_in(c, count=9):
    a, b = c.domain
    return np.linspace(a, b, count)


def scale(c):
    return 1.0 + np.abs(c.points).max()


@given(bsplines(rational=False))
def test_partition_of_unity(c):
    t = params_in(c, 33)
    b = basis_matrix(c.knots, c.degree, c.points.shape[0], t)
    assert np.allclose(b.sum(axis=1), 1.0, atol=1e-13)
    assert np.all(b >= -1e-15)


@given(bsplines(), st.floats(0, 1), st.integers(1, 3))
def test_knot_insertion_leaves_curve_unchanged(c, x, r):
    a, b = c.domain
    u = a + x * (b - a)
    mult = int(np.sum(c.knots == u))
    r = min(r, c.degree - mult) if a < u < b else min(r, c.degree - mult)
    if r < 1:
        return
    d = c.insert_knot(u, r)
    assert d.points.shape[0] == c.points.shape[0] + r
    t = params_in(c)
    assert np.allclose(d.evaluate(t), c.evaluate(t), atol=1e-10 * scale(c))


@given(bsplines())
def test_bezier_extraction_reproduces_every_span(c):
    pieces = c.to_bezier()
    a, b = c.domain
    assert pieces[0].interval[0] == a and pieces[-1].interval[1] == b
    for piece in pieces:
        t = np.linspace(*piece.interval, 5)
        assert np.allclose(piece.evaluate(t), c.evaluate(t), atol=1e-10 * scale(c))


@given(bsplines(), st.integers(1, 2))
def test_degree_elevation_leaves_curve_unchanged(c, r):
    e = c.elevate(r)
    assert e.degree == c.degree + r
    t = params_in(c, 15)
    assert np.allclose(e.evaluate(t), c.evaluate(t), atol=1e-9 * scale(c))


def span_width(c, t):
    """Width of the narrowest non-empty knot span of the domain whose closure holds each ``t``."""
    k = c.knots
    a, b = c.domain
    lo, hi = k[:-1], k[1:]
    ok = (hi > lo) & (lo >= a) & (hi <= b)
    inside = (lo[None, :] <= t[:, None]) & (t[:, None] <= hi[None, :]) & ok[None, :]
    return np.where(inside, (hi - lo)[None, :], np.inf).min(axis=1)


def derivative_rounding(c, t):
    """What rounding allows between ``C'(t)`` and the hodograph at ``t`` (both through Bezier pieces).

    On a span of width h the derivative is ``(p/h) sum_j (b_(j+1) - b_j) B_j^(p-1)`` with Bezier points b_j
    extracted by <= 2p convex knot insertions (each <= 2 roundings of max|P|): its error is
    ``<= (4p + p + 1) eps max|P| * 2p/h``. The hodograph's points ``p (P_(i+1) - P_i) / (t_(i+p+1) - t_(i+1))``
    active on the span have denominators >= h, so |Q| <= 2p max|P|/h, and their rounding, extraction and
    evaluation add ``(4p + 2) eps |Q|`` at most. Sum: ``(9p + 3) eps 2p max|P| / h``; 10(p + 1) rounds it up.
    The 1/h is real: the Bezier-piece derivative loses digits on a narrow span even where C' is moderate.
    """
    p = c.degree
    return 10 * (p + 1) * EPS * 2 * p * scale(c) / span_width(c, t)


@given(bsplines(rational=False))
def test_hodograph_is_the_derivative(c):
    if c.degree < 2:
        return
    t = params_in(c, 11)
    err = np.abs(c.hodograph().evaluate(t) - c.derivative(t)).max(axis=1)
    assert np.all(err <= derivative_rounding(c, t))


def test_hodograph_fuzz_narrow_span():
    """Found by make fuzz: the tolerance was ``1e-7 scale`` (a magic number), and a quartic with the knots 0.5
    and 0.5 + 4.9e-12 has, at t = 0.5 (the left end of that span), ``C'`` from its Bezier piece 9e-5 away from
    the hodograph (C' is about (-28, -20)): rounding times p/h with h = 4.9e-12, within the derived bound."""
    k = [-0.4, -0.30000000000000004, -0.2, -0.1, 0.0, 0.5, 0.5000000000049115, 0.5000000000049115, 1.0, 1.1,
         1.2, 1.3, 1.4]
    c = BSplineCurve(4, k, [[0, 0], [1, 3], [-2, 5], [4, -1], [-3, -6], [7, 2], [-5, 8], [9, -4.0]])
    t = params_in(c, 11)
    err = np.abs(c.hodograph().evaluate(t) - c.derivative(t)).max(axis=1)
    assert err.max() > 1e-7 * scale(c)  # the input really is one the old tolerance refused
    assert np.all(err <= derivative_rounding(c, t))


@given(bsplines())
def test_derivatives_match_difference_quotients(c):
    a, b = c.domain
    t = a + (b - a) * np.array([0.13, 0.41, 0.77])
    t = t[np.min(np.abs(t[:, None] - c.knots[None, :]), axis=1) > 1e-4]
    h = 1e-7 * (b - a)
    fd = (c.evaluate(t + h) - c.evaluate(t - h)) / (2 * h)
    d = c.derivative(t)
    assert np.allclose(d, fd, rtol=1e-4, atol=1e-4 * (1 + np.abs(d).max()))


@given(bsplines(rational=False))
def test_control_points_are_blossom_values(c):
    # P_i = f(t_(i+1), ..., t_(i+p)) for every span whose segment P_i influences (§6.1, §6.11). In
    # floating point, through the widest such span: a span of width h amplifies rounding by ~1/h.
    p, k = c.degree, c.knots
    n = c.points.shape[0]
    for i in range(n):
        spans = [s for s in range(max(p, i), min(i + p, n - 1) + 1) if k[s] < k[s + 1]]
        span = max(spans, key=lambda s: k[s + 1] - k[s])
        assert np.allclose(c.blossom(k[i + 1: i + p + 1], span), c.points[i], atol=1e-9 * scale(c))


def test_blossom_of_the_example_of_section_6_1():
    # A cubic Bézier curve is a B-spline with knots 0,0,0,0,1,1,1,1; f(t,t,t) is the point, f(0,0,1) is P1.
    p = np.array([[0.0, 0], [1, 2], [3, -1], [4, 1]])
    c = BSplineCurve(3, [0, 0, 0, 0, 1, 1, 1, 1], p)
    assert np.allclose(c.blossom([0.3, 0.3, 0.3]), bn.evaluate(p, 0.3))
    assert np.allclose(c.blossom([0, 0, 1]), p[1])
    assert np.allclose(c.blossom([0, 1, 1]), p[2])


def test_knot_intervals_round_trip():
    k = clamped_knots(3, 8, [0.1, 0.4, 0.4, 0.8])
    d = knot_intervals(k)
    assert np.allclose(knots_from_intervals(d), k)
    c = BSplineCurve.from_knot_intervals(3, d, np.random.default_rng(0).random((8, 2)))
    assert np.allclose(c.knots, k)


def test_periodic_curve_is_closed_and_smooth():
    pts = np.array([[1.0, 0], [0, 1], [-1, 0], [0, -1], [0.5, -0.5]])
    c = BSplineCurve.periodic_from(3, pts, knots=[0, 0.1, 0.3, 0.6, 0.8, 1.0])
    a, b = c.domain
    assert (a, b) == (0.0, 1.0)
    for k in range(3):
        assert np.allclose(c.derivatives(a, 2)[k], c.derivatives(b, 2)[k])


@st.composite
def surfaces(draw):
    pu, pv = draw(st.integers(1, 4)), draw(st.integers(1, 4))
    nu, nv = draw(st.integers(pu + 1, pu + 4)), draw(st.integers(pv + 1, pv + 4))
    ku = draw(knot_vectors(pu, nu, clamped=draw(st.booleans())))
    kv = draw(knot_vectors(pv, nv, clamped=draw(st.booleans())))
    pts = draw(hnp.arrays(np.float64, (nu, nv, 3), elements=coords))
    w = draw(hnp.arrays(np.float64, (nu, nv), elements=st.floats(0.2, 5))) if draw(st.booleans()) else None
    return BSplineSurface(pu, pv, ku, kv, pts, w)


def surface_params(s, count=7, seed=0):
    (a, b), (c, d) = s.domain
    rng = np.random.default_rng(seed)
    return a + (b - a) * rng.random(count), c + (d - c) * rng.random(count)


@given(surfaces())
def test_surface_grid_equals_scattered(s):
    u, v = surface_params(s)
    grid = s.evaluate_grid(u, v)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    assert np.allclose(grid.reshape(-1, 3), s.evaluate(uu.ravel(), vv.ravel()),
                       atol=1e-10 * (1 + np.abs(s.points).max()))


@given(surfaces(), st.floats(0.1, 0.9), st.floats(0.1, 0.9))
def test_surface_knot_insertion_and_extraction(s, x, y):
    (a, b), (c, d) = s.domain
    u, v = surface_params(s)
    sc = 1 + np.abs(s.points).max()
    ui, vi = a + x * (b - a), c + y * (d - c)
    if np.sum(s.knots_u == ui) < s.degree_u and np.sum(s.knots_v == vi) < s.degree_v:
        t = s.insert_knot_u(ui).insert_knot_v(vi)
        assert np.allclose(t.evaluate(u, v), s.evaluate(u, v), atol=1e-10 * sc)
    for (u0, u1), (v0, v1), h in s.to_bezier():
        # A global parameter addresses a point inside a span of width w only to ~ulp/w of it: on the
        # 1e-13-wide spans this strategy makes, that is 1e-3 (and rounding may land in the next span), so
        # such patches cannot be compared through global parameters. Their neighbours still are.
        if min(u1 - u0, v1 - v0) < 1e-8 * max(b - a, d - c):
            continue
        from cagd_wb.core.bezier_surface import BezierSurface
        patch = BezierSurface(h[..., :-1] / h[..., -1:], h[..., -1] if s.is_rational else None)
        su, sv = np.array([0.2, 0.7]), np.array([0.5, 0.9])
        got = patch.evaluate(su, sv)
        ref = s.evaluate(u0 + su * (u1 - u0), v0 + sv * (v1 - v0))
        assert np.allclose(got, ref, atol=1e-10 * sc)


@given(surfaces())
def test_surface_derivatives(s):
    (a, b), (c, d) = s.domain
    u = a + (b - a) * np.array([0.31, 0.62])
    v = c + (d - c) * np.array([0.27, 0.58])
    keep = ((np.min(np.abs(u[:, None] - s.knots_u), axis=1) > 1e-3)
            & (np.min(np.abs(v[:, None] - s.knots_v), axis=1) > 1e-3))
    u, v = u[keep], v[keep]
    if u.size == 0:
        return
    D = s.derivatives(u, v, 1)
    hu, hv = 1e-7 * (b - a), 1e-7 * (d - c)
    fu = (s.evaluate(u + hu, v) - s.evaluate(u - hu, v)) / (2 * hu)
    fv = (s.evaluate(u, v + hv) - s.evaluate(u, v - hv)) / (2 * hv)
    tol = 1e-4 * (1 + np.abs(D).max())
    assert np.allclose(D[0, 0], s.evaluate(u, v))
    assert np.allclose(D[1, 0], fu, atol=tol) and np.allclose(D[0, 1], fv, atol=tol)


def test_bad_input_names_the_problem():
    pts = np.zeros((4, 2))
    with pytest.raises(KnotVectorError, match=r"decreases at index 5 \(0.4 < 0.5\)"):
        BSplineCurve(3, [0, 0, 0, 0, 0.5, 0.4, 1, 1], np.zeros((4, 2)) + np.arange(4)[:, None])
    with pytest.raises(KnotVectorError, match="has 7 knots"):
        BSplineCurve(3, [0, 0, 0, 0, 1, 1, 1], pts)
    with pytest.raises(DegreeError):
        BSplineCurve(0, [0, 1, 2, 3, 4], pts)
    with pytest.raises(GeometryError, match="weight 2"):
        BSplineCurve(3, [0, 0, 0, 0, 1, 1, 1, 1], pts, [1, 1, 0, 1])
    with pytest.raises(GeometryError, match="non-finite"):
        BSplineCurve(3, [0, 0, 0, 0, 1, 1, 1, 1], [[0, 0], [1, np.inf], [2, 0], [3, 0]])
    c = BSplineCurve(3, [0, 0, 0, 0, 1, 1, 1, 1], pts)
    with pytest.raises(DomainError, match="outside the domain"):
        c.evaluate([0.5, 1.2])
    with pytest.raises(KnotVectorError, match="multiplicity"):
        c.insert_knot(0.5, 4)
    with pytest.raises(GeometryError, match="shape"):
        BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], np.zeros((2, 2)))

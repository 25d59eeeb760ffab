"""Planar curve intersection (seed ch. 7, §9.5, ch. 17): four methods, tangencies, overlaps, B-splines, batch."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve, circular_arc
from cagd_wb.core.bspline import BSplineCurve, clamped_knots
from cagd_wb.core.intersect import (METHODS, bernstein_roots, implicit_matrix_forms, intersect, intersect_batch,
                                    intersect_line, intersections, overlaps, self_intersections)
from cagd_wb.errors import CagdError, ConvergenceError, DegreeError, GeometryError


def residual(c1, c2, prm):
    return np.abs(c1.evaluate(prm[:, 0]) - c2.evaluate(prm[:, 1])).max() if len(prm) else 0.0


def crossing_pair(rng, n, m=None):
    m = n if m is None else m
    x = np.linspace(0, 1, n + 1)
    y = np.linspace(-0.5, 0.5, m + 1)
    p = np.stack([x, rng.uniform(-0.5, 0.5, n + 1)], axis=1) + rng.normal(0, 0.05, (n + 1, 2))
    q = np.stack([rng.uniform(0, 1, m + 1), y], axis=1) + rng.normal(0, 0.05, (m + 1, 2))
    return BezierCurve(p), BezierCurve(q)


def test_reexported_roots():
    assert np.allclose(bernstein_roots([1.0, -1.0]), [0.5])


@pytest.mark.parametrize("method", METHODS)
def test_tangency_found_once(method):
    """y = (x - 1/2)^2 touches the x axis once, at x = 1/2 (order of contact 2, §7.3.1)."""
    parabola = BezierCurve([[0, 0.25], [0.5, -0.25], [1, 0.25]])
    axis = BezierCurve([[-0.2, 0.0], [1.3, 0.0]])
    res = intersections(parabola, axis, method=method)
    assert len(res) == 1 and res.tangent[0]
    s, t = res.params[0]
    assert abs(s - 0.5) <= 1e-7
    assert abs(axis.evaluate(t)[0] - 0.5) <= 1e-7


@pytest.mark.parametrize("method", METHODS)
def test_tangent_line_at_a_cubic_extremum_found_once(method):
    """A line touching a cubic at an interior maximum (a tilted, non-symmetric contact; the subdivision method's
    flat chords miss each other there by up to their flatness, and Newton only crawls onto a double root)."""
    cubic = BezierCurve([[0, 12], [25, -20], [50, 30], [75, -8.0]])
    u = bernstein_roots(np.diff(cubic.points[:, 1]))
    top = u[np.argmax(cubic.evaluate(u)[:, 1])]
    x0, y0 = cubic.evaluate(top)
    line = BezierCurve([[x0 - 15, y0], [x0 + 15, y0]])
    res = intersections(cubic, line, method=method)
    assert len(res) == 1 and res.tangent[0]
    assert abs(res.params[0, 0] - top) <= 1e-7
    assert abs(res.params[0, 1] - 0.5) <= 1e-7 * 30


@pytest.mark.parametrize("method", METHODS)
def test_three_crossings_all_methods(method):
    c1 = BezierCurve([[0, 0], [1, 2], [2, -2], [3, 0.0]])
    c2 = BezierCurve([[0, 1], [1, -2], [2, 2], [3, -1.0]])
    prm = intersect(c1, c2, method=method)
    # x(t) = 3t for both, so s = t and y1 - y2 has the Bernstein coefficients (-1, 4, -4, 1).
    expect = bernstein_roots([-1.0, 4.0, -4.0, 1.0])
    assert prm.shape == (3, 2)
    assert np.allclose(prm[:, 0], expect, atol=1e-12) and np.allclose(prm[:, 1], expect, atol=1e-12)
    assert residual(c1, c2, prm) <= 1e-14


def rational_from_power(x, y, w):
    """Homogeneous Bernstein control points from power coefficients (lowest first) of X, Y, W."""
    hx, hy, hw = (bn.power_to_bernstein(np.array(c, float)) for c in (x, y, w))
    return np.stack([hx, hy, hw], axis=1)


def test_seed_example_17_8_implicit_equation():
    """§17.5 Example 2: the implicit equation of the rational cubic, up to a constant factor."""
    h = rational_from_power([4, 18, -18, 2], [1, 33, -69, 39], [1, 3, -3, 0])
    forms = implicit_matrix_forms(h)

    def f(x, y):
        return (-156195 * x ** 3 + 60426 * x ** 2 * y - 7056 * x * y ** 2 + 224 * y ** 3 + 2188998 * x ** 2
                - 562500 * x * y + 33168 * y ** 2 - 10175796 * x + 1322088 * y + 15631624)
    rng = np.random.default_rng(3)
    pts = rng.uniform(3, 7, (6, 2))
    ours = np.array([np.linalg.det(forms @ np.array([x, y, 1.0])) for x, y in pts])
    ratio = ours / np.array([f(x, y) for x, y in pts])
    assert np.allclose(ratio, ratio[0], rtol=1e-8)
    # Points of the curve satisfy it.
    on = bn.project(bn.de_casteljau(h, np.linspace(0, 1, 7)))
    assert max(abs(np.linalg.det(forms @ np.array([x, y, 1.0]))) for x, y in on) <= 1e-9 * abs(ratio[0]) * 1e7


def test_seed_example_17_8_table_points():
    """§17.8's table: points 1, 2 (t1 = .0621, .1098) of curve 1; the line through them meets it there (§9.5)."""
    h1 = rational_from_power([4, 18, -18, 2], [1, 33, -69, 39], [1, 3, -3, 0])
    c1 = BezierCurve(h1[:, :2] / h1[:, 2:], h1[:, 2])
    p1, p2 = np.array([4.2982, 2.3787]), np.array([4.4556, 2.9718])
    assert np.allclose(c1.evaluate([0.0621, 0.1098]), [p1, p2], atol=2e-3)
    t = intersect_line(c1, (p1, p2))
    # The table has four decimals, so the line through its points is off by about 1e-4.
    assert np.min(np.abs(t - 0.0621)) <= 5e-4 and np.min(np.abs(t - 0.1098)) <= 5e-4
    seg = BezierCurve([p1 - 0.1 * (p2 - p1), p2 + 0.1 * (p2 - p1)])
    for m in METHODS:
        prm = intersect(c1, seg, method=m)
        assert np.allclose(prm[:, 0], t[(t > 0.05) & (t < 0.12)], atol=1e-10), m


def test_rational_circles():
    """Two unit circles (rational quadratic arcs, §2.12) centred 1 apart meet at x = 1/2, y = +-sqrt(3)/2."""
    a = circular_arc([0, 0], 1.0, -1.2, 1.2)
    b = circular_arc([1, 0], 1.0, math.pi - 1.2, math.pi + 1.2)
    res = intersections(a, b)
    assert len(res) == 2
    assert np.allclose(np.sort(res.points[:, 1]), [-math.sqrt(3) / 2, math.sqrt(3) / 2], atol=1e-13)
    assert np.allclose(res.points[:, 0], 0.5, atol=1e-13)
    for m in METHODS:
        assert np.allclose(intersect(a, b, method=m), res.params, atol=1e-10)


@given(st.integers(0, 2 ** 32 - 1), st.sampled_from([1, 2, 3, 4, 5]))
def test_methods_agree_on_random_pairs(seed, n):
    rng = np.random.default_rng(seed)
    c1, c2 = crossing_pair(rng, n, int(rng.integers(1, 6)))
    ref = intersect(c1, c2)
    assert residual(c1, c2, ref) <= 1e-12
    assert np.all(np.diff(ref[:, 0]) >= 0)
    for m in ("subdivision", "interval", "implicit"):
        other = intersect(c1, c2, method=m)
        assert other.shape == ref.shape, m
        assert np.allclose(other, ref, atol=1e-9), m


def test_batch_matches_single_pairs():
    rng = np.random.default_rng(7)
    pairs = [crossing_pair(rng, 3) for _ in range(40)]
    P = np.array([p.points for p, _ in pairs])
    Q = np.array([q.points for _, q in pairs])
    pid, prm = intersect_batch(P, Q)
    for k, (p, q) in enumerate(pairs):
        mine = prm[pid == k]
        ref = intersect(p, q)
        assert mine.shape == ref.shape and np.allclose(mine, ref, atol=1e-12)
    # A tangent pair in the batch takes the careful path and is still reported once.
    P2 = np.concatenate([P, [bn.elevate(np.array([[0, 0.25], [0.5, -0.25], [1, 0.25]]))]])
    Q2 = np.concatenate([Q, [[[-0.5, 0.0], [0.2, 0.0], [0.8, 0.0], [1.5, 0.0]]]])
    par = BezierCurve(P2[-1])
    pid2, prm2 = intersect_batch(P2, Q2)
    last = prm2[pid2 == len(P)]
    assert last.shape[0] == 1 and abs(par.evaluate(last[0, 0])[1]) <= 1e-12


@settings(deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.sampled_from([(2, 2), (3, 3), (4, 4), (3, 5), (5, 2), (7, 7)]))
def test_polynomial_batch_engine_matches_the_scalar_path(seed, degrees):
    """The batch's polynomial engine (tight fat lines, Newton inside one-crossing sub-pairs, equal and unequal
    degrees) finds the points of the scalar clip path: same count per pair, same parameters."""
    rng = np.random.default_rng(seed)
    n, m = degrees
    pairs = [crossing_pair(rng, n, m) for _ in range(12)]
    # Several crossings per pair too: a wavy curve against a flat one.
    x = np.linspace(0, 1, n + 1)
    wavy = BezierCurve(np.stack([x, np.where(np.arange(n + 1) % 2, 0.6, -0.6)], axis=1))
    flat = BezierCurve(np.stack([np.linspace(-0.1, 1.1, m + 1), rng.uniform(-0.05, 0.05, m + 1)], axis=1))
    pairs.append((wavy, flat))
    P = np.array([p.points for p, _ in pairs])
    Q = np.array([q.points for _, q in pairs])
    pid, prm = intersect_batch(P, Q)
    assert np.all(np.diff(pid) >= 0)
    for k, (p, q) in enumerate(pairs):
        mine = prm[pid == k]
        ref = intersect(p, q)
        assert mine.shape == ref.shape, (k, mine, ref)
        assert np.abs(mine - ref).max(initial=0.0) <= 1e-11
        assert residual(p, q, mine) <= 1e-13


def test_polynomial_batch_closed_piece_and_ends():
    """A closed loop (chord of length 0: the fat line takes another direction) and pairs meeting at their ends."""
    loop = np.array([[0, 0], [1, 1.5], [-1, 1.5], [0, 0.0]])
    line = np.array([[-1, 1.0], [-0.3, 1.0], [0.3, 1.0], [1, 1.0]])
    a = np.array([[0, 0], [1, 1], [2, 1], [3, 0.0]])
    b = np.array([[3, 0], [4, 1], [5, -1], [6, 0.0]])
    pid, prm = intersect_batch(np.array([loop, a]), np.array([line, b]))
    for k, (p, q) in enumerate(((loop, line), (a, b))):
        ref = intersect(BezierCurve(p), BezierCurve(q))
        mine = prm[pid == k]
        assert mine.shape == ref.shape and np.allclose(mine, ref, atol=1e-12)
    assert prm[pid == 0].shape[0] == 2
    assert np.allclose(prm[pid == 1], [[1.0, 0.0]])


def test_bspline_parameters_mapped_back_and_knots_deduplicated():
    knots = clamped_knots(3, 7, [3.0, 4.0, 5.0], domain=(2.0, 6.0))
    pts = np.array([[0, 0], [1, 1], [2, -1], [3, 1], [4, -1], [5, 1], [6, 0.0]])
    bs = BSplineCurve(3, knots, pts)
    line = BezierCurve([[-1, 0.0], [7, 0.0]])
    prm = intersect(bs, line)
    ys = bs.evaluate(prm[:, 0])[:, 1]
    assert np.abs(ys).max() <= 1e-13
    assert np.all((prm[:, 0] >= 2) & (prm[:, 0] <= 6))
    ref = intersect_line(bs, (0.0, 1.0, 0.0))
    assert np.allclose(prm[:, 0], ref, atol=1e-12)
    assert np.all(np.diff(prm[:, 0]) > 1e-9)
    # A crossing exactly at a knot is found once although two Bézier pieces share it.
    at_knot = bs.evaluate(4.0)
    probe = BezierCurve([at_knot + [-0.3, -1.0], at_knot + [0.3, 1.0]])
    hit = intersect(bs, probe)
    assert hit.shape == (1, 2) and abs(hit[0, 0] - 4.0) <= 1e-10


def test_overlap_ranges():
    a = BezierCurve([[0, 0], [1, 2], [2, -2], [3, 0.0]])
    _, right = a.subdivide(0.4)
    ov = overlaps(a, right)
    assert len(ov) == 1 and np.allclose(np.ravel(ov), [0.4, 1.0, 0.4, 1.0], atol=1e-9)
    # The ends of a coincident range belong to the overlap, not to the isolated points (issue 15).
    res = intersections(a, right)
    assert res.params.shape == (0, 2) and len(res.overlaps) == 1
    # Reversed and partly shared: a[0.2, 0.7] reversed against a[0.5, 1]; shared piece s in [0.5, 0.7].
    mid = a.segment(0.2, 0.7).reverse()
    ov = overlaps(a, mid)
    assert len(ov) == 1
    (s0, s1), (t0, t1) = ov[0]
    assert abs(s0 - 0.2) < 1e-9 and abs(s1 - 0.7) < 1e-9 and t0 > t1
    # The same curve twice is one overlap, not a list of points.
    same = intersections(a, a)
    assert same.params.shape == (0, 2) and np.allclose(np.ravel(same.overlaps), [0, 1, 0, 1], atol=1e-9)


def test_line_intersection_seed_9_5():
    arc = circular_arc([0, 0], 2.0, 0.1, 2.0)
    t, m = intersect_line(arc, ((0, 1.0), (1, 1.0)), multiplicities=True)
    pts = arc.evaluate(t)
    assert len(t) == 1 and np.allclose(pts[:, 1], 1.0, atol=1e-14)
    assert np.allclose(np.hypot(*pts.T), 2.0, atol=1e-14)
    with pytest.raises(GeometryError, match="lies on the line"):
        intersect_line(BezierCurve([[0, 0], [1, 0.0]]), (0, 1, 0))


def test_self_intersection_of_a_loop():
    loop = BezierCurve([[0, 0], [3, 3], [-1, 3], [2, 0.0]])
    si = self_intersections(loop)
    assert si.shape == (1, 2) and si[0, 0] < si[0, 1]
    p, q = loop.evaluate(si[0])
    assert np.hypot(*(p - q)) <= 1e-12
    assert self_intersections(BezierCurve([[0, 0], [1, 1], [2, 0.0]])).shape == (0, 2)


def test_bad_input():
    good = BezierCurve([[0, 0], [1, 1.0]])
    with pytest.raises(GeometryError, match="degenerate"):
        intersect(BezierCurve([[1, 1], [1, 1], [1, 1.0]]), good)
    with pytest.raises(DegreeError):
        intersect([[0.0, 0.0]], good)
    with pytest.raises(GeometryError, match="non-finite"):
        intersect([[0.0, np.nan], [1, 1]], good)
    with pytest.raises(GeometryError, match="unknown intersection method"):
        intersect(good, good, method="magic")
    with pytest.raises(DegreeError, match="degree 5"):
        intersect(BezierCurve(np.random.default_rng(1).random((7, 2))), good, method="implicit")
    wavy1 = BezierCurve(np.column_stack([np.linspace(0, 1, 11), [0, 1, -1] * 3 + [0, 1]]))
    wavy2 = BezierCurve(np.column_stack([np.linspace(0, 1, 11), [0.05, 0.9, -0.9] * 3 + [0.05, 0.9]]))
    with pytest.raises(ConvergenceError, match="work bound"):
        intersect(wavy1, wavy2, max_tasks=1)
    assert issubclass(ConvergenceError, CagdError)


def test_monotone_splitting_gives_the_same_answers():
    """The opt-in monotone split (§7.6) of the batch engine finds the same hits as plain clipping."""
    rng = np.random.default_rng(21)
    for n in (3, 6, 10):
        pairs = [crossing_pair(rng, n) for _ in range(60)]
        P = np.array([a.points for a, _ in pairs])
        Q = np.array([b.points for _, b in pairs])
        a_pid, a_prm = intersect_batch(P, Q, monotone=False)
        b_pid, b_prm = intersect_batch(P, Q, monotone=True)
        assert np.array_equal(a_pid, b_pid)
        # Both polish every hit with Newton on the same whole curves: equal to a few rounding units.
        assert np.abs(a_prm - b_prm).max(initial=0.0) <= 1e-13

"""Offset curves (seed ch. 8): exact offset (8.2), (8.3), cusps, certified approximation, trimming, joins."""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.offset import OffsetCurve, chain_crossings, distance_to_curve, offset_wire, subcurve
from cagd_wb.errors import CagdError, DegreeError, GeometryError, ToleranceError
from strategies import examples

BENCH = np.array([[0, 0], [1, 2], [3, -1], [4, 1.0]])
coords = st.floats(-5, 5, allow_nan=False, allow_infinity=False)


def cubics():
    return hnp.arrays(np.float64, (4, 2), elements=coords)


def _usable(pts, weights=None):
    """A random polygon whose hodograph stays well away from zero (the offset normal exists)."""
    c = BezierCurve(pts, weights)
    t = np.linspace(0, 1, 401)
    sp = np.linalg.norm(c.derivative(t), axis=1)
    size = np.ptp(pts, axis=0).max()
    return size > 0.5 and sp.min() > 0.05 * sp.max() and sp.max() > 1e-3


def _rho_min(curve):
    t = np.linspace(*((0, 1) if isinstance(curve, BezierCurve) else curve.domain), 2001)
    return 1.0 / max(np.abs(curve.curvature(t)).max(), 0.1)


# --- exact offset (8.2) ------------------------------------------------------------------------------
@given(cubics(), st.floats(-2, 2).filter(lambda d: abs(d) > 1e-3),
       hnp.arrays(np.float64, (7,), elements=st.floats(0, 1)))
def test_exact_offset_distance_normal_and_side(pts, d, t):
    assume(_usable(pts))
    base = BezierCurve(pts)
    oc = OffsetCurve(base, d)
    o, p, dp = oc.evaluate(t), base.evaluate(t), base.derivative(t)
    v = o - p
    assert np.allclose(np.linalg.norm(v, axis=1), abs(d), rtol=0, atol=1e-12 * max(1, abs(d)))
    assert np.all(np.abs(np.sum(v * dp, axis=1)) <= 1e-11 * np.linalg.norm(dp, axis=1) * abs(d))
    # Positive distance on the right of the direction of travel: cross(P', O - P) < 0.
    cross = dp[:, 0] * v[:, 1] - dp[:, 1] * v[:, 0]
    assert np.all(np.sign(cross) == -np.sign(d))


@given(cubics(), st.floats(-1, 1).filter(lambda d: abs(d) > 1e-3), st.floats(0.05, 0.95))
def test_offset_derivatives_match_differences(pts, d, t):
    assume(_usable(pts))
    oc = OffsetCurve(BezierCurve(pts), d)
    h = 1e-5
    o = oc.derivatives(np.array([t - h, t, t + h]), 2)
    fd1 = (o[0, 2] - o[0, 0]) / (2 * h)
    fd2 = (o[1, 2] - o[1, 0]) / (2 * h)
    scale1 = 1 + np.abs(o[1]).max()
    scale2 = 1 + np.abs(o[2]).max()
    assert np.allclose(fd1, o[1, 1], rtol=0, atol=1e-5 * scale1 * (1 + scale2))
    assert np.allclose(fd2, o[2, 1], rtol=0, atol=1e-4 * scale2 * (1 + np.abs(o[2]).max()))


@given(cubics(), st.floats(0.1, 0.9), hnp.arrays(np.float64, (9,), elements=st.floats(0, 1)))
def test_inverse_offset_8_3(pts, frac, t):
    """(8.3): offsetting the offset by -d gives the base back, for |d| below the radius of curvature."""
    assume(_usable(pts))
    base = BezierCurve(pts)
    d = frac * _rho_min(base) * (1 if frac < 0.5 else -1)
    oc = OffsetCurve(base, d)
    o, o1 = oc.derivatives(t, 1)
    back = o - d * np.stack([o1[:, 1], -o1[:, 0]], axis=1) / np.linalg.norm(o1, axis=1)[:, None]
    assert np.allclose(back, base.evaluate(t), rtol=0, atol=1e-11 * (1 + np.abs(pts).max()))


def test_rational_and_bspline_and_3d_bases():
    w = np.array([1.0, 2.0, 0.5, 1.5])
    rat = BezierCurve(BENCH, w)
    t = np.linspace(0, 1, 50)
    o = OffsetCurve(rat, 0.3).evaluate(t)
    assert np.allclose(np.linalg.norm(o - rat.evaluate(t), axis=1), 0.3, atol=1e-13)
    bs = BSplineCurve(3, [0, 0, 0, 0, .4, .7, 1, 1, 1, 1], [[0, 0], [1, 2], [2, -1], [3, 1], [4, 0], [5, 2]])
    ob = OffsetCurve(bs, -0.25)
    assert np.allclose(np.linalg.norm(ob.evaluate(t) - bs.evaluate(t), axis=1), 0.25, atol=1e-13)
    b3 = BezierCurve(np.hstack([BENCH, np.full((4, 1), 2.5)]))
    o3 = OffsetCurve(b3, 0.2).evaluate(t)
    assert o3.shape == (50, 3) and np.all(o3[:, 2] == 2.5)
    assert np.allclose(o3[:, :2], OffsetCurve(BezierCurve(BENCH), 0.2).evaluate(t), atol=1e-15)


# --- cusps -------------------------------------------------------------------------------------------
def _bisect(f, a, b):
    fa = f(a)
    for _ in range(200):
        m = 0.5 * (a + b)
        if m in (a, b):
            break
        fm = f(m)
        if np.sign(fm) == np.sign(fa):
            a, fa = m, fm
        else:
            b = m
    return 0.5 * (a + b)


def test_parabola_cusps_closed_form():
    """y = x^2 has radius of curvature (1 + 4x^2)^(3/2)/2; an inner offset at |d| has cusps where it equals |d|."""
    par = BezierCurve([[-1, 1], [0, -1], [1, 1]])  # x = 2t - 1, y = x^2: the inside is on the left (d < 0)
    for d in (-0.6, -1.0, -2.0):
        x = math.sqrt(((2 * abs(d)) ** (2 / 3) - 1) / 4)
        expect = sorted([(1 - x) / 2, (1 + x) / 2])
        got = OffsetCurve(par, d).cusps()
        assert got.shape == (2,) and np.all(np.abs(got - expect) <= 1e-12)
        assert OffsetCurve(par, -d).cusps().size == 0  # the outer side never has cusps
    assert OffsetCurve(par, -0.4).cusps().size == 0  # |d| below the smallest radius 0.5


@examples(30)
@given(cubics(), st.floats(1.05, 3.0), st.booleans())
def test_cusps_are_roots_of_speed(pts, factor, rational):
    assume(_usable(pts))
    w = np.array([1.0, 1.7, 0.6, 1.2]) if rational else None
    base = BezierCurve(pts, w)
    t = np.linspace(0, 1, 4001)
    k = base.curvature(t)
    i = int(np.argmax(np.abs(k)))
    assume(abs(k[i]) > 0.05)
    d = -factor / k[i]  # the side of strongest curvature, beyond its radius
    oc = OffsetCurve(base, d)
    s = 1 + d * k
    changes = np.flatnonzero(np.sign(s[:-1]) != np.sign(s[1:]))
    cusps = oc.cusps()
    # One cusp per sign change of 1 + d kappa; none when the whole curve lies beyond the radius
    # (e.g. the symmetric cubic (-1,1),(0,0),(2,0),(3,1) at twice its smallest radius).
    assert cusps.size == changes.size
    for c, j in zip(cusps, changes):
        ref = _bisect(oc.speed_factor, t[j], t[j + 1])
        assert abs(c - ref) <= 1e-12
    assert np.all(np.abs(oc.speed_factor(cusps)) <= 1e-9)


def test_cusps_on_bspline_and_gouging():
    bs = BSplineCurve(3, [0, 0, 0, 0, .3, .6, 1, 1, 1, 1], [[0, 0], [1, 2], [2, -1], [3, 1], [4, 0], [5, 2]])
    oc = OffsetCurve(bs, -0.3)
    c = oc.cusps()
    assert c.size == 2 and np.all(np.abs(oc.speed_factor(c)) <= 1e-9)
    g = oc.gouging()
    assert len(g) == 1 and abs(g[0][0] - c[0]) < 1e-15 and abs(g[0][1] - c[1]) < 1e-15 and g[0][2] < 0.3
    assert oc.speed_factor(0.5 * (c[0] + c[1])) < 0


def test_inflections():
    oc = OffsetCurve(BezierCurve(BENCH), 0.2)
    infl = oc.inflections()
    assert infl.size == 1 and abs(infl[0] - 0.5) < 1e-12  # the polygon is symmetric about its centre
    assert abs(BezierCurve(BENCH).curvature(infl[0])) < 1e-12


# --- certified approximation -------------------------------------------------------------------------
def _measured(oc, spline, n=20001):
    a, b = oc.domain
    t = np.linspace(a, b, n)
    return float(np.linalg.norm(spline.evaluate(t) - oc.evaluate(t), axis=1).max())


@pytest.mark.parametrize("tol", [1e-2, 1e-4, 1e-6])
@pytest.mark.parametrize("d", [0.2, 1.0])
def test_approximation_certified_on_bench_cubic(tol, d):
    oc = OffsetCurve(BezierCurve(BENCH), d)
    spline, bound = oc.approximate(tol)
    assert spline.degree == 3 and spline.domain == (0.0, 1.0)
    meas = _measured(oc, spline)
    assert meas <= bound <= tol
    # Cusps are interpolated exactly (C0 knots of full multiplicity there).
    for c in oc.cusps():
        assert np.sum(spline.knots == c) == 3
        assert np.linalg.norm(spline.evaluate(c) - oc.evaluate(c)) <= 1e-12


# Replaying the shrink of a stored failure (subnormal control points) overruns the buffer and is filtered.
@examples(15, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                            HealthCheck.filter_too_much])
@given(cubics(), st.floats(-1.5, 1.5).filter(lambda d: abs(d) > 0.01), st.sampled_from([2, 3, 4]),
       st.sampled_from([1e-3, 1e-5]))
def test_approximation_bound_random(pts, d, degree, tol):
    assume(_usable(pts))
    oc = OffsetCurve(BezierCurve(pts), d)
    spline, bound = oc.approximate(tol, degree=degree)
    assert spline.degree == degree
    assert _measured(oc, spline, 4001) <= bound <= tol


def test_approximation_rational_and_bspline():
    rat = OffsetCurve(BezierCurve(BENCH, [1.0, 2.0, 0.5, 1.5]), 0.3)
    s, b = rat.approximate(1e-5)
    assert _measured(rat, s) <= b <= 1e-5
    bs = BSplineCurve(3, [0, 0, 0, 0, .3, .6, 1, 1, 1, 1], [[0, 0], [1, 2], [2, -1], [3, 1], [4, 0], [5, 2]])
    ob = OffsetCurve(bs, -0.3)
    s, b = ob.approximate(1e-5)
    assert _measured(ob, s) <= b <= 1e-5
    # Base knots (C2) give offset knots of multiplicity 2 (the offset is C1 there).
    for k in (0.3, 0.6):
        assert np.sum(s.knots == k) == 2


def test_certify_detects_a_wrong_spline():
    oc = OffsetCurve(BezierCurve(BENCH), 0.2)
    spline, _ = oc.approximate(1e-4)
    shifted = BSplineCurve(spline.degree, spline.knots, spline.points + [0.0, 3e-4])
    bound = oc.certify(shifted)
    assert bound >= _measured(oc, shifted) >= 2e-4


# --- bad input ---------------------------------------------------------------------------------------
def test_bad_input():
    base = BezierCurve(BENCH)
    zero = OffsetCurve(base, 0.0)
    t = np.linspace(0, 1, 9)
    assert np.array_equal(zero.evaluate(t), base.evaluate(t))
    s, b = zero.approximate(1e-6)
    assert b == 0.0 and np.array_equal(s.points, BENCH)
    with pytest.raises(GeometryError, match="not planar"):
        OffsetCurve(BezierCurve([[0, 0, 0], [1, 1, 0], [2, 0, 1]]), 0.1)
    with pytest.raises(GeometryError, match="zero length at t = 0"):
        OffsetCurve(BezierCurve([[0, 0], [0, 0], [1, 1], [2, 0]]), 0.1)
    with pytest.raises(GeometryError, match="zero length at t = 0.5"):
        OffsetCurve(BezierCurve([[0, 0], [2, 2], [0, 2], [2, 0]]), 0.1)  # a cubic with a cusp
    for tol in (0, -1e-3, float("nan"), "x"):
        with pytest.raises(ToleranceError):
            OffsetCurve(base, 0.1).approximate(tol)
    with pytest.raises(DegreeError, match="degree"):
        OffsetCurve(base, 0.1).approximate(1e-3, degree=1)
    corner = BSplineCurve(2, [0, 0, 0, .5, .5, 1, 1, 1], [[0, 0], [1, 0], [2, 0], [2, 1], [2, 2]])
    with pytest.raises(GeometryError, match="corner at t = 0.5"):
        OffsetCurve(corner, 0.1)
    with pytest.raises(CagdError):
        OffsetCurve("not a curve", 1.0)


# --- trimming ----------------------------------------------------------------------------------------
def _check_trimmed(pieces, bases, d, tol):
    for pc in pieces:
        t = np.linspace(*pc.domain, 101)
        pts = pc.evaluate(t)
        dist = np.array([min(distance_to_curve(b, p) for b in bases) for p in pts[::5]])
        assert np.all(dist >= abs(d) - tol) and np.all(dist <= abs(d) + tol)


def test_trimmed_removes_swallowtail_loop():
    base = BezierCurve(BENCH)
    d, tol = 1.0, 1e-4
    oc = OffsetCurve(base, d)
    pieces, bound = oc.trimmed(tol)
    assert bound <= 0.5 * tol   # the proven bound of the approximation the pieces are cut from
    assert len(pieces) == 2
    _check_trimmed(pieces, [base], d, tol)
    # The two pieces meet at the loop's crossing point.
    end = pieces[0].evaluate(pieces[0].domain[1])
    start = pieces[1].evaluate(pieces[1].domain[0])
    assert np.linalg.norm(end - start) <= tol
    c = oc.cusps()
    assert pieces[0].domain[1] < c[0] < c[1] < pieces[1].domain[0]


def test_trimmed_closed_curve_inward_with_cusps():
    # A closed periodic cubic B-spline (a rounded, dented shape), traversed counter-clockwise.
    ang = np.linspace(0, 2 * np.pi, 9)[:-1]
    r = np.array([3, 1.0, 3, 3, 3, 1.0, 3, 3])
    poly = np.stack([r * np.cos(ang), r * np.sin(ang)], axis=1)
    base = BSplineCurve.periodic_from(3, poly)
    d = -1.0  # inward (left of travel), beyond the smallest radius of curvature (0.72)
    oc = OffsetCurve(base, d)
    assert oc.cusps().size >= 2
    pieces, _ = oc.trimmed(1e-3)
    _check_trimmed(pieces, [base], d, 1e-3)
    # The kept pieces close up into loops: every end meets some start.
    ends = [p.evaluate(p.domain[1]) for p in pieces]
    starts = [p.evaluate(p.domain[0]) for p in pieces]
    for e in ends:
        assert min(np.linalg.norm(e - s) for s in starts) <= 1e-3


def test_subcurve_and_self_intersections():
    spline, _ = OffsetCurve(BezierCurve(BENCH), 1.0).approximate(1e-5)
    part = subcurve(spline, 0.2, 0.7)
    t = np.linspace(0.2, 0.7, 33)
    assert np.allclose(part.evaluate(t), spline.evaluate(t), atol=1e-12)
    cusps = OffsetCurve(BezierCurve(BENCH), 1.0).cusps()
    cross = chain_crossings([spline])
    # One crossing closes the swallowtail; any other is the approximant grazing itself at a cusp.
    far = [c for c in cross if min(abs(c[1] - cusps).min(), abs(c[3] - cusps).min()) > 1e-3]
    assert len(far) == 1
    for _, t1, _, t2 in cross:
        assert np.linalg.norm(spline.evaluate(t1) - spline.evaluate(t2)) <= 1e-9


# --- wires with joins --------------------------------------------------------------------------------
def _square(size=2.0):
    c = [[0, 0], [size, 0], [size, size], [0, size], [0, 0]]
    return [BezierCurve([c[i], c[i + 1]]) for i in range(4)]


def _length(curves):
    total = 0.0
    for c in curves:
        t = np.linspace(*c.domain, 4001)
        total += np.sum(np.linalg.norm(np.diff(c.evaluate(t), axis=0), axis=1))
    return total


def test_wire_joins_on_a_square():
    sq = _square()
    d = 0.3  # counter-clockwise square: right of travel is outside
    arc = offset_wire(sq, d, 1e-6, join="arc")
    assert len(arc) == 8
    assert abs(_length(arc) - (8 + 2 * math.pi * d)) < 1e-5
    miter = offset_wire(sq, d, 1e-6, join="miter")
    assert abs(_length(miter) - 4 * (2 + 2 * d)) < 1e-9
    ext = offset_wire(sq, d, 1e-6, join="extension")
    assert abs(_length(ext) - (8 + 8 * d)) < 1e-9  # at right angles the clipped miter is the miter
    inner = offset_wire(sq, -d, 1e-6, join="arc")  # overlaps at the corners: trimmed, no joins
    assert len(inner) == 4 and abs(_length(inner) - 4 * (2 - 2 * d)) < 1e-9
    with pytest.raises(GeometryError, match="join"):
        offset_wire(sq, d, 1e-6, join="round")
    with pytest.raises(GeometryError, match="does not start"):
        offset_wire([sq[0], sq[2]], d, 1e-6)


def test_derivatives_of_an_offset_in_a_plane_z_const():
    # A 3-D base in the plane z = 2: the offset stays there, and its derivatives have no z component.
    base3 = BezierCurve([[0, 0, 2], [1, 2, 2], [3, -1, 2], [4, 1, 2]])
    base2 = BezierCurve([[0, 0], [1, 2], [3, -1], [4, 1]])
    t = np.linspace(0.1, 0.9, 7)
    d3 = OffsetCurve(base3, 0.2).derivatives(t, 2)
    d2 = OffsetCurve(base2, 0.2).derivatives(t, 2)
    assert np.allclose(d3[..., :2], d2)
    assert np.all(d3[0, :, 2] == 2.0) and np.all(d3[1:, :, 2] == 0.0)


# --- batched helpers of the fit and the trimming -------------------------------------------------------
def _walk_bspline(poles=40, seed=3):
    rng = np.random.default_rng(seed)
    pts = np.c_[np.linspace(0.0, 20.0, poles), np.cumsum(rng.normal(0.0, 1.0, poles))]
    return BSplineCurve(3, np.concatenate([[0] * 4, np.arange(1, poles - 3), [poles - 3] * 4]).astype(float), pts)


def test_stacked_knots_equal_each_runs_own():
    from cagd_wb.core.offset import fit
    oc = OffsetCurve(_walk_bspline(), 1.5)
    a, b = oc.domain
    bounds = [a] + [t for t in oc.cusps() if a < t < b] + [b]
    runs = fit._make_runs(oc, bounds, sorted(fit._base_breaks(oc, 3)), 3)
    assert len(runs) > 2
    ns = [1 + (7 * i) % 23 for i in range(len(runs))]
    stacked = fit._stacked_knots(runs, ns)
    for r, n, k in zip(runs, ns, stacked):
        alone = fit._stacked_knots([r], [n])[0]
        assert np.array_equal(k, alone)        # the same formula on the same numbers: bit for bit
        interior, spans = r.knots(n)
        assert np.array_equal(k[4:-4], interior) and np.all(np.diff(k) >= 0)
        assert k[0] == r.lo and k[-1] == r.hi and spans >= 1


def test_distances_below_decide_as_the_exact_distances():
    from cagd_wb.core.offset import distances_to_curve
    base = _walk_bspline()
    rng = np.random.default_rng(5)
    pts = np.c_[rng.uniform(-2, 22, 300), rng.uniform(-6, 6, 300)]
    exact = distances_to_curve(base, pts)
    for below in (0.5, 1.5, 3.0):
        fast = distances_to_curve(base, pts, below=below)
        assert np.array_equal(fast >= below, exact >= below)
        near = exact < below
        assert np.all(fast[near] >= exact[near])    # under `below`: an upper bound (a point of the curve)
        assert np.all(fast[~near] >= exact[~near])  # at or above: never below the true distance

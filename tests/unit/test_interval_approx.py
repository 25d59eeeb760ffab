"""approximate(): certified interval splines (§12.4) around Bézier, rational, B-spline, arc and duck-typed curves."""
import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from cagd_wb.core.bezier import BezierCurve, circular_arc
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.interval import Interval, approximate
from cagd_wb.core.interval_approx import Arc, CallableCurve, IntervalSpline, certifiable_tol
from cagd_wb.errors import CertificationError, DegreeError, GeometryError, ToleranceError
from strategies import examples


def _samples(band, count, rng):
    a, b = band.domain
    return np.concatenate([np.linspace(a, b, count), rng.uniform(a, b, count), band.nodes])


def _check(curve, tol, rng, count=3000, **kw):
    band = approximate(curve, tol, **kw)
    assert isinstance(band, IntervalSpline)
    t = _samples(band, count, rng)
    p = curve.evaluate(t)
    inside = band.encloses(p, t)
    assert inside.all(), f"{(~inside).sum()} escapes, worst at t = {t[~inside][:3]}"
    lo, hi = band.evaluate(t)
    assert np.linalg.norm(hi - lo, axis=1).max() <= band.max_width() <= tol
    # Pieces cover the domain in order, each an IntervalBezier on [0, 1] of the requested degree.
    pcs = band.pieces
    assert pcs[0][0] == band.domain[0] and pcs[-1][1] == band.domain[1]
    for (a0, b0, ib), (a1, _, _) in zip(pcs, pcs[1:]):
        assert b0 == a1 and a0 < b0 and ib.degree == kw.get("degree", 4)
    return band


def adversarial_curves(rng):
    """Degree 15, near-degenerate hodographs, strongly rational: the curves the goals name."""
    yield "degree 15", BezierCurve(rng.normal(size=(16, 3)))
    cusp = np.array([[0, 0], [1, 1], [1 + 1e-9, 1 - 1e-9], [0, 0.0 + 1e-3]])
    yield "near cusp", BezierCurve(cusp)                   # P1 ~ P2 crossing: hodograph nearly vanishes
    yield "stalled", BezierCurve([[0, 0], [0, 0], [0, 0], [1, 1.0]])   # zero hodograph at t = 0 (double)
    yield "strongly rational", BezierCurve(rng.normal(size=(5, 2)), [1.0, 200.0, 0.05, 300.0, 1.0])
    yield "rational deg 9", BezierCurve(rng.normal(size=(10, 3)), rng.uniform(0.02, 50, 10))
    kn = np.concatenate([[0] * 6, [0.2, 0.2, 0.5, 0.7, 0.7, 0.7], [1] * 6])
    yield "B-spline deg 5", BSplineCurve(5, kn, rng.normal(size=(12, 2)), rng.uniform(0.1, 10, 12))


@pytest.mark.parametrize("tol", [1e-2, 1e-5])
def test_adversarial_zero_escapes(tol):
    rng = np.random.default_rng(3)
    for name, c in adversarial_curves(rng):
        _check(c, tol, rng, count=2000)


@given(st.integers(1, 9), st.sampled_from([2, 3]), st.integers(0, 2 ** 31), st.booleans(),
       st.sampled_from([1e-1, 1e-3, 1e-6]))
@examples(25)
def test_random_bezier_bands(n, dim, seed, rational, tol):
    rng = np.random.default_rng(seed)
    w = rng.uniform(0.1, 10, n + 1) if rational else None
    _check(BezierCurve(rng.normal(size=(n + 1, dim)) * 3, w), tol, rng, count=400)


@given(st.integers(1, 5), st.integers(0, 2 ** 31), st.booleans())
@examples(15)
def test_random_bspline_bands(p, seed, rational):
    rng = np.random.default_rng(seed)
    count = p + 1 + int(rng.integers(0, 6))
    interior = np.sort(np.round(rng.uniform(0.05, 0.95, count - p - 1), 2))
    vals, mult = np.unique(interior, return_counts=True)
    interior = np.repeat(vals, np.minimum(mult, p))
    count = p + 1 + interior.size
    kn = np.concatenate([[0.0] * (p + 1), interior, [1.0] * (p + 1)])
    w = rng.uniform(0.2, 5, count) if rational else None
    _check(BSplineCurve(p, kn, rng.normal(size=(count, 3)), w), 1e-4, rng, count=400)


def test_arcs_and_trimmed_domain():
    rng = np.random.default_rng(4)
    _check(Arc([1.0, 2.0], 3.0, 0.3, 5.9), 1e-6, rng)
    _check(Arc([0, 0, 1.0], 2.0, -1.0, 2.0, [0, 1, 0], [0, 0, 1], minor_radius=0.5), 1e-4, rng)
    _check(circular_arc([0, 0], 1.0, 0.0, 2.5), 1e-7, rng)            # rational quadratic arc
    band = approximate(Arc([0, 0], 1.0, 0.0, 6.0), 1e-4, domain=(1.0, 2.0))
    assert band.domain == (1.0, 2.0)


def test_seed_quarter_circle_one_piece():
    """(12.78): with a loose tol the quarter circle is one quartic piece with the seed's middle box."""
    band = approximate(Arc([0.0, 0.0], 1.0, 0.0, math.pi / 2), 0.03)
    assert len(band) == 1
    t0, t1, ib = band.pieces[0]
    # Our parameter is the angle; the seed's is t = angle/(pi/2): same local Bézier form.
    assert np.allclose(np.round(ib.lo[2], 4), [0.7618, 0.7618]) and np.allclose(np.round(ib.hi[2], 4), [0.8041, 0.8041])
    assert np.allclose(ib.center()[1], [1, math.pi / 8])


def test_c1_joins_of_center_curves():
    rng = np.random.default_rng(6)
    c = BezierCurve(rng.normal(size=(9, 2)))
    band = approximate(c, 1e-5)
    centers = band.center_curves()
    assert len(centers) > 3
    for left, right in zip(centers, centers[1:]):
        assert left.continuity(right, tol=1e-9)["C"] >= 1
    # The center B-spline is the same geometry.
    t = np.linspace(*band.domain, 301)
    assert np.allclose(band.center_bspline().evaluate(t), c.evaluate(t), atol=1e-5)


def test_c0_knots_break_and_cubics_are_exact():
    rng = np.random.default_rng(7)
    kn = np.array([0, 0, 0, 0, 0.3, 0.3, 0.3, 0.6, 1, 1, 1, 1.0])
    c = BSplineCurve(3, kn, rng.normal(size=(8, 2)))
    band = _check(c, 1e-3, rng)
    assert 0.3 in band.nodes and 0.6 in band.nodes
    # A cubic span has P'''' = 0: every box is as thin as the rounding pad, one piece a span.
    assert len(band) == 3 and band.max_width() < 1e-9


def _optimal_pieces(curve, tol, N=4):
    """Fewest quartic Hermite pieces on the exact 4th-derivative ranges (independent of the interval code):
    greedy with continuous, bisected breakpoints, optimal for this monotone test."""
    d4 = curve.hodograph()
    for _ in range(3):
        d4 = d4.hodograph() if d4.degree > 1 else d4
    beta = 6 * 0.5 ** 4
    k = beta / (6 * 24)

    def ok(a, b):
        if d4.degree >= 1 and b > a:
            lo, hi = d4.segment(a, b).bounding_box()
        else:
            lo = hi = d4.evaluate(a)
        return np.linalg.norm((hi - lo) * (b - a) ** 4 * k) <= tol

    a, count = 0.0, 0
    while a < 1.0:
        lo_b, hi_b = a, 1.0
        if ok(a, 1.0):
            lo_b = 1.0
        else:
            for _ in range(24):
                m = 0.5 * (lo_b + hi_b)
                lo_b, hi_b = (m, hi_b) if ok(a, m) else (lo_b, m)
        a = max(lo_b, a + 1e-9)
        count += 1
    return count


@pytest.mark.parametrize("seed,tol", [(0, 1e-3), (1, 1e-6)])
def test_fewest_pieces_within_1_5(seed, tol):
    rng = np.random.default_rng(seed)
    c = BezierCurve(rng.normal(size=(12, 2)))
    if True:
        band = approximate(c, tol)
        best = _optimal_pieces(c, tol)
        assert len(band) <= 1.5 * best, (len(band), best)


def test_bad_input():
    c = BezierCurve([[0, 0], [1, 1], [2, 0.0]])
    for tol in (0.0, -1.0, np.nan, np.inf, "x"):
        with pytest.raises(ToleranceError):
            approximate(c, tol)
    with pytest.raises(ToleranceError):
        approximate(c, 1e-16)
    with pytest.raises(DegreeError, match="degree"):
        approximate(c, 1e-3, degree=3)
    with pytest.raises(GeometryError):
        approximate(object(), 1e-3)
    with pytest.raises(GeometryError):
        BezierCurve([[0, np.nan], [1, 1]])
    with pytest.raises(GeometryError):
        Arc([0, 0], -1.0, 0, 1)


def _cusp_offset():
    """A duck-typed curve with a singular derivative at t = 0.5: P(t) = (t, |t - 1/2|^(3/2)) (a cusp)."""
    def ev(t):
        t = np.atleast_1d(np.asarray(t, float))
        return np.column_stack([t, np.abs(t - 0.5) ** 1.5])

    def bounds(a, b, k):
        x = Interval(a, b)
        d = (x - 0.5).abs()
        if k == 0:
            return np.array([a, (d ** 3).sqrt().lo]), np.array([b, (d ** 3).sqrt().hi])
        if k == 1:
            y = d.sqrt() * 1.5
            return np.array([1.0, -y.hi]), np.array([1.0, y.hi])
        if d.lo <= 0:
            raise CertificationError("derivative unbounded at the cusp")
        # |d^k/dt^k s^(3/2)| = c_k s^(3/2 - k) for s = |t - 1/2| > 0.
        ck = abs(np.prod([1.5 - j for j in range(k)]))
        m = (ck * (d.reciprocal() ** (2 * k - 3)).sqrt()).hi
        return np.array([0.0, -m]), np.array([0.0, m])
    return CallableCurve(ev, bounds, (0.0, 1.0), dim=2)


def test_cusp_raises_or_reports_gap():
    c = _cusp_offset()
    with pytest.raises(CertificationError, match="could not certify"):
        approximate(c, 1e-3)
    band = approximate(c, 1e-3, allow_gaps=True)
    assert band.gaps and all(a <= 0.5 <= b for a, b in band.gaps) and all(b - a < 1e-6 for a, b in band.gaps)
    rng = np.random.default_rng(8)
    t = rng.uniform(0, 1, 3000)
    t = t[np.array([not any(a <= x <= b for a, b in band.gaps) for x in t])]
    assert band.encloses(c.evaluate(t), t).all()
    lo, hi = band.evaluate(np.array([0.5]))
    assert np.isinf(lo).all()     # no box inside a gap, and nothing is enclosed there
    assert not band.encloses(c.evaluate(np.array([0.5])), [0.5]).any()


def test_duck_typed_helix():
    def ev(t):
        t = np.atleast_1d(np.asarray(t, float))
        return np.column_stack([np.cos(t), np.sin(t), 0.3 * t])

    def bounds(a, b, k):
        x = Interval(a, b)
        c, s = x.cos(), x.sin()
        cyc = [(c, s), (-s, c), (-c, -s), (s, -c)][k % 4]
        z = x * 0.3 if k == 0 else (Interval(0.3) if k == 1 else Interval(0.0))
        return np.array([cyc[0].lo, cyc[1].lo, z.lo]), np.array([cyc[0].hi, cyc[1].hi, z.hi])
    helix = CallableCurve(ev, bounds, (0.0, 12.0))
    _check(helix, 1e-5, np.random.default_rng(9), count=2000)


def test_zone_classification_and_envelope():
    rng = np.random.default_rng(10)
    c = BezierCurve(rng.normal(size=(7, 2)) * 10)
    band = approximate(c, 1e-3)
    zone = band.widen(0.5)
    t = np.linspace(*band.domain, 801)
    lo0, hi0 = band.evaluate(t)
    lo1, hi1 = zone.evaluate(t)
    # Every box grows by exactly [-r, r] (the basis sums to 1), up to rounding.
    assert np.allclose(lo0 - lo1, 0.5, atol=1e-9) and np.allclose(hi1 - hi0, 0.5, atol=1e-9)
    assert zone.max_width() <= band.max_width() + 2 * 0.5 * math.sqrt(2) + 1e-9
    p = c.evaluate(t)
    assert zone.encloses(p + rng.uniform(-0.49, 0.49, p.shape), t).all()
    # Parameter-free classification: the curve is inside, points 2 units off the band are outside.
    status, dist = zone.classify_points(p[::20])
    assert (status == 1).all() and (dist == 0).all()
    d1 = c.derivative(t[::20])
    normal = np.column_stack([-d1[:, 1], d1[:, 0]]) / np.linalg.norm(d1, axis=1)[:, None]
    far = p[::20] + 3.0 * normal
    status, dist = zone.classify_points(far)
    near_ends = (t[::20] < 0.05) | (t[::20] > 0.95)
    assert (status[~near_ends] <= 0).all() and (dist[status == -1] > 0).all()
    # The envelope is a closed loop whose points lie in the region.
    loop = zone.envelope()
    ends = [(s.evaluate(s.interval[0]), s.evaluate(s.interval[1])) for s in loop]
    for (a0, a1), (b0, b1) in zip(ends, ends[1:] + ends[:1]):
        assert np.linalg.norm(a1 - b0) < 1e-9
    with pytest.raises(ToleranceError):
        band.widen(-1.0)


def test_certifiable_tol_is_the_floor_approximate_accepts():
    from cagd_wb.core.bezier import BezierCurve
    from cagd_wb.core.interval_approx import certifiable_tol
    from cagd_wb.errors import ToleranceError
    rng = np.random.default_rng(5)
    curve = BezierCurve(rng.uniform(-1, 1, (16, 2)))  # degree 15: its evaluator rounding sets the floor
    floor = certifiable_tol(curve)
    band = approximate(curve, floor * 1.0001)
    assert band.max_width() <= floor * 1.0001
    with pytest.raises(ToleranceError, match="use tol >="):
        approximate(curve, floor * 0.999)


# --- scale invariance and bounded work (issue 11) ---------------------------------------------------------
@pytest.mark.parametrize("scale", [2.0 ** -990, 1e-300, 1e-150, 1e150, 1e300])
def test_bands_are_scale_invariant(scale):
    """The band of ``scale * P`` at ``scale * tol`` is the band of P scaled: the same pieces, the same floor
    (the curve is divided by a power of two, an exact operation, before any arithmetic)."""
    rng = np.random.default_rng(7)
    pts = rng.normal(size=(6, 2))
    unit, big = BezierCurve(pts), BezierCurve(pts * scale)
    ref = approximate(unit, 1e-4)
    band = approximate(big, 1e-4 * scale)
    assert len(band) == len(ref)
    # The floors agree to the rounding of ``pts * scale`` (one rounding each: 2 ulps of the ratio).
    assert certifiable_tol(big) / scale == pytest.approx(certifiable_tol(unit), rel=4 * 2.0 ** -52)
    t = _samples(band, 400, rng)
    assert band.encloses(big.evaluate(t), t).all()
    assert band.max_width() <= 1e-4 * scale


def test_curve_of_magnitude_1e300_finishes():
    c = BezierCurve(np.array([[0, 0], [1, 2], [3, 1.0]]) * 1e300)
    band = approximate(c, 1e297)
    t = np.linspace(0, 1, 501)
    assert band.encloses(c.evaluate(t), t).all() and band.max_width() <= 1e297


@pytest.mark.parametrize("w1", [1e-300, 1e-100, 1e-10, 1.0, 2.0])
def test_rational_floor_follows_the_curve_not_the_smallest_weight(w1):
    """Weights (1, w1, 1) with a tiny w1 draw (nearly) the chord P0 P2; the floor once divided by min w and
    asked for tol >= 1.6e+288. The floor stays that of an ordinary unit-size curve: the power-basis rounding
    over w(u), whose minimum on [0, 1] is >= 1/2 here."""
    c = BezierCurve([[0, 0], [1, 2], [3, 1.0]], [1.0, w1, 1.0])
    poly = certifiable_tol(BezierCurve([[0, 0], [1, 2], [3, 1.0]]))
    assert certifiable_tol(c) <= 4 * poly
    band = approximate(c, 1e-6)
    t = np.linspace(0, 1, 801)
    assert band.encloses(c.evaluate(t), t).all()


def test_uniform_weight_scale_does_not_change_the_floor():
    pts = [[0, 0], [1, 2], [3, 1.0]]
    base = certifiable_tol(BezierCurve(pts, [1.0, 2.0, 1.0]))
    for s in (1e-300, 1e300):
        assert certifiable_tol(BezierCurve(pts, np.array([1.0, 2.0, 1.0]) * s)) == pytest.approx(base, rel=1e-12)


def _walk_spline(seed, poles=60, degree=3):
    """A planar random-walk B-spline (many horizontal tangencies), like the bench's 200-pole edge."""
    rng = np.random.default_rng(seed)
    pts = np.column_stack([np.linspace(0.0, 30.0, poles), np.cumsum(rng.normal(0.0, 1.0, poles))])
    knots = np.concatenate([[0.0] * degree, np.linspace(0.0, 1.0, poles - degree + 1), [1.0] * degree])
    return BSplineCurve(degree, knots, pts)


@pytest.mark.parametrize("seed, tol", [(0, 0.5), (1, 1e-3), (2, 1e-6)])
def test_stacked_band_paths_equal_the_per_piece_ones(seed, tol):
    """The band's envelope, center points and sampled boxes, computed for all pieces at once, are the
    per-piece results bit for bit (the same operations on every box): exact equality, no tolerance."""
    band = approximate(_walk_spline(seed), tol)
    left, right = [], []
    for _, _, ib in band.pieces:
        l, r, _ = ib.envelope_sides()
        for side, new in ((left, l), (right, r)):
            if side:
                a = side[-1].evaluate(side[-1].interval[1])
                b = new[0].evaluate(new[0].interval[0])
                if np.linalg.norm(b - a) > 1e-12 * max(1.0, np.abs(a).max()):
                    side.append(BezierCurve([a, b]))
            side += new
    got_l, got_r = band.envelope_sides()
    assert len(got_l) == len(left) and len(got_r) == len(right)
    for x, y in zip(got_l + got_r, left + right):
        assert np.array_equal(x.points, y.points) and x.interval == y.interval
    ref = []
    for c in band.center_curves():
        p = c.evaluate(np.linspace(*c.interval, 13))
        ref.extend(p if not ref else p[1:])
    assert np.array_equal(band.center_points(12), np.array(ref))
    u = np.linspace(0.0, 1.0, 7)
    lo, hi = band.piece_boxes(u)
    for i, (_, _, ib) in enumerate(band.pieces):
        elo, ehi = ib.evaluate(u)
        assert np.array_equal(lo[i], elo) and np.array_equal(hi[i], ehi)


def test_nearest_box_equals_a_search_of_every_box():
    """The hull screening in classify_points finds the box (first of equals) and the distance that a search of
    every sampled box finds: exact equality."""
    band = approximate(_walk_spline(3), 0.05)
    rng = np.random.default_rng(4)
    curve = _walk_spline(3)
    p = curve.evaluate(rng.uniform(0, 1, 300)) + rng.normal(0.0, 0.5, (300, 2))
    lo, hi = band._box_samples(64)
    gap = np.maximum(np.maximum(lo[None] - p[:, None], p[:, None] - hi[None]), 0.0)
    d2 = np.einsum("ijk,ijk->ij", gap, gap)
    dist, best = band._nearest_box(p, 64)
    assert np.array_equal(best, d2.argmin(axis=1)) and np.array_equal(dist, np.sqrt(d2.min(axis=1)))


def test_envelope_polygons_are_the_envelope():
    """The envelope as control polygons (for drawing many edges) is the envelope's curves, point for point."""
    band = approximate(_walk_spline(5), 0.1)
    loop = band.envelope()
    polys = band.envelope_polygons()
    assert len(loop) == len(polys)
    for c, p in zip(loop, polys):
        assert c.interval == (0.0, 1.0) and c.weights is None and np.array_equal(c.points, p)

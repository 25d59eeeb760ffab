"""TSpline.simplify (issue 16): proven bound, exact recovery, rational and T-spline input, bad input."""
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from strategies import examples

from cagd_wb.core.bspline import BSplineSurface
from cagd_wb.core.tspline import TSpline
from cagd_wb.core.tspline import simplify as sm
from cagd_wb.core.tspline import simplify_trim as trim
from cagd_wb.errors import DegreeError, GeometryError, ToleranceError

U = np.finfo(float).eps / 2


def bumps(rng, n, radius=0.08, weights=False):
    """A smooth bicubic graph with two random Gaussian bumps (control points at the Greville abscissae)."""
    knots = np.r_[[0.0] * 3, np.linspace(0.0, 1.0, n - 2), [1.0] * 3]
    g = np.array([knots[i + 1:i + 4].mean() for i in range(n)])
    X, Y = np.meshgrid(g, g, indexing="ij")
    Z = 0.2 * np.sin(2 * X) * np.cos(1.5 * Y)
    for _ in range(2):
        cx, cy = rng.uniform(0.2, 0.8, 2)
        Z = Z + 0.05 * np.exp(-((X - cx) ** 2 + (Y - cy) ** 2) / radius ** 2)
    w = rng.uniform(0.7, 1.4, (n, n)) if weights else None
    return BSplineSurface(3, 3, knots, knots, np.stack([X, Y, Z], axis=-1), w)


def measured(a, b, m=61):
    u = np.linspace(0.0, 1.0, m)
    s, t = (x.ravel() for x in np.meshgrid(u, u, indexing="ij"))
    return float(np.linalg.norm(a.evaluate(s, t) - b.evaluate(s, t), axis=1).max())


def eval_slack(srf):
    """Rounding of the *measured* distance: each evaluation (de Boor / extraction of a bicubic, at most ~64
    roundings on convex combinations of points of size <= max|P|) errs by <= gamma_64 max|P| per coordinate,
    two evaluations and the norm of 3 components: 4 * 64 u max|P| covers it."""
    return 4 * 64 * U * float(np.abs(srf.points).max())


def test_bump_surface_within_tol_with_fewer_points():
    srf = bumps(np.random.default_rng(3), 20)
    tol = 1e-3 * np.sqrt(2)
    r = sm.simplify_report(srf, tol)
    assert r.reached
    assert r.bound <= tol
    assert r.tspline.count < 400
    assert measured(r.tspline, srf) <= r.bound + eval_slack(srf)


def test_recovers_a_refined_bezier_patch():
    """A bicubic Bézier patch refined by knot insertion to 10 x 10 control points is one T-spline
    element in disguise: simplify finds the 16 points (the fit is exact up to rounding)."""
    rng = np.random.default_rng(5)
    srf = BSplineSurface(3, 3, [0, 0, 0, 0, 1, 1, 1, 1], [0, 0, 0, 0, 1, 1, 1, 1], rng.uniform(-1, 1, (4, 4, 3)))
    for x in np.linspace(0, 1, 8)[1:-1]:
        srf = srf.insert_knot_u(x).insert_knot_v(x)
    ts = TSpline.simplify(srf, 1e-10)
    assert ts.count == 16
    assert sm.error_bound(ts, sm.as_reference(srf)) <= 1e-10


def test_rational_input_bound_holds():
    srf = bumps(np.random.default_rng(7), 12, weights=True)
    r = sm.simplify_report(srf, 5e-3)
    assert r.bound <= 5e-3 or not r.reached
    assert measured(r.tspline, srf) <= r.bound + eval_slack(srf)


def test_tspline_input():
    """A T-spline after editing: refine a B-spline locally, move the new points, simplify it."""
    srf = bumps(np.random.default_rng(11), 10)
    ts = TSpline.from_bspline(srf)
    ts = ts.insert([(0.5, 2 / 7), (0.5, 3 / 7)])
    moved = ts.control_points.copy()
    moved[-2:, 2] += 0.02
    ts = ts.with_points(moved)
    r = sm.simplify_report(ts, 2e-3)
    assert r.reached and r.tspline.count < ts.count
    assert measured(r.tspline, ts) <= r.bound + eval_slack(srf)


def test_unreachable_within_work_bound_returns_input():
    srf = bumps(np.random.default_rng(13), 12)
    with pytest.warns(UserWarning, match="could not reach tol"):
        ts = sm.simplify(srf, 1e-6, max_rounds=1)
    assert ts.count == 144
    assert np.array_equal(ts.control_points, srf.points.reshape(-1, 3))


@pytest.mark.parametrize("tol", [0.0, -1e-3, float("nan"), float("inf"), "1e-3", None])
def test_bad_tolerance(tol):
    srf = bumps(np.random.default_rng(1), 8)
    with pytest.raises(ToleranceError, match="tol"):
        TSpline.simplify(srf, tol)


def test_tolerance_below_the_certifiable_floor():
    srf = bumps(np.random.default_rng(1), 8)
    with pytest.raises(ToleranceError, match=r"tol: .* use tol >= "):
        TSpline.simplify(srf, 1e-18)


@pytest.mark.parametrize("thing", [np.zeros((4, 4, 3)), "surface", None])
def test_not_a_bspline(thing):
    with pytest.raises(GeometryError, match="surface: expected a BSplineSurface or a TSpline.*toBSpline"):
        TSpline.simplify(thing, 1e-3)


def test_bad_norm_and_even_degree():
    srf = bumps(np.random.default_rng(1), 8)
    with pytest.raises(GeometryError, match="norm"):
        TSpline.simplify(srf, 1e-3, norm="l2")
    quad = BSplineSurface(2, 2, [0, 0, 0, 1, 1, 1], [0, 0, 0, 1, 1, 1], np.zeros((3, 3, 3)))
    with pytest.raises(DegreeError, match="degrees"):
        TSpline.simplify(quad, 1e-3)


@examples(12, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(5, 9), rational=st.booleans(),
       rel=st.floats(1e-4, 1e-1))
def test_proven_bound_is_at_least_the_measured_error(seed, n, rational, rel):
    rng = np.random.default_rng(seed)
    knots = np.r_[[0.0] * 4, np.sort(rng.uniform(0.05, 0.95, n - 4)), [1.0] * 4]
    knots_v = np.r_[[0.0] * 3, np.linspace(0, 1, n - 3), [1.0] * 3]
    pts = rng.uniform(-1, 1, (n, n - 1, 3))
    w = rng.uniform(0.5, 2.0, (n, n - 1)) if rational else None
    srf = BSplineSurface(3, 3, knots, knots_v, pts, w)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # an unreachable tol returns the input: still a bound
        r = sm.simplify_report(srf, rel)
    assert measured(r.tspline, srf, 41) <= r.bound + eval_slack(srf)
    assert r.bound <= rel or not r.reached


def smooth(p, q, ku, kv):
    """A smooth graph with one bump, control points at the Greville abscissae of any knot vectors."""
    ku, kv = np.asarray(ku, float), np.asarray(kv, float)
    gu = np.array([ku[i + 1:i + p + 1].mean() for i in range(ku.size - p - 1)])
    gv = np.array([kv[i + 1:i + q + 1].mean() for i in range(kv.size - q - 1)])
    X, Y = np.meshgrid(gu, gv, indexing="ij")
    Z = 0.3 * np.sin(3 * X) * np.cos(2 * Y) + 0.05 * np.exp(-((X - 0.5) ** 2 + (Y - 0.5) ** 2) / 0.01)
    return BSplineSurface(p, q, ku, kv, np.stack([X, Y, Z], axis=-1))


@pytest.mark.parametrize("srf", [
    smooth(1, 1, np.r_[0, np.linspace(0, 1, 16), 1], np.r_[0, np.linspace(0, 1, 12), 1]),
    smooth(5, 5, np.r_[[0] * 6, np.linspace(0, 1, 12)[1:-1], [1] * 6],
           np.r_[[0] * 6, np.linspace(0, 1, 9)[1:-1], [1] * 6]),
    smooth(3, 3, np.linspace(-0.1, 1.1, 18), np.linspace(-0.1, 1.1, 16)),  # unclamped
    smooth(3, 3, np.sort(np.r_[[0] * 4, np.linspace(0, 1, 12)[1:-1], 0.5, 0.5, [1] * 4]),
           np.r_[[0] * 4, np.linspace(0, 1, 10)[1:-1], [1] * 4]),  # a triple interior knot
], ids=["linear", "quintic", "unclamped", "triple knot"])
def test_degrees_and_knot_layouts(srf):
    r = sm.simplify_report(srf, 1e-2)
    assert r.reached and r.tspline.count < srf.points.shape[0] * srf.points.shape[1]
    (s0, s1), (t0, t1) = srf.domain
    u, v = np.linspace(s0, s1, 41), np.linspace(t0, t1, 41)
    s, t = (x.ravel() for x in np.meshgrid(u, v, indexing="ij"))
    d = float(np.linalg.norm(r.tspline.evaluate(s, t) - srf.evaluate(s, t), axis=1).max())
    assert d <= r.bound + eval_slack(srf)


# --- the coarsening per knot segment and the reweighted refit ----------------------------------------
def test_clip_removes_only_the_part_of_its_line_between_lo_and_hi():
    segs = {(5, 0, 10), (5, 12, 20), (6, 0, 10)}
    out = trim.clip(segs, 5, 3, 15)
    assert out == {(5, 0, 3), (5, 15, 20), (6, 0, 10)}
    assert trim.clip(segs, 5, 0, 20) == {(6, 0, 10)}
    assert trim.clip(segs, 7, 0, 20) == segs


def test_maximal_joins_touching_pieces_of_one_line():
    assert trim.maximal({(5, 0, 3), (5, 3, 6), (5, 8, 9), (6, 0, 3)}) == {(5, 0, 6), (5, 8, 9), (6, 0, 3)}


def test_end_cuts_only_where_the_next_vertex_is_a_crossing():
    """A 10 x 10 frame, a full vertical line at 4, a vertical line at 7 from the bottom up to row 5, and a
    horizontal line on row 5 from 0 to 10: its left end piece (0..4) ends at the crossing with 4 (cut), its
    right end piece (7..10) would end at the T-junction of the line at 7 (an L-corner: not cut)."""
    h = {(0, 0, 10), (10, 0, 10), (5, 0, 10)}
    v = {(0, 0, 10), (10, 0, 10), (4, 0, 10), (7, 0, 5)}
    assert trim.end_cuts(h, v, (0, 10), 0) == [(0, 5, 0, 4)]
    # the line at 4 loses either end piece; the line at 7 is one knot segment between two crossings: it can go
    # whole (one candidate, not two)
    assert sorted(trim.end_cuts(v, h, (0, 10), 1)) == [(1, 4, 0, 5), (1, 4, 5, 10), (1, 7, 0, 5)]
    assert trim.cut_region((0, 5, 0, 4)) == (0, 4, 3, 7)


def test_adjacent_pairs_are_a_matching_of_rectangles():
    cells = [(0, 2, 0, 4), (2, 4, 0, 4), (4, 6, 0, 4), (0, 6, 4, 6), (0, 6, 6, 8)]
    ce = {c: 0.1 for c in cells}
    ce[(4, 6, 0, 4)] = 1.0  # above the limit: not joined
    pairs = sm._adjacent_pairs(cells, ce, 0.5)
    used = [c for _, a, b, _ in pairs for c in (a, b)]
    assert len(used) == len(set(used))
    assert (4, 6, 0, 4) not in used
    for kind, a, b, axis in pairs:
        assert kind == "pair"
        if axis == 1:  # a vertical knot segment between a (left) and b (right)
            assert a[1] == b[0] and a[2:] == b[2:]
        else:
            assert a[3] == b[2] and a[:2] == b[:2]
    assert {sm._region(cd) for cd in pairs} == {(0, 4, 0, 4), (0, 6, 4, 8)}


def test_coarsened_joins_cells_and_cuts_their_overhangs():
    cells = [(0, 2, 0, 4), (2, 4, 0, 4), (4, 6, 0, 4)]
    extra = ({(2, 0, 6)}, {(2, 0, 6), (3, 0, 4)})  # a vertical overhang on the shared side, one inside a cell
    pair = ("pair", (0, 2, 0, 4), (2, 4, 0, 4), 1)
    inner = ("inner", 1, 5, 0, 4, (4, 6, 0, 4))
    new_cells, new_extra = sm._coarsened(cells, extra, [pair])
    assert sorted(new_cells) == [(0, 4, 0, 4), (4, 6, 0, 4)]
    assert new_extra == ({(2, 0, 6)}, {(2, 4, 6), (3, 0, 4)})
    assert sm._coarsened(cells, ({(2, 0, 6)}, {(5, 0, 4)}), [inner])[1] == ({(2, 0, 6)}, set())
    assert extra == ({(2, 0, 6)}, {(2, 0, 6), (3, 0, 4)})  # the input is not changed


def test_unit_weights_are_the_plain_fit_and_the_checked_fit_is_never_worse():
    srf = bumps(np.random.default_rng(17), 12)
    ref = sm.as_reference(srf)
    rn, targets = sm.net_pair(ref), sm.reference_samples(ref)
    lay = sm._Layout(ref)
    p, q = ref.degree
    mesh = lay.tspline([(p, lay.ns - 1 - p, q, lay.nt - 1 - q)], (set(), set()))
    plain = sm.fit(mesh, targets)
    # weights of 1: every product is multiplied by 1.0, which is exact, so the solution is the same bits
    ones = sm.fit(mesh, targets, np.ones(targets.shape[0]))
    assert np.array_equal(plain.control_points, ones.control_points)
    bound = sm.error_bound(plain, ref, rn)
    for tol in (bound / 1.5, bound / 2.5):  # misses by less than RESCUE_RANGE: the rescue runs
        ts, err = sm.checked_fit(mesh, targets, ref, rn, tol)
        assert float(err.max()) <= bound
        assert float(err.max()) == sm.error_bound(ts, ref, rn)


def test_a_cancellation_stops_simplify_with_cancelled_error():
    """Each trial fit is a progress step: a Cancellation that cancels at its third step (given, or installed as
    the current progress by ``running``) stops the work with CancelledError, both in the refinement rounds
    and later in the coarsening tries; without a cancellation the same call finishes."""
    from cagd_wb.core import progress
    from cagd_wb.errors import CancelledError
    srf = bumps(np.random.default_rng(3), 12)

    class Recorder(progress.Progress):
        def __init__(self):
            self.seen = []

        def report(self, done, total):
            self.seen.append((done, total))

    rec = Recorder()
    r = sm.simplify_report(srf, 1e-3, progress=rec)
    assert r.reached
    done = [d for d, _ in rec.seen]
    assert done == list(range(len(done))) and all(d < t for d, t in rec.seen)  # one step per trial, in order
    with pytest.raises(CancelledError, match="simplify"):
        sm.simplify_report(srf, 1e-3, progress=progress.Cancellation("simplify", cancel_after=3))
    late = len(done) - 1  # the last but one step: a coarsening try (the rounds take one step each)
    assert late > r.rounds
    with pytest.raises(CancelledError, match="simplify"):
        with progress.running(progress.Cancellation("simplify", cancel_after=late)):
            sm.simplify_report(srf, 1e-3)

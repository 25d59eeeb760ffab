"""T-spline -> exact B-spline patches with only the knot lines each region needs (§15.7.6)."""
import numpy as np
from hypothesis import given, strategies as st

from cagd_wb.core.tspline import TSpline
from cagd_wb.core.tspline.patches import break_multiplicities, pole_counts, to_bspline_patches
from cagd_wb.core.tspline.samples import locally_refined, random_bspline, random_tspline
from strategies import examples


def _check_tiles(ts, rng, patches):
    """The patches tile the domain and each equals the T-spline on its rectangle (ends included)."""
    (s0, s1), (t0, t1) = ts.domain()
    area = sum((b - a) * (d - c) for _, (a, b), (c, d) in patches)
    assert abs(area - (s1 - s0) * (t1 - t0)) <= 1e-12 * (s1 - s0) * (t1 - t0)
    size = max(1.0, float(np.abs(ts.control_points).max()))
    for srf, (a, b), (c, d) in patches:
        s, t = rng.uniform(a, b, 80), rng.uniform(c, d, 80)
        s[:4], t[:4] = [a, b, a, b], [c, c, d, d]
        assert np.abs(srf.evaluate(s, t) - ts.evaluate(s, t)).max() <= 1e-12 * size
        _, ds, dt = ts.derivatives(s[4:], t[4:])
        der = srf.derivatives(s[4:], t[4:], 1)
        dsize = max(size, float(np.abs(ds).max()), float(np.abs(dt).max()))
        assert np.abs(der[1, 0] - ds).max() <= 1e-11 * dsize and np.abs(der[0, 1] - dt).max() <= 1e-11 * dsize


@given(st.integers(0, 10 ** 6), st.sampled_from([(3, 3), (1, 3), (5, 3), (3, 1)]), st.booleans())
def test_patches_are_exact_on_random_tsplines(seed, degree, rational):
    rng = np.random.default_rng(seed)
    p, q = degree
    ts = random_tspline(rng, p + 1 + int(rng.integers(1, 5)), q + 1 + int(rng.integers(1, 5)),
                        int(rng.integers(0, 8)), degree, rational)
    patches = to_bspline_patches(ts)
    _check_tiles(ts, rng, patches)
    c = pole_counts(ts)
    assert c["faces"] == len(patches) and c["patches"] <= c["bspline"]
    assert c["patches"] == sum(srf.points.shape[0] * srf.points.shape[1] for srf, _, _ in patches)


def test_tensor_grid_stays_one_patch_equal_to_the_bspline():
    rng = np.random.default_rng(2)
    bs = random_bspline(rng, 7, 6)
    [(srf, _, _)] = to_bspline_patches(TSpline.from_bspline(bs))
    assert np.allclose(srf.knots_u, bs.knots_u, rtol=0, atol=0) and np.allclose(srf.knots_v, bs.knots_v, rtol=0, atol=0)
    assert np.abs(srf.points - bs.points).max() <= 1e-12 * np.abs(bs.points).max()
    assert np.abs(srf.weights - bs.weights).max() <= 1e-12


def test_local_refinement_gives_fewer_poles_than_the_global_extension():
    rng = np.random.default_rng(3)
    ts = locally_refined(rng, 20, 2)
    c = pole_counts(ts)
    assert c["faces"] > 1 and c["tspline"] < c["patches"] < c["bspline"]
    _check_tiles(ts, rng, to_bspline_patches(ts))
    # the refined lines reach only the patches over the refined corner
    ms, _ = break_multiplicities(ts)
    assert ms.shape == (ts.extraction.shape[0] + 1, ts.extraction.shape[1])
    fine = [srf for srf, (a, b), (c0, d) in to_bspline_patches(ts) if a == 0.0 and c0 == 0.0][0]
    coarse = [srf for srf, (a, b), (c0, d) in to_bspline_patches(ts) if c0 > 0.0]
    assert coarse and all(np.unique(srf.knots_u[srf.knots_u < 0.3]).size
                          < np.unique(fine.knots_u[fine.knots_u < 0.3]).size
                          for srf in coarse if srf.knots_u[0] == 0.0)


def test_moving_a_point_reuses_the_plan():
    rng = np.random.default_rng(4)
    ts = locally_refined(rng, 12, 1)
    to_bspline_patches(ts)
    k = ts.count // 3
    moved = ts.with_point(k, ts.control_points[k] + [0, 0, 1.5], weight=1.3)
    assert moved._topo["patches"] is ts._topo["patches"]
    _check_tiles(moved, rng, to_bspline_patches(moved))


@examples(40)
@given(st.integers(0, 10 ** 6))
def test_cut_costs_at_once_equal_the_cost_of_each_half(seed):
    """The greedy plan prices all cuts of a rectangle at once (prefix sums, running maxima): the numbers are
    the per-half costs (integer sums, so exactly equal), discontinuities (multiplicity > degree) included."""
    from cagd_wb.core.tspline.patches import _Plan
    rng = np.random.default_rng(seed)
    na, nb = int(rng.integers(1, 10)), int(rng.integers(1, 10))
    ms = rng.integers(0, 6, (na + 1, nb)) * (rng.random((na + 1, nb)) < 0.4)
    mt = rng.integers(0, 6, (na, nb + 1)) * (rng.random((na, nb + 1)) < 0.4)
    plan = _Plan(ms, mt, (3, 3) if seed % 2 else (1, 5))
    a0, b0 = int(rng.integers(0, na)), int(rng.integers(0, nb))
    a1, b1 = int(rng.integers(a0 + 1, na + 1)), int(rng.integers(b0 + 1, nb + 1))
    along_s = plan._cut_costs(ms[:, b0:b1], mt[a0:a1, b0 + 1:b1], a0, a1, plan.p, plan.q)
    along_t = plan._cut_costs(mt[a0:a1, :].T, ms[a0 + 1:a1, b0:b1].T, b0, b1, plan.q, plan.p)
    assert along_s.tolist() == [plan.cost(a0, c, b0, b1) + plan.cost(c, a1, b0, b1) for c in range(a0 + 1, a1)]
    assert along_t.tolist() == [plan.cost(a0, a1, b0, c) + plan.cost(a0, a1, c, b1) for c in range(b0 + 1, b1)]

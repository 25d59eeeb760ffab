"""Piece pairs of long B-splines (issue 14): sort-and-sweep box pairs, the overlap screen, Bézier extraction by
blossoms, de Boor at the hits, and clipping many piece pairs as one stack."""
import numpy as np
from hypothesis import given, strategies as st

from strategies import examples

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bspline import BSplineCurve, clamped_knots
from cagd_wb.core.intersect import intersections
from cagd_wb.core.intersect.pipeline import _all_candidates, _pair_candidates
from cagd_wb.core.intersect.pairs import _hull_distance, box_pairs, maybe_overlapping
from cagd_wb.core.intersect.pieces import bezier_pieces, spline_points
from cagd_wb.core.roots import EPS


def _brute_pairs(lo1, hi1, lo2, hi2, margin):
    meet = np.all((lo1[:, None] <= hi2[None] + margin) & (lo2[None] <= hi1[:, None] + margin), axis=2)
    return np.nonzero(meet)


@examples(40)
@given(st.integers(0, 2 ** 32 - 1), st.integers(1, 40), st.integers(1, 40), st.sampled_from([0.0, 1e-9, 0.1]))
def test_box_pairs_are_the_brute_force_pairs(seed, n1, n2, margin):
    rng = np.random.default_rng(seed)
    # Coordinates on a coarse grid so that boxes touch, share edges and starts (the sweep's ties).
    def boxes(n):
        a, b = rng.integers(0, 8, (2, n, 2)) / 4.0
        return np.minimum(a, b), np.maximum(a, b)
    lo1, hi1 = boxes(n1)
    lo2, hi2 = boxes(n2)
    i, j = box_pairs(lo1, hi1, lo2, hi2, margin)
    ri, rj = _brute_pairs(lo1, hi1, lo2, hi2, margin)  # row-major: sorted by i, then j
    assert np.array_equal(i, ri) and np.array_equal(j, rj)


def _wave(n, phase, amp, degree=3, weights=None):
    x = np.linspace(0, 100, n)
    return BSplineCurve(degree, clamped_knots(degree, n), np.c_[x, amp * np.sin(x / 3.0 + phase)], weights)


def test_hull_distance_is_a_lower_bound():
    """The screen's distance never exceeds the true distance from a point to the piece (sampled densely: the
    sampled minimum is an upper bound of the true one, and the bound may only be smaller)."""
    rng = np.random.default_rng(3)
    for n in (1, 3, 6):
        H = np.concatenate([rng.uniform(-1, 1, (30, n + 1, 2)), np.ones((30, n + 1, 1))], axis=2)
        H[10:, :, :] *= rng.uniform(0.5, 2.0, (20, n + 1, 1))  # rational pieces, positive weights
        p = rng.uniform(-2, 2, (30, 2))
        lower = _hull_distance(H, p)
        u = np.linspace(0, 1, 2001)
        for k in range(30):
            pts = bn.project(bn.de_casteljau(H[k], u))
            assert lower[k] <= np.hypot(*(pts - p[k]).T).min() + 1e-15


def test_overlap_screen_keeps_coincident_pieces():
    """A piece and a part of it (also reversed) are searched; two far apart pieces are not."""
    rng = np.random.default_rng(5)
    P = np.concatenate([rng.uniform(-1, 1, (4, 2)), np.ones((4, 1))], axis=1)
    part = bn.segment(P, 0.2, 0.7)
    far = P.copy()
    far[:, 1] += 5.0
    P3 = np.stack([P, P, P])
    Q3 = np.stack([part, part[::-1].copy(), far])
    assert maybe_overlapping(P3, Q3, 1e-9).tolist() == [True, True, False]


def test_blossom_extraction_matches_knot_insertion():
    """Every Bézier point within a rounding count of the knot-insertion one: both are p levels of convex
    combinations, each level adding at most 3 eps |h|max (a subtraction, a product and a sum of an affine
    combination), so they differ by at most 2 * 3p eps |h|max; clamped ends and interpolated control points
    (knots of multiplicity p) are copies, bit for bit."""
    rng = np.random.default_rng(8)
    for p in (1, 2, 3, 5):
        for rational in (False, True):
            n = 25
            inner = np.sort(rng.uniform(0, 1, n - p - 1))
            inner[4:4 + p] = inner[4]  # a knot of multiplicity p: the curve passes through a control point
            knots = np.concatenate([np.zeros(p + 1), inner, np.ones(p + 1)])
            w = rng.uniform(0.5, 2.0, n) if rational else None
            c = BSplineCurve(p, knots, rng.uniform(-5, 5, (n, 2)), w)
            H, lo, hi = bezier_pieces(p, c.knots, c.homogeneous())
            ref = c.to_bezier()
            assert H.shape[0] == len(ref)
            h = c.homogeneous()
            for b, piece, a0, a1 in zip(ref, H, lo, hi):
                assert b.interval == (a0, a1)
                assert np.abs(b.homogeneous() - piece).max() <= 6 * p * EPS * np.abs(h).max()
            assert np.array_equal(H[0, 0], h[0]) and np.array_equal(H[-1, -1], h[-1])
            joint = int(np.flatnonzero(lo == inner[4])[0])
            i = int(np.flatnonzero(knots == inner[4])[0]) - 1  # P_i at t_(i+1) = ... = t_(i+p) (§6.3)
            assert np.array_equal(H[joint, 0], h[i]) and np.array_equal(H[joint - 1, -1], h[i])


def test_de_boor_points_match_evaluate():
    """de Boor (p convex levels) against the piecewise evaluation: the same rounding count as above."""
    rng = np.random.default_rng(9)
    for w in (None, rng.uniform(0.5, 2.0, 60)):
        c = _wave(60, 0.3, 4.0, weights=w)
        u = np.concatenate([[0.0, 1.0], c.knots[5:9], rng.uniform(0, 1, 40)])
        # (rational: the quotient adds a rounding of the point's size; the weights are within [0.5, 2])
        assert np.abs(spline_points(c, u) - c.evaluate(u)).max() <= 2 * 6 * 3 * EPS * 4 * 100.0


def test_stacked_clipping_equals_pair_by_pair():
    """Clipping many piece pairs as one stack gives each pair exactly the candidates and contact regions of a
    run on its own (also beside a pair with a tangency, whose contact region is cut out of its boxes)."""
    rng = np.random.default_rng(11)
    pairs = []
    for _ in range(12):
        P = np.concatenate([rng.uniform(-1, 1, (4, 2)), np.ones((4, 1))], axis=1)
        Q = np.concatenate([rng.uniform(-1, 1, (4, 2)), np.ones((4, 1))], axis=1)
        pairs.append((P, Q))
    par = bn.elevate(np.array([[0, 0.25], [0.5, -0.25], [1, 0.25]]))   # y = (x - 1/2)^2 touching the x axis
    axis = np.array([[-0.5, 0.0], [0.2, 0.0], [0.8, 0.0], [1.5, 0.0]])
    ones = np.ones((4, 1))
    pairs.insert(5, (np.hstack([par, ones]), np.hstack([axis, ones])))
    stacked = _all_candidates(pairs, "clip", 4000)
    for (P, Q), (s, t, regions) in zip(pairs, stacked):
        s1, t1, r1 = _pair_candidates(P, Q, "clip", 4000)
        assert np.array_equal(s, s1) and np.array_equal(t, t1) and regions == r1
    assert stacked[5][2], "the tangency's contact region"


def test_long_bsplines_all_crossings_once():
    """Two 200-pole waves: every crossing once, on both curves (12 ULP of the size 100: a few roundings of the
    extraction and the evaluation), and the same points by subdivision (§7.5) as by clipping."""
    a, b = _wave(200, 0.0, 5.0), _wave(200, 1.0, 4.0)
    res = intersections(a, b)
    assert len(res) >= 10
    pa, pb = a.evaluate(res.params[:, 0]), b.evaluate(res.params[:, 1])
    assert np.abs(pa - pb).max() <= 12 * EPS * 100
    assert np.all(np.diff(res.params[:, 0]) > 1e-6)
    other = intersections(a, b, method="subdivision")
    assert other.params.shape == res.params.shape
    assert np.abs(other.params - res.params).max() <= 1e-12


def test_stacked_polish_equals_pair_by_pair():
    """``polish_stack`` gives every candidate bit for bit what ``polish`` of its own pair gives (polynomial and
    rational pieces, several candidates per pair, one of them started at a piece end)."""
    from cagd_wb.core.intersect.exact import polish, polish_stack
    rng = np.random.default_rng(12)
    H1, H2, S, T, G, ref = [], [], [], [], [], []
    for g in range(8):
        ho = np.concatenate([rng.uniform(-3, 3, (5, 2)), np.ones((5, 1))], axis=1)
        hr = np.concatenate([rng.uniform(-3, 3, (4, 2)), np.ones((4, 1))], axis=1)
        if g % 2:
            w1, w2 = rng.uniform(0.5, 2, 5), rng.uniform(0.5, 2, 4)
            ho, hr = ho * w1[:, None], hr * w2[:, None]
        k = 1 + g % 3
        s, t = rng.uniform(0, 1, k), rng.uniform(0, 1, k)
        s[0] = 0.0 if g == 3 else s[0]
        ref.append(polish(ho, hr, s, t))
        H1.append(np.broadcast_to(ho, (k,) + ho.shape))
        H2.append(np.broadcast_to(hr, (k,) + hr.shape))
        S.append(s), T.append(t), G.append(np.full(k, g))
    s, t = polish_stack(np.concatenate(H1), np.concatenate(H2), np.concatenate(S), np.concatenate(T),
                        np.concatenate(G))
    assert np.array_equal(s, np.concatenate([r[0] for r in ref]))
    assert np.array_equal(t, np.concatenate([r[1] for r in ref]))

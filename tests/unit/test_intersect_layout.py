"""The low-level layout of the intersection engines and the batch's split phase: pieces, cones, screening."""
import numpy as np
from hypothesis import given, strategies as st

from strategies import examples

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.intersect import intersect, intersect_batch
from cagd_wb.core.intersect.layout import at_most_one, evaluate_d1, rational_cone, segment, to_stack
from cagd_wb.core.intersect.split import uniform_pieces
from cagd_wb.core.roots import EPS


@examples(20)
@given(st.integers(0, 2 ** 32 - 1), st.integers(1, 10), st.integers(2, 8))
def test_uniform_pieces_are_the_segments(seed, n, m):
    """The matrix split gives the de Casteljau segments over [k/m, (k+1)/m]. Both are convex combinations of
    the control points with n levels (de Casteljau) or one product of n + 1 terms (the matrix, whose entries
    carry n levels of rounding themselves): a few times 4 n eps of the size 1 (derived: 2 n roundings each)."""
    rng = np.random.default_rng(seed)
    C = rng.uniform(-1, 1, (2, n + 1, 5))
    pieces, owner, lo, hi = uniform_pieces(C, m)
    assert np.array_equal(owner, np.repeat(np.arange(5), m)) and hi[-1] == 1.0 and lo[0] == 0.0
    ref = segment(C[:, :, owner], lo, hi)
    assert np.abs(pieces - ref).max() <= 8 * (n + 1) * EPS


@examples(20)
@given(st.integers(0, 2 ** 32 - 1), st.integers(1, 8))
def test_rational_cone_holds_the_tangents(seed, n):
    """Sampled tangent directions of random rational curves lie in their cone whenever the cone is reported
    (half-width below pi/2); the slack 1e-9 rad is far above the rounding of the angles (a few eps)."""
    rng = np.random.default_rng(seed)
    K = 200
    X = rng.uniform(-1, 1, (2, n + 1, K))
    X[0] += np.linspace(0, 3, n + 1)[:, None]
    W = rng.uniform(0.3, 3.0, (n + 1, K))
    H = np.concatenate([X * W, W[None]], axis=0)
    centre, half = rational_cone(H)
    ok = half < 0.5 * np.pi
    for t in np.linspace(0.0, 1.0, 33):
        _, dx, _ = evaluate_d1(H, np.full(K, t))
        off = np.mod(np.arctan2(dx[1], dx[0]) - centre + np.pi, 2 * np.pi) - np.pi
        assert np.all(np.abs(off[ok]) <= half[ok] + 1e-9)


def test_at_most_one_is_sound_on_random_pairs():
    """Pairs that the cone test passes have at most one intersection on the careful path (the test is a
    certificate; it may refuse pairs with one intersection, never accept one with two)."""
    rng = np.random.default_rng(11)
    for n in (2, 3, 5):
        P = rng.uniform(-1, 1, (60, n + 1, 2))
        Q = rng.uniform(-1, 1, (60, n + 1, 2))
        P[:, :, 0] += np.linspace(0, 2, n + 1)
        Q[:, :, 1] += np.linspace(0, 2, n + 1)
        one = at_most_one(to_stack(P), to_stack(Q))
        for k in np.flatnonzero(one):
            assert intersect(P[k], Q[k]).shape[0] <= 1


def test_batch_of_rational_pieces_matches_the_careful_path():
    """Rational pairs through the split phase (screened by the rational cone) give the careful path's points:
    same count, parameters within 1e-12 (both are polished to rounding; the careful path's compensated polish
    is a few ULP, the batch's plain Newton a few hundred eps at most on these well-conditioned crossings)."""
    rng = np.random.default_rng(5)
    n, count = 3, 40
    x = np.linspace(0, 1, n + 1)
    P = np.stack([np.broadcast_to(x, (count, n + 1)), rng.uniform(-0.5, 0.5, (count, n + 1))], axis=2)
    Q = np.stack([rng.uniform(0, 1, (count, n + 1)), np.broadcast_to(x - 0.5, (count, n + 1))], axis=2)
    wP, wQ = rng.uniform(0.5, 2.0, (count, n + 1)), rng.uniform(0.5, 2.0, (count, n + 1))
    pid, prm = intersect_batch(P, Q, wP, wQ)
    for k in range(count):
        ref = intersect(BezierCurve(P[k], wP[k]), BezierCurve(Q[k], wQ[k]))
        mine = prm[pid == k]
        assert mine.shape == ref.shape and np.allclose(mine, ref, atol=1e-12, rtol=0)

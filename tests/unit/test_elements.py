"""The shared piecewise-Bézier evaluators: against de Casteljau and Cox-de Boor, on ordinary and extreme breaks."""
import numpy as np
from hypothesis import example, given
from hypothesis import strategies as st

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface, basis_matrix, clamped_knots
from cagd_wb.core.elements import Locator, evaluate_pieces
from strategies import examples

EPS = np.finfo(float).eps


@examples(40)
@given(st.lists(st.floats(-1e3, 1e3, allow_nan=False), min_size=2, max_size=12, unique=True),
       st.integers(0, 2 ** 32 - 1))
# make fuzz found: pieces 1e-17 wide beside a piece of width 1 put two breaks into the last bin, whose end
# x0 + size / scale rounded to 0 < x1; the table then promised at most one break there
@example([0.0, 5.551115123125783e-17, 8.326672684688674e-17, -1.0], 0)
def test_locator_equals_searchsorted(raw, seed):
    br = np.sort(np.array(raw))
    x = np.random.default_rng(seed).uniform(br[0], br[-1], 500)
    x = np.concatenate([x, br])  # every break itself: the piece on its right, the last break the last piece
    want = np.clip(np.searchsorted(br, x, side="right") - 1, 0, br.size - 2)
    assert np.array_equal(Locator(br)(x), want)


def test_locator_on_a_subnormal_piece():
    br = np.array([0.0, 5e-324, 0.5, 1.0])
    x = np.array([0.0, 5e-324, 0.25, 0.5, 1.0])
    assert np.array_equal(Locator(br)(x), [0, 1, 1, 2, 2])


@examples(30)
@given(st.integers(1, 7), st.integers(1, 6), st.integers(0, 2 ** 32 - 1))
def test_pieces_equal_de_casteljau(p, pieces, seed):
    rng = np.random.default_rng(seed)
    br = np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 1.0, pieces))])
    nets = rng.uniform(-5, 5, (pieces, p + 1, 3))
    t = rng.uniform(br[0], br[-1], 300)
    got = evaluate_pieces(br, nets, t, order=2)
    e = np.clip(np.searchsorted(br, t, side="right") - 1, 0, pieces - 1)
    for i in range(t.size):
        w = br[e[i] + 1] - br[e[i]]
        u = (t[i] - br[e[i]]) / w
        want = bn.de_casteljau(nets[e[i]], u)
        d1 = bn.de_casteljau(bn.hodograph(nets[e[i]]), u) / w if p >= 1 else 0 * want
        # Both sides evaluate a convex combination of coefficients |P| <= 5: each basis value carries about
        # p + 2 roundings (p powers, a binomial, a product), the sum p + 1 more, de Casteljau p per level:
        # 8 (p+1) eps max|P| covers both. The derivative's coefficients are p (P_i+1 - P_i), |.| <= 10 p,
        # divided by the width w, with twice the rounding count (two bases of degree p-1 and a difference).
        assert np.abs(got[0, i] - want).max() <= 8 * (p + 1) * EPS * 5
        assert np.abs(got[1, i] - d1).max() <= 16 * (p + 1) * EPS * 10 * p / w


def test_curve_and_surface_match_cox_de_boor():
    rng = np.random.default_rng(3)
    k = clamped_knots(3, 9, np.sort(rng.random(5)))
    c = BSplineCurve(3, k, rng.uniform(-1, 1, (9, 2)))
    t = rng.random(1000)
    want = basis_matrix(k, 3, 9, t) @ c.points
    # Cox-de Boor and the Bézier pieces: both backward stable with a basis summing to 1 and |P| <= 1, each
    # about 2p + 2 roundings (p = 3): 32 eps covers the difference of the two
    assert np.abs(c.evaluate(t) - want).max() <= 32 * EPS
    s = BSplineSurface(3, 2, k, clamped_knots(2, 5), rng.uniform(-1, 1, (9, 5, 3)))
    u, v = rng.random(5000), rng.random(5000)  # more points than 24 per patch: the sorted path
    bu = basis_matrix(s.knots_u, 3, 9, u)
    bv = basis_matrix(s.knots_v, 2, 5, v)
    want = np.einsum("mi,mj,ijd->md", bu, bv, s.points)
    # tensor products: the roundings of both directions add (2 x 32 eps)
    assert np.abs(s.evaluate(u, v) - want).max() <= 64 * EPS
    g = np.linspace(0, 1, 37)
    grid = s.evaluate_grid(g, g)
    gu, gv = np.meshgrid(g, g, indexing="ij")
    assert np.abs(grid.reshape(-1, 3) - s.evaluate(gu.ravel(), gv.ravel())).max() <= 64 * EPS

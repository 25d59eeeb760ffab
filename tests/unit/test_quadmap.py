"""Birational quadrilateral maps (seed ch. 21): the seed's example, (21.6), inversion, singularities, meshes."""
from fractions import Fraction as Fr

import numpy as np
import pytest
from hypothesis import assume, given, strategies as st
from hypothesis.extra import numpy as hnp

from cagd_wb.core import quadmap as qm
from cagd_wb.core.quadmap import BirationalQuad, QuadMesh, mesh_weights
from cagd_wb.errors import CagdError, GeometryError, TopologyError

EPS = np.finfo(float).eps
SEED_QUAD = [(0, 0), (12, 0), (8, 6), (12, 4)]
E = (8.0, 4.0)


# ---------------------------------------------------------------- helpers
def tri(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def cross_intersection(p1, p2, p3, p4):
    """Intersection of line p1p2 with line p3p4 by solving the 2x2 system (independent of the module)."""
    a = np.array([[p2[0] - p1[0], p3[0] - p4[0]], [p2[1] - p1[1], p3[1] - p4[1]]], dtype=float)
    lam = np.linalg.solve(a, np.array(p3, float) - np.array(p1, float))
    return np.array(p1, float) + lam[0] * (np.array(p2, float) - np.array(p1, float))


def seed_literal_inverse(quad, pts):
    """(21.8) and (21.10) exactly as printed: axis points by cross products of weighted homogeneous corners."""
    qt = np.hstack([quad.corners, np.ones((4, 1))]) * quad.weights[:, None]
    q00, q10, q01, q11 = qt
    a_s = np.cross(np.cross(q00, q01), np.cross(q10, q11))
    a_t = np.cross(np.cross(q00, q10), np.cross(q01, q11))
    p = np.hstack([pts, np.ones((len(pts), 1))])
    det = lambda a, b: np.cross(a, b) @ p.T  # noqa: E731  |A B P| for every P
    s = det(a_s, q01) / (det(a_s, q01) - det(a_s, q11))
    t = det(a_t, q10) / (det(a_t, q10) - det(a_t, q11))
    return np.stack([s, t], axis=1)


@st.composite
def quads(draw, kinds=("convex",), near_parallelogram=False):
    """A random quad of the given kinds, well shaped (no slivers) so that round trips are ulp-accurate."""
    centre = draw(hnp.arrays(np.float64, 2, elements=st.floats(-1000, 1000)))
    size = draw(st.floats(0.01, 100))
    ang = draw(st.floats(0, 2 * np.pi))
    aspect = draw(st.floats(0.3, 3))
    shear = draw(st.floats(-0.5, 0.5))
    rot = np.array([[np.cos(ang), -np.sin(ang)], [np.sin(ang), np.cos(ang)]])
    lin = rot @ np.array([[1, shear], [0, aspect]]) * size
    if near_parallelogram:
        mag = draw(st.floats(-14, -1))
        jitter = np.zeros((4, 2))
        jitter[3] = draw(hnp.arrays(np.float64, 2, elements=st.floats(-1, 1))) * 10.0 ** mag
    else:
        jitter = draw(hnp.arrays(np.float64, (4, 2), elements=st.floats(-0.45, 0.45)))
    unit = np.array([(0, 0), (1, 0), (0, 1), (1, 1)], float) + jitter
    if "twisted" in kinds and not near_parallelogram and draw(st.booleans()):
        unit = unit[[0, 1, 3, 2]]  # swap Q01 and Q11: a bow tie
    if "concave" in kinds and not near_parallelogram and draw(st.booleans()):
        unit[3] = draw(st.floats(0.15, 0.4)) * np.ones(2) + jitter[3] * 0.2  # pushed inside
    q = centre + (unit - 0.5) @ lin.T
    try:
        kind = qm.classify(q)
    except GeometryError:
        assume(False)
    assume(kind in kinds)
    t = qm.turns(q)
    assume(np.min(np.abs(t)) > 0.05 * size * size)  # no near-collinear triples (tested separately)
    return q


# ---------------------------------------------------------------- the seed's example (Done when)
def test_seed_example_weight_and_preimage():
    quad = BirationalQuad(SEED_QUAD)
    assert quad.weights[[0, 1, 3]].tolist() == [1.0, 1.0, 1.0]
    assert abs(quad.weights[2] - 5 / 3) <= 2 * EPS
    assert qm.rho(SEED_QUAD) == pytest.approx(0.6, rel=1e-15)
    st_ = quad.inverse([E])[0]
    assert np.max(np.abs(st_ - [0.4, 2 / 3])) <= 2 * EPS
    assert np.max(np.abs(quad.forward(0.4, 2 / 3)[0] - E)) <= 4 * EPS * 12


def test_seed_example_bilinear_has_two_preimages():
    roots = qm.bilinear_inverse_roots(SEED_QUAD, np.array([E]))[0]
    got = sorted(map(tuple, np.round(roots, 12)))
    assert got == [(round(1 / 3, 12), 0.75), (2.0, 2.0)]
    for r in roots:
        assert np.allclose(qm.bilinear_forward(SEED_QUAD, r[0], r[1])[0], E, atol=1e-12)
    newton = qm.bilinear_inverse_newton(SEED_QUAD, np.array([E]))[0]
    assert np.allclose(newton, [1 / 3, 0.75], atol=1e-14)


def test_seed_example_inversion_equations_and_axes():
    """s = (3x - 4y)/(36 - 4y) (the seed prints 26, a typo: E must give 2/5) and t = 2y/(20 - x)."""
    quad = BirationalQuad(SEED_QUAD)
    rng = np.random.default_rng(5)
    p = rng.uniform([0, 0], [12, 6], (200, 2))
    x, y = p.T
    want = np.stack([(3 * x - 4 * y) / (36 - 4 * y), 2 * y / (20 - x)], axis=1)
    assert np.max(np.abs(quad.inverse(p) - want)) <= 8 * EPS
    a_s, a_t = quad.axis_points()
    assert np.allclose(a_s[:2] / a_s[2], cross_intersection(*np.array(SEED_QUAD)[[0, 2, 1, 3]]), rtol=1e-14)
    assert np.allclose(a_s[:2] / a_s[2], [12, 9], rtol=1e-14)
    assert np.allclose(a_t[:2] / a_t[2], [20, 0], rtol=1e-14, atol=1e-14)


def test_literal_seed_formulas_agree_with_ours():
    quad = BirationalQuad(SEED_QUAD)
    p = np.random.default_rng(1).uniform([1, 1], [11, 4], (100, 2))
    assert np.allclose(seed_literal_inverse(quad, p), quad.inverse(p), atol=1e-13)


# ---------------------------------------------------------------- (21.6): any three weights, the fourth solved
@given(quads(kinds=("convex", "twisted", "concave")), st.integers(0, 3),
       hnp.arrays(np.float64, 4, elements=st.floats(0.2, 5)))
def test_any_three_weights_fourth_solved(q, k, w):
    quad = BirationalQuad(q, w, solve=k)
    keep = [i for i in range(4) if i != k]
    assert np.array_equal(quad.weights[keep], w[keep])
    t00, t10, t01, t11 = qm.turns(q)
    ww = quad.weights
    assert ww[0] * ww[3] * t01 * t10 == pytest.approx(ww[1] * ww[2] * t00 * t11, rel=1e-13)
    w2 = w.copy()
    w2[k] = np.nan
    assert BirationalQuad(q, w2) == quad


def test_exact_weight_makes_both_equation_pairs_agree():
    """With the (21.6) weight in exact rational arithmetic, (21.8) = (21.9) and (21.10) = (21.11) exactly."""
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = [(Fr(int(a)), Fr(int(b))) for a, b in rng.integers(-20, 20, (4, 2))]
        qf = np.array(q, dtype=float)
        try:
            if qm.classify(qf) != "convex":
                continue
        except GeometryError:
            continue
        q00, q10, q01, q11 = q
        t00, t10, t01, t11 = tri(q01, q00, q10), tri(q00, q10, q11), tri(q11, q01, q00), tri(q10, q11, q01)
        w00, w10, w11 = Fr(1), Fr(rng.integers(1, 5)), Fr(rng.integers(1, 5))
        w01 = w00 * w11 * t01 * t10 / (w10 * t00 * t11)
        p = (Fr(int(rng.integers(-20, 20))), Fr(int(rng.integers(-20, 20))))
        l0, l1, m0, m1 = tri(q00, q01, p), tri(q10, q11, p), tri(q00, q10, p), tri(q01, q11, p)
        s8 = (-w01 * t11) * l0 / ((-w01 * t11) * l0 - (-w11 * t01) * l1)
        s9 = (-w00 * t10) * l0 / ((-w00 * t10) * l0 - (-w10 * t00) * l1)
        t10_ = (w10 * t11) * m0 / ((w10 * t11) * m0 - (w11 * t10) * m1)
        t11_ = (w00 * t01) * m0 / ((w00 * t01) * m0 - (w01 * t00) * m1)
        assert s8 == s9 and t10_ == t11_
        # and the exact inverse is a pre-image: the rational map (21.2) at (s, t) is P
        bs = [(1 - s8) * (1 - t10_), s8 * (1 - t10_), (1 - s8) * t10_, s8 * t10_]
        ws = [w00, w10, w01, w11]
        den = sum(b * w for b, w in zip(bs, ws))
        if den != 0:
            assert tuple(sum(b * w * c[i] for b, w, c in zip(bs, ws, q)) / den for i in range(2)) == p
        # and ours is within a few ulps of it
        quad = BirationalQuad(qf, [float(w00), float(w10), np.nan, float(w11)])
        got = quad.inverse([tuple(map(float, p))])[0]
        if np.all(np.isfinite(got)) and abs(float(s8)) < 10 and abs(float(t10_)) < 10:
            assert abs(got[0] - float(s8)) <= 8 * EPS * max(1, abs(float(s8)))
            assert abs(got[1] - float(t10_)) <= 8 * EPS * max(1, abs(float(t10_)))


def test_full_weights_must_satisfy_21_6():
    with pytest.raises(GeometryError, match=r"\(21\.6\)"):
        BirationalQuad(SEED_QUAD, [1, 1, 1, 1])
    quad = BirationalQuad(SEED_QUAD, [2, 2, 10 / 3, 2])
    assert np.allclose(quad.inverse([E]), [[0.4, 2 / 3]], atol=4 * EPS)


def test_trapezoid_has_rho_one():
    q = [(0, 0), (4, 0), (1, 2), (3, 2)]
    assert qm.rho(q) == pytest.approx(1.0, rel=1e-15)
    assert np.array_equal(BirationalQuad(q).weights, np.ones(4))


# ---------------------------------------------------------------- pencils and round trips
@given(quads(kinds=("convex", "twisted", "concave")), st.floats(-0.5, 1.5))
def test_isoparameter_lines_are_pencils(q, u):
    quad = BirationalQuad(q)
    a_s, a_t = quad.axis_points()
    tt = np.linspace(-0.5, 1.5, 7)
    for pts, axis in ((quad.forward(np.full(7, u), tt), a_s), (quad.forward(tt, np.full(7, u)), a_t)):
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        assume(len(pts) >= 3)
        h = np.hstack([pts - quad.corners.mean(axis=0), np.ones((len(pts), 1))])
        ax = axis.copy()
        ax[:2] -= ax[2] * quad.corners.mean(axis=0)
        # the points and the axis point all lie on one line: rank of [points; axis] is 2
        m = np.vstack([h / np.linalg.norm(h, axis=1, keepdims=True), ax / np.linalg.norm(ax)])
        sv = np.linalg.svd(m, compute_uv=False)
        assert sv[2] <= 1e-9 * sv[0]


# ---------------------------------------------------------------- rounding bounds of forward and inverse
U = EPS / 2  # unit roundoff


def gamma(n):
    """Higham's gamma_n = n u / (1 - n u): the relative error of n roundings."""
    return n * U / (1 - n * U)


def _bernstein_w(quad, s, t):
    b = np.stack([(1 - s) * (1 - t), s * (1 - t), (1 - s) * t, s * t], axis=1)
    return b * quad.weights


def local_corners(quad):
    """The corners the module computes with: (Q - centre) / unit, bit for bit (unit is a power of two)."""
    return (quad.corners - quad.centre) / quad.unit


def forward_condition(quad, s, t):
    """C_f = sum |B_i w_i| (|Q^_i| + |x|) / |W| per coordinate, in local units: the condition number of the
    rational map (21.2) at (s, t) with respect to relative perturbations of its terms."""
    ql = local_corners(quad)
    bw = _bernstein_w(quad, s, t)
    x = (quad.forward(s, t) - quad.centre) / quad.unit
    ab = np.abs(bw)
    return (ab @ np.abs(ql) + ab.sum(axis=1)[:, None] * np.abs(x)) / np.abs(bw.sum(axis=1))[:, None]


def turn_conditions(ql):
    """kappa_i = (|d1x d2y| + |d1y d2x|) / |T_i| for the four turns of local corners ql: the relative error of a
    computed turn is at most gamma_3 kappa_i (two differences, two products, one subtraction on exact corners)."""
    q00, q10, q01, q11 = ql
    out = []
    for a, b, c in ((q01, q00, q10), (q00, q10, q11), (q11, q01, q00), (q10, q11, q01)):
        d1, d2 = b - a, c - a
        out.append((abs(d1[0] * d2[1]) + abs(d1[1] * d2[0])) / abs(d1[0] * d2[1] - d1[1] * d2[0]))
    return np.array(out)


def weight_error(quad, free):
    """Relative error of the solved weight: six operations (solve_weight's (w_a / w_o) w_b (T_c / T_d)
    (T_e / T_f)) and the four computed turns."""
    eps_w = np.zeros(4)
    if free is not None:
        eps_w[free] = gamma(6) + gamma(3) * turn_conditions(local_corners(quad)).sum()
    return eps_w


def inverse_error(quad, p, st_exact, eps_w):
    """First-order bound on |inverse(p) - (s, t)| for the exact pre-image (s, t) of p under the exactly
    birational weights.

    s = N / D with N = a L0(P), D = a L0(P) - b L1(P) on local coordinates P^ = (p - c) / h. With
    Lambda = |l_x P^_x| + |l_y P^_y| + |e_x a_y| + |e_y a_x| (the magnitudes summed in the line function
    |A B P|), the line's coefficients take 3 roundings (differences, c1's products and subtraction), N's and
    D's coefficients one more (a * l), D's subtraction one, the evaluation dx m0 + dy m1 + m2 three and the
    centring of p one: |dN| <= (gamma_8 + e_a) |a| Lambda0, |dD| <= (gamma_9 + e_a) |a| Lambda0 + (gamma_9 +
    e_b) |b| Lambda1, where e_a, e_b are the relative errors of a = -w T (the weight's, the turn's gamma_3
    kappa, one product). Then |ds| <= (|dN| + |s| |dD|) / |D| + u |s| (the division).
    """
    ql = local_corners(quad)
    pl = (p - quad.centre) / quad.unit
    w = quad.weights
    tr = qm.turns(ql)
    kap = turn_conditions(ql)
    eq_s, eq_t = quad.inversion_equations
    # (a, b) = (weight index, turn index) pairs of (21.8)-(21.11); edges (A, B) of L0, L1 (or M0, M1)
    pairs = {"21.8": ((2, 3), (3, 2)), "21.9": ((0, 1), (1, 0)), "21.10": ((1, 3), (3, 1)), "21.11": ((0, 2), (2, 0))}
    sign = {"21.8": -1, "21.9": -1, "21.10": 1, "21.11": 1}
    edges = {"s": ((0, 2), (1, 3)), "t": ((0, 1), (2, 3))}
    out = []
    for eq, which, col in ((eq_s, "s", 0), (eq_t, "t", 1)):
        (wa, ta), (wb, tb) = pairs[eq]
        a, b = sign[eq] * w[wa] * tr[ta], sign[eq] * w[wb] * tr[tb]
        e_a = eps_w[wa] + gamma(3) * kap[ta] + U
        e_b = eps_w[wb] + gamma(3) * kap[tb] + U
        lam, val = [], []
        for i, j in edges[which]:
            e = ql[j] - ql[i]
            a0 = ql[i]
            lam.append(np.abs(e[1] * pl[:, 0]) + np.abs(e[0] * pl[:, 1]) + abs(e[0] * a0[1]) + abs(e[1] * a0[0]))
            val.append(e[0] * (pl[:, 1] - a0[1]) - e[1] * (pl[:, 0] - a0[0]))
        d = a * val[0] - b * val[1]
        dn = (gamma(8) + e_a) * abs(a) * lam[0]
        dd = (gamma(9) + e_a) * abs(a) * lam[0] + (gamma(9) + e_b) * abs(b) * lam[1]
        sx = np.abs(st_exact[:, col])
        out.append((dn + sx * dd) / np.abs(d) + U * sx)
    return np.stack(out, axis=1)


def round_trip_bounds(quad, st_, free):
    """Bounds (first order in u) on |forward(inverse(p)) - p| and on |inverse(p) - (s, t)| for p = forward(s, t).

    - forward: b_i takes 3 roundings, times w_i 1, times Q^_i 1, the sum of four 3: |dH| <= gamma_8 sum |B w Q^|;
      W: gamma_7 sum |B w|; the division 1: |dx| <= gamma_9 C_f (forward_condition); c + h x: u |P|.
    - the solved weight's relative error eps_w moves the forward map off the exactly birational one by
      eps_w C_f.
    - the inverse's error (inverse_error) moves the image by the Jacobian (the map's condition at that point);
      going the other way, the rounding of p moves (s, t) by the inverse Jacobian.
    """
    eps_w = weight_error(quad, free)
    p = quad.forward(*st_.T)
    back_st = quad.inverse(p)
    e_w = eps_w.max()
    fwd_p = quad.unit * (gamma(9) + e_w) * forward_condition(quad, *st_.T) + U * np.abs(p)
    fwd_back = quad.unit * (gamma(9) + e_w) * forward_condition(quad, *back_st.T) + U * np.abs(p)
    d_st = inverse_error(quad, p, st_, eps_w)
    jac = np.abs(quad.jacobian(*st_.T))
    tol_back = fwd_back + jac[:, :, 0] * d_st[:, :1] + jac[:, :, 1] * d_st[:, 1:]
    jinv = np.abs(np.linalg.inv(quad.jacobian(*st_.T)))
    tol_st = d_st + np.einsum("nij,nj->ni", jinv, fwd_p)
    return p, back_st, tol_back, tol_st


@given(quads(kinds=("convex", "twisted", "concave")))
def test_round_trip_inverse_forward(q):
    """forward(inverse(p)) = p and inverse(forward(s, t)) = (s, t) within the counted rounding bounds of
    round_trip_bounds, which hold for every input (to first order in u), not a flat count of ulps.

    Regression: a flat 6 ulps of max|P| on convex quads failed on fresh clones (1.78e-15 > 1.59e-15, and
    2.28e-15 > 2.13e-15 under the fuzz profile on corners (-0.5, -1), (0.5, -1.751), (-0.5, 1),
    (-0.1, -0.0499)): the error of (s, t) is carried by the Jacobian, which a multiple of |P| does not bound.
    """
    quad = BirationalQuad(q)
    st_ = np.random.default_rng(0).uniform(0, 1, (300, 2))
    p = quad.forward(*st_.T)
    ok = np.all(np.isfinite(p), axis=1) & np.all(np.isfinite(quad.jacobian(*st_.T)), axis=(1, 2))
    p, back_st, tol_back, tol_st = round_trip_bounds(quad, st_[ok], qm.default_free_corner(q))
    back = quad.forward(*back_st.T)
    assert np.all(np.abs(back - p) <= tol_back)
    assert np.all(np.abs(back_st - st_[ok]) <= tol_st)


FUZZ_ROUND_TRIP = [
    # found by the fuzz profile (2000 examples) against the flat 6-ulp bound: a convex quad with a long
    # edge Q10 Q11 and a short one, where the Jacobian carries (s, t)'s rounding further than 6 ulps of |P|
    [(-0.5, -1.0), (0.5, -1.7509765625000013), (-0.5, 1.0), (-0.10003471374511663, -0.049874114990232976)],
]


@pytest.mark.parametrize("q", FUZZ_ROUND_TRIP)
def test_round_trip_fuzz_regressions(q):
    test_round_trip_inverse_forward.hypothesis.inner_test(np.array(q))


@given(quads(near_parallelogram=True))
def test_round_trip_near_parallelograms(q):
    """Nearly parallel edges put the axis points near infinity; the inverse never forms them, so the same
    counted bounds hold (they stay within about 80 ulps of (s, t) here)."""
    quad = BirationalQuad(q)
    st_ = np.random.default_rng(1).uniform(0, 1, (300, 2))
    p, back_st, tol_back, tol_st = round_trip_bounds(quad, st_, qm.default_free_corner(q))
    assert np.all(np.abs(quad.forward(*back_st.T) - p) <= tol_back)
    assert np.all(np.abs(back_st - st_) <= tol_st)


@given(quads(kinds=("convex",)))
def test_convex_image_of_square_is_the_quad(q):
    """Positive weights on a convex quad: the inverse of interior points lies in the unit square."""
    quad = BirationalQuad(q)
    assert np.all(quad.weights > 0)
    bary = np.random.default_rng(2).dirichlet(np.ones(4), 200)
    p = bary @ q  # convex combinations of the corners: inside the quad
    st_ = quad.inverse(p)
    assert np.all((st_ >= -1e-12) & (st_ <= 1 + 1e-12))


@given(quads(kinds=("convex", "twisted", "concave")))
def test_jacobian_against_differences(q):
    q = (q - q.mean(axis=0)) / np.max(np.ptp(q, axis=0))  # differences need O(1) coordinates
    quad = BirationalQuad(q)
    st_ = np.random.default_rng(3).uniform(0.1, 0.9, (20, 2))
    h = 1e-6
    fd_s = (quad.forward(st_[:, 0] + h, st_[:, 1]) - quad.forward(st_[:, 0] - h, st_[:, 1])) / (2 * h)
    fd_t = (quad.forward(st_[:, 0], st_[:, 1] + h) - quad.forward(st_[:, 0], st_[:, 1] - h)) / (2 * h)
    jac = quad.jacobian(*st_.T)
    good = np.abs(quad.forward_homogeneous(*st_.T)[:, 2]) > 0.1 * np.max(np.abs(quad.weights))
    scale = np.max(np.abs(jac[good])) if good.any() else 1.0
    assert np.allclose(jac[good, :, 0], fd_s[good], atol=1e-6 * scale)
    assert np.allclose(jac[good, :, 1], fd_t[good], atol=1e-6 * scale)


# ---------------------------------------------------------------- scale and position (issue 11)
SCALE_EXPONENTS = st.integers(-664, 664)  # 2**-664 ~ 1e-200, 2**664 ~ 1e200


@given(quads(kinds=("convex", "twisted", "concave")), SCALE_EXPONENTS)
def test_power_of_two_scale_is_exact(q, k):
    """Scaling the corners by 2**k is exact, and so is everything the map computes from its local frame:
    the same kind, bit-identical weights and inverse, and a forward map scaled by exactly 2**k."""
    a = 2.0 ** k
    quad, big = BirationalQuad(q), BirationalQuad(a * q)
    assert big.kind == quad.kind and np.array_equal(big.weights, quad.weights)
    st_ = np.random.default_rng(7).uniform(0, 1, (50, 2))
    p = quad.forward(*st_.T)
    # (equal_nan: points on the singular line are NaN in both, as the exact-translation test found)
    assert np.array_equal(big.forward(*st_.T), a * p, equal_nan=True)
    assert np.array_equal(big.inverse(a * p), quad.inverse(p), equal_nan=True)
    assert np.array_equal(big.jacobian(*st_.T), a * quad.jacobian(*st_.T), equal_nan=True)
    for x, y in zip(big.axis_points(), quad.axis_points()):  # homogeneous: (a x, a y, w), normalised twice
        z = np.array([a * y[0], a * y[1], y[2]])
        z = z / np.max(np.abs(z))
        assert np.allclose(x, z / np.linalg.norm(z), rtol=0, atol=8 * EPS)


@pytest.mark.parametrize("k", [-664, 5, 664])
def test_power_of_two_scale_twisted_square(k):
    """The twisted square whose singular line runs through sampled points (NaN in both maps): see
    test_exact_translation_fuzz_regression."""
    q = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], float) / 64
    test_power_of_two_scale_is_exact.hypothesis.inner_test(q, k)


@given(quads(kinds=("convex", "twisted", "concave")), st.integers(-2 ** 20, 2 ** 20), st.integers(-2 ** 20, 2 ** 20),
       st.integers(0, 18))
def test_exact_translation_changes_nothing_but_the_sum(q, cx, cy, e):
    """Corners on a grid of 2**-12 moved by a multiple of 2**e (up to 2**38 ~ 3e11): the sums are exact (checked),
    so the local frame is bit-identical (same weights, same inverse of grid points); forward adds the centre
    back with one rounding (c + h x, at most u |P'|), against two for forward(Q) + c (u |P| and u |P + c|)."""
    q = np.round(q * 2.0 ** 12) / 2.0 ** 12
    try:
        quad = BirationalQuad(q)
    except GeometryError:
        assume(False)
    c = np.array([cx, cy], float) * 2.0 ** e
    assume(np.array_equal((q + c) - c, q))
    moved = BirationalQuad(q + c)
    assert moved.kind == quad.kind and np.array_equal(moved.weights, quad.weights)
    st_ = np.random.default_rng(8).uniform(0, 1, (50, 2))
    p = quad.forward(*st_.T)
    pm = moved.forward(*st_.T)
    pc = p + c
    assert np.all(np.abs(pm - pc) <= U * (np.abs(pm) + np.abs(p) + np.abs(pc)))
    g = np.round(p * 2.0 ** 12) / 2.0 ** 12  # grid points near the quad: g + c is exact
    # (NaN on the singular line in both: a twisted square's line A_s A_t runs through its grid points)
    assert np.array_equal(moved.inverse(g + c), quad.inverse(g), equal_nan=True)


def test_exact_translation_fuzz_regression():
    """Found by the fuzz profile: the twisted square (+-1/64) has its singular line through grid points, whose
    inverse is NaN in both frames; NaN != NaN made the comparison fail, not the map."""
    q = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], float) / 64
    test_exact_translation_changes_nothing_but_the_sum.hypothesis.inner_test(q, 0, 0, 0)
    test_exact_translation_changes_nothing_but_the_sum.hypothesis.inner_test(q, 3, -7, 18)


def test_exact_translation_toward_the_origin_fuzz_regression():
    """Found by the fuzz profile: a unit square at (-256.5, -256.5) moved by (0, 172) lands nearer the origin,
    so forward(Q) + c carries the rounding of |P| ~ 256, not of |P + c| ~ 84 (a bound of 3 u |P + c| was wrong)."""
    q = np.array([(-256.5, -256.5), (-255.5, -256.5), (-256.5, -255.5), (-255.5, -255.5)])
    test_exact_translation_changes_nothing_but_the_sum.hypothesis.inner_test(q, 0, 86, 1)


def solved_weight_move(quad, delta):
    """Bound on |d ln w| of the solved weight for corner moves |dQ| <= delta: each turn T = d1 x d2 moves by at
    most 2 delta (|d1|_1 + |d2|_1), and ln w is a signed sum of the four ln |T_i| (21.6). In local units."""
    q00, q10, q01, q11 = local_corners(quad)
    dl = delta / quad.unit
    dlog = 0.0
    for a, b, c in ((q01, q00, q10), (q00, q10, q11), (q11, q01, q00), (q10, q11, q01)):
        d1, d2 = b - a, c - a
        dlog += 2 * dl * (np.abs(d1).sum() + np.abs(d2).sum()) / abs(d1[0] * d2[1] - d1[1] * d2[0])
    return dlog


def corner_perturbation_bound(quad, st_, delta, free):
    """First-order bound on |map_{Q+dQ}(s, t) - map_Q(s, t)| for corner moves |dQ| <= delta (per coordinate),
    with the free weight re-solved by (21.6): the corners move P by sum |B_i w_i| delta / |W|, the solved
    weight (solved_weight_move) by |B_k w_k| |Q_k - P| d(ln w_k) / |W|."""
    q = local_corners(quad)  # in local units: no product of tiny or huge lengths
    dlog = solved_weight_move(quad, delta)
    bw = _bernstein_w(quad, *st_.T)
    p = (quad.forward(*st_.T) - quad.centre) / quad.unit
    w_sum = np.abs(bw.sum(axis=1))[:, None]
    move = np.abs(bw).sum(axis=1)[:, None] * (delta / quad.unit)
    move = move + np.abs(bw[:, free])[:, None] * np.abs(q[free] - p) * dlog
    return quad.unit * move / w_sum


def forward_rounding(quad, st_, free):
    """The forward map's own rounding (round_trip_bounds): unit (gamma_9 + eps_w) C_f + u |P|."""
    e_w = weight_error(quad, free).max()
    return quad.unit * (gamma(9) + e_w) * forward_condition(quad, *st_.T) + U * np.abs(quad.forward(*st_.T))


@pytest.mark.parametrize("a, c", [(1e-200, 0.0), (1e-100, 0.0), (1e100, 0.0), (1e200, 0.0), (1.0, 1e12),
                                  (3.7e-150, 2e-147), (1e150, -1e152), (1e-300, 0.0), (1e300, 0.0)])
def test_issue_scales_and_translations(a, c):
    """The issue's examples: corners x1e-200 were "collinear", x1e+-100 "coefficient vanishes", x1e200 an
    OverflowError, +1e12 "Q00 and Q01 coincide". Now map(a Q + c) = a map(Q) + c to rounding: the corners
    of a Q + c are rounded (delta = 2 u max|a Q + c| per coordinate), which moves the map by at most
    corner_perturbation_bound; both maps round (forward_rounding); a P + c rounds twice more."""
    q = np.array(SEED_QUAD, float)
    quad = BirationalQuad(q)
    qa = a * q + c
    moved = BirationalQuad(qa)
    assert moved.kind == quad.kind and moved.inversion_equations == quad.inversion_equations
    free = qm.default_free_corner(q)
    st_ = np.random.default_rng(9).uniform(0, 1, (200, 2))
    want = a * quad.forward(*st_.T) + c
    delta = 2 * U * np.max(np.abs(qa))
    tol = (corner_perturbation_bound(moved, st_, delta, free) + forward_rounding(moved, st_, free)
           + a * forward_rounding(quad, st_, free) + 2 * U * np.abs(want))
    assert np.all(np.abs(moved.forward(*st_.T) - want) <= tol)
    # the solved weight (21.6): moved by the corners' rounding, plus both solutions' own rounding
    assert abs(moved.weights[free] / quad.weights[free] - 1) <= (solved_weight_move(moved, delta)
                                                                 + weight_error(moved, free)[free]
                                                                 + weight_error(quad, free)[free])
    # the inverse of the moved quad meets its own counted bounds (nothing there depends on a or c)
    p, back_st, tol_back, tol_st = round_trip_bounds(moved, st_, free)
    assert np.all(np.abs(moved.forward(*back_st.T) - p) <= tol_back)
    assert np.all(np.abs(back_st - st_) <= tol_st)
    # and degeneracy is relative to the quad's size: a sliver 1e-9 thick (far above 64 ulps of size**2) is a
    # quad at every scale, while three corners collinear to rounding are collinear at every scale
    sliver = np.array([(0, 0), (1, 0), (0, 1e-9), (1, 2e-9)])
    assert BirationalQuad(a * sliver).kind == "convex"
    assert BirationalQuad(a * np.array([(0, 0), (4, 0), (0, 4), (2, 2)])).kind == "collinear3"


# ---------------------------------------------------------------- special cases (Fig. 21.3, 21.4)
def test_concave_corner_gets_negative_weight():
    q = np.array([(0, 0), (4, 0), (0, 4), (1, 1)], float)
    quad = BirationalQuad(q)
    assert quad.kind == "concave" and quad.weights[3] < 0 and np.all(quad.weights[:3] == 1)
    st_ = np.random.default_rng(3).uniform(0, 1, (100, 2))
    assert np.allclose(quad.inverse(quad.forward(*st_.T)), st_, atol=1e-14)


def test_twisted_quad_positive_weights_and_alternative():
    q = np.array([(0, 0), (4, 0), (4, 3), (0, 2)], float)  # Q01 and Q11 swapped: edges cross
    quad = BirationalQuad(q)
    assert quad.kind == "twisted" and np.all(quad.weights > 0)
    assert int((qm.turns(q) < 0).sum()) == 2
    st_ = np.random.default_rng(4).uniform(0, 1, (100, 2))
    assert np.allclose(quad.inverse(quad.forward(*st_.T)), st_, atol=1e-14)
    alt = BirationalQuad(q, [1, -2, -2, np.nan])  # the seed's w10 = w01 = -2 alternative
    assert alt.weights[3] == pytest.approx(4 / quad.weights[2], rel=1e-14)  # w11 = 4 rho, w01 = 1 / rho
    p = alt.forward(*st_.T)
    assert np.allclose(alt.forward(*alt.inverse(p).T), p, atol=1e-13)


def test_three_collinear_corners_fig_21_3a():
    q = np.array([(0, 0), (4, 0), (0, 4), (2, 2)], float)  # Q11 on the segment Q10 Q01
    quad = BirationalQuad(q)
    assert quad.kind == "collinear3"
    assert quad.weights[3] == 0 and np.all(quad.weights[:3] == 1)
    a_s, a_t = quad.axis_points()
    assert np.allclose(a_s[:2] / a_s[2], q[2]) and np.allclose(a_t[:2] / a_t[2], q[1])
    assert quad.inversion_equations == ("21.9", "21.11")
    st_ = np.random.default_rng(5).uniform(0, 1, (100, 2))
    assert np.allclose(quad.inverse(quad.forward(*st_.T)), st_, atol=1e-14)
    assert np.all(np.isnan(quad.forward(1.0, 1.0)))  # (1, 1) blows up onto the edge Q10 Q01


def test_hanging_vertex_fig_21_3b():
    q = np.array([(0, 0), (2, 0), (0, 4), (4, 0.0)], float)
    q[3] = (4, 3)
    q[1] = (2, 1.5)  # Q10 on the segment Q00 Q11
    quad = BirationalQuad(q)
    assert quad.kind == "collinear3" and quad.weights[1] == 0
    st_ = np.random.default_rng(6).uniform(0.01, 1, (100, 2))
    p = quad.forward(*st_.T)
    assert np.allclose(quad.forward(*quad.inverse(p).T), p, atol=1e-13)


# ---------------------------------------------------------------- singular line and blow-up point (§21.3)
def test_points_on_singular_line_are_flagged():
    quad = BirationalQuad(SEED_QUAD)
    a_s, a_t = np.array([12.0, 9.0]), np.array([20.0, 0.0])
    k = np.arange(-16, 25)[:, None] / 8.0
    on = a_s + k * (a_t - a_s)  # exactly representable points of the line A_s A_t
    st_, flag = quad.inverse(on, return_singular=True)
    assert flag.all() and np.isnan(st_).all()
    assert quad.is_singular(np.vstack([a_s, a_t])).all()
    off = on + np.array([1e-6, 1e-6])  # (not along y = 9 or x = 20, where s or t is infinite)
    st_, flag = quad.inverse(off, return_singular=True)
    assert not flag.any() and np.isfinite(st_).all()
    assert np.allclose(quad.forward(*st_.T), off, atol=1e-6)
    line = quad.singular_line()
    assert np.allclose(np.hstack([on, np.ones((len(on), 1))]) @ line, 0, atol=1e-14)


def test_blocked_inverse_equals_point_by_point():
    """The inverse runs in blocks of ``qm.INVERSE_BLOCK`` points and skips the singular-line test where the
    points' box is clear of the line: over 2.5 blocks, with singular, non-finite and ordinary points in
    different blocks, every (s, t) and flag equals that of the point inverted alone (the same arithmetic,
    so the comparison is exact)."""
    quad = BirationalQuad(SEED_QUAD)
    n = int(2.5 * qm.INVERSE_BLOCK)
    rng = np.random.default_rng(12)
    pts = quad.forward(*rng.uniform(-0.5, 1.5, (2, n)))
    a_s, a_t = np.array([12.0, 9.0]), np.array([20.0, 0.0])
    on = a_s + (np.arange(-8, 9)[:, None] / 8.0) * (a_t - a_s)  # exactly on the singular line
    pts[qm.INVERSE_BLOCK + 3: qm.INVERSE_BLOCK + 3 + len(on)] = on
    pts[5] = [np.nan, 1.0]
    pts[-2] = [np.inf, 0.0]
    st_, flag = quad.inverse(pts, return_singular=True)
    assert st_.shape == (n, 2) and flag.shape == (n,)
    assert flag[qm.INVERSE_BLOCK + 3: qm.INVERSE_BLOCK + 3 + len(on)].all() and flag[5] and flag[-2]
    picks = np.concatenate([np.arange(0, n, 97), [5, n - 2], np.arange(qm.INVERSE_BLOCK, qm.INVERSE_BLOCK + 30)])
    for i in picks:
        one, one_flag = quad.inverse(pts[i], return_singular=True)
        assert np.array_equal(one[0], st_[i], equal_nan=True) and one_flag[0] == flag[i], i


def test_blowup_point_and_axis_preimages():
    quad = BirationalQuad(SEED_QUAD)
    s_hat, t_hat = quad.blowup_point()
    h = quad.forward_homogeneous(s_hat, t_hat)[0]
    assert np.max(np.abs(h)) <= 1e-13 * 12
    u = np.linspace(-1, 2, 9)
    assert np.allclose(quad.forward(u, np.full_like(u, t_hat)), [[12, 9]] * 9, atol=1e-11)  # pre-image of A_s
    assert np.allclose(quad.forward(np.full_like(u, s_hat), u), [[20, 0]] * 9, atol=1e-11)  # pre-image of A_t


@given(quads(kinds=("convex", "twisted", "concave")))
def test_singular_line_random(q):
    quad = BirationalQuad(q)
    line = quad.singular_line()
    a_s, a_t = quad.axis_points()
    assert abs(line @ a_s) <= 1e-9 and abs(line @ a_t) <= 1e-9
    st_ = quad.inverse(quad.forward(*np.random.default_rng(1).uniform(0, 1, (50, 2)).T), return_singular=True)
    assert not st_[1].any() or quad.kind != "convex"


# ---------------------------------------------------------------- affine weights (21.12), (21.13)
@given(quads(kinds=("convex", "twisted", "concave")))
def test_affine_weights(q):
    w = BirationalQuad.affine_weights(q)
    qh = np.hstack([q, np.ones((4, 1))])
    twist = w[0] * qh[0] - w[1] * qh[1] - w[2] * qh[2] + w[3] * qh[3]  # (21.12)
    assert np.max(np.abs(twist)) <= 1e-12 * np.max(np.abs(qh))
    quad = BirationalQuad.affine(q)  # (21.13) satisfies (21.6): the constructor checks it
    h = quad.forward_homogeneous([0, 1, 0, 1], [0, 0, 1, 1])
    assert np.max(np.abs(h[0] - h[1] - h[2] + h[3])) <= 1e-12 * np.max(np.abs(h))
    st_ = np.random.default_rng(2).uniform(0, 1, (50, 2))
    p = quad.forward(*st_.T)
    assert np.allclose(quad.forward(*quad.inverse(p).T), p, atol=1e-12 * np.max(np.abs(p)))


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("corners, match", [
    ([(0, 0), (0, 0), (0, 1), (1, 1)], "coincide"),
    ([(0, 0), (1, 1), (2, 2), (3, 3)], "collinear"),
    ([(0, 0), (1, np.nan), (0, 1), (1, 1)], "non-finite"),
    ([(0, 0), (1, np.inf), (0, 1), (1, 1)], "non-finite"),
    ([(0, 0), (1, 0), (0, 1)], "shape"),
])
def test_bad_corners(corners, match):
    with pytest.raises(GeometryError, match=match):
        BirationalQuad(corners)


def test_bad_weights():
    with pytest.raises(GeometryError, match="shape"):
        BirationalQuad(SEED_QUAD, [1, 1, 1])
    with pytest.raises(GeometryError, match="finite"):
        BirationalQuad(SEED_QUAD, [1, np.nan, np.nan, 1])
    with pytest.raises(GeometryError, match="corner"):
        BirationalQuad(SEED_QUAD, solve="22")
    with pytest.raises(GeometryError, match="cannot be solved"):
        BirationalQuad([(0, 0), (4, 0), (0, 4), (2, 2)], solve="01")  # collinear Q11: only w11 is solvable
    with pytest.raises(GeometryError, match="shape"):
        BirationalQuad(SEED_QUAD).inverse(np.zeros((3, 4)))


def test_nan_point_is_nan_and_flagged():
    st_, flag = BirationalQuad(SEED_QUAD).inverse([(np.nan, 1.0), E], return_singular=True)
    assert np.isnan(st_[0]).all() and flag.tolist() == [True, False]
    assert issubclass(GeometryError, CagdError)


def test_immutable():
    quad = BirationalQuad(SEED_QUAD)
    with pytest.raises(ValueError):
        quad.weights[0] = 2.0
    with pytest.raises(AttributeError):
        quad.extra = 1


# ---------------------------------------------------------------- quad meshes (§21.5)
def grid_mesh(rng, m=3, n=4, jitter=0.25):
    xs, ys = np.meshgrid(np.arange(m + 1, dtype=float), np.arange(n + 1, dtype=float), indexing="ij")
    v = np.stack([xs.ravel(), ys.ravel()], axis=1) + rng.uniform(-jitter, jitter, ((m + 1) * (n + 1), 2))
    idx = lambda i, j: i * (n + 1) + j  # noqa: E731
    f = [(idx(i, j), idx(i + 1, j), idx(i, j + 1), idx(i + 1, j + 1)) for i in range(m) for j in range(n)]
    return v, np.array(f)


@given(st.integers(0, 2 ** 32 - 1), st.integers(1, 4), st.integers(1, 4))
def test_mesh_weights_satisfy_21_6_and_are_c0(seed, m, n):
    v, f = grid_mesh(np.random.default_rng(seed), m, n)
    w = mesh_weights(v, f)
    mesh = QuadMesh(v, f, w)  # every quad's constructor checks (21.6)
    assert np.all(w > 0)
    # C0: a quad and its right neighbour give the same points along their shared edge
    u = np.linspace(0, 1, 11)
    for i in range(m - 1):
        for j in range(n):
            a, b = i * n + j, (i + 1) * n + j
            pa = mesh.forward(a, np.ones_like(u), u)
            pb = mesh.forward(b, np.zeros_like(u), u)
            assert np.max(np.abs(pa - pb)) <= 16 * EPS * np.max(np.abs(v))


def test_mesh_inverse_point_location():
    rng = np.random.default_rng(9)
    v, f = grid_mesh(rng, 3, 3)
    mesh = QuadMesh(v, f)
    k = rng.integers(0, len(f), 400)
    st_ = rng.uniform(0.001, 0.999, (400, 2))
    p = mesh.forward(k, st_[:, 0], st_[:, 1])
    quad, back = mesh.inverse(p)
    assert np.array_equal(quad, k)
    assert np.max(np.abs(back - st_)) <= 1e-13
    quad, back = mesh.inverse([(-5.0, -5.0), (100.0, 0.0)])
    assert quad.tolist() == [-1, -1] and np.isnan(back).all()


def test_mesh_grown_one_quad_at_a_time_keeps_free_weights():
    """Growing: the first quad has three weights 1; each later quad adds at most one non-unit weight."""
    v, f = grid_mesh(np.random.default_rng(4), 2, 2)
    w = mesh_weights(v, f)
    assert (np.abs(w - 1) > 1e-15).sum() <= len(f)


def test_mesh_bad_input():
    v, f = grid_mesh(np.random.default_rng(1), 2, 2)
    with pytest.raises(TopologyError, match="repeats"):
        mesh_weights(v, np.array([[0, 1, 1, 4]]))
    with pytest.raises(TopologyError, match="outside"):
        mesh_weights(v, np.array([[0, 1, 3, 99]]))
    with pytest.raises(GeometryError, match="quad 0"):
        mesh_weights(np.array([(0, 0), (1, 0), (2, 0), (3, 0.0)]), np.array([[0, 1, 2, 3]]))
    with pytest.raises(TopologyError, match="closes a cycle"):
        mesh_weights(v, np.vstack([f, [[0, 6, 2, 8]]]))  # the outer quad: all four weights already fixed


# ---------------------------------------------------------------- image warping
def test_warp_image_is_inverse_texture_mapping():
    quad = BirationalQuad(SEED_QUAD)
    tex = np.zeros((8, 8, 4))
    tex[..., 0] = np.arange(8)[None, :]  # red = column, so red encodes u
    tex[..., 3] = 255
    img = qm.warp_image(quad, tex, (0, 0, 12, 6), (60, 120))
    centres = qm.pixel_centres((0, 0, 12, 6), (60, 120))
    st_ = quad.inverse(centres)
    inside = np.all((st_ >= 0) & (st_ <= 1), axis=1)
    alpha = img[..., 3].ravel()
    assert np.allclose(alpha[inside], 255, rtol=0, atol=1e-9) and np.all(alpha[~inside] == 0)
    assert np.allclose(img[..., 0].ravel()[inside], st_[inside, 0] * 7, atol=1e-9)  # bilinear of a linear ramp


def test_warp_mesh_uses_point_location():
    v, f = grid_mesh(np.random.default_rng(2), 2, 2, jitter=0.1)
    mesh = QuadMesh(v, f)
    uv = np.array([[[i / 2, j / 2], [(i + 1) / 2, (j + 1) / 2]] for i in range(2) for j in range(2)])
    tex = np.ones((4, 4, 4)) * 255
    img = qm.warp_image_mesh(mesh, tex, (-0.5, -0.5, 2.5, 2.5), (30, 30), uv)
    k, _ = mesh.inverse(qm.pixel_centres((-0.5, -0.5, 2.5, 2.5), (30, 30)))
    assert np.array_equal(img[..., 3].ravel() > 0, k >= 0)

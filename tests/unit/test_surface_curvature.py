"""Surface curvatures (§15.9): analytic surfaces, corner formulas (15.54)-(15.60), implicit (15.61)-(15.62)."""
import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from strategies import examples
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineSurface, clamped_knots
from cagd_wb.core import surface_curvature as sc
from cagd_wb.errors import GeometryError, DegreeError

EPS = np.finfo(float).eps
ETA = np.finfo(float).smallest_subnormal


def torus_derivatives(u, v, big=3.0, small=1.0):
    """Analytic derivatives of the torus ((R + r cos v) cos u, (R + r cos v) sin u, r sin v)."""
    cu, su, cv, sv = np.cos(u), np.sin(u), np.cos(v), np.sin(v)
    rho = big + small * cv
    ru = np.stack([-rho * su, rho * cu, 0 * u], 1)
    rv = np.stack([-small * sv * cu, -small * sv * su, small * cv], 1)
    ruu = np.stack([-rho * cu, -rho * su, 0 * u], 1)
    ruv = np.stack([small * sv * su, -small * sv * cu, 0 * u], 1)
    rvv = np.stack([-small * cv * cu, -small * cv * su, -small * sv], 1)
    return ru, rv, ruu, ruv, rvv


def test_torus_principal_curvatures():
    u, v = np.meshgrid(np.linspace(0, 6, 7), np.linspace(0.1, 6.2, 9))
    u, v = u.ravel(), v.ravel()
    big, small = 3.0, 1.0
    K, H, k1, k2 = sc.curvatures_from_derivatives(*torus_derivatives(u, v, big, small))
    # ru x rv points outward: the surface bends away from it, tube curvature -1/r, the other -cos v/rho.
    along = np.cos(v) / (big + small * np.cos(v))
    expect_hi = np.maximum(-1 / small, -along)
    expect_lo = np.minimum(-1 / small, -along)
    # A few tens of roundings in the derivatives and the 2x2 eigenproblem: 64 eps relative to 1/r.
    tol = 64 * EPS / small
    assert np.allclose(k1, expect_hi, rtol=0, atol=tol)
    assert np.allclose(k2, expect_lo, rtol=0, atol=tol)
    assert np.allclose(K, along / small, rtol=0, atol=tol)
    assert np.allclose(H, -0.5 * (along + 1 / small), rtol=0, atol=tol)


def test_torus_principal_directions_are_the_coordinate_lines():
    u = np.array([0.3, 1.2, 2.5])
    v = np.array([0.4, 2.0, 4.0])
    d = torus_derivatives(u, v)
    d1, d2 = sc.principal_directions(*d)
    ru, rv = d[0], d[1]
    # Outward normal: tube curvature -1 is the smaller one (|cos v/(3+cos v)| < 1): d1 follows r_u, d2 r_v.
    t1 = ru / np.linalg.norm(ru, axis=1, keepdims=True)
    t2 = rv / np.linalg.norm(rv, axis=1, keepdims=True)
    # sin of the angle: rounding (~16 eps) over the eigen-gap, which is >= 1 - 1/2 here.
    assert np.all(np.linalg.norm(np.cross(d1, t1), axis=1) < 64 * EPS)
    assert np.all(np.linalg.norm(np.cross(d2, t2), axis=1) < 64 * EPS)


def test_umbilic_keeps_digits():
    """On a sphere k1 = k2; the hypot form gives them to rounding where H +- sqrt(H^2 - K) keeps half."""
    t = np.array([0.3, 0.9])
    s = np.array([0.5, 1.7])
    # Sphere radius 2 in spherical coordinates (theta=t, phi=s).
    r = 2.0
    st_, ct, ss, cs = np.sin(t), np.cos(t), np.sin(s), np.cos(s)
    x_t = r * np.stack([ct * cs, ct * ss, -st_], 1)
    x_s = r * np.stack([-st_ * ss, st_ * cs, 0 * t], 1)
    x_tt = r * np.stack([-st_ * cs, -st_ * ss, -ct], 1)
    x_ts = r * np.stack([-ct * ss, ct * cs, 0 * t], 1)
    x_ss = r * np.stack([-st_ * cs, -st_ * ss, 0 * t], 1)
    K, H, k1, k2 = sc.curvatures_from_derivatives(x_t, x_s, x_tt, x_ts, x_ss)
    # x_t x x_s points outward: the sphere bends away from the normal, curvatures -1/r.
    assert np.allclose([k1, k2], -1 / r, rtol=64 * EPS, atol=0)
    assert np.allclose(K, 1 / r ** 2, rtol=64 * EPS, atol=0)


def term_scale(ru, rv, ruu, ruv, rvv, floor=0.0):
    """Size of the terms that cancel in L, M, N / (EG - F^2): sum |second partials| / min |first partial|^2.

    ``floor``: what the second partials' own rounding is relative to, when they nearly vanish (a flat
    rational patch): their homogeneous terms, ~ degree^2 max|P| (weights near 1)."""
    second = sum(np.linalg.norm(x, axis=1) for x in (ruu, ruv, ruv, rvv)) + floor
    first = np.minimum(np.linalg.norm(ru, axis=1), np.linalg.norm(rv, axis=1))
    return second / first ** 2


def random_patch(draw_z, n, m, weights=None):
    g = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1.3, m + 1), indexing="ij")
    pts = np.stack([g[0] + 0.1 * g[1], g[1], draw_z], axis=2)
    return BezierSurface(pts, weights)


@examples(40)
@given(st.integers(2, 5), st.integers(2, 5), st.data())
def test_corner_formula_matches_derivatives(n, m, data):
    z = data.draw(hnp.arrays(np.float64, (n + 1, m + 1), elements=st.floats(-1, 1)))
    w = data.draw(hnp.arrays(np.float64, (n + 1, m + 1), elements=st.floats(0.3, 3)))
    patch = random_patch(z, n, m, w)
    K, H = sc.corner_curvatures(patch.points, w)
    d = patch.derivatives(np.array([0.0]), np.array([0.0]), 2)
    Kd, Hd, k1, k2 = sc.curvatures_from_derivatives(d[1, 0], d[0, 1], d[2, 0], d[1, 1], d[0, 2])
    # Two ways through a few dozen roundings each, relative to the size of the terms that cancel
    # (term_scale >= max|k|); the first fundamental form's condition (angle between a and b >= ~37 deg
    # here) stays below 4, which the factor 1e3 covers.
    scale = term_scale(d[1, 0], d[0, 1], d[2, 0], d[1, 1], d[0, 2], (n + m) ** 2 * np.abs(patch.points).max())[0]
    assert abs(K - Kd[0]) <= 1e3 * EPS * scale ** 2
    assert abs(H - Hd[0]) <= 1e3 * EPS * scale


def triangle_index(n):
    return [(i, j, n - i - j) for i in range(n + 1) for j in range(n + 1 - i)]


def triangle_derivatives_at_corner(points, weights, n):
    """First and second partials at (u, v) = (0, 0) of (15.58) by a finite sum over its Bernstein terms.

    Exact polynomial differentiation of B_ijk = n!/(i!j!k!) u^i v^j (1-u-v)^k, homogeneous then quotient.
    """
    from math import comb, factorial
    hp = np.hstack([points * weights[:, None], weights[:, None]])

    def db(i, j, k, a, b):
        # d^(a+b)/du^a dv^b of u^i v^j w^k (w = 1-u-v) at 0: only terms with u, v exponents exhausted.
        # expand: u^i v^j w^k; at u=v=0 need a >= i, b >= j; d/du of w^k gives -k w^(k-1).
        if a < i or b < j:
            return 0.0
        ra, rb = a - i, b - j          # derivatives falling on w
        if ra + rb > k:
            return 0.0
        c = comb(a, i) * factorial(i) * comb(b, j) * factorial(j)   # Leibniz: i! from u^i, j! from v^j
        c *= factorial(k) / factorial(k - ra - rb) * (-1.0) ** (ra + rb)
        return c

    out = {}
    for (a, b) in [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)]:
        acc = np.zeros(4)
        for r, (i, j, k) in enumerate(triangle_index(n)):
            coef = factorial(n) / (factorial(i) * factorial(j) * factorial(k))
            acc += coef * db(i, j, k, a, b) * hp[r]
        out[a, b] = acc
    from cagd_wb.core.rational import surface_derivatives
    hd = np.zeros((3, 3, 1, 4))
    for (a, b), val in out.items():
        hd[a, b, 0] = val
    d = surface_derivatives(hd)
    return d[1, 0], d[0, 1], d[2, 0], d[1, 1], d[0, 2]


@examples(40)
@given(st.integers(2, 5), st.data())
def test_triangular_corner_formula_matches_derivatives(n, data):
    idx = triangle_index(n)
    z = data.draw(hnp.arrays(np.float64, (len(idx),), elements=st.floats(-1, 1)))
    w = data.draw(hnp.arrays(np.float64, (len(idx),), elements=st.floats(0.3, 3)))
    pts = np.array([[i / n + 0.2 * j / n, j / n, zz] for (i, j, _), zz in zip(idx, z)])
    K, H = sc.triangular_corner_curvatures(pts, n, w)
    d = triangle_derivatives_at_corner(pts, w, n)
    Kd, Hd, k1, k2 = sc.curvatures_from_derivatives(*d)
    scale = term_scale(*d, floor=(2 * n) ** 2 * np.abs(pts).max())[0]
    # As in the tensor-product case: a few dozen roundings each way, relative to term_scale.
    assert abs(K - Kd[0]) <= 1e3 * EPS * scale ** 2
    assert abs(H - Hd[0]) <= 1e3 * EPS * scale


def test_implicit_sphere_and_torus():
    # Torus (x^2+y^2+z^2+R^2-r^2)^2 - 4R^2(x^2+y^2) at parametric points; compare K with the parametric one.
    big, small = 3.0, 1.0
    u = np.array([0.2, 1.0, 2.0, 4.0])
    v = np.array([0.3, 1.5, 2.8, 5.0])
    rho = big + small * np.cos(v)
    x, y, z = rho * np.cos(u), rho * np.sin(u), small * np.sin(v)
    q = x * x + y * y + z * z + big ** 2 - small ** 2
    grad = np.stack([4 * q * x - 8 * big ** 2 * x, 4 * q * y - 8 * big ** 2 * y, 4 * q * z], 1)
    hess = np.empty((u.size, 3, 3))
    c = np.stack([x, y, z], 1)
    for a in range(3):
        for b in range(3):
            hess[:, a, b] = 8 * c[:, a] * c[:, b] + (4 * q if a == b else 0) - (8 * big ** 2 if a == b < 2 else 0)
    K, H = sc.implicit_curvatures(grad, hess)
    Kp, Hp, _, _ = sc.curvatures_from_derivatives(*torus_derivatives(u, v, big, small))
    # |K| <= 1, |H| <= 1 here; the formulas sum ~20 products of quantities ~ 1e3: 1e4 eps covers it.
    assert np.allclose(K, Kp, rtol=0, atol=1e4 * EPS)
    assert np.allclose(np.abs(H), np.abs(Hp), rtol=0, atol=1e4 * EPS)
    ks, hs = sc.implicit_curvatures([[0, 0, 2.0]], np.diag([2.0, 2, 2]))
    assert np.allclose([ks[0], hs[0]], [1.0, 1.0], rtol=4 * EPS, atol=0)


def test_bspline_curvatures_method_agrees_with_module():
    rng = np.random.default_rng(7)
    g = np.meshgrid(np.linspace(0, 1, 5), np.linspace(0, 1, 6), indexing="ij")
    pts = np.stack([g[0], g[1], rng.uniform(-0.3, 0.3, g[0].shape)], 2)
    s = BSplineSurface(3, 3, clamped_knots(3, 5), clamped_knots(3, 6), pts)
    u, v = rng.uniform(0, 1, 30), rng.uniform(0, 1, 30)
    got = s.curvatures(u, v)
    d2 = s.derivatives(u, v, 2)
    want = sc.curvatures_from_derivatives(d2[1, 0], d2[0, 1], d2[2, 0], d2[1, 1], d2[0, 2])
    for a, b in zip(got, want):
        assert np.array_equal(a, b)
    # And against the Cox-de Boor derivatives: a few hundred roundings relative to max|k| (~20 here).
    d = s.derivatives(u, v, 2)
    slow = sc.curvatures_from_derivatives(d[1, 0], d[0, 1], d[2, 0], d[1, 1], d[0, 2])
    scale = np.maximum(np.abs(slow[2]), np.abs(slow[3]))
    for a, b, power in zip(got, slow, (2, 1, 1, 1)):
        assert np.all(np.abs(a - b) <= 1e3 * EPS * scale ** power)
    k, h, k1, k2 = got
    assert np.all(k1 >= k2)


def test_bad_input():
    flat = np.zeros((3, 3, 3))
    with pytest.raises(GeometryError, match="points: the corner points"):
        sc.corner_curvatures(flat)
    with pytest.raises(GeometryError, match="points: must have shape"):
        sc.corner_curvatures(np.zeros((3, 3, 2)))
    with pytest.raises(GeometryError, match="weights"):
        sc.corner_curvatures(np.random.rand(3, 3, 3), np.zeros((3, 3)))
    with pytest.raises(GeometryError, match="points: a degree-2 triangular patch has 6"):
        sc.triangular_corner_curvatures(np.random.rand(5, 3), 2)
    with pytest.raises(DegreeError, match="degree"):
        sc.triangular_corner_curvatures(np.random.rand(6, 3), 0)
    with pytest.raises(GeometryError, match="gradient: vanishes at point 0"):
        sc.implicit_curvatures([[0, 0, 0]], np.eye(3))
    with pytest.raises(GeometryError, match="hessian: must have shape"):
        sc.implicit_curvatures([[0, 0, 1]], np.eye(2))
    e = np.array([[1.0, 0, 0]])
    with pytest.raises(GeometryError, match="S_u x S_v vanishes at point 0"):
        sc.curvatures_from_derivatives(e, e, e, e, e)
    with pytest.raises(GeometryError, match="derivatives S_vv: has 2 rows"):
        sc.curvatures_from_derivatives(e, e, e, e, np.ones((2, 3)))
    s = BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], np.zeros((2, 2, 2)))
    with pytest.raises(GeometryError, match="curvatures: the surface must be 3-D"):
        s.curvatures(0.5, 0.5)


def test_tspline_curvatures_equal_the_bspline_they_refine():
    """surface_curvatures takes T-splines too (their derivatives come as a tuple); local refinement keeps
    the surface, so its curvatures equal those of the B-spline it started from."""
    from cagd_wb.core.tspline.samples import edge_point, random_bspline
    from cagd_wb.core.tspline.surface import TSpline
    rng = np.random.default_rng(8)
    bs = random_bspline(rng, 6, 6, rational=True)
    ts = TSpline.from_bspline(bs)
    for _ in range(3):
        ts = ts.insert([edge_point(rng, ts)])
    (s0, s1), (t0, t1) = ts.domain()
    (a, b), (c, d) = bs.domain
    x, y = rng.uniform(0.05, 0.95, 20), rng.uniform(0.05, 0.95, 20)
    got = sc.surface_curvatures(ts, s0 + x * (s1 - s0), t0 + y * (t1 - t0))
    want = bs.curvatures(a + x * (b - a), c + y * (d - c))
    scale = np.maximum(np.abs(want[2]), np.abs(want[3]))
    # Two evaluation paths (T-spline extraction vs B-spline basis) of a rational surface with weights in
    # [0.5, 2]: ~1e3 roundings through the quotient rule and the shape operator, relative to max|k|.
    for g, w, power in zip(got, want, (2, 1, 1, 1)):
        assert np.all(np.abs(g - w) <= 1e3 * EPS * scale ** power)


@examples(30)
@given(st.integers(1, 4), st.integers(1, 4), st.booleans(), st.data())
def test_fast_bspline_derivatives_equal_cox_de_boor(p, q, rational, data):
    """``BSplineSurface.derivatives`` (through the Bézier patches) against Cox-de Boor basis derivatives."""
    from strategies import knot_vectors
    from cagd_wb.core.bspline import basis_matrix
    from cagd_wb.core.rational import surface_derivatives
    nu, nv = data.draw(st.integers(p + 1, p + 4)), data.draw(st.integers(q + 1, q + 4))
    ku, kv = data.draw(knot_vectors(p, nu)), data.draw(knot_vectors(q, nv))
    pts = data.draw(hnp.arrays(np.float64, (nu, nv, 3), elements=st.floats(-2, 2)))
    w = data.draw(hnp.arrays(np.float64, (nu, nv), elements=st.floats(0.5, 2))) if rational else None
    surf = BSplineSurface(p, q, ku, kv, pts, w)
    u = np.array(data.draw(st.lists(st.floats(0, 1), min_size=5, max_size=5)))
    v = np.array(data.draw(st.lists(st.floats(0, 1), min_size=5, max_size=5)))
    d = surf.derivatives(u, v, 2)
    fast = (d[1, 0], d[0, 1], d[2, 0], d[1, 1], d[0, 2])
    h = surf.homogeneous() if rational else pts
    cdb = np.zeros((3, 3, u.size, h.shape[2]))
    for k in range(3):
        for l in range(3 - k):
            cdb[k, l] = np.einsum("mi,mj,ijd->md", basis_matrix(ku, p, nu, u, k), basis_matrix(kv, q, nv, v, l), h)
    if rational:
        cdb = surface_derivatives(cdb)
    ref = (cdb[1, 0], cdb[0, 1], cdb[2, 0], cdb[1, 1], cdb[0, 2])
    # Two exact-arithmetic-equal evaluations: Bézier extraction (knot insertion) + Bernstein vs Cox-de Boor.
    # A derivative of order (k, l) rounds like |P| (p/h_u)^k (q/h_v)^l, h the shortest nonempty spans (its
    # basis functions carry those factors and cancel), or like the derivative itself if larger; ~1e3
    # roundings through extraction, bases and, when rational, the quotient rule with weights in [0.5, 2].
    hu, hv = (np.min(np.diff(np.unique(k))) for k in (ku, kv))
    for a, b, (k, l) in zip(fast, ref, [(1, 0), (0, 1), (2, 0), (1, 1), (0, 2)]):
        factor = (p / hu) ** k * (q / hv) ** l
        size = max(np.abs(b).max(), np.abs(pts).max() * factor)
        # ETA: each rounding also errs by up to the smallest subnormal (subnormal nets underflow).
        assert np.all(np.abs(a - b) <= 1e3 * (EPS * size + ETA * factor) * (16 if rational else 1))

"""Triangular Bézier patches: de Casteljau vs the Bernstein sum (15.58), derivatives, subdivision,
elevation, conversion to a tensor-product patch, corner curvature, bad input."""
import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from strategies import examples
from cagd_wb.core.triangular import TriangularBezier, triangle_indices
from cagd_wb.errors import DomainError, GeometryError, DegreeError

EPS = np.finfo(float).eps
# Underflow: each rounding errs by at most EPS |x| + ETA (the smallest subnormal), for subnormal inputs too.
ETA = np.finfo(float).smallest_subnormal


@st.composite
def patches(draw, n_max=6, rational=None, dim=3):
    n = draw(st.integers(1, n_max))
    count = (n + 1) * (n + 2) // 2
    pts = draw(hnp.arrays(np.float64, (count, dim), elements=st.floats(-10, 10)))
    rat = draw(st.booleans()) if rational is None else rational
    w = draw(hnp.arrays(np.float64, (count,), elements=st.floats(0.2, 5.0))) if rat else None
    return TriangularBezier(pts, w)


@st.composite
def barycentric(draw, count=6):
    raw = draw(hnp.arrays(np.float64, (count, 3), elements=st.floats(0, 1)))
    raw[:, 2] = 1.0
    raw = raw / raw.sum(axis=1, keepdims=True)
    raw[:, 2] = 1.0 - raw[:, 0] - raw[:, 1]
    return np.clip(raw, 0, None)


def error_scale(patch):
    """Rounding scale: de Casteljau and the Bernstein sum each take convex combinations of homogeneous
    points; with weight ratio rho = max w / min w the projection multiplies the error by at most rho."""
    w = np.ones(patch.points.shape[0]) if patch.weights is None else patch.weights
    return np.abs(patch.points).max() * (w.max() / w.min())


@examples(50)
@given(patches(), barycentric())
def test_de_casteljau_equals_bernstein_sum(patch, b):
    a = patch.evaluate(b)
    c = patch.evaluate_bernstein(b)
    # n de Casteljau levels of 3-term convex combinations, and a sum of N terms with n-fold products:
    # each ~ (2n + N) roundings of the scale.
    n = patch.degree
    count = patch.points.shape[0]
    assert np.all(np.abs(a - c) <= 4 * (2 * n + count) * (EPS * error_scale(patch) + ETA))


@examples(40)
@given(patches(rational=False), barycentric(3))
def test_derivatives_are_the_seed_formula(patch, b):
    """Seed 002: dp/du = n sum B^(n-1)_ijk (p_(i+1)jk - p_ij(k+1)) with w = 1 - u - v."""
    n = patch.degree
    d = patch.derivatives(b, 1)
    low = TriangularBezier(np.zeros(((n) * (n + 1) // 2, 3))) if n >= 1 else None
    basis = low.bernstein(b) if n >= 1 else np.ones((b.shape[0], 1))
    pu = np.zeros_like(d[1, 0])
    pv = np.zeros_like(d[0, 1])
    for r, (i, j, k) in enumerate(triangle_indices(n - 1)):
        pk = patch.points[patch.index(i, j)]
        pu += n * basis[:, r:r + 1] * (patch.points[patch.index(i + 1, j)] - pk)
        pv += n * basis[:, r:r + 1] * (patch.points[patch.index(i, j + 1)] - pk)
    # Differences of points (2 roundings) then a sum like the evaluation: n (2n + N) roundings of 2 |P|.
    tol = 8 * n * (2 * n + patch.points.shape[0]) * (EPS * np.abs(patch.points).max() + ETA)
    assert np.all(np.abs(d[1, 0] - pu) <= tol)
    assert np.all(np.abs(d[0, 1] - pv) <= tol)


@examples(30)
@given(patches(n_max=5), barycentric(4))
def test_rational_derivative_by_quotient_rule_along_a_line(patch, b):
    """Along the line bary + s d the patch is a rational curve; its first derivative is (H' - p w')/w."""
    d = np.array([0.3, -0.5, 0.2])
    got = patch.directional_derivative(b, d)
    h = patch.homogeneous()
    n = patch.degree
    # Homogeneous derivative n * blossom(b^(n-1), d) by the Bernstein sum of the lowered basis.
    low = TriangularBezier(np.zeros((n * (n + 1) // 2, 1))).bernstein(b) if n > 1 else np.ones((b.shape[0], 1))
    hd = np.zeros((b.shape[0], h.shape[1]))
    for r, (i, j, k) in enumerate(triangle_indices(n - 1)):
        step = d[0] * h[patch.index(i + 1, j)] + d[1] * h[patch.index(i, j + 1)] + d[2] * h[patch.index(i, j)]
        hd += n * low[:, r:r + 1] * step
    hv = patch.bernstein(b) @ h
    want = (hd[:, :-1] - hv[:, :-1] / hv[:, -1:] * hd[:, -1:]) / hv[:, -1:]
    w = np.ones(h.shape[0]) if patch.weights is None else patch.weights
    rho = w.max() / w.min()
    # Each side: ~(2n + N) roundings of n |P| rho^2 (the quotient rule divides twice by w).
    tol = 16 * n * (2 * n + h.shape[0]) * (EPS * np.abs(patch.points).max() + ETA) * rho ** 2
    assert np.all(np.abs(got - want) <= tol)


@examples(30)
@given(patches(n_max=5), st.data())
def test_subdivision_reproduces_the_patch(patch, data):
    p = data.draw(barycentric(1))[0]
    if p.min() <= 1e-3:
        p = np.array([0.2, 0.3, 0.5])
    parts = patch.subdivide(p)
    local = data.draw(barycentric(5))
    e = np.eye(3)
    for c, part in enumerate(parts):
        corners = np.vstack([p if r == c else e[r] for r in range(3)])
        glob = local @ corners
        glob[:, 2] = 1.0 - glob[:, 0] - glob[:, 1]
        a, b = part.evaluate(local), patch.evaluate(np.clip(glob, 0, None))
        # n blossom levels for the sub-net, n more to evaluate, the same on the other side, each a convex
        # combination; rational nets through the weight ratio (error_scale), squared by the re-projection.
        n = patch.degree
        tol = 64 * n * (EPS * error_scale(patch) + ETA) * (1 if patch.weights is None else
                                                  patch.weights.max() / patch.weights.min())
        assert np.all(np.abs(a - b) <= tol)


def test_split4_covers_the_triangle():
    rng = np.random.default_rng(3)
    patch = TriangularBezier(rng.normal(size=(10, 3)), rng.uniform(0.5, 2, 10))
    e = np.eye(3)
    m01, m12, m02 = (e[0] + e[1]) / 2, (e[1] + e[2]) / 2, (e[0] + e[2]) / 2
    corners = [[e[0], m01, m02], [m01, e[1], m12], [m02, m12, e[2]], [m12, m02, m01]]
    local = rng.dirichlet([1, 1, 1], size=7)
    for part, cs in zip(patch.split4(), corners):
        glob = local @ np.array(cs)
        glob[:, 2] = 1 - glob[:, 0] - glob[:, 1]
        # Degree 3, weights in [0.5, 2]: a few hundred roundings of |P| ~ 3 at most.
        assert np.allclose(part.evaluate(local), patch.evaluate(np.clip(glob, 0, None)), rtol=0, atol=1e3 * EPS)


@examples(30)
@given(patches(n_max=5), st.integers(1, 3), barycentric(5))
def test_elevation_keeps_the_surface(patch, r, b):
    up = patch.elevate(r)
    assert up.degree == patch.degree + r
    n = up.degree
    tol = 8 * (2 * n + up.points.shape[0]) * (EPS * error_scale(patch) + ETA) * (
        1 if patch.weights is None else patch.weights.max() / patch.weights.min())
    assert np.all(np.abs(up.evaluate(b) - patch.evaluate(b)) <= tol)


@examples(30)
@given(patches(n_max=6), st.data())
def test_to_tensor_is_the_same_surface(patch, data):
    tensor = patch.to_tensor()
    assert tensor.degree == (patch.degree, patch.degree)
    s = np.array(data.draw(st.lists(st.floats(0, 1), min_size=6, max_size=6)))
    t = np.array(data.draw(st.lists(st.floats(0, 1), min_size=6, max_size=6)))
    bary = patch.tensor_to_barycentric(s, t)
    n = patch.degree
    # The bi-blossom sums at most n+1 convex terms per point; evaluation (n+1)^2 terms; Bernstein on the other.
    tol = 8 * ((n + 1) ** 2 + 2 * n + patch.points.shape[0]) * (EPS * error_scale(patch) + ETA) * (
        1 if patch.weights is None else patch.weights.max() / patch.weights.min())
    assert np.all(np.abs(tensor.evaluate(s, t) - patch.evaluate(np.clip(bary, 0, None))) <= tol)


def test_corners_and_edges_interpolate():
    rng = np.random.default_rng(5)
    n = 4
    patch = TriangularBezier(rng.normal(size=(15, 3)))
    e = np.eye(3)
    # bary (1,0,0) pairs with i = n: P_(n,0,0); (0,1,0) with P_(0,n,0); (0,0,1) with P_(0,0,n).
    assert np.array_equal(patch.evaluate(e), patch.points[[patch.index(n, 0), patch.index(0, n),
                                                           patch.index(0, 0)]])


def test_corner_curvature_matches_derivatives():
    rng = np.random.default_rng(11)
    n = 3
    idx = triangle_indices(n)
    pts = np.array([[i / n + 0.3 * j / n, j / n, rng.uniform(-0.5, 0.5)] for i, j, _ in idx])
    patch = TriangularBezier(pts, rng.uniform(0.5, 2, len(idx)))
    K, H = patch.corner_curvatures()
    Kd, Hd, k1, k2 = patch.curvatures(np.array([[0.0, 0.0, 1.0]]))
    # Net of unit size, weights in [0.5, 2]: both ways a few dozen roundings of curvatures <~ 10.
    assert abs(K - Kd[0]) <= 1e4 * EPS and abs(H - Hd[0]) <= 1e3 * EPS


def test_bad_input():
    with pytest.raises(GeometryError, match="points: a triangular patch has"):
        TriangularBezier(np.zeros((4, 3)))
    with pytest.raises(GeometryError, match="weights"):
        TriangularBezier(np.zeros((3, 3)), [1, 0, 1])
    with pytest.raises(GeometryError, match="points"):
        TriangularBezier([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]])
    # Degree 1 stores P_001, P_010, P_100: reversed identity rows make p(bary) = bary.
    patch = TriangularBezier(np.eye(3)[::-1])
    with pytest.raises(DomainError, match=r"bary: row 1 \(0.5, 0.7, -0.2\) lies outside the triangle"):
        patch.evaluate([[0.2, 0.3, 0.5], [0.5, 0.7, -0.2]])
    assert np.allclose(patch.evaluate([0.5, 0.7, -0.2], extrapolate=True), [0.5, 0.7, -0.2], rtol=0, atol=4 * EPS)
    with pytest.raises(DomainError, match="bary: row 0 sums to"):
        patch.evaluate([0.5, 0.5, 0.5])
    with pytest.raises(DomainError, match="bary: barycentric coordinates must have shape"):
        patch.evaluate([[0.5, 0.5]])
    with pytest.raises(DomainError, match=r"directions\[0\]: a direction's barycentric components sum to 0"):
        patch.derivatives([1, 0, 0], 1, directions=((1, 0, 0), (0, 1, -1)))
    with pytest.raises(DegreeError, match="order"):
        patch.derivatives([1, 0, 0], -1)
    with pytest.raises(DegreeError, match="r"):
        patch.elevate(1.5)
    with pytest.raises(DomainError, match="corners: a sub-triangle has 3 corners"):
        patch.restrict([[1, 0, 0], [0, 1, 0]])
    with pytest.raises(GeometryError, match="to_tensor: a degree-0 patch"):
        TriangularBezier([[0.0, 0, 0]]).to_tensor()
    with pytest.raises(GeometryError, match="normal: the patch must be 3-D"):
        TriangularBezier(np.eye(3)[:, :2]).normal([1, 0, 0])

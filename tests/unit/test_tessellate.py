"""Certified tessellation (§15.4.2): the returned bound holds on 10^6 sampled points (polynomial and rational
surfaces, triangular patches) and adapts to curvature."""
import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from strategies import examples, knot_vectors
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineSurface, clamped_knots
from cagd_wb.core.tessellate import (tessellate, sampling_numbers, second_difference_bounds, nearest_distances,
                                     grid_triangles)
from cagd_wb.core.triangular import TriangularBezier
from cagd_wb.errors import GeometryError, ToleranceError, ResourceError

EPS = np.finfo(float).eps


def sampled_distances(surface, verts, tris, params, count, seed=0):
    """|S(param) - L| at ``count`` random points of random triangles (barycentric in the triangle)."""
    rng = np.random.default_rng(seed)
    t = rng.integers(0, tris.shape[0], count)
    lam = rng.dirichlet([1.0, 1.0, 1.0], count)
    par = np.einsum("mk,mkd->md", lam, params[tris[t]])
    lin = np.einsum("mk,mkd->md", lam, verts[tris[t]])
    if isinstance(surface, TriangularBezier):
        par[:, 2] = np.clip(1.0 - par[:, 0] - par[:, 1], 0, None)
        on = surface.evaluate(np.clip(par, 0, None))
    else:
        (a, b), (c, d) = surface.domain
        on = surface.evaluate(np.clip(par[:, 0], a, b), np.clip(par[:, 1], c, d))
    return np.linalg.norm(on - lin, axis=1)


def bumpy_surface(seed=0, nu=7, nv=6, amp=0.3):
    rng = np.random.default_rng(seed)
    g = np.meshgrid(np.linspace(0, 1, nu), np.linspace(0, 1, nv), indexing="ij")
    pts = np.stack([g[0], g[1], amp * rng.normal(size=g[0].shape)], axis=2)
    return BSplineSurface(3, 3, clamped_knots(3, nu), clamped_knots(3, nv), pts)


def own_rounding(verts):
    """The check's own arithmetic: evaluating S (<= 64 (p+q+2)^2 eps |P|, the allowance tessellate adds
    to its bound, so counted there) and the barycentric combination of three vertices (4 eps |V|)."""
    return 4 * EPS * np.abs(verts).max()


@pytest.mark.parametrize("tol", [1e-2, 1e-3])
def test_bound_holds_on_a_million_points(tol):
    surf = bumpy_surface()
    verts, tris, bound, uv = tessellate(surf, tol, return_params=True)
    assert bound <= tol
    d = sampled_distances(surf, verts, tris, uv, 10 ** 6)
    assert d.max() <= bound + own_rounding(verts)


@pytest.mark.parametrize("weights", [(0.7, 1.5), (0.3, 3.0)])
def test_rational_bound_holds_on_a_million_points(weights):
    surf = bumpy_surface()
    w = np.random.default_rng(9).uniform(*weights, surf.points.shape[:2])
    rational = BSplineSurface(3, 3, surf.knots_u, surf.knots_v, surf.points, w)
    verts, tris, bound, uv = tessellate(rational, 1e-3, return_params=True)
    assert bound <= 1e-3
    d = sampled_distances(rational, verts, tris, uv, 10 ** 6)
    # The evaluation's rounding, scaled by the weight ratio, is in the bound's allowance already.
    assert d.max() <= bound + own_rounding(verts)


@examples(12)
@given(st.integers(2, 4), st.integers(2, 4), st.data())
def test_bound_holds_on_random_bsplines(p, q, data):
    nu, nv = data.draw(st.integers(p + 1, p + 3)), data.draw(st.integers(q + 1, q + 3))
    ku, kv = data.draw(knot_vectors(p, nu)), data.draw(knot_vectors(q, nv))
    pts = data.draw(hnp.arrays(np.float64, (nu, nv, 3), elements=st.floats(-2, 2)))
    rational = data.draw(st.booleans())
    w = data.draw(hnp.arrays(np.float64, (nu, nv), elements=st.floats(0.3, 3.0))) if rational else None
    surf = BSplineSurface(p, q, ku, kv, pts, w)
    tol = data.draw(st.sampled_from([0.5, 0.05]))
    verts, tris, bound, uv = tessellate(surf, tol, cells=2, return_params=True)
    assert bound <= tol
    d = sampled_distances(surf, verts, tris, uv, 20000, seed=data.draw(st.integers(0, 99)))
    assert d.max() <= bound + own_rounding(verts)


def test_triangular_patch_bound_holds_on_a_million_points():
    rng = np.random.default_rng(2)
    patch = TriangularBezier(rng.normal(size=(10, 3)))
    verts, tris, bound, bary = tessellate(patch, 1e-3, return_params=True)
    assert bound <= 1e-3
    d = sampled_distances(patch, verts, tris, bary, 10 ** 6)
    assert d.max() <= bound + own_rounding(verts)


def test_bezier_surface_input_and_mesh_shape():
    rng = np.random.default_rng(3)
    patch = BezierSurface(rng.normal(size=(4, 3, 3)))
    verts, tris, bound = tessellate(patch, 1e-2)
    assert bound <= 1e-2 and tris.min() == 0 and tris.max() == verts.shape[0] - 1
    # Every grid quad gives two triangles with the same orientation as S_u x S_v.
    assert grid_triangles(3, 4).shape == (2 * 2 * 3, 3)


def test_seed_example_sampling_numbers():
    """§15.4.2's example: M1 = 48, M2 = 36, M3 = 36, eps = 0.001 give n_s = 150, n_t = 130."""
    assert sampling_numbers(48.0, 36.0, 36.0, 1e-3) == (150, 130)


def test_second_difference_bounds_are_15_6():
    net = np.zeros((3, 4, 3))
    net[1, 0, 2] = 1.0   # second differences: 2 in s, 1 mixed, 1 in t (P_10 - 2 P_11 + P_12 = P_10)
    m1, m2, m3 = second_difference_bounds(net)
    assert (m1, m2, m3) == (2 * 1 * 2.0, 2 * 3 * 1.0, 3 * 2 * 1.0)


def test_sampling_adapts_to_curvature():
    """Flat on u in [0, 1/2], bent on [1/2, 1]: the bent half gets more parameter lines."""
    nu, nv = 8, 4
    g = np.meshgrid(np.linspace(0, 1, nu), np.linspace(0, 1, nv), indexing="ij")
    z = np.where(g[0] > 0.5, (g[0] - 0.5) ** 2 * 8, 0.0)
    surf = BSplineSurface(3, 3, clamped_knots(3, nu), clamped_knots(3, nv), np.stack([g[0], g[1], z], 2))
    # cells=2: each knot span in two cells, whose boundaries are lines whatever the curvature.
    verts, tris, bound, uv = tessellate(surf, 1e-3, cells=2, return_params=True)
    u = np.unique(uv[:, 0])
    assert np.sum(u > 0.6) > 3 * np.sum(u < 0.3)


def test_nearest_distances_measures_offsets():
    surf = bumpy_surface(1)
    rng = np.random.default_rng(0)
    uv = rng.uniform(0.2, 0.8, (50, 2))
    d = surf.derivatives(uv[:, 0], uv[:, 1], 1)
    n = np.cross(d[1, 0], d[0, 1])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    x = d[0, 0] + 1e-3 * n
    got = nearest_distances(surf, x, uv + 0.01)
    # Gauss-Newton converges to the foot point (the offset point's nearest one for offsets far below the
    # radii of curvature, ~0.1 here): distance 1e-3 to ~10 roundings of |P| ~ 1.
    assert np.allclose(got, 1e-3, rtol=0, atol=1e-12)


def test_bad_input():
    surf = bumpy_surface()
    with pytest.raises(ToleranceError, match="tol"):
        tessellate(surf, 0)
    with pytest.raises(ToleranceError, match="tol: .* below what double precision can certify"):
        tessellate(surf, 1e-16)
    with pytest.raises(ResourceError, match="tessellate: the triangles"):
        tessellate(surf, 1e-11)
    with pytest.raises(GeometryError, match="surface: tessellate takes"):
        tessellate("sphere", 1e-3)
    with pytest.raises(GeometryError, match="cells"):
        tessellate(surf, 1e-3, cells=0)
    with pytest.raises(GeometryError, match="surface: rational surfaces"):
        tessellate(TriangularBezier(np.eye(3), [1, 2, 1]), 1e-3)


def test_tspline_bound_holds():
    """A locally refined rational T-spline, tessellated through its exact B-spline form, checked against
    the T-spline's own evaluation (extraction), 2 10^5 points."""
    from cagd_wb.core.tspline.samples import edge_point, random_bspline
    from cagd_wb.core.tspline.surface import TSpline
    rng = np.random.default_rng(4)
    ts = TSpline.from_bspline(random_bspline(rng, 6, 6, rational=True))
    for _ in range(3):
        ts = ts.insert([edge_point(rng, ts)])
    verts, tris, bound, uv = tessellate(ts, 1e-2, return_params=True)
    assert bound <= 1e-2
    t = rng.integers(0, tris.shape[0], 200000)
    lam = rng.dirichlet([1.0, 1.0, 1.0], 200000)
    par = np.einsum("mk,mkd->md", lam, uv[tris[t]])
    (s0, s1), (t0, t1) = ts.domain()
    on = ts.evaluate(np.clip(par[:, 0], s0, s1), np.clip(par[:, 1], t0, t1))
    lin = np.einsum("mk,mkd->md", lam, verts[tris[t]])
    # The T-spline's evaluation differs from the B-spline's by rounding (~1e3 eps |P|, weights in [0.5, 2]).
    assert np.linalg.norm(on - lin, axis=1).max() <= bound + 1e3 * EPS * np.abs(verts).max()

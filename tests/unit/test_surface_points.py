"""Ch. 16 points and tangents against the patch's derivatives; §15.9 Remark 2 (curvature by subdivision)."""
import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from strategies import examples
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.surface_curvature import curvatures_by_subdivision, surface_curvatures
from cagd_wb.core.surface_points import points_and_tangents
from cagd_wb.errors import DegreeError, DomainError, GeometryError

EPS = np.finfo(float).eps
params = st.lists(st.sampled_from([0.0, 0.5, 1.0]) | st.floats(0, 1), min_size=6, max_size=6)


@examples(40)
@given(st.integers(1, 6), st.integers(1, 6), st.booleans(), params, params, st.data())
def test_points_and_tangents_equal_the_derivatives(m, n, rational, s, t, data):
    pts = data.draw(hnp.arrays(np.float64, (m + 1, n + 1, 3), elements=st.floats(-10, 10)))
    w = data.draw(hnp.arrays(np.float64, (m + 1, n + 1), elements=st.floats(0.2, 5))) if rational else None
    s, t = np.array(s), np.array(t)
    p, ps, pt = points_and_tangents(pts, s, t, w)
    d = BezierSurface(pts, w).derivatives(s, t, 1)
    rho = 1.0 if w is None else w.max() / w.min()
    # Horner in s/(1-s) <= 1 and the Bernstein sums: ~(m + n) roundings of (m + n) |P| each; the quotient
    # rule and the projections of A, B multiply by the weight ratio rho up to three times.
    size = np.abs(pts).max() + 1e-300
    tol = 16 * (m + n + 2) ** 2 * EPS * size * rho ** 3
    assert np.all(np.abs(p - d[0, 0]) <= tol)
    assert np.all(np.abs(ps - d[1, 0]) <= tol * m)
    assert np.all(np.abs(pt - d[0, 1]) <= tol * n)


@pytest.mark.parametrize("uv", [(0.3, 0.6), (1.0, 0.2), (0.4, 1.0), (1.0, 1.0), (0.0, 0.0), (0.0, 0.7)])
def test_curvature_by_subdivision_equals_the_derivatives(uv):
    rng = np.random.default_rng(0)
    g = np.meshgrid(np.linspace(0, 1, 4), np.linspace(0, 1, 5), indexing="ij")
    pts = np.stack([g[0] + 0.2 * g[1], g[1], 0.4 * rng.normal(size=g[0].shape)], 2)
    patch = BezierSurface(pts, rng.uniform(0.5, 2, (4, 5)))
    K, H = curvatures_by_subdivision(patch, *uv)
    Kd, Hd, k1, k2 = surface_curvatures(patch, np.array([uv[0]]), np.array([uv[1]]))
    scale = max(abs(k1[0]), abs(k2[0]), 1.0)
    # de Casteljau splits (~7 roundings a level), then both formulas: 1e3 eps relative to max|k| (>= 1 here).
    assert abs(K - Kd[0]) <= 1e3 * EPS * scale ** 2
    assert abs(H - Hd[0]) <= 1e3 * EPS * scale


def test_bad_input():
    with pytest.raises(DegreeError, match="points: a patch needs degree >= 1"):
        points_and_tangents(np.zeros((1, 3, 3)), [0.5], [0.5])
    with pytest.raises(GeometryError, match="points: must have shape"):
        points_and_tangents(np.zeros((2, 3, 2)), [0.5], [0.5])
    with pytest.raises(DomainError, match="s"):
        points_and_tangents(np.zeros((2, 3, 3)), [1.5], [0.5])
    with pytest.raises(GeometryError, match="weights"):
        points_and_tangents(np.zeros((2, 2, 3)), [0.5], [0.5], np.zeros((2, 2)))
    with pytest.raises(GeometryError, match="s and t must have equal lengths"):
        points_and_tangents(np.zeros((2, 2, 3)), [0.5, 0.1], [0.5])
    patch = BezierSurface(np.random.default_rng(1).normal(size=(3, 3, 3)))
    with pytest.raises(GeometryError, match="u: must be <= 1"):
        curvatures_by_subdivision(patch, 1.5, 0.5)

"""Gordon surfaces: the Boolean sum interpolates its network (to 1e-10), compatible or not; bad networks."""
import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from strategies import examples
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface, basis_matrix, clamped_knots
from cagd_wb.core.gordon import gordon, interpolate
from cagd_wb.errors import DegreeError, GeometryError, ToleranceError

REL = 1e-10


def iso_network(surf, us, vs):
    """Isocurves of a B-spline surface: u-curves at v = vs[i], v-curves at u = us[j] (an exact network)."""
    pts = surf.points
    bv = basis_matrix(surf.knots_v, surf.degree_v, pts.shape[1], vs)
    bu = basis_matrix(surf.knots_u, surf.degree_u, pts.shape[0], us)
    uc = [BSplineCurve(surf.degree_u, surf.knots_u, np.einsum("l,kld->kd", bv[i], pts)) for i in range(len(vs))]
    vc = [BSplineCurve(surf.degree_v, surf.knots_v, np.einsum("k,kld->ld", bu[j], pts)) for j in range(len(us))]
    return uc, vc


def deviation(g, info, uc, vc, phis_u=None, phis_v=None, count=64):
    """Largest distance between G on the network's lines and the curves (through their reparametrizations)."""
    x = np.linspace(0, 1, count)
    worst = 0.0
    for i, c in enumerate(uc):
        own = x if phis_u is None else phis_u[i](x)
        worst = max(worst, np.abs(g.evaluate(x, np.full(count, info["V"][i])) - c.evaluate(own)).max())
    for j, c in enumerate(vc):
        own = x if phis_v is None else phis_v[j](x)
        worst = max(worst, np.abs(g.evaluate(np.full(count, info["U"][j]), x) - c.evaluate(own)).max())
    return worst


@examples(20)
@given(st.integers(2, 4), st.integers(2, 3), st.integers(2, 5), st.integers(2, 5), st.data())
def test_interpolates_isocurve_networks(p, q, m, n, data):
    nu, nv = p + 3, q + 2
    g = np.meshgrid(np.linspace(0, 1, nu), np.linspace(0, 1, nv), indexing="ij")
    z = data.draw(hnp.arrays(np.float64, (nu, nv), elements=st.floats(-0.5, 0.5)))
    surf = BSplineSurface(p, q, clamped_knots(p, nu), clamped_knots(q, nv), np.stack([g[0], g[1], z], 2))
    us = np.sort(np.r_[0.0, np.linspace(0.1, 0.9, n - 2) + data.draw(st.floats(-0.05, 0.05)), 1.0])
    vs = np.sort(np.r_[0.0, np.linspace(0.15, 0.85, m - 2), 1.0])
    uc, vc = iso_network(surf, us, vs)
    gs, info = gordon(uc, vc, return_info=True)
    # The 1e-10, relative to the network's size (~1): the interpolation systems here have
    # condition numbers below ~1e3, each solve and evaluation ~100 roundings.
    assert deviation(gs, info, uc, vc) <= REL
    assert info["max_gap"] <= info["tol"]


def quadric(x, y):
    return 0.3 * x * x - 0.2 * x * y + 0.5 * y * y


def curve_through(fn, degree):
    """A polynomial Bézier curve (as B-spline) through ``fn`` exactly: interpolation reproduces polynomials."""
    s = np.linspace(0, 1, degree + 1)
    knots, pts = interpolate(s, fn(s), degree)
    return BSplineCurve(degree, knots, pts)


def warp(s):
    """Another parametrization of [0, 1]: x = (s + s^2)/2 (speed >= 1/2), inverse s = (sqrt(1 + 8x) - 1)/2."""
    return 0.5 * (s + s * s)


def unwarp(x):
    return 0.5 * (np.sqrt(1.0 + 8.0 * np.asarray(x)) - 1.0)


def test_incompatible_parametrizations_are_reparametrized_exactly():
    ys = [0.0, 0.4, 1.0]
    xs = [0.0, 0.3, 0.7, 1.0]
    uc, phis_u = [], []
    for i, y in enumerate(ys):
        if i % 2:   # x = warp(s): degree 4, meets x_j at s = unwarp(x_j)
            uc.append(curve_through(lambda s, y=y: np.stack([warp(s), 0 * s + y, quadric(warp(s), y)], 1), 4))
            phis_u.append(unwarp(xs))
        else:       # x = s: degree 2
            uc.append(curve_through(lambda s, y=y: np.stack([s, 0 * s + y, quadric(s, y)], 1), 2))
            phis_u.append(np.array(xs))
    vc, phis_v = [], []
    for j, x in enumerate(xs):
        if j == 2:  # y = warp(t)
            vc.append(curve_through(lambda t, x=x: np.stack([0 * t + x, warp(t), quadric(x, warp(t))], 1), 4))
            phis_v.append(unwarp(ys))
        else:
            vc.append(curve_through(lambda t, x=x: np.stack([0 * t + x, t, quadric(x, t)], 1), 2))
            phis_v.append(np.array(ys))
    gs, info = gordon(uc, vc, return_info=True)
    # The network parameters are the means of each curve's own intersection parameters.
    assert np.allclose(info["U"], np.mean(phis_u, axis=0), rtol=0, atol=1e-12)
    # Curve i is followed through phi_i, piecewise affine from the network parameters to its own.
    fu = [lambda x, o=o: np.interp(x, info["U"], o) for o in phis_u]
    fv = [lambda x, o=o: np.interp(x, info["V"], o) for o in phis_v]
    assert deviation(gs, info, uc, vc, fu, fv) <= REL


def test_gaps_within_tolerance_are_reported():
    rng = np.random.default_rng(0)
    g = np.meshgrid(np.linspace(0, 1, 5), np.linspace(0, 1, 5), indexing="ij")
    surf = BSplineSurface(3, 3, clamped_knots(3, 5), clamped_knots(3, 5),
                          np.stack([g[0], g[1], 0.2 * rng.normal(size=g[0].shape)], 2))
    uc, vc = iso_network(surf, np.array([0, 0.5, 1.0]), np.array([0, 0.4, 1.0]))
    vc[1] = BSplineCurve(vc[1].degree, vc[1].knots, vc[1].points + [0, 0, 1e-6])
    gs, info = gordon(uc, vc, tol=1e-5, return_info=True)
    assert info["tol"] == 1e-5 and 0.9e-6 <= info["max_gap"] <= 1.1e-6
    # Midpoints in the tensor term: each curve is missed by about half a gap times the Lebesgue constant.
    assert deviation(gs, info, uc, vc) <= 1e-5


def test_bad_networks():
    rng = np.random.default_rng(1)
    g = np.meshgrid(np.linspace(0, 1, 5), np.linspace(0, 1, 5), indexing="ij")
    surf = BSplineSurface(3, 3, clamped_knots(3, 5), clamped_knots(3, 5),
                          np.stack([g[0], g[1], 0.2 * rng.normal(size=g[0].shape)], 2))
    uc, vc = iso_network(surf, np.array([0, 0.5, 1.0]), np.array([0, 0.4, 1.0]))
    off = list(vc)
    off[1] = BSplineCurve(vc[1].degree, vc[1].knots, vc[1].points + [0, 0, 0.01])
    with pytest.raises(GeometryError, match=r"u_curves\[0\] and v_curves\[1\] do not intersect: "
                                            r"their closest points are 0.0099\d apart"):
        gordon(uc, off)
    with pytest.raises(GeometryError, match="v_curves: the curves must be given in the order"):
        gordon(uc, vc[::-1])
    with pytest.raises(GeometryError, match="u_curves: a network needs at least 2 curves"):
        gordon(uc[:1], vc)
    with pytest.raises(GeometryError, match=r"v_curves\[0\]: expected a BSplineCurve"):
        gordon(uc, ["edge"] + vc[1:])
    with pytest.raises(GeometryError, match=r"u_curves\[0\]: rational curves"):
        gordon([BSplineCurve(uc[0].degree, uc[0].knots, uc[0].points, np.full(len(uc[0].points), 2.0))] + uc[1:], vc)
    with pytest.raises(ToleranceError, match="tol"):
        gordon(uc, vc, tol=-1)
    with pytest.raises(DegreeError, match="degree: must be >= 1"):
        gordon(uc, vc, degree=0)

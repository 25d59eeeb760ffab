"""Free-form deformation (seed ch. 14): identity lattice, deformed lines (§14.0.1), exact composition, bad input."""
import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface, clamped_knots
from cagd_wb.core.ffd import Lattice
from cagd_wb.errors import DegreeError, DomainError, GeometryError
from strategies import examples

# The target: composition equals sampling to 1e-12 (relative to the lattice's size, here <= 3). The
# composed nets come from Bernstein products of degree <= 36 with binomial scaling: a few hundred roundings.
REL = 1e-12


@st.composite
def lattices(draw, dim=3, rational=None):
    degs = tuple(draw(st.integers(1, 3)) for _ in range(dim))
    origin = draw(hnp.arrays(np.float64, (dim,), elements=st.floats(-1, 1)))
    axes = np.diag(draw(hnp.arrays(np.float64, (dim,), elements=st.floats(0.5, 2))))
    axes = axes + 0.2 * draw(hnp.arrays(np.float64, (dim, dim), elements=st.floats(-1, 1)))
    lat = Lattice(origin, axes, degs)
    bump = draw(hnp.arrays(np.float64, lat.points.shape, elements=st.floats(-0.3, 0.3)))
    rat = draw(st.booleans()) if rational is None else rational
    w = draw(hnp.arrays(np.float64, lat.points.shape[:-1], elements=st.floats(0.5, 2))) if rat else None
    return lat.with_points(lat.points + bump, w)


def inside_points(draw, lat, shape):
    local = draw(hnp.arrays(np.float64, shape + (lat.dim,), elements=st.floats(0.02, 0.98)))
    return lat.origin + local @ lat.axes


def test_identity_lattice_moves_nothing():
    """(14.3): undisplaced control points and unit weights give the identity."""
    lat = Lattice([1.0, -2.0], [[3.0, 0.0], [1.0, 2.0]], (3, 2))
    x = lat.origin + np.random.default_rng(0).uniform(0, 1, (50, 2)) @ lat.axes
    assert np.abs(lat.deform(x) - x).max() <= 8 * np.finfo(float).eps * 5


def test_points_outside_are_not_moved():
    lat = Lattice([0.0, 0.0], np.eye(2), (2, 2))
    lat = lat.moved((1, 1), [0.3, 0.2])
    x = np.array([[1.5, 0.5], [-0.1, 0.2], [0.5, 0.5]])
    y = lat.deform(x)
    assert np.array_equal(y[:2], x[:2]) and not np.allclose(y[2], x[2])


def test_seed_deformed_lines_14_0_1():
    """Cubic x quadratic lattice: the line s = .6 maps to a quadratic with points H_j(.6), t = .3 to a cubic
    with points V_i(.3) (Figures 14.6-14.9)."""
    rng = np.random.default_rng(4)
    lat = Lattice([0.0, 0.0], np.eye(2), (3, 2))
    lat = lat.with_points(lat.points + 0.15 * rng.normal(size=lat.points.shape))
    p = lat.points                                    # (4, 3, 2): P_ij, i along s, j along t
    vertical = lat.deform_bezier(BezierCurve([[0.6, 0.0], [0.6, 1.0]]))
    assert vertical.degree == 2 and not vertical.is_rational
    h = np.array([bn.de_casteljau(p[:, j], 0.6) for j in range(3)])
    assert np.abs(vertical.points - h).max() <= REL
    horizontal = lat.deform_bezier(BezierCurve([[0.0, 0.3], [1.0, 0.3]]))
    assert horizontal.degree == 3
    v = np.array([bn.de_casteljau(p[i], 0.3) for i in range(4)])
    assert np.abs(horizontal.points - v).max() <= REL


def test_degree_grows_by_the_lattice_degrees():
    lat = Lattice([0, 0, 0], np.eye(3), (2, 3, 1))
    c = BezierCurve([[0.1, 0.2, 0.3], [0.5, 0.9, 0.2], [0.8, 0.4, 0.7]])
    assert lat.deform_bezier(c).degree == 2 * (2 + 3 + 1)


@given(lattices(), st.data())
@examples(25)
def test_bspline_curve_composition_equals_sampling(lat, data):
    p = data.draw(st.integers(1, 3))
    n = data.draw(st.integers(p + 1, p + 3))
    pts = inside_points(data.draw, lat, (n,))
    w = data.draw(hnp.arrays(np.float64, (n,), elements=st.floats(0.5, 2))) if data.draw(st.booleans()) else None
    c = BSplineCurve(p, clamped_knots(p, n), pts, w)
    d = lat.deform_curve(c)
    t = np.linspace(0, 1, 61)
    assert np.abs(d.evaluate(t) - lat.deform(c.evaluate(t))).max() <= REL * 3


@given(lattices(), st.data())
@examples(15)
def test_bspline_surface_composition_equals_sampling(lat, data):
    pts = inside_points(data.draw, lat, (4, 3))
    s = BSplineSurface(2, 1, clamped_knots(2, 4), clamped_knots(1, 3), pts)
    d = lat.deform_surface(s)
    u = np.linspace(0, 1, 17).repeat(17)
    v = np.tile(np.linspace(0, 1, 17), 17)
    assert np.abs(d.evaluate(u, v) - lat.deform(s.evaluate(u, v))).max() <= REL * 3


def test_bezier_surface_and_rational_lattice():
    rng = np.random.default_rng(2)
    lat = Lattice([0, 0, 0], np.eye(3), (1, 2, 1))
    lat = lat.with_points(lat.points + 0.1 * rng.normal(size=lat.points.shape), rng.uniform(0.5, 2, (2, 3, 2)))
    s = BezierSurface(rng.uniform(0.1, 0.9, (3, 3, 3)), rng.uniform(0.5, 2, (3, 3)))
    d = lat.deform_surface(s)
    st_ = rng.uniform(size=(2, 100))
    assert np.abs(d.evaluate(*st_) - lat.deform(s.evaluate(*st_))).max() <= REL * 3


def test_bad_lattices_name_the_axis():
    with pytest.raises(GeometryError, match="axes: axis 1 has zero length"):
        Lattice([0, 0, 0], [[1, 0, 0], [0, 0, 0], [0, 0, 1]], (1, 1, 1))
    with pytest.raises(GeometryError, match="axes: axis 2 lies in the span of axes 0..1"):
        Lattice([0, 0, 0], [[1, 0, 0], [0, 1, 0], [1, 1, 0]], (1, 1, 1))
    with pytest.raises(GeometryError, match="axes: axis 1 lies parallel to axis 0"):
        Lattice([0, 0], [[1, 1], [2, 2]], (1, 1))
    with pytest.raises(GeometryError, match="origin: non-finite"):
        Lattice([0, np.nan, 0], np.eye(3), (1, 1, 1))
    with pytest.raises(DegreeError, match=r"degrees\[1\]"):
        Lattice([0, 0, 0], np.eye(3), (1, 0, 1))
    with pytest.raises(DegreeError, match="degrees: expected 3"):
        Lattice([0, 0, 0], np.eye(3), (1, 1))
    with pytest.raises(GeometryError, match="weights: weight"):
        Lattice([0, 0], np.eye(2), (1, 1), weights=[[1, 1], [1, -1]])


def test_shape_outside_the_lattice_is_refused():
    lat = Lattice([0, 0], np.eye(2), (2, 2))
    with pytest.raises(DomainError, match="curve: control point 1 lies outside the lattice"):
        lat.deform_curve(BezierCurve([[0.5, 0.5], [1.5, 0.5], [0.2, 0.1]]))
    with pytest.raises(GeometryError, match="points: points must have 2 coordinates"):
        lat.deform([[0, 0, 0]])


def test_huge_deformation_is_refused_before_work():
    from cagd_wb.errors import ResourceError
    lat = Lattice([0, 0, 0], np.eye(3), (40, 40, 40))
    c = BezierCurve([[0.1, 0.2, 0.3], [0.5, 0.9, 0.2], [0.8, 0.4, 0.7], [0.2, 0.2, 0.2]])
    with pytest.raises(ResourceError, match="lattice: the exact deformation"):
        lat.deform_curve(c)

"""cagd_wb.core.network: an unordered, mixed-direction curve set sorted into a Gordon network."""
import numpy as np
import pytest

from cagd_wb.core.bspline import BSplineCurve, clamped_knots
from cagd_wb.core.gordon import gordon
from cagd_wb.core.network import reversed_curve, sort_network
from cagd_wb.errors import GeometryError

A, B = 0.01, -0.02   # the network lies on z = A x^2 + B y^2 (quadratic curves meet exactly)


def u_curve(y):
    c = B * y * y
    return BSplineCurve(2, clamped_knots(2, 3), np.array([[0, y, c], [20, y, c], [40, y, c + A * 1600]]))


def v_curve(x):
    c = A * x * x
    return BSplineCurve(2, clamped_knots(2, 3), np.array([[x, 0, c], [x, 15, c], [x, 30, c + B * 900]]))


def test_reversed_curve_is_the_same_point_set_backwards():
    c = u_curve(15.0)
    r = reversed_curve(c)
    t = np.linspace(0, 1, 11)
    # Mirrored knots: the same spans, so the same roundings up to a few eps of the size-40 coordinates.
    assert np.abs(r.evaluate(t) - c.evaluate(1 - t)).max() <= 8 * np.finfo(float).eps * 40


def test_sorts_orders_and_orients():
    us = [u_curve(y) for y in (0.0, 15.0, 30.0)]
    vs = [v_curve(x) for x in (0.0, 20.0, 40.0)]
    mixed = [vs[1], reversed_curve(us[2]), us[0], vs[0], reversed_curve(vs[2]), us[1]]
    cu, cv, nu, nv = sort_network(mixed)
    # The family of curves[0] (the v-curves, x = const) is u; each family is ordered along the other's first
    # curve in that curve's own direction (here the reversed u-curve: x decreasing).
    assert sorted(nu) == ["curves[0]", "curves[3]", "curves[4]"] and nu[1] == "curves[0]"
    assert sorted(nv) == ["curves[1]", "curves[2]", "curves[5]"] and nv[1] == "curves[5]"
    xs = [c.points[0, 0] for c in cu]
    ys = [c.points[0, 1] for c in cv]
    assert np.all(np.diff(xs) < 0) or np.all(np.diff(xs) > 0)
    assert np.all(np.diff(ys) < 0) or np.all(np.diff(ys) > 0)
    # Every curve runs from the other family's first curve to its last.
    for c in cu:
        assert abs(c.evaluate([0.0])[0, 1] - ys[0]) < 1e-12 and abs(c.evaluate([1.0])[0, 1] - ys[-1]) < 1e-12
    for c in cv:
        assert abs(c.evaluate([0.0])[0, 0] - xs[0]) < 1e-12 and abs(c.evaluate([1.0])[0, 0] - xs[-1]) < 1e-12
    surface, info = gordon(cu, cv, return_info=True)
    assert info["max_gap"] <= info["tol"]
    uu, vv = np.meshgrid(np.linspace(0, 1, 9), np.linspace(0, 1, 9))
    p = surface.evaluate(uu.ravel(), vv.ravel())
    # Skinning 3 curves with degree 2 reproduces quadratics, so the Gordon surface is the paraboloid itself;
    # 1e-12: a few hundred roundings of the size-40 coordinates.
    assert np.abs(p[:, 2] - (A * p[:, 0] ** 2 + B * p[:, 1] ** 2)).max() <= 1e-12


def test_too_few_curves():
    with pytest.raises(GeometryError, match="curves"):
        sort_network([u_curve(0.0), v_curve(0.0), v_curve(20.0)])


def test_a_lonely_curve_is_named():
    far = BSplineCurve(1, clamped_knots(1, 2), np.array([[100.0, 100, 0], [120, 100, 0]]))
    curves = [u_curve(0.0), u_curve(30.0), v_curve(0.0), v_curve(40.0), far]
    with pytest.raises(GeometryError, match=r"curves\[4\] meets no curve"):
        sort_network(curves)


def test_three_curves_meeting_each_other_are_not_a_network():
    diagonal = BSplineCurve(1, clamped_knots(1, 2), np.array([[0.0, 0, 0], [40, 30, A * 1600 + B * 900]]))
    curves = [u_curve(0.0), u_curve(30.0), v_curve(0.0), v_curve(40.0), diagonal]
    with pytest.raises(GeometryError, match="not a network of two directions"):
        sort_network(curves)

"""Bad input to the offset kernel (core/offset.py): the exact exception class and a message naming the argument,
for every offset example of issue 11, plus the numeric behaviour the fixes promise (bounded, finite answers)."""
import numpy as np
import pytest

from cagd_wb.core.offset import fit as offset_mod
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.offset import OffsetCurve, distance_to_curve, erased_by_offset, loop_inradius, offset_wire
from cagd_wb.errors import DegreeError, DomainError, GeometryError, ResourceError, ToleranceError

BASE = BezierCurve([[0, 0], [1, 2], [3, 1.0]])


def _rectangle(w, h):
    p = [[0, 0], [w, 0], [w, h], [0, h]]
    return [BezierCurve([p[i], p[(i + 1) % 4]]) for i in range(4)]


@pytest.mark.parametrize("d", [np.nan, np.inf, "x", None, 1j, True])
def test_distance(d):
    with pytest.raises(GeometryError, match="distance"):
        OffsetCurve(BASE, d)


@pytest.mark.parametrize("base", [None, "curve", [[0, 0], [1, 1]]])
def test_base(base):
    with pytest.raises(GeometryError, match="base"):
        OffsetCurve(base, 1.0)


@pytest.mark.parametrize("tol", [np.nan, -1.0, 0.0, np.inf, None, "x", 1j])
def test_tolerances(tol):
    oc = OffsetCurve(BASE, 0.3)
    with pytest.raises(ToleranceError, match="tol"):
        oc.approximate(tol)
    with pytest.raises(ToleranceError, match="tol"):
        oc.trimmed(tol)
    with pytest.raises(ToleranceError, match="tol"):
        offset_wire([BASE], 0.3, tol)


def test_tolerance_below_the_certifiable_floor_is_refused_with_the_floor():
    # Issue 11: approximate(1e-12) hung (1e-10 took 5.1 s). The floor is 2^-36 (max|P| + |d|) = 4.8e-11 here.
    oc = OffsetCurve(BASE, 0.3)
    floor = oc.certifiable_tol()
    assert floor == pytest.approx(2.0 ** -36 * 3.3, rel=1e-15)
    with pytest.raises(ToleranceError, match=r"tol: 1e-12 .* use tol >= 4.8e-11"):
        oc.approximate(1e-12)
    with pytest.raises(ToleranceError, match="tol >= "):
        oc.trimmed(1e-12)


def test_distance_far_beyond_the_curve_size_is_refused_below_its_floor_and_finishes_above():
    # Issue 11: OffsetCurve(c, 1e10) hung. Coordinates of size 1e10 carry ulps of 2e-6: tol 1e-3 is 2^-36 below.
    oc = OffsetCurve(BASE, 1e10)
    with pytest.raises(ToleranceError, match=r"tol: 0.001 .*size 1e\+10.* use tol >= 0.15"):
        oc.approximate(1e-3)
    spline, bound = oc.approximate(1.0)
    assert bound <= 1.0
    t = np.linspace(0, 1, 401)
    assert np.linalg.norm(spline.evaluate(t) - oc.evaluate(t), axis=1).max() <= bound


@pytest.mark.parametrize("degree", [1, 0, -2, 2.5, None, "3", 16])
def test_degree(degree):
    with pytest.raises(DegreeError, match="degree"):
        OffsetCurve(BASE, 0.3).approximate(1e-3, degree=degree)


def test_certify_refuses_a_curve_out_of_the_plane():
    # Issue 11: certify() on a non-planar curve silently dropped z.
    oc = OffsetCurve(BezierCurve([[0, 0, 0], [1, 2, 0], [3, 1, 0.0]]), 0.3)
    spline, _ = oc.approximate(1e-4)
    lifted = BSplineCurve(spline.degree, spline.knots, spline.points + [0, 0, 0.5])
    with pytest.raises(GeometryError, match="spline: not in the offset's plane"):
        oc.certify(lifted)
    tilted = spline.points.copy()
    tilted[1, 2] = 1e-3
    with pytest.raises(GeometryError, match="spline"):
        oc.certify(BSplineCurve(spline.degree, spline.knots, tilted))
    assert oc.certify(spline) <= 1e-4     # in the plane: the ordinary bound


def test_certify_arguments():
    oc = OffsetCurve(BASE, 0.3)
    spline, _ = oc.approximate(1e-4)
    with pytest.raises(GeometryError, match="spline"):
        oc.certify("not a curve")
    with pytest.raises(GeometryError, match="spline"):
        oc.certify(BezierCurve(np.zeros((3, 4)) + np.arange(3)[:, None]))
    with pytest.raises(ToleranceError, match="tol"):
        oc.certify(spline, tol=np.nan)
    with pytest.raises(ResourceError, match="max_boxes"):
        oc.certify(spline, max_boxes=0)
    # A Bézier approximant is accepted (converted to a one-span B-spline).
    assert np.isfinite(oc.certify(BezierCurve([[0, 0], [1, 2], [3, 1.0]])))


def test_span_work_bound(monkeypatch):
    monkeypatch.setattr(offset_mod, "MAX_SPANS", 4)
    with pytest.raises(ResourceError, match="tol"):
        OffsetCurve(BASE, 0.3).approximate(1e-9)


@pytest.mark.parametrize("point", [[1.0], [np.nan, 0.0], None, "p", [[1.0, 2.0]]])
def test_distance_to_curve_point(point):
    with pytest.raises(GeometryError, match="point"):
        distance_to_curve(BASE, point)


def test_offset_wire_arguments():
    rect = _rectangle(30.0, 20.0)
    with pytest.raises(GeometryError, match="distance"):
        offset_wire(rect, np.nan, 1e-3)
    with pytest.raises(GeometryError, match="join"):
        offset_wire(rect, -1.0, 1e-3, join="round")
    with pytest.raises(GeometryError, match="at least one curve"):
        offset_wire([], -1.0, 1e-3)


def test_rectangle_inward_offset_at_its_inradius_is_empty_and_fast():
    # Issue 11: the 30 x 20 rectangle at its default distance -10 froze FreeCAD in _trim_chain (the offsets of
    # the two long sides coincide). The inradius is 10: the offset erases the loop, and offset_wire says so.
    rect = _rectangle(30.0, 20.0)
    assert erased_by_offset(rect, -10.0) == pytest.approx(10.0, abs=1e-9)
    assert offset_wire(rect, -10.0, 1e-3) == []
    assert offset_wire(rect, -12.0, 1e-3) == []
    inner = offset_wire(rect, -9.0, 1e-3)
    pts = np.vstack([c.evaluate(np.linspace(*c.domain, 11)) for c in inner])
    # The inner rectangle [9, 21] x [9, 11] (lines are offset exactly; tol bounds the rest).
    assert np.abs(pts.min(axis=0) - [9, 9]).max() <= 1e-3 and np.abs(pts.max(axis=0) - [21, 11]).max() <= 1e-3
    # Clockwise, the inside is on the right: +10 erases it.
    cw = [BezierCurve(c.points[::-1]) for c in rect[::-1]]
    assert loop_inradius(cw)[2] == -1 and offset_wire(cw, 10.0, 1e-3) == []


def test_coincident_offsets_are_trimmed_in_bounded_work():
    # Two opposite sides of a 30 x 20.0000002 rectangle offset by -10.0000001 run along each other; the
    # pair subdivision is bounded (MAX_PAIR_NODES), and the result is at distance |d| from the profile.
    rect = _rectangle(30.0, 20.0)
    inner = offset_wire(rect, -9.999, 1e-3)
    for c in inner:
        for p in c.evaluate(np.linspace(*c.domain, 5)):
            assert min(distance_to_curve(b, p) for b in rect) == pytest.approx(9.999, abs=1e-3)


def test_closed_chain_of_arcs_erased_by_an_inward_offset():
    from cagd_wb.core.bezier import circle_arcs
    arcs = circle_arcs([0.0, 0.0], 5.0, 0.0, 2 * np.pi)     # counter-clockwise: inward is d < 0
    assert erased_by_offset(arcs, -5.0) is not None
    assert erased_by_offset(arcs, -4.9) is None and erased_by_offset(arcs, 5.0) is None
    assert offset_wire(arcs, -6.0, 1e-3) == []


@pytest.mark.parametrize("t, error", [(np.nan, DomainError), ([0.2, np.inf], DomainError), (None, GeometryError),
                                      ("t", GeometryError), (1j, GeometryError)])
def test_evaluation_parameters(t, error):
    oc = OffsetCurve(BASE, 0.3)
    with pytest.raises(error, match="t"):
        oc.evaluate(t)
    with pytest.raises(error, match="t"):
        oc.speed_factor(t)


@pytest.mark.parametrize("k", [-1, 1.5, 3, None])
def test_derivative_orders(k):
    oc = OffsetCurve(BASE, 0.3)
    with pytest.raises(DegreeError, match="k"):
        oc.derivative(0.5, k)
    with pytest.raises(DegreeError, match="k"):
        oc.derivative_bounds(0.1, 0.2, k if k != 3 else 9)


def test_derivative_bound_cells():
    with pytest.raises(GeometryError, match="a"):
        OffsetCurve(BASE, 0.3).derivative_bounds_many([[0.1], [0.2, 0.3]], [0.2, 0.4], 1)


@pytest.mark.parametrize("s, e", [(0.4, 0.2), (-0.1, 0.5), (np.nan, 0.5)])
def test_subcurve_range(s, e):
    from cagd_wb.core.offset import subcurve
    with pytest.raises(DomainError, match="s"):
        subcurve(BSplineCurve.from_bezier(BASE), s, e)


def test_subcurve_needs_a_bspline():
    from cagd_wb.core.offset import subcurve
    with pytest.raises(GeometryError, match="curve"):
        subcurve(BASE, 0.2, 0.4)


def test_astronomic_distances():
    # d^2 K^2 overflowed in the cusp polynomial (a GeometryError about "coefficients"); it is scaled now.
    oc = OffsetCurve(BASE, 1e300)
    assert oc.cusps().size == 0          # the parabola's curvature never falls to 1e-300
    assert np.all(np.isfinite(oc.evaluate(np.linspace(0, 1, 5))))
    with pytest.raises(GeometryError, match="distance"):
        oc.approximate(1e300)

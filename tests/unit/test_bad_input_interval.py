"""Bad input to the interval kernel (the package cagd_wb.core.interval): the exact exception class, and a message
that names the argument. Each example of issue 11 that concerns intervals has a test here."""
import math

import numpy as np
import pytest

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.interval import Interval, IntervalBezier, approximate
from cagd_wb.core.interval_approx import Arc, certifiable_tol
from cagd_wb.errors import DegreeError, DomainError, GeometryError, ResourceError, ToleranceError

CURVE = BezierCurve([[0, 0], [1, 2], [3, 1.0]])


@pytest.mark.parametrize("bad, match", [
    ("x", "interval lower bound"), (None, "interval lower bound"), (1 + 2j, "interval lower bound"),
    ([1.0, [2.0]], "interval lower bound"), (np.nan, "NaN"), (np.inf, "interval bounds"),
])
def test_interval_bounds(bad, match):
    with pytest.raises(GeometryError, match=match):
        Interval(bad)


def test_interval_order_and_shapes():
    with pytest.raises(GeometryError, match="lower bound exceeds upper bound"):
        Interval(2.0, 1.0)
    with pytest.raises(GeometryError, match="interval bounds"):
        Interval(1.0, -np.inf)
    with pytest.raises(GeometryError, match="interval bounds"):
        Interval(np.zeros(3), np.ones(2))


@pytest.mark.parametrize("bad", [np.inf, np.nan, None, "1"])
def test_operands_must_be_real_numbers(bad):
    with pytest.raises(GeometryError, match="operand"):
        Interval(1.0, 2.0) + bad
    with pytest.raises(GeometryError, match="operand"):
        Interval(1.0, 2.0) * bad
    with pytest.raises(GeometryError, match="divisor"):
        Interval(1.0, 2.0) / bad


@pytest.mark.parametrize("bad", [np.nan, np.inf, "2", None, True, 1 + 1j])
def test_exponent(bad):
    with pytest.raises(DomainError, match="exponent"):
        Interval(1.0, 2.0) ** bad


def test_exponent_interval_is_refused():
    with pytest.raises(DomainError, match="exponent"):
        Interval(1.0, 2.0) ** Interval(2.0)


def test_empty_results_name_the_operation():
    # IEEE 1788 would return the empty set: refused with the domain named.
    with pytest.raises(DomainError, match=r"x \*\* 0.5"):
        Interval(-2.0, -1.0) ** 0.5
    with pytest.raises(DomainError, match=r"x \*\* -1.5"):
        Interval(0.0, 0.0) ** -1.5
    with pytest.raises(DomainError, match="sqrt"):
        Interval(-2.0, -1.0).sqrt()
    with pytest.raises(DomainError, match="log"):
        Interval(-2.0, 0.0).log()
    with pytest.raises(DomainError, match="division"):
        Interval(1.0, 2.0) / Interval(0.0, 0.0)
    with pytest.raises(DomainError, match="division"):
        Interval(0.0, 0.0).reciprocal()


@pytest.mark.parametrize("bad, match", [
    ([[0, 0], [1]], "lo"), (None, "lo"), ("ab", "lo"), ([[0, 1j], [1, 1]], "lo"),
])
def test_interval_bezier_control_boxes(bad, match):
    with pytest.raises(GeometryError, match=match):
        IntervalBezier(bad)


@pytest.mark.parametrize("tol", [np.nan, -1.0, 0.0, np.inf, None, "x", 1j, True])
def test_approximate_tol(tol):
    with pytest.raises(ToleranceError, match="tol"):
        approximate(CURVE, tol)


def test_approximate_tol_below_the_floor_gives_the_floor():
    floor = certifiable_tol(CURVE)
    with pytest.raises(ToleranceError, match=r"tol: .* use tol >= "):
        approximate(CURVE, 0.5 * floor)


@pytest.mark.parametrize("degree", [3, 2.5, -2, 0, True, None, "4", 1000])
def test_approximate_degree(degree):
    with pytest.raises(DegreeError, match="degree"):
        approximate(CURVE, 1e-3, degree=degree)
    with pytest.raises(DegreeError, match="degree"):
        certifiable_tol(CURVE, degree=degree)


@pytest.mark.parametrize("domain", [(0.8, 0.2), (-1.0, 0.5), ("a", 1.0), (0.0, np.nan), 5, (0.1, 0.2, 0.3)])
def test_approximate_domain(domain):
    with pytest.raises(DomainError, match="domain"):
        approximate(CURVE, 1e-3, domain=domain)


@pytest.mark.parametrize("count", [0, -3, 1.5, None, np.nan])
def test_approximate_max_pieces(count):
    with pytest.raises(ResourceError, match="max_pieces"):
        approximate(CURVE, 1e-3, max_pieces=count)


def test_approximate_allow_gaps_must_be_a_bool():
    with pytest.raises(GeometryError, match="allow_gaps"):
        approximate(CURVE, 1e-3, allow_gaps="yes")


def test_million_radian_arc_is_refused_by_the_work_bound():
    # About 1.5e6 pieces are needed (pieces of ~0.66 rad at tol 1e-3 on a unit circle): above max_pieces.
    with pytest.raises(ResourceError, match="max_pieces"):
        approximate(Arc([0.0, 0.0], 1.0, 0.0, 1e6), 1e-3)


def test_arc_arguments():
    for c in ([0.0, np.nan], None, [[0.0, 1.0]], "c"):
        with pytest.raises(GeometryError, match="center"):
            Arc(c, 1.0, 0.0, 1.0)
    for r in (-1.0, np.nan, None):
        with pytest.raises(GeometryError, match="radius"):
            Arc([0.0, 0.0], r, 0.0, 1.0)
    with pytest.raises(DomainError, match="angles"):
        Arc([0.0, 0.0], 1.0, 1.0, 0.0)
    with pytest.raises(DomainError, match="end"):
        Arc([0.0, 0.0], 1.0, 0.0, np.inf)


def test_band_queries():
    band = approximate(CURVE, 1e-3)
    with pytest.raises(DomainError, match="t"):
        band.evaluate([0.5, np.nan])
    with pytest.raises(DomainError, match="outside the band"):
        band.evaluate(1.5)
    with pytest.raises(GeometryError, match="points"):
        band.encloses([[0.0, 0.0], [1.0]], [0.0, 1.0])
    with pytest.raises(GeometryError, match="points"):
        band.excess([[0.0, 0.0, 0.0]], [0.0])
    with pytest.raises(GeometryError, match="samples"):
        band.classify_points([[0.0, 0.0]], samples=0)
    for r in (-1.0, np.nan, [1.0, 2.0, 3.0], None):
        with pytest.raises(ToleranceError, match="radius"):
            band.widen(r)


def test_interval_curve_queries():
    ib = IntervalBezier(CURVE.points, CURVE.points)
    with pytest.raises(DomainError, match="t"):
        ib.evaluate([np.inf])
    with pytest.raises(GeometryError, match="points"):
        ib.contains([[0.0]], [0.5])
    for r in (-1, 1.5, None):
        with pytest.raises(DegreeError, match="r"):
            ib.elevate(r)
    with pytest.raises(DomainError, match="segment"):
        ib.segment(0.7, 0.2)


def test_subdivide_parameter():
    ib = IntervalBezier(CURVE.points, CURVE.points)
    for t in (math.nan, 0.0, 1.0):
        with pytest.raises(DomainError, match="t"):
            ib.subdivide(t)


def test_small_helpers():
    from cagd_wb.core.interval import bernstein_derivative_bounds, interval_const
    with pytest.raises(DomainError, match="den"):
        interval_const(1, 0)
    with pytest.raises(GeometryError, match="num"):
        interval_const(0.5, 3)
    with pytest.raises(GeometryError, match="amount"):
        Interval(1.0, 2.0).widen(-1.0)
    with pytest.raises(GeometryError, match="amount"):
        Interval(1.0, 2.0).widen(np.nan)
    for r in (-1, 0.5, None):
        with pytest.raises(DegreeError, match="r"):
            bernstein_derivative_bounds([0.0, 1.0, 3.0], r)
    with pytest.raises(GeometryError, match="coeffs"):
        bernstein_derivative_bounds([0.0, np.inf], 1)


def test_contains_curve_arguments():
    ib = IntervalBezier(CURVE.points - 0.1, CURVE.points + 0.1)
    with pytest.raises(GeometryError, match="max_depth"):
        ib.contains_curve(CURVE, max_depth=-1)
    with pytest.raises(GeometryError, match="max_nodes"):
        ib.contains_curve(CURVE, max_nodes=0)
    with pytest.raises(GeometryError, match="slack"):
        ib.contains_curve(CURVE, slack=np.nan)
    with pytest.raises(GeometryError, match="curve"):
        ib.contains_curve([[0.0, 0.0], [1.0]])
    assert ib.contains_curve(CURVE)[0] is True

"""Bad input to the intersection kernel (issues 11 and 15): a cagd_wb.errors exception of the exact class whose
message names the curve (or argument) and the problem, never a silent empty answer."""
import numpy as np
import pytest

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve, clamped_knots
from cagd_wb.core.intersect import (MAX_INTERSECT_DEGREE, intersect, intersect_batch, intersect_line,
                                    intersections, overlaps, self_intersections)
from cagd_wb.errors import DegreeError, GeometryError, ToleranceError

LINE_A = BezierCurve([[0, 0], [1, 1.0]])
LINE_B = BezierCurve([[0, 1], [1, 0.0]])


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_control_points_name_the_curve(bad):
    with pytest.raises(GeometryError, match="curve 1 control points: non-finite"):
        intersect([[0.0, bad], [1.0, 1.0]], LINE_B)
    with pytest.raises(GeometryError, match="curve 2 control points: non-finite"):
        intersect(LINE_A, [[0.0, 0.0], [bad, 1.0]])


def test_zero_length_curve_names_the_curve():
    with pytest.raises(GeometryError, match="curve 2 is degenerate: a zero-length curve"):
        intersect(LINE_A, BezierCurve([[0.5, 0.5]] * 4))
    with pytest.raises(GeometryError, match="curve 1 is degenerate: a zero-length curve"):
        intersections([[2.0, 3.0], [2.0, 3.0]], LINE_A)


def test_degree_above_the_limit():
    n = MAX_INTERSECT_DEGREE + 1
    wavy = BezierCurve(np.column_stack([np.linspace(0, 1, n + 1), np.sin(np.arange(n + 1))]))
    with pytest.raises(DegreeError, match=f"curve 1 has degree {n}, above {MAX_INTERSECT_DEGREE}"):
        intersect(wavy, LINE_B)
    with pytest.raises(DegreeError, match=f"curve 2 has degree {n}"):
        intersect(LINE_A, wavy.points)
    knots = clamped_knots(n, n + 1)
    with pytest.raises(DegreeError, match=f"curve 2 has degree {n}"):
        intersect(LINE_A, BSplineCurve(n, knots, wavy.points))
    with pytest.raises(DegreeError, match=f"P has degree {n}"):
        intersect_batch(wavy.points[None], LINE_B.points[None])


@pytest.mark.parametrize("tol", [np.nan, -1e-9, 0.0, np.inf, None, "1e-9"])
def test_bad_tolerance(tol):
    # Crossing segments: tol = nan used to return [] silently.
    with pytest.raises(ToleranceError, match="tol"):
        intersect(LINE_A, LINE_B, tol=tol)
    with pytest.raises(ToleranceError, match="tol"):
        overlaps(LINE_A, LINE_B, tol=tol)
    with pytest.raises(ToleranceError, match="tol"):
        intersect_batch(LINE_A.points[None], LINE_B.points[None], tol=tol)
    with pytest.raises(ToleranceError, match="tol"):
        self_intersections(LINE_A, tol=tol)


def test_bad_counts_and_methods():
    with pytest.raises(GeometryError, match="max_tasks"):
        intersect(LINE_A, LINE_B, max_tasks=0)
    with pytest.raises(GeometryError, match="max_tasks"):
        intersect(LINE_A, LINE_B, max_tasks=2.5)
    with pytest.raises(GeometryError, match="unknown intersection method 'magic'"):
        intersect(LINE_A, LINE_B, method="magic")


def test_batch_bad_arrays():
    P = np.array([[[0, 0], [1, np.nan]]])
    with pytest.raises(GeometryError, match="P: non-finite"):
        intersect_batch(P, LINE_B.points[None])
    with pytest.raises(GeometryError, match="Q\\[0\\] is degenerate: a zero-length curve"):
        intersect_batch(LINE_A.points[None], np.ones((1, 3, 2)))
    with pytest.raises(GeometryError, match="wP"):
        intersect_batch(LINE_A.points[None], LINE_B.points[None], wP=np.array([[1.0, -1.0]]))


def test_bad_line():
    with pytest.raises(GeometryError, match="line: non-finite"):
        intersect_line(LINE_A, (np.nan, 1.0, 0.0))


def test_same_edge_twice_is_an_overlap():
    """The same curve passed twice: one coincident range over the whole domain, no isolated points."""
    knots = clamped_knots(3, 7, [3.0, 4.0, 5.0], domain=(2.0, 6.0))
    bs = BSplineCurve(3, knots, np.array([[0, 0], [1, 1], [2, -1], [3, 1], [4, -1], [5, 1], [6, 0.0]]))
    for c in (bs, BezierCurve([[0, 0], [1, 2], [2, -2], [3, 0.0]])):
        res = intersections(c, c)
        lo, hi = c.domain if hasattr(c, "domain") else c.interval
        assert res.params.shape == (0, 2)
        assert len(res.overlaps) == 1
        (s0, s1), (t0, t1) = res.overlaps[0]
        assert (s0, s1, t0, t1) == pytest.approx((lo, hi, lo, hi), abs=1e-9)

"""Offsets against FreeCAD's OCC: Part.OffsetCurve, approximateBSpline, makeOffset2D."""
import numpy as np
import pytest

from cagd_wb.checks.offset import BENCH_POLES, hausdorff_to_shape
from cagd_wb.samples.offset import dented_profile
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.offset import OffsetCurve, distance_to_curve, offset_wire
from cagd_wb.occ import to_edge, to_part
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()


def _occ_offset(base, d):
    return Part.OffsetCurve(to_part(base, three_d=True), d, FreeCAD.Vector(0, 0, 1))


@pytest.mark.parametrize("base", [
    BezierCurve(BENCH_POLES),
    BezierCurve(BENCH_POLES, [1.0, 2.5, 0.4, 1.2]),
    BSplineCurve(3, [0, 0, 0, 0, .3, .6, 1, 1, 1, 1], [[0, 0], [1, 2], [2, -1], [3, 1], [4, 0], [5, 2]]),
])
@pytest.mark.parametrize("d", [0.2, -0.7, 1.3])
def test_exact_offset_equals_part_offsetcurve(base, d):
    rng = np.random.default_rng(4)
    t = rng.uniform(0, 1, 40)
    ours = OffsetCurve(base, d).evaluate(t)
    occ = _occ_offset(base, d)
    theirs = np.array([[v.x, v.y] for v in (occ.value(float(x)) for x in t)])
    assert np.abs(ours - theirs).max() <= 1e-12 * max(1.0, np.abs(base.points).max())


def test_fewer_poles_than_occ_with_proven_bound():
    base = BezierCurve(BENCH_POLES)
    oc = OffsetCurve(base, 0.2)
    occ = _occ_offset(base, 0.2)
    t = np.linspace(0, 1, 20001)
    for tol in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6):
        spline, bound = oc.approximate(tol)
        theirs = occ.approximateBSpline(tol, 200, 3, "C2")
        assert spline.points.shape[0] < theirs.NbPoles
        measured = np.linalg.norm(spline.evaluate(t) - oc.evaluate(t), axis=1).max()
        assert measured <= bound <= tol
        # OCC evaluates our B-spline the same way (the result is an ordinary Part.BSplineCurve).
        part = to_part(spline, three_d=True)
        got = np.array([[v.x, v.y] for v in (part.value(float(x)) for x in t[::500])])
        assert np.abs(got - spline.evaluate(t[::500])).max() <= 1e-12


def test_trimmed_matches_makeoffset2d_and_succeeds_where_it_fails():
    base = dented_profile(1.0)
    wire = Part.Wire([to_edge(base)])
    for d in (0.5, -0.5):
        pieces, _ = OffsetCurve(base, d).trimmed(1e-4)
        occ = wire.makeOffset2D(d, 0, False, False, False)
        assert hausdorff_to_shape(pieces, occ) <= 1e-3
    with pytest.raises(Exception):
        wire.makeOffset2D(-1.5, 0, False, False, False)
    pieces, _ = OffsetCurve(base, -1.5).trimmed(1e-4)
    assert pieces
    for pc in pieces:
        for p in pc.evaluate(np.linspace(*pc.domain, 15)):
            assert abs(distance_to_curve(base, p) - 1.5) <= 1e-4


def test_wire_arc_join_matches_makeoffset2d():
    pts = [[0, 0], [3, 0], [3, 2], [1.5, 3], [0, 2], [0, 0]]
    curves = [BezierCurve([pts[i], pts[i + 1]]) for i in range(5)]
    # Replace one side by a curved edge to exercise the curved offsets.
    curves[2] = BezierCurve([[3, 2], [3, 3], [1.5, 3]])
    wire = Part.Wire([to_edge(c) for c in curves])
    for d, join in ((0.4, 0), (-0.3, 0)):
        ours = offset_wire(curves, d, 1e-5, join="arc")
        occ = wire.makeOffset2D(d, join, False, False, False)
        assert hausdorff_to_shape(ours, occ) <= 1e-4

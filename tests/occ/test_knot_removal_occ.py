"""Knot removal against OCC's removeKnot: the same exact removals, and ours succeeds wherever OCC does."""
import numpy as np
import pytest

from cagd_wb.core import knot_removal as kr
from cagd_wb.core.bspline import BSplineCurve, clamped_knots
from cagd_wb.occ import from_part, to_part
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()
EPS = np.finfo(float).eps


def sample_dev(a, b):
    t = np.linspace(0, 1, 4001)
    return np.linalg.norm(a.evaluate(t) - b.evaluate(t), axis=1).max()


@pytest.mark.parametrize("seed", range(6))
def test_exact_removal_matches_occ(seed):
    rng = np.random.default_rng(seed)
    p = 2 + seed % 3
    c = BSplineCurve(p, clamped_knots(p, p + 4), rng.normal(size=(p + 4, 3)))
    u, r = 0.37, min(2, p)
    d = c.insert_knot(u, r)
    ours = d.remove_knot(u, r)
    part = to_part(d)
    assert part.removeKnot(part.getKnots().index(u) + 1, part.getMultiplicities()[part.getKnots().index(u)] - r,
                           1e-9)
    occ = from_part(part)
    assert np.array_equal(occ.knots, ours.knots)
    scale = 1 + np.abs(c.points).max()
    # Both recover c's points to rounding: our default tol (64 ulps a removal) plus OCC's own Boehm rounding.
    assert np.abs(occ.points - ours.points).max() <= 2 * kr._exact_tol(c.points, None, r) + 16 * EPS * scale


@pytest.mark.parametrize("delta", [1e-6, 1e-4, 1e-2])
@pytest.mark.parametrize("factor", [1.0, 2.0, 5.0, 20.0])
def test_ours_removes_wherever_occ_does_with_a_smaller_deviation(delta, factor):
    rng = np.random.default_rng(1)
    c = BSplineCurve(3, clamped_knots(3, 9), rng.normal(size=(9, 3)))
    d = c.insert_knot(0.37, 1)
    pts = d.points.copy()
    pts[4] += delta * np.array([1.0, -1.0, 0.5])
    d = BSplineCurve(3, d.knots, pts)
    tol = factor * delta
    part = to_part(d)
    occ_ok = part.removeKnot(part.getKnots().index(0.37) + 1, 0, tol)
    ours, removed, bound = kr.remove_knot(d, 0.37, 1, tol)
    if occ_ok:
        assert removed == 1
        assert sample_dev(d, ours) <= sample_dev(d, from_part(part))
    if removed:
        assert sample_dev(d, ours) <= bound <= tol

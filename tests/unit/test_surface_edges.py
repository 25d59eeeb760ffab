"""Isocurves (exact) and the C^n order of joins between Bézier patches (§15.5)."""
import numpy as np
import pytest
from hypothesis import given, strategies as st

from strategies import examples
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineSurface, clamped_knots
from cagd_wb.core.surface_edges import isocurve, join_continuity
from cagd_wb.errors import GeometryError, DegreeError

EPS = np.finfo(float).eps


@examples(20)
@given(st.integers(0, 2 ** 31), st.booleans(), st.floats(0, 1), st.sampled_from(["u", "v"]))
def test_isocurves_are_exact(seed, rational, value, direction):
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(6, 5, 3))
    w = rng.uniform(0.3, 3, (6, 5)) if rational else None
    surf = BSplineSurface(3, 2, clamped_knots(3, 6), clamped_knots(2, 5), pts, w)
    c = isocurve(surf, direction, value)
    x = np.linspace(0, 1, 17)
    on = surf.evaluate(x, np.full(17, value)) if direction == "u" else surf.evaluate(np.full(17, value), x)
    # Basis blends of ~12 homogeneous points each way; the weight ratio (<= 10) scales the projection.
    assert np.allclose(c.evaluate(x), on, rtol=0, atol=1e3 * EPS * np.abs(pts).max())


def split_pair(mult, seed=0):
    """Two bicubic Bézier patches of a B-spline with the interior u knot 1/2 of multiplicity ``mult``:
    equal halves, so the pieces are C^(3 - mult) in their own parameters as well."""
    rng = np.random.default_rng(seed)
    nu = 4 + mult
    ku = np.r_[np.zeros(4), np.full(mult, 0.5), np.ones(4)]
    surf = BSplineSurface(3, 3, ku, clamped_knots(3, 4), rng.normal(size=(nu, 4, 3)))
    pieces = surf.to_bezier()
    return [BezierSurface(h[..., :-1]) for _, _, h in pieces]


@pytest.mark.parametrize("mult", [1, 2, 3])
def test_join_order_is_degree_minus_multiplicity(mult):
    a, b = split_pair(mult)
    order, dev = join_continuity(a, b)
    assert order == 3 - mult
    # Random control points: the next order fails by far more than rounding.
    assert dev[order + 1] > 1e-6


def test_join_across_other_edges_and_reversed_direction():
    a, b = split_pair(1, seed=3)
    # b turned so its start edge is t = 1 running the other way: the same join.
    pb = np.swapaxes(b.points[::-1, ::-1], 0, 1)
    order, _ = join_continuity(a, BezierSurface(pb), "s1", "t1")
    assert order == 2


def test_bad_input():
    a, b = split_pair(1)
    far = BezierSurface(b.points + 1.0)
    with pytest.raises(GeometryError, match="b: its edge s0 does not coincide with a's edge s1"):
        join_continuity(a, far)
    with pytest.raises(GeometryError, match="edge_a: must be one of"):
        join_continuity(a, b, "x1")
    with pytest.raises(GeometryError, match="a: rational patches"):
        join_continuity(BezierSurface(a.points, np.full(a.points.shape[:2], 2.0)), b)
    with pytest.raises(DegreeError, match="max_order"):
        join_continuity(a, b, max_order=9)
    surf = BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], np.zeros((2, 2, 3)))
    with pytest.raises(GeometryError, match="direction: must be 'u' or 'v'"):
        isocurve(surf, "w", 0.5)

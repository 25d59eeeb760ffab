"""The kernel against OCC: lossless to_part/from_part, and equal evaluation at random parameters (1e-12 rel.)."""
import os
import sys

import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "unit"))
from strategies import coords, knot_vectors, weights  # noqa: E402

from cagd_wb.core.bezier import BezierCurve  # noqa: E402
from cagd_wb.core.bezier_surface import BezierSurface  # noqa: E402
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface  # noqa: E402
from cagd_wb.occ import from_part, to_part  # noqa: E402
from cagd_wb.errors import GeometryError  # noqa: E402
from cagd_wb.occ.freecad import import_freecad  # noqa: E402

FreeCAD, Part = import_freecad()
REL = 1e-12


def occ_holds(*knot_vectors):
    """OCC refuses distinct knots closer than about an ulp; such vectors must give a GeometryError."""
    for k in knot_vectors:
        d = np.diff(np.unique(k))
        if d.size and np.min(d) <= 4 * np.spacing(np.abs(k).max() + 1):
            return False
    return True


def vec(v, dim):
    return np.array([v.x, v.y] if dim == 2 else [v.x, v.y, v.z])


@st.composite
def bezier_curves(draw):
    n = draw(st.integers(1, 12))
    dim = draw(st.sampled_from([2, 3]))
    p = draw(hnp.arrays(np.float64, (n + 1, dim), elements=coords))
    w = draw(weights(n + 1)) if draw(st.booleans()) else None
    return BezierCurve(p, w)


@st.composite
def bspline_curves(draw):
    p = draw(st.integers(1, 6))
    n = draw(st.integers(p + 1, p + 8))
    dim = draw(st.sampled_from([2, 3]))
    pts = draw(hnp.arrays(np.float64, (n, dim), elements=coords))
    w = draw(weights(n)) if draw(st.booleans()) else None
    if draw(st.booleans()):  # periodic, built from n distinct points
        per = np.sort(draw(hnp.arrays(np.float64, (n - 1,), elements=st.floats(0.02, 0.98, allow_subnormal=False))))
        knots = np.concatenate([[0.0], np.unique(per), [1.0]])
        if knots.size != n + 1 or np.min(np.diff(knots)) < 1e-3:
            knots = None
        return BSplineCurve.periodic_from(p, pts, w, knots=knots)
    k = draw(knot_vectors(p, n, clamped=draw(st.booleans())))
    return BSplineCurve(p, k, pts, w)


def _same(a, b):
    assert type(a) is type(b)
    assert np.array_equal(a.points, b.points)
    ones = np.ones(a.points.shape[:-1])
    wa = ones if a.weights is None else a.weights
    wb = ones if b.weights is None else b.weights
    if np.all(np.abs(wa - wa.flat[0]) <= 4 * np.spacing(np.abs(wa).max())):
        # OCC may store all-equal weights as ones (curves do, surfaces don't; it calls weights a few ulps
        # apart equal): the same geometry to rounding, since a common weight factor cancels.
        assert np.array_equal(wb, wa) or np.array_equal(wb, ones)
    else:
        assert np.array_equal(wa, wb)


@given(bezier_curves())
def test_bezier_round_trip_and_evaluation(c):
    g = to_part(c)
    assert isinstance(g, Part.Geom2d.BezierCurve2d if c.dim == 2 else Part.BezierCurve)
    back = from_part(g)
    _same(c, back)
    t = np.random.default_rng(0).random(9)
    ref = np.array([vec(g.value(float(x)), c.dim) for x in t])
    scale = 1 + np.abs(c.points).max()
    assert np.allclose(c.evaluate(t), ref, rtol=0, atol=REL * scale * 4)
    if c.dim == 3:
        d1 = np.array([vec(g.getD1(float(x))[1], 3) for x in t])
        # The quotient rule's rounding grows with the degree and the spread of the weights (OCC 7.8 is off by
        # 4e-12 relative on degree-12 rational curves): the tolerance carries that condition factor.
        spread = 1.0 if c.weights is None else c.weights.max() / c.weights.min()
        # OCC evaluates from a power-basis cache whose rounding is about eps sum|a_j| (cagd_wb.core.
        # interval_approx measured it), times n for the derivative, over the smallest weight.
        from cagd_wb.core.bernstein import bernstein_to_power
        power = np.abs(bernstein_to_power(c.homogeneous())).sum(axis=0).max()
        wmin = 1.0 if c.weights is None else c.weights.min()
        tol = (1e-13 * c.degree * spread * scale * max(1.0, np.abs(d1).max())
               + 16 * np.finfo(float).eps * c.degree * power / wmin)
        assert np.allclose(c.derivative(t), d1, rtol=0, atol=tol)


@given(bspline_curves())
def test_bspline_round_trip_and_evaluation(c):
    if not occ_holds(c.knots):
        with pytest.raises(GeometryError, match="OCC refused"):
            to_part(c)
        return
    g = to_part(c)
    assert bool(g.isPeriodic()) == c.periodic
    back = from_part(g)
    _same(c, back)
    assert np.array_equal(back.knots, c.knots) and back.periodic == c.periodic
    a, b = c.domain
    t = a + (b - a) * np.random.default_rng(1).random(9)
    ref = np.array([vec(g.value(float(x)), c.dim) for x in t])
    scale = 1 + np.abs(c.points).max()
    assert np.allclose(c.evaluate(t), ref, rtol=0, atol=REL * scale * 4)


def test_bezier_on_another_interval_keeps_its_parametrization():
    c = BezierCurve([[0, 0, 0], [1, 2, 0], [3, -1, 1], [4, 1, 0]], interval=(2.0, 5.0))
    g = to_part(c)
    assert isinstance(g, Part.BSplineCurve)
    assert (g.FirstParameter, g.LastParameter) == (2.0, 5.0)
    assert np.allclose(vec(g.value(3.1), 3), c.evaluate(3.1), atol=1e-14)


@st.composite
def bspline_surfaces(draw):
    pu, pv = draw(st.integers(1, 4)), draw(st.integers(1, 4))
    nu, nv = draw(st.integers(pu + 1, pu + 4)), draw(st.integers(pv + 1, pv + 4))
    ku = draw(knot_vectors(pu, nu, clamped=draw(st.booleans())))
    kv = draw(knot_vectors(pv, nv, clamped=draw(st.booleans())))
    pts = draw(hnp.arrays(np.float64, (nu, nv, 3), elements=coords))
    w = draw(hnp.arrays(np.float64, (nu, nv), elements=st.floats(0.2, 5))) if draw(st.booleans()) else None
    return BSplineSurface(pu, pv, ku, kv, pts, w)


@given(bspline_surfaces())
def test_bspline_surface_round_trip_evaluation_and_derivatives(s):
    if not occ_holds(s.knots_u, s.knots_v):
        with pytest.raises(GeometryError, match="OCC refused"):
            to_part(s)
        return
    g = to_part(s)
    back = from_part(g)
    _same(s, back)
    assert np.array_equal(back.knots_u, s.knots_u)
    assert np.array_equal(back.knots_v, s.knots_v)
    (a, b), (c, d) = s.domain
    rng = np.random.default_rng(2)
    u, v = a + (b - a) * rng.random(7), c + (d - c) * rng.random(7)
    ref = np.array([vec(g.value(float(x), float(y)), 3) for x, y in zip(u, v)])
    scale = 1 + np.abs(s.points).max()
    assert np.allclose(s.evaluate(u, v), ref, rtol=0, atol=REL * scale * 4)
    D = s.derivatives(u, v, 1)
    du = np.array([vec(g.getDN(float(x), float(y), 1, 0), 3) for x, y in zip(u, v)])
    dv = np.array([vec(g.getDN(float(x), float(y), 0, 1), 3) for x, y in zip(u, v)])
    dscale = scale * max(1.0, np.abs(du).max(), np.abs(dv).max())
    assert np.allclose(D[1, 0], du, rtol=0, atol=1e-11 * dscale)
    assert np.allclose(D[0, 1], dv, rtol=0, atol=1e-11 * dscale)


def test_periodic_surface_round_trip():
    g = Part.BSplineSurface()
    V = FreeCAD.Vector
    poles = [[V(np.cos(a) * (2 + z), np.sin(a) * (2 + z), z) for z in (0.0, 0.5, 1.0, 1.5)]
             for a in np.linspace(0, 2 * np.pi, 6, endpoint=False)]
    g.buildFromPolesMultsKnots(poles, [1] * 7, [4, 4], [0, 1, 2, 3, 4, 5, 6], [0, 1], True, False, 3, 3)
    s = from_part(g)
    assert s.periodic_u and not s.periodic_v
    back = to_part(s)
    assert back.isUPeriodic() and back.NbUPoles == 6
    for x, y in [(0.3, 0.2), (4.9, 0.8), (0.0, 0.5)]:
        assert np.allclose(s.evaluate(x, y), vec(g.value(x, y), 3), atol=1e-13)


@given(st.integers(1, 5), st.integers(1, 5), st.booleans(), st.data())
def test_bezier_surface_round_trip_and_evaluation(m, n, rational, data):
    pts = data.draw(hnp.arrays(np.float64, (m + 1, n + 1, 3), elements=coords))
    w = data.draw(hnp.arrays(np.float64, (m + 1, n + 1), elements=st.floats(0.2, 5))) if rational else None
    s = BezierSurface(pts, w)
    g = to_part(s)
    back = from_part(g)
    _same(s, back)
    rng = np.random.default_rng(3)
    u, v = rng.random(5), rng.random(5)
    ref = np.array([vec(g.value(float(x), float(y)), 3) for x, y in zip(u, v)])
    assert np.allclose(s.evaluate(u, v), ref, rtol=0, atol=REL * (1 + np.abs(pts).max()) * 4)


@given(bspline_curves(), st.floats(0.05, 0.95))
def test_knot_insertion_matches_occ(c, x):
    # OCC 7.6 leaves an unclamped curve unchanged when asked to raise an interior knot to multiplicity p
    # (and some clamped ones at existing knots, below); our insertion is checked for invariance in tests/unit.
    clamped = c.knots[0] == c.knots[c.degree] and c.knots[-1] == c.knots[-1 - c.degree]
    if c.periodic or not clamped:
        return
    a, b = c.domain
    u = a + x * (b - a)
    if np.sum(c.knots == u) >= c.degree or not occ_holds(c.knots, np.append(c.knots, u)):
        return
    ours = c.insert_knot(u)
    g = to_part(c)
    g.insertKnot(u, 1)
    theirs = from_part(g)
    if theirs.points.shape[0] == c.points.shape[0] and np.any(c.knots == u):
        return  # OCC 7.6 sometimes leaves the curve unchanged when u is already a knot: nothing to compare
    assert ours.points.shape == theirs.points.shape
    scale = 1 + np.abs(c.points).max()
    assert np.allclose(ours.points, theirs.points, rtol=0, atol=1e-12 * scale * 10)


@given(bspline_curves())
def test_degree_elevation_matches_occ(c):
    clamped = c.knots[0] == c.knots[c.degree] and c.knots[-1] == c.knots[-1 - c.degree]
    if not occ_holds(c.knots) or c.periodic or c.degree > 5 or not clamped:
        return  # OCC elevates clamped non-periodic curves in this form
    ours = c.elevate(1)
    g = to_part(c)
    g.increaseDegree(c.degree + 1)
    theirs = from_part(g)
    assert np.array_equal(ours.knots, theirs.knots)
    scale = 1 + np.abs(c.points).max()
    assert np.allclose(ours.points, theirs.points, rtol=0, atol=1e-10 * scale)


def test_errors_for_what_occ_cannot_hold():
    with pytest.raises(GeometryError, match="dimension 4"):
        to_part(BezierCurve(np.zeros((3, 4)) + np.arange(3)[:, None]))
    with pytest.raises(GeometryError, match="degree <= 25"):
        to_part(BezierCurve(np.random.default_rng(0).random((30, 3))))

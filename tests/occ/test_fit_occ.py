"""Fitting against OCC: pole counts of Part.BSplineCurve.approximate (C2, same degree, same tol), interpolation."""
import numpy as np
import pytest

from cagd_wb.core import fit
from cagd_wb.occ import from_part, to_part
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()
EPS = np.finfo(float).eps


def spiral(m=200):
    t = np.linspace(0, 1, m)
    return np.c_[np.cos(3 * t) * (1 + t), np.sin(5 * t), 0.3 * t ** 2]


def wave(m=300):
    t = np.linspace(0, 1, m)
    return np.c_[4 * t, np.sin(9 * t) * np.exp(-t), np.cos(2 * t) * t]


def helix(m=150):
    t = np.linspace(0, 4 * np.pi, m)
    return np.c_[np.cos(t), np.sin(t), 0.2 * t]


def occ_approximate(q, tol):
    c = Part.BSplineCurve()
    c.approximate(Points=[FreeCAD.Vector(*x) for x in q], DegMin=3, DegMax=3, Tolerance=tol,
                  Continuity="C2", ParamType="ChordLength")
    return c


@pytest.mark.parametrize("make", [spiral, wave, helix])
@pytest.mark.parametrize("tol", [1e-2, 1e-3, 1e-4, 1e-5])
def test_no_more_poles_than_occ_and_a_proven_bound(make, tol):
    q = make()
    occ = occ_approximate(q, tol)
    ours, bound, t = fit.approximate(q, tol, 3, "chord", feet=True)
    assert occ.Degree == 3
    assert ours.points.shape[0] <= occ.NbPoles
    assert bound <= tol
    # Our curve through OCC: at each point's foot parameter OCC's evaluation is within the bound plus its own
    # rounding (a cubic's value: 4 products and 3 sums of coordinates <= 3, ~12 eps a coordinate, x sqrt 3).
    part = to_part(ours)
    vals = np.array([[v.x, v.y, v.z] for v in (part.value(float(x)) for x in t)])
    scale = np.abs(q).max() + 1
    assert np.linalg.norm(vals - q, axis=1).max() <= bound + 12 * np.sqrt(3) * EPS * scale


def test_interpolate_agrees_with_occ_at_the_points():
    """OCC's interpolation and ours (same parameters) both meet the points; ours is lossless through Part."""
    q = spiral(30)
    u = fit.parameters(q, "centripetal")
    occ = Part.BSplineCurve()
    occ.interpolate(Points=[FreeCAD.Vector(*x) for x in q], Parameters=list(u))
    ours = fit.interpolate(q, 3, "centripetal")
    back = from_part(to_part(ours))
    occ_vals = np.array([[v.x, v.y, v.z] for v in (occ.value(float(x)) for x in u)])
    assert np.abs(back.evaluate(u) - q).max() <= 1e-12 * 3
    # OCC's own interpolation residual, to the Precision::Confusion it solves to.
    assert np.abs(occ_vals - q).max() <= 1e-7


def test_end_tangents_like_occ():
    """With the same parameters and end derivatives both curves have those derivatives at the ends."""
    q = spiral(20)
    u = fit.parameters(q)
    length = np.linalg.norm(np.diff(q, axis=0), axis=1).sum()
    tan = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    ours = fit.interpolate(q, 3, "chord", tangents=tan)
    occ = Part.BSplineCurve()
    occ.interpolate(Points=[FreeCAD.Vector(*x) for x in q], Parameters=list(u),
                    InitialTangent=FreeCAD.Vector(*(tan[0] * length)), FinalTangent=FreeCAD.Vector(*(tan[1] * length)),
                    Scale=False)
    d_occ = np.array([[v.x, v.y, v.z] for v in (occ.getD1(0.0)[1], occ.getD1(1.0)[1])])
    d_ours = ours.derivative(np.array([0.0, 1.0]))
    assert np.allclose(d_ours, d_occ, rtol=0, atol=1e-9 * length)


@pytest.mark.parametrize("seed", range(6))
def test_random_smooth_curves_no_more_poles_than_occ(seed):
    """The verify entry's random harmonics (cagd_wb.checks.toolkit) with a random tol in [1e-5, 1e-2]."""
    from cagd_wb.checks.toolkit import _smooth_points
    rng = np.random.default_rng(seed)
    q = _smooth_points(rng)
    tol = float(10 ** rng.uniform(-5, -2))
    ours, bound = fit.approximate(q, tol)
    assert bound <= tol
    assert ours.points.shape[0] <= occ_approximate(q, tol).NbPoles

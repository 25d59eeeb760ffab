"""Periodic OCC B-splines with knots of multiplicity above 1 (what `toNurbs()` gives for circles, ellipses,
cylinders, spheres, tori): `from_part` must read them as the same curve or surface, and `to_part` give them back
bit for bit. (They were read with their poles shifted by one knot span: a circle of radius 5 came back with
points at radius 10.)"""
import numpy as np
import pytest

from cagd_wb.occ import from_part, to_part
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()
EPS = np.finfo(float).eps


def _curves():
    V = FreeCAD.Vector
    circle = Part.Circle(V(1, 2, 0), V(0, 0, 1), 5)
    ellipse = Part.Ellipse(V(0, 0, 0), 6, 2)
    yield "circle", Part.Edge(circle).toNurbs().Edges[0].Curve
    yield "ellipse", Part.Edge(ellipse).toNurbs().Edges[0].Curve
    yield "tilted circle", Part.Edge(Part.Circle(V(0, 0, 3), V(1, 1, 1), 2)).toNurbs().Edges[0].Curve
    cubic = Part.BSplineCurve()
    cubic.buildFromPolesMultsKnots([V(np.cos(a), np.sin(a), 0.1 * a) for a in np.linspace(0, 6, 7)[:-1]],
                                   [2, 1, 2, 1, 2], [0.0, 0.25, 0.5, 0.75, 1.0], True, 3)
    yield "cubic with double knots", cubic


def _surfaces():
    yield "cylinder", Part.makeCylinder(2, 5).Faces[0].toNurbs().Faces[0].Surface
    yield "sphere", Part.makeSphere(3).Faces[0].toNurbs().Faces[0].Surface
    yield "torus", Part.makeTorus(4, 1).Faces[0].toNurbs().Faces[0].Surface


@pytest.mark.parametrize("name,geom", list(_curves()), ids=[n for n, _ in _curves()])
def test_periodic_curves_read_and_written_exactly(name, geom):
    assert geom.isPeriodic()
    ours = from_part(geom)
    t = np.linspace(geom.FirstParameter, geom.LastParameter, 97)
    occ = np.array([[*geom.value(float(x))] for x in t])
    size = float(np.abs(occ).max())
    # two evaluations of one rational B-spline: each a few dozen roundings of the poles' size, the quotient by
    # a weight >= 0.5 doubling it: 64 eps max|P| is well above both
    assert np.abs(ours.evaluate(t) - occ).max() <= 64 * EPS * size
    back = to_part(ours, three_d=True)
    assert back.isPeriodic()
    assert back.getMultiplicities() == geom.getMultiplicities()
    assert back.getKnots() == geom.getKnots()
    assert [tuple(p) for p in back.getPoles()] == [tuple(p) for p in geom.getPoles()]
    assert back.getWeights() == geom.getWeights()


@pytest.mark.parametrize("name,geom", list(_surfaces()), ids=[n for n, _ in _surfaces()])
def test_periodic_surfaces_read_and_written_exactly(name, geom):
    ours = from_part(geom)
    u0, u1, v0, v1 = geom.bounds()
    u, v = np.meshgrid(np.linspace(u0, u1, 13), np.linspace(v0, v1, 11), indexing="ij")
    u, v = u.ravel(), v.ravel()
    occ = np.array([[*geom.value(float(a), float(b))] for a, b in zip(u, v)])
    size = float(np.abs(occ).max())
    # tensor products: the roundings of both directions add (see the curve test): 128 eps max|P|
    assert np.abs(ours.evaluate(u, v) - occ).max() <= 128 * EPS * size
    back = to_part(ours)
    assert (back.isUPeriodic(), back.isVPeriodic()) == (geom.isUPeriodic(), geom.isVPeriodic())
    assert back.getUMultiplicities() == geom.getUMultiplicities()
    assert back.getVMultiplicities() == geom.getVMultiplicities()
    assert [[tuple(p) for p in row] for row in back.getPoles()] == [[tuple(p) for p in row]
                                                                   for row in geom.getPoles()]

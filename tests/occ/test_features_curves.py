"""The curve features without the GUI: geometry from the kernel, links, errors, save/reopen, JSON state."""
import base64
import json
import math
import zipfile

import numpy as np
import pytest

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve, clamped_knots
from cagd_wb.errors import DegreeError, GeometryError, KnotVectorError
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

from cagd_wb.features import base, curves  # noqa: E402
from cagd_wb.occ import shapes  # noqa: E402

PTS = [(0, 0, 0), (15, 40, 0), (45, -25, 0), (70, 30, 0), (90, 5, 0)]


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("FeatureTest")
    name = d.Name
    yield d
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


def _points(doc, coords):
    out = []
    for i, (x, y, z) in enumerate(coords):
        v = doc.addObject("Part::Vertex", f"V{i}")
        v.X, v.Y, v.Z = float(x), float(y), float(z)
        out.append((v, "Vertex1"))
    doc.recompute()
    return out


def test_bezier_shape_is_the_kernel_curve(doc):
    obj = curves.make_bezier(doc, points=PTS)
    doc.recompute()
    ref = BezierCurve(np.array(PTS, float))
    t = np.linspace(0, 1, 17)
    got = np.array([tuple(obj.Shape.Edges[0].valueAt(float(u))) for u in t])
    assert np.abs(got - ref.evaluate(t)).max() <= 1e-12 * 90


def test_bspline_from_linked_vertices_follows_them(doc):
    links = _points(doc, [(0, 0, 0), (10, 20, 0), (25, -5, 0), (40, 20, 0), (50, 0, 0)])
    obj = curves.make_bspline(doc, vertices=links)
    doc.recompute()
    assert obj.Degree == 3 and len(obj.Points) == 5
    ref = BSplineCurve(3, clamped_knots(3, 5), shapes.linked_points(obj.Vertices))
    e = obj.Shape.Edges[0]
    for u in np.linspace(0, 1, 9):
        assert (e.valueAt(float(u)) - FreeCAD.Vector(*ref.evaluate(u))).Length <= 1e-12 * 50
    links[2][0].Y = 30.0
    doc.recompute()
    assert obj.Points[2].y == 30.0 and "Invalid" not in obj.State


def test_rational_quarter_circle_and_its_comb(doc):
    r = 10.0
    arc = curves.make_bezier(doc, points=[(r, 0, 0), (r, r, 0), (0, r, 0)], weights=[1, math.sqrt(0.5), 1])
    comb = curves.make_comb(doc, (arc, "Edge1"), scale=20.0, density=11)
    doc.recompute()
    assert abs(arc.Shape.Length - math.pi * r / 2) <= 1e-9
    assert abs(comb.MaxCurvature - 1 / r) <= 1e-12
    teeth = comb.Shape.SubShapes[0].Edges
    assert len(teeth) == 11
    assert all(abs(t.Length - 20.0 / r) <= 1e-9 for t in teeth)   # tooth = Scale * curvature
    # teeth point away from the centre of curvature (the origin)
    assert all(t.Vertexes[-1].Point.Length > t.Vertexes[0].Point.Length for t in teeth)


def test_comb_on_a_straight_edge_and_on_a_sketch(doc):
    line = doc.addObject("Part::Line", "Line")
    line.X2 = 10.0
    sk = doc.addObject("Sketcher::SketchObject", "Sketch")
    sk.addGeometry(Part.ArcOfCircle(Part.Circle(FreeCAD.Vector(), FreeCAD.Vector(0, 0, 1), 5.0), 0.0, 2.0), False)
    sk.Placement.Base = FreeCAD.Vector(0, 0, 3)
    flat = curves.make_comb(doc, (line, "Edge1"))
    arc = curves.make_comb(doc, (sk, "Edge1"), density=8)
    doc.recompute()
    assert "Invalid" not in flat.State and flat.MaxCurvature == 0.0
    assert abs(arc.MaxCurvature - 0.2) <= 1e-12
    assert abs(arc.Shape.BoundBox.ZMin - 3.0) <= 1e-12        # global coordinates: the sketch's placement
    assert abs(max(t.Length for t in arc.Shape.SubShapes[0].Edges) - 0.25 * 10.0) <= 1e-9  # automatic scale


@pytest.mark.parametrize("setup, error, message", [
    (lambda d: curves.make_bspline(d, points=PTS, degree=9), DegreeError,
     "Degree: degree 9 needs at least 10 control points, got 5"),
    (lambda d: curves.make_bspline(d, points=PTS, degree=0), DegreeError, "Degree: must be >= 1, got 0"),
    (lambda d: curves.make_bspline(d, points=PTS, knots=[0, 0, 0, 0, 1, 0.5, 1, 1, 1]), KnotVectorError,
     "Knots: "),
    (lambda d: curves.make_bezier(d, points=PTS, weights=[1, 1, -1, 1, 1]), GeometryError,
     "Weights: weight 2 is -1"),
    (lambda d: curves.make_bezier(d, points=PTS, weights=[1, 1]), GeometryError,
     "Weights: 2 weights for 5 control points"),
    (lambda d: curves.make_bezier(d, points=[(1, 2, 3), (1, 2, 3)]), GeometryError,
     "Points: all 2 control points coincide"),
])
def test_bad_input_names_the_problem_and_keeps_the_last_shape(doc, setup, error, message):
    obj = setup(doc)
    with pytest.raises(error) as info:
        obj.Proxy.execute(obj)
    assert str(info.value).startswith(message)
    doc.recompute()
    assert "Invalid" in obj.State


def test_failed_recompute_keeps_the_previous_shape(doc):
    obj = curves.make_bspline(doc, points=PTS)
    doc.recompute()
    length = obj.Shape.Length
    obj.Degree = 7
    doc.recompute()
    assert "Invalid" in obj.State and obj.Shape.Length == length
    obj.Degree = 2
    doc.recompute()
    assert "Invalid" not in obj.State and obj.Shape.Length != length


def test_save_reopen_json_state_and_migration(doc, tmp_path):
    links = _points(doc, PTS)
    spl = curves.make_bspline(doc, vertices=links)
    bez = curves.make_bezier(doc, points=PTS)
    comb = curves.make_comb(doc, (bez, "Edge1"))
    doc.recompute()
    spl.SchemaVersion = 0
    spl.removeProperty("Knots")       # a file from before Knots existed: restore adds it back
    lengths = {o.Name: o.Shape.Length for o in (spl, bez, comb)}
    path = str(tmp_path / "curves.FCStd")
    doc.saveAs(path)
    with zipfile.ZipFile(path) as z:
        xml = z.read("Document.xml").decode()
    states = [json.loads(base64.b64decode(c.split('"', 1)[0])) for c in xml.split('<Python value="')[1:]]
    assert sorted(s["type"] for s in states) == ["CAGD::BSplineCurve", "CAGD::BezierCurve", "CAGD::CurvatureComb"]
    name = doc.Name
    FreeCAD.closeDocument(name)
    d = FreeCAD.openDocument(path)
    try:
        again = d.getObject("BSplineCurve")
        assert "Knots" in again.PropertiesList and again.SchemaVersion == 1
        d.recompute()
        for n, length in lengths.items():
            o = d.getObject(n)
            assert "Invalid" not in o.State and abs(o.Shape.Length - length) <= 1e-9 * length
            assert base.is_proxy(o)
    finally:
        FreeCAD.closeDocument(d.Name)


def test_proxy_state_is_small_json():
    proxy = curves.BezierCurveProxy.__new__(curves.BezierCurveProxy)
    assert json.loads(json.dumps(proxy.__getstate__())) == {"type": "CAGD::BezierCurve", "schema": 1}
    assert proxy.dumps() == proxy.__getstate__() and proxy.__setstate__({"type": "x"}) is None


def test_edge_derivatives_use_the_kernel_on_placed_bsplines():
    spline = Part.BSplineCurve()
    spline.buildFromPoles([FreeCAD.Vector(*p) for p in PTS], False, 3)
    edge = spline.toShape()
    edge.Placement = FreeCAD.Placement(FreeCAD.Vector(1, 2, 3), FreeCAD.Rotation(10, 20, 30))
    u = np.linspace(*edge.ParameterRange, 7)
    p, d1, d2 = shapes.edge_derivatives(edge, u)
    for i, x in enumerate(u):
        assert np.allclose(p[i], tuple(edge.valueAt(float(x))), rtol=0, atol=1e-12 * 100)
        assert np.allclose(d1[i], tuple(edge.derivative1At(float(x))), rtol=0, atol=1e-11 * 100)
        assert np.allclose(d2[i], tuple(edge.derivative2At(float(x))), rtol=0, atol=1e-10 * 100)

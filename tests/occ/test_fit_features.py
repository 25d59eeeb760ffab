"""The fitting features without the GUI: sources (vertices, sketch points, clouds), the kernel's curve as the
shape, the proven bound beside OCC's pole count, fairing's combs, bad input naming the property, save/reopen."""
import base64
import json
import zipfile

import numpy as np
import pytest

from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

from cagd_wb.core import fit as core_fit  # noqa: E402
from cagd_wb.errors import DegreeError, GeometryError, SelectionError, ToleranceError  # noqa: E402
from cagd_wb.features import base, fit  # noqa: E402
from cagd_wb.occ import from_part, toolkit  # noqa: E402
from cagd_wb.samples import fit as samples_fit  # noqa: E402

EPS = np.finfo(float).eps


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("FitFeatureTest")
    name = d.Name
    yield d
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


def xyz(vectors):
    return np.array([[v.x, v.y, v.z] for v in vectors], dtype=float)


def cloud_xyz(cloud):
    return xyz(cloud.Points.Points)


def test_approximate_of_a_cloud_is_the_kernels_fit_with_a_proven_bound(doc):
    cloud = samples_fit.wave_cloud(doc, count=150, noise=0.05)
    obj = fit.make_approximate(doc, [cloud], tolerance=0.1)
    doc.recompute()
    assert "Invalid" not in obj.State, obj.getStatusString()
    q = cloud_xyz(cloud)
    ref, bound = core_fit.approximate(q, 0.1, 3, "chord")
    curve = from_part(obj.Shape.Edges[0].Curve)
    t = np.linspace(0, 1, 33)
    assert np.abs(curve.evaluate(t) - ref.evaluate(t)).max() <= 0.0  # the same floats through Part, lossless
    assert obj.Bound == bound <= obj.Tolerance
    assert obj.Poles == ref.points.shape[0] and obj.PointCount == len(q)
    # The target: no more poles than OCC's approximate at the same degree and tolerance.
    assert 0 < obj.Poles <= obj.OccPoles
    # Every point within the bound of the edge, as OCC measures it (its extrema solver converges to ~1e-9
    # of the size, far below the bound's margin: allow that).
    edge = obj.Shape.Edges[0]
    worst = max(edge.distToShape(Part.Vertex(FreeCAD.Vector(*p)))[0] for p in q)
    assert worst <= obj.Bound + 1e-9 * np.abs(q).max()
    # No oscillation between the points: the curve is about as long as their polyline (noise 0.05 shortens
    # the curve against the jittered polyline, a good fit stays within a few per cent).
    assert 0.9 < obj.LengthRatio < 1.05
    # The whiskers: feet on the curve, one a point.
    feet = xyz(obj.Feet)
    assert feet.shape == q.shape and np.all(np.linalg.norm(feet - q, axis=1) <= obj.Bound)


def test_interpolate_through_linked_vertices_follows_them(doc):
    links = samples_fit.wave_vertices(doc, "V", count=7)
    doc.recompute()
    obj = fit.make_interpolate(doc, links, parametrization="centripetal")
    doc.recompute()
    edge = obj.Shape.Edges[0]
    q = xyz([o.Shape.Vertexes[0].Point for o, _ in links])
    u = core_fit.parameters(q, "centripetal")
    on = xyz([edge.valueAt(float(x)) for x in u])
    # interpolate meets the points to rounding (the kernel's 1e-12 target), OCC evaluates the same curve.
    assert np.abs(on - q).max() <= 1e-12 * np.abs(q).max()
    assert obj.Bound <= 1e-12 * np.abs(q).max()
    assert obj.OccPoles == obj.Poles + 2  # OCC's cubic interpolation adds two end conditions as poles
    links[3][0].Y = links[3][0].Y.Value + 10.0
    doc.recompute()
    moved = obj.Shape.Edges[0].valueAt(float(core_fit.parameters(
        xyz([o.Shape.Vertexes[0].Point for o, _ in links]), "centripetal")[3]))
    assert abs(moved.y - links[3][0].Y.Value) <= 1e-12 * np.abs(q).max()


def bending(curve, n=2000):
    t = np.linspace(*curve.domain, n)
    d2 = curve.derivatives(t, 2)[2]
    return float(np.sum(np.einsum("md,md->m", d2, d2)) * (t[1] - t[0]))


def test_fair_of_sketch_points_interpolates_or_bends_less_within_tol(doc):
    sk = samples_fit.point_sketch(doc, "Pts", count=14)
    doc.recompute()
    obj = fit.make_fair(doc, [sk], weight=1e-4)
    doc.recompute()
    assert "Invalid" not in obj.State, obj.getStatusString()
    q = toolkit.sketch_points(sk)
    assert len(q) == 14 and obj.PointCount == 14
    # Interpolating fairing: the constraints hold to the KKT solve's rounding (lstsq on a system of ~60
    # unknowns whose entries are <= 1e2: a few hundred ulps of the coordinates, measured 1e-11 of them).
    assert obj.Bound <= 1e-9 * np.abs(q).max()
    assert len(obj.CombBefore) == len(obj.CombAfter) == 2 * obj.CombTeeth
    assert obj.CombScale > 0
    # Within a tolerance the energy term wins over the least-squares fit on the same knots ("before").
    obj.Tolerance = 2.0
    doc.recompute()
    assert "Invalid" not in obj.State, obj.getStatusString()
    res = toolkit.fit_points("fair", q, 3, "chord", 2.0, 1e-4)
    curve = from_part(obj.Shape.Edges[0].Curve)
    assert obj.Bound == res.bound <= 2.0
    assert bending(curve) < bending(res.before)
    base_tips = xyz(obj.CombBefore)
    assert not np.array_equal(base_tips, xyz(obj.CombAfter))


def test_length_ratio_sees_oscillation_between_points():
    q = np.c_[np.linspace(0, 10, 11), np.zeros(11), np.zeros(11)]
    straight = Part.LineSegment(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(10, 0, 0)).toShape()
    assert toolkit.length_ratio(straight, q) == 1.0
    # a sine through every point (sin(pi k) = 0) that swings 5 between them: far longer than the polyline
    t = np.linspace(0, 10, 401)
    wave = Part.BSplineCurve()
    wave.interpolate([FreeCAD.Vector(x, 5 * np.sin(np.pi * x), 0) for x in t])
    assert toolkit.length_ratio(wave.toShape(), q) > fit.OSCILLATION


def test_sources_mix_vertices_of_one_object_in_pick_order(doc):
    wire = doc.addObject("Part::Feature", "Poly")
    pts = [(0, 0, 0), (10, 5, 0), (20, -3, 0), (30, 4, 0), (40, 0, 0)]
    wire.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in pts])
    doc.recompute()
    order = ["Vertex1", "Vertex2", "Vertex3", "Vertex4", "Vertex5"]
    got = toolkit.source_points([(wire, [s]) for s in order])
    assert np.array_equal(got, np.array([tuple(wire.getSubObject(s).Point) for s in order]))


def provoke(obj, exc_class, match):
    with pytest.raises(exc_class, match=match):
        obj.Proxy.build(obj)


def test_bad_input_names_the_property(doc):
    cloud = samples_fit.wave_cloud(doc, count=30)
    obj = fit.make_approximate(doc, [cloud], tolerance=0.1)
    doc.recompute()
    length = obj.Shape.Length
    obj.Tolerance = 0.0
    provoke(obj, ToleranceError, "^Tolerance must be > 0")
    obj.Tolerance = -1.0
    provoke(obj, ToleranceError, "^Tolerance")
    obj.Tolerance = 0.1
    obj.Degree = 0
    provoke(obj, DegreeError, "^Degree must be an integer >= 1")
    obj.Degree = 3
    doc.recompute()
    obj.Tolerance = 1e-300   # below what double precision certifies: the kernel's message, renamed
    provoke(obj, ToleranceError, "^Tolerance: .* below what double precision")
    doc.recompute()          # a failed recompute keeps the previous shape
    assert "Invalid" in obj.State and abs(obj.Shape.Length - length) <= 1e-9 * length

    links = samples_fit.wave_vertices(doc, "W", count=3)
    doc.recompute()
    few = fit.make_interpolate(doc, links)
    provoke(few, GeometryError, "^Sources: degree 3 needs at least 4 points, got 3")
    dup = fit.make_interpolate(doc, links + [links[2]] + [links[0]])
    provoke(dup, GeometryError, "^Sources: point 3 repeats point 2")
    fair = fit.make_fair(doc, [cloud], weight=-1.0)
    provoke(fair, ToleranceError, "^Weight must be a finite number >= 0")
    empty = fit.make_interpolate(doc, [])
    provoke(empty, SelectionError, "Sources: no points are linked")
    box = doc.addObject("Part::Box", "Box")
    doc.recompute()
    wrong = fit.make_interpolate(doc, [(box, "Edge1")])
    provoke(wrong, SelectionError, "Sources: Box.Edge1 is an edge, not a vertex")


def test_save_reopen(doc, tmp_path):
    cloud = samples_fit.wave_cloud(doc, count=60, noise=0.05)
    made = [fit.make_approximate(doc, [cloud], tolerance=0.2), fit.make_interpolate(doc, [cloud]),
            fit.make_fair(doc, [cloud], weight=1e-4, tolerance=0.2)]
    doc.recompute()
    before = {o.Name: (o.Bound, o.Poles, o.OccPoles, o.Shape.Length) for o in made}
    path = str(tmp_path / "fit.FCStd")
    doc.saveAs(path)
    with zipfile.ZipFile(path) as z:
        xml = z.read("Document.xml").decode()
    states = [json.loads(base64.b64decode(c.split('"', 1)[0])) for c in xml.split('<Python value="')[1:]]
    assert sorted(s["type"] for s in states) == ["CAGD::Approximate", "CAGD::Fair", "CAGD::Interpolate"]
    FreeCAD.closeDocument(doc.Name)
    d = FreeCAD.openDocument(path)
    try:
        for o in d.Objects:
            if base.is_proxy(o):
                o.touch()
        d.recompute()
        for name, (bound, poles, occ, length) in before.items():
            o = d.getObject(name)
            assert "Invalid" not in o.State and base.is_proxy(o)
            # the same points, the same deterministic fit: identical figures
            assert (o.Bound, o.Poles, o.OccPoles) == (bound, poles, occ)
            assert abs(o.Shape.Length - length) <= 1e-12 * length
            assert o.getEnumerationsOfProperty("Parametrization") == fit.PARAMETRIZATIONS
    finally:
        FreeCAD.closeDocument(d.Name)

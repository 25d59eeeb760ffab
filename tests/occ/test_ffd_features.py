"""The FFD feature without the GUI: the linked shape deformed exactly (faces and free edges), trimmed faces
rebuilt on the deformed surface, lattice points edited, bad input naming the property, save/reopen."""
import numpy as np
import pytest

from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

from cagd_wb.errors import DegreeError, DomainError, GeometryError, SelectionError  # noqa: E402
from cagd_wb.features import base, ffd  # noqa: E402
from cagd_wb.occ import toolkit  # noqa: E402


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("FFDFeatureTest")
    name = d.Name
    yield d
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


def vec(v):
    return np.array([v.x, v.y, v.z], dtype=float)


def lattice_of(obj):
    return obj.Proxy.lattice(obj)


def nurbs_face(face):
    return face if isinstance(face.Surface, (Part.BSplineSurface, Part.BezierSurface)) else face.toNurbs().Faces[0]


def test_moved_lattice_point_deforms_the_box_exactly(doc):
    box = doc.addObject("Part::Box", "Box")
    box.Length, box.Width, box.Height = 20.0, 10.0, 5.0
    doc.recompute()
    obj = ffd.make_ffd(doc, box, degrees=(2, 2, 1))
    doc.recompute()
    assert len(obj.LatticePoints) == 3 * 3 * 2
    ffd.move_point(obj, (1, 1, 1), (0.0, 0.0, 4.0))
    doc.recompute()
    assert "Invalid" not in obj.State, obj.getStatusString()
    assert obj.DeformedFaces == 6 and obj.Shape.ShapeType == "Solid" and obj.Shape.isValid()
    lat = lattice_of(obj)
    size = 25.0
    rng = np.random.default_rng(0)
    for src in box.Shape.Faces:
        nf = nurbs_face(src)
        out = toolkit.deform_face(src, lat)
        u0, u1, v0, v1 = nf.ParameterRange
        for u, v in rng.uniform(size=(12, 2)):
            uu, vv = u0 + u * (u1 - u0), v0 + v * (v1 - v0)
            expect = lat.deform(vec(nf.Surface.value(uu, vv))[None])[0]
            # the 1e-12 (relative to the lattice size), see tests/occ/test_ffd_occ.py
            assert np.abs(vec(out.Surface.value(uu, vv)) - expect).max() <= 1e-12 * size
            # the feature's (sewn) solid holds the point: OCC's extrema converge to ~1e-9 of the size
            assert obj.Shape.distToShape(Part.Vertex(FreeCAD.Vector(*expect)))[0] <= 1e-9 * size
    # the top face rose: the moved point is the top layer's middle one, whose weight B_1^2(s) B_1^2(t)
    # averages (1/3)^2 over the face, so the mean height grows by 4/9 (the area-weighted centre a little more)
    top = max(obj.Shape.Faces, key=lambda f: f.CenterOfMass.z)
    assert top.CenterOfMass.z > 5.0 + 0.4


def test_cylinder_trimmed_caps_follow_the_deformed_surface(doc):
    cyl = doc.addObject("Part::Cylinder", "Cyl")
    cyl.Radius, cyl.Height = 10.0, 30.0
    doc.recompute()
    obj = ffd.make_ffd(doc, cyl, degrees=(2, 2, 2))
    ffd.move_point(obj, (2, 2, 2), (6.0, 0.0, 3.0))
    doc.recompute()
    assert "Invalid" not in obj.State, obj.getStatusString()
    shape = obj.Shape
    assert shape.isValid() and len(shape.Faces) == 3
    lat = lattice_of(obj)
    # Vertices of the deformed shape are the deformed vertices (OCC evaluates the pcurve ends on the composed
    # surface: rounding of a degree-12 rational evaluation, far below 1e-9 of the size).
    out_vertices = np.array([vec(v.Point) for v in shape.Vertexes])
    for v_src in cyl.Shape.Vertexes:
        want = lat.deform(vec(v_src.Point)[None])[0]
        assert np.linalg.norm(out_vertices - want, axis=1).min() <= 1e-9 * 40
    # Points of every edge (the cap circles and the seam): deformed, they lie on the deformed shape's edges
    # (OCC's extrema: ~1e-9 of the size).
    edges = Part.Compound(shape.Edges)
    for e_src in cyl.Shape.Edges:
        a, b = e_src.ParameterRange
        for t in np.linspace(a, b, 7):
            p = lat.deform(vec(e_src.valueAt(float(t)))[None])[0]
            assert edges.distToShape(Part.Vertex(FreeCAD.Vector(*p)))[0] <= 1e-9 * 40


def test_free_edges_of_a_sketch_deform_exactly(doc):
    import Sketcher  # noqa: F401
    sk = doc.addObject("Sketcher::SketchObject", "Profile")
    sk.addGeometry(Part.LineSegment(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(30, 0, 0)))
    sk.addGeometry(Part.ArcOfCircle(Part.Circle(FreeCAD.Vector(30, 10, 0), FreeCAD.Vector(0, 0, 1), 10),
                                    -np.pi / 2, np.pi / 2))
    doc.recompute()
    obj = ffd.make_ffd(doc, sk, degrees=(3, 2, 1))
    ffd.move_point(obj, 7, (0.0, 5.0, 2.0))
    doc.recompute()
    assert "Invalid" not in obj.State, obj.getStatusString()
    assert obj.DeformedFaces == 0 and obj.DeformedEdges == 2
    lat = lattice_of(obj)
    for e_src, e_out in zip(sk.Shape.Edges, obj.Shape.Edges):
        nurbs = toolkit.open_nurbs(e_src)
        a, b = nurbs.domain
        t = np.linspace(a, b, 11)
        expect = lat.deform(nurbs.evaluate(t))
        got = np.array([vec(e_out.Curve.value(float(x))) for x in t])
        assert np.abs(got - expect).max() <= 1e-12 * 40


def test_degree_change_resets_the_lattice(doc):
    box = doc.addObject("Part::Box", "Box")
    doc.recompute()
    obj = ffd.make_ffd(doc, box)
    doc.recompute()
    ffd.move_point(obj, 0, (1.0, 0, 0))
    obj.DegreeW = 3
    doc.recompute()
    assert len(obj.LatticePoints) == 3 * 3 * 4
    first = obj.LatticePoints[0]
    assert (first - obj.Origin).Length == 0.0  # undisplaced again


def provoke(obj, exc_class, match):
    with pytest.raises(exc_class, match=match):
        obj.Proxy.build(obj)


def test_bad_input_names_the_property(doc):
    box = doc.addObject("Part::Box", "Box")
    doc.recompute()
    obj = ffd.make_ffd(doc, box)
    doc.recompute()
    volume = obj.Shape.Volume
    obj.Size = FreeCAD.Vector(12, 0, 12)
    provoke(obj, GeometryError, "^Size: the lattice's Y edge must be > 0, got 0 \\(degenerate lattice\\)")
    obj.Size = FreeCAD.Vector(5, 5, 5)  # smaller than the box: its corners lie outside
    obj.LatticePoints = []
    provoke(obj, DomainError, "outside the lattice")
    doc.recompute()
    assert "Invalid" in obj.State and abs(obj.Shape.Volume - volume) <= 1e-9 * volume  # previous shape kept
    obj.Size = FreeCAD.Vector(12, 12, 12)
    obj.DegreeU = 0
    provoke(obj, DegreeError, "^DegreeU must be between 1 and 6, got 0")
    obj.DegreeU = 2
    obj.LatticePoints = [FreeCAD.Vector(0, 0, 0)] * 5
    provoke(obj, GeometryError, "^LatticePoints: degrees \\(2, 2, 1\\) need 18 points, got 5")
    with pytest.raises(GeometryError, match="^LatticePoints: index 99"):
        ffd.move_point(obj, 99, (0, 0, 1))
    obj.Source = None
    provoke(obj, SelectionError, "^Source: no shape is linked")


def test_save_reopen(doc, tmp_path):
    box = doc.addObject("Part::Box", "Box")
    doc.recompute()
    obj = ffd.make_ffd(doc, box)
    ffd.move_point(obj, (1, 1, 1), (0, 0, 3))
    doc.recompute()
    pts = [tuple(p) for p in obj.LatticePoints]
    area, name = obj.Shape.Area, obj.Name
    path = str(tmp_path / "ffd.FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    d = FreeCAD.openDocument(path)
    try:
        o = d.getObject(name)
        assert base.is_proxy(o, "CAGD::FFD") and [tuple(p) for p in o.LatticePoints] == pts
        o.touch()
        d.recompute()
        assert "Invalid" not in o.State and abs(o.Shape.Area - area) <= 1e-12 * area
    finally:
        FreeCAD.closeDocument(d.Name)

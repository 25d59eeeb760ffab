"""The surface features of issue 18 without the GUI: analysis, triangular patch, Loop, Gordon, continuity.

Documents in plain python with FreeCAD imported: results against known geometry (a sphere's K = 1/r^2, a
C1 join), bad input (the message names the property), save and reopen.
"""
import os

import numpy as np
import pytest

from cagd_wb.errors import GeometryError, SelectionError, TopologyError
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

import Mesh  # noqa: E402

from cagd_wb.core.bspline import BSplineSurface  # noqa: E402
from cagd_wb.features import surface_analysis as fa  # noqa: E402
from cagd_wb.features import surface_tools as ft  # noqa: E402
from cagd_wb.occ import surfaces  # noqa: E402

V = FreeCAD.Vector


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("SurfaceFeatures")
    name = d.Name
    yield d
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


def _failed(obj):
    return "Invalid" in obj.State or "Error" in obj.State


def _recompute_error(doc, obj):
    """Recompute ``doc`` and return the error message of ``obj`` (FreeCAD keeps it as the status string)."""
    doc.recompute()
    assert _failed(obj)
    return obj.getStatusString()


def cube_mesh(size=10.0):
    """A closed 12-triangle cube (Mesh.createBox needs the GUI's mesh module set-up in plain python)."""
    pts = [V(size * x, size * y, size * z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    return Mesh.Mesh((pts, tris))


def _bezier_face(doc, poles, name):
    s = Part.BezierSurface()
    s.increase(len(poles) - 1, len(poles[0]) - 1)
    for i, row in enumerate(poles):
        for j, p in enumerate(row):
            s.setPole(i + 1, j + 1, V(*map(float, p)))
    f = doc.addObject("Part::Feature", name)
    f.Shape = s.toShape()
    return f


def c1_pair(doc):
    """Two bicubic Bézier faces joined C1 (not C2) along x = 30 (the test data of the GUI too)."""
    a = [[(10 * i, 10 * j, 2.0 * np.sin(i + j)) for j in range(4)] for i in range(4)]
    b = [[None] * 4 for _ in range(4)]
    for j in range(4):
        last, prev = np.array(a[3][j]), np.array(a[2][j])
        b[0][j] = tuple(last)
        b[1][j] = tuple(2 * last - prev)                      # equal first cross derivatives: C1
        b[2][j] = tuple(2 * last - prev + np.array([10, 0, 3.0 + j]))  # second ones differ: not C2
        b[3][j] = (60.0, 10.0 * j, 1.0)
    return _bezier_face(doc, a, "PatchA"), _bezier_face(doc, b, "PatchB")


# --- surface analysis --------------------------------------------------------------------------------
def test_sphere_gaussian_curvature(doc):
    sphere = doc.addObject("Part::Sphere", "Ball")
    sphere.Radius = 5.0
    doc.recompute()
    obj = fa.make_analysis(doc, [(sphere, ["Face1"])], mode="Gaussian")
    doc.recompute()
    assert not _failed(obj), obj.getStatusString()
    # K = 1/r^2 = 0.04; the quantiles see only regular vertices (the poles are marked degenerate). 1e-9:
    # curvature of the exact NURBS sphere, a few hundred roundings of size 1e-16 relative to |K|.
    assert obj.RangeMin == pytest.approx(0.04, rel=1e-9) and obj.RangeMax == pytest.approx(0.04, rel=1e-9)
    assert 0 < obj.Bound <= 1e-3 * sphere.Shape.BoundBox.DiagonalLength
    assert obj.Triangles > 100
    obj.Mode = "Mean"
    doc.recompute()
    # Outward normal: H = -1/r.
    assert obj.RangeMin == pytest.approx(-0.2, rel=1e-9)


def test_trimmed_face_and_modes(doc):
    box = doc.addObject("Part::Box", "Plate")
    box.Length, box.Width, box.Height = 20, 20, 2
    hole = doc.addObject("Part::Cylinder", "Hole")
    hole.Radius, hole.Height, hole.Placement.Base = 4, 5, V(10, 10, -1)
    cut = doc.addObject("Part::Cut", "Holed")
    cut.Base, cut.Tool = box, hole
    doc.recompute()
    top = [i for i, f in enumerate(cut.Shape.Faces) if abs(f.CenterOfMass.z - 2) < 1e-9][0]
    obj = fa.make_analysis(doc, [(cut, [f"Face{top + 1}"])], mode="Zebra")
    doc.recompute()
    mesh = obj.Proxy.analysis(obj)
    v, t = mesh["vertices"], mesh["triangles"]
    area = 0.5 * np.linalg.norm(np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]]), axis=1).sum()
    face = cut.Shape.Faces[top]
    # Triangles are kept by their centroid: the area differs from the face's by at most the boundary
    # triangles, a band of one triangle around the perimeter.
    band = face.Length * np.sqrt(2 * area / len(t)) * 2
    assert abs(area - face.Area) <= band
    assert area < 400 - np.pi * 16 + band
    assert obj.ValueMax == pytest.approx(0.0, abs=1e-6)  # a plane facing +z: every normal is the direction


def test_whole_object_and_bad_input(doc):
    cyl = doc.addObject("Part::Cylinder", "Can")
    doc.recompute()
    obj = fa.make_analysis(doc, [cyl], mode="Absolute")
    doc.recompute()
    assert not _failed(obj)
    # Three faces: the lateral one has |k1| + |k2| = 1/r, the discs 0.
    assert obj.ValueMax == pytest.approx(1 / cyl.Radius.Value, rel=1e-9)
    obj.StripeWidth = 0.0
    assert "StripeWidth" in _recompute_error(doc, obj)
    obj.StripeWidth = 6.0
    obj.Direction = V(0, 0, 0)
    assert "Direction" in _recompute_error(doc, obj)
    obj.Direction = V(0, 0, 1)
    edge_only = doc.addObject("Part::Line", "Stick")
    doc.recompute()
    obj.Faces = [(edge_only, [])]
    assert "Faces" in _recompute_error(doc, obj)


def test_linked_faces_messages(doc):
    line = doc.addObject("Part::Line", "Stick")
    doc.recompute()
    with pytest.raises(SelectionError, match="Faces"):
        fa.linked_faces([(line, [])])
    with pytest.raises(SelectionError, match="Faces"):
        fa.linked_faces([(line, ["Edge1"])])
    with pytest.raises(SelectionError, match="Faces"):
        fa.linked_faces([])


# --- triangular patch ---------------------------------------------------------------------------------
def test_triangular_patch(doc):
    n = 2
    pts = [(10.0 * i + 5.0 * j, 8.66 * j, 3.0 * (i * j)) for i in range(n + 1) for j in range(n + 1 - i)]
    obj = ft.make_triangular(doc, points=pts)
    doc.recompute()
    assert not _failed(obj), obj.getStatusString()
    assert obj.Degree == 2
    # The face is the exact patch: its corners are the corner control points (i = n, j = n, k = n).
    corners = {tuple(np.round(v.Point, 9)) for v in obj.Shape.Vertexes}
    for c in (pts[0], pts[n], pts[-1]):
        assert tuple(np.round(c, 9)) in corners
    obj.Points = obj.Points[:5]
    assert "Points" in _recompute_error(doc, obj)


# --- Loop subdivision ---------------------------------------------------------------------------------
def test_loop_subdivision(doc):
    src = doc.addObject("Mesh::Feature", "Cube")
    src.Mesh = cube_mesh()
    obj = ft.make_loop(doc, src, levels=2)
    doc.recompute()
    assert not _failed(obj), obj.getStatusString()
    assert obj.Mesh.CountFacets == 12 * 16 == obj.Facets
    from cagd_wb.core import loop
    v0, f0 = surfaces.mesh_arrays(src.Mesh)
    v, f = loop.subdivide(v0, f0, 2)
    got, _ = surfaces.mesh_arrays(obj.Mesh)
    # Mesh stores floats: 32-bit points (FreeCAD's MeshCore), so 6e-8 relative to the 10 mm box.
    assert np.abs(got - v).max() <= 10 * 2 ** -23
    obj.Limit = True
    doc.recompute()
    lim, _ = surfaces.mesh_arrays(obj.Mesh)
    assert np.abs(lim - loop.limit_positions(v, f)).max() <= 10 * 2 ** -23


def test_loop_non_manifold(doc):
    src = doc.addObject("Mesh::Feature", "Fin")
    m = Mesh.Mesh()
    m.addFacets([(V(0, 0, 0), V(1, 0, 0), V(0, 1, 0)), (V(0, 0, 0), V(1, 0, 0), V(0, 0, 1)),
                 (V(1, 0, 0), V(0, 0, 0), V(0, -1, 0))])
    src.Mesh = m
    obj = ft.make_loop(doc, src, levels=1)
    msg = _recompute_error(doc, obj)
    assert "Source" in msg and "edge" in msg and "\n" not in msg
    with pytest.raises(TopologyError, match="Source"):
        obj.Proxy.build(obj)


# --- Gordon ---------------------------------------------------------------------------------------------
def network(doc, gap=0.0):
    """Three and three quadratic curves on z = 0.01 x^2 - 0.02 y^2, as Part edges in one object, mixed up."""
    a, b = 0.01, -0.02
    edges = []
    for y in (0.0, 15.0, 30.0):
        c = b * y * y
        edges.append([V(0, y, c), V(20, y, c), V(40, y, c + a * 1600)])
    for x in (0.0, 20.0, 40.0):
        c = a * x * x + (gap if x == 20.0 else 0.0)
        edges.append([V(x, 0, c), V(x, 15, c), V(x, 30, c + b * 900)])
    order = [4, 2, 0, 5, 1, 3]
    shapes_ = []
    for k in order:
        bz = Part.BezierCurve()
        bz.setPoles(edges[k] if k != 5 else edges[k][::-1])
        shapes_.append(bz.toShape())
    obj = doc.addObject("Part::Feature", "Net")
    obj.Shape = Part.Compound(shapes_)
    return obj


def test_gordon_interpolates_network(doc):
    net = network(doc)
    obj = ft.make_gordon(doc, [net])
    doc.recompute()
    assert not _failed(obj), obj.getStatusString()
    assert obj.UsedTolerance > 0 and obj.MaxGap <= obj.UsedTolerance
    face = obj.Shape.Faces[0]
    for e in net.Shape.Edges:
        for p in e.discretize(Number=11):
            # Interpolates its network to rounding (issue: 1e-10) of a size-50 network.
            assert face.distToShape(Part.Vertex(p))[0] <= 1e-9


def test_gordon_gap_names_the_curves(doc):
    net = network(doc, gap=0.5)
    obj = ft.make_gordon(doc, [net])
    msg = _recompute_error(doc, obj)
    assert "Curves" in msg and "Net.Edge" in msg
    obj.Curves = [(net, ["Edge1", "Edge2"])]
    assert "Curves" in _recompute_error(doc, obj)


# --- continuity -----------------------------------------------------------------------------------------
def test_continuity_c1(doc):
    a, b = c1_pair(doc)
    obj = ft.make_continuity(doc, (a, "Face1"), (b, "Face1"))
    doc.recompute()
    assert not _failed(obj), obj.getStatusString()
    assert obj.Order == 1
    assert obj.Deviations[0] <= 1e-9 and obj.Deviations[1] <= 1e-9 and obj.Deviations[2] > 1e-3
    assert obj.Shape.Edges and abs(obj.Shape.Edges[0].BoundBox.XMin - 30) < 1e-9


def test_continuity_no_common_edge(doc):
    a, _ = c1_pair(doc)
    far = doc.addObject("Part::Plane", "Far")
    far.Placement.Base = V(500, 0, 0)
    doc.recompute()
    obj = ft.make_continuity(doc, (a, "Face1"), (far, "Face1"))
    assert "FaceB" in _recompute_error(doc, obj)
    with pytest.raises(GeometryError, match="FaceB"):
        obj.Proxy.order(obj)


# --- save and reopen ------------------------------------------------------------------------------------
def test_save_reopen(doc, tmp_path):
    sphere = doc.addObject("Part::Sphere", "Ball")
    doc.recompute()
    an = fa.make_analysis(doc, [(sphere, ["Face1"])], mode="Mean")
    src = doc.addObject("Mesh::Feature", "Cube")
    src.Mesh = cube_mesh()
    lp = ft.make_loop(doc, src, levels=1)
    net = network(doc)
    gd = ft.make_gordon(doc, [net])
    a, b = c1_pair(doc)
    ct = ft.make_continuity(doc, (a, "Face1"), (b, "Face1"))
    tri = ft.make_triangular(doc, points=[(0, 0, 0), (10, 0, 0), (0, 10, 0)])
    doc.recompute()
    names = {o.Name: o.Proxy.TYPE for o in (an, lp, gd, ct, tri)}
    an_name, lp_name, ct_name = an.Name, lp.Name, ct.Name
    path = os.path.join(str(tmp_path), "surfaces.FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    d2 = FreeCAD.openDocument(path)
    try:
        for name, kind in names.items():
            o = d2.getObject(name)
            assert o.Proxy.TYPE == kind and o.SchemaVersion == 1
            o.touch()
        d2.recompute()
        for name in names:
            assert not _failed(d2.getObject(name)), d2.getObject(name).getStatusString()
        assert d2.getObject(ct_name).Order == 1
        assert d2.getObject(lp_name).Mesh.CountFacets == 48
        restored = d2.getObject(an_name)
        assert restored.Proxy.analysis(restored) is not None
    finally:
        FreeCAD.closeDocument(d2.Name)


def test_face_surface_is_the_face(doc):
    cyl = Part.makeCylinder(3, 7)
    surf, host = surfaces.face_surface(cyl.Faces[0])
    assert isinstance(surf, BSplineSurface)
    (a, b), (c, d) = surf.domain
    uu, vv = np.meshgrid(np.linspace(a, b, 9), np.linspace(c, d, 9))
    pts = surf.evaluate(uu.ravel(), vv.ravel())
    # On the cylinder of radius 3 (the NURBS conversion is exact to its rounding).
    assert np.abs(np.hypot(pts[:, 0], pts[:, 1]) - 3).max() <= 1e-12


def test_step_import_and_tspline_faces(doc, tmp_path):
    """Faces of a STEP import and of a T-spline feature are analysed like any other."""
    from cagd_wb.features import tspline as fts
    solid = Part.makeCylinder(4, 10).fuse(Part.makeSphere(4, V(0, 0, 10)))
    path = os.path.join(str(tmp_path), "part.step")
    solid.exportStep(path)
    imported = doc.addObject("Part::Feature", "Imported")
    imported.Shape = Part.read(path)
    ts = fts.make_tspline(doc)
    doc.recompute()
    sphere_faces = [f"Face{i + 1}" for i, f in enumerate(imported.Shape.Faces) if "Sphere" in type(f.Surface).__name__]
    assert sphere_faces
    step = fa.make_analysis(doc, [(imported, sphere_faces)], mode="Gaussian", name="StepAnalysis")
    tsa = fa.make_analysis(doc, [ts], mode="Mean", name="TSplineAnalysis")
    doc.recompute()
    for obj in (step, tsa):
        assert not _failed(obj), obj.getStatusString()
        assert obj.Triangles > 0
    # The spherical faces of the STEP file: K = 1/16 away from the poles (rounding as in the sphere test).
    assert step.RangeMin == pytest.approx(1 / 16, rel=1e-9) and step.RangeMax == pytest.approx(1 / 16, rel=1e-9)
    # The T-spline's faces: H at mesh vertices against OCC's curvature of the face surface at the vertex's
    # projected parameters. The vertices lie on the surface to rounding, the projection finds their
    # parameters to about 1e-10, and H changes by |grad H| times that: 1e-7 relative covers it.
    for face in ts.Shape.Faces:
        mesh = surfaces.analyse_face(face, 1e-2)
        sign = -1.0 if face.Orientation == "Reversed" else 1.0
        for k in np.linspace(0, len(mesh["vertices"]) - 1, 15).astype(int):
            if mesh["degenerate"][k]:
                continue
            u, v = face.Surface.parameter(V(*mesh["vertices"][k]))
            occ = sign * face.Surface.curvature(u, v, "Mean")
            assert mesh["H"][k] == pytest.approx(occ, rel=1e-7, abs=1e-7 * abs(mesh["k1"][k] - mesh["k2"][k]) + 1e-12)


def test_gordon_from_a_sketch(doc):
    """A whole sketch as the network: three and three crossing lines give the plane through them."""
    sketch = doc.addObject("Sketcher::SketchObject", "Grid")
    for y in (0.0, 10.0, 20.0):
        sketch.addGeometry(Part.LineSegment(V(0, y, 0), V(30, y, 0)), False)
    for x in (30.0, 0.0, 15.0):  # in no particular order
        sketch.addGeometry(Part.LineSegment(V(x, 20, 0), V(x, 0, 0)), False)
    doc.recompute()
    obj = ft.make_gordon(doc, [sketch])
    doc.recompute()
    assert not _failed(obj), obj.getStatusString()
    face = obj.Shape.Faces[0]
    # The rectangle [0, 30] x [0, 20]: its area to the rounding of OCC's area integration.
    assert face.Area == pytest.approx(600.0, rel=1e-9)
    assert obj.Network.count("Grid.Edge") == 6


def test_mode_change_reuses_the_mesh_until_the_face_changes(doc):
    sphere = doc.addObject("Part::Sphere", "Ball")
    doc.recompute()
    obj = fa.make_analysis(doc, [(sphere, ["Face1"])], mode="Gaussian")
    doc.recompute()
    first = obj.Proxy.analysis(obj)
    obj.Mode = "Zebra"
    doc.recompute()
    assert obj.Proxy.analysis(obj) is first
    sphere.Radius = 7.0
    doc.recompute()
    again = obj.Proxy.analysis(obj)
    assert again is not first
    obj.Mode = "Gaussian"
    doc.recompute()
    assert obj.RangeMax == pytest.approx(1 / 49, rel=1e-9)


def test_continuity_of_a_split_bspline_is_c2(doc):
    """A bicubic with simple knots cut at a knot: the two faces join C^(3-1) = C2, patch by patch along the
    edge (three spans in v), and the spans on both sides have equal widths, so the join is parametric C2."""
    poles = [[V(10.0 * i, 10.0 * j, 3.0 * np.sin(i) * np.cos(0.7 * j)) for j in range(6)] for i in range(7)]
    s = Part.BSplineSurface()
    s.buildFromPolesMultsKnots(poles, [4, 1, 1, 1, 4], [4, 1, 1, 4], [0, 0.25, 0.5, 0.75, 1], [0, 1, 2, 3],
                               False, False, 3, 3)
    faces = []
    for name, (u0, u1) in (("Left", (0.0, 0.5)), ("Right", (0.5, 1.0))):
        piece = s.copy()
        piece.segment(u0, u1, 0.0, 3.0)
        faces.append(_part_feature(doc, name, piece.toShape()))
    obj = ft.make_continuity(doc, (faces[0], "Face1"), (faces[1], "Face1"))
    doc.recompute()
    assert not _failed(obj), obj.getStatusString()
    assert obj.Order == 2, obj.Verdict
    assert obj.Deviations[3] > 1e-6


def _part_feature(doc, name, shape):
    obj = doc.addObject("Part::Feature", name)
    obj.Shape = shape
    return obj


def test_isocurves_lie_on_the_face_exactly(doc):
    """Each isocurve is the surface's exact restriction: OCC's own surface value at the fixed parameter equals
    the edge's points (both evaluate one B-spline: a few dozen roundings of the poles' size)."""
    rng = np.random.default_rng(5)
    geom = Part.BSplineSurface()
    grid = [[V(10.0 * i, 10.0 * j, float(rng.uniform(-3, 3))) for j in range(6)] for i in range(5)]
    geom.buildFromPolesMultsKnots(grid, [4, 1, 4], [4, 2, 4], [0.0, 0.5, 1.0], [0.0, 0.5, 1.0], False, False, 3, 3)
    src = doc.addObject("Part::Feature", "IsoSource")
    src.Shape = geom.toShape()
    iso = ft.make_isocurves(doc, (src, "Face1"), direction="both", count=4)
    doc.recompute()
    assert not _failed(iso)
    edges = iso.Shape.Edges
    assert len(edges) == 8
    size = max(abs(c) for row in grid for p in row for c in (p.x, p.y, p.z))
    fixed = np.linspace(0.0, 1.0, 4)
    for k, edge in enumerate(edges):
        along_u, value = k < 4, float(fixed[k % 4])
        for t in np.linspace(*edge.ParameterRange, 7):
            here = edge.valueAt(float(t))
            want = geom.value(float(t), value) if along_u else geom.value(value, float(t))
            assert (here - want).Length <= 64 * np.finfo(float).eps * size
    iso.Count = 1
    assert "Count: must be >= 2" in _recompute_error(doc, iso)
    iso.Count = 3
    iso.Source = (src, ["Edge1"])
    assert _recompute_error(doc, iso).startswith("Source:")

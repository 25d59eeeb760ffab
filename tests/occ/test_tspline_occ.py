"""T-splines against OCC: the converted B-spline in Part evaluates like the T-spline; Part faces round-trip."""
import numpy as np
from hypothesis import given, strategies as st

from cagd_wb.core.tspline import TSpline
from cagd_wb.core.tspline.samples import random_tspline
from cagd_wb.occ import from_part, to_part
from cagd_wb.occ.freecad import import_freecad
from strategies import examples


@examples(15)
@given(st.integers(0, 10 ** 6), st.booleans())
def test_tspline_matches_part_bspline(seed, rational):
    rng = np.random.default_rng(seed)
    ts = random_tspline(rng, int(rng.integers(4, 8)), int(rng.integers(4, 8)), int(rng.integers(0, 5)),
                        rational=rational)
    geom = to_part(ts.to_bspline())
    s, t = rng.uniform(0, 1, 60), rng.uniform(0, 1, 60)
    p, ds, dt = ts.derivatives(s, t)
    occ = np.array([[*geom.value(float(a), float(b))] for a, b in zip(s, t)])
    occ_s = np.array([[*geom.getDN(float(a), float(b), 1, 0)] for a, b in zip(s, t)])
    occ_t = np.array([[*geom.getDN(float(a), float(b), 0, 1)] for a, b in zip(s, t)])
    size = max(1.0, float(np.abs(p).max()))
    dsize = max(size, float(np.abs(occ_s).max()), float(np.abs(occ_t).max()))
    assert np.abs(p - occ).max() <= 1e-12 * size
    assert np.abs(ds - occ_s).max() <= 1e-12 * dsize and np.abs(dt - occ_t).max() <= 1e-12 * dsize


def test_from_part_face_and_brep_round_trip(tmp_path):
    FreeCAD, Part = import_freecad()
    rng = np.random.default_rng(1)
    ts = random_tspline(rng, 6, 5, 3)
    shell = Part.Shell([to_part(ts.to_bspline()).toShape()])
    path = str(tmp_path / "ts.brep")
    shell.exportBrep(path)
    back = Part.read(path)
    surf = back.Faces[0].Surface
    again = TSpline.from_bspline(from_part(surf))
    s, t = rng.uniform(0, 1, 100), rng.uniform(0, 1, 100)
    assert np.abs(again.evaluate(s, t) - ts.evaluate(s, t)).max() <= 1e-12 * max(1.0, np.abs(ts.control_points).max())


def test_patch_shell_exports_to_step_iges_brep_and_reads_back(tmp_path):
    """The feature's shape (B-spline faces merged into the largest patches) written by Part and read back:
    every face is a B-spline surface that still equals the T-spline at its parameters."""
    from cagd_wb.core.tspline.patches import pole_counts
    from cagd_wb.core.tspline.samples import locally_refined
    from cagd_wb.features.tspline import tspline_shell
    FreeCAD, Part = import_freecad()
    rng = np.random.default_rng(5)
    ts = locally_refined(rng, 16, 2, rational=True)
    shell = tspline_shell(ts)
    counts = pole_counts(ts)
    assert shell.ShapeType == "Shell" and shell.isValid() and len(shell.Faces) == counts["faces"] > 1
    assert sum(f.Surface.NbUPoles * f.Surface.NbVPoles for f in shell.Faces) == counts["patches"] < counts["bspline"]
    size = max(1.0, float(np.abs(ts.control_points).max()))
    for ext in ("step", "iges", "brep"):
        path = str(tmp_path / f"ts.{ext}")
        {"step": shell.exportStep, "iges": shell.exportIges, "brep": shell.exportBrep}[ext](path)
        back = Part.read(path)
        assert len(back.Faces) == counts["faces"], ext
        for face in back.Faces:
            surf = face.Surface
            assert surf.TypeId == "Part::GeomBSplineSurface", (ext, surf.TypeId)
            u0, u1, v0, v1 = surf.bounds()
            s, t = rng.uniform(u0, u1, 30), rng.uniform(v0, v1, 30)
            occ = np.array([[*surf.value(float(a), float(b))] for a, b in zip(s, t)])
            # BREP keeps every bit; STEP writes reals with ~15 digits, IGES (as FreeCAD writes it) with ~10
            tol = {"brep": 1e-12, "step": 1e-11, "iges": 1e-9}[ext]
            assert np.abs(occ - ts.evaluate(s, t)).max() <= tol * size, ext


# --- the Rhino TS0200 samples: T-spline vs its B-spline patches vs OCC, sewn, STEP round trip -----------------
import pytest  # noqa: E402
from pathlib import Path  # noqa: E402

TSM = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "tsm"


@pytest.mark.parametrize("name", ["simple", "mouse", "face"])
def test_tsm_sample_patches_in_occ_and_step(name, tmp_path):
    path = TSM / f"{name}.tsm"
    if not path.exists():
        pytest.skip(f"sample data {path} not present")
    FreeCAD, Part = import_freecad()
    from cagd_wb.features.tspline import sewn_shape
    ts = TSpline.load(path)
    patches = ts.to_bspline_patches()
    scale = float(np.abs(ts.control_points).max())
    rng = np.random.default_rng(7)
    dev = 0.0
    for srf, (s0, s1), (t0, t1) in patches:
        geom = to_part(srf)
        s, t = rng.uniform(s0, s1, 6), rng.uniform(t0, t1, 6)
        occ = np.array([[*geom.value(float(a), float(b))] for a, b in zip(s, t)])
        dev = max(dev, float(np.abs(occ - ts.evaluate(s, t)).max()))
    assert dev <= 1e-12 * scale  # issue 13: exact to 1e-12
    shape = sewn_shape([srf for srf, _, _ in patches])
    assert len(shape.Faces) == len(ts.faces()) and shape.isValid()
    # sewn: every inner edge is shared by two faces (T-junction sides split), so the free edges are exactly
    # the boundary links of the T-mesh (face -1)
    free = [e for e in shape.Edges if len(shape.ancestorsOfType(e, Part.Face)) == 1]
    boundary = sum(1 for rec in ts.tsm.links if rec is not None and rec[4] == -1)
    assert len(free) == boundary
    step = str(tmp_path / f"{name}.step")
    shape.exportStep(step)
    back = Part.read(step)
    assert len(back.Faces) == len(shape.Faces)
    assert abs(back.Area - shape.Area) <= 1e-6 * shape.Area  # STEP writes the poles in text (15 digits)
    pts = np.array([[*v.Point] for v in shape.Vertexes])
    bpts = np.array([[*v.Point] for v in back.Vertexes])
    assert pts.shape == bpts.shape
    assert np.abs(np.sort(pts, axis=0) - np.sort(bpts, axis=0)).max() <= 1e-7 * scale


def test_patch_shell_follows_moved_points():
    """Moving points (and a weight) on one T-mesh updates the shell in place of a rebuild: every face agrees
    with the T-spline (1e-12 relative, as the rebuilt shell), the face count is the rebuild's, and a shape
    returned earlier is left as it was (the private surfaces are never handed out)."""
    from cagd_wb.core.tspline.samples import locally_refined
    from cagd_wb.occ.tspline import PatchShell, tspline_shell
    rng = np.random.default_rng(21)
    for ts in (random_tspline(rng, 7, 6, 3, rational=False), locally_refined(rng, 10, 1, rational=True)):
        state = PatchShell(ts)
        first = state.shape
        probe = first.Faces[0].Surface.getPoles()
        cur = ts
        for it in range(5):
            k = int(rng.integers(ts.count))
            w = cur.weights[k] * (1.25 if it == 2 else 1.0)
            cur = cur.with_point(k, cur.control_points[k] + rng.normal(size=3), w)
            shape = state.moved(cur)
            assert shape is not None and shape.isValid()
        assert len(shape.Faces) == len(tspline_shell(cur).Faces)
        size = max(1.0, float(np.abs(cur.control_points).max()))
        for face in shape.Faces:
            surf = face.Surface
            u0, u1, v0, v1 = surf.bounds()
            s, t = rng.uniform(u0, u1, 60), rng.uniform(v0, v1, 60)
            got = np.array([[*surf.value(float(a), float(b))] for a, b in zip(s, t)])
            assert np.abs(got - cur.evaluate(s, t)).max() <= 1e-12 * size
        assert first.Faces[0].Surface.getPoles() == probe
        other = TSpline.from_bspline(cur.to_bspline())  # another T-mesh: the caller must rebuild
        assert state.moved(other) is None


def test_feature_follows_moved_points_and_names_a_bad_point():
    """Through the document: moved points (the incremental shell) give the shape of a fresh build (1e-12
    relative, as the patch shell test), an insertion (new topology) rebuilds, and a non-finite point is refused
    with the generic check's message while the last good shape stays."""
    from cagd_wb.errors import GeometryError
    from cagd_wb.core.tspline.samples import edge_point
    from cagd_wb.features import tspline as feature
    FreeCAD, _ = import_freecad()
    doc = FreeCAD.newDocument("TSplineEdit")
    try:
        rng = np.random.default_rng(8)
        obj = feature.make_tspline(doc, tspline=random_tspline(rng, 6, 6, 3, rational=True))
        doc.recompute()
        for step in range(4):
            ts = feature.tspline_of(obj)
            k = int(rng.integers(ts.count))
            feature.move_point(obj, k, ts.control_points[k] + rng.normal(size=3),
                               weight=1.5 if step == 1 else None)
            if step == 2:
                feature.insert_points(obj, [edge_point(rng, feature.tspline_of(obj))])
            doc.recompute()
            assert "Invalid" not in obj.State
            ts = feature.tspline_of(obj)
            size = max(1.0, float(np.abs(ts.control_points).max()))
            for face in obj.Shape.Faces:
                surf = face.Surface
                u0, u1, v0, v1 = surf.bounds()
                s, t = rng.uniform(u0, u1, 40), rng.uniform(v0, v1, 40)
                got = np.array([[*surf.value(float(a), float(b))] for a, b in zip(s, t)])
                assert np.abs(got - ts.evaluate(s, t)).max() <= 1e-12 * size
        area = obj.Shape.Area
        pts = list(obj.Points)
        pts[3] = FreeCAD.Vector(1.0, 2.0, float("nan"))
        obj.Points = pts
        with pytest.raises(GeometryError) as info:
            obj.Proxy.execute(obj)
        assert str(info.value) == "Points: must be finite, got nan (vector 3, z)"
        assert obj.Shape.Area == area
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_feature_trusts_its_tspline_only_until_a_tmesh_property_changes():
    """After set_tspline the feature hands back the T-spline it set (no property read); a T-mesh property
    changed by hand (here the knots, scaled by 2: the same mesh over a wider domain) or by undo ends that, and
    the T-spline is read from the properties again."""
    from cagd_wb.features import tspline as feature
    FreeCAD, _ = import_freecad()
    doc = FreeCAD.newDocument("TSplineTrust")
    try:
        rng = np.random.default_rng(9)
        ts = random_tspline(rng, 5, 5, 2, rational=False)
        obj = feature.make_tspline(doc, tspline=ts)
        assert feature.tspline_of(obj) is ts
        doc.recompute()
        obj.KnotsS = [2.0 * x for x in obj.KnotsS]
        got = feature.tspline_of(obj)
        assert np.array_equal(got.knots_s, 2.0 * ts.knots_s) and np.array_equal(got.knots_t, ts.knots_t)
        doc.recompute()
        assert "Invalid" not in obj.State
        (s0, s1), _ = got.domain()
        assert obj.Shape.BoundBox.isValid() and s1 == 2.0 * ts.domain()[0][1]
        refined = got.insert([(0.5 * (s0 + s1), float(got.knots_t[got.degree[1] + 1]))])
        feature.set_tspline(obj, refined)
        assert feature.tspline_of(obj) is refined
        obj.Points = list(obj.Points)[::-1]  # a bulk edit by hand: read back, not the remembered one
        assert np.array_equal(feature.tspline_of(obj).control_points, refined.control_points[::-1])
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_imported_tsm_feature_takes_an_insertion(tmp_path):
    """A TS0200 model in the document (mouse.tsm) refined through the feature: the records and grips are
    written back (TsmData, Points), the recomputed shell has one face per laid-out face and the surface of
    the file (1e-12 relative, as test_feature_follows_moved_points_and_names_a_bad_point)."""
    from cagd_wb.features import tspline as feature
    path = TSM / "mouse.tsm"
    if not path.exists():
        pytest.skip(f"sample data {path} not present")
    FreeCAD, _ = import_freecad()
    doc = FreeCAD.newDocument("TSplineTsmInsert")
    try:
        obj = feature.make_tspline(doc, path=str(path))
        doc.recompute()
        before = feature.tspline_of(obj)
        feature.insert_points(obj, [(3.75, 0.25)])
        doc.recompute()
        assert "Invalid" not in obj.State
        ts = feature.tspline_of(obj)
        assert ts.count == before.count + 4 and len(obj.Points) == ts.count
        assert len(obj.Shape.Faces) == len(ts.faces())
        rng = np.random.default_rng(11)
        size = float(np.abs(before.control_points).max())
        F = before.faces()
        k = rng.integers(0, len(F), 400)
        s, t = F[k, 0] + rng.random(400) * (F[k, 1] - F[k, 0]), F[k, 2] + rng.random(400) * (F[k, 3] - F[k, 2])
        assert np.abs(ts.evaluate(s, t) - before.evaluate(s, t)).max() <= 1e-12 * size
        for face in obj.Shape.Faces:
            surf = face.Surface
            u0, u1, v0, v1 = surf.bounds()
            a, b = rng.uniform(u0, u1, 20), rng.uniform(v0, v1, 20)
            got = np.array([[*surf.value(float(x), float(y))] for x, y in zip(a, b)])
            assert np.abs(got - before.evaluate(a, b)).max() <= 1e-12 * size
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_tspline_from_a_placed_face_lies_on_the_face():
    """A face moved and turned by its object's placement: the T-spline equals the face where it is in the
    document (face.Surface already carries the placement; applying it again put the T-spline twice as far)."""
    FreeCAD, Part = import_freecad()
    from cagd_wb.features.tspline import tspline_from_face
    s = Part.BSplineSurface()
    s.interpolate([[FreeCAD.Vector(i, j, 0.3 * i * j) for j in range(4)] for i in range(4)])
    doc = FreeCAD.newDocument("PlacedFace")
    try:
        obj = doc.addObject("Part::Feature", "F")
        obj.Shape = s.toShape()
        obj.Placement = FreeCAD.Placement(FreeCAD.Vector(1, -2, 5), FreeCAD.Rotation(FreeCAD.Vector(1, 1, 0), 30))
        doc.recompute()
        face = obj.Shape.Faces[0]
        ts = tspline_from_face(obj, "Face1")
        u0, u1, v0, v1 = face.ParameterRange
        uv = [(u0 + (u1 - u0) * a, v0 + (v1 - v0) * b) for a in (0.1, 0.5, 0.9) for b in (0.2, 0.7)]
        ours = ts.evaluate(np.array([a for a, _ in uv]), np.array([b for _, b in uv]))
        occ = np.array([list(face.valueAt(a, b)) for a, b in uv])
        # both evaluate one bicubic (points of size ~10) by stable recurrences: agreement to a few ulps of 10
        assert np.abs(ours - occ).max() <= 1e-12
    finally:
        FreeCAD.closeDocument(doc.Name)

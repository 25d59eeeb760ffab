"""The simplified T-spline feature without the GUI: a linked B-spline face in, fewer control points out within
the proven bound; edits kept until the source changes; a plane refused unless converted; save/reopen."""
import os
import tempfile

import numpy as np
import pytest

from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

from cagd_wb.core.tspline import simplify as sm  # noqa: E402
from cagd_wb.errors import SelectionError, ToleranceError  # noqa: E402
from cagd_wb.features import tspline_simplify as tss  # noqa: E402
from cagd_wb.occ import to_part  # noqa: E402
from cagd_wb.samples.simplify import bump_surface  # noqa: E402


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("SimplifyFeatureTest")
    name = d.Name
    yield d
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


def face_feature(doc, n=12, seed=3):
    srf = bump_surface(np.random.default_rng(seed), n, radius=0.1, size=50.0)
    feat = doc.addObject("Part::Feature", "Source")
    feat.Shape = to_part(srf).toShape()
    doc.recompute()
    return feat, srf


def test_simplified_face_has_fewer_points_within_the_proven_bound(doc):
    feat, srf = face_feature(doc)
    obj = tss.make_simplified(doc, (feat, "Face1"))
    doc.recompute()
    assert obj.isValid(), obj.getStatusString()
    # the default tolerance: 1e-3 of the diagonal of the control points' bounding box
    pts = srf.points.reshape(-1, 3)
    assert obj.Tolerance == pytest.approx(1e-3 * np.linalg.norm(pts.max(0) - pts.min(0)), rel=1e-12)
    assert obj.InputCount == 144 and obj.Reached
    assert 0 < obj.ControlPointCount < obj.InputCount
    assert 0 <= obj.Bound <= obj.Tolerance
    # the feature's bound is the kernel's for the same input
    r = sm.simplify_report(srf, obj.Tolerance)
    assert obj.ControlPointCount == r.tspline.count
    assert not feat.Visibility


def test_an_edit_is_kept_and_a_source_change_simplifies_again(doc):
    feat, _ = face_feature(doc)
    obj = tss.make_simplified(doc, (feat, "Face1"))
    doc.recompute()
    key, pts = obj.SourceKey, list(obj.Points)
    pts[0] = FreeCAD.Vector(pts[0].x, pts[0].y, pts[0].z + 1.0)
    obj.Points = pts
    doc.recompute()
    assert obj.isValid() and obj.SourceKey == key
    assert obj.Points[0].z == pytest.approx(pts[0].z, abs=0.0)
    assert obj.Bound > obj.Tolerance  # a corner moved by 1 mm: the re-proven bound says so
    obj.Tolerance = obj.Tolerance * 2
    doc.recompute()
    assert obj.isValid() and obj.SourceKey != key and obj.Bound <= obj.Tolerance


def test_a_plane_is_refused_unless_converted(doc):
    box = doc.addObject("Part::Box", "Box")
    doc.recompute()
    obj = tss.make_simplified(doc, (box, "Face1"), tolerance=0.01, convert=True)
    doc.recompute()
    assert obj.isValid(), obj.getStatusString()
    obj.ConvertToBSpline = False
    doc.recompute()
    assert not obj.isValid()
    with pytest.raises(SelectionError, match="Source: .*not a B-spline face.*ConvertToBSpline"):
        tss.source_surface(obj)


def test_zero_tolerance_names_tol(doc):
    feat, _ = face_feature(doc, 8)
    obj = tss.make_simplified(doc, (feat, "Face1"))
    with pytest.raises(ToleranceError, match="tol"):
        sm.simplify_report(tss.source_surface(obj), 0.0)


def test_save_and_reopen_keeps_the_tspline(doc):
    feat, _ = face_feature(doc)
    obj = tss.make_simplified(doc, (feat, "Face1"))
    doc.recompute()
    props = {p: list(getattr(obj, p)) for p in ("Anchors", "Edges", "KnotsS", "KnotsT")}
    count, bound, name, source = obj.ControlPointCount, obj.Bound, obj.Name, feat.Name
    path = os.path.join(tempfile.mkdtemp(prefix="cagd_simplify_"), "s.FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    d2 = FreeCAD.openDocument(path)
    try:
        o2 = d2.getObject(name)
        assert {p: list(getattr(o2, p)) for p in props} == props
        o2.touch()
        d2.recompute()
        assert o2.isValid() and o2.ControlPointCount == count and o2.Bound == pytest.approx(bound, rel=1e-12)
        assert o2.Source[0].Name == source
    finally:
        FreeCAD.closeDocument(d2.Name)


def test_a_placed_face_is_read_where_it_is(doc):
    """``Face.Surface`` of a placed object already includes the placement: the T-spline lies on the face."""
    feat, _ = face_feature(doc, 10)
    feat.Placement.Base = FreeCAD.Vector(3.0, -2.0, 5.0)
    doc.recompute()
    obj = tss.make_simplified(doc, (feat, "Face1"))
    doc.recompute()
    a, b = obj.Shape.BoundBox, feat.Shape.BoundBox
    # the simplified surface is within Bound of the face, so are the boxes' sides; both boxes come from OCC's
    # BRepBndLib on B-spline faces enlarged by the same face tolerance, which cancels; 1e-9 of the size covers
    # the rounding of the placement (a few roundings of coordinates <= 50 mm)
    for lo, hi in ((a.XMin, b.XMin), (a.YMin, b.YMin), (a.ZMin, b.ZMin), (a.XMax, b.XMax), (a.ZMax, b.ZMax)):
        assert abs(lo - hi) <= obj.Bound + 1e-9 * 50


def test_a_tspline_feature_as_the_source(doc):
    """``CAGD_TSpline`` of the face, then simplified: the same counts as simplifying the face itself."""
    from cagd_wb.features import tspline
    feat, srf = face_feature(doc, 10)
    ts_obj = tspline.make_tspline(doc, face=(feat, "Face1"))
    doc.recompute()
    obj = tss.make_simplified(doc, ts_obj, tolerance=0.05)
    doc.recompute()
    assert obj.isValid(), obj.getStatusString()
    assert obj.InputCount == 100 and obj.ControlPointCount < 100 and 0 <= obj.Bound <= 0.05
    assert obj.ControlPointCount == sm.simplify_report(srf, 0.05).tspline.count

"""The region feature without the GUI: a closed tilted sketch with a hole against closed forms and OCC, a box
face, bad input naming the property, save/reopen."""
import math

import numpy as np
import pytest

from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

from cagd_wb.errors import GeometryError, SelectionError, ToleranceError  # noqa: E402
from cagd_wb.features import areas, base  # noqa: E402
from cagd_wb.samples import areas as samples_areas  # noqa: E402

#: OCC's fixed-order quadrature, measured against the proven enclosures in tests/occ/test_areas_occ.py.
OCC_REL = 1e-6


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("AreasFeatureTest")
    name = d.Name
    yield d
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


def vec(v):
    return np.array([v.x, v.y, v.z], dtype=float)


def test_slot_with_a_hole_against_closed_forms_and_occ(doc):
    sk = samples_areas.slot_sketch(doc)
    obj = areas.make_region(doc, (sk, ""))
    doc.recompute()
    assert "Invalid" not in obj.State, obj.getStatusString()
    # Rectangle 40 x 30, two half disks of radius 15 at x' = 0 and 40, a hole of radius 6 at x' = 30.
    area = 1200 + 225 * math.pi - 36 * math.pi
    sx = 1200 * 20 + 225 * math.pi / 2 * 40 - 36 * math.pi * 30   # the half disks' 4r/3pi offsets cancel
    cx = sx / area
    # rounding of the closed forms: a few ulps of each term (<= 1e4)
    assert abs(obj.Area - area) <= obj.AreaBound + 8 * np.spacing(1e4)
    expect = vec(sk.Placement.multVec(FreeCAD.Vector(cx, 0, 0)))
    assert np.linalg.norm(vec(obj.Centroid) - expect) <= obj.CentroidBound + 8 * np.spacing(1e2)
    # Symmetric about x' axis: Ixy = 0 (to the bound). Iyy = int y'^2 over the slot minus the hole.
    assert abs(obj.Ixy) <= obj.MomentBound + 1e-9
    r = 15.0
    iyy = 40 * 30 ** 3 / 12 + math.pi * r ** 4 / 8 * 2 - math.pi * 6 ** 4 / 4
    assert abs(obj.Iyy - iyy) <= obj.MomentBound + 8 * np.spacing(1e6)
    # Beside OCC: its quadrature agrees to OCC_REL and the differences are what the properties say.
    assert abs(obj.AreaDifference) <= OCC_REL * area
    assert obj.AreaDifference == obj.Area - obj.OccArea
    assert obj.CentroidDifference <= OCC_REL * 100
    assert obj.MomentDifference <= OCC_REL * 10 * iyy
    assert "area" in obj.Summary and "OCC" in obj.Summary


def test_face_of_a_box(doc):
    box = doc.addObject("Part::Box", "Box")
    box.Length, box.Width, box.Height = 8.0, 3.0, 2.0
    doc.recompute()
    top = next(i for i, f in enumerate(box.Shape.Faces, 1) if abs(f.CenterOfMass.z - 2.0) < 1e-12)
    obj = areas.make_region(doc, (box, f"Face{top}"))
    doc.recompute()
    assert abs(obj.Area - 24.0) <= obj.AreaBound + 4 * np.spacing(24.0)
    assert np.linalg.norm(vec(obj.Centroid) - [4.0, 1.5, 2.0]) <= obj.CentroidBound + 4 * np.spacing(8.0)
    moments = sorted([obj.Ixx, obj.Iyy])
    assert np.allclose(moments, sorted([8 ** 3 * 3 / 12, 3 ** 3 * 8 / 12]), rtol=0, atol=obj.MomentBound + 1e-12)


def provoke(obj, exc_class, match):
    with pytest.raises(exc_class, match=match):
        obj.Proxy.build(obj)


def test_bad_input_names_the_property(doc):
    import Sketcher  # noqa: F401
    sk = samples_areas.slot_sketch(doc)
    obj = areas.make_region(doc, (sk, ""))
    doc.recompute()
    obj.Tolerance = 0.0
    provoke(obj, ToleranceError, "^Tolerance must be > 0, got 0.0")
    obj.Tolerance = 1e-9
    open_sk = doc.addObject("Sketcher::SketchObject", "Open")
    open_sk.addGeometry(Part.LineSegment(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(10, 0, 0)))
    open_sk.addGeometry(Part.LineSegment(FreeCAD.Vector(10, 0, 0), FreeCAD.Vector(10, 5, 0)))
    doc.recompute()
    bad = areas.make_region(doc, (open_sk, ""))
    provoke(bad, GeometryError, "^Source: Open is not closed")
    cyl = doc.addObject("Part::Cylinder", "Cyl")
    doc.recompute()
    side = next(i for i, f in enumerate(cyl.Shape.Faces, 1) if "Cylinder" in type(f.Surface).__name__)
    curved = areas.make_region(doc, (cyl, f"Face{side}"))
    provoke(curved, GeometryError, "^Source: the face is not planar")
    whole = areas.make_region(doc, (cyl, ""))
    provoke(whole, SelectionError, "Cyl has 3 faces; select one of them")
    nothing = areas.make_region(doc, (sk, ""))
    nothing.Source = None
    provoke(nothing, SelectionError, "^Source: no region is linked")


def test_save_reopen(doc, tmp_path):
    sk = samples_areas.slot_sketch(doc)
    obj = areas.make_region(doc, (sk, ""))
    doc.recompute()
    name, area, summary = obj.Name, obj.Area, obj.Summary
    path = str(tmp_path / "areas.FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    d = FreeCAD.openDocument(path)
    try:
        o = d.getObject(name)
        assert base.is_proxy(o, "CAGD::RegionProperties") and o.Area == area
        o.Tolerance = 1e-8
        d.recompute()
        assert "Invalid" not in o.State and abs(o.Area - area) <= o.AreaBound + 1e-9 and o.Summary
        assert summary
    finally:
        FreeCAD.closeDocument(d.Name)

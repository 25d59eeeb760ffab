"""The tolerance band features on the App side (no GUI): recompute, follow the edge, verdicts, bad input."""
import numpy as np
import pytest

from cagd_wb.occ.freecad import import_freecad
from cagd_wb.samples import interval as samples_interval

FreeCAD, Part = import_freecad()


@pytest.fixture()
def doc():
    d = FreeCAD.newDocument("IntervalFeatures")
    yield d
    FreeCAD.closeDocument(d.Name)


def test_band_and_check(doc):
    from cagd_wb.features import interval as fi
    src, probe = samples_interval.band_edges(doc, "T")
    doc.recompute()
    band = fi.make_band(doc, (src, "Edge1"), tolerance=0.05, zone=2.0)
    doc.recompute()
    assert "Invalid" not in band.State and band.Planar and band.Pieces >= 1
    assert band.Shape.ShapeType == "Wire" and band.Shape.isClosed()
    assert band.MaxWidth <= 0.05 + 4 * np.sqrt(2) + 1e-9
    chk = fi.make_check(doc, band, (probe, "Edge1"))
    inner = fi.make_check(doc, band, (src, "Edge1"), name="Inner")
    doc.recompute()
    assert not chk.Inside and chk.MaxDistance > 0 and len(chk.ExitPoints) >= 2
    assert "leaves the band at" in chk.Verdict
    # Exit points lie on the band's boundary: never "outside" a slightly grown zone, and 1e-3 off the band's
    # normal direction they are outside or undecided on one side.
    b, z = fi.band_of(band)
    pts = np.array([[v.x, v.y] for v in chk.ExitPoints])
    assert (b.widen(1e-6).classify_points(pts)[0] >= 0).all()
    assert (b.classify_points(pts)[1] < 1e-3).all()
    assert inner.Inside and "inside the band" in inner.Verdict
    # The band follows its edge.
    length = band.Shape.Length
    geom = src.Shape.Edges[0].Curve
    geom.setPole(3, FreeCAD.Vector(60, -45, 0))
    src.Shape = geom.toShape()
    doc.recompute()
    assert abs(band.Shape.Length - length) > 1e-3


def test_three_d_band_and_bad_input(doc):
    from cagd_wb.errors import ToleranceError
    from cagd_wb.features import interval as fi
    edge = Part.makeCircle(10, FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(1, 1, 1))
    band, z = fi.band_for_edge(edge, 0.01)
    assert z is None and band.dim == 3
    t = np.linspace(*edge.ParameterRange, 500)
    pts = np.array([[p.x, p.y, p.z] for p in map(edge.valueAt, t)])
    assert band.encloses(pts, t).all()
    assert fi.envelope_shape(band, z).ShapeType == "Compound"
    for tol, zone in ((0.0, 0.0), (float("nan"), 0.0), (0.1, -1.0)):
        with pytest.raises(ToleranceError):
            fi.band_for_edge(edge, tol, zone=zone)


def test_band_kept_for_checks_follows_its_edge(doc):
    """The band proxy keeps its last band: a check of an unchanged band reuses it, and a changed source edge
    (placement, then poles) gives the check the new band, never the kept one."""
    from cagd_wb.features import interval as fi
    src, _ = samples_interval.band_edges(doc, "K")
    twin = doc.addObject("Part::Feature", "Twin")
    twin.Shape = src.Shape.copy()
    doc.recompute()
    band = fi.make_band(doc, (src, "Edge1"), tolerance=0.05)
    chk = fi.make_check(doc, band, (twin, "Edge1"))
    doc.recompute()
    assert chk.Inside
    first, _ = fi.band_of(band)
    assert fi.band_of(band)[0] is first            # unchanged edge: the kept band
    src.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 3, 0), FreeCAD.Rotation())
    doc.recompute()
    assert not chk.Inside and fi.band_of(band)[0] is not first
    src.Placement = FreeCAD.Placement()
    geom = src.Shape.Edges[0].Curve
    geom.setPole(3, FreeCAD.Vector(60, -20, 0))    # one pole moved: the twin leaves the band near it
    src.Shape = geom.toShape()
    doc.recompute()
    assert not chk.Inside and "leaves the band at" in chk.Verdict

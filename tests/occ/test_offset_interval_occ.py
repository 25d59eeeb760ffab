"""Certified bands around exact offsets against OCC: Part.OffsetCurve samples, offset edges, the band feature."""
import numpy as np
import pytest

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.occ.interval_edges import approximate  # edges and Part curves: the OCC bridge's dispatch
from cagd_wb.core.offset import OffsetCurve
from cagd_wb.errors import GeometryError
from cagd_wb.occ import to_part
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

CUBIC = np.array([[0, 0, 0.5], [1, 2, 0.5], [3, 2, 0.5], [4, 0, 0.5]])
BASES = {
    "bezier": BezierCurve(CUBIC),
    "rational": BezierCurve(CUBIC, [1.0, 2.0, 0.5, 1.0]),
    "bspline": BSplineCurve(3, [0, 0, 0, 0, 1, 2, 3, 3, 3, 3],
                            [[0, 0, 0.5], [1, 2, 0.5], [2, 2.5, 0.5], [3, 1, 0.5], [4, 2, 0.5], [5, 0, 0.5]]),
    "swallowtail": BezierCurve([[-1, 1, 0.5], [0, -1, 0.5], [1, 1, 0.5]]),   # -0.8 has two cusps
}


def _occ_points(geom, t):
    return np.array([[v.x, v.y, v.z] for v in (geom.value(float(x)) for x in t)])


@pytest.mark.parametrize("name", list(BASES))
@pytest.mark.parametrize("d", [0.3, -0.8])
def test_band_encloses_part_offsetcurve_samples(name, d):
    base = BASES[name]
    oc = OffsetCurve(base, d)
    band = approximate(oc, 1e-3)
    occ = Part.OffsetCurve(to_part(base), d, FreeCAD.Vector(0, 0, 1))
    a, b = oc.domain
    t = np.concatenate([np.linspace(a, b, 1500), band.nodes, oc.cusps()])
    inside = band.encloses(_occ_points(occ, t), t)
    assert inside.all(), f"{(~inside).sum()} OCC points escape, first at t = {t[~inside][:3]}"
    assert band.max_width() <= 1e-3


def test_offset_edges_enter_the_band_through_the_edge_path():
    base = BASES["bspline"]
    occ = Part.OffsetCurve(to_part(base), 0.25, FreeCAD.Vector(0, 0, 1))
    edge = occ.toShape(0.4, 2.7)                     # a trimmed offset edge: the band follows its range
    band = approximate(edge, 1e-3)
    assert band.domain == (0.4, 2.7) and band.dim == 3
    t = np.linspace(0.4, 2.7, 1500)
    pts = np.array([[v.x, v.y, v.z] for v in (edge.valueAt(float(x)) for x in t)])
    assert band.encloses(pts, t).all()
    # Direction -Z flips the side: the same curve as +Z with -d.
    flipped = Part.OffsetCurve(to_part(base), -0.25, FreeCAD.Vector(0, 0, -1))
    band2 = approximate(flipped, 1e-3)
    assert band2.encloses(_occ_points(occ, t), t).all()
    # Placed edges (a rotation about Z, and a half turn about X that makes the direction -Z): edge.Curve is
    # the placed geometry, and the band holds edge.valueAt.
    for rot in (FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), 37), FreeCAD.Rotation(FreeCAD.Vector(1, 0, 0), 180)):
        placed = occ.toShape()
        placed.Placement = FreeCAD.Placement(FreeCAD.Vector(5, -2, 3), rot)
        tt = np.linspace(*placed.ParameterRange, 800)
        pts = np.array([[v.x, v.y, v.z] for v in (placed.valueAt(float(x)) for x in tt)])
        assert approximate(placed, 1e-4).encloses(pts, tt).all()
    tilted = Part.OffsetCurve(to_part(base), 0.25, FreeCAD.Vector(0, 1, 1))
    with pytest.raises(GeometryError, match="not ±Z"):
        approximate(tilted, 1e-3)
    line_offset = Part.OffsetCurve(Part.Line(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(1, 0, 0)), 1.0,
                                   FreeCAD.Vector(0, 0, 1))
    with pytest.raises(GeometryError, match="basis curve"):
        approximate(line_offset.toShape(0.0, 1.0), 1e-3)


@pytest.fixture()
def doc():
    d = FreeCAD.newDocument("OffsetBand")
    yield d
    FreeCAD.closeDocument(d.Name)


def test_tolerance_band_feature_on_an_offset_feature_edge(doc):
    from cagd_wb.features import interval as fi
    from cagd_wb.features.offset import make_offset
    from cagd_wb.occ import to_edge
    src = doc.addObject("Part::Feature", "Src")
    src.Shape = to_edge(BASES["bspline"])
    off = make_offset(doc, (src, "Edge1"), distance=0.3, tolerance=1e-4)
    doc.recompute()
    assert "Invalid" not in off.State and off.ErrorBound <= 1e-4
    band = fi.make_band(doc, (off, "Edge1"), tolerance=1e-3, zone=0.0)
    doc.recompute()
    assert "Invalid" not in band.State and band.Planar and band.MaxWidth <= 1e-3
    # The band holds the offset feature's edge and, the edge being within ErrorBound of the exact offset,
    # the band widened by that bound holds the exact offset (OCC's Part.OffsetCurve) at the same parameter.
    b, z = fi.band_of(band)
    edge = off.Shape.Edges[0]
    t0, t1 = edge.ParameterRange
    t = np.linspace(t0, t1, 1500)
    pts = np.array([[v.x, v.y] for v in (edge.valueAt(float(x)) for x in t)])
    assert b.encloses(pts, t).all()
    occ = Part.OffsetCurve(to_part(BASES["bspline"]), 0.3, FreeCAD.Vector(0, 0, 1))
    exact = _occ_points(occ, t)[:, :2]
    assert b.widen(off.ErrorBound).encloses(exact, t).all()


def test_tolerance_band_feature_path_accepts_part_offset_edges():
    # The CAGD_ToleranceBand feature's path (band_for_edge) on a raw Part.OffsetCurve edge in z = 1.
    from cagd_wb.features.interval import band_for_edge
    V = FreeCAD.Vector
    b = Part.BSplineCurve()
    b.buildFromPoles([V(0, 0, 1), V(1, 2, 1), V(3, -1, 1), V(4, 1, 1)])
    oc = Part.OffsetCurve(b, 0.2, V(0, 0, 1))
    edge = oc.toShape()
    band, z = band_for_edge(edge, 1e-4)
    assert z == 1.0 and band.max_width() <= 1e-4
    t = np.linspace(*edge.ParameterRange, 3001)
    pts = np.array([[p.x, p.y] for p in (oc.value(float(x)) for x in t)])
    assert band.encloses(pts, t).all()

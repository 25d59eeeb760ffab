"""Bands around FreeCAD edges enclose OCC's own samples (edge.valueAt) at the edge's parameters."""
import math

import numpy as np
import pytest

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.occ.interval_edges import approximate  # edges and Part curves: the OCC bridge's dispatch
from cagd_wb.occ import to_part
from cagd_wb.occ.freecad import import_freecad
from cagd_wb.occ.interval_edges import edge_curve
from cagd_wb.errors import GeometryError

FreeCAD, Part = import_freecad()
V = FreeCAD.Vector


def _occ_samples(edge, count, rng):
    a, b = edge.ParameterRange
    t = np.concatenate([np.linspace(a, b, count), rng.uniform(a, b, count)])
    pts = np.array([[p.x, p.y, p.z] for p in (edge.valueAt(float(x)) for x in t)])
    return t, pts


def _edges(rng):
    bs = Part.BSplineCurve()
    bs.interpolate([V(*p) for p in rng.normal(size=(9, 3))])
    bz = Part.BezierCurve()
    bz.setPoles([V(*p) for p in rng.normal(size=(8, 3))])
    rat = Part.BezierCurve()
    rat.setPoles([V(*p) for p in rng.normal(size=(5, 3))])
    for i, w in enumerate([1.0, 30.0, 0.2, 8.0, 1.0]):
        rat.setWeight(i + 1, w)
    circle = Part.makeCircle(2.0, V(1, 1, 0), V(0, 0, 1), 10, 300)
    placed = Part.makeCircle(1.5, V(0, 0, 0), V(0, 1, 1), 0, 120)
    placed.Placement = FreeCAD.Placement(V(5, 0, 2), FreeCAD.Rotation(V(1, 1, 0), 30))
    return {
        "line": Part.makeLine(V(1, 2, 3), V(4, 6, 3)),
        "circle arc": circle,
        "placed arc": placed,
        "ellipse": Part.Ellipse(V(1, 0, 0), 3, 1).toShape(),
        "interpolating B-spline": bs.toShape(),
        "trimmed B-spline": Part.Edge(bs, 0.2, 0.7),
        "Bézier degree 7": bz.toShape(),
        "strongly rational Bézier": rat.toShape(),
    }


@pytest.mark.parametrize("tol", [1e-3, 1e-6])
def test_bands_enclose_occ_samples(tol):
    rng = np.random.default_rng(11)
    for name, edge in _edges(rng).items():
        band = approximate(edge, tol)
        assert band.domain == pytest.approx(edge.ParameterRange, abs=1e-12), name
        t, pts = _occ_samples(edge, 1500, rng)
        inside = band.encloses(pts, t)
        assert inside.all(), f"{name}: {(~inside).sum()} OCC samples escape"
        assert band.max_width() <= tol


def test_core_curves_through_to_part():
    """A core curve and its OCC twin give bands that hold each other's samples."""
    rng = np.random.default_rng(12)
    kn = np.concatenate([[0] * 4, [0.25, 0.5, 0.5, 0.8], [1] * 4])
    curves = [BSplineCurve(3, kn, rng.normal(size=(8, 3)), rng.uniform(0.3, 3, 8)),
              BezierCurve(rng.normal(size=(16, 3)))]
    for c in curves:
        edge = to_part(c, three_d=True).toShape()
        band = approximate(c, 1e-5)
        t, pts = _occ_samples(edge, 2000, rng)
        assert band.encloses(pts, t).all()


def test_edge_curve_and_unsupported():
    rng = np.random.default_rng(13)
    curve, rng_ = edge_curve(_edges(rng)["circle arc"])
    assert rng_ == pytest.approx((math.radians(10), math.radians(300)))
    off = Part.OffsetCurve(Part.Circle(V(0, 0, 0), V(0, 0, 1), 2.0), 0.5, V(0, 0, 1))
    with pytest.raises(GeometryError):
        approximate(off.toShape(0, 1), 1e-3)


@pytest.mark.parametrize("bad", [None, "edge", 3.0, np.zeros(3)])
def test_edge_entries_name_the_edge(bad):
    from cagd_wb.occ.interval_edges import edge_provider, offset_curve
    with pytest.raises(GeometryError, match="edge"):
        edge_curve(bad)
    with pytest.raises(GeometryError, match="edge"):
        offset_curve(bad)
    with pytest.raises(GeometryError, match="edge"):
        edge_provider(bad)


def test_circle_edges_of_huge_and_tiny_radius_give_scaled_bands():
    """The band of a circle edge scales with it (the provider divides by a power of two): same piece count."""
    FreeCAD, Part = import_freecad()
    counts = []
    for r in (1.0, 1e150, 1e-150):
        edge = Part.makeCircle(r)
        band = approximate(edge, 1e-4 * r)
        t = np.linspace(*edge.ParameterRange, 101)
        pts = np.array([[v.x, v.y, v.z] for v in (edge.valueAt(float(x)) for x in t)])
        assert band.encloses(pts, t).all()
        counts.append(len(band))
    assert counts[0] == counts[1] == counts[2]


def test_edge_dispatch_lives_in_the_bridge():
    """Core knows no FreeCAD object: its ``approximate`` refuses an edge and names the bridge function; the bridge's
    ``approximate`` and ``certifiable_tol`` give the band and floor of the edge's provider, and pass core curves
    through unchanged."""
    from cagd_wb.core import interval as core
    from cagd_wb.occ.interval_edges import certifiable_tol, edge_provider, provider
    rng = np.random.default_rng(14)
    edge = _edges(rng)["Bézier degree 7"]
    with pytest.raises(GeometryError, match="interval_edges"):
        core.approximate(edge, 1e-3)
    direct = core.approximate(edge_provider(edge), 1e-3)
    band = approximate(edge, 1e-3)
    assert np.array_equal(band.nodes, direct.nodes) and np.array_equal(band.pieces[0][2].lo, direct.pieces[0][2].lo)
    assert certifiable_tol(edge) == core.certifiable_tol(edge_provider(edge))
    c = BezierCurve(rng.normal(size=(6, 2)))
    assert np.array_equal(approximate(c, 1e-4).nodes, core.approximate(c, 1e-4).nodes)
    assert certifiable_tol(c) == core.certifiable_tol(c)
    assert type(provider(c)) is type(core.provider_for(c))

"""The CAGD_Offset feature (App side, no GUI) on closed profiles: circles, ellipses and a rectangle sketch.

Periodic edges and closed loops of tangent-continuous edges are one smooth curve (no false corner, no join at
the seam); an inward offset by at least the inradius gives an empty result that says so.
"""
import math

import numpy as np
import pytest

from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

from cagd_wb.core.offset import distance_to_curve, erased_by_offset, loop_inradius  # noqa: E402
from cagd_wb.features.offset import core_chain, make_offset  # noqa: E402

V = FreeCAD.Vector


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("OffsetFeatureTest")
    name = d.Name
    yield d
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


def _part_feature(doc, shape, name):
    f = doc.addObject("Part::Feature", name)
    f.Shape = shape
    doc.recompute()
    return f


def _sketch(doc, geometry, name="Profile"):
    sk = doc.addObject("Sketcher::SketchObject", name)
    for g in geometry:
        sk.addGeometry(g, False)
    doc.recompute()
    return sk


def _rectangle(w, h):
    p = [V(0, 0, 0), V(w, 0, 0), V(w, h, 0), V(0, h, 0)]
    return [Part.LineSegment(p[i], p[(i + 1) % 4]) for i in range(4)]


def _radial_error(shape, center, radius):
    pts = np.array([[v.x, v.y] for e in shape.Edges for v in e.discretize(200)])
    return float(np.abs(np.linalg.norm(pts - np.asarray(center)[:2], axis=1) - radius).max())


def _ellipse_distance_error(shape, a, b, d):
    """Largest | |d| - distance to the ellipse | over the result's points (the exact offset is at |d|)."""
    base = core_chain(Part.Ellipse(V(0, 0, 0), a, b).toShape().Edges)[0]
    pts = [np.array([v.x, v.y]) for e in shape.Edges for v in e.discretize(40)]
    return max(abs(distance_to_curve(base, p) - abs(d)) for p in pts)


@pytest.mark.parametrize("make", ["part", "sketch"])
@pytest.mark.parametrize("d", [2.0, -2.0])
def test_circle_offset_is_one_smooth_circle(doc, make, d):
    r = 5.0
    if make == "part":
        src = _part_feature(doc, Part.makeCircle(r), "Circle")
    else:
        src = _sketch(doc, [Part.Circle(V(0, 0, 0), V(0, 0, 1), r)])
    off = make_offset(doc, [(src, [])], distance=d, tolerance=1e-4)
    doc.recompute()
    assert "Invalid" not in off.State, off.State
    # Counter-clockwise circle: positive d is the right of travel, outside.
    assert _radial_error(off.Shape, (0, 0), r + d) <= 1e-4
    # One closed smooth curve: no cusp, no corner join (a join would add arc edges), closed at the seam.
    assert len(off.CuspPoints) == 0
    assert len(off.Shape.Edges) == 1 and off.Shape.Edges[0].isClosed()


@pytest.mark.parametrize("make", ["part", "sketch"])
def test_ellipse_offset_has_no_false_corner(doc, make):
    a, b, d = 6.0, 3.0, 1.0
    ell = Part.Ellipse(V(0, 0, 0), a, b)
    src = _part_feature(doc, ell.toShape(), "Ellipse") if make == "part" else _sketch(doc, [ell])
    off = make_offset(doc, [(src, [])], distance=d, tolerance=1e-4)
    doc.recompute()
    assert "Invalid" not in off.State, off.State
    assert len(off.CuspPoints) == 0
    assert len(off.Shape.Edges) == 1 and off.Shape.Edges[0].isClosed()
    # The result is within tol of the exact offset (distance |d| from the ellipse), checked on 40 points an edge;
    # the factor 2 allows for distance_to_curve's own rounding far below tol.
    assert _ellipse_distance_error(off.Shape, a, b, d) <= 2e-4


def test_rectangle_sketch_inward_offset_at_its_inradius_is_empty_with_a_message(doc):
    sk = _sketch(doc, _rectangle(30.0, 20.0))
    off = make_offset(doc, [(sk, [])], distance=-10.0, tolerance=1e-3)
    doc.recompute()
    assert "Invalid" not in off.State, off.State
    assert off.Shape.isNull() or len(off.Shape.Edges) == 0
    assert "erases the whole loop" in off.Status and "inradius 10" in off.Status
    assert off.Poles == 0


def test_rectangle_sketch_inward_offsets_below_the_inradius_are_rectangles(doc):
    sk = _sketch(doc, _rectangle(30.0, 20.0))
    off = make_offset(doc, [(sk, [])], distance=-3.0, tolerance=1e-3)
    doc.recompute()
    assert "Invalid" not in off.State, off.State
    bb = off.Shape.BoundBox
    # The inner rectangle [3, 27] x [3, 17]; tol 1e-3 bounds every deviation.
    assert max(abs(bb.XMin - 3), abs(bb.XMax - 27), abs(bb.YMin - 3), abs(bb.YMax - 17)) <= 1e-3
    off.Distance = -9.9
    doc.recompute()
    bb = off.Shape.BoundBox
    assert max(abs(bb.XMin - 9.9), abs(bb.XMax - 20.1), abs(bb.YMin - 9.9), abs(bb.YMax - 10.1)) <= 1e-3
    assert "erases" not in off.Status


def test_inradius_of_sketch_profiles():
    rect = core_chain([g.toShape() for g in _rectangle(30.0, 20.0)])
    r, c, orient = loop_inradius(rect)
    # The medial segment y = 10, 10 <= x <= 20: the search ends on it (pattern search to 1e-12 of the size).
    assert abs(r - 10.0) <= 1e-9 and abs(c[1] - 10.0) <= 1e-9 and 10 - 1e-9 <= c[0] <= 20 + 1e-9
    assert orient == 1
    assert erased_by_offset(rect, -10.0) == pytest.approx(10.0, abs=1e-9)
    assert erased_by_offset(rect, 10.0) is None and erased_by_offset(rect, -9.99) is None
    circle = core_chain(Part.makeCircle(5.0).Edges)
    r, c, _ = loop_inradius(circle)
    # The polyline's chord deviation (radius 5, 64 chords a 120-degree span: 5 (1 - cos(pi/192)) = 6.7e-4) is
    # added, so the radius is an upper estimate within that deviation.
    assert 5.0 - 1e-9 <= r <= 5.0 + 5 * (1 - math.cos(math.pi / 192)) + 1e-9

"""Curve intersection against OCC's Geom2d intersector (Part.Geom2d.BezierCurve2d.intersectCC)."""
import numpy as np
import pytest
from hypothesis import given, strategies as st

from cagd_wb.checks.intersect import compare_with_occ, crossing_pairs, occ_curve, occ_parameters
from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.intersect import intersect, intersections


@pytest.mark.parametrize("n,rational", [(3, False), (5, False), (10, False), (3, True), (4, True)])
def test_hits_and_places_match_occ(n, rational):
    rng = np.random.default_rng(100 + n + 10 * rational)
    P, Q, wP, wQ = crossing_pairs(rng, 60 if n < 10 else 15, n, rational)
    cases, bad, worst = compare_with_occ(P, Q, wP, wQ)
    assert bad == 0
    assert worst <= 1e-10


@given(st.integers(0, 2 ** 32 - 1), st.sampled_from(["clip", "subdivision", "interval", "implicit"]))
def test_each_method_matches_occ_on_random_pairs(seed, method):
    rng = np.random.default_rng(seed)
    P, Q, _, _ = crossing_pairs(rng, 1, 3)
    ref = occ_parameters(occ_curve(P[0]), occ_curve(Q[0]))
    ours = intersect(BezierCurve(P[0]), BezierCurve(Q[0]), method=method)
    assert ours.shape == ref.shape
    assert np.abs(ours - ref).max(initial=0.0) <= 1e-10


def test_tangency_once_where_occ_gives_two_points():
    """OCC reports the tangency of y = (x - 1/2)^2 with the x axis as two nearby points; we report it once."""
    par = bn.elevate(np.array([[0, 0.25], [0.5, -0.25], [1, 0.25]]))
    axis = np.array([[-0.5, 0.0], [0.2, 0.0], [0.8, 0.0], [1.5, 0.0]])
    ref = occ_parameters(occ_curve(par), occ_curve(axis))
    assert ref.shape[0] >= 1 and np.allclose(ref[:, 0], 0.5, atol=1e-4)
    res = intersections(BezierCurve(par), BezierCurve(axis))
    assert len(res) == 1 and res.tangent[0]
    assert abs(res.params[0, 0] - 0.5) <= 1e-7


def test_edges_of_every_kind_in_a_tilted_plane():
    """The feature's path (exact NURBS of segments, arcs, conic arcs, B-splines; moved or located; the common
    plane; parameters mapped back): OCC finds the same points and both parameters land on the edges."""
    from cagd_wb.checks.intersect import verify_intersect_edges
    rows = verify_intersect_edges(np.random.default_rng(11))
    for row in rows:
        assert row["cases"] > 50 and row["max_dev"] <= row["tol"], row


def test_arc_end_is_exact():
    """FreeCAD 0.20's Circle.toNurbs(first, last) misplaces the end of an arc; the edge's own conversion doesn't."""
    from cagd_wb.occ.shapes import edge_nurbs
    from cagd_wb.occ.freecad import import_freecad
    FreeCAD, Part = import_freecad()
    V = FreeCAD.Vector
    for t0, t1 in ((0.3, 2.0), (5.0, 7.0), (0.5, 6.0)):
        e = Part.ArcOfCircle(Part.Circle(V(1, 2, 0), V(0, 0, 1), 3), t0, t1).toShape()
        c = edge_nurbs(e)
        for u, end in zip(c.domain, e.ParameterRange):
            p = e.valueAt(end)
            assert np.linalg.norm(c.evaluate(u)[:3] - [p.x, p.y, p.z]) <= 1e-12


def test_edges_off_one_plane_are_refused():
    import pytest as _pytest
    from cagd_wb.errors import GeometryError
    from cagd_wb.features.intersect import intersect_edges
    from cagd_wb.occ.freecad import import_freecad
    FreeCAD, Part = import_freecad()
    V = FreeCAD.Vector
    a = Part.LineSegment(V(0, 0, 0), V(10, 0, 0)).toShape()
    b = Part.ArcOfCircle(Part.Circle(V(5, 0, 1), V(1, 0, 0), 3), 0.0, 3.0).toShape()
    with _pytest.raises(GeometryError, match="do not lie in one plane"):
        intersect_edges([("a", a), ("b", b)])


def _rectangle_edges():
    from cagd_wb.occ.freecad import import_freecad
    FreeCAD, Part = import_freecad()
    V = FreeCAD.Vector
    c = [V(0, 0, 0), V(30, 0, 0), V(30, 20, 0), V(0, 20, 0)]
    return [(f"e{i}", Part.LineSegment(c[i], c[(i + 1) % 4]).toShape()) for i in range(4)]


def test_end_contacts_only_when_asked():
    """A closed profile whose edges only meet at their ends: no points unless EndContacts is on; then every
    joint once, at the exact ends of both edges, marked as a shared vertex (issue 15)."""
    from cagd_wb.features.intersect import intersect_edges, summary
    edges = _rectangle_edges()
    off = intersect_edges(edges, end_contacts=False, with_occ=False)
    assert off["points"] == [] and off["end_contacts_left_out"] == 4
    assert summary(off).startswith("0 intersections") and "EndContacts" in summary(off)
    on = intersect_edges(edges, end_contacts=True, with_occ=False)
    assert len(on["points"]) == 4 and all(on["shared"]) and on["contact"] == [0] * 4
    for (_, ea), (_, eb), s, t, a, b in zip(edges, edges, on["s"], on["t"], on["a"], on["b"]):
        ranges = {name: e.ParameterRange for name, e in edges}
        assert s in ranges[a] and t in ranges[b]  # bit-equal edge ends


def test_tangent_line_reports_contact_order_and_same_edge_is_an_overlap():
    from cagd_wb.features.intersect import intersect_edges
    from cagd_wb.occ.freecad import import_freecad
    FreeCAD, Part = import_freecad()
    V = FreeCAD.Vector
    circle = Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 10), 0.3, 2.8).toShape()
    line = Part.LineSegment(V(-12, 10, 0), V(12, 10, 0)).toShape()  # touches the circle at its top
    res = intersect_edges([("arc", circle), ("line", line)], with_occ=False)
    assert res["tangent"] == [True] and res["contact"] == [1] and res["shared"] == [False]
    same = intersect_edges([("arc", circle), ("again", circle)], with_occ=False)
    assert same["points"] == [] and len(same["overlaps"]) == 1

"""The Part side of offsets (the only place the offset feature meets Part): ordering edges into chains, the
exact conversion of an edge to a kernel B-spline (periodic ones made non-periodic first), ``Part.OffsetCurve``
for the deviation check, and the result shape of pieces."""
import numpy as np

from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.errors import GeometryError
from cagd_wb.occ import from_part, shapes, to_edge, to_part
from cagd_wb.occ.freecad import import_freecad


def sorted_edge_groups(edges):
    """``Part.sortEdges``: the edges grouped into connected chains, each in order."""
    _, Part = import_freecad()
    return Part.sortEdges(list(edges))


def occ_offset_points(curve, distance, params):
    """Points (len(params), 2) of OCC's ``Part.OffsetCurve(curve, distance, +Z)`` of a kernel curve."""
    FreeCAD, Part = import_freecad()
    occ = Part.OffsetCurve(to_part(curve, three_d=True), float(distance), FreeCAD.Vector(0, 0, 1))
    return np.array([[v.x, v.y] for v in (occ.value(float(x)) for x in params)])


def pieces_shape(pieces):
    """One ``Part.Wire`` when the kernel B-spline pieces form one connected chain, else a compound of them."""
    _, Part = import_freecad()
    edges = [to_edge(p) for p in pieces]
    try:
        groups = Part.sortEdges(edges)
        return Part.Wire(groups[0]) if len(groups) == 1 else Part.Compound(edges)
    except Exception:  # not one connected wire: a compound of the pieces
        return Part.Compound(edges)


def reverse(c):
    """The kernel B-spline traversed the other way (same knots mirrored, poles reversed)."""
    a, b = c.domain
    w = None if c.weights is None else c.weights[::-1]
    return BSplineCurve(c.degree, (a + b) - c.knots[::-1], c.points[::-1], w)


def edge_curve(edge):
    """The kernel B-spline of one edge, exact. Periodic curves (a Part circle or ellipse, a Sketcher circle,
    through their NURBS form) are first made non-periodic by OCC (``setNotPeriodic``): the shared converter
    reads OCC's periodic pole layout as a different curve (a circle of radius 5 came out with points at
    radius 10), which then showed a false corner at every knot. A full period stays one smooth curve."""
    _, Part = import_freecad()
    geom = edge.Curve
    periodic = isinstance(geom, Part.BSplineCurve) and geom.isPeriodic()
    if not periodic and not isinstance(geom, (Part.BSplineCurve, Part.BezierCurve)):
        try:
            conv = edge.toNurbs().Edges[0]
        except Exception as exc:  # OCC refuses some curves (offsets of offsets, ...): name the source edge
            raise GeometryError(f"Source: this edge's curve ({type(geom).__name__}) has no exact NURBS form: "
                                f"{exc}") from None
        geom, rng = conv.Curve, tuple(conv.ParameterRange)
        periodic = isinstance(geom, Part.BSplineCurve) and geom.isPeriodic()
    else:
        rng = tuple(edge.ParameterRange)
    if not periodic:
        return shapes.edge_nurbs(edge)
    g = geom.copy()
    g.setNotPeriodic()
    if abs(rng[0] - g.FirstParameter) > 1e-12 or abs(rng[1] - g.LastParameter) > 1e-12:
        g.segment(rng[0], rng[1])
    c = from_part(g)
    return c if isinstance(c, BSplineCurve) else BSplineCurve.from_bezier(c)

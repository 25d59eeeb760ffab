"""FreeCAD edges and Part curves as certified-enclosure providers: :func:`approximate` and :func:`certifiable_tol`
for edges, on top of :func:`cagd_wb.core.interval.approximate` (core knows no FreeCAD object: the dispatch is here).

An edge is taken through its OCC geometry (``edge.Curve``, already placed) on ``edge.ParameterRange``, so
the band's parameter is the edge's own: ``band.encloses(edge.valueAt(t) ..., t)`` holds.

==========================  ==================================================================
Part geometry               enclosure provider
==========================  ==================================================================
BezierCurve, BSplineCurve   core curve via :func:`cagd_wb.occ.from_part` (lossless), interval Bézier spans
Circle, Ellipse             ``Arc(Center, Radius, ..., XAxis, YAxis)``: interval cos/sin
Line                        ``Location + t Direction``
OffsetCurve                 (:func:`edge_provider` only) :class:`cagd_wb.core.offset.OffsetCurve` of the
                            Bézier/B-spline basis, when the basis lies in a plane z = const and the
                            offset direction is ±Z: rigorous interval Taylor series (8.2)
==========================  ==================================================================

:func:`approximate` and :func:`certifiable_tol` take an edge, a Part curve or anything the core functions take;
:func:`provider` is the dispatch (:func:`edge_provider` for FreeCAD objects, else
:func:`cagd_wb.core.interval.provider_for`). :func:`edge_curve` keeps its three kinds of result (core
Bézier/B-spline, Arc, line tuple) that callers unpack; offset edges are recognized by :func:`offset_curve`
and enter the band through :func:`edge_provider`.
"""
import copy

import numpy as np

from cagd_wb.core.interval import Arc, LineProvider, provider_for
from cagd_wb.core.interval.band import MAX_PIECES, check_degree, check_options
from cagd_wb.core.interval.band import approximate as core_approximate
from cagd_wb.core.interval.band import certifiable_tol as core_certifiable_tol
from cagd_wb.core.offset import OffsetCurve
from cagd_wb.errors import GeometryError
from cagd_wb.occ import from_part
from cagd_wb.occ.freecad import import_freecad


def _v(p):
    return np.array([p.x, p.y, p.z], dtype=float)


def _geometry(obj, name="edge"):
    """``(geometry, (t0, t1))`` of a Part.Edge or a Part curve; anything else is refused by name."""
    _, Part = import_freecad()
    if isinstance(obj, Part.Edge):
        try:
            return obj.Curve, tuple(obj.ParameterRange)
        except Exception as exc:  # a null or degenerated edge has no curve
            raise GeometryError(f"{name}: this edge has no curve ({exc})") from None
    if not hasattr(obj, "FirstParameter") or not type(obj).__module__.startswith("Part"):
        raise GeometryError(f"{name}: expected a Part.Edge or a Part curve, got {type(obj).__name__}")
    return obj, (obj.FirstParameter, obj.LastParameter)


def edge_curve(obj):
    """``(core_curve, (t0, t1))`` for a Part.Edge or a Part curve (its full parameter range)."""
    _, Part = import_freecad()
    geom, rng = _geometry(obj)
    if isinstance(geom, (Part.BezierCurve, Part.BSplineCurve, Part.Geom2d.BezierCurve2d, Part.Geom2d.BSplineCurve2d)):
        return from_part(geom), rng
    if isinstance(geom, Part.Circle):
        return Arc(_v(geom.Center), geom.Radius, rng[0], rng[1], _v(geom.XAxis), _v(geom.YAxis)), rng
    if isinstance(geom, Part.Ellipse):
        return Arc(_v(geom.Center), geom.MajorRadius, rng[0], rng[1], _v(geom.XAxis), _v(geom.YAxis),
                   minor_radius=geom.MinorRadius), rng
    if isinstance(geom, Part.Line):
        return ("line", _v(geom.Location), _v(geom.Direction)), rng
    raise GeometryError(f"no certified enclosure for {type(geom).__name__} edges; convert the edge to a "
                        "B-spline first (the band would then follow the B-spline's parametrization)")


def offset_curve(obj):
    """``(OffsetCurve, (t0, t1))`` for a Part.Edge on a Part.OffsetCurve (or the curve itself), else None.

    OCC's offset is ``P + d (P' x V)/|P' x V|``; with ``V = (0, 0, v)`` that is the seed's (8.2) at distance
    ``d sign(v)`` (for v > 0 the right of travel, the convention of :mod:`cagd_wb.core.offset`). The parameter
    is the basis curve's, so the band's parameter is the edge's own.
    """
    _, Part = import_freecad()
    geom, rng = _geometry(obj)
    if not isinstance(geom, Part.OffsetCurve):
        return None
    basis = geom.BasisCurve
    if not isinstance(basis, (Part.BezierCurve, Part.BSplineCurve)):
        raise GeometryError(f"no certified enclosure for an offset of a {type(basis).__name__}; convert the "
                            "offset's basis curve to a B-spline first")
    v = geom.OffsetDirection
    n = (v.x * v.x + v.y * v.y + v.z * v.z) ** 0.5
    if n == 0.0 or abs(v.x) > 1e-12 * n or abs(v.y) > 1e-12 * n:
        raise GeometryError(f"offset direction ({v.x:g}, {v.y:g}, {v.z:g}) is not ±Z: only planar offsets in a "
                            "plane z = const have a certified enclosure")
    d = float(geom.OffsetValue) * (1.0 if v.z > 0 else -1.0)
    return OffsetCurve(from_part(basis), d), rng


def edge_provider(obj, N=4):
    """The provider for ``approximate`` restricted to the edge's parameter range."""
    found = offset_curve(obj)
    curve, rng = found if found is not None else edge_curve(obj)
    return curve_provider(curve, rng, N)


def curve_provider(curve, rng, N=4, check_range=True):
    """The provider of ``curve`` (a result of :func:`edge_curve` or :func:`offset_curve`) on the edge's parameter
    range ``rng``. OCC keeps parameters within a rounding of the curve's domain; those are clamped. With
    ``check_range`` a range outside the curve's domain (arcs excepted: any angle is theirs) is refused."""
    a, b = rng
    if isinstance(curve, tuple):
        return LineProvider(curve[1], curve[2], (a, b))
    prov = copy.copy(provider_for(curve, N))
    lo, hi = prov.domain
    a = max(a, lo) if abs(a - lo) < 1e-12 * max(1.0, abs(lo)) else a
    b = min(b, hi) if abs(b - hi) < 1e-12 * max(1.0, abs(hi)) else b
    if check_range and not hasattr(prov, "arc") and not (lo <= a < b <= hi):
        raise GeometryError(f"edge range [{a}, {b}] lies outside its curve's domain [{lo}, {hi}]")
    prov.domain = (a, b)
    br = np.asarray(prov.breaks, dtype=float)
    prov.breaks = np.unique(np.concatenate([[a, b], br[(br > a) & (br < b)]]))
    return prov


def is_part_curve(obj):
    """Is ``obj`` a FreeCAD edge or a Part curve (what this module converts)?"""
    return hasattr(obj, "ParameterRange") or type(obj).__module__.startswith("Part")


def provider(curve, N=4):
    """:func:`cagd_wb.core.interval.provider_for`, with FreeCAD edges and Part curves through :func:`edge_provider`."""
    return edge_provider(curve, N) if is_part_curve(curve) else provider_for(curve, N)


def approximate(curve, tol, degree=4, domain=None, allow_gaps=False, max_pieces=MAX_PIECES):
    """:func:`cagd_wb.core.interval.approximate` of a FreeCAD edge or Part curve (on the edge's own parameter, so
    ``band.encloses(edge.valueAt(t) ..., t)`` holds), or of anything the core function takes."""
    if is_part_curve(curve):
        _, N, _ = check_options(tol, degree, allow_gaps, max_pieces)   # in the core function's order
        curve = edge_provider(curve, N)
    return core_approximate(curve, tol, degree, domain, allow_gaps, max_pieces)


def certifiable_tol(curve, degree=4):
    """:func:`cagd_wb.core.interval.certifiable_tol` of a FreeCAD edge or Part curve, or of any core curve."""
    return core_certifiable_tol(provider(curve, check_degree(degree)), degree)


def planar_bezier_edges(polygons, z):
    """Part edges of 2-D Bézier control polygons (arrays (k+1, 2), curves on [0, 1]) lifted to the plane at
    height ``z``: ``Part.BezierCurve`` through the lifted poles, as ``to_edge`` of the lifted core curve gives
    it. For the many small curves of a band's envelope: no core curve is built per edge."""
    FreeCAD, Part = import_freecad()
    V = FreeCAD.Vector
    zf = float(z)
    edges = []
    for pts in polygons:
        geom = Part.BezierCurve()
        geom.setPoles([V(float(x), float(y), zf) for x, y in np.asarray(pts, dtype=float).tolist()])
        edges.append(geom.toShape())
    return edges

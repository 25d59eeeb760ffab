"""Shapes and samples for features: the Part side of what document objects need.

Features call these instead of touching Part themselves: positions of linked vertices, derivatives along
any edge (through the kernel when the edge is a Bézier/B-spline, else OCC's own), and the compound of a
curvature comb. Everything returns numpy arrays or Part shapes in global coordinates.
"""
import numpy as np

from cagd_wb.core.bezier import comb_from_derivatives
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.errors import GeometryError, SelectionError
from cagd_wb.occ import from_part, to_edge, to_part
from cagd_wb.occ.freecad import import_freecad


def _vector(p):
    FreeCAD, _ = import_freecad()
    return FreeCAD.Vector(float(p[0]), float(p[1]), float(p[2]))


def _a(shape_type):
    """``"an edge"``, ``"a face"``: the article and the lower-case shape type."""
    word = shape_type.lower()
    return ("an " if word[:1] in "aeiou" else "a ") + word


def _named(prop):
    """The message prefix naming the property the user must fix (``"Edge: "``), or nothing."""
    return f"{prop}: " if prop else ""


def sub_shape(obj, sub, prop=None):
    """The sub-shape ``sub`` ("Edge2", "Vertex1", or "" for the whole shape) of ``obj``, placed globally.

    ``prop`` names the link property the reference came from; every message starts with it."""
    if obj is None:
        raise SelectionError(f"{_named(prop)}a linked object is missing (was it deleted?)")
    shape = obj.getSubObject(sub) if sub else getattr(obj, "Shape", None)
    if shape is None or (hasattr(shape, "isNull") and shape.isNull()):
        what = f"no sub-element {sub!r}" if sub else "no shape"
        raise SelectionError(f"{_named(prop)}{obj.Label} has {what}")
    return shape


def vertex_point(obj, sub="", prop=None):
    """``(3,)`` position of the vertex ``sub`` of ``obj``; with ``sub=""`` the object must be a single point."""
    shape = sub_shape(obj, sub, prop)
    if not sub:
        vertexes = shape.Vertexes
        if len(vertexes) != 1:
            raise SelectionError(f"{_named(prop)}{obj.Label} has {len(vertexes)} vertices; link one vertex of it")
        shape = vertexes[0]
    if shape.ShapeType != "Vertex":
        raise SelectionError(f"{_named(prop)}{obj.Label}.{sub} is {_a(shape.ShapeType)}, not a vertex")
    p = shape.Point
    return np.array([p.x, p.y, p.z], dtype=float)


def linked_points(links, prop=None):
    """``(n, 3)`` positions of ``[(obj, sub), ...]`` links (a PropertyLinkSubList's value)."""
    pts = []
    for obj, subs in links:
        for sub in (subs if isinstance(subs, (list, tuple)) else [subs]) or [""]:
            pts.append(vertex_point(obj, sub, prop))
    return np.array(pts, dtype=float).reshape(-1, 3)


def linked_edge(link, prop="Edge"):
    """The edge of a PropertyLinkSub value ``(obj, ["Edge3"])`` (or ``(obj, [])`` for a one-edge object).

    ``prop`` is the name of the link property (``Edge``, ``Source``, ``Probe``): messages start with it."""
    if not link or link[0] is None:
        raise SelectionError(f"{_named(prop)}no edge is linked; link an edge of an object")
    obj, subs = link
    subs = [s for s in (subs if isinstance(subs, (list, tuple)) else [subs]) if s]
    if subs:
        shape = sub_shape(obj, subs[0], prop)
    else:
        shape = sub_shape(obj, "", prop)
        if len(shape.Edges) != 1:
            raise SelectionError(f"{_named(prop)}{obj.Label} has {len(shape.Edges)} edges; link one of them")
        shape = shape.Edges[0]
    if shape.ShapeType != "Edge":
        raise SelectionError(f"{_named(prop)}{obj.Label}.{subs[0] if subs else ''} is "
                             f"{_a(shape.ShapeType)}, not an edge")
    return shape


def linked_edges(links, prop="Source"):
    """``[(label, Part.Edge)]`` of a PropertyLinkSubList value: the named edges, or every edge of an object."""
    out = []
    for obj, subs in links or []:
        if obj is None:
            raise SelectionError(f"{_named(prop)}a linked object is missing (was it deleted?)")
        subs = [s for s in (subs if isinstance(subs, (list, tuple)) else [subs]) if s]
        if subs:
            for s in subs:
                sh = sub_shape(obj, s, prop)
                if sh.ShapeType != "Edge":
                    raise SelectionError(f"{_named(prop)}{obj.Label}.{s} is {_a(sh.ShapeType)}, not an edge")
                out.append((f"{obj.Label}.{s}", sh))
        else:
            for i, e in enumerate(sub_shape(obj, "", prop).Edges):
                out.append((f"{obj.Label}.Edge{i + 1}", e))
    return out


def points_of_vectors(vectors):
    return np.array([[v.x, v.y, v.z] for v in vectors], dtype=float).reshape(-1, 3)


def _kernel_curve(edge, at):
    """The kernel curve of a Bézier or B-spline ``edge`` in global coordinates (checked against the placed edge
    at the parameter ``at``), or ``None`` for other curves and for curves whose location is not carried by
    their geometry."""
    _, Part = import_freecad()
    curve = edge.Curve
    if not isinstance(curve, (Part.BezierCurve, Part.BSplineCurve)):
        return None
    core = from_part(curve)
    if isinstance(curve, Part.BezierCurve):
        lo, hi = curve.FirstParameter, curve.LastParameter
        core = core.reparametrize(lo, hi) if (lo, hi) != (0.0, 1.0) else core
    placed = edge.valueAt(at)
    here = core.evaluate(at)
    if np.linalg.norm(here - [placed.x, placed.y, placed.z]) <= 1e-9 * max(1.0, np.abs(here).max()):
        return core
    return None


def edge_derivatives(edge, params):
    """``(P, P', P'')`` at ``params`` of ``edge``, each ``(len(params), 3)``, in global coordinates.

    Bézier and B-spline edges are evaluated by the kernel (their geometry through :func:`from_part`, checked
    against the placed edge at one parameter); other curves (lines, circles, ...) by OCC's own derivatives.
    """
    params = np.asarray(params, dtype=float)
    core = _kernel_curve(edge, float(params[len(params) // 2]))
    if core is not None:
        d = core.derivatives(params, 2)
        return d[0], d[1], d[2]
    p = points_of_vectors([edge.valueAt(u) for u in params])
    d1 = points_of_vectors([edge.derivative1At(u) for u in params])
    d2 = points_of_vectors([edge.derivative2At(u) for u in params])
    return p, d1, d2


def finite_max(kappa):
    """The largest finite curvature (0 when there is none): infinite ones are cusps, drawn as zero teeth."""
    k = np.abs(np.asarray(kappa, dtype=float))
    k = k[np.isfinite(k)]
    return float(k.max()) if k.size else 0.0


def comb(edge, teeth, scale):
    """Curvature comb of ``edge`` (§2.11): ``(base, tips, curvature)`` with tooth ``i`` = ``-scale * kappa_i N_i``.

    ``teeth`` samples evenly spaced in the edge's parameter; ``scale`` in mm per (1/mm) of curvature. Bézier and
    B-spline edges follow the kernel's rule at cusps and zero-length legs (:func:`cagd_wb.core.bezier.frenet`:
    the limit of the curvature where it exists, a zero tooth where it is infinite); other curves (lines, arcs,
    conics) have no zero tangent.
    """
    lo, hi = edge.ParameterRange
    u = np.linspace(lo, hi, int(teeth))
    core = _kernel_curve(edge, float(u[len(u) // 2]))
    if core is not None:
        base, tips, kappa = core.curvature_comb(t=u, length=1.0)
    else:
        p, d1, d2 = edge_derivatives(edge, u)
        if np.any(np.linalg.norm(d1, axis=1) == 0):
            raise GeometryError("the edge has a zero tangent at a comb sample; curvature is undefined there")
        base, tips, kappa = comb_from_derivatives(p, d1, d2, 1.0)
    kmax = finite_max(kappa)
    if kmax > 0:
        # the longest finite tooth has length 1: scale it to scale * kmax.
        tips = base + (tips - base) * (scale * kmax)
    return base, tips, kappa


def auto_comb_scale(edge, fraction=0.25, samples=64):
    """A ``scale`` making the longest tooth ``fraction`` of the edge's length (1.0 for a straight edge)."""
    _, _, kappa = comb(edge, samples, 1.0)
    kmax = finite_max(kappa)
    if kmax <= 1e-12:
        return 1.0
    return fraction * edge.Length / kmax


def comb_shape(base, tips):
    """A compound of the teeth (segments base->tip) and the envelope (polyline through the tips)."""
    _, Part = import_freecad()
    edges = []
    size = max(1.0, float(np.abs(base).max()) if base.size else 1.0)
    for b, t in zip(base, tips):
        if np.linalg.norm(t - b) > 1e-9 * size:
            edges.append(Part.LineSegment(_vector(b), _vector(t)).toShape())
    teeth = Part.Compound(edges)
    envelope = polyline(tips)
    return Part.Compound([teeth] + ([envelope] if envelope is not None else []))


def polyline(points):
    """A wire through ``points`` (consecutive duplicates dropped), or ``None`` with fewer than 2 points."""
    _, Part = import_freecad()
    pts = [np.asarray(p, dtype=float) for p in points]
    keep = [pts[0]] if pts else []
    for p in pts[1:]:
        if np.linalg.norm(p - keep[-1]) > 1e-12 * max(1.0, float(np.abs(p).max())):
            keep.append(p)
    if len(keep) < 2:
        return None
    return Part.makePolygon([_vector(p) for p in keep])


def curve_shape(curve):
    """The ``Part.Edge`` of a core curve (through the bridge)."""
    return to_edge(curve)


def edge_nurbs(edge):
    """The kernel B-spline (3-D, rational where needed) exactly equal to ``edge`` over its parameter range.

    Through the shape's own conversion (``BRepBuilderAPI_NurbsConvert``): on FreeCAD 0.20 the geometry's
    ``Circle.toNurbs(first, last)`` ends at the wrong point (measured: 0.1 to 0.4 mm off on arcs of radius 3).
    The parametrization may differ from the edge's: hits are mapped back by :func:`_edge_parameter`.
    Bézier and B-spline edges are their own curve trimmed to the edge's range (exact, same parameter): on
    FreeCAD 1.0 reading ``Curve`` of their ``toNurbs()`` result raises."""
    _, Part = import_freecad()
    try:
        if isinstance(edge.Curve, (Part.BSplineCurve, Part.BezierCurve)):
            geom = edge.Curve
            lo, hi = edge.ParameterRange
        else:
            converted = edge.toNurbs().Edges[0]
            geom = converted.Curve
            lo, hi = converted.ParameterRange
        if abs(lo - geom.FirstParameter) > 1e-12 or abs(hi - geom.LastParameter) > 1e-12:
            geom = geom.copy()
            geom.segment(lo, hi)
    except Exception as exc:  # OCC refuses some curves (offset curves of offsets, ...)
        raise GeometryError(f"this edge's curve ({type(edge.Curve).__name__}) has no exact NURBS form: {exc}") from exc
    if not hasattr(geom, "getPoles"):
        raise GeometryError(f"this edge's curve ({type(edge.Curve).__name__}) did not convert to a NURBS curve")
    c = from_part(geom)
    if not isinstance(c, BSplineCurve):
        c = BSplineCurve.from_bezier(c)
    return c


# --- plain shapes from point arrays (what features would otherwise build with Part themselves) -------------
def vectors(points):
    """``[FreeCAD.Vector]`` of ``(n, 3)`` points."""
    return [_vector(p) for p in np.asarray(points, dtype=float).reshape(-1, 3)]


def polygon(points):
    """The polyline wire through ``points`` (``(n, 3)``, n >= 2) as given: close it by repeating the first."""
    _, Part = import_freecad()
    return Part.makePolygon(vectors(points))


def polygon_face(points):
    """The planar face bounded by the closed polygon ``points`` (first point repeated at the end)."""
    _, Part = import_freecad()
    return Part.Face(polygon(points))


def vertices(points):
    """``[Part.Vertex]`` at ``points`` (``(n, 3)``)."""
    _, Part = import_freecad()
    return [Part.Vertex(v) for v in vectors(points)]


def compound(shapes):
    """``Part.Compound`` of ``shapes``."""
    _, Part = import_freecad()
    return Part.Compound(list(shapes))


def plane_normal(face):
    """The unit normal ``(3,)`` of a planar face's own plane (a ``Part.Plane``, else ``findPlane()``), or
    ``None`` for a face that is not planar."""
    _, Part = import_freecad()
    surface = face.Surface
    plane = surface if isinstance(surface, Part.Plane) else (face.findPlane() if hasattr(face, "findPlane") else None)
    if plane is None:
        return None
    a = plane.Axis
    return np.array([a.x, a.y, a.z])


def surface_face(surface, poles=None):
    """The face of a core Bézier/B-spline ``surface`` (through :func:`cagd_wb.occ.to_part`); ``poles``
    (``(nu, nv, 3)``), when given, replaces its control points, e.g. by the world positions of a surface
    computed in plane coordinates (the weights stay)."""
    geom = to_part(surface)
    if poles is not None:
        p = np.asarray(poles, dtype=float)
        for i in range(p.shape[0]):
            for j in range(p.shape[1]):
                geom.setPole(i + 1, j + 1, _vector(p[i, j]))  # OCC counts from 1
    return geom.toShape()

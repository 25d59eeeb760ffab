"""Intersection feature (seed ch. 7, issue 7): ``CAGD::Intersect``, the common points of edges.

``Source`` links two edges (of any objects), or one sketch (or any object with several edges): every pair of
the linked edges is intersected. The edges are converted exactly (``toNurbs``: lines, arcs, conics, Bézier and
B-spline curves, rational where needed) to kernel B-splines through :mod:`cagd_wb.occ`, mapped into their
common plane (any plane; the parametrization is unchanged by that affine map) and intersected by
:func:`cagd_wb.core.intersect.intersections` with the chosen ``Method`` (the four of §7.4-§7.7).

The shape is a compound of the intersection points (vertices). Results: both parameters of every hit (in each
edge's own parametrization), the edges it lies on, tangency flags (an intersection of multiplicity >= 2,
reported once where OCC reports two nearby points), coincident ranges, and OCC's ``Geom2d`` ``intersectCC`` on
the same curves as a cross-check (its point count and the largest distance between its points and ours).
Points where two edges merely meet at their ends (the joints of a profile) are left out unless
``EndContacts`` is on. The feature follows its edges (links, never copies); on error the last points stay.
"""
import numpy as np

from cagd_wb.core.intersect import METHODS, intersections
from cagd_wb.core.intersect.pieces import spline_points
from cagd_wb.errors import GeometryError, SelectionError
from cagd_wb.features.base import Prop, ProxyBase, report, sub_links
from cagd_wb.occ.shapes import edge_nurbs

#: Distance between edges' planes (relative to their size) under which they count as coplanar.
PLANE_TOL = 1e-9


def _part():
    from cagd_wb.occ.freecad import import_freecad
    return import_freecad()


def source_edges(links):
    """``[(label, Part.Edge)]`` of a PropertyLinkSubList value: named edges, or every edge of an object."""
    from cagd_wb.occ import shapes
    try:
        out = shapes.linked_edges(links)
    except SelectionError as exc:  # name the property the user has to fix
        raise SelectionError(f"Source: {exc}") from None
    if len(out) < 2:
        raise SelectionError(f"Source: intersection needs at least two edges, Source gives {len(out)}: link two "
                             "edges or a sketch with several edges")
    return out


def common_plane(curves):
    """``(origin (3,), axes (2, 3))`` of the plane holding every control point of ``curves``.

    The XY axes when the plane is z = const (sketches on XY), else the principal axes of the points.
    Raises GeometryError when the curves are not coplanar.
    """
    pts = np.vstack([c.points for c in curves])
    origin = pts.mean(axis=0)
    rel = pts - origin
    size = max(1.0, float(np.abs(pts).max()))
    _, sv, vt = np.linalg.svd(rel, full_matrices=False)
    normal = vt[2] if vt.shape[0] == 3 else np.array([0.0, 0.0, 1.0])
    if abs(normal[2]) > 1 - 1e-12 or sv[1] <= PLANE_TOL * size:
        # z = const (or collinear points: any plane through them serves); prefer the sketch's XY axes.
        if np.abs(rel[:, 2]).max() <= PLANE_TOL * size:
            return origin, np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    off = float(np.abs(rel @ normal).max())
    if off > PLANE_TOL * size:
        raise GeometryError(f"the edges do not lie in one plane (a control point is {off:.3g} mm off their best "
                            "plane); planar intersection needs coplanar edges (ch. 7)")
    return origin, vt[:2]


def to_plane(curve, origin, axes):
    """The 2-D B-spline of ``curve`` in the plane frame (an affine map: parameters and weights unchanged)."""
    return curve.transform(axes, -(axes @ origin))


def _edge_parameter(edge, u, point, size):
    """``u`` when the edge's own parametrization agrees with the NURBS one there, else OCC's projection."""
    FreeCAD, _ = _part()
    v = FreeCAD.Vector(*map(float, point))
    lo, hi = edge.ParameterRange
    if lo - 1e-12 <= u <= hi + 1e-12 and (edge.valueAt(float(u)) - v).Length <= 1e-9 * size:
        return float(u)
    return float(edge.Curve.parameter(v))


def occ_points(c1, c2):
    """OCC's ``Geom2d`` ``intersectCC`` of the two 2-D kernel curves: ``(k, 2)`` points."""
    from cagd_wb.occ import to_part
    pts = to_part(c1).intersectCC(to_part(c2))
    return np.array([[p.x, p.y] for p in pts], dtype=float).reshape(-1, 2)


def _is_end(u, c):
    a, b = c.domain
    return min(abs(u - a), abs(u - b)) <= 1e-9 * max(1.0, b - a)


def intersect_edges(edges, method="clip", end_contacts=False, with_occ=True):
    """Intersections of every pair of ``edges = [(label, Part.Edge)]``.

    Returns a dict of lists: ``points`` (3-D), ``a``/``b`` (edge labels), ``s``/``t`` (edge parameters),
    ``tangent``, ``contact`` (order of contact, 0 for a crossing), ``shared`` (a vertex of both edges: exact, at
    an end of each), ``overlaps`` (text), ``occ_count`` and ``occ_dev`` (mm, crossings only: OCC reports a
    tangency as two nearby points), ``end_contacts_left_out`` (points where edges only meet at their ends,
    left out because ``end_contacts`` is off).
    """
    curves = [edge_nurbs(e) for _, e in edges]
    origin, axes = common_plane(curves)
    flat = [to_plane(c, origin, axes) for c in curves]
    size = max(1.0, max(float(np.abs(c.points).max()) for c in curves))
    res = {"points": [], "a": [], "b": [], "s": [], "t": [], "tangent": [], "contact": [], "shared": [],
           "overlaps": [], "occ_count": 0, "occ_dev": 0.0, "end_contacts_left_out": 0}
    for i in range(len(edges)):
        for j in range(i + 1, len(edges)):
            hits = intersections(flat[i], flat[j], method=method)
            (na, ea), (nb, eb) = edges[i], edges[j]
            mine = []
            # 3-D points of all hits at once (de Boor at the hits: no Bézier extraction of a long edge).
            p3s = spline_points(curves[i], hits.params[:, 0]) if len(hits) else np.zeros((0, 3))
            for (s, t), tan, k, ex, p3, p2 in zip(hits.params, hits.tangent, hits.contact, hits.exact, p3s,
                                                  hits.points):
                at_ends = _is_end(s, flat[i]) and _is_end(t, flat[j])
                if not end_contacts and at_ends:
                    res["end_contacts_left_out"] += 1
                    continue
                res["contact"].append(int(k))
                res["shared"].append(bool(ex and at_ends))
                p3 = p3[:3]
                res["points"].append(p3)
                res["a"].append(na)
                res["b"].append(nb)
                res["s"].append(_edge_parameter(ea, s, p3, size))
                res["t"].append(_edge_parameter(eb, t, p3, size))
                res["tangent"].append(bool(tan))
                mine.append((p2, bool(tan), at_ends))
            for (s0, s1), (t0, t1) in hits.overlaps:
                res["overlaps"].append(f"{na} [{s0:.9g}, {s1:.9g}] = {nb} [{t0:.9g}, {t1:.9g}]")
            if with_occ:
                ref = occ_points(flat[i], flat[j])
                res["occ_count"] += ref.shape[0]
                res["occ_dev"] = max(res["occ_dev"], _occ_deviation(ref, mine, size))
    return res


def _occ_deviation(ref, mine, size):
    """Largest distance from OCC's points to our nearest crossing and back (tangencies and OCC's points near
    them left out: OCC places two points around a tangency)."""
    crossings = np.array([p for p, tan, _ in mine if not tan]).reshape(-1, 2)
    tangents = np.array([p for p, tan, _ in mine if tan]).reshape(-1, 2)
    ends = np.array([p for p, _, end in mine if end]).reshape(-1, 2)
    dev = 0.0
    for q in ref:
        if tangents.size and np.hypot(*(tangents - q).T).min() <= 1e-3 * size:
            continue
        if crossings.size == 0:
            if ends.size and np.hypot(*(ends - q).T).min() <= 1e-9 * size:
                continue
            return np.inf
        dev = max(dev, float(np.hypot(*(crossings - q).T).min()))
    for p, tan, end in mine:
        if tan:
            continue
        if ref.size == 0:
            return np.inf
        dev = max(dev, float(np.hypot(*(ref - p).T).min()))
    return dev


def summary(res):
    """One line for the panel and the Report view: counts of points, tangencies, shared vertices, overlaps."""
    n = len(res["points"])
    text = f"{n} intersection{'s' if n != 1 else ''}"
    extra = []
    if sum(res["tangent"]):
        extra.append(f"{int(sum(res['tangent']))} tangent")
    if sum(res["shared"]):
        extra.append(f"{int(sum(res['shared']))} at shared vertices")
    if res["overlaps"]:
        extra.append(f"{len(res['overlaps'])} coincident range{'s' if len(res['overlaps']) != 1 else ''}")
    if res.get("end_contacts_left_out"):
        extra.append(f"{res['end_contacts_left_out']} end contacts left out (EndContacts is off)")
    return text + (f" ({', '.join(extra)})" if extra else "")


class IntersectProxy(ProxyBase):
    TYPE = "CAGD::Intersect"
    SCHEMA_VERSION = 2
    ICON = "CAGD_Intersect"
    VIEW_PROVIDER = "cagd_wb.gui.viewproviders.intersect:ViewProviderIntersect"
    PROPERTIES = [
        Prop("App::PropertyLinkSubListGlobal", "Source", "Intersection",
             "two edges, or a sketch (every pair of its edges is intersected); the edges must be coplanar"),
        Prop("App::PropertyEnumeration", "Method", "Intersection",
             "Bézier clipping (§7.7), subdivision (§7.5), interval subdivision (§7.6) or implicitization "
             "(§7.4, degree <= 5)", "clip", choices=METHODS),
        Prop("App::PropertyBool", "EndContacts", "Intersection",
             "also report points where two edges only meet at their ends (the joints of a profile)", False),
        Prop("App::PropertyVectorList", "Points", "Result", "the intersection points", [], 1),
        Prop("App::PropertyStringList", "EdgeA", "Result", "first edge of each point", [], 1),
        Prop("App::PropertyStringList", "EdgeB", "Result", "second edge of each point", [], 1),
        Prop("App::PropertyFloatList", "ParameterA", "Result", "parameter of each point on its first edge", [], 1),
        Prop("App::PropertyFloatList", "ParameterB", "Result", "parameter of each point on its second edge", [],
             1),
        Prop("App::PropertyBoolList", "Tangent", "Result",
             "True where the edges touch (parallel tangents, multiplicity >= 2; reported once)", [], 1),
        Prop("App::PropertyIntegerList", "Contact", "Result",
             "order of contact of each point: 0 a crossing, k >= 1 a tangency with k matching derivatives "
             "(known to about eps^(1/(k+1)))", [], 1),
        Prop("App::PropertyBoolList", "SharedVertex", "Result",
             "True where the point is a vertex of both edges (exact, bit-equal ends)", [], 1),
        Prop("App::PropertyInteger", "Count", "Result", "number of intersection points", 0, 1),
        Prop("App::PropertyString", "Status", "Result", "a one-line summary ('0 intersections', ...)", "", 1),
        Prop("App::PropertyInteger", "Tangencies", "Result", "number of tangent intersection points", 0, 1),
        Prop("App::PropertyStringList", "Overlaps", "Result", "parameter ranges where two edges coincide", [], 1),
        Prop("App::PropertyInteger", "CountOCC", "Result",
             "points found by OCC's Geom2d intersectCC on the same curves (a tangency counts twice there)", 0, 1),
        Prop("App::PropertyFloat", "DeviationOCC", "Result",
             "largest distance (mm) between OCC's intersectCC points and ours, crossings only", 0.0, 1),
    ]

    def migrate_2(self, obj):
        """Schema 2 adds the results Contact, SharedVertex and Status (issue 15): filled by the next recompute."""
        obj.touch()

    def build(self, obj):
        FreeCAD, Part = _part()
        res = intersect_edges(source_edges(obj.Source), str(obj.Method), bool(obj.EndContacts))
        vecs = [FreeCAD.Vector(*map(float, p)) for p in res["points"]]
        status = summary(res)
        values = {"Points": vecs, "EdgeA": res["a"], "EdgeB": res["b"], "ParameterA": res["s"],
                  "ParameterB": res["t"], "Tangent": res["tangent"], "Contact": res["contact"],
                  "SharedVertex": res["shared"], "Count": len(vecs), "Status": status,
                  "Tangencies": int(sum(res["tangent"])), "Overlaps": res["overlaps"],
                  "CountOCC": int(res["occ_count"]), "DeviationOCC": float(res["occ_dev"])}
        for name, value in values.items():
            self._set(obj, name, value)
        if not vecs:
            report("message", f"{obj.Label}: {status}")
        return Part.Compound([Part.Vertex(v) for v in vecs])

    @staticmethod
    def _set(obj, name, value):
        current = getattr(obj, name)
        if isinstance(current, tuple):
            current = list(current)
        if current != value:
            setattr(obj, name, value)


def make_intersect(doc, source, method="clip", end_contacts=False, name="Intersect"):
    """Intersection points of ``source = [(obj, ["Edge1"]), (obj2, ["Edge3"])]`` or ``[(sketch, [])]``."""
    obj = IntersectProxy.create(doc, name, label="Intersection")
    obj.Source = sub_links(source)
    obj.Method = str(method)
    obj.EndContacts = bool(end_contacts)
    return obj


# The sketch of the GUI tests' prepare_test hook (gui/cmd_intersect.py), re-exported until that hook imports it from
# its new home, cagd_wb.samples.intersect (the GUI branch of issue 12 rewrites that module); nothing here calls it.
from cagd_wb.samples.intersect import crossing_sketch  # noqa: E402, F401

"""The Part side of the curve toolkit (issue 17): points to fit, fits beside OCC's, FFD of shapes, region moments.

Features of :mod:`cagd_wb.features.fit`, :mod:`cagd_wb.features.ffd` and :mod:`cagd_wb.features.areas` call
these functions and never touch Part or the kernel themselves:

- :func:`source_points`: the points of linked vertices, a sketch's points (its ``Part.Point`` geometries) or a
  Points-workbench cloud, in global coordinates and in link order.
- :func:`fit_points`: interpolation, certified approximation or fairing (:mod:`cagd_wb.core.fit`) with the
  proven bound, the feet ``C(t_k)`` for the deviation whiskers, and OCC's pole count and measured largest
  distance for the same task (``Part.BSplineCurve().interpolate`` / ``approximate`` at the same tolerance).
- :func:`comb_segments`: curvature comb teeth (§2.11) of a kernel curve, for "before/after" of fairing.
- :func:`lattice_box`, :func:`deform_shape`: an FFD lattice (ch. 14) around a shape's NURBS control points, and
  the shape deformed exactly (:meth:`cagd_wb.core.ffd.Lattice.deform_surface` / ``deform_curve``): B-spline and
  Bézier faces and edges as they are, anything else through ``toNurbs()``.
- :func:`region_report`: area, centroid and central second moments of a planar face or closed sketch
  (:func:`cagd_wb.core.areas.region_properties`, proven) beside OCC's ``Area``, ``CenterOfMass`` and
  ``MatrixOfInertia``.
"""
import numpy as np

from cagd_wb.core import areas as core_areas
from cagd_wb.core import fit as core_fit
from cagd_wb.core.bezier import comb_from_derivatives
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.ffd import Lattice
from cagd_wb.errors import CagdError, GeometryError, SelectionError
from cagd_wb.occ import from_part, to_part
from cagd_wb.occ.freecad import import_freecad
from cagd_wb.occ.shapes import edge_nurbs, sub_shape, vertex_point

#: OCC's names of the parametrizations (``ParamType`` of ``approximate``).
OCC_PARAM = {"uniform": "Uniform", "chord": "ChordLength", "centripetal": "Centripetal"}


def _v(p):
    FreeCAD, _ = import_freecad()
    return FreeCAD.Vector(float(p[0]), float(p[1]), float(p[2]))


def _arr(vectors):
    return np.array([[v.x, v.y, v.z] for v in vectors], dtype=float).reshape(-1, 3)


# --- points --------------------------------------------------------------------------------------
def sketch_points(sketch):
    """``(n, 3)`` global positions of a sketch's point geometries (construction points too), in order."""
    _, Part = import_freecad()
    place = sketch.getGlobalPlacement() if hasattr(sketch, "getGlobalPlacement") else sketch.Placement
    pts = [place.multVec(_v((g.X, g.Y, g.Z))) for g in sketch.Geometry if isinstance(g, Part.Point)]
    return _arr(pts)


def cloud_points(obj):
    """``(n, 3)`` global positions of a Points-workbench cloud (``Points::Feature``)."""
    place = obj.getGlobalPlacement() if hasattr(obj, "getGlobalPlacement") else obj.Placement
    return _arr([place.multVec(v) for v in obj.Points.Points])


def is_cloud(obj):
    return getattr(obj, "TypeId", "").startswith("Points::")


def is_sketch(obj):
    return getattr(obj, "TypeId", "") == "Sketcher::SketchObject"


def object_points(obj):
    """The points a whole object stands for: a cloud's points, a sketch's points, or a shape's vertices."""
    if obj is None:
        raise SelectionError("a linked object is missing (was it deleted?)")
    if is_cloud(obj):
        return cloud_points(obj)
    if is_sketch(obj):
        pts = sketch_points(obj)
        if not len(pts):
            raise SelectionError(f"{obj.Label} has no points; add points to the sketch or select vertices")
        return pts
    shape = sub_shape(obj, "")
    return _arr([v.Point for v in shape.Vertexes])


def source_points(links, prop="Sources"):
    """``(n, 3)`` points of a PropertyLinkSubList value ``[(obj, [subs]), ...]``, in link order.

    A link with sub-elements gives those vertices; a link without gives the object's points
    (:func:`object_points`). Messages name the property ``prop``.
    """
    out = []
    for obj, subs in links or []:
        subs = [s for s in (subs if isinstance(subs, (list, tuple)) else [subs]) if s]
        if not subs:
            out.append(object_points(obj))
        for s in subs:
            out.append(vertex_point(obj, s, prop)[None])
    if not out:
        raise SelectionError(f"{prop}: no points are linked; link vertices, a sketch with points or a point cloud")
    return np.vstack(out)


# --- fitting -------------------------------------------------------------------------------------
class FitResult:
    """What a fit feature shows: the curve, its proven bound, the feet, and OCC's figures for the same task."""

    def __init__(self, curve, bound, points, feet_params, occ_poles, occ_distance, before=None):
        self.curve, self.bound, self.points = curve, float(bound), points
        self.params = feet_params
        self.feet = curve.evaluate(feet_params)
        self.deviation = np.linalg.norm(self.feet - points, axis=1)
        self.occ_poles, self.occ_distance = occ_poles, occ_distance
        self.before = before  # the unfaired curve (fairing only)

    poles = property(lambda self: int(self.curve.points.shape[0]))


def _continuity(degree):
    return "C2" if degree >= 3 else ("C1" if degree == 2 else "C0")


def occ_curve(kind, points, degree, parametrization, tol):
    """OCC's curve for the same task, or ``None`` when OCC refuses: ``interpolate`` for interpolation (its
    own cubic), ``approximate(DegMin=DegMax=degree, Tolerance=tol, Continuity=C2)`` otherwise."""
    FreeCAD, Part = import_freecad()
    vecs = [_v(p) for p in points]
    c = Part.BSplineCurve()
    try:
        if kind == "interpolate":
            c.interpolate(Points=vecs, Parameters=[float(u) for u in core_fit.parameters(points, parametrization)])
        else:
            c.approximate(Points=vecs, DegMin=int(degree), DegMax=int(degree), Tolerance=float(tol),
                          Continuity=_continuity(degree), ParamType=OCC_PARAM[parametrization])
    except Exception:  # OCC raises Part.OCCError (not importable by name everywhere) when it gives up
        return None
    return c


def occ_distance(curve, points):
    """Largest distance from ``points`` to OCC's curve, measured by OCC's own projection (no proof)."""
    worst = 0.0
    for p in points:
        v = _v(p)
        u = curve.parameter(v)
        worst = max(worst, (curve.value(u) - v).Length)
    return worst


def _renamed(exc, names):
    """The same CagdError with the core argument name replaced by the feature's property name."""
    text = str(exc)
    for core, prop in names.items():
        if text.startswith(core):
            text = prop + text[len(core):]
            break
    return type(exc)(text)


CORE_TO_PROPERTY = {"points": "Sources", "tol": "Tolerance", "degree": "Degree", "weight": "Weight",
                    "parametrization": "Parametrization", "max_poles": "Sources"}


def fit_points(kind, points, degree=3, parametrization="chord", tol=None, weight=0.0):
    """The fit of ``kind`` ("interpolate", "approximate", "fair") with OCC's figures: a :class:`FitResult`.

    Errors are the kernel's, with its argument names replaced by the features' property names
    (``Tolerance``, ``Degree``, ``Sources`` ...).
    """
    q = np.asarray(points, dtype=float)
    try:
        before = None
        if kind == "interpolate":
            curve = core_fit.interpolate(q, degree, parametrization)
            t = core_fit.parameters(q, parametrization)
            bound = float(core_fit.distance_bound(curve, q, t).max())
        elif kind == "approximate":
            curve, bound, t = core_fit.approximate(q, tol, degree, parametrization, feet=True)
        elif kind == "fair":
            curve, bound = core_fit.fair(q, weight, degree, parametrization, tol=tol)
            u = core_fit.parameters(q, parametrization)
            if tol is None:
                t = u
                before = core_fit.interpolate(q, degree, parametrization)
            else:
                t, _ = core_fit.project(curve, q, u)
                bound = float(core_fit.distance_bound(curve, q, t).max())
                before = BSplineCurve(curve.degree, curve.knots,
                                      core_fit.least_squares(q, u, curve.knots, curve.degree))
        else:
            raise GeometryError(f"kind: one of interpolate, approximate, fair, got {kind!r}")
    except CagdError as exc:
        raise _renamed(exc, CORE_TO_PROPERTY) from exc
    occ = occ_curve(kind, q, degree, parametrization, tol if tol is not None else bound)
    if occ is None:
        occ_poles, occ_dist = -1, -1.0
    else:
        occ_poles, occ_dist = int(occ.NbPoles), occ_distance(occ, q)
    return FitResult(curve, bound, q, t, occ_poles, occ_dist, before)


def curve_edge(curve):
    """The ``Part.Edge`` of a kernel curve."""
    return to_part(curve, three_d=True).toShape()


def length_ratio(edge, points):
    """The edge's length over the length of the polyline through the points (about 1 for a good fit; far
    above 1 when the curve oscillates between the points, which no point-distance bound can see)."""
    q = np.asarray(points, dtype=float)
    poly = float(np.linalg.norm(np.diff(q, axis=0), axis=1).sum())
    return float(edge.Length) / poly if poly > 0 else 1.0


def comb_segments(curve, teeth=80, scale=None):
    """``(base, tips, scale)`` of the curvature comb of a kernel curve (§2.11), tooth = ``-scale kappa N``.

    ``scale=None`` makes the longest tooth a fifth of the curve's chord extent.
    """
    a, b = curve.domain if isinstance(curve, BSplineCurve) else curve.interval
    t = np.linspace(a, b, int(teeth))
    d = curve.derivatives(t, 2)
    base, tips, kappa = comb_from_derivatives(d[0], d[1], d[2], 1.0)
    kmax = float(np.nanmax(kappa)) if kappa.size else 0.0
    if scale is None:
        size = float(np.ptp(d[0], axis=0).max()) or 1.0
        scale = 0.2 * size / kmax if kmax > 0 else 1.0
    if kmax > 0:
        tips = base + (tips - base) * (scale * kmax)
    return base, tips, float(scale)


def vectors(points):
    """FreeCAD vectors of ``(n, 3)`` points."""
    return [_v(p) for p in np.asarray(points, dtype=float).reshape(-1, 3)]


def interleave(a, b):
    """``[a0, b0, a1, b1, ...]`` as FreeCAD vectors (segment lists for view providers)."""
    pairs = np.stack([np.asarray(a, float), np.asarray(b, float)], axis=1).reshape(-1, 3)
    return vectors(pairs)


# --- free-form deformation -----------------------------------------------------------------------
def _face_surface(face):
    """``(kernel surface, (u0, u1, v0, v1), exact)`` of a face: its own B-spline/Bézier surface, or toNurbs."""
    _, Part = import_freecad()
    surf = face.Surface
    exact = isinstance(surf, (Part.BSplineSurface, Part.BezierSurface))
    if not exact:
        face = face.toNurbs().Faces[0]
        surf = face.Surface
    return face, surf, exact


def nurbs_control_points(shape):
    """Every control point of the shape's faces and free edges in NURBS form (what the lattice must hold)."""
    pts = []
    for face in shape.Faces:
        face, surf, _ = _face_surface(face)
        seg = surf.copy()
        u0, u1, v0, v1 = face.ParameterRange
        _segment_surface(seg, u0, u1, v0, v1)
        pts.append(np.array([[p.x, p.y, p.z] for row in seg.getPoles() for p in row]))
    for edge in _free_edges(shape):
        pts.append(open_nurbs(edge).points)
    if not pts:
        raise GeometryError("Source: the shape has neither faces nor edges to deform")
    return np.vstack(pts)


def _segment_surface(surf, u0, u1, v0, v1):
    """Restrict ``surf`` (a copy) to the face's parameter box, as a non-periodic patch."""
    if surf.isUPeriodic():
        surf.setUNotPeriodic()
    if surf.isVPeriodic():
        surf.setVNotPeriodic()
    b = surf.bounds()
    if max(abs(u0 - b[0]), abs(u1 - b[1]), abs(v0 - b[2]), abs(v1 - b[3])) > 1e-12:
        surf.segment(u0, u1, v0, v1)


def _free_edges(shape):
    """Edges that belong to no face of the shape."""
    if not shape.Faces:
        return list(shape.Edges)
    face_edges = {e.hashCode() for f in shape.Faces for e in f.Edges}
    return [e for e in shape.Edges if e.hashCode() not in face_edges]


def lattice_box(shape, margin=0.05):
    """``(origin, size)`` of an axis-aligned box around the shape's NURBS control points, grown by ``margin``
    of its diagonal on every side (a flat shape still gets a box of positive thickness)."""
    pts = nurbs_control_points(shape)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    grow = margin * max(float(np.linalg.norm(hi - lo)), 1e-6)
    return lo - grow, (hi - lo) + 2 * grow


def make_lattice(origin, size, degrees, points=None):
    """The :class:`Lattice` on the box ``origin + [0, size]`` with ``degrees``; ``points`` flat, (l, m, n) order."""
    degs = tuple(int(d) for d in degrees)
    lat = Lattice(np.asarray(origin, float), np.diag(np.asarray(size, float)), degs)
    if points is None:
        return lat
    pts = np.asarray(points, dtype=float)
    want = int(np.prod([d + 1 for d in degs]))
    if pts.shape != (want, 3):
        raise GeometryError(f"LatticePoints: degrees {degs} need {want} points, got {len(pts)}")
    return lat.with_points(pts.reshape(tuple(d + 1 for d in degs) + (3,)))


def lattice_points(lattice):
    """The lattice's control points, flat in (i, j, k) order, as FreeCAD vectors."""
    return vectors(lattice.points.reshape(-1, 3))


def deform_face(face, lattice):
    """The face deformed exactly; its surface through ``toNurbs()`` when not a B-spline/Bézier one.

    The composed surface keeps the parametrization (``F(S(u, v))``), so the face's boundary curves on the
    surface (pcurves) bound the deformed face too: an untrimmed face is the deformed patch, a trimmed one
    is rebuilt from its pcurves on the deformed surface."""
    _, Part = import_freecad()
    nface, surf, _ = _face_surface(face)
    u0, u1, v0, v1 = nface.ParameterRange
    seg = surf.copy()
    _segment_surface(seg, u0, u1, v0, v1)
    deformed = to_part(lattice.deform_surface(from_part(seg)))
    if _untrimmed(nface, surf):
        return deformed.toShape()
    wires = []
    for wire in [nface.OuterWire] + [w for w in nface.Wires if not w.isSame(nface.OuterWire)]:
        edges = []
        for e in wire.OrderedEdges:
            c2d, a, b = nface.curveOnSurface(e)[:3]
            edges.append(c2d.toShape(deformed, a, b))
        wires.append(Part.Wire(edges))
    new = Part.Face(deformed, wires[0] if len(wires) == 1 else wires)
    new.fix(1e-7, 1e-7, 1e-7)
    return new


def _untrimmed(face, surf):
    """True when the face is its surface's whole patch over its parameter box (same area, one wire)."""
    u0, u1, v0, v1 = face.ParameterRange
    whole = surf.toShape(u0, u1, v0, v1).Area
    return len(face.Wires) == 1 and abs(face.Area - whole) <= 1e-9 * max(whole, 1e-300)


def deform_edge(edge, lattice):
    """The edge deformed exactly (its NURBS form, :func:`open_nurbs`)."""
    return curve_edge(lattice.deform_curve(open_nurbs(edge)))


def open_nurbs(edge):
    """The edge as a clamped (non-periodic) kernel B-spline over its range (a full circle is periodic in OCC).

    :func:`cagd_wb.occ.shapes.edge_nurbs` for every edge whose NURBS form is not periodic; a periodic one is
    opened at its range's start in OCC (``setNotPeriodic``, exact) and read through :func:`from_part`."""
    c = edge_nurbs(edge)
    if not c.periodic:
        return c
    _, Part = import_freecad()
    if isinstance(edge.Curve, (Part.BSplineCurve, Part.BezierCurve)):
        geom, (a, b) = edge.Curve.copy(), edge.ParameterRange
    else:
        conv = edge.toNurbs().Edges[0]
        geom, (a, b) = conv.Curve.copy(), conv.ParameterRange
    geom.setNotPeriodic()
    if abs(geom.FirstParameter - a) > 1e-12 or abs(geom.LastParameter - b) > 1e-12:
        geom.segment(a, b)
    return from_part(geom)


def deform_shape(shape, lattice):
    """The shape deformed by the lattice: ``(Part.Shape, faces, edges)``.

    Faces become a shell (sewn; a solid when it closes), free edges follow as edges; everything in one compound
    when both are present. Raises DomainError (from the kernel) when a control point lies outside the lattice.
    """
    _, Part = import_freecad()
    faces = [deform_face(f, lattice) for f in shape.Faces]
    edges = [deform_edge(e, lattice) for e in _free_edges(shape)]
    parts = []
    if faces:
        shell = Part.Shell(faces) if len(faces) > 1 else faces[0]
        if len(faces) > 1:
            sewn = shell.copy()
            sewn.sewShape()
            try:
                shells = sewn.Shells
                if len(shells) == 1 and shells[0].isClosed():
                    sewn = Part.Solid(shells[0])
            except Exception:  # sewing left pieces: keep the sewn compound
                pass
            shell = sewn
        parts.append(shell)
    if edges:
        parts.append(Part.Wire(edges) if _chain(edges) else Part.Compound(edges))
    if not parts:
        raise GeometryError("Source: the shape has neither faces nor edges to deform")
    return (parts[0] if len(parts) == 1 else Part.Compound(parts)), len(faces), len(edges)


def _chain(edges):
    _, Part = import_freecad()
    try:
        Part.Wire(edges)
        return True
    except Exception:
        return False


# --- areas and moments ---------------------------------------------------------------------------
def region_face(obj, sub=""):
    """The planar face of a selection: a face, or the face a closed sketch/wire bounds (holes as holes)."""
    _, Part = import_freecad()
    shape = sub_shape(obj, sub)
    if shape.ShapeType == "Face":
        return shape
    if shape.Faces:
        if len(shape.Faces) != 1:
            raise SelectionError(f"{obj.Label} has {len(shape.Faces)} faces; select one of them")
        return shape.Faces[0]
    wires = shape.Wires
    if not wires or not all(w.isClosed() for w in wires):
        raise GeometryError(f"Source: {obj.Label}{'.' + sub if sub else ''} is not closed; a region needs "
                            "a face or a closed sketch")
    try:
        face = Part.makeFace(shape, "Part::FaceMakerBullseye")
    except Exception as exc:
        raise GeometryError(f"Source: {obj.Label} does not bound a planar region: {exc}") from exc
    if len(face.Faces) != 1:
        raise GeometryError(f"Source: {obj.Label} bounds {len(face.Faces)} separate regions; select one face")
    return face.Faces[0]


def plane_frame(face):
    """``(origin, R)`` with R's columns the plane's x, y and normal directions (raises when not planar)."""
    try:
        plane = face.findPlane()
    except Exception:
        plane = None
    if plane is None:
        raise GeometryError("Source: the face is not planar; areas and moments are for plane regions")
    pos = plane.Position
    n = plane.Axis
    x = plane.XAxis if hasattr(plane, "XAxis") else None
    n = np.array([n.x, n.y, n.z])
    n = n / np.linalg.norm(n)
    if x is None:
        x = np.cross([0, 0, 1], n) if abs(n[2]) < 0.9 else np.array([1.0, 0, 0])
    else:
        x = np.array([x.x, x.y, x.z])
    x = x - (x @ n) * n
    x = x / np.linalg.norm(x)
    y = np.cross(n, x)
    return np.array([pos.x, pos.y, pos.z]), np.column_stack([x, y, n])


def _loop_curves(wire, origin, frame):
    """The wire's edges as 2-D kernel curves in the plane frame, oriented head to tail."""
    curves = []
    for e in wire.OrderedEdges:
        c = open_nurbs(e)
        local = (c.points - origin) @ frame
        c2 = BSplineCurve(c.degree, c.knots, local[:, :2], c.weights)
        curves.append(c2)
    # Orient each edge so that it starts where the previous one ends (edge_nurbs follows the curve's own
    # direction, which a wire may use reversed).
    out = []
    for i, c in enumerate(curves):
        if i == 0 and len(curves) > 1:
            nxt = curves[1]
            a, b = _ends(c)
            if min(np.linalg.norm(a - x) for x in _ends(nxt)) < min(np.linalg.norm(b - x) for x in _ends(nxt)):
                c = _reverse(c)
        elif i:
            if np.linalg.norm(_ends(c)[1] - _ends(out[-1])[1]) < np.linalg.norm(_ends(c)[0] - _ends(out[-1])[1]):
                c = _reverse(c)
        out.append(c)
    return out


def _ends(c):
    a, b = c.domain
    e = c.evaluate(np.array([a, b]))
    return e[0], e[1]


def _reverse(c):
    """The same curve traversed backwards (knots mirrored on the same domain)."""
    a, b = c.domain
    k = (a + b) - np.asarray(c.knots)[::-1]
    w = None if c.weights is None else np.asarray(c.weights)[::-1]
    return BSplineCurve(c.degree, k, np.asarray(c.points)[::-1], w)


class RegionReport:
    """Proven figures of a plane region beside OCC's (all in global coordinates except the moments, which are
    the central second moments ``int x'^2, int x'y', int y'^2 dA`` in the face's plane frame x', y')."""

    def __init__(self, props, origin, frame, face, tol):
        c, cb = props.centroid
        (xx, xy, yy), mb = props.central_moments()
        self.area, self.area_bound = props.area, props.bounds["area"]
        self.centroid = origin + frame[:, :2] @ c
        self.centroid_bound = float(np.linalg.norm(cb))
        self.moments, self.moment_bounds = np.array([xx, xy, yy]), mb
        self.pieces = props.pieces
        self.tol = tol
        self.frame, self.origin = frame, origin
        self.occ_area = float(face.Area)
        com = face.CenterOfMass
        self.occ_centroid = np.array([com.x, com.y, com.z])
        m = face.MatrixOfInertia
        mat = np.array([[m.A11, m.A12, m.A13], [m.A21, m.A22, m.A23], [m.A31, m.A32, m.A33]])
        local = frame.T @ mat @ frame
        # For a lamina in its plane: A11 = int y'^2, A22 = int x'^2, A12 = -int x'y'.
        self.occ_moments = np.array([local[1, 1], -local[0, 1], local[0, 0]])

    @property
    def differences(self):
        """``(area, centroid distance, largest moment)`` of ours minus OCC's."""
        return (self.area - self.occ_area, float(np.linalg.norm(self.centroid - self.occ_centroid)),
                float(np.abs(self.moments - self.occ_moments).max()))

    def text(self):
        d = self.differences
        c, oc = self.centroid, self.occ_centroid
        return (f"area {self.area:.12g} ± {self.area_bound:.2g} (OCC {self.occ_area:.12g}, difference {d[0]:.3g})\n"
                f"centroid ({c[0]:.10g}, {c[1]:.10g}, {c[2]:.10g}) ± {self.centroid_bound:.2g} "
                f"(OCC ({oc[0]:.10g}, {oc[1]:.10g}, {oc[2]:.10g}), distance {d[1]:.3g})\n"
                f"central moments Ixx {self.moments[0]:.10g}, Ixy {self.moments[1]:.10g}, Iyy {self.moments[2]:.10g}"
                f" ± {self.moment_bounds.max():.2g} (OCC largest difference {d[2]:.3g})")


def region_report(face, tol=1e-9):
    """Proven area, centroid and central moments of a planar face (holes included) beside OCC's."""
    origin, frame = plane_frame(face)
    outer = face.OuterWire
    holes = [w for w in face.Wires if not w.isSame(outer)]
    try:
        loop = _loop_curves(outer, origin, frame)
        inner = [_loop_curves(w, origin, frame) for w in holes]
        props = core_areas.region_properties(loop, tol, holes=inner)
    except CagdError as exc:
        raise _renamed(exc, {"tol": "Tolerance", "edges": "Source", "holes": "Source (hole)"}) from exc
    return RegionReport(props, origin, frame, face, tol)


def centroid_marker(report, size):
    """A compound marking the centroid: a vertex and a small cross in the plane (``size`` its half-length)."""
    _, Part = import_freecad()
    c = report.centroid
    ex, ey = report.frame[:, 0] * size, report.frame[:, 1] * size
    lines = [Part.LineSegment(_v(c - ex), _v(c + ex)).toShape(), Part.LineSegment(_v(c - ey), _v(c + ey)).toShape()]
    return Part.Compound([Part.Vertex(_v(c))] + lines)


__all__ = ["source_points", "fit_points", "FitResult", "comb_segments", "lattice_box", "make_lattice",
           "deform_shape", "region_face", "region_report", "RegionReport"]

"""Curve features: a Bézier curve and a B-spline curve from control points, and a curvature comb on an edge.

- ``CAGD::BezierCurve`` (seed ch. 2): control points either follow linked vertices (``Vertices``, in order)
  or are stored (``Points``); optional ``Weights`` make it rational (§2.9).
- ``CAGD::BSplineCurve`` (ch. 6): the same control points, a ``Degree`` and a full knot vector
  ``Knots`` (empty: clamped uniform, §6.6).
- ``CAGD::CurvatureComb`` (§2.11): teeth ``-Scale * kappa N`` at ``Density`` parameters along any edge
  (Part, Sketcher, ours) and the envelope through their tips; it recomputes when the edge changes.
  ``Density`` is at most :data:`MAX_TEETH` and the comb's memory (:data:`BYTES_PER_TOOTH` a tooth) is
  checked against :data:`cagd_wb.core.validate.MAX_BYTES` before anything is allocated.

Every message names the property to fix (``Vertices``, ``Points``, ``Weights``, ``Degree``, ``Knots``,
``Edge``, ``Scale``, ``Density``).

Geometry comes from :mod:`cagd_wb.core` and reaches Part through :mod:`cagd_wb.occ` only. Use the ``make_*``
functions (they are what the GUI commands echo, so they replay as macros).
"""
import numpy as np

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve, clamped_knots
from cagd_wb.core.validate import MAX_BYTES, MAX_DEGREE, as_array, as_weights, check_budget
from cagd_wb.errors import DegreeError, GeometryError, KnotVectorError
from cagd_wb.features.base import Prop, ProxyBase
from cagd_wb.occ import shapes

VP_MODULE = "cagd_wb.gui.viewproviders"

#: Hard maximum of a comb's ``Density`` (teeth), enforced at every recompute (the spin box stops at 5000).
#: 100 000 teeth take about 4 s and 200 MB here; above it the GUI would freeze for minutes.
MAX_TEETH = 100_000

#: Memory a comb tooth needs (measured on FreeCAD 0.20.2: about 230 bytes of samples and 1.6 KiB for its
#: Part edge), used to refuse a comb above ``MAX_BYTES`` before allocating it.
BYTES_PER_TOOTH = 2048


def _vectors(points):
    import FreeCAD
    return [FreeCAD.Vector(*map(float, p)) for p in np.asarray(points, dtype=float).reshape(-1, 3)]


def _as_links(vertices):
    """``[(obj, "Vertex1"), ...]`` from a list of ``(obj, sub)`` pairs or objects."""
    out = []
    for item in vertices or []:
        if isinstance(item, (tuple, list)):
            obj, sub = item[0], item[1] if len(item) > 1 else ""
            if isinstance(sub, (tuple, list)):
                sub = sub[0] if sub else ""
        else:
            obj, sub = item, ""
        if not sub:
            sub = "Vertex1"
        out.append((obj, sub))
    return out


class ControlPointCurve(ProxyBase):
    """Shared part of the two control-point curves: where the control points come from."""

    VIEW_PROVIDER = VP_MODULE + ":ViewProviderControlPolygon"
    PROPERTIES = [
        Prop("App::PropertyLinkSubListGlobal", "Vertices", "Control points",
             "vertices whose positions are the control points, in order; empty: the stored Points are used"),
        Prop("App::PropertyVectorList", "Points", "Control points",
             "control points (follow Vertices when vertices are linked)"),
        Prop("App::PropertyFloatList", "Weights", "Control points",
             "one weight > 0 per control point for a rational curve; empty: polynomial"),
    ]

    def control_points(self, obj):
        """``(n, 3)`` control points; linked vertices win (and are copied into ``Points`` for display)."""
        if obj.Vertices:
            pts = shapes.linked_points(obj.Vertices, "Vertices")
            self.check_points("Vertices", pts)
            stored = shapes.points_of_vectors(obj.Points)
            if stored.shape != pts.shape or not np.array_equal(stored, pts):
                obj.Points = _vectors(pts)
            return pts
        return self.check_points("Points", shapes.points_of_vectors(obj.Points))

    @staticmethod
    def check_points(prop, pts):
        """``pts`` when they make a curve; else the message names ``prop`` (``Vertices`` or ``Points``)."""
        if pts.shape[0] < 2:
            raise GeometryError(f"{prop}: a curve needs at least 2 control points, got {pts.shape[0]}")
        if not np.all(np.isfinite(pts)):
            row = int(np.flatnonzero(~np.all(np.isfinite(pts), axis=1))[0])
            raise GeometryError(f"{prop}: control point {row} is not finite")
        size = max(1.0, float(np.abs(pts).max()))
        if np.all(np.linalg.norm(pts - pts[0], axis=1) <= 1e-12 * size):
            raise GeometryError(f"{prop}: all {pts.shape[0]} control points coincide: the curve would be a "
                                "single point")
        return pts

    def weights(self, obj, count):
        if not obj.Weights:
            return None
        if len(obj.Weights) != count:
            raise GeometryError(f"Weights: {len(obj.Weights)} weights for {count} control points; give one "
                                "weight a point or none")
        return as_weights(list(obj.Weights), count, "Weights")

    def core_curve(self, obj):
        raise NotImplementedError

    def build(self, obj):
        curve = self.core_curve(obj)
        try:
            return shapes.curve_shape(curve)
        except GeometryError as exc:  # OCC's own limits (a Bézier degree above 25): name the control points
            source = "Vertices" if obj.Vertices else "Points"
            raise GeometryError(f"{source}: {exc}") from None


class BezierCurveProxy(ControlPointCurve):
    TYPE = "CAGD::BezierCurve"
    ICON = "CAGD_BezierCurve"

    def core_curve(self, obj):
        """The kernel's ``BezierCurve`` (2.3) of this object."""
        pts = self.control_points(obj)
        return BezierCurve(pts, self.weights(obj, len(pts)))


class BSplineCurveProxy(ControlPointCurve):
    TYPE = "CAGD::BSplineCurve"
    ICON = "CAGD_BSplineCurve"
    PROPERTIES = ControlPointCurve.PROPERTIES + [
        Prop("App::PropertyInteger", "Degree", "B-spline", "polynomial degree p >= 1 (needs p+1 control points)", 3,
             lo=1, hi=MAX_DEGREE, error=DegreeError),
        Prop("App::PropertyFloatList", "Knots", "B-spline",
             "full knot vector (n+p+2 values, non-decreasing); empty: clamped uniform on [0, 1]"),
    ]

    def core_curve(self, obj):
        """The kernel's ``BSplineCurve`` (ch. 6) of this object."""
        pts = self.control_points(obj)
        degree = int(obj.Degree)
        if degree < 1:
            raise DegreeError(f"Degree: must be >= 1, got {degree}")
        if len(pts) < degree + 1:
            raise DegreeError(f"Degree: degree {degree} needs at least {degree + 1} control points, got {len(pts)}")
        knots = as_array(list(obj.Knots), "Knots", ndim=1) if obj.Knots else clamped_knots(degree, len(pts))
        weights = self.weights(obj, len(pts))
        try:
            return BSplineCurve(degree, knots, pts, weights)
        except KnotVectorError as exc:
            raise KnotVectorError(f"Knots: {exc}") from None


class CurvatureCombProxy(ProxyBase):
    TYPE = "CAGD::CurvatureComb"
    ICON = "CAGD_CurvatureComb"
    VIEW_PROVIDER = VP_MODULE + ":ViewProviderComb"
    PROPERTIES = [
        Prop("App::PropertyLinkSubGlobal", "Edge", "Comb", "the edge whose curvature is drawn"),
        Prop("App::PropertyFloat", "Scale", "Comb",
             "tooth length per unit curvature (mm per 1/mm): tooth = Scale * curvature; 0: chosen at the next "
             "recompute so that the longest tooth is a quarter of the edge's length", 0.0, lo=0.0),
        Prop("App::PropertyInteger", "Density", "Comb",
             f"number of teeth, evenly spaced in the edge's parameter (2 to {MAX_TEETH})", 64, lo=2, hi=MAX_TEETH),
        Prop("App::PropertyFloat", "MaxCurvature", "Result", "largest curvature among the teeth (1/mm)", 0.0, 1),
    ]

    def comb(self, obj):
        """``(base, tips, curvature)`` of the linked edge (``Density`` and ``Scale`` checked by ``execute``)."""
        teeth = int(obj.Density)
        check_budget(teeth * BYTES_PER_TOOTH, MAX_BYTES, f"Density: a comb of {teeth} teeth")
        edge = shapes.linked_edge(obj.Edge, "Edge")
        try:
            if obj.Scale == 0:
                obj.Scale = shapes.auto_comb_scale(edge)
            return shapes.comb(edge, teeth, float(obj.Scale))
        except GeometryError as exc:  # the edge's own geometry (a zero tangent): the property is Edge
            raise GeometryError(f"Edge: {exc}") from None

    def build(self, obj):
        base, tips, kappa = self.comb(obj)
        kmax = shapes.finite_max(kappa)
        if abs(obj.MaxCurvature - kmax) > 0:
            obj.MaxCurvature = kmax
        return shapes.comb_shape(base, tips)


# --- construction (what the commands echo) ---------------------------------------------------------
def make_bezier(doc, vertices=None, points=None, weights=None, name="BezierCurve"):
    """A Bézier curve in ``doc`` from linked ``vertices`` (``[(obj, "Vertex1"), ...]``) or stored ``points``."""
    obj = BezierCurveProxy.create(doc, name, label="Bézier curve")
    _set_control_points(obj, vertices, points, weights)
    return obj


def make_bspline(doc, vertices=None, points=None, degree=None, knots=None, weights=None, name="BSplineCurve"):
    """A B-spline curve; ``degree`` defaults to ``min(3, n-1)``, ``knots`` to clamped uniform."""
    obj = BSplineCurveProxy.create(doc, name, label="B-spline curve")
    count = _set_control_points(obj, vertices, points, weights)
    obj.Degree = int(degree) if degree is not None else max(1, min(3, count - 1))
    if knots is not None:
        obj.Knots = [float(k) for k in knots]
    return obj


def make_comb(doc, edge, scale=None, density=64, name="CurvatureComb"):
    """A curvature comb on ``edge = (obj, "Edge1")``; ``scale=None`` makes the longest tooth a quarter of the
    edge's length (chosen at the first recompute)."""
    obj = CurvatureCombProxy.create(doc, name, label="Curvature comb")
    src, sub = edge if isinstance(edge, (tuple, list)) else (edge, "")
    sub = sub[0] if isinstance(sub, (tuple, list)) else sub
    obj.Edge = (src, [sub] if sub else [])
    obj.Density = int(density)
    obj.Scale = float(scale) if scale is not None else 0.0
    return obj


def _set_control_points(obj, vertices, points, weights):
    if vertices:
        links = _as_links(vertices)
        obj.Vertices = links
        obj.Points = _vectors(shapes.linked_points(links))
        count = len(links)
    else:
        pts = np.asarray(points if points is not None else [], dtype=float)
        if pts.ndim == 2 and pts.shape[1] == 2:
            pts = np.hstack([pts, np.zeros((len(pts), 1))])
        obj.Points = _vectors(pts)
        count = len(pts) if pts.ndim == 2 else 0
    if weights is not None:
        obj.Weights = [float(w) for w in weights]
    return count


def find(doc, proxy_type):
    """The objects of ``doc`` whose proxy has ``TYPE == proxy_type``."""
    return [o for o in doc.Objects if getattr(getattr(o, "Proxy", None), "TYPE", None) == proxy_type]

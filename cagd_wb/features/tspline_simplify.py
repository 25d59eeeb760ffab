"""Simplified T-spline feature (seed §15.7, issue 16): a B-spline face (or a T-spline) in, an editable T-spline
with a fraction of its control points out, within a **proven** distance ``Tolerance``.

``CAGD::TSplineSimplify`` is a T-spline feature (:class:`cagd_wb.features.tspline.TSplineProxy`: the T-mesh in
plain properties, the shape as exact B-spline faces) that also links its ``Source``: a B-spline face
``(object, "FaceN")`` of any Part object (a STEP model's face, say) or a T-spline feature. It simplifies the
source (:func:`cagd_wb.core.tspline.simplify.simplify_report`) when the source's geometry or ``Tolerance``
changes, and only then: moving control points afterwards (the control-net panel of T-splines) keeps the
edits, and ``Bound`` is re-proven against the source on every recompute (``-1`` once an edit changed the
knot lines, so that no proof applies).

A face that is not a B-spline (a plane, a cylinder, ...) is refused with a message that says so, unless
``ConvertToBSpline`` is set: then the face is converted with ``toNurbs()`` and its degrees raised to odd
ones (``increaseDegree``), which T-splines here need.

Read-only results: ``InputCount`` (control points of the source), ``ControlPointCount`` (of the result, from
the T-spline feature), ``Bound`` (proven ``max |S - T|`` in mm), ``Reached`` (``False``: the tolerance could not
be reached with fewer points; the result is the source itself as a T-spline) and ``Message``.
"""
import hashlib

import numpy as np

from cagd_wb.core.tspline import TSpline
from cagd_wb.core.tspline.simplify import error_bound, simplify_report
from cagd_wb.errors import GeometryError, SelectionError
from cagd_wb.features.base import Prop, report
from cagd_wb.features.tspline import TSplineProxy, set_tspline
from cagd_wb.occ import from_part
from cagd_wb.occ.shapes import sub_shape

TYPE = "CAGD::TSplineSimplify"


def source_surface(obj):
    """The source of ``obj`` as a kernel T-spline (a B-spline face read exactly, or a T-spline feature's)."""
    link = obj.Source
    if link is None or link[0] is None:
        raise SelectionError("Source: link a B-spline face or a T-spline")
    src, subs = link[0], list(link[1] or [])
    sub = subs[0] if subs else ""
    if getattr(getattr(src, "Proxy", None), "TYPE", "") in ("CAGD::TSpline", TYPE) and not sub:
        ts = src.Proxy.tspline(src)
        if not hasattr(ts, "extraction"):
            raise GeometryError(f"Source: {src.Label} is a T-spline read from .tsm (any domain); simplify takes "
                                "index-space T-splines and B-spline faces")
        return ts
    if not sub.startswith("Face"):
        raise SelectionError(f"Source: {src.Label}.{sub or '(whole object)'} is not a face; link a B-spline face")
    face = sub_shape(src, sub, "Source")
    if obj.ConvertToBSpline:
        return TSpline.from_bspline(from_part(odd_degree_surface(face)))
    kind = face.Surface.TypeId
    if kind not in ("Part::GeomBSplineSurface", "Part::GeomBezierSurface"):
        raise SelectionError(f"Source: {src.Label}.{sub} is a {kind.split('::')[-1].replace('Geom', '')}, not a "
                             "B-spline face; set ConvertToBSpline to convert it with toBSpline() (toNurbs, odd "
                             "degrees)")
    surf = face.Surface if kind == "Part::GeomBSplineSurface" else face.Surface.toBSpline()
    core = from_part(surf)
    if core.degree_u % 2 == 0 or core.degree_v % 2 == 0:
        raise SelectionError(f"Source: {src.Label}.{sub} has degrees ({core.degree_u}, {core.degree_v}); "
                             "T-splines here need odd degrees: set ConvertToBSpline to raise them")
    return TSpline.from_bspline(core)


def odd_degree_surface(face):
    """The surface of ``face`` as a ``Part.BSplineSurface`` of odd degrees (``toNurbs``, then
    ``increaseDegree``), restricted to the face's parameter range. The face's surface is already placed:
    ``Face.Surface`` includes its location."""
    surf = face.toNurbs().Faces[0].Surface
    if surf.TypeId != "Part::GeomBSplineSurface":
        surf = surf.toBSpline()
    du, dv = surf.UDegree + (surf.UDegree % 2 == 0), surf.VDegree + (surf.VDegree % 2 == 0)
    if (du, dv) != (surf.UDegree, surf.VDegree):
        surf.increaseDegree(du, dv)
    return surf


def fingerprint(ts, tol):
    """A short digest of the source T-spline's geometry and the tolerance: simplify runs when it changes."""
    h = hashlib.sha1()
    for a in (np.asarray(ts.degree), ts.knots_s, ts.knots_t, ts.anchors, ts.control_points, ts.weights,
              np.array([tol])):
        h.update(np.ascontiguousarray(a, dtype=float).tobytes())
    return h.hexdigest()


def diagonal(ts):
    """Length of the diagonal of the control points' bounding box."""
    pts = ts.control_points
    return float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))


class TSplineSimplifyProxy(TSplineProxy):
    TYPE = TYPE
    SCHEMA_VERSION = 1
    ICON = "CAGD_TSpline"
    VIEW_PROVIDER = "cagd_wb.gui.viewproviders.tspline:ViewProviderTSplineSimplify"
    PROPERTIES = TSplineProxy.PROPERTIES + [
        Prop("App::PropertyLinkSub", "Source", "Simplify", "the B-spline face (or T-spline) to simplify; linked"),
        Prop("App::PropertyFloat", "Tolerance", "Simplify",
             "largest distance allowed between the source and the T-spline (mm), proven", 0.1, lo=0.0),
        Prop("App::PropertyBool", "ConvertToBSpline", "Simplify",
             "convert a face that is not a B-spline with toBSpline() (toNurbs, degrees raised to odd)", False),
        Prop("App::PropertyInteger", "InputCount", "Result", "control points of the source", 0, 1),
        Prop("App::PropertyFloat", "Bound", "Result",
             "proven max distance to the source (mm); -1 once an edit changed the knot lines", 0.0, 1),
        Prop("App::PropertyBool", "Reached", "Result", "the tolerance was reached with fewer points", False, 1),
        Prop("App::PropertyString", "Message", "Result", "what the simplification did", "", 1),
        Prop("App::PropertyString", "SourceKey", "Simplify", "digest of the source and tolerance last simplified",
             "", 2),
    ]

    def build(self, obj):
        ref = source_surface(obj)
        key = fingerprint(ref, obj.Tolerance)
        if key != obj.SourceKey:
            r = simplify_report(ref, obj.Tolerance)
            set_tspline(obj, r.tspline)
            self.set_results(obj, InputCount=ref.count, Reached=bool(r.reached), Message=r.message,
                             SourceKey=key)
            if not r.reached:
                report("warning", f"{obj.Label}: {r.message}")
        shape = super().build(obj)
        try:
            bound = error_bound(self.tspline(obj), ref)
        except GeometryError:  # the knot lines changed (an insertion): no common Bézier refinement here
            bound = -1.0
        self.set_results(obj, Bound=float(bound))
        return shape

    @staticmethod
    def set_results(obj, **values):
        for name, value in values.items():
            if getattr(obj, name) != value:
                setattr(obj, name, value)


def make_simplified(doc, source, tolerance=None, convert=False, name="TSplineSimplified"):
    """A simplified T-spline of ``source`` (``(obj, "FaceN")`` or a T-spline feature) within ``tolerance``
    (mm; default 1e-3 of the diagonal of the source's control points). The source object is hidden."""
    obj = TSplineSimplifyProxy.create(doc, name)
    link = (source, []) if not isinstance(source, tuple) else (source[0], [source[1]])
    obj.Source = link
    obj.ConvertToBSpline = bool(convert)
    if tolerance is None:
        tolerance = 1e-3 * diagonal(source_surface(obj))
    obj.Tolerance = float(tolerance)
    obj.Label = f"{link[0].Label} simplified"
    link[0].Visibility = False
    return obj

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

from cagd_wb.errors import GeometryError, SelectionError
from cagd_wb.features.base import Prop, report
from cagd_wb.features.tspline import TSplineProxy, set_tspline, tspline_from_face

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
    if obj.ConvertToBSpline:
        return tspline_from_face(converted_face(src, sub), "Face1")
    try:
        return tspline_from_face(src, sub)
    except SelectionError as exc:
        raise SelectionError(f"Source: {exc}; set ConvertToBSpline to convert it with toBSpline() "
                             "(toNurbs, odd degrees)") from None


class _FaceHolder:
    """A stand-in for a document object holding one converted face (what ``tspline_from_face`` reads)."""

    def __init__(self, face, label):
        self.Shape = face
        self.Label = label

    def getSubObject(self, sub):
        return self.Shape if sub == "Face1" else None


def converted_face(src, sub):
    """The face ``sub`` of ``src`` as a B-spline face of odd degrees (``toNurbs``, then ``increaseDegree``)."""
    from cagd_wb.occ.shapes import sub_shape
    face = sub_shape(src, sub, "Source").toNurbs().Faces[0]
    surf = face.Surface
    if surf.TypeId != "Part::GeomBSplineSurface":
        surf = surf.toBSpline()
    du, dv = surf.UDegree + (surf.UDegree % 2 == 0), surf.VDegree + (surf.VDegree % 2 == 0)
    if (du, dv) != (surf.UDegree, surf.VDegree):
        surf.increaseDegree(du, dv)
    return _FaceHolder(surf.toShape(), f"{src.Label}.{sub}")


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
    VIEW_PROVIDER = "cagd_wb.gui.cmd_simplify:ViewProviderTSplineSimplify"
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
        from cagd_wb.core.tspline.simplify import error_bound, simplify_report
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

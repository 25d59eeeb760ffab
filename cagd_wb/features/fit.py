"""Fitting features (seed ch. 10-11, issue 17): ``CAGD::Interpolate``, ``CAGD::Approximate``, ``CAGD::Fair``.

Each links its points (never copies them): selected vertices, a sketch's points, or a Points-workbench cloud
(``Sources``), and builds a B-spline edge of ``Degree`` with the ``Parametrization`` of §11.3.1:

- ``CAGD::Interpolate``: through every point (:func:`cagd_wb.core.fit.interpolate`);
- ``CAGD::Approximate``: within ``Tolerance`` of every point, the fewest poles the kernel finds, with a
  **proven** bound (:func:`cagd_wb.core.fit.approximate`);
- ``CAGD::Fair``: the fairing (11.7) of §11.4 with ``Weight``, interpolating (``Tolerance`` 0) or within
  ``Tolerance``, the end tangents fixed; the curvature comb of the fit before and after fairing is kept for the
  view provider.

Read-only results: ``Bound`` (proven largest point-curve distance), ``Poles``, and OCC's figures for the same
task: ``OccPoles`` (``Part.BSplineCurve().interpolate``, or ``approximate`` with the same degree, tolerance and
C2 continuity) and ``OccDistance`` (its largest point distance measured by OCC's projection; not a proof).
``Points`` and ``Feet`` (hidden) are the points and their feet ``C(t_k)`` on the curve: the view provider
draws the deviation whiskers between them. The geometry comes from :mod:`cagd_wb.occ.toolkit`.
"""
import numpy as np

from cagd_wb.errors import DegreeError, ToleranceError
from cagd_wb.features.base import Prop, ProxyBase, report
from cagd_wb.occ import toolkit

PARAMETRIZATIONS = ["chord", "centripetal", "uniform"]
VP = "cagd_wb.gui.viewproviders.fit:ViewProviderFit"
#: LengthRatio above this: the Report view warns that the curve oscillates between the points
OSCILLATION = 2.0


def _set(obj, name, value):
    if getattr(obj, name) != value:
        setattr(obj, name, value)


class FitProxy(ProxyBase):
    """Shared part: sources, degree, parametrization, the results and the whiskers."""

    KIND = None
    TOLERANCE_DEFAULT = 0.01
    VIEW_PROVIDER = VP
    PROPERTIES = [
        Prop("App::PropertyLinkSubListGlobal", "Sources", "Fit",
             "the points: vertices (in order), sketches (their points) or point clouds; linked, never copied"),
        Prop("App::PropertyInteger", "Degree", "Fit", "polynomial degree p >= 1 of the B-spline", 3),
        Prop("App::PropertyEnumeration", "Parametrization", "Fit",
             "parameters of the points (§11.3.1): chord length, centripetal or uniform", "chord",
             choices=PARAMETRIZATIONS),
        Prop("App::PropertyFloat", "Bound", "Result",
             "proven upper bound of the largest distance from a point to the curve (mm)", 0.0, 1),
        Prop("App::PropertyInteger", "Poles", "Result", "control points of the curve", 0, 1),
        Prop("App::PropertyInteger", "OccPoles", "Result",
             "control points of OCC's curve for the same task (-1: OCC gave up)", 0, 1),
        Prop("App::PropertyFloat", "OccDistance", "Result",
             "largest point distance of OCC's curve, measured by OCC's projection (an estimate, no proof)", 0.0, 1),
        Prop("App::PropertyInteger", "PointCount", "Result", "number of points fitted", 0, 1),
        Prop("App::PropertyFloat", "LengthRatio", "Result",
             "curve length over the points' polyline length: far above 1, the curve oscillates between the "
             "points (the bound holds at the points only); raise Tolerance or lower Degree", 0.0, 1),
        Prop("App::PropertyVectorList", "Points", "Result", "the fitted points (drawing)", [], 2),
        Prop("App::PropertyVectorList", "Feet", "Result", "the curve point of each point (drawing)", [], 2),
    ]

    def options(self, obj):
        """Keyword arguments of :func:`cagd_wb.occ.toolkit.fit_points` from the properties (checked)."""
        degree = int(obj.Degree)
        if degree < 1:
            raise DegreeError(f"Degree must be an integer >= 1, got {degree}")
        return {"degree": degree, "parametrization": str(obj.Parametrization)}

    def result(self, obj):
        points = toolkit.source_points(obj.Sources)
        return toolkit.fit_points(self.KIND, points, **self.options(obj))

    def build(self, obj):
        res = self.result(obj)
        _set(obj, "Bound", res.bound)
        _set(obj, "Poles", res.poles)
        _set(obj, "OccPoles", res.occ_poles)
        _set(obj, "OccDistance", float(res.occ_distance))
        _set(obj, "PointCount", int(len(res.points)))
        obj.Points = toolkit.vectors(res.points)
        obj.Feet = toolkit.vectors(res.feet)
        self.extra(obj, res)
        edge = toolkit.curve_edge(res.curve)
        ratio = toolkit.length_ratio(edge, res.points)
        if ratio > OSCILLATION and obj.LengthRatio <= OSCILLATION:
            report("warning", f"{obj.Label}: the curve is {ratio:.3g} times as long as the points' polyline: it "
                              "oscillates between the points; raise Tolerance (the points may be noisier than it)")
        _set(obj, "LengthRatio", ratio)
        return edge

    def extra(self, obj, res):
        """Results beyond the shared ones (fairing's combs)."""


def _tolerance(obj, allow_zero=False):
    tol = float(obj.Tolerance)
    if not np.isfinite(tol) or tol < 0 or (tol == 0 and not allow_zero):
        need = ">= 0 (0: interpolate)" if allow_zero else "> 0"
        raise ToleranceError(f"Tolerance must be {need}, got {tol}")
    return tol


class InterpolateProxy(FitProxy):
    TYPE = "CAGD::Interpolate"
    ICON = "CAGD_Interpolate"
    KIND = "interpolate"


class ApproximateProxy(FitProxy):
    TYPE = "CAGD::Approximate"
    ICON = "CAGD_Approximate"
    KIND = "approximate"
    PROPERTIES = FitProxy.PROPERTIES + [
        Prop("App::PropertyFloat", "Tolerance", "Fit",
             "every point lies within this distance of the curve, proven (mm)", 0.01),
    ]

    def options(self, obj):
        opts = super().options(obj)
        opts["tol"] = _tolerance(obj)
        return opts


class FairProxy(FitProxy):
    TYPE = "CAGD::Fair"
    ICON = "CAGD_Fair"
    KIND = "fair"
    PROPERTIES = FitProxy.PROPERTIES + [
        Prop("App::PropertyFloat", "Tolerance", "Fit",
             "0: the faired curve interpolates every point; > 0: it stays within this distance, proven (mm)", 0.0),
        Prop("App::PropertyFloat", "Weight", "Fit",
             "fairing weight c of (11.7): c times the integral of |C''|^2 is added to the least-squares error",
             1e-3),
        Prop("App::PropertyInteger", "CombTeeth", "Comb", "teeth of the curvature combs before and after", 80),
        Prop("App::PropertyFloat", "CombScale", "Result",
             "tooth length per unit curvature of both combs (mm per 1/mm)", 0.0, 1),
        Prop("App::PropertyVectorList", "CombBefore", "Result",
             "teeth of the unfaired fit's comb, base and tip pairs (drawing)", [], 2),
        Prop("App::PropertyVectorList", "CombAfter", "Result",
             "teeth of the faired curve's comb, base and tip pairs (drawing)", [], 2),
    ]

    def options(self, obj):
        opts = super().options(obj)
        tol = _tolerance(obj, allow_zero=True)
        opts["tol"] = tol if tol > 0 else None
        weight = float(obj.Weight)
        if not np.isfinite(weight) or weight < 0:
            raise ToleranceError(f"Weight must be a finite number >= 0, got {weight}")
        opts["weight"] = weight
        return opts

    def extra(self, obj, res):
        teeth = int(obj.CombTeeth)
        if teeth < 2:
            raise ToleranceError(f"CombTeeth must be at least 2, got {teeth}")
        b0, t0, scale = toolkit.comb_segments(res.before, teeth)
        b1, t1, _ = toolkit.comb_segments(res.curve, teeth, scale)
        _set(obj, "CombScale", scale)
        obj.CombBefore = toolkit.interleave(b0, t0)
        obj.CombAfter = toolkit.interleave(b1, t1)


# --- construction (what the commands echo) ---------------------------------------------------------
def _links(sources):
    """``[(obj, sub)]``, one pair a point source, from ``[(obj, "Vertex1"), (obj, ["Vertex2", ...]), obj, ...]``
    (a whole object is ``(obj, "")``: FreeCAD drops a link with an empty list, and keeps the pairs' order)."""
    out = []
    for item in sources or []:
        if isinstance(item, (tuple, list)):
            obj, sub = item[0], item[1] if len(item) > 1 else ""
            subs = list(sub) if isinstance(sub, (tuple, list)) else [sub]
        else:
            obj, subs = item, [""]
        out.extend((obj, s) for s in (subs or [""]))
    return out


def _make(cls, doc, sources, name, label, degree, parametrization, **values):
    obj = cls.create(doc, name, label=label)
    obj.Sources = _links(sources)
    obj.Degree = int(degree)
    obj.Parametrization = str(parametrization)
    for key, value in values.items():
        setattr(obj, key, value)
    return obj


def make_interpolate(doc, sources, degree=3, parametrization="chord", name="Interpolate"):
    """A B-spline through the points of ``sources`` (vertices ``(obj, "VertexN")``, sketches, clouds)."""
    return _make(InterpolateProxy, doc, sources, name, "Interpolation", degree, parametrization)


def make_approximate(doc, sources, tolerance=0.01, degree=3, parametrization="chord", name="Approximate"):
    """A B-spline within ``tolerance`` (proven) of the points of ``sources``."""
    return _make(ApproximateProxy, doc, sources, name, "Approximation", degree, parametrization,
                 Tolerance=float(tolerance))


def make_fair(doc, sources, weight=1e-3, tolerance=0.0, degree=3, parametrization="chord", name="Fair"):
    """A faired B-spline (11.7) of the points of ``sources``: interpolating (``tolerance`` 0) or within it."""
    return _make(FairProxy, doc, sources, name, "Faired fit", degree, parametrization,
                 Weight=float(weight), Tolerance=float(tolerance))


def default_tolerance(sources):
    """A tolerance for new fits: 1e-3 of the points' extent, rounded to one digit."""
    pts = toolkit.source_points(_links(sources))
    size = max(float(np.linalg.norm(np.ptp(pts, axis=0))), 1e-3)
    return float(f"{size * 1e-3:.1g}")

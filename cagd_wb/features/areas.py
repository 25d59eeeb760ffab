"""Area and moments of a plane region (seed ch. 20, issue 17): ``CAGD::RegionProperties``.

Links a planar face, or a closed sketch/wire (the region it bounds, holes as holes), and reports with proven
bounds (:func:`cagd_wb.core.areas.region_properties`, through :mod:`cagd_wb.occ.toolkit`): the ``Area``, the
``Centroid`` and the central second moments ``Ixx = int x'^2``, ``Ixy = int x'y'``, ``Iyy = int y'^2 dA`` in
the face's plane frame (x', y'); beside them OCC's ``Area``, ``CenterOfMass`` and ``MatrixOfInertia`` (read
in the same frame) and the differences. Its shape marks the centroid (a vertex and a small cross).
"""
import numpy as np

from cagd_wb.errors import SelectionError, ToleranceError
from cagd_wb.features.base import Prop, ProxyBase, report
from cagd_wb.occ import toolkit


def _set(obj, name, value):
    if getattr(obj, name) != value:
        setattr(obj, name, value)


def _vec(p):
    import FreeCAD
    return FreeCAD.Vector(*map(float, p))


class RegionPropertiesProxy(ProxyBase):
    TYPE = "CAGD::RegionProperties"
    ICON = "CAGD_Areas"
    VIEW_PROVIDER = "cagd_wb.gui.viewproviders.areas:ViewProviderRegion"
    PROPERTIES = [
        Prop("App::PropertyLinkSubGlobal", "Source", "Region",
             "a planar face, or a closed sketch or wire (the region it bounds)"),
        Prop("App::PropertyFloat", "Tolerance", "Region",
             "bound on the error of the area (mm^2); moments get Tolerance * L^(k-2), L the size", 1e-9),
        Prop("App::PropertyFloat", "Area", "Result", "area (mm^2)", 0.0, 1),
        Prop("App::PropertyFloat", "AreaBound", "Result", "proven bound on the error of Area", 0.0, 1),
        Prop("App::PropertyVector", "Centroid", "Result", "centre of the area (mm)", None, 1),
        Prop("App::PropertyFloat", "CentroidBound", "Result", "proven bound on the error of Centroid (mm)", 0.0, 1),
        Prop("App::PropertyFloat", "Ixx", "Result", "central second moment int x'^2 dA in the plane frame", 0.0, 1),
        Prop("App::PropertyFloat", "Ixy", "Result", "central product moment int x'y' dA in the plane frame", 0.0, 1),
        Prop("App::PropertyFloat", "Iyy", "Result", "central second moment int y'^2 dA in the plane frame", 0.0, 1),
        Prop("App::PropertyFloat", "MomentBound", "Result", "proven bound on the error of each moment", 0.0, 1),
        Prop("App::PropertyFloat", "OccArea", "OCC", "OCC's Area of the face", 0.0, 1),
        Prop("App::PropertyVector", "OccCentroid", "OCC", "OCC's CenterOfMass", None, 1),
        Prop("App::PropertyFloatList", "OccMoments", "OCC", "OCC's central moments Ixx, Ixy, Iyy (plane frame)",
             [], 1),
        Prop("App::PropertyFloat", "AreaDifference", "OCC", "Area minus OCC's Area", 0.0, 1),
        Prop("App::PropertyFloat", "CentroidDifference", "OCC", "distance between Centroid and OCC's", 0.0, 1),
        Prop("App::PropertyFloat", "MomentDifference", "OCC", "largest |moment - OCC's moment|", 0.0, 1),
        Prop("App::PropertyString", "Summary", "Result", "the figures in words", "", 1),
    ]

    def region(self, obj):
        if not obj.Source:
            raise SelectionError("Source: no region is linked; link a planar face or a closed sketch")
        src, subs = obj.Source
        sub = next((s for s in (subs if isinstance(subs, (list, tuple)) else [subs]) if s), "")
        return toolkit.region_face(src, sub)

    def build(self, obj):
        tol = float(obj.Tolerance)
        if not np.isfinite(tol) or tol <= 0:
            raise ToleranceError(f"Tolerance must be > 0, got {tol}")
        face = self.region(obj)
        res = toolkit.region_report(face, tol)
        _set(obj, "Area", float(res.area))
        _set(obj, "AreaBound", float(res.area_bound))
        obj.Centroid = _vec(res.centroid)
        _set(obj, "CentroidBound", res.centroid_bound)
        for name, value in zip(("Ixx", "Ixy", "Iyy"), res.moments):
            _set(obj, name, float(value))
        _set(obj, "MomentBound", float(res.moment_bounds.max()))
        _set(obj, "OccArea", res.occ_area)
        obj.OccCentroid = _vec(res.occ_centroid)
        obj.OccMoments = [float(v) for v in res.occ_moments]
        da, dc, dm = res.differences
        _set(obj, "AreaDifference", float(da))
        _set(obj, "CentroidDifference", dc)
        _set(obj, "MomentDifference", dm)
        text = res.text()
        if obj.Summary != text:
            obj.Summary = text
            report("message", f"{obj.Label}:\n{text}")
        size = 0.05 * face.BoundBox.DiagonalLength
        return toolkit.centroid_marker(res, size)


def make_region(doc, source, tolerance=1e-9, name="RegionProperties"):
    """Area, centroid and moments of ``source = (obj, "FaceN")`` or a closed sketch ``(sketch, "")``."""
    obj_, sub = source if isinstance(source, (tuple, list)) else (source, "")
    sub = sub[0] if isinstance(sub, (tuple, list)) and sub else (sub or "")
    obj = RegionPropertiesProxy.create(doc, name, label="Region properties")
    obj.Source = (obj_, [sub] if sub else [])
    obj.Tolerance = float(tolerance)
    return obj

"""Free-form deformation feature (seed ch. 14, issue 17): ``CAGD::FFD``.

A trivariate Bézier lattice of degrees ``(DegreeU, DegreeV, DegreeW)`` on the box ``Origin + [0, Size]``
(axis-aligned, grown around the linked shape's NURBS control points when the feature is made) with
``LatticePoints`` ((l+1)(m+1)(n+1) points, i slowest, k fastest; empty: the undisplaced lattice (14.3)). Edit
or drag the points: the linked shape (``Source``, never copied) is deformed **exactly** by composition
(:meth:`cagd_wb.core.ffd.Lattice.deform_surface` / ``deform_curve``): its B-spline and Bézier faces and edges as
they are, anything else through ``toNurbs()``. Changing a degree resets the points to the undisplaced
lattice of the new degrees. The geometry comes from :mod:`cagd_wb.occ.toolkit`.
"""
import numpy as np

from cagd_wb.errors import DegreeError, GeometryError, SelectionError
from cagd_wb.features.base import Prop, ProxyBase
from cagd_wb.occ import toolkit

MAX_LATTICE_DEGREE = 6


def _set(obj, name, value):
    if getattr(obj, name) != value:
        setattr(obj, name, value)


class FFDProxy(ProxyBase):
    TYPE = "CAGD::FFD"
    ICON = "CAGD_FFD"
    VIEW_PROVIDER = "cagd_wb.gui.viewproviders.ffd:ViewProviderFFD"
    PROPERTIES = [
        Prop("App::PropertyLink", "Source", "Deformation", "the Part shape to deform (linked, never copied)"),
        Prop("App::PropertyInteger", "DegreeU", "Lattice", "lattice degree l along X (1..6)", 2),
        Prop("App::PropertyInteger", "DegreeV", "Lattice", "lattice degree m along Y (1..6)", 2),
        Prop("App::PropertyInteger", "DegreeW", "Lattice", "lattice degree n along Z (1..6)", 1),
        Prop("App::PropertyVector", "Origin", "Lattice", "corner of the lattice box (mm)"),
        Prop("App::PropertyVector", "Size", "Lattice", "edge lengths of the lattice box along X, Y, Z (mm, > 0)"),
        Prop("App::PropertyVectorList", "LatticePoints", "Lattice",
             "control points of the lattice, i (X) slowest, k (Z) fastest; empty: undisplaced (14.3)", []),
        Prop("App::PropertyInteger", "DeformedFaces", "Result", "faces deformed exactly", 0, 1),
        Prop("App::PropertyInteger", "DeformedEdges", "Result", "free edges deformed exactly", 0, 1),
        Prop("App::PropertyString", "Degrees", "Result", "degrees (u, v) of the deformed faces", "", 1),
    ]

    def degrees(self, obj):
        degs = (int(obj.DegreeU), int(obj.DegreeV), int(obj.DegreeW))
        for name, d in zip(("DegreeU", "DegreeV", "DegreeW"), degs):
            if not 1 <= d <= MAX_LATTICE_DEGREE:
                raise DegreeError(f"{name} must be between 1 and {MAX_LATTICE_DEGREE}, got {d}")
        return degs

    def box(self, obj):
        o, s = obj.Origin, obj.Size
        size = np.array([s.x, s.y, s.z], dtype=float)
        for axis, v in zip("XYZ", size):
            if not np.isfinite(v) or v <= 0:
                raise GeometryError(f"Size: the lattice's {axis} edge must be > 0, got {v:g} (degenerate lattice)")
        return np.array([o.x, o.y, o.z], dtype=float), size

    def lattice(self, obj):
        """The kernel lattice of the properties (undisplaced when ``LatticePoints`` is empty)."""
        degs = self.degrees(obj)
        origin, size = self.box(obj)
        pts = [(v.x, v.y, v.z) for v in obj.LatticePoints]
        return toolkit.make_lattice(origin, size, degs, pts or None)

    def changed(self, obj, prop):
        if "LatticePoints" not in obj.PropertiesList:  # still being created
            return
        if prop in ("DegreeU", "DegreeV", "DegreeW") and obj.LatticePoints:
            want = (int(obj.DegreeU) + 1) * (int(obj.DegreeV) + 1) * (int(obj.DegreeW) + 1)
            if len(obj.LatticePoints) != want:
                obj.LatticePoints = []  # another degree: start from the undisplaced lattice

    def build(self, obj):
        if obj.Source is None:
            raise SelectionError("Source: no shape is linked; set Source to a Part object")
        shape = getattr(obj.Source, "Shape", None)
        if shape is None or shape.isNull():
            raise SelectionError(f"Source: {obj.Source.Label} has no shape")
        lat = self.lattice(obj)
        if not obj.LatticePoints:
            obj.LatticePoints = toolkit.lattice_points(lat)
        placed = shape.copy()
        deformed, faces, edges = toolkit.deform_shape(placed, lat)
        _set(obj, "DeformedFaces", faces)
        _set(obj, "DeformedEdges", edges)
        degs = sorted({(f.Surface.UDegree, f.Surface.VDegree) for f in deformed.Faces
                       if hasattr(f.Surface, "UDegree")})
        _set(obj, "Degrees", ", ".join(f"{a}x{b}" for a, b in degs))
        return deformed


def make_ffd(doc, source, degrees=(2, 2, 1), margin=0.05, name="FFD"):
    """An FFD lattice around ``source`` (a Part object), ``margin`` of its size larger on every side."""
    import FreeCAD
    obj = FFDProxy.create(doc, name, label="FFD lattice")
    origin, size = toolkit.lattice_box(source.Shape, margin)
    obj.DegreeU, obj.DegreeV, obj.DegreeW = (int(d) for d in degrees)
    obj.Origin = FreeCAD.Vector(*map(float, origin))
    obj.Size = FreeCAD.Vector(*map(float, size))
    obj.Source = source
    if hasattr(source, "ViewObject") and source.ViewObject is not None:
        source.ViewObject.Visibility = False
    return obj


def move_point(obj, index, displacement):
    """Move lattice point ``index`` (flat index, or ``(i, j, k)``) of ``obj`` by ``displacement`` (a vector)."""
    import FreeCAD
    pts = list(obj.LatticePoints) or toolkit.lattice_points(obj.Proxy.lattice(obj))
    if isinstance(index, (tuple, list)):
        _, m, n = (int(obj.DegreeU), int(obj.DegreeV), int(obj.DegreeW))
        i, j, k = (int(x) for x in index)
        index = (i * (m + 1) + j) * (n + 1) + k
    index = int(index)
    if not 0 <= index < len(pts):
        raise GeometryError(f"LatticePoints: index {index} is not one of the {len(pts)} lattice points")
    pts[index] = pts[index] + FreeCAD.Vector(*map(float, displacement))
    obj.LatticePoints = pts
    return obj

"""Surface analysis (issue 18, item 2): curvature maps, zebra stripes and isophotes on any face.

``CAGD::SurfaceAnalysis`` links faces (``Faces``: a Part, PartDesign, STEP import or T-spline feature's faces;
an object without sub-names means all its faces) and, for each face, tessellates its exact B-spline form
with the certified tessellation of §15.4 (:func:`cagd_wb.occ.surfaces.analyse_face`), with the unit normal
and the curvatures of §15.9 at every vertex. ``Mode`` chooses what the view provider paints:

- ``Gaussian`` K, ``Mean`` H (with the face's outward normal), ``Absolute`` ``|k1| + |k2|``: per-vertex
  colours from blue (``RangeMin``) to red (``RangeMax``), with a legend. The range is the 0.5 % to 99.5 %
  quantiles of the values, so that the few vertices of a degenerate point (a sphere's pole) do not flatten
  the map; ``ValueMin``/``ValueMax`` are the extremes found.
- ``Zebra``: alternating black and white bands of the angle between the normal and ``Direction``,
  ``StripeWidth`` degrees each (a static reflection-line test: a curvature jump shows as a kink).
- ``Isophotes``: lines where the angle between the normal and ``Direction`` is a multiple of
  ``IsophoteStep`` degrees (the curves of constant brightness under a light in ``Direction``).

The feature has no shape (``App::FeaturePython``); the mesh, normals and curvatures are rebuilt from the
faces when they or ``Tolerance`` change and cached in the proxy (nothing that cannot be rebuilt; after a reopen the view
provider asks :meth:`SurfaceAnalysisProxy.analysis`, which recomputes them). Messages name the property
(``Faces``, ``Tolerance``, ``Direction``, ``StripeWidth``, ``IsophoteStep``).
"""
import numpy as np

from cagd_wb.errors import GeometryError, SelectionError
from cagd_wb.features.base import Prop, ProxyBase, sub_links
from cagd_wb.occ import shapes

MODES = ["Gaussian", "Mean", "Absolute", "Zebra", "Isophotes"]
CURVATURE_MODES = ("Gaussian", "Mean", "Absolute")

#: The automatic tolerance (``Tolerance = 0``): this fraction of the faces' bounding-box diagonal.
AUTO_TOLERANCE = 1e-3

#: Quantiles that bound the colour scale (percent).
RANGE_QUANTILES = (0.5, 99.5)


def linked_faces(links, prop="Faces"):
    """``[(label, Part.Face)]`` of a PropertyLinkSubList: the named faces, or every face of an object."""
    out = []
    for obj, subs in links or []:
        if obj is None:
            raise SelectionError(f"{prop}: a linked object is missing (was it deleted?)")
        subs = [s for s in (subs if isinstance(subs, (list, tuple)) else [subs]) if s]
        if subs:
            for s in subs:
                sh = shapes.sub_shape(obj, s, prop)
                if sh.ShapeType != "Face":
                    raise SelectionError(f"{prop}: {obj.Label}.{s} is a {sh.ShapeType.lower()}, not a face")
                out.append((f"{obj.Label}.{s}", sh))
        else:
            faces = shapes.sub_shape(obj, "", prop).Faces
            if not faces:
                raise SelectionError(f"{prop}: {obj.Label} has no faces")
            out.extend((f"{obj.Label}.Face{i + 1}", f) for i, f in enumerate(faces))
    if not out:
        raise SelectionError(f"{prop}: no face is linked; link faces of a Part, PartDesign or imported object")
    return out


def curvature_values(mesh, mode):
    """The per-vertex scalar of a curvature ``mode``; NaN where the surface is degenerate (zero normal)."""
    if mode == "Gaussian":
        values = mesh["K"]
    elif mode == "Mean":
        values = mesh["H"]
    else:
        values = np.abs(mesh["k1"]) + np.abs(mesh["k2"])
    return np.where(mesh["degenerate"], np.nan, values)


def value_range(values):
    """``(lo, hi)`` of the colour scale: the quantiles :data:`RANGE_QUANTILES` of the finite values."""
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return 0.0, 0.0
    lo, hi = np.percentile(finite, RANGE_QUANTILES)
    return float(lo), float(hi)


class SurfaceAnalysisProxy(ProxyBase):
    TYPE = "CAGD::SurfaceAnalysis"
    ICON = "CAGD_SurfaceAnalysis"
    OBJECT_TYPE = "App::FeaturePython"
    VIEW_PROVIDER = "cagd_wb.gui.viewproviders.surfaces:ViewProviderSurfaceAnalysis"
    PROPERTIES = [
        Prop("App::PropertyLinkSubListGlobal", "Faces", "Analysis",
             "the faces analysed (an object without sub-names: all its faces)"),
        Prop("App::PropertyEnumeration", "Mode", "Analysis",
             "Gaussian, mean or absolute curvature colour map, zebra stripes or isophotes", "Gaussian",
             choices=MODES),
        Prop("App::PropertyFloat", "Tolerance", "Analysis",
             "certified chordal distance of the analysis mesh (mm); 0: 1/1000 of the faces' diagonal", 0.0, lo=0.0),
        Prop("App::PropertyVector", "Direction", "Stripes",
             "direction of the stripes' light (zebra) and of the light of the isophotes"),
        Prop("App::PropertyFloat", "StripeWidth", "Stripes", "angular width of one zebra stripe (degrees)", 6.0,
             lo=0.1, hi=90.0, error=GeometryError),
        Prop("App::PropertyFloat", "IsophoteStep", "Stripes", "angle between two isophotes (degrees)", 10.0,
             lo=0.1, hi=90.0, error=GeometryError),
        Prop("App::PropertyFloat", "RangeMin", "Result", "value at the blue end of the colour scale", 0.0, 1),
        Prop("App::PropertyFloat", "RangeMax", "Result", "value at the red end of the colour scale", 0.0, 1),
        Prop("App::PropertyFloat", "ValueMin", "Result", "smallest value at a vertex", 0.0, 1),
        Prop("App::PropertyFloat", "ValueMax", "Result", "largest value at a vertex", 0.0, 1),
        Prop("App::PropertyInteger", "Triangles", "Result", "triangles of the analysis mesh", 0, 1),
        Prop("App::PropertyFloat", "Bound", "Result",
             "proven bound on the distance between the analysis mesh and the faces (mm)", 0.0, 1),
    ]

    def __init__(self, obj):
        super().__init__(obj)
        import FreeCAD
        obj.Direction = FreeCAD.Vector(0, 0, 1)
        self.mesh, self.key = None, None

    def loads(self, state):
        self.mesh, self.key = None, None
        return None

    def direction(self, obj):
        d = np.array([obj.Direction.x, obj.Direction.y, obj.Direction.z], dtype=float)
        n = float(np.linalg.norm(d))
        if not np.isfinite(n) or n == 0:
            raise GeometryError("Direction: must be a nonzero vector")
        return d / n

    def compute(self, obj):
        """The merged analysis mesh of every linked face (a dict, see :func:`cagd_wb.occ.surfaces.analyse_face`)."""
        from cagd_wb.occ import surfaces
        faces = linked_faces(obj.Faces)
        tol = float(obj.Tolerance)
        if tol == 0:
            box = faces[0][1].BoundBox
            for _, f in faces[1:]:
                box.add(f.BoundBox)
            tol = AUTO_TOLERANCE * box.DiagonalLength
        # The same faces (their BRep text: the geometry, not the shape's identity, which a new read of
        # obj.Shape changes) at the same tolerance: a change of Mode, Direction or stripe width reuses the
        # mesh and its curvatures.
        key = (tol, tuple((label, hash(face.exportBrepToString())) for label, face in faces))
        if getattr(self, "mesh", None) is not None and getattr(self, "key", None) == key:
            return self.mesh
        parts = []
        for label, face in faces:
            try:
                parts.append(surfaces.analyse_face(face, tol, label))
            except GeometryError as exc:
                raise GeometryError(f"Faces: {exc}") from None
        mesh = {}
        offset = 0
        tris = []
        for p in parts:
            tris.append(p["triangles"] + offset)
            offset += p["vertices"].shape[0]
        mesh["triangles"] = np.vstack(tris).astype(np.int64)
        for name in ("vertices", "normals", "K", "H", "k1", "k2"):
            mesh[name] = np.concatenate([p[name] for p in parts])
        mesh["degenerate"] = np.concatenate([p["degenerate"] for p in parts])
        mesh["bound"] = max(p["bound"] for p in parts)
        self.key = key
        return mesh

    def analysis(self, obj):
        """The cached mesh, rebuilt when missing (after a reopen); ``None`` when the faces give none."""
        if getattr(self, "mesh", None) is None:
            try:
                self.mesh = self.compute(obj)
            except Exception:  # drawn as empty; the next recompute reports the problem
                return None
        return self.mesh

    def build(self, obj):
        self.direction(obj)
        mesh = self.compute(obj)
        self.mesh = mesh
        if obj.Mode in CURVATURE_MODES:
            values = curvature_values(mesh, obj.Mode)
        else:
            values = np.degrees(np.arccos(np.clip(mesh["normals"] @ self.direction(obj), -1.0, 1.0)))
        finite = values[np.isfinite(values)]
        lo, hi = value_range(values)
        results = {"RangeMin": lo, "RangeMax": hi,
                   "ValueMin": float(finite.min()) if finite.size else 0.0,
                   "ValueMax": float(finite.max()) if finite.size else 0.0,
                   "Triangles": int(mesh["triangles"].shape[0]), "Bound": float(mesh["bound"])}
        for name, value in results.items():  # Bound last: the view provider redraws when it is set
            setattr(obj, name, value)
        return None


def make_analysis(doc, faces, mode="Gaussian", name="SurfaceAnalysis"):
    """A surface analysis of ``faces = [(obj, ["Face1", ...]), ...]`` (or objects: all their faces)."""
    obj = SurfaceAnalysisProxy.create(doc, name, label=f"{mode} analysis")
    obj.Faces = sub_links(faces)
    obj.Mode = mode
    return obj

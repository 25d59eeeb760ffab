"""T-spline feature (seed §15.7): the whole T-mesh in JSON-safe properties, the surface as B-spline faces.

``CAGD::TSpline`` keeps the cagd-tmesh v1 document (``docs/formats.md``) in plain properties: ``Degree``,
``KnotsS``, ``KnotsT``, ``Anchors`` (flat i, j pairs), ``Points``, ``Weights``, ``Edges`` (flat a, b pairs), so
save/reopen loses nothing and the document never holds a pickle. ``execute`` converts the T-spline exactly
into a few B-spline patches (:mod:`cagd_wb.core.tspline.patches`: a face per region of the domain, each with
only the knot lines its region needs, merged as far as that saves control points) and sews them into a
Part shell, which FreeCAD exports to STEP/IGES/BREP as it is. A bad T-mesh keeps the last good shape and the
message names the vertex or face.

The proxy keeps caches (rebuildable, never saved): the last T-spline by topology, so that moving control
points reuses the extraction, and the shape with its private patch surfaces
(:class:`cagd_wb.occ.tspline.PatchShell`), so that moving a few control points sets only the poles they
influence instead of rebuilding the faces.

A T-spline imported from a Rhino / Fusion ``.tsm`` (TS0200, any union of faces: concave corners, holes) keeps
the file's records in ``TsmData`` (bytes as Latin-1, so comments in any encoding survive) and its grips in
``Points`` / ``Weights``; its shape is one exact B-spline face a T-mesh face, sewn (a solid when closed), scaled
to millimetres by the file's ``units`` line (``UnitScale``). Faces around star points are left out, and the
Report view says which (``LeftOut``).

Use the ``make_*`` / edit functions here: they are what the GUI commands echo, so they replay as macros.
"""
import json

import numpy as np

from cagd_wb.core.tspline import TSpline, general, tsm
from cagd_wb.core.tspline.general import GeneralTSpline
from cagd_wb.core.tspline.patches import pole_counts
from cagd_wb.core.tspline.samples import default_patch
from cagd_wb.errors import FormatError, GeometryError, SelectionError
from cagd_wb.features.base import (Prop, ProxyBase, check_links, check_number, enumeration_problem,
                                   newer_schema_message, report)
from cagd_wb.occ.tspline import PatchShell, sewn_shape, tspline_shell  # noqa: F401  (re-exported)

TYPE = "CAGD::TSpline"


_BULK = ("Points", "Weights", "KnotsS", "KnotsT", "Anchors", "Edges")  # long lists: checked by numpy


def _point_array(vectors):
    """``(n, 3)`` floats of a vector-list property (one pass over the coordinates)."""
    return np.fromiter((c for v in vectors for c in v), dtype=float, count=3 * len(vectors)).reshape(-1, 3)


def _check_finite(name, values, vector=False):
    """The message of ``check_number`` for the first non-finite entry of a long list, in one numpy pass."""
    bad = np.nonzero(~np.isfinite(np.asarray(values, dtype=float).ravel()))[0]
    if bad.size:
        i = int(bad[0])
        v = float(np.asarray(values, dtype=float).ravel()[i])
        where = f" (vector {i // 3}, {'xyz'[i % 3]})" if vector else (f" (entry {i})" if np.size(values) > 1 else "")
        raise GeometryError(f"{name}: must be finite, got {v}{where}")


def _vectors(points):
    import FreeCAD
    return [FreeCAD.Vector(*map(float, p)) for p in np.asarray(points, dtype=float).reshape(-1, 3)]


class TSplineProxy(ProxyBase):
    TYPE = TYPE
    SCHEMA_VERSION = 3  # 2: FaceCount, FacePoleCount, ExtendedPoleCount; 3: TsmData, UnitScale, LeftOut
    ICON = "CAGD_TSpline"
    VIEW_PROVIDER = "cagd_wb.gui.viewproviders.tspline:ViewProviderTSpline"
    PROPERTIES = [
        Prop("App::PropertyIntegerList", "Degree", "T-mesh", "degrees [p, q] (odd)", [3, 3]),
        Prop("App::PropertyFloatList", "KnotsS", "T-mesh", "knot value of each index column (non-decreasing)"),
        Prop("App::PropertyFloatList", "KnotsT", "T-mesh", "knot value of each index row (non-decreasing)"),
        Prop("App::PropertyIntegerList", "Anchors", "T-mesh", "index anchors (i, j) of the control points, flat"),
        Prop("App::PropertyVectorList", "Points", "T-mesh", "control points (Cartesian)"),
        Prop("App::PropertyFloatList", "Weights", "T-mesh", "one weight > 0 per control point"),
        Prop("App::PropertyIntegerList", "Edges", "T-mesh", "edges as vertex pairs (a, b), flat"),
        Prop("App::PropertyString", "Classification", "Analysis",
             "standard / semi-standard / non-standard (§15.7.6)", "", 1),
        Prop("App::PropertyInteger", "ControlPointCount", "Analysis", "number of control points", 0, 1),
        Prop("App::PropertyInteger", "TJunctionCount", "Analysis", "number of T-junctions", 0, 1),
        Prop("App::PropertyBool", "AnalysisSuitable", "Analysis",
             "no horizontal T-junction extension meets a vertical one", False, 1),
        Prop("App::PropertyInteger", "FaceCount", "Analysis", "B-spline faces of the shape", 0, 1),
        Prop("App::PropertyInteger", "FacePoleCount", "Analysis",
             "control points of the B-spline faces together", 0, 1),
        Prop("App::PropertyInteger", "ExtendedPoleCount", "Analysis",
             "control points of the single B-spline with every knot line extended", 0, 1),
        Prop("App::PropertyString", "TsmData", "TS0200",
             "records of an imported .tsm (bytes as Latin-1); empty for index-space T-splines", "", 2),
        Prop("App::PropertyFloat", "UnitScale", "TS0200", "millimetres per model unit (the file's units line)",
             1.0, 1),
        Prop("App::PropertyStringList", "LeftOut", "TS0200", "faces left out (around star points)", [], 1),
    ]

    def __init__(self, obj):
        super().__init__(obj)
        self._cache = None
        self._shell = None
        self._fresh = False  # the T-mesh properties are exactly what set_tspline wrote from the cached T-spline
        self._writing = False

    def remember(self, key, ts):
        """Keep ``ts`` as the T-spline of the properties summed up by ``key`` (set by set_tspline; ``None``: the
        key of ``ts`` itself, computed when a later edit needs it), and trust it until a T-mesh property
        changes."""
        self._cache = (key, ts)
        self._fresh = True

    def writing(self, on):
        """set_tspline writes the properties of a T-spline it then remembers: its own changes keep the trust."""
        self._writing = on

    def onChanged(self, obj, prop):
        # any change of a T-mesh property not written by set_tspline (an edit, undo, restore) ends the trust
        if (prop in _BULK or prop in ("Degree", "TsmData")) and not getattr(self, "_writing", False):
            self._fresh = False
        super().onChanged(obj, prop)

    def loads(self, state):
        self._cache = None
        self._shell = None
        self._fresh = False
        return None

    def check_inputs(self, obj):
        """What :meth:`ProxyBase.check_inputs` checks, with the long T-mesh lists left to :meth:`tspline`
        (one numpy pass each, the same messages): the generic check walks every vector in Python."""
        stored = obj.SchemaVersion if "SchemaVersion" in obj.PropertiesList else 0
        if stored > self.SCHEMA_VERSION:
            raise FormatError(newer_schema_message(stored, self.SCHEMA_VERSION))
        for p in self.PROPERTIES:
            if p.name not in obj.PropertiesList or p.name in _BULK:
                continue
            if p.choices is not None:
                problem = enumeration_problem(obj, p.name)
                if problem:
                    raise FormatError(problem)
            elif p.mode == 0:
                check_number(p, getattr(obj, p.name))
        check_links(obj)

    # --- the T-spline of the object ------------------------------------------------------------
    def tspline(self, obj):
        """The kernel T-spline of ``obj``'s properties (cached by topology; moving points re-multiplies). Right
        after set_tspline (no T-mesh property changed since) it is the T-spline set, without reading them."""
        cache = getattr(self, "_cache", None)
        if getattr(self, "_fresh", False) and cache is not None and not getattr(obj, "TsmData", ""):
            return cache[1]
        pts = _point_array(obj.Points)
        _check_finite("Points", pts, vector=True)
        n = pts.shape[0]
        weights = np.array(obj.Weights, dtype=float) if len(obj.Weights) else np.ones(n)
        _check_finite("Weights", weights)
        if getattr(obj, "TsmData", ""):
            return self._general(obj, pts, weights)
        anchors = np.array(obj.Anchors, dtype=np.int64)
        edges = np.array(obj.Edges, dtype=np.int64)
        if anchors.size != 2 * n:
            raise GeometryError(f"{len(obj.Anchors)} anchor indices for {n} control points; give one (i, j) pair "
                                "a point")
        if edges.size % 2:
            raise GeometryError(f"Edges holds {edges.size} numbers; it must hold (a, b) pairs")
        if weights.shape != (n,):
            raise GeometryError(f"{weights.size} weights for {n} control points")
        key = (tuple(obj.Degree), tuple(obj.KnotsS), tuple(obj.KnotsT), tuple(obj.Anchors), tuple(obj.Edges))
        _check_finite("KnotsS", key[1])
        _check_finite("KnotsT", key[2])
        if cache is not None and cache[0] is None and not isinstance(cache[1], GeneralTSpline):
            cache = (_key_of(cache[1]), cache[1])
        if cache is not None and cache[0] == key:
            base = cache[1]
            if np.array_equal(base.control_points, pts) and np.array_equal(base.weights, weights):
                return base
            changed = np.nonzero(np.any(base.control_points != pts, axis=1) | (base.weights != weights))[0]
            ts = base
            if changed.size <= 4:
                for k in changed.tolist():
                    ts = ts.with_point(k, pts[k], weights[k])
            else:
                ts = base.with_points(pts, weights)
        else:
            ts = TSpline(list(obj.Degree), list(obj.KnotsS), list(obj.KnotsT), anchors.reshape(-1, 2), pts,
                         weights, edges.reshape(-1, 2))
        self._cache = (key, ts)
        self._fresh = False
        return ts

    def _general(self, obj, pts, weights):
        key = ("tsm", obj.TsmData)
        cache = getattr(self, "_cache", None)
        if cache is None or cache[0] != key:
            cache = (key, general.from_bytes(obj.TsmData.encode("latin-1"), obj.Label))
            self._cache = cache
        base = cache[1]
        if base.control_points.shape != pts.shape:
            raise GeometryError(f"Points holds {pts.shape[0]} control points; the T-mesh in TsmData has "
                                f"{base.count} grips")
        if np.array_equal(base.control_points, pts) and np.array_equal(base.weights, weights):
            return base
        return base.with_points(pts, weights)

    def build(self, obj):
        ts = self.tspline(obj)
        if getattr(obj, "TsmData", ""):
            return self._build_general(obj, ts)
        shell = self._shape(ts)
        counts = pole_counts(ts)
        info = {"Classification": ts.classify(), "ControlPointCount": ts.count,
                "TJunctionCount": int(ts.mesh.t_junctions().size), "AnalysisSuitable": ts.is_analysis_suitable(),
                "FaceCount": counts["faces"], "FacePoleCount": counts["patches"],
                "ExtendedPoleCount": counts["bspline"]}
        for name, value in info.items():
            if hasattr(obj, name) and getattr(obj, name) != value:
                setattr(obj, name, value)
        return shell

    def _shape(self, ts):
        """The shell of ``ts``: the previous one with the moved points' poles set when the T-mesh is the same
        (:class:`cagd_wb.occ.tspline.PatchShell`), else built anew."""
        state = getattr(self, "_shell", None)
        shape = None
        if state is not None:
            try:
                shape = state.moved(ts)
            except Exception:  # noqa: BLE001  (an update that failed half-way: rebuild from scratch)
                shape = None
        if shape is None:
            self._shell = None
            state = PatchShell(ts)
            shape = state.shape
        self._shell = state
        return shape

    def _build_general(self, obj, ts):
        patches = ts.to_bspline_patches()
        shape = sewn_shape([srf for srf, _, _ in patches], getattr(obj, "UnitScale", 1.0) or 1.0)
        info = {"Classification": ts.classify(), "ControlPointCount": ts.count,
                "TJunctionCount": int(ts.t_junctions().size), "AnalysisSuitable": bool(ts.is_analysis_suitable()),
                "FaceCount": len(patches),
                "FacePoleCount": int(sum(s.points.shape[0] * s.points.shape[1] for s, _, _ in patches)),
                "ExtendedPoleCount": 0, "LeftOut": ts.left_out}
        for name, value in info.items():
            if hasattr(obj, name) and getattr(obj, name) != value:
                setattr(obj, name, value)
        for line in ts.left_out:
            report("warning", f"{obj.Label}: {line}")
        return shape


def set_tspline(obj, ts):
    """Write the T-spline ``ts`` into ``obj``'s properties (the cagd-tmesh document, property by property)."""
    if isinstance(ts, GeneralTSpline):
        set_general(obj, ts)
        return
    if getattr(obj, "TsmData", ""):
        obj.TsmData = ""
    proxy = getattr(obj, "Proxy", None)
    if not isinstance(proxy, TSplineProxy):
        _write_net(obj, ts, ts.knots_s, ts.knots_t)
        return
    proxy.writing(True)
    try:
        _write_net(obj, ts, ts.knots_s, ts.knots_t)
    finally:
        proxy.writing(False)
    proxy.remember(None, ts)  # the key of the properties just written is ts's own (_key_of), when needed


def _key_of(ts):
    """The topology key :meth:`TSplineProxy.tspline` reads from the properties, from the T-spline they were
    written from (the same numbers: _write_net stores them as they are)."""
    return (tuple(int(d) for d in ts.degree), tuple(float(x) for x in ts.knots_s),
            tuple(float(x) for x in ts.knots_t), tuple(int(x) for x in ts.anchors.ravel()),
            tuple(int(x) for x in ts.edges.ravel()))


def _write_net(obj, ts, knots_s, knots_t):
    """Degrees, knots, anchors, edges, points and weights of ``ts`` into ``obj``'s properties."""
    obj.Degree = [int(d) for d in ts.degree]
    obj.KnotsS = [float(x) for x in knots_s]
    obj.KnotsT = [float(x) for x in knots_t]
    obj.Anchors = [int(x) for x in ts.anchors.ravel()]
    obj.Edges = [int(x) for x in ts.edges.ravel()]
    obj.Points = _vectors(ts.control_points)
    obj.Weights = [float(w) for w in ts.weights]


def set_general(obj, ts):
    """Write a T-spline read from TS0200 into ``obj``: the records, the grips, the net for drawing."""
    obj.TsmData = tsm.render(ts.tsm).decode("latin-1")
    obj.UnitScale = float(ts.units[0]) / 0.001
    _write_net(obj, ts, [], [])
    proxy = getattr(obj, "Proxy", None)
    if isinstance(proxy, TSplineProxy):
        proxy.remember(("tsm", obj.TsmData), ts)


def tspline_of(obj):
    return obj.Proxy.tspline(obj)


def make_tspline(doc, tspline=None, face=None, path=None, name="TSpline"):
    """A T-spline object from a kernel ``TSpline``, a B-spline face ``(obj, "FaceN")``, a file, or (none of
    them) the default domed bicubic patch."""
    if tspline is None and face is not None:
        tspline = tspline_from_face(*face)
        face[0].Visibility = False  # the T-spline replaces the face: no two surfaces on top of each other
    if tspline is None and path is not None:
        tspline = TSpline.load(path)
    if tspline is None:
        tspline = default_patch()
    obj = TSplineProxy.create(doc, name)
    set_tspline(obj, tspline)
    return obj


def tspline_from_face(obj, sub):
    """The T-spline equal to a B-spline face's surface, where the face is in the document (odd degrees)."""
    from cagd_wb.occ import from_part
    from cagd_wb.occ.shapes import sub_shape
    face = sub_shape(obj, sub)
    surf = face.Surface
    if surf.TypeId not in ("Part::GeomBSplineSurface", "Part::GeomBezierSurface"):
        raise SelectionError(f"{obj.Label}.{sub} is a {surf.TypeId.split('::')[-1]}, not a B-spline face")
    if surf.TypeId == "Part::GeomBezierSurface":
        bs = surf.toBSpline() if hasattr(surf, "toBSpline") else None
        if bs is None:
            raise SelectionError(f"{obj.Label}.{sub}: cannot read this Bézier face as a B-spline")
        surf = bs
    core = from_part(surf)
    if core.degree_u % 2 == 0 or core.degree_v % 2 == 0:
        raise SelectionError(f"{obj.Label}.{sub} has degrees ({core.degree_u}, {core.degree_v}); T-splines here "
                             "need odd degrees (for example a cubic surface)")
    # face.Surface is already placed (BRep_Tool::Surface applies the face's location): no transform here
    return TSpline.from_bspline(core)


def insert_points(obj, points):
    """Refine ``obj``'s T-spline so it holds control points at the knot coordinates ``[(s, t), ...]``."""
    set_tspline(obj, tspline_of(obj).insert([tuple(map(float, p)) for p in points]))


def move_point(obj, k, point=None, weight=None):
    """Move control point ``k`` (and/or set its weight): only the Bézier nets around it are re-multiplied."""
    import FreeCAD
    k = int(k)
    if not 0 <= k < len(obj.Points):
        raise GeometryError(f"{obj.Label} has no control point {k} (0..{len(obj.Points) - 1})")
    if point is not None:
        pts = list(obj.Points)
        pts[k] = FreeCAD.Vector(*map(float, point))
        obj.Points = pts
    if weight is not None:
        w = list(obj.Weights) or [1.0] * len(obj.Points)
        w[k] = float(weight)
        obj.Weights = w


def export_json(obj, path):
    """Write ``obj``'s T-mesh as cagd-tmesh JSON (v1 index space, v2 for a model read from TS0200)."""
    with open(path, "w") as fh:
        json.dump(tspline_of(obj).to_dict(), fh)


def export_tsm(obj, path):
    """Write ``obj``'s T-spline (imported from TS0200) back as a ``.tsm`` with its current grips."""
    tspline_of(obj).save(path)


def make_bspline_faces(doc, source, name="TSplineFaces"):
    """A plain Part feature holding the T-spline's exact B-spline shell (a copy, for export)."""
    shell = tspline_shell(tspline_of(source), getattr(source, "UnitScale", 1.0) or 1.0)
    feat = doc.addObject("Part::Feature", name)
    feat.Shape = shell
    feat.Label = f"{source.Label} B-spline faces"
    return feat

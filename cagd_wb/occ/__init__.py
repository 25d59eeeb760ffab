"""The only bridge between the numpy kernel and FreeCAD's Part (OpenCASCADE).

``to_part(obj)`` and ``from_part(geom)`` convert losslessly both ways (coordinates, weights, knots with
their multiplicities, periodicity, parameter range):

==================================  =====================================================
core                                Part
==================================  =====================================================
BezierCurve, dim 3 (dim 2)          Part.BezierCurve (Part.Geom2d.BezierCurve2d)
BezierCurve on [a, b] != [0, 1]     Part.BSplineCurve (Bézier knots a..a, b..b): keeps t
BSplineCurve, dim 3 (dim 2)         Part.BSplineCurve (Part.Geom2d.BSplineCurve2d)
BezierSurface                       Part.BezierSurface
BSplineSurface                      Part.BSplineSurface
==================================  =====================================================

Weights are read whether or not OCC calls the geometry rational (OCC drops the flag when all weights are
equal); all-unit weights come back as ``None`` (the same curve, polynomial). A periodic core B-spline stores
its first p control points again at the end and OCC's flat
``KnotSequence``; OCC stores the distinct poles of one period. FreeCAD is imported lazily, through
:mod:`cagd_wb.occ.freecad`, so this module can be imported where FreeCAD is missing.
"""
import numpy as np

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface
from cagd_wb.errors import GeometryError
from cagd_wb.occ.freecad import import_freecad


def _vec(p):
    FreeCAD, _ = import_freecad()
    if len(p) == 2:
        return FreeCAD.Base.Vector2d(float(p[0]), float(p[1]))
    return FreeCAD.Vector(float(p[0]), float(p[1]), float(p[2]))


def _arr(vectors, dim):
    if dim == 2:
        return np.array([[v.x, v.y] for v in vectors], dtype=float)
    return np.array([[v.x, v.y, v.z] for v in vectors], dtype=float)


def _check_dim(obj, three_d):
    if obj.dim == 2 and three_d:
        return 3
    if obj.dim not in (2, 3):
        raise GeometryError(f"OCC holds 2-D and 3-D geometry; this curve has dimension {obj.dim}")
    return obj.dim


def _lift(points, dim):
    if points.shape[-1] == dim:
        return points
    pad = np.zeros(points.shape[:-1] + (dim - points.shape[-1],))
    return np.concatenate([points, pad], axis=-1)


def _mults(flat):
    vals, counts = np.unique(np.asarray(flat, dtype=float), return_counts=True)
    return [float(v) for v in vals], [int(c) for c in counts]


def _periodic_mults(flat, p, count):
    """OCC's knots and multiplicities of one period ``[flat[p], flat[count + p]]`` of a periodic knot vector.

    Multiplicities are counted over the whole vector (a knot at the period's start has copies before index
    p); OCC wants the first and last equal and the multiplicities before the last to add up to the poles.
    """
    k = np.asarray(flat, dtype=float)
    lo, hi = k[p], k[count + p]
    vals, counts = np.unique(k, return_counts=True)
    keep = (vals >= lo) & (vals <= hi)
    knots, mults = vals[keep], counts[keep]
    if mults[0] != mults[-1] or int(mults[:-1].sum()) != count:
        raise GeometryError(f"knots: not a periodic knot vector for {count} poles of degree {p} "
                            f"(multiplicities {mults.tolist()} over one period)")
    return [float(v) for v in knots], [int(c) for c in mults]


def to_part(obj, three_d=False):
    """A Part geometry equal to the core object ``obj`` (2-D curves become Geom2d unless ``three_d``)."""
    _, Part = import_freecad()
    if isinstance(obj, BezierCurve):
        dim = _check_dim(obj, three_d)
        if obj.interval != (0.0, 1.0):
            return to_part(BSplineCurve.from_bezier(obj), three_d)
        geom = Part.Geom2d.BezierCurve2d() if dim == 2 else Part.BezierCurve()
        if obj.degree > geom.MaxDegree:
            raise GeometryError(f"OCC Bézier curves have degree <= {geom.MaxDegree}, this one has {obj.degree}")
        geom.setPoles([_vec(p) for p in _lift(obj.points, dim)])
        if obj.weights is not None:
            for i, w in enumerate(obj.weights):
                geom.setWeight(i + 1, float(w))  # OCC counts poles from 1
        return geom
    if isinstance(obj, BSplineCurve):
        dim = _check_dim(obj, three_d)
        geom = Part.Geom2d.BSplineCurve2d() if dim == 2 else Part.BSplineCurve()
        p, k = obj.degree, obj.knots
        pts = _lift(obj.points, dim)
        w = obj.weights
        if obj.periodic:
            count = obj.points.shape[0] - p
            pts, w = pts[:count], (None if w is None else w[:count])
            knots, mults = _periodic_mults(k, p, count)
        else:
            knots, mults = _mults(k)
        args = [[_vec(q) for q in pts], mults, knots, obj.periodic, p]
        if w is not None:
            args.append([float(x) for x in w])
        _build(geom, args)
        return geom
    if isinstance(obj, BezierSurface):
        if obj.dim != 3:
            raise GeometryError(f"Part.BezierSurface is 3-D; this patch has dimension {obj.dim}")
        geom = Part.BezierSurface()
        m, n = obj.degree
        geom.increase(m, n)
        for i in range(m + 1):
            for j in range(n + 1):
                geom.setPole(i + 1, j + 1, _vec(obj.points[i, j]))
                if obj.weights is not None:
                    geom.setWeight(i + 1, j + 1, float(obj.weights[i, j]))
        return geom
    if isinstance(obj, BSplineSurface):
        if obj.dim != 3:
            raise GeometryError(f"Part.BSplineSurface is 3-D; this surface has dimension {obj.dim}")
        pts, w = obj.points, obj.weights
        ku, kv = obj.knots_u, obj.knots_v
        pu, pv = obj.degree_u, obj.degree_v
        uk, um = _mults(ku)
        vk, vm = _mults(kv)
        if obj.periodic_u:
            cu = pts.shape[0] - pu
            pts, w = pts[:cu], (None if w is None else w[:cu])
            uk, um = _periodic_mults(ku, pu, cu)
        if obj.periodic_v:
            cv = pts.shape[1] - pv
            pts, w = pts[:, :cv], (None if w is None else w[:, :cv])
            vk, vm = _periodic_mults(kv, pv, cv)
        poles = [[_vec(q) for q in row] for row in pts]
        weights = None if w is None else [[float(x) for x in row] for row in w]
        geom = Part.BSplineSurface()
        args = [poles, um, vm, uk, vk, obj.periodic_u, obj.periodic_v, pu, pv]
        if weights is not None:
            args.append(weights)
        _build(geom, args)
        return geom
    raise GeometryError(f"to_part does not know {type(obj).__name__}")


def _build(geom, args):
    """``buildFromPolesMultsKnots`` with OCC's refusals (knots an ulp apart, ...) as GeometryError."""
    try:
        geom.buildFromPolesMultsKnots(*args)
    except Exception as exc:  # Part.OCCError is not importable by name on every FreeCAD
        raise GeometryError(f"OCC refused the B-spline: {exc}") from exc


def _flat_knots(geom, attr="KnotSequence", knots="getKnots", mults="getMultiplicities"):
    flat = getattr(geom, attr, None)
    if flat is not None:
        return np.array(flat, dtype=float)
    return np.repeat(np.array(getattr(geom, knots)(), dtype=float), getattr(geom, mults)())


def from_part(geom):
    """The core object equal to a Part geometry (Bézier/B-spline curve, 2-D or 3-D, or surface)."""
    _, Part = import_freecad()
    two_d = isinstance(geom, (Part.Geom2d.BezierCurve2d, Part.Geom2d.BSplineCurve2d))
    dim = 2 if two_d else 3
    if isinstance(geom, (Part.BezierCurve, Part.Geom2d.BezierCurve2d)):
        pts = _arr(geom.getPoles(), dim)
        return BezierCurve(pts, _weights(geom.getWeights()))
    if isinstance(geom, (Part.BSplineCurve, Part.Geom2d.BSplineCurve2d)):
        p = geom.Degree
        pts = _arr(geom.getPoles(), dim)
        w = _weights(geom.getWeights())
        flat = _flat_knots(geom)
        periodic = bool(geom.isPeriodic())
        if periodic:
            n = pts.shape[0]
            pts = np.vstack([pts, pts[:p]])
            w = None if w is None else np.concatenate([w, w[:p]])
            flat = _periodic_flat(flat, n, p, geom.LastParameter - geom.FirstParameter)
        return BSplineCurve(p, flat, pts, w, periodic=periodic)
    if isinstance(geom, Part.BezierSurface):
        poles = geom.getPoles()
        pts = np.array([[[v.x, v.y, v.z] for v in row] for row in poles], dtype=float)
        return BezierSurface(pts, _weights(geom.getWeights()))
    if isinstance(geom, Part.BSplineSurface):
        pu, pv = geom.UDegree, geom.VDegree
        poles = geom.getPoles()
        pts = np.array([[[v.x, v.y, v.z] for v in row] for row in poles], dtype=float)
        w = _weights(geom.getWeights())
        ku = np.array(geom.UKnotSequence, dtype=float)
        kv = np.array(geom.VKnotSequence, dtype=float)
        per_u, per_v = bool(geom.isUPeriodic()), bool(geom.isVPeriodic())
        u0, u1, v0, v1 = geom.bounds()
        if per_u:
            ku = _periodic_flat(ku, pts.shape[0], pu, u1 - u0)
            pts = np.concatenate([pts, pts[:pu]], axis=0)
            w = None if w is None else np.concatenate([w, w[:pu]], axis=0)
        if per_v:
            kv = _periodic_flat(kv, pts.shape[1], pv, v1 - v0)
            pts = np.concatenate([pts, pts[:, :pv]], axis=1)
            w = None if w is None else np.concatenate([w, w[:, :pv]], axis=1)
        return BSplineSurface(pu, pv, ku, kv, pts, w, per_u, per_v)
    raise GeometryError(f"from_part does not know {type(geom).__name__}")


def _weights(raw):
    w = np.array(raw, dtype=float)
    return None if np.all(w == 1.0) else w


def _periodic_flat(flat, n, p, period):
    """The full knot vector of a periodic B-spline with ``n`` poles a period, as the core holds it (``n + p``
    poles, the first ``p`` repeated: ``n + 2p + 1`` knots), from OCC's ``KnotSequence``.

    OCC's sequence is aligned with its poles (pole i's basis function starts at entry i) and is periodic:
    entry ``j + n`` is entry ``j`` plus the period. With knots of multiplicity above 1 it is shorter than the
    core needs, so it is continued by that rule (and cut where it is longer).
    """
    out = [float(x) for x in flat]
    while len(out) < n + 2 * p + 1:
        out.append(out[len(out) - n] + period)
    return np.array(out[:n + 2 * p + 1])


def to_edge(curve):
    """A ``Part.Edge`` of a core curve (2-D curves lie in the XY plane)."""
    return to_part(curve, three_d=True).toShape()

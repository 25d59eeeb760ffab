"""Tolerance band features (seed ch. 12-13, issue 3): ``CAGD::ToleranceBand`` and ``CAGD::CheckInBand``.

``CAGD::ToleranceBand`` links one edge (never a copy) and holds the certified interval spline of
:func:`cagd_wb.core.interval.approximate` around it: every box ``[P](t)`` contains the edge's point of the
same parameter, in floating point, and its diagonal is at most ``Tolerance``. ``Zone`` > 0 grows every box
by that much on each side: a tolerance zone that holds every point within ``Zone`` of the edge. Its shape is the
envelope of the band (§12.2.4) as Part geometry: for an edge in a plane z = const the closed boundary of the planar
band (corner Bézier curves and box edges), otherwise the 2^3 corner curves of every piece. The view
provider draws the center curve and, optionally, the boxes.

``CAGD::CheckInBand`` links a band and another edge (the probe): it samples the probe, classifies each
sample as inside the band's region (in some box), outside (outside a rigorous hull of every piece's boxes)
or undecided, refines every crossing by bisection, and reports where the probe leaves the band and how far
(an upper bound of the distance to the band, from boxes sampled along every piece). Its shape holds the
probe's parts outside the band and the exit points (the whole probe when it lies inside).

Both recompute when their links change. The band proxy keeps only its last band (a value rebuilt from the
edge whenever the edge's poles, knots, weights, range, Tolerance, Degree or Zone differ), so a check of a
new probe against an unchanged band does not recompute the band; nothing of it is saved.
``Samples`` is at most :data:`MAX_SAMPLES`, and the memory of the classification is estimated against
:data:`cagd_wb.core.validate.MAX_BYTES` before it runs. Messages name the property to fix (``Source``,
``Tolerance``, ``Zone``, ``Band``, ``Probe``, ``Samples``).
"""
import re

import numpy as np

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.interval import Arc, approximate
from cagd_wb.core.offset import OffsetCurve
from cagd_wb.core.validate import MAX_BYTES, as_tolerance, check_array_size
from cagd_wb.errors import CagdError, SelectionError, ToleranceError
from cagd_wb.features.base import Prop, ProxyBase, is_proxy
from cagd_wb.occ import shapes, to_edge
from cagd_wb.occ.freecad import import_freecad
from cagd_wb.occ.interval_edges import curve_provider, edge_curve, offset_curve, planar_bezier_edges

DEGREES = ["4", "2", "6", "8"]

#: Hard maximum of a check's ``Samples`` (the spin box's range too): every sample is classified with
#: certified interval boxes, about 20 µs each here, so 100 000 samples take a few seconds.
MAX_SAMPLES = 100_000

#: Boxes a band piece is sampled at by ``classify_points`` (its default ``samples`` + 1), and how many
#: arrays of ``(256 points, pieces * 65 boxes, dim)`` floats it holds at once: the memory estimate.
BOXES_PER_PIECE = 65
CLASSIFY_ARRAYS = 4


def _part():
    return import_freecad()


def planar_curve(edge):
    """``(curve_2d, z)`` when the edge lies in a plane z = const, else ``(None, None)``; plus the 3-D curve.

    Returns ``(curve_2d, z, curve_3d, (t0, t1))``; the curves are core curves (or a line tuple) on the edge's
    own parameter.
    """
    found = offset_curve(edge)
    if found is not None:  # a Part.OffsetCurve: the exact offset of its (planar) basis, (8.2)
        oc, rng = found
        return _planar_offset(oc), float(oc.evaluate(oc.domain[0])[2]), oc, rng
    curve, rng = edge_curve(edge)
    bb = edge.BoundBox
    size = max(1.0, bb.DiagonalLength)
    if isinstance(curve, (BezierCurve, BSplineCurve)):
        z = curve.points[:, 2]
        if np.ptp(z) <= 1e-12 * size:
            if isinstance(curve, BezierCurve):
                c2 = BezierCurve(curve.points[:, :2], curve.weights, curve.interval)
            else:
                c2 = BSplineCurve(curve.degree, curve.knots, curve.points[:, :2], curve.weights, curve.periodic)
            return c2, float(z[0]), curve, rng
    elif isinstance(curve, Arc):
        if curve.xaxis[2] == 0 and curve.yaxis[2] == 0:
            c2 = Arc(curve.center[:2], curve.radius, curve.domain[0], curve.domain[1], curve.xaxis[:2],
                     curve.yaxis[:2], minor_radius=curve.minor_radius)
            return c2, float(curve.center[2]), curve, rng
    else:  # a line
        _, o, d = curve
        if d[2] == 0:
            return ("line", o[:2], d[:2]), float(o[2]), curve, rng
    return None, None, curve, rng


def _planar_offset(oc):
    """The same offset on the 2-D copy of its basis (which lies in a plane z = const)."""
    base = oc.base
    if base.dim == 2:
        return oc
    if isinstance(base, BezierCurve):
        b2 = BezierCurve(base.points[:, :2], base.weights, base.interval)
    else:
        b2 = BSplineCurve(base.degree, base.knots, base.points[:, :2], base.weights, base.periodic)
    return OffsetCurve(b2, oc.distance)


def band_for_edge(edge, tol, degree=4, zone=0.0):
    """``(band, z)``: the certified band of a Part edge; planar (2-D, z the plane's height) when possible.

    ``zone`` >= 0 grows every box by that much on each side (a tolerance zone around the enclosure).
    """
    tol = as_tolerance(tol, "Tolerance")
    zone = float(zone)
    if not np.isfinite(zone) or zone < 0:
        raise ToleranceError(f"Zone: must be a finite number >= 0, got {zone}")
    c2, z, c3, rng = planar_curve(edge)
    curve = c2 if c2 is not None else c3
    try:
        band = approximate(curve_provider(curve, rng, degree, check_range=False), tol, degree=degree)
    except ToleranceError as exc:  # the kernel names its argument "tol": the user sets Tolerance
        raise ToleranceError(re.sub(r"\btol\b", "Tolerance", str(exc))) from None
    return (band.widen(zone) if zone > 0 else band), z


def band_key(edge, tol, degree, zone):
    """Everything a band depends on, as a hashable value, for Bézier and B-spline edges: the curve's
    (placed) poles, weights, knots and multiplicities as exact floats, its parameter range, and the band's
    parameters. None for other edges (they are not cached)."""
    _, Part = _part()
    try:
        c = edge.Curve
    except Exception:  # a null or degenerated edge: band_for_edge says why
        return None
    if not isinstance(c, (Part.BezierCurve, Part.BSplineCurve)):
        return None
    poles = tuple((p.x, p.y, p.z) for p in c.getPoles())
    weights = tuple(c.getWeights())
    knots = (tuple(c.getKnots()), tuple(c.getMultiplicities()), c.isPeriodic()) \
        if isinstance(c, Part.BSplineCurve) else ()
    return (type(c).__name__, c.Degree, poles, weights, knots, tuple(edge.ParameterRange), float(tol), int(degree),
            float(zone))


def _vec(p, z=None):
    FreeCAD, _ = _part()
    if z is not None:
        return FreeCAD.Vector(float(p[0]), float(p[1]), float(z))
    return FreeCAD.Vector(float(p[0]), float(p[1]), float(p[2]))


def envelope_shape(band, z):
    """The band's envelope as Part geometry: a closed wire (planar) or the corner curves (3-D)."""
    FreeCAD, Part = _part()
    if z is not None:
        # Control polygons of polynomial Bézier curves on [0, 1]: the end points are the end control points.
        keep = [p for p in band.envelope_polygons()
                if not (np.linalg.norm(p[-1] - p[0]) == 0 and np.ptp(p, axis=0).max() == 0)]
        edges = planar_bezier_edges(keep, z)
        try:
            return Part.Wire(edges)
        except RuntimeError:  # Part.OCCError (a RuntimeError): rounding gaps between pieces, keep the edges
            return Part.Compound(edges)
    edges = [to_edge(c) for group in band.corner_curves() for c in group]
    return Part.Compound(edges)


def center_points(band, z, per_piece=12):
    """Points along the center curve (12.23), for drawing: list of FreeCAD vectors."""
    V = _part()[0].Vector
    pts = band.center_points(per_piece).tolist()
    if z is not None:
        return [V(x, y, float(z)) for x, y in pts]
    return [V(*p) for p in pts]


def box_outlines(band, z, per_piece=None):
    """Axis-aligned boxes [P](t) at ``per_piece`` parameters of every piece (planar bands): list of 4-point loops."""
    loops = []
    if z is None:
        return loops
    per_piece = per_piece or max(2, 60 // len(band))
    # Every piece at once; the first piece keeps its end box, the others drop their last one.
    plo, phi = band.piece_boxes(np.linspace(0, 1, per_piece + 1))
    V, zf = _part()[0].Vector, float(z)
    for i, (lo, hi) in enumerate(zip(plo.tolist(), phi.tolist())):
        for l, h in zip(lo, hi) if i == 0 else zip(lo[:-1], hi[:-1]):
            loops.append([V(l[0], l[1], zf), V(h[0], l[1], zf), V(h[0], h[1], zf), V(l[0], h[1], zf)])
    return loops


class ToleranceBandProxy(ProxyBase):
    TYPE = "CAGD::ToleranceBand"
    ICON = "CAGD_ToleranceBand"
    VIEW_PROVIDER = "cagd_wb.gui.viewproviders.interval:ViewProviderToleranceBand"
    PROPERTIES = [
        Prop("App::PropertyLinkSub", "Source", "Band", "the edge the band encloses (linked, never copied)"),
        Prop("App::PropertyFloat", "Tolerance", "Band",
             "largest diagonal of a box [P](t) of the band (mm); every box provably holds the edge's point", 1.0),
        Prop("App::PropertyFloat", "Zone", "Band",
             "tolerance zone: every box grows by this much on each side (0: the certified enclosure alone)", 0.0),
        Prop("App::PropertyEnumeration", "Degree", "Band",
             "degree of the interval Bézier pieces: 4 is the seed's quartic Hermite form (12.77)", "4",
             choices=DEGREES),
        Prop("App::PropertyInteger", "Pieces", "Result", "interval Bézier pieces of the band", 0, 1),
        Prop("App::PropertyFloat", "MaxWidth", "Result", "proven upper bound of the largest box diagonal", 0.0, 1),
        Prop("App::PropertyBool", "Planar", "Result", "the edge lies in a plane z = const (a planar band)", False, 1),
        Prop("App::PropertyVectorList", "CenterPoints", "Result", "samples of the center curve (drawing)", [], 2),
        Prop("App::PropertyVectorList", "BoxCorners", "Result", "corners of sampled boxes, 4 per box (drawing)",
             [], 2),
    ]

    def band(self, obj):
        """``(band, z)`` of the linked edge. The last band is kept on the proxy (a value that is rebuilt
        whenever the edge's geometry, its range, Tolerance, Degree or Zone differ), so a check of a probe
        against an unchanged band does not recompute it."""
        edge = shapes.linked_edge(obj.Source, "Source")
        key = band_key(edge, obj.Tolerance, int(obj.Degree), obj.Zone)
        last = getattr(self, "_last_band", None)
        if key is not None and last is not None and last[0] == key:
            return last[1]
        result = band_for_edge(edge, obj.Tolerance, int(obj.Degree), obj.Zone)
        self._last_band = (key, result) if key is not None else None
        return result

    def build(self, obj):
        band, z = self.band(obj)
        shape = envelope_shape(band, z)
        _set(obj, "Pieces", len(band))
        _set(obj, "MaxWidth", float(band.max_width()))
        _set(obj, "Planar", z is not None)
        obj.CenterPoints = center_points(band, z)
        obj.BoxCorners = [v for loop in box_outlines(band, z) for v in loop]
        return shape


def _set(obj, name, value):
    if getattr(obj, name) != value:
        setattr(obj, name, value)


def band_of(band_obj):
    """``(band, z)`` of a ToleranceBand object (rebuilt from its edge, after the band's own input checks)."""
    if not is_proxy(band_obj, ToleranceBandProxy.TYPE):
        raise SelectionError(f"Band: {getattr(band_obj, 'Label', band_obj)} is not a tolerance band")
    try:
        band_obj.Proxy.check_inputs(band_obj)
        return band_obj.Proxy.band(band_obj)
    except CagdError as exc:  # the band's own problem: say which band, and its property to fix
        raise type(exc)(f"Band: {band_obj.Label}: {exc}") from None


def check_memory(band, samples):
    """Refuse a classification whose arrays would exceed ``MAX_BYTES`` (before sampling anything)."""
    chunk = min(int(samples), 256)
    check_array_size((CLASSIFY_ARRAYS, chunk, len(band) * BOXES_PER_PIECE, band.dim),
                     f"Samples: classifying {int(samples)} samples against a band of {len(band)} pieces "
                     "(a larger band Tolerance gives fewer pieces)", limit=MAX_BYTES)
    check_array_size((int(samples), 3, 4), f"Samples: {int(samples)} probe samples", limit=MAX_BYTES)


def check_edge(band, z, edge, samples=400, iterations=40):
    """Classify samples of ``edge`` against the band; refine the crossings. Returns a dict of results."""
    a, b = edge.ParameterRange
    t = np.linspace(a, b, int(samples))
    pts3 = np.array([[p.x, p.y, p.z] for p in map(edge.valueAt, map(float, t))])

    def proj(p):
        return p[:, :2] if z is not None else p

    status, dist = band.classify_points(proj(pts3))
    out = status == -1
    exits = []
    # Crossings: between a certified-inside sample and a certified-outside one (undecided samples, touching
    # the boundary, count on neither side), refined by bisection on "certified inside", which converges to
    # the boundary at the resolution of the boxes (the outside test's hulls are coarser).
    known = np.flatnonzero(status != 0)
    for i0, i1 in zip(known[:-1], known[1:]):
        if status[i0] != status[i1]:
            lo, hi = t[i0], t[i1]
            lo_in = status[i0] == 1
            for _ in range(iterations):
                m = 0.5 * (lo + hi)
                pm = edge.valueAt(float(m))
                s, _ = band.classify_points(proj(np.array([[pm.x, pm.y, pm.z]])))
                if (s[0] == 1) == lo_in:
                    lo = m
                else:
                    hi = m
            x = 0.5 * (lo + hi)
            p = edge.valueAt(float(x))
            exits.append((float(x), np.array([p.x, p.y, p.z]), "leaves" if lo_in else "enters"))
    ranges = []
    start = None
    for i, o in enumerate(out):
        if o and start is None:
            start = i
        if (not o or i == len(out) - 1) and start is not None:
            end = i if o else i - 1
            ranges.append((float(t[max(start - 1, 0)]), float(t[min(end + 1, len(t) - 1)])))
            start = None
    d_out = np.where(out, dist, 0.0)
    worst = int(np.argmax(d_out)) if out.any() else None
    return {"inside": not out.any(), "undecided": int(np.sum(status == 0)), "outside": int(out.sum()),
            "samples": len(t), "exits": exits, "ranges": ranges,
            "max_distance": float(d_out.max()) if out.any() else 0.0,
            "worst": (float(t[worst]), pts3[worst]) if worst is not None else None}


class CheckInBandProxy(ProxyBase):
    TYPE = "CAGD::CheckInBand"
    ICON = "CAGD_CheckInBand"
    VIEW_PROVIDER = "cagd_wb.gui.viewproviders.interval:ViewProviderCheckInBand"
    PROPERTIES = [
        Prop("App::PropertyLink", "Band", "Check", "the tolerance band"),
        Prop("App::PropertyLinkSub", "Probe", "Check", "the edge that should lie inside the band"),
        Prop("App::PropertyIntegerConstraint", "Samples", "Check",
             f"probe samples classified against the band (each classification is certified; 16 to {MAX_SAMPLES})",
             lo=16, hi=MAX_SAMPLES),
        Prop("App::PropertyBool", "Inside", "Result", "every sample of the probe lies in the band", False, 1),
        Prop("App::PropertyString", "Verdict", "Result", "where the probe leaves the band, and how far", "", 1),
        Prop("App::PropertyFloat", "MaxDistance", "Result",
             "largest distance of a probe sample outside the band (upper bound)", 0.0, 1),
        Prop("App::PropertyVectorList", "ExitPoints", "Result", "points where the probe leaves or re-enters the band",
             [], 1),
        Prop("App::PropertyVector", "WorstPoint", "Result", "the probe sample furthest outside the band", None, 1),
    ]

    def __init__(self, obj):
        super().__init__(obj)
        obj.Samples = (400, 16, MAX_SAMPLES, 100)

    def onDocumentRestored(self, obj):
        super().onDocumentRestored(obj)
        # FreeCAD saves a constraint's value but not its bounds: put them back, so the property editor stops
        # at them again. A value outside them is left as it is, and execute refuses it with a message.
        if obj.SchemaVersion <= self.SCHEMA_VERSION and 16 <= obj.Samples <= MAX_SAMPLES:
            touched = "Touched" in obj.State
            obj.Samples = (int(obj.Samples), 16, MAX_SAMPLES, 100)
            if not touched:
                obj.purgeTouched()

    def build(self, obj):
        FreeCAD, Part = _part()
        if obj.Band is None:
            raise SelectionError("Band: no band is linked; link a tolerance band")
        band, z = band_of(obj.Band)
        probe = shapes.linked_edge(obj.Probe, "Probe")
        check_memory(band, obj.Samples)
        res = check_edge(band, z, probe, obj.Samples)
        _set(obj, "Inside", bool(res["inside"]))
        _set(obj, "MaxDistance", float(res["max_distance"]))
        obj.ExitPoints = [_vec(p) for _, p, _ in res["exits"]]
        if res["worst"] is not None:
            obj.WorstPoint = _vec(res["worst"][1])
        if res["inside"]:
            verdict = f"inside the band ({res['samples']} samples"
            verdict += f", {res['undecided']} on its boundary)" if res["undecided"] else ")"
        else:
            first = next((e for e in res["exits"] if e[2] == "leaves"), res["exits"][0] if res["exits"] else None)
            where = (f"leaves the band at ({first[1][0]:.6g}, {first[1][1]:.6g}, {first[1][2]:.6g}), "
                     f"parameter {first[0]:.6g}; ") if first else "outside the band from its start; "
            verdict = (f"{where}{res['outside']} of {res['samples']} samples outside, largest distance "
                       f"{res['max_distance']:.4g} at parameter {res['worst'][0]:.6g}")
        _set(obj, "Verdict", verdict)
        parts = [outside_part(probe, a, b) for a, b in res["ranges"] if b > a]
        parts += [Part.Vertex(p) for p in obj.ExitPoints]
        if not parts:  # inside: the whole probe (drawn green by the view provider); never an empty shape
            parts = [probe.copy()]
        return Part.Compound(parts)


def outside_part(probe, a, b):
    """The probe's part on ``[a, b]`` (a range outside the band) as an edge, never dropped.

    ``Part.Edge(curve, a, b)`` trims the probe's curve; where OCC refuses that (an offset or otherwise
    untrimmable curve) the range is drawn as the polyline through probe samples on it, so it still shows.
    """
    _, Part = _part()
    try:
        return Part.Edge(probe.Curve, a, b)
    except RuntimeError:  # Part.OCCError is a RuntimeError on every FreeCAD (not importable by name on all)
        pts = [probe.valueAt(float(t)) for t in np.linspace(a, b, 33)]
        return Part.makePolygon(pts)


def make_band(doc, source, tolerance=1.0, degree=4, zone=0.0, name="ToleranceBand"):
    """A tolerance band around ``source = (obj, "EdgeN")`` (or a one-edge object), grown by ``zone``."""
    obj_, sub = source if isinstance(source, (tuple, list)) else (source, "")
    obj = ToleranceBandProxy.create(doc, name, label="Tolerance band")
    obj.Source = (obj_, [sub] if sub else [])
    obj.Tolerance = float(tolerance)
    obj.Degree = str(int(degree))
    obj.Zone = float(zone)
    return obj


def make_check(doc, band, probe, samples=400, name="CheckInBand"):
    """A check whether the edge ``probe = (obj, "EdgeN")`` lies inside ``band``."""
    obj_, sub = probe if isinstance(probe, (tuple, list)) else (probe, "")
    obj = CheckInBandProxy.create(doc, name, label="Check in band")
    obj.Band = band
    obj.Probe = (obj_, [sub] if sub else [])
    obj.Samples = int(samples)
    return obj

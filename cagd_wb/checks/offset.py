"""verify / bench entries for offset curves (seed ch. 8, issue 4).

- verify: exact offset (8.2) against ``Part.OffsetCurve(curve, d, Vector(0, 0, 1))`` at random parameters
  (Bézier, rational Bézier, B-spline bases); certified bound against the measured error; trimmed offsets of
  closed B-spline profiles against ``Part.Wire.makeOffset2D`` (Hausdorff distance) where OCC succeeds.
- bench: poles per tolerance against OCC's ``approximateBSpline(tol, 200, 3, 'C2')`` on the issue's cubic,
  time per output segment, certified bound against measured error.
"""

import numpy as np

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.offset import OffsetCurve, distance_to_curve
from cagd_wb.samples.offset import dented_profile

BENCH_POLES = np.array([[0, 0], [1, 2], [3, -1], [4, 1.0]])
BENCH_TOLS = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6)


def _fc():
    from cagd_wb.occ.freecad import import_freecad
    return import_freecad()


def _random_base(rng, kind):
    while True:
        if kind == "bspline":
            n = int(rng.integers(5, 9))
            pts = np.cumsum(rng.uniform(-1, 1, (n, 2)) + [1.0, 0.0], axis=0)
            inner = np.sort(rng.uniform(0.1, 0.9, n - 4))
            base = BSplineCurve(3, np.concatenate([[0] * 4, inner, [1] * 4]), pts)
        else:
            pts = rng.uniform(-3, 3, (4, 2))
            base = BezierCurve(pts, rng.uniform(0.5, 2.0, 4) if kind == "rational" else None)
        t = np.linspace(*(base.interval if kind != "bspline" else base.domain), 401)
        sp = np.linalg.norm(base.derivative(t), axis=1)
        if sp.min() > 0.05 * sp.max():
            return base


def _part_offset(base, d):
    FreeCAD, Part = _fc()
    from cagd_wb.occ import to_part
    return Part.OffsetCurve(to_part(base, three_d=True), d, FreeCAD.Vector(0, 0, 1))


def verify_offset_exact(rng):
    """Exact offset (8.2) equals Part.OffsetCurve at random parameters (1e-12)."""
    rows = []
    for kind in ("bezier", "rational", "bspline"):
        dev, cases = 0.0, 0
        for _ in range(10):
            base = _random_base(rng, kind)
            d = float(rng.uniform(-1.5, 1.5))
            oc = OffsetCurve(base, d)
            occ = _part_offset(base, d)
            a, b = oc.domain
            t = rng.uniform(a, b, 50)
            ours = oc.evaluate(t)
            theirs = np.array([[v.x, v.y] for v in (occ.value(float(x)) for x in t)])
            scale = max(1.0, np.abs(base.points).max())
            dev = max(dev, float(np.abs(ours - theirs).max()) / scale)
            cases += t.size
        rows.append({"capability": f"offset exact vs Part.OffsetCurve ({kind})", "cases": cases,
                     "max_dev": dev, "tol": 1e-12})
    return rows


def verify_offset_certified(rng):
    """Certified bound >= measured error and <= tol on random bases and the bench cubic."""
    worst_under, worst_over, cases = 0.0, 0.0, 0
    bases = [(BezierCurve(BENCH_POLES), 0.2), (BezierCurve(BENCH_POLES), 1.0)]
    bases += [(_random_base(rng, k), float(rng.uniform(-1, 1))) for k in ("bezier", "rational", "bspline")]
    for base, d in bases:
        oc = OffsetCurve(base, d)
        for tol in (1e-3, 1e-5):
            spline, bound = oc.approximate(tol)
            a, b = oc.domain
            t = np.linspace(a, b, 20001)
            measured = float(np.linalg.norm(spline.evaluate(t) - oc.evaluate(t), axis=1).max())
            worst_under = max(worst_under, measured - bound)
            worst_over = max(worst_over, bound / tol)
            cases += 1
    return [{"capability": "offset certified bound - measured error (>= 0 wanted)", "cases": cases,
             "max_dev": max(worst_under, 0.0), "tol": 0.0},
            {"capability": "offset certified bound / tol", "cases": cases, "max_dev": worst_over, "tol": 1.0}]


def hausdorff_to_shape(pieces, shape, samples=60):
    """Symmetric Hausdorff distance (sampled both ways) between core curves and a Part shape."""
    FreeCAD, Part = _fc()
    from cagd_wb.occ import to_edge
    ours = Part.Compound([to_edge(p) for p in pieces])
    dist = 0.0
    for p in pieces:
        for x in p.evaluate(np.linspace(*p.domain, samples)):
            v = Part.Vertex(FreeCAD.Vector(float(x[0]), float(x[1]), 0.0))
            dist = max(dist, v.distToShape(shape)[0])
    for e in shape.Edges:
        for x in e.discretize(samples):
            dist = max(dist, Part.Vertex(x).distToShape(ours)[0])
    return dist


def _distance_error(points, bases, radius):
    return max(abs(min(distance_to_curve(b, p) for b in bases) - radius) for p in points)


def verify_offset_trimmed(rng):
    """Trimmed offsets of a closed dented profile against makeOffset2D (Hausdorff), and where OCC fails.

    makeOffset2D succeeds when it returns a shape whose points lie at |d| from the profile (within 1e-3);
    where loops are trimmed it sometimes returns a shape with points nearer than |d| (gouging): that
    counts as a failure of OCC, and there our pieces must exist and lie at |d| within tol.
    """
    _, Part = _fc()
    from cagd_wb.occ import to_edge
    base = dented_profile(float(rng.uniform(0.9, 1.2)))
    wire = Part.Wire([to_edge(base)])
    ours_err, occ_err, haus, cases, failed_occ, ours_ok = 0.0, 0.0, 0.0, 0, 0, 0
    tol = 1e-4
    for d in (0.5, -0.5, -1.0, -1.5):
        pieces, _ = OffsetCurve(base, d).trimmed(tol)
        pts = np.vstack([p.evaluate(np.linspace(*p.domain, 40)) for p in pieces]) if pieces else np.zeros((0, 2))
        ours_err = max(ours_err, _distance_error(pts, [base], abs(d)) if len(pts) else np.inf)
        try:
            occ = wire.makeOffset2D(d, 0, False, False, False)
        except Exception:  # OCC cannot offset this profile at this distance
            failed_occ += 1
            ours_ok += int(len(pieces) > 0)
            continue
        opts = np.array([[v.x, v.y] for e in occ.Edges for v in e.discretize(20)])
        oerr = _distance_error(opts, [base], abs(d))
        if oerr > 1e-3:  # OCC returned a shape, but not the offset (points nearer than |d| or farther)
            failed_occ += 1
            ours_ok += int(len(pieces) > 0)
            occ_err = max(occ_err, oerr)
            continue
        haus = max(haus, hausdorff_to_shape(pieces, occ))
        cases += 1
    rows = [{"capability": "offset trimmed: distance to profile - |d| (ours)", "cases": 4, "max_dev": ours_err,
             "tol": tol},
            {"capability": "offset trimmed vs makeOffset2D where OCC succeeds (Hausdorff)", "cases": cases,
             "max_dev": haus, "tol": 1e-3}]
    if failed_occ:
        rows.append({"capability": f"offset trimmed where makeOffset2D fails or is off by {occ_err:.2g} "
                                   "(ours missing)", "cases": failed_occ,
                     "max_dev": float(failed_occ - ours_ok), "tol": 0.0})
    return rows


def bench_offset(quick):
    """Poles per tolerance, time per output segment and certified bound vs measured error, against OCC."""
    FreeCAD, Part = _fc()
    from cagd_wb.checks._timing import median_time
    base = BezierCurve(BENCH_POLES)
    oc = OffsetCurve(base, 0.2)
    occ = _part_offset(base, 0.2)
    rows = []
    tols = BENCH_TOLS[::2] if quick else BENCH_TOLS
    t = np.linspace(0, 1, 20001)
    for tol in tols:
        spline, bound = oc.approximate(tol)
        theirs = occ.approximateBSpline(tol, 200, 3, "C2")
        rows.append({"benchmark": f"offset poles at tol {tol:g} (cubic, d = 0.2)", "ours": spline.points.shape[0],
                     "peer": theirs.NbPoles, "peer_name": "OCC approximateBSpline C2", "unit": "poles",
                     "higher_is_better": False})
        repeats = 3 if quick else 5
        # A fresh OffsetCurve per call: approximate() keeps its result on the (immutable) object.
        ours_t = median_time(lambda: OffsetCurve(base, 0.2).approximate(tol), repeats=repeats, min_time=0.0)
        occ_t = median_time(lambda: occ.approximateBSpline(tol, 200, 3, "C2"), repeats=repeats, min_time=0.01)
        ours_seg = len(spline.to_bezier())
        occ_seg = theirs.NbKnots - 1
        rows.append({"benchmark": f"offset time per output segment at tol {tol:g}", "ours": ours_t / ours_seg,
                     "peer": occ_t / occ_seg, "peer_name": "OCC approximateBSpline C2", "unit": "s/segment",
                     "higher_is_better": False,
                     "note": "ours includes the interval certification; OCC's error is an estimate"})
        measured = float(np.linalg.norm(spline.evaluate(t) - oc.evaluate(t), axis=1).max())
        rows.append({"benchmark": f"offset certified bound vs measured error at tol {tol:g}", "ours": bound,
                     "peer": measured, "peer_name": "measured error (20001 samples)", "unit": "distance",
                     "higher_is_better": False,
                     "note": "ratio = measured / bound: <= 1 means the bound holds"})
    rows += _bench_recompute(quick)
    return rows


#: The interactive target of a recompute (issue 14): seconds a user accepts after an edit.
RECOMPUTE_TARGET = 0.3
#: The distances of the recompute rows: outward and inward of the 200-pole random walk, with loops.
RECOMPUTE_DISTANCES = (2.0, -3.0)


def edge_200(doc, poles=200, seed=1):
    """A Part::Feature with a planar cubic B-spline edge through a random walk of ``poles`` points (x in
    [0, 100], unit steps in y): the heavy edge of issue 14."""
    FreeCAD, Part = _fc()
    rng = np.random.default_rng(seed)
    x = np.linspace(0.0, 100.0, poles)
    y = np.cumsum(rng.normal(0.0, 1.0, poles))
    geom = Part.BSplineCurve()
    geom.buildFromPoles([FreeCAD.Vector(float(a), float(b), 0.0) for a, b in zip(x, y)], False, 3)
    obj = doc.addObject("Part::Feature", "OffsetEdge200")
    obj.Shape = geom.toShape()
    return obj


def _bench_recompute(quick):
    """``CAGD::Offset`` recompute (App side, this process) on a 200-pole edge after its Distance changed,
    at each of :data:`RECOMPUTE_DISTANCES` (trimmed, tol 1e-3): the median of alternating edits between
    the distance and a nearby one, so that every timed recompute does the whole work."""
    FreeCAD, Part = _fc()
    from cagd_wb.checks._timing import median_time
    from cagd_wb.features.offset import make_offset
    repeats = 1 if quick else 3
    rows = []
    doc = FreeCAD.newDocument("CagdBenchOffsetRecompute")
    try:
        edge = edge_200(doc)
        doc.recompute()
        off = make_offset(doc, (edge, "Edge1"), distance=RECOMPUTE_DISTANCES[0], tolerance=1e-3)
        doc.recompute()
        for d in RECOMPUTE_DISTANCES:
            state = {"up": False}

            def run(d=d):
                state["up"] = not state["up"]
                off.Distance = d * (1.0 + (1e-3 if state["up"] else 0.0))
                doc.recompute()
                if "Invalid" in off.State:
                    raise RuntimeError(f"the offset failed to recompute at distance {off.Distance}: {off.State}")
            seconds = median_time(run, repeats=repeats, min_time=0.0)
            rows.append({"benchmark": f"recompute: offset (trimmed, tol 1e-3) of a 200-pole edge, d = {d:g}",
                         "ours": seconds, "peer": RECOMPUTE_TARGET, "peer_name": "target 0.3 s", "unit": "s",
                         "higher_is_better": False, "note": f"{off.Poles} poles, {off.Status}"})
    finally:
        FreeCAD.closeDocument(doc.Name)
    return rows

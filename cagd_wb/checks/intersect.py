"""Entries of curve intersection (issue 7): ours against OCC's ``Geom2d`` intersector, speed against the peers.

- ``verify_intersect_occ``: random crossing pairs of degree 3, 5 and 10 (polynomial) and 3 (rational): every
  point OCC's ``BezierCurve2d.intersectCC`` finds, we find (same count), and our parameter equals OCC's
  ``parameter(point)`` of its point; the deviation is the largest parameter difference.
- ``verify_intersect_edges``: the feature's path (Part edges of every kind in a tilted plane, exact NURBS,
  the common plane, parameters back on each edge) against OCC's ``intersectCC`` and the edges' ``valueAt``.
- ``bench_intersect``: cubic, quintic and degree-10 pairs per second, our batch (:func:`intersect_batch`) against
  OCC's ``intersectCC`` and the PyPI ``bezier`` package's ``Curve.intersect`` (installed into a cache folder as a
  peer, never a dependency), same pairs, same run; rational cubic pairs against OCC; and the seed's Table 7.1
  redone: the time of each of our four methods relative to Bézier clipping on the same pairs.
- ``bench_intersect`` also times the ``CAGD_Intersect`` recompute on two 200-pole B-spline edges (against issue
  14's 0.3 s) and our :func:`intersections` of those curves against OCC's ``intersectCC``.
"""
import os
import subprocess
import sys
import time

import numpy as np

from cagd_wb.checks._timing import median_time
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.intersect import intersect, intersect_batch, intersections
from cagd_wb.occ.freecad import import_freecad

TOL = 1e-10


def crossing_pairs(rng, count, n, rational=False):
    """``count`` random pairs of degree n that cross: one runs left to right, the other bottom to top.

    Returns ``(P, Q, wP, wQ)`` with control points ``(count, n+1, 2)`` and weights (None when polynomial).
    """
    x = np.linspace(0, 1, n + 1)
    P = np.stack([np.broadcast_to(x, (count, n + 1)), rng.uniform(-0.5, 0.5, (count, n + 1))], axis=2)
    Q = np.stack([rng.uniform(0, 1, (count, n + 1)), np.broadcast_to(x - 0.5, (count, n + 1))], axis=2)
    P = P + rng.normal(0, 0.05, P.shape)
    Q = Q + rng.normal(0, 0.05, Q.shape)
    if not rational:
        return P, Q, None, None
    return P, Q, rng.uniform(0.5, 2.0, (count, n + 1)), rng.uniform(0.5, 2.0, (count, n + 1))


def occ_curve(points, weights=None):
    """A ``Part.Geom2d.BezierCurve2d`` with these poles (and weights)."""
    FreeCAD, Part = import_freecad()
    c = Part.Geom2d.BezierCurve2d()
    c.setPoles([FreeCAD.Base.Vector2d(float(x), float(y)) for x, y in points])
    if weights is not None:
        for i, w in enumerate(weights):
            c.setWeight(i + 1, float(w))  # OCC counts from 1
    return c


def occ_parameters(a, b):
    """OCC's answer for one pair: ``(s, t)`` of every point ``a.intersectCC(b)`` returns, sorted by s."""
    pts = a.intersectCC(b)
    out = sorted((a.parameter(p), b.parameter(p)) for p in pts)
    return np.array(out).reshape(-1, 2)


def compare_with_occ(P, Q, wP=None, wQ=None):
    """``(cases, count_mismatches, max_param_dev)`` of :func:`intersect_batch` against OCC on the pairs."""
    pid, prm = intersect_batch(P, Q, wP, wQ)
    bad, worst = 0, 0.0
    for k in range(P.shape[0]):
        a = occ_curve(P[k], None if wP is None else wP[k])
        b = occ_curve(Q[k], None if wQ is None else wQ[k])
        ref = occ_parameters(a, b)
        mine = prm[pid == k]
        if ref.shape != mine.shape:
            # OCC's intersectCC misses a transversal crossing now and then in one argument order (seen at
            # degree 10, the point found with the curves swapped): ask it the other way round too.
            swapped = occ_parameters(b, a)[:, ::-1]
            ref = swapped[np.argsort(swapped[:, 0])] if swapped.size else swapped
        if ref.shape != mine.shape:
            bad += 1
            continue
        if ref.size:
            worst = max(worst, float(np.abs(ref - mine).max()))
    return P.shape[0], bad, worst


def verify_intersect_occ(rng):
    rows = []
    for n, rational, count in ((3, False, 200), (5, False, 100), (10, False, 40), (3, True, 100)):
        P, Q, wP, wQ = crossing_pairs(rng, count, n, rational)
        cases, bad, worst = compare_with_occ(P, Q, wP, wQ)
        label = f"intersect vs OCC intersectCC, degree {n}{' rational' if rational else ''} (param)"
        rows.append({"capability": label, "cases": cases, "max_dev": np.inf if bad else worst, "tol": TOL})
        if bad:
            rows[-1]["error"] = f"{bad} pairs with a different number of points"
    # The four methods agree with each other on the same pairs (no OCC needed, but same table).
    P, Q, _, _ = crossing_pairs(rng, 20, 3)
    worst, bad = 0.0, 0
    for p, q in zip(P, Q):
        ref = intersect(BezierCurve(p), BezierCurve(q))
        for m in ("subdivision", "interval", "implicit"):
            other = intersect(BezierCurve(p), BezierCurve(q), method=m)
            if other.shape != ref.shape:
                bad += 1
            elif ref.size:
                worst = max(worst, float(np.abs(other - ref).max()))
    rows.append({"capability": "intersect: four methods agree (degree 3, param)", "cases": 60,
                 "max_dev": np.inf if bad else worst, "tol": 1e-9})
    return rows


def random_edges(rng, count):
    """``count`` random planar edges in the box [0, 10]^2: segments, arcs of circles and ellipses, B-splines."""
    FreeCAD, Part = import_freecad()
    V = FreeCAD.Vector
    edges = []
    for i in range(count):
        kind = i % 4
        if kind == 0:
            a, b = rng.uniform(0, 10, (2, 2))
            edges.append(Part.LineSegment(V(*a, 0), V(*b, 0)).toShape())
        elif kind == 1:
            c = rng.uniform(3, 7, 2)
            t0 = rng.uniform(0, 6.2)
            edges.append(Part.ArcOfCircle(Part.Circle(V(*c, 0), V(0, 0, 1), rng.uniform(1, 4)), t0,
                                          t0 + rng.uniform(1, 5)).toShape())
        elif kind == 2:
            e = Part.Ellipse(V(*rng.uniform(3, 7, 2), 0), rng.uniform(2, 4), rng.uniform(0.5, 2))
            t0 = rng.uniform(0, 6.2)
            edges.append(Part.ArcOfEllipse(e, t0, t0 + rng.uniform(1, 5)).toShape())
        else:
            g = Part.BSplineCurve()
            g.buildFromPoles([V(*p, 0) for p in rng.uniform(0, 10, (6, 2))], False, 3)
            edges.append(g.toShape())
    return edges


def verify_intersect_edges(rng):
    """The feature's path: Part edges (segments, arcs, conics, B-splines) in a tilted plane, converted exactly
    (``toNurbs``), intersected in their plane, parameters mapped back to each edge; against OCC's intersectCC
    on the same 2-D curves (same count, distance of the points in mm) and the edges' own ``valueAt``."""
    FreeCAD, Part = import_freecad()
    from cagd_wb.features.intersect import common_plane, intersect_edges, occ_points, to_plane
    from cagd_wb.occ.shapes import edge_nurbs
    place = FreeCAD.Placement(FreeCAD.Vector(5, -3, 2), FreeCAD.Rotation(FreeCAD.Vector(1, 2, 3), 37))
    pairs, bad, worst, on_edge = 0, 0, 0.0, 0.0
    for k in range(12):
        edges = random_edges(rng, 4)
        for e in edges:  # moved geometry, or a located shape (as a sketch's edges are)
            if k % 2:
                e.Placement = place
        if k % 2 == 0:
            edges = [e.transformGeometry(place.toMatrix()).Edges[0] for e in edges]
        for i in range(4):
            for j in range(i + 1, 4):
                pair = [(f"e{i}", edges[i]), (f"e{j}", edges[j])]
                res = intersect_edges(pair, with_occ=False)
                curves = [edge_nurbs(e) for _, e in pair]
                origin, axes = common_plane(curves)
                flat = [to_plane(c, origin, axes) for c in curves]
                ref = occ_points(*flat)
                if ref.shape[0] != len(res["points"]):
                    ref = occ_points(flat[1], flat[0])  # OCC misses a crossing in one order now and then
                pairs += 1
                mine = np.array([(np.asarray(p) - origin) @ axes.T for p in res["points"]]).reshape(-1, 2)
                if ref.shape[0] != mine.shape[0] or any(res["tangent"]):
                    bad += ref.shape[0] != mine.shape[0]
                    continue
                for q in ref:
                    worst = max(worst, float(np.hypot(*(mine - q).T).min()))
                for p, s, t in zip(res["points"], res["s"], res["t"]):
                    v = FreeCAD.Vector(*map(float, p))
                    on_edge = max(on_edge, (edges[i].valueAt(s) - v).Length, (edges[j].valueAt(t) - v).Length)
    rows = [{"capability": "intersect edges (segments, arcs, conics, B-splines; tilted plane) vs OCC (mm)",
             "cases": pairs, "max_dev": np.inf if bad else worst, "tol": 1e-9},
            {"capability": "intersect edges: both parameters land on the edges (valueAt, mm)", "cases": pairs,
             "max_dev": on_edge, "tol": 1e-9}]
    if bad:
        rows[0]["error"] = f"{bad} pairs with a different number of points"
    return rows


# --- the bezier peer ------------------------------------------------------------------------------
def peer_dir():
    base = os.environ.get("CAGD_PEER_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "cagd_wb", "peers")
    return os.path.join(base, "bezier")


def load_bezier_peer():
    """Import PyPI's ``bezier`` from the bench's own folder, installing it there first if needed (or None).

    ``pip install --no-deps --target DIR bezier`` with this interpreter: the system numpy stays in charge (the
    folder is appended to ``sys.path``), and nothing of the workbench depends on it.
    """
    folder = peer_dir()
    if not os.path.isdir(os.path.join(folder, "bezier")):
        os.makedirs(folder, exist_ok=True)
        cmd = [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target", folder, "bezier"]
        try:
            subprocess.run(cmd, check=True, timeout=600, capture_output=True)
        except (OSError, subprocess.SubprocessError) as exc:
            print(f"# bezier peer not available: {exc}", file=sys.stderr)
            return None
    if folder not in sys.path:
        sys.path.append(folder)
    try:
        import bezier
    except ImportError as exc:
        print(f"# bezier peer not importable: {exc}", file=sys.stderr)
        return None
    return bezier


def interleaved_medians(fns, repeats):
    """Median time of each function of ``fns``, their runs interleaved (a, b, c, a, b, c, ...): on a shared
    machine a burst of load then hits every contender alike instead of one of them."""
    samples = [[] for _ in fns]
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            samples[i].append(median_time(fn, repeats=1, min_time=0.0))
    return [sorted(x)[len(x) // 2] for x in samples]


def bench_intersect(quick):
    rng = np.random.default_rng(7)
    bez = load_bezier_peer()
    rows = []
    repeats = 3 if quick else 7
    for n in (3, 5, 10):
        count = (1000 if quick else 4000) if n < 10 else (400 if quick else 1500)
        P, Q, _, _ = crossing_pairs(rng, count, n)
        A = [occ_curve(p) for p in P]
        B = [occ_curve(q) for q in Q]
        fns = [lambda: intersect_batch(P, Q), lambda: [a.intersectCC(b) for a, b in zip(A, B)]]
        if bez is not None:
            C1 = [bez.Curve(np.asfortranarray(p.T), degree=n) for p in P]
            C2 = [bez.Curve(np.asfortranarray(q.T), degree=n) for q in Q]
            fns.append(lambda: [c1.intersect(c2) for c1, c2 in zip(C1, C2)])
        times = interleaved_medians(fns, repeats)
        t_ours, t_occ = times[0], times[1]
        note = f"{count} random crossing pairs, batch; median of {repeats} interleaved runs"
        rows.append({"benchmark": f"intersect degree {n}", "ours": count / t_ours, "peer": count / t_occ,
                     "peer_name": "OCC Geom2d intersectCC", "unit": "pairs/s", "higher_is_better": True,
                     "note": note})
        if bez is not None:
            t_bez = times[2]
            rows.append({"benchmark": f"intersect degree {n}", "ours": count / t_ours, "peer": count / t_bez,
                         "peer_name": f"PyPI bezier {bez.__version__} Curve.intersect", "unit": "pairs/s",
                         "higher_is_better": True, "note": note})
    rows.append(_bench_rational(rng, quick, repeats))
    rows += _bench_recompute(quick)
    rows += _table_7_1(rng, quick)
    return rows


#: Issue 14's bound on an interactive recompute, seconds.
RECOMPUTE_TARGET = 0.3


def long_edges(n=200):
    """Two planar cubic B-spline edges of ``n`` poles each over x in [0, 100] (waves 5 sin(x/3) and
    4 cos(x/2.3) + 1/2 as control polygons) that cross 11 times: the interactive case of issue 14."""
    FreeCAD, Part = import_freecad()
    V = FreeCAD.Vector
    x = np.linspace(0, 100, n)
    out = []
    for y in (5 * np.sin(x / 3.0), 4 * np.cos(x / 2.3) + 0.5):
        g = Part.BSplineCurve()
        g.buildFromPoles([V(float(a), float(b), 0) for a, b in zip(x, y)], False, 3)
        out.append(g.toShape())
    return out


def _bench_recompute(quick):
    """``CAGD_Intersect`` on two 200-pole edges: ``doc.recompute()`` after touching the feature (App side, this
    process) against issue 14's 0.3 s; and the same two curves through :func:`intersections` against OCC's
    ``Geom2d`` ``intersectCC`` (both give every crossing; the feature runs that OCC call too, as a cross-check)."""
    FreeCAD, _ = import_freecad()
    from cagd_wb.features.intersect import common_plane, make_intersect, to_plane
    from cagd_wb.occ import to_part
    from cagd_wb.occ.shapes import edge_nurbs
    repeats = 5 if quick else 9
    doc = FreeCAD.newDocument("CagdBenchIntersect")
    try:
        ea, eb = long_edges(200)
        fa, fb = doc.addObject("Part::Feature", "A"), doc.addObject("Part::Feature", "B")
        fa.Shape, fb.Shape = ea, eb
        obj = make_intersect(doc, [(fa, ["Edge1"]), (fb, ["Edge1"])])
        doc.recompute()

        walls, cpus = [], []
        for _ in range(repeats):  # wall time (the row) and CPU time (the note: the share the load leaves us)
            obj.touch()
            w, c = time.perf_counter(), time.process_time()
            doc.recompute()
            walls.append(time.perf_counter() - w)
            cpus.append(time.process_time() - c)
        t_rec, c_rec = sorted(walls)[repeats // 2], sorted(cpus)[repeats // 2]
        count = int(obj.Count)
        curves = [edge_nurbs(e) for e in (ea, eb)]
        origin, axes = common_plane(curves)
        flat = [to_plane(c, origin, axes) for c in curves]
        ga, gb = to_part(flat[0]), to_part(flat[1])
        t_ours, t_occ = interleaved_medians([lambda: intersections(*flat), lambda: ga.intersectCC(gb)], repeats)
        n_occ = len(ga.intersectCC(gb))
    finally:
        FreeCAD.closeDocument(doc.Name)
    note = (f"two planar cubic B-spline edges of 200 poles, {count} crossings; median of {repeats}; CPU time "
            f"{c_rec:.3f} s")
    return [{"benchmark": "CAGD_Intersect recompute, two 200-pole edges", "ours": t_rec, "peer": RECOMPUTE_TARGET,
             "peer_name": "issue 14 target", "unit": "s", "higher_is_better": False, "note": note},
            {"benchmark": "intersections of two 200-pole B-splines", "ours": t_ours, "peer": t_occ,
             "peer_name": "OCC Geom2d intersectCC", "unit": "s", "higher_is_better": False,
             "note": f"{count} crossings (OCC {n_occ}); same curves; median of {repeats} interleaved runs"}]


def _bench_rational(rng, quick, repeats):
    """Rational cubic pairs (weights in [0.5, 2]): our batch (the homogeneous clip engine) against OCC."""
    count = 500 if quick else 2000
    P, Q, wP, wQ = crossing_pairs(rng, count, 3, rational=True)
    A = [occ_curve(p, w) for p, w in zip(P, wP)]
    B = [occ_curve(q, w) for q, w in zip(Q, wQ)]
    t_ours, t_occ = interleaved_medians([lambda: intersect_batch(P, Q, wP, wQ),
                                         lambda: [a.intersectCC(b) for a, b in zip(A, B)]], repeats)
    return {"benchmark": "intersect rational degree 3", "ours": count / t_ours, "peer": count / t_occ,
            "peer_name": "OCC Geom2d intersectCC", "unit": "pairs/s", "higher_is_better": True,
            "note": f"{count} random rational crossing pairs, batch; median of {repeats} interleaved runs"}


def _table_7_1(rng, quick):
    """Table 7.1 redone: each method's time relative to Bézier clipping, same pairs (curves one at a time)."""
    rows = []
    count = 6 if quick else 20
    for example, n in ((1, 3), (2, 3), (3, 5), (4, 10)):
        P, Q, _, _ = crossing_pairs(rng, count, n)
        curves = [(BezierCurve(p), BezierCurve(q)) for p, q in zip(P, Q)]

        def run(method):
            return lambda: [intersect(a, b, method=method) for a, b in curves]
        t_clip = median_time(run("clip"), repeats=3, min_time=0.0)
        for method in ("implicit", "interval", "subdivision"):
            if method == "implicit" and n > 5:
                continue  # "na" in the seed's table: unreliable beyond degree 5
            t = median_time(run(method), repeats=3, min_time=0.0)
            rows.append({"benchmark": f"Table 7.1 example {example} (degree {n}): {method} time / clip time",
                         "ours": t_clip / count, "peer": t / count, "peer_name": f"our {method}", "unit": "s/pair",
                         "higher_is_better": False, "note": "ratio = relative time with clip = 1"})
    return rows

"""Entries of the interval capability (seed ch. 12-13).

- ``verify_interval_enclosure``: bands from :func:`cagd_wb.occ.interval_edges.approximate` around random curves
  (degree 1-15 Bézier, strongly rational, near-cusp, B-splines with C⁰ knots, circles, ellipses, lines)
  must hold OpenCASCADE's own samples ``edge.valueAt(t)`` at the same parameters: 10⁶ samples in all,
  the deviation is the largest distance of a sample outside its box (0 = no escape, the tolerance is 0).
  A second row checks every sampled box diagonal against tol (ratio <= 1).
- ``verify_interval_seed``: the seed's numbers (12.65), (12.66), (12.78)-(12.79), relative deviation.
- ``bench_interval``: interval de Casteljau evaluation of an interval Bézier curve, ours (numpy, outward
  rounding with nextafter) against ``mpmath.iv`` at 53-bit precision (also outward rounded: equal rigour),
  same curve, same parameters. mpmath ships with Debian (python3-mpmath; on Debian 13 FreeCAD pulls it in
  through sympy); it is a peer of the benchmark only, never a dependency of the workbench. When it is
  missing the bench installs it with pip into ``~/.cache/cagd-wb/bench-peers`` for itself and says so in
  the row's note (skipped, with the reason, when pip cannot).
"""
import math
import os

import numpy as np

from cagd_wb.checks._timing import median_time
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.interval import Arc, Interval, IntervalBezier, approximate, hermite_quartic, iv_e, iv_pi
from cagd_wb.occ import to_part
from cagd_wb.occ.freecad import import_freecad
from cagd_wb.occ.interval_edges import approximate as approximate_edge
from cagd_wb.occ.interval_edges import certifiable_tol

#: Total OCC samples the enclosure entry draws (the goal: zero escapes in 10^6).
SAMPLES = 1_000_000


def _vec(FreeCAD, p):
    return FreeCAD.Vector(*map(float, p))


def random_edges(rng):
    """``[(name, edge)]``: the adversarial and ordinary curves of the enclosure check, as Part edges."""
    FreeCAD, Part = import_freecad()
    out = []
    for n in (1, 2, 3, 5, 8, 12, 15):
        out.append((f"Bézier degree {n}", BezierCurve(rng.uniform(-10, 10, (n + 1, 3)))))
    out.append(("Bézier degree 15 (2-D)", BezierCurve(rng.normal(size=(16, 2)))))
    out.append(("rational degree 4, weights 0.05..300",
                BezierCurve(rng.normal(size=(5, 3)) * 5, [1.0, 300.0, 0.05, 200.0, 1.0])))
    out.append(("rational degree 9, random weights",
                BezierCurve(rng.normal(size=(10, 3)), rng.uniform(0.02, 50.0, 10))))
    cusp = np.array([[0, 0, 0], [4, 4, 0], [4 + 1e-9, 4 - 1e-9, 0], [0, 1e-3, 0]])
    out.append(("near-cusp cubic (hodograph ~ 0)", BezierCurve(cusp)))
    out.append(("stalled start (P0 = P1 = P2)", BezierCurve([[0, 0, 0], [0, 0, 0], [0, 0, 0], [3, 1, 2.0]])))
    kn = np.concatenate([[0] * 4, [0.2, 0.2, 0.2, 0.45, 0.7], [1] * 4])
    out.append(("cubic B-spline with a C0 knot", BSplineCurve(3, kn, rng.uniform(-5, 5, (9, 3)))))
    kn5 = np.concatenate([[0] * 6, [0.3, 0.5, 0.5, 0.8], [1] * 6])
    out.append(("rational quintic B-spline", BSplineCurve(5, kn5, rng.uniform(-5, 5, (10, 3)),
                                                          rng.uniform(0.1, 10, 10))))
    edges = [(name, to_part(c, three_d=True).toShape()) for name, c in out]
    placement = FreeCAD.Placement(_vec(FreeCAD, rng.uniform(-5, 5, 3)),
                                  FreeCAD.Rotation(*map(float, rng.uniform(-90, 90, 3))))
    circle = Part.makeCircle(float(rng.uniform(0.5, 20)), _vec(FreeCAD, rng.uniform(-5, 5, 3)),
                             _vec(FreeCAD, rng.normal(size=3)), 0.0, float(rng.uniform(30, 360)))
    circle.Placement = placement
    edges.append(("placed circular arc", circle))
    edges.append(("ellipse", Part.Ellipse(_vec(FreeCAD, [1, 2, 0]), 7.0, 2.0).toShape()))
    edges.append(("line", Part.makeLine(_vec(FreeCAD, rng.uniform(-9, 9, 3)), _vec(FreeCAD, rng.uniform(-9, 9, 3)))))
    interp = Part.BSplineCurve()
    interp.interpolate([_vec(FreeCAD, p) for p in rng.uniform(-10, 10, (12, 3))])
    edges.append(("interpolating B-spline, trimmed", Part.Edge(interp, 0.1, 0.9)))
    return edges


def _edge_points(edge, t):
    return np.array([[p.x, p.y, p.z] for p in map(edge.valueAt, map(float, t))])


def verify_interval_enclosure(rng, samples=SAMPLES):
    edges = random_edges(rng)
    per = samples // len(edges) + 1
    worst_out, worst_ratio, total, cases = 0.0, 0.0, 0, 0
    for name, edge in edges:
        size = max(1.0, max(abs(edge.BoundBox.XMin), abs(edge.BoundBox.XMax), abs(edge.BoundBox.YMin),
                            abs(edge.BoundBox.YMax), abs(edge.BoundBox.ZMin), abs(edge.BoundBox.ZMax)))
        # From twice the certifiable floor (degree-15 edges can't go to 1e-7 of their size) up to 1e-2.
        floor = 2.0 * certifiable_tol(edge)
        tol = float(10.0 ** rng.uniform(np.log10(max(size * 1e-7, floor)), np.log10(max(size * 1e-2, 2 * floor))))
        band = approximate_edge(edge, tol)
        a, b = edge.ParameterRange
        t = np.concatenate([rng.uniform(a, b, per - len(band.nodes)), band.nodes])
        pts = _edge_points(edge, t)
        worst_out = max(worst_out, float(band.excess(pts, t).max()))
        lo, hi = band.evaluate(t)
        worst_ratio = max(worst_ratio, float(np.linalg.norm(hi - lo, axis=1).max() / tol), band.max_width() / tol)
        total += t.size
        cases += 1
    return [{"capability": f"interval.enclosure of {total} OCC samples (distance outside the box)",
             "cases": cases, "max_dev": worst_out, "tol": 0.0},
            {"capability": "interval.box diagonal / tol", "cases": cases, "max_dev": worst_ratio, "tol": 1.0}]


def verify_interval_seed(rng):
    e, pi = iv_e(), iv_pi()
    w1 = hermite_quartic(1.0, 1.0, e, e, Interval(1.0).hull(e)).width()[0]
    w2 = hermite_quartic(0.0, pi / 2, 1.0, 0.0, Interval(0.0).hull(pi ** 4 / 16)).width()[0]
    ib = approximate(Arc([0.0, 0.0], 1.0, 0.0, math.pi / 2), 0.03).pieces[0][2]
    bound = 6 * (ib.hi[2, 0] - ib.lo[2, 0]) / 2 / 16
    devs = [abs(w1 / ((math.e - 1) / 720) - 1), abs(w2 / (math.pi ** 4 / 11520) - 1),
            abs(round(bound, 4) - 0.0079) / 0.0079]
    return [{"capability": "interval.seed (12.65) (12.66) (12.79) relative deviation", "cases": 3,
             "max_dev": float(max(devs)), "tol": 1e-9}]


PEER_DIR = os.path.join(os.path.expanduser("~"), ".cache", "cagd-wb", "bench-peers")


def _mpmath_iv():
    """``(mpmath.iv, note)``. When mpmath is missing it is installed with pip into a private folder used only by
    this benchmark (never a dependency of the workbench), and the note says so; ``(None, reason)`` otherwise."""
    try:
        from mpmath import iv
        import mpmath
        return iv, f"mpmath {mpmath.__version__} (already installed)"
    except ImportError:
        pass
    import subprocess
    import sys
    os.makedirs(PEER_DIR, exist_ok=True)
    cmd = [sys.executable, "-m", "pip", "install", "--quiet", "--target", PEER_DIR, "mpmath"]
    try:
        subprocess.run(cmd, check=True, timeout=300, capture_output=True)
    except (OSError, subprocess.SubprocessError) as exc:
        return None, f"mpmath missing and pip could not install it ({type(exc).__name__})"
    if PEER_DIR not in sys.path:
        sys.path.append(PEER_DIR)
    from mpmath import iv
    import mpmath
    return iv, f"mpmath {mpmath.__version__} installed by this bench into {PEER_DIR} (a peer only)"


def bench_interval(quick):
    iv, peer_note = _mpmath_iv()
    if iv is None:
        return [{"benchmark": "interval de Casteljau (skipped)", "ours": 1.0, "peer": 1.0,
                 "peer_name": "mpmath.iv (not available)", "unit": "boxes/s", "higher_is_better": True,
                 "note": peer_note}]
    rng = np.random.default_rng(0)
    reps = 3 if quick else 5
    return [_bench_evaluation(iv, rng, quick, reps, peer_note), _bench_band(iv, rng, reps)]


def _bench_evaluation(iv, rng, quick, reps, peer_note):
    """Evaluating a degree-7 interval Bézier curve: ours against mpmath.iv's de Casteljau (same rigour)."""
    n, dim = 7, 2
    c = rng.normal(size=(n + 1, dim))
    e = rng.uniform(0, 0.01, size=(n + 1, dim))
    ib = IntervalBezier(c - e, c + e)
    count = 200 if quick else 1000
    t = rng.uniform(0, 1, count)
    iv.prec = 53
    ctrl = [[iv.mpf([float(lo), float(hi)]) for lo, hi in zip(l, h)] for l, h in zip(ib.lo, ib.hi)]

    def peer():
        out = []
        for x in t:
            tt = iv.mpf(float(x))
            s = 1 - tt
            pts = ctrl
            for _ in range(n):
                pts = [[s * p + tt * q for p, q in zip(a, b)] for a, b in zip(pts[:-1], pts[1:])]
            out.append(pts[0])
        return out

    def ours():
        return ib.evaluate(t)

    # Same answers first (equal rigour: both enclose; ours evaluates the basis form (12.29)).
    ref = peer()
    lo, hi = ours()
    for k in range(min(count, 50)):
        for d in range(dim):
            a, b = float(ref[k][d].a), float(ref[k][d].b)
            assert lo[k, d] <= b and a <= hi[k, d], "enclosures disagree"
    tp = median_time(peer, repeats=reps, min_time=0.05)
    to = median_time(ours, repeats=reps, min_time=0.05)
    return {"benchmark": f"interval Bézier evaluation, degree {n}, {count} boxes", "ours": count / to,
            "peer": count / tp, "peer_name": "mpmath.iv (prec 53)", "unit": "boxes/s",
            "higher_is_better": True,
            "note": "both round outward on every operation; mpmath via de Casteljau (12.19); " + peer_note}


def _bench_band(iv, rng, reps):
    """Approximation throughput: certified quartic pieces per second (no peer computes this; mpmath.iv
    evaluating the same Hermite formula (12.77) per piece is the equal-rigour reference)."""
    curve = BezierCurve(rng.normal(size=(10, 2)))
    band = approximate(curve, 1e-6)
    nodes = band.nodes
    hod = [curve.points]
    for _ in range(4):
        hod.append(np.diff(hod[-1], axis=0) * (len(hod[-1]) - 1))

    def peer_hermite():
        # Per piece: P, P' at both ends by interval de Casteljau, [P''''] by interval hull, then (12.77).
        def ev(coefs, x):
            pts = [[iv.mpf(float(v)) for v in p] for p in coefs]
            for _ in range(len(pts) - 1):
                pts = [[(1 - x) * p + x * q for p, q in zip(a, b)] for a, b in zip(pts[:-1], pts[1:])]
            return pts[0]
        out = []
        for a, b in zip(nodes[:-1], nodes[1:]):
            xa, xb = iv.mpf(float(a)), iv.mpf(float(b))
            h = xb - xa
            p0, p1 = ev(hod[0], xa), ev(hod[0], xb)
            d0, d1 = ev(hod[1], xa), ev(hod[1], xb)
            d4 = ev(hod[4], iv.mpf([float(a), float(b)]))
            mid = [(u + v) / 2 + (h * du - h * dv) / 6 + h ** 4 * w / 144
                   for u, v, du, dv, w in zip(p0, p1, d0, d1, d4)]
            out.append(mid)
        return out

    def ours_approx():
        return approximate(curve, 1e-6)

    tp = median_time(peer_hermite, repeats=reps, min_time=0.05)
    to = median_time(ours_approx, repeats=reps, min_time=0.05)
    pieces = len(nodes) - 1
    return {"benchmark": f"certified quartic band, degree 9 Bézier, {pieces} pieces", "ours": pieces / to,
            "peer": pieces / tp, "peer_name": "mpmath.iv (12.77) per piece", "unit": "pieces/s",
            "higher_is_better": True,
            "note": "ours includes the search for the fewest pieces; the peer only evaluates (12.77) "
                    "on our nodes with a cruder [P''''] (interval de Casteljau on the parameter box)"}

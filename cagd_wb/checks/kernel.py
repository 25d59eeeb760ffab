"""Verify and bench entries of the Bézier / B-spline kernel against OCC (FreeCAD's Part)."""
import numpy as np

from cagd_wb.checks import occ_anchor
from cagd_wb.checks._timing import median_time
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface, clamped_knots
from cagd_wb.occ import from_part, to_part
from cagd_wb.occ.freecad import import_freecad


def _vec(v):
    return np.array([v.x, v.y, getattr(v, "z", 0.0)])


def _random_knots(rng, p, n):
    interior = np.sort(rng.random(n - p - 1))
    if p >= 2 and n - p - 1 >= 2 and rng.random() < 0.5:
        interior[1] = interior[0]  # a double knot now and then
    return clamped_knots(p, n, interior)


def _random_curve(rng, kind, dim=3):
    rational = rng.random() < 0.5
    if kind == "bezier":
        n = int(rng.integers(2, 12))
        w = rng.uniform(0.3, 3, n) if rational else None
        return BezierCurve(rng.uniform(-5, 5, (n, dim)), w)
    p = int(rng.integers(1, 6))
    n = int(rng.integers(p + 1, p + 10))
    w = rng.uniform(0.3, 3, n) if rational else None
    return BSplineCurve(p, _random_knots(rng, p, n), rng.uniform(-5, 5, (n, dim)), w)


def _random_surface(rng):
    pu, pv = int(rng.integers(1, 5)), int(rng.integers(1, 5))
    nu, nv = int(rng.integers(pu + 1, pu + 6)), int(rng.integers(pv + 1, pv + 6))
    w = rng.uniform(0.3, 3, (nu, nv)) if rng.random() < 0.5 else None
    return BSplineSurface(pu, pv, _random_knots(rng, pu, nu), _random_knots(rng, pv, nv),
                          rng.uniform(-5, 5, (nu, nv, 3)), w)


def _domain(c):
    return c.interval if isinstance(c, BezierCurve) else c.domain


def verify_curves(rng, cases=60):
    """Points, first and second derivatives and curvature of random curves, ours vs OCC (relative)."""
    rows = []
    for kind in ("bezier", "bspline"):
        dev_p = dev_d = dev_k = 0.0
        for _ in range(cases):
            c = _random_curve(rng, kind)
            g = to_part(c)
            a, b = _domain(c)
            t = a + (b - a) * rng.random(20)
            scale = 1 + np.abs(c.points).max()
            ref = np.array([_vec(g.value(float(x))) for x in t])
            dev_p = max(dev_p, np.abs(c.evaluate(t) - ref).max() / scale)
            d = c.derivatives(t, 2)
            ref1 = np.array([_vec(g.getD1(float(x))[1]) for x in t])
            ref2 = np.array([_vec(g.getD2(float(x))[2]) for x in t])
            dscale = scale * (1 + np.abs(ref2).max())
            dev_d = max(dev_d, np.abs(d[1] - ref1).max() / dscale, np.abs(d[2] - ref2).max() / dscale)
            kappa = np.abs(c.curvature(t))
            ref_k = np.array([g.curvature(float(x)) for x in t])
            dev_k = max(dev_k, np.max(np.abs(kappa - ref_k) / (1 + ref_k)))
        rows += [{"capability": f"{kind} curve points vs OCC value()", "cases": cases * 20, "max_dev": dev_p,
                  "tol": 1e-12},
                 {"capability": f"{kind} curve d1, d2 vs OCC getD1/getD2", "cases": cases * 20, "max_dev": dev_d,
                  "tol": 1e-11},
                 {"capability": f"{kind} curvature vs OCC curvature()", "cases": cases * 20, "max_dev": dev_k,
                  "tol": 1e-9}]
    return rows


def verify_surfaces(rng, cases=40):
    """B-spline and Bézier surface points and first partials, ours vs OCC."""
    dev_p = dev_d = dev_b = 0.0
    for _ in range(cases):
        s = _random_surface(rng)
        g = to_part(s)
        (a, b), (c, d) = s.domain
        u, v = a + (b - a) * rng.random(15), c + (d - c) * rng.random(15)
        scale = 1 + np.abs(s.points).max()
        ref = np.array([_vec(g.value(float(x), float(y))) for x, y in zip(u, v)])
        dev_p = max(dev_p, np.abs(s.evaluate(u, v) - ref).max() / scale)
        D = s.derivatives(u, v, 1)
        du = np.array([_vec(g.getDN(float(x), float(y), 1, 0)) for x, y in zip(u, v)])
        dv = np.array([_vec(g.getDN(float(x), float(y), 0, 1)) for x, y in zip(u, v)])
        dscale = scale * (1 + max(np.abs(du).max(), np.abs(dv).max()))
        dev_d = max(dev_d, np.abs(D[1, 0] - du).max() / dscale, np.abs(D[0, 1] - dv).max() / dscale)
        m, n = int(rng.integers(1, 6)), int(rng.integers(1, 6))
        bs = BezierSurface(rng.uniform(-5, 5, (m + 1, n + 1, 3)),
                           rng.uniform(0.3, 3, (m + 1, n + 1)) if rng.random() < 0.5 else None)
        gb = to_part(bs)
        s_, t_ = rng.random(10), rng.random(10)
        refb = np.array([_vec(gb.value(float(x), float(y))) for x, y in zip(s_, t_)])
        dev_b = max(dev_b, np.abs(bs.evaluate(s_, t_) - refb).max() / (1 + np.abs(bs.points).max()))
    return [{"capability": "B-spline surface points vs OCC value()", "cases": cases * 15, "max_dev": dev_p,
             "tol": 1e-12},
            {"capability": "B-spline surface partials vs OCC getDN", "cases": cases * 15, "max_dev": dev_d,
             "tol": 1e-11},
            {"capability": "Bézier surface points vs OCC value()", "cases": cases * 10, "max_dev": dev_b,
             "tol": 1e-12}]


def verify_operations(rng, cases=40):
    """Knot insertion, degree elevation, Bézier extraction and arc length against OCC's own operations."""
    _, Part = import_freecad()
    dev_ins = dev_elev = dev_ext = dev_len = dev_rt = 0.0
    for _ in range(cases):
        c = _random_curve(rng, "bspline")
        scale = 1 + np.abs(c.points).max()
        a, b = c.domain
        u = float(a + (b - a) * rng.uniform(0.05, 0.95))
        g = to_part(c)
        g.insertKnot(u, 1)
        dev_ins = max(dev_ins, np.abs(c.insert_knot(u).points - from_part(g).points).max() / scale)
        if c.degree < 6:
            g = to_part(c)
            g.increaseDegree(c.degree + 1)
            dev_elev = max(dev_elev, np.abs(c.elevate().points - from_part(g).points).max() / scale)
        ours = c.to_bezier()
        theirs = [from_part(x) for x in to_part(c).toBezier()]
        for o, th in zip(ours, theirs):
            dev_ext = max(dev_ext, np.abs(o.points - th.points).max() / scale)
        length = sum(piece.arc_length() for piece in ours)
        # OCC's default length() tolerance is loose (4.6e-6 relative seen); ask it for 1e-12.
        occ_len = to_part(c).length(a, b, 1e-12)
        dev_len = max(dev_len, abs(length - occ_len) / max(length, 1e-300))
        back = from_part(to_part(c))
        dev_rt = max(dev_rt, np.abs(back.points - c.points).max(), np.abs(back.knots - c.knots).max())
    return [{"capability": "knot insertion vs OCC insertKnot", "cases": cases, "max_dev": dev_ins, "tol": 1e-12},
            {"capability": "degree elevation vs OCC increaseDegree", "cases": cases, "max_dev": dev_elev,
             "tol": 1e-11},
            {"capability": "Bézier extraction vs OCC toBezier", "cases": cases, "max_dev": dev_ext, "tol": 1e-12},
            {"capability": "arc length vs OCC length(tol=1e-12) (relative)", "cases": cases, "max_dev": dev_len,
             "tol": 1e-11},
            {"capability": "to_part/from_part round trip", "cases": cases, "max_dev": dev_rt, "tol": 0.0}]


def _bench_surface(rng, n=20, rational=False):
    """The bench's bicubic ``n x n`` surface (the issue's 20 x 20), polynomial or rational."""
    w = rng.uniform(0.5, 2.0, (n, n)) if rational else None
    s = BSplineSurface(3, 3, clamped_knots(3, n), clamped_knots(3, n), rng.uniform(-5, 5, (n, n, 3)), w)
    return s, to_part(s)


def _anchor(kind, geom, params, ours_d0, repeats):
    """OCC's compiled D0/D1 loop on the same parameters: ``(d0_seconds, d1_seconds, None)`` or
    ``(None, None, reason)``. Its D0 points must equal ours to rounding, or the row is not comparable."""
    try:
        definition = (occ_anchor.curve_definition(geom) if kind == "curve" else occ_anchor.surface_definition(geom))
        got = occ_anchor.time_anchor(kind, definition, params, repeats=repeats)
    except occ_anchor.AnchorUnavailable as exc:
        return None, None, str(exc)
    scale = max(1.0, float(np.abs(ours_d0).max()))
    dev = float(np.abs(got["d0"] - ours_d0).max()) / scale
    if not dev <= 1e-12:  # both are backward stable evaluations of one polynomial: agreement to ~1e-15
        return None, None, f"OCC's points differ from ours by {dev:.1e} (relative)"
    return got["d0_seconds"], got["d1_seconds"], None


def _row(benchmark, count, t_ours, t_peer, peer_count, anchor_seconds, anchor_note):
    row = {"benchmark": benchmark, "ours": count / t_ours, "peer": peer_count / t_peer,
           "peer_name": "OCC value() per point", "unit": "points/s", "higher_is_better": True,
           "anchor_name": occ_anchor.PEER_NAME}
    if anchor_seconds is not None:
        row["anchor"] = count / anchor_seconds
    else:
        row["anchor_note"] = anchor_note
    return row


def bench_surface_evaluation(quick):
    """``BSplineSurface`` (bicubic 20x20) against OCC: C++ ``D0``/``D1`` loops (the anchor) and ``value()``
    per point from Python, on the same parameters in the same run."""
    rng = np.random.default_rng(7)
    s, g = _bench_surface(rng)
    sr, gr = _bench_surface(rng, rational=True)
    side = 300 if quick else 1000
    grid = np.linspace(0, 1, side)
    count = side * side
    reps = 3 if quick else 5
    t_grid = median_time(lambda: s.evaluate_grid(grid, grid), repeats=reps)
    scattered = 100_000 if quick else 1_000_000
    u, v = rng.random(scattered), rng.random(scattered)
    uv = np.column_stack([u, v])
    t_scat = median_time(lambda: s.evaluate(u, v), repeats=3)
    t_d1 = median_time(lambda: s.derivatives(u, v, 1), repeats=3)
    t_rat = median_time(lambda: sr.evaluate(u, v), repeats=3)
    # OCC's per-point rate from Python: value(u, v) in a loop on a sample of the same points.
    sample = 20_000 if quick else 100_000
    uu, vv = u[:sample].tolist(), v[:sample].tolist()
    t_occ = median_time(lambda: [g.value(a, b) for a, b in zip(uu, vv)], repeats=3, min_time=0.0)
    # D0+D1 from Python (Part.BSplineSurface has no getD1 on 0.20): value, getDN(1, 0), getDN(0, 1) per point.
    t_occ_d1 = median_time(lambda: [(g.value(a, b), g.getDN(a, b, 1, 0), g.getDN(a, b, 0, 1))
                                     for a, b in zip(uu, vv)], repeats=3, min_time=0.0)
    t_occ_rat = median_time(lambda: [gr.value(a, b) for a, b in zip(uu, vv)], repeats=3, min_time=0.0)
    gu, gv = np.meshgrid(grid, grid, indexing="ij")
    grid_uv = np.column_stack([gu.ravel(), gv.ravel()])
    a_grid, _, note_grid = _anchor("surface", s, grid_uv, s.evaluate_grid(grid, grid).reshape(-1, 3), 3)
    a_d0, a_d1, note = _anchor("surface", s, uv, s.evaluate(u, v), 3)
    a_rat, _, note_rat = _anchor("surface", sr, uv, sr.evaluate(u, v), 3)
    name = "B-spline surface (bicubic 20x20)"
    return [_row(f"{name} {side}x{side} grid", count, t_grid, t_occ, sample, a_grid, note_grid),
            _row(f"{name} {scattered} scattered D0", scattered, t_scat, t_occ, sample, a_d0, note),
            _row(f"{name} {scattered} scattered D0+D1", scattered, t_d1, t_occ_d1, sample, a_d1, note),
            _row(f"rational {name} {scattered} scattered D0", scattered, t_rat, t_occ_rat, sample, a_rat, note_rat)]


def bench_curve_evaluation(quick):
    """``BSplineCurve`` (cubic, 20 poles) ``evaluate`` and ``derivatives`` on a parameter array against OCC's
    C++ ``D0``/``D1`` loops and its per-point ``value()`` from Python.

    (OCC's ``discretize(Number=N)`` is no peer: it places points uniformly in arc length.)
    """
    rng = np.random.default_rng(8)
    c = BSplineCurve(3, clamped_knots(3, 20), rng.uniform(-5, 5, (20, 3)))
    g = to_part(c)
    count = 100_000 if quick else 1_000_000
    t = rng.random(count)
    t_d0 = median_time(lambda: c.evaluate(t), repeats=3)
    t_d1 = median_time(lambda: c.derivatives(t, 1), repeats=3)
    sample = t[:: max(1, count // 50_000)].tolist()
    t_occ = median_time(lambda: [g.value(x) for x in sample], repeats=3, min_time=0.0)
    t_occ_d1 = median_time(lambda: [g.getD1(x) for x in sample], repeats=3, min_time=0.0)
    a_d0, a_d1, note = _anchor("curve", c, t, c.evaluate(t), 3)
    name = f"cubic B-spline curve (20 poles), {count} parameters"
    return [_row(f"{name} D0", count, t_d0, t_occ, len(sample), a_d0, note),
            _row(f"{name} D0+D1", count, t_d1, t_occ_d1, len(sample), a_d1, note)]


_MEMORY_PROBE = """
import sys, tracemalloc
import numpy as np
from cagd_wb.core.bspline import BSplineSurface, clamped_knots
n = int(sys.argv[1])
rng = np.random.default_rng(7)
s = BSplineSurface(3, 3, clamped_knots(3, 20), clamped_knots(3, 20), rng.uniform(-5, 5, (20, 20, 3)))
s.evaluate(rng.random(1000), rng.random(1000))  # build the patch cache first
u, v = rng.random(n), rng.random(n)
tracemalloc.start()  # numpy reports its array buffers to tracemalloc
before = tracemalloc.get_traced_memory()[0]
out = s.evaluate(u, v)
peak = tracemalloc.get_traced_memory()[1]
print(peak - before, out.nbytes)
"""


def bench_surface_memory(quick):
    """Peak memory of ``BSplineSurface.evaluate`` on many scattered points, in a fresh process: the peak of
    the buffers allocated during the call (tracemalloc sees numpy's), output included, against twice the
    output array (the target: below it)."""
    import os
    import subprocess
    import sys
    n = 2_000_000 if quick else 10_000_000
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    done = subprocess.run([sys.executable, "-c", _MEMORY_PROBE, str(n)], capture_output=True, text=True,
                          cwd=root, timeout=600)
    if done.returncode != 0:
        raise RuntimeError(f"memory probe failed: {done.stderr.strip()[-200:]}")
    grown, out_bytes = (int(x) for x in done.stdout.split())
    return [{"benchmark": f"B-spline surface evaluate, {n} scattered points: peak memory growth",
             "ours": max(grown, 1) / 2 ** 20, "peer": 2 * out_bytes / 2 ** 20, "peer_name": "2x the output array",
             "unit": "MiB", "higher_is_better": False}]

"""Verify and bench entries of the Bézier / B-spline kernel against OCC (FreeCAD's Part)."""
import numpy as np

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


def _bench_surface(rng):
    s = BSplineSurface(3, 3, clamped_knots(3, 12), clamped_knots(3, 12), rng.uniform(-5, 5, (12, 12, 3)))
    return s, to_part(s)


def bench_surface_evaluation(quick):
    """``BSplineSurface`` on a grid and on scattered points against OCC's per-point ``value()`` from Python."""
    rng = np.random.default_rng(7)
    s, g = _bench_surface(rng)
    side = 300 if quick else 1000
    grid = np.linspace(0, 1, side)
    count = side * side
    t_grid = median_time(lambda: s.evaluate_grid(grid, grid), repeats=3 if quick else 5)
    scattered = 100_000 if quick else 1_000_000
    u, v = rng.random(scattered), rng.random(scattered)
    t_scat = median_time(lambda: s.evaluate(u, v), repeats=3)
    # OCC's per-point rate from Python: value(u, v) in a loop on a sample of the same points.
    sample = 20_000 if quick else 100_000
    uu, vv = u[:sample].tolist(), v[:sample].tolist()
    value = g.value
    t_occ = median_time(lambda: [value(a, b) for a, b in zip(uu, vv)], repeats=3, min_time=0.0)
    occ_rate = sample / t_occ
    return [{"benchmark": f"B-spline surface (bicubic 12x12) {side}x{side} grid", "ours": count / t_grid,
             "peer": occ_rate, "peer_name": "OCC value() per point", "unit": "points/s", "higher_is_better": True},
            {"benchmark": f"B-spline surface (bicubic 12x12) {scattered} scattered points", "ours": scattered / t_scat,
             "peer": occ_rate, "peer_name": "OCC value() per point", "unit": "points/s", "higher_is_better": True}]


def bench_curve_evaluation(quick):
    """``BSplineCurve.evaluate`` on a parameter array against OCC's per-point ``value()`` from Python.

    (OCC's ``discretize(Number=N)`` is no peer: it places points uniformly in arc length.)
    """
    rng = np.random.default_rng(8)
    c = BSplineCurve(3, clamped_knots(3, 20), rng.uniform(-5, 5, (20, 3)))
    g = to_part(c)
    count = 100_000 if quick else 1_000_000
    t = np.linspace(0, 1, count)
    t_ours = median_time(lambda: c.evaluate(t), repeats=3)
    sample = t[:: max(1, count // 50_000)].tolist()
    value = g.value
    t_occ = median_time(lambda: [value(x) for x in sample], repeats=3, min_time=0.0)
    return [{"benchmark": f"cubic B-spline curve, {count} parameters", "ours": count / t_ours,
             "peer": len(sample) / t_occ, "peer_name": "OCC value() per point", "unit": "points/s",
             "higher_is_better": True}]

"""Verify and bench entries of the curve toolkit (issue 17): fitting, knot removal, FFD, areas, against OCC."""
import time

import numpy as np

from cagd_wb.core import areas, fit, knot_removal
from cagd_wb.core.bezier import BezierCurve, circular_arc
from cagd_wb.core.bspline import BSplineCurve, clamped_knots
from cagd_wb.core.ffd import Lattice
from cagd_wb.occ import from_part, to_part
from cagd_wb.occ.freecad import import_freecad


def _vec(v):
    return np.array([v.x, v.y, v.z])


def _smooth_points(rng, m=200):
    """Points on a random smooth space curve (a few random harmonics), chord-parametrizable."""
    t = np.linspace(0, 1, m)
    f = rng.uniform(1, 6, (3, 2))
    ph = rng.uniform(0, 2 * np.pi, (3, 2))
    return np.stack([np.sin(f[i, 0] * t + ph[i, 0]) + 0.5 * np.cos(f[i, 1] * t + ph[i, 1]) + (i == 0) * 3 * t
                     for i in range(3)], axis=1)


def _occ_approximate(q, tol):
    FreeCAD, Part = import_freecad()
    c = Part.BSplineCurve()
    c.approximate(Points=[FreeCAD.Vector(*x) for x in q], DegMin=3, DegMax=3, Tolerance=tol, Continuity="C2",
                  ParamType="ChordLength")
    return c


def verify_fit(rng, cases=6):
    """fit.approximate: proven bound <= tol, OCC's evaluation of our curve within it, pole count vs OCC C2."""
    worst_bound, worst_occ, worst_poles = 0.0, 0.0, -np.inf
    for _ in range(cases):
        q = _smooth_points(rng)
        tol = float(10 ** rng.uniform(-5, -2))
        ours, bound, t = fit.approximate(q, tol, 3, "chord", feet=True)
        part = to_part(ours)
        occ_dev = max(float(np.linalg.norm(_vec(part.value(float(x))) - p)) for x, p in zip(t, q))
        worst_bound = max(worst_bound, bound / tol)
        # OCC's evaluation of our curve at the certified feet: the bound plus OCC's rounding (~1e-15 here).
        worst_occ = max(worst_occ, (occ_dev - bound) / tol)
        worst_poles = max(worst_poles, ours.points.shape[0] - _occ_approximate(q, tol).NbPoles)
    return [{"capability": "fit.approximate bound / tol (proven)", "cases": cases, "max_dev": worst_bound, "tol": 1.0},
            {"capability": "fit.approximate via OCC value(): (dist - bound) / tol", "cases": cases,
             "max_dev": worst_occ, "tol": 1e-9},
            {"capability": "fit.approximate poles - OCC approximate(C2) poles", "cases": cases,
             "max_dev": float(worst_poles), "tol": 0.0}]


def verify_knot_removal(rng, cases=10):
    """Removing an inserted knot: ours and OCC's removeKnot give the same control points."""
    worst = 0.0
    for _ in range(cases):
        p = int(rng.integers(2, 5))
        c = BSplineCurve(p, clamped_knots(p, p + 4), rng.uniform(-5, 5, (p + 4, 3)))
        u = float(rng.uniform(0.05, 0.95))
        if np.any(np.abs(c.knots - u) < 1e-3):
            continue
        d = c.insert_knot(u, 1)
        ours = d.remove_knot(u)
        part = to_part(d)
        i = part.getKnots().index(u) + 1
        if not part.removeKnot(i, part.getMultiplicities()[i - 1] - 1, 1e-9):
            worst = np.inf
            continue
        worst = max(worst, float(np.abs(from_part(part).points - ours.points).max()) / 6.0)
    return [{"capability": "knot_removal vs OCC removeKnot (rel.)", "cases": cases, "max_dev": worst, "tol": 1e-12}]


def verify_ffd(rng, cases=4):
    """FFD of OCC B-spline faces: exact composition, built in OCC, against deformed OCC samples."""
    FreeCAD, Part = import_freecad()
    worst = 0.0
    for _ in range(cases):
        grid = [[FreeCAD.Vector(i * 0.5, j * 0.5, float(rng.uniform(-0.3, 0.3))) for j in range(4)] for i in range(5)]
        s = Part.BSplineSurface()
        s.interpolate(grid)
        ours = from_part(s)
        pts = ours.points.reshape(-1, 3)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        lat = Lattice(lo - 0.1, np.diag(hi - lo + 0.2), (2, 2, 2))
        lat = lat.with_points(lat.points + 0.1 * rng.normal(size=lat.points.shape))
        g = to_part(lat.deform_surface(ours))
        (u0, u1), (v0, v1) = ours.domain
        for u, v in rng.uniform(size=(30, 2)):
            uu, vv = u0 + u * (u1 - u0), v0 + v * (v1 - v0)
            ref = lat.deform(_vec(s.value(uu, vv))[None])[0]
            worst = max(worst, float(np.abs(_vec(g.value(uu, vv)) - ref).max()))
    return [{"capability": "ffd exact face vs OCC-sampled deformation", "cases": cases, "max_dev": worst,
             "tol": 1e-12}]


def verify_areas(rng, cases=4):
    """Areas of disks made of rational arcs and a B-spline edge: ours (proven) vs OCC Face.Area (relative)."""
    FreeCAD, Part = import_freecad()
    worst = 0.0
    for _ in range(cases):
        c, r = rng.uniform(-1, 1, 2), float(rng.uniform(0.3, 2))
        arcs = [circular_arc(c, r, k * 2 * np.pi / 3, (k + 1) * 2 * np.pi / 3) for k in range(3)]
        props = areas.region_properties(arcs, 1e-12)
        face = Part.Face(Part.Wire([to_part(e, three_d=True).toShape() for e in arcs]))
        worst = max(worst, abs(face.Area - props.area) / props.area)
    # OCC's fixed-order quadrature: ~1e-9 on disks, ~2.5e-7 on B-spline-bounded faces (tests/occ/test_areas_occ.py).
    return [{"capability": "areas vs OCC Face.Area (rel.)", "cases": cases, "max_dev": worst, "tol": 1e-6}]


def bench_fit(quick):
    """fit.approximate against Part.BSplineCurve.approximate (degree 3, C2, same tol): poles and time."""
    rng = np.random.default_rng(17)
    q = _smooth_points(rng, 200 if quick else 1000)
    rows = []
    for tol in ((1e-3,) if quick else (1e-2, 1e-3, 1e-4, 1e-5)):
        t0 = time.perf_counter()
        ours, bound = fit.approximate(q, tol)
        t_ours = time.perf_counter() - t0
        t0 = time.perf_counter()
        occ = _occ_approximate(q, tol)
        t_occ = time.perf_counter() - t0
        note = f"our proven bound {bound:.3g} <= tol; OCC gives none"
        rows.append({"benchmark": f"fit {q.shape[0]} points, tol {tol:g}: poles", "ours": ours.points.shape[0],
                     "peer": occ.NbPoles, "peer_name": "OCC approximate C2", "unit": "poles",
                     "higher_is_better": False, "note": note})
        rows.append({"benchmark": f"fit {q.shape[0]} points, tol {tol:g}: time", "ours": t_ours, "peer": t_occ,
                     "peer_name": "OCC approximate C2", "unit": "s", "higher_is_better": False})
    return rows


def bench_areas(quick):
    """The seed's semicircle (§20.4): the proven hybrid area against Simpson's heuristic, time for tol."""
    semi = BezierCurve([[0, 0], [0, 1], [1, 1], [1, 0]], [1, 1 / 3, 1 / 3, 1])
    rows = []
    for tol in ((1e-6,) if quick else (1e-3, 1e-6)):
        res = {name: (val, bnd, sec) for name, val, bnd, sec in areas.compare_methods(semi, tol, repeats=1 if quick else 3)}
        for name in ("hybrid degree 8", "hybrid degree 6"):
            rows.append({"benchmark": f"semicircle area, tol {tol:g}: {name} (proven)", "ours": res[name][2],
                         "peer": res["simpson"][2], "peer_name": "Simpson (no bound)", "unit": "s",
                         "higher_is_better": False})
    return rows

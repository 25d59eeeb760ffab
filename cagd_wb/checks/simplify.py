"""T-spline simplification entries (issue 16): points kept against OCC's tensor-product knot removal.

- ``bump_surface(rng, n)`` (from :mod:`cagd_wb.samples.simplify`): a smooth ``n x n`` bicubic base (linear
  parametrization: control points at the Greville abscissae) with two small random Gaussian bumps.
- ``occ_knot_removal(surface, tol)``: OCC's peer, greedy ``removeUKnot``/``removeVKnot`` (multiplicity 0,
  the same tolerance) on the ``Part.BSplineSurface``, until no knot can go; returns the Part surface.
- ``bench_simplify``: per case, control points kept (ours / OCC / input), the proven bound against the
  error measured on a dense grid, and the time of ``TSpline.simplify``.
- ``verify_simplify``: the proven bound is >= the measured error (ok when the ratio measured / bound <= 1).
"""
import time

import numpy as np

from cagd_wb.occ.freecad import import_freecad
from cagd_wb.samples.simplify import bump_surface  # noqa: F401  (re-exported: the tests use it from here)


def occ_knot_removal(surface, tol):
    """OCC's greedy tensor-product knot removal at ``tol``: the reduced ``Part.BSplineSurface``."""
    from cagd_wb.occ import to_part
    import_freecad()
    geom = to_part(surface).copy()
    removed = True
    while removed:
        removed = False
        for k in range(geom.NbUKnots - 1, 1, -1):
            if geom.removeUKnot(k, 0, tol):
                removed = True
        for k in range(geom.NbVKnots - 1, 1, -1):
            if geom.removeVKnot(k, 0, tol):
                removed = True
    return geom


def measured_error(a, b, m=201):
    """Largest distance between two surfaces on the [0, 1]^2 grid of ``m x m`` parameters (a lower bound of
    the true error); ``a``, ``b`` have ``evaluate(s, t)``."""
    u = np.linspace(0.0, 1.0, m)
    s, t = (x.ravel() for x in np.meshgrid(u, u, indexing="ij"))
    return float(np.linalg.norm(a.evaluate(s, t) - b.evaluate(s, t), axis=1).max())


def _occ_error(surface, geom, m=101):
    u = np.linspace(0.0, 1.0, m)
    s, t = (x.ravel() for x in np.meshgrid(u, u, indexing="ij"))
    occ = np.array([[*geom.value(float(a), float(b))] for a, b in zip(s, t)])
    return float(np.linalg.norm(surface.evaluate(s, t) - occ, axis=1).max())


def _cases(quick):
    # seeds 5 and 6 are the hard cases (bumps on a diagonal: their refinement lines cross each other's region)
    return [(40, 1), (40, 2)] if quick else [(40, 1), (40, 2), (40, 3), (40, 5), (40, 6), (100, 4)]


def bench_simplify(quick):
    from cagd_wb.core.tspline.simplify import simplify_report
    rows = []
    for n, seed in _cases(quick):
        srf = bump_surface(np.random.default_rng(seed), n)
        tol = 1e-3 * float(np.sqrt(2.0))  # 1e-3 of the diagonal of the unit square
        t0, c0 = time.perf_counter(), time.process_time()
        r = simplify_report(srf, tol)
        ours_time, ours_cpu = time.perf_counter() - t0, time.process_time() - c0
        t0 = time.perf_counter()
        geom = occ_knot_removal(srf, tol)
        occ_time = time.perf_counter() - t0
        occ_points = geom.NbUPoles * geom.NbVPoles
        measured = measured_error(r.tspline, srf)
        note = (f"input {n * n} points; ours {r.tspline.count} ({r.tspline.count / (n * n):.1%}), OCC "
                f"{occ_points}; proven bound {r.bound:.3g} >= measured {measured:.3g} (tol {tol:.3g}); OCC's "
                f"measured error {_occ_error(srf, geom):.3g}; ours {ours_time:.2f} s ({ours_cpu:.2f} s CPU: the "
                f"machine is shared), OCC {occ_time:.2f} s")
        case = f"{n}x{n} bicubic, 2 bumps, seed {seed}"
        rows.append({"benchmark": f"simplify points kept, {case} (ours / OCC knot removal)",
                     "ours": float(r.tspline.count), "peer": float(occ_points), "peer_name": "OCC removeU/VKnot",
                     "unit": "points", "higher_is_better": False, "note": note})
        rows.append({"benchmark": f"simplify time, {case}", "ours": ours_time, "peer": occ_time,
                     "peer_name": "OCC removeU/VKnot", "unit": "s", "higher_is_better": False,
                     "note": "target <= 10 s for 40x40, <= 60 s for 100x100"})
    return rows


def verify_simplify(rng):
    from cagd_wb.core.tspline.simplify import simplify_report
    worst = 0.0
    cases = 0
    for _ in range(2):
        srf = bump_surface(rng, 20)
        r = simplify_report(srf, float(rng.uniform(1e-4, 1e-2)))
        worst = max(worst, measured_error(r.tspline, srf) / r.bound)
        cases += 1
    return [{"capability": "tspline.simplify measured error / proven bound", "cases": cases, "max_dev": worst,
             "tol": 1.0}]

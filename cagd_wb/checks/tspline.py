"""T-spline entries: evaluation against the equivalent Part.BSplineSurface, and the speed figures.

- ``verify_tspline``: random refined (rational) T-splines; ``evaluate`` and ``derivatives`` against OCC's
  ``value``/``getDN`` on ``to_part(ts.to_bspline())`` at random parameters, relative to the surface size.
- per Rhino sample ``.tsm`` in ``<repo>/../shared/data/tsm`` (when present): the T-spline's ``evaluate``
  against its exact B-spline patches (kernel) and against the Part faces of the sewn shell (OCC).
- ``bench_tspline``: points + first derivatives on a 1000 x 1000 grid and scattered points vs OCC's
  per-point loop from Python; one insertion into 10x10, 100x100, 300x300 meshes (random edge points, and the
  same mid-mesh insertion at every size) vs the 1 ms target; rebuilding the FreeCAD shape after moving one
  control point of a ~1000-point T-spline (the incremental patch shell) vs OCC's ``setPole`` + ``toShape``
  (+ ``Shell``) on the same B-spline surface, and the feature's ``move_point`` + ``execute``; timings are CPU
  time, median of several runs with the spread of the run medians in the note; control-point counts of the
  T-spline, of its B-spline faces and of the single all-lines-extended B-spline.
"""
import time

import numpy as np

from cagd_wb.checks._timing import median_time
from cagd_wb.occ.freecad import import_freecad

TOL = 1e-12


def verify_tspline(rng):
    from cagd_wb.core.tspline.samples import random_tspline
    from cagd_wb.occ import to_part
    worst = {"points": 0.0, "first derivatives": 0.0, "to_bspline vs evaluate": 0.0}
    cases = 0
    for k in range(6):
        ts = random_tspline(rng, int(rng.integers(4, 9)), int(rng.integers(4, 9)), int(rng.integers(1, 8)),
                            rational=bool(k % 2))
        bs = ts.to_bspline()
        geom = to_part(bs)
        (s0, s1), (t0, t1) = ts.domain()
        s, t = rng.uniform(s0, s1, 200), rng.uniform(t0, t1, 200)
        p, ds, dt = ts.derivatives(s, t)
        size = max(1.0, float(np.abs(p).max()))
        occ = np.array([[*geom.value(float(a), float(b))] for a, b in zip(s, t)])
        occ_s = np.array([[*geom.getDN(float(a), float(b), 1, 0)] for a, b in zip(s, t)])
        occ_t = np.array([[*geom.getDN(float(a), float(b), 0, 1)] for a, b in zip(s, t)])
        worst["points"] = max(worst["points"], float(np.abs(p - occ).max() / size))
        dsize = max(size, float(np.abs(occ_s).max()), float(np.abs(occ_t).max()))
        worst["first derivatives"] = max(worst["first derivatives"],
                                         float(max(np.abs(ds - occ_s).max(), np.abs(dt - occ_t).max()) / dsize))
        worst["to_bspline vs evaluate"] = max(worst["to_bspline vs evaluate"],
                                              float(np.abs(bs.evaluate(s, t) - p).max() / size))
        cases += 1
    tol = {"points": TOL, "first derivatives": TOL, "to_bspline vs evaluate": TOL}
    rows = [{"capability": f"tspline.{name} vs Part.BSplineSurface" if name != "to_bspline vs evaluate"
             else "tspline.to_bspline vs evaluate", "cases": cases, "max_dev": dev, "tol": tol[name]}
            for name, dev in worst.items()]
    rows.append(_verify_patch_shell(rng))
    rows.extend(verify_tsm_samples(rng))
    return rows


def tsm_samples():
    """Paths of the Rhino TS0200 sample files beside the checkout (``<repo>/../shared/data/tsm``)."""
    from pathlib import Path
    import cagd_wb
    folder = Path(cagd_wb.__file__).resolve().parents[1] / ".." / "shared" / "data" / "tsm"
    return sorted(folder.glob("*.tsm")) if folder.is_dir() else []


def verify_tsm_samples(rng):
    """Rows per sample: T-spline vs its B-spline patches, and vs the Part faces of the sewn shell."""
    from cagd_wb.core.tspline import TSpline
    from cagd_wb.features.tspline import sewn_shape
    rows = []
    for path in tsm_samples():
        ts = TSpline.load(path)
        size = max(1.0, float(np.abs(ts.control_points).max()))
        patches = ts.to_bspline_patches()
        kernel = occ = 0.0
        shape = sewn_shape([srf for srf, _, _ in patches])
        for srf, (s0, s1), (t0, t1) in patches:
            s, t = rng.uniform(s0, s1, 40), rng.uniform(t0, t1, 40)
            ref = ts.evaluate(s, t)
            kernel = max(kernel, float(np.abs(srf.evaluate(s, t) - ref).max() / size))
        for face in shape.Faces:
            surf = face.Surface
            u0, u1, v0, v1 = surf.bounds()
            s, t = rng.uniform(u0, u1, 40), rng.uniform(v0, v1, 40)
            got = np.array([[*surf.value(float(a), float(b))] for a, b in zip(s, t)])
            occ = max(occ, float(np.abs(got - ts.evaluate(s, t)).max() / size))
        label = f"tspline.{path.name} ({ts.count} grips, {len(patches)} faces)"
        rows.append({"capability": f"{label}: B-spline patches vs evaluate", "cases": len(patches),
                     "max_dev": kernel, "tol": TOL})
        rows.append({"capability": f"{label}: sewn Part faces vs evaluate", "cases": len(shape.Faces),
                     "max_dev": occ, "tol": TOL})
    return rows


def _verify_patch_shell(rng):
    """The feature's shape (sewn B-spline patches, each with only the knot lines its region needs): every
    Part face's ``value`` against the T-spline's ``evaluate`` at random parameters of the face."""
    from cagd_wb.core.tspline.samples import locally_refined, random_tspline
    from cagd_wb.features.tspline import tspline_shell
    worst, cases = 0.0, 0
    for k in range(4):
        ts = locally_refined(rng, int(rng.integers(10, 17)), 1 + k % 2, rational=bool(k % 2)) if k < 2 else \
            random_tspline(rng, int(rng.integers(4, 9)), int(rng.integers(4, 9)), 6, rational=bool(k % 2))
        size = max(1.0, float(np.abs(ts.control_points).max()))
        for face in tspline_shell(ts).Faces:
            surf = face.Surface
            u0, u1, v0, v1 = surf.bounds()
            s, t = rng.uniform(u0, u1, 100), rng.uniform(v0, v1, 100)
            occ = np.array([[*surf.value(float(a), float(b))] for a, b in zip(s, t)])
            worst = max(worst, float(np.abs(occ - ts.evaluate(s, t)).max() / size))
        cases += 1
    return {"capability": "tspline.B-spline patch shell (Part faces) vs evaluate", "cases": cases,
            "max_dev": worst, "tol": TOL}


def _grid_tspline(rng, n):
    """A refined T-spline of about n*n control points (a B-spline plus a few T-junctions)."""
    from cagd_wb.core.tspline import TSpline
    from cagd_wb.core.tspline.samples import edge_point, random_bspline
    ts = TSpline.from_bspline(random_bspline(rng, n, n, rational=False))
    for _ in range(3):
        ts = ts.insert([edge_point(rng, ts)])
    return ts


def bench_tspline(quick):
    from cagd_wb.occ import to_part
    rng = np.random.default_rng(7)
    rows = []
    ts = _grid_tspline(rng, 32)  # ~1000 control points
    geom = to_part(ts.to_bspline())
    m = 300 if quick else 1000
    g = np.linspace(0, 1, m)
    ts.evaluate_grid(g[:10], g[:10], 1)  # build the extraction once (cached per topology)
    t_grid = median_time(lambda: ts.evaluate_grid(g, g, 1), repeats=3, min_time=0.0)
    k = 2000 if quick else 20000
    us, vs = rng.uniform(0, 1, k), rng.uniform(0, 1, k)

    def occ_value():
        for a, b in zip(us.tolist(), vs.tolist()):
            geom.value(a, b)

    def occ_d1():
        for a, b in zip(us.tolist(), vs.tolist()):
            geom.value(a, b)
            geom.getDN(a, b, 1, 0)
            geom.getDN(a, b, 0, 1)

    occ_v = k / median_time(occ_value, repeats=3, min_time=0.0)
    occ_1 = k / median_time(occ_d1, repeats=3, min_time=0.0)
    rows.append({"benchmark": f"T-spline points + first derivatives, {m}x{m} grid", "ours": m * m / t_grid,
                 "peer": occ_1, "peer_name": "OCC value+getDN(1,0)+getDN(0,1) per point from Python",
                 "unit": "points/s", "higher_is_better": True})
    rows.append({"benchmark": f"T-spline points + first derivatives, {m}x{m} grid (vs value only)",
                 "ours": m * m / t_grid, "peer": occ_v, "peer_name": "OCC value() per point from Python",
                 "unit": "points/s", "higher_is_better": True})
    n = 200000 if quick else 1000000
    s, t = rng.uniform(0, 1, n), rng.uniform(0, 1, n)
    t_sc = median_time(lambda: ts.evaluate(s, t), repeats=3, min_time=0.0)
    rows.append({"benchmark": f"T-spline scattered points ({n})", "ours": n / t_sc, "peer": occ_v,
                 "peer_name": "OCC value() per point from Python", "unit": "points/s", "higher_is_better": True,
                 "note": "issue target 2e6 points/s"})
    t_sd = median_time(lambda: ts.derivatives(s, t), repeats=3, min_time=0.0)
    rows.append({"benchmark": f"T-spline scattered points + first derivatives ({n})", "ours": n / t_sd,
                 "peer": occ_1, "peer_name": "OCC value+getDN(1,0)+getDN(0,1) per point from Python",
                 "unit": "points/s", "higher_is_better": True})
    rows += _insert_rows(rng, quick)
    rows += _rebuild_rows(ts, quick)
    rows += _count_rows(rng, ts)
    return rows


TARGET_MS = 1.0  # issue 14 item 5: one insertion, one shape rebuild


def _runs(fn, runs, samples):
    """Per run the median of ``samples`` timed calls (CPU time of this process, which the other users of the
    shared machine disturb less than wall time); returns ``(median, lowest, highest)`` of the run medians,
    in ms."""
    meds = []
    for _ in range(runs):
        one = []
        for _ in range(samples):
            t0 = time.process_time()
            fn()
            one.append(time.process_time() - t0)
        one.sort()
        meds.append(one[len(one) // 2] * 1e3)
    meds.sort()
    return meds[len(meds) // 2], meds[0], meds[-1]


def _spread(lo, hi, runs, samples):
    return f"median of {runs} runs x {samples} calls (CPU time); run medians {lo:.3g}..{hi:.3g} ms"


def _insert_rows(rng, quick):
    """One insertion into T-meshes of 10x10, 100x100, 300x300 control points (plus 3 earlier insertions),
    each time into the same T-spline (values are immutable), at random edge points; against the 1 ms target."""
    from cagd_wb.core.tspline.samples import edge_point
    rows = []
    runs, samples = (3, 10) if quick else (5, 20)
    for size in ((10, 100) if quick else (10, 100, 300)):
        big = _grid_tspline(rng, size)
        pts = [edge_point(rng, big) for _ in range(7)]
        i = [0]

        def ours():
            big.insert([pts[i[0] % len(pts)]])
            i[0] += 1

        ours()  # first use assembles nothing more than later ones, but warms the caches
        med, lo, hi = _runs(ours, runs, samples)
        rows.append({"benchmark": f"T-spline insert one control point, {size}x{size} T-mesh ({big.count} points), "
                                  "random edge points", "ours": med, "peer": TARGET_MS,
                     "peer_name": "issue target 1 ms", "unit": "ms", "higher_is_better": False,
                     "note": _spread(lo, hi, runs, samples)})
    for size in ((10, 100) if quick else (10, 100, 300)):  # the same local change on every mesh size
        grid, pts = _mid_mesh_points(rng, size)
        i = [0]

        def same():
            grid.insert([pts[i[0] % len(pts)]])
            i[0] += 1

        same()
        med, lo, hi = _runs(same, runs, samples)
        rows.append({"benchmark": f"T-spline insert one control point, {size}x{size} B-spline mesh, the same "
                                  "mid-mesh edge midpoints at every size", "ours": med, "peer": TARGET_MS,
                     "peer_name": "issue target 1 ms", "unit": "ms", "higher_is_better": False,
                     "note": _spread(lo, hi, runs, samples) + "; flat in mesh size when these rows agree"})
    return rows


def _mid_mesh_points(rng, size):
    """A size x size bicubic B-spline as a T-spline and 5 midpoints of horizontal edges around its centre
    (each opens a new index column and needs the same local refinement at every size)."""
    from cagd_wb.core.tspline import TSpline
    from cagd_wb.core.tspline.samples import random_bspline
    ts = TSpline.from_bspline(random_bspline(rng, size, size, rational=False))
    ks, kt = np.unique(ts.knots_s), np.unique(ts.knots_t)
    c, r = ks.size // 2, kt.size // 2
    return ts, [(0.5 * (ks[c + d] + ks[c + d + 1]), kt[r + d]) for d in range(-2, 3)]


def _rebuild_rows(ts, quick):
    """The Part shape after moving one control point of the ~1000-point T-spline: the incremental patch shell
    (:class:`cagd_wb.occ.tspline.PatchShell`: with_point + setPole on the affected poles + face + shell) vs OCC
    ``setPole`` + ``toShape`` (+ ``Shell``) on the same B-spline surface, same run; and the whole feature path
    (``move_point`` writing the Points property + ``execute``) in a document, vs the target."""
    from cagd_wb.occ import to_part
    from cagd_wb.occ.tspline import PatchShell
    FreeCAD, Part = import_freecad()
    runs, samples = (3, 20) if quick else (5, 40)
    state = PatchShell(ts)
    pole = ts.count // 2
    moved = [ts]

    def rebuild():
        moved[0] = moved[0].with_point(pole, moved[0].control_points[pole] + 0.01)
        state.moved(moved[0])

    geom = to_part(ts.to_bspline())  # the same surface as the shell's single face (1 patch)
    z = [0.0]

    def occ_shell():
        z[0] += 0.01
        geom.setPole(5, 5, FreeCAD.Vector(1, 2, z[0]))
        Part.Shell([geom.toShape()])

    def occ_face():
        z[0] += 0.01
        geom.setPole(5, 5, FreeCAD.Vector(1, 2, z[0]))
        geom.toShape()

    rebuild()
    results = [_runs(f, runs, samples) for f in (rebuild, occ_shell, occ_face)]
    (ours, lo, hi), (shell, slo, shi), (face, flo, fhi) = results
    name = f"T-spline shape rebuild after moving one of {ts.count} control points"
    rows = [{"benchmark": name, "ours": ours, "peer": shell, "peer_name": "OCC setPole + toShape + Shell, same surface",
             "unit": "ms", "higher_is_better": False,
             "note": _spread(lo, hi, runs, samples) + f"; peer {slo:.3g}..{shi:.3g} ms; issue target 1 ms"},
            {"benchmark": name + " (vs a bare face)", "ours": ours, "peer": face,
             "peer_name": "OCC setPole + toShape (a face, no shell)", "unit": "ms", "higher_is_better": False,
             "note": f"peer run medians {flo:.3g}..{fhi:.3g} ms"}]
    rows.append(_feature_row(ts, runs, samples))
    return rows


def _feature_row(ts, runs, samples):
    """``move_point`` + the feature's ``execute`` (properties read, checked, shape set) in a document."""
    FreeCAD, _ = import_freecad()
    from cagd_wb.features import tspline as feature
    doc = FreeCAD.newDocument("BenchTSplineEdit")
    try:
        obj = feature.make_tspline(doc, tspline=ts)
        doc.recompute()
        pole = ts.count // 2
        base = np.array(ts.control_points[pole])
        i = [0]

        def edit():
            i[0] += 1
            feature.move_point(obj, pole, base + 0.01 * (i[0] % 7))
            obj.Proxy.execute(obj)

        edit()
        med, lo, hi = _runs(edit, runs, samples)
    finally:
        FreeCAD.closeDocument(doc.Name)
    return {"benchmark": f"T-spline feature: move_point + execute, {ts.count} control points", "ours": med,
            "peer": TARGET_MS, "peer_name": "issue target 1 ms (the shape rebuild)", "unit": "ms",
            "higher_is_better": False, "note": _spread(lo, hi, runs, samples) +
            "; includes writing and reading the 1000-vector Points property"}


def _count_rows(rng, ts):
    """Control points of the T-spline vs the B-spline forms FreeCAD gets (the seed's head-model point:
    4712 NURBS control points vs 1109 in the T-spline): the bench mesh, the demo patch, locally refined
    meshes."""
    from cagd_wb.core.tspline.patches import pole_counts
    from cagd_wb.core.tspline.samples import default_patch, locally_refined
    demo = default_patch().insert([(0.25, 0.5)]).insert([(0.75, 0.5)])
    meshes = [("bench mesh (32x32 + 3 insertions)", ts), ("demo patch (5x5 + 2 insertions)", demo),
              ("20x20 refined twice in a corner", locally_refined(rng, 20, 2)),
              ("32x32 refined three times in a corner", locally_refined(rng, 32, 3))]
    rows = []
    for name, m in meshes:
        c = pole_counts(m)
        rows.append({"benchmark": f"control points, {name}: T-spline vs one B-spline with every line extended",
                     "ours": c["tspline"], "peer": c["bspline"], "peer_name": "to_bspline()", "unit": "points",
                     "higher_is_better": False})
        rows.append({"benchmark": f"control points, {name}: {c['faces']} B-spline face(s) of the shape vs one "
                                  "extended B-spline", "ours": c["patches"], "peer": c["bspline"],
                     "peer_name": "to_bspline()", "unit": "points", "higher_is_better": False})
    return rows

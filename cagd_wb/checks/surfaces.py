"""Entries of the surface toolkit (issue 18): curvature, triangular patches, tessellation, Gordon surfaces.

- ``verify_surfaces``: on fresh random input, our curvatures against OCC's ``Surface.curvature`` and
  ``curvatureDirections``; a triangular patch against OCC's evaluation of its tensor-product form; our
  tessellation's bound against sampled distances (the measured/bound ratio must stay <= 1); a Gordon surface
  through an isocurve network, evaluated by OCC on the network's lines.
- ``bench_surfaces``: triangles for the same deflection, ours (a proven bound) against OCC's BRepMesh
  (a target), and curvature evaluations per second against OCC's ``curvature()`` from Python.
"""
import numpy as np

from cagd_wb.checks._timing import median_time
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface, basis_matrix, clamped_knots
from cagd_wb.core.gordon import gordon
from cagd_wb.core.surface_curvature import surface_principal_directions
from cagd_wb.core.tessellate import tessellate
from cagd_wb.core.triangular import TriangularBezier
from cagd_wb.occ.freecad import import_freecad

EPS = np.finfo(float).eps


def random_graph(rng, nu=6, nv=5, p=3, q=3, rational=False):
    g = np.meshgrid(np.linspace(0, 1, nu), np.linspace(0, 1, nv), indexing="ij")
    pts = np.stack([g[0] + 0.2 * g[1], g[1], rng.uniform(-0.4, 0.4, g[0].shape)], axis=2)
    w = rng.uniform(0.5, 2.0, (nu, nv)) if rational else None
    return BSplineSurface(p, q, clamped_knots(p, nu), clamped_knots(q, nv), pts, w)


def _curvature_row(rng):
    from cagd_wb.occ import to_part
    worst, worst_dir, cases = 0.0, 0.0, 0
    for k in range(6):
        surf = random_graph(rng, rational=bool(k % 2))
        geom = to_part(surf)
        u, v = rng.uniform(0, 1, 20), rng.uniform(0, 1, 20)
        got = surf.curvatures(u, v)
        d1, d2 = surface_principal_directions(surf, u, v)
        for i in range(u.size):
            scale = max(abs(got[2][i]), abs(got[3][i]), 1.0)
            occ = [geom.curvature(float(u[i]), float(v[i]), kind) for kind in ("Gauss", "Mean", "Max", "Min")]
            devs = [abs(occ[0] - got[0][i]) / scale ** 2] + [abs(occ[j] - got[j][i]) / scale for j in (1, 2, 3)]
            worst = max(worst, *devs)
            gap = got[2][i] - got[3][i]
            if gap > 1e-3 * scale:
                dmax, dmin = geom.curvatureDirections(float(u[i]), float(v[i]))
                for ours, theirs in ((d1[i], dmax), (d2[i], dmin)):
                    t = np.array([theirs.x, theirs.y, theirs.z])
                    worst_dir = max(worst_dir, np.linalg.norm(np.cross(ours, t / np.linalg.norm(t))) * gap / scale)
            cases += 1
    return [{"capability": "surface curvature K, H, k1, k2 vs OCC curvature(), / max(|k|, 1)", "cases": cases,
             "max_dev": worst, "tol": 1e-10},
            {"capability": "principal directions vs OCC curvatureDirections, sin * gap / max(|k|, 1)",
             "cases": cases, "max_dev": worst_dir, "tol": 1e-10}]


def _triangular_row(rng):
    from cagd_wb.occ import to_part
    worst, cases = 0.0, 0
    for n in range(1, 7):
        count = (n + 1) * (n + 2) // 2
        patch = TriangularBezier(rng.uniform(-5, 5, (count, 3)), rng.uniform(0.5, 2.0, count))
        geom = to_part(patch.to_tensor())
        s, t = rng.uniform(0, 1, 10), rng.uniform(0, 1, 10)
        ours = patch.evaluate(np.clip(patch.tensor_to_barycentric(s, t), 0, None))
        occ = np.array([[p.x, p.y, p.z] for p in (geom.value(float(a), float(b)) for a, b in zip(s, t))])
        worst = max(worst, np.abs(ours - occ).max() / 5.0)
        cases += s.size
    # (n+1)^2 + 3 N homogeneous terms at n = 6, weight ratio <= 4 twice: ~1e3 roundings of max|P|.
    return [{"capability": "triangular patch vs OCC on its tensor form, / max|P|", "cases": cases,
             "max_dev": worst, "tol": 1e3 * EPS}]


def _tessellation_row(rng):
    worst, cases = 0.0, 0
    for rational in (False, True):
        surf = random_graph(rng, rational=rational)
        verts, tris, bound, uv = tessellate(surf, 1e-3, return_params=True)
        m = 200000
        t = rng.integers(0, tris.shape[0], m)
        lam = rng.dirichlet([1.0, 1.0, 1.0], m)
        par = np.einsum("mk,mkd->md", lam, uv[tris[t]])
        lin = np.einsum("mk,mkd->md", lam, verts[tris[t]])
        on = surf.evaluate(np.clip(par[:, 0], 0, 1), np.clip(par[:, 1], 0, 1))
        worst = max(worst, np.linalg.norm(on - lin, axis=1).max() / bound)
        cases += m
    return [{"capability": "tessellation: measured chordal distance / proven bound", "cases": cases,
             "max_dev": worst, "tol": 1.0}]


def _gordon_row(rng):
    from cagd_wb.occ import to_part
    surf = random_graph(rng, p=3, q=2)
    us, vs = np.sort(np.r_[0, rng.uniform(0.1, 0.9, 3), 1]), np.sort(np.r_[0, rng.uniform(0.1, 0.9, 2), 1])
    bv = basis_matrix(surf.knots_v, 2, surf.points.shape[1], vs)
    bu = basis_matrix(surf.knots_u, 3, surf.points.shape[0], us)
    uc = [BSplineCurve(3, surf.knots_u, np.einsum("l,kld->kd", bv[i], surf.points)) for i in range(vs.size)]
    vc = [BSplineCurve(2, surf.knots_v, np.einsum("k,kld->ld", bu[j], surf.points)) for j in range(us.size)]
    gs, info = gordon(uc, vc, return_info=True)
    geom = to_part(gs)
    x = np.linspace(0, 1, 21)
    worst = 0.0
    for i, c in enumerate(uc):
        occ = np.array([[p.x, p.y, p.z] for p in (geom.value(float(a), float(info["V"][i])) for a in x)])
        worst = max(worst, np.abs(occ - c.evaluate(x)).max())
    for j, c in enumerate(vc):
        occ = np.array([[p.x, p.y, p.z] for p in (geom.value(float(info["U"][j]), float(b)) for b in x)])
        worst = max(worst, np.abs(occ - c.evaluate(x)).max())
    return [{"capability": "Gordon surface through its network, evaluated by OCC", "cases": len(uc) + len(vc),
             "max_dev": worst, "tol": 1e-10}]


def verify_surfaces(rng):
    import_freecad()
    return _curvature_row(rng) + _triangular_row(rng) + _tessellation_row(rng) + _gordon_row(rng)


def bench_surfaces(quick):
    FreeCAD, Part = import_freecad()
    import MeshPart
    from cagd_wb.occ import to_part
    rng = np.random.default_rng(2026)
    surf = random_graph(rng, 7, 6)
    geom = to_part(surf)
    rows = []
    for tol in ((1e-2,) if quick else (1e-2, 1e-3)):
        mesh = MeshPart.meshFromShape(Shape=geom.toShape(), LinearDeflection=tol, AngularDeflection=1.5,
                                      Relative=False)
        _, tris, bound = tessellate(surf, tol)
        rows.append({"benchmark": f"triangles for deflection {tol:g} (bicubic 7x6)", "ours": float(tris.shape[0]),
                     "peer": float(mesh.CountFacets), "peer_name": "OCC BRepMesh (a target, not a bound)",
                     "unit": "triangles", "higher_is_better": False,
                     "note": f"our proven bound {bound:.3g}"})
    n = 20_000 if quick else 200_000
    u, v = rng.uniform(0, 1, n), rng.uniform(0, 1, n)
    t_ours = median_time(lambda: surf.curvatures(u, v), repeats=3 if quick else 5)
    m = 300 if quick else 3000
    pairs = [(float(a), float(b)) for a, b in zip(u[:m], v[:m])]
    t_occ = median_time(lambda: [geom.curvature(a, b, "Gauss") for a, b in pairs], repeats=3, min_time=0.0)
    rows.append({"benchmark": "surface curvature (K, H, k1, k2) vs OCC curvature('Gauss')",
                 "ours": n / t_ours, "peer": m / t_occ, "peer_name": "OCC curvature() from Python",
                 "unit": "points/s", "higher_is_better": True, "note": "ours: all four at once, vectorized"})
    return rows

"""Certified tessellation next to OCC's BRepMesh (MeshPart.meshFromShape) at the same linear deflection.

OCC's deflection is a target: its triangles are measured here by sampling 2*10^5 points inside them and
projecting each onto the surface (tessellate.nearest_distances). Ours are bounded; the bound is checked on
the same number of points. The counts and distances are printed (`pytest -s`) for docs/toolkit-surfaces.md.
"""
import numpy as np
import pytest

from cagd_wb.core.bspline import BSplineSurface, clamped_knots
from cagd_wb.core.tessellate import nearest_distances, tessellate
from cagd_wb.occ import to_part
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()
import MeshPart  # noqa: E402  (after FreeCAD)

EPS = np.finfo(float).eps


def bumpy_surface(seed=0, nu=7, nv=6, amp=0.3):
    rng = np.random.default_rng(seed)
    g = np.meshgrid(np.linspace(0, 1, nu), np.linspace(0, 1, nv), indexing="ij")
    pts = np.stack([g[0], g[1], amp * rng.normal(size=g[0].shape)], axis=2)
    return BSplineSurface(3, 3, clamped_knots(3, nu), clamped_knots(3, nv), pts)


def sample(verts, tris, params, count, rng):
    t = rng.integers(0, tris.shape[0], count)
    lam = rng.dirichlet([1.0, 1.0, 1.0], count)
    return np.einsum("mk,mkd->md", lam, verts[tris[t]]), np.einsum("mk,mkd->md", lam, params[tris[t]])


@pytest.mark.parametrize("tol", [1e-2, 1e-3])
def test_against_brepmesh(tol):
    surf = bumpy_surface()
    geom = to_part(surf)
    # AngularDeflection 1.5 rad: let the linear deflection alone drive OCC, as it drives ours.
    mesh = MeshPart.meshFromShape(Shape=geom.toShape(), LinearDeflection=tol, AngularDeflection=1.5,
                                  Relative=False)
    pts, facets = mesh.Topology
    occ_v = np.array([[p.x, p.y, p.z] for p in pts])
    occ_t = np.array(facets, dtype=np.int64)
    occ_uv = np.array([geom.parameter(FreeCAD.Vector(*p)) for p in occ_v])
    rng = np.random.default_rng(1)
    # OCC's vertices lie on the surface: the measuring tool must say so (rounding of |P| ~ 1, OCC's own
    # projection tolerance ~1e-9 included).
    assert nearest_distances(surf, occ_v, occ_uv).max() <= 1e-7
    x, uv0 = sample(occ_v, occ_t, occ_uv, 200000, rng)
    occ_max = nearest_distances(surf, x, uv0).max()

    verts, tris, bound, uv = tessellate(surf, tol, return_params=True)
    y, uv1 = sample(verts, tris, uv, 200000, rng)
    ours_param = np.linalg.norm(surf.evaluate(np.clip(uv1[:, 0], 0, 1), np.clip(uv1[:, 1], 0, 1)) - y, axis=1)
    ours_near = nearest_distances(surf, y, uv1)
    print(f"\ntol {tol:g}: OCC {occ_t.shape[0]} triangles, max measured distance {occ_max:.4g} "
          f"({occ_max / tol:.3f} tol); ours {tris.shape[0]} triangles, bound {bound:.4g}, "
          f"max measured {ours_param.max():.4g} (nearest {ours_near.max():.4g})")
    assert bound <= tol
    # 4 eps |V|: the sample's own barycentric combination (the bound counts the evaluation).
    assert ours_param.max() <= bound + 4 * EPS * np.abs(verts).max()
    # The nearest distance is at most the parametric one (Gauss-Newton descends from it).
    assert ours_near.max() <= ours_param.max() + 4 * EPS * np.abs(verts).max()

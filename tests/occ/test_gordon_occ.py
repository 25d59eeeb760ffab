"""A Gordon surface held by OCC passes through its network: Part.BSplineSurface.value on the network lines."""
import numpy as np

from cagd_wb.core.bspline import BSplineCurve, BSplineSurface, basis_matrix, clamped_knots
from cagd_wb.core.gordon import gordon
from cagd_wb.occ import to_part
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()


def test_occ_surface_interpolates_the_network():
    rng = np.random.default_rng(5)
    g = np.meshgrid(np.linspace(0, 1, 6), np.linspace(0, 1, 5), indexing="ij")
    surf = BSplineSurface(3, 2, clamped_knots(3, 6), clamped_knots(2, 5),
                          np.stack([g[0], g[1], 0.3 * rng.normal(size=g[0].shape)], 2))
    us, vs = np.array([0, 0.25, 0.6, 1.0]), np.array([0, 0.5, 1.0])
    bv = basis_matrix(surf.knots_v, 2, 5, vs)
    bu = basis_matrix(surf.knots_u, 3, 6, us)
    uc = [BSplineCurve(3, surf.knots_u, np.einsum("l,kld->kd", bv[i], surf.points)) for i in range(3)]
    vc = [BSplineCurve(2, surf.knots_v, np.einsum("k,kld->ld", bu[j], surf.points)) for j in range(4)]
    gs, info = gordon(uc, vc, return_info=True)
    geom = to_part(gs)
    x = np.linspace(0, 1, 33)
    worst = 0.0
    for i, c in enumerate(uc):
        occ = np.array([[p.x, p.y, p.z] for p in (geom.value(float(a), float(info["V"][i])) for a in x)])
        worst = max(worst, np.abs(occ - c.evaluate(x)).max())
    for j, c in enumerate(vc):
        occ = np.array([[p.x, p.y, p.z] for p in (geom.value(float(info["U"][j]), float(b)) for b in x)])
        worst = max(worst, np.abs(occ - c.evaluate(x)).max())
    # The 1e-10 (network of size ~1); OCC's evaluation adds its own few roundings.
    assert worst <= 1e-10

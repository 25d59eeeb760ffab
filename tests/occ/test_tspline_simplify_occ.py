"""TSpline.simplify against OCC: the simplified T-spline, converted to a Part.BSplineSurface, stays within
the proven bound of the input as OCC evaluates it; OCC's greedy knot removal is the peer of the bench."""
import numpy as np
import pytest

from cagd_wb.checks.simplify import bump_surface, occ_knot_removal
from cagd_wb.core.tspline import simplify as sm
from cagd_wb.occ import from_part, to_part

U = np.finfo(float).eps / 2


def grid(m=41):
    u = np.linspace(0.0, 1.0, m)
    return [x.ravel() for x in np.meshgrid(u, u, indexing="ij")]


def occ_values(geom, s, t):
    return np.array([[*geom.value(float(a), float(b))] for a, b in zip(s, t)])


@pytest.mark.parametrize("seed", [1, 2])
def test_simplified_surface_in_part_within_the_bound(seed):
    srf = bump_surface(np.random.default_rng(seed), 16, radius=0.08)
    tol = 1e-3 * np.sqrt(2)
    r = sm.simplify_report(srf, tol)
    assert r.reached and r.tspline.count < 16 * 16
    s, t = grid()
    ours = occ_values(to_part(r.tspline.to_bspline()), s, t)
    given = occ_values(to_part(srf), s, t)
    # OCC's two evaluations each err by at most ~64 roundings of convex combinations of points <= max|P|,
    # twice for the two surfaces and the 3-component norm: 4 * 64 u max|P|
    slack = 4 * 64 * U * float(np.abs(srf.points).max())
    assert np.linalg.norm(ours - given, axis=1).max() <= r.bound + slack


def test_simplify_a_part_face_surface():
    """A B-spline face read back from Part (from_part) simplifies like the original."""
    srf = from_part(to_part(bump_surface(np.random.default_rng(3), 12, radius=0.1)))
    r = sm.simplify_report(srf, 2e-3)
    assert r.reached and r.bound <= 2e-3


def test_occ_peer_keeps_a_tensor_product():
    srf = bump_surface(np.random.default_rng(4), 16, radius=0.08)
    geom = occ_knot_removal(srf, 1e-3)
    assert geom.NbUPoles <= 16 and geom.NbVPoles <= 16
    assert geom.NbUPoles * geom.NbVPoles < 256

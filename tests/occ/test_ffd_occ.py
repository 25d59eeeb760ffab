"""FFD of OCC B-spline faces: the exact composition, built back in OCC, equals OCC-sampled deformation."""
import numpy as np
import pytest

from cagd_wb.core.ffd import Lattice
from cagd_wb.occ import from_part, to_part
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()
# The 1e-12 relative to the lattice size (<= 3 here); see tests/unit/test_ffd.py for the derivation.
REL = 1e-12


def vec(v):
    return np.array([v.x, v.y, v.z])


def cylinder_patch():
    """A rational B-spline face: a 120-degree piece of a cylinder through toNurbs()."""
    face = Part.makeCylinder(0.5, 1.0, FreeCAD.Vector(1, 1, 0.2), FreeCAD.Vector(0, 0, 1), 120).Faces[0]
    return face.toNurbs().Faces[0].Surface


def interpolated_patch():
    """A polynomial B-spline face: OCC's interpolation of a 5 x 4 grid of heights."""
    grid = [[FreeCAD.Vector(i * 0.5, j * 0.5, 0.3 * np.sin(i + 2 * j)) for j in range(4)] for i in range(5)]
    s = Part.BSplineSurface()
    s.interpolate(grid)
    return s


@pytest.mark.parametrize("make", [cylinder_patch, interpolated_patch])
@pytest.mark.parametrize("seed", range(3))
def test_ffd_of_a_bspline_face_equals_sampling(make, seed):
    rng = np.random.default_rng(seed)
    surf = make()
    ours = from_part(surf)
    lo, hi = ours.points.reshape(-1, 3).min(axis=0), ours.points.reshape(-1, 3).max(axis=0)
    lat = Lattice(lo - 0.1, np.diag(hi - lo + 0.2), (2, 2, 1))
    lat = lat.with_points(lat.points + 0.1 * rng.normal(size=lat.points.shape))
    deformed = to_part(lat.deform_surface(ours))
    (u0, u1), (v0, v1) = ours.domain
    for u, v in rng.uniform(size=(40, 2)):
        uu, vv = u0 + u * (u1 - u0), v0 + v * (v1 - v0)
        expect = lat.deform(vec(surf.value(uu, vv))[None])[0]
        assert np.abs(vec(deformed.value(uu, vv)) - expect).max() <= REL * 3

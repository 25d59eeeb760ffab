"""T-splines against OCC: the converted B-spline in Part evaluates like the T-spline; Part faces round-trip."""
import numpy as np
from hypothesis import given, settings, strategies as st

from cagd_wb.core.tspline import TSpline
from cagd_wb.core.tspline.samples import random_tspline
from cagd_wb.occ import from_part, to_part
from cagd_wb.occ.freecad import import_freecad


@settings(max_examples=15)
@given(st.integers(0, 10 ** 6), st.booleans())
def test_tspline_matches_part_bspline(seed, rational):
    rng = np.random.default_rng(seed)
    ts = random_tspline(rng, int(rng.integers(4, 8)), int(rng.integers(4, 8)), int(rng.integers(0, 5)),
                        rational=rational)
    geom = to_part(ts.to_bspline())
    s, t = rng.uniform(0, 1, 60), rng.uniform(0, 1, 60)
    p, ds, dt = ts.derivatives(s, t)
    occ = np.array([[*geom.value(float(a), float(b))] for a, b in zip(s, t)])
    occ_s = np.array([[*geom.getDN(float(a), float(b), 1, 0)] for a, b in zip(s, t)])
    occ_t = np.array([[*geom.getDN(float(a), float(b), 0, 1)] for a, b in zip(s, t)])
    size = max(1.0, float(np.abs(p).max()))
    dsize = max(size, float(np.abs(occ_s).max()), float(np.abs(occ_t).max()))
    assert np.abs(p - occ).max() <= 1e-12 * size
    assert np.abs(ds - occ_s).max() <= 1e-12 * dsize and np.abs(dt - occ_t).max() <= 1e-12 * dsize


def test_from_part_face_and_brep_round_trip(tmp_path):
    FreeCAD, Part = import_freecad()
    rng = np.random.default_rng(1)
    ts = random_tspline(rng, 6, 5, 3)
    shell = Part.Shell([to_part(ts.to_bspline()).toShape()])
    path = str(tmp_path / "ts.brep")
    shell.exportBrep(path)
    back = Part.read(path)
    surf = back.Faces[0].Surface
    again = TSpline.from_bspline(from_part(surf))
    s, t = rng.uniform(0, 1, 100), rng.uniform(0, 1, 100)
    assert np.abs(again.evaluate(s, t) - ts.evaluate(s, t)).max() <= 1e-12 * max(1.0, np.abs(ts.control_points).max())

"""T-splines against OCC: the converted B-spline in Part evaluates like the T-spline; Part faces round-trip."""
import numpy as np
from hypothesis import given, strategies as st

from cagd_wb.core.tspline import TSpline
from cagd_wb.core.tspline.samples import random_tspline
from cagd_wb.occ import from_part, to_part
from cagd_wb.occ.freecad import import_freecad
from strategies import examples


@examples(15)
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


def test_patch_shell_exports_to_step_iges_brep_and_reads_back(tmp_path):
    """The feature's shape (B-spline faces merged into the largest patches) written by Part and read back:
    every face is a B-spline surface that still equals the T-spline at its parameters."""
    from cagd_wb.core.tspline.patches import pole_counts
    from cagd_wb.core.tspline.samples import locally_refined
    from cagd_wb.features.tspline import tspline_shell
    FreeCAD, Part = import_freecad()
    rng = np.random.default_rng(5)
    ts = locally_refined(rng, 16, 2, rational=True)
    shell = tspline_shell(ts)
    counts = pole_counts(ts)
    assert shell.ShapeType == "Shell" and shell.isValid() and len(shell.Faces) == counts["faces"] > 1
    assert sum(f.Surface.NbUPoles * f.Surface.NbVPoles for f in shell.Faces) == counts["patches"] < counts["bspline"]
    size = max(1.0, float(np.abs(ts.control_points).max()))
    for ext in ("step", "iges", "brep"):
        path = str(tmp_path / f"ts.{ext}")
        {"step": shell.exportStep, "iges": shell.exportIges, "brep": shell.exportBrep}[ext](path)
        back = Part.read(path)
        assert len(back.Faces) == counts["faces"], ext
        for face in back.Faces:
            surf = face.Surface
            assert surf.TypeId == "Part::GeomBSplineSurface", (ext, surf.TypeId)
            u0, u1, v0, v1 = surf.bounds()
            s, t = rng.uniform(u0, u1, 30), rng.uniform(v0, v1, 30)
            occ = np.array([[*surf.value(float(a), float(b))] for a, b in zip(s, t)])
            # BREP keeps every bit; STEP writes reals with ~15 digits, IGES (as FreeCAD writes it) with ~10
            tol = {"brep": 1e-12, "step": 1e-11, "iges": 1e-9}[ext]
            assert np.abs(occ - ts.evaluate(s, t)).max() <= tol * size, ext

"""Entries of the curve features: the comb's derivatives against OCC's (the demo is :mod:`cagd_wb.samples.curves`).

- ``verify_comb_derivatives``: the comb samples a placed Bézier/B-spline edge through the kernel
  (:func:`cagd_wb.occ.shapes.edge_derivatives`); OCC's ``Edge.derivative1At/2At`` must agree, and the comb's
  curvature must equal ``Part.Geometry.curvature`` (relative to the curve's size).
"""
import numpy as np

from cagd_wb.occ.freecad import import_freecad

TOL = 1e-12


def _random_edges(rng, count):
    """Random placed Bézier and B-spline edges ``[(kind, edge)]``: degree 2..6, some rational, moved."""
    FreeCAD, Part = import_freecad()
    out = []
    for i in range(count):
        n = int(rng.integers(3, 8))
        pts = [FreeCAD.Vector(*map(float, p)) for p in rng.uniform(-10, 10, (n, 3))]
        if i % 2 == 0:
            geom = Part.BezierCurve()
            geom.setPoles(pts)
            kind = "bezier"
        else:
            degree = int(rng.integers(2, min(4, n - 1) + 1))
            geom = Part.BSplineCurve()
            geom.buildFromPoles(pts, False, degree)
            kind = "bspline"
        if i % 3 == 0:
            for k in range(2, n):
                geom.setWeight(k, float(rng.uniform(0.5, 2.0)))
            kind += "-rational"
        edge = geom.toShape()
        placement = FreeCAD.Placement(FreeCAD.Vector(*map(float, rng.uniform(-5, 5, 3))),
                                      FreeCAD.Rotation(*map(float, rng.uniform(-90, 90, 3))))
        edge.Placement = placement
        out.append((kind, edge, geom, placement))
    return out


def verify_comb_derivatives(rng):
    from cagd_wb.occ import shapes
    worst = {"kernel vs OCC derivatives on placed edges": 0.0, "comb curvature vs Part curvature": 0.0}
    cases = 0
    for kind, edge, geom, placement in _random_edges(rng, 24):
        lo, hi = edge.ParameterRange
        u = np.sort(rng.uniform(lo, hi, 20))
        p, d1, d2 = shapes.edge_derivatives(edge, u)
        size = max(1.0, float(np.abs(p).max()))
        occ = [shapes.points_of_vectors([getattr(edge, name)(float(t)) for t in u])
               for name in ("valueAt", "derivative1At", "derivative2At")]
        dev = max(np.abs(a - b).max() / max(size, float(np.abs(b).max())) for a, b in zip((p, d1, d2), occ))
        worst["kernel vs OCC derivatives on placed edges"] = max(worst["kernel vs OCC derivatives on placed edges"],
                                                                 float(dev))
        _, _, kappa = shapes.comb(edge, 33, 1.0)
        t = np.linspace(lo, hi, 33)
        ref = np.array([geom.curvature(float(x)) for x in t])
        kdev = np.abs(kappa - ref).max() / max(1.0, float(np.abs(ref).max()))
        worst["comb curvature vs Part curvature"] = max(worst["comb curvature vs Part curvature"], float(kdev))
        cases += 1
    return [{"capability": f"curves.{name}", "cases": cases, "max_dev": dev, "tol": TOL}
            for name, dev in worst.items()]

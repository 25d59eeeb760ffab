"""Sample T-splines: random ones for property tests, verify and bench entries, and a default patch."""
import numpy as np

from cagd_wb.core.bspline import BSplineSurface
from cagd_wb.core.tspline.surface import TSpline


def random_bspline(rng, nu, nv, degree=(3, 3), rational=True, scale=1.0):
    """A clamped random B-spline surface on [0, 1]^2 over a wavy grid."""
    p, q = degree
    ku = np.r_[[0.0] * (p + 1), np.sort(rng.uniform(0, 1, nu - p - 1)), [1.0] * (p + 1)]
    kv = np.r_[[0.0] * (q + 1), np.sort(rng.uniform(0, 1, nv - q - 1)), [1.0] * (q + 1)]
    x, y = np.meshgrid(np.linspace(0, nu, nu), np.linspace(0, nv, nv), indexing="ij")
    z = rng.normal(scale=0.3, size=(nu, nv))
    pts = np.stack([x + rng.normal(scale=0.1, size=x.shape), y, z], axis=2) * scale
    w = rng.uniform(0.5, 2.0, (nu, nv)) if rational else None
    return BSplineSurface(p, q, ku, kv, pts, w)


def edge_point(rng, ts):
    """A random knot coordinate on a random edge of ``ts`` (ends and midpoints now and then)."""
    e = ts.edges
    a, b = e[rng.integers(len(e))]
    va = ts.anchor_values()
    pa, pb = va[a], va[b]
    u = rng.choice([0.5, rng.uniform(0.05, 0.95)])
    return tuple(pa * (1 - u) + pb * u)


def random_tspline(rng, nu=6, nv=6, inserts=5, degree=(3, 3), rational=True):
    """A random B-spline made a T-spline and refined at ``inserts`` random edge points."""
    ts = TSpline.from_bspline(random_bspline(rng, nu, nv, degree, rational))
    for _ in range(inserts):
        ts = ts.insert([edge_point(rng, ts)])
    return ts


def default_patch(size=10.0, n=5):
    """A bicubic n x n patch, gently domed, on [0, 1]^2 (what the FreeCAD command makes by default)."""
    ku = np.r_[[0.0] * 4, np.linspace(0, 1, n - 2)[1:-1], [1.0] * 4]
    x, y = np.meshgrid(np.linspace(0, size, n), np.linspace(0, size, n), indexing="ij")
    z = size * 0.15 * np.sin(np.pi * x / size) * np.sin(np.pi * y / size)
    return TSpline.from_bspline(BSplineSurface(3, 3, ku, ku, np.stack([x, y, z], axis=2)))

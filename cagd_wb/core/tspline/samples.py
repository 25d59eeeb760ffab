"""Sample T-splines: random ones for property tests, verify and bench entries, and a default patch."""
import numpy as np

from cagd_wb.core.bspline import BSplineSurface
from cagd_wb.core.tspline.surface import TSpline
from cagd_wb.errors import TopologyError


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


def locally_refined(rng, n=20, levels=2, region=0.3, rational=False):
    """A random bicubic n x n B-spline refined ``levels`` times inside ``[0, region]^2`` (every edge of the
    region halved per level): the T-spline stays sparse outside the region, while the B-spline with every
    knot line extended carries the new lines across the whole domain (the seed's head-model point, §15.7)."""
    ts = TSpline.from_bspline(random_bspline(rng, n, n, rational=rational))
    for _ in range(levels):
        xs = np.unique(ts.knots_s)
        ys = np.unique(ts.knots_t)
        xs, ys = xs[xs <= region], ys[ys <= region]
        mid_s, mid_t = 0.5 * (xs[1:] + xs[:-1]), 0.5 * (ys[1:] + ys[:-1])
        pts = [(x, y) for x in mid_s for y in ys] + [(x, y) for x in xs for y in mid_t]
        for pt in pts:  # one by one: a point on a partial line is on an edge only once its neighbours are in
            try:
                ts = ts.insert([pt])
            except TopologyError:  # not on an edge (yet): skip it, the mesh stays valid
                pass
    return ts

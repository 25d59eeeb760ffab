"""Curvatures of B-spline surfaces against OCC's Part.BSplineSurface.curvature / curvatureDirections.

The issue's target is 1e-10 relative. Relative to what: curvatures are eigenvalues of the shape operator,
so every error is a multiple of its size max(|k1|, |k2|) (squared for K), plus the size of the terms that
cancel in L, M, N / (EG - F^2) on a nearly flat spot (second partials over |S_u|^2). Directions are
eigenvectors: the same perturbation
tilts them by at most (perturbation)/(k1 - k2) (Davis-Kahan), so they are compared where the eigen-gap
is not tiny against that scale.
"""
import numpy as np
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from strategies import examples, knot_vectors
from cagd_wb.core.bspline import BSplineSurface
from cagd_wb.core.surface_curvature import surface_principal_directions
from cagd_wb.occ import to_part
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()
REL = 1e-10


@st.composite
def graph_surfaces(draw):
    """Random (rational) B-spline graphs z(x, y) over a sheared grid: regular everywhere (S_u x S_v != 0)."""
    p, q = draw(st.integers(2, 4)), draw(st.integers(2, 4))
    nu, nv = draw(st.integers(p + 1, p + 4)), draw(st.integers(q + 1, q + 4))
    ku = draw(knot_vectors(p, nu))
    kv = draw(knot_vectors(q, nv))
    g = np.meshgrid(np.linspace(0, 1, nu), np.linspace(0, 1, nv), indexing="ij")
    z = draw(hnp.arrays(np.float64, (nu, nv), elements=st.floats(-0.5, 0.5)))
    pts = np.stack([g[0] + 0.2 * g[1], g[1], z], axis=2)
    rational = draw(st.booleans())
    w = draw(hnp.arrays(np.float64, (nu, nv), elements=st.floats(0.5, 2.0))) if rational else None
    return BSplineSurface(p, q, ku, kv, pts, w)


def occ_holds(k):
    d = np.diff(np.unique(k))
    return not (d.size and np.min(d) <= 1e-9)


@examples(30)
@given(graph_surfaces(), st.data())
def test_curvatures_match_occ(surf, data):
    if not (occ_holds(surf.knots_u) and occ_holds(surf.knots_v)):
        return
    geom = to_part(surf)
    u = np.array(data.draw(st.lists(st.floats(0, 1), min_size=8, max_size=8)))
    v = np.array(data.draw(st.lists(st.floats(0, 1), min_size=8, max_size=8)))
    K, H, k1, k2 = surf.curvatures(u, v)
    d1, d2 = surface_principal_directions(surf, u, v)
    d = surf.derivatives(u, v, 2)
    second = sum(np.linalg.norm(d[a, b], axis=1) for a, b in ((2, 0), (1, 1), (1, 1), (0, 2)))
    first = np.minimum(np.linalg.norm(d[1, 0], axis=1), np.linalg.norm(d[0, 1], axis=1))
    size = np.abs(surf.points).max()
    for i in range(u.size):
        # |P| / |S_u|^2: on a flat spot the second partials are themselves roundings of size eps |P|
        # (parameters in [0, 1]), which REL = 1e-10 ~ 5e5 eps absorbs.
        scale = max(abs(k1[i]), abs(k2[i])) + (second[i] + size) / first[i] ** 2
        occ = [geom.curvature(float(u[i]), float(v[i]), kind) for kind in ("Gauss", "Mean", "Max", "Min")]
        assert abs(occ[0] - K[i]) <= REL * scale ** 2
        assert abs(occ[1] - H[i]) <= REL * scale
        assert abs(occ[2] - k1[i]) <= REL * scale
        assert abs(occ[3] - k2[i]) <= REL * scale
        gap = k1[i] - k2[i]
        if gap > 1e-3 * scale:
            dmax, dmin = geom.curvatureDirections(float(u[i]), float(v[i]))
            for ours, theirs in ((d1[i], dmax), (d2[i], dmin)):
                t = np.array([theirs.x, theirs.y, theirs.z])
                t = t / np.linalg.norm(t)
                sine = np.linalg.norm(np.cross(ours, t))
                assert sine <= REL * scale / gap

"""Birational quad maps against OCC: the same rational 1x1 Part.BezierSurface, value() and parameter()."""
import numpy as np
import pytest
from hypothesis import given, strategies as st

from cagd_wb.checks.quadmap import part_surface
from cagd_wb.core.quadmap import BirationalQuad, QuadMesh
from cagd_wb.errors import GeometryError
from cagd_wb.occ import from_part, to_part
from cagd_wb.occ.freecad import import_freecad
from cagd_wb.samples.quadmap import grid_mesh, random_quad
from strategies import examples

FreeCAD, Part = import_freecad()
EPS = np.finfo(float).eps
SEED_QUAD = [(0, 0), (12, 0), (8, 6), (12, 4)]


def occ_values(geom, st_):
    return np.array([[v.x, v.y, v.z] for v in (geom.value(float(s), float(t)) for s, t in st_)])


def test_seed_example_in_occ():
    quad = BirationalQuad(SEED_QUAD)
    geom = part_surface(quad)
    assert geom.getWeight(1, 2) == pytest.approx(5 / 3, rel=1e-15)  # w01: u index 1, v index 2
    assert geom.isURational() and geom.isVRational()
    p = geom.value(0.4, 2 / 3)
    assert abs(p.x - 8) <= 4 * EPS * 12 and abs(p.y - 4) <= 4 * EPS * 12
    u, v = geom.parameter(FreeCAD.Vector(8, 4, 0))
    assert np.allclose([u, v], quad.inverse([(8, 4)])[0], atol=1e-12)
    assert np.allclose([u, v], [0.4, 2 / 3], atol=1e-12)


@examples(15)
@given(st.integers(0, 2 ** 32 - 1))
def test_forward_and_inverse_against_occ(seed):
    rng = np.random.default_rng(seed)
    quad = BirationalQuad(random_quad(rng, kinds=("convex",)))
    geom = part_surface(quad)
    st_ = rng.uniform(0.02, 0.98, (25, 2))
    occ = occ_values(geom, st_)
    ours = quad.forward(*st_.T)
    scale = np.max(np.abs(ours))
    assert np.max(np.abs(occ[:, :2] - ours)) <= 8 * EPS * scale and np.all(occ[:, 2] == 0)
    occ_st = np.array([geom.parameter(FreeCAD.Vector(float(x), float(y), 0.0)) for x, y in ours])
    assert np.max(np.abs(quad.inverse(ours) - occ_st)) <= 1e-9  # OCC's projection tolerance
    assert np.max(np.abs(quad.inverse(ours) - st_)) <= 1e-11


def test_bridge_round_trip_and_planarity():
    quad = BirationalQuad(random_quad(np.random.default_rng(7)))
    geom = to_part(quad.to_bezier_surface(z=2.5))
    back = from_part(geom)
    assert np.array_equal(back.weights, quad.to_bezier_surface().weights)
    assert geom.isPlanar()
    st_ = np.random.default_rng(1).uniform(0, 1, (20, 2))
    assert np.allclose(occ_values(geom, st_)[:, :2], quad.forward(*st_.T), rtol=0, atol=1e-12)
    assert np.allclose(occ_values(geom, st_)[:, 2], 2.5)


def test_twisted_quad_in_occ():
    q = np.array([(0, 0), (4, 0), (4, 3), (0, 2)], float)
    quad = BirationalQuad(q)
    geom = part_surface(quad)
    st_ = np.random.default_rng(2).uniform(0.05, 0.95, (30, 2))
    assert np.allclose(occ_values(geom, st_)[:, :2], quad.forward(*st_.T), atol=1e-14)


def test_concave_and_collinear_cannot_go_to_occ():
    with pytest.raises(GeometryError, match="one sign"):
        BirationalQuad([(0, 0), (4, 0), (0, 4), (1, 1)]).to_bezier_surface()
    with pytest.raises(GeometryError, match="one sign"):
        BirationalQuad([(0, 0), (4, 0), (0, 4), (2, 2)]).to_bezier_surface()


def test_mesh_patches_match_occ_and_share_edges():
    v, f = grid_mesh(np.random.default_rng(3), 2, 3)
    mesh = QuadMesh(v, f)
    u = np.linspace(0, 1, 9)
    for k, m in enumerate(mesh.maps):
        geom = part_surface(m)
        st_ = np.random.default_rng(k).uniform(0, 1, (10, 2))
        assert np.allclose(occ_values(geom, st_)[:, :2], mesh.forward(k, *st_.T), atol=1e-14)
    # the OCC edge curves of neighbouring patches coincide (C0 across the shared edge)
    a, b = part_surface(mesh.maps[0]), part_surface(mesh.maps[3])  # quads (0, 0) and (1, 0)
    ea = np.array([[p.x, p.y] for p in (a.value(1.0, float(t)) for t in u)])
    eb = np.array([[p.x, p.y] for p in (b.value(0.0, float(t)) for t in u)])
    assert np.max(np.abs(ea - eb)) <= 16 * EPS * 4

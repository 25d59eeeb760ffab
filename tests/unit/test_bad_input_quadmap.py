"""Bad input to the quad-map kernel (issue 11): every public entry refuses it with a ``cagd_wb.errors`` exception
of the exact class, whose message names the argument."""
import numpy as np
import pytest

from cagd_wb.core import quadmap as qm
from cagd_wb.core.quadmap import BirationalQuad, QuadMesh
from cagd_wb.errors import DomainError, GeometryError, ResourceError, ToleranceError, TopologyError

SEED_QUAD = [(0, 0), (12, 0), (8, 6), (12, 4)]
GRID_V = np.array([(i, j) for i in range(3) for j in range(3)], float)
GRID_F = np.array([(0, 3, 1, 4), (1, 4, 2, 5), (3, 6, 4, 7), (4, 7, 5, 8)])


@pytest.fixture
def quad():
    return BirationalQuad(SEED_QUAD)


@pytest.fixture
def mesh():
    return QuadMesh(GRID_V, GRID_F)


@pytest.mark.parametrize("corners, match", [
    (None, "corners: got None"),
    ("abcd", "corners: got a string"),
    ([[0, 0], [1], [0, 1], [1, 1]], "corners: ragged"),
    ([[0, 0], [1, 0], [0, 1j], [1, 1]], "corners: complex"),
    ([[0, 0], [1, 0], [0, 1]], r"corners: must have shape \(4, 2\)"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], r"corners: must have shape \(4, 2\)"),
    ([(0, 0), (1, np.nan), (0, 1), (1, 1)], "corners: corner Q10 has a non-finite"),
    ([(0, 0), (1, 0), (0, -np.inf), (1, 1)], "corners: corner Q01 has a non-finite"),
    ([(0, 0), (0, 0), (0, 1), (1, 1)], "corners: corners Q00 and Q10 coincide"),
    ([(0, 0), (1, 1), (2, 2), (3, 3)], "corners: all four corners are collinear"),
    ([(-1e308, 0), (1e308, 0), (0, 1), (1, 1)], "corners: the quad's extent"),
])
def test_bad_corners(corners, match):
    with pytest.raises(GeometryError, match=match):
        BirationalQuad(corners)


@pytest.mark.parametrize("weights, match", [
    ("1111", "weights: got a string"),
    ([1, 1, [1, 2], 1], "weights: ragged"),
    ([1, 1, 1], r"weights: must have shape \(4,\)"),
    ([1, np.nan, np.nan, 1], "weights: must be finite"),
    ([1, np.inf, np.nan, 1], "weights: must be finite"),
    ([1, 1, 1, 1], r"weights: .* violate \(21\.6\)"),
    ([0, 0, np.nan, 1], "weights: w11 is 1.0|weights: .*more than one is zero|solve: .*coefficient vanishes"),
])
def test_bad_weights(weights, match):
    with pytest.raises(GeometryError, match=match):
        BirationalQuad(SEED_QUAD, weights)


@pytest.mark.parametrize("solve", ["22", "Q01", 4, -1, 1.5, True, "", [2]])
def test_bad_solve_corner(solve):
    with pytest.raises(GeometryError, match="solve"):
        BirationalQuad(SEED_QUAD, solve=solve)


def test_unsolvable_corner_names_solve():
    # Q11 on the segment Q10 Q01: w11 must be 0, and the coefficient of w01 vanishes
    with pytest.raises(GeometryError, match=r"solve: \(21\.6\) cannot be solved for w01"):
        BirationalQuad([(0, 0), (4, 0), (0, 4), (2, 2)], solve="01")


def test_solve_weight_names_its_arguments():
    with pytest.raises(GeometryError, match="free: corner 'x'"):
        qm.solve_weight(SEED_QUAD, [1, 1, 1, 1], "x")
    with pytest.raises(GeometryError, match="weights: w10 is inf"):
        qm.solve_weight(SEED_QUAD, [1, np.inf, 1, 1], 2)
    with pytest.raises(GeometryError, match=r"weights: must have shape \(4,\)"):
        qm.solve_weight(SEED_QUAD, [1, 1], 2)
    with pytest.raises(GeometryError, match="weights: the solved weight w01 overflows"):
        qm.solve_weight(SEED_QUAD, [1e300, 1e-300, np.nan, 1e300], 2)


@pytest.mark.parametrize("s, t, error, match", [
    (np.nan, 0.5, DomainError, "s: parameter nan"),
    (0.5, np.inf, DomainError, "t: parameter inf"),
    ("half", 0.5, GeometryError, "s: got a string"),
    (None, 0.5, GeometryError, "s: got None"),
    (0.5, 1j, GeometryError, "t: complex"),
    ([0.1, 0.2], [0.1, 0.2, 0.3], DomainError, "s, t: shapes"),
])
def test_bad_parameters(quad, s, t, error, match):
    for method in (quad.forward, quad.forward_homogeneous, quad.jacobian):
        with pytest.raises(error, match=match):
            method(s, t)


@pytest.mark.parametrize("points, match", [
    (None, "points: got None"),
    (np.zeros((3, 4)), r"points: must have shape \(N, 2\)"),
    ([[1, 2], [3]], "points: ragged"),
    ([[1 + 1j, 2]], "points: complex"),
    ([["a", "b"]], "points: expected numbers"),
])
def test_bad_points(quad, points, match):
    with pytest.raises(GeometryError, match=match):
        quad.inverse(points)


def test_nonfinite_points_are_flagged_not_guessed(quad):
    st_, flag = quad.inverse([(np.inf, 1.0), (np.nan, 2.0), (8.0, 4.0)], return_singular=True)
    assert flag.tolist() == [True, True, False] and np.isnan(st_[:2]).all()


def test_isolines_and_surface_arguments(quad):
    with pytest.raises(DomainError, match="s: must be finite"):
        quad.s_isoline(np.nan)
    with pytest.raises(DomainError, match="t: must be finite"):
        quad.t_isoline(np.inf)
    with pytest.raises(GeometryError, match="n: must be >= 2"):
        quad.s_isoline(0.5, 1)
    with pytest.raises(GeometryError, match="n: expected an integer"):
        quad.t_isoline(0.5, 2.5)
    with pytest.raises(GeometryError, match="n: must be <= 1000000"):
        quad.s_isoline(0.5, 10 ** 9)
    with pytest.raises(GeometryError, match="z: must be finite"):
        quad.to_bezier_surface(z=np.nan)


def test_newton_peer_iterations():
    with pytest.raises(GeometryError, match="iterations: must be >= 0"):
        qm.bilinear_inverse_newton(SEED_QUAD, [(8, 4)], iterations=-1)
    with pytest.raises(GeometryError, match="iterations: must be <= 100"):
        qm.bilinear_inverse_newton(SEED_QUAD, [(8, 4)], iterations=10 ** 9)
    with pytest.raises(GeometryError, match="corners: corners Q00 and Q10 coincide"):
        qm.bilinear_inverse_roots([(0, 0), (0, 0), (0, 1), (1, 1)], [(0.5, 0.5)])


# ---------------------------------------------------------------- meshes
@pytest.mark.parametrize("tol", [np.nan, -1.0, 0.0, np.inf, "1e-12", None, True])
def test_mesh_inverse_tolerance(mesh, tol):
    """QuadMesh.inverse(tol=nan) used to be accepted (and matched nothing)."""
    with pytest.raises(ToleranceError, match="tol"):
        mesh.inverse([(0.5, 0.5)], tol=tol)


def test_mesh_inverse_tolerance_above_the_square(mesh):
    with pytest.raises(ToleranceError, match="tol: 0.7 is a fraction of the unit square"):
        mesh.inverse([(0.5, 0.5)], tol=0.7)


@pytest.mark.parametrize("index, match", [(1.5, "quad: index 1.5 is not an integer"),
                                          (4, r"quad: index 4 is outside 0\.\.3"),
                                          (-1, r"quad: index -1 is outside 0\.\.3"),
                                          (np.nan, "quad: non-finite value")])
def test_mesh_forward_quad_index(mesh, index, match):
    error = GeometryError if np.isnan(index) else DomainError
    with pytest.raises(error, match=match):
        mesh.forward(index, 0.5, 0.5)


def test_mesh_forward_parameters(mesh):
    with pytest.raises(DomainError, match="s: parameter nan"):
        mesh.forward(0, np.nan, 0.5)
    with pytest.raises(DomainError, match="quad: 3 indices for 2 parameters"):
        mesh.forward([0, 1, 2], [0.5, 0.5], [0.5, 0.5])


@pytest.mark.parametrize("vertices, quads, error, match", [
    (None, GRID_F, GeometryError, "vertices: got None"),
    (np.hstack([GRID_V, GRID_V[:, :1]]), GRID_F, GeometryError, "vertices: points must have 2 coordinates"),
    (np.where(GRID_V == 2, np.nan, GRID_V), GRID_F, GeometryError, "vertices: non-finite"),
    (GRID_V, GRID_F + 0.5, TopologyError, "quads: vertex index 0.5 is not an integer"),
    (GRID_V, GRID_F[:, :3], TopologyError, r"quads: must have shape \(F, 4\)"),
    (GRID_V, [[0, 3, 1, 10 ** 30]], TopologyError, "quads: a quad refers to vertex 1000000000000000019884624838656"),
    (GRID_V, [[0, 3, 1, -1]], TopologyError, "quads: a quad refers to vertex -1"),
    (GRID_V, "0314", TopologyError, "quads: got a string"),
    (GRID_V, [[0, 3, 3, 4]], TopologyError, "repeats a vertex"),
    (GRID_V, [[0, 1, 2, 5]], GeometryError, "quads: quad 0: three of its corners are collinear"),
])
def test_bad_meshes(vertices, quads, error, match):
    with pytest.raises(error, match=match):
        QuadMesh(vertices, quads)


def test_mesh_weights_argument():
    with pytest.raises(GeometryError, match=r"weights: must have shape \(9,\)"):
        QuadMesh(GRID_V, GRID_F, np.ones(4))
    with pytest.raises(GeometryError, match="weights: non-finite"):
        QuadMesh(GRID_V, GRID_F, np.full(9, np.nan))


def test_mesh_size_is_bounded():
    n = qm.MAX_MESH_QUADS + 1
    v = np.array([(i, j) for i in range(n + 1) for j in range(2)], float)
    f = np.array([(2 * i, 2 * i + 2, 2 * i + 1, 2 * i + 3) for i in range(n)])
    with pytest.raises(ResourceError, match="quads: 1001 quads, above the limit of 1000|vertices"):
        qm.mesh_weights(v, f)


# ---------------------------------------------------------------- image warping
TEX = np.ones((4, 4, 4))


@pytest.mark.parametrize("texture, match", [
    (np.ones((4, 4)), r"texture: must have shape \(H, W, C\)"),
    (np.full((2, 2, 4), np.nan), "texture: non-finite"),
    (None, "texture: got None"),
])
def test_bad_texture(texture, match):
    with pytest.raises(GeometryError, match=match):
        qm.sample_texture(texture, [0.5], [0.5])


def test_sample_texture_coordinates():
    with pytest.raises(DomainError, match="u, v: 2 and 1 values"):
        qm.sample_texture(TEX, [0.5, 0.5], [0.5])
    with pytest.raises(GeometryError, match="u: got None"):
        qm.sample_texture(TEX, None, [0.5])


@pytest.mark.parametrize("bbox, shape, error, match", [
    ((0, 0, np.nan, 1), (4, 4), GeometryError, "bbox: non-finite"),
    ((0, 0, 1), (4, 4), GeometryError, "bbox: must be"),
    ((1, 0, 0, 1), (4, 4), GeometryError, "bbox: needs xmin < xmax"),
    ((0, 0, 1, 1), (0, 4), GeometryError, r"shape\[0\] \(H\): must be >= 1"),
    ((0, 0, 1, 1), (4, 2.5), GeometryError, r"shape\[1\] \(W\): expected an integer"),
    ((0, 0, 1, 1), 4, GeometryError, "shape: must be"),
    ((0, 0, 1, 1), (10 ** 6, 10 ** 6), ResourceError, "shape: 1000000 x 1000000 pixels"),
    ((0, 0, 1, 1), (16000, 16000), ResourceError, "shape: a warp of 16000 x 16000 pixels: needs"),
])
def test_bad_raster(quad, bbox, shape, error, match):
    with pytest.raises(error, match=match):
        qm.pixel_centres(bbox, shape)
    with pytest.raises(error, match=match):
        qm.warp_image(quad, TEX, bbox, shape)


def test_warp_arguments(quad, mesh):
    with pytest.raises(GeometryError, match="quad: expected a BirationalQuad"):
        qm.warp_image(SEED_QUAD, TEX, (0, 0, 1, 1), (4, 4))
    with pytest.raises(GeometryError, match="mesh: expected a QuadMesh"):
        qm.warp_image_mesh(quad, TEX, (0, 0, 1, 1), (4, 4), np.zeros((1, 2, 2)))
    with pytest.raises(GeometryError, match=r"quad_uv: must have shape \(4, 2, 2\)"):
        qm.warp_image_mesh(mesh, TEX, (0, 0, 1, 1), (4, 4), np.zeros((1, 2, 2)))


def test_warp_memory_estimate_is_documented():
    """The estimate the raster check uses: a 1000 x 1000 RGBA warp needs about 336 MB at its peak."""
    assert qm.warp_bytes((1000, 1000), 4) == 1000 * 1000 * 8 * (22 + 20)


def test_caller_arrays_stay_writable():
    """The map keeps read-only copies; the caller's own arrays are neither frozen nor shared."""
    q = np.array(SEED_QUAD, float)
    v = GRID_V.copy()
    quad = BirationalQuad(q)
    mesh = QuadMesh(v, GRID_F)
    q[0, 0] = 1.0
    v[0, 0] = 0.5
    assert quad.corners[0, 0] == 0.0 and mesh.vertices[0, 0] == 0.0

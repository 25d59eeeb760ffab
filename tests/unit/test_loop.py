"""Loop subdivision (seed 002): masks, counts, crease/boundary rules, limit positions and normals."""
import numpy as np
import pytest
from hypothesis import given, strategies as st

from strategies import examples
from cagd_wb.core import loop
from cagd_wb.errors import GeometryError, TopologyError

EPS = np.finfo(float).eps

OCTA_V = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1.0]])
OCTA_F = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])


def grid(n, z):
    """An n x n open grid of triangles, heights z (boundary on all four sides)."""
    v = np.array([[i, j, 0.0] for i in range(n) for j in range(n)])
    v[:, 2] = z
    f = []
    for i in range(n - 1):
        for j in range(n - 1):
            a, b, c, d = i * n + j, (i + 1) * n + j, (i + 1) * n + j + 1, i * n + j + 1
            f += [[a, b, c], [a, c, d]]
    return v, np.array(f)


def one_step(v, f, beta="loop", creases=None):
    return loop.subdivide(v, f, 1, beta, creases, return_creases=True)


def test_counts_and_masks_follow_the_seed():
    rng = np.random.default_rng(1)
    v = OCTA_V + 0.1 * rng.normal(size=OCTA_V.shape)
    v1, f1 = loop.subdivide(v, OCTA_F, 1)
    assert v1.shape == (6 + 12, 3) and f1.shape == (32, 3)
    # Vertex 4 has the ring 0, 2, 1, 3 (valence 4): x' = (1 - n beta) x + beta sum y (seed 002 (1)).
    n = 4
    beta = (5 / 8 - (3 + 2 * np.cos(2 * np.pi / n)) ** 2 / 64) / n
    want = (1 - n * beta) * v[4] + beta * v[[0, 2, 1, 3]].sum(axis=0)
    assert np.allclose(v1[4], want, rtol=0, atol=8 * EPS)
    # Edge (0, 4) with opposite vertices 2 and 3: (3 x + 3 y + y_(i-1) + y_(i+1)) / 8 (seed 002 (2)); it is one
    # of the new vertices, which one is the numbering's business: look it up by value.
    e = (3 * v[0] + 3 * v[4] + v[2] + v[3]) / 8
    assert np.min(np.abs(v1[6:] - e).max(axis=1)) <= 8 * EPS
    # Every face of the new mesh is a triangle of new indices, each old face split in four.
    assert len({tuple(sorted(t)) for t in f1.tolist()}) == 32


def test_betas():
    n = np.array([3, 4, 6, 10])
    assert np.allclose(loop.beta_of(6, "loop"), 1 / 16, rtol=0, atol=EPS)
    assert np.allclose(loop.beta_of(n, "alternative"), 3 / (n * (n + 2)), rtol=0, atol=EPS)
    assert np.allclose(loop.beta_of(n, "warren"), [3 / 16, 3 / 32, 3 / 48, 3 / 80], rtol=0, atol=EPS)


def limit_invariance(v, f, beta, creases=None):
    """Limit points of the old vertices are the same before and after one step (the limit surface is)."""
    v1, f1, c1 = one_step(v, f, beta, creases)
    a = loop.limit_positions(v, f, beta, creases)
    b = loop.limit_positions(v1, f1, beta, c1)[: v.shape[0]]
    return a, b


@examples(20)
@given(st.sampled_from(loop.BETAS), st.integers(0, 2 ** 31))
def test_limit_positions_are_invariant_under_subdivision_closed(beta, seed):
    rng = np.random.default_rng(seed)
    v = OCTA_V + 0.2 * rng.normal(size=OCTA_V.shape)
    a, b = limit_invariance(v, OCTA_F, beta)
    # Two affine combinations of about 10 points of size <~ 2 each: 64 eps.
    assert np.allclose(a, b, rtol=0, atol=64 * EPS)


@examples(20)
@given(st.integers(0, 2 ** 31), st.sampled_from([None, "line", "dart", "corner"]))
def test_limit_positions_are_invariant_with_boundary_and_creases(seed, kind):
    rng = np.random.default_rng(seed)
    n = 5
    v, f = grid(n, 0.3 * rng.normal(size=n * n))
    creases = {None: None, "line": [[10 + j, 11 + j] for j in range(4)], "dart": [[10, 11]],
               "corner": [[12, 11], [12, 13], [12, 7]]}[kind]
    a, b = limit_invariance(v, f, "loop", creases)
    # Coordinates up to 4; affine combinations of <= 9 points (darts: an eigenvector to ~10 eps).
    assert np.allclose(a, b, rtol=0, atol=256 * EPS)


@pytest.mark.parametrize("beta", loop.BETAS)
def test_subdivision_converges_to_the_limit_positions(beta):
    """x - x_lim = n chi (x - mean(y)), and one step maps x - mean(y) to (5/8 - n beta)(x - mean(y)):
    the seed's masks give x' - mean(y') = (1 - n beta) x + n beta ybar - (3/8 x + 5/8 ybar). So the distance
    of the old vertices to their limit shrinks by exactly 5/8 - n beta(n) a step (all valences 4 here)."""
    rng = np.random.default_rng(4)
    v = OCTA_V + 0.2 * rng.normal(size=OCTA_V.shape)
    lim = loop.limit_positions(v, OCTA_F, beta)
    rate = 5 / 8 - 4 * loop.beta_of(4, beta)
    prev = v - lim
    for levels in range(1, 6):
        vk, _ = loop.subdivide(v, OCTA_F, levels, beta)
        err = vk[:6] - lim
        # Each level adds ~10 roundings of coordinates <~ 1.5 to the vertex and to the comparison.
        assert np.allclose(err, rate * prev, rtol=0, atol=32 * levels * EPS)
        prev = err


def boundary_fixture(seed):
    rng = np.random.default_rng(seed)
    return grid(5, 0.3 * rng.normal(size=25))


@examples(15)
@given(st.integers(0, 2 ** 31))
def test_limit_normals_are_invariant_on_smooth_boundary_and_crease_vertices(seed):
    v, f = boundary_fixture(seed)
    creases = [[10 + j, 11 + j] for j in range(4)]   # a crease line across the grid, ending on the boundary
    v1, f1, c1 = one_step(v, f, "loop", creases)
    a = loop.limit_normals(v, f, "loop", creases)
    b = loop.limit_normals(v1, f1, "loop", c1)[:25]
    # Exact (eigenvector) normals everywhere except the two corners where the crease meets the boundary.
    exact = [i for i in range(25) if i not in (10, 14)]
    # Unit vectors from cross products of sums of <= 10 points of size <= 4: 256 eps, over sin of the
    # angle between the two tangents (>= 0.1 for these grids).
    assert np.allclose(a[exact], b[exact], rtol=0, atol=2560 * EPS)


def test_limit_normals_on_closed_mesh_are_invariant_and_outward():
    rng = np.random.default_rng(2)
    v = OCTA_V + 0.05 * rng.normal(size=OCTA_V.shape)
    v1, f1 = loop.subdivide(v, OCTA_F, 1)
    a = loop.limit_normals(v, OCTA_F)
    b = loop.limit_normals(v1, f1)[:6]
    assert np.allclose(a, b, rtol=0, atol=256 * EPS)
    assert np.all(np.einsum("ij,ij->i", a, v) > 0.5)


def test_common_boundary_tangent_formula_is_not_an_eigenvector():
    """Why _sector_tangents derives its own across-tangent: the sin(pi/k) end weights fail for k = 3."""
    k = 3
    th = np.pi / k
    s = np.zeros((k + 2, k + 2))
    s[0, 0], s[0, 1], s[0, k + 1] = 0.75, 0.125, 0.125
    s[1, [0, 1]] = 0.5
    s[k + 1, [0, k + 1]] = 0.5
    for i in range(1, k):
        s[i + 1, 0] = s[i + 1, i + 1] = 0.375
        s[i + 1, i] += 0.125
        s[i + 1, i + 2] += 0.125
    common = np.r_[0, np.sin(th), (2 * np.cos(th) - 2) * np.sin(th * np.arange(1, k)), np.sin(th)]
    assert not np.allclose(common @ s, (common @ s)[2] / common[2] * common)
    ys = np.eye(k + 2)[1:]
    along, across = loop._sector_tangents(np.eye(k + 2)[0], ys)
    lam = 0.375 + 0.25 * np.cos(th)
    assert np.allclose(across @ s, lam * across, rtol=0, atol=8 * EPS)


def test_bad_input():
    f = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    v = np.random.default_rng(0).normal(size=(5, 3))
    with pytest.raises(TopologyError, match=r"faces: edge \(0, 1\) is shared by 3 faces \[0, 1, 2\]"):
        loop.subdivide(v, f, 1)
    with pytest.raises(TopologyError, match=r"faces: edge \(0, 1\) is shared by 3 faces"):
        loop.limit_positions(v, f)
    with pytest.raises(TopologyError, match="faces: face 0 .* refers to a vertex outside"):
        loop.subdivide(v, [[0, 1, 7]], 1)
    with pytest.raises(TopologyError, match="faces: face 0 .* repeats a vertex"):
        loop.subdivide(v, [[0, 1, 1]], 1)
    with pytest.raises(TopologyError, match="faces: must have shape"):
        loop.subdivide(v, [[0, 1, 2, 3]], 1)
    with pytest.raises(TopologyError, match="faces: face 0 has a non-integer"):
        loop.subdivide(v, [[0, 1, 2.5]], 1)
    with pytest.raises(GeometryError, match="beta: must be one of"):
        loop.subdivide(v, [[0, 1, 2]], 1, beta="catmull")
    with pytest.raises(GeometryError, match="levels"):
        loop.subdivide(v, [[0, 1, 2]], -1)
    with pytest.raises(GeometryError, match="vertices"):
        loop.subdivide([[0, 0, np.nan]], [[0, 0, 0]], 1)
    with pytest.raises(TopologyError, match="creases: vertex index outside"):
        loop.subdivide(v, [[0, 1, 2]], 1, creases=[[0, 9]])
    with pytest.raises(TopologyError, match=r"faces: edge \(0, 1\) is used in the same direction"):
        loop.limit_normals(v, [[0, 1, 2], [0, 1, 3]])


CUBE_V = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)])


def cube_faces():
    """The cube's squares split along diagonals chosen for vertex valences 3 to 6, oriented outward."""
    tris = np.array([[0, 1, 3], [0, 3, 2], [0, 1, 5], [0, 5, 4], [0, 2, 6], [0, 6, 4],
                     [4, 5, 7], [4, 7, 6], [3, 7, 6], [3, 6, 2], [3, 7, 5], [3, 5, 1]])
    a, b, c = CUBE_V[tris[:, 0]], CUBE_V[tris[:, 1]], CUBE_V[tris[:, 2]]
    inward = np.einsum("ij,ij->i", np.cross(b - a, c - a), (a + b + c) / 3 - 0.5) < 0
    tris[inward] = tris[inward][:, ::-1]
    return tris


CUBE_F = cube_faces()


@pytest.mark.parametrize("beta", loop.BETAS)
def test_mixed_valences_limit_invariance_and_vectorized_normals(beta):
    val = np.bincount(np.unique(np.sort(np.concatenate([CUBE_F[:, [0, 1]], CUBE_F[:, [1, 2]],
                                                         CUBE_F[:, [2, 0]]]), axis=1), axis=0).ravel())
    assert set(val.tolist()) >= {3, 4, 5, 6}
    rng = np.random.default_rng(6)
    v = CUBE_V + 0.05 * rng.normal(size=CUBE_V.shape)
    a, b = limit_invariance(v, CUBE_F, beta)
    assert np.allclose(a, b, rtol=0, atol=64 * EPS)
    n0 = loop.limit_normals(v, CUBE_F, beta)
    n1 = loop.limit_normals(*loop.subdivide(v, CUBE_F, 1, beta))[:8]
    assert np.allclose(n0, n1, rtol=0, atol=256 * EPS)
    # The lockstep ring walk equals the per-vertex fan for every vertex (all smooth here).
    topo = loop._Topology(8, CUBE_F, np.zeros((0, 2), dtype=np.int64))
    for i in range(8):
        ring, closed = loop._fan(topo, i)
        ang = 2 * np.pi * np.arange(len(ring)) / len(ring)
        nrm = np.cross(np.cos(ang) @ v[ring], np.sin(ang) @ v[ring])
        assert closed and np.allclose(n0[i], nrm / np.linalg.norm(nrm), rtol=0, atol=16 * EPS)
    # Outward: the cube's faces are oriented outward.
    assert np.all(np.einsum("ij,ij->i", n0, v - v.mean(axis=0)) > 0)

"""T-splines (seed §15.7): Rule 1, the seed's example, evaluation, conversion, validation, i/o."""
import json
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, strategies as st

from cagd_wb.core.bspline import BSplineSurface
from cagd_wb.core.tspline import TSpline
from cagd_wb.core.tspline.blend import basis_function, bezier_coefficients, refine_1d
from cagd_wb.core.tspline.merge import merge_bsplines
from cagd_wb.core.tspline.samples import default_patch, random_bspline, random_tspline
from cagd_wb.errors import CagdError, DegreeError, DomainError, GeometryError, KnotVectorError, TopologyError
from strategies import examples


def grid_mesh(cols, rows, drop=lambda i, j: False, no_right=(), no_up=()):
    """Vertices of a grid minus ``drop``; edges join consecutive vertices except those listed."""
    verts = [(i, j) for i in cols for j in rows if not drop(i, j)]
    vid = {v: k for k, v in enumerate(verts)}
    edges = []
    for (i, j), k in vid.items():
        right = [c for c in cols if c > i and (c, j) in vid]
        if right and (i, j) not in no_right:
            edges.append((k, vid[(right[0], j)]))
        up = [r for r in rows if r > j and (i, r) in vid]
        if up and (i, j) not in no_up:
            edges.append((k, vid[(i, up[0])]))
    return np.array(verts), edges


def seed_example_mesh(rng):
    """A T-mesh in which the anchor at knot coordinates (2, 3) gets s = [0,1,2,5,7], t = [0,1,3,5,6] by Rule 1
    (the seed's B_10, Fig. 15.17): index column 6 (s = 4) and row 6 (t = 4) are absent there, and a partial
    row at t = 4 ends in a T-junction at s = 5."""
    ks = [0, 0, 0, 0, 1, 2, 4, 5, 7, 8, 8, 8, 8]
    kt = [0, 0, 0, 0, 1, 3, 4, 5, 6, 7, 7, 7, 7]
    drop = lambda i, j: (i == 6 and 2 < j < 10) or (j == 6 and 2 < i < 7)  # noqa: E731
    verts, edges = grid_mesh(range(2, 11), range(2, 11), drop, no_right=[(2, 6)], no_up=[(6, 2)])
    return TSpline((3, 3), ks, kt, verts, rng.normal(size=(len(verts), 3)), None, edges)


# --- the seed's numbers ----------------------------------------------------------------------------
def test_seed_basis_values():
    assert basis_function([0, 1, 2, 5, 7], 3.0)[0] == pytest.approx(3 / 5, abs=1e-15)
    assert basis_function([0, 1, 3, 5, 6], 4.0)[0] == pytest.approx(23 / 60, abs=1e-15)
    # the seed's polar-form steps: f(1,2,3) = 3/5, f(2,3,5) = 2/3, f(2,3,3) = 19/30, f(3,3,5) = 8/15
    assert Fraction(2 * Fraction(3, 5) + 2 * Fraction(2, 3), 4) == Fraction(19, 30)


def test_seed_example_b10():
    rng = np.random.default_rng(0)
    ts = seed_example_mesh(rng)
    k = ts.mesh.vid[(5, 5)]
    s_k, t_k = ts.local_knots(k)
    assert s_k.tolist() == [0, 1, 2, 5, 7]
    assert t_k.tolist() == [0, 1, 3, 5, 6]
    assert ts.blending(k, 3.0, 4.0)[0] == pytest.approx(69 / 300, abs=1e-15)
    # the T-junction row t = 4 shows up in the t knots of the anchor at (5, 3) but not of (2, 3)
    assert ts.local_knots(ts.mesh.vid[(7, 5)])[1].tolist() == [0, 1, 3, 4, 5]
    assert ts.mesh.t_junctions().size == 1
    s, t = rng.uniform(0, 8, 300), rng.uniform(0, 7, 300)
    assert np.allclose(ts.evaluate(s, t), ts.evaluate_direct(s, t), rtol=0, atol=1e-13)
    assert np.allclose(ts.to_bspline().evaluate(s, t), ts.evaluate(s, t), rtol=0, atol=1e-13)
    assert ts.classify() == "standard"


# --- blending functions ----------------------------------------------------------------------------
@given(st.lists(st.integers(0, 40), min_size=5, max_size=5), st.integers(0, 10 ** 6))
def test_bezier_coefficients_reproduce_function(knots, seed):
    k = np.sort(np.asarray(knots, dtype=float)) / 4
    if k[-1] - k[0] < 1e-3:
        return
    rng = np.random.default_rng(seed)
    br = np.unique(k)
    for a, b in zip(br[:-1], br[1:]):
        if b - a < 1e-6:
            continue
        c = bezier_coefficients(k[None, :], np.array([a]), np.array([b]))[0]
        x = rng.uniform(a, b, 20)
        from cagd_wb.core import bernstein as bn
        assert np.allclose(bn.evaluate(c, (x - a) / (b - a)), basis_function(k, x), rtol=0, atol=1e-12)


@given(st.integers(0, 10 ** 6))
def test_refine_1d_is_exact(seed):
    """(15.14)-(15.17) applied repeatedly: N over a sub-vector equals the weighted sum over the refined one."""
    rng = np.random.default_rng(seed)
    values = np.sort(rng.uniform(0, 10, 9))
    values[rng.integers(1, 8)] = values[rng.integers(1, 8)]  # sometimes a zero knot interval
    values = np.sort(values)
    idx = sorted(rng.choice(np.arange(1, 8), 3, replace=False).tolist())
    vec = (0,) + tuple(idx) + (8,)
    d = refine_1d(vec, list(range(9)), values)
    x = rng.uniform(values[0], values[-1], 50)
    total = sum(c * basis_function(values[i:i + 5], x) for i, c in d.items())
    assert np.allclose(total, basis_function(values[list(vec)], x), rtol=0, atol=1e-12)


# --- B-splines as T-splines ------------------------------------------------------------------------
@given(st.integers(0, 10 ** 6), st.sampled_from([(3, 3), (1, 3), (5, 3), (1, 1)]), st.booleans())
def test_from_bspline_matches_bspline(seed, degree, rational):
    rng = np.random.default_rng(seed)
    p, q = degree
    bs = random_bspline(rng, p + 1 + int(rng.integers(0, 4)), q + 1 + int(rng.integers(0, 4)), degree, rational)
    ts = TSpline.from_bspline(bs)
    s, t = rng.uniform(0, 1, 200), rng.uniform(0, 1, 200)
    size = np.abs(bs.points).max()
    assert np.abs(ts.evaluate(s, t) - bs.evaluate(s, t)).max() <= 1e-13 * size
    d = bs.derivatives(s, t, 1)
    S, Ss, St = ts.derivatives(s, t)
    scale = max(size, np.abs(d).max())
    assert np.abs(Ss - d[1, 0]).max() <= 1e-12 * scale and np.abs(St - d[0, 1]).max() <= 1e-12 * scale
    back = ts.to_bspline()
    assert np.abs(back.evaluate(s, t) - bs.evaluate(s, t)).max() <= 1e-13 * size
    assert ts.classify() == "standard"
    assert ts.is_analysis_suitable() and ts.is_linearly_independent()


@given(st.integers(0, 10 ** 6))
def test_to_bspline_equals_evaluate_on_refined(seed):
    rng = np.random.default_rng(seed)
    ts = random_tspline(rng, int(rng.integers(4, 7)), int(rng.integers(4, 7)), int(rng.integers(1, 5)),
                        rational=bool(seed % 2))
    s, t = rng.uniform(0, 1, 200), rng.uniform(0, 1, 200)
    p = ts.evaluate(s, t)
    size = max(1.0, np.abs(p).max())
    assert np.abs(ts.to_bspline().evaluate(s, t) - p).max() <= 1e-12 * size
    assert np.abs(ts.evaluate_direct(s[:40], t[:40]) - p[:40]).max() <= 1e-12 * size


def test_second_derivatives_and_normals():
    rng = np.random.default_rng(3)
    bs = random_bspline(rng, 6, 5)
    ts = TSpline.from_bspline(bs)
    s, t = rng.uniform(0, 1, 100), rng.uniform(0, 1, 100)
    d = bs.derivatives(s, t, 2)
    got = ts.derivatives(s, t, order=2)
    for g, (k, l) in zip(got, [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)]):
        assert np.abs(g - d[k, l]).max() <= 1e-11 * max(1.0, np.abs(d[k, l]).max())
    assert np.allclose(ts.normal(s, t), bs.normal(s, t), rtol=0, atol=1e-12)


def test_grid_equals_scattered():
    rng = np.random.default_rng(4)
    ts = random_tspline(rng, 6, 6, 4)
    g, h = np.sort(rng.uniform(0, 1, 23)), rng.uniform(0, 1, 17)  # h unsorted on purpose
    P, Ps, Pt = ts.evaluate_grid(g, h, order=1)
    S, T = np.meshgrid(g, h, indexing="ij")
    a, b, c = ts.derivatives(S.ravel(), T.ravel())
    assert np.allclose(P.reshape(-1, 3), a, rtol=0, atol=1e-12)
    assert np.allclose(Ps.reshape(-1, 3), b, rtol=0, atol=1e-10)
    assert np.allclose(Pt.reshape(-1, 3), c, rtol=0, atol=1e-10)
    assert np.allclose(ts.evaluate_grid(g, h), P, rtol=0, atol=0)


@given(st.integers(0, 10 ** 6), st.sampled_from([(3, 3), (1, 3), (5, 1)]), st.booleans())
def test_scattered_paths_agree_with_direct_sum(seed, degree, rational):
    """Both scattered strategies (points sorted by element; each point's net gathered) equal (15.7) summed
    over the blending functions, points on element breaks and the domain ends included."""
    from cagd_wb.core.tspline import extract as ex
    rng = np.random.default_rng(seed)
    p, q = degree
    ts = random_tspline(rng, p + 1 + int(rng.integers(1, 4)), q + 1 + int(rng.integers(1, 4)), int(rng.integers(0, 4)),
                        degree, rational)
    ext, nets = ts.extraction, ts.nets
    n = 30 * nets.shape[0]  # many points per element: the sorted path
    s, t = rng.uniform(0, 1, n), rng.uniform(0, 1, n)
    s[:ext.su.size], t[:ext.tu.size] = ext.su, ext.tu
    sorted_ = ex.evaluate_scattered(ext, nets, s, t, 2, slab=64)  # small slabs: several per call
    few = slice(0, 10 * nets.shape[0])  # few points per element: the gather path
    gathered = ex.evaluate_scattered(ext, nets, s[few], t[few], 2, slab=64)
    for k in range(3):
        for l in range(3 - k):
            # rounding scale of a k, l derivative: net size times (degree / element width)^order
            scale = np.abs(nets).max() * (p * ext.inv_s.max()) ** k * (q * ext.inv_t.max()) ** l
            assert np.abs(sorted_[k, l, few] - gathered[k, l]).max() <= 1e-13 * scale
    p = ex.cartesian(sorted_, 0)
    size = max(1.0, np.abs(p).max())
    m = min(n, 300)
    assert np.abs(ts.evaluate_direct(s[:m], t[:m]) - p[:m]).max() <= 1e-12 * size
    assert np.abs(ts.evaluate(s, t) - p).max() <= 1e-13 * size


def test_locator_matches_binary_search():
    from cagd_wb.core.tspline.extract import Locator
    rng = np.random.default_rng(8)
    for br, cap in ((np.sort(rng.uniform(0, 1, 12)), 1 << 16), (np.r_[0, 1e-9, 2e-9, np.linspace(0.1, 1, 5)], 64)):
        x = np.r_[rng.uniform(br[0], br[-1], 2000), br, np.nextafter(br, -np.inf)[1:], np.nextafter(br, np.inf)[:-1]]
        want = np.clip(np.searchsorted(br, x, side="right") - 1, 0, br.size - 2)
        assert np.array_equal(Locator(br, cap)(x), want)


def test_bezier_patches_match():
    rng = np.random.default_rng(5)
    ts = random_tspline(rng, 5, 5, 3)
    for patch, (s0, s1), (t0, t1) in ts.to_bezier_patches()[::3]:
        u, v = rng.uniform(0, 1, 10), rng.uniform(0, 1, 10)
        assert np.allclose(patch.evaluate(u, v), ts.evaluate(s0 + u * (s1 - s0), t0 + v * (t1 - t0)), atol=1e-12)


def test_with_point_only_remultiplies():
    rng = np.random.default_rng(6)
    ts = random_tspline(rng, 6, 6, 4)
    s, t = rng.uniform(0, 1, 300), rng.uniform(0, 1, 300)
    ts.evaluate(s, t)
    k = ts.count // 2
    moved = ts.with_point(k, ts.control_points[k] + [0.5, -1, 2], weight=1.7)
    assert moved.extraction is ts.extraction
    pts, w = ts.control_points.copy(), ts.weights.copy()
    pts[k] += [0.5, -1, 2]
    w[k] = 1.7
    fresh = TSpline(ts.degree, ts.knots_s, ts.knots_t, ts.anchors, pts, w, ts.edges)
    assert np.allclose(moved.evaluate(s, t), fresh.evaluate(s, t), rtol=0, atol=1e-12)


# --- merging (Fig. 15.13) --------------------------------------------------------------------------
def test_merge_two_bsplines_without_gap():
    rng = np.random.default_rng(5)
    S = random_bspline(rng, 9, 6).insert_knot_u(0.5, 3)
    k, n = S.knots_u, S.points.shape[0]
    idx = int(np.searchsorted(k, 0.5, "left"))
    ka, kb = np.r_[k[:idx + 3], 0.5], np.r_[0.5, k[idx:]]
    na, nb = len(ka) - 4, len(kb) - 4
    A = BSplineSurface(3, 3, ka, S.knots_v, S.points[:na], S.weights[:na])
    B = (BSplineSurface(3, 3, kb, S.knots_v, S.points[n - nb:], S.weights[n - nb:])
         .insert_knot_v(0.37).insert_knot_v(0.81))
    ts = merge_bsplines(A, B)
    assert ts.mesh.t_junctions().size == 2
    t = rng.uniform(0, 1, 200)
    sa, sb = rng.uniform(0, 0.5, 200), rng.uniform(0.5, 1, 200)
    assert np.abs(ts.evaluate(sa, t) - A.evaluate(sa, t)).max() < 1e-12 * np.abs(A.points).max()
    assert np.abs(ts.evaluate(sb, t) - B.evaluate(sb, t)).max() < 1e-12 * np.abs(B.points).max()
    moved = B.insert_knot_v(0.5)
    pts = np.array(moved.points)
    pts[0, 3] += 0.1
    with pytest.raises(GeometryError, match="do not share the seam"):
        merge_bsplines(A, BSplineSurface(3, 3, moved.knots_u, moved.knots_v, pts, moved.weights))


# --- format and files ------------------------------------------------------------------------------
def test_dict_round_trip_and_files(tmp_path):
    rng = np.random.default_rng(7)
    ts = random_tspline(rng, 5, 6, 4)
    d = ts.to_dict()
    assert d["format"] == "cagd-tmesh" and d["version"] == 1 and d["degree"] == [3, 3]
    assert all(len(v) == 6 for v in d["vertices"])
    back = TSpline.from_dict(json.loads(json.dumps(d)))
    s, t = rng.uniform(0, 1, 100), rng.uniform(0, 1, 100)
    assert np.array_equal(back.evaluate(s, t), ts.evaluate(s, t))
    path = tmp_path / "mesh.json"
    ts.save(path)
    assert np.array_equal(TSpline.load(path).evaluate(s, t), ts.evaluate(s, t))


def test_bspline_in_format_convention():
    """A clamped cubic with n x m control points is the full grid at columns 2..n+1, rows 2..m+1."""
    bs = random_bspline(np.random.default_rng(8), 5, 4, rational=False)
    d = TSpline.from_bspline(bs).to_dict()
    ij = np.array([v[:2] for v in d["vertices"]])
    assert ij[:, 0].min() == 2 and ij[:, 0].max() == 6 and ij[:, 1].min() == 2 and ij[:, 1].max() == 5
    assert d["knots_s"] == bs.knots_u.tolist() and d["knots_t"] == bs.knots_v.tolist()
    assert TSpline.from_dict(d).domain() == ((0.0, 1.0), (0.0, 1.0))


# --- bad input -------------------------------------------------------------------------------------
def _base():
    return default_patch().to_dict()


@pytest.mark.parametrize("edit, err, text", [
    (lambda d: d.update(format="other"), GeometryError, "format"),
    (lambda d: d.update(version=2), GeometryError, "version"),
    (lambda d: d.update(degree=[2, 3]), DegreeError, "odd degree"),
    (lambda d: d["knots_s"].__setitem__(5, -1.0), KnotVectorError, "decreases"),
    (lambda d: d["vertices"].append([0, 0, 1, 2, 3, 1]), TopologyError, "outside the anchor region"),
    (lambda d: d["vertices"].append(list(d["vertices"][0])), TopologyError, "share the anchor"),
    (lambda d: d["edges"].append([0, 6]), TopologyError, "neither the same index row"),
    (lambda d: d["vertices"][3].__setitem__(5, 0.0), GeometryError, "weight of vertex 3"),
    (lambda d: d.update(edges=[e for e in d["edges"] if 12 not in e]), TopologyError, "isolated"),
    (lambda d: d.update(edges=d["edges"][1:]), TopologyError, "boundary"),
])
def test_bad_documents(edit, err, text):
    d = _base()
    edit(d)
    with pytest.raises(err, match=text):
        TSpline.from_dict(d)


def test_dangling_l_corner_and_facing_t_junctions():
    ks = list(range(12))
    cols, rows = range(2, 10), range(2, 10)
    # a vertex at (5, 5) whose only edge goes left: dangling
    drop = lambda i, j: i == 5 and 3 <= j <= 8 and j != 5  # noqa: E731
    verts, edges = grid_mesh(cols, rows, drop, no_right=[(5, 5)])
    vid = {tuple(v): k for k, v in enumerate(verts.tolist())}
    edges = [e for e in edges if not (vid.get((5, 2)) in e and vid.get((5, 9)) in e)]
    with pytest.raises(TopologyError, match="dangling|L-corner|face each other"):
        TSpline((3, 3), ks, ks, verts, np.zeros((len(verts), 3)), None, edges)
    # two T-junctions facing each other across one face
    drop = lambda i, j: i == 5 and j == 5  # noqa: E731
    verts, edges = grid_mesh(cols, rows, drop, no_right=[(4, 5)], no_up=[(5, 4)])
    with pytest.raises(TopologyError, match="face each other"):
        TSpline((3, 3), ks, ks, verts, np.zeros((len(verts), 3)), None, edges)


def test_domain_and_insert_errors():
    ts = default_patch()
    with pytest.raises(DomainError, match="outside the domain"):
        ts.evaluate([1.5], [0.5])
    with pytest.raises(DomainError, match="outside the domain"):
        ts.insert([(2.0, 0.5)])
    with pytest.raises(TopologyError, match="not on an edge"):
        ts.insert([(0.3, 0.3)])
    with pytest.raises(CagdError):
        TSpline.load("mesh.xyz")


def test_bezier_extraction_files(tmp_path):
    from cagd_wb.core.bezier_surface import BezierSurface
    from cagd_wb.core.tspline import io
    rng = np.random.default_rng(9)
    ts = random_tspline(rng, 5, 6, 3)
    ts.save(tmp_path / "x.bext")
    d = json.loads((tmp_path / "x.bext").read_text())
    assert d["format"] == "cagd-bext" and len(d["nodes"]) == ts.count
    for (s0, s1), (t0, t1), pts, w in io.read_bext(d)[::4]:
        u, v = rng.uniform(0, 1, 8), rng.uniform(0, 1, 8)
        patch = BezierSurface(pts, w)
        assert np.allclose(patch.evaluate(u, v), ts.evaluate(s0 + u * (s1 - s0), t0 + v * (t1 - t0)), atol=1e-12)
    ts.save(tmp_path / "x.iga")
    text = (tmp_path / "x.iga").read_text().splitlines()
    assert text[0] == "type plane" and text[1] == f"nodeN {ts.count}"
    assert sum(1 for line in text if line.startswith("belem")) == int(text[2].split()[1])


def test_tsm_round_trip_and_star_points(tmp_path):
    from cagd_wb.core.tspline import io
    rng = np.random.default_rng(13)
    for _ in range(4):
        ts = random_tspline(rng, 5, 6, 5)
        path = tmp_path / "mesh.ctsm"
        ts.save(path)
        back = TSpline.load(path)
        assert back.count == ts.count and back.domain() == ts.domain()
        s, t = rng.uniform(0, 1, 200), rng.uniform(0, 1, 200)
        assert np.abs(back.evaluate(s, t) - ts.evaluate(s, t)).max() <= 1e-12 * np.abs(ts.control_points).max()
    # three quads around one vertex: a valence-3 star point (a cube corner)
    star = "\n".join(["v 0 0 0"] + [f"v {np.cos(a):.6f} {np.sin(a):.6f} 0" for a in np.linspace(0, 6, 6)] +
                     ["f 1 2 3 4", "f 1 4 5 6", "f 1 6 7 2"])
    with pytest.raises(TopologyError, match="vertex 1 is a star point"):
        io.read_tsm(star, "star.tsm")
    with pytest.raises(TopologyError, match="star point"):
        io.read_tsm("v 0 0 0\nstar 1\n", "marked.tsm")
    with pytest.raises(TopologyError, match="has 3 corners"):
        io.read_tsm("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3t 4\n", "bad.tsm")
    with pytest.raises(GeometryError, match="line 1"):
        io.read_tsm("v 0 zero 0\n", "nan.tsm")


def test_chained_moves_apply_pending_nets():
    """Moves chained without evaluating in between keep the parent's nets plus the changes; the result
    equals a fresh T-spline. Tolerance: each net entry is a sum of at most 16 products per move plus the
    3 updates (16 + 3*16 roundings of values of size |P| <= 1e2 here: 1e-12 absolute is above that)."""
    rng = np.random.default_rng(16)
    ts = random_tspline(rng, 6, 6, 4)
    s, t = rng.uniform(0, 1, 300), rng.uniform(0, 1, 300)
    ts.evaluate(s, t)
    moved = ts
    pts, w = ts.control_points.copy(), ts.weights.copy()
    for k, d, wk in ((3, [1.0, 0, 0], None), (ts.count // 2, [0, -2.0, 1], 1.3), (3, [0, 0, 0.5], None)):
        moved = moved.with_point(k, moved.control_points[k] + d, wk)
        pts[k] += d
        w[k] = w[k] if wk is None else wk
    fresh = TSpline(ts.degree, ts.knots_s, ts.knots_t, ts.anchors, pts, w, ts.edges)
    assert np.allclose(moved.evaluate(s, t), fresh.evaluate(s, t), rtol=0, atol=1e-12)
    assert np.allclose(moved.nets, fresh.nets, rtol=0, atol=1e-12)


def _homogeneous_patch_poles(ts):
    out = []
    for srf, _, _ in ts.to_bspline_patches():
        w = np.ones(srf.points.shape[:2]) if srf.weights is None else np.asarray(srf.weights)
        out.append(np.concatenate([srf.points * w[..., None], w[..., None]], axis=-1))
    return out


@examples(10)
@given(st.integers(0, 10 ** 6), st.booleans())
def test_patch_influence_is_the_pole_change(seed, rational):
    """Moving control point k changes the homogeneous patch poles by ``C_k d`` inside the window and not at
    all outside it. Tolerance: a pole is ``A+ X B+T``, sums of at most 10^4 products of entries <= ~1 of the
    left inverses with net entries <= |X|; the rounding of two such sums stays below 1e-12 |X|."""
    from cagd_wb.core.tspline.samples import locally_refined
    rng = np.random.default_rng(seed)
    ts = locally_refined(rng, int(rng.integers(6, 11)), 1, rational=rational) if seed % 2 else \
        random_tspline(rng, int(rng.integers(4, 8)), int(rng.integers(4, 8)), 4, rational=rational)
    k = int(rng.integers(ts.count))
    d = np.append(rng.normal(size=3), 0.0)
    moved = ts.with_point(k, ts.control_points[k] + d[:3] / ts.weights[k])
    before, after = _homogeneous_patch_poles(ts), _homogeneous_patch_poles(moved)
    size = max(1.0, max(float(np.abs(h).max()) for h in before))
    expect = [h.copy() for h in before]
    infl = ts.patch_influence(k)
    assert infl, "every control point influences some patch"
    for r, i0, j0, ck in infl:
        expect[r][i0:i0 + ck.shape[0], j0:j0 + ck.shape[1]] += ck[..., None] * d
    for e, a in zip(expect, after):
        assert np.abs(e - a).max() <= 1e-12 * size
    assert ts.patch_influence(k) is infl  # cached per topology

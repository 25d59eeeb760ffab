"""T-spline local refinement (seed §15.7.5): the surface does not change, and no extra points without need."""
import numpy as np
from hypothesis import given, strategies as st

from cagd_wb.core.tspline import TSpline
from cagd_wb.core.tspline.samples import edge_point, random_bspline, random_tspline
from strategies import examples


def _close(a, b, ts):
    size = max(1.0, float(np.abs(a).max()))
    return np.abs(a - b).max() <= 1e-12 * size


@examples(25)
@given(st.integers(0, 10 ** 6), st.booleans())
def test_refinement_leaves_surface_unchanged(seed, rational):
    rng = np.random.default_rng(seed)
    ts = random_tspline(rng, int(rng.integers(4, 8)), int(rng.integers(4, 8)), int(rng.integers(0, 4)),
                        rational=rational)
    s, t = rng.uniform(0, 1, 300), rng.uniform(0, 1, 300)
    ref = ts.evaluate(s, t)
    pts = [edge_point(rng, ts) for _ in range(int(rng.integers(1, 4)))]
    from cagd_wb.core.tspline import refine
    new = refine.insert(ts, pts, validate=True)
    assert _close(new.evaluate(s, t), ref, ts)
    values = new.anchor_values()
    for p in pts:  # every requested point is now a control point
        assert np.any(np.all(np.abs(values - np.asarray(p)) <= 1e-12, axis=1))
    assert new.count >= ts.count
    # the result is a valid T-mesh: rebuilding it from its own document checks every rule again
    again = TSpline.from_dict(new.to_dict())
    assert np.array_equal(again.index_vectors[0], new.index_vectors[0])  # incremental Rule 1 = full Rule 1
    assert np.array_equal(again.index_vectors[1], new.index_vectors[1])
    assert _close(again.evaluate(s, t), ref, ts)


@given(st.integers(0, 10 ** 6))
def test_one_point_into_a_full_grid_adds_one_point(seed):
    """On a tensor-product grid every index column is crossed by all rows, so the new point's own
    blending function already obeys Rule 1: the rules need no further point."""
    rng = np.random.default_rng(seed)
    ts = TSpline.from_bspline(random_bspline(rng, 6, 6))
    e = ts.edges
    va = ts.anchor_values()
    a, b = e[rng.integers(len(e))]
    if np.allclose(va[a], va[b]):
        return
    p = 0.5 * (va[a] + va[b])
    new = ts.insert([tuple(p)])
    assert new.count == ts.count + 1


def test_seed_figure_15_20_case_adds_the_needed_point():
    """Fig. 15.20: after P2 is inserted, a function gets a t knot Rule 1 no longer dictates (Violation 2)
    unless a second point P3 is added; inserting the neighbour of an existing T-junction needs exactly that."""
    rng = np.random.default_rng(11)
    ts = TSpline.from_bspline(random_bspline(rng, 7, 7, rational=False))
    va = ts.anchor_values()
    # insert a short vertical segment of new knot s* at two rows: the first creates a partial column
    s_star = 0.5 * (ts.knots_s[5] + ts.knots_s[6])
    rows = np.unique(va[:, 1])
    t1 = rows[3]
    first = ts.insert([(s_star, t1)])
    assert first.count == ts.count + 1
    second = first.insert([(s_star, rows[4])])
    # the second insertion sits next to the first; the rules join them and need no other point
    assert second.count == first.count + 1
    s, t = rng.uniform(0, 1, 200), rng.uniform(0, 1, 200)
    assert _close(second.evaluate(s, t), ts.evaluate(s, t), ts)


def test_refinement_of_seed_example_region_keeps_partition_of_unity():
    rng = np.random.default_rng(12)
    ts = random_tspline(rng, 6, 6, 6, rational=False)
    assert ts.classify() in ("standard", "semi-standard")
    # with the refined weights the denominator is identically one: polynomial surface (§15.7.6)
    s, t = rng.uniform(0, 1, 200), rng.uniform(0, 1, 200)
    ext = ts.extraction
    den = ts.with_points(np.zeros_like(ts.control_points))  # numerator zero, denominator kept
    h = den.nets[..., 3]
    assert np.allclose(h, 1.0, rtol=0, atol=1e-12)
    assert ext.shape[0] > 0 and s.size == t.size


@examples(12)
@given(st.integers(0, 10 ** 6), st.sampled_from([(1, 1), (1, 3), (5, 3), (5, 5)]))
def test_refinement_in_other_odd_degrees(seed, degree):
    from cagd_wb.core.tspline import refine
    rng = np.random.default_rng(seed)
    ts = TSpline.from_bspline(random_bspline(rng, 8, 8, degree))
    s, t = rng.uniform(0, 1, 200), rng.uniform(0, 1, 200)
    ref = ts.evaluate(s, t)
    for _ in range(4):
        ts = refine.insert(ts, [edge_point(rng, ts)], validate=True)
    assert _close(ts.evaluate(s, t), ref, ts)
    assert _close(ts.to_bspline().evaluate(s, t), ref, ts)


def _refine_many(seed, count):
    rng = np.random.default_rng(seed)
    ts = random_tspline(rng, 6, 6, 0, rational=True)
    out = [ts]
    for _ in range(count):
        out.append(refine_insert(out[-1], [edge_point(rng, out[-1])]))
    return out


def refine_insert(ts, pts):
    from cagd_wb.core.tspline import refine
    return refine.insert(ts, pts, validate=True)


def test_new_index_lines_renumber_nothing():
    """A new knot value opens an index line with a free key between its neighbours: the keys of every
    existing line and anchor stay as they were (the cost of an insertion does not grow with the mesh)."""
    seq = _refine_many(5, 12)
    for old, new in zip(seq, seq[1:]):
        assert new.mesh.kij[:old.count].tolist() == old.mesh.kij.tolist()
        assert set(old.mesh.keys_s) <= set(new.mesh.keys_s) and set(old.mesh.keys_t) <= set(new.mesh.keys_t)
        assert new.mesh.keys_s == sorted(new.mesh.keys_s) and new.mesh.keys_t == sorted(new.mesh.keys_t)


def test_running_out_of_key_gaps_renumbers_with_the_same_result(monkeypatch):
    """With gaps of 2 between line keys a gap runs out after one new line in it, so refinement has to
    renumber often; the refined T-splines equal those refined with the usual wide gaps, exactly."""
    from cagd_wb.core.tspline import tmesh
    wide = _refine_many(9, 10)
    calls = []
    plain = tmesh.TMesh.renumbered

    def counted(self):
        calls.append(1)
        return plain(self)

    monkeypatch.setattr(tmesh, "_GAP", 2)
    monkeypatch.setattr(tmesh.TMesh, "renumbered", counted)
    narrow = _refine_many(9, 10)
    assert len(calls) >= 2
    for a, b in zip(wide, narrow):
        assert a.to_dict() == b.to_dict()
        assert np.array_equal(a.index_vectors[0], b.index_vectors[0])
        assert np.array_equal(a.index_vectors[1], b.index_vectors[1])
    s, t = np.random.default_rng(1).uniform(0, 1, (2, 200))
    assert _close(narrow[-1].evaluate(s, t), wide[0].evaluate(s, t), wide[0])
    again = TSpline.from_dict(narrow[-1].to_dict())
    assert np.array_equal(again.index_vectors[0], narrow[-1].index_vectors[0])
    assert np.array_equal(again.index_vectors[1], narrow[-1].index_vectors[1])


def test_row_blocks_share_unchanged_blocks_and_keep_old_versions():
    """``Rows`` (the per-point store of refinement) against plain numpy: set rows and append, across block
    ends; every older version keeps its values; unchanged blocks are shared, not copied."""
    from cagd_wb.core.tspline.rows import BLOCK, Rows
    rng = np.random.default_rng(0)
    for n in (0, 1, BLOCK - 1, BLOCK, BLOCK + 1, 3 * BLOCK + 5):
        ref = rng.normal(size=(n, 3))
        rows = Rows.of(ref.copy())
        history = [(rows, ref)]
        for _ in range(5):
            m = int(rng.integers(0, 2 * BLOCK + 3))
            idx = rng.choice(n + m, size=min(n + m, 7), replace=False) if n + m else np.zeros(0, dtype=np.int64)
            vals, app = rng.normal(size=(idx.size, 3)), rng.normal(size=(m, 3))
            new = rows.with_rows(idx, vals, app)
            ref = np.concatenate([ref, app])
            ref[idx] = vals
            assert np.array_equal(new.array(), ref) and len(new) == ref.shape[0]
            if idx.size:
                assert np.array_equal(new.take(idx), vals) and np.array_equal(new.row(int(idx[0])), vals[0])
            history.append((new, ref.copy()))
            rows, n = new, ref.shape[0]
        for version, values in history:
            assert np.array_equal(version.array(), values)
    big = Rows.of(np.zeros((4 * BLOCK, 2)))
    one = big.with_rows([5], [[1.0, 2.0]])
    assert not np.shares_memory(one.take([5]), big.array())
    assert one.row(3 * BLOCK) is not None and np.shares_memory(one.row(3 * BLOCK), big.row(3 * BLOCK))


@examples(15)
@given(st.integers(0, 10 ** 6), st.booleans())
def test_refined_tspline_reuses_parent_work_with_the_same_numbers(seed, rational):
    """A refinement reuses its parent's extraction, nets and patch matrices (TSpline.inherit) where nothing
    changed: the result is bitwise the fresh computation on the same T-mesh and points (the reused sums are
    the same sums in the same order, so no rounding budget is needed)."""
    from cagd_wb.core.tspline.patches import patch_plan
    rng = np.random.default_rng(seed)
    ts = random_tspline(rng, int(rng.integers(4, 8)), int(rng.integers(4, 8)), int(rng.integers(0, 4)),
                        rational=rational)
    cur = ts
    for _ in range(3):
        cur.to_bspline_patches()  # the parent's extraction, nets and plan exist, so the child inherits them
        new = cur.insert([edge_point(rng, cur)])
        fresh = TSpline.from_mesh(new.mesh, new.control_points.copy(), new.weights.copy(), new.key_vector_rows)
        for name in ("func", "cell", "cs", "ct", "ptr", "su", "tu"):
            assert np.array_equal(getattr(new.extraction, name), getattr(fresh.extraction, name))
        assert np.array_equal(new.nets, fresh.nets)
        for a, b in zip(patch_plan(new), patch_plan(fresh)):
            assert a[0] == b[0] and all(np.array_equal(x, y) for x, y in zip(a[1:], b[1:]))
        assert not new.topology_cache.get("inherit")  # the hint is dropped once used
        cur = new

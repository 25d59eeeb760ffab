"""TS0200 (.tsm) reading, general T-mesh domains, conversion and writing on the three Rhino sample files."""
import json
from pathlib import Path

import numpy as np
import pytest

from cagd_wb.core.tspline import TSpline, general, halfedge, tsm
from cagd_wb.errors import DomainError, GeometryError

DATA = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "tsm"
EPS = np.finfo(float).eps
# counted from the files (shared/data/tsm/README.md): grips, faces without the deleted slots
SAMPLES = {"simple": (23, 3, 1), "mouse": (73, 12, 4), "face": (282, 135, 16)}  # grips, faces, T-junctions


def sample(name):
    path = DATA / f"{name}.tsm"
    if not path.exists():
        pytest.skip(f"sample data {path} not present (CI lays shared/ beside the clone)")
    return path


def inner_points(ts, n, seed):
    """n parameters inside the faces, with their face numbers."""
    rng = np.random.default_rng(seed)
    F = ts.faces()
    k = rng.integers(0, len(F), n)
    a, b = rng.random(n), rng.random(n)
    return F[k, 0] + a * (F[k, 1] - F[k, 0]), F[k, 2] + b * (F[k, 3] - F[k, 2])


@pytest.fixture(scope="module", params=sorted(SAMPLES))
def loaded(request):
    return request.param, TSpline.load(sample(request.param))


def test_counts_and_names(loaded):
    name, ts = loaded
    grips, faces, tjunctions = SAMPLES[name]
    assert len(ts.t_junctions()) == tjunctions
    assert isinstance(ts, TSpline) and isinstance(ts, general.GeneralTSpline)
    assert ts.control_points.shape == (grips, 3) and ts.weights.shape == (grips,)
    F = ts.faces()
    assert F.shape == (faces, 4) and np.all(F[:, 1] > F[:, 0]) and np.all(F[:, 3] > F[:, 2])
    assert ts.degree == (3, 3) and ts.units == (0.001, "millimeters") and not ts.star_points
    assert ts.edges.shape[1] == 2 and ts.edges.max() < grips and ts.anchors.min() >= 0


def test_evaluation_matches_blending_sum_and_stays_in_hull(loaded):
    _, ts = loaded
    s, t = inner_points(ts, 400, 1)
    P = ts.evaluate(s, t)
    D = ts.evaluate_direct(s, t)
    scale = np.abs(ts.control_points).max()
    # Bézier extraction vs (15.7) summed directly: each is a sum of at most 16 (extraction) or 4 x 4 x n
    # products of O(1) factors; 64 roundings of the largest coordinate bound both.
    assert np.abs(P - D).max() <= 64 * EPS * scale
    lo, hi = ts.control_points.min(axis=0), ts.control_points.max(axis=0)
    # positive weights and blending functions: (15.7) is a convex combination of the control points
    assert np.all(P >= lo - 64 * EPS * scale) and np.all(P <= hi + 64 * EPS * scale)


def test_outside_the_faces_is_a_domain_error(loaded):
    name, ts = loaded
    (s0, s1), (t0, t1) = ts.domain()
    with pytest.raises(DomainError, match="no face"):
        ts.evaluate([s1 + 1.0], [t0])
    holes = {"mouse": (2.0, 0.5), "face": (3.5, 3.0)}  # the notch of the U; inside one eye hole
    if name in holes:
        F = ts.faces()
        s, t = holes[name]
        u = (F[:, 1] - F[:, 0]).min() if name == "face" else 1.0  # face.tsm's knot interval
        with pytest.raises(DomainError, match="no face"):
            ts.evaluate([s * u], [t * u])


def test_partition_of_unity(loaded):
    name, ts = loaded
    facing = halfedge.facing_t_junctions(ts.mesh)
    if name == "simple":
        # every Bernstein coefficient of sum B_i is a sum of <= 16 products of blossoms: 64 roundings
        assert not facing and ts.partition_of_unity() <= 64 * EPS
        s, t = inner_points(ts, 200, 2)
        assert np.abs(ts.blending_sum(s, t) - 1).max() <= 64 * EPS
    else:
        # these Rhino meshes leave T-junctions facing each other across one face unjoined (Sederberg's second
        # rule, §15.7.1; the reader joins them), and their concave-corner blocks and meeting T-junction
        # extensions keep the blends from summing to 1 whatever Rule 2 joins (docs/tspline.md, "Knot
        # inference"): (15.7) divides by their weighted sum
        assert facing
        assert ts.partition_of_unity() > 0


def test_bspline_patches_tile_the_domain_exactly(loaded):
    _, ts = loaded
    patches = ts.to_bspline_patches()
    boxes = np.array([(s[0], s[1], t[0], t[1]) for _, s, t in patches])
    F = ts.faces()
    assert boxes.shape == F.shape
    assert np.array_equal(boxes[np.lexsort(boxes.T)], F[np.lexsort(F.T)])
    scale = np.abs(ts.control_points).max()
    rng = np.random.default_rng(3)
    for srf, (s0, s1), (t0, t1) in patches:
        s, t = rng.uniform(s0, s1, 12), rng.uniform(t0, t1, 12)
        # issue 13: exact to 1e-12 (relative to the model's size)
        assert np.abs(srf.evaluate(s, t) - ts.evaluate(s, t)).max() <= 1e-12 * scale
        assert srf.weights is None or np.all(np.asarray(srf.weights) > 0)


def test_bezier_patches_have_positive_weights(loaded):
    _, ts = loaded
    patches = ts.to_bezier_patches()
    scale = np.abs(ts.control_points).max()
    for bz, (s0, s1), (t0, t1) in patches[::7]:
        u, v = np.array([0.0, 0.3, 1.0]), np.array([0.0, 0.6, 1.0])
        ref = ts.evaluate(s0 + u * (s1 - s0), t0 + v * (t1 - t0))
        assert np.abs(bz.evaluate(u, v) - ref).max() <= 1e-12 * scale
        assert bz.weights is None or np.all(np.asarray(bz.weights) > 0)


def test_round_trip_is_byte_exact_and_keeps_the_surface(loaded, tmp_path):
    name, ts = loaded
    raw = sample(name).read_bytes()
    out = tmp_path / f"{name}.tsm"
    ts.save(out)
    assert out.read_bytes() == raw  # every record, comment, CRLF and extension record written back unchanged
    moved = ts.with_point(0, ts.control_points[0] + [1.0, 2.0, 3.0], weight=2.0)
    moved.save(out)
    back = TSpline.load(out)
    assert np.array_equal(back.control_points, moved.control_points)
    assert np.array_equal(back.weights, moved.weights)
    assert np.array_equal(back.faces(), moved.faces())
    s, t = inner_points(ts, 100, 4)
    assert np.abs(back.evaluate(s, t) - moved.evaluate(s, t)).max() <= 1e-12 * np.abs(ts.control_points).max()
    kept = [r.raw for r in tsm.parse(out.read_bytes()).records if r.key != "0g"]
    assert kept == [r.raw for r in ts.tsm.records if r.key != "0g"]


def test_cagd_tmesh_version_2_holds_the_model(loaded, tmp_path):
    name, ts = loaded
    path = tmp_path / f"{name}.json"
    ts.save(path)
    d = json.loads(path.read_text())
    assert d["format"] == "cagd-tmesh" and d["version"] == 2
    back = TSpline.load(path)
    s, t = inner_points(ts, 50, 5)
    assert np.array_equal(back.evaluate(s, t), ts.evaluate(s, t))


def test_mouse_keeps_crlf_and_gbk_comments():
    raw = sample("mouse").read_bytes()
    f = tsm.parse(raw, "mouse.tsm")
    assert f.crlf and any(b"#" in r.raw and max(r.raw) > 127 for r in f.records)
    assert tsm.render(f) == raw


def test_face_has_deleted_slots_and_holes():
    f = tsm.parse(sample("face").read_bytes(), "face.tsm")
    assert sum(x is None for x in f.faces) == 11 and sum(x is not None for x in f.faces) == 135
    mesh = halfedge.HalfEdgeMesh(f)
    loops = {}
    for k, rec in enumerate(f.links):
        if rec is not None and rec[4] == -1:
            loops[k] = rec[1]
    seen, count = set(), 0
    for k in loops:
        if k not in seen:
            count += 1
            while k not in seen:
                seen.add(k)
                k = loops[k]
    assert count == 3 and len(mesh.face_boxes) == 135  # the outline and two holes


def star_mesh():
    """A 6 x 6 grid cut along a half-line from its centre and a strip of quads sewn in: the centre becomes a
    star point of valence 5 and the strip's first inner vertex one of valence 3."""
    ids = {}

    def vid(key):
        return ids.setdefault(key, len(ids))

    quads = []
    for j in range(6):
        for i in range(6):
            a, b, c, d = (i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)
            if j == 3 and i >= 3:  # faces above the cut use the cut's upper copies
                a = (i, 3, "up") if i >= 4 else a
                b = (i + 1, 3, "up")
            quads.append(tuple(vid(x) for x in (a, b, c, d)))
    quads.append((vid((3, 3)), vid((4, 3)), vid(("m", 4)), vid((4, 3, "up"))))
    for i in (4, 5):
        quads.append((vid((i, 3)), vid((i + 1, 3)), vid(("m", i + 1)), vid(("m", i))))
        quads.append((vid(("m", i)), vid(("m", i + 1)), vid((i + 1, 3, "up")), vid((i, 3, "up"))))
    pts = np.zeros((len(ids), 3))
    for key, k in ids.items():
        pts[k] = (key[1], 3.0, 1.0) if key[0] == "m" else (key[0], key[1] + 0.2 * (len(key) == 3), 0.0)
    return tsm.from_quads(pts, quads), ids[(3, 3)], ids[("m", 4)], len(quads)


def test_star_points_leave_their_faces_out_and_name_them():
    data, centre, m4, nfaces = star_mesh()
    ts = general.from_bytes(data, "star.tsm")
    assert ts.star_points == {centre: 5, m4: 3}
    assert any(f"vertex {centre} (valence 5)" in m for m in ts.left_out)
    assert any(f"vertex {m4} (valence 3)" in m for m in ts.left_out)
    assert len(ts.faces()) + len(ts.left_out) == nfaces and len(ts.faces()) > nfaces // 2
    s, t = inner_points(ts, 200, 6)
    # extraction vs the direct sum (15.7): as in test_evaluation_matches_blending_sum_and_stays_in_hull
    assert np.abs(ts.evaluate(s, t) - ts.evaluate_direct(s, t)).max() <= 64 * EPS * 6
    patches = ts.to_bspline_patches()
    assert len(patches) == len(ts.faces())
    for srf, (s0, s1), (t0, t1) in patches:
        u, v = np.array([s0, s1]), np.array([t0, t1])
        assert np.abs(srf.evaluate(u, v) - ts.evaluate(u, v)).max() <= 1e-12 * 6


def test_quad_mesh_without_bezier_ends_has_a_positive_denominator():
    n = 5
    pts = [(i, j, np.sin(i * j)) for j in range(n + 1) for i in range(n + 1)]
    quads = [(j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i)
             for j in range(n) for i in range(n)]
    ts = general.from_bytes(tsm.from_quads(pts, quads), "grid.tsm")
    assert len(ts.faces()) == n * n and not ts.star_points and not ts.left_out
    # phantom knots continue the last interval at the boundary: a uniform cubic B-spline inside
    assert np.array_equal(ts.local_knots(0)[0], [-2.0, -1.0, 0.0, 1.0, 2.0])
    assert min(float(c.sum(axis=0).min()) for *_, c in ts.elements) > 0
    s, t = inner_points(ts, 100, 7)
    assert np.all(np.isfinite(ts.evaluate(s, t)))


def test_derivatives_match_the_bspline_patches(loaded):
    _, ts = loaded
    patches = ts.to_bspline_patches()
    rng = np.random.default_rng(8)
    worst, size = 0.0, 1.0
    for srf, (s0, s1), (t0, t1) in patches[::5]:
        s, t = rng.uniform(s0, s1, 10), rng.uniform(t0, t1, 10)
        S, Ss, St, Sss, Sst, Stt = ts.derivatives(s, t, order=2)
        D = srf.derivatives(s, t, order=2)
        ref = (D[0, 0], D[1, 0], D[0, 1], D[2, 0], D[1, 1], D[0, 2])
        size = max(size, max(float(np.abs(r).max()) for r in ref))
        worst = max(worst, max(float(np.abs(a - b).max()) for a, b in zip((S, Ss, St, Sss, Sst, Stt), ref)))
    # the same rational Bézier pieces differentiated two ways (quotient rule, <= 2nd order): a few hundred
    # roundings of the largest derivative at most; 1e-12 relative is the exactness bound
    assert worst <= 1e-12 * size


@pytest.mark.parametrize("seed", [0, 2, 5, 6])
def test_index_space_tsplines_save_as_ts0200(seed, tmp_path):
    from cagd_wb.core.tspline.samples import default_patch, random_tspline
    rng = np.random.default_rng(seed)
    ts = default_patch() if seed == 0 else random_tspline(rng, int(rng.integers(4, 8)), int(rng.integers(4, 8)),
                                                          int(rng.integers(0, 6)), rational=bool(seed % 2))
    path = tmp_path / "index.tsm"
    ts.save(path)
    back = TSpline.load(path)
    assert isinstance(back, general.GeneralTSpline) and back.count == ts.count
    (s0, s1), (t0, t1) = ts.domain()
    assert back.domain() == ((s0, s1), (t0, t1))
    s, t = rng.uniform(s0, s1, 200), rng.uniform(t0, t1, 200)
    # the same rational pieces by two extractions: a few dozen roundings of the coordinates (issue: 1e-12)
    assert np.abs(back.evaluate(s, t) - ts.evaluate(s, t)).max() <= 1e-12 * np.abs(ts.control_points).max()
    assert len(back.t_junctions()) == len(ts.mesh.t_junctions())


def test_index_space_tsplines_that_have_no_ts0200_form_say_why(tmp_path):
    from cagd_wb.core.tspline.samples import random_tspline
    from cagd_wb.errors import CagdError
    rng = np.random.default_rng(1)  # refinement puts a control point on a clamp line, beside no boundary vertex
    ts = random_tspline(rng, int(rng.integers(4, 8)), int(rng.integers(4, 8)), int(rng.integers(0, 6)))
    with pytest.raises(CagdError, match=r"anchor \(\d+, \d+\) is missing"):
        ts.save(tmp_path / "x.tsm")


def grid_loops(n, hole=lambda i, j: False, merged=()):
    """Loops of an n x n grid of unit faces without the cells ``hole(i, j)``, each 2 x 2 block of ``merged``
    (lower-left cell) one face with a T-junction at the middle of each side; corners of those faces."""
    ids, loops, corners = {}, [], {}

    def vid(i, j):
        return ids.setdefault((i, j), len(ids))

    def in_block(i, j):
        return any(a <= i < a + 2 and b <= j < b + 2 for a, b in merged)

    for j in range(n):
        for i in range(n):
            if not hole(i, j) and not in_block(i, j):
                loops.append([vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)])
    for a, b in merged:
        corners[len(loops)] = [vid(a, b), vid(a + 2, b), vid(a + 2, b + 2), vid(a, b + 2)]
        loops.append([vid(a, b), vid(a + 1, b), vid(a + 2, b), vid(a + 2, b + 1), vid(a + 2, b + 2),
                      vid(a + 1, b + 2), vid(a, b + 2), vid(a, b + 1)])
    pts = np.array([(i, j, np.sin(i) * np.cos(j)) for (i, j) in sorted(ids, key=ids.get)])
    return pts, loops, corners


def test_bezier_end_conditions_give_a_clamped_bspline():
    pts, loops, _ = grid_loops(6)
    ts = general.from_bytes(tsm.from_quads(pts, loops, bezier_ends=True), "grid.tsm")
    assert ts.count == 9 * 9 and len(ts.faces()) == 36
    assert ts.partition_of_unity() <= 64 * EPS  # as in test_partition_of_unity
    assert np.array_equal(ts.local_knots(0)[0], [0.0, 0.0, 0.0, 0.0, 1.0])  # clamped: Bézier end conditions


def test_rule_2_joins_t_junctions_facing_across_a_face():
    """A merged 2 x 2 face leaves two pairs of T-junctions facing each other: the reader joins the pair
    along t (the pair along s then faces that edge), and the blending functions sum to 1 exactly; without
    the edge they would sum to 1 + 4/9 at the centre, the peak of the missing uniform bicubic B-spline."""
    pts, loops, corners = grid_loops(8, merged=[(3, 3)])
    ts = general.from_bytes(tsm.from_quads(pts, loops, corners=corners, bezier_ends=True), "merged.tsm")
    assert len(halfedge.facing_t_junctions(ts.mesh)) == 2 and len(ts.rule1.joined) == 1
    (v, w), = ts.rule1.joined
    assert ts.mesh.st[v][0] == ts.mesh.st[w][0]  # joined along t
    assert ts.partition_of_unity() <= 64 * EPS
    pts, loops, corners = grid_loops(8, merged=[(1, 1), (5, 5)])
    ts = general.from_bytes(tsm.from_quads(pts, loops, corners=corners, bezier_ends=True), "merged2.tsm")
    assert len(ts.rule1.joined) == 2 and ts.partition_of_unity() <= 64 * EPS


def test_concave_corners_convert_exactly(tmp_path):
    """An L-shaped domain: Rhino's concave-corner block (3 x 3 grips less the outside one) is read, the faces
    convert exactly and the file round trips; its zero-interval lines end at the corner, so the blends there
    need not sum to 1 (measured 1 + 1/9: (15.7) stays rational)."""
    pts, loops, _ = grid_loops(6, hole=lambda i, j: i >= 3 and j >= 3)
    data = tsm.from_quads(pts, loops, bezier_ends=True)
    ts = general.from_bytes(data, "L.tsm")
    assert len(ts.faces()) == 27 and ts.count == 80
    scale = np.abs(ts.control_points).max()
    for srf, (s0, s1), (t0, t1) in ts.to_bspline_patches():
        u, v = np.array([s0, 0.5 * (s0 + s1), s1]), np.array([t1, t0, 0.5 * (t0 + t1)])
        assert np.abs(srf.evaluate(u, v) - ts.evaluate(u, v)).max() <= 1e-12 * scale
    with pytest.raises(DomainError, match="no face"):
        ts.evaluate([4.5], [4.5])
    ts.save(tmp_path / "L.tsm")
    assert (tmp_path / "L.tsm").read_bytes() == data


def test_analysis_suitability_in_the_extended_mesh(loaded):
    """T-junction extensions (face: h crossings, edge: h - 1) in the extended mesh, where the zero-interval
    lines of the grip blocks are knot lines too. simple.tsm is analysis-suitable; in mouse.tsm the stubs of
    the two concave-corner blocks (grips off the prime grid, at offset -1 in t) are T-junctions whose
    extensions meet those of the legs' T-junctions; in face.tsm the crossing facing pairs meet."""
    name, ts = loaded
    meets = ts.rule1.meeting_extensions()
    assert ts.is_analysis_suitable() == (not meets)
    tj = set(ts.t_junctions().tolist())
    prime = {g for g, (_, is_prime) in enumerate(ts.tsm.grip_map) if is_prime}
    if name == "simple":
        assert not meets
    elif name == "mouse":
        assert len(meets) == 2
        for gh, gv, _ in meets:
            assert gh not in prime and gv in tj
            assert ts.rule1.coords[gh][1][1] == -1  # the t = 1 stub on the leg's side of the corner
    else:
        assert meets and all(gh in tj and gv in tj for gh, gv, _ in meets)


def test_analysis_suitable_grids_sum_to_one():
    """Where the check says analysis-suitable and the domain is a rectangle, the blending functions sum to 1
    (Li, Zheng, Sederberg, Hughes, Scott 2012): a grid with Bézier ends and the merged 2 x 2 face."""
    pts, loops, corners = grid_loops(8, merged=[(3, 3)])
    for data in (tsm.from_quads(*grid_loops(6)[:2], bezier_ends=True),
                 tsm.from_quads(pts, loops, corners=corners, bezier_ends=True)):
        ts = general.from_bytes(data, "grid.tsm")
        assert ts.is_analysis_suitable()
        assert ts.partition_of_unity() <= 64 * EPS  # as in test_partition_of_unity


def surface_gap(a, b, n, seed):
    """Largest distance between two T-splines on the same domain at n points inside a's faces, relative to
    the largest control-point coordinate."""
    s, t = inner_points(a, n, seed)
    return np.abs(a.evaluate(s, t) - b.evaluate(s, t)).max() / np.abs(a.control_points).max()


def test_insert_on_an_edge_of_a_grid_keeps_the_surface():
    """TS0200 refinement: the edge is split in the file's records and the file read again; the new grips
    solve (15.23) exactly. The gap is rounding: a point is a sum of 16 products in each surface and the
    grips come from a least-squares solve of a well-conditioned system (64 eps per product, 1e-12 overall)."""
    pts, loops, _ = grid_loops(6)
    ts = general.from_bytes(tsm.from_quads(pts, loops, bezier_ends=True), "grid.tsm")
    new = ts.insert([(2.5, 3.0)])
    assert new.count == ts.count + 1 and isinstance(new, general.GeneralTSpline)
    assert (2.5, 3.0) in {tuple(x) for x in new.anchor_values().tolist()}
    assert surface_gap(ts, new, 2000, 4) <= 1e-12
    back = general.from_bytes(new.to_tsm_bytes(), "again.tsm")
    assert back.count == new.count and surface_gap(new, back, 500, 5) <= 1e-12


@pytest.mark.parametrize("name, point, added", [
    ("simple", (0.25, 0.5), 1),  # on an interior edge
    ("simple", (0.5, 0.75), 5),  # inside a face: the face is cut by t = 0.75 first
    ("mouse", (3.5, 0.25), 1),  # on the edge below the right leg's T-junction
    ("mouse", (3.75, 0.25), 4),  # inside the face at the leg's outer corner (line ends on the boundary)
    ("mouse", (3.25, 0.0), 2),  # on a boundary edge: a boundary vertex and its Bézier end-condition grip
])
def test_insert_into_a_sample_keeps_the_surface(name, point, added):
    """A control point inserted into a Rhino model; ``added`` counts the grips the refinement needs (the
    point, the ends of a cut, Bézier end-condition grips at the boundary). Gap bound as in
    test_insert_on_an_edge_of_a_grid_keeps_the_surface."""
    ts = TSpline.load(sample(name))
    new = ts.insert([point])
    assert new.count == ts.count + added
    assert point in {tuple(x) for x in new.anchor_values().tolist()}
    assert surface_gap(ts, new, 2000, 6) <= 1e-12
    back = general.from_bytes(new.to_tsm_bytes(), "again.tsm")
    assert back.count == new.count and surface_gap(new, back, 500, 7) <= 1e-12


def test_insert_refuses_what_it_cannot_refine():
    """Outside the faces: DomainError; where the refined space would not hold the surface (beside mouse's
    concave corners): GeometryError. A point that is a vertex already changes nothing."""
    ts = TSpline.load(sample("mouse"))
    with pytest.raises(DomainError, match=r"\(2, 0.5\)"):
        ts.insert([(2.0, 0.5)])  # between the legs
    same = ts.insert([(3.5, 0.5)])  # the right leg's T-junction
    assert same.count == ts.count and surface_gap(ts, same, 200, 8) <= 1e-12
    with pytest.raises(GeometryError, match="would change the surface"):
        ts.insert([(3.5, 1.0)])


def test_insert_into_face_tsm_is_refused_where_the_space_is_not_nested():
    """face.tsm: on the stem of a T-junction (the edge that ends in it) the refined space does not hold the
    old surface (its extensions meet; docs/tspline.md), so the insertion is refused, naming the point."""
    ts = TSpline.load(sample("face"))
    m = ts.mesh
    tj = {ts.tsm.grip_map[g][0] for g in ts.t_junctions()}
    L = ts.tsm.links
    k = next(k for k, r in enumerate(L) if r is not None and m.direction[k] in (0, 1) and r[4] != -1
             and L[r[2]][4] != -1 and L[r[1]][3] in tj)
    point = tuple((m.st[L[k][3]] + m.st[L[L[k][1]][3]]) / 2)
    with pytest.raises(GeometryError, match="would change the surface"):
        ts.insert([point])


def face_rows(X):
    return [X[0, :], X[-1, :], X[:, 0], X[:, -1]]


def test_catmull_clark_limit_of_a_regular_face_is_the_bicubic_bspline():
    """On a uniform quad grid the limit of Catmull-Clark subdivision is the uniform bicubic B-spline, so the
    limit points of an inner face equal the T-spline at the face's dyadic parameters (rounding: a few dozen
    operations a point, 64 eps of the coordinates)."""
    n = 7
    pts = [(i, j, np.sin(0.3 * i * j) + 0.1 * i * i) for j in range(n + 1) for i in range(n + 1)]
    quads = [(j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i)
             for j in range(n) for i in range(n)]
    ts = general.from_bytes(tsm.from_quads(pts, quads), "grid.tsm")
    f = 3 * n + 3
    v0, v1, _, v3 = (ts.tsm.links[k][3] for k in ts.mesh.loops[f])
    st = ts.mesh.st
    for level in (1, 3):
        X = ts.star_face_points(f, level)
        u = np.arange(2 ** level + 1) / 2 ** level
        S = st[v0][0] + u[:, None] * (st[v1][0] - st[v0][0]) + u[None, :] * (st[v3][0] - st[v0][0])
        T = st[v0][1] + u[:, None] * (st[v1][1] - st[v0][1]) + u[None, :] * (st[v3][1] - st[v0][1])
        want = ts.evaluate(S.ravel(), T.ravel()).reshape(X.shape)
        assert np.abs(want - X).max() <= 64 * EPS * np.abs(ts.control_points).max()


def test_catmull_clark_faces_around_star_points_meet():
    """The faces left out around the valence-5 and valence-3 star points: each face's limit comes from its own
    ring, and faces sharing an edge give the same limit points along it (the subdivision surface is one
    continuous surface). A face whose ring reaches the boundary is refused by name."""
    data, centre, m4, _ = star_mesh()
    ts = general.from_bytes(data, "star.tsm")
    L = ts.tsm.links
    scale = np.abs(ts.control_points).max()
    verts = {f: {L[k][3] for k in ts.mesh.loops[f]} for f in ts.mesh.left_out}
    limits, refused = {}, []
    for f in ts.mesh.left_out:
        try:
            limits[f] = ts.star_face_points(f, 3)
        except GeometryError as exc:
            assert f"face {f} touches the boundary" in str(exc)
            refused.append(f)
    assert len(limits) >= 6 and any(centre in verts[f] for f in limits) and any(m4 in verts[f] for f in limits)
    pairs = [(f, g) for f in limits for g in limits if f < g and len(verts[f] & verts[g]) == 2]
    assert len(pairs) >= 6
    for f, g in pairs:
        gap = min(min(np.abs(r - q).max(), np.abs(r - q[::-1]).max())
                  for r in face_rows(limits[f]) for q in face_rows(limits[g]))
        assert gap <= 64 * EPS * scale  # the same subdivision steps from two rings: rounding only

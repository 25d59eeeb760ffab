"""``.ctsm``: this workbench's own T-mesh text (faces with knot intervals; not Rhino's ``.tsm``).

The subset (``docs/formats.md``): ``v x y z [w]`` control points (numbered from 1), ``f a b c ...`` faces as
counter-clockwise vertex loops in which a vertex that is not a corner of that face (a T-junction on its
side) carries the flag ``t`` (``7t``), ``ki a b d`` the knot interval d of edge a-b (default 1), ``deg p q``
(default 3 3), ``star a`` a star point. Comments start with ``#``.

Reading is four steps: :func:`parse` (records), :func:`check` (every face a rectangle with four corners,
every vertex a regular or T-junction vertex), :func:`orient` (the direction of every face's sides, by a
walk over shared edges) and :func:`knot_coordinates` (summing knot intervals from the first vertex; the
first rule of §15.7.1 is that the sums agree), then :func:`index_lines` puts the vertices in index space.
"""
import bisect
from collections import namedtuple

import numpy as np

from cagd_wb.core.tspline.tmesh import LEFT, RIGHT, UP
from cagd_wb.core.validate import as_degree
from cagd_wb.errors import GeometryError, TopologyError

DIRS = ((1, 0), (0, 1), (-1, 0), (0, -1))  # +s, +t, -s, -t

Records = namedtuple("Records", "verts faces intervals stars degree")
Parts = namedtuple("Parts", "degree knots_s knots_t anchors points weights edges")  # TSpline(*parts)


def _record(records, key, args, lineno):
    if key == "v":
        x = [float(a) for a in args]
        if len(x) not in (3, 4):
            raise ValueError("v needs x y z [w]")
        records.verts.append(x + [1.0] * (4 - len(x)))
    elif key == "f":
        records.faces.append((lineno, [(int(a.rstrip("tT")) - 1, a[-1] in "tT") for a in args]))
    elif key == "ki":
        a, b, d = int(args[0]) - 1, int(args[1]) - 1, float(args[2])
        if d < 0:
            raise ValueError(f"knot interval {d:g} is negative")
        records.intervals[frozenset((a, b))] = d
    elif key == "deg":
        if len(args) != 2:
            raise ValueError("deg needs two degrees p q")
        records.degree[:] = [as_degree(int(args[0]), "deg p", 1), as_degree(int(args[1]), "deg q", 1)]
    elif key == "star":
        records.stars.append(int(args[0]))
    else:
        raise ValueError(f"unknown record {key!r}")


def parse(text, name):
    """The records of ``text``; a malformed line is a :class:`GeometryError` naming it."""
    records = Records([], [], {}, [], [3, 3])
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].split()
        if not line:
            continue
        try:
            _record(records, line[0].lower(), line[1:], lineno)
        except (ValueError, IndexError) as exc:
            raise GeometryError(f"{name} line {lineno}: {exc}") from None
    return records


def _corners(loop):
    return [k for k, (_, flag) in enumerate(loop) if not flag]


def _edge_faces(records, name):
    """``{edge: [(face, a, b)]}`` and the corner / side counts of every vertex."""
    n = len(records.verts)
    corner_count, side_count = [0] * n, [0] * n
    edge_faces = {}
    for fi, (lineno, loop) in enumerate(records.faces):
        if any(not 0 <= v < n for v, _ in loop):
            raise TopologyError(f"{name} line {lineno}: a face names a vertex that does not exist (1..{n})")
        if len(_corners(loop)) != 4:
            raise TopologyError(f"{name} line {lineno}: face {fi + 1} has {len(_corners(loop))} corners; a T-mesh "
                                "face is a rectangle (mark T-junctions on its sides with 't')")
        for k, (v, flag) in enumerate(loop):
            (side_count if flag else corner_count)[v] += 1
            a, b = v, loop[(k + 1) % len(loop)][0]
            edge_faces.setdefault(frozenset((a, b)), []).append((fi, a, b))
    return edge_faces, corner_count, side_count


def check(records, name):
    """Refuse star points, non-rectangular faces, edges of more than two faces and lone vertices; returns
    ``{edge: [(face, a, b)]}``."""
    if records.stars:
        raise TopologyError(f"{name}: vertex {records.stars[0]} is a star point; T-meshes with star points "
                            "(extraordinary vertices) are not supported")
    if not records.faces:
        raise TopologyError(f"{name}: no faces")
    edge_faces, corner_count, side_count = _edge_faces(records, name)
    boundary = set()
    for e, fs in edge_faces.items():
        if len(fs) > 2:
            raise TopologyError(f"{name}: edge {'-'.join(str(v + 1) for v in sorted(e))} has {len(fs)} faces")
        if len(fs) == 1:
            boundary |= set(e)
    for v in range(len(records.verts)):
        c, s = corner_count[v], side_count[v]
        ok = (c, s) in ((4, 0), (2, 1), (0, 2)) if v not in boundary else (c, s) in ((1, 0), (2, 0), (1, 1), (0, 1))
        if c + s == 0:
            raise TopologyError(f"{name}: vertex {v + 1} is in no face")
        if not ok:
            raise TopologyError(f"{name}: vertex {v + 1} is a star point (corner of {c} faces, on the side of "
                                f"{s}); T-meshes with star points are not supported")
    return edge_faces


def _sides(faces):
    """Per face: ``{(a, b): m}``, the side m (0..3, from the first corner) that each of its edges lies on."""
    sides = []
    for _, loop in faces:
        corners = _corners(loop)
        side_of = {}
        for m in range(4):
            k = corners[m]
            while True:
                side_of[(loop[k][0], loop[(k + 1) % len(loop)][0])] = m
                k = (k + 1) % len(loop)
                if k == corners[(m + 1) % 4]:
                    break
        sides.append(side_of)
    return sides


def orient(records, edge_faces, name):
    """``{(a, b): (ds, dt)}``: the unit direction of every (directed) edge. Side m of face f runs along
    ``DIRS[(m + rot[f]) % 4]``; the rotations are found by a walk from face 0 over shared edges."""
    sides = _sides(records.faces)
    rot = [None] * len(sides)
    rot[0] = 0
    todo = [0]
    while todo:
        fi = todo.pop()
        for (a, b), m in sides[fi].items():
            d = (m + rot[fi]) % 4
            for fj, a2, b2 in edge_faces[frozenset((a, b))]:
                if fj == fi:
                    continue
                want = (((d + 2) % 4) - sides[fj][(a2, b2)]) % 4  # the neighbour runs the edge the other way
                if rot[fj] is None:
                    rot[fj] = want
                    todo.append(fj)
                elif rot[fj] != want:
                    raise TopologyError(f"{name}: faces {fi + 1} and {fj + 1} cannot both be rectangles of one "
                                        "T-mesh (their sides disagree)")
    if any(r is None for r in rot):
        raise TopologyError(f"{name}: the faces do not form one connected mesh")
    step = {}
    for fi, side_of in enumerate(sides):
        for (a, b), m in side_of.items():
            step[(a, b)] = DIRS[(m + rot[fi]) % 4]
            step[(b, a)] = tuple(-x for x in step[(a, b)])
    return step


def knot_coordinates(records, step, name):
    """``{vertex: (s, t)}`` from the knot intervals, the first vertex of the first face at the origin."""
    nbrs = {}
    for a, b in step:
        nbrs.setdefault(a, []).append(b)
    coord = {records.faces[0][1][0][0]: (0.0, 0.0)}
    todo = list(coord)
    while todo:
        a = todo.pop()
        for b in nbrs.get(a, []):
            d = records.intervals.get(frozenset((a, b)), 1.0)
            ds, dt = step[(a, b)]
            c = (coord[a][0] + ds * d, coord[a][1] + dt * d)
            if b not in coord:
                coord[b] = c
                todo.append(b)
            elif max(abs(c[0] - coord[b][0]), abs(c[1] - coord[b][1])) > 1e-9 * (1 + abs(c[0]) + abs(c[1])):
                raise TopologyError(f"{name}: knot intervals disagree at vertex {b + 1}: the sums on opposite "
                                    "sides of a face differ (the first rule of §15.7.1)")
    return coord


class _Classes:
    """Union-find over vertex numbers."""

    def __init__(self, n):
        self.parent = list(range(n))

    def find(self, x):
        parent = self.parent
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    def join(self, a, b):
        self.parent[self.find(a)] = self.find(b)


def index_lines(n, coord, step, axis, h):
    """Index line of every vertex along ``axis`` and the knot vector: lines are the classes of vertices
    joined by edges across ``axis``; lines with equal knots (zero intervals) are ordered by the zero-length
    edges between them."""
    classes = _Classes(n)
    for (a, b), d in step.items():
        if d[axis] == 0:  # an edge along the other direction keeps the line
            classes.join(a, b)
    find = classes.find
    val = {}
    for v in range(n):
        val.setdefault(find(v), coord[v][axis])
    after = {}
    for (a, b), d in step.items():
        if d[axis] == 1 and coord[a][axis] == coord[b][axis]:  # zero interval: b's line after a's
            after.setdefault(find(a), set()).add(find(b))
    rank = {}

    def depth(r, seen=()):
        if r in rank:
            return rank[r]
        if r in seen:
            raise TopologyError("zero knot intervals form a cycle")
        preds = [x for x, s in after.items() if r in s]
        rank[r] = 0 if not preds else 1 + max(depth(x, seen + (r,)) for x in preds)
        return rank[r]

    keys = sorted({(val[r], depth(r)) for r in val})
    pos = {k: i + h for i, k in enumerate(keys)}
    line = [pos[(val[find(v)], depth(find(v)))] for v in range(n)]
    lo, hi = keys[0][0], keys[-1][0]
    knots = [lo] * h + [k[0] for k in keys] + [hi] * h
    return line, knots


def read(text, name="<ctsm>"):
    """The :class:`Parts` of a T-spline (``TSpline(*parts)``) from ``.ctsm`` text; star points (extraordinary
    vertices) are refused by name."""
    records = parse(text, name)
    edge_faces = check(records, name)
    step = orient(records, edge_faces, name)
    coord = knot_coordinates(records, step, name)
    n = len(records.verts)
    p, q = records.degree
    (ci, ks), (cj, kt) = (index_lines(n, coord, step, axis, (deg + 1) // 2) for axis, deg in ((0, p), (1, q)))
    anchors = np.array([[ci[v], cj[v]] for v in range(n)])
    edges = np.array([(a, b) for (a, b) in step if a < b])
    arr = np.asarray(records.verts, dtype=float)
    return Parts((p, q), ks, kt, anchors, arr[:, :3], arr[:, 3], edges)


def _walk(ids, start, direction, stop, loop):
    """Walk the vertices ``ids`` of one index line from position ``start`` in ``direction`` (+1 / -1),
    appending them to ``loop`` as T-junctions until ``stop(position, vertex)`` names the corner that ends the
    side (appended as a corner); returns its position."""
    c = start
    while True:
        c += direction
        v = ids[c]
        if stop(c, v):
            loop.append((v, False))
            return c
        loop.append((v, True))


def _face_loop(m, flags, k):
    """The counter-clockwise loop of the face whose lower-left corner is vertex k (T-junctions flagged)."""
    loop = [(k, False)]
    i, j = (int(x) for x in m.kij[k])  # line keys, as the line structures use
    row, ids = m.rows[j], m.row_ids[j]
    c = _walk(ids, bisect.bisect_left(row, i), 1, lambda c, v: flags[v] & UP, loop)
    i1 = row[c]
    col, cids = m.cols[i1], m.col_ids[i1]
    r = _walk(cids, bisect.bisect_left(col, j), 1, lambda r, v: flags[v] & LEFT, loop)
    j1 = col[r]
    top, ids = m.rows[j1], m.row_ids[j1]
    _walk(ids, bisect.bisect_left(top, i1), -1, lambda c, v: top[c] == i, loop)
    left, cids = m.cols[i], m.col_ids[i]
    _walk(cids, bisect.bisect_left(left, j1), -1, lambda r, v: left[r] == j, loop)
    loop.pop()  # the walk up the left side ends at vertex k, which opens the loop
    return loop


def write(ts):
    """``.ctsm`` text of an index-space T-spline (faces walked in index space; knot intervals on every edge)."""
    m = ts.mesh
    flags = m.all_flags()
    st = ts.anchor_values()
    lines = [f"deg {ts.degree[0]} {ts.degree[1]}"]
    for (x, y, z), w in zip(ts.control_points.tolist(), ts.weights.tolist()):
        lines.append(f"v {x!r} {y!r} {z!r} {w!r}")
    for a, b in ts.edges.tolist():
        d = float(np.abs(st[a] - st[b]).sum())
        lines.append(f"ki {a + 1} {b + 1} {d!r}")
    for k in range(ts.count):
        if flags[k] & RIGHT and flags[k] & UP:
            lines.append("f " + " ".join(f"{v + 1}{'t' if flag else ''}" for v, flag in _face_loop(m, flags, k)))
    return "\n".join(lines) + "\n"

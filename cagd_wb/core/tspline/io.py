"""T-spline files: "cagd-tmesh" JSON (v1 index space, v2 a TS0200 model), Rhino/Fusion ``.tsm`` (TS0200,
read and written by :mod:`.tsm` and :mod:`.general`), this workbench's own face-loop subset ``.ctsm``, and
Bézier extraction (write).

cagd-tmesh v2 (``docs/formats.md``) holds a T-spline on a general domain as the TS0200 text::

    {"format": "cagd-tmesh", "version": 2, "tsm": "<the #TS0200 records, bytes as Latin-1>"}

cagd-tmesh v1 (``docs/formats.md``)::

    {"format": "cagd-tmesh", "version": 1, "degree": [p, q], "knots_s": [...], "knots_t": [...],
     "vertices": [[i, j, x, y, z, w], ...], "edges": [[a, b], ...]}

Index space: ``knots_s[i]`` is the knot of index column i, a vertex is the anchor (i, j) of its control
point with Cartesian ``(x, y, z)`` and weight ``w``, an edge joins two vertices of one index row or column.
"""
import json
import os

import numpy as np

from cagd_wb.core.validate import as_degree
from cagd_wb.errors import CagdError, FormatError, GeometryError, TopologyError

FORMAT, VERSION = "cagd-tmesh", 1
VERSIONS = (1, 2)
MAX_JSON_BYTES = 256 * 1024 ** 2
MAX_INDEX = 2 ** 31  # an index line number above this is refused (int64 overflow, and no such mesh fits)


def to_dict(ts):
    v = np.concatenate([ts.anchors.astype(float), ts.control_points, ts.weights[:, None]], axis=1)
    verts = [[int(r[0]), int(r[1])] + [float(x) for x in r[2:]] for r in v.tolist()]
    return {"format": FORMAT, "version": VERSION, "degree": [int(d) for d in ts.degree],
            "knots_s": [float(x) for x in ts.knots_s], "knots_t": [float(x) for x in ts.knots_t],
            "vertices": verts, "edges": [[int(a), int(b)] for a, b in ts.edges.tolist()]}


def from_dict(d):
    from cagd_wb.core.tspline.surface import TSpline
    if not isinstance(d, dict):
        raise GeometryError(f"a cagd-tmesh document must be a JSON object, got {type(d).__name__}")
    if d.get("format") != FORMAT:
        raise GeometryError(f"format is {d.get('format')!r}, expected {FORMAT!r}")
    if d.get("version") not in VERSIONS:
        raise GeometryError(f"cagd-tmesh version {d.get('version')!r} is not supported (this reader knows "
                            f"{', '.join(map(str, VERSIONS))})")
    if d["version"] == 2:
        from cagd_wb.core.tspline import general
        text = d.get("tsm")
        if not isinstance(text, str):
            raise GeometryError("cagd-tmesh version 2 needs the key 'tsm' holding the TS0200 text")
        try:
            data = text.encode("latin-1")
        except UnicodeEncodeError:
            raise GeometryError("cagd-tmesh version 2: 'tsm' must hold the file's bytes as Latin-1") from None
        return general.from_bytes(data, "<cagd-tmesh v2>")
    for key in ("degree", "knots_s", "knots_t", "vertices"):
        if key not in d:
            raise GeometryError(f"cagd-tmesh document lacks the key {key!r}")
    deg = d["degree"]
    if not (isinstance(deg, (list, tuple)) and len(deg) == 2):
        raise GeometryError(f"degree must be [p, q], got {deg!r}")
    deg = [as_degree(x, f"degree[{k}]", minimum=1) for k, x in enumerate(deg)]
    verts = d["vertices"]
    rows = []
    for k, v in enumerate(verts):
        if not isinstance(v, (list, tuple)) or len(v) not in (5, 6):
            raise TopologyError(f"vertex {k} must be [i, j, x, y, z, w], got {v!r}")
        rows.append(list(v) + ([1.0] if len(v) == 5 else []))
    try:
        arr = np.asarray(rows, dtype=float).reshape(-1, 6)
    except (TypeError, ValueError) as exc:
        raise GeometryError(f"vertices hold a non-number: {exc}") from None
    if not np.all(np.isfinite(arr[:, :2])):
        k = int(np.argwhere(~np.isfinite(arr[:, :2]).all(axis=1))[0][0])
        raise TopologyError(f"vertex {k} has a non-finite index {verts[k][:2]!r}")
    big = np.abs(arr[:, :2]) > MAX_INDEX
    if big.any():
        k = int(np.argwhere(big.any(axis=1))[0][0])
        raise TopologyError(f"vertex {k} has index {verts[k][:2]!r} beyond {MAX_INDEX} (no T-mesh has that many "
                            f"index lines)")
    if np.any(arr[:, :2] != np.round(arr[:, :2])):
        k = int(np.argwhere((arr[:, :2] != np.round(arr[:, :2])).any(axis=1))[0][0])
        raise TopologyError(f"vertex {k} has a non-integer index {verts[k][:2]!r}")
    edges = d.get("edges", [])
    try:
        e = np.asarray(edges, dtype=float).reshape(-1, 2)
    except (TypeError, ValueError):
        raise TopologyError("edges must be a list of [a, b] vertex pairs") from None
    if not np.all(np.isfinite(e)) or np.any(e != np.round(e)) or np.any(np.abs(e) > MAX_INDEX):
        raise TopologyError("edges must hold integer vertex numbers")
    return TSpline(deg, d["knots_s"], d["knots_t"], arr[:, :2], arr[:, 2:5], arr[:, 5], e.astype(np.int64))


def save(ts, path):
    """Write by suffix: ``.json`` cagd-tmesh, ``.tsm`` TS0200 (clamped bicubic T-splines, :mod:`.to_tsm`),
    ``.ctsm`` this workbench's face-loop subset, ``.iga`` / ``.bext`` Bézier extraction."""
    ext = os.path.splitext(str(path))[1].lower()
    if ext == ".json":
        with open(path, "w") as fh:
            json.dump(to_dict(ts), fh)
    elif ext == ".iga":
        with open(path, "w") as fh:
            fh.write(iga_text(ts))
    elif ext == ".ctsm":
        with open(path, "w") as fh:
            fh.write(write_tsm(ts))
    elif ext == ".tsm":
        from cagd_wb.core.tspline.to_tsm import tsm_bytes
        data, _ = tsm_bytes(ts)  # clamped bicubic index-space T-splines (CagdError says why otherwise)
        with open(path, "wb") as fh:
            fh.write(data)
    elif ext == ".bext" or str(path).lower().endswith(".bext.json"):
        with open(path, "w") as fh:
            json.dump(bext_dict(ts), fh)
    else:
        raise CagdError(f"cannot save a T-spline as {ext!r}: use .json (cagd-tmesh), .ctsm, .iga or .bext")


def _read_bytes(path, limit):
    try:
        with open(path, "rb") as fh:
            data = fh.read(limit + 1)
    except OSError as exc:
        raise FormatError(f"cannot read {path}: {exc.strerror}") from None
    if len(data) > limit:
        raise FormatError(f"{path}: larger than the limit of {limit} bytes")
    return data


def load(path):
    """A T-spline from ``.json`` (cagd-tmesh v1/v2), ``.tsm`` (TS0200) or ``.ctsm`` (face-loop subset)."""
    from cagd_wb.core.tspline import general, tsm
    ext = os.path.splitext(str(path))[1].lower()
    if ext == ".tsm":
        return general.from_bytes(_read_bytes(path, tsm.MAX_FILE_BYTES), str(path))
    if ext == ".json":
        data = _read_bytes(path, MAX_JSON_BYTES)
        if tsm.looks_binary(data):
            raise FormatError(f"{path} line 1: a binary file, not JSON")
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise FormatError(f"{path}: byte {exc.start} is not UTF-8 (JSON files are UTF-8)") from None
        try:
            d = json.loads(text)
        except json.JSONDecodeError as exc:
            raise FormatError(f"{path} line {exc.lineno}: not valid JSON: {exc.msg}") from None
        except RecursionError:
            raise FormatError(f"{path}: JSON nested too deeply (a cagd-tmesh document is 3 levels deep)") from None
        return from_dict(d)
    if ext == ".ctsm":
        data = _read_bytes(path, tsm.MAX_FILE_BYTES)
        if tsm.looks_binary(data):
            raise FormatError(f"{path} line 1: a binary file, not the .ctsm text format")
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            line = data[:exc.start].count(b"\n") + 1
            raise FormatError(f"{path} line {line}: byte {data[exc.start]:#04x} is not UTF-8") from None
        return read_tsm(text, str(path))
    raise CagdError(f"cannot load a T-spline from {ext!r}: use .json, .tsm or .ctsm")


def _elements(ts):
    """Per element: parameter box, function numbers and extraction operator rows (15.7)-(15.9), §15.8."""
    ext = ts.extraction
    na, nb = ext.shape
    p, q = ts.degree
    out = []
    for e in range(na * nb):
        a, b = divmod(e, nb)
        lo, hi = ext.ptr[e], ext.ptr[e + 1]
        rows = (ext.cs[lo:hi, :, None] * ext.ct[lo:hi, None, :]).reshape(hi - lo, (p + 1) * (q + 1))
        out.append(((float(ext.su[a]), float(ext.su[a + 1])), (float(ext.tu[b]), float(ext.tu[b + 1])),
                    [int(k) for k in ext.func[lo:hi]], rows))
    return out


def bext_dict(ts):
    """Bézier extraction as JSON (Coreform BEXT style, ``docs/formats.md``): nodes and, per element, the
    functions supported on it and the operator ``C_e`` whose transpose maps ``(w P, w)`` to Bézier points."""
    nodes = [[float(x) for x in row] for row in np.concatenate([ts.control_points, ts.weights[:, None]], 1)]
    elements = [{"s": list(s), "t": list(t), "functions": f, "operator": [[float(x) for x in r] for r in rows]}
                for s, t, f, rows in _elements(ts)]
    return {"format": "cagd-bext", "version": 1, "degree": [int(d) for d in ts.degree], "nodes": nodes,
            "elements": elements}


def iga_text(ts):
    """The same extraction as text: ``type plane``, counts, ``node x y z w`` lines, then per element
    ``belem p q s0 s1 t0 t1``, a line of function numbers and one line of coefficients per function."""
    p, q = ts.degree
    els = _elements(ts)
    lines = ["type plane", f"nodeN {ts.count}", f"elemN {len(els)}"]
    for (x, y, z), w in zip(ts.control_points.tolist(), ts.weights.tolist()):
        lines.append(f"node {x!r} {y!r} {z!r} {w!r}")
    for (s0, s1), (t0, t1), funcs, rows in els:
        lines.append(f"belem {len(funcs)} {p} {q} {s0!r} {s1!r} {t0!r} {t1!r}")
        lines.append(" ".join(str(k) for k in funcs))
        for r in rows:
            lines.append(" ".join(repr(float(x)) for x in r))
    return "\n".join(lines) + "\n"


def read_bext(d):
    """Bézier patches ``[(s, t, points (p+1, q+1, 3), weights)]`` from a BEXT dict (for checks)."""
    p, q = d["degree"]
    nodes = np.asarray(d["nodes"], dtype=float)
    hp = np.concatenate([nodes[:, :3] * nodes[:, 3:], nodes[:, 3:]], axis=1)
    out = []
    for el in d["elements"]:
        c = np.asarray(el["operator"], dtype=float)
        h = (c.T @ hp[np.asarray(el["functions"])]).reshape(p + 1, q + 1, 4)
        out.append((tuple(el["s"]), tuple(el["t"]), h[..., :3] / h[..., 3:], h[..., 3]))
    return out


# --- .ctsm (this workbench's own T-mesh as faces with knot intervals; not Rhino's .tsm) ---------------
# The subset read here (docs/formats.md): ``v x y z [w]`` control points (numbered from 1), ``f a b c ...``
# faces as counter-clockwise vertex loops in which a vertex that is not a corner of that face (a T-junction
# on its side) carries the flag ``t`` (``7t``), ``ki a b d`` the knot interval d of edge a-b (default 1),
# ``deg p q`` (default 3 3), ``star a`` a star point. Comments start with ``#``.

_DIRS = ((1, 0), (0, 1), (-1, 0), (0, -1))  # +s, +t, -s, -t


def read_tsm(text, name="<tsm>"):
    """A TSpline from ``.tsm`` text; star points (extraordinary vertices) are refused by name."""
    from cagd_wb.core.tspline.surface import TSpline
    verts, faces, intervals, stars, degree = [], [], {}, [], (3, 3)
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].split()
        if not line:
            continue
        key, args = line[0].lower(), line[1:]
        try:
            if key == "v":
                x = [float(a) for a in args]
                if len(x) not in (3, 4):
                    raise ValueError("v needs x y z [w]")
                verts.append(x + [1.0] * (4 - len(x)))
            elif key == "f":
                loop = [(int(a.rstrip("tT")) - 1, a[-1] in "tT") for a in args]
                faces.append((lineno, loop))
            elif key == "ki":
                a, b, d = int(args[0]) - 1, int(args[1]) - 1, float(args[2])
                if d < 0:
                    raise ValueError(f"knot interval {d:g} is negative")
                intervals[frozenset((a, b))] = d
            elif key == "deg":
                if len(args) != 2:
                    raise ValueError("deg needs two degrees p q")
                degree = (as_degree(int(args[0]), "deg p", 1), as_degree(int(args[1]), "deg q", 1))
            elif key == "star":
                stars.append(int(args[0]))
            else:
                raise ValueError(f"unknown record {key!r}")
        except (ValueError, IndexError) as exc:
            raise GeometryError(f"{name} line {lineno}: {exc}") from None
    if stars:
        raise TopologyError(f"{name}: vertex {stars[0]} is a star point; T-meshes with star points (extraordinary "
                            "vertices) are not supported")
    n = len(verts)
    if not faces:
        raise TopologyError(f"{name}: no faces")
    corner_count = [0] * n
    side_count = [0] * n
    edge_faces = {}
    for fi, (lineno, loop) in enumerate(faces):
        if any(not 0 <= v < n for v, _ in loop):
            raise TopologyError(f"{name} line {lineno}: a face names a vertex that does not exist (1..{n})")
        corners = [k for k, (_, flag) in enumerate(loop) if not flag]
        if len(corners) != 4:
            raise TopologyError(f"{name} line {lineno}: face {fi + 1} has {len(corners)} corners; a T-mesh face is "
                                "a rectangle (mark T-junctions on its sides with 't')")
        for k, (v, flag) in enumerate(loop):
            (side_count if flag else corner_count)[v] += 1
            a, b = v, loop[(k + 1) % len(loop)][0]
            edge_faces.setdefault(frozenset((a, b)), []).append((fi, a, b))
    boundary = set()
    for e, fs in edge_faces.items():
        if len(fs) > 2:
            raise TopologyError(f"{name}: edge {'-'.join(str(v + 1) for v in sorted(e))} has {len(fs)} faces")
        if len(fs) == 1:
            boundary |= set(e)
    for v in range(n):
        c, s = corner_count[v], side_count[v]
        ok = (c, s) in ((4, 0), (2, 1), (0, 2)) if v not in boundary else (c, s) in ((1, 0), (2, 0), (1, 1), (0, 1))
        if c + s == 0:
            raise TopologyError(f"{name}: vertex {v + 1} is in no face")
        if not ok:
            raise TopologyError(f"{name}: vertex {v + 1} is a star point (corner of {c} faces, on the side of "
                                f"{s}); T-meshes with star points are not supported")
    # orientation of every face: side m of face f runs along _DIRS[(m + rot[f]) % 4]
    sides = []
    for fi, (_, loop) in enumerate(faces):
        corners = [k for k, (_, flag) in enumerate(loop) if not flag]
        side_of = {}
        for m in range(4):
            k = corners[m]
            while True:
                a, b = loop[k][0], loop[(k + 1) % len(loop)][0]
                side_of[(a, b)] = m
                k = (k + 1) % len(loop)
                if k == corners[(m + 1) % 4]:
                    break
        sides.append(side_of)
    rot = [None] * len(faces)
    rot[0] = 0
    todo = [0]
    while todo:
        fi = todo.pop()
        for (a, b), m in sides[fi].items():
            d = (m + rot[fi]) % 4
            for fj, a2, b2 in edge_faces[frozenset((a, b))]:
                if fj == fi:
                    continue
                m2 = sides[fj][(a2, b2)]
                want = (((d + 2) % 4) - m2) % 4  # the neighbour runs the edge the other way
                if rot[fj] is None:
                    rot[fj] = want
                    todo.append(fj)
                elif rot[fj] != want:
                    raise TopologyError(f"{name}: faces {fi + 1} and {fj + 1} cannot both be rectangles of one "
                                        "T-mesh (their sides disagree)")
    if any(r is None for r in rot):
        raise TopologyError(f"{name}: the faces do not form one connected mesh")
    # knot coordinates from the intervals (origin at the first vertex)
    step = {}
    for fi, side_of in enumerate(sides):
        for (a, b), m in side_of.items():
            step[(a, b)] = _DIRS[(m + rot[fi]) % 4]
            step[(b, a)] = tuple(-x for x in step[(a, b)])
    nbrs = {}
    for a, b in step:
        nbrs.setdefault(a, []).append(b)
    coord = {faces[0][1][0][0]: (0.0, 0.0)}
    todo = list(coord)
    while todo:
        a = todo.pop()
        for b in nbrs.get(a, []):
            d = intervals.get(frozenset((a, b)), 1.0)
            ds, dt = step[(a, b)]
            c = (coord[a][0] + ds * d, coord[a][1] + dt * d)
            if b not in coord:
                coord[b] = c
                todo.append(b)
            elif max(abs(c[0] - coord[b][0]), abs(c[1] - coord[b][1])) > 1e-9 * (1 + abs(c[0]) + abs(c[1])):
                raise TopologyError(f"{name}: knot intervals disagree at vertex {b + 1}: the sums on opposite "
                                    "sides of a face differ (the first rule of §15.7.1)")
    p, q = degree
    idx = []
    for axis, deg in ((0, p), (1, q)):
        idx.append(_index_lines(n, coord, step, axis, (deg + 1) // 2))
    (ci, ks), (cj, kt) = idx
    hs, ht = (p + 1) // 2, (q + 1) // 2
    anchors = np.array([[ci[v], cj[v]] for v in range(n)])
    edges = [(a, b) for (a, b) in step if a < b]
    arr = np.asarray(verts, dtype=float)
    del hs, ht
    return TSpline(degree, ks, kt, anchors, arr[:, :3], arr[:, 3], np.array(edges))


def _index_lines(n, coord, step, axis, h):
    """Index line of every vertex along ``axis`` and the knot vector: lines are the classes of vertices
    joined by edges across ``axis``; lines with equal knots (zero intervals) are ordered by the zero-length
    edges between them."""
    parent = list(range(n))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    other = 1 - axis
    for (a, b), d in step.items():
        if d[axis] == 0:  # an edge along the other direction keeps the line
            parent[find(a)] = find(b)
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
    del other
    line = [pos[(val[find(v)], depth(find(v)))] for v in range(n)]
    lo, hi = keys[0][0], keys[-1][0]
    knots = [lo] * h + [k[0] for k in keys] + [hi] * h
    return line, knots


def write_tsm(ts):
    """``.tsm`` text of a T-spline (faces walked in index space; knot intervals on every edge)."""
    from cagd_wb.core.tspline.tmesh import LEFT, RIGHT, UP
    m = ts.mesh
    flags = m.all_flags()
    st = ts.anchor_values()
    lines = [f"deg {ts.degree[0]} {ts.degree[1]}"]
    for (x, y, z), w in zip(ts.control_points.tolist(), ts.weights.tolist()):
        lines.append(f"v {x!r} {y!r} {z!r} {w!r}")
    for a, b in ts.edges.tolist():
        d = float(np.abs(st[a] - st[b]).sum())
        lines.append(f"ki {a + 1} {b + 1} {d!r}")
    import bisect
    for k in range(ts.count):
        if not (flags[k] & RIGHT and flags[k] & UP):
            continue
        loop = [(k, False)]
        i, j = (int(x) for x in m.kij[k])  # line keys, as the line structures use
        # bottom side: right until a vertex with an UP edge
        row, ids = m.rows[j], m.row_ids[j]
        c = bisect.bisect_left(row, i)
        while True:
            c += 1
            v = ids[c]
            if flags[v] & UP:
                break
            loop.append((v, True))
        i1 = row[c]
        loop.append((v, False))
        col, cids = m.cols[i1], m.col_ids[i1]
        r = bisect.bisect_left(col, j)
        while True:
            r += 1
            v = cids[r]
            if flags[v] & LEFT:
                break
            loop.append((v, True))
        j1 = col[r]
        loop.append((v, False))
        row, ids = m.rows[j1], m.row_ids[j1]
        c = bisect.bisect_left(row, i1)
        while True:
            c -= 1
            v = ids[c]
            if row[c] == i:
                break
            loop.append((v, True))
        loop.append((v, False))
        col, cids = m.cols[i], m.col_ids[i]
        r = bisect.bisect_left(col, j1)
        while True:
            r -= 1
            v = cids[r]
            if col[r] == j:
                break
            loop.append((v, True))
        lines.append("f " + " ".join(f"{v + 1}{'t' if flag else ''}" for v, flag in loop))
    return "\n".join(lines) + "\n"

"""T-spline files: "cagd-tmesh" v1 JSON, Rhino ``.tsm`` (read) and Bézier extraction (write).

cagd-tmesh v1 (``docs/formats.md``)::

    {"format": "cagd-tmesh", "version": 1, "degree": [p, q], "knots_s": [...], "knots_t": [...],
     "vertices": [[i, j, x, y, z, w], ...], "edges": [[a, b], ...]}

Index space: ``knots_s[i]`` is the knot of index column i, a vertex is the anchor (i, j) of its control
point with Cartesian ``(x, y, z)`` and weight ``w``, an edge joins two vertices of one index row or column.
"""
import json
import os

import numpy as np

from cagd_wb.errors import CagdError, GeometryError, TopologyError

FORMAT, VERSION = "cagd-tmesh", 1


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
    if d.get("version") != VERSION:
        raise GeometryError(f"cagd-tmesh version {d.get('version')!r} is not supported (this reader knows {VERSION})")
    for key in ("degree", "knots_s", "knots_t", "vertices"):
        if key not in d:
            raise GeometryError(f"cagd-tmesh document lacks the key {key!r}")
    deg = d["degree"]
    if not (isinstance(deg, (list, tuple)) and len(deg) == 2):
        raise GeometryError(f"degree must be [p, q], got {deg!r}")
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
    edges = d.get("edges", [])
    try:
        e = np.asarray(edges, dtype=float).reshape(-1, 2)
    except (TypeError, ValueError):
        raise TopologyError("edges must be a list of [a, b] vertex pairs") from None
    if np.any(e != np.round(e)):
        raise TopologyError("edges must hold integer vertex numbers")
    return TSpline(deg, d["knots_s"], d["knots_t"], arr[:, :2], arr[:, 2:5], arr[:, 5], e.astype(np.int64))


def save(ts, path):
    ext = os.path.splitext(str(path))[1].lower()
    if ext == ".json":
        with open(path, "w") as fh:
            json.dump(to_dict(ts), fh)
    elif ext == ".iga":
        with open(path, "w") as fh:
            fh.write(iga_text(ts))
    elif ext == ".bext" or str(path).lower().endswith(".bext.json"):
        with open(path, "w") as fh:
            json.dump(bext_dict(ts), fh)
    else:
        raise CagdError(f"cannot save a T-spline as {ext!r}: use .json (cagd-tmesh), .iga or .bext")


def load(path):
    ext = os.path.splitext(str(path))[1].lower()
    if ext == ".json":
        with open(path) as fh:
            try:
                d = json.load(fh)
            except json.JSONDecodeError as exc:
                raise GeometryError(f"{path} is not valid JSON: {exc}") from None
        return from_dict(d)
    if ext == ".tsm":
        from cagd_wb.core.tspline.tsm import read_tsm
        with open(path) as fh:
            return read_tsm(fh.read(), str(path))
    raise CagdError(f"cannot load a T-spline from {ext!r}: use .json or .tsm")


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

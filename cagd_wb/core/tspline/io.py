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


def iga_text(ts):
    raise NotImplementedError


def bext_dict(ts):
    raise NotImplementedError

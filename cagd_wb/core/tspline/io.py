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

from cagd_wb.core.tspline import ctsm, tsm
from cagd_wb.core.tspline.to_tsm import tsm_bytes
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


def from_dict(d, cls, formats):
    """A T-spline of class ``cls`` from a cagd-tmesh document; version 2 goes to ``formats[".tsm"]`` (the
    TS0200 class, :attr:`.surface.TSpline.file_formats`)."""
    if not isinstance(d, dict):
        raise GeometryError(f"a cagd-tmesh document must be a JSON object, got {type(d).__name__}")
    if d.get("format") != FORMAT:
        raise GeometryError(f"format is {d.get('format')!r}, expected {FORMAT!r}")
    if d.get("version") not in VERSIONS:
        raise GeometryError(f"cagd-tmesh version {d.get('version')!r} is not supported (this reader knows "
                            f"{', '.join(map(str, VERSIONS))})")
    if d["version"] == 2:
        text = d.get("tsm")
        if not isinstance(text, str):
            raise GeometryError("cagd-tmesh version 2 needs the key 'tsm' holding the TS0200 text")
        try:
            data = text.encode("latin-1")
        except UnicodeEncodeError:
            raise GeometryError("cagd-tmesh version 2: 'tsm' must hold the file's bytes as Latin-1") from None
        return formats[".tsm"].from_bytes(data, "<cagd-tmesh v2>")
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
    return cls(deg, d["knots_s"], d["knots_t"], arr[:, :2], arr[:, 2:5], arr[:, 5], e.astype(np.int64))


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


def load(path, cls, formats):
    """A T-spline (of class ``cls``) from ``.json`` (cagd-tmesh v1/v2), ``.ctsm`` (face-loop subset) or a
    suffix in ``formats`` (``.tsm``, TS0200: ``formats[".tsm"].from_bytes``)."""
    ext = os.path.splitext(str(path))[1].lower()
    if ext in formats:
        return formats[ext].from_bytes(_read_bytes(path, tsm.MAX_FILE_BYTES), str(path))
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
        return from_dict(d, cls, formats)
    if ext == ".ctsm":
        data = _read_bytes(path, tsm.MAX_FILE_BYTES)
        if tsm.looks_binary(data):
            raise FormatError(f"{path} line 1: a binary file, not the .ctsm text format")
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            line = data[:exc.start].count(b"\n") + 1
            raise FormatError(f"{path} line {line}: byte {data[exc.start]:#04x} is not UTF-8") from None
        return read_tsm(text, str(path), cls)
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


def read_tsm(text, name="<tsm>", cls=None):
    """A T-spline of class ``cls`` from ``.ctsm`` text (:func:`.ctsm.read`); with ``cls`` None, its
    :class:`.ctsm.Parts` (the constructor arguments). Star points (extraordinary vertices) are refused by name."""
    parts = ctsm.read(text, name)
    return parts if cls is None else cls(*parts)


def write_tsm(ts):
    """``.ctsm`` text of an index-space T-spline (:func:`.ctsm.write`)."""
    return ctsm.write(ts)

"""The Rhino / Autodesk T-Splines text format ``#TS0200`` (``.tsm``), read and written record by record.

``docs/formats.md`` describes the format as this module reads it. A file is a list of records, one a line:

- header: ``#TS0200`` then ``degree``, ``cap-type``, ``star-smoothness``, ``units <scale> <name>``,
  ``force-bezier-end-conditions`` or ``end-conditions``, ``star-knot-rule``;
- topology (numbered from 0 in the order they appear; a record without data is a deleted slot):
  ``f link flag`` faces, ``e link interval`` edges with their knot interval, ``v link DIRECTION`` vertices,
  ``l prev next opposite vertex face edge flag`` half-edge links (face -1: a boundary link; flag 0 at a
  corner of its face, 1 on a straight side), ``ec edge condition``;
- ``0m`` grip map: ``odd-grip-map``, then one ``gvp v`` (the prime grip of vertex v) or ``gv v`` (a further grip
  of vertex v) per grip in ``0g`` order, and ``cg v valence d_0 .. d_(valence-1) grips..`` compound grips;
- ``0g x y z w`` grips (control points, Cartesian, weight w);
- everything else (``tol``, ``geom-tol``, ``ver``, ``100...``, ``105...``, ``50000...`` extension records) is kept
  byte for byte and written back unchanged.

Text after ``#`` is a comment (``mouse.tsm`` has GBK comments): comments are kept as bytes, never decoded.
"""
import math

from cagd_wb.core.tspline.halfedge import HalfEdgeMesh
from cagd_wb.core.validate import MAX_DEGREE
from cagd_wb.errors import FormatError

MAX_FILE_BYTES = 256 * 1024 ** 2  # a .tsm above this is refused before it is read
MAX_RECORDS = 10 ** 7

HEADER_KEYS = ("degree", "cap-type", "star-smoothness", "units", "force-bezier-end-conditions",
               "end-conditions", "star-knot-rule")
TOPOLOGY = {"f": 2, "e": 2, "v": 2, "l": 7, "ec": 2, "0g": 4}  # record -> count of data fields
DIRECTIONS = {"EAST": 0, "NORTH": 1, "WEST": 2, "SOUTH": 3}  # counter-clockwise quarter turns from +s


class Record:
    """One line: ``key``, data ``fields`` (strings), the original bytes ``raw`` and the 1-based ``line``."""

    __slots__ = ("key", "fields", "raw", "line")

    def __init__(self, key, fields, raw, line):
        self.key, self.fields, self.raw, self.line = key, fields, raw, line


class TsmFile:
    """The records of a TS0200 file, parsed: header values, topology tables (``None`` in deleted slots),
    grip map, grips, and the records kept verbatim (``records`` keeps the file's order)."""

    def __init__(self, name):
        self.name = name
        self.records = []
        self.header = {}
        self.faces, self.edges, self.vertices, self.links, self.edge_conditions = [], [], [], [], []
        self.grip_map = []  # [(vertex, prime)] per grip, in 0g order
        self.compound = {}  # vertex -> (valence, dims, grips, record)
        self.points = []  # [(x, y, z, w)] or None (deleted slot)
        self.where = {}  # (table, index) -> Record, for messages
        self.odd_grip_map = False

    def error(self, rec, what):
        if rec is None:
            return FormatError(f"{self.name}: {what}")
        return FormatError(f"{self.name} line {rec.line} ({rec.key!r} record): {what}")

    def at(self, table, k):
        return self.where.get((table, k))

    @property
    def degree(self):
        return self.header.get("degree", 3)

    @property
    def units(self):
        """``(scale to metres, name)`` from the ``units`` record, ``(0.001, 'millimeters')`` when absent."""
        return self.header.get("units", (0.001, "millimeters"))

    @property
    def bezier_ends(self):
        return bool(self.header.get("force-bezier-end-conditions", self.header.get("end-conditions", 1)))


def looks_binary(data):
    """True when ``data`` holds NUL bytes or more than 10 % control bytes other than tab, CR, LF."""
    head = data[:65536]
    if b"\0" in head:
        return True
    ctrl = sum(head.count(bytes([c])) for c in range(32) if c not in (9, 10, 13))
    return ctrl > 0.1 * max(1, len(head))


def split_comment(raw):
    """``(data, comment)`` bytes of one line (the comment from ``#`` on, kept undecoded)."""
    k = raw.find(b"#")
    return (raw, b"") if k < 0 else (raw[:k], raw[k:])


def _int(f, rec, tsm, what):
    try:
        v = int(f)
    except ValueError:
        raise tsm.error(rec, f"{what} {f!r} is not an integer") from None
    if abs(v) > 2 ** 53:
        raise tsm.error(rec, f"{what} {f} is out of range")
    return v


def _real(f, rec, tsm, what):
    try:
        v = float(f)
    except ValueError:
        raise tsm.error(rec, f"{what} {f!r} is not a number") from None
    if not math.isfinite(v):
        raise tsm.error(rec, f"{what} is {f} (must be finite)")
    return v


def parse(data, name="<tsm>"):
    """A :class:`TsmFile` from the bytes of a ``.tsm`` file; :class:`FormatError` names the line and record."""
    if not isinstance(data, (bytes, bytearray)):
        data = str(data).encode("utf-8")
    if len(data) > MAX_FILE_BYTES:
        raise FormatError(f"{name}: {len(data)} bytes exceeds the limit of {MAX_FILE_BYTES} bytes for a .tsm")
    tsm = TsmFile(name)
    if looks_binary(data):
        raise FormatError(f"{name} line 1: a binary file, not the #TS0200 text format")
    lines = bytes(data).split(b"\n")
    if lines and lines[-1] == b"":
        lines.pop()
    if len(lines) > MAX_RECORDS:
        raise FormatError(f"{name}: {len(lines)} lines exceeds the limit of {MAX_RECORDS}")
    if not lines or not lines[0].rstrip(b"\r").startswith(b"#TS0200"):
        first = lines[0][:40] if lines else b""
        raise FormatError(f"{name} line 1: expected the header '#TS0200', got {first!r}")
    tsm.crlf = bool(lines) and lines[0].endswith(b"\r")
    for lineno, raw in enumerate(lines, 1):
        raw = raw.rstrip(b"\r")
        body, _ = split_comment(raw) if lineno > 1 else (b"", raw)
        try:
            text = body.decode("ascii")
        except UnicodeDecodeError as exc:
            raise FormatError(f"{name} line {lineno}: byte {body[exc.start]:#04x} at column {exc.start + 1} is "
                              f"not ASCII (only '#' comments may hold other encodings)") from None
        fields = text.split()
        key = fields[0] if fields else ""
        rec = Record(key, fields[1:], raw, lineno)
        tsm.records.append(rec)
        if lineno > 1 and key:
            _interpret(tsm, rec)
    _check_counts(tsm)
    return tsm


def _interpret(tsm, rec):
    key, f = rec.key, rec.fields
    if key in HEADER_KEYS:
        _header(tsm, rec)
    elif key in TOPOLOGY:
        table = {"f": tsm.faces, "e": tsm.edges, "v": tsm.vertices, "l": tsm.links, "ec": tsm.edge_conditions,
                 "0g": tsm.points}[key]
        tsm.where[(key, len(table))] = rec
        if not f:
            table.append(None)  # a deleted slot
            return
        n = TOPOLOGY[key]
        if len(f) < n:
            raise tsm.error(rec, f"needs {n} fields, got {len(f)} (truncated?)")
        if key == "v":
            d = f[1].upper()
            if d not in DIRECTIONS:
                raise tsm.error(rec, f"direction {f[1]!r} is not one of EAST, NORTH, WEST, SOUTH")
            table.append((_int(f[0], rec, tsm, "link"), DIRECTIONS[d]))
        elif key == "e":
            iv = f[1]
            try:
                x = float(iv)
            except ValueError:
                raise tsm.error(rec, f"knot interval {iv!r} is not a number") from None
            if not (math.isfinite(x) and x >= 0):
                raise tsm.error(rec, f"knot interval {iv} of edge {len(table)} must be finite and >= 0")
            table.append((_int(f[0], rec, tsm, "link"), x))
        elif key == "0g":
            table.append(tuple(_real(x, rec, tsm, c) for x, c in zip(f[:4], "xyzw")))
        else:
            table.append(tuple(_int(x, rec, tsm, "field") for x in f[:n]))
    elif key == "0m":
        _grip_map(tsm, rec)
    # anything else is an extension or trailer record: kept verbatim in tsm.records


def _header(tsm, rec):
    key, f = rec.key, rec.fields
    if not f:
        raise tsm.error(rec, "has no value")
    if key == "units":
        scale = _real(f[0], rec, tsm, "unit scale")
        if scale <= 0:
            raise tsm.error(rec, f"unit scale {f[0]} must be > 0")
        tsm.header[key] = (scale, f[1] if len(f) > 1 else "")
        return
    v = _int(f[0], rec, tsm, key)
    if key == "degree":
        if not 1 <= v <= MAX_DEGREE or v % 2 == 0:
            raise tsm.error(rec, f"degree {f[0]} must be odd and between 1 and {MAX_DEGREE}")
    tsm.header[key] = v


def _grip_map(tsm, rec):
    f = rec.fields
    if not f:
        return
    kind = f[0]
    if kind == "odd-grip-map":
        tsm.odd_grip_map = True
    elif kind in ("gv", "gvp"):
        if len(f) < 2:
            raise tsm.error(rec, f"'{kind}' needs a vertex number")
        tsm.where[("grip", len(tsm.grip_map))] = rec
        tsm.grip_map.append((_int(f[1], rec, tsm, "vertex"), kind == "gvp"))
    elif kind == "cg":
        if len(f) < 3:
            raise tsm.error(rec, "'cg' needs vertex, valence and dimensions")
        v = _int(f[1], rec, tsm, "vertex")
        val = _int(f[2], rec, tsm, "valence")
        if not 1 <= val <= 64 or len(f) < 3 + val:
            raise tsm.error(rec, f"valence {f[2]} needs as many dimensions (1..64)")
        dims = [_int(x, rec, tsm, "dimension") for x in f[3:3 + val]]
        if any(d < 0 or d > 64 for d in dims):
            raise tsm.error(rec, f"dimensions {dims} must lie in 0..64")
        grips = [_int(x, rec, tsm, "grip") for x in f[3 + val:]]
        want = sum(dims[k] * (dims[(k + 1) % val] + 1) for k in range(val))
        if len(grips) != want:
            raise tsm.error(rec, f"dimensions {dims} need {want} grips, got {len(grips)}")
        if v in tsm.compound:
            raise tsm.error(rec, f"vertex {v} has a second compound grip")
        tsm.compound[v] = (val, dims, grips, rec)


def _check_counts(tsm):
    if not any(tsm.faces):
        raise FormatError(f"{tsm.name}: no 'f' records (truncated file?)")
    n = len(tsm.points)
    if not any(p is not None for p in tsm.points):
        raise FormatError(f"{tsm.name}: no '0g' records (grips); the file ends at line {tsm.records[-1].line} "
                          f"({tsm.records[-1].key!r} record): truncated?")
    if len(tsm.grip_map) != n:
        last = tsm.records[-1] if tsm.records else None
        raise FormatError(f"{tsm.name}: the grip map ('0m gv'/'gvp') lists {len(tsm.grip_map)} grips but there are "
                          f"{n} '0g' records" + (f" (file ends at line {last.line}: truncated?)" if last else ""))


# --- writing --------------------------------------------------------------------------------------------

def fmt(x):
    """Shortest round-trip text of a float (``repr``), integers without a fraction."""
    x = float(x)
    return str(int(x)) if x == int(x) and abs(x) < 1e15 else repr(x)


def render(tsm, points=None):
    """Bytes of ``tsm`` with its records in the file's order; ``points`` ``[(x, y, z, w)]`` replaces the
    ``0g`` data (same count; a grip whose values did not change keeps its original text). Records not
    interpreted here are written back byte for byte, comments kept."""
    out = []
    k = 0
    for rec in tsm.records:
        if rec.key == "0g" and rec.fields and points is not None and tuple(points[k]) != tsm.points[k]:
            _, comment = split_comment(rec.raw)
            line = ("0g " + " ".join(fmt(x) for x in points[k])).encode("ascii")
            out.append(line + ((b" " + comment) if comment else b""))
        else:
            out.append(rec.raw)
        if rec.key == "0g":
            k += 1
    eol = b"\r\n" if getattr(tsm, "crlf", False) else b"\n"
    return eol.join(out) + eol


def from_quads(points, quads, intervals=None, degree=3, weights=None, corners=None, bezier_ends=False):
    """TS0200 bytes of a quad mesh without Bézier end conditions (one grip a vertex, no compound grips).

    ``points`` ``(n, 3)``; ``quads`` vertex loops, counter-clockwise in the parameter plane (four vertices,
    or more with ``corners[f]`` naming the four corners of face f: the others are T-junctions on its sides);
    ``intervals`` ``{(a, b): d}`` knot intervals of edges (either orientation; default 1). With
    ``bezier_ends`` (cubic) every boundary vertex gets the compound grips of Bézier end conditions as Rhino
    writes them: one zero-interval line inward along each boundary edge (a 2 x 2 block at a convex corner,
    3 x 3 less the outside cell at a concave one), the extra grips at the vertex's point. For tests and for
    writing simple meshes.
    """
    pts = [tuple(float(x) for x in p) for p in points]
    w = [1.0] * len(pts) if weights is None else [float(x) for x in weights]
    intervals = intervals or {}
    links, edge_of, first = [], {}, {}
    starts = []
    for f, quad in enumerate(quads):
        base = len(links)
        starts.append(base)
        m = len(quad)
        corner = set(quad) if corners is None or f not in corners else set(corners[f])
        for k in range(m):
            a, b = int(quad[k]), int(quad[(k + 1) % m])
            links.append([base + (k - 1) % m, base + (k + 1) % m, None, a, f, None, 0 if a in corner else 1])
            first.setdefault(a, base + k)
            edge_of.setdefault(frozenset((a, b)), []).append(base + k)
    boundary = {}
    for key, ls in edge_of.items():
        if len(ls) == 1:
            k = ls[0]
            a, b = links[k][3], links[links[k][1]][3]
            links.append([None, None, k, b, -1, None, 0])
            links[k][2] = len(links) - 1
            boundary[b] = len(links) - 1  # the boundary link starting at b (it runs b -> a)
        else:
            links[ls[0]][2], links[ls[1]][2] = ls[1], ls[0]
    for k, rec in enumerate(links):
        if rec[4] == -1:
            end = links[rec[2]][3]  # a boundary link b -> a ends at a
            rec[1] = boundary[end]
            links[boundary[end]][0] = k
    edges = []
    for k, rec in enumerate(links):
        if rec[5] is None:
            a, b = rec[3], links[rec[2]][3]
            d = intervals.get((a, b), intervals.get((b, a), 1.0))
            rec[5] = links[rec[2]][5] = len(edges)
            edges.append((k, d))
    out = ["#TS0200", "", f"degree {degree}", "cap-type 1", "star-smoothness 0", "units 0.001 millimeters",
           f"force-bezier-end-conditions {int(bool(bezier_ends))}"]
    out += [f"f {starts[f]} 0" for f in range(len(quads))]
    out += [f"e {k} {fmt(d)}" for k, d in edges]
    names = ("EAST", "NORTH", "WEST", "SOUTH")
    directions = _link_directions(out, links, edges, pts) if bezier_ends else None
    out += [f"v {first[v]} {names[directions[first[v]]] if directions else 'EAST'}" for v in range(len(pts))]
    out += ["l " + " ".join(str(x) for x in rec) for rec in links]
    gmap, cgs, extra = [f"0m gvp {v}" for v in range(len(pts))], [], []
    if bezier_ends:
        for v, dims, cells in _end_blocks(links, directions, len(pts)):
            gl = []
            for missing in cells:
                if missing:
                    gl.append(-1)
                    continue
                gl.append(len(pts) + len(extra))
                extra.append(v)
                gmap.append(f"0m gv {v}")
            cgs.append(f"0m cg {v} 4 " + " ".join(map(str, dims)) + " " + " ".join(map(str, gl)))
    out += ["0m odd-grip-map"] + gmap + cgs
    out += ["0g " + " ".join(fmt(x) for x in p + (wv,)) for p, wv in zip(pts, w)]
    out += ["0g " + " ".join(fmt(x) for x in pts[v] + (1.0,)) for v in extra]
    out += ["", "tol 1.0000000000000001e-05"]
    return ("\n".join(out) + "\n").encode("ascii")


def _link_directions(head, links, edges, pts):
    """Direction of every link in the plane (laid out by :mod:`.halfedge` from the records so far)."""
    del edges  # the 'f' and 'e' records are in ``head`` already
    text = list(head)
    text += [f"v {next(k for k, r in enumerate(links) if r[3] == v)} EAST" for v in range(len(pts))]
    text += ["l " + " ".join(str(x) for x in rec) for rec in links]
    text += ["0m odd-grip-map"] + [f"0m gvp {v}" for v in range(len(pts))]
    text += ["0g 0 0 0 1"] * len(pts)
    return HalfEdgeMesh(parse(("\n".join(text) + "\n").encode("ascii"), "<from_quads>")).direction


def _end_blocks(links, d, n):
    """``(vertex, dims, missing-cell flags in cg order)`` of the boundary vertices (local frame = plane)."""
    inward, faces = {}, {}
    for k, rec in enumerate(links):
        if rec[4] == -1:
            o = rec[2]
            for v in (links[o][3], links[links[o][1]][3]):
                inward.setdefault(v, set()).add((d[o] + 1) % 4)  # the face lies left of its links
        else:
            faces.setdefault(rec[3], set()).add(rec[4])
    unit = ((1, 0), (0, 1), (-1, 0), (0, -1))
    for v in sorted(inward):
        concave = len(faces.get(v, ())) == 3
        dims = [1, 1, 1, 1] if concave else [int((1 + w) % 4 in inward[v]) for w in range(4)]
        outside = None
        if concave:  # the outside quadrant: between the two directions that are not inward
            a, b = (x for x in range(4) if x not in inward[v])
            outside = (unit[a][0] + unit[b][0], unit[a][1] + unit[b][1])
        cells = []
        for w in range(4):
            du, dv = unit[(1 + w) % 4], unit[(2 + w) % 4]
            for a in range(1, dims[w] + 1):
                for b in range(dims[(w + 1) % 4] + 1):
                    cells.append(outside is not None and (a * du[0] + b * dv[0], a * du[1] + b * dv[1]) == outside)
        yield v, dims, cells

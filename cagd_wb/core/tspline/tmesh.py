"""T-mesh topology in index space, its validation and Rule 1 (seed §15.7.1, knot intervals §6.13).

The mesh lives in *index space*: ``knots_s[i]`` is the knot value of index column ``i`` and
``knots_t[j]`` that of index row ``j`` (non-decreasing; equal neighbours are zero knot intervals, §6.13).
A vertex is the anchor ``(i, j)`` of one control point. Edges join consecutive vertices of one index row
(s-direction, "t-edges" of constant t) or one index column ("s-edges" of constant s). For odd degree
``p = 2h - 1`` the first and last ``h`` index lines in each direction are full mesh lines that carry no
control points, so the anchors fill the rectangle ``[h, ns-1-h] x [h, nt-1-h]`` and a clamped B-spline
with n x m control points is the full grid of anchors at columns ``h .. n+h-1``.

Knot-interval sums on opposite sides of a face are equal (the seed's first requirement) exactly when
every face is a rectangle in index space, so validation checks that no vertex inside the mesh is a
dangling end or an L-corner, that the outer boundary is closed, and that connectable T-junctions are
connected (the second requirement). Rule 1: from an anchor cast rays along its row and column; the
first ``h`` perpendicular edges met on each side (an edge counts when the ray meets any point of it,
its ends included; a vertex counts as a zero-length perpendicular edge) give the local knot vector.
"""
import bisect
import itertools

import numpy as np

from cagd_wb.core.tspline.rows import Rows
from cagd_wb.errors import DegreeError, GeometryError, KnotVectorError, TopologyError

LEFT, RIGHT, DOWN, UP = 1, 2, 4, 8
_GAP = 1 << 32  # spacing of fresh line keys: room for 32 bisections between two lines before a renumbering


def between(keys, a, b):
    """The line keys strictly between keys a < b (``keys`` sorted)."""
    return keys[bisect.bisect_right(keys, a):bisect.bisect_left(keys, b)]


def _knots(k, degree, what):
    a = np.asarray(k, dtype=float)
    if a.ndim != 1:
        raise KnotVectorError(f"{what} must be a flat list of knot values, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise KnotVectorError(f"{what} has a non-finite value at index {int(np.argwhere(~np.isfinite(a))[0][0])}")
    d = np.diff(a)
    if np.any(d < 0):
        raise KnotVectorError(f"{what} decreases at index {int(np.argwhere(d < 0)[0][0]) + 1}")
    if a.size < 2 * degree + 2:
        raise KnotVectorError(f"{what} needs at least {2 * degree + 2} knots for degree {degree}, got {a.size}")
    if not a[a.size - 1 - degree] > a[degree]:
        raise KnotVectorError(f"{what} gives an empty domain [{a[degree]:g}, {a[a.size - 1 - degree]:g}]")
    a = a.copy()
    a.flags.writeable = False
    return a


class TMesh:
    """Immutable T-mesh topology: degrees, index knots, anchors ``ij`` ``(n, 2)`` and edges.

    Every index line has a stable integer *key* (``keys_s``, ``keys_t``: sorted, one per line, in index
    order), and the internal structures are stored by key, so opening a new index line (a new knot value)
    renumbers nothing: it takes a key in the gap between its neighbours (a renumbering happens only when a
    gap runs out, see :meth:`renumbered`). Dense indices are computed on demand (``ij``, ``index_vectors``,
    ``vid``, ``bounds``). Internal per-line structures (keys of lines, values are keys of crossing lines):

    - ``rows[j]`` sorted columns of the vertices on row j, ``row_ids[j]`` their vertex numbers,
      ``hlink[j][k]`` whether vertices k and k+1 of row j are joined by an edge; ``cols``, ``col_ids``,
      ``vlink`` the same for columns;
    - ``row_cross[j]`` sorted columns where row j meets an s-edge or a vertex, ``col_cross[i]`` sorted
      rows where column i meets a t-edge or a vertex: the crossings Rule 1 counts.
    """

    def __init__(self, degree, knots_s, knots_t, ij, edges, validate=True):
        p, q = (int(degree[0]), int(degree[1]))
        for d, name in ((p, "s"), (q, "t")):
            if d < 1 or d % 2 == 0:
                raise DegreeError(f"degree in {name} is {d}; T-splines here need an odd degree >= 1")
        self.degree = (p, q)
        self.h = ((p + 1) // 2, (q + 1) // 2)
        self.knots_s = _knots(knots_s, p, "knots_s")
        self.knots_t = _knots(knots_t, q, "knots_t")
        ij = np.asarray(ij)
        if ij.ndim != 2 or ij.shape[1] != 2 or ij.shape[0] < 4:
            raise TopologyError(f"vertices must be a list of at least 4 (i, j) anchors, got shape {ij.shape}")
        if not np.all(ij == np.round(ij)):
            raise TopologyError(f"vertex {int(np.argwhere(ij != np.round(ij))[0][0])} has a non-integer index")
        ij = ij.astype(np.int64)
        ij.flags.writeable = False
        self._ij = ij
        self.keys_s = list(range(0, self.ns * _GAP, _GAP))
        self.keys_t = list(range(0, self.nt * _GAP, _GAP))
        kij = ij * _GAP
        kij.flags.writeable = False
        self.kij_rows = Rows.of(kij)
        self._build(edges, validate)

    @classmethod
    def from_parts(cls, parent, kij, parts):
        """A mesh of ``parent``'s degrees, knots and line keys with the given anchors (as keys) and line
        structures (shared with the parent where unchanged; nothing is re-validated)."""
        m = cls.__new__(cls)
        m.degree, m.h, m.knots_s, m.knots_t = parent.degree, parent.h, parent.knots_s, parent.knots_t
        m.keys_s, m.keys_t = parent.keys_s, parent.keys_t
        m.kij_rows = Rows.of(kij)
        m._ij = None
        for name, value in parts.items():
            setattr(m, name, value)
        return m

    # --- keys and dense indices --------------------------------------------------------------
    @property
    def kij(self):
        """Anchors as line keys ``(n, 2)`` (read-only; ``kij_rows`` is the block store refinement edits)."""
        return self.kij_rows.array()

    @property
    def count(self):
        """Number of vertices (control points)."""
        return len(self.kij_rows)

    @property
    def ij(self):
        """Anchors as dense index pairs ``(n, 2)`` (computed from the keys on first use)."""
        if self._ij is None:
            ks, kt = np.asarray(self.keys_s, dtype=np.int64), np.asarray(self.keys_t, dtype=np.int64)
            ij = np.stack([np.searchsorted(ks, self.kij[:, 0]), np.searchsorted(kt, self.kij[:, 1])], axis=1)
            ij = ij.astype(np.int64)
            ij.flags.writeable = False
            self._ij = ij
        return self._ij

    def to_dense(self, vectors):
        """Key-space local knot vectors ``(sv, tv)`` as dense index lines."""
        sv, tv = vectors
        return (np.searchsorted(np.asarray(self.keys_s, dtype=np.int64), sv).astype(np.int64),
                np.searchsorted(np.asarray(self.keys_t, dtype=np.int64), tv).astype(np.int64))

    def to_keys(self, vectors):
        """Dense local knot vectors ``(sv, tv)`` as line keys."""
        sv, tv = vectors
        return (np.asarray(self.keys_s, dtype=np.int64)[sv], np.asarray(self.keys_t, dtype=np.int64)[tv])

    def has_gap(self, axis, pos):
        """Whether a new line fits between index lines ``pos - 1`` and ``pos`` without renumbering."""
        keys = self.keys_s if axis == 0 else self.keys_t
        return keys[pos] - keys[pos - 1] >= 2

    def renumbered(self):
        """The same mesh with fresh, evenly spaced line keys (O(mesh); needed only when a gap runs out)."""
        return TMesh(self.degree, self.knots_s, self.knots_t, self.ij, self.edges(), validate=False)

    def with_line(self, axis, pos, value):
        """The same mesh with an empty index line of knot ``value`` inserted at index ``pos`` of ``axis``
        (0: a column, 1: a row): every dense index at or after ``pos`` moves up by one, but no key
        changes, so the cost is that of the new line's crossings. Needs :meth:`has_gap`."""
        keys = self.keys_s if axis == 0 else self.keys_t
        lo, hi = keys[pos - 1], keys[pos]
        if hi - lo < 2:
            raise ValueError("no free key between the index lines; renumber first")
        key = (lo + hi) // 2
        nkeys = keys[:pos] + [key] + keys[pos:]
        # The edges that pass over the new line are those that cross both neighbours lo and hi: no vertex lies
        # strictly between them, so an edge meeting both spans the gap, unless a vertex at lo lacking the edge
        # towards hi faces a vertex at hi lacking the edge towards lo, and a valid mesh has joined those two
        # (second rule of §15.7.1). Both lists are sorted; in a tensor region they are equal (one C compare).
        name = "col_cross" if axis == 0 else "row_cross"
        table = getattr(self, name)
        near, far = table.get(lo, []), table.get(hi, [])
        if near == far:
            cross = list(near)
        else:
            cross = np.intersect1d(np.asarray(near, dtype=np.int64), np.asarray(far, dtype=np.int64),
                                   assume_unique=True).tolist()
        crossings = dict(table)
        crossings[key] = cross
        parts = {n: getattr(self, n) for n in ("rows", "row_ids", "cols", "col_ids", "hlink", "vlink",
                                                "row_cross", "col_cross")}
        parts[name] = crossings
        m = TMesh.from_parts(self, self.kij_rows, parts)
        old = self.knots_s if axis == 0 else self.knots_t
        if not (pos > 0 and old[pos - 1] <= value) or not (pos < old.size and value <= old[pos]):
            raise KnotVectorError(f"knot value {value:g} does not belong at index {pos} of knots_{'st'[axis]}")
        knots = np.insert(old, pos, value)  # still non-decreasing (checked above), domain unchanged
        knots.flags.writeable = False
        if axis == 0:
            m.keys_s, m.knots_s = nkeys, knots
        else:
            m.keys_t, m.knots_t = nkeys, knots
        return m

    # --- construction ----------------------------------------------------------------------
    @property
    def ns(self):
        return self.knots_s.size

    @property
    def nt(self):
        return self.knots_t.size

    @property
    def bounds(self):
        """Index rectangle of the anchors: ``(i0, i1, j0, j1)``."""
        hs, ht = self.h
        return hs, self.ns - 1 - hs, ht, self.nt - 1 - ht

    @property
    def kbounds(self):
        """Keys of the anchor rectangle's lines: ``(i0, i1, j0, j1)``."""
        i0, i1, j0, j1 = self.bounds
        return self.keys_s[i0], self.keys_s[i1], self.keys_t[j0], self.keys_t[j1]

    def _build(self, edges, validate):
        ij = self._ij
        n = ij.shape[0]
        i0, i1, j0, j1 = self.bounds
        bad = (ij[:, 0] < i0) | (ij[:, 0] > i1) | (ij[:, 1] < j0) | (ij[:, 1] > j1)
        if bad.any():
            k = int(np.argwhere(bad)[0][0])
            raise TopologyError(f"vertex {k} at index ({ij[k, 0]}, {ij[k, 1]}) lies outside the anchor region "
                                f"columns {i0}..{i1}, rows {j0}..{j1} (the first and last (p+1)/2 index lines "
                                f"carry no control points)")
        key = ij[:, 0] * (self.nt + 1) + ij[:, 1]
        uniq, first, counts = np.unique(key, return_index=True, return_counts=True)
        if np.any(counts > 1):
            dup = uniq[counts > 1][0]
            ks = np.argwhere(key == dup).ravel()
            raise TopologyError(f"vertices {ks[0]} and {ks[1]} share the anchor ({ij[ks[0], 0]}, {ij[ks[0], 1]})")
        rows, row_ids, cols, col_ids = {}, {}, {}, {}
        dense, ij = ij, self.kij
        order = np.lexsort((ij[:, 0], ij[:, 1]))
        for k in order.tolist():
            a, b = int(ij[k, 0]), int(ij[k, 1])
            rows.setdefault(b, []).append(a)
            row_ids.setdefault(b, []).append(k)
        order = np.lexsort((ij[:, 1], ij[:, 0]))
        for k in order.tolist():
            a, b = int(ij[k, 0]), int(ij[k, 1])
            cols.setdefault(a, []).append(b)
            col_ids.setdefault(a, []).append(k)
        hlink = {j: [False] * (len(v) - 1) for j, v in rows.items()}
        vlink = {i: [False] * (len(v) - 1) for i, v in cols.items()}
        e = np.asarray(edges if len(edges) else np.zeros((0, 2)))
        if e.ndim != 2 or e.shape[1] != 2:
            raise TopologyError(f"edges must be a list of [a, b] vertex pairs, got shape {e.shape}")
        for m, (a, b) in enumerate(e.astype(np.int64).tolist()):
            if not (0 <= a < n and 0 <= b < n) or a == b:
                raise TopologyError(f"edge {m} [{a}, {b}] does not join two different vertices 0..{n - 1}")
            (ia, ja), (ib, jb) = ij[a].tolist(), ij[b].tolist()
            da, db = dense[a].tolist(), dense[b].tolist()
            if ja == jb:
                line, lo, hi, link = rows[ja], min(ia, ib), max(ia, ib), hlink[ja]
            elif ia == ib:
                line, lo, hi, link = cols[ia], min(ja, jb), max(ja, jb), vlink[ia]
            else:
                raise TopologyError(f"edge {m} joins vertices {a} ({da[0]}, {da[1]}) and {b} ({db[0]}, {db[1]}), "
                                    f"which are "
                                    f"on neither the same index row nor the same index column")
            ka, kb = bisect.bisect_left(line, lo), bisect.bisect_left(line, hi)
            for k in range(ka, kb):  # an edge passing over vertices is split at them
                link[k] = True
        self.rows, self.row_ids, self.cols, self.col_ids = rows, row_ids, cols, col_ids
        self.hlink, self.vlink = hlink, vlink
        self._crossings()
        if validate:
            self.validate()

    @staticmethod
    def _cross(lines, links, keys):
        """For every perpendicular line key: the keys of the lines of ``lines`` that cross or touch it."""
        out = {}
        for i, line in lines.items():
            link = links[i]
            for k, r in enumerate(line):
                out.setdefault(r, []).append(i)
                if k < len(link) and link[k]:
                    for rr in between(keys, r, line[k + 1]):
                        out.setdefault(rr, []).append(i)
        return out

    def _crossings(self):
        row_cross = self._cross(self.cols, self.vlink, self.keys_t)
        col_cross = self._cross(self.rows, self.hlink, self.keys_s)
        self.row_cross = {j: sorted(v) for j, v in row_cross.items()}
        self.col_cross = {i: sorted(v) for i, v in col_cross.items()}

    @property
    def kvid(self):
        """``{(column key, row key): vertex number}`` as a view on the rows (no storage, O(log) lookups)."""
        return AnchorMap(self.rows, self.row_ids)

    @property
    def vid(self):
        """``{(i, j): vertex number}`` in dense indices (a view, O(log) lookups)."""
        return DenseAnchorMap(self)

    # --- per-vertex edge flags ---------------------------------------------------------------
    def flags(self, k):
        """Edge directions at vertex k as a bit set of LEFT, RIGHT, DOWN, UP."""
        a, b = (int(x) for x in self.kij[k])
        f = 0
        line, link = self.rows[b], self.hlink[b]
        m = bisect.bisect_left(line, a)
        if m > 0 and link[m - 1]:
            f |= LEFT
        if m < len(link) and link[m]:
            f |= RIGHT
        line, link = self.cols[a], self.vlink[a]
        m = bisect.bisect_left(line, b)
        if m > 0 and link[m - 1]:
            f |= DOWN
        if m < len(link) and link[m]:
            f |= UP
        return f

    def all_flags(self):
        """Per vertex, the directions (LEFT | RIGHT | DOWN | UP) in which an edge leaves it (one numpy pass per
        direction over the lines' vertex and link lists)."""
        f = np.zeros(self.ij.shape[0], dtype=np.int64)
        for lines, links, before, after in ((self.row_ids, self.hlink, LEFT, RIGHT),
                                            (self.col_ids, self.vlink, DOWN, UP)):
            keys = list(lines)
            if not keys:
                continue
            ids = np.fromiter(itertools.chain.from_iterable(lines[k] for k in keys), dtype=np.int64)
            link = np.fromiter(itertools.chain.from_iterable(links[k] for k in keys), dtype=bool)
            nv = np.fromiter((len(lines[k]) for k in keys), dtype=np.int64, count=len(keys))
            nl = np.fromiter((len(links[k]) for k in keys), dtype=np.int64, count=len(keys))
            line = np.repeat(np.arange(len(keys)), nv)
            m = np.arange(ids.size) - np.repeat(np.cumsum(nv) - nv, nv)  # position on its line
            at = np.repeat(np.cumsum(nl) - nl, nv) + m  # the link after the vertex (if m < nl)
            has_before = (m > 0) & (m - 1 < nl[line])
            has_after = m < nl[line]
            f[ids[has_before][link[at[has_before] - 1]]] |= before
            f[ids[has_after][link[at[has_after]]]] |= after
        return f

    def validate(self):
        """Raise :class:`TopologyError` naming the vertex or face that breaks a rule of §15.7.1."""
        i0, i1, j0, j1 = self.bounds
        for c in ((i0, j0), (i1, j0), (i0, j1), (i1, j1)):
            if c not in self.vid:
                raise TopologyError(f"the mesh corner at index {c} has no vertex; the anchors must fill the "
                                    f"rectangle columns {i0}..{i1}, rows {j0}..{j1}")
        i0, i1, j0, j1 = self.kbounds
        flags = self.all_flags()
        for k, f in enumerate(flags.tolist()):
            a, b = (int(x) for x in self.kij[k])
            where = f"vertex {k} at index ({self.ij[k, 0]}, {self.ij[k, 1]})"
            if f == 0:
                raise TopologyError(f"{where} is isolated (no edge)")
            need = 0
            if a in (i0, i1):
                need |= (UP if b < j1 else 0) | (DOWN if b > j0 else 0)
            if b in (j0, j1):
                need |= (RIGHT if a < i1 else 0) | (LEFT if a > i0 else 0)
            if need:
                if f & need != need:
                    raise TopologyError(f"{where} lies on the mesh boundary but the boundary edge next to it is "
                                        f"missing; the boundary must be a closed rectangle")
                continue
            horiz, vert = f & (LEFT | RIGHT), f & (UP | DOWN)
            if f in (LEFT, RIGHT, UP, DOWN):
                raise TopologyError(f"{where} ends an edge inside a face (dangling edge): the face around it is "
                                    f"not a rectangle, so its opposite knot-interval sums differ")
            if horiz in (LEFT, RIGHT) and vert in (UP, DOWN):
                raise TopologyError(f"{where} is an L-corner inside the mesh: a face there is not a rectangle, "
                                    f"so its opposite knot-interval sums differ")
        for k, f in enumerate(flags.tolist()):
            pair = self.connectable(k, f)
            if pair is not None:
                a, b = pair
                raise TopologyError(f"T-junctions {a} at {tuple(self.ij[a].tolist())} and {b} at "
                                    f"{tuple(self.ij[b].tolist())} face each other across one face and must be "
                                    f"joined by an edge (the second rule of §15.7.1)")

    def connectable(self, k, f=None):
        """``(k, m)`` when vertex k and vertex m face each other across one face without an edge, else None."""
        f = self.flags(k) if f is None else f
        a, b = (int(x) for x in self.kij[k])
        if not f & UP:
            cr = self.col_cross.get(a, [])
            m = bisect.bisect_right(cr, b)
            if m < len(cr):
                other = self.kvid.get((a, cr[m]))
                if other is not None and not self.flags(other) & DOWN:
                    return k, other
        if not f & RIGHT:
            cr = self.row_cross.get(b, [])
            m = bisect.bisect_right(cr, a)
            if m < len(cr):
                other = self.kvid.get((cr[m], b))
                if other is not None and not self.flags(other) & LEFT:
                    return k, other
        return None

    # --- Rule 1 ------------------------------------------------------------------------------
    @staticmethod
    def rule1_ray(cr, a, h, keys):
        """Rule 1 along one line: the ``h`` crossings before and after ``a`` (implicit end lines, the first
        and last ``h`` of ``keys``, added)."""
        m = bisect.bisect_left(cr, a)
        r0 = m + 1 if m < len(cr) and cr[m] == a else m
        right = (cr[r0:r0 + h] + keys[len(keys) - h:])[:h]
        left = (keys[:h] + cr[max(0, m - h):m])[-h:]
        return tuple(left) + (a,) + tuple(right)

    def s_vector(self, a, b):
        """Knot vector in s (length p+2, line keys) of an anchor at keys ``(a, b)`` by Rule 1."""
        return self.rule1_ray(self.row_cross.get(b, []), a, self.h[0], self.keys_s)

    def t_vector(self, a, b):
        """Knot vector in t (length q+2, line keys) of an anchor at keys ``(a, b)`` by Rule 1."""
        return self.rule1_ray(self.col_cross.get(a, []), b, self.h[1], self.keys_t)

    def index_vectors(self):
        """Rule 1 for every anchor: integer arrays ``(n, p+2)`` and ``(n, q+2)`` of index lines."""
        return self.to_dense(self.key_vectors())

    def key_vectors(self):
        """Rule 1 for every anchor as line keys: integer arrays ``(n, p+2)`` and ``(n, q+2)``."""
        n = self.kij.shape[0]
        ks, kt = self.keys_s, self.keys_t
        hs, ht = self.h
        sv = np.empty((n, 2 * hs + 1), dtype=np.int64)
        tv = np.empty((n, 2 * ht + 1), dtype=np.int64)
        off = np.arange(-hs, hs + 1)
        for j, line in self.rows.items():
            ext = np.asarray(ks[:hs] + self.row_cross[j] + ks[len(ks) - hs:], dtype=np.int64)
            pos = np.searchsorted(ext, np.asarray(line, dtype=np.int64))
            sv[np.asarray(self.row_ids[j])] = ext[pos[:, None] + off]
        off = np.arange(-ht, ht + 1)
        for i, line in self.cols.items():
            ext = np.asarray(kt[:ht] + self.col_cross[i] + kt[len(kt) - ht:], dtype=np.int64)
            pos = np.searchsorted(ext, np.asarray(line, dtype=np.int64))
            tv[np.asarray(self.col_ids[i])] = ext[pos[:, None] + off]
        return sv, tv

    def edges(self):
        """Edges as ``(E, 2)`` vertex pairs (rows first, then columns)."""
        out = []
        for j, ids in self.row_ids.items():
            out.extend((ids[m], ids[m + 1]) for m, on in enumerate(self.hlink[j]) if on)
        for i, ids in self.col_ids.items():
            out.extend((ids[m], ids[m + 1]) for m, on in enumerate(self.vlink[i]) if on)
        return np.asarray(out, dtype=np.int64).reshape(-1, 2)

    def t_junctions(self):
        """Vertex numbers of the T-junctions (valence 3, or valence 2 on a straight line inside the mesh);
        computed once per mesh (meshes are immutable)."""
        cached = getattr(self, "_t_junctions", None)
        if cached is None:
            cached = self._t_junctions = self._find_t_junctions()
        return cached

    def _find_t_junctions(self):
        flags = self.all_flags()
        i0, i1, j0, j1 = self.kbounds
        a, b = self.kij[:, 0], self.kij[:, 1]
        inner = (a != i0) & (a != i1) & (b != j0) & (b != j1)
        out = np.nonzero(inner & (flags != (LEFT | RIGHT | UP | DOWN)))[0].astype(np.int64)
        out.flags.writeable = False
        return out


class _Mapping:
    """``in`` and ``[]`` from ``get`` (the two anchor maps below)."""

    __slots__ = ()

    def __contains__(self, v):
        return self.get(v) is not None

    def __getitem__(self, v):
        k = self.get(v)
        if k is None:
            raise KeyError(v)
        return k


class AnchorMap(_Mapping):
    """Read-only mapping ``(i, j) -> vertex number`` over a mesh's sorted rows."""

    __slots__ = ("rows", "ids")

    def __init__(self, rows, ids):
        self.rows, self.ids = rows, ids

    def get(self, v, default=None):
        line = self.rows.get(v[1])
        if not line:
            return default
        m = bisect.bisect_left(line, v[0])
        return self.ids[v[1]][m] if m < len(line) and line[m] == v[0] else default


class DenseAnchorMap(_Mapping):
    """Read-only mapping ``(i, j) -> vertex number`` in dense indices over a mesh's keyed rows."""

    __slots__ = ("mesh",)

    def __init__(self, mesh):
        self.mesh = mesh

    def get(self, v, default=None):
        m = self.mesh
        i, j = (int(x) for x in v)
        if not (0 <= i < len(m.keys_s) and 0 <= j < len(m.keys_t)):
            return default
        return m.kvid.get((m.keys_s[i], m.keys_t[j]), default)


def check_points(points, weights, n):
    p = np.asarray(points, dtype=float)
    if p.shape != (n, 3):
        raise GeometryError(f"control points must have shape ({n}, 3), got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise GeometryError(f"control point {int(np.argwhere(~np.isfinite(p).all(axis=1))[0][0])} is not finite")
    w = np.ones(n) if weights is None else np.asarray(weights, dtype=float)
    if w.shape != (n,):
        raise GeometryError(f"weights must have shape ({n},), got {w.shape}")
    bad = ~(np.isfinite(w) & (w > 0))
    if bad.any():
        k = int(np.argwhere(bad)[0][0])
        raise GeometryError(f"weight of vertex {k} is {w[k]:g}; weights must be finite and > 0 (a zero or "
                            f"negative weight can make the denominator of (15.7) vanish)")
    return p, w

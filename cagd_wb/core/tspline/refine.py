"""T-spline local refinement (seed §15.7.2-§15.7.5).

Topology phase: insert the requested control points, then resolve, one by one, the violations of
§15.7.5 between the (temporarily decoupled) scaled blending functions and the T-mesh:

- Violation 1, a function lacks a knot that Rule 1 dictates: split it by (15.14)-(15.17);
- Violation 2, a function has a knot Rule 1 does not dictate (or is centred where there is no control
  point): add the control point that makes Rule 1 see it;
- Violation 3, a control point without a function, is resolved by the other two.

Geometry phase: every final function is a scaled sum of the old ones (15.21); the new homogeneous control
points are ``P~_j = sum_i c_i^j P_i`` (15.23), the rows of ``M_(1,2)`` (15.19).

A control point added where no edge passes is joined to the mesh along the ray that needed it (an
s-edge from the crossing below to the crossing above, or a t-edge between the crossings left and
right), so that every face stays a rectangle; T-junctions that end up facing each other across a face
are joined (the second rule of §15.7.1).
"""
import bisect

import numpy as np

from cagd_wb.core.tspline.blend import split
from cagd_wb.core.tspline.rows import Rows
from cagd_wb.core.tspline.tmesh import TMesh, _between
from cagd_wb.errors import ConvergenceError, DomainError, TopologyError


class _Verts:
    """Membership of anchors: the parent mesh's plus the new ones (no copy of the parent's set)."""

    def __init__(self, base):
        self.base, self.extra, self.seen = base, {}, {}  # seen: lookups in the (immutable) parent, kept

    def old(self, v):
        """The parent mesh's vertex number at v, or None."""
        k = self.seen.get(v, -1)
        if k == -1:
            k = self.seen[v] = self.base.get(v)
        return k

    def get(self, v):
        k = self.extra.get(v)
        return self.old(v) if k is None else k

    def __contains__(self, v):
        return self.get(v) is not None


class _Mesh:
    """A copy-on-write view of a T-mesh's line structures: a line's list is copied the first time it
    changes, so a local refinement costs what it touches, not the size of the mesh."""

    def __init__(self, m):
        self.h = m.h
        self.keys_s, self.keys_t = m.keys_s, m.keys_t
        self.n0 = m.count
        names = ("rows", "row_ids", "cols", "col_ids", "hlink", "vlink", "row_cross", "col_cross")
        for name in names:
            setattr(self, name, dict(getattr(m, name)))
        self._owned = {name: set() for name in names}
        self.verts = _Verts(m.kvid)
        self.new = []
        self.version = 0  # counts changes of the mesh (vertices placed, edges linked)

    def own(self, name, key):
        """The writable list ``self.<name>[key]`` (created empty when missing)."""
        d = getattr(self, name)
        owned = self._owned[name]
        if key not in owned:
            d[key] = list(d.get(key, ()))
            owned.add(key)
        return d[key]

    s_vector = lambda self, a, b: TMesh._ray(self.row_cross.get(b, []), a, self.h[0], self.keys_s)  # noqa: E731
    t_vector = lambda self, a, b: TMesh._ray(self.col_cross.get(a, []), b, self.h[1], self.keys_t)  # noqa: E731

    @staticmethod
    def _on(line, link, x):
        m = bisect.bisect_left(line, x)
        return 0 < m < len(line) and line[m] != x and link[m - 1]

    def on_hedge(self, a, b):
        return b in self.rows and self._on(self.rows[b], self.hlink[b], a)

    def on_vedge(self, a, b):
        return a in self.cols and self._on(self.cols[a], self.vlink[a], b)

    @staticmethod
    def _insert_line(line, link, ids, x, k):
        m = bisect.bisect_left(line, x)
        line.insert(m, x)
        ids.insert(m, k)
        if 0 < m < len(line) - 1:
            link.insert(m, link[m - 1])
        elif m == 0:
            link.insert(0, False)
        else:
            link.append(False)

    def _add_cross(self, name, key, x):
        lst = getattr(self, name).get(key, ())
        m = bisect.bisect_left(lst, x)
        if m == len(lst) or lst[m] != x:
            self.own(name, key).insert(m, x)
            return True
        return False

    def _place(self, a, b, changed):
        """Put a vertex at (a, b) splitting whatever edges pass there (no new edges)."""
        k = self.n0 + len(self.new)
        self.version += 1
        self._insert_line(self.own("rows", b), self.own("hlink", b), self.own("row_ids", b), a, k)
        self._insert_line(self.own("cols", a), self.own("vlink", a), self.own("col_ids", a), b, k)
        self.verts.extra[(a, b)] = k
        self.new.append((a, b))
        if self._add_cross("row_cross", b, a):
            changed.append(("row", b, a))
        if self._add_cross("col_cross", a, b):
            changed.append(("col", a, b))

    def _link_v(self, a, r0, r1, changed):
        self.version += 1
        line, link = self.cols[a], self.own("vlink", a)
        m0, m1 = bisect.bisect_left(line, r0), bisect.bisect_left(line, r1)
        for m in range(m0, m1):
            link[m] = True
        for r in _between(self.keys_t, r0, r1):
            if self._add_cross("row_cross", r, a):
                changed.append(("row", r, a))

    def _link_h(self, b, c0, c1, changed):
        self.version += 1
        line, link = self.rows[b], self.own("hlink", b)
        m0, m1 = bisect.bisect_left(line, c0), bisect.bisect_left(line, c1)
        for m in range(m0, m1):
            link[m] = True
        for c in _between(self.keys_s, c0, c1):
            if self._add_cross("col_cross", c, b):
                changed.append(("col", c, b))

    def mesh(self, parent, kij):
        """The refined :class:`TMesh` sharing every unchanged line with ``parent``."""
        return TMesh._from_parts(parent, kij, {name: getattr(self, name) for name in self._owned})

    def add_vertex(self, a, b, along, changed):
        """Add a control point at (a, b); ``along`` ('s' or 't') is the ray direction that needs it, used
        when no edge passes there. Appends the changed crossings to ``changed``."""
        if (a, b) in self.verts:
            return
        if self.on_hedge(a, b) or self.on_vedge(a, b):
            self._place(a, b, changed)
        elif along == "t":  # join along column a between the crossings below and above
            cr = self.col_cross.get(a, [])
            m = bisect.bisect_left(cr, b)
            if m == 0 or m == len(cr):
                raise TopologyError(f"cannot join a control point at index ({a}, {b}) to the mesh")
            lo, hi = cr[m - 1], cr[m]
            for r in (lo, hi):
                if (a, r) not in self.verts:
                    self._place(a, r, changed)
            self._place(a, b, changed)
            self._link_v(a, lo, hi, changed)
        else:
            cr = self.row_cross.get(b, [])
            m = bisect.bisect_left(cr, a)
            if m == 0 or m == len(cr):
                raise TopologyError(f"cannot join a control point at index ({a}, {b}) to the mesh")
            lo, hi = cr[m - 1], cr[m]
            for c in (lo, hi):
                if (c, b) not in self.verts:
                    self._place(c, b, changed)
            self._place(a, b, changed)
            self._link_h(b, lo, hi, changed)

    def _has(self, line, link, x, side):
        m = bisect.bisect_left(line, x)
        if side < 0:
            return m > 0 and link[m - 1]
        return m < len(link) and link[m]

    def join_facing(self, a, b, changed):
        """Join vertex (a, b) to a T-junction facing it across one face (second rule of §15.7.1)."""
        for side in (1, -1):
            col, vl = self.cols[a], self.vlink[a]
            if not self._has(col, vl, b, side):
                cr = self.col_cross.get(a, [])
                m = bisect.bisect_left(cr, b) + (1 if side > 0 else -1)
                if 0 <= m < len(cr) and (a, cr[m]) in self.verts and not self._has(col, vl, cr[m], -side):
                    self._link_v(a, min(b, cr[m]), max(b, cr[m]), changed)
            row, hl = self.rows[b], self.hlink[b]
            if not self._has(row, hl, a, side):
                cr = self.row_cross.get(b, [])
                m = bisect.bisect_left(cr, a) + (1 if side > 0 else -1)
                if 0 <= m < len(cr) and (cr[m], b) in self.verts and not self._has(row, hl, cr[m], -side):
                    self._link_h(b, min(a, cr[m]), max(a, cr[m]), changed)

    def affected(self, change):
        """Anchors (vertices) whose Rule-1 vectors may change when a crossing is added."""
        kind, line, x = change
        cr = self.row_cross.get(line, []) if kind == "row" else self.col_cross.get(line, [])
        h = self.h[0] if kind == "row" else self.h[1]
        m = bisect.bisect_left(cr, x)
        out = []
        for y in cr[max(0, m - h):m + h + 1]:
            v = (y, line) if kind == "row" else (line, y)
            if v in self.verts:
                out.append(v)
        return out


def _index_of(values, x, what):
    """Index lines whose knot equals x (several when knot intervals are zero)."""
    lo, hi = np.searchsorted(values, x, "left"), np.searchsorted(values, x, "right")
    return list(range(int(lo), int(hi)))


def _with_lines(mesh, vectors, new_s, new_t):
    """The same mesh with extra (empty) index lines at the knot values given, and the Rule-1 vectors
    ``vectors`` (line keys) to go with it. A new line takes a free key between its neighbours, so no key
    changes (the line carries no vertex and no edge, so Rule 1 is unchanged); only when a gap has run out
    are all lines renumbered (O(mesh), rare)."""
    for axis, values in ((0, new_s), (1, new_t)):
        for x in sorted(set(values)):
            knots = mesh.knots_s if axis == 0 else mesh.knots_t
            pos = int(np.searchsorted(knots, x, "right"))
            if not mesh.has_gap(axis, pos):
                dense = mesh.to_dense((vectors[0].array(), vectors[1].array()))
                mesh = mesh.renumbered()
                vectors = tuple(Rows.of(x) for x in mesh.to_keys(dense))
            mesh = mesh.with_line(axis, pos, x)
    return mesh, vectors


def _value(keys, knots, key):
    """Knot value of the index line with the given key."""
    return knots[bisect.bisect_left(keys, key)]


def insert(ts, points, max_steps=100000, validate=False):
    """Refine ``ts`` so that it holds control points at the knot coordinates ``points`` ``[(s, t), ...]``
    (each on an existing edge), with the surface unchanged. Returns a new TSpline.

    The refined mesh shares every line the refinement did not touch with ``ts``'s, and Rule 1 is
    recomputed only for the anchors whose rays the new points cross, so the cost follows the change,
    not the mesh size (apart from index shifts when a new knot value opens a new index line).
    ``validate=True`` re-checks the whole refined mesh (the tests do; by construction it holds).
    """
    from cagd_wb.core.tspline.surface import TSpline
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    (s0, s1), (t0, t1) = ts.domain()
    for s, t in pts:
        if not (s0 <= s <= s1 and t0 <= t <= t1):
            raise DomainError(f"inserted point ({s:g}, {t:g}) lies outside the domain [{s0:g}, {s1:g}] x [{t0:g}, {t1:g}]")
    pts = pts.copy()
    for col, knots in ((0, ts.knots_s), (1, ts.knots_t)):  # snap values within rounding of a knot
        scale = max(1.0, float(np.abs(knots).max()))
        for r in range(pts.shape[0]):
            near = int(np.argmin(np.abs(knots - pts[r, col])))
            if abs(knots[near] - pts[r, col]) <= 1e-12 * scale:
                pts[r, col] = knots[near]
    new_s = [s for s in pts[:, 0] if not np.any(ts.knots_s == s)]
    new_t = [t for t in pts[:, 1] if not np.any(ts.knots_t == t)]
    mesh, (sv, tv) = ts.mesh, ts._kv_rows  # Rule 1 as line keys, in row blocks (.rows)
    if new_s or new_t:
        mesh, (sv, tv) = _with_lines(mesh, (sv, tv), new_s, new_t)
    keys_s, keys_t = mesh.keys_s, mesh.keys_t
    work = _Mesh(mesh)
    changed = []
    for s, t in pts:
        cand = [(keys_s[a], keys_t[b]) for a in _index_of(mesh.knots_s, s, "s")
                for b in _index_of(mesh.knots_t, t, "t")]
        hit = [c for c in cand if c in work.verts or work.on_hedge(*c) or work.on_vedge(*c)]
        if not hit:
            raise TopologyError(f"inserted point ({s:g}, {t:g}) is not on an edge of the T-mesh")
        a, b = hit[0]
        if (a, b) not in work.verts:
            work._place(a, b, changed)
    for v in list(work.new):
        work.join_facing(*v, changed)
    pieces = {}
    materialized = set()

    def materialize(v):
        k = work.verts.old(v)
        if k is not None and k not in materialized:
            materialized.add(k)
            key = (tuple(sv.row(k).tolist()), tuple(tv.row(k).tolist()))
            pieces.setdefault(v, {}).setdefault(key, {})[k] = 1.0
            queue.add(v)

    queue = set()

    settled = [-1]  # the mesh version at which a round of joins last found nothing to join

    def flush():
        # join facing T-junctions until none is left; the anchors whose rays a change crosses are queued
        # (queueing does not change the mesh, so all changes are taken before the next round of joins, and a
        # round on a mesh that has not changed since a round found nothing is skipped)
        seen = False
        while True:
            if work.version != settled[0]:
                before = work.version
                for v in work.new:
                    work.join_facing(*v, changed)
                if work.version == before:
                    settled[0] = before
            if not changed:
                break
            seen = True
            while changed:
                for v in work.affected(changed.pop()):
                    materialize(v)
                    queue.add(v)
        if seen:
            queue.update(work.new)

    flush()
    steps = 0
    while queue:
        steps += 1
        if steps > max_steps:
            raise ConvergenceError(f"T-spline refinement did not settle after {max_steps} steps")
        v = queue.pop()
        group = pieces.get(v)
        if not group:
            continue
        if v not in work.verts:
            work.add_vertex(v[0], v[1], "s", changed)
            work.join_facing(v[0], v[1], changed)
            queue.add(v)
            flush()
            continue
        rs, rt = work.s_vector(*v), work.t_vector(*v)
        for key in list(group):
            psv, ptv = key
            if key == (rs, rt):
                continue
            act = _resolve(mesh, psv, ptv, rs, rt)
            if act is None:
                continue
            kind, data = act
            if kind == "split":
                coef = group.pop(key)
                for (nsv, ntv), c in data:
                    if c == 0.0:
                        continue
                    if (_value(keys_s, mesh.knots_s, nsv[0]) == _value(keys_s, mesh.knots_s, nsv[-1])
                            or _value(keys_t, mesh.knots_t, ntv[0]) == _value(keys_t, mesh.knots_t, ntv[-1])):
                        continue  # empty support: the function is zero
                    anc = (nsv[len(nsv) // 2], ntv[len(ntv) // 2])
                    g = pieces.setdefault(anc, {}).setdefault((nsv, ntv), {})
                    for i, x in coef.items():
                        g[i] = g.get(i, 0.0) + c * x
                    queue.add(anc)
                    materialize(anc) if anc != v else None
            else:  # Violation 2: add the control point Rule 1 must see
                a, b, along = data
                work.add_vertex(a, b, along, changed)
                work.join_facing(a, b, changed)
                queue.add(v)
                flush()
                break
        flush()
    # --- geometry phase: (15.21)-(15.23): only the touched control points are recomputed ----------
    # (the per-point arrays are row blocks, .rows: the new T-spline copies only the blocks it changes)
    pts_old, w_old = ts._prow, ts._wrow
    n_old = ts.count
    new_ij = list(work.new)
    touched = sorted(set(materialized) | {n_old + k for k in range(len(new_ij))})
    old_kij = mesh.kij_rows

    def anchor(k):
        return tuple(int(x) for x in old_kij.row(k)) if k < n_old else new_ij[k - n_old]

    rows, src, coefs = [], [], []
    for r, k in enumerate(touched):
        v = anchor(k)
        group = pieces.get(v)
        if not group:
            raise TopologyError(f"refinement left the control point at index {_dense(mesh, v)} without a "
                                f"blending function (Violation 3)")
        if len(group) != 1:
            raise TopologyError(f"refinement left {len(group)} different blending functions at index "
                                f"{_dense(mesh, v)}")
        for i, c in next(iter(group.values())).items():
            rows.append(r)
            src.append(i)
            coefs.append(c)
    src, inv = np.unique(np.asarray(src, dtype=np.int64), return_inverse=True)  # each source once
    ws = w_old.take(src)
    hp = np.concatenate([pts_old.take(src) * ws[:, None], ws[:, None]], axis=1)[inv]
    H = np.zeros((len(touched), 4))
    np.add.at(H, np.asarray(rows, dtype=np.int64), np.asarray(coefs)[:, None] * hp)
    w_new = H[:, 3]
    if np.any(w_new <= 0) or not np.all(np.isfinite(H)):
        r = int(np.argwhere((w_new <= 0) | ~np.isfinite(H).all(axis=1))[0][0])
        raise TopologyError(f"refinement gave a control point weight {w_new[r]:g}")
    m = len(new_ij)
    points = pts_old.with_rows(touched, H[:, :3] / w_new[:, None], np.zeros((m, 3)))
    weights = w_old.with_rows(touched, w_new, np.zeros(m))
    kij = old_kij.with_rows([], np.zeros((0, 2), dtype=np.int64), np.array(new_ij, dtype=np.int64).reshape(-1, 2))
    new_mesh = work.mesh(mesh, kij)
    anchors = [anchor(k) for k in touched]  # Rule 1 changed only where the refinement looked
    ls, lt = sv.shape[1], tv.shape[1]
    nsv = sv.with_rows(touched, np.array([work.s_vector(a, b) for a, b in anchors], dtype=np.int64).reshape(-1, ls),
                       np.zeros((m, ls), dtype=np.int64))
    ntv = tv.with_rows(touched, np.array([work.t_vector(a, b) for a, b in anchors], dtype=np.int64).reshape(-1, lt),
                       np.zeros((m, lt), dtype=np.int64))
    if validate:
        new_mesh.validate()
    return TSpline._make(new_mesh, points, weights, (nsv, ntv), trusted=True)


def _dense(mesh, v):
    """Dense index of a key pair (for messages)."""
    return (bisect.bisect_left(mesh.keys_s, v[0]), bisect.bisect_left(mesh.keys_t, v[1]))


def _resolve(mesh, psv, ptv, rs, rt):
    """The first action that brings a function ``(psv, ptv)`` centred at an anchor closer to Rule 1
    ``(rs, rt)``: ``("split", [((sv, tv), c), ...])`` or ``("vertex", (a, b, along))``."""
    for vec, rule, keys, knots, axis in ((psv, rs, mesh.keys_s, mesh.knots_s, 0),
                                         (ptv, rt, mesh.keys_t, mesh.knots_t, 1)):
        missing = [x for x in rule if vec[0] < x < vec[-1] and x not in vec]
        if missing:
            k = missing[0]
            pos = max(i for i, x in enumerate(vec) if x < k)
            c, d = split(np.array([_value(keys, knots, x) for x in vec]), pos, _value(keys, knots, k))
            v1 = vec[:pos + 1] + (k,) + vec[pos + 1:-1]
            v2 = vec[1:pos + 1] + (k,) + vec[pos + 1:]
            if axis == 0:
                return "split", [((v1, ptv), c), ((v2, ptv), d)]
            return "split", [((psv, v1), c), ((psv, v2), d)]
    a, b = psv[len(psv) // 2], ptv[len(ptv) // 2]
    for x in psv:
        if x not in rs:
            return "vertex", (x, b, "s")
    for x in ptv:
        if x not in rt:
            return "vertex", (a, x, "t")
    return None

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
from cagd_wb.core.tspline.tmesh import TMesh, between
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

    s_vector = lambda self, a, b: TMesh.rule1_ray(self.row_cross.get(b, []), a, self.h[0], self.keys_s)  # noqa: E731
    t_vector = lambda self, a, b: TMesh.rule1_ray(self.col_cross.get(a, []), b, self.h[1], self.keys_t)  # noqa: E731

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

    def place(self, a, b, changed):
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

    def _link(self, lines, links, keys, cross, kind, key, lo, hi, changed):
        """Join the vertices of one line (``lines[key]``) between keys lo and hi by edges; the crossed
        perpendicular lines record the crossing."""
        self.version += 1
        line, link = lines[key], self.own(links, key)
        for m in range(bisect.bisect_left(line, lo), bisect.bisect_left(line, hi)):
            link[m] = True
        for x in between(keys, lo, hi):
            if self._add_cross(cross, x, key):
                changed.append((kind, x, key))

    def _link_v(self, a, r0, r1, changed):
        self._link(self.cols, "vlink", self.keys_t, "row_cross", "row", a, r0, r1, changed)

    def _link_h(self, b, c0, c1, changed):
        self._link(self.rows, "hlink", self.keys_s, "col_cross", "col", b, c0, c1, changed)

    def mesh(self, parent, kij):
        """The refined :class:`TMesh` sharing every unchanged line with ``parent``."""
        return TMesh.from_parts(parent, kij, {name: getattr(self, name) for name in self._owned})

    def add_vertex(self, a, b, along, changed):
        """Add a control point at (a, b); ``along`` ('s' or 't') is the ray direction that needs it, used
        when no edge passes there. Appends the changed crossings to ``changed``."""
        if (a, b) in self.verts:
            return
        if self.on_hedge(a, b) or self.on_vedge(a, b):
            self.place(a, b, changed)
        elif along == "t":  # join along column a between the crossings below and above
            lo, hi = self._around(self.col_cross.get(a, []), b, (a, b))
            self._join(a, b, [(a, lo), (a, hi)], lambda: self._link_v(a, lo, hi, changed), changed)
        else:  # join along row b between the crossings left and right
            lo, hi = self._around(self.row_cross.get(b, []), a, (a, b))
            self._join(a, b, [(lo, b), (hi, b)], lambda: self._link_h(b, lo, hi, changed), changed)

    @staticmethod
    def _around(cr, x, v):
        """The crossings of a line just before and after x."""
        m = bisect.bisect_left(cr, x)
        if m == 0 or m == len(cr):
            raise TopologyError(f"cannot join a control point at index {v} to the mesh")
        return cr[m - 1], cr[m]

    def _join(self, a, b, ends, link, changed):
        """Place the ends (where no vertex is), the vertex (a, b), then the edge ``link()`` between the ends."""
        for v in ends:
            if v not in self.verts:
                self.place(*v, changed)
        self.place(a, b, changed)
        link()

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


def _index_of(values, x):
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


def _snapped(ts, points):
    """``points`` as an ``(n, 2)`` array inside the domain, values within rounding of a knot set to it."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    (s0, s1), (t0, t1) = ts.domain()
    for s, t in pts:
        if not (s0 <= s <= s1 and t0 <= t <= t1):
            raise DomainError(f"inserted point ({s:g}, {t:g}) lies outside the domain "
                              f"[{s0:g}, {s1:g}] x [{t0:g}, {t1:g}]")
    pts = pts.copy()
    for col, knots in ((0, ts.knots_s), (1, ts.knots_t)):
        scale = max(1.0, float(np.abs(knots).max()))
        for r in range(pts.shape[0]):
            near = int(np.argmin(np.abs(knots - pts[r, col])))
            if abs(knots[near] - pts[r, col]) <= 1e-12 * scale:
                pts[r, col] = knots[near]
    return pts


class Refinement:
    """One local refinement of a T-spline (§15.7.5), its state explicit.

    Topology phase (:meth:`topology`): the requested points are placed on their edges; ``pieces[v]`` holds,
    per anchor ``v`` (line keys), the scaled blending functions centred there as ``{(s_vector, t_vector):
    {old vertex: coefficient}}``; ``queue`` the anchors whose functions may disagree with Rule 1 on the
    current mesh, ``changed`` the crossings added since their anchors were last queued. Each anchor taken
    from the queue has its functions split (Violation 1, (15.14)-(15.17)) or a control point added
    (Violation 2) until every function agrees with Rule 1.

    Geometry phase (:meth:`geometry`): every final function is a scaled sum of old ones (15.21); the new
    homogeneous control points are ``P~_j = sum_i c_i^j P_i`` (15.23), only for the touched points.
    """

    def __init__(self, ts, points, max_steps=100000):
        self.ts, self.max_steps = ts, max_steps
        self.points = _snapped(ts, points)
        new_s = [s for s in self.points[:, 0] if not np.any(ts.knots_s == s)]
        new_t = [t for t in self.points[:, 1] if not np.any(ts.knots_t == t)]
        mesh, vectors = ts.mesh, ts.key_vector_rows  # Rule 1 as line keys, in row blocks (.rows)
        if new_s or new_t:
            mesh, vectors = _with_lines(mesh, vectors, new_s, new_t)
        self.mesh, (self.sv, self.tv) = mesh, vectors
        self.work = _Mesh(mesh)
        self.changed = []  # crossings added to the mesh, their anchors not yet queued
        self.pieces = {}  # anchor -> {(s_vector, t_vector): {old vertex: coefficient}}
        self.materialized = set()  # old vertices whose function has been put into ``pieces``
        self.queue = set()
        self.settled = -1  # the mesh version at which a round of joins last found nothing to join

    # --- topology phase ------------------------------------------------------------------------
    def place_requested(self):
        """Put a vertex at every requested point (each on an edge), then join facing T-junctions."""
        work, mesh = self.work, self.mesh
        keys_s, keys_t = mesh.keys_s, mesh.keys_t
        for s, t in self.points:
            cand = [(keys_s[a], keys_t[b]) for a in _index_of(mesh.knots_s, s)
                    for b in _index_of(mesh.knots_t, t)]
            hit = [c for c in cand if c in work.verts or work.on_hedge(*c) or work.on_vedge(*c)]
            if not hit:
                raise TopologyError(f"inserted point ({s:g}, {t:g}) is not on an edge of the T-mesh")
            a, b = hit[0]
            if (a, b) not in work.verts:
                work.place(a, b, self.changed)
        for v in list(work.new):
            work.join_facing(*v, self.changed)

    def materialize(self, v):
        """Put the old function of the vertex at anchor v (if any, once) into ``pieces`` and queue v."""
        k = self.work.verts.old(v)
        if k is not None and k not in self.materialized:
            self.materialized.add(k)
            key = (tuple(self.sv.row(k).tolist()), tuple(self.tv.row(k).tolist()))
            self.pieces.setdefault(v, {}).setdefault(key, {})[k] = 1.0
            self.queue.add(v)

    def flush(self):
        """Join facing T-junctions until none is left and queue the anchors whose rays a change crosses
        (queueing does not change the mesh, so all changes are taken before the next round of joins, and a
        round on a mesh that has not changed since a round found nothing is skipped)."""
        work, changed = self.work, self.changed
        seen = False
        while True:
            if work.version != self.settled:
                before = work.version
                for v in work.new:
                    work.join_facing(*v, changed)
                if work.version == before:
                    self.settled = before
            if not changed:
                break
            seen = True
            while changed:
                for v in work.affected(changed.pop()):
                    self.materialize(v)
                    self.queue.add(v)
        if seen:
            self.queue.update(work.new)

    def add_vertex(self, v, a, b, along):
        """Violation 2 (or a function centred where no vertex is yet): add the control point at (a, b)."""
        self.work.add_vertex(a, b, along, self.changed)
        self.work.join_facing(a, b, self.changed)
        self.queue.add(v)
        self.flush()

    def _empty(self, nsv, ntv):
        """Whether a function's support is empty (first and last knot equal in s or in t)."""
        m = self.mesh
        return (_value(m.keys_s, m.knots_s, nsv[0]) == _value(m.keys_s, m.knots_s, nsv[-1])
                or _value(m.keys_t, m.knots_t, ntv[0]) == _value(m.keys_t, m.knots_t, ntv[-1]))

    def split(self, v, coef, data):
        """Violation 1: the function with coefficients ``coef`` becomes the scaled pieces ``data``."""
        for (nsv, ntv), c in data:
            if c == 0.0 or self._empty(nsv, ntv):
                continue  # a zero coefficient, or an empty support: the function is zero
            anc = (nsv[len(nsv) // 2], ntv[len(ntv) // 2])
            g = self.pieces.setdefault(anc, {}).setdefault((nsv, ntv), {})
            for i, x in coef.items():
                g[i] = g.get(i, 0.0) + c * x
            self.queue.add(anc)
            if anc != v:
                self.materialize(anc)

    def step(self, v):
        """Bring the functions centred at anchor v one action closer to Rule 1 on the current mesh."""
        group = self.pieces.get(v)
        if not group:
            return
        if v not in self.work.verts:
            self.add_vertex(v, v[0], v[1], "s")
            return
        rule = (self.work.s_vector(*v), self.work.t_vector(*v))
        for key in list(group):
            if key == rule:
                continue
            act = _resolve(self.mesh, key[0], key[1], *rule)
            if act is None:
                continue
            kind, data = act
            if kind == "split":
                self.split(v, group.pop(key), data)
            else:
                self.add_vertex(v, *data)
                break
        self.flush()

    def topology(self):
        """The topology phase: place the points, then resolve violations until the queue is empty."""
        self.place_requested()
        self.flush()
        steps = 0
        while self.queue:
            steps += 1
            if steps > self.max_steps:
                raise ConvergenceError(f"T-spline refinement did not settle after {self.max_steps} steps")
            self.step(self.queue.pop())

    # --- geometry phase: (15.21)-(15.23), only the touched control points --------------------------
    def _anchor(self, k):
        n_old = self.ts.count
        return tuple(int(x) for x in self.mesh.kij_rows.row(k)) if k < n_old else self.work.new[k - n_old]

    def _coefficients(self, touched):
        """COO rows of (15.21): ``(row, old vertex, coefficient)`` for every touched control point."""
        rows, src, coefs = [], [], []
        for r, k in enumerate(touched):
            v = self._anchor(k)
            group = self.pieces.get(v)
            if not group:
                raise TopologyError(f"refinement left the control point at index {_dense(self.mesh, v)} without "
                                    f"a blending function (Violation 3)")
            if len(group) != 1:
                raise TopologyError(f"refinement left {len(group)} different blending functions at index "
                                    f"{_dense(self.mesh, v)}")
            for i, c in next(iter(group.values())).items():
                rows.append(r)
                src.append(i)
                coefs.append(c)
        return rows, src, coefs

    def _homogeneous(self, touched):
        """New homogeneous control points ``(len(touched), 4)`` by (15.23); weights must stay positive."""
        rows, src, coefs = self._coefficients(touched)
        src, inv = np.unique(np.asarray(src, dtype=np.int64), return_inverse=True)  # each source once
        ws = self.ts.weight_rows.take(src)
        hp = np.concatenate([self.ts.point_rows.take(src) * ws[:, None], ws[:, None]], axis=1)[inv]
        H = np.zeros((len(touched), 4))
        np.add.at(H, np.asarray(rows, dtype=np.int64), np.asarray(coefs)[:, None] * hp)
        w_new = H[:, 3]
        if np.any(w_new <= 0) or not np.all(np.isfinite(H)):
            r = int(np.argwhere((w_new <= 0) | ~np.isfinite(H).all(axis=1))[0][0])
            raise TopologyError(f"refinement gave a control point weight {w_new[r]:g}")
        return H

    def _vectors(self, touched, m):
        """Rule-1 vectors (line keys) with the touched rows recomputed on the refined mesh."""
        anchors = [self._anchor(k) for k in touched]  # Rule 1 changed only where the refinement looked
        out = []
        for rows, vector in ((self.sv, self.work.s_vector), (self.tv, self.work.t_vector)):
            width = rows.shape[1]
            fresh = np.array([vector(a, b) for a, b in anchors], dtype=np.int64).reshape(-1, width)
            out.append(rows.with_rows(touched, fresh, np.zeros((m, width), dtype=np.int64)))
        return tuple(out)

    def geometry(self, validate=False):
        """The refined T-spline (the per-point arrays are row blocks, :mod:`.rows`: it copies only the blocks
        it changes)."""
        ts, work = self.ts, self.work
        new_ij = list(work.new)
        m = len(new_ij)
        touched = sorted(set(self.materialized) | {ts.count + k for k in range(m)})
        H = self._homogeneous(touched)
        w_new = H[:, 3]
        points = ts.point_rows.with_rows(touched, H[:, :3] / w_new[:, None], np.zeros((m, 3)))
        weights = ts.weight_rows.with_rows(touched, w_new, np.zeros(m))
        kij = self.mesh.kij_rows.with_rows([], np.zeros((0, 2), dtype=np.int64),
                                           np.array(new_ij, dtype=np.int64).reshape(-1, 2))
        new_mesh = work.mesh(self.mesh, kij)
        vectors = self._vectors(touched, m)
        if validate:
            new_mesh.validate()
        refined = type(ts).from_mesh(new_mesh, points, weights, vectors, trusted=True)
        refined.inherit(ts)  # reuse the parent's extraction where nothing changed (computed on first use)
        return refined


def insert(ts, points, max_steps=100000, validate=False):
    """Refine ``ts`` so that it holds control points at the knot coordinates ``points`` ``[(s, t), ...]``
    (each on an existing edge), with the surface unchanged. Returns a new TSpline (:class:`Refinement`).

    The refined mesh shares every line the refinement did not touch with ``ts``'s, and Rule 1 is
    recomputed only for the anchors whose rays the new points cross, so the cost follows the change,
    not the mesh size (apart from index shifts when a new knot value opens a new index line).
    ``validate=True`` re-checks the whole refined mesh (the tests do; by construction it holds).
    """
    refinement = Refinement(ts, points, max_steps)
    refinement.topology()
    return refinement.geometry(validate)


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

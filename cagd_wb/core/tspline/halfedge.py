"""A T-mesh given as half-edge links (the TS0200 records of :mod:`.tsm`): checks, parameter layout, grips and
Rule 1 (seed §15.7.1) on a domain that is any union of rectangles.

- **Links**: link i runs from ``vertex[i]`` to ``vertex[next[i]]``; ``prev``/``next``/``opposite`` must agree,
  every face loop has exactly four corners (links of flag 0).
- **Layout**: directions are quarter turns counter-clockwise from +s (0 E, 1 N, 2 W, 3 S); a face loop turns
  left at each corner, the opposite link runs the other way; vertex coordinates are sums of knot intervals
  along the links (the knot intervals of opposite sides of every face then agree, §15.7.1's first rule).
- **Grips**: a vertex holds its prime grip and, with Bézier end conditions, a block of further grips
  (``cg``: ``dims[k]`` extra knot lines at zero distance in local direction k), each at an *extended
  coordinate* ``((s, i), (t, j))``: knot value and the position among the zero-interval lines at that value.
- **Rule 1**: from each grip cast the four rays of §15.7.1 through the extended mesh; a ray stops at the
  domain boundary and the knot vector is padded there with the boundary value (clamped ends).
"""
import numpy as np

from cagd_wb.errors import TopologyError

DIRS = np.array([(1, 0), (0, 1), (-1, 0), (0, -1)])  # E, N, W, S


class HalfEdgeMesh:
    """Topology and parameter layout of a :class:`~.tsm.TsmFile` (see the module docstring)."""

    def __init__(self, tsm):
        self.tsm = tsm
        self.degree = tsm.degree
        self.h = (self.degree + 1) // 2
        self._check_links()
        self.loops = self._face_loops()
        self.stars = self._star_vertices()
        self.direction = self._directions()
        self.st = self._layout()
        self.face_boxes, self.face_ids = self._boxes()

    # --- links ---------------------------------------------------------------------------------
    def _err(self, table, k, what):
        return self.tsm.error(self.tsm.at(table, k), what)

    def _check_links(self):
        t = self.tsm
        L = t.links
        n = len(L)

        def ref(k, table, idx, size, what):
            if not 0 <= idx < size or {"l": t.links, "f": t.faces, "e": t.edges, "v": t.vertices}[table][idx] is None:
                raise self._err("l", k, f"{what} {idx} is not a {table!r} record (0..{size - 1}, deleted slots "
                                        f"excluded)")
        for k, rec in enumerate(L):
            if rec is None:
                continue
            prev, nxt, opp, v, f, e, flag = rec
            ref(k, "l", prev, n, "previous link")
            ref(k, "l", nxt, n, "next link")
            ref(k, "l", opp, n, "opposite link")
            ref(k, "v", v, len(t.vertices), "vertex")
            ref(k, "e", e, len(t.edges), "edge")
            if f != -1:
                ref(k, "f", f, len(t.faces), "face")
            if L[nxt][0] != k:
                raise self._err("l", k, f"next link {nxt} names {L[nxt][0]} as its previous, not {k}")
            if L[prev][1] != k:
                raise self._err("l", k, f"previous link {prev} names {L[prev][1]} as its next, not {k}")
            if opp == k or L[opp][2] != k:
                raise self._err("l", k, f"opposite link {opp} names {L[opp][2]} as its opposite, not {k}")
            if L[opp][3] != L[nxt][3]:
                raise self._err("l", k, f"opposite link {opp} starts at vertex {L[opp][3]}, but this link ends at "
                                        f"vertex {L[nxt][3]}")
            if L[opp][5] != e:
                raise self._err("l", k, f"opposite link {opp} is on edge {L[opp][5]}, this one on edge {e}")
            if L[nxt][4] != f:
                raise self._err("l", k, f"next link {nxt} is in face {L[nxt][4]}, this one in face {f}")
        for table, col in (("f", 4), ("e", 5), ("v", 3)):
            recs = {"f": t.faces, "e": t.edges, "v": t.vertices}[table]
            for k, rec in enumerate(recs):
                if rec is None:
                    continue
                link = rec[0]
                if not 0 <= link < n or L[link] is None:
                    raise self._err(table, k, f"link {link} is not an 'l' record")
                if L[link][col] != k:
                    raise self._err(table, k, f"link {link} belongs to {table!r} {L[link][col]}, not {k}")
        if not any(e is not None and x > 0 for e, x in zip(t.edges, [r[1] if r else 0 for r in t.edges])):
            raise TopologyError(f"{t.name}: every knot interval is 0")

    def _face_loops(self):
        t = self.tsm
        loops = {}
        for fi, rec in enumerate(t.faces):
            if rec is None:
                continue
            start, k, loop = rec[0], rec[0], []
            while True:
                loop.append(k)
                k = t.links[k][1]
                if k == start:
                    break
                if len(loop) > len(t.links):
                    raise self._err("f", fi, "its link loop never closes")
            corners = sum(1 for k in loop if t.links[k][6] == 0)
            if corners != 4:
                raise self._err("f", fi, f"face {fi} is not a quad: its loop of {len(loop)} links has {corners} "
                                         f"corners (links of flag 0), a T-mesh face needs 4")
            loops[fi] = loop
        return loops

    def _star_vertices(self):
        """``{vertex: valence}`` of star points: interior vertices whose face angles (90 deg a corner,
        180 deg a side) do not sum to 360 deg, or boundary vertices above 360 deg."""
        t = self.tsm
        angle = {}
        boundary = set()
        for fi, loop in self.loops.items():
            for k in loop:
                v = t.links[k][3]
                angle[v] = angle.get(v, 0) + (1 if t.links[k][6] == 0 else 2)
        for k, rec in enumerate(t.links):
            if rec is not None and rec[4] == -1:
                boundary.add(rec[3])
        stars = {}
        for v, a in angle.items():
            if (v not in boundary and a != 4) or a > 4:
                stars[v] = self.valence(v)
        return stars

    def valence(self, v):
        """Number of edges at vertex v."""
        t = self.tsm
        return sum(1 for rec in t.links if rec is not None and rec[3] == v)

    # --- layout --------------------------------------------------------------------------------
    def _directions(self):
        """Direction (0..3) of every link, by walking face loops (left turn at each corner) and crossing to
        the opposite link (reverse direction). Faces around a star point take no part."""
        t = self.tsm
        L = t.links
        d = [None] * len(L)
        skip = {fi for fi, loop in self.loops.items() if any(L[k][3] in self.stars for k in loop)}
        self.star_faces = sorted(skip)
        todo = []
        for fi in sorted(self.loops):
            if fi in skip:
                continue
            k0 = self.loops[fi][0]
            if d[k0] is None:
                if any(x is not None for x in d):
                    raise TopologyError(f"{t.name}: the faces form more than one connected piece (face {fi} is not "
                                        f"reached from face {min(self.loops)}); read each piece as its own file"
                                        + self._star_note())
                d[k0] = 0
                todo.append(fi)
            while todo:
                f = todo.pop()
                loop = self.loops[f]
                start = next(i for i, k in enumerate(loop) if d[k] is not None)
                cur = d[loop[start]]
                for step in range(1, len(loop) + 1):
                    k = loop[(start + step) % len(loop)]
                    if L[k][6] == 0:
                        cur = (cur + 1) % 4
                    if step == len(loop):
                        if cur != d[k]:
                            raise self._err("f", f, "its loop does not close after four left turns")
                        break
                    self._set(d, k, cur)
                for k in loop:
                    o = L[k][2]
                    want = (d[k] + 2) % 4
                    if d[o] is None:
                        d[o] = want
                        fo = L[o][4]
                        if fo != -1 and fo not in skip:
                            todo.append(fo)
                    elif d[o] != want:
                        raise self._err("l", o, f"runs in direction {'ENWS'[d[o]]} but its opposite link {k} runs "
                                                f"{'ENWS'[d[k]]}: the faces do not lie flat in one parameter plane"
                                                + self._star_note())
        return d

    def _star_note(self):
        if not self.stars:
            return ""
        return (" (around star point(s) " + ", ".join(f"vertex {v} of valence {n}" for v, n in
                                                    sorted(self.stars.items())) + ", whose faces are left out)")

    def _set(self, d, k, cur):
        if d[k] is not None and d[k] != cur:
            raise self._err("l", k, f"is reached running {'ENWS'[d[k]]} and {'ENWS'[cur]}")
        d[k] = cur

    def _layout(self):
        """Knot coordinates ``{vertex: (s, t)}`` from the knot intervals, first vertex at the origin, then
        shifted so that the domain starts at (0, 0)."""
        t = self.tsm
        L, d = t.links, self.direction
        out = {}
        adj = {}
        for k, rec in enumerate(L):
            if rec is None or d[k] is None:
                continue
            adj.setdefault(rec[3], []).append(k)
        if not adj:
            raise TopologyError(f"{t.name}: no face can be laid out")
        v0 = min(adj)
        out[v0] = np.zeros(2)
        todo = [v0]
        scale = sum(e[1] for e in t.edges if e is not None) or 1.0
        while todo:
            v = todo.pop()
            for k in adj[v]:
                w = L[L[k][1]][3]
                p = out[v] + DIRS[d[k]] * t.edges[L[k][5]][1]
                if w not in out:
                    out[w] = p
                    todo.append(w)
                elif np.abs(out[w] - p).max() > 1e-9 * scale:
                    raise self._err("e", L[k][5], f"knot intervals around vertex {w} do not add up: the sums on "
                                                  f"opposite sides of a face differ (the first rule of §15.7.1)")
        lo = np.min(np.array(list(out.values())), axis=0)
        out = {v: p - lo for v, p in out.items()}
        # sums of knot intervals along different paths differ by rounding (1e-16): one value per knot line
        arr = np.array(list(out.values()))
        for axis in (0, 1):
            arr[:, axis] = snap(arr[:, axis], 1e-9 * scale)
        return {v: arr[k] for k, v in enumerate(out)}

    def _boxes(self):
        t = self.tsm
        boxes, ids = [], []
        for fi, loop in sorted(self.loops.items()):
            if fi in self.star_faces:
                continue
            pts = np.array([self.st[t.links[k][3]] for k in loop])
            s0, t0 = pts.min(axis=0)
            s1, t1 = pts.max(axis=0)
            if not (s1 > s0 and t1 > t0):
                raise self._err("f", fi, f"face {fi} has zero area in the parameter plane")
            boxes.append((s0, s1, t0, t1))
            ids.append(fi)
        return np.array(boxes, dtype=float), ids

    def t_junctions(self):
        """Prime grip numbers of the T-junctions: inner vertices that lie on a straight side of a face."""
        t = self.tsm
        boundary = {rec[3] for rec in t.links if rec is not None and rec[4] == -1}
        verts = {t.links[k][3] for fi, loop in self.loops.items() if fi not in self.star_faces
                 for k in loop if t.links[k][6] == 1} - boundary
        return np.array(sorted(g for g, (v, prime) in enumerate(t.grip_map) if prime and v in verts),
                        dtype=np.int64)

    # --- grips ---------------------------------------------------------------------------------
    def grips(self):
        """Extended coordinates of every grip: ``(n, 4)`` int-valued offsets and values: rows
        ``(s, i, t, j)`` with s, t knot values and i, j the offsets among zero-interval lines; ``None``
        rows for grips on star-point vertices or deleted slots. Also the vertex of every grip."""
        t = self.tsm
        n = len(t.points)
        out = [None] * n
        owner = [None] * n
        for g, (v, prime) in enumerate(t.grip_map):
            if not 0 <= v < len(t.vertices) or t.vertices[v] is None:
                raise self._err("grip", g, f"grip {g} belongs to vertex {v}, which is not a 'v' record")
            owner[g] = v
            if prime:
                if v in self.st:
                    out[g] = (v, 0, 0)
        for v, (val, dims, gl, rec) in t.compound.items():
            if v in self.stars or v not in self.st:
                continue
            if val != 4:
                raise t.error(rec, f"vertex {v} has valence {val} but is not a star point")
            link, local = t.vertices[v]
            rot = (self.direction[link] - local) % 4
            k = 0
            for w in range(4):
                da, db = DIRS[(1 + w + rot) % 4], DIRS[(2 + w + rot) % 4]
                for a in range(1, dims[w] + 1):
                    for b in range(dims[(w + 1) % 4] + 1):
                        g = gl[k]
                        k += 1
                        if g == -1:
                            continue
                        if not 0 <= g < n:
                            raise t.error(rec, f"grip {g} does not exist (0..{n - 1})")
                        if owner[g] != v:
                            raise t.error(rec, f"grip {g} is mapped to vertex {owner[g]} by the grip map, not {v}")
                        off = a * da + b * db
                        out[g] = (v, int(off[0]), int(off[1]))
        for g in range(n):
            if t.points[g] is None:
                out[g] = None
            elif out[g] is None and owner[g] not in self.stars and owner[g] in self.st:
                raise self._err("grip", g, f"grip {g} of vertex {owner[g]} is neither its prime grip ('gvp') nor "
                                           f"in its compound grip ('cg'): the grip map does not cover the grips")
        return out


def snap(x, tol):
    """Values within ``tol`` of their sorted neighbour replaced by the first of their run (one knot line)."""
    order = np.argsort(x, kind="stable")
    xs = x[order]
    out = xs.copy()
    for k in range(1, xs.size):
        if xs[k] - out[k - 1] <= tol:
            out[k] = out[k - 1]
    res = np.empty_like(x)
    res[order] = out
    return res


def facing_t_junctions(mesh):
    """``[(face, v, w)]``: T-junctions v, w on opposite sides of one face at the same knot line, not joined
    by an edge. Sederberg's second rule (§15.7.1) asks for that edge; Rhino files may omit it, and then the
    blending functions need not sum to 1 (the surface stays (15.7), rational)."""
    t = mesh.tsm
    out = []
    for fi, loop in mesh.loops.items():
        if fi in mesh.star_faces:
            continue
        sides = [(t.links[k][3], mesh.direction[k]) for k in loop if t.links[k][6] == 1]
        for a, (v, dv) in enumerate(sides):
            for w, dw in sides[a + 1:]:
                if (dv - dw) % 4 == 2:
                    axis = 0 if dv in (0, 2) else 1  # a side running in s holds T-junctions at fixed s
                    if abs(mesh.st[v][axis] - mesh.st[w][axis]) <= 1e-12 * (1 + abs(mesh.st[v][axis])):
                        out.append((fi, v, w))
    return out

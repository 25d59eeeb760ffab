"""A T-mesh given as half-edge links (the TS0200 records of :mod:`.tsm`): checks, parameter layout, grips and
Rule 1 (seed §15.7.1) on a domain that is any union of rectangles.

- **Links**: link i runs from ``vertex[i]`` to ``vertex[next[i]]``; ``prev``/``next``/``opposite`` must agree,
  every face loop has exactly four corners (links of flag 0).
- **Layout**: directions are quarter turns counter-clockwise from +s (0 E, 1 N, 2 W, 3 S); a face loop turns
  left at each corner, the opposite link runs the other way; vertex coordinates are sums of knot intervals
  along the links (the knot intervals of opposite sides of every face then agree, §15.7.1's first rule).
  Faces are laid out breadth first; faces around star points are left out, and so is (with star points) a
  face that cannot lie flat beside the others (the turn or shift a star point leaves around it) or would
  overlap one: ``left_out`` says why, naming the star vertices and valences.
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
        """Direction (0..3) of every link: a face loop turns left at each corner and an opposite link runs the
        other way. Faces are accepted one by one (breadth first) when every accepted neighbour implies the same
        orientation. Faces around a star point take no part; with star points, a face that cannot lie flat
        beside the accepted ones (the turn the star point leaves around it) is left out too, with the reason in
        ``left_out``; without star points that is an error naming the link."""
        t = self.tsm
        L = t.links
        d = [None] * len(L)
        skip = {fi for fi, loop in self.loops.items() if any(L[k][3] in self.stars for k in loop)}
        self.star_faces = sorted(skip)
        self.left_out = {f: self._around_star(f) for f in skip}
        accepted = set()
        pos, rects = {}, {}  # vertex -> (s, t); face -> [s0, s1, t0, t1]
        self._scale = sum(e[1] for e in t.edges if e is not None) or 1.0
        order = sorted(f for f in self.loops if f not in skip)
        queue = []
        for seed in order:
            if seed in accepted or seed in self.left_out:
                continue
            if accepted:
                if not self.stars:
                    raise TopologyError(f"{t.name}: the faces form more than one connected piece (face {seed} is "
                                        f"not reached from face {min(accepted)}); read each piece as its own file")
                self.left_out[seed] = "not connected to the faces laid out (beyond a star point)"
                continue
            queue.append(seed)
            while queue:
                f = queue.pop(0)
                if f in accepted or f in self.left_out:
                    continue
                x = self._orientation(f, d, accepted)
                if x is None:
                    continue
                loop = self.loops[f]
                turn, dirs = 0, []
                for i, k in enumerate(loop):
                    if i and L[k][6] == 0:
                        turn += 1
                    dirs.append((x + turn) % 4)
                if not self._place(f, dirs, pos, rects):
                    continue
                for k, dk in zip(loop, dirs):
                    d[k] = dk
                accepted.add(f)
                for k in loop:
                    fo = L[L[k][2]][4]
                    if fo != -1 and fo not in accepted and fo not in self.left_out:
                        queue.append(fo)
        for k, rec in enumerate(L):  # boundary links, and links of faces left out, next to accepted faces
            if rec is not None and d[k] is None and d[rec[2]] is not None:
                d[k] = (d[rec[2]] + 2) % 4
        self.accepted = accepted
        self._positions = pos
        return d

    def _place(self, f, dirs, pos, rects):
        """Lay face f out from a vertex already placed (or the origin): True when its vertices agree with
        the placed ones and its rectangle overlaps no accepted face; else f is left out (with star points)
        or an error names the record."""
        t = self.tsm
        L = t.links
        loop = self.loops[f]
        tol = 1e-9 * self._scale
        start = next((i for i, k in enumerate(loop) if L[k][3] in pos), None)
        here = {}
        p = np.zeros(2) if start is None else pos[L[loop[start]][3]]
        i0 = 0 if start is None else start
        for step in range(len(loop)):
            i = (i0 + step) % len(loop)
            k = loop[i]
            v = L[k][3]
            if v in pos and np.abs(pos[v] - p).max() > tol or v in here and np.abs(here[v] - p).max() > tol:
                return self._refuse(f, self._err("e", L[loop[i - 1]][5],
                                                 f"knot intervals around vertex {v} do not add up: the sums on "
                                                 f"opposite sides of a face differ (the first rule of §15.7.1)"),
                                    f"its knot intervals around vertex {v} disagree with the faces laid out")
            here[v] = p
            p = p + DIRS[dirs[i]] * t.edges[L[k][5]][1]
        if np.abs(p - here[L[loop[i0]][3]]).max() > tol:
            return self._refuse(f, self._err("f", f, f"the knot intervals of face {f} do not close its loop: the "
                                                      f"sums on opposite sides differ (the first rule of §15.7.1)"),
                                "its loop does not close")
        box = np.array(list(here.values()))
        r = np.array([box[:, 0].min(), box[:, 0].max(), box[:, 1].min(), box[:, 1].max()])
        if rects:
            ids = list(rects)
            R = np.array([rects[g] for g in ids])
            over = ((np.minimum(R[:, 1], r[1]) - np.maximum(R[:, 0], r[0]) > tol)
                    & (np.minimum(R[:, 3], r[3]) - np.maximum(R[:, 2], r[2]) > tol))
            if over.any():
                g = ids[int(np.argmax(over))]
                return self._refuse(f, self._err("f", f, f"face {f} overlaps face {g} in the parameter plane"),
                                    f"it would overlap face {g} in the parameter plane")
        pos.update(here)
        rects[f] = r
        return True

    def _refuse(self, f, error, why):
        if not self.stars:
            raise error
        self.left_out[f] = why + self._star_note()
        return False

    def _orientation(self, f, d, accepted):
        """Direction of face f's first link implied by its accepted neighbours (0 for the first face); None
        when they disagree and f is left out."""
        L = self.tsm.links
        loop = self.loops[f]
        implied = {}
        turn = 0
        for i, k in enumerate(loop):
            if i and L[k][6] == 0:
                turn += 1
            o = L[k][2]
            if L[o][4] in accepted:
                implied.setdefault((d[o] + 2 - turn) % 4, (k, o))
        if not implied:
            return 0
        if len(implied) == 1:
            return next(iter(implied))
        (x, (k, o)), (y, (k2, o2)) = list(implied.items())[:2]
        if not self.stars:
            raise self._err("l", k2, f"and link {k} of face {f} imply different directions for the face (its "
                                     f"neighbours across links {o} and {o2} disagree): the faces do not lie flat in "
                                     f"one parameter plane")
        self.left_out[f] = "cannot lie flat beside its neighbours" + self._star_note()
        return None

    def _around_star(self, f):
        t = self.tsm
        vs = sorted({t.links[k][3] for k in self.loops[f]} & set(self.stars))
        return "touches star point " + ", ".join(f"vertex {v} (valence {self.stars[v]})" for v in vs)

    def _star_note(self):
        if not self.stars:
            return ""
        return (" (around star point(s) " + ", ".join(f"vertex {v} of valence {n}" for v, n in
                                                    sorted(self.stars.items())) + ")")

    def _layout(self):
        """Knot coordinates ``{vertex: (s, t)}`` of the laid-out faces' vertices (sums of knot intervals from
        the first face's first vertex), shifted so that the domain starts at (0, 0), each knot line snapped to
        one value (interval sums along different paths differ by rounding, 1e-16)."""
        out = self._positions
        if not out:
            raise TopologyError(f"{self.tsm.name}: no face can be laid out" + self._star_note())
        keys = list(out)
        arr = np.array([out[v] for v in keys], dtype=float)
        arr -= arr.min(axis=0)
        for axis in (0, 1):
            arr[:, axis] = snap(arr[:, axis], 1e-9 * self._scale)
        return {v: arr[k] for k, v in enumerate(keys)}

    def _boxes(self):
        t = self.tsm
        boxes, ids = [], []
        for fi, loop in sorted(self.loops.items()):
            if fi in self.left_out:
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
        verts = {t.links[k][3] for fi, loop in self.loops.items() if fi not in self.left_out
                 for k in loop if t.links[k][6] == 1} - boundary
        return np.array(sorted(g for g, (v, prime) in enumerate(t.grip_map) if prime and v in verts),
                        dtype=np.int64)

    def _rotation(self, v):
        """Quarter turns from vertex v's own frame (its ``v`` record: a link and its local direction) to the
        parameter plane. When that link is in a face left out, turn around v (``opposite(prev(l))`` is the
        next link counter-clockwise, 1 quarter turn at a face corner, 2 on a straight side) to a laid-out one."""
        t = self.tsm
        L = t.links
        link, local = t.vertices[v]
        k = link
        for _ in range(16):
            if self.direction[k] is not None:
                return (self.direction[k] - local) % 4
            if L[k][4] == -1:
                return None
            local += 1 if L[k][6] == 0 else 2
            k = L[L[k][0]][2]
            if k == link:
                return None
        return None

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
            rot = self._rotation(v)
            if rot is None:
                continue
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
        if fi in mesh.left_out:
            continue
        sides = [(t.links[k][3], mesh.direction[k]) for k in loop if t.links[k][6] == 1]
        for a, (v, dv) in enumerate(sides):
            for w, dw in sides[a + 1:]:
                if (dv - dw) % 4 == 2:
                    axis = 0 if dv in (0, 2) else 1  # a side running in s holds T-junctions at fixed s
                    if abs(mesh.st[v][axis] - mesh.st[w][axis]) <= 1e-12 * (1 + abs(mesh.st[v][axis])):
                        out.append((fi, v, w))
    return out

"""Rule 1 (seed §15.7.1) in the extended T-mesh of a TS0200 model (:mod:`.halfedge`): knot vectors by rays,
the second rule's implied edges, and the T-junction extensions that decide analysis suitability.

The extended mesh holds every grip at its extended coordinate ``((s, i), (t, j))`` (knot value and offset
among the zero-interval lines there, ``docs/formats.md``); its edges are the links (along every
zero-interval line present at both ends) and the edges inside every grip block.
"""
import bisect

import numpy as np

from cagd_wb.core.tspline.halfedge import facing_t_junctions


class Rule1:
    """Rule 1 rays through the extended mesh (grips at ``((s, i), (t, j))``, see :mod:`.halfedge`)."""

    def __init__(self, mesh, grips):
        self.mesh = mesh
        self.h = mesh.h
        self.boxes = mesh.face_boxes
        b = self.boxes
        ext = float(max(b[:, 1].max() - b[:, 0].min(), b[:, 3].max() - b[:, 2].min()))
        iv = [e[1] for e in mesh.tsm.edges if e is not None and e[1] > 0]
        self.eps = min(min(iv) * 1e-3, ext * 1e-9) if iv else ext * 1e-9
        self.tol = ext * 1e-12
        self.clamped = mesh.tsm.bezier_ends
        self.unit = float(np.median(iv)) if iv else 1.0
        self.coords = {}  # grip -> (S, T)
        self.block = {}  # vertex -> {(i, j): grip}
        for g, x in enumerate(grips):
            if x is None:
                continue
            v, i, j = x
            s, t = mesh.st[v]
            self.coords[g] = ((float(s), i), (float(t), j))
            self.block.setdefault(v, {})[(i, j)] = g
        self._edges()

    def _edges(self):
        """Vertical features ``(S, T0, T1)`` (for rays along rows) and horizontal ``(T, S0, S1)``."""
        vert, horiz = [], []
        pairs = []  # grip pairs joined by an edge of the extended mesh (the control net)
        for g, (S, T) in self.coords.items():
            vert.append((S, T, T))  # a vertex counts as a zero-length perpendicular edge
            horiz.append((T, S, S))
        for v, blk in self.block.items():
            for (i, j), g in blk.items():
                S, T = self.coords[g]
                if (i + 1, j) in blk:
                    horiz.append((T, S, self.coords[blk[(i + 1, j)]][0]))
                    pairs.append((g, blk[(i + 1, j)]))
                if (i, j + 1) in blk:
                    vert.append((S, T, self.coords[blk[(i, j + 1)]][1]))
                    pairs.append((g, blk[(i, j + 1)]))
        t = self.mesh.tsm
        L, d = t.links, self.mesh.direction
        for e, rec in enumerate(t.edges):
            if rec is None:
                continue
            k = rec[0]
            if d[k] is None:
                continue
            u, w = L[k][3], L[L[k][1]][3]
            if u not in self.block or w not in self.block:
                continue
            bu, bw = self.block[u], self.block[w]
            dk = d[k]
            if dk in (2, 3):  # run every edge east or north
                u, w, bu, bw, dk = w, u, bw, bu, dk - 2
            (su, tu), (sw, tw) = self.mesh.st[u], self.mesh.st[w]
            if dk == 0:
                for j in self._offsets(bu, bw, 1):
                    a = max((i for i, jj in bu if jj == j), default=0)
                    b = min((i for i, jj in bw if jj == j), default=0)
                    horiz.append(((float(tu), j), (float(su), a), (float(sw), b)))
                    if (a, j) in bu and (b, j) in bw:
                        pairs.append((bu[a, j], bw[b, j]))
            else:
                for i in self._offsets(bu, bw, 0):
                    a = max((j for ii, j in bu if ii == i), default=0)
                    b = min((j for ii, j in bw if ii == i), default=0)
                    vert.append(((float(su), i), (float(tu), a), (float(tw), b)))
                    if (i, a) in bu and (i, b) in bw:
                        pairs.append((bu[i, a], bw[i, b]))
        self.joined = self._rule2(vert, horiz, pairs)
        self.vert, self.horiz = vert, horiz
        self.pairs = np.array(sorted(set(pairs)), dtype=np.int64).reshape(-1, 2)

    def _rule2(self, vert, horiz, pairs):
        """Join T-junctions that face each other across one face (Sederberg's second rule, §15.7.1, asks for
        that edge; TS0200 files leave it implied). In a face with crossing pairs the pair along t is joined
        first; a pair crossing an edge already added then faces that edge, not its partner, and stays apart.
        Returns the joined vertex pairs."""
        st = self.mesh.st
        prime = {}
        for v, blk in self.block.items():
            if (0, 0) in blk:
                prime[v] = blk[(0, 0)]
        found = facing_t_junctions(self.mesh)
        along_t = [(f, v, w) for f, v, w in found if st[v][0] == st[w][0]]
        along_s = [(f, v, w) for f, v, w in found if st[v][0] != st[w][0]]
        added, joined = [], []
        for f, v, w in along_t + along_s:
            (sv, tv), (sw, tw) = st[v], st[w]
            vertical = sv == sw
            lo, hi = sorted((tv, tw)) if vertical else sorted((sv, sw))
            fixed = sv if vertical else tv
            crosses = any(g == f and vert_g != vertical and a < fixed < b and lo < x < hi
                          for g, vert_g, x, a, b in added)
            if crosses:
                continue
            added.append((f, vertical, fixed, lo, hi))
            if vertical:
                vert.append(((float(sv), 0), (float(lo), 0), (float(hi), 0)))
            else:
                horiz.append(((float(tv), 0), (float(lo), 0), (float(hi), 0)))
            if v in prime and w in prime:
                pairs.append(tuple(sorted((prime[v], prime[w]))))
            joined.append((v, w))
        return joined

    @staticmethod
    def _offsets(bu, bw, axis):
        """Offsets of the zero-interval lines that run along a mesh edge between the grip blocks bu and bw:
        those present at both ends (a line of one block only ends there, a zero-width T-junction)."""
        return {x[axis] for x in bu} & {x[axis] for x in bw}

    def inside(self, s, t):
        b, tol = self.boxes, self.tol
        return bool(np.any((b[:, 0] - tol <= s) & (s <= b[:, 1] + tol) & (b[:, 2] - tol <= t) & (t <= b[:, 3] + tol)))

    @staticmethod
    def _index(feats):
        """Features ``(x, y0, y1)`` by line: sorted distinct x, and per x the sorted y0 with the running
        maximum of y1 (so "some feature at x contains y" is one bisection)."""
        by = {}
        for x, y0, y1 in feats:
            by.setdefault(x, []).append((y0, y1))
        xs = sorted(by)
        spans = []
        for x in xs:
            seg = sorted(by[x])
            top, run = None, []
            for _, y1 in seg:
                top = y1 if top is None or y1 > top else top
                run.append(top)
            spans.append(([y0 for y0, _ in seg], run))
        return xs, spans

    def _crossings(self, index, pos, line, sign, axis):
        """Extended coordinates of the (at most ``h``) perpendicular features met from ``pos`` (extended
        coordinate along the ray) in direction ``sign`` on ``line``, stopping at the domain boundary."""
        xs, spans = index
        k = bisect.bisect_right(xs, pos) if sign > 0 else bisect.bisect_left(xs, pos) - 1
        out = []
        cur = pos
        side = line[0] + np.sign(line[1]) * self.eps  # a zero-interval line lies on its offset's side
        while 0 <= k < len(xs) and len(out) < self.h:
            y0s, top = spans[k]
            m = bisect.bisect_right(y0s, line) - 1
            if m >= 0 and top[m] >= line:  # a perpendicular edge (or a grip) at xs[k] meets the ray
                probe = cur[0] + sign * self.eps
                if not (self.inside(probe, side) if axis == 0 else self.inside(side, probe)):
                    break
                out.append(xs[k])
                cur = xs[k]
            k += 1 if sign > 0 else -1
        return out

    def _ray(self, index, pos, line, sign, axis):
        """The ``h`` knot values met from ``pos`` (extended coordinate along the ray) in direction ``sign``
        on ``line``, stopping at the domain boundary and padding there (clamped ends: the boundary value;
        without Bézier end conditions: phantom knots at the last interval)."""
        out = [x[0] for x in self._crossings(index, pos, line, sign, axis)]
        last = out[-1] if out else pos[0]
        if self.clamped or len(out) == self.h:
            return out + [last] * (self.h - len(out))
        # no Bézier end conditions: continue with phantom knots at the last interval (uniform extension),
        # so that the denominator of (15.7) stays positive up to the boundary
        prev = out[-2] if len(out) > 1 else pos[0]
        step = abs(last - prev) or self.unit
        return out + [last + sign * step * (k + 1) for k in range(self.h - len(out))]

    @staticmethod
    def _has_edge(index, line, pos, sign):
        """Whether a feature on ``line`` of ``index`` leaves ``pos`` in direction ``sign`` (a positive length)."""
        xs, spans = index
        k = bisect.bisect_left(xs, line)
        if k == len(xs) or xs[k] != line:
            return False
        y0s, top = spans[k]
        if sign > 0:  # a feature [y0 <= pos, y1 > pos]
            m = bisect.bisect_right(y0s, pos) - 1
            return m >= 0 and top[m] > pos
        m = bisect.bisect_left(y0s, pos) - 1  # a feature [y0 < pos, y1 >= pos]
        return m >= 0 and top[m] >= pos

    def extensions(self):
        """T-junction extensions of the extended mesh (grip blocks' zero-interval lines included):
        ``(horizontal, vertical)`` lists of ``(grip, line, lo, hi)`` in extended coordinates. A grip whose
        edge is missing in exactly one direction that points into the domain is a T-junction; its extension
        runs ``h`` crossings that way (face extension) and ``h - 1`` the other way (edge extension), the
        definition of analysis suitability (Li, Zheng, Sederberg, Hughes, Scott 2012) in the extended mesh."""
        vert, horiz = self._index(self.vert), self._index(self.horiz)
        hor, ver = [], []
        for g, (S, T) in self.coords.items():
            missing = []
            for axis, along, pos, line in ((0, horiz, S, T), (1, vert, T, S)):
                for sign in (1, -1):
                    if self._has_edge(along, line, pos, sign):
                        continue
                    probe = pos[0] + sign * self.eps
                    side = line[0] + np.sign(line[1]) * self.eps
                    if self.inside(probe, side) if axis == 0 else self.inside(side, probe):
                        missing.append((axis, sign))
            if len(missing) != 1:
                continue
            axis, sign = missing[0]
            pos, line, cross = (S, T, vert) if axis == 0 else (T, S, horiz)
            ahead = self._crossings(cross, pos, line, sign, axis)
            back = self._crossings(cross, pos, line, -sign, axis)[:self.h - 1]
            ends = sorted([ahead[-1] if ahead else pos, back[-1] if back else pos])
            (hor if axis == 0 else ver).append((g, line, ends[0], ends[1]))
        return hor, ver

    def meeting_extensions(self):
        """``[(grip_h, grip_v, (S, T))]``: pairs of a horizontal and a vertical T-junction extension that meet
        (closed segments, extended coordinates); empty when the mesh is analysis-suitable."""
        hor, ver = self.extensions()
        return [(gh, gv, (S, T)) for gh, T, s0, s1 in hor for gv, S, t0, t1 in ver
                if s0 <= S <= s1 and t0 <= T <= t1]

    def vectors(self):
        """Local knot vectors ``{grip: (s_vector, t_vector)}`` of length p + 2 each (15.10), (15.11)."""
        out = {}
        vert, horiz = self._index(self.vert), self._index(self.horiz)
        for g, (S, T) in self.coords.items():
            east = self._ray(vert, S, T, +1, 0)
            west = self._ray(vert, S, T, -1, 0)
            north = self._ray(horiz, T, S, +1, 1)
            south = self._ray(horiz, T, S, -1, 1)
            out[g] = (np.array(west[::-1] + [S[0]] + east), np.array(south[::-1] + [T[0]] + north))
        return out

    def extended_vectors(self):
        """Rule-1 vectors in extended coordinates ``{grip: (s_vector, t_vector)}``, tuples of ``(value,
        offset)``: the crossings of :meth:`vectors` before their values are taken, the padding at the domain
        boundary the last crossing repeated (phantom knots, without Bézier end conditions, at offset 0). Local
        refinement compares these: two grips of one block share values but not offsets."""
        out = {}
        vert, horiz = self._index(self.vert), self._index(self.horiz)
        for g, (S, T) in self.coords.items():
            sides = []
            for index, pos, line, axis in ((vert, S, T, 0), (horiz, T, S, 1)):
                half = []
                for sign in (-1, 1):
                    met = self._crossings(index, pos, line, sign, axis)
                    values = self._ray(index, pos, line, sign, axis)
                    last = met[-1] if met else pos
                    pad = [last if self.clamped else (x, 0) for x in values[len(met):]]
                    half.append(met + pad)
                sides.append(tuple(half[0][::-1]) + (pos,) + tuple(half[1]))
            out[g] = tuple(sides)
        return out


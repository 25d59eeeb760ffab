"""An index-space :class:`~.surface.TSpline` with clamped ends written as a TS0200 model (Bézier end
conditions), so that ``ts.save("x.tsm")`` works for every clamped cubic T-spline, not only those read from
TS0200.

The clamped index space of degree 3 has the knot lines 0..3 (and the last four) at one value: anchors on
line 2 are the boundary vertices, anchors on line 3 are the extra grips of Bézier end conditions (``cg``
compound grips, one zero-interval line). The vertex mesh is the index mesh with lines 3 and ns-4 (and
nt-4) contracted onto the boundary; its faces are found by walking the planar graph (leftmost turn), and
the records are written as :mod:`.tsm` reads them (``docs/formats.md``).
"""
import numpy as np

from cagd_wb.core.tspline import tsm as tsmio
from cagd_wb.errors import CagdError

DIRS = {(1, 0): 0, (0, 1): 1, (-1, 0): 2, (0, -1): 3}
NAMES = ("EAST", "NORTH", "WEST", "SOUTH")


def _check_clamped(ts):
    p, q = ts.degree
    if (p, q) != (3, 3):
        raise CagdError(f"TS0200 is written for bicubic T-splines here, this one has degrees {ts.degree}")
    for name, k in (("s", ts.knots_s), ("t", ts.knots_t)):
        if not (np.all(k[:4] == k[0]) and np.all(k[-4:] == k[-1])):
            raise CagdError(f"TS0200 with Bézier end conditions needs clamped knots; the {name} knots start "
                            f"{list(k[:4])} and end {list(k[-4:])}")


def _vertex_mesh(ts):
    """Vertices ``verts`` (index pairs, the clamp lines contracted onto the boundary), the vertex number of
    each anchor's grip ``where``, the vertex-mesh edges and the knot coordinates ``st`` of the vertices."""
    ns, nt = ts.knots_s.size, ts.knots_t.size
    ij = [tuple(int(x) for x in a) for a in ts.anchors]
    where = {a: k for k, a in enumerate(ij)}

    def owner(i, j):
        return (2 if i == 3 else ns - 3 if i == ns - 4 else i, 2 if j == 3 else nt - 3 if j == nt - 4 else j)

    verts = sorted({owner(i, j) for i, j in ij}, key=lambda a: (a[1], a[0]))
    vid = {a: k for k, a in enumerate(verts)}
    for a in verts:
        if a not in where:
            raise CagdError(f"anchor {a} is missing: the clamp grips beside it need a boundary vertex there")
    edges = set()  # index edges with their ends moved to their owners
    for a, b in ts.edges.tolist():
        u, w = owner(*ij[a]), owner(*ij[b])
        if u != w:
            edges.add((min(vid[u], vid[w]), max(vid[u], vid[w])))
    st = [(float(ts.knots_s[i]), float(ts.knots_t[j])) for i, j in verts]
    return verts, where, edges, st


def _neighbours(verts, edges):
    """``{vertex: {direction: nearest neighbour}}`` (an edge over a vertex is split at it), kept only where
    the neighbour sees the vertex back."""
    out = {}
    for a, b in edges:
        for u, w in ((a, b), (b, a)):
            if verts[w][1] == verts[u][1]:
                d = DIRS[(1 if verts[w][0] > verts[u][0] else -1, 0)]
            elif verts[w][0] == verts[u][0]:
                d = DIRS[(0, 1 if verts[w][1] > verts[u][1] else -1)]
            else:
                raise CagdError(f"edge {verts[u]}-{verts[w]} is neither on an index row nor an index column")
            old = out.setdefault(u, {}).get(d)
            if old is None or abs(verts[w][0] - verts[u][0]) + abs(verts[w][1] - verts[u][1]) < \
                    abs(verts[old][0] - verts[u][0]) + abs(verts[old][1] - verts[u][1]):
                out[u][d] = w
    for u in list(out):
        for d, w in list(out[u].items()):
            if out.get(w, {}).get((d + 2) % 4) != u:
                del out[u][d]
    return out


class _HalfEdges:
    """The links ``half[k] = (u, w, direction)`` of the vertex mesh, ``nxt``/``prev`` by the leftmost turn
    (the face lies to the left of every link), the faces (counter-clockwise cycles) and the edge numbers."""

    def __init__(self, out, st):
        self.half = half = [(u, w, dd) for u, nb in out.items() for dd, w in nb.items()]
        self.index = {(u, w): k for k, (u, w, _) in enumerate(half)}
        self.nxt = [None] * len(half)
        for k, (u, w, d) in enumerate(half):
            for turn in (1, 0, 3, 2):
                e = out[w].get((d + turn) % 4)
                if e is not None:
                    self.nxt[k] = self.index[(w, e)]
                    break
        self.prev = [None] * len(half)
        for k, j in enumerate(self.nxt):
            self.prev[j] = k
        self.faces = [c for c in self._cycles() if self._area(c, st) > 0]
        self.face_id = {j: f for f, c in enumerate(self.faces) for j in c}
        self.edge_id, self.link_edge = {}, []
        for u, w, _ in half:
            key = (min(u, w), max(u, w))
            self.edge_id.setdefault(key, len(self.edge_id))
            self.link_edge.append(self.edge_id[key])

    def _cycles(self):
        cycles, face_of = [], [None] * len(self.half)
        for k in range(len(self.half)):
            if face_of[k] is None:
                cyc, j = [], k
                while face_of[j] is None:
                    face_of[j] = len(cycles)
                    cyc.append(j)
                    j = self.nxt[j]
                cycles.append(cyc)
        return cycles

    def _area(self, cyc, st):
        x = np.array([st[self.half[j][0]] for j in cyc])
        return 0.5 * float(np.sum(x[:, 0] * np.roll(x[:, 1], -1) - np.roll(x[:, 0], -1) * x[:, 1]))

    def flag(self, k):
        """The link flag of TS0200: 0 a corner of its face, 1 straight on, 2 a boundary corner."""
        turn = (self.half[k][2] - self.half[self.prev[k]][2]) % 4
        if k in self.face_id:
            return 0 if turn else 1
        return 2 if turn else 1

    def records(self, st, nverts):
        """The ``f``, ``e``, ``v`` and ``l`` records."""
        half, index = self.half, self.index
        lines = [f"f {c[0]} 0" for c in self.faces]
        first_link = {}
        for key, e in sorted(self.edge_id.items(), key=lambda x: x[1]):
            u, w = key
            first_link[e] = (index[key], abs(st[w][0] - st[u][0]) + abs(st[w][1] - st[u][1]))
        lines += [f"e {k} {tsmio.fmt(d)}" for e, (k, d) in sorted(first_link.items())]
        for v in range(nverts):
            k = next(j for j, (u, _, _) in enumerate(half) if u == v)
            lines.append(f"v {k} {NAMES[half[k][2]]}")
        for k, (u, w, _) in enumerate(half):
            lines.append(f"l {self.prev[k]} {self.nxt[k]} {index[(w, u)]} {u} {self.face_id.get(k, -1)} "
                         f"{self.link_edge[k]} {self.flag(k)}")
        return lines


_UNIT = {0: (0, 1), 1: (-1, 0), 2: (0, -1), 3: (1, 0)}  # wedge directions of a compound grip: N, W, S, E


def _grip_map(ts, verts, where):
    """The ``0m`` records and the control point of every grip (the prime grips first, in vertex order, each
    followed by the Bézier end-condition grips of its compound block)."""
    ns, nt = ts.knots_s.size, ts.knots_t.size
    grips, gmap, cgs = [], [], []
    for v, (i, j) in enumerate(verts):
        grips.append(where[(i, j)])
        gmap.append(f"0m gvp {v}")
        dims = [int(j == 2), int(i == ns - 3), int(j == nt - 3), int(i == 2)]  # N, W, S, E extra lines
        if not any(dims):
            continue
        gl = []
        for wdg in range(4):
            du, dv = _UNIT[wdg], _UNIT[(wdg + 1) % 4]
            for a in range(1, dims[wdg] + 1):
                for b in range(dims[(wdg + 1) % 4] + 1):
                    key = (i + a * du[0] + b * dv[0], j + a * du[1] + b * dv[1])
                    if key not in where:
                        raise CagdError(f"anchor {key} is missing: Bézier end conditions need it beside {i, j}")
                    gl.append(len(grips))
                    grips.append(where[key])
                    gmap.append(f"0m gv {v}")
        cgs.append(f"0m cg {v} 4 " + " ".join(map(str, dims)) + " " + " ".join(map(str, gl)))
    if sorted(grips) != list(range(ts.count)):
        raise CagdError("some control points lie on no vertex's grip block; this T-mesh has no TS0200 form here")
    return ["0m odd-grip-map"] + gmap + cgs, grips


def tsm_bytes(ts):
    """TS0200 bytes of a clamped bicubic index-space T-spline (raises CagdError when it is not one), and
    the control point of every grip."""
    _check_clamped(ts)
    verts, where, edges, st = _vertex_mesh(ts)
    links = _HalfEdges(_neighbours(verts, edges), st)
    lines = ["#TS0200", "", "degree 3", "cap-type 1", "star-smoothness 0", "units 0.001 millimeters",
             "force-bezier-end-conditions 1"]
    lines += links.records(st, len(verts))
    gmap, grips = _grip_map(ts, verts, where)
    lines += gmap
    pts, w = ts.control_points, ts.weights
    lines += ["0g " + " ".join(tsmio.fmt(x) for x in (*pts[g], w[g])) for g in grips]
    lines += ["", "tol 1.0000000000000001e-05"]
    return ("\n".join(lines) + "\n").encode("ascii"), grips

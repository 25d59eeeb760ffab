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


def tsm_bytes(ts):
    """TS0200 bytes of a clamped bicubic index-space T-spline (raises CagdError when it is not one)."""
    _check_clamped(ts)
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
    # vertex-mesh edges: index edges with their ends moved to their owners
    edges = set()
    for a, b in ts.edges.tolist():
        u, w = owner(*ij[a]), owner(*ij[b])
        if u != w:
            edges.add((min(vid[u], vid[w]), max(vid[u], vid[w])))
    st = [(float(ts.knots_s[i]), float(ts.knots_t[j])) for i, j in verts]
    out = {}  # vertex -> {direction: nearest neighbour}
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
                out[u][d] = w  # an edge over a vertex is split at it: keep the nearest
    for u in list(out):
        for d, w in list(out[u].items()):
            if out.get(w, {}).get((d + 2) % 4) != u:
                del out[u][d]
    half = [(u, w, dd) for u, nb in out.items() for dd, w in nb.items()]
    index = {(u, w): k for k, (u, w, _) in enumerate(half)}
    nxt = [None] * len(half)
    for k, (u, w, d) in enumerate(half):
        for turn in (1, 0, 3, 2):  # leftmost turn: the face lies to the left of every link
            e = out[w].get((d + turn) % 4)
            if e is not None:
                nxt[k] = index[(w, e)]
                break
    cycles, face_of = [], [None] * len(half)
    for k in range(len(half)):
        if face_of[k] is None:
            cyc, j = [], k
            while face_of[j] is None:
                face_of[j] = len(cycles)
                cyc.append(j)
                j = nxt[j]
            cycles.append(cyc)

    def area(cyc):
        x = np.array([st[half[j][0]] for j in cyc])
        return 0.5 * float(np.sum(x[:, 0] * np.roll(x[:, 1], -1) - np.roll(x[:, 0], -1) * x[:, 1]))

    faces = [c for c in cycles if area(c) > 0]
    face_id = {}
    for f, c in enumerate(faces):
        for j in c:
            face_id[j] = f
    edge_id = {}
    link_edge = []
    for k, (u, w, _) in enumerate(half):
        key = (min(u, w), max(u, w))
        edge_id.setdefault(key, len(edge_id))
        link_edge.append(edge_id[key])
    prev = [None] * len(half)
    for k, j in enumerate(nxt):
        prev[j] = k

    def flag(k):
        turn = (half[k][2] - half[prev[k]][2]) % 4
        if k in face_id:
            return 0 if turn else 1
        return 2 if turn else 1

    lines = ["#TS0200", "", "degree 3", "cap-type 1", "star-smoothness 0", "units 0.001 millimeters",
             "force-bezier-end-conditions 1"]
    lines += [f"f {c[0]} 0" for c in faces]
    first_link = {}
    for key, e in sorted(edge_id.items(), key=lambda x: x[1]):
        k = index[key]
        u, w = key
        first_link[e] = (k, abs(st[w][0] - st[u][0]) + abs(st[w][1] - st[u][1]))
    lines += [f"e {k} {tsmio.fmt(d)}" for e, (k, d) in sorted(first_link.items())]
    for v in range(len(verts)):
        k = next(j for j, (u, _, _) in enumerate(half) if u == v)
        lines.append(f"v {k} {NAMES[half[k][2]]}")
    for k, (u, w, _) in enumerate(half):
        lines.append(f"l {prev[k]} {nxt[k]} {index[(w, u)]} {u} {face_id.get(k, -1)} {link_edge[k]} {flag(k)}")
    grips, gmap, cgs = [], [], []
    for v, (i, j) in enumerate(verts):
        grips.append(where[(i, j)])
        gmap.append(f"0m gvp {v}")
        dims = [int(j == 2), int(i == ns - 3), int(j == nt - 3), int(i == 2)]  # N, W, S, E extra lines
        if any(dims):
            unit = {0: (0, 1), 1: (-1, 0), 2: (0, -1), 3: (1, 0)}
            gl = []
            for wdg in range(4):
                du, dv = unit[wdg], unit[(wdg + 1) % 4]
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
    lines += ["0m odd-grip-map"] + gmap + cgs
    pts, w = ts.control_points, ts.weights
    lines += ["0g " + " ".join(tsmio.fmt(x) for x in (*pts[g], w[g])) for g in grips]
    lines += ["", "tol 1.0000000000000001e-05"]
    return ("\n".join(lines) + "\n").encode("ascii"), grips

"""Loop subdivision of triangle meshes (seed 002, "Loop Subdivision"), with crease and boundary rules.

One step (seed 002, (1)-(3)):

- every old vertex moves to ``x' = (1 - n beta) x + beta sum y_i`` (n its valence);
- every edge gets a new vertex ``(3 x + 3 y_i + y_(i-1) + y_(i+1)) / 8``;
- every triangle becomes four.

``beta="loop"`` is Loop's ``beta(n) = (5/8 - (3 + 2 cos(2 pi/n))^2 / 64) / n``; ``beta="alternative"`` the
seed's other choice ``3 / (n (n+2))``; ``beta="warren"`` Warren's ``3/(8n)`` (``3/16`` for n = 3).

Boundary and crease edges (seed 002: "edges and vertices on the boundary ... have different masks") use
the cubic B-spline masks of Hoppe et al. 1994: a crease edge's new vertex is its midpoint; a vertex on
exactly two crease edges moves to ``3/4 x + 1/8 (y_a + y_b)`` along them; a vertex on more than two is a
corner and stays; a vertex on one (a dart) takes the smooth rule. Boundary edges are always creases.

Limit positions and normals come from the left eigenvectors of these masks (the limit of a vertex is
``lim S^k x``, the eigenvector of eigenvalue 1): a smooth vertex goes to ``(1 - n chi) x + chi sum y_i``
with ``chi = 1 / (n + 3/(8 beta))``, a crease vertex to ``2/3 x + 1/6 (y_a + y_b)``, a corner stays. The
tangents of a smooth vertex are ``sum cos(2 pi i/n) y_i`` and ``sum sin(2 pi i/n) y_i`` (eigenvalue
``3/8 + cos(2 pi/n)/4``); on a crease or boundary each sector bounded by crease edges has its own
eigenvector tangents (derived in :func:`_sector_tangents`). A dart's limit is the unit left eigenvector of
its one-ring matrix, computed numerically.
"""
import math

import numpy as np

from cagd_wb.core.validate import as_array, as_count, as_points, check_array_size
from cagd_wb.errors import GeometryError, TopologyError

BETAS = ("loop", "warren", "alternative")


def beta_of(n, beta="loop"):
    """The vertex weight beta(n) for valence n (array or scalar) under the rule ``beta``."""
    n = np.asarray(n, dtype=float)
    safe = np.maximum(n, 1.0)
    if beta == "loop":
        return (5.0 / 8.0 - (3.0 + 2.0 * np.cos(2.0 * np.pi / safe)) ** 2 / 64.0) / safe
    if beta == "warren":
        return np.where(n == 3, 3.0 / 16.0, 3.0 / (8.0 * safe))
    if beta == "alternative":
        return 3.0 / (safe * (safe + 2.0))
    raise GeometryError(f"beta: must be one of {', '.join(BETAS)}, got {beta!r}")


# --- mesh checks and topology -------------------------------------------------------------------
def _faces(faces, nv):
    f = as_array(faces, "faces")
    if f.ndim != 2 or f.shape[1] != 3:
        raise TopologyError(f"faces: must have shape (M, 3) (triangles), got {f.shape}")
    if f.size and not np.all(f == np.round(f)):
        r = int(np.flatnonzero(np.any(f != np.round(f), axis=1))[0])
        raise TopologyError(f"faces: face {r} has a non-integer vertex index")
    f = f.astype(np.int64)
    if f.size and (f.min() < 0 or f.max() >= nv):
        r = int(np.flatnonzero(np.any((f < 0) | (f >= nv), axis=1))[0])
        raise TopologyError(f"faces: face {r} {tuple(int(x) for x in f[r])} refers to a vertex outside 0..{nv - 1}")
    rep = (f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 0] == f[:, 2])
    if rep.any():
        r = int(np.flatnonzero(rep)[0])
        raise TopologyError(f"faces: face {r} {tuple(int(x) for x in f[r])} repeats a vertex")
    return f


def _creases(creases, nv):
    if creases is None:
        return np.zeros((0, 2), dtype=np.int64)
    c = as_array(creases, "creases")
    if c.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if c.ndim != 2 or c.shape[1] != 2 or not np.all(c == np.round(c)):
        raise TopologyError(f"creases: must be integer vertex pairs of shape (K, 2), got shape {c.shape}")
    c = c.astype(np.int64)
    if c.min() < 0 or c.max() >= nv:
        raise TopologyError(f"creases: vertex index outside 0..{nv - 1}")
    return np.sort(c, axis=1)


class _Topology:
    """Unique edges of a triangle mesh with their faces, opposite vertices and crease flags."""

    def __init__(self, nv, faces, creases):
        self.nv = nv
        self.faces = faces
        half = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
        opp = np.concatenate([faces[:, 2], faces[:, 0], faces[:, 1]])
        owner = np.tile(np.arange(faces.shape[0]), 3)
        key = np.sort(half, axis=1)
        self.edges, inv, count = np.unique(key, axis=0, return_inverse=True, return_counts=True)
        inv = inv.ravel()
        if np.any(count > 2):
            e = int(np.flatnonzero(count > 2)[0])
            fs = sorted(int(x) for x in owner[inv == e])
            a, b = (int(x) for x in self.edges[e])
            raise TopologyError(f"faces: edge ({a}, {b}) is shared by {count[e]} faces {fs}; Loop subdivision "
                                f"needs a manifold mesh (at most two faces an edge)")
        self.face_edges = inv.reshape(3, -1).T          # face f: edges (0-1), (1-2), (2-0)
        self.count = count
        self._inv, self._opp = inv, opp
        crease = count == 1
        if creases.shape[0]:
            hit = _rows_in(self.edges, creases)
            crease = crease | hit
        self.crease = crease
        # Face corners grouped by vertex (for fans): corner c = (face c // 3, position c % 3).
        flat = faces.ravel()
        order = np.argsort(flat, kind="stable")
        self._corner_order = order
        self._corner_start = np.searchsorted(flat[order], np.arange(nv + 1))
        self._edge_index = None

    def corners(self, vtx):
        """``(faces, positions)`` of the corners at vertex ``vtx``."""
        c = self._corner_order[self._corner_start[vtx]: self._corner_start[vtx + 1]]
        return c // 3, c % 3

    def corners_first(self, vertices):
        """Flat corner index (3 face + position) of the first corner at each of ``vertices``."""
        return self._corner_order[self._corner_start[vertices]]

    def edge_index(self, a, b):
        """Row of edge {a, b} in :attr:`edges`."""
        if self._edge_index is None:
            self._edge_index = {tuple(e): k for k, e in enumerate(self.edges.tolist())}
        return self._edge_index[(min(a, b), max(a, b))]

    def opposite_sum(self, points):
        out = np.zeros((self.edges.shape[0], points.shape[1]))
        np.add.at(out, self._inv, points[self._opp])
        return out

    def vertex_data(self, points):
        """``(valence, neighbour sum, crease count, crease-neighbour sum)`` per vertex."""
        a, b = self.edges[:, 0], self.edges[:, 1]
        val = np.bincount(a, minlength=self.nv) + np.bincount(b, minlength=self.nv)
        nsum = np.zeros_like(points)
        np.add.at(nsum, a, points[b])
        np.add.at(nsum, b, points[a])
        ca, cb = a[self.crease], b[self.crease]
        ccount = np.bincount(ca, minlength=self.nv) + np.bincount(cb, minlength=self.nv)
        csum = np.zeros_like(points)
        np.add.at(csum, ca, points[cb])
        np.add.at(csum, cb, points[ca])
        return val, nsum, ccount, csum


def _rows_in(rows, table):
    """Which rows of ``rows`` (sorted pairs) appear in ``table`` (sorted pairs)."""
    base = max(int(rows.max(initial=0)), int(table.max(initial=0))) + 1
    return np.isin(rows[:, 0] * base + rows[:, 1], table[:, 0] * base + table[:, 1])


def _mesh(vertices, faces, creases):
    v = as_points(vertices, "vertices")
    f = _faces(faces, v.shape[0])
    c = _creases(creases, v.shape[0])
    return v, f, c


# --- subdivision ----------------------------------------------------------------------------------
def _step(v, f, c, beta):
    topo = _Topology(v.shape[0], f, c)
    a, b = topo.edges[:, 0], topo.edges[:, 1]
    ends = v[a] + v[b]
    smooth_edge = 0.375 * ends + 0.125 * topo.opposite_sum(v)
    edge_pts = np.where(topo.crease[:, None], 0.5 * ends, smooth_edge)
    val, nsum, ccount, csum = topo.vertex_data(v)
    bt = beta_of(val, beta)[:, None]
    smooth = (1.0 - val[:, None] * bt) * v + bt * nsum
    crease = 0.75 * v + 0.125 * csum
    new_v = np.where((ccount == 2)[:, None], crease, np.where((ccount > 2)[:, None], v, smooth))
    new_v = np.where((val == 0)[:, None], v, new_v)
    nv = v.shape[0]
    e01, e12, e20 = (nv + topo.face_edges[:, k] for k in range(3))
    f0, f1, f2 = f[:, 0], f[:, 1], f[:, 2]
    new_f = np.concatenate([np.stack([f0, e01, e20], 1), np.stack([e01, f1, e12], 1),
                            np.stack([e20, e12, f2], 1), np.stack([e01, e12, e20], 1)])
    ce = np.flatnonzero(topo.crease & ~(topo.count == 1))
    new_c = np.concatenate([np.stack([a[ce], nv + ce], 1), np.stack([nv + ce, b[ce]], 1)])
    return np.vstack([new_v, edge_pts]), new_f, np.sort(new_c, axis=1)


def subdivide(vertices, faces, levels=1, beta="loop", creases=None, return_creases=False):
    """``(V, F)`` after ``levels`` Loop steps. Old vertices keep their indices; edge vertices follow.

    ``creases``: optional ``(K, 2)`` vertex pairs of edges to keep sharp (boundary edges always are); with
    ``return_creases=True`` the result is ``(V, F, creases)``, the crease edges of the last level.
    A mesh with an edge of more than two faces raises :class:`TopologyError` naming the edge.
    """
    v, f, c = _mesh(vertices, faces, creases)
    levels = as_count(levels, "levels", 0, 12)
    beta_of(3, beta)
    # Each level multiplies faces by 4 and vertices by about 4: refuse what would not fit.
    check_array_size((f.shape[0] * 4 ** levels, 3), "subdivide: the faces of the last level")
    check_array_size((v.shape[0] + f.shape[0] * 2 * 4 ** levels, v.shape[1]), "subdivide: the vertices")
    for _ in range(levels):
        v, f, c = _step(v, f, c, beta)
    return (v, f, c) if return_creases else (v, f)


# --- limit positions and normals ------------------------------------------------------------------
def limit_positions(vertices, faces, beta="loop", creases=None):
    """Where each control vertex lands on the limit surface: ``(nv, dim)`` (module docstring's formulas)."""
    v, f, c = _mesh(vertices, faces, creases)
    beta_of(3, beta)
    topo = _Topology(v.shape[0], f, c)
    val, nsum, ccount, csum = topo.vertex_data(v)
    bt = beta_of(val, beta)
    chi = 1.0 / (np.maximum(val, 1) + 3.0 / (8.0 * bt))
    smooth = (1.0 - val * chi)[:, None] * v + chi[:, None] * nsum
    crease = (2.0 / 3.0) * v + csum / 6.0
    out = np.where((ccount == 2)[:, None], crease, np.where((ccount > 2)[:, None], v, smooth))
    out = np.where((val == 0)[:, None], v, out)
    for i in np.flatnonzero(ccount == 1):
        ring, _ = _fan(topo, int(i))
        out[i] = _dart_limit(topo, int(i), ring, v, beta)
    return out


def _fan(topo, vtx):
    """The neighbours of ``vtx`` in the faces' order around it, and whether the fan is closed.

    Needs consistently oriented faces; a fan that does not close or open cleanly raises TopologyError.
    """
    succ = {}
    for fi, r in zip(*topo.corners(vtx)):
        a, b = int(topo.faces[fi, (r + 1) % 3]), int(topo.faces[fi, (r + 2) % 3])
        if a in succ:
            raise TopologyError(f"faces: edge ({vtx}, {a}) is used in the same direction by two faces; "
                                f"orient the faces consistently")
        succ[a] = b
    starts = set(succ) - set(succ.values())
    if len(starts) > 1:
        raise TopologyError(f"faces: vertex {vtx} has {len(starts)} separate fans of faces (non-manifold vertex)")
    first = next(iter(starts)) if starts else next(iter(succ))
    ring, cur = [first], first
    while cur in succ and len(ring) <= len(succ):
        cur = succ[cur]
        if cur == first:
            break
        ring.append(cur)
    if len(ring) != len(succ) + (1 if starts else 0):
        raise TopologyError(f"faces: vertex {vtx} has more than one cycle of faces (non-manifold vertex)")
    return ring, not starts


def _dart_limit(topo, vtx, ring, v, beta):
    """Limit of a dart (one crease edge): unit left eigenvector of its one-ring subdivision matrix."""
    n = len(ring)
    s = np.zeros((n + 1, n + 1))
    bt = float(beta_of(n, beta))
    s[0, 0], s[0, 1:] = 1.0 - n * bt, bt
    for i, y in enumerate(ring):
        if topo.crease[topo.edge_index(vtx, y)]:
            s[i + 1, 0], s[i + 1, i + 1] = 0.5, 0.5
        else:
            s[i + 1, 0], s[i + 1, i + 1] = 0.375, 0.375
            s[i + 1, 1 + (i - 1) % n] += 0.125
            s[i + 1, 1 + (i + 1) % n] += 0.125
    w, vec = np.linalg.eig(s.T)
    left = np.real(vec[:, np.argmin(np.abs(w - 1.0))])
    left = left / left.sum()
    return left[0] * v[vtx] + left[1:] @ v[ring]


def _sector_tangents(x, ys):
    """Eigenvector tangents of a boundary/crease sector ``y_0..y_k`` (k faces, crease edges to y_0, y_k) at x.

    Along the crease: ``y_0 - y_k`` (eigenvalue 1/2). Across, for k >= 2: ``a x + c (y_0 + y_k) + sum s_i y_i``
    with ``s_i = sin(i pi/k)``, eigenvalue ``lambda = 3/8 + cos(pi/k)/4``; the masks' rows for x and y_0 give
    ``c (8 (lambda - 1/2)(lambda - 3/4) - 1) = 3/8 sum s_i + s_1 (lambda - 3/4)`` and
    ``a = 8 c (lambda - 1/2) - s_1``. (The often quoted form with end weights ``sin(pi/k)`` and no x term
    is not an eigenvector of these masks for k >= 3.) For k = 1: ``y_0 + y_1 - 2 x`` (eigenvalue 1/4).
    """
    k = len(ys) - 1
    along = ys[0] - ys[-1]
    if k == 1:
        return along, ys[0] + ys[1] - 2.0 * x
    th = math.pi / k
    s = np.sin(th * np.arange(1, k))
    lam = 0.375 + 0.25 * math.cos(th)
    c = (0.375 * s.sum() + s[0] * (lam - 0.75)) / (8.0 * (lam - 0.5) * (lam - 0.75) - 1.0)
    a = 8.0 * c * (lam - 0.5) - s[0]
    across = a * x + c * (ys[0] + ys[-1]) + s @ ys[1:-1]
    return along, across


def _smooth_normals(topo, v, ref, out):
    """Normals ``t1 x t2`` of every smooth interior vertex at once (rings walked in lockstep); their indices.

    A vertex qualifies when it has no crease edge and as many corners as neighbours (a closed fan); its
    ring is followed from neighbour to neighbour through the faces' orientation, and the normal turned to
    the side of ``ref`` (the sum of the adjacent faces' normals), as on the per-vertex path. Vertices whose walk does
    not close (inconsistent orientation, non-manifold fans) are left to the per-vertex path.
    """
    f, nv = topo.faces, topo.nv
    val, _, ccount, _ = topo.vertex_data(np.zeros((nv, 1)))
    corners = np.bincount(f.ravel(), minlength=nv)
    cand = np.flatnonzero((ccount == 0) & (corners == val) & (val >= 3))
    if cand.size == 0:
        return cand
    at, nxt, prv = f.ravel(), np.roll(f, -1, axis=1).ravel(), np.roll(f, -2, axis=1).ravel()
    keys = at * nv + nxt
    order = np.argsort(keys, kind="stable")
    keys, succ = keys[order], prv[order]
    first = nxt[topo.corners_first(cand)]
    width = int(val[cand].max())
    ring = np.empty((cand.size, width), dtype=np.int64)
    ring[:, 0] = cur = first
    ok = np.ones(cand.size, dtype=bool)
    for k in range(1, width + 1):
        pos = np.clip(np.searchsorted(keys, cand * nv + cur), 0, keys.size - 1)
        ok &= keys[pos] == cand * nv + cur
        cur = succ[pos]
        closes = k == val[cand]
        ok &= np.where(closes, cur == first, True)
        if k < width:
            ring[:, k] = cur
    n = val[cand][:, None]
    i = np.arange(width)[None, :]
    live = i < n
    ang = 2.0 * np.pi * i / n
    y = v[np.where(live, ring, 0)]
    t1 = np.einsum("ik,ikd->id", np.where(live, np.cos(ang), 0.0), y)
    t2 = np.einsum("ik,ikd->id", np.where(live, np.sin(ang), 0.0), y)
    nrm = np.cross(t1, t2)
    length = np.linalg.norm(nrm, axis=1)
    ok &= length > 0
    cand, nrm, length = cand[ok], nrm[ok], length[ok]
    sign = np.where(np.einsum("ij,ij->i", nrm, ref[cand]) < 0, -1.0, 1.0)   # as the faces are oriented
    out[cand] = sign[:, None] * nrm / length[:, None]
    return cand


def limit_normals(vertices, faces, beta="loop", creases=None):
    """Unit normals of the limit surface at each control vertex's limit point, ``(nv, 3)``.

    Smooth vertices: ``t1 x t2`` of the eigenvector tangents. Crease and boundary vertices: each sector
    between crease edges gives its one-sided eigenvector tangents (:func:`_sector_tangents`); the result is
    the normalized sum of the sectors' unit normals (the limit surface has a crease there, so this is the
    bisector of its one-sided normals).
    Darts take the smooth formula; corners the normalized sum of their sectors' normals from the same
    sector tangents. At darts and corners these are not eigenvectors of the masks: a good normal, not the
    exact limit one.
    Signs follow the faces' orientation. Vertices in no face get NaN.
    """
    v, f, c = _mesh(vertices, faces, creases)
    if v.shape[1] != 3:
        raise GeometryError(f"vertices: limit normals need 3-D vertices, got dimension {v.shape[1]}")
    topo = _Topology(v.shape[0], f, c)
    crease_edges = {tuple(e) for e in topo.edges[topo.crease].tolist()}
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    ref = np.zeros_like(v)
    for k in range(3):
        np.add.at(ref, f[:, k], fn)
    out = np.full_like(v, np.nan)
    done = _smooth_normals(topo, v, ref, out)
    for i in np.setdiff1d(np.unique(f), done):
        ring, closed = _fan(topo, int(i))
        x = v[i]
        marks = [r for r, y in enumerate(ring) if tuple(sorted((int(i), y))) in crease_edges]
        if closed and len(marks) <= 1:
            n = len(ring)
            ang = 2.0 * np.pi * np.arange(n) / n
            nrm = np.cross(np.cos(ang) @ v[ring], np.sin(ang) @ v[ring])
        else:
            if closed:
                start = marks[0]
                ring = ring[start:] + ring[:start]
                marks = [(m - start) % len(ring) for m in marks] + [len(ring)]
                ring = ring + ring[:1]
            else:
                marks = sorted(set([0] + marks + [len(ring) - 1]))
            nrm = np.zeros(3)
            for lo, hi in zip(marks[:-1], marks[1:]):
                along, across = _sector_tangents(x, v[ring[lo:hi + 1]])
                part = np.cross(along, across)
                length = np.linalg.norm(part)
                if length > 0:
                    part = part / length
                    nrm += part if np.dot(part, ref[i]) >= 0 else -part
        if np.dot(nrm, ref[i]) < 0:
            nrm = -nrm
        out[i] = nrm / np.linalg.norm(nrm)
    return out

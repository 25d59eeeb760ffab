"""Catmull-Clark limit points of the faces around a star point (issue 13 item 4).

A T-spline with uniform knot intervals and no T-junctions near a vertex is, around it, the uniform bicubic
B-spline, whose refinement is Catmull-Clark subdivision (seed §15.7 on T-NURCCs: T-splines generalise the
uniform case; Catmull and Clark 1978). Around a star point (valence 3 or >= 5) the subdivision is the
surface's definition. The limit over one face depends only on the face and the faces sharing a vertex with it
(its 1-ring): they are subdivided ``level`` times in homogeneous coordinates ``(w P, w)`` (wrong values appear
only at the ring's outer border, and they move inward by one face a level while the ring doubles, so the
face's own vertices stay exact), and each vertex of the face's ``(2^level + 1)^2`` grid is then pushed to its
limit position ``(n^2 v + 4 sum e_j + sum f_j) / (n (n + 5))`` (valence n, edge neighbours e_j, face-diagonal
vertices f_j; Halstead, Kass, DeRose 1993). These are exact points of the limit surface at the dyadic
parameters of the face; for a regular face they equal the bicubic B-spline (tested).

Refused (:class:`GeometryError`, naming the face): a face with a T-junction in its ring, a ring that reaches
the boundary, or knot intervals that differ in the ring (the non-uniform T-NURCC rules are not implemented).
"""
import numpy as np

from cagd_wb.errors import GeometryError


def _ring(ts, f):
    """Vertex loops of face f's 1-ring (f first) and the homogeneous prime grip of every vertex in it."""
    t = ts.tsm
    L = t.links
    if f not in ts.mesh.loops:
        raise GeometryError(f"face {f} does not exist")
    loop = [L[k][3] for k in ts.mesh.loops[f]]
    boundary = {rec[3] for rec in L if rec is not None and rec[4] == -1}
    ring = [f] + [g for g, lp in ts.mesh.loops.items() if g != f and {L[k][3] for k in lp} & set(loop)]
    faces, intervals = [], set()
    for g in ring:
        links = ts.mesh.loops[g]
        if len(links) != 4:
            raise GeometryError(f"face {f}: face {g} of its ring has a T-junction; the Catmull-Clark limit needs "
                                "a quad ring")
        faces.append(tuple(L[k][3] for k in links))
        intervals.update(t.edges[L[k][5]][1] for k in links)
    if set(loop) & boundary:
        raise GeometryError(f"face {f} touches the boundary; its Catmull-Clark limit needs the full ring")
    if len(intervals) != 1:
        raise GeometryError(f"face {f}: the knot intervals of its ring differ ({sorted(intervals)}); only "
                            "uniform intervals (Catmull-Clark) are evaluated here")
    prime = {v: g for g, (v, is_prime) in enumerate(t.grip_map) if is_prime}
    verts = sorted({v for fc in faces for v in fc})
    hp = ts.homogeneous()
    return faces, {v: hp[prime[v]] for v in verts}


def _subdivide(P, faces):
    """One Catmull-Clark step on quads: new points (a dict) and faces; keys ``("v", v)``, ``("e", a, b)``
    (a < b) and ``("f", face)`` name the vertex, edge and face points."""
    fp = {fc: np.mean([P[v] for v in fc], axis=0) for fc in faces}
    edge_faces = {}
    for fc in faces:
        for i in range(4):
            a, b = fc[i], fc[(i + 1) % 4]
            edge_faces.setdefault((min(a, b), max(a, b)), []).append(fc)
    new = {}
    for (a, b), fs in edge_faces.items():
        mid = (P[a] + P[b]) / 2
        new[("e", a, b)] = (2 * mid + sum(fp[fc] for fc in fs)) / (2 + len(fs)) if len(fs) == 2 else mid
    around = {}
    for (a, b), fs in edge_faces.items():
        for v in (a, b):
            around.setdefault(v, [[], set()])[0].append((P[a] + P[b]) / 2)
            around[v][1].update(fs)
    for v, (mids, fs) in around.items():
        n = len(mids)
        if n == len(fs):  # an inner vertex of the patch
            new[("v", v)] = (np.mean([fp[fc] for fc in fs], axis=0) + 2 * np.mean(mids, axis=0) + (n - 3) * P[v]) / n
        else:
            new[("v", v)] = P[v]  # the patch's border: not used for the face (see the module docstring)
    for fc in faces:
        new[("f", fc)] = fp[fc]
    out = []
    for fc in faces:
        for i in range(4):
            a, b, z = fc[i], fc[(i + 1) % 4], fc[i - 1]
            out.append((("v", a), ("e", min(a, b), max(a, b)), ("f", fc), ("e", min(z, a), max(z, a))))
    return new, out


def _finer(grid, faces):
    """The face's vertex grid after one step, as keys of :func:`_subdivide` (``grid`` and ``faces``: the
    level before)."""
    m = len(grid) - 1
    by_corners = {frozenset((fc[0], fc[2])): fc for fc in faces}
    by_corners.update({frozenset((fc[1], fc[3])): fc for fc in faces})
    g = [[None] * (2 * m + 1) for _ in range(2 * m + 1)]
    for i in range(m + 1):
        for j in range(m + 1):
            g[2 * i][2 * j] = ("v", grid[i][j])
            if i < m:
                a, b = grid[i][j], grid[i + 1][j]
                g[2 * i + 1][2 * j] = ("e", min(a, b), max(a, b))
            if j < m:
                a, b = grid[i][j], grid[i][j + 1]
                g[2 * i][2 * j + 1] = ("e", min(a, b), max(a, b))
            if i < m and j < m:
                g[2 * i + 1][2 * j + 1] = ("f", by_corners[frozenset((grid[i][j], grid[i + 1][j + 1]))])
    return g


def _limit(P, faces, v):
    """Limit position of vertex v (all faces quads): ``(n^2 v + 4 sum e_j + sum f_j) / (n (n + 5))``."""
    edge, diag = set(), []
    for fc in faces:
        if v in fc:
            i = fc.index(v)
            edge.update((fc[i - 1], fc[(i + 1) % 4]))
            diag.append(fc[(i + 2) % 4])
    n = len(edge)
    return (n * n * P[v] + 4 * sum(P[e] for e in edge) + sum(P[d] for d in diag)) / (n * (n + 5))


def face_limit_points(ts, f, level=3):
    """Limit points ``(2^level + 1, 2^level + 1, 3)`` of face f (file face number) of a TS0200 T-spline:
    ``[i, j]`` at ``u = i / 2^level`` along the face's first link and ``v = j / 2^level`` along its last
    (reversed), by Catmull-Clark subdivision of the face's ring (module docstring)."""
    if not (isinstance(level, (int, np.integer)) and 1 <= level <= 8):
        raise GeometryError(f"level must be an integer 1..8, got {level!r}")
    faces, P = _ring(ts, f)
    v0, v1, v2, v3 = faces[0]
    grid = [[v0, v3], [v1, v2]]
    for _ in range(level):
        grid = _finer(grid, faces)
        P, faces = _subdivide(P, faces)
    h = np.array([[_limit(P, faces, key) for key in row] for row in grid])
    return h[..., :3] / h[..., 3:]

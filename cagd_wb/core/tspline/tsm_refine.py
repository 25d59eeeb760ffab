"""Local refinement of a T-spline read from TS0200 (:class:`.general.GeneralTSpline`): control points
inserted, the surface unchanged.

Topology: a point on an edge splits the edge's two links at a new vertex (a new edge, two links, a ``v``
record and a prime grip ``0m gvp``; on a boundary edge with Bézier end conditions also its compound grip
``cg`` on the zero-interval line beside the boundary, and the edge's ``ec`` condition); a point inside a face
cuts the face by the line ``t = const`` through it first (:func:`split_face`, the line's ends split where no
vertex is). The new file is read again, so Rule 1 (§15.7.1) in the extended mesh, the second rule's implied
edges and the layout are exactly those of the reader. Geometry: the refined blending functions span the old
surface when the refinement is nested (§15.7.2-§15.7.4: every old function is a combination of new ones,
(15.21)); the new homogeneous control points are then the exact solution of ``sum_j B~_j(s, t) P~_j =
sum_i B_i(s, t) P_i`` (15.23), found here by least squares on a set that is unisolvent for the piecewise
polynomials: a ``(p+1) x (q+1)`` grid of points in every cell of the common refinement of the old and new
elements. The residual is measured and must be at rounding level; while it is not, the points that the
violations of §15.7.5 name are added (:func:`_needed`), and when none is left the insertion is refused.
Grips whose knot vectors do not change keep their points.
"""
import numpy as np

from cagd_wb.core.tspline import tsm as tsmio
from cagd_wb.core.tspline.blend import basis_function
from cagd_wb.errors import DomainError, GeometryError, TopologyError

NAMES = ("EAST", "NORTH", "WEST", "SOUTH")


def _edge_at(ts, s, t):
    """``(link, d1, inward)``: the east or north link of the edge whose open segment holds (s, t), the knot
    interval from its start to (s, t), and for a boundary edge the direction (0..3) into the domain (else
    None)."""
    m = ts.mesh
    L = m.tsm.links
    s0, s1 = ts.domain()[0]
    tol = 1e-12 * max(1.0, abs(s0), abs(s1))
    for k, rec in enumerate(L):
        if rec is None or m.direction[k] not in (0, 1):
            continue
        u, w = rec[3], L[rec[1]][3]
        (su, tu), (sw, tw) = m.st[u], m.st[w]
        if m.direction[k] == 0:
            on, d1 = abs(t - tu) <= tol and su + tol < s < sw - tol, s - su
        else:
            on, d1 = abs(s - su) <= tol and tu + tol < t < tw - tol, t - tu
        if not on:
            continue
        if rec[4] in m.left_out or L[rec[2]][4] in m.left_out:
            raise GeometryError(f"inserted point ({s:g}, {t:g}) lies on an edge of a face left out (star point)")
        inward = None
        if rec[4] == -1 or L[rec[2]][4] == -1:
            inner = k if rec[4] != -1 else rec[2]
            inward = (m.direction[inner] + 1) % 4  # a face lies left of its links
        return k, float(d1), inward
    raise TopologyError(f"inserted point ({s:g}, {t:g}) is not on an edge of the T-mesh")


def _line(key, fields):
    return (key + " " + " ".join(str(x) for x in fields)).encode("ascii")


def _rewrite(tsm, changed, added):
    """TS0200 bytes of ``tsm`` with the records ``changed`` (``{(table, index): fields}``) replaced and the
    records ``added`` (``{key: [fields]}``) appended after the last record of their kind (so they take the
    next numbers; the grip map's ``gv``/``gvp`` lines count for ``0m``)."""
    by_record = {id(tsm.where[key]): (key[0], f) for key, f in changed.items()}
    last = {}
    for n, rec in enumerate(tsm.records):
        if rec.key in added and (rec.key != "0m" or rec.fields[:1] in (["gv"], ["gvp"], ["cg"])):
            last[rec.key] = n
    out = []
    for n, rec in enumerate(tsm.records):
        hit = by_record.get(id(rec))
        out.append(_line(*hit) if hit else rec.raw)
        for key, n_last in last.items():
            if n == n_last:
                out += [_line(key, f) for f in added[key]]
    return b"\n".join(out) + b"\n"


def split_edge(tsm, k, d1, direction, inward=None):
    """TS0200 bytes of ``tsm`` with the edge of link ``k`` (plane direction ``direction``) split at knot
    distance ``d1`` from its start by a new vertex (its prime grip at the origin, weight 1: the geometry phase
    sets it). On a boundary edge (``inward``: the direction into the domain) the new edge keeps the old one's
    ``ec`` condition, and with Bézier end conditions the vertex gets its compound grip: one more grip on the
    zero-interval line beside the boundary (``cg``, wedge of the inward direction; the ``v`` record's frame
    is the plane's)."""
    L = tsm.links
    prev_k, next_k, o, u, face_k, e, flag_k = L[k]
    prev_o, next_o, _, w, face_o, _, flag_o = L[o]
    d = tsm.edges[e][1]
    V, a, b, E = len(tsm.vertices), len(L), len(L) + 1, len(tsm.edges)
    # links (prev next opposite vertex face edge flag): k u->V, a V->w, o w->V, b V->u
    changed = {("l", k): (prev_k, a, b, u, face_k, e, flag_k), ("l", o): (prev_o, b, a, w, face_o, E, flag_o),
               ("e", e): (k, tsmio.fmt(d1))}
    nk, no = list(L[next_k]), list(L[next_o])
    nk[0], no[0] = a, b
    changed[("l", next_k)], changed[("l", next_o)] = tuple(nk), tuple(no)
    n = len(tsm.points)
    added = {"l": [(k, next_k, o, V, face_k, E, 1), (o, next_o, k, V, face_o, e, 1)],
             "e": [(a, tsmio.fmt(d - d1))], "v": [(a, NAMES[direction])], "0m": [("gvp", V)], "0g": [(0, 0, 0, 1)]}
    if inward is not None:
        cond = [c for c in tsm.edge_conditions if c is not None and c[0] == e]
        if cond:
            added["ec"] = [(E, cond[0][1])]
        if tsm.bezier_ends:
            dims = [int((1 + wedge) % 4 == inward) for wedge in range(4)]  # wedge 0 N, 1 W, 2 S, 3 E
            added["0m"] += [("gv", V), ("cg", V, 4, *dims, n + 1)]
            added["0g"].append((0, 0, 0, 1))
    return _rewrite(tsm, changed, added)


def _walk(L, first, last):
    """The links from ``first`` to ``last`` along ``next``."""
    out = [first]
    while out[-1] != last:
        out.append(L[out[-1]][1])
    return out


def split_face(tsm, kl, kr, interval):
    """TS0200 bytes of ``tsm`` with the face of links ``kl`` and ``kr`` (both in its loop, starting at the
    vertices on two opposite sides) cut by a new edge between their start vertices (knot interval
    ``interval``). The part of the loop that holds the face record's link keeps the face (so the layout,
seeded by that link, does not turn); the other part becomes a new face. Both
    start vertices become corners of both faces (flag 0)."""
    L = tsm.links
    f = L[kl][4]
    if tsm.faces[f][0] in _walk(L, kr, L[kl][0]):  # the face record's link (the layout's seed) stays put
        kl, kr = kr, kl
    x, y, E, F = len(L), len(L) + 1, len(tsm.edges), len(tsm.faces)
    pl, pr = L[kl][0], L[kr][0]
    vl, vr = L[kl][3], L[kr][3]
    rows = {k: list(L[k]) for k in (kl, kr, pl, pr)}
    rows[pr][1], rows[kl][0], rows[pl][1], rows[kr][0] = y, y, x, x
    rows[kl][6] = rows[kr][6] = 0
    for k in _walk(L, kr, pl):  # the new face's part of the loop
        rows.setdefault(k, list(L[k]))[4] = F
    changed = {("l", k): tuple(r) for k, r in rows.items()}
    added = {"l": [(pl, kr, y, vl, F, E, 0), (pr, kl, x, vr, f, E, 0)], "e": [(x, tsmio.fmt(interval))],
             "f": [(kr, tsm.faces[f][1])]}
    return _rewrite(tsm, changed, added)


def _face_at(ts, s, t):
    """The laid-out face whose open box holds (s, t), or None."""
    b = ts.mesh.face_boxes
    hit = np.nonzero((b[:, 0] < s) & (s < b[:, 1]) & (b[:, 2] < t) & (t < b[:, 3]))[0]
    return int(ts.mesh.face_ids[hit[0]]) if hit.size else None


def _loop_link_at(ts, f, s, t):
    """The link of face f's loop that starts at (s, t), or None."""
    for k in ts.mesh.loops[f]:
        if np.array_equal(ts.mesh.st[ts.tsm.links[k][3]], (s, t)):
            return k
    return None


def _cut_face(ts, f, s, t):
    """``ts`` with face f cut by the line ``t = const`` through (s, t) (its ends on f's left and right
    sides split first where no vertex is), and the vertex (s, t) on that line."""
    s0, s1 = (float(x) for x in ts.mesh.face_boxes[list(ts.mesh.face_ids).index(f)][:2])
    for side in (s0, s1):
        if _loop_link_at(ts, f, side, t) is None:
            ts = _split_at(ts, side, t)
    f = _face_at(ts, s, t)
    kl, kr = _loop_link_at(ts, f, s0, t), _loop_link_at(ts, f, s1, t)
    ts = type(ts)(tsmio.parse(split_face(ts.tsm, kl, kr, s1 - s0), ts.tsm.name))
    return _split_at(ts, s, t)


def _split_at(ts, s, t):
    """``ts`` with the edge through (s, t) split there (:func:`split_edge`), read again."""
    k, d1, inward = _edge_at(ts, s, t)
    return type(ts)(tsmio.parse(split_edge(ts.tsm, k, d1, ts.mesh.direction[k], inward), ts.tsm.name))


def _cells(old, new, f):
    """Element boxes of face f cut by the knot lines of both T-splines (a common refinement)."""
    box = new.mesh.face_boxes[f]
    su = np.union1d(*(x._face_lines(box)[0] for x in (old, new)))
    tu = np.union1d(*(x._face_lines(box)[1] for x in (old, new)))
    return [(su[i], su[i + 1], tu[j], tu[j + 1]) for i in range(su.size - 1) for j in range(tu.size - 1)]


def _samples(old, new):
    """A ``(p+1) x (q+1)`` grid of Chebyshev points inside every cell of every face: unisolvent for the
    polynomials of degree (p, q) on each cell, so agreement there is agreement of the piecewise surfaces."""
    p, q = new.degree
    xs = 0.5 - 0.5 * np.cos((2 * np.arange(p + 1) + 1) * np.pi / (2 * p + 2))
    ys = 0.5 - 0.5 * np.cos((2 * np.arange(q + 1) + 1) * np.pi / (2 * q + 2))
    S, T = [], []
    for f in range(len(new.mesh.face_boxes)):
        for s0, s1, t0, t1 in _cells(old, new, f):
            a, b = np.meshgrid(s0 + xs * (s1 - s0), t0 + ys * (t1 - t0), indexing="ij")
            S.append(a.ravel())
            T.append(b.ravel())
    return np.concatenate(S), np.concatenate(T)


def _basis(ts, grips, s, t):
    """``(N, len(grips))``: the blending functions (15.9) of the given grips at the points."""
    out = np.empty((s.size, len(grips)))
    for c, g in enumerate(grips):
        ks, kt = ts.local_knots(g)
        out[:, c] = basis_function(ks, s) * basis_function(kt, t)
    return out


def _solve(old, new, s, t):
    """New homogeneous grips: unchanged knot vectors keep theirs; the rest by least squares (15.23), with the
    largest residual relative to the largest homogeneous coordinate."""
    n_old = old.count
    hp = old.homogeneous()
    H = np.zeros((new.count, 4))
    H[:n_old] = hp
    same = [g for g in range(n_old) if old.used[g] and new.used[g]
            and all(np.array_equal(x, y) for x, y in zip(old.local_knots(g), new.local_knots(g)))]
    free = [g for g in range(new.count) if new.used[g] and g not in set(same)]
    target = _basis(old, [g for g in range(n_old) if old.used[g]], s, t) @ hp[old.used]
    rhs = target - _basis(new, same, s, t) @ hp[same]
    A = _basis(new, free, s, t)
    X, *_ = np.linalg.lstsq(A, rhs, rcond=None)
    H[free] = X
    scale = float(np.abs(hp[old.used]).max())
    return H, float(np.abs(A @ X - rhs).max()) / scale


def _missing(vec, rule):
    """Knots of ``rule`` strictly inside ``vec``'s span that ``vec`` lacks (counted with multiplicity)."""
    rest = list(vec)
    out = []
    for x in rule:
        if vec[0] < x < vec[-1]:
            if x in rest:
                rest.remove(x)
            else:
                out.append(x)
    return out


def _pieces(vec, extra):
    """The knot vectors (length ``len(vec)``) of the pieces of a B-spline over ``vec`` refined by ``extra``
    ((15.14)-(15.17): each piece a window of the refined vector)."""
    full = sorted(list(vec) + list(extra))
    n = len(vec)
    return [tuple(full[i:i + n]) for i in range(len(full) - n + 1)]


def _resolve(piece, rule, at, out, depth=0):
    """Follow one piece ``(s_vector, t_vector)`` (extended coordinates) of an old function down to the new
    mesh: split it where Rule 1 at its centre has knots it lacks (Violation 1, (15.14)-(15.17)); a centre
    without a grip, or a knot of the piece that Rule 1 there lacks (Violation 2), names a point to add."""
    h = len(piece[0]) // 2
    c = (piece[0][h], piece[1][h])
    g = at.get(c)
    if g is None:
        out.add(c)
        return
    rs, rt = rule[g]
    if (rs, rt) == piece or depth > 8:
        return
    ms, mt = _missing(piece[0], rs), _missing(piece[1], rt)
    if ms or mt:
        for ps in _pieces(piece[0], ms):
            for pt in _pieces(piece[1], mt):
                _resolve((ps, pt), rule, at, out, depth + 1)
        return
    out.update((x, c[1]) for x in _missing(rs, piece[0]))
    out.update((c[0], y) for y in _missing(rt, piece[1]))


def _needed(old, new):
    """Points (knot values) that the refinement still needs (§15.7.5): every old function whose Rule-1
    vectors changed is followed down the new mesh (:func:`_resolve`); points inside a zero-interval block
    (offset not 0) cannot be added and are left out."""
    rule_old, rule = old.rule1.extended_vectors(), new.rule1.extended_vectors()
    at = {c: g for g, c in new.rule1.coords.items()}
    out = set()
    for g, piece in rule_old.items():
        if rule.get(g) != piece:
            _resolve(piece, rule, at, out)
    return {(S[0], T[0]) for S, T in out if S[1] == 0 and T[1] == 0}


def _grown(ts, points):
    """``ts`` with every point inserted as a vertex: on an interior edge the edge is split; inside a face
    the face is cut by the line ``t = const`` through it first. New grips at the origin."""
    new = ts
    for s, t in points:
        s, t = float(s), float(t)
        if any(np.array_equal(x, (s, t)) for x in new.mesh.st.values()):
            continue  # a vertex already
        f = _face_at(new, s, t)
        if f is not None:
            new = _cut_face(new, f, s, t)
            continue
        new = _split_at(new, s, t)
    return new


MAX_ROUNDS = 32  # rounds of added points before the refinement gives up


def insert(ts, points):
    """``ts`` refined to hold a control point at each knot coordinate ``(s, t)`` (each on an interior edge),
    with the surface unchanged. Rounds of §15.7.5: the points are inserted and the new grips solved by
    (15.23); while the residual says the refined space does not hold the old surface, the points that the
    violations name (:func:`_needed`) are added too. :class:`GeometryError` when a needed point is on no
    interior edge (it would need a new edge across a face) or after ``MAX_ROUNDS`` rounds. Residual bound:
    ``64 * 2n`` roundings relative (two sums of n = (p+1)(q+1) products each, old and new surface)."""
    pts = [tuple(float(x) for x in p) for p in np.asarray(points, dtype=float).reshape(-1, 2)]
    for s, t in pts:
        if not ts.rule1.inside(s, t):
            raise DomainError(f"inserted point ({s:g}, {t:g}) lies outside every face")
    n = (ts.degree[0] + 1) * (ts.degree[1] + 1)
    bound = 64 * 2 * n * np.finfo(float).eps
    for _ in range(MAX_ROUNDS):
        grown = _grown(ts, pts)
        S, T = _samples(ts, grown)
        H, res = _solve(ts, grown, S, T)
        if res <= bound:
            return _with_grips(grown, H)
        more = sorted(_needed(ts, grown) - set(pts))
        if not more:
            break
        pts += more
    raise GeometryError(f"inserting {pts[0]} would change the surface (residual {res:.3g} > {bound:.3g}): the "
                        f"refined T-spline space does not contain the old one after adding {len(pts) - 1} points")


def _with_grips(grown, H):
    w = H[:, 3].copy()
    w[~grown.used] = 1.0
    if np.any(w[grown.used] <= 0):
        raise GeometryError("the refinement gives a grip weight <= 0")
    return grown.with_points(np.where(grown.used[:, None], H[:, :3] / w[:, None], grown.control_points), w)

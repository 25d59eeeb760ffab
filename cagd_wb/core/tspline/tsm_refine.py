"""Local refinement of a T-spline read from TS0200 (:class:`.general.GeneralTSpline`): a control point
inserted on an interior edge, the surface unchanged.

Topology: the edge's two links are split at the new vertex (a new edge, two new links, a ``v`` record and a
prime grip ``0m gvp``); the new file is read again, so Rule 1 (§15.7.1) in the extended mesh, the second
rule's implied edges and the layout are exactly those of the reader. Geometry: the refined blending
functions span the old surface when the refinement is nested (§15.7.2-§15.7.4: every old function is a
combination of new ones, (15.21)); the new homogeneous control points are then the exact solution of
``sum_j B~_j(s, t) P~_j = sum_i B_i(s, t) P_i`` (15.23), found here by least squares on a set that is
unisolvent for the piecewise polynomials: a ``(p+1) x (q+1)`` grid of points in every cell of the common
refinement of the old and new elements. The residual is measured and must be at rounding level (else the
refined space does not hold the old surface, and the insertion is refused); grips whose knot vectors do not
change keep their points.
"""
import numpy as np

from cagd_wb.core.tspline import tsm as tsmio
from cagd_wb.core.tspline.blend import basis_function
from cagd_wb.errors import DomainError, GeometryError, TopologyError

NAMES = ("EAST", "NORTH", "WEST", "SOUTH")


def _edge_at(ts, s, t):
    """``(link, d1)``: the east or north link of the interior edge whose open segment holds (s, t), and the
    knot interval from its start to (s, t)."""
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
        if rec[4] == -1 or L[rec[2]][4] == -1:
            raise GeometryError(f"inserted point ({s:g}, {t:g}) lies on a boundary edge; only interior edges are "
                                "refined here (a boundary vertex would need its Bézier end-condition grips)")
        if rec[4] in m.left_out or L[rec[2]][4] in m.left_out:
            raise GeometryError(f"inserted point ({s:g}, {t:g}) lies on an edge of a face left out (star point)")
        return k, float(d1)
    raise TopologyError(f"inserted point ({s:g}, {t:g}) is not on an edge of the T-mesh")


def _line(key, fields):
    return (key + " " + " ".join(str(x) for x in fields)).encode("ascii")


def split_edge(tsm, k, d1, direction):
    """TS0200 bytes of ``tsm`` with the edge of link ``k`` split at knot distance ``d1`` from its start by a
    new vertex (its prime grip at the origin, weight 1: the geometry phase sets it)."""
    L = tsm.links
    prev_k, next_k, o, u, face_k, e, flag_k = L[k]
    prev_o, next_o, _, w, face_o, _, flag_o = L[o]
    d = tsm.edges[e][1]
    V, a, b, E = len(tsm.vertices), len(L), len(L) + 1, len(tsm.edges)
    # links (prev next opposite vertex face edge flag): k u->V, a V->w, o w->V, b V->u
    changed = {("l", k): (prev_k, a, b, u, face_k, e, flag_k), ("l", o): (prev_o, b, a, w, face_o, E, flag_o),
               ("l", next_k): None, ("l", next_o): None, ("e", e): (k, tsmio.fmt(d1))}
    nk, no = list(L[next_k]), list(L[next_o])
    nk[0], no[0] = a, b
    changed[("l", next_k)], changed[("l", next_o)] = tuple(nk), tuple(no)
    added = {"l": [(k, next_k, o, V, face_k, E, 1), (o, next_o, k, V, face_o, e, 1)],
             "e": [(a, tsmio.fmt(d - d1))], "v": [(a, NAMES[direction])], "0m": [("gvp", V)], "0g": [(0, 0, 0, 1)]}
    by_record = {id(tsm.where[key]): (key[0], f) for key, f in changed.items()}
    last = {}
    for n, rec in enumerate(tsm.records):
        if rec.key in added and (rec.key != "0m" or rec.fields[:1] in (["gv"], ["gvp"])):
            last[rec.key] = n
    out = []
    for n, rec in enumerate(tsm.records):
        hit = by_record.get(id(rec))
        out.append(_line(*hit) if hit else rec.raw)
        for key, n_last in last.items():
            if n == n_last:
                out += [_line(key, f) for f in added[key]]
    return b"\n".join(out) + b"\n"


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
    """``ts`` with every point (on an interior edge) inserted as a vertex; new grips at the origin."""
    new = ts
    for s, t in points:
        k, d1 = _edge_at(new, float(s), float(t))
        new = type(ts)(tsmio.parse(split_edge(new.tsm, k, d1, new.mesh.direction[k]), ts.tsm.name))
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

"""The order of work of :func:`intersections`, the general two-curve intersector.

(1) Bit-equal exact points (shared ends, interpolated control points) are answers as they are; (2) coincident
pieces (:mod:`.overlaps`); (3) the chosen method finds candidates on the similarity-normalized pieces
(:mod:`.clip`, :mod:`.subdivision`, :mod:`.interval_method`, :mod:`.implicit`), which
:func:`~.newton.finish` polishes and classifies; (4) crossings are polished again on the original control
points with the compensated residual (:mod:`.exact`), and a hit at an end of either piece whose end lies on the
other curve gets the end's exact parameter; (5) every tangency gets its order of contact (:mod:`.contact`).

Public names: :class:`Intersections`, :func:`intersections`, :func:`intersect`, ``METHODS``, ``CLIP_CHUNK``,
``SNAP_WIDTH``.
"""
import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.intersect.clip import MAX_TASKS, clip_delta, clip_engine
from cagd_wb.core.intersect.contact import contact_order
from cagd_wb.core.intersect.curves import (as_curve, box_meet, evaluate, exact_points, normalize, normalize_stack,
                                           normalizer, span)
from cagd_wb.core.intersect.exact import polish_on_end, polish_stack, residual_norm
from cagd_wb.core.intersect.implicit import implicit_candidates
from cagd_wb.core.intersect.interval_method import interval_subdivision
from cagd_wb.core.intersect.layout import sine, to_stack
from cagd_wb.core.intersect.newton import newton, newton_all
from cagd_wb.core.intersect.tangency import finish
from cagd_wb.core.intersect.overlaps import drop_in_overlaps, join_ranges, piece_overlaps, sub_ranges
from cagd_wb.core.intersect.pairs import box_pairs, maybe_overlapping, piece_boxes
from cagd_wb.core.intersect.subdivision import subdivision
from cagd_wb.core.roots import EPS
from cagd_wb.core.validate import as_count, as_tolerance
from cagd_wb.errors import GeometryError

__all__ = ["Intersections", "intersections", "intersect", "METHODS", "CLIP_CHUNK", "SNAP_WIDTH"]

METHODS = ("clip", "subdivision", "interval", "implicit")
#: Piece pairs clipped together in one run of the engine (bounds the live sub-pairs at this many times max_tasks).
CLIP_CHUNK = 256
#: Parameter distance from a piece end within which a hit is tried on the end itself.
SNAP_WIDTH = 1e-6


class Intersections:
    """The full answer of :func:`intersections`, parameters in the input curves' own parametrization.

    - ``params (k, 2)``: ``(s, t)`` of each isolated common point, sorted by s; ``points (k, 2)`` on curve 1.
    - ``contact (k,)``: the order of contact, 0 for a transversal crossing, k >= 1 where the curves touch with
      k matching derivatives (an intersection of multiplicity k + 1, §7.1); ``tangent`` is ``contact >= 1``.
    - ``exact (k,)``: True where the answer is an input, not a computation: a shared end or interpolated
      control point (bit-equal), or an end of one curve that lies on the other (that parameter is the end's).
    - ``accuracy (k,)``: the stated error bound of the parameters: 0 for exact ones, 4 ULP for crossings,
      ``eps^(1/(k+1))`` (the conditioning limit of a contact of order k) for tangencies.
    - ``overlaps``: ``[((s0, s1), (t0, t1))]`` where the curves coincide (t0 belongs to s0); their ends are not
      repeated in ``params``.
    """

    def __init__(self, params, points, contact, overlaps, exact=None, accuracy=None):
        self.params, self.points, self.overlaps = params, points, overlaps
        self.contact = np.asarray(contact, dtype=int)
        self.tangent = self.contact >= 1
        k = self.params.shape[0]
        self.exact = np.zeros(k, dtype=bool) if exact is None else np.asarray(exact, dtype=bool)
        self.accuracy = np.zeros(k) if accuracy is None else np.asarray(accuracy, dtype=float)

    def __len__(self):
        return self.params.shape[0]

    def __repr__(self):
        return (f"Intersections({len(self)} points, {int(self.tangent.sum())} tangent, {int(self.exact.sum())} "
                f"exact, {len(self.overlaps)} overlaps)")


# --- candidates of the piece pairs ----------------------------------------------------------------------
def _pair_candidates(P, Q, method, max_tasks):
    """``(s, t, regions)``: candidate parameters of one normalized piece pair, and the contact regions that the
    method found on the way (clipping, subdivision, interval), ``[(s, t, s_a, s_b, t_a, t_b)]``."""
    if method == "clip" or method == "implicit":
        if method == "implicit":
            s, t, on_curve = implicit_candidates(P, Q)
            if not on_curve:
                return s, t, []
        # (implicit: not caught as an overlap, the same algebraic curve on disjoint pieces; clipping decides)
        regions = []
        _, s, t, _ = clip_engine(to_stack(P[None]), to_stack(Q[None]), max_tasks=max_tasks, regions=regions)
        return s, t, [r[1:] for r in regions]
    regions = []
    if method == "subdivision":
        s, t = subdivision(P, Q, max_tasks=max_tasks, regions=regions)
    else:
        s, t = interval_subdivision(P, Q, max_tasks=max_tasks, regions=regions)
    return s, t, [r[1:] for r in regions]


def _all_candidates(pairs, method, max_tasks):
    """:func:`_pair_candidates` of every ``(P, Q)`` of ``pairs``, in order. Bézier clipping runs the pairs of one
    shape and one rounding margin as one stack (the engine works pair by pair inside the stack, so each pair's
    candidates and contact regions are those of a run on its own)."""
    if method != "clip":
        return [_pair_candidates(P, Q, method, max_tasks) for P, Q in pairs]
    out = [None] * len(pairs)
    groups = {}
    shapes = {}
    for k, (P, Q) in enumerate(pairs):
        shapes.setdefault((P.shape, Q.shape), []).append(k)
    for (sp, sq), members in shapes.items():
        deltas = clip_delta(to_stack([pairs[k][0] for k in members]), to_stack([pairs[k][1] for k in members]))
        for k, delta in zip(members, deltas.tolist()):
            groups.setdefault((sp, sq, delta), []).append(k)
    for (_, _, delta), members in groups.items():
        for c in range(0, len(members), CLIP_CHUNK):
            idx = members[c:c + CLIP_CHUNK]
            regions = []
            P = to_stack([pairs[k][0] for k in idx])
            Q = to_stack([pairs[k][1] for k in idx])
            pid, s, t, _ = clip_engine(P, Q, max_tasks=max_tasks, regions=regions, delta=delta)
            for m, k in enumerate(idx):
                mine = pid == m
                out[k] = (s[mine], t[mine], [r[1:] for r in regions if r[0] == m])
    return out


def _jobs(A, B, HA, HB, tol):
    """The piece pairs to intersect and the coincident ranges found on the way: ``(jobs, ovl)``; a job is
    ``(piece of curve 1, piece of curve 2, sub-piece of curve 1's piece, its range u0, u1)``.

    Only piece pairs whose control-point boxes meet (sort and sweep), and the coincident-piece search only where
    two piece ends lie near the other piece's hull (:mod:`cagd_wb.core.intersect.pairs`)."""
    ia, ib = box_pairs(*piece_boxes(HA), *piece_boxes(HB), 1e-9)
    search = maybe_overlapping(HA[ia], HB[ib], tol)
    jobs, ovl = [], []
    for i, j, look in zip(ia.tolist(), ib.tolist(), search.tolist()):
        hp, a0, a1 = A[i]
        hq, b0, b1 = B[j]
        local_ovl = piece_overlaps(hp, hq, tol) if look else []
        for (sa, sb), (ta, tb) in local_ovl:
            ovl.append([_at(a0, a1, sa), _at(a0, a1, sb), _at(b0, b1, ta), _at(b0, b1, tb)])
        if not local_ovl:
            jobs.append((i, j, hp, 0.0, 1.0))
            continue
        for u, v in sub_ranges([o[0] for o in local_ovl]):
            hs = bn.segment(hp, u, v)
            if box_meet(hs, hq, 1e-9):
                jobs.append((i, j, hs, u, v))
    return jobs, ovl


def intersections(c1, c2, method="clip", tol=1e-9, max_tasks=MAX_TASKS):
    """All intersections of two planar curves, with contact orders, exact flags and coincident ranges.

    ``tol`` is the distance (relative to the size of the curves) under which points count as common.
    The order of work is the module's (:mod:`cagd_wb.core.intersect.pipeline`).
    """
    if method not in METHODS:
        raise GeometryError(f"unknown intersection method {method!r}; use one of {', '.join(METHODS)}")
    tol = as_tolerance(tol, "tol")
    max_tasks = as_count(max_tasks, "max_tasks", minimum=1)
    A0 = as_curve(c1, "curve 1")
    B0 = as_curve(c2, "curve 2")
    centre, r = normalizer(A0, B0)
    HA = normalize_stack(np.stack([h for h, *_ in A0]), centre, r)
    HB = normalize_stack(np.stack([h for h, *_ in B0]), centre, r)
    A = [(h, a, b) for h, (_, a, b, _) in zip(HA, A0)]
    B = [(h, a, b) for h, (_, a, b, _) in zip(HB, B0)]
    res_tol = max(tol, 1e-12)
    rows = _exact_rows(c1, c2)  # (s, t, contact, exact)
    jobs, ovl = _jobs(A, B, HA, HB, tol)
    found = _all_candidates([(hs, B[j][0]) for _, j, hs, _, _ in jobs], method, max_tasks)
    polished = newton_all([(hs, B[j][0], s, t) for (_, j, hs, _, _), (s, t, _) in zip(jobs, found)])
    done = []  # (job, s, t, contact order) with the crossings polished below, all pairs as one stack
    for k, ((i, j, hs, u0, u1), (s, t, regions), nw) in enumerate(zip(jobs, found, polished)):
        s, t, tan = finish(hs, B[j][0], s, t, res_tol, regions=regions, polished=nw)
        s = u0 + (u1 - u0) * s
        if s.size:
            done.append((k, s, t, _contact_orders(A[i][0], B[j][0], s, t, tan)))
    _polish_crossings([(A0[jobs[k][0]][0], B0[jobs[k][1]][0], s, t, order == 0) for k, s, t, order in done])
    for k, s, t, order in done:
        i, j = jobs[k][0], jobs[k][1]
        (_, a0, a1), (_, b0, b1) = A[i], B[j]
        for si, ti, ki, ex in zip(*_snap_all(A0[i][0], B0[j][0], s, t, order)):
            rows.append((_at(a0, a1, si), _at(b0, b1, ti), ki, ex))
    return _answer(rows, join_ranges(ovl), c1, c2)


def _answer(rows, ovl, c1, c2):
    """The :class:`Intersections` of the rows ``(s, t, contact, exact)`` and the joined overlap ranges."""
    arr = np.array(rows, dtype=float).reshape(-1, 4)
    arr = drop_in_overlaps(arr, ovl, c1, c2)
    arr = _dedupe(arr, c1, c2)
    params = arr[:, :2]
    contact = arr[:, 2].astype(int)
    exact = arr[:, 3].astype(bool)
    points = evaluate(c1, params[:, 0]) if len(arr) else np.zeros((0, 2))
    accuracy = np.where(exact, 0.0, np.where(contact >= 1, EPS ** (1.0 / (contact + 1.0)),
                                             4 * np.spacing(np.abs(params).max(axis=1, initial=0.0))))
    return Intersections(params, points, contact, [((a, b), (c, d)) for a, b, c, d in ovl], exact, accuracy)


def _at(a0, a1, u):
    """The global parameter of the local ``u`` on a piece over ``[a0, a1]``; the ends map exactly."""
    if u == 0.0:
        return float(a0)
    if u == 1.0:
        return float(a1)
    return float(a0 + (a1 - a0) * u)


# --- exact points, contact orders, polishing, end snapping ------------------------------------------------
def _exact_rows(c1, c2):
    """Rows ``(s, t, contact, True)`` for the bit-equal exact points of the two curves (see :func:`exact_points`).

    Their contact order is measured where the curves leave the point; a shared end of two edges of a smooth
    wire is a tangency (contact >= 1)."""
    rows = []
    for u, p in exact_points(c1):
        for v, q in exact_points(c2):
            if p[0] == q[0] and p[1] == q[1]:
                rows.append((u, v, _contact_at(c1, c2, u, v), True))
    return rows


def _contact_at(c1, c2, u, v):
    """Contact order of the curves at their common point ``c1(u) = c2(v)`` (global parameters)."""
    A, B = as_curve(c1, "curve 1"), as_curve(c2, "curve 2")
    centre, r = normalizer(A, B)

    def piece(pieces, x):
        for h, a, b, _ in pieces:
            if a <= x <= b:
                return normalize(h, centre, r), (0.0 if x == a else 1.0 if x == b else (x - a) / (b - a))
        h, a, b, _ = pieces[-1]
        return normalize(h, centre, r), 1.0
    hp, s = piece(A, u)
    hq, t = piece(B, v)
    _, _, _, dx, dy = newton(to_stack(hp[None]), to_stack(hq[None]), np.array([s]), np.array([t]), steps=0)
    return contact_order(hp, hq, s, t) if sine(dx, dy)[0] <= 1e-4 else 0


def _contact_orders(hp, hq, s, t, tan):
    """The order of contact of each candidate of one piece pair (normalized pieces): 0 where not tangent, and
    a near-parallel candidate with one root in its disc is a (very shallow) crossing too."""
    return np.array([contact_order(hp, hq, float(si), float(ti)) if g else 0 for si, ti, g in zip(s, t, tan)],
                    dtype=int)


def _polish_crossings(items):
    """Compensated Newton polishing (:func:`~cagd_wb.core.intersect.exact.polish_stack`) of the crossings of
    every ``(ho, hr, s, t, cross)`` of ``items`` at once, in place: ``ho``, ``hr`` are the pieces' original
    homogeneous control points (unnormalized, so that no rounding of the normalization enters)."""
    items = [it for it in items if it[4].any()]
    if not items:
        return
    H1 = np.concatenate([np.broadcast_to(ho, (int(c.sum()),) + ho.shape) for ho, _, _, _, c in items])
    H2 = np.concatenate([np.broadcast_to(hr, (int(c.sum()),) + hr.shape) for _, hr, _, _, c in items])
    group = np.concatenate([np.full(int(c.sum()), g) for g, (*_, c) in enumerate(items)])
    s, t = polish_stack(H1, H2, np.concatenate([it[2][it[4]] for it in items]),
                        np.concatenate([it[3][it[4]] for it in items]), group)
    for g, (_, _, si, ti, c) in enumerate(items):
        mine = group == g
        si[c], ti[c] = s[mine], t[mine]


def _snap_all(ho, hr, s, t, order):
    """Final answers of one piece pair: ``(s, t, contact, exact)`` lists in the pieces' local parameters, each
    hit next to a piece end tried on the end (:func:`_snap_to_ends`)."""
    out_s, out_t, out_k, out_e = [], [], [], []
    for i in range(s.size):
        si, ti, ex = _snap_to_ends(ho, hr, float(s[i]), float(t[i]))
        out_s.append(si), out_t.append(ti), out_k.append(int(order[i])), out_e.append(ex)
    return out_s, out_t, out_k, out_e


def _snap_to_ends(ho, hr, s, t):
    """``(s, t, exact)``: a hit next to an end of either piece moves onto the end when that end lies on the other
    curve to rounding (the compensated distance at the end, with the other parameter re-solved, is at most a
    few rounding units of the point's size and the parameter's ULP times the speed)."""
    for which in (0, 1):
        u = s if which == 0 else t
        for end in (0.0, 1.0):
            if abs(u - end) > SNAP_WIDTH:
                continue
            h_end, h_other = (ho, hr) if which == 0 else (hr, ho)
            v, dist = polish_on_end(h_end, h_other, end, t if which == 0 else s)
            here = residual_norm(ho, hr, np.array([s]), np.array([t]))[0]
            size = float(np.abs(h_end[:, :2] / h_end[:, 2:]).max() + np.abs(h_other[:, :2] / h_other[:, 2:]).max())
            speed = float(np.abs(np.diff(h_other[:, :2] / h_other[:, 2:], axis=0)).max()) * h_other.shape[0]
            if dist <= max(here, 4 * EPS * size + 2 * np.spacing(max(abs(v), 1e-300)) * speed):
                return (end, v, True) if which == 0 else (v, end, True)
    return s, t, False


def _dedupe(arr, c1, c2):
    """Merge rows ``(s, t, contact, exact)`` found twice (shared piece ends, split points, exact points found
    again by the method): an exact row wins, the highest contact order stays; sorted by s."""
    if arr.shape[0] == 0:
        return arr
    arr = arr[np.lexsort((-arr[:, 3], arr[:, 1], arr[:, 0]))]
    span1, span2 = span(c1), span(c2)
    keep = []
    for i in range(arr.shape[0]):
        for j in keep:
            near = 1e-5 if (arr[i, 2] or arr[j, 2]) else 1e-9
            if abs(arr[i, 0] - arr[j, 0]) <= near * span1 and abs(arr[i, 1] - arr[j, 1]) <= near * span2:
                if arr[i, 3] and not arr[j, 3]:
                    arr[j, :2], arr[j, 3] = arr[i, :2], 1.0
                arr[j, 2] = max(arr[j, 2], arr[i, 2])
                break
        else:
            keep.append(i)
    out = arr[keep]
    return out[np.lexsort((out[:, 1], out[:, 0]))]


def intersect(c1, c2, method="clip", tol=1e-9, max_tasks=MAX_TASKS):
    """``(k, 2)`` array of ``(s, t)`` with ``c1(s) = c2(t)``, sorted by s (ch. 7).

    ``method`` is ``"clip"`` (§7.7), ``"subdivision"`` (§7.5), ``"interval"`` (§7.6) or ``"implicit"`` (§7.4,
    curve 1 of degree <= 5). A tangency appears once; for coincident curves the ends of the shared piece appear.
    More than ``max_tasks`` live sub-problems raise :class:`ConvergenceError`.
    """
    return intersections(c1, c2, method, tol, max_tasks).params

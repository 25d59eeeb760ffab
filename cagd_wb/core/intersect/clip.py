"""Bézier clipping with fat lines (§7.7), the careful engine behind :func:`~cagd_wb.core.intersect.intersections`.

Each curve is clipped to the part whose explicit distance curve (7.10) has its convex hull inside the other
curve's fat line (7.6), parallel and perpendicular to its chord (§7.7.4); rational curves are clipped against
each bounding line separately with weighted distances (§7.7.6); a clip that removes less than 20 % splits the
longer curve (§7.7.5). The engine is vectorized over every live pair of sub-curves (stacks of the package's
layout, :mod:`.layout`), and a pair's work does not depend on what else is in the stack. Around tangencies,
where clipping stalls, contact regions are found and cut out of the boxes (:mod:`.tangency`, shared by every
method; ``clip_delta``, ``CONTACT_WIDTH`` and ``CONTACT_GAP`` are re-exported from there).

Public names: :func:`clip_engine`, :func:`clip_range`, ``MAX_TASKS``, ``MAX_ROUNDS``, ``PTOL``.
"""
import numpy as np

from cagd_wb.core.intersect.layout import at_most_one, halves, segment
from cagd_wb.core.intersect.newton import newton
from cagd_wb.core.intersect.tangency import (CONTACT_GAP, CONTACT_WIDTH, clip_delta, contact_regions,
                                             cut_regions)
from cagd_wb.core.roots import hull_clip
from cagd_wb.errors import ConvergenceError

__all__ = ["clip_engine", "clip_range", "clip_delta", "MAX_TASKS", "MAX_ROUNDS", "PTOL", "CONTACT_WIDTH",
           "CONTACT_GAP"]

#: Work bound: live sub-curve pairs per curve pair before a ConvergenceError (or, in batch, the careful path).
MAX_TASKS = 4000
#: Rounds of clipping (or levels of subdivision) before a ConvergenceError.
MAX_ROUNDS = 400
#: Parameter width at which clipping hands a box to Newton's method.
PTOL = 1e-8
#: Largest cone half-width of the one-crossing shortcut (:func:`~.layout.at_most_one`) of this engine.
SHORTCUT_CONE = 0.5
def _chord_directions(bc):
    """Unit chord directions (2, K) of the Cartesian stack ``bc``; closed or nearly closed pieces (the chord's
    direction means little) use the farthest control point from the first, degenerate ones the x axis."""
    K = bc.shape[2]
    b0 = bc[:, 0]
    d = bc[:, -1] - b0
    ln = np.hypot(d[0], d[1])
    rel = bc - b0[:, None]
    ext = np.abs(rel).max(axis=(0, 1))
    weak = ln <= 1e-3 * ext
    if weak.any():
        far = np.argmax(rel[0] ** 2 + rel[1] ** 2, axis=0)
        dd = bc[:, far, np.arange(K)] - b0
        d = np.where(weak, dd, d)
        ln = np.hypot(d[0], d[1])
    ok = ln > 0
    return np.where(ok, d / np.where(ok, ln, 1.0), np.array([[1.0], [0.0]]))


def clip_range(A, B, delta):
    """The range of u on each curve of the homogeneous stack A that can meet the fat lines (§7.7.1, §7.7.4)
    of the stack B: ``(lo, hi, ok)``.

    Distances of A's homogeneous control points to a line are ``w_i (a x_i + b y_i + c)`` (§7.7.6); the part of
    A outside the band ``dmin <= d <= dmax`` is cut off line by line with :func:`~cagd_wb.core.roots.hull_clip`.
    """
    K = A.shape[2]
    bc = B[:2] / B[2:3]
    b0 = bc[:, 0]
    d = _chord_directions(bc)
    W = A[2]
    rows = []
    for a, b in ((-d[1], d[0]), (d[0], d[1])):
        db = (bc[0] - b0[0]) * a + (bc[1] - b0[1]) * b
        dmin = db.min(axis=0) - delta
        dmax = db.max(axis=0) + delta
        e = (A[0] - b0[0] * W) * a + (A[1] - b0[1] * W) * b
        rows.append(e - dmax * W)  # <= 0 inside
        rows.append(dmin * W - e)  # <= 0 inside
    lo, hi = hull_clip(np.concatenate(rows, axis=1).T)
    lo = lo.reshape(-1, K).max(axis=0)
    hi = hi.reshape(-1, K).min(axis=0)
    return np.clip(lo, 0.0, 1.0), np.clip(hi, 0.0, 1.0), lo <= hi


# --- the engine -------------------------------------------------------------------------------------------
class _Live:
    """The live sub-pairs of the engine: pair index, sub-curves (stacks), parameter boxes, and the share of
    each curve the last clip kept (``kp``, ``kq``)."""
    FIELDS = ("pid", "cp", "cq", "s0", "s1", "t0", "t1", "kp", "kq")

    def __init__(self, pid, cp, cq, s0, s1, t0, t1):
        self.pid, self.cp, self.cq, self.s0, self.s1, self.t0, self.t1 = pid, cp, cq, s0, s1, t0, t1
        self.kp = self.kq = None

    @property
    def size(self):
        return self.pid.size

    def take(self, mask):
        for name in self.FIELDS:
            x = getattr(self, name)
            if x is not None:
                setattr(self, name, x[..., mask])


class _Hits:
    def __init__(self):
        self.p, self.s, self.t = [], [], []

    def add(self, p, s, t):
        self.p.append(p), self.s.append(s), self.t.append(t)

    def arrays(self):
        def cat(xs, dt=float):
            return np.concatenate(xs) if xs else np.zeros(0, dtype=dt)
        return cat(self.p, int), cat(self.s), cat(self.t)


def clip_engine(P, Q, ptol=PTOL, max_tasks=MAX_TASKS, max_rounds=MAX_ROUNDS, raise_on_work=True, regions=None,
                delta=None):
    """Bézier clipping of the pairs ``(P[..., k], Q[..., k])`` (homogeneous stacks of normalized curves).

    Returns ``(pair, s, t, hard)``: candidate boxes' centres (local parameters on [0, 1]) and a boolean array
    of the pairs that exceeded the work bound (only when ``raise_on_work`` is False). With a list ``regions``,
    stalled boxes are searched for tangencies (:func:`contact_regions`) and each contact region found is
    appended as ``(pair, s, t, s_a, s_b, t_a, t_b)`` and cut out of the pair's boxes. ``delta`` (the fat lines'
    rounding margin) defaults to :func:`clip_delta` of the whole stack.
    """
    K = P.shape[2]
    if delta is None:
        delta = float(clip_delta(P, Q).max())
    live = _Live(np.arange(K), P.copy(), Q.copy(), np.zeros(K), np.ones(K), np.zeros(K), np.ones(K))
    hits = _Hits()
    hard = np.zeros(K, dtype=bool)
    for _ in range(max_rounds):
        if live.size == 0 or not _clip_both(live, delta):
            break
        _shortcut(live, hits)
        done = (live.s1 - live.s0 <= ptol) & (live.t1 - live.t0 <= ptol)
        if done.any():
            hits.add(live.pid[done], 0.5 * (live.s0[done] + live.s1[done]), 0.5 * (live.t0[done] + live.t1[done]))
            live.take(~done)
        # §7.7.5: a clip that keeps more than 80 % of both curves means several intersections: split.
        split = (live.kp > 0.8) & (live.kq > 0.8)
        if regions is not None and ((live.kp > 0.5) | (live.kq > 0.5)).any():
            split = _cut_contacts(P, Q, live, split, delta, regions)
        if split.any():
            _split(live, split)
            over = np.bincount(live.pid, minlength=K) > max_tasks
            if over.any():
                if raise_on_work:
                    raise ConvergenceError(f"Bézier clipping exceeded its work bound of {max_tasks} live sub-curve "
                                           "pairs (coincident pieces or a cluster of intersections?)")
                hard |= over
                live.take(~over[live.pid])
    else:
        if live.size:
            if raise_on_work:
                raise ConvergenceError(f"Bézier clipping did not converge in {max_rounds} rounds")
            hard[live.pid] = True
    return hits.arrays() + (hard,)


#: The fields of a side of the sub-pairs: (clipped curve, other curve, its box, the share kept).
_SIDES = (("cp", "cq", "s0", "s1", "kp"), ("cq", "cp", "t0", "t1", "kq"))


def _clip_both(live, delta):
    """One round's clips: P to Q's fat lines, then Q to the clipped P's. False when no sub-pair is left."""
    for mine, other, lo, hi, kept in _SIDES:
        a, b, ok = clip_range(getattr(live, mine), getattr(live, other), delta)
        if not ok.all():
            live.take(ok)
            a, b = a[ok], b[ok]
        setattr(live, kept, b - a)
        setattr(live, mine, segment(getattr(live, mine), a, b))
        u0, u1 = getattr(live, lo), getattr(live, hi)
        setattr(live, lo, u0 + (u1 - u0) * a)
        setattr(live, hi, u0 + (u1 - u0) * b)
        if live.size == 0:
            return False
    return True


def _shortcut(live, hits):
    """A sub-pair whose tangent cones cannot be parallel meets at most once: Newton finishes it."""
    if not live.size:
        return
    poly = np.all(live.cp[2] == 1.0, axis=0) & np.all(live.cq[2] == 1.0, axis=0)
    one = poly & at_most_one(live.cp, live.cq, SHORTCUT_CONE)
    if not one.any():
        return
    idx = np.flatnonzero(one)
    half = np.full(idx.size, 0.5)
    u, v, res, _, _ = newton(live.cp[:, :, idx], live.cq[:, :, idx], half, half, steps=2)
    hit = res <= 1e-13
    if hit.any():
        h = idx[hit]
        hits.add(live.pid[h], live.s0[h] + (live.s1[h] - live.s0[h]) * u[hit],
                 live.t0[h] + (live.t1[h] - live.t0[h]) * v[hit])
        keep = np.ones(live.size, dtype=bool)
        keep[h] = False
        live.take(keep)


def _split(live, split):
    """Halve the longer curve of every sub-pair in ``split`` (§7.7.5)."""
    pid, cp, cq, s0, s1, t0, t1 = (live.pid, live.cp, live.cq, live.s0, live.s1, live.t0, live.t1)
    sp = split & ((s1 - s0) >= (t1 - t0))
    sq = split & ~sp
    keep = ~split
    cols = [(pid[keep], cp[..., keep], cq[..., keep], s0[keep], s1[keep], t0[keep], t1[keep])]
    if sp.any():
        lft, rgt = halves(cp[..., sp])
        m = 0.5 * (s0[sp] + s1[sp])
        cols.append((pid[sp], lft, cq[..., sp], s0[sp], m, t0[sp], t1[sp]))
        cols.append((pid[sp], rgt, cq[..., sp], m, s1[sp], t0[sp], t1[sp]))
    if sq.any():
        lft, rgt = halves(cq[..., sq])
        m = 0.5 * (t0[sq] + t1[sq])
        cols.append((pid[sq], cp[..., sq], lft, s0[sq], s1[sq], t0[sq], m))
        cols.append((pid[sq], cp[..., sq], rgt, s0[sq], s1[sq], m, t1[sq]))
    live.pid, live.cp, live.cq, live.s0, live.s1, live.t0, live.t1 = (
        np.concatenate([c[i] for c in cols], axis=-1) for i in range(7))
    live.kp = live.kq = None


def _cut_contacts(P, Q, live, split, delta, regions):
    """A tangency: clipping stalls where the curves stay within rounding of each other (a width of about
    eps^(1/(k+1)) for contact order k), and halving there multiplies sub-pairs. Find the contact point on the
    tangency system, report it, and cut its contact region out of every live box of that pair. Returns the
    split flags of the boxes after the cuts."""
    cand = (np.maximum(live.kp, live.kq) > 0.5) & (live.s1 - live.s0 <= CONTACT_WIDTH) & \
        (live.t1 - live.t0 <= CONTACT_WIDTH)
    if not cand.any():
        return split
    idx = np.flatnonzero(cand)
    found = contact_regions(P, Q, live.pid[idx], live.s0[idx], live.s1[idx], live.t0[idx], live.t1[idx], delta,
                            regions)
    if not found:
        return split
    regions.extend(found)
    # src: where each box after the cuts comes from (-1: a new one)
    pid, s0, s1, t0, t1, src = cut_regions(live.pid, live.s0, live.s1, live.t0, live.t1, found)
    # Every box of a pair that was cut is segmented anew from the pair's curves and resumes by halving next
    # round (its clip ratios are unknown); the other pairs of the stack go on as they were, so a pair's work
    # does not depend on what else is in the stack.
    redo = np.isin(pid, [f[0] for f in found])
    old = src[~redo]
    ncp = np.empty(live.cp.shape[:2] + (pid.size,))
    ncq = np.empty(live.cq.shape[:2] + (pid.size,))
    ncp[..., ~redo], ncq[..., ~redo] = live.cp[..., old], live.cq[..., old]
    ncp[..., redo] = segment(P[..., pid[redo]], s0[redo], s1[redo])
    ncq[..., redo] = segment(Q[..., pid[redo]], t0[redo], t1[redo])
    live.pid, live.cp, live.cq, live.s0, live.s1, live.t0, live.t1 = pid, ncp, ncq, s0, s1, t0, t1
    live.kp = live.kq = None
    nsplit = np.zeros(pid.size, dtype=bool)
    nsplit[~redo] = split[old]
    return nsplit



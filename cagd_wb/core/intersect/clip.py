"""Bézier clipping with fat lines (§7.7), the careful engine behind :func:`~cagd_wb.core.intersect.intersections`.

Each curve is clipped to the part whose explicit distance curve (7.10) has its convex hull inside the other
curve's fat line (7.6), parallel and perpendicular to its chord (§7.7.4); rational curves are clipped against
each bounding line separately with weighted distances (§7.7.6); a clip that removes less than 20 % splits the
longer curve (§7.7.5). The engine is vectorized over every live pair of sub-curves (stacks of the package's
layout, :mod:`.layout`), and a pair's work does not depend on what else is in the stack. Around tangencies,
where clipping stalls, contact regions are found and cut out of the boxes (:func:`contact_regions`).

Public names: :func:`clip_engine`, :func:`clip_range`, :func:`clip_delta`, :func:`contact_regions`,
``MAX_TASKS``, ``MAX_ROUNDS``, ``PTOL``, ``CONTACT_WIDTH``, ``CONTACT_GAP``.
"""
import math

import numpy as np

from cagd_wb.core.intersect.layout import at_most_one, evaluate_d1, halves, segment
from cagd_wb.core.intersect.newton import newton, tangent_points
from cagd_wb.core.roots import EPS, hull_clip
from cagd_wb.errors import ConvergenceError

__all__ = ["clip_engine", "clip_range", "clip_delta", "contact_regions", "MAX_TASKS", "MAX_ROUNDS", "PTOL"]

#: Work bound: live sub-curve pairs per curve pair before a ConvergenceError (or, in batch, the careful path).
MAX_TASKS = 4000
#: Rounds of clipping (or levels of subdivision) before a ConvergenceError.
MAX_ROUNDS = 400
#: Parameter width at which clipping hands a box to Newton's method.
PTOL = 1e-8
#: Largest cone half-width of the one-crossing shortcut (:func:`~.layout.at_most_one`) of this engine.
SHORTCUT_CONE = 0.5
#: Parameter width below which a stalled sub-pair is searched for a tangency.
CONTACT_WIDTH = 0.125
#: Distance (unit-box units) that the curves reach on both sides of a cut-out contact region: far above the
#: fat lines' rounding margin, so that the boxes around the region separate in a few rounds of clipping.
CONTACT_GAP = 1e-7


def clip_delta(P, Q):
    """The rounding margin of the fat lines of each pair of the homogeneous stacks: 64 eps times the size (at
    least 1)."""
    size = np.maximum(np.abs(P[:2] / P[2:]).max(axis=(0, 1)), np.abs(Q[:2] / Q[2:]).max(axis=(0, 1)))
    return 64 * EPS * np.maximum(1.0, size)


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
    appended as ``(pair, s, t, rho_s, rho_t)`` and cut out of the pair's boxes. ``delta`` (the fat lines'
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
    src = np.arange(live.size)  # where each box after the cuts comes from (-1: a new one)
    boxes = (live.pid, live.s0, live.s1, live.t0, live.t1, src)
    for k, sc, tc, rs, rt in found:
        regions.append((k, sc, tc, rs, rt))
        boxes = _cut_box(*boxes, k, sc - rs, sc + rs, tc - rt, tc + rt)
    pid, s0, s1, t0, t1, src = boxes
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


def _cut_box(pid, s0, s1, t0, t1, src, k, a, b, c, d):
    """Remove the rectangle ``[a, b] x [c, d]`` from every box of pair k: a box S x T meeting it becomes
    ``(S minus [a, b]) x T`` and ``(S within [a, b]) x (T minus [c, d])`` (up to four boxes). ``src`` follows
    the boxes kept (the new ones get -1)."""
    hit = (pid == k) & (s0 < b) & (s1 > a) & (t0 < d) & (t1 > c)
    if not hit.any():
        return pid, s0, s1, t0, t1, src
    rows = [(pid[~hit], s0[~hit], s1[~hit], t0[~hit], t1[~hit], src[~hit])]
    for i in np.flatnonzero(hit):
        pieces = []
        if s0[i] < a:
            pieces.append((s0[i], min(s1[i], a), t0[i], t1[i]))
        if s1[i] > b:
            pieces.append((max(s0[i], b), s1[i], t0[i], t1[i]))
        ma, mb = max(s0[i], a), min(s1[i], b)
        if mb > ma:
            if t0[i] < c:
                pieces.append((ma, mb, t0[i], min(t1[i], c)))
            if t1[i] > d:
                pieces.append((ma, mb, max(t0[i], d), t1[i]))
        for x in pieces:
            rows.append((np.array([k]),) + tuple(np.array([v]) for v in x) + (np.array([-1]),))
    return tuple(np.concatenate([r[j] for r in rows]) for j in range(6))


# --- contact regions (tangencies) -------------------------------------------------------------------------
#: Grid of parameter offsets on which the distance between the curves is sampled around a contact point.
_OFFSETS = np.logspace(-10, 0, 201)


def _gaps(A, B, u, v, sign_v):
    """Distances (2, H) from ``A(u + h)`` and ``A(u - h)`` to the curve B (homogeneous ``(3, n+1)``), h on
    ``_OFFSETS`` (NaN off [0, 1]); foot points by projection, starting from ``v`` moved along with A."""
    hs = _OFFSETS
    out = np.full((2, hs.size), np.nan)
    Ak = np.broadcast_to(A[:, :, None], A.shape + (hs.size,))
    Bk = np.broadcast_to(B[:, :, None], B.shape + (hs.size,))
    _, dp0, _ = evaluate_d1(A[:, :, None], np.array([u]))
    _, dq0, _ = evaluate_d1(B[:, :, None], np.array([v]))
    ratio = np.hypot(*dp0[:, 0]) / max(np.hypot(*dq0[:, 0]), 1e-300)
    for side, sg in enumerate((1.0, -1.0)):
        uu = u + sg * hs
        inside = (uu >= 0.0) & (uu <= 1.0)
        if not inside.any():
            continue
        p, _, _ = evaluate_d1(Ak, np.clip(uu, 0.0, 1.0))
        vv = np.clip(v + sg * sign_v * hs * ratio, 0.0, 1.0)
        for _ in range(10):
            q, dq, _ = evaluate_d1(Bk, vv)
            r = p - q
            vv = np.clip(vv + (r[0] * dq[0] + r[1] * dq[1]) / np.maximum(dq[0] * dq[0] + dq[1] * dq[1], 1e-300),
                         0.0, 1.0)
        q, _, _ = evaluate_d1(Bk, vv)
        out[side] = np.where(inside, np.hypot(*(p - q)), np.nan)
    return out


def _first_above(d, gap, floor=0.0):
    """Offset at which a sampled distance first reaches ``gap`` (0 where that side does not exist, the last
    offset if never), or where it first falls back to half its running maximum above ``floor`` (a second
    contact lies beyond: the region ends at the hump between them)."""
    ok = np.isfinite(d)
    if not ok.any():
        return 0.0
    top = 0.0
    for j in np.flatnonzero(ok):
        if d[j] >= gap:
            return float(_OFFSETS[j])
        if top > floor and d[j] < 0.5 * top:
            return float(_OFFSETS[j - 1])
        top = max(top, d[j])
    return float(_OFFSETS[np.flatnonzero(ok)[-1]])


def _level_offset(d, level):
    """Offset where the sampled distance first reaches ``level``, interpolated linearly in (log h, log d) between
    the grid points around it (d grows like h^(k+1) there); 0 where the side does not exist."""
    ok = np.isfinite(d)
    if not ok.any():
        return 0.0
    k = np.flatnonzero(ok & (d >= level))
    if k.size == 0:
        return float(_OFFSETS[np.flatnonzero(ok)[-1]])
    j = int(k[0])
    if j == 0 or not ok[j - 1] or d[j - 1] <= 0:
        return float(_OFFSETS[j])
    la, lb = math.log(d[j - 1]), math.log(d[j])
    ha, hb = math.log(_OFFSETS[j - 1]), math.log(_OFFSETS[j])
    w = (math.log(level) - la) / (lb - la) if lb > la else 1.0
    return float(math.exp(ha + w * (hb - ha)))


def contact_regions(P, Q, pid, s0, s1, t0, t1, delta, known=()):
    """Tangencies in the stalled boxes of the pairs ``(P[..., pid], Q[..., pid])``: ``[(pair, s, t, rho_s,
    rho_t)]``, one per contact region.

    The tangency system (:func:`~.newton.tangent_points`) locates a point of the region; since a contact of
    order k is only determined to eps^(1/(k+1)), the point is then centred in the parameter range where the
    curves stay within ``100 delta`` of each other (on each curve separately: both ends of that range move by
    the same amount when the distance grows like |u|^(k+1) on both sides), and the region cut out reaches to
    where the curves are ``CONTACT_GAP`` apart, so that the rest separates by clipping in a few rounds. Points
    inside a region already known are the same contact."""
    s, t, res, sin = tangent_points(P[..., pid], Q[..., pid], 0.5 * (s0 + s1), 0.5 * (t0 + t1))
    ws, wt = s1 - s0, t1 - t0
    inside = (s >= s0 - ws) & (s <= s1 + ws) & (t >= t0 - wt) & (t <= t1 + wt)
    ok = inside & (res <= 1e3 * delta) & (sin <= 1e-6)
    regions = []
    for i in np.flatnonzero(ok):
        k = int(pid[i])
        if any(r[0] == k and abs(r[1] - s[i]) <= r[3] and abs(r[2] - t[i]) <= r[4] for r in list(known) + regions):
            continue
        regions.append((k,) + _region(P[..., k], Q[..., k], float(s[i]), float(t[i]), delta))
    return regions


def _region(A, B, si, ti, delta):
    """``(s, t, rho_s, rho_t)``: the contact point at ``(si, ti)`` centred in its region, and the region's
    half-widths (see :func:`contact_regions`)."""
    _, dx, _ = evaluate_d1(A[:, :, None], np.array([si]))
    _, dy, _ = evaluate_d1(B[:, :, None], np.array([ti]))
    sign = 1.0 if float(dx[:, 0] @ dy[:, 0]) >= 0 else -1.0
    dp = _gaps(A, B, si, ti, sign)
    dq = _gaps(B, A, ti, si, sign)
    near = 100 * delta
    sc = min(max(si + 0.5 * (_level_offset(dp[0], near) - _level_offset(dp[1], near)), 0.0), 1.0)
    tc = min(max(ti + 0.5 * (_level_offset(dq[0], near) - _level_offset(dq[1], near)), 0.0), 1.0)
    gap = max(CONTACT_GAP, 1e4 * delta)
    rs = max(_first_above(dp[0], gap, near), _first_above(dp[1], gap, near))
    rt = max(_first_above(dq[0], gap, near), _first_above(dq[1], gap, near))
    return sc, tc, rs, rt


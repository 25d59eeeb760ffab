"""The batch engine: Bézier clipping (§7.7) of many curve pairs at once, the pairs as numpy's fast axis.

First (:mod:`.split`) every curve is split into ``SPLIT_PIECES`` pieces, the piece pairs that cannot meet are
dropped and those that meet once are finished by Newton's method, for ``SPLIT_LEVELS`` levels; then the
clipping engine (:func:`batch_engine`) takes the few piece pairs left. In the engine
Both curves of every pair live in one stack ``S = [A | B]`` of the package's layout (:mod:`.layout`),
``(d, n+1, 2K)``: a round clips every curve to its partner's fat line (7.6) with the O(n) fan clip of §7.7.8,
segments it, lets Newton's method finish every sub-pair whose hodograph cones show that it meets at most once,
and halves the longer curve where a clip kept more than 80 % (§7.7.5). Polynomial pairs use the tight fat lines
of degree 2 and 3 (Sederberg and Nishita 1990); rational pairs the homogeneous stacks ``(w x, w y, w)`` with
weighted distances (§7.7.6). Pairs with a tangency, a coincident piece or a work overflow take the careful path
of :func:`~cagd_wb.core.intersect.intersections`.

Public names: :func:`intersect_batch`, :func:`batch_engine`, :func:`clip_to`, ``CONE_LIMIT`` (of :mod:`.layout`),
``MONOTONE_DEGREE``, ``SPLIT_DEGREE``, ``SPLIT_PIECES``, ``SPLIT_LEVELS``, ``SCREEN_STEPS``.
"""

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.intersect.clip import MAX_ROUNDS, PTOL
from cagd_wb.core.intersect.curves import MAX_INTERSECT_DEGREE, check_degree
from cagd_wb.core.intersect.layout import (CONE_LIMIT, at_most_one, fan_clip, fat_lines, halves, segment, sine,
                                           to_stack)
from cagd_wb.core.intersect.newton import TANGENT_TOL, newton
from cagd_wb.core.intersect.pipeline import intersect
from cagd_wb.core.intersect.split import monotone_pieces, split_phase, uniform_pieces
from cagd_wb.core.roots import EPS
from cagd_wb.core.validate import as_array, as_tolerance, as_weights
from cagd_wb.errors import DegreeError, GeometryError

__all__ = ["intersect_batch", "batch_engine", "clip_to", "CONE_LIMIT", "MONOTONE_DEGREE", "SPLIT_DEGREE",
           "SPLIT_PIECES", "SPLIT_LEVELS", "SCREEN_STEPS"]

#: Degree from which the first phase splits curves at their x and y extrema (:func:`~.split.monotone_pieces`)
#: instead of into equal pieces. On the bench pairs (degrees 3-10) the equal split with the screen is faster
#: (no root finding), so the monotone split is opt-in (``intersect_batch(..., monotone=True)``).
MONOTONE_DEGREE = MAX_INTERSECT_DEGREE + 1
#: Degree from which the batch first splits every curve into ``SPLIT_PIECES`` pieces of equal parameter length
#: (one constant matrix product) and screens the piece pairs (:mod:`.split`) before clipping: measured on the
#: bench pairs, it pays from degree 2 on (lines are clipped at once).
SPLIT_DEGREE = 2
SPLIT_PIECES = 6
#: Levels of splitting and screening before the clipping engine (the first into SPLIT_PIECES, then halves).
SPLIT_LEVELS = 3
#: Newton steps of the screen (from the chords' crossing).
SCREEN_STEPS = 4


def clip_to(T, L, delta):
    """``lo, hi, ok`` of every curve of the stack T inside the fat line of the matching curve of L: the
    distances of T's control points to L's chord are an explicit curve (7.10), clipped by one fan (§7.7.8)
    against both bounding lines; ``ok`` False where no part of T can lie in the fat line."""
    if T.shape[0] == 3:
        # Homogeneous stacks (w x, w y, w) of rational curves: L's fat line from its Cartesian control points with
        # the plain band (the tight cubic factors hold for polynomial distance curves only), and T's distances
        # weighted, w_i (a x_i + b y_i + c - dmax) <= 0 inside, which has the sign of the rational distance
        # curve (§7.7.6, weights > 0).
        a, b, c, dmin, dmax = fat_lines(L[:2] / L[2:3], delta, tight=False)
        d = a * T[0] + b * T[1] + c * T[2]
        rows = np.concatenate([d - dmax * T[2], dmin * T[2] - d], axis=1)
    else:
        a, b, c, dmin, dmax = fat_lines(L, delta)
        d = a * T[0] + b * T[1] + c
        rows = np.concatenate([d - dmax, dmin - d], axis=1)  # <= 0 inside
    J = T.shape[2]
    lo, hi = fan_clip(rows)
    some = (rows <= 0).any(axis=0)
    lo = np.maximum(np.maximum(lo[:J], lo[J:]), 0.0)
    hi = np.minimum(np.minimum(hi[:J], hi[J:]), 1.0)
    return lo, hi, (lo <= hi) & some[:J] & some[J:]


def _apply_clip(S, lo, hi, lo0, hi0, skip=None):
    """Segment the curves of S to their clips ``[lo, hi]`` and map the parameter boxes ``[lo0, hi0]``; the
    columns in ``skip`` stay as they are (their pair is split next, §7.7.5: the de Casteljau work of a clip
    that keeps more than 80 % is better spent on the halves). Returns ``S, lo0, hi0``."""
    if skip is not None and skip.any():
        lo, hi = np.where(skip, 0.0, lo), np.where(skip, 1.0, hi)
        cols = np.flatnonzero(~skip)
        if cols.size:
            S = S.copy()
            S[:, :, cols] = segment(S[:, :, cols], lo[cols], hi[cols], skip_ends=True)
    else:
        S = segment(S, lo, hi, skip_ends=True)
    w = hi0 - lo0
    return S, lo0 + w * lo, lo0 + w * hi


# --- the engine -------------------------------------------------------------------------------------------
class _Pairs:
    """The live sub-pairs: pair index ``pid`` (K,), the stack ``S = [A | B]`` (d, n+1, 2K) and the parameter
    boxes ``lo0``, ``hi0`` (2K,) = ``[s0 | t0]``, ``[s1 | t1]``."""

    def __init__(self, pid, S, lo0, hi0):
        self.pid, self.S, self.lo0, self.hi0 = pid, S, lo0, hi0

    @property
    def K(self):
        return self.pid.size

    def take(self, keep, *more):
        """Keep the sub-pairs in ``keep`` (K,); ``more`` are (2K,) arrays filtered alike (returned)."""
        both = np.concatenate([keep, keep])
        self.pid, self.S, self.lo0, self.hi0 = self.pid[keep], self.S[:, :, both], self.lo0[both], self.hi0[both]
        return tuple(x[both] for x in more)


def _round_simultaneous(st, delta):
    """Both curves of every sub-pair clipped at once against the partners' fat lines from the start of the
    round (one pass of numpy calls for all curves). Returns the share of each curve kept (2K,), or None."""
    K = st.K
    lo, hi, ok = clip_to(st.S, np.concatenate([st.S[:, :, K:], st.S[:, :, :K]], axis=2), delta)
    ok = ok[:K] & ok[K:]
    if not ok.all():
        lo, hi = st.take(ok, lo, hi)
        K = st.K
        if K == 0:
            return None
    kept = hi - lo
    weak = (kept[:K] > 0.8) & (kept[K:] > 0.8)
    st.S, st.lo0, st.hi0 = _apply_clip(st.S, lo, hi, st.lo0, st.hi0, np.concatenate([weak, weak]))
    return kept


def _round_sequential(st, delta):
    """A clipped first, then B against A's clipped fat line (fewer rounds for wavy high-degree curves)."""
    K = st.K
    la, ha, ok = clip_to(st.S[:, :, :K], st.S[:, :, K:], delta)
    if not ok.all():
        la, ha = la[ok], ha[ok]
        st.take(ok)
        K = st.K
        if K == 0:
            return None
    A, l0, h0 = _apply_clip(st.S[:, :, :K], la, ha, st.lo0[:K], st.hi0[:K])
    B, m0, g0, kp = st.S[:, :, K:], st.lo0[K:], st.hi0[K:], ha - la
    lb, hb, ok = clip_to(B, A, delta)
    if not ok.all():
        st.pid, A, B, l0, h0, m0, g0, kp, lb, hb = (x[..., ok] for x in (st.pid, A, B, l0, h0, m0, g0, kp, lb, hb))
        K = st.K
        if K == 0:
            return None
    weak = (kp > 0.8) & (hb - lb > 0.8)
    B, m0, g0 = _apply_clip(B, lb, hb, m0, g0, weak)
    st.S = np.concatenate([A, B], axis=2)
    st.lo0, st.hi0 = np.concatenate([l0, m0]), np.concatenate([h0, g0])
    return np.concatenate([kp, np.where(weak, 1.0, hb - lb)])


def _one_crossing(st, rational, newton_steps, hits):
    """Newton's method on the sub-pairs that meet at most once (:func:`~.layout.at_most_one`, the cones of the
    tangents of rational curves for homogeneous stacks); hits it finds inside their sub-pair are the one.
    Returns the keep flags (K,) or None (nothing finished)."""
    K = st.K
    one = at_most_one(st.S[:, :, :K], st.S[:, :, K:], CONE_LIMIT, rational)
    if not one.any():
        return None
    idx = np.flatnonzero(one)
    half = np.full(idx.size, 0.5)
    uu, vv, res, _, _ = newton(st.S[:, :, idx], st.S[:, :, idx + K], half, half, newton_steps, inside=False)
    hit = (res <= 1e-13) & (uu >= -1e-9) & (uu <= 1 + 1e-9) & (vv >= -1e-9) & (vv <= 1 + 1e-9)
    if not hit.any():
        return None
    h = idx[hit]
    lo0, hi0 = st.lo0, st.hi0
    hits.add(st.pid[h], lo0[h] + (hi0[h] - lo0[h]) * uu[hit], lo0[h + K] + (hi0[h + K] - lo0[h + K]) * vv[hit],
             np.ones(h.size, dtype=bool))
    keep = np.ones(K, dtype=bool)
    keep[h] = False
    return keep


def _split_pairs(st, kept, width):
    """Halve the longer curve of every sub-pair whose clips both kept more than 80 % (§7.7.5)."""
    K = st.K
    split = (kept[:K] > 0.8) & (kept[K:] > 0.8)
    if not split.any():
        return False
    sp = split & (width[:K] >= width[K:])
    sq = split & ~sp
    rest = ~split
    pid, A, B = st.pid, st.S[:, :, :K], st.S[:, :, K:]
    la, ha, lb, hb = st.lo0[:K], st.hi0[:K], st.lo0[K:], st.hi0[K:]
    blocks = [(pid[rest], A[:, :, rest], B[:, :, rest], la[rest], ha[rest], lb[rest], hb[rest])]
    if sp.any():
        lft, rgt = halves(A[:, :, sp])
        m = 0.5 * (la[sp] + ha[sp])
        other = B[:, :, sp]
        blocks.append((pid[sp], lft, other, la[sp], m, lb[sp], hb[sp]))
        blocks.append((pid[sp], rgt, other, m, ha[sp], lb[sp], hb[sp]))
    if sq.any():
        lft, rgt = halves(B[:, :, sq])
        m = 0.5 * (lb[sq] + hb[sq])
        other = A[:, :, sq]
        blocks.append((pid[sq], other, lft, la[sq], ha[sq], lb[sq], m))
        blocks.append((pid[sq], other, rgt, la[sq], ha[sq], m, hb[sq]))
    st.pid = np.concatenate([x[0] for x in blocks])
    st.S = np.concatenate([x[1] for x in blocks] + [x[2] for x in blocks], axis=2)
    st.lo0 = np.concatenate([x[3] for x in blocks] + [x[5] for x in blocks])
    st.hi0 = np.concatenate([x[4] for x in blocks] + [x[6] for x in blocks])
    return True


class _BatchHits:
    def __init__(self):
        self.p, self.s, self.t, self.c = [], [], [], []

    def add(self, p, s, t, c):
        self.p.append(p), self.s.append(s), self.t.append(t), self.c.append(c)

    def arrays(self):
        def cat(xs, dt=float):
            return np.concatenate(xs) if xs else np.zeros(0, dtype=dt)
        return cat(self.p, int), cat(self.s), cat(self.t), cat(self.c, bool)


def batch_engine(C1, C2, ptol=PTOL, max_tasks=64, max_rounds=MAX_ROUNDS, newton_steps=4, simultaneous=None):
    """Bézier clipping (§7.7) of the pairs ``(C1[..., k], C2[..., k])``, stacks (2 or 3, n+1, K) of one degree
    (raise the lower one first).

    A round clips with :func:`_round_simultaneous` (the default up to degree 3) or :func:`_round_sequential`;
    Newton's method then finishes every sub-pair that can meet at most once (accepted only when it converges
    inside the sub-pair); boxes narrower than ``ptol`` are candidates; where the clips kept more than 80 %
    the longer curve is split (§7.7.5).
    Returns ``(pair, s, t, converged, hard)``: hits and candidates (``converged`` False: a box centre that
    still needs polishing) and the pairs that exceeded ``max_tasks`` live sub-pairs or ``max_rounds``.
    """
    K = C1.shape[2]
    rational = C1.shape[0] == 3
    if simultaneous is None:
        simultaneous = C1.shape[1] <= 4
    delta = 64 * EPS * max(1.0, float(np.abs(C1).max(initial=0.0)),
                           float(np.abs(C2).max(initial=0.0)))
    st = _Pairs(np.arange(K), np.concatenate([C1, C2], axis=2), np.zeros(2 * K), np.ones(2 * K))
    hits = _BatchHits()
    hard = np.zeros(K, dtype=bool)
    for _ in range(max_rounds):
        if st.K == 0:
            break
        kept = (_round_simultaneous if simultaneous else _round_sequential)(st, delta)
        if kept is None:
            break
        K = st.K
        keep = _one_crossing(st, rational, newton_steps, hits)
        width = st.hi0 - st.lo0
        done = (width[:K] <= ptol) & (width[K:] <= ptol)
        if keep is not None:
            done &= keep
        if done.any():
            mid = 0.5 * (st.lo0 + st.hi0)
            hits.add(st.pid[done], mid[:K][done], mid[K:][done], np.zeros(int(done.sum()), dtype=bool))
            keep = ~done if keep is None else keep & ~done
        if keep is not None:
            kept, width = st.take(keep, kept, width)
        if _split_pairs(st, kept, width):
            over = np.bincount(st.pid, minlength=hard.size) > max_tasks
            if over.any():
                hard |= over
                st.take(~over[st.pid])
    else:
        hard[st.pid] = True
    return hits.arrays() + (hard,)


def _split_engine(E1, E2, split):
    """:func:`~.split.split_phase`, then :func:`batch_engine` on the piece pairs left; parameters mapped back to
    the whole curves. Returns what :func:`batch_engine` returns, per curve pair."""
    K = E1.shape[2]
    (hp, hs, ht), (A, B, owner, a0, a1, b0, b1) = split_phase(E1, E2, split, SPLIT_LEVELS, SCREEN_STEPS)
    pid, s, t, conv, hard_pieces = batch_engine(A, B)
    hard = np.zeros(K, dtype=bool)
    hard[owner[hard_pieces]] = True
    return (np.concatenate([hp, owner[pid]]), np.concatenate([hs, a0[pid] + (a1[pid] - a0[pid]) * s]),
            np.concatenate([ht, b0[pid] + (b1[pid] - b0[pid]) * t]),
            np.concatenate([np.ones(hp.size, dtype=bool), conv]), hard)


# --- the batch form ---------------------------------------------------------------------------------------
def _check_batch(P, Q):
    if P.ndim != 3 or Q.ndim != 3 or P.shape[0] != Q.shape[0] or P.shape[2] != 2 or Q.shape[2] != 2:
        raise GeometryError(f"intersect_batch takes (N, n+1, 2) and (N, m+1, 2) arrays, got {P.shape}, {Q.shape}")
    if P.shape[1] < 2 or Q.shape[1] < 2:
        raise DegreeError("every curve needs degree >= 1")
    check_degree(P.shape[1] - 1, "P")
    check_degree(Q.shape[1] - 1, "Q")


def _normalized(P, Q):
    """Per-pair similarity normalization (parameters unchanged) into the unit box: stacks ``(2, n+1, N)``
    whose last axis is contiguous (reductions over the control points of (N, n+1, 2) arrays are many times
    slower). Zero-length curves raise GeometryError."""
    T1, T2 = to_stack(P), to_stack(Q)
    lo1, hi1, lo2, hi2 = T1.min(axis=1), T1.max(axis=1), T2.min(axis=1), T2.max(axis=1)
    lo, hi = np.minimum(lo1, lo2), np.maximum(hi1, hi2)
    centre = 0.5 * (lo + hi)
    rad = np.maximum(0.5 * (hi - lo).max(axis=0), 1e-300)
    for name, lo_, hi_ in (("P", lo1, hi1), ("Q", lo2, hi2)):
        degenerate = (hi_ - lo_).max(axis=0) <= 1e-14 * rad
        if degenerate.any():
            raise GeometryError(f"{name}[{int(np.argmax(degenerate))}] is degenerate: a zero-length curve (all "
                                "control points coincide)")
    return (T1 - centre[:, None]) / rad, (T2 - centre[:, None]) / rad


def _same_degree(E1, E2):
    """Raise the lower degree of two stacks to the higher one (degree elevation, §2.4, exact up to rounding):
    the engine keeps both curves in one stack."""
    n, m = E1.shape[1] - 1, E2.shape[1] - 1
    if n < m:
        E1 = np.einsum("ij,djk->dik", bn.elevation_matrix(n, m - n), E1)
    elif m < n:
        E2 = np.einsum("ij,djk->dik", bn.elevation_matrix(m, n - m), E2)
    return E1, E2


def _polynomial_hits(C1, C2, monotone):
    """Polynomial pairs: the engine on Cartesian stacks with the tight cubic fat lines and the O(n) clip of
    §7.7.8; hits Newton finished inside a one-crossing sub-pair need no polish. ``(pid, s, t, res, sin, hard)``."""
    E1, E2 = _same_degree(C1, C2)
    if monotone:
        pid, s, t, conv, hard = _split_engine(E1, E2, monotone_pieces)
    elif E1.shape[1] - 1 >= SPLIT_DEGREE:
        pid, s, t, conv, hard = _split_engine(E1, E2, lambda C: uniform_pieces(C, SPLIT_PIECES))
    else:
        pid, s, t, conv, hard = batch_engine(E1, E2)
    if (~conv).any():
        k = np.flatnonzero(~conv)
        s[k], t[k], _, _, _ = newton(C1[:, :, pid[k]], C2[:, :, pid[k]], s[k], t[k], 3, inside=False)
    # One more step for every hit (from a residual <= 1e-13 it reaches rounding level); hits a hair off
    # [0, 1] (an intersection at an end) are put on it and evaluated again.
    s, t, res, dx, dy = newton(C1[:, :, pid], C2[:, :, pid], s, t, 1, inside=False)
    off = (s < 0) | (s > 1) | (t < 0) | (t > 1)
    if off.any():
        k = np.flatnonzero(off)
        s[k], t[k] = np.minimum(np.maximum(s[k], 0.0), 1.0), np.minimum(np.maximum(t[k], 0.0), 1.0)
        _, _, res[k], dx[:, k], dy[:, k] = newton(C1[:, :, pid[k]], C2[:, :, pid[k]], s[k], t[k], 0, inside=False)
    return pid, s, t, res, sine(dx, dy), hard


def _rational_hits(C1, C2, w1, w2):
    """Rational pairs: the same engine on homogeneous stacks (3, n+1, K) (weighted distances to the plain fat
    line, §7.7.6); every candidate box is polished by Newton on the rational curves."""
    H1 = np.concatenate([C1 * w1.T[None], w1.T[None]], axis=0)
    H2 = np.concatenate([C2 * w2.T[None], w2.T[None]], axis=0)
    E1, E2 = _same_degree(H1, H2)
    if E1.shape[1] - 1 >= SPLIT_DEGREE:
        pid, s, t, _, hard = _split_engine(E1, E2, lambda C: uniform_pieces(C, SPLIT_PIECES))
    else:
        pid, s, t, _, hard = batch_engine(E1, E2)
    s, t, res, dx, dy = newton(H1[:, :, pid], H2[:, :, pid], s, t, steps=4)
    return pid, s, t, res, sine(dx, dy), hard


def intersect_batch(P, Q, wP=None, wQ=None, tol=1e-9, monotone=None):
    """Intersections of many pairs at once: ``P`` (N, n+1, 2) and ``Q`` (N, m+1, 2) control points.

    Returns ``(pair, params)``: ``pair`` (K,) the index of the pair, ``params`` (K, 2) the ``(s, t)`` values on
    [0, 1], sorted by pair then s. Bézier clipping runs on all pairs together (one numpy operation serves every
    live sub-problem); pairs with a tangency, a coincident piece or a work overflow take the careful path of
    :func:`~cagd_wb.core.intersect.intersections`.
    """
    P = as_array(P, "P")
    Q = as_array(Q, "Q")
    tol = as_tolerance(tol, "tol")
    _check_batch(P, Q)
    N = P.shape[0]
    if N == 0:
        return np.zeros(0, dtype=int), np.zeros((0, 2))
    w1 = np.ones(P.shape[:2]) if wP is None else as_weights(wP, P.shape[:2], "wP")
    w2 = np.ones(Q.shape[:2]) if wQ is None else as_weights(wQ, Q.shape[:2], "wQ")
    C1, C2 = _normalized(P, Q)
    if monotone is None:
        monotone = max(P.shape[1], Q.shape[1]) - 1 >= MONOTONE_DEGREE
    if wP is None and wQ is None:
        pid, s, t, res, sin, hard = _polynomial_hits(C1, C2, monotone)
    else:
        pid, s, t, res, sin, hard = _rational_hits(C1, C2, w1, w2)
    good = res <= max(tol, 1e-12)
    pid, s, t, sin = pid[good], s[good], t[good], sin[good]
    hard[pid[sin <= TANGENT_TOL]] = True
    keep = ~hard[pid]
    pid, s, t = pid[keep], s[keep], t[keep]
    order = np.lexsort((t, s, pid))
    pid, s, t = pid[order], s[order], t[order]
    if pid.size > 1:
        dup = (pid[1:] == pid[:-1]) & (np.abs(s[1:] - s[:-1]) <= 1e-9) & (np.abs(t[1:] - t[:-1]) <= 1e-9)
        first = np.concatenate([[True], ~dup])
        pid, s, t = pid[first], s[first], t[first]
    return _with_careful(P, Q, wP, wQ, w1, w2, tol, hard, pid, np.stack([s, t], axis=1))


def _with_careful(P, Q, wP, wQ, w1, w2, tol, hard, pid, prm):
    """Add the answers of the careful path (:func:`~cagd_wb.core.intersect.intersect`) for the pairs in
    ``hard``; sorted by pair then s."""
    out_p, out_prm = [pid], [prm]
    for k in np.flatnonzero(hard):
        c1 = BezierCurve(P[k], None if wP is None else w1[k])
        c2 = BezierCurve(Q[k], None if wQ is None else w2[k])
        found = intersect(c1, c2, tol=tol)
        out_p.append(np.full(found.shape[0], k, dtype=int))
        out_prm.append(found)
    pid = np.concatenate(out_p)
    prm = np.concatenate(out_prm)
    order = np.lexsort((prm[:, 0], pid))
    return pid[order], prm[order]

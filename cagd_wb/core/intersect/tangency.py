"""Tangencies for every method: contact regions, cutting them out of parameter boxes, and the last step.

Near a contact of order k the curves stay within rounding of each other over a parameter width of about
eps^(1/(k+1)) (§7.1, §7.3.1), so every method stalls or multiplies work there: clipping keeps most of both
curves, subdivision's boxes (§7.5) and the interval method's boxes (§7.6) keep meeting, implicitization's
resultant has a root of multiplicity k + 1 that splits into a cluster (§7.4), and Newton only crawls.
One implementation serves them all:

- :func:`contact_regions`: the tangency system (:func:`~.newton.tangent_points`) from stalled boxes, each
  contact point centred in the range where the curves stay within rounding of each other, and its contact
  region (to where the curves are ``gap`` apart, or to the hump before a neighbouring contact);
- :func:`cut_box` / :func:`cut_regions`: the regions removed from every box of a pair, so that the rest
  separates; :func:`stalled_regions` does both for the box engines (subdivision, interval) on one pair;
- :func:`candidate_regions`: the regions of tangent candidates, whatever found them;
- :func:`finish`: polish the candidates of one piece pair, drop the false ones, merge duplicates, and report
  each contact region once (the last step of every method).

Public names: :func:`contact_regions`, :func:`in_region`, :func:`cut_box`, :func:`cut_regions`, :func:`stalled_regions`,
:func:`candidate_regions`, :func:`finish`, :func:`clip_delta`, ``CONTACT_WIDTH``, ``CONTACT_GAP``,
``STALL_SEEDS``.
"""
import math

import numpy as np

from cagd_wb.core.intersect.layout import evaluate_d1, sine, to_stack
from cagd_wb.core.intersect.newton import TANGENT_TOL, newton, newton_all, tangent_point, tangent_points
from cagd_wb.core.roots import EPS

__all__ = ["contact_regions", "in_region", "cut_box", "cut_regions", "stalled_regions", "candidate_regions", "finish",
           "clip_delta", "CONTACT_WIDTH", "CONTACT_GAP", "STALL_SEEDS"]

#: Parameter width below which a stalled sub-pair is searched for a tangency.
CONTACT_WIDTH = 0.125
#: Distance (unit-box units) that the curves reach on both sides of a cut-out contact region: far above the
#: fat lines' rounding margin, so that the boxes around the region separate in a few rounds of clipping.
CONTACT_GAP = 1e-7
#: Most stalled boxes of one pair that seed the tangency system in one search (spread over the boxes).
STALL_SEEDS = 64


def clip_delta(P, Q):
    """The rounding margin of the fat lines of each pair of the homogeneous stacks: 64 eps times the size (at
    least 1)."""
    size = np.maximum(np.abs(P[:2] / P[2:]).max(axis=(0, 1)), np.abs(Q[:2] / Q[2:]).max(axis=(0, 1)))
    return 64 * EPS * np.maximum(1.0, size)


def cut_box(pid, s0, s1, t0, t1, src, k, a, b, c, d):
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


def contact_regions(P, Q, pid, s0, s1, t0, t1, delta, known=(), gap=CONTACT_GAP):
    """Tangencies in the stalled boxes of the pairs ``(P[..., pid], Q[..., pid])``: ``[(pair, s, t, s_a, s_b,
    t_a, t_b)]``, one per contact region ``[s_a, s_b] x [t_a, t_b]`` around the point ``(s, t)``.

    The tangency system (:func:`~.newton.tangent_points`) locates a point of the region; since a contact of
    order k is only determined to eps^(1/(k+1)), the point is then centred in the parameter range where the
    curves stay within ``100 delta`` of each other (on each curve separately: both ends of that range move by
    the same amount when the distance grows like |u|^(k+1) on both sides), and the region cut out reaches to
    where the curves are ``gap`` (default ``CONTACT_GAP``) apart, so that the rest separates by clipping in a
    few rounds. Points inside a region already known are the same contact."""
    s, t, res, sin = tangent_points(P[..., pid], Q[..., pid], 0.5 * (s0 + s1), 0.5 * (t0 + t1))
    ws, wt = s1 - s0, t1 - t0
    inside = (s >= s0 - ws) & (s <= s1 + ws) & (t >= t0 - wt) & (t <= t1 + wt)
    ok = inside & (res <= 1e3 * delta) & (sin <= 1e-6)
    regions = []
    for i in np.flatnonzero(ok):
        k = int(pid[i])
        if any(r[0] == k and in_region(r[1:], s[i], t[i]) for r in list(known) + regions):
            continue
        regions.append((k,) + _region(P[..., k], Q[..., k], float(s[i]), float(t[i]), delta, gap))
    return regions


def _region(A, B, si, ti, delta, gap=CONTACT_GAP):
    """``(s, t, s_a, s_b, t_a, t_b)``: the contact point at ``(si, ti)`` centred in its region, and the region's
    bounds on each curve, each side reaching as far as its own distances allow (see :func:`contact_regions`)."""
    _, dx, _ = evaluate_d1(A[:, :, None], np.array([si]))
    _, dy, _ = evaluate_d1(B[:, :, None], np.array([ti]))
    sign = 1.0 if float(dx[:, 0] @ dy[:, 0]) >= 0 else -1.0
    dp = _gaps(A, B, si, ti, sign)
    dq = _gaps(B, A, ti, si, sign)
    near = 100 * delta
    sc = min(max(si + 0.5 * (_level_offset(dp[0], near) - _level_offset(dp[1], near)), 0.0), 1.0)
    tc = min(max(ti + 0.5 * (_level_offset(dq[0], near) - _level_offset(dq[1], near)), 0.0), 1.0)
    gap = max(gap, 1e4 * delta)
    return (sc, tc, si - _first_above(dp[1], gap, near), si + _first_above(dp[0], gap, near),
            ti - _first_above(dq[1], gap, near), ti + _first_above(dq[0], gap, near))


def in_region(r, s, t):
    """Whether ``(s, t)`` (numbers or arrays) lies in the region ``r = (s, t, s_a, s_b, t_a, t_b)``."""
    return (r[2] <= s) & (s <= r[3]) & (r[4] <= t) & (t <= r[5])


def cut_regions(pid, s0, s1, t0, t1, found):
    """The boxes ``(pid, s0, s1, t0, t1, src)`` left after cutting every region ``(pair, s, t, s_a, ..., t_b)``
    of ``found`` out of its pair's boxes (:func:`cut_box`); ``src`` is where each box comes from (-1: new)."""
    boxes = (pid, s0, s1, t0, t1, np.arange(pid.size))
    for k, _, _, sa, sb, ta, tb in found:
        boxes = cut_box(*boxes, k, sa, sb, ta, tb)
    return boxes


def stalled_regions(P, Q, s0, s1, t0, t1, delta, regions, gap):
    """The box engines' tangency step on one pair of homogeneous curves ``(n+1, 3)``: boxes narrower than
    ``CONTACT_WIDTH`` (at most ``STALL_SEEDS`` of them, spread over the boxes in order of s) seed
    :func:`contact_regions`; regions found are appended to ``regions`` as ``(0, s, t, s_a, s_b, t_a, t_b)`` and cut
    out of the boxes. Returns the boxes ``(s0, s1, t0, t1)`` after the cuts, or None when nothing was found."""
    small = np.flatnonzero((s1 - s0 <= CONTACT_WIDTH) & (t1 - t0 <= CONTACT_WIDTH))
    if small.size == 0:
        return None
    small = small[np.argsort(s0[small], kind="stable")]
    if small.size > STALL_SEEDS:
        small = small[np.linspace(0, small.size - 1, STALL_SEEDS).round().astype(int)]
    A, B = to_stack(P[None]), to_stack(Q[None])
    zero = np.zeros(small.size, dtype=int)
    found = contact_regions(A, B, zero, s0[small], s1[small], t0[small], t1[small], delta, regions, gap)
    found += _shallow_regions(A, B, s0[small], s1[small], t0[small], t1[small], delta, list(regions) + found, gap)
    if not found:
        return None
    regions.extend(found)
    _, s0, s1, t0, t1, _ = cut_regions(np.zeros(s0.size, dtype=int), s0, s1, t0, t1, found)
    return s0, s1, t0, t1


def _shallow_regions(A, B, s0, s1, t0, t1, delta, known, gap):
    """Regions ``[(0, s, t, s_a, s_b, t_a, t_b)]`` of shallow crossings (sine of the angle below 1e-2) that
    Newton's method (:func:`~.newton.newton`) reaches from the boxes ``[s0, s1] x [t0, t1]`` of the single pair
    of stacks ``A``, ``B``: a box engine needs about 1/angle boxes to isolate such a crossing, as it does next
    to a contact. The region's point is the crossing (the distance grows alike on both sides), its contact order
    is 0 (:mod:`.contact`), and the pipeline polishes it as any crossing."""
    k = s0.size
    s, t, res, dx, dy = newton(np.repeat(A, k, axis=2), np.repeat(B, k, axis=2), 0.5 * (s0 + s1), 0.5 * (t0 + t1))
    ws, wt = s1 - s0, t1 - t0
    ok = (res <= 1e3 * delta) & (sine(dx, dy) <= 1e-2) & (s >= s0 - ws) & (s <= s1 + ws) & (t >= t0 - wt) & \
        (t <= t1 + wt)
    out = []
    for i in np.flatnonzero(ok):
        if any(in_region(r[1:], s[i], t[i]) for r in list(known) + out):
            continue
        out.append((0,) + _region(A[..., 0], B[..., 0], float(s[i]), float(t[i]), delta, gap))
    return out


def candidate_regions(P, Q, s, t, delta, known=(), gap=CONTACT_GAP):
    """Contact regions ``[(s, t, s_a, s_b, t_a, t_b)]`` of the tangent candidates ``(s, t)`` of one pair of
    homogeneous curves ``(n+1, 3)`` that lie in no region of ``known`` (nor of one found before them): a cluster
    of candidates around one contact (a box engine's flat pieces, a multiple root of the resultant) gives one
    region, centred as in :func:`contact_regions`. The candidates are taken in order of the sine of the angle
    between the tangents (it falls like h^k towards a contact of order k), so the one nearest the contact
    point seeds its region and the others of the cluster fall inside it."""
    A, B = to_stack(P[None]), to_stack(Q[None])
    s, t = np.asarray(s, float), np.asarray(t, float)
    _, dx, _ = evaluate_d1(np.repeat(A, s.size, axis=2), s)
    _, dy, _ = evaluate_d1(np.repeat(B, t.size, axis=2), t)
    order = np.argsort(sine(dx, dy), kind="stable")
    A, B = A[..., 0], B[..., 0]
    out = []
    for si, ti in zip(s[order].tolist(), t[order].tolist()):
        if any(in_region(r, si, ti) for r in list(known) + out):
            continue
        out.append(_region(A, B, si, ti, delta, gap))
    return out


def finish(P, Q, s, t, res_tol, merge_tol=1e-9, regions=(), polished=None):
    """Polish candidates of one piece pair (homogeneous ``(n+1, 3)`` curves), drop the false ones, merge
    duplicates and tangency clusters.

    ``regions`` are contact regions ``(s, t, s_a, s_b, t_a, t_b)`` found by the method (clipping, subdivision,
    interval): their centres are tangencies as they are, and candidates polished into a region are that
    tangency again. Tangent candidates outside them get their own regions (:func:`candidate_regions`), so a
    cluster of candidates around one contact, whichever method found them, is reported once, at the region's
    centre. Returns ``(s, t, tangent)`` arrays, sorted by s. ``polished``: ``(s, t, res, sin)`` of
    :func:`~.newton.newton` on the candidates, when done.
    """
    s, t, tan = _finish_candidates(P, Q, s, t, res_tol, merge_tol, polished)
    if tan.any():
        delta = float(clip_delta(to_stack(P[None]), to_stack(Q[None]))[0])
        regions = list(regions) + candidate_regions(P, Q, s[tan], t[tan], delta, regions)
    if not regions:
        return s, t, tan
    keep = np.ones(s.size, dtype=bool)
    for r in regions:
        keep &= ~in_region(r, s, t)
    s = np.concatenate([s[keep], [r[0] for r in regions]])
    t = np.concatenate([t[keep], [r[1] for r in regions]])
    tan = np.concatenate([tan[keep], np.ones(len(regions), dtype=bool)])
    order = np.lexsort((t, s))
    return s[order], t[order], tan[order]


def _finish_candidates(P, Q, s, t, res_tol, merge_tol, polished=None):
    if s.size == 0:
        return np.zeros(0), np.zeros(0), np.zeros(0, dtype=bool)
    if polished is None:
        polished = newton_all([(P, Q, s, t)])[0]
    s, t, res, sin = (x.copy() for x in polished)
    good = res <= res_tol
    # Newton converges only linearly onto a tangency (a double root, singular Jacobian): a candidate left short
    # with nearly parallel tangents gets the tangency system instead.
    near = ~good & (sin <= 1e-2) & (res <= 1e-4)
    for k in np.flatnonzero(near):
        ss, tt, r = tangent_point(P, Q, s[k], t[k])
        if r <= res_tol:
            s[k], t[k], sin[k], good[k] = ss, tt, 0.0, True
    s, t, sin = s[good], t[good], sin[good]
    if s.size == 0:
        return s, t, np.zeros(0, dtype=bool)
    tan = sin <= TANGENT_TOL
    order = np.lexsort((t, s))
    return _merge(P, Q, s[order], t[order], tan[order], res_tol, merge_tol)


def _merge(P, Q, s, t, tan, res_tol, merge_tol):
    """Merge sorted candidates closer than ``merge_tol`` (1e-5 around tangencies: tangent candidates cluster
    within the width where the curves stay closer than rounding); a cluster with a tangency is solved once
    more on the tangency system from its median candidate."""
    out_s, out_t, out_tan = [], [], []
    i = 0
    while i < s.size:
        j = i + 1
        while j < s.size:
            tol = 1e-5 if (tan[i:j].any() or tan[j]) else merge_tol
            if abs(s[j] - s[j - 1]) > tol or abs(t[j] - t[i]) > tol:
                break
            j += 1
        if tan[i:j].any():
            k = i + int(np.argmin(np.abs(s[i:j] - np.median(s[i:j]))))
            ss, tt, r = tangent_point(P, Q, s[k], t[k])
            if r <= res_tol:
                out_s.append(ss), out_t.append(tt), out_tan.append(True)
            else:
                out_s.append(s[k]), out_t.append(t[k]), out_tan.append(True)
        else:
            out_s.append(s[i]), out_t.append(t[i]), out_tan.append(False)
        i = j
    return np.array(out_s), np.array(out_t), np.array(out_tan, dtype=bool)

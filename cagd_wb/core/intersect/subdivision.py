"""Bézier subdivision (§7.5): boxes of the control polygons, halving both curves, line segments once flat.

The curves of the live pairs are stacks of the package's layout (:mod:`.layout`); the segment tools
:func:`segment_hits` and :func:`segment_closest` (points as ``(2, k)`` arrays) also serve interval subdivision.

Public names: :func:`subdivision`, :func:`segment_hits`, :func:`segment_closest`, :func:`flatness`.
"""
import numpy as np

from cagd_wb.core.intersect.clip import MAX_TASKS
from cagd_wb.core.intersect.layout import cross, halves, segment, to_stack
from cagd_wb.core.intersect.tangency import clip_delta, stalled_regions
from cagd_wb.core.roots import EPS
from cagd_wb.errors import ConvergenceError

__all__ = ["subdivision", "segment_hits", "segment_closest", "flatness", "STALL_BOXES", "BOX_GAP"]

#: Live box pairs of one curve pair above which the box engines (subdivision, interval) look for tangencies.
STALL_BOXES = 32
#: Distance (unit-box units) the curves reach around a contact region cut out of a box engine's boxes: boxes
#: separate only once they are smaller than the curves' distance, so the region reaches farther than clipping's.
BOX_GAP = 1e-5


def segment_hits(p0, p1, q0, q1):
    """Intersection parameters of the segments p0p1 and q0q1 (points (2, k)); NaN where they do not cross."""
    d1, d2, r = p1 - p0, q1 - q0, q0 - p0
    den = cross(d1, d2)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = cross(r, d2) / den
        v = cross(r, d1) / den
    # Nearly parallel (tangent) flat pieces: take the closest approach of their midpoints.
    par = np.abs(den) <= 1e-12 * np.hypot(d1[0], d1[1]) * np.hypot(d2[0], d2[1])
    u = np.where(par, 0.5, u)
    v = np.where(par, 0.5, v)
    ok = (u >= -1e-9) & (u <= 1 + 1e-9) & (v >= -1e-9) & (v <= 1 + 1e-9)
    return np.where(ok, np.clip(u, 0, 1), np.nan), np.where(ok, np.clip(v, 0, 1), np.nan)


def _foot(a, b, x):
    d = b - a
    dd = np.maximum(d[0] * d[0] + d[1] * d[1], 1e-300)
    r = x - a
    return np.clip((r[0] * d[0] + r[1] * d[1]) / dd, 0.0, 1.0)


def segment_closest(p0, p1, q0, q1):
    """Closest approach of the segments p0p1 and q0q1 (points (2, k)), over the four end-to-segment distances:
    ``(u, v, distance)``."""
    cands = []
    for u_fixed, pt in ((0.0, p0), (1.0, p1)):
        v = _foot(q0, q1, pt)
        cands.append((np.full(v.shape, u_fixed), v, np.hypot(*(q0 + v * (q1 - q0) - pt))))
    for v_fixed, pt in ((0.0, q0), (1.0, q1)):
        u = _foot(p0, p1, pt)
        cands.append((u, np.full(u.shape, v_fixed), np.hypot(*(p0 + u * (p1 - p0) - pt))))
    us, vs, ds = (np.stack(x) for x in zip(*cands))
    k = np.argmin(ds, axis=0)
    idx = np.arange(us.shape[1])
    return us[k, idx], vs[k, idx], ds[k, idx]


def flatness(x):
    """Largest distance of the control points from the chord (the flatness test of §7.5), per curve of the
    Cartesian stack x (2, n+1, K)."""
    d = x[:, -1] - x[:, 0]
    ln = np.hypot(d[0], d[1])
    rel = x - x[:, :1]
    dist_chord = np.abs(cross(rel, d[:, None, :])) / np.maximum(ln, 1e-300)
    dist_pt = np.hypot(rel[0], rel[1])
    return np.where(ln > 0, dist_chord, dist_pt).max(axis=0)


def _flat_hits(xp, xq, s0, s1, t0, t1, flat):
    """Candidates ``(s, t)`` of pairs of flat pieces (Cartesian stacks), met as line segments."""
    p0, p1, q0, q1 = xp[:, 0], xp[:, -1], xq[:, 0], xq[:, -1]
    u, v = segment_hits(p0, p1, q0, q1)
    # Flat pieces that touch (a tangency) may have chords that miss by up to the flatness: their closest
    # approach is a candidate too (the polish decides).
    nu, nv, dist = segment_closest(p0, p1, q0, q1)
    miss = ~np.isfinite(u) & (dist <= 4 * flat)
    u, v = np.where(miss, nu, u), np.where(miss, nv, v)
    hit = np.isfinite(u)
    return (s0 + (s1 - s0) * u)[hit], (t0 + (t1 - t0) * v)[hit]


def subdivision(P, Q, flat=1e-7, max_tasks=MAX_TASKS, max_levels=60, regions=None):
    """§7.5 on the homogeneous curves P, Q ``(n+1, 3)``: boxes of the control polygons; halve both curves;
    flat pieces meet as line segments. Returns candidate ``(s, t)`` arrays.

    With a list ``regions``, once more than ``STALL_BOXES`` box pairs are live (near a tangency the boxes keep
    meeting over the width where the curves are closer than the boxes are large), the boxes seed the tangency
    search of :func:`~.tangency.stalled_regions`: each contact region found is appended as ``(0, s, t, rho_s,
    rho_t)`` and cut out of the boxes, which are segmented anew from the curves."""
    cp, cq = to_stack(P[None]), to_stack(Q[None])
    P0, Q0 = cp, cq
    delta = float(clip_delta(cp, cq)[0])
    stall = STALL_BOXES
    s0, s1 = np.zeros(1), np.ones(1)
    t0, t1 = np.zeros(1), np.ones(1)
    out_s, out_t = [], []
    margin = 64 * EPS
    for _ in range(max_levels):
        if s0.size == 0:
            break
        xp = cp[:2] / cp[2:]
        xq = cq[:2] / cq[2:]
        lo_p, hi_p = xp.min(axis=1), xp.max(axis=1)
        lo_q, hi_q = xq.min(axis=1), xq.max(axis=1)
        meet = np.all((lo_p <= hi_q + margin) & (lo_q <= hi_p + margin), axis=0)
        cp, cq, xp, xq, s0, s1, t0, t1 = (x[..., meet] for x in (cp, cq, xp, xq, s0, s1, t0, t1))
        both = (flatness(xp) <= flat) & (flatness(xq) <= flat)
        if both.any():
            s, t = _flat_hits(xp[..., both], xq[..., both], s0[both], s1[both], t0[both], t1[both], flat)
            out_s.append(s), out_t.append(t)
        rest = ~both
        cp, cq, s0, s1, t0, t1 = (x[..., rest] for x in (cp, cq, s0, s1, t0, t1))
        if s0.size == 0:
            break
        if regions is not None and s0.size > stall:
            cut = stalled_regions(P, Q, s0, s1, t0, t1, delta, regions, BOX_GAP)
            if cut is not None:
                s0, s1, t0, t1 = cut
                cp = segment(np.repeat(P0, s0.size, axis=2), s0, s1)
                cq = segment(np.repeat(Q0, s0.size, axis=2), t0, t1)
            stall = 2 * max(stall, s0.size)
            if s0.size == 0:
                break
        if s0.size * 4 > max_tasks:
            raise ConvergenceError(f"Bézier subdivision exceeded its work bound of {max_tasks} sub-curve pairs")
        pl, pr = halves(cp)
        ql, qr = halves(cq)
        sm, tm = 0.5 * (s0 + s1), 0.5 * (t0 + t1)
        cp = np.concatenate([pl, pl, pr, pr], axis=2)
        cq = np.concatenate([ql, qr, ql, qr], axis=2)
        s0, s1 = np.concatenate([s0, s0, sm, sm]), np.concatenate([sm, sm, s1, s1])
        t0, t1 = np.concatenate([t0, tm, t0, tm]), np.concatenate([tm, t1, tm, t1])
    else:
        raise ConvergenceError(f"Bézier subdivision did not finish in {max_levels} levels")
    return (np.concatenate(out_s), np.concatenate(out_t)) if out_s else (np.zeros(0), np.zeros(0))

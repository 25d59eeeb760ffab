"""Trimming an offset chain: split it at its crossings, keep the pieces at distance ``|d|`` from the base.

The crossings (:func:`chain_crossings`) come from the public batch intersector of :mod:`cagd_wb.core.intersect`
(Bézier clipping, §7.7, on every pair of spans whose control-point boxes meet, one numpy pass for all pairs).
Two consecutive spans share an end, which is not a crossing: when the difference vectors of both control
polygons lie in one open half-plane the two spans together are monotone in a direction, so they cannot meet
again; otherwise (a cusp of the approximant) both are halved towards the shared end, the halves that do not
hold it go to the intersector, and the pair at the shared end is halved again, down to ``1e-4`` of the
chain's size (the old span intersector's leaf size: a crossing that close to the shared end is that end).

Public: :func:`chain_crossings`, :func:`trim_chain`.
"""
import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.intersect import intersect_batch
from cagd_wb.core.offset.base import evaluate_extracted, extract_homogeneous, lift_bspline, subcurve
from cagd_wb.core.offset.distance import distances_to_curve

#: Most halvings of a pair of consecutive spans towards their shared end (a cusp of the approximant).
MAX_SHARED_END_LEVELS = 40
#: Size (relative to the chain) below which the pieces at a shared end hold no other crossing.
SHARED_END_SIZE = 1e-4


def _spans(elements):
    """``(element, a, b, points (S, p+1, 2), weights (S, p+1))`` lists of all Bézier spans (§6.3)."""
    spans = []
    for e, el in enumerate(elements):
        H, lo, hi = extract_homogeneous(el)
        for a, b, h in zip(lo, hi, H):
            spans.append((e, float(a), float(b), h[:, :2] / h[:, 2:], h[:, 2].copy()))
    return spans


def _boxes(points):
    return np.array([np.concatenate([p.min(axis=0), p.max(axis=0)]) for p in points])


def _meet(b1, b2, slack):
    return ((b1[..., 0] <= b2[..., 2] + slack) & (b2[..., 0] <= b1[..., 2] + slack) &
            (b1[..., 1] <= b2[..., 3] + slack) & (b2[..., 1] <= b1[..., 3] + slack))


def _monotone_together(p1, p2):
    """True when the control-polygon edges of both pieces lie in one open half-plane: then the joined curve
    is strictly monotone in the direction of their mean (a rational piece's tangent lies in the cone of
    its polygon's edges, weights > 0), so the two pieces meet only at their shared end."""
    v = np.concatenate([np.diff(p1, axis=0), np.diff(p2, axis=0)])
    n = np.linalg.norm(v, axis=1)
    v = v[n > 0] / n[n > 0, None]
    if not v.size:
        return False
    u = v.sum(axis=0)
    return bool(np.all(v @ u > 1e-12 * max(np.linalg.norm(u), 1e-300)))


def _segment(points, weights, u0, u1):
    """The piece of a (rational) Bézier span on ``[u0, u1]`` (de Casteljau subdivision, §2.4)."""
    h = bn.segment(np.hstack([points * weights[:, None], weights[:, None]]), u0, u1)
    return h[:, :2] / h[:, 2:], h[:, 2]


def _shared_end_jobs(spans, i, j, at_end, scale):
    """Sub-pairs of the consecutive spans i, j whose crossings are not the shared end: ``[(i, j, s0, s1, t0,
    t1)]`` (local ranges). ``at_end``: span i ends where span j starts (else span i starts where j ends)."""
    jobs = []
    si, sj = (1.0, 0.0) if at_end else (0.0, 1.0)     # the shared end on i and on j
    wi, wj = 1.0, 1.0                                  # widths of the pieces at the shared end
    for _ in range(MAX_SHARED_END_LEVELS):
        ri = (min(si, si - wi if at_end else si + wi), max(si, si - wi if at_end else si + wi))
        rj = (min(sj, sj + wj if at_end else sj - wj), max(sj, sj + wj if at_end else sj - wj))
        pi = _segment(spans[i][3], spans[i][4], *ri)[0]
        pj = _segment(spans[j][3], spans[j][4], *rj)[0]
        if _monotone_together(pi, pj) or max(np.ptp(pi, axis=0).max(), np.ptp(pj, axis=0).max()) < \
                SHARED_END_SIZE * scale:
            break
        mi, mj = 0.5 * (ri[0] + ri[1]), 0.5 * (rj[0] + rj[1])
        far_i = (ri[0], mi) if at_end else (mi, ri[1])
        near_i = (mi, ri[1]) if at_end else (ri[0], mi)
        near_j = (rj[0], mj) if at_end else (mj, rj[1])
        far_j = (mj, rj[1]) if at_end else (rj[0], mj)
        jobs += [(i, j) + far_i + near_j, (i, j) + far_i + far_j, (i, j) + near_i + far_j]
        wi, wj = 0.5 * wi, 0.5 * wj
    return jobs


def _shared_end(spans, i, j, closed, n, scale):
    """Do spans i < j follow each other in the chain (j = i + 1, or the last and first of a closed chain)
    and share that end? (Consecutive offsets of a wire's edges may overlap instead: those are crossed.)"""
    if j == i + 1:
        p, q = spans[i][3][-1], spans[j][3][0]
    elif closed and i == 0 and j == n - 1:
        p, q = spans[i][3][0], spans[j][3][-1]
    else:
        return False
    return bool(np.linalg.norm(p - q) <= 1e-9 * scale)


def _pair_hits(spans, jobs, scale):
    """``[(i, j, s, t)]``: the crossings of the sub-pairs ``(i, j, s0, s1, t0, t1)`` (local parameters of the
    spans), by :func:`cagd_wb.core.intersect.intersect_batch`, the sub-pairs grouped by their two degrees."""
    groups = {}
    for job in jobs:
        i, j = job[0], job[1]
        groups.setdefault((spans[i][3].shape[0], spans[j][3].shape[0]), []).append(job)
    hits = []
    for group in groups.values():
        P, Q, wP, wQ = [], [], [], []
        for i, j, s0, s1, t0, t1 in group:
            p, w = _segment(spans[i][3], spans[i][4], s0, s1) if (s0, s1) != (0.0, 1.0) else spans[i][3:5]
            q, v = _segment(spans[j][3], spans[j][4], t0, t1) if (t0, t1) != (0.0, 1.0) else spans[j][3:5]
            P.append(p), Q.append(q), wP.append(w), wQ.append(v)
        boxes_p, boxes_q = _boxes(P), _boxes(Q)
        keep = np.flatnonzero(_meet(boxes_p, boxes_q, 1e-12 * scale))
        if not keep.size:
            continue
        wP, wQ = np.array(wP)[keep], np.array(wQ)[keep]
        rational = bool(np.ptp(wP, axis=1).max() > 0 or np.ptp(wQ, axis=1).max() > 0)
        pid, prm = intersect_batch(np.array(P)[keep], np.array(Q)[keep], wP if rational else None,
                                   wQ if rational else None)
        for k, (s, t) in zip(pid, prm):
            i, j, s0, s1, t0, t1 = group[int(keep[k])]
            hits.append((i, j, s0 + (s1 - s0) * float(s), t0 + (t1 - t0) * float(t)))
    return hits


def chain_crossings(elements, closed=False):
    """Crossings of a chain of planar B-splines (with each other and themselves, between spans).

    Returns ``[(e1, t1, e2, t2)]``: element index and global parameter of both branches. Points that are
    only the shared end of consecutive spans (or of the last and first span of a closed chain) are not
    crossings. (Named apart from :func:`cagd_wb.core.intersect.self_intersections`, which takes one curve.)
    """
    spans = _spans(elements)
    scale = max(1.0, max(np.abs(el.points).max() for el in elements))
    boxes = _boxes([s[3] for s in spans])
    n = len(spans)
    ov = _meet(boxes[:, None], boxes[None, :], 1e-12 * scale)
    jobs, adjacent = [], set()
    for i, j in np.argwhere(np.triu(ov, 1)).tolist():
        if _shared_end(spans, i, j, closed, n, scale):
            adjacent.add((i, j))
            jobs += _shared_end_jobs(spans, i, j, j == i + 1, scale)
        else:
            jobs.append((i, j, 0.0, 1.0, 0.0, 1.0))
    found = []
    for i, j, s, t in _pair_hits(spans, jobs, scale):
        if (i, j) in adjacent:
            shared = (s > 1 - 1e-7 and t < 1e-7) if j == i + 1 else (s < 1e-7 and t > 1 - 1e-7)
            if shared:
                continue
        e1, a1, b1 = spans[i][:3]
        e2, a2, b2 = spans[j][:3]
        t1g, t2g = a1 + s * (b1 - a1), a2 + t * (b2 - a2)
        if any(x[0] == e1 and x[2] == e2 and abs(x[1] - t1g) < 1e-9 and abs(x[3] - t2g) < 1e-9
               for x in found):
            continue
        found.append((e1, t1g, e2, t2g))
    return found


def _cut(elements, closed):
    """``[[element, lo, hi, probes (3, dim)]]``: the elements cut at their crossings, three probe points a
    piece (at 1/4, 1/2, 3/4 of its parameter range)."""
    breaks = [set() for _ in elements]
    for e1, t1, e2, t2 in chain_crossings(elements, closed):
        breaks[e1].add(t1)
        breaks[e2].add(t2)
    pieces = []
    for e, el in enumerate(elements):
        a, b = el.domain
        ts = [a] + sorted(t for t in breaks[e] if a < t < b) + [b]
        cut = [(lo, hi) for lo, hi in zip(ts[:-1], ts[1:]) if hi - lo > 1e-12 * max(1.0, b - a)]
        if not cut:
            continue
        probe_t = np.concatenate([lo + (hi - lo) * np.array([0.25, 0.5, 0.75]) for lo, hi in cut])
        probes = evaluate_extracted(extract_homogeneous(el), probe_t)
        for k, (lo, hi) in enumerate(cut):
            pieces.append([e, lo, hi, probes[3 * k:3 * k + 3]])
    return pieces


def trim_chain(elements, bases, radius, tol, z, closed=False):
    """Split the chain at its crossings and keep the pieces at distance ``radius`` from the bases (two of
    three probes at least ``radius - tol`` from every base), lifted to the plane ``z``."""
    pieces = _cut(elements, closed)
    # Three probes a piece, all pieces against every base in one batch (bounded by the pieces' boxes).
    if pieces:
        probes = np.vstack([pc[3] for pc in pieces])[:, :2]
        dist = np.min([distances_to_curve(bc, probes) for bc in bases], axis=0).reshape(len(pieces), 3)
        for pc, dd in zip(pieces, dist):
            pc[3] = int(np.sum(dd >= radius - tol)) >= 2
    # Merge neighbouring kept pieces of one element.
    merged = []
    for pc in pieces:
        if merged and merged[-1][0] == pc[0] and merged[-1][3] and pc[3] and merged[-1][2] == pc[1]:
            merged[-1][2] = pc[2]
        else:
            merged.append(list(pc))
    kept = [pc for pc in merged if pc[3]]
    out = [subcurve(elements[e], lo, hi) for e, lo, hi, _ in kept]
    # A closed single-element chain kept across its seam: join the last piece and the first.
    if closed and len(elements) == 1 and len(kept) >= 2:
        a, b = elements[0].domain
        if kept[0][1] == a and kept[-1][2] == b:
            first, last = out[0], out[-1]
            shift = b - a
            moved = BSplineCurve(first.degree, first.knots + shift, first.points, first.weights)
            out = [_join_rational(last, moved)] + out[1:-1]
    return [lift_bspline(c, z) for c in out]


def _join_rational(c1, c2):
    p = c1.degree
    knots = np.concatenate([c1.knots[:-1], c2.knots[p + 1:]])
    pts = np.vstack([c1.points, c2.points[1:]])
    w = None
    if c1.weights is not None or c2.weights is not None:
        w1 = np.ones(c1.points.shape[0]) if c1.weights is None else c1.weights
        w2 = np.ones(c2.points.shape[0]) if c2.weights is None else c2.weights
        w = np.concatenate([w1, w2[1:] * (w1[-1] / w2[0])])
    return BSplineCurve(p, knots, pts, w)

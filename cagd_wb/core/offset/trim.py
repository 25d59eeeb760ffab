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

from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.intersect import intersect_batch
from cagd_wb.core.offset.base import evaluate_extracted, extract_homogeneous, halves, lift_bspline, subcurve
from cagd_wb.core.offset.distance import distances_to_curve

#: Most halvings of a pair of consecutive spans towards their shared end (a cusp of the approximant).
MAX_SHARED_END_LEVELS = 40
#: Size (relative to the chain) below which the pieces at a shared end hold no other crossing.
SHARED_END_SIZE = 1e-4


def _spans(elements):
    """``[(element, a, b, homogeneous control points (p+1, 3))]`` of all Bézier spans (§6.3), in chain order."""
    spans = []
    for e, el in enumerate(elements):
        H, lo, hi = extract_homogeneous(el)
        spans.extend((e, float(a), float(b), h) for a, b, h in zip(lo, hi, H))
    return spans


def _boxes(H):
    """Control-point boxes ``(N, 4)`` (xmin, ymin, xmax, ymax) of stacked homogeneous pieces (N, n+1, 3)."""
    pts = H[:, :, :2] / H[:, :, 2:]
    return np.concatenate([pts.min(axis=1), pts.max(axis=1)], axis=1)


def _meet(b1, b2, slack):
    return ((b1[..., 0] <= b2[..., 2] + slack) & (b2[..., 0] <= b1[..., 2] + slack) &
            (b1[..., 1] <= b2[..., 3] + slack) & (b2[..., 1] <= b1[..., 3] + slack))


def _monotone_together(H1, H2):
    """(N,) True where the control-polygon edges of both pieces lie in one open half-plane: then the joined
    curve is strictly monotone in the direction of their mean (a rational piece's tangent lies in the cone
    of its polygon's edges, weights > 0), so the two pieces meet only at their shared end."""
    v = np.concatenate([np.diff(H1[:, :, :2] / H1[:, :, 2:], axis=1), np.diff(H2[:, :, :2] / H2[:, :, 2:], axis=1)],
                       axis=1)
    n = np.linalg.norm(v, axis=2, keepdims=True)
    v = np.where(n > 0, v / np.where(n > 0, n, 1.0), 0.0)
    u = v.sum(axis=1)
    un = np.linalg.norm(u, axis=1)
    dots = np.einsum("nkd,nd->nk", v, u)
    return np.all((dots > 1e-12 * un[:, None]) | (n[..., 0] == 0), axis=1) & (un > 0)


def _shared_end_jobs(spans, pairs, at_end, scale):
    """Sub-pairs of consecutive spans ``pairs`` (K, 2), all of one pair of degrees, whose crossings are not the
    shared end: ``[(i, j, s0, s1, t0, t1, h1, h2)]`` (local ranges, homogeneous pieces). ``at_end``: span i
    ends where span j starts (else span i starts where span j ends, the seam of a closed chain)."""
    jobs = []
    idx = np.arange(len(pairs))
    A = np.stack([spans[i][3] for i, _ in pairs])
    B = np.stack([spans[j][3] for _, j in pairs])
    lo_a, lo_b = np.zeros(len(pairs)), np.zeros(len(pairs))     # the near pieces: [lo, lo + w] on both
    w = 1.0
    for _ in range(MAX_SHARED_END_LEVELS):
        size = np.maximum(np.ptp(A[:, :, :2] / A[:, :, 2:], axis=1).max(axis=1),
                          np.ptp(B[:, :, :2] / B[:, :, 2:], axis=1).max(axis=1))
        live = ~_monotone_together(A, B) & (size >= SHARED_END_SIZE * scale)
        idx, A, B, lo_a, lo_b = idx[live], A[live], B[live], lo_a[live], lo_b[live]
        if not idx.size:
            break
        a_left, a_right = halves(A)
        b_left, b_right = halves(B)
        h = 0.5 * w
        # Span i's near half holds its shared end (the right half at the end, the left at the seam).
        a_near, a_far, a_near_lo, a_far_lo = ((a_right, a_left, lo_a + h, lo_a) if at_end else
                                              (a_left, a_right, lo_a, lo_a + h))
        b_near, b_far, b_near_lo, b_far_lo = ((b_left, b_right, lo_b, lo_b + h) if at_end else
                                              (b_right, b_left, lo_b + h, lo_b))
        for k in range(idx.size):
            i, j = pairs[idx[k]]
            jobs += [(i, j, a_far_lo[k], a_far_lo[k] + h, b_near_lo[k], b_near_lo[k] + h, a_far[k], b_near[k]),
                     (i, j, a_far_lo[k], a_far_lo[k] + h, b_far_lo[k], b_far_lo[k] + h, a_far[k], b_far[k]),
                     (i, j, a_near_lo[k], a_near_lo[k] + h, b_far_lo[k], b_far_lo[k] + h, a_near[k], b_far[k])]
        A, B, lo_a, lo_b, w = a_near, b_near, a_near_lo, b_near_lo, h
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
    return bool(np.linalg.norm(p[:2] / p[2] - q[:2] / q[2]) <= 1e-9 * scale)


def _pair_hits(jobs, scale):
    """``[(i, j, s, t)]``: the crossings of the sub-pairs ``(i, j, s0, s1, t0, t1, h1, h2)`` (local parameter
    ranges of spans i and j, and the homogeneous pieces on them), by
    :func:`cagd_wb.core.intersect.intersect_batch`, the sub-pairs grouped by their two degrees."""
    groups = {}
    for job in jobs:
        groups.setdefault((job[6].shape[0], job[7].shape[0]), []).append(job)
    hits = []
    for group in groups.values():
        H1 = np.stack([job[6] for job in group])
        H2 = np.stack([job[7] for job in group])
        keep = np.flatnonzero(_meet(_boxes(H1), _boxes(H2), 1e-12 * scale))
        if not keep.size:
            continue
        H1, H2 = H1[keep], H2[keep]
        w1, w2 = H1[:, :, 2], H2[:, :, 2]
        rational = bool(np.ptp(w1, axis=1).max() > 0 or np.ptp(w2, axis=1).max() > 0)
        pid, prm = intersect_batch(H1[:, :, :2] / H1[:, :, 2:], H2[:, :, :2] / H2[:, :, 2:],
                                   w1 if rational else None, w2 if rational else None)
        for k, (s, t) in zip(pid.tolist(), prm.tolist()):
            i, j, s0, s1, t0, t1 = group[int(keep[k])][:6]
            hits.append((i, j, s0 + (s1 - s0) * s, t0 + (t1 - t0) * t))
    return hits


def chain_crossings(elements, closed=False):
    """Crossings of a chain of planar B-splines (with each other and themselves, between spans).

    Returns ``[(e1, t1, e2, t2)]``: element index and global parameter of both branches. Points that are
    only the shared end of consecutive spans (or of the last and first span of a closed chain) are not
    crossings. (Named apart from :func:`cagd_wb.core.intersect.self_intersections`, which takes one curve.)
    """
    spans = _spans(elements)
    scale = max(1.0, max(np.abs(el.points).max() for el in elements))
    n = len(spans)
    by_shape = {}
    for k, s in enumerate(spans):
        by_shape.setdefault(s[3].shape, []).append(k)
    boxes = np.zeros((n, 4))
    for ks in by_shape.values():
        boxes[ks] = _boxes(np.stack([spans[k][3] for k in ks]))
    ov = _meet(boxes[:, None], boxes[None, :], 1e-12 * scale)
    jobs, adjacent, ends = [], set(), {}
    for i, j in np.argwhere(np.triu(ov, 1)).tolist():
        if _shared_end(spans, i, j, closed, n, scale):
            adjacent.add((i, j))
            ends.setdefault((j == i + 1, spans[i][3].shape, spans[j][3].shape), []).append((i, j))
        else:
            jobs.append((i, j, 0.0, 1.0, 0.0, 1.0, spans[i][3], spans[j][3]))
    for (at_end, _, _), pairs in ends.items():
        jobs += _shared_end_jobs(spans, pairs, at_end, scale)
    found, seen = [], {}      # seen: (e1, e2) -> that pair's crossings, for the duplicate check
    for i, j, s, t in _pair_hits(jobs, scale):
        if (i, j) in adjacent:
            shared = (s > 1 - 1e-7 and t < 1e-7) if j == i + 1 else (s < 1e-7 and t > 1 - 1e-7)
            if shared:
                continue
        e1, a1, b1 = spans[i][:3]
        e2, a2, b2 = spans[j][:3]
        t1g, t2g = a1 + s * (b1 - a1), a2 + t * (b2 - a2)
        same = seen.setdefault((e1, e2), [])
        if any(abs(x1 - t1g) < 1e-9 and abs(x2 - t2g) < 1e-9 for x1, x2 in same):
            continue
        same.append((t1g, t2g))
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
        # Only ``dist >= radius - tol`` is asked: distances_to_curve skips the foot points that cannot decide it.
        dist = np.min([distances_to_curve(bc, probes, below=radius - tol) for bc in bases],
                      axis=0).reshape(len(pieces), 3)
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

"""Which Bézier pieces of two B-spline curves can meet: box pairs by sort and sweep, and a cheap overlap screen.

Two curves of N and M Bézier pieces (§6.3) give N M piece pairs, most of which lie apart. A piece lies in the
convex hull of its control points (§2.2; rational pieces with positive weights too, §3.4), so pieces whose
control-point boxes are disjoint cannot meet (the box test of §7.5). Instead of testing all N M boxes, the
boxes of both curves are sorted by their lower x and swept (sort and sweep): a pair overlaps in x exactly when
one box starts inside the other's x range, and each such run is a contiguous slice of the sorted order, found by
binary search. The cost is O((N + M) log(N + M) + K) for K pairs overlapping in x, the y test runs on those.

:func:`maybe_overlapping` screens the survivors before the coincident-piece search (two projections of each
end onto the other piece, each a root finding): a coincident range needs two piece ends on the other piece,
and an end farther than ``tol`` from the other piece's convex hull (a lower bound of its distance to the curve)
cannot be one.
"""
import numpy as np

__all__ = ["piece_boxes", "box_pairs", "maybe_overlapping"]

#: Slack (unit-box units: the pieces are normalized) added to ``tol`` in the overlap screen, far above the
#: rounding of the de Casteljau points and projections it stands in for (a few eps for degree <= 30).
SCREEN_SLACK = 1e-12


def piece_boxes(H):
    """``(lo, hi)`` of shape ``(N, 2)``: the boxes of the projected control points of a stack ``(N, n+1, 3)`` of
    homogeneous pieces (the same arithmetic as a box of one piece, so the tests agree bit for bit)."""
    x = H[:, :, :2] / H[:, :, 2:]
    return x.min(axis=1), x.max(axis=1)


def _runs(start, stop):
    """``(owner, position)`` of every index in the half-open runs ``[start_i, stop_i)`` (empty where stop <= start)."""
    counts = np.maximum(stop - start, 0)
    total = int(counts.sum())
    owner = np.repeat(np.arange(start.size), counts)
    first = np.cumsum(counts) - counts
    pos = np.arange(total) - np.repeat(first, counts) + np.repeat(start, counts)
    return owner, pos


def box_pairs(lo1, hi1, lo2, hi2, margin):
    """Index pairs ``(i, j)`` (sorted by i, then j) of boxes that meet within ``margin``:
    ``lo1[i] <= hi2[j] + margin`` and ``lo2[j] <= hi1[i] + margin`` in both coordinates.

    Sort and sweep on x: a pair that overlaps in x has either ``lo2[j]`` in ``[lo1[i], hi1[i] + margin]`` or
    ``lo1[i]`` in ``(lo2[j], hi2[j] + margin]`` (exactly one of the two, by which box starts first), and both
    are runs of the boxes sorted by their lower x. Then the y condition, and x once more as written above.
    """
    o1 = np.argsort(lo1[:, 0], kind="stable")
    o2 = np.argsort(lo2[:, 0], kind="stable")
    x1, x2 = lo1[o1, 0], lo2[o2, 0]
    # Boxes of curve 2 starting inside box i of curve 1 (at or after its start).
    a, pa = _runs(np.searchsorted(x2, lo1[:, 0], "left"), np.searchsorted(x2, hi1[:, 0] + margin, "right"))
    # Boxes of curve 1 starting inside box j of curve 2 (strictly after its start).
    b, pb = _runs(np.searchsorted(x1, lo2[:, 0], "right"), np.searchsorted(x1, hi2[:, 0] + margin, "right"))
    i = np.concatenate([a, o1[pb]])
    j = np.concatenate([o2[pa], b])
    meet = np.all((lo1[i] <= hi2[j] + margin) & (lo2[j] <= hi1[i] + margin), axis=1)
    i, j = i[meet], j[meet]
    order = np.lexsort((j, i))
    return i[order], j[order]


def _hull_distance(H, p):
    """A lower bound of the distance from points ``p (K, 2)`` to the pieces ``H (K, n+1, 3)`` (homogeneous, positive
    weights): the largest of the distances to the control-point box and to the band of the control points
    about the chord, perpendicular and along; each holds the convex hull, which holds the piece."""
    x = H[:, :, :2] / H[:, :, 2:]
    lo, hi = x.min(axis=1), x.max(axis=1)
    out = np.max(np.maximum(lo - p, p - hi), axis=1)
    d = x[:, -1] - x[:, 0]
    ln = np.hypot(d[:, 0], d[:, 1])
    ok = ln > 0
    d = d / np.where(ok, ln, 1.0)[:, None]
    for v in (d, np.stack([-d[:, 1], d[:, 0]], axis=1)):
        e = np.einsum("kid,kd->ki", x - x[:, :1], v)
        ep = np.einsum("kd,kd->k", p - x[:, 0], v)
        gap = np.maximum(e.min(axis=1) - ep, ep - e.max(axis=1))
        out = np.maximum(out, np.where(ok, gap, -np.inf))
    return out


def maybe_overlapping(P, Q, tol):
    """Boolean ``(K,)``: False where the pieces ``P[k]``, ``Q[k]`` (stacks of normalized homogeneous control
    points, positive weights) cannot share a coincident range, because fewer than two of their four ends lie
    within ``tol`` of the other piece's convex hull. True means only "search" (always where a weight is not
    positive: the hull property needs positive weights)."""
    ends = []
    for H, G in ((P, Q), (Q, P)):
        for k in (0, -1):
            pt = H[:, k, :2] / H[:, k, 2:]
            ends.append(_hull_distance(G, pt) <= tol + SCREEN_SLACK)
    signed = np.any(P[:, :, 2] <= 0, axis=1) | np.any(Q[:, :, 2] <= 0, axis=1)
    return (np.sum(ends, axis=0) >= 2) | signed

"""Knot-segment geometry for the last coarsening pass of :mod:`.simplify` (a low-level API).

A T-mesh in index space is a set of horizontal segments ``(j, i0, i1)`` (row ``j``, columns ``i0..i1``) and
vertical ones ``(i, j0, j1)``. The last coarsening pass (:func:`trim`) shortens lines
one *knot segment* (the edge between two consecutive vertices of a line) at a time from their ends, as
Sederberg et al. 2004 remove knot segments; :func:`end_cuts` finds the ends that can go without leaving a
face that is not a rectangle. The fit and the proof come in as callbacks (:mod:`.simplify` owns them).
"""
import numpy as np


def maximal(segs):
    """The segments ``{(line, lo, hi)}`` with overlapping or touching pieces of one line joined."""
    lines = {}
    for line, lo, hi in segs:
        lines.setdefault(line, []).append((lo, hi))
    out = set()
    for line, spans in lines.items():
        spans.sort()
        lo, hi = spans[0]
        for a, b in spans[1:]:
            if a <= hi:
                hi = max(hi, b)
            else:
                out.add((line, lo, hi))
                lo, hi = a, b
        out.add((line, lo, hi))
    return out


def clip(segs, line, lo, hi):
    """The segments ``segs`` with the part of line ``line`` strictly between ``lo`` and ``hi`` removed."""
    out = set()
    for seg in segs:
        ln, x0, x1 = seg
        if ln != line or x1 <= lo or hi <= x0:
            out.add(seg)
            continue
        if x0 < lo:
            out.add((ln, x0, lo))
        if hi < x1:
            out.add((ln, hi, x1))
    return out


def _sides(perp, line, x):
    """``(before, after)``: whether a perpendicular segment at ``x`` covers line ``line`` from below / above."""
    before = after = False
    for lo, hi in perp.get(x, ()):
        before |= lo < line <= hi
        after |= lo <= line < hi
    return before, after


def end_cuts(segs, perp_segs, frame, axis):
    """Knot segments at the ends of the lines ``segs`` (one axis) that can be removed: the piece from a
    line's end to its next vertex, when that vertex is a crossing (so it becomes a T-junction, not an
    L-corner) and the end itself lies on a line that goes on (so no line is left dangling). ``perp_segs``:
    the other axis's segments, the domain boundary included; ``frame`` ``(lo, hi)``: the boundary lines of
    this axis (never cut). Candidates ``(axis, line, lo, hi)``: the piece strictly between lo and hi goes."""
    perp = {}
    for x, lo, hi in perp_segs:
        perp.setdefault(x, []).append((lo, hi))
    out = []
    for line, x0, x1 in maximal(segs):
        if line in frame:
            continue
        stops = sorted(x for x in perp if x0 <= x <= x1 and any(_sides(perp, line, x)))
        if len(stops) < 2:
            continue
        for end, nxt in ((stops[-1], stops[-2]), (stops[0], stops[1])):
            cut = (axis, line, min(end, nxt), max(end, nxt))
            if end in (x0, x1) and all(_sides(perp, line, end)) and all(_sides(perp, line, nxt)) and cut not in out:
                out.append(cut)  # a line with one knot segment: its two ends give the same cut
    return out


def cut_region(cut, reach=2):
    """The index rectangle ``(a0, a1, b0, b1)`` whose elements a cut affects (its piece, ``reach`` across)."""
    axis, line, lo, hi = cut
    if axis == 0:
        return (lo, hi, line - reach, line + reach)
    return (line - reach, line + reach, lo, hi)



def cut_regions(cuts, box):
    """:func:`cut_region` of each cut, clipped to the domain ``box`` ``(a0, a1, b0, b1)``."""
    r = np.array([cut_region(c) for c in cuts], dtype=np.int64).reshape(-1, 4)
    b = np.asarray(box)
    r[:, 0::2], r[:, 1::2] = np.maximum(r[:, 0::2], b[0::2]), np.minimum(r[:, 1::2], b[1::2])
    return [tuple(x) for x in r.tolist()]


def applied(segs, cuts):
    """The ``[horizontal, vertical]`` segments after the cuts."""
    new = [set(segs[0]), set(segs[1])]
    for axis, line, lo, hi in cuts:
        new[axis] = clip(new[axis], line, lo, hi)
    return new


def trim(segs, frames, box, fitted, tol, refit, bounds, limit, tries=30, singles=16):
    """Shorten lines by their end knot segments where the bound is low. ``segs``: the mesh's
    ``[horizontal, vertical]`` segments inside the domain ``box``; ``frames``: its boundary lines per axis;
    ``fitted``: ``(ts, element bounds)``; ``refit(segs)``: ``(ts, element bounds)`` of the fitted T-spline on
    those segments, or ``None``; ``bounds(regions, err)``: the largest element bound in each index rectangle.

    First in batches (at most ``tries`` trials): every cut whose region's bound is at most ``limit * tol``,
    all at once; a failed trial keeps the cuts whose region still met ``tol`` (or the half that hurt least).
    Then one cut at a time, lowest bound first (at most ``singles`` trials), for the cuts a batch could not
    place. A trial is kept only when the refit has fewer points and its proven bound holds everywhere.
    Returns ``(ts, err)``."""
    ts, err = fitted

    def cuts_of(segs):
        return end_cuts(segs[0], segs[1], frames[0], 0) + end_cuts(segs[1], segs[0], frames[1], 1)

    def better(t2e2):
        return t2e2 is not None and t2e2[1].max() <= tol and t2e2[0].count < ts.count

    cands = None
    for _ in range(tries):
        if cands is None:
            cuts = cuts_of(segs)
            ce = bounds(cut_regions(cuts, box), err)
            cands = [cuts[k] for k in np.argsort(ce, kind="stable").tolist() if ce[k] <= tol * limit]
        if not cands:
            break
        new = applied(segs, cands)
        out = refit(new)
        if better(out):
            segs, (ts, err), cands = new, out, None
            continue
        if out is None:
            cands = cands[:len(cands) // 2]
            continue
        ue = bounds(cut_regions(cands, box), out[1])
        order = np.argsort(ue, kind="stable")
        keep = max(int(np.count_nonzero(ue <= tol)), len(cands) // 2)
        keep = keep if keep < len(cands) else len(cands) // 2
        cands = [cands[k] for k in order[:keep].tolist()]
    cuts = cuts_of(segs)
    ce = bounds(cut_regions(cuts, box), err)
    tried = 0
    for k in np.argsort(ce, kind="stable").tolist():
        if tried >= singles or ce[k] > tol:
            break
        if cuts[k] not in cuts_of(segs):  # an earlier cut changed this line's end
            continue
        tried += 1
        new = applied(segs, [cuts[k]])
        out = refit(new)
        if better(out):
            segs, (ts, err) = new, out
    return ts, err

"""Knot-segment geometry for the last coarsening pass of :mod:`.simplify` (a low-level API).

A T-mesh in index space is a set of horizontal segments ``(j, i0, i1)`` (row ``j``, columns ``i0..i1``) and
vertical ones ``(i, j0, j1)``. The pass of :func:`cagd_wb.core.tspline.simplify.trim_segments` shortens lines
one *knot segment* (the edge between two consecutive vertices of a line) at a time from their ends, as
Sederberg et al. 2004 remove knot segments; these helpers find the ends that can go without leaving a face
that is not a rectangle.
"""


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


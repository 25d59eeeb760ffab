"""Coincident pieces (§7.1): two algebraic curves that share more than mn points share a component (Bezout),
so they are reported as parameter ranges and the rest of the curves is intersected normally.

Public names: :func:`overlaps`, :func:`piece_overlaps`, :func:`project_param`, :func:`join_ranges`,
:func:`sub_ranges`, :func:`drop_in_overlaps`.
"""
import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.intersect.curves import as_curve, normalize_stack, normalizer, span
from cagd_wb.core.intersect.pairs import box_pairs, maybe_overlapping, piece_boxes
from cagd_wb.core.roots import bernstein_roots
from cagd_wb.core.validate import as_tolerance

__all__ = ["overlaps", "piece_overlaps", "project_param", "join_ranges", "sub_ranges", "drop_in_overlaps"]


def project_param(h, p, lo=0.0, hi=1.0):
    """Parameter in ``[lo, hi]`` of the point of the Bézier curve ``h`` (homogeneous) closest to p: the ends and
    the roots of ``(C - p).C' = 0``; with C = X/W, C' = (X'W - XW')/W^2, ``(X - pW).(X'W - XW') = 0`` is
    polynomial."""
    x = h[:, :2]
    w = h[:, 2]
    xw = [bn.multiply(bn.hodograph(x[:, c]), w) - bn.multiply(x[:, c], bn.hodograph(w)) for c in range(2)]
    f = sum(bn.multiply(x[:, c] - p[c] * w, xw[c]) for c in range(2))
    cands = [lo, hi]
    if np.any(f):
        r = bernstein_roots(f)
        cands += list(r[(r >= lo) & (r <= hi)])
    cands = np.array(cands)
    pts = bn.project(bn.de_casteljau(h, cands))
    return float(cands[np.argmin(np.hypot(*(pts - p).T))])


def _end_contacts(P, Q, tol):
    """The ends of either piece that lie on the other one: distinct ``(s, t)`` pairs."""
    contacts = []
    for u, h_from, h_to, first in ((0.0, P, Q, True), (1.0, P, Q, True), (0.0, Q, P, False), (1.0, Q, P, False)):
        pt = bn.project(bn.de_casteljau(h_from, u))
        v = project_param(h_to, pt)
        q = bn.project(bn.de_casteljau(h_to, v))
        if np.hypot(*(q - pt)) <= tol:
            contacts.append((u, v) if first else (v, u))
    uniq = []
    for c in contacts:
        if all(abs(c[0] - d[0]) > 1e-9 or abs(c[1] - d[1]) > 1e-9 for d in uniq):
            uniq.append(c)
    return uniq


def _shares_range(P, Q, sa, sb, ta, tb, tol):
    """True when more than mn points of P over ``[sa, sb]`` lie on Q over ``[ta, tb]``: a shared component
    (Bezout: two degree m, n curves share at most mn points otherwise)."""
    k = (P.shape[0] - 1) * (Q.shape[0] - 1) + 2
    fr = np.arange(1, k + 1) / (k + 1)
    pts = bn.project(bn.de_casteljau(P, sa + (sb - sa) * fr))
    for p in pts:
        v = project_param(Q, p, min(ta, tb), max(ta, tb))
        q = bn.project(bn.de_casteljau(Q, v))
        if np.hypot(*(q - p)) > tol:
            return False
    return True


def piece_overlaps(P, Q, tol):
    """Coincident ranges ``[((s0, s1), (t0, t1))]`` of two Bézier pieces (homogeneous): ends of the shared piece
    are ends of one of them (§7.1)."""
    uniq = _end_contacts(P, Q, tol)
    found = []
    for i in range(len(uniq)):
        for j in range(i + 1, len(uniq)):
            (sa, ta), (sb, tb) = sorted([uniq[i], uniq[j]])
            if sb - sa <= 1e-9 or abs(tb - ta) <= 1e-9:
                continue
            if _shares_range(P, Q, sa, sb, ta, tb, tol):
                found.append(((sa, sb), (ta, tb)))
    return found


def sub_ranges(ranges):
    """The complement in [0, 1] of a union of ranges, as a list of (a, b) with b - a > 0."""
    pts = sorted((min(r), max(r)) for r in ranges)
    out, cur = [], 0.0
    for a, b in pts:
        if a > cur + 1e-12:
            out.append((cur, a))
        cur = max(cur, b)
    if cur < 1 - 1e-12:
        out.append((cur, 1.0))
    return out


def join_ranges(out):
    """Overlap ranges ``[s0, s1, t0, t1]`` of consecutive B-spline pieces joined where they continue each other."""
    out = sorted(out)
    joined = []
    for o in out:
        if joined and abs(o[0] - joined[-1][1]) <= 1e-12 * max(1.0, abs(o[0])) and \
                abs(o[2] - joined[-1][3]) <= 1e-9 * max(1.0, abs(o[2])):
            joined[-1][1], joined[-1][3] = o[1], o[3]
        else:
            joined.append(list(o))
    return joined


def drop_in_overlaps(arr, ovl, c1, c2):
    """Rows ``(s, t, ...)`` that lie on a coincident range (its ends, the joints of pieces inside it) belong to
    the overlap: dropped."""
    if not ovl or arr.shape[0] == 0:
        return arr
    w1, w2 = 1e-9 * span(c1), 1e-9 * span(c2)
    keep = np.ones(arr.shape[0], dtype=bool)
    for s0, s1, t0, t1 in ovl:
        on_s = (arr[:, 0] >= min(s0, s1) - w1) & (arr[:, 0] <= max(s0, s1) + w1)
        on_t = (arr[:, 1] >= min(t0, t1) - w2) & (arr[:, 1] <= max(t0, t1) + w2)
        keep &= ~(on_s & on_t)
    return arr[keep]


def overlaps(c1, c2, tol=1e-9):
    """Parameter ranges ``[((s0, s1), (t0, t1)), ...]`` where the curves coincide (t0 belongs to s0)."""
    tol = as_tolerance(tol, "tol")
    A = as_curve(c1, "curve 1")
    B = as_curve(c2, "curve 2")
    centre, r = normalizer(A, B)
    HA = normalize_stack(np.stack([h for h, *_ in A]), centre, r)
    HB = normalize_stack(np.stack([h for h, *_ in B]), centre, r)
    ia, ib = box_pairs(*piece_boxes(HA), *piece_boxes(HB), 1e-9)  # the pairs whose boxes meet (sort and sweep)
    search = maybe_overlapping(HA[ia], HB[ib], tol)
    out = []
    for i, j in zip(ia[search].tolist(), ib[search].tolist()):
        (_, a0, a1, _), (_, b0, b1, _) = A[i], B[j]
        for (sa, sb), (ta, tb) in piece_overlaps(HA[i], HB[j], tol):
            out.append([a0 + (a1 - a0) * sa, a0 + (a1 - a0) * sb, b0 + (b1 - b0) * ta, b0 + (b1 - b0) * tb])
    return [((a, b), (c, d)) for a, b, c, d in join_ranges(out)]

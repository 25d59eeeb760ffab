"""Certified distance between a polynomial B-spline and the exact offset (ch. 12, interval arithmetic).

For every parameter box ``[t]`` (m its centre, r its radius) the error ``E = A - O`` is enclosed twice and the
two enclosures are intersected:

- the mean value form ``E([t]) ⊂ E(m) + E'([t]) [-r, r]`` (12.21)-(12.24), and
- the second-order Taylor form ``E([t]) ⊂ E(m) + E'(m) [-r, r] + E''([t]) [0, r^2] / 2``, whose excess shrinks
  like ``r^3`` (the widths of the separate enclosures of ``A'`` and ``O'`` no longer multiply r),

where ``O'`` and ``O''`` are enclosed from interval Bernstein bounds (12.69) of the base's ``P'``, ``P''`` and
``P'''`` (the quotient rule for rational pieces), all outward rounded (:mod:`.rounded`). Boxes are bisected
until the bound is certified; each round bounds the boxes of all spans in one numpy pass.

Public: :func:`certify_bound` (one spline), :func:`certify_runs` (the parts between cusps, each with its own
target), :func:`group_pieces` (the base pieces stacked by degree and kind, kept by the OffsetCurve).
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.offset.base import extract_homogeneous
from cagd_wb.core.interval import FastInterval, round_down, round_up
from cagd_wb.core.interval.rounding import EPS
from cagd_wb.errors import DomainError, GeometryError

def _enclose_segments(c, u0, u1, mag=None):
    """Enclosures ``(lo, hi)`` (M, dim) of M polynomials over the u-boxes ``[u0_k, u1_k]`` (one pass for all).

    ``c`` (M, n+1, dim) holds the Bernstein coefficients on [0, 1] of the polynomial of box k. Two de Casteljau
    subdivisions (§2.4) give the Bernstein coefficients of the segment: at ``u1`` (left part, ``[0, u1]``), then
    of that part at ``r = u0/u1`` rounded down, so that the segment ``[r u1, u1]`` holds ``[u0, u1]``; their hull
    bounds the polynomial there (convex hull, (12.69)). Each level is a convex combination erring by at most
    ``4 u max|c|`` (u = eps/2: ``1 - s``, two products, a sum); the ``2n`` levels are covered by the a-priori
    slack ``(8n + 16) eps max|c|``, twice the bound, plus 1e-300 for underflow.
    """
    n = c.shape[1] - 1
    mag = _hull(np.abs(c), np.maximum) if mag is None else mag
    slack = (8 * n + 16) * EPS * mag + 1e-300
    if n == 0:
        v = c[:, 0]
        return FastInterval(round_down(v - slack), round_up(v + slack))
    s = u1[:, None, None]
    q = 1.0 - s
    pts, left = c, [c[:, :1]]
    for _ in range(n):
        pts = q * pts[:, :-1] + s * pts[:, 1:]
        left.append(pts[:, :1])
    pos = u1 > 0
    r = np.where(pos, np.minimum(np.maximum(round_down(u0 / np.where(pos, u1, 1.0)), 0.0), 1.0), 0.0)
    s = r[:, None, None]
    q = 1.0 - s
    pts = np.concatenate(left, axis=1)
    right = [pts[:, -1:]]
    for _ in range(n):
        pts = q * pts[:, :-1] + s * pts[:, 1:]
        right.append(pts[:, -1:])
    seg = np.concatenate(right, axis=1)
    return FastInterval(round_down(_hull(seg, np.minimum) - slack), round_up(_hull(seg, np.maximum) + slack))


def _hull(c, op):
    """``op`` (``np.minimum`` or ``np.maximum``) over axis 1 of ``c`` (M, n+1, dim): the same values as
    ``c.min(axis=1)`` / ``c.max(axis=1)`` (exact operations), a few times faster for small n than a
    reduction along that strided axis."""
    out = c[:, 0]
    for k in range(1, c.shape[1]):
        out = op(out, c[:, k])
    return out


def _coef_slack(c, order):
    """Rounding error of hodograph coefficients ``n(n-1).. Delta^k`` computed in floating point."""
    n = c.shape[0] - 1
    return (2 ** order) * math.perm(n, order) * (order + 1) * 2 * EPS * np.abs(c).max(axis=0)


def _cols(iv):
    """The columns of an (M, dim) interval as a list of (M,) intervals."""
    return [FastInterval(iv.lo[:, j], iv.hi[:, j]) for j in range(iv.lo.shape[1])]


def _recip_masked(iv, bad):
    """``1 / [lo, hi]`` where ``lo > 0``; elsewhere a placeholder, and ``bad`` (M,) is set there (in place)."""
    ok = iv.lo > 0
    bad |= ~ok
    lo = np.where(ok, iv.lo, 1.0)
    hi = np.where(ok, iv.hi, 1.0)
    return FastInterval(round_down(1.0 / hi), round_up(1.0 / lo))


def _to_unit(t, a, h, down):
    """``u = (t - a)/(b - a)`` pushed outward, clipped to [0, 1]; ``h`` is ``b - a`` rounded to nearest.

    Three roundings (``b - a``, ``t - a``, the quotient) err by at most ``3u |v| + O(u^2)``, and one ulp
    is at least ``u |v|`` (u = 2^-53): four ulps cover them.
    """
    v = (t - a) / h
    for _ in range(4):
        v = round_down(v) if down else round_up(v)
    return np.clip(v, 0.0, 1.0)


class _BaseGroup:
    """Base pieces of one degree and kind, stacked for batched enclosures: homogeneous coefficients ``H``
    (G, n+1, 3) and their first three hodographs with the slack of their floating-point differences."""

    def __init__(self, pieces, index):
        self.index = np.asarray(index)
        self.rational = pieces[0].rational
        n = pieces[0].bez.degree
        self.H = np.stack([p.h for p in pieces])
        # bn.hodograph and _coef_slack on every piece at once (the coefficient axis is axis 1 here).
        d = [self.H]
        for k in range(1, 4):
            d.append((d[-1].shape[1] - 1) * np.diff(d[-1], axis=1) if n >= k else np.zeros((len(pieces), 1, 3)))
        self.H1, self.H2, self.H3 = d[1], d[2], d[3]
        # max |coefficient| of each piece and hodograph (the slack of _enclose_segments), gathered per box.
        self.M0, self.M1, self.M2, self.M3 = (_hull(np.abs(x), np.maximum) for x in d)
        mag = np.abs(self.H).max(axis=1)
        self.S1, self.S2, self.S3 = ((2 ** k) * math.perm(n, k) * (k + 1) * 2 * EPS * mag for k in (1, 2, 3))
        self.a = np.array([p.a for p in pieces])
        self.h = np.array([p.b - p.a for p in pieces])
        # d/dt = (1/h) d/du with h = b - a enclosed (b - a is rounded to nearest: one ulp each way holds it).
        self.inv_lo = round_down(1.0 / round_up(self.h))
        self.inv_hi = round_up(1.0 / round_down(self.h))


def group_pieces(pieces):
    """The base pieces (:class:`~cagd_wb.core.offset.base.BasePiece`) grouped by (degree, rational), each
    group stacked for batched enclosures (the OffsetCurve keeps the result: :attr:`OffsetCurve.base_groups`)."""
    keys = {}
    for i, p in enumerate(pieces):
        keys.setdefault((p.bez.degree, p.rational), []).append(i)
    return [_BaseGroup([pieces[i] for i in idx], idx) for idx in keys.values()]


def _base_groups(oc):
    return oc.base_groups


def _enclose_widened(c, slack, u0, u1, mag=None):
    iv = _enclose_segments(c, u0, u1, mag)
    return FastInterval(round_down(iv.lo - slack), round_up(iv.hi + slack))


def _offset_box_terms(g, loc, d, t0, t1, m):
    """For boxes in base group ``g`` (``loc``: local piece indices): enclosures of the offset's t-derivatives.

    Returns ``(o0, o1m, o1, o2, bad)``: ``O(m)``, ``O'(m)``, ``O'([t])``, ``O''([t])`` as (x, y) pairs of
    intervals, and ``bad`` where a denominator (``w`` or ``|P'|``) could not be certified positive. With the
    u-derivatives of the base piece, ``O = P + d J(P')/|P'|``, ``O' = P' f`` with ``f = 1 + d kappa``,
    ``kappa = c/s^3``, ``c = P' x P''``, ``s = |P'|`` (8.2), and ``O'' = P'' f + d kappa' P'`` with
    ``kappa' = (c' s^2 - 3 c (P'.P''))/s^5``, ``c' = P' x P'''``; ``d/dt = (1/h) d/du``. A rational piece goes
    through the quotient rule ``P = H/w``, ``P' = (H' - w'P)/w``, ``P'' = (H'' - 2w'P' - w''P)/w``,
    ``P''' = (H''' - 3w'P'' - 3w''P' - w'''P)/w``. Points m and boxes are evaluated together (first M
    entries: the points).
    """
    M = t0.size
    a, h = g.a[loc], g.h[loc]
    u0 = np.concatenate([_to_unit(m, a, h, True), _to_unit(t0, a, h, True)])
    u1 = np.concatenate([_to_unit(m, a, h, False), _to_unit(t1, a, h, False)])
    loc2 = np.concatenate([loc, loc])
    bad2 = np.zeros(2 * M, dtype=bool)
    h0 = _cols(_enclose_segments(g.H[loc2], u0, u1, g.M0[loc2]))
    h1 = _cols(_enclose_widened(g.H1[loc2], g.S1[loc2], u0, u1, g.M1[loc2]))
    h2 = _cols(_enclose_widened(g.H2[loc2], g.S2[loc2], u0, u1, g.M2[loc2]))
    # P''' enters O'' only, which is needed on the boxes alone (rows M..2M-1) for a polynomial piece.
    if g.rational:
        h3 = _cols(_enclose_widened(g.H3[loc2], g.S3[loc2], u0, u1, g.M3[loc2]))
    else:
        h3 = _cols(_enclose_widened(g.H3[loc], g.S3[loc], u0[M:], u1[M:], g.M3[loc]))
    if g.rational:
        w1, w2, w3 = h1[2], h2[2], h3[2]
        rw = _recip_masked(h0[2], bad2)
        p0 = [v * rw for v in h0[:2]]
        p1 = [(v - w1 * p) * rw for v, p in zip(h1[:2], p0)]
        p2 = [(v - 2.0 * (w1 * q) - w2 * p) * rw for v, p, q in zip(h2[:2], p0, p1)]
        p3 = [(v - 3.0 * (w1 * r) - 3.0 * (w2 * q) - w3 * p) * rw for v, p, q, r in zip(h3[:2], p0, p1, p2)]
    else:
        p0, p1, p2, p3 = h0[:2], h1[:2], h2[:2], h3[:2]
    (x1, y1), (x2, y2), (x3, y3) = p1, p2, p3
    s2 = x1.sqr() + y1.sqr()
    rs = _recip_masked(s2.sqrt(), bad2)
    rs2 = rs.sqr()
    c = x1 * y2 - y1 * x2
    fac = 1.0 + d * (c * (rs * rs2))
    inv = FastInterval(g.inv_lo[loc2], g.inv_hi[loc2])
    o1 = [(x1 * fac) * inv, (y1 * fac) * inv]
    pt, bx = slice(None, M), slice(M, None)
    o0 = ((p0[0] + d * (y1 * rs))[pt], (p0[1] - d * (x1 * rs))[pt])
    # The second derivative on the boxes only.
    x1, y1, x2, y2, s2, rs, rs2, c, fac = (v[bx] for v in (x1, y1, x2, y2, s2, rs, rs2, c, fac))
    if g.rational:
        x3, y3 = x3[bx], y3[bx]
    c1 = x1 * y3 - y1 * x3
    dot = x1 * x2 + y1 * y2
    kp = (c1 * s2 - 3.0 * (c * dot)) * (rs * rs2.sqr())
    inv2 = inv[bx].sqr()
    o2 = ((x2 * fac + d * (kp * x1)) * inv2, (y2 * fac + d * (kp * y1)) * inv2)
    return o0, (o1[0][pt], o1[1][pt]), (o1[0][bx], o1[1][bx]), o2, bad2[pt] | bad2[bx]

# --- certification of a spline ---------------------------------------------------------------------------------
class _SpanStack:
    """The approximant's Bézier spans stacked for batched enclosures: coefficients (S, p+1, 2), hodographs."""

    def __init__(self, spline):
        if spline.weights is not None and np.ptp(spline.weights) > 0:
            raise GeometryError("certify() bounds a polynomial B-spline; this one is rational")
        H, self.a, self.b = extract_homogeneous(spline)      # all spans in one batch (§6.3)
        self.C = (H[:, :, :-1] / H[:, :, -1:])[:, :, :2]
        p = self.C.shape[1] - 1
        S = self.C.shape[0]
        self.C1 = p * np.diff(self.C, axis=1) if p else np.zeros((S, 1, 2))
        # _coef_slack for every span at once: 2^k n!/(n-k)! (k+1) 2 eps max|c| (k = 1, 2).
        mag = np.abs(self.C).max(axis=1)
        self.S1 = (2 ** 1) * math.perm(p, 1) * 2 * 2 * EPS * mag
        self.C2 = p * (p - 1) * np.diff(self.C, 2, axis=1) if p >= 2 else np.zeros((S, 1, 2))
        self.S2 = (2 ** 2) * math.perm(p, 2) * 3 * 2 * EPS * mag
        self.h = self.b - self.a
        self.inv_lo = round_down(1.0 / round_up(self.h))
        self.inv_hi = round_up(1.0 / round_down(self.h))
        self.M0, self.M1, self.M2 = (_hull(np.abs(x), np.maximum) for x in (self.C, self.C1, self.C2))


def _initial_boxes(sp, breaks):
    """Four boxes per span, split at the base's piece boundaries (a box must lie in one base piece)."""
    e = sp.a[:, None] + np.arange(5)[None, :] * ((sp.b - sp.a) / 4)[:, None]     # np.linspace(a, b, 5)
    e[:, -1] = sp.b
    t0, t1 = e[:, :-1].ravel(), e[:, 1:].ravel()
    si = np.repeat(np.arange(sp.a.size), 4)
    u = np.asarray(breaks, dtype=float)
    k = np.clip(np.searchsorted(t0, u, side="right") - 1, 0, max(t0.size - 1, 0))
    inside = (t0[k] < u) & (u < t1[k]) if t0.size else np.zeros(0, dtype=bool)
    if not inside.any():
        return t0, t1, si
    # Each box cut at the breaks inside it: the parts start at its start and at those breaks.
    starts = np.concatenate([t0, u[inside]])
    owner = np.concatenate([np.arange(t0.size), k[inside]])
    order = np.lexsort((starts, owner))
    starts, owner = starts[order], owner[order]
    same = np.concatenate([owner[1:] == owner[:-1], [False]])
    ends = np.where(same, np.roll(starts, -1), t1[owner])
    return starts, ends, si[owner]


def certify_bound(oc, spline, tol=None, max_boxes=400000):
    """Proven upper bound of ``max |spline(t) - O(t)|`` by the interval mean value form on t-boxes.

    Boxes start as four per span of the spline (split at the base's piece boundaries); every box lies in
    one span and one base piece. A box whose bound exceeds the target (``1.1 x the largest sampled error``,
    clamped to ``[tol/20, tol]``) is bisected until none does or the box budget is spent; the result is the
    largest bound of the final boxes (infinite when a box cannot be bounded, e.g. where the hodograph
    vanishes). Each bisection round bounds all open boxes of all spans at once (:func:`_round_bounds`).
    """
    d = oc.distance
    (a, b), (s0, s1) = oc.domain, spline.domain
    if s0 < a or s1 > b:
        raise DomainError(f"the spline's domain [{s0:g}, {s1:g}] leaves the offset's domain [{a:g}, {b:g}]")
    sp = _SpanStack(spline)
    groups = _base_groups(oc)
    starts = np.array([p.a for p in oc.base_pieces])
    t0, t1, si = _initial_boxes(sp, starts[1:])
    us = np.linspace(0.0, 1.0, 33)
    sample = np.minimum(sp.a[:, None] + sp.h[:, None] * us[None, :], sp.b[:, None]).ravel()
    vals = np.einsum("uk,skd->sud", bn.basis(sp.C.shape[1] - 1, us), sp.C).reshape(-1, 2)
    measured = float(np.linalg.norm(vals - oc.derivatives(sample, 0)[0][:, :2], axis=1).max())
    target = 1.1 * measured + 1e-300
    if tol is not None:
        # Refining far below the tolerance buys nothing: 5% of tol is tight enough.
        target = min(max(target, 0.05 * tol), tol)
    elif measured < 1e-14 * max(1.0, np.abs(spline.points).max()):
        target = 1e-13 * max(1.0, np.abs(spline.points).max())
    final = []
    total = 0
    while t0.size:
        total += t0.size
        bnd = _round_bounds(groups, starts, sp, d, t0, t1, si)
        over = bnd > target
        final.append(bnd[~over])
        if not over.any():
            break
        if total > max_boxes or np.any((t1 - t0)[over] <= 1e-15 * np.maximum(1.0, np.abs(t0[over]))):
            final.append(bnd[over])
            break
        t0, t1, si = t0[over], t1[over], si[over]
        m = 0.5 * (t0 + t1)
        t0, t1, si = np.concatenate([t0, m]), np.concatenate([m, t1]), np.concatenate([si, si])
    vals = [f.max() for f in final if f.size]
    return float(round_up(max(vals))) if vals else 0.0


def certify_runs(oc, spline, tol, cuts, max_boxes=400000):
    """:func:`certify_bound` of the parts of ``spline`` between consecutive ``cuts`` (the runs), all parts in
    one pass a bisection round: ``(R,)`` proven bounds, one a part. Every part keeps its own target
    (1.1 x its own largest sampled error, clamped to ``[tol/20, tol]``), box budget and stop, so each
    bound is the one :func:`certify_bound` gives that part alone."""
    d = oc.distance
    sp = _SpanStack(spline)
    groups = _base_groups(oc)
    starts = np.array([p.a for p in oc.base_pieces])
    cuts = np.asarray(cuts, dtype=float)
    R = cuts.size - 1
    run_of = lambda t: np.clip(np.searchsorted(cuts, t, side="right") - 1, 0, R - 1)  # noqa: E731
    t0, t1, si = _initial_boxes(sp, starts[1:])
    us = np.linspace(0.0, 1.0, 33)
    sample = np.minimum(sp.a[:, None] + sp.h[:, None] * us[None, :], sp.b[:, None]).ravel()
    vals = np.einsum("uk,skd->sud", bn.basis(sp.C.shape[1] - 1, us), sp.C).reshape(-1, 2)
    err = np.linalg.norm(vals - oc.derivatives(sample, 0)[0][:, :2], axis=1).reshape(sp.a.size, -1).max(axis=1)
    span_run = run_of(0.5 * (sp.a + sp.b))
    measured = np.zeros(R)
    np.maximum.at(measured, span_run, err)
    target = np.minimum(np.maximum(1.1 * measured + 1e-300, 0.05 * tol), tol)
    best = np.zeros(R)
    total = np.zeros(R, dtype=np.int64)
    while t0.size:
        run = span_run[si]
        np.add.at(total, run, 1)
        bnd = _round_bounds(groups, starts, sp, d, t0, t1, si)
        over = bnd > target[run]
        np.maximum.at(best, run[~over], bnd[~over])
        if not over.any():
            break
        tiny = over & ((t1 - t0) <= 1e-15 * np.maximum(1.0, np.abs(t0)))
        stop = np.zeros(R, dtype=bool)
        stop[run[tiny]] = True
        stop |= total > max_boxes
        done = over & stop[run]
        np.maximum.at(best, run[done], bnd[done])
        go = over & ~stop[run]
        t0, t1, si = t0[go], t1[go], si[go]
        m = 0.5 * (t0 + t1)
        t0, t1, si = np.concatenate([t0, m]), np.concatenate([m, t1]), np.concatenate([si, si])
    return round_up(best)


def _round_bounds(groups, starts, sp, d, t0, t1, si):
    """Upper bounds of ``|A(t) - O(t)|`` on every box ``[t0, t1]`` (span ``si``), all boxes in one pass.

    With ``E = A - O``, m the box's midpoint and r its radius, two enclosures of ``E([t])``, intersected:
    the mean value form ``E(m) + E'([t]) [-r, r]`` (12.21)-(12.24) and the second-order Taylor form
    ``E(m) + E'(m) [-r, r] + E''([t]) [0, r^2] / 2``, whose excess shrinks like ``r^3`` instead of ``r^2``
    (the widths of the separate enclosures of A' and O' no longer multiply r). Every term is an
    outward-rounded enclosure; NaN or an uncertified denominator gives infinity.
    """
    m = 0.5 * (t0 + t1)
    M = t0.size
    with np.errstate(all="ignore"):
        a, h = sp.a[si], sp.h[si]
        si2 = np.concatenate([si, si])
        u0 = np.concatenate([_to_unit(m, a, h, True), _to_unit(t0, a, h, True)])
        u1 = np.concatenate([_to_unit(m, a, h, False), _to_unit(t1, a, h, False)])
        pt, bx = slice(None, M), slice(M, None)
        a0 = _cols(_enclose_segments(sp.C[si], u0[pt], u1[pt], sp.M0[si]))
        inv = FastInterval(sp.inv_lo[si2], sp.inv_hi[si2])
        a1 = [v * inv for v in _cols(_enclose_widened(sp.C1[si2], sp.S1[si2], u0, u1, sp.M1[si2]))]
        inv2 = inv[bx].sqr()
        a2 = [v * inv2 for v in _cols(_enclose_widened(sp.C2[si], sp.S2[si], u0[bx], u1[bx], sp.M2[si]))]
        r = np.maximum(round_up(m - t0), round_up(t1 - m))
        rad = FastInterval(-r, r)
        rad2 = FastInterval(np.zeros_like(r), round_up(r * r))
        pidx = np.clip(np.searchsorted(starts, m, side="right") - 1, 0, starts.size - 1)
        bnd = np.empty(M)
        for g in groups:
            if len(groups) == 1:
                sel, loc = slice(None), pidx
            else:
                sel = np.flatnonzero(np.isin(pidx, g.index))
                loc = np.searchsorted(g.index, pidx[sel])
            o0, o1m, o1, o2, bad = _offset_box_terms(g, loc, d, t0[sel], t1[sel], m[sel])
            mag2 = None
            for j in range(2):
                e0 = a0[j][sel] - o0[j]
                first = e0 + (a1[j][bx][sel] - o1[j]) * rad[sel]
                second = e0 + (a1[j][pt][sel] - o1m[j]) * rad[sel] + (0.5 * (a2[j][sel] - o2[j])) * rad2[sel]
                e = FastInterval(np.maximum(first.lo, second.lo), np.minimum(first.hi, second.hi))
                mag2 = e.sqr() if mag2 is None else mag2 + e.sqr()
            b = round_up(np.sqrt(mag2.hi))
            b[bad] = np.inf
            bnd[sel] = b
    return np.where(np.isnan(bnd), np.inf, bnd)



"""Interval subdivision (§7.6): split at horizontal and vertical tangents, then boxes spanned by the ends of
monotone pieces, halved by evaluation only.

Public names: :func:`interval_subdivision`, :func:`monotone_breaks`.
"""
import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.intersect.clip import MAX_TASKS
from cagd_wb.core.intersect.layout import to_stack
from cagd_wb.core.intersect.subdivision import STALL_BOXES, segment_closest, segment_hits
from cagd_wb.core.intersect.tangency import clip_delta, stalled_regions
from cagd_wb.core.roots import EPS, bernstein_roots
from cagd_wb.errors import ConvergenceError

__all__ = ["interval_subdivision", "monotone_breaks", "INTERVAL_GAP"]

#: Distance (unit-box units) the curves reach around a contact region cut out of this method's boxes. The box
#: spanned by the ends of a monotone piece is as large as the piece, so boxes next to a contact of order k separate
#: only where the curves are farther apart than the boxes are large: about ``0.1 rho / gap`` live boxes remain for
#: a region of half-width rho, which stays far below the work bound only for a gap this large (1e-5, as for
#: subdivision's flat pieces, leaves some 2000 at contact order 3).
INTERVAL_GAP = 1e-3


def monotone_breaks(h):
    """Parameters in (0, 1) where x' or y' vanishes (§7.6): roots of ``X'W - XW'`` and ``Y'W - YW'``."""
    w = h[:, 2]
    out = []
    for c in range(2):
        x = h[:, c]
        if np.allclose(w, w[0]):
            num = bn.hodograph(x)
        else:
            num = bn.multiply(bn.hodograph(x), w) - bn.multiply(x, bn.hodograph(w))
        if np.any(np.abs(num) > 1e-14 * max(1.0, np.abs(num).max())) and num.size > 1:
            r = bernstein_roots(num)
            out.append(r[(r > 1e-12) & (r < 1 - 1e-12)])
    return np.unique(np.concatenate(out)) if out else np.zeros(0)


def _pieces(h):
    br = np.concatenate([[0.0], monotone_breaks(h), [1.0]])
    return br[:-1], br[1:]


def _ev(h, u):
    return bn.project(bn.horner(h, u))


def _small_hits(ps0, ps1, qt0, qt1, s0, s1, t0, t1, small):
    """Candidates of pairs of small boxes, their chords met as segments (end points (k, 2))."""
    u, v = segment_hits(ps0.T, ps1.T, qt0.T, qt1.T)
    # A tangency at the end of a monotone piece (an extremum): the chords may touch only within rounding.
    nu, nv, dist = segment_closest(ps0.T, ps1.T, qt0.T, qt1.T)
    miss = ~np.isfinite(u) & (dist <= small)
    u, v = np.where(miss, nu, u), np.where(miss, nv, v)
    hit = np.isfinite(u)
    return (s0 + (s1 - s0) * u)[hit], (t0 + (t1 - t0) * v)[hit]


def interval_subdivision(P, Q, small=1e-7, max_tasks=MAX_TASKS, max_levels=80, regions=None):
    """§7.6 on the homogeneous curves P, Q ``(n+1, 3)``: monotone pieces; the ends of a monotone piece span its
    bounding box; halve by evaluation. Returns candidate ``(s, t)`` arrays.

    With a list ``regions``, tangencies are searched and cut out of the boxes as in
    :func:`~.subdivision.subdivision` (a sub-range of a monotone piece is monotone, so the cut boxes are
    boxes of the method again, their ends evaluated anew)."""
    delta = float(clip_delta(to_stack(P[None]), to_stack(Q[None]))[0])
    stall = STALL_BOXES
    a0, a1 = _pieces(P)
    b0, b1 = _pieces(Q)
    s0, s1 = np.repeat(a0, b0.size), np.repeat(a1, b0.size)
    t0, t1 = np.tile(b0, a0.size), np.tile(b1, a0.size)
    ps0, ps1, qt0, qt1 = _ev(P, s0), _ev(P, s1), _ev(Q, t0), _ev(Q, t1)
    out_s, out_t = [], []
    margin = 64 * EPS
    for _ in range(max_levels):
        if s0.size == 0:
            break
        lo_p, hi_p = np.minimum(ps0, ps1), np.maximum(ps0, ps1)
        lo_q, hi_q = np.minimum(qt0, qt1), np.maximum(qt0, qt1)
        meet = np.all((lo_p <= hi_q + margin) & (lo_q <= hi_p + margin), axis=1)
        s0, s1, t0, t1, ps0, ps1, qt0, qt1 = (x[meet] for x in (s0, s1, t0, t1, ps0, ps1, qt0, qt1))
        both = (np.hypot(*(ps1 - ps0).T) <= small) & (np.hypot(*(qt1 - qt0).T) <= small)
        if both.any():
            s, t = _small_hits(ps0[both], ps1[both], qt0[both], qt1[both], s0[both], s1[both], t0[both], t1[both],
                               small)
            out_s.append(s), out_t.append(t)
        rest = ~both
        s0, s1, t0, t1, ps0, ps1, qt0, qt1 = (x[rest] for x in (s0, s1, t0, t1, ps0, ps1, qt0, qt1))
        if s0.size == 0:
            break
        if regions is not None and s0.size > stall:
            cut = stalled_regions(P, Q, s0, s1, t0, t1, delta, regions, INTERVAL_GAP)
            if cut is not None:
                s0, s1, t0, t1 = cut
                ps0, ps1, qt0, qt1 = _ev(P, s0), _ev(P, s1), _ev(Q, t0), _ev(Q, t1)
            stall = 2 * max(stall, s0.size)
            if s0.size == 0:
                break
        if s0.size * 4 > max_tasks:
            raise ConvergenceError(f"interval subdivision exceeded its work bound of {max_tasks} box pairs")
        sm, tm = 0.5 * (s0 + s1), 0.5 * (t0 + t1)
        pm, qm = _ev(P, sm), _ev(Q, tm)
        s0, s1 = np.concatenate([s0, s0, sm, sm]), np.concatenate([sm, sm, s1, s1])
        t0, t1 = np.concatenate([t0, tm, t0, tm]), np.concatenate([tm, t1, tm, t1])
        ps0, ps1 = np.concatenate([ps0, ps0, pm, pm]), np.concatenate([pm, pm, ps1, ps1])
        qt0, qt1 = np.concatenate([qt0, qm, qt0, qm]), np.concatenate([qm, qt1, qm, qt1])
    else:
        raise ConvergenceError(f"interval subdivision did not finish in {max_levels} levels")
    return (np.concatenate(out_s), np.concatenate(out_t)) if out_s else (np.zeros(0), np.zeros(0))

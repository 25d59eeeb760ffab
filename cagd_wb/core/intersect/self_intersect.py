"""Self-intersections of a planar curve: split into pieces that cannot meet themselves, clip every pair.

Public names: :func:`self_intersections`, :func:`is_monotone`.
"""
import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.intersect.clip import clip_engine
from cagd_wb.core.intersect.curves import as_curve, box_meet, normalize, normalizer
from cagd_wb.core.intersect.layout import to_stack
from cagd_wb.core.intersect.tangency import finish
from cagd_wb.core.intersect.overlaps import piece_overlaps
from cagd_wb.core.validate import as_count, as_tolerance
from cagd_wb.errors import GeometryError

__all__ = ["self_intersections", "is_monotone"]


def is_monotone(h):
    """True when the hodograph's control vectors lie in an open half-plane (§2.7): the piece is monotone in
    some direction and cannot meet itself. Rational: the Bernstein coefficients of ``X'W - XW'``."""
    w = h[:, 2]
    if np.allclose(w, w[0]):
        d = np.diff(h[:, :2] / h[:, 2:], axis=0)
    else:
        d = np.stack([bn.multiply(bn.hodograph(h[:, c]), w) - bn.multiply(h[:, c], bn.hodograph(w))
                      for c in range(2)], axis=1)
    d = d[np.hypot(d[:, 0], d[:, 1]) > 1e-14 * max(1.0, np.abs(d).max())]
    if d.shape[0] == 0:
        return False
    ang = np.sort(np.mod(np.arctan2(d[:, 1], d[:, 0]), 2 * np.pi))
    gaps = np.diff(np.concatenate([ang, [ang[0] + 2 * np.pi]]))
    return bool(gaps.max() > np.pi + 1e-9)


def _simple_pieces(pieces, centre, r, max_depth):
    """Normalized pieces ``(h, u0, u1)`` that cannot meet themselves (:func:`is_monotone`, or ``max_depth``
    halvings), sorted by parameter."""
    simple = []
    for h, a0, a1, _ in pieces:
        stack = [(normalize(h, centre, r), a0, a1, 0)]
        while stack:
            hh, u0, u1, depth = stack.pop()
            if depth >= max_depth or is_monotone(hh):
                simple.append((hh, u0, u1))
                continue
            left, right = bn.subdivide(hh, 0.5)
            m = 0.5 * (u0 + u1)
            stack += [(right, m, u1, depth + 1), (left, u0, m, depth + 1)]
    simple.sort(key=lambda p: p[1])
    return simple


def self_intersections(curve, tol=1e-9, max_depth=30):
    """``(k, 2)`` array of ``(s, t)``, ``s < t``, where a planar curve crosses itself.

    The curve is split until every piece's hodograph lies in an open half-plane (then the piece is monotone in
    one direction and cannot meet itself); every pair of pieces is intersected by Bézier clipping and the
    shared ends of neighbouring pieces are dropped.
    """
    tol = as_tolerance(tol, "tol")
    max_depth = as_count(max_depth, "max_depth", minimum=1, maximum=60)
    pieces = as_curve(curve, "curve")
    centre, r = normalizer(pieces)
    simple = _simple_pieces(pieces, centre, r, max_depth)
    rows = []
    for i in range(len(simple)):
        for j in range(i + 1, len(simple)):
            hp, a0, a1 = simple[i]
            hq, b0, b1 = simple[j]
            if not box_meet(hp, hq, 1e-9):
                continue
            if piece_overlaps(hp, hq, tol):
                raise GeometryError("the curve retraces itself (a piece coincides with another one)")
            _, s, t, _ = clip_engine(to_stack(hp[None]), to_stack(hq[None]))
            s, t, _ = finish(hp, hq, s, t, max(tol, 1e-12))
            for si, ti in zip(s, t):
                gs, gt = a0 + (a1 - a0) * si, b0 + (b1 - b0) * ti
                if abs(gt - gs) > 1e-7 * max(1.0, abs(a1 - a0)) and not (abs(si - 1) < 1e-9 and abs(ti) < 1e-9):
                    rows.append((gs, gt))
    if not rows:
        return np.zeros((0, 2))
    arr = np.array(sorted(rows))
    keep = [0]
    for k in range(1, len(arr)):
        if np.abs(arr[k] - arr[keep[-1]]).max() > 1e-8:
            keep.append(k)
    return arr[keep]

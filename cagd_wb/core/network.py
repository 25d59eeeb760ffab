"""Sorting an unordered set of curves into a Gordon network (for :func:`cagd_wb.core.gordon.gordon`).

A user selects the curves of a network in any order and direction. :func:`sort_network` finds which curves
meet (closest samples within a sample spacing), splits them into the two families of the network (the meeting
graph must be bipartite: curves of one family do not meet), orders each family by where it crosses the first
curve of the other, and reverses curves so that every curve of a family runs the same way.
"""
import numpy as np

from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.errors import GeometryError

SAMPLES = 257


def reversed_curve(c):
    """The same point set traversed backwards: ``t -> a + b - t`` (knots mirrored, points reversed)."""
    a, b = c.domain
    knots = (a + b) - c.knots[::-1]
    w = None if c.weights is None else c.weights[::-1]
    return BSplineCurve(c.degree, knots, c.points[::-1], w)


def _samples(c):
    a, b = c.domain
    t = np.linspace(a, b, SAMPLES)
    pts = c.evaluate(t)
    spacing = float(np.linalg.norm(np.diff(pts, axis=0), axis=1).max())
    return t, pts, spacing


def _closest(sa, sb):
    """``(distance, ta, tb)`` of the closest sample pair of two sampled curves."""
    (ta, pa, _), (tb, pb, _) = sa, sb
    d = np.linalg.norm(pa[:, None, :] - pb[None, :, :], axis=2)
    i, j = np.unravel_index(int(np.argmin(d)), d.shape)
    return float(d[i, j]), float(ta[i]), float(tb[j])


def sort_network(curves, names=None):
    """``(u_curves, v_curves, u_names, v_names)``: the two families of a curve network, ordered and oriented.

    ``names`` label the curves in messages (default ``curves[k]``). The family of ``curves[0]`` is u.
    Raises :class:`GeometryError` when fewer than 4 curves are given, when a curve meets no other, or when
    the meeting graph is not two families (three curves meeting each other).
    """
    curves = list(curves)
    names = list(names) if names is not None else [f"curves[{k}]" for k in range(len(curves))]
    if len(curves) < 4:
        raise GeometryError(f"curves: a network needs at least 2 curves in each direction, got {len(curves)} curves")
    samples = [_samples(c) for c in curves]
    n = len(curves)
    meet = np.zeros((n, n), dtype=bool)
    where = {}
    for i in range(n):
        for j in range(i + 1, n):
            d, ti, tj = _closest(samples[i], samples[j])
            if d <= 1.5 * max(samples[i][2], samples[j][2]):
                meet[i, j] = meet[j, i] = True
                where[(i, j)], where[(j, i)] = (ti, tj), (tj, ti)
    family = -np.ones(n, dtype=int)
    family[0] = 0
    queue = [0]
    for k in queue:
        for m in np.flatnonzero(meet[k]):
            if family[m] < 0:
                family[m] = 1 - family[k]
                queue.append(int(m))
            elif family[m] == family[k]:
                raise GeometryError(f"curves: {names[k]} and {names[m]} meet but so do both with a third curve: "
                                    "the selection is not a network of two directions")
    lonely = [names[k] for k in range(n) if family[k] < 0]
    if lonely:
        raise GeometryError(f"curves: {', '.join(lonely)} meets no curve of the network")
    fam = [list(np.flatnonzero(family == 0)), list(np.flatnonzero(family == 1))]
    if min(len(f) for f in fam) < 2:
        raise GeometryError(f"curves: a network needs at least 2 curves in each direction, got {len(fam[0])} and "
                            f"{len(fam[1])}")
    orders = []
    for this, other in ((fam[0], fam[1]), (fam[1], fam[0])):
        ref = other[0]
        for k in this:
            if not meet[k, ref]:
                raise GeometryError(f"curves: {names[k]} does not meet {names[ref]}")
        orders.append(sorted(this, key=lambda k: where[(ref, k)][0]))
    # Each family is ordered along the other's first curve (in that curve's own direction); every curve is then
    # turned to run from the first to the last curve of the other family, which leaves both reference curves
    # as they are: the two orders and the two directions agree.
    out_curves, out_names = [], []
    for this, other in ((orders[0], orders[1]), (orders[1], orders[0])):
        first, last = other[0], other[-1]
        oriented = []
        for k in this:
            c = curves[k]
            if meet[k, first] and meet[k, last] and where[(k, first)][0] > where[(k, last)][0]:
                c = reversed_curve(c)
            oriented.append(c)
        out_curves.append(oriented)
        out_names.append([names[k] for k in this])
    return out_curves[0], out_curves[1], out_names[0], out_names[1]

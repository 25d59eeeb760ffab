"""Two B-spline surfaces sharing an edge merged into one gap-free T-spline (seed Fig. 15.13).

Builds a :class:`.surface.TSpline`, so it sits above :mod:`.surface` (which does not import it).
"""
import numpy as np

from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.tspline.surface import TSpline
from cagd_wb.errors import DegreeError, GeometryError


def _mults(knots):
    vals, counts = np.unique(np.asarray(knots, dtype=float), return_counts=True)
    return dict(zip(vals.tolist(), counts.tolist()))


def _occurrence_map(knots, merged):
    """Index in ``merged`` of each position of ``knots`` (the o-th copy of a value goes to its o-th copy)."""
    out, seen = [], {}
    merged = np.asarray(merged)
    for x in np.asarray(knots, dtype=float).tolist():
        o = seen.get(x, 0)
        seen[x] = o + 1
        out.append(int(np.searchsorted(merged, x, "left")) + o)
    return out


def _check_pair(a, b):
    """Degrees ``(p, q)`` of two clamped, odd-degree surfaces with the same t range (else the error)."""
    p, q = a.degree_u, a.degree_v
    if (b.degree_u, b.degree_v) != (p, q):
        raise DegreeError(f"degrees differ: ({p}, {q}) and ({b.degree_u}, {b.degree_v})")
    if p % 2 == 0 or q % 2 == 0:
        raise DegreeError(f"degrees ({p}, {q}): T-splines here need odd degrees")
    for srf, name in ((a, "first"), (b, "second")):
        for k, d in ((srf.knots_u, p), (srf.knots_v, q)):
            if not (np.all(k[:d + 1] == k[0]) and np.all(k[-d - 1:] == k[-1])):
                raise GeometryError(f"the {name} surface must have clamped knot vectors")
    va, vb = np.asarray(a.knots_v, float), np.asarray(b.knots_v, float)
    if va[0] != vb[0] or va[-1] != vb[-1]:
        raise GeometryError(f"t ranges differ: [{va[0]:g}, {va[-1]:g}] and [{vb[0]:g}, {vb[-1]:g}]")
    return p, q


def _seam_curve(srf, col, q, union):
    """Column ``col`` of ``srf`` as a B-spline curve in t, refined to the union t knot vector."""
    w = None if srf.weights is None else srf.weights[col]
    c = BSplineCurve(q, srf.knots_v, srf.points[col], w)
    m = _mults(srf.knots_v)
    extra = [x for x, n in union.items() for _ in range(n - m.get(x, 0))]
    return c.refine(extra) if extra else c


def _shared_seam(a, b, q, union, tol):
    """The seam as ``a``'s last column and ``b``'s first, both on the union knots; they must agree."""
    ca, cb = _seam_curve(a, -1, q, union), _seam_curve(b, 0, q, union)
    gap = float(np.abs(ca.points - cb.points).max())
    wa = np.ones(ca.points.shape[0]) if ca.weights is None else ca.weights
    wb = np.ones(cb.points.shape[0]) if cb.weights is None else cb.weights
    if gap > tol * max(1.0, float(np.abs(ca.points).max())) or np.abs(wa - wb).max() > tol:
        raise GeometryError(f"the surfaces do not share the seam: their boundary curves differ by {gap:.3g}")
    return ca.points, wa


class _Net:
    """Anchors, points, weights and the vertex number of each anchor, filled column by column."""

    def __init__(self):
        self.anchors, self.points, self.weights, self.vid = [], [], [], {}

    def add(self, i, j, x, w):
        self.vid[(i, j)] = len(self.anchors)
        self.anchors.append((i, j))
        self.points.append(x)
        self.weights.append(w)

    def add_columns(self, srf, cols, first, rows):
        """Columns ``first..`` of ``srf`` at index columns ``cols``, its rows at index rows ``rows``."""
        w = np.ones(srf.points.shape[:2]) if srf.weights is None else srf.weights
        for k, c in zip(range(first, first + len(cols)), cols):
            for l, r in enumerate(rows):
                self.add(c, r, srf.points[k, l], w[k, l])

    def grid_edges(self, cols, rows, seam):
        """Edges along ``rows`` between ``cols`` and along every column but the seam."""
        vid = self.vid
        edges = []
        for r in rows:
            edges += [(vid[(c, r)], vid[(c2, r)]) for c, c2 in zip(cols[:-1], cols[1:])]
        for c in cols:
            if c != seam:
                edges += [(vid[(c, r)], vid[(c, r2)]) for r, r2 in zip(rows[:-1], rows[1:])]
        return edges


def merge_bsplines(a, b, tol=1e-9):
    """One gap-free T-spline from two B-spline surfaces that share an edge (Fig. 15.13).

    ``a``'s boundary ``s = end`` must be ``b``'s boundary ``s = start`` (the same curve, possibly with
    different t knot vectors); both clamped, of the same odd degrees and t range. ``b``'s s parameter is
    shifted to continue ``a``'s. The seam column carries the union of both t knot vectors, so its rows
    from ``b`` end in T-junctions on ``a``'s side and vice versa. The T-spline equals ``a`` and ``b`` on
    their parts of the domain (p-fold seam knot: C0 there, as the two surfaces are).
    """
    p, q = _check_pair(a, b)
    va, vb = np.asarray(a.knots_v, float), np.asarray(b.knots_v, float)
    ma, mb = _mults(va), _mults(vb)
    union = {x: max(ma.get(x, 0), mb.get(x, 0)) for x in sorted(set(ma) | set(mb))}
    V = np.array([x for x, n in union.items() for _ in range(n)])
    ua = np.asarray(a.knots_u, float)
    ub = np.asarray(b.knots_u, float) - float(b.knots_u[0]) + float(ua[-1])
    U = np.concatenate([ua[:-(p + 1)], [float(ua[-1])] * p, ub[p + 1:]])
    seam_pts, seam_w = _shared_seam(a, b, q, union, tol)
    na, nb = a.points.shape[0], b.points.shape[0]
    hs, ht = (p + 1) // 2, (q + 1) // 2
    rows_a = [_occurrence_map(va, V)[r + ht] for r in range(a.points.shape[1])]
    rows_b = [_occurrence_map(vb, V)[r + ht] for r in range(b.points.shape[1])]
    seam = na - 1 + hs
    net = _Net()
    net.add_columns(a, list(range(hs, seam)), 0, rows_a)
    for l in range(seam_pts.shape[0]):
        net.add(seam, l + ht, seam_pts[l], seam_w[l])
    net.add_columns(b, list(range(seam + 1, seam + nb)), 1, rows_b)
    edges = net.grid_edges(list(range(hs, seam + 1)), rows_a, seam)
    edges += net.grid_edges(list(range(seam, seam + nb)), rows_b, seam)
    srows = list(range(ht, ht + seam_pts.shape[0]))
    edges += [(net.vid[(seam, r)], net.vid[(seam, r2)]) for r, r2 in zip(srows[:-1], srows[1:])]
    return TSpline((p, q), U, V, np.array(net.anchors), np.array(net.points), np.array(net.weights),
                   np.array(edges))

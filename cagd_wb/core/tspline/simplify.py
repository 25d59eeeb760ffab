"""T-spline simplification with a proven error bound (seed §15.7, Figs. 15.10-15.12).

A B-spline surface (or a T-spline) ``S`` in, a T-spline ``T`` with far fewer control points out, with
``max |S(s,t) - T(s,t)| <= tol`` over the whole domain **proven**, not sampled.

Method (bottom-up, after Sederberg et al. 2004, "T-spline simplification and local refinement"):

1. ``T`` lives in ``S``'s index space (the same knot vectors), so both have the same Bézier elements: the
   union of their knot lines is ``S``'s grid. Its T-mesh is the union of the sides of a set of *cells*
   (index rectangles) that tile the domain, plus the boundary band of ``(p-1)/2`` lines that odd degree
   needs (:mod:`.tmesh`). Start with one cell (a single Bézier patch).
2. Fit ``T``'s control points by least squares to ``S`` at ``(p+1) x (q+1)`` points inside every element
   (the rational basis ``B_i / sum B_j`` of (15.7) with unit weights, so the fit is linear); a fit that
   misses ``tol`` by a little is refitted with its worst elements weighted up (:func:`checked_fit`).
3. Bound the error on every element (:func:`error_bound`) and split the worst cells (above
   ``max(tol, worst / WORST_FIRST)``) across their longer side at the middle index line, the new line
   overhanging into the next cell; T-junctions that end up facing each other across a face are joined
   (second rule of §15.7.1). Repeat until the bound holds everywhere.
4. Coarsen: undo splits whose halves lie below ``MERGE * tol``, then drop overhangs; then remove knot
   *segments* (Sederberg et al.'s per-segment removal, not whole rows): join adjacent cells that share a
   whole side and cut overhangs out of cells where the bound is low (:func:`_merge_segments`). Each step is
   kept only when the refit has fewer points and its proven bound still holds. Last, lines are shortened
   knot segment by knot segment from their ends (:mod:`.simplify_trim`, :func:`trim_segments`): in
   batches, then single cuts, lowest bound first; this removes the long lines of the early bisections,
   which no join of two whole cells can.

The proof (:func:`.simplify_bound.element_bounds`, re-exported here): on one element ``T = N_T / W_T`` and
``S = N_S / W_S`` with Bézier nets from extraction, so ``T - S = (N_T W_S - N_S W_T) / (W_T W_S)``. The
numerator is a polynomial of degree ``(2p, 2q)`` whose Bernstein coefficients are products of the nets (exact
formula, :func:`.simplify_bound.product`); by the convex hull property its Euclidean norm is at most the
largest norm of its coefficients, and each denominator is at least its smallest Bézier coefficient. The
rounding of the extraction and the products is bounded from magnitude nets (the same sums over ``|c| |P|``,
all ``c >= 0``) and added, so the bound holds for the surfaces the stored doubles define.
"""
import math
import warnings
from collections import namedtuple

import numpy as np

from cagd_wb.core.progress import current
from cagd_wb.core.tspline.simplify_bound import (element_bounds, error_bound, gamma, net_pair,  # noqa: F401
                                                 padded, product)
from cagd_wb.core.tspline.simplify_trim import clip, trim
from cagd_wb.core.validate import as_count, as_tolerance
from cagd_wb.errors import ConvergenceError, GeometryError, TopologyError

#: A round splits only the cells whose bound exceeds ``max(tol, worst / WORST_FIRST)``: the error is driven
#: down where it is largest first, since a split usually cuts it ~10x and splitting every cell above tol at
#: once overshoots (measured on the bench bumps: 238-255 points instead of 287-445 for 40 x 40).
WORST_FIRST = 4.0
#: The merge pass tries to undo the splits whose two halves are both below ``MERGE * tol``.
MERGE = 0.5
#: A fit whose bound misses tol by less than ``RESCUE_RANGE`` times is refitted ``RESCUE`` times with the
#: worst elements weighted up (:func:`checked_fit`); on the 40 x 40 bench bumps this took the points kept
#: from 169 / 182 / 159 to 141 / 138 / 158 (more rescues, or a wider range, kept more points).
RESCUE = 2
#: The knot-segment pass (:func:`_merge_segments`) tries cells whose bound is below ``SEGMENT_MERGE * tol``.
#: Measured on the 40 x 40 bench bumps (seeds 1-3; 5-7 beside them): 0.5 kept 141 / 138 / 158 (260 / 154 /
#: 162), 0.6 keeps 116 / 134 / 147 (222 / 129 / 141), 0.7 kept 116 / 160 / 150, 0.9 kept 130 / 158 / 172.
SEGMENT_MERGE = 0.6
RESCUE_RANGE = 3.0
TRIM = 0.75

class Trials:
    """The progress of one simplification, counted in trial fits (each a least-squares fit and its proven
    bound, the unit of work): ``tick()`` reports one more of about ``total`` (the refinement rounds and the
    coarsening tries together) and raises CancelledError when the work was cancelled (:mod:`cagd_wb.core.progress`).
    """

    def __init__(self, progress, total):
        self.progress, self.total, self.done = progress, total, 0

    def tick(self):
        self.progress.step(self.done, max(self.total, self.done + 1))
        self.done += 1


NO_TRIALS = None  # the coarsening passes' default: no progress to report


def _tick(trials):
    if trials is not None:
        trials.tick()


Simplified = namedtuple("Simplified", "tspline bound reached rounds message")
Simplified.__doc__ = """Result of :func:`simplify_report`: the T-spline, its proven bound ``max |S - T|``, whether
``tol`` was reached (``False``: the input itself is returned as a T-spline), refinement rounds and a
sentence saying what happened."""


def as_reference(surface):
    """The input as a T-spline in its own index space (a B-spline surface becomes its full grid)."""
    from cagd_wb.core.bspline import BSplineSurface
    from cagd_wb.core.tspline.surface import TSpline
    if isinstance(surface, TSpline):
        return surface
    if isinstance(surface, BSplineSurface):
        return TSpline.from_bspline(surface)
    raise GeometryError(f"surface: expected a BSplineSurface or a TSpline, got {type(surface).__name__} "
                        f"(convert it to a B-spline surface first, in FreeCAD with toBSpline())")


# --- T-mesh from cells ---------------------------------------------------------------------------
def _vertices(hseg, vseg):
    """Vertices ``{(i, j)}`` of a set of horizontal ``(j, i0, i1)`` and vertical ``(i, j0, j1)`` segments:
    their ends and their crossings."""
    H = np.array(sorted(hseg), dtype=np.int64).reshape(-1, 3)
    V = np.array(sorted(vseg), dtype=np.int64).reshape(-1, 3)
    pts = {(int(c), int(r)) for r, c0, c1 in H for c in (c0, c1)}
    pts |= {(int(c), int(r)) for c, r0, r1 in V for r in (r0, r1)}
    hit = ((H[:, None, 1] <= V[None, :, 0]) & (V[None, :, 0] <= H[:, None, 2]) &
           (V[None, :, 1] <= H[:, None, 0]) & (H[:, None, 0] <= V[None, :, 2]))
    a, b = np.nonzero(hit)
    pts |= set(zip(V[b, 0].tolist(), H[a, 0].tolist()))
    return pts


def _edges(pts, hseg, vseg):
    """Edges between consecutive vertices of a line where a segment covers the gap."""
    vid = {v: k for k, v in enumerate(pts)}
    edges = []
    for axis, segs in ((0, hseg), (1, vseg)):
        lines = {}
        for v in pts:
            line, x = (v[1], v[0]) if axis == 0 else (v[0], v[1])
            lines.setdefault(line, []).append(x)
        cover = {}
        for line, x0, x1 in segs:
            cover.setdefault(line, []).append((x0, x1))
        for line, xs in lines.items():
            xs.sort()
            spans = cover.get(line, [])
            for x, y in zip(xs[:-1], xs[1:]):
                if any(x0 <= x and y <= x1 for x0, x1 in spans):
                    a, b = ((x, line), (y, line)) if axis == 0 else ((line, x), (line, y))
                    edges.append((vid[a], vid[b]))
    return edges


class _Layout:
    """Index-space geometry of the reference: the element lines, the band of boundary lines."""

    def __init__(self, ref):
        p, q = ref.degree
        self.degree = (p, q)
        self.h = ((p + 1) // 2, (q + 1) // 2)
        self.ns, self.nt = ref.knots_s.size, ref.knots_t.size
        self.knots = (ref.knots_s, ref.knots_t)

    def segments(self, cells, extra):
        """Segments of the cells' sides, the joins ``extra`` and the boundary band."""
        (p, q), (hs, ht), ns, nt = self.degree, self.h, self.ns, self.nt
        hseg, vseg = set(extra[0]), set(extra[1])
        for a0, a1, b0, b1 in cells:
            hseg |= {(b0, a0, a1), (b1, a0, a1)}
            vseg |= {(a0, b0, b1), (a1, b0, b1)}
        for c in list(range(hs, p)) + list(range(ns - p, ns - hs)):
            vseg.add((c, ht, nt - 1 - ht))
        for r in list(range(ht, q)) + list(range(nt - q, nt - ht)):
            hseg.add((r, hs, ns - 1 - hs))
        pts = _vertices(hseg, vseg)
        for c, r in pts:  # the band: continue every line that meets the domain boundary to the mesh edge
            if r == q and q > ht:
                vseg.add((c, ht, q))
            if r == nt - 1 - q and q > ht:
                vseg.add((c, nt - 1 - q, nt - 1 - ht))
            if c == p and p > hs:
                hseg.add((r, hs, p))
            if c == ns - 1 - p and p > hs:
                hseg.add((r, ns - 1 - p, ns - 1 - hs))
        return hseg, vseg

    def tspline(self, cells, extra, max_joins=10000):
        """The valid T-spline (zero control points) whose mesh the cells define; facing T-junctions are
        joined by adding segments to ``extra`` (in place)."""
        from cagd_wb.core.tspline.surface import TSpline
        from cagd_wb.core.tspline.tmesh import TMesh
        for _ in range(max_joins):
            hseg, vseg = self.segments(cells, extra)
            pts = sorted(_vertices(hseg, vseg))
            edges = _edges(pts, hseg, vseg)
            ij = np.array(pts, dtype=np.int64)
            mesh = TMesh(self.degree, self.knots[0], self.knots[1], ij, edges, validate=False)
            joins = 0
            for k in range(ij.shape[0]):
                pair = mesh.connectable(k)
                if pair is not None:
                    (ia, ja), (ib, jb) = mesh.ij[pair[0]].tolist(), mesh.ij[pair[1]].tolist()
                    if ja == jb:
                        extra[0].add((ja, min(ia, ib), max(ia, ib)))
                    else:
                        extra[1].add((ia, min(ja, jb), max(ja, jb)))
                    joins += 1
            if not joins:
                return TSpline(self.degree, self.knots[0], self.knots[1], ij, np.zeros((ij.shape[0], 3)),
                               None, edges)
        raise ConvergenceError("simplify: joining facing T-junctions did not settle")


# --- fitting -------------------------------------------------------------------------------------
def _samples(n):
    """Bernstein matrix ``(n+1, n+1)`` at ``n+1`` points strictly inside [0, 1]."""
    x = (np.arange(n + 1) + 0.5) / (n + 1)
    return np.stack([math.comb(n, k) * x ** k * (1 - x) ** (n - k) for k in range(n + 1)], axis=1)


def reference_samples(ref):
    """``S`` at the fitting points of every element ``(E, p+1, q+1, 3)``."""
    p, q = ref.degree
    bs, bt = _samples(p), _samples(q)
    h = np.einsum("ai,eijd,bj->eabd", bs, ref.nets, bt)
    return h[..., :3] / h[..., 3:]


def fit_system(ts):
    """``(R, F)`` of :func:`fit`: each blending function of every element at its fitting points (the basis
    ``B_i / sum B_j`` of (15.7) with unit weights) ``(E, k, samples)``, and their numbers ``(E, k)`` (``n`` in
    the padding). A refit of the same T-mesh with other weights reuses them."""
    p, q = ts.degree
    A, F = padded(ts.extraction)
    F = np.where(F < 0, ts.count, F)
    R = np.matmul(A, np.kron(_samples(p), _samples(q)).T)
    return R / R.sum(axis=1, keepdims=True), F


def fit(ts, targets, weights=None, system=None):
    """Least-squares control points of ``ts`` (unit weights: the basis ``B_i / sum B_j`` of (15.7)) to the
    ``targets`` ``(E, p+1, q+1, 3)`` at the fitting points of every element, each element's squares weighted
    by ``weights`` ``(E,)`` (default 1); a new T-spline. ``system``: :func:`fit_system` of ``ts``."""
    n = ts.count
    R, F = fit_system(ts) if system is None else system
    tgt = targets.reshape(R.shape[0], -1, 3)
    G = np.matmul(R, R.transpose(0, 2, 1))
    rl = np.matmul(R, tgt)
    if weights is not None:
        G, rl = G * weights[:, None, None], rl * weights[:, None, None]
    idx = (F[:, :, None] * (n + 1) + F[:, None, :]).ravel()
    gram = np.bincount(idx, weights=G.ravel(), minlength=(n + 1) ** 2).reshape(n + 1, n + 1)[:n, :n]
    rhs = np.stack([np.bincount(F.ravel(), weights=rl[..., d].ravel(), minlength=n + 1)[:n]
                    for d in range(3)], axis=1)
    try:  # Cholesky only as the test of positive definiteness: numpy has no triangular solve, and one LU
        np.linalg.cholesky(gram)  # solve of the Gram matrix costs half of the two general solves with L
        pts = np.linalg.solve(gram, rhs)
    except np.linalg.LinAlgError:  # linearly dependent blending functions: the minimum-norm solution
        pts = np.linalg.lstsq(gram, rhs, rcond=None)[0]
    return ts.with_points(pts, np.ones(n))


def checked_fit(mesh, targets, ref, rn, tol, rescue=RESCUE):
    """:func:`fit` and its proven element bounds ``(ts, err)``; when the bound misses ``tol`` by less than
    ``RESCUE_RANGE`` times, refit with the squares of the elements above ``tol / 2`` weighted up by
    ``(err / (tol / 2))^2`` (Lawson's iteration towards the minimax fit, which the max-norm bound rewards),
    at most ``rescue`` times, keeping the best."""
    system = fit_system(mesh)
    ts = fit(mesh, targets, system=system)
    err = element_bounds(ts, ref, rn)
    w = np.ones(err.size)
    for _ in range(rescue):
        worst = float(err.max())
        if worst <= tol or worst > RESCUE_RANGE * tol:
            break
        w = w * np.maximum(1.0, err / (0.5 * tol)) ** 2
        t2 = fit(mesh, targets, w, system)
        e2 = element_bounds(t2, ref, rn)
        if e2.max() < worst:
            ts, err = t2, e2
    return ts, err


# --- refinement ----------------------------------------------------------------------------------
def _split(cell):
    a0, a1, b0, b1 = cell
    ds, dt = a1 - a0, b1 - b0
    sa = [(a0, (a0 + a1) // 2), ((a0 + a1) // 2, a1)] if ds >= 2 and ds >= dt else [(a0, a1)]
    sb = [(b0, (b0 + b1) // 2), ((b0 + b1) // 2, b1)] if dt >= 2 and dt >= ds else [(b0, b1)]
    if len(sa) == 2 and len(sb) == 2:
        sb = [(b0, b1)]
    return [(x0, x1, y0, y1) for x0, x1 in sa for y0, y1 in sb]


def _cell_errors(cells, err, ext, knots):
    """Largest element bound inside each cell ``(len(cells),)``."""
    ks, kt = knots
    out = np.zeros(len(cells))
    for k, (a0, a1, b0, b1) in enumerate(cells):
        e0, e1 = np.searchsorted(ext.su, ks[a0]), np.searchsorted(ext.su, ks[a1])
        f0, f1 = np.searchsorted(ext.tu, kt[b0]), np.searchsorted(ext.tu, kt[b1])
        block = err[e0:e1, f0:f1]
        out[k] = block.max() if block.size else 0.0
    return out


def _refine(cells, bad, h, extra, log=None):
    """Split the bad cells across their longer side, the new line overhanging into the next cell on both
    ends (so that the T-junction extensions of one split do not meet, which keeps the blending functions
    summing to one in the simple cases; the bound never relies on it). A bad cell that is one index interval
    both ways splits the cells within the reach ``h - 1`` of it instead. Adds the overhangs to ``extra``
    (in place)."""
    C = np.array(cells, dtype=np.int64).reshape(-1, 4)
    bad = np.asarray(bad, dtype=bool).copy()
    single = bad & (C[:, 1] - C[:, 0] < 2) & (C[:, 3] - C[:, 2] < 2)
    for g in C[single]:
        bad |= ((C[:, 0] <= g[1] + h[0] - 1) & (g[0] - h[0] + 1 <= C[:, 1]) & (C[:, 2] <= g[3] + h[1] - 1) &
                (g[2] - h[1] + 1 <= C[:, 3]))
    am, bm = (C[:, 0] + C[:, 1]) // 2, (C[:, 2] + C[:, 3]) // 2
    for k in np.nonzero(bad)[0].tolist():
        a0, a1, b0, b1 = C[k].tolist()
        kids = _split((a0, a1, b0, b1))
        if len(kids) > 1 and kids[0][1] != a1:
            x = am[k]
            dn = (C[:, 3] == b0) & (C[:, 0] <= x) & (x <= C[:, 1])
            up = (C[:, 2] == b1) & (C[:, 0] <= x) & (x <= C[:, 1])
            seg = (int(x), int(C[dn, 2].max()) if dn.any() else b0, int(C[up, 3].min()) if up.any() else b1)
            if log is not None:
                log.append((tuple(C[k].tolist()), tuple(kids), 1, None if seg in extra[1] else seg))
            extra[1].add(seg)
        if len(kids) > 1 and kids[0][3] != b1:
            y = bm[k]
            lf = (C[:, 1] == a0) & (C[:, 2] <= y) & (y <= C[:, 3])
            rt = (C[:, 0] == a1) & (C[:, 2] <= y) & (y <= C[:, 3])
            seg = (int(y), int(C[lf, 0].max()) if lf.any() else a0, int(C[rt, 1].min()) if rt.any() else a1)
            if log is not None:
                log.append((tuple(C[k].tolist()), tuple(kids), 0, None if seg in extra[0] else seg))
            extra[0].add(seg)
    out = []
    for c, b in zip(cells, bad.tolist()):
        out.extend(_split(c) if b else [c])
    return out


def _merge(lay, cells, extra, log, fitted, tol, ref, rn, targets, tries=8, trials=NO_TRIALS):
    """Coarsen after the bound holds: undo the last splits whose halves are still cells and lie well below
    ``tol`` (all at once, then the better half of them, ...), keeping a merge only when the refitted
    T-spline has fewer points and its proven bound still holds. Returns ``(ts, element bounds)``."""
    ts, err = fitted
    ext = ref.extraction
    for _ in range(tries):
        ce = dict(zip(cells, _cell_errors(cells, err.reshape(ext.shape), ext, lay.knots).tolist()))
        cand = [rec for rec in log if all(k in ce for k in rec[1]) and max(ce[k] for k in rec[1]) <= tol * MERGE]
        cand.sort(key=lambda rec: max(ce[k] for k in rec[1]))
        done = False
        while cand and not done:
            kids = {k for rec in cand for k in rec[1]}
            new_cells = [c for c in cells if c not in kids] + [rec[0] for rec in cand]
            new_extra = (set(extra[0]), set(extra[1]))
            for rec in cand:
                if rec[3] is not None:
                    new_extra[rec[2]].discard(rec[3])
            _tick(trials)
            try:
                t2, e2 = checked_fit(lay.tspline(new_cells, new_extra), targets, ref, rn, tol)
            except TopologyError:  # a join left behind by an undone split: not this merge
                e2 = None
            if e2 is not None and e2.max() <= tol and t2.count < ts.count:
                gone = {id(rec) for rec in cand}
                log[:] = [rec for rec in log if id(rec) not in gone]
                cells[:] = new_cells
                extra[0].clear(), extra[0].update(new_extra[0])
                extra[1].clear(), extra[1].update(new_extra[1])
                ts, err, done = t2, e2, True
            else:
                cand = cand[:len(cand) // 2]
        if not done:
            break
    return _drop_overhangs(lay, cells, extra, log, (ts, err), tol, ref, rn, targets, trials=trials)


def _drop_overhangs(lay, cells, extra, log, fitted, tol, ref, rn, targets, tries=6, trials=NO_TRIALS):
    """Then try to drop overhangs (all, then halves of them, lowest error first) under the same rule."""
    ts, err = fitted
    ext = ref.extraction
    ce = dict(zip(cells, _cell_errors(cells, err.reshape(ext.shape), ext, lay.knots).tolist()))
    recs = [rec for rec in log if rec[3] is not None and rec[3] in extra[rec[2]]]
    recs.sort(key=lambda rec: max(ce.get(k, tol) for k in rec[1]))
    for _ in range(tries):
        if not recs:
            break
        new_extra = (set(extra[0]), set(extra[1]))
        for rec in recs:
            new_extra[rec[2]].discard(rec[3])
        _tick(trials)
        try:
            t2, e2 = checked_fit(lay.tspline(cells, new_extra), targets, ref, rn, tol)
        except TopologyError:
            e2 = None
        if e2 is not None and e2.max() <= tol and t2.count < ts.count:
            extra[0].clear(), extra[0].update(new_extra[0])
            extra[1].clear(), extra[1].update(new_extra[1])
            return t2, e2
        recs = recs[:len(recs) // 2]
    return ts, err


# --- coarsening per knot segment ---------------------------------------------------------------------
def _adjacent_pairs(cells, ce, limit):
    """Pairs of cells that share a whole side (so their union is a rectangle), both with a bound at most
    ``limit``, as a matching (each cell in one pair at most), lowest bound first: candidates
    ``("pair", a, b, axis)`` where ``axis`` 1 means the shared side is vertical (a knot segment of a column)."""
    low = [c for c in cells if ce[c] <= limit]
    left = {(c[1], c[2], c[3]): c for c in low}
    below = {(c[3], c[0], c[1]): c for c in low}
    pairs = []
    for c in low:
        if (c[0], c[2], c[3]) in left:
            pairs.append((left[(c[0], c[2], c[3])], c, 1))
        if (c[2], c[0], c[1]) in below:
            pairs.append((below[(c[2], c[0], c[1])], c, 0))
    pairs.sort(key=lambda pr: max(ce[pr[0]], ce[pr[1]]))
    used, out = set(), []
    for a, b, axis in pairs:
        if a not in used and b not in used:
            used |= {a, b}
            out.append(("pair", a, b, axis))
    return out


def _inner_pieces(cells, ce, limit, extra):
    """The pieces of the extra segments (overhangs, joins) that cross the inside of a cell with a bound at
    most ``limit``: candidates ``("inner", axis, line, lo, hi, cell)``."""
    out = []
    for c in cells:
        if ce[c] > limit:
            continue
        a0, a1, b0, b1 = c
        for x, y0, y1 in extra[1]:
            if a0 < x < a1 and y0 < b1 and b0 < y1:
                out.append(("inner", 1, x, max(y0, b0), min(y1, b1), c))
        for y, x0, x1 in extra[0]:
            if b0 < y < b1 and x0 < a1 and a0 < x1:
                out.append(("inner", 0, y, max(x0, a0), min(x1, a1), c))
    return out


def _region(cand):
    if cand[0] == "pair":
        a, b = cand[1], cand[2]
        return (a[0], b[1], a[2], b[3])
    return cand[5]


def _coarsened(cells, extra, cands):
    """Cells and extra segments after the candidates: a pair's union cell replaces the two (overhangs and
    joins on the removed knot segment go with it); an inner piece is cut out of its segment."""
    gone = {c for cd in cands if cd[0] == "pair" for c in cd[1:3]}
    cells = [c for c in cells if c not in gone]
    extra = [set(extra[0]), set(extra[1])]
    for cd in cands:
        if cd[0] == "pair":
            _, a, b, axis = cd
            cells.append(_region(cd))
            line, lo, hi = (b[0], a[2], a[3]) if axis == 1 else (b[2], a[0], a[1])
        else:
            _, axis, line, lo, hi, _ = cd
        extra[axis] = clip(extra[axis], line, lo, hi)
    return cells, tuple(extra)


def _merge_segments(lay, cells, extra, fitted, tol, ref, rn, targets, tries=30, trials=NO_TRIALS):
    """Remove knot segments (Sederberg et al. 2004) where the bound is low: join two adjacent cells that
    share a whole side, and cut the overhangs out of cells, when the cells lie below ``SEGMENT_MERGE * tol``,
    all such candidates at once; a trial whose proven bound fails keeps the candidates whose region still
    met ``tol`` in it (or the half that hurt least) and tries again. A trial is kept only when the refitted
    T-spline has fewer points and its bound holds everywhere. Returns ``(ts, err)``."""
    ts, err = fitted
    ext = ref.extraction
    cands = None
    for _ in range(tries):
        if cands is None:
            ce = dict(zip(cells, _cell_errors(cells, err.reshape(ext.shape), ext, lay.knots).tolist()))
            limit = tol * SEGMENT_MERGE
            cands = _adjacent_pairs(cells, ce, limit) + _inner_pieces(cells, ce, limit, extra)
        if not cands:
            break
        new_cells, new_extra = _coarsened(cells, extra, cands)
        _tick(trials)
        try:
            t2, e2 = checked_fit(lay.tspline(new_cells, new_extra), targets, ref, rn, tol)
        except TopologyError:
            t2, e2 = None, None
        if e2 is not None and e2.max() <= tol and t2.count < ts.count:
            cells[:] = new_cells
            extra[0].clear(), extra[0].update(new_extra[0])
            extra[1].clear(), extra[1].update(new_extra[1])
            ts, err, cands = t2, e2, None
            continue
        if e2 is None:
            cands = cands[:len(cands) // 2]
            continue
        ue = _cell_errors([_region(cd) for cd in cands], e2.reshape(ext.shape), ext, lay.knots)
        order = np.argsort(ue, kind="stable")  # the candidates that hurt least in this trial first
        keep = max(int(np.count_nonzero(ue <= tol)), len(cands) // 2)
        keep = keep if keep < len(cands) else len(cands) // 2
        cands = [cands[k] for k in order[:keep].tolist()]
    return ts, err


def _interior(lay, cells, extra):
    """The mesh's segments inside the domain (the boundary band left out: :meth:`_Layout.segments` adds it)."""
    (p, q), ns, nt = lay.degree, lay.ns, lay.nt
    hseg, vseg = lay.segments(cells, extra)
    inside = []
    for segs, (lo, hi), (x0, x1) in ((hseg, (q, nt - 1 - q), (p, ns - 1 - p)),
                                     (vseg, (p, ns - 1 - p), (q, nt - 1 - q))):
        inside.append({(ln, max(a, x0), min(b, x1)) for ln, a, b in segs if lo <= ln <= hi and max(a, x0) < min(b, x1)})
    return inside


def trim_segments(lay, cells, extra, fitted, tol, ref, rn, targets, trials=NO_TRIALS):
    """The last pass, :func:`.simplify_trim.trim`: shorten lines knot segment by knot segment, which the cell
    merges cannot do for the long lines of the early bisections. Returns ``(ts, err)``."""
    ext = ref.extraction
    (p, q), ns, nt = lay.degree, lay.ns, lay.nt
    outer = [(p, ns - 1 - p, q, nt - 1 - q)]

    def refit(segs):
        _tick(trials)
        try:
            return checked_fit(lay.tspline(outer, [set(segs[0]), set(segs[1])]), targets, ref, rn, tol)
        except TopologyError:
            return None

    def bounds(regions, err):
        return _cell_errors(regions, err.reshape(ext.shape), ext, lay.knots)

    frames = ((q, nt - 1 - q), (p, ns - 1 - p))
    return trim(_interior(lay, cells, extra), frames, outer[0], fitted, tol, refit, bounds, TRIM)


def simplify_report(surface, tol, norm="max", max_rounds=64, progress=None, stages=None):
    """:func:`simplify` with its certificate: a :class:`Simplified` ``(tspline, bound, reached, rounds,
    message)``. ``max_rounds`` bounds the refinement rounds (the work bound). ``progress``
    (:mod:`cagd_wb.core.progress`, default the current one) gets a step per trial fit, refinement rounds and
    coarsening tries alike (:class:`Trials`); a cancelled one stops the work with CancelledError. ``stages``: a
    dict that gets the control-point count after each stage (``refined``, ``merged``, ``segments``, ...)."""
    stages = {} if stages is None else stages
    if norm != "max":
        raise GeometryError(f"norm: only 'max' (the largest Euclidean distance) is supported, got {norm!r}")
    ref = as_reference(surface)
    max_rounds = as_count(max_rounds, "max_rounds", minimum=1)
    rn = net_pair(ref)
    floor = 2.0 * error_bound(ref, ref, rn)
    tol = as_tolerance(tol, "tol", floor=floor, why="the rounding of the certifying comparison nets")
    lay = _Layout(ref)
    p, q = ref.degree
    targets = reference_samples(ref)
    cells = [(p, lay.ns - 1 - p, q, lay.nt - 1 - q)]
    extra = (set(), set())
    log = []
    ext = ref.extraction
    trials = Trials(progress or current(), max_rounds + 8 + 6 + 30)  # the rounds and the coarsening tries
    for rounds in range(1, max_rounds + 1):
        trials.tick()
        mesh = lay.tspline(cells, extra)
        if mesh.count >= ref.count:
            break
        ts, err = checked_fit(mesh, targets, ref, rn, tol)
        bound = float(err.max())
        if bound <= tol:
            trials.total = trials.done + 8 + 6 + 30 + 46  # merges, segment merges, trim (30 batch + 16 single)
            stages["refined"] = ts.count
            ts, err = _merge(lay, cells, extra, log, (ts, err), tol, ref, rn, targets, trials=trials)
            stages["merged"] = ts.count
            ts, err = _merge_segments(lay, cells, extra, (ts, err), tol, ref, rn, targets, trials=trials)
            stages["segments"] = ts.count
            ts, err = trim_segments(lay, cells, extra, (ts, err), tol, ref, rn, targets, trials=trials)
            stages["trimmed"] = ts.count
            bound = float(err.max())
            return Simplified(ts, bound, True, rounds, f"{ts.count} of {ref.count} control points, proven "
                                                       f"max |S - T| <= {bound:.3g} (tol {tol:.3g})")
        ce = _cell_errors(cells, err.reshape(ext.shape), ext, lay.knots)
        bad = ce > max(tol, bound / WORST_FIRST)
        before = len(extra[0]) + len(extra[1])
        new = _refine(cells, bad, lay.h, extra, log)
        if new == cells and len(extra[0]) + len(extra[1]) == before:  # the worst cannot split: all above tol
            new = _refine(cells, ce > tol, lay.h, extra, log)
        if new == cells and len(extra[0]) + len(extra[1]) == before:  # nothing left to split
            break
        cells = new
    else:
        rounds = max_rounds
    bound = error_bound(ref, ref, rn)
    return Simplified(ref, bound, False, rounds,
                      f"simplify could not reach tol {tol:.3g} with fewer control points within {rounds} rounds; "
                      f"returned the input as a T-spline ({ref.count} control points)")


def simplify(surface, tol, norm="max", max_rounds=64, progress=None):
    """A T-spline ``T`` with proven ``max |S(s,t) - T(s,t)| <= tol`` over the whole domain and (usually) far
    fewer control points than the B-spline surface or T-spline ``surface`` (seed §15.7, Figs. 15.10-15.12).

    When ``tol`` cannot be reached with fewer control points within ``max_rounds`` refinement rounds, the
    input itself is returned as a T-spline, with a :class:`UserWarning` saying so. See
    :func:`simplify_report` for the bound and the counts."""
    r = simplify_report(surface, tol, norm, max_rounds, progress)
    if not r.reached:
        warnings.warn(r.message, UserWarning, stacklevel=2)
    return r.tspline

"""Least-squares B-spline approximation of the exact offset, certified (seed ch. 8, ch. 12).

Knots are equidistributed by ``|O^(p+1)|^(1/(p+1))`` on each run between cusps (the approximant is C0 at a
cusp, whose point it interpolates), with span boundaries at inflections and at the base's knots; the span
count grows by the error model ``err ~ n^-(p+1)`` until the sampled error is below ``0.6 tol``, then every run
is certified (:func:`cagd_wb.core.offset.certify.certify_runs`) and runs whose proven bound exceeds ``tol`` get
more spans. Public: :func:`approximate_offset`, :func:`join_clamped`, :data:`MAX_SPANS`,
:data:`MAX_FIT_DEGREE`.
"""
import math

import numpy as np

from cagd_wb.core.bspline import BSplineCurve, basis_funs
from cagd_wb.core.offset.base import lift_bspline
from cagd_wb.core.offset.certify import certify_runs
from cagd_wb.errors import CertificationError, ConvergenceError, ResourceError

#: Most B-spline spans of one cusp-free run of an approximation (the dense least-squares fit and the
#: certificate are bounded by it); beyond it a ResourceError names the tolerance.
MAX_SPANS = 20000
#: Highest degree of an offset approximation.
MAX_FIT_DEGREE = 15


def _base_breaks(oc, degree):
    """Base knots inside the domain with the multiplicity the approximant needs there.

    At a knot where the base is C^k the offset is C^(k-1); the approximant gets multiplicity
    ``degree - (k-1)`` (at least 1, the span boundary).
    """
    base = oc.base_2d
    a, b = oc.domain
    out = []
    if isinstance(base, BSplineCurve):
        vals, mult = np.unique(base.knots, return_counts=True)
        for v, m in zip(vals, mult):
            if a < v < b:
                cont = base.degree - m - 1
                out.append((float(v), int(min(degree, max(1, degree - cont)))))
    return out


def _density_grid(lo, hi, samples):
    """The parameters of :func:`_density` on [lo, hi]."""
    return np.linspace(lo, hi, samples + 1)


def _density(t, v, degree):
    """Knot density ``|O^(p+1)|^(1/(p+1))`` on ``t`` (:func:`_density_grid`) from finite differences of the
    exact offset's points ``v`` there."""
    lo, hi, samples = t[0], t[-1], t.size - 1
    dv = v
    for _ in range(degree + 1):
        dv = np.diff(dv, axis=0)
    h = (hi - lo) / samples
    mag = np.linalg.norm(dv, axis=1) / h ** (degree + 1)
    mag = np.convolve(mag, np.ones(5) / 5, mode="same")
    tm = 0.5 * (t[: mag.size] + t[-mag.size:])
    rho = (mag + 1e-6 * (mag.max() + 1e-300)) ** (1.0 / (degree + 1))
    return tm, rho


def _cumulative(tm, rho, lo, hi):
    """``(grid, cum)``: the trapezoid integral of the density from lo along ``[lo, tm, hi]`` (the knots of
    :meth:`_Run.knots` are equidistributed by it: equal integrals between consecutive knots)."""
    grid = np.concatenate([[lo], tm, [hi]])
    vals = np.concatenate([[rho[0]], rho, [rho[-1]]])
    return grid, np.concatenate([[0.0], np.cumsum(0.5 * (vals[1:] + vals[:-1]) * np.diff(grid))])


class _Run:
    """A stretch of the domain between cusps, with forced span boundaries inside; ``start``, ``end``: the exact
    offset at its ends (the approximant interpolates them)."""

    def __init__(self, lo, hi, forced, degree):
        self.lo, self.hi, self.degree = lo, hi, degree
        self.forced = [(t, m) for t, m in forced if lo < t < hi]
        self.cuts = [lo] + [t for t, _ in self.forced] + [hi]
        # At least 8 density samples between forced knots: with 400 samples over a base of 200 spans, a span
        # held fewer than two samples, got weight 0 and one span whatever n was (the fit stalled at 1e-3).
        self.grid = _density_grid(lo, hi, max(400, 8 * len(self.cuts)))

    def set_density(self, v, start, end):
        """The exact offset's points ``v`` on :attr:`grid` and at the ends: the density, the weight of every
        cut (the trapezoid integral of the density over the samples in it, or ``mean (b - a)`` with fewer
        than two) and its cumulative density (:func:`_cumulative`), all cuts at once in padded rows."""
        self.start, self.end = start, end
        tm, rho = _density(self.grid, v, self.degree)
        self.tm, self.rho = tm, rho
        mean = float(np.mean(rho)) if rho.size else 1.0
        cuts = np.asarray(self.cuts, dtype=float)
        a, b = cuts[:-1, None], cuts[1:, None]
        i0 = np.searchsorted(tm, cuts[:-1], side="left")
        cnt = np.searchsorted(tm, cuts[1:], side="right") - i0
        many = (cnt > 1)[:, None]
        width = np.where(many[:, 0], cnt + 2, 4)                # row lengths: [a, samples.., b] or [a, a, b, b]
        col = np.arange(int(width.max()))[None, :]
        idx = np.clip(i0[:, None] + col - 1, 0, max(tm.size - 1, 0))
        inner = (col >= 1) & (col <= cnt[:, None])
        if tm.size:
            G = np.where(col == 0, a, np.where(inner, tm[idx], b))
            last = rho[np.clip(i0 + cnt - 1, 0, None)][:, None]
            V = np.where(col == 0, rho[idx[:, 1:2]], np.where(inner, rho[idx], last))
        else:
            G, V = np.broadcast_to(b, (a.size, col.size)).copy(), np.ones((a.size, col.size))
        few_g = np.where(col <= 1, a, b)                       # _cumulative([a, b], [1, 1], a, b)
        G, V = np.where(many, G, few_g), np.where(many, V, 1.0)
        cum = np.concatenate([np.zeros((a.size, 1)), np.cumsum(0.5 * (V[:, 1:] + V[:, :-1]) * np.diff(G, axis=1),
                                                               axis=1)], axis=1)
        seg = np.where(inner[:, 1:] & inner[:, :-1], (V[:, 1:] + V[:, :-1]) * np.diff(G, axis=1), 0.0)
        w = np.where(many[:, 0], seg.sum(axis=1) / 2, mean * (cuts[1:] - cuts[:-1]))
        weights = [max(float(x), 1e-300) for x in w]
        keep = col < width[:, None]
        self.weights = weights
        self.total = sum(weights)
        self.wt = np.array(weights)
        self.first = np.concatenate([[0], np.cumsum(width)])
        self.cat_grid, self.cat_cum = G[keep], cum[keep]
        self.cut_total = cum[np.arange(a.size), width - 1]
        row = np.repeat(np.arange(a.size), width)
        self.key = row + self.cat_cum / self.cut_total[row]
        self.forced_t = np.repeat([t for t, _ in self.forced], [m for _, m in self.forced]).astype(float)

    def knots(self, n):
        """Interior knots (with multiplicity) for about n spans (see :func:`_stacked_knots`)."""
        k = _stacked_knots([self], [n])[0]
        return k[self.degree + 1:-self.degree - 1], int(np.maximum(1, np.rint(n * self.wt / self.total)).sum())

    def clamped_knots(self, n):
        return _stacked_knots([self], [n])[0]


def _stacked_knots(runs, ns):
    """Clamped knot vectors of run ``runs[i]`` for about ``ns[i]`` spans, all at once: ``counts - 1`` knots on
    every cut with equal integrals of the density between them (``np.interp`` of ``linspace(0, cum[-1],
    counts + 1)[1:-1]`` on the cut's cumulative density: the same formula, on every cut of every run in one
    pass), the forced knots, and ``p + 1`` copies of each end."""
    p = runs[0].degree
    ncut = np.array([r.wt.size for r in runs])
    wt = np.concatenate([r.wt for r in runs])
    nreq = np.repeat(np.asarray(ns, dtype=float), ncut)
    counts = np.maximum(1, np.rint(nreq * wt / np.repeat([r.total for r in runs], ncut))).astype(int)
    sizes = np.concatenate([np.diff(r.first) for r in runs])
    first = np.concatenate([[0], np.cumsum(sizes)])
    grid = np.concatenate([r.cat_grid for r in runs])
    cum = np.concatenate([r.cat_cum for r in runs])
    cut_total = np.concatenate([r.cut_total for r in runs])
    row_cut = np.repeat(np.arange(sizes.size), sizes)
    key = row_cut + cum / cut_total[row_cut]
    many = np.flatnonzero(counts > 1)
    c = counts[many]
    cut = np.repeat(many, c - 1)
    j = np.arange(cut.size) - np.repeat(np.cumsum(c - 1) - (c - 1), c - 1) + 1
    q = j * np.repeat(cut_total[many] / c, c - 1) + 0.0
    k = np.searchsorted(key, cut + q / cut_total[cut], side="right") - 1
    k = np.minimum(np.maximum(k, first[cut]), first[cut + 1] - 2)
    x0, x1, y0, y1 = cum[k], cum[k + 1], grid[k], grid[k + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        val = np.where(x1 > x0, (y1 - y0) / (x1 - x0) * (q - x0) + y0, y0)
    req_of_cut = np.repeat(np.arange(len(runs)), ncut)
    lo = np.repeat([r.lo for r in runs], p + 1)
    hi = np.repeat([r.hi for r in runs], p + 1)
    forced = [r.forced_t for r in runs]
    vals = np.concatenate([val, lo, hi] + forced)
    req = np.concatenate([req_of_cut[cut], np.repeat(np.arange(len(runs)), p + 1),
                          np.repeat(np.arange(len(runs)), p + 1)]
                         + [np.full(f.size, i) for i, f in enumerate(forced)])
    order = np.lexsort((vals, req))
    per = np.bincount(req, minlength=len(runs))
    return np.split(vals[order], np.cumsum(per)[:-1])


def _make_runs(oc, bounds, forced, degree):
    """The runs between consecutive ``bounds``, their densities from one evaluation of the exact offset."""
    a, b = oc.domain
    runs = [_Run(lo, hi, forced, degree) for lo, hi in zip(bounds[:-1], bounds[1:])
            if hi - lo > 1e-14 * max(1.0, b - a)]
    sizes = [r.grid.size for r in runs]
    ends = np.array([[r.lo, r.hi] for r in runs]).ravel()
    v = oc.derivatives(np.concatenate([r.grid for r in runs] + [ends]), 0)[0][:, :2]
    at = np.cumsum([0] + sizes)
    for k, r in enumerate(runs):
        r.set_density(v[at[k]:at[k + 1]], v[at[-1] + 2 * k], v[at[-1] + 2 * k + 1])
    return runs


def _fit_stack(oc, runs, knots):
    """Least-squares fits of the runs at once (run r with the clamped knot vector ``knots[r]``, its ends
    interpolating the exact offset). Returns ``([poles_r], errors (R,))``, the sampled error of each fit.

    The runs' knot vectors are stacked into one nondecreasing array and their poles into one column space;
    the ends of each run are fixed, so the normal equations of different runs share no entry and the banded
    solve is that of each run alone, in one pass (one evaluation of the exact offset for all samples).
    """
    p = runs[0].degree
    R = len(runs)
    counts = np.array([k.size - p - 1 for k in knots])
    koff = np.concatenate([[0], np.cumsum([k.size for k in knots])])
    poff = np.concatenate([[0], np.cumsum(counts)])
    foff = np.concatenate([[0], np.cumsum(counts - 2)])
    K = np.concatenate(knots)
    # Samples: Gauss-Legendre-like interior points in every span; checks at 4p+5 points a span and its end.
    g = np.linspace(0, 1, 2 * p + 4)[1:-1]
    gc = np.linspace(0, 1, 4 * p + 6)[1:]
    lo, width, run_s = _stacked_spans(K, koff)
    ts = (lo[:, None] + width[:, None] * g[None, :]).ravel()
    cs = (lo[:, None] + width[:, None] * gc[None, :]).ravel()
    run_t = np.repeat(run_s, g.size)
    run_c = np.repeat(run_s, gc.size)
    vals = oc.derivatives(np.concatenate([ts, cs]), 0)[0][:, :2]
    target, exact = vals[:ts.size], vals[ts.size:]
    start = np.array([r.start for r in runs])
    end = np.array([r.end for r in runs])

    def spans(t, run):
        # The span of run ``run`` holding t, as find_span on the run's own knot vector (stacked index).
        first, last = koff[run] + p, koff[run] + counts[run] - 1
        return np.clip(np.searchsorted(K, t, side="right") - 1, first, last)

    span = spans(ts, run_t)
    local = span[:, None] - koff[run_t][:, None] - p + np.arange(p + 1)[None, :]     # local pole columns
    basis = basis_funs(K, p, span, ts)
    # The end poles interpolate the offset: their columns move to the right-hand side.
    rhs = target - np.where(local[:, :1] == 0, basis[:, :1], 0.0) * start[run_t] \
        - np.where(local[:, -1:] == counts[run_t][:, None] - 1, basis[:, -1:], 0.0) * end[run_t]
    fixed = (local == 0) | (local == counts[run_t][:, None] - 1)
    cols = np.where(fixed, -1, local - 1 + foff[run_t][:, None])
    sol = _banded_lstsq(cols, basis, rhs, int(foff[-1]), foff) if foff[-1] > 0 else np.zeros((0, 2))
    poles = [np.vstack([start[r], sol[foff[r]:foff[r + 1]], end[r]]) for r in range(R)]
    P = np.vstack(poles)
    cspan = spans(cs, run_c)
    cb = basis_funs(K, p, cspan, cs)
    glob = cspan[:, None] - koff[run_c][:, None] - p + np.arange(p + 1)[None, :] + poff[run_c][:, None]
    err = np.linalg.norm(np.einsum("ma,mad->md", cb, P[glob]) - exact, axis=1)
    worst = np.zeros(R)
    np.maximum.at(worst, run_c, err)
    return poles, worst


def _stacked_spans(K, koff):
    """The nonempty spans of stacked knot vectors (vector r is ``K[koff[r]:koff[r + 1]]``): their left ends,
    widths and vectors, as ``np.unique`` of each vector and its differences."""
    run = np.repeat(np.arange(koff.size - 1), np.diff(koff))
    keep = np.ones(K.size, dtype=bool)
    keep[1:] = (K[1:] != K[:-1]) | (run[1:] != run[:-1])
    br, rb = K[keep], run[keep]
    inner = rb[1:] == rb[:-1]
    return br[:-1][inner], (br[1:] - br[:-1])[inner], rb[:-1][inner]


def _banded_lstsq(cols, vals, rhs, n, blocks=None):
    """Least squares ``min |B x - rhs|`` for a B-spline collocation matrix given by its nonzeros (row m has
    ``vals[m, a]`` in column ``cols[m, a]``, consecutive columns; columns outside ``[0, n)`` are fixed and
    ignored). The normal equations are banded (half-bandwidth p): assembled in band storage, solved by a
    banded Cholesky factorization, then one step of iterative refinement on the true residual (which
    recovers the accuracy that forming ``B^T B`` loses: the B-spline basis is well conditioned, so one
    step suffices). Memory and work are linear in the number of spans, where a dense ``lstsq`` was
    quadratic in memory and cubic in time. ``blocks``: boundaries of independent diagonal blocks (runs)."""
    p = cols.shape[1] - 1
    ok = (cols >= 0) & (cols < n)
    v = np.where(ok, vals, 0.0)
    c = np.clip(cols, 0, n - 1)
    band = np.zeros((n, p + 1))            # band[i, j] = (B^T B)[i, i - j]
    for a in range(p + 1):
        for b in range(a + 1):
            band[:, a - b] += np.bincount(c[:, a], weights=v[:, a] * v[:, b], minlength=n)
    blocks = np.array([0, n]) if blocks is None else np.asarray(blocks)
    if blocks.size - 1 >= _LOCKSTEP_BLOCKS:
        factor = _BlockBand(band, blocks)
        solve = factor.solve
    else:
        L = _band_cholesky(band)
        solve = lambda b: _band_solve(L, b)  # noqa: E731

    def bt(r):
        out = np.zeros((n, r.shape[1]))
        for a in range(p + 1):
            for d in range(r.shape[1]):
                out[:, d] += np.bincount(c[:, a], weights=v[:, a] * r[:, d], minlength=n)
        return out

    x = solve(bt(rhs))
    resid = rhs - np.einsum("ma,mad->md", v, x[c])
    return x + solve(bt(resid))


#: From this many independent blocks (runs between cusps) on, the band Cholesky runs on all blocks in
#: lockstep (numpy over the blocks) instead of row by row on Python floats.
_LOCKSTEP_BLOCKS = 16


class _BlockBand:
    """Cholesky factors of a block-diagonal band matrix (band storage, blocks ``[blocks[r], blocks[r+1])``),
    every block factored and solved in lockstep: the operations of :func:`_band_cholesky` and
    :func:`_band_solve` in the same order, on arrays over the blocks (padded with identity rows)."""

    def __init__(self, band, blocks):
        sizes = np.diff(blocks)
        R, N, w = sizes.size, int(sizes.max()), band.shape[1]
        p = w - 1
        self.idx = blocks[:-1, None] + np.arange(N)[None, :]
        self.mask = np.arange(N)[None, :] < sizes[:, None]
        A = np.zeros((R, N, w))
        A[..., 0] = 1.0
        A[self.mask] = band[self.idx[self.mask]]
        L = np.zeros_like(A)
        for i in range(N):
            for j in range(max(0, i - p), i + 1):
                acc = A[:, i, i - j].copy()
                for k in range(max(0, i - p), j):
                    acc -= L[:, i, i - k] * L[:, j, j - k]
                if i == j:
                    if not np.all(acc > 0):
                        raise ConvergenceError(f"the least-squares fit is singular at pole {i + 1} (a span "
                                               "without samples)")
                    L[:, i, 0] = np.sqrt(acc)
                else:
                    L[:, i, i - j] = acc / L[:, j, 0]
        self.L = L

    def solve(self, b):
        """``x`` with ``L L^T x = b`` for b (n, d) in the global row order."""
        L = self.L
        R, N, w = L.shape
        p = w - 1
        y = np.zeros((R, N, b.shape[1]))
        y[self.mask] = b[self.idx[self.mask]]
        for i in range(N):
            acc = y[:, i].copy()
            for k in range(max(0, i - p), i):
                acc -= L[:, i, i - k, None] * y[:, k]
            y[:, i] = acc / L[:, i, 0, None]
        for i in range(N - 1, -1, -1):
            acc = y[:, i].copy()
            for k in range(i + 1, min(N, i + p + 1)):
                acc -= L[:, k, k - i, None] * y[:, k]
            y[:, i] = acc / L[:, i, 0, None]
        return y[self.mask]


def _band_cholesky(band):
    """Cholesky factor ``L`` of a symmetric positive definite band matrix, in the same band storage."""
    n, w = band.shape
    p = w - 1
    A = band.tolist()
    L = [[0.0] * w for _ in range(n)]
    for i in range(n):
        Li = L[i]
        for j in range(max(0, i - p), i + 1):
            acc = A[i][i - j]
            Lj = L[j]
            for k in range(max(0, i - p), j):
                acc -= Li[i - k] * Lj[j - k]
            if i == j:
                if not acc > 0:
                    raise ConvergenceError(f"the least-squares fit is singular at pole {i + 1} (a span without "
                                           "samples)")
                Li[0] = math.sqrt(acc)
            else:
                Li[i - j] = acc / Lj[0]
    return np.array(L)


def _band_solve(L, b):
    """Solve ``L L^T x = b`` (L from :func:`_band_cholesky`; b of shape (n, d)), column by column on Python
    floats (a loop over rows with tiny numpy rows cost 70 ms for 1500 rows, this costs a few)."""
    n, w = L.shape
    p = w - 1
    rows = L.tolist()
    out = np.empty((n, b.shape[1]))
    for col in range(b.shape[1]):
        y = b[:, col].tolist()
        for i in range(n):
            acc = y[i]
            Li = rows[i]
            for k in range(max(0, i - p), i):
                acc -= Li[i - k] * y[k]
            y[i] = acc / Li[0]
        for i in range(n - 1, -1, -1):
            acc = y[i]
            for k in range(i + 1, min(n, i + p + 1)):
                acc -= rows[k][k - i] * y[k]
            y[i] = acc / rows[i][0]
        out[:, col] = y
    return out


def _span_search(run, tol, target=0.6):
    """The span count of one run, as a generator: it yields the span counts it needs fitted, is sent their
    sampled errors, and returns the fewest spans n whose sampled error is below ``target * tol``.
    :func:`_fit_runs` drives the generators of all runs together (one stacked fit a round)."""
    p = run.degree
    n = max(1, len(run.cuts) - 1)
    # Grow geometrically by the error model err ~ n^-(p+1).
    failed = 0
    for _ in range(60):
        err = yield n
        if err <= target * tol:
            break
        failed = n
        grow = (err / (0.5 * tol)) ** (1.0 / (p + 1))
        if not n * grow <= MAX_SPANS:   # the error model err ~ n^-(p+1) predicts too many spans (or NaN)
            raise ResourceError(f"tol: {tol:g} would need about {n * grow:.3g} spans on one run of the offset "
                                f"(more than MAX_SPANS = {MAX_SPANS}); raise tol")
        n = max(n + 1, int(math.ceil(n * min(grow, 4.0))))
        if n > MAX_SPANS:
            raise ResourceError(f"tol: {tol:g} would need about {n} spans on one run of the offset (more than "
                                f"MAX_SPANS = {MAX_SPANS}); raise tol")
    # Shrink while the sampled error stays below tol: bisection between the last count that failed and n
    # (about log2(n) fits; stepping down one span at a time took 85 fits on a 200-pole base).
    lo_n = max(failed, 0)
    while n - lo_n > 1:
        mid = (lo_n + n) // 2
        if (yield mid) <= target * tol:
            n = mid
        else:
            lo_n = mid
    return n


class _Fits:
    """The fits of every run, cached by span count: ``get(requests)`` fits the missing ones in one stack."""

    def __init__(self, oc, runs):
        self.oc, self.runs = oc, runs
        self.cache = [{} for _ in runs]     # n -> (knots, poles, sampled error)

    def get(self, requests):
        """``requests``: ``[(run, n)]``; fits the pairs not in the cache (one :func:`_fit_stack`)."""
        todo = sorted({(r, n) for r, n in requests if n not in self.cache[r]})
        if todo:
            knots = _stacked_knots([self.runs[r] for r, _ in todo], [n for _, n in todo])
            poles, errs = _fit_stack(self.oc, [self.runs[r] for r, _ in todo], knots)
            for (r, n), k, pl, er in zip(todo, knots, poles, errs):
                self.cache[r][n] = (k, pl, float(er))
        return [self.cache[r][n] for r, n in requests]


def _search_all(fits, tol):
    """Run :func:`_span_search` for every run in lockstep: each round fits every run's next request in one
    stack. Returns the chosen span count of each run."""
    runs = fits.runs
    gens = [_span_search(run, tol) for run in runs]
    pending = {r: next(g) for r, g in enumerate(gens)}
    chosen = [None] * len(runs)
    while pending:
        results = fits.get(list(pending.items()))
        nxt = {}
        for (r, _), (_, _, err) in zip(list(pending.items()), results):
            try:
                nxt[r] = gens[r].send(err)
            except StopIteration as stop:
                chosen[r] = stop.value
        pending = nxt
    return chosen


def _fit_runs(oc, runs, tol):
    """Fit every run (:func:`_span_search`: the fewest spans whose sampled error is below 0.6 tol), then
    certify all of them in one pass of :func:`certify_runs` a round and add spans to the runs whose proven
    bound exceeds tol (the same per-run decisions as certifying each run alone, in a few batched rounds
    instead of one certificate a run: a 200-pole base offset with 128 cusps has 129 runs). Returns
    ``(knots, poles)`` of each run and the largest bound."""
    fits = _Fits(oc, runs)
    ns = _search_all(fits, tol)
    todo = list(range(len(runs)))
    parts = [None] * len(runs)
    bounds = np.zeros(len(runs))
    for _ in range(40):
        for r, part in zip(todo, fits.get([(r, ns[r]) for r in todo])):
            parts[r] = part[:2]
        joined = join_clamped([parts[r] for r in todo], runs[0].degree)
        got = certify_runs(oc, joined, tol, [runs[r].lo for r in todo] + [runs[todo[-1]].hi])
        failed = []
        for r, bnd in zip(todo, got):
            bounds[r] = bnd
            if not bnd <= tol:
                failed.append(r)
                ns[r] = ns[r] + max(1, ns[r] // 8)
                if ns[r] > MAX_SPANS:
                    raise CertificationError(f"could not certify an approximation within {tol:g}")
        if not failed:
            return parts, float(bounds.max())
        todo = failed
    raise CertificationError(f"could not certify an approximation within {tol:g}")


def approximate_offset(oc, tol, degree):
    a, b = oc.domain
    cusps = [t for t in oc.cusps() if a < t < b]
    # Span boundaries at inflections help the fit but are not needed for the certificate: one within
    # 1e-9 of a run's end (a subnormal span length, e.g. an inflection at t = 1e-309) is dropped.
    ends = np.array([a] + cusps + [b])
    gap = 1e-9 * max(b - a, np.finfo(float).tiny)
    infl = [(float(t), 1) for t in oc.inflections() if np.abs(ends - t).min() > gap]
    forced = sorted(_base_breaks(oc, degree) + infl)
    # An inflection at a base knot: keep the knot's multiplicity.
    merged = []
    for t, m in forced:
        if merged and abs(t - merged[-1][0]) <= 1e-12 * max(1.0, b - a):
            merged[-1] = (merged[-1][0], max(m, merged[-1][1]))
        else:
            merged.append((t, m))
    bounds = [a] + cusps + [b]
    runs = _make_runs(oc, bounds, merged, degree)
    parts, total_bound = _fit_runs(oc, runs, tol)
    return lift_bspline(join_clamped(parts, degree), oc.plane_z), float(total_bound)


def join_clamped(parts, degree):
    """Join clamped B-splines ``[(knots, poles)]`` end to start into one BSplineCurve: C0, knot multiplicity
    p at the joints (the cusps)."""
    p = degree
    knots = np.concatenate([parts[0][0][:-1]] + [k[p + 1:-1] for k, _ in parts[1:]] + [parts[-1][0][-1:]])
    poles = np.vstack([parts[0][1]] + [pl[1:] for _, pl in parts[1:]])
    return BSplineCurve(p, knots, poles)

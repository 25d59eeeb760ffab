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

from cagd_wb.core.bspline import BSplineCurve, basis_funs, find_span
from cagd_wb.core.offset.base import lift_bspline, trapezoid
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


def _density(oc, lo, hi, degree, samples=400):
    """Knot density ``|O^(p+1)|^(1/(p+1))`` on [lo, hi] from finite differences of the exact offset."""
    t = np.linspace(lo, hi, samples + 1)
    v = oc.derivatives(t, 0)[0][:, :2]
    dv = v
    for _ in range(degree + 1):
        dv = np.diff(dv, axis=0)
    h = (hi - lo) / samples
    mag = np.linalg.norm(dv, axis=1) / h ** (degree + 1)
    mag = np.convolve(mag, np.ones(5) / 5, mode="same")
    tm = 0.5 * (t[: mag.size] + t[-mag.size:])
    rho = (mag + 1e-6 * (mag.max() + 1e-300)) ** (1.0 / (degree + 1))
    return tm, rho


def _equidistribute(tm, rho, lo, hi, count):
    """``count - 1`` interior knots in (lo, hi) with equal integrals of the density between them."""
    if count <= 1:
        return np.array([])
    grid = np.concatenate([[lo], tm, [hi]])
    vals = np.concatenate([[rho[0]], rho, [rho[-1]]])
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (vals[1:] + vals[:-1]) * np.diff(grid))])
    targets = np.linspace(0.0, cum[-1], count + 1)[1:-1]
    return np.interp(targets, cum, grid)


class _Run:
    """A stretch of the domain between cusps, with forced span boundaries inside."""

    def __init__(self, oc, lo, hi, forced, degree):
        self.oc, self.lo, self.hi, self.degree = oc, lo, hi, degree
        self.forced = [(t, m) for t, m in forced if lo < t < hi]
        self.cuts = [lo] + [t for t, _ in self.forced] + [hi]
        # At least 8 density samples between forced knots: with 400 samples over a base of 200 spans, a span
        # held fewer than two samples, got weight 0 and one span whatever n was (the fit stalled at 1e-3).
        self.tm, self.rho = _density(oc, lo, hi, degree, samples=max(400, 8 * len(self.cuts)))
        mean = float(np.mean(self.rho)) if self.rho.size else 1.0
        self.weights = []
        for a, b in zip(self.cuts[:-1], self.cuts[1:]):
            sel = (self.tm >= a) & (self.tm <= b)
            w = trapezoid(self.rho[sel], self.tm[sel]) if sel.sum() > 1 else mean * (b - a)
            self.weights.append(max(w, 1e-300))

    def knots(self, n):
        """Interior knots (with multiplicity) for about n spans."""
        total = sum(self.weights)
        counts = [max(1, int(round(n * w / total))) for w in self.weights]
        interior = []
        for i, (a, b) in enumerate(zip(self.cuts[:-1], self.cuts[1:])):
            sel = (self.tm >= a) & (self.tm <= b)
            tm, rho = (self.tm[sel], self.rho[sel]) if sel.sum() > 1 else (np.array([a, b]), np.ones(2))
            interior.extend(_equidistribute(tm, rho, a, b, counts[i]))
            if i < len(self.forced):
                interior.extend([self.forced[i][0]] * self.forced[i][1])
        return np.sort(np.array(interior)), sum(counts)

    def fit(self, n):
        """Least-squares B-spline of ~n spans; ends interpolate the exact offset. Returns (spline, sampled error)."""
        p = self.degree
        interior, spans = self.knots(n)
        knots = np.concatenate([[self.lo] * (p + 1), interior, [self.hi] * (p + 1)])
        count = knots.size - p - 1
        breaks = np.unique(knots)
        # Samples: Gauss-Legendre-like interior points in every span, plus the ends.
        g = np.linspace(0, 1, 2 * p + 4)[1:-1]
        ts = (breaks[:-1, None] + np.diff(breaks)[:, None] * g[None, :]).ravel()
        target = self.oc.derivatives(ts, 0)[0][:, :2]
        ends = self.oc.derivatives(np.array([self.lo, self.hi]), 0)[0][:, :2]
        span = find_span(knots, p, ts)
        cols = span[:, None] - p + np.arange(p + 1)[None, :]
        vals = basis_funs(knots, p, span, ts)
        # The end poles interpolate the offset: their columns move to the right-hand side.
        rhs = target - np.where(cols[:, :1] == 0, vals[:, :1], 0.0) * ends[0] \
            - np.where(cols[:, -1:] == count - 1, vals[:, -1:], 0.0) * ends[1]
        if count > 2:
            sol = _banded_lstsq(cols - 1, vals, rhs, count - 2)
            poles = np.vstack([ends[0], sol, ends[1]])
        else:
            poles = ends
        spline = BSplineCurve(p, knots, poles)
        check = (breaks[:-1, None] + np.diff(breaks)[:, None] * np.linspace(0, 1, 4 * p + 6)[None, 1:]).ravel()
        cspan = find_span(knots, p, check)
        cb = basis_funs(knots, p, cspan, check)
        vals = np.einsum("ma,mad->md", cb, poles[cspan[:, None] - p + np.arange(p + 1)[None, :]])
        err = np.linalg.norm(vals - self.oc.derivatives(check, 0)[0][:, :2], axis=1).max()
        return spline, float(err), spans


def _banded_lstsq(cols, vals, rhs, n):
    """Least squares ``min |B x - rhs|`` for a B-spline collocation matrix given by its nonzeros (row m has
    ``vals[m, a]`` in column ``cols[m, a]``, consecutive columns; columns outside ``[0, n)`` are fixed and
    ignored). The normal equations are banded (half-bandwidth p): assembled in band storage, solved by a
    banded Cholesky factorization, then one step of iterative refinement on the true residual (which
    recovers the accuracy that forming ``B^T B`` loses: the B-spline basis is well conditioned, so one
    step suffices). Memory and work are linear in the number of spans, where a dense ``lstsq`` was
    quadratic in memory and cubic in time."""
    p = cols.shape[1] - 1
    ok = (cols >= 0) & (cols < n)
    v = np.where(ok, vals, 0.0)
    c = np.clip(cols, 0, n - 1)
    band = np.zeros((n, p + 1))            # band[i, j] = (B^T B)[i, i - j]
    for a in range(p + 1):
        for b in range(a + 1):
            np.add.at(band[:, a - b], c[:, a], v[:, a] * v[:, b])
    L = _band_cholesky(band)

    def bt(r):
        out = np.zeros((n, r.shape[1]))
        for a in range(p + 1):
            np.add.at(out, c[:, a], v[:, a, None] * r)
        return out

    x = _band_solve(L, bt(rhs))
    resid = rhs - np.einsum("ma,mad->md", v, x[c])
    return x + _band_solve(L, bt(resid))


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


def _fit_run(run, tol, target=0.6):
    """``(attempt, n)``: the fewest spans n whose sampled error is below ``target * tol`` and the cached fit
    ``attempt(k) -> (spline, sampled error, spans)``; :func:`_fit_runs` certifies and adds spans."""
    p = run.degree
    n = max(1, len(run.cuts) - 1)
    cache = {}

    def attempt(k):
        if k not in cache:
            cache[k] = run.fit(k)
        return cache[k]

    # Grow geometrically by the error model err ~ n^-(p+1).
    failed = 0
    for _ in range(60):
        spline, err, spans = attempt(n)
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
        if attempt(mid)[1] <= target * tol:
            n = mid
        else:
            lo_n = mid
    return attempt, n


def _fit_runs(runs, tol):
    """Fit every run (:func:`_fit_run`: the fewest spans whose sampled error is below 0.6 tol), then certify
    all of them in one pass of :func:`certify_runs` a round and add spans to the runs whose proven bound
    exceeds tol (the same per-run decisions as certifying each run alone, in a few batched rounds instead
    of one certificate a run: a 200-pole base offset with 128 cusps has 129 runs). Returns
    ``(splines, bound)``."""
    states = [list(_fit_run(run, tol)) for run in runs]
    todo = list(range(len(runs)))
    splines = [None] * len(runs)
    bounds = np.zeros(len(runs))
    for _ in range(40):
        for r in todo:
            splines[r] = states[r][0](states[r][1])[0]
        part = join_clamped([splines[r] for r in todo])
        got = certify_runs(runs[0].oc, part, tol, [runs[r].lo for r in todo] + [runs[todo[-1]].hi])
        failed = []
        for r, bnd in zip(todo, got):
            bounds[r] = bnd
            if not bnd <= tol:
                failed.append(r)
                n = states[r][1]
                states[r][1] = n + max(1, n // 8)
                if states[r][1] > MAX_SPANS:
                    raise CertificationError(f"could not certify an approximation within {tol:g}")
        if not failed:
            return splines, float(bounds.max())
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
    runs = [_Run(oc, lo, hi, merged, degree) for lo, hi in zip(bounds[:-1], bounds[1:])
            if hi - lo > 1e-14 * max(1.0, b - a)]
    parts, total_bound = _fit_runs(runs, tol)
    spline = join_clamped(parts)
    return lift_bspline(spline, oc.plane_z), float(total_bound)


def join_clamped(parts):
    """Join clamped B-splines end to start: C0, knot multiplicity p at the joints (the cusps)."""
    spline = parts[0]
    p = spline.degree
    for s in parts[1:]:
        knots = np.concatenate([spline.knots[:-1], s.knots[p + 1:]])
        spline = BSplineCurve(p, knots, np.vstack([spline.points, s.points[1:]]))
    return spline




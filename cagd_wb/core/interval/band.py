"""Certified interval splines around curves (seed §12.4, with ch. 13's rounding): :func:`approximate`.

``approximate(curve, tol)`` returns an :class:`IntervalSpline`: pieces ``(t0, t1, ib)`` where ``ib`` is an
:class:`~cagd_wb.core.interval.bezier.IntervalBezier` of degree N (4 by default) on [0, 1] whose box
``[P](u)`` contains the curve point ``P(t0 + u (t1 - t0))`` for every u in [0, 1], in floating point,
and whose box diagonal is at most ``tol`` everywhere.

Method
------
Each piece is the symmetric Hermite interval polynomial (12.49)-(12.52) of
:func:`~cagd_wb.core.interval.approximants.hermite_boxes`, for N = 4 exactly the seed's (12.77): the Hermite
interpolant of degree N-1 to the values and the first m = N/2 - 1 derivatives at both ends, degree-elevated
once, plus the remainder ``[P^(N)] h^N (-1)^(m+1) / (C(N, m+1) N!)`` on the middle box only (12.64).
Neighbouring pieces share their end data, so their center curves join C^m (C¹ for N = 4) except where the
curve itself is less smooth.

All data are enclosures computed in outward-rounded interval arithmetic:

- values and derivatives at the nodes: interval evaluation of the (interval) hodographs;
- ``[P^(N)]`` over a piece: the hull of enclosures over cells. For polynomial pieces the cell enclosure is
  the convex hull of the N-th forward differences of the cell's control points (12.69), the cell cut
  by interval de Casteljau; for rational pieces the quotient rule ``P^(k) = (A^(k) - sum C(k,j) w^(j)
  P^(k-j)) / w`` is evaluated on the hulls of the homogeneous hodographs of the cell; for arcs the
  interval cosine and sine. Never by sampling.
- Bézier pieces of B-splines come from blossoms (§6.1) evaluated in interval arithmetic.

The Hermite remainder needs P in C^(N-1) with a bounded N-th derivative (the divided-difference form of
the error holds for piecewise smooth P^(N)); pieces therefore never cross knots where a B-spline is less
than C^(N-1), and cross all others.

Fewest pieces: the parameter range is cut into cells with certified ``[P^(N)]``; the greedy pass takes
from each node the longest run of cells that meets tol (optimal for a monotone test on that grid), and
cells are refined wherever a piece spans fewer than :data:`MIN_CELLS` of them, so the grid costs little.

Every box is also widened by ``2^-42`` times the piece's coordinate size (about 1000 ulps), and at
least by the rounding error of a power-basis evaluator on the curve's spans (see
:func:`~cagd_wb.core.interval.providers.evaluator_slack`: OpenCASCADE's cached Taylor form loses
``~0.4 eps sum |a_j|``, 3e-10 for a
random degree-15 Bézier), so that a caller who computes the local parameter ``(t - t0)/(t1 - t0)`` in
floating point, or evaluates the curve with OpenCASCADE, still finds the point inside. The band encloses
the exact curve without this widening; it is there for foreign samples. Tolerances below ``2^-36`` times
the curve's size, or below 64 times that evaluator error, are refused.

Curve protocol (duck-typed; offset curves and any other curve)
--------------------------------------------------------------
An object with

- ``domain``: ``(t0, t1)``;
- ``derivative_bounds(a, b, k) -> (lo, hi)``, arrays of shape ``(dim,)``: a rigorous enclosure of the k-th
  derivative ``P^(k)(t)`` for all t in [a, b] (k = 0 is the point; ``a == b`` asks for a point
  enclosure). Raise :class:`~cagd_wb.errors.CertificationError` or return non-finite bounds where no
  bound exists (an offset where |P'| may vanish, so its normal is undefined; at an offset cusp O stays
  smooth, only O' vanishes, and the bounds are finite): the band refuses, or with ``allow_gaps=True``
  reports the range;
- optionally ``dim``, ``breakpoints`` (parameters where P is less smooth than C^(N-1)),
  ``evaluate(t)`` (nominal points, for display), and ``derivative_bounds_many(a, b, k)`` taking arrays
  ``(M,)`` and returning ``(M, dim)`` bounds (faster).

:class:`~cagd_wb.core.interval.providers.CallableCurve` adapts a plain function and a derivative-bound function to
this protocol.

Steps
-----
:func:`approximate` validates, asks :func:`~cagd_wb.core.interval.providers.provider_for` for the enclosures and
then runs three named steps: :func:`_certify_runs` (per run between breakpoints: the first grid, refinement until
every greedy piece spans :data:`MIN_CELLS` cells, gaps), :func:`_build_band` (Hermite boxes of every piece, halved
until each meets tol) and :func:`_to_curve_units`.
"""
import math

import numpy as np

from cagd_wb.core.interval.approximants import hermite_boxes
from cagd_wb.core.interval.arith import Interval, iv
from cagd_wb.core.interval.bernstein import eval_rounding, max_basis, round_up
from cagd_wb.core.interval.providers import provider_for
from cagd_wb.core.interval.spline import IntervalSpline
from cagd_wb.core.validate import as_count, as_degree, as_real, as_tolerance
from cagd_wb.errors import CertificationError, DegreeError, DomainError, GeometryError, ResourceError, ToleranceError

#: Relative widening of every box (see the module docstring).
PAD = 2.0 ** -42
#: Smallest tol accepted, relative to the curve's coordinate size.
MIN_REL_TOL = 2.0 ** -36
#: Smallest tol accepted, relative to the rounding of a foreign (power-basis) evaluator on the curve.
SLACK_FLOOR = 64.0
#: Cells of a run's first grid, and the fewest cells a piece spans before its cells stop being refined.
MIN_CELLS = 16
#: Default most pieces of a band (the work bound of :func:`approximate`).
MAX_PIECES = 20000
#: Highest interval degree N accepted (the Hermite remainder's N! and C(N, N/2) stay exact doubles).
MAX_BAND_DEGREE = 20
#: The greedy pass aims at this fraction of tol: the Hermite build's own rounding and padding rarely push a
#: piece it accepts over tol (a piece that is over is halved by :func:`_build_band`).
GREEDY_TARGET = 0.97
#: Most rounds of cell refinement in a run (each splits the marked cells in :data:`REFINE_SPLIT`).
REFINE_ROUNDS = 40
#: A refined cell becomes this many cells.
REFINE_SPLIT = 4
#: Cells are not refined below this size relative to the run's magnitude (``max(|b - a|, |a|, |b|)``).
MIN_REL_CELL = 2.0 ** -40
#: The greedy pass of the refinement gives up beyond ``GREEDY_PIECE_FACTOR * max_pieces`` pieces.
GREEDY_PIECE_FACTOR = 4
#: First window of cells the greedy pass tests at once from a node, and its growth factor when all pass.
GREEDY_WINDOW, GREEDY_GROWTH = 16, 4
#: Most rounds of halving pieces whose built boxes exceed tol.
SPLIT_ROUNDS = 60
#: Relative margin on the greedy pass's estimate of the padding (the pad is rounded up when it is applied).
EXTRA_MARGIN = 1e-6
#: Relative rounding allowance of the box width ``W`` (a sum of a few rounded terms) and of its diagonal.
WIDTH_ROUNDING, DIAG_ROUNDING = 2.0 ** -46, 2.0 ** -48


def _norm_rows(w):
    """Euclidean norms of the rows of ``w`` without overflow of the squares (scaled by the row maximum)."""
    m = np.abs(w).max(axis=1)
    r = m * np.sqrt(np.sum((w / np.where(m > 0, m, 1.0)[:, None]) ** 2, axis=1))
    return np.where(np.isfinite(m), r, np.inf)


def _kappa(N):
    """``max B_(N/2)^N / (C(N, N/2) N!)``: the largest width of the Hermite remainder box per unit of
    ``(bound width) h^N`` (12.52), (12.64)."""
    return 1.0 / (math.comb(N, N // 2) * math.factorial(N)) * max_basis(N)[N // 2]


def _greedy(t, rlo, rhi, target, N, extra=0.0, limit=None):
    """Longest feasible runs of cells from the left: node indices into t (``extra``: width added per coordinate).

    A cell that fails alone is a one-cell bad piece; runs of them are taken in one step (vectorized), so a
    coarse grid costs no Python loop per cell. With ``limit``, gives up (returns ``(None, bad)``) as soon as
    more than ``limit`` feasible pieces are found."""
    kappa = _kappa(N)
    M = len(t) - 1
    idx = [0]
    bad = []
    good = 0
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        w1 = (rhi - rlo) * (np.diff(t)[:, None] ** N) * kappa + extra
        d1 = _norm_rows(w1)
        alone = np.isfinite(d1) & (d1 <= target)
        # next_ok[i]: the first cell >= i that passes alone (M when none).
        pos = np.where(alone, np.arange(M), M)
        next_ok = np.minimum.accumulate(pos[::-1])[::-1] if M else pos
        i = 0
        while i < M:
            if not alone[i]:
                j = int(next_ok[i])
                bad.extend(range(i, j))
                idx.extend(range(i + 1, j + 1))
                i = j
                continue
            window = min(M - i, GREEDY_WINDOW)
            while True:
                hi_acc = np.maximum.accumulate(rhi[i:i + window], axis=0)
                lo_acc = np.minimum.accumulate(rlo[i:i + window], axis=0)
                h = t[i + 1:i + window + 1] - t[i]
                w = (hi_acc - lo_acc) * (h[:, None] ** N) * kappa + extra
                diag = _norm_rows(w)
                ok = np.isfinite(diag) & (diag <= target)
                first_bad = np.argmin(ok) if not ok.all() else window
                if first_bad < window or i + window >= M:
                    break
                window = min(M - i, window * GREEDY_GROWTH)
            j = i + max(int(first_bad), 1)
            idx.append(j)
            i = j
            good += 1
            if limit is not None and good > limit:
                return None, bad
    return np.array(idx), bad


def _tol_floor(prov):
    """``(size, evaluator slack, smallest certifiable tol)`` of a provider, in the curve's own units.

    Providers work at size ~1 (``prov.unit``, a power of two, is the scale they divided out), so the floor is
    ``unit`` times a relative floor: scale-invariant."""
    unit = float(getattr(prov, "unit", 1.0))
    size = max(float(getattr(prov, "size", 1.0)), 1e-300)
    slack = float(getattr(prov, "slack", 0.0))
    return size * unit, slack * unit, max(MIN_REL_TOL * size, SLACK_FLOOR * slack) * unit


def check_degree(degree):
    """The band degree N: an even integer in [2, :data:`MAX_BAND_DEGREE`], else :class:`DegreeError`."""
    N = as_degree(degree, "degree", minimum=2, maximum=MAX_BAND_DEGREE)
    if N % 2:
        raise DegreeError(f"degree: the interval degree must be even and >= 2 (Hermite order N/2 - 1), got {N}")
    return N


def certifiable_tol(curve, degree=4):
    """The smallest ``tol`` that :func:`approximate` accepts for ``curve``: below it the boxes would be
    dominated by rounding (of our arithmetic, or of a power-basis evaluator such as OpenCASCADE's)."""
    return _tol_floor(provider_for(curve, check_degree(degree)))[2]


def _check_domain(domain, a, b):
    try:
        da, db = domain
    except (TypeError, ValueError):
        raise DomainError(f"domain: expected a pair (t0, t1), got {domain!r}") from None
    da, db = as_real(da, "domain[0]", error=DomainError), as_real(db, "domain[1]", error=DomainError)
    if not (a <= da < db <= b):
        raise DomainError(f"domain: [{da}, {db}] is not inside the curve's [{a}, {b}]")
    return da, db


def _too_many(tol, max_pieces, what):
    return ResourceError(f"max_pieces: tol {tol:g} would need more than about {max_pieces} pieces on this curve "
                         f"({what}); raise tol or max_pieces")


def _refine_cells(prov, t, rlo, rhi, refine, N):
    """Split every cell marked in ``refine`` into :data:`REFINE_SPLIT` (vectorized); bounds recomputed on the new
    cells only."""
    k = np.where(refine, REFINE_SPLIT, 1)
    first = np.repeat(np.cumsum(k) - k, k)
    j = np.arange(int(k.sum())) - first                       # index inside the cell: 0..k-1
    kk = np.repeat(k, k)
    ta, tb = np.repeat(t[:-1], k), np.repeat(t[1:], k)
    right = np.where(j + 1 == kk, tb, ta + (tb - ta) * ((j + 1) / kk))
    t_new = np.concatenate([t[:1], right])
    fresh = np.repeat(refine, k)
    nlo, nhi = np.repeat(rlo, k, axis=0), np.repeat(rhi, k, axis=0)
    if fresh.any():
        sel = np.flatnonzero(fresh)
        Rn = prov.cell_bounds(t_new[sel], t_new[sel + 1], N)
        nlo[sel], nhi[sel] = Rn.lo, Rn.hi
    return t_new, nlo, nhi


class _Job:
    """The settings of one :func:`approximate` call, checked (domain, tol floor, breakpoints), in the scaled units
    of the provider; ``cells_used`` counts the cells of all runs against ``cell_budget``."""

    def __init__(self, prov, tol, N, max_pieces, domain):
        a, b = prov.domain
        if domain is not None:
            a, b = _check_domain(domain, a, b)
        size, slack_u, floor = _tol_floor(prov)
        if tol < floor:
            raise ToleranceError(f"tol: {tol:g} is below what double precision can certify for this curve (size "
                                 f"{size:g}, evaluator rounding {slack_u:.2g}): use tol >= {floor:.3g}")
        self.prov, self.tol, self.N, self.max_pieces = prov, tol, N, max_pieces
        self.unit = float(getattr(prov, "unit", 1.0))
        self.tol_s = tol / self.unit                       # a power of two: exact
        self.slack = float(getattr(prov, "slack", 0.0))
        psize = float(getattr(prov, "size", 1.0))
        self.cell_budget = MIN_CELLS * max_pieces
        breaks = np.asarray(prov.breaks, dtype=float)
        self.breaks = np.unique(np.concatenate([[a, b], breaks[(breaks > a) & (breaks < b)]]))
        if self.breaks.size - 1 > max_pieces:
            raise _too_many(tol, max_pieces, f"{self.breaks.size - 1} parameter ranges between breakpoints")
        self.target = GREEDY_TARGET * self.tol_s
        self.extra = 2.0 * max(self.slack, PAD * psize) * (1 + EXTRA_MARGIN)
        self.rowwise = getattr(prov, "rowwise", False)
        self.cells_used = 0


def approximate(curve, tol, degree=4, domain=None, allow_gaps=False, max_pieces=MAX_PIECES):
    """Certified interval spline (§12.4) around ``curve``, every box diagonal <= ``tol``.

    ``curve``: a core :class:`~cagd_wb.core.bezier.BezierCurve` (polynomial or rational),
    :class:`~cagd_wb.core.bspline.BSplineCurve`, :class:`~cagd_wb.core.interval.providers.Arc`, a provider, or
    any object following the curve protocol (module docstring), e.g. an offset curve; FreeCAD edges and Part
    curves through :func:`cagd_wb.occ.interval_edges.approximate`. ``degree``: N, even >= 2 (Hermite order
    N/2 - 1; 4 is the seed's (12.77)). ``domain``: a sub-range of the curve's parameters. ``allow_gaps``: instead
    of raising :class:`~cagd_wb.errors.CertificationError` where the derivative bound cannot be certified, leave
    those ranges out and list them in ``band.gaps``.

    Work is bounded by ``max_pieces``: the cell grid never exceeds ``16 max_pieces`` cells, nor the greedy
    pass ``4 max_pieces`` pieces, nor the band ``max_pieces`` pieces; beyond that a :class:`ResourceError`
    names ``max_pieces`` (a 1e6-radian arc at tol 1e-3 needs about 1.5e6 pieces). The computation runs on
    the curve divided by a power of two (exact), so it behaves the same at size 1e-300 and 1e300.
    """
    tol, N, max_pieces = check_options(tol, degree, allow_gaps, max_pieces)
    job = _Job(provider_for(curve, N), tol, N, max_pieces, domain)
    node_runs, gaps = _certify_runs(job, allow_gaps)
    ranges, lo, hi, diag = _build_band(job, node_runs)
    lo, hi, diag = _to_curve_units(job.unit, lo, hi, diag)
    return IntervalSpline(ranges, lo, hi, tol, diag, gaps)


def check_options(tol, degree, allow_gaps=False, max_pieces=MAX_PIECES):
    """The options of :func:`approximate`, checked in its order: ``(tol, N, max_pieces)`` (for callers that build
    the provider themselves, as :func:`cagd_wb.occ.interval_edges.approximate` does)."""
    tol = as_tolerance(tol, "tol")
    N = check_degree(degree)
    max_pieces = as_count(max_pieces, "max_pieces", minimum=1, error=ResourceError)
    if not isinstance(allow_gaps, (bool, np.bool_)):
        raise GeometryError(f"allow_gaps: expected True or False, got {allow_gaps!r}")
    return tol, N, max_pieces


def _first_grids(job):
    """The first grid of every run between breakpoints: :data:`MIN_CELLS` equal cells, cut at the provider's
    cell edges too (cells never straddle a span boundary: the N-th derivative jumps there)."""
    edges = np.asarray(getattr(job.prov, "cell_edges", ()), dtype=float)
    grids = []
    for ra, rb in zip(job.breaks[:-1], job.breaks[1:]):
        t = np.linspace(ra, rb, MIN_CELLS + 1)
        t[-1] = rb
        grids.append(np.unique(np.concatenate([t, edges[(edges > ra) & (edges < rb)]])))
    return grids


def _certify_runs(job, allow_gaps):
    """``(node_runs, gaps)``: for every run, ``(node indices, grid, bound lo, bound hi)`` of its certified pieces
    (a run split around cells that cannot be certified, which become gaps)."""
    prov, N = job.prov, job.N
    grids = _first_grids(job)
    first = _run_cell_bounds(prov, grids, N) if job.rowwise else None
    whole = _whole_runs(grids, first, job.target, N, job.extra) if job.rowwise else np.zeros(len(grids), dtype=bool)
    node_runs, gaps = [], []
    for r_i, t in enumerate(grids):
        if first is not None:
            rlo, rhi = first[r_i]
        else:
            R = prov.cell_bounds(t[:-1], t[1:], N)
            rlo, rhi = R.lo.copy(), R.hi.copy()
        if whole[r_i]:
            # One piece over the whole run, of enough cells: what the greedy pass returns, without refining.
            job.cells_used += len(t) - 1
            node_runs.append((np.array([0, len(t) - 1]), t, rlo, rhi))
            continue
        t, rlo, rhi = _refine_run(job, t, rlo, rhi)
        job.cells_used += len(t) - 1
        idx, bad = _greedy(t, rlo, rhi, job.target, N, job.extra)
        if not bad:
            node_runs.append((idx, t, rlo, rhi))
            continue
        # Cells that cannot meet tol at the finest resolution: no certified bound there.
        bad_ranges = _merge([(t[i], t[i + 1]) for i in bad])
        if not allow_gaps:
            r0 = bad_ranges[0]
            raise CertificationError(f"could not certify a derivative bound on [{r0[0]:.9g}, {r0[1]:.9g}] "
                                     "(a cusp or singularity?); pass allow_gaps=True to leave it out")
        gaps += bad_ranges
        node_runs += [(np.array(seg), t, rlo, rhi) for seg in _segments_around(idx, set(bad))]
    if not node_runs:
        raise CertificationError("no part of the curve could be certified")
    return node_runs, gaps


def _refine_run(job, t, rlo, rhi):
    """Refine the cells of one run (grid ``t``, bounds ``rlo``, ``rhi``) until every greedy piece spans
    :data:`MIN_CELLS` cells or its cells reach :data:`MIN_REL_CELL`; the work bounded by ``max_pieces``."""
    ra, rb = t[0], t[-1]
    min_cell = max(abs(rb - ra), abs(ra), abs(rb)) * MIN_REL_CELL
    limit = GREEDY_PIECE_FACTOR * job.max_pieces
    for _ in range(REFINE_ROUNDS):
        idx, bad = _greedy(t, rlo, rhi, job.target, job.N, job.extra, limit=limit)
        if idx is None:
            raise _too_many(job.tol, job.max_pieces, f"more than {limit} pieces on a grid of {len(t) - 1} cells")
        counts = np.diff(idx)
        refine = np.repeat(counts < MIN_CELLS, counts)
        refine &= np.diff(t) > min_cell
        if not refine.any():
            break
        grown = job.cells_used + len(t) - 1 + (REFINE_SPLIT - 1) * int(refine.sum())
        if grown > job.cell_budget:
            raise _too_many(job.tol, job.max_pieces, f"the cell grid would pass {job.cell_budget} cells")
        t, rlo, rhi = _refine_cells(job.prov, t, rlo, rhi, refine, job.N)
    return t, rlo, rhi


def _segments_around(idx, bad_set):
    """The node index runs of ``idx`` left when the one-cell pieces on bad cells are taken out."""
    segments, seg = [], []
    for i0, i1 in zip(idx[:-1], idx[1:]):
        if i0 in bad_set and i1 - i0 == 1:
            if len(seg) > 1:
                segments.append(seg)
            seg = []
            continue
        if not seg:
            seg = [i0]
        seg.append(i1)
    if len(seg) > 1:
        segments.append(seg)
    return segments


def _build_band(job, node_runs):
    """``(ranges, lo, hi, diag)``: the Hermite boxes (P, N+1, dim) of every piece, each piece halved until its
    diagonal meets tol. Providers whose bounds are computed row by row (the same numbers in one call as in many)
    build every piece of every run at once; others run by run, as their bound functions were asked before."""
    ranges, los, his, diags = [], [], [], []
    groups = [node_runs] if job.rowwise else [[run] for run in node_runs]
    for group in groups:
        # Piece bounds: hull of the cells' enclosures.
        pieces = []
        for idx, t, rlo, rhi in group:
            pieces += [(t[i0], t[i1], rlo[i0:i1].min(axis=0), rhi[i0:i1].max(axis=0))
                       for i0, i1 in zip(idx[:-1], idx[1:])]
        pieces, lo, hi, diag = _meet_tol(job, pieces, len(ranges))
        ranges += [(pc[0], pc[1]) for pc in pieces]
        los.append(lo)
        his.append(hi)
        diags.append(diag)
    lo = np.concatenate([np.moveaxis(x, 0, 1) for x in los])
    hi = np.concatenate([np.moveaxis(x, 0, 1) for x in his])
    return ranges, lo, hi, np.concatenate(diags)


def _meet_tol(job, pieces, done):
    """Build ``pieces`` and halve those over tol, at most :data:`SPLIT_ROUNDS` times: ``(pieces, lo, hi, diag)``.
    ``done``: pieces of the band built already (they count against ``max_pieces``)."""
    for _ in range(SPLIT_ROUNDS):
        if done + len(pieces) > job.max_pieces:
            raise _too_many(job.tol, job.max_pieces, f"{done + len(pieces)} pieces")
        lo, hi, diag = _build(job.prov, pieces, job.N, job.slack)
        over = diag > job.tol_s
        if not over.any():
            return pieces, lo, hi, diag
        pieces = _split_pieces(job.prov, pieces, over, job.N, job.tol, job.rowwise)
    raise CertificationError(f"tol {job.tol:g} could not be met after {SPLIT_ROUNDS} rounds of splitting")


def _to_curve_units(unit, lo, hi, diag):
    """Back to the curve's units: multiplying by a power of two is exact (an overflow is refused)."""
    if unit == 1.0:
        return lo, hi, diag
    with np.errstate(over="ignore"):
        lo, hi, diag = lo * unit, hi * unit, diag * unit
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        raise ResourceError("the band's boxes overflow double precision (the curve reaches the largest double)")
    return lo, hi, diag


def _run_cell_bounds(prov, grids, N):
    """``[(rlo, rhi)]``: the N-th derivative bounds of the cells of every grid, in one call (row-wise providers)."""
    ta = np.concatenate([t[:-1] for t in grids])
    tb = np.concatenate([t[1:] for t in grids])
    R = prov.cell_bounds(ta, tb, N)
    cuts = np.cumsum([len(t) - 1 for t in grids])[:-1]
    return list(zip(np.split(R.lo, cuts), np.split(R.hi, cuts)))


def _whole_runs(grids, bounds, target, N, extra):
    """For each run: does every prefix of its cells pass the greedy test, over at least ``MIN_CELLS`` cells?

    Then :func:`_greedy` takes the whole run as one piece (it accepts the longest run of passing prefixes)
    and no cell is refined. Runs of one cell count are tested together, with the greedy pass's arithmetic
    (the same running hulls and widths, element by element)."""
    kappa = _kappa(N)
    out = np.zeros(len(grids), dtype=bool)
    sizes = np.array([len(t) - 1 for t in grids])
    for M in np.unique(sizes):
        if M < MIN_CELLS:
            continue
        runs = np.flatnonzero(sizes == M)
        rlo = np.stack([bounds[r][0] for r in runs])                      # (R, M, dim)
        rhi = np.stack([bounds[r][1] for r in runs])
        t = np.stack([grids[r] for r in runs])                             # (R, M + 1)
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            hi_acc = np.maximum.accumulate(rhi, axis=1)
            lo_acc = np.minimum.accumulate(rlo, axis=1)
            h = t[:, 1:] - t[:, :1]
            w = (hi_acc - lo_acc) * (h[:, :, None] ** N) * kappa + extra
            diag = _norm_rows(w.reshape(-1, w.shape[2])).reshape(w.shape[:2])
            out[runs] = np.all(np.isfinite(diag) & (diag <= target), axis=1)
    return out


def _split_pieces(prov, pieces, over, N, tol, rowwise):
    """Halve every piece marked in ``over``; each half's bound is its own cell bound, within the piece's."""
    halves = []
    for pc, o in zip(pieces, over):
        if not o:
            continue
        ta, tb = pc[0], pc[1]
        tm = 0.5 * (ta + tb)
        if not ta < tm < tb:
            raise CertificationError(f"tol {tol:g} cannot be met near t = {ta:.17g} in double precision")
        halves += [(ta, tm, pc), (tm, tb, pc)]
    if rowwise:
        R = prov.cell_bounds(np.array([h[0] for h in halves]), np.array([h[1] for h in halves]), N)
        bounds = list(zip(R.lo, R.hi))
    else:
        bounds = []
        for x0, x1, _ in halves:
            R = prov.cell_bounds(np.array([x0]), np.array([x1]), N)
            bounds.append((R.lo[0], R.hi[0]))
    split = iter(zip(halves, bounds))
    newp = []
    for pc, o in zip(pieces, over):
        if not o:
            newp.append(pc)
            continue
        for _ in range(2):
            (x0, x1, _), (blo, bhi) = next(split)
            newp.append((x0, x1, np.maximum(blo, pc[2]), np.minimum(bhi, pc[3])))
    return newp


def _merge(ranges):
    out = []
    for a, b in sorted(ranges):
        if out and a <= out[-1][1]:
            out[-1] = (out[-1][0], max(out[-1][1], b))
        else:
            out.append((a, b))
    return out


def _build(prov, pieces, N, slack=0.0):
    """Hermite interval boxes for pieces [(t0, t1, bound_lo, bound_hi)]: (lo, hi) (N+1, P, dim), diag (P,)."""
    m = N // 2 - 1
    t0 = np.array([p[0] for p in pieces])
    t1 = np.array([p[1] for p in pieces])
    blo = np.array([p[2] for p in pieces])
    bhi = np.array([p[3] for p in pieces])
    Ld = prov.point_ders(t0, m, "right")
    Rd = prov.point_ders(t1, m, "left")
    hh = (iv(t1) - t0).reshape(-1, 1)
    with np.errstate(invalid="ignore", over="ignore"):
        boxes = hermite_boxes(Ld, Rd, Interval.trusted(blo, bhi), hh)
    lo, hi = boxes.lo, boxes.hi
    scale = np.maximum(np.abs(lo), np.abs(hi)).max(axis=(0, 2))          # (P,)
    pad = round_up(np.maximum(PAD * scale, slack))[None, :, None]
    lo, hi = np.nextafter(lo - pad, -np.inf), np.nextafter(hi + pad, np.inf)
    w = round_up(hi - lo)
    mags = np.maximum(np.abs(lo), np.abs(hi)).max(axis=0)                 # (P, dim)
    # max_t sum w_k B_k(t) <= c + sum (w_k - c) max B_k with c = min_k w_k (the basis sums to 1): exact for the
    # uniform pad, (12.64) for the middle box.
    c = w.min(axis=0)
    W = round_up((c + ((w - c) * max_basis(N)[:, None, None]).sum(axis=0) + eval_rounding(N, mags))
                 * (1 + WIDTH_ROUNDING))
    with np.errstate(invalid="ignore", over="ignore"):
        diag = round_up(np.sqrt(np.sum(W * W, axis=1)) * (1 + DIAG_ROUNDING))
    diag = np.where(np.isfinite(diag), diag, np.inf)
    return lo, hi, diag

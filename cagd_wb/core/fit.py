"""Fitting B-spline curves to points: interpolation, certified approximation, fairing (seed ch. 11).

- :func:`parameters`: the uniform (11.4), chord-length and centripetal parametrizations of §11.3.1.
- :func:`interpolate`: the B-spline of a given degree through every point (optionally with end tangents or a
  tangent at every point), knots by averaging the parameters (so the collocation matrix is nonsingular by
  the Schoenberg-Whitney condition).
- :func:`least_squares`: the discrete L2 fit (11.1)-(11.3) on a given knot vector, ends interpolated, with an
  optional fairing energy ``c * integral |C''|^2`` (11.6)-(11.7).
- :func:`approximate`: least squares with knots inserted where the residual needs them, parameter
  correction (Newton projection of each point onto the curve), and a **proven** upper bound on the largest
  point-curve distance (:func:`distance_bound`).
- :func:`fair`: (11.7) with the ends and end tangents fixed, interpolating (constraints of §11.4.1, solved
  with Lagrange multipliers) or staying within a tolerance of the points.

The bound
---------
For every point ``Q_k`` the fit keeps its foot parameter ``t_k``. Any point of the curve gives an upper bound
on the distance from ``Q_k`` to the curve, so ``dist(Q_k, C) <= |Q_k - C(t_k)|``. :func:`distance_bound`
evaluates ``C(t_k)`` by the de Boor algorithm in interval arithmetic (:class:`cagd_wb.core.interval.Interval`,
every operation rounded outward), so the exact value of ``|Q_k - C(t_k)|`` for the returned curve (its float
knots and control points taken as exact) lies below the interval's upper end. The maximum of these upper
ends over all points is a proof that every point lies within ``bound`` of the curve.
"""
import numpy as np

from cagd_wb.core.bspline import BSplineCurve, basis_funs, basis_matrix, ders_basis_funs, find_span
from cagd_wb.core.interval import Interval
from cagd_wb.core.progress import current
from cagd_wb.core.validate import (as_count, as_degree, as_params, as_points, as_real, as_tolerance,
                                   check_array_size)
from cagd_wb.errors import ConvergenceError, DegreeError, DomainError, GeometryError

PARAMETRIZATIONS = ("uniform", "chord", "centripetal")
#: :func:`fair` with ``tol`` halves the weight at most this often (2^-60 of it is no fairing at all)
FAIR_HALVINGS = 60


# --- input ----------------------------------------------------------------------------------------
def check_fit_points(points, degree, extra=0, name="points"):
    """Points to fit: finite, at least 2, enough for ``degree`` (with ``extra`` derivative conditions),
    no two consecutive ones equal (a zero chord has no parameter step)."""
    q = as_points(points, name, min_rows=2)
    need = degree + 1 - extra
    if q.shape[0] < max(2, need):
        raise GeometryError(f"{name}: degree {degree} needs at least {max(2, need)} points"
                            f"{' with these tangents' if extra else ''}, got {q.shape[0]}")
    chord = np.linalg.norm(np.diff(q, axis=0), axis=1)
    zero = np.flatnonzero(chord == 0)
    if zero.size:
        i = int(zero[0]) + 1
        raise GeometryError(f"{name}: point {i} repeats point {i - 1} (zero chord); remove the duplicate")
    return q


def check_parametrization(parametrization):
    if parametrization not in PARAMETRIZATIONS:
        raise GeometryError(f"parametrization: must be one of {', '.join(PARAMETRIZATIONS)}, "
                            f"got {parametrization!r}")
    return parametrization


def parameters(points, parametrization="chord"):
    """Parameters in [0, 1] for the points (§11.3.1): uniform (11.4), chord length, or centripetal.

    Chord length makes the parameter steps proportional to ``|Q_k - Q_(k-1)|``, centripetal to its square root.
    """
    q = as_points(points, "points", min_rows=2)
    check_parametrization(parametrization)
    m = q.shape[0]
    if parametrization == "uniform":
        return np.linspace(0.0, 1.0, m)
    step = np.linalg.norm(np.diff(q, axis=0), axis=1)
    if parametrization == "centripetal":
        step = np.sqrt(step)
    if np.any(step == 0):
        i = int(np.flatnonzero(step == 0)[0]) + 1
        raise GeometryError(f"points: point {i} repeats point {i - 1} (zero chord)")
    u = np.concatenate([[0.0], np.cumsum(step)])
    u /= u[-1]
    u[-1] = 1.0
    return u


def averaged_knots(params, degree, count):
    """Clamped knots for ``count`` control points by averaging ``degree`` consecutive parameters.

    ``params`` has ``count`` entries (a parameter repeated once per extra derivative condition there); the
    interior knot ``t_(j+p)`` is the mean of ``params[j..j+p-1]``, j = 1..count-p-1 (Piegl-Tiller (9.8)).
    """
    u = np.asarray(params, dtype=float)
    p = degree
    j = np.arange(1, count - p)
    csum = np.concatenate([[0.0], np.cumsum(u)])
    interior = (csum[j + p] - csum[j]) / p
    return np.concatenate([np.full(p + 1, u[0]), interior, np.full(p + 1, u[-1])])


# --- interpolation --------------------------------------------------------------------------------
def interpolate(points, degree=3, parametrization="chord", tangents=None):
    """The B-spline curve of ``degree`` through every point, on [0, 1] (collocation, §11.3 with M = n).

    ``tangents`` is ``None``, two vectors (the end derivatives) or one vector a point. A tangent ``T_k`` asks
    for ``C'(u_k) = L T_k`` with ``L`` the total chord length, so a unit vector gives a speed close to arc
    length. Returns a clamped :class:`BSplineCurve`; every point is met to rounding (the residual is checked
    and improved by one step of iterative refinement).
    """
    p = as_degree(degree, "degree", minimum=1)
    check_parametrization(parametrization)
    raw = None if tangents is None else as_points(tangents, "tangents", min_rows=2)
    q0 = as_points(points, "points", min_rows=2)
    extra = 0 if raw is None else raw.shape[0]
    if raw is not None and raw.shape[0] not in (2, q0.shape[0]):
        raise GeometryError(f"tangents: give 2 (the ends) or {q0.shape[0]} (one a point), got {raw.shape[0]}")
    if raw is not None and raw.shape[1] != q0.shape[1]:
        raise GeometryError(f"tangents: have {raw.shape[1]} coordinates, the points {q0.shape[1]}")
    q = check_fit_points(q0, p, extra)
    u = parameters(q, parametrization)
    m = q.shape[0]
    if raw is None:
        where = np.zeros(0, dtype=int)
    elif raw.shape[0] == 2 and m != 2:
        where = np.array([0, m - 1])
    else:
        where = np.arange(m)
    length = float(np.linalg.norm(np.diff(q, axis=0), axis=1).sum())
    deriv = np.zeros((0, q.shape[1])) if raw is None else raw * length
    count = m + where.size
    if count < p + 1:
        raise GeometryError(f"points: degree {p} needs {p + 1} conditions, {m} points and "
                            f"{where.size} tangents give {count}")
    check_array_size((count, count), "points: the interpolation system")  # dense collocation matrix
    multiset = np.sort(np.concatenate([u, u[where]]))
    knots = averaged_knots(multiset, p, count)
    a = np.vstack([basis_matrix(knots, p, count, u), basis_matrix(knots, p, count, u[where], k=1)])
    rhs = np.vstack([q, deriv])
    # Without derivative rows the collocation matrix is totally positive and banded: Gauss elimination without
    # pivoting is stable for it (de Boor), O(m p^2) instead of a dense O(m^3) solve.
    solve = _solve if where.size else _banded_solve
    ctrl = solve(a, rhs, "points")
    ctrl = ctrl + solve(a, rhs - a @ ctrl, "points")  # one refinement step: residual to rounding
    return BSplineCurve(p, knots, ctrl)


def _banded_solve(a, b, name):
    """``a x = b`` for a banded ``a`` by Gauss elimination without pivoting (dense fallback on a zero pivot)."""
    nz = np.argwhere(a != 0)
    lower = int(max(0, (nz[:, 0] - nz[:, 1]).max()))
    upper = int(max(0, (nz[:, 1] - nz[:, 0]).max())) + lower  # elimination fills up to lower + upper
    m = a.shape[0]
    u = a.copy()
    y = np.array(b, dtype=float)
    for i in range(m):
        piv = u[i, i]
        if piv == 0:
            return _solve(a, b, name)
        lo, hi, right = i + 1, min(m, i + lower + 1), min(m, i + upper + 1)
        if lo < hi:
            f = u[lo:hi, i] / piv
            u[lo:hi, i:right] -= f[:, None] * u[i, i:right]
            y[lo:hi] -= f[:, None] * y[i]
    x = np.empty_like(y)
    for i in range(m - 1, -1, -1):
        right = min(m, i + upper + 1)
        x[i] = (y[i] - u[i, i + 1:right] @ x[i + 1:right]) / u[i, i]
    if not np.all(np.isfinite(x)):
        return _solve(a, b, name)
    return x


def _solve(a, b, name):
    try:
        x = np.linalg.solve(a, b)
    except np.linalg.LinAlgError:
        raise GeometryError(f"{name}: the interpolation system is singular for this parametrization") from None
    if not np.all(np.isfinite(x)):
        raise GeometryError(f"{name}: the interpolation system is too ill-conditioned to solve")
    return x


# --- least squares, fairing -----------------------------------------------------------------------
def fairing_matrix(knots, degree, count, order=2):
    """``M_fair[i, j] = integral B_i^(order) B_j^(order)`` over the domain (Algorithm 2 of §11.4), exactly.

    Each span's integrand is a polynomial of degree ``2 (p - order)``: Gauss-Legendre with ``p - order + 1``
    nodes a span integrates it exactly (the seed's midpoint sums approximate it).
    """
    k = np.asarray(knots, dtype=float)
    p = degree
    nodes, wts = np.polynomial.legendre.leggauss(max(1, p - order + 1))
    a, b = k[p], k[count]
    breaks = np.unique(k[(k >= a) & (k <= b)])
    lo, hi = breaks[:-1], breaks[1:]
    t = (0.5 * (hi - lo)[:, None] * (nodes[None, :] + 1) + lo[:, None]).ravel()
    w = (0.5 * (hi - lo)[:, None] * wts[None, :]).ravel()
    d = basis_matrix(k, p, count, t, k=order)
    return d.T @ (d * w[:, None])


def least_squares(points, params, knots, degree, fairing=0.0, fix_ends=True, order=2):
    """The control points minimizing (11.1) (plus ``fairing * integral |C''|^2``, (11.6)) on ``knots``.

    With ``fix_ends`` the first and last control points are the first and last points (the clamped curve
    interpolates them). Without fairing the problem is solved by orthogonal factorization (``lstsq``), which
    keeps the conditioning of (11.1) instead of squaring it as the normal equations (11.3) do.
    """
    q = as_points(points, "points", min_rows=2)
    k = np.asarray(knots, dtype=float)
    count = k.size - degree - 1
    params, _ = as_params(params, "params")
    if params.shape != (q.shape[0],):
        raise GeometryError(f"params: expected {q.shape[0]} parameters (one a point), got shape {params.shape}")
    check_array_size((q.shape[0], count), "points: the least-squares matrix")
    a = basis_matrix(k, degree, count, params)
    rhs = q.copy()
    cols = np.arange(count)
    if fix_ends:
        rhs = rhs - np.outer(a[:, 0], q[0]) - np.outer(a[:, -1], q[-1])
        cols = cols[1:-1]
    sub = a[:, cols]
    if fairing > 0:
        m = fairing_matrix(k, degree, count, order)
        lhs = sub.T @ sub + fairing * m[np.ix_(cols, cols)]
        r = sub.T @ rhs
        if fix_ends:
            r = r - fairing * (np.outer(m[cols, 0], q[0]) + np.outer(m[cols, -1], q[-1]))
        x = np.linalg.solve(lhs, r)
    else:
        x = np.linalg.lstsq(sub, rhs, rcond=None)[0]
    ctrl = np.empty((count, q.shape[1]))
    ctrl[cols] = x
    if fix_ends:
        ctrl[0], ctrl[-1] = q[0], q[-1]
    return ctrl


def schoenberg_whitney(knots, degree, params):
    """True when some increasing choice of the parameters puts one in each basis function's support.

    Then the least-squares matrix has full column rank (Schoenberg-Whitney); greedy matching decides it.
    """
    k = np.asarray(knots)
    u = np.sort(np.asarray(params))
    count = k.size - degree - 1
    i = 0
    for j in range(count):
        lo, hi = k[j], k[j + degree + 1]
        # Inside the support: open interval, except at a clamped end where the basis function is 1.
        while i < u.size and not (u[i] > lo or (j == 0 and u[i] >= lo)):
            i += 1
        if i >= u.size or not (u[i] < hi or (j == count - 1 and u[i] <= hi)):
            return False
        i += 1
    return True


# --- projection and the proven bound --------------------------------------------------------------
def project(curve, points, params, iterations=4, fixed_ends=True):
    """Parameter correction: Newton steps on ``(C(t) - Q) . C'(t) = 0`` for each point, kept in the domain.

    A step is kept only where it brings the point closer (so the distance never grows) and keeps the parameters
    in the points' order; with ``fixed_ends``
    the first and last parameters stay where they are (the ends are interpolated there).
    """
    q = np.asarray(points, dtype=float)
    t = np.array(params, dtype=float)
    a, b = curve.domain
    move = np.ones(t.size, dtype=bool)
    if fixed_ends:
        move[[0, -1]] = False
    dist = np.linalg.norm(_values(curve, t) - q, axis=1)
    for _ in range(iterations):
        d = _values(curve, t, 2)
        r = d[0] - q
        f = np.einsum("md,md->m", r, d[1])
        g = np.einsum("md,md->m", d[1], d[1]) + np.einsum("md,md->m", r, d[2])
        ok = move & (g > 0)
        step = np.zeros_like(t)
        step[ok] = f[ok] / g[ok]
        cand = np.clip(t - step, a, b)
        cd = np.linalg.norm(_values(curve, cand) - q, axis=1)
        better = ok & (cd < dist)
        # The points keep their order along the curve: a foot may not pass its neighbours' (a projection onto
        # another turn of the curve would fold the parametrization). Moves that break the order go back.
        new = np.where(better, cand, t)
        for _ in range(t.size):
            bad = np.flatnonzero(np.diff(new) < 0)
            if not bad.size:
                break
            back = np.zeros(t.size, dtype=bool)
            back[bad], back[bad + 1] = True, True
            better &= ~back
            new = np.where(better, cand, t)
        if not better.any():
            break
        t, dist = new, np.where(better, cd, dist)
    return t, dist


def _values(curve, t, k=0):
    """``C(t)`` (k = 0) or ``[C, C', ..., C^(k)]`` of a polynomial B-spline by its basis (no Bézier cache)."""
    p, knots, ctrl = curve.degree, curve.knots, curve.points
    span = find_span(knots, p, t)
    idx = span[:, None] - p + np.arange(p + 1)[None, :]
    if k == 0:
        return np.einsum("mj,mjd->md", basis_funs(knots, p, span, t), ctrl[idx])
    return np.einsum("kmj,mjd->kmd", ders_basis_funs(knots, p, span, t, k), ctrl[idx])


def distance_bound(curve, points, params):
    """Proven upper bounds on ``dist(Q_k, curve)``, one a point: ``|Q_k - C(t_k)|`` in interval arithmetic.

    De Boor's algorithm (§6.7) at ``t_k`` with every operation rounded outward encloses the exact curve point
    ``C(t_k)`` of this curve (its float knots, points and ``t_k`` taken as exact); the upper end of the
    enclosure of ``|Q_k - C(t_k)|`` bounds the distance to that point of the curve, hence to the curve.
    """
    if not isinstance(curve, BSplineCurve) or curve.is_rational:
        raise GeometryError("curve: distance_bound certifies polynomial BSplineCurves")
    q = as_points(points, "points", dim=curve.dim)
    t, _ = as_params(params, "params")
    if t.shape != (q.shape[0],):
        raise GeometryError(f"params: expected {q.shape[0]} parameters (one a point), got shape {t.shape}")
    a, b = curve.domain
    if np.any((t < a) | (t > b)):
        raise DomainError(f"params: {t[(t < a) | (t > b)][0]:.17g} is outside the domain [{a:g}, {b:g}]")
    p, k, ctrl = curve.degree, curve.knots, curve.points
    span = find_span(k, p, t)
    local = ctrl[span[:, None] - p + np.arange(p + 1)[None, :]]        # (m, p+1, dim)
    d = [Interval(local[:, j]) for j in range(p + 1)]
    tt = Interval(t)[:, None]
    for r in range(1, p + 1):
        for j in range(p, r - 1, -1):
            i = span - p + j
            lo, hi = k[i], k[i + p - r + 1]
            den = hi - lo
            safe = np.where(den > 0, den, 1.0)
            alpha = (tt - Interval(lo)[:, None]) / Interval(safe)[:, None]
            # A zero-length denominator happens only where de Boor never reads the value (clamped repeats).
            alpha = Interval(np.where(den[:, None] > 0, alpha.lo, 0.0), np.where(den[:, None] > 0, alpha.hi, 0.0))
            d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j]
    diff = Interval(q) - d[p]
    return (diff * diff).sum(axis=1).sqrt().hi


# --- approximation --------------------------------------------------------------------------------
def approximate(points, tol, degree=3, parametrization="chord", max_poles=None, corrections=3, feet=False,
                progress=None):
    """A clamped B-spline of ``degree`` within ``tol`` of every point, and a proven bound: ``(curve, bound)``.

    Least squares (11.1)-(11.3), the ends interpolated, in two stages.

    1. Refinement: the knot vector starts as one Bézier span; each round refits, corrects the parameters by
       projection and refits by squared-distance minimization (``corrections`` times, :func:`_fit_round`
       says how), and inserts one knot in each span whose worst
       point is farther than ``tol`` (and at least half as far as the worst point overall), at the
       error-weighted median parameter of that span's points, until every point is within ``tol``.
    2. Redistribution: the refined fit's p-th derivative jumps estimate ``|C^(p+1)|``; knots that
       equidistribute ``|C^(p+1)|^(1/(p+1))`` make the local errors ``h^(p+1) |C^(p+1)|`` equal (de Boor's
       optimal-knot argument). The fewest such knots that still reach ``tol`` are found by bisection
       (trying uniform knots too, which suit evenly curved data).
    3. Pruning: each interior knot in turn is dropped when the refit is still proven within ``tol``.

    ``bound`` is the maximum of :func:`distance_bound`: every point lies within ``bound <= tol`` of the curve,
    proven. Raises :class:`ConvergenceError` when ``max_poles`` (default: the number of points) control
    points do not reach ``tol``. With ``feet=True`` the result is ``(curve, bound, t)``, ``t`` the parameters
    at which the bound was proven (``|Q_k - C(t_k)| <= bound``).

    ``progress`` (default :func:`cagd_wb.core.progress.current`) gets a step before every refit of the three
    stages; a cancelled one raises :class:`cagd_wb.errors.CancelledError` and nothing is returned.
    """
    progress = progress or current()
    p = as_degree(degree, "degree", minimum=1)
    check_parametrization(parametrization)
    q = check_fit_points(points, p)
    scale = max(1.0, float(np.abs(q).max()))
    # Below ~1e3 ulps of the coordinates no fit can be told apart from rounding.
    tol = as_tolerance(tol, "tol", floor=1e3 * np.finfo(float).eps * scale,
                       why="the coordinates' rounding")
    m = q.shape[0]
    limit = min(m, m if max_poles is None else as_count(max_poles, "max_poles", minimum=p + 1))
    corrections = as_count(corrections, "corrections", minimum=0, maximum=50)
    best = _refine(q, tol, p, parametrization, limit, corrections, progress)
    if best[0].points.shape[0] > p + 2:
        best = _redistribute(q, tol, p, best, corrections, parameters(q, parametrization), progress)
        best = _prune(q, tol, p, best, corrections, progress)
    curve, bound, t = best
    return (curve, bound, t) if feet else (curve, bound)


def _certified(curve, q, t, dist, tol):
    """``(curve, bound, t)`` when every point is proven within tol at its foot, else None."""
    if dist.max() > tol:
        return None
    bound = float(distance_bound(curve, q, t).max())
    return (curve, bound, t) if bound <= tol else None


def _refine(q, tol, p, parametrization, limit, corrections, progress):
    """Stage 1 of :func:`approximate`: residual-driven knot insertion until tol is met (proven)."""
    u = parameters(q, parametrization)
    knots = np.concatenate([np.zeros(p + 1), np.ones(p + 1)])
    while True:
        # the pole count grows towards ``limit``: the fraction of the room used so far
        progress.step(knots.size - p - 1, limit)
        curve, t, dist = _fit_round(q, u, knots, p, corrections)
        done = _certified(curve, q, t, dist, tol)
        if done:
            return done
        count = knots.size - p - 1
        new = _new_knots(knots, p, t, dist, tol, limit - count)
        if new.size == 0:
            # No room or no rank-keeping knot left: interpolation (one pole a point) meets every point.
            if limit >= q.shape[0]:
                curve = interpolate(q, p, parametrization)
                t = parameters(q, parametrization)
                done = _certified(curve, q, t, np.zeros(1), tol)
                if done:
                    return done
            raise ConvergenceError(f"max_poles: {count} control points do not bring the points within "
                                   f"tol = {tol:g} (largest distance {dist.max():.3g})")
        knots = np.sort(np.concatenate([knots, new]))
        u = t


def _redistribute(q, tol, p, best, corrections, u0, progress):
    """Stage 2 of :func:`approximate`: the fewest equidistributed knots that still reach tol (bisection)."""
    curve, _, t_best = best
    k = curve.knots
    breaks = np.unique(k)
    h = np.diff(breaks)
    # The p-th derivative is constant on each span; its jumps over the mean neighbouring width ~ C^(p+1).
    mid = 0.5 * (breaks[:-1] + breaks[1:])
    dp = curve.derivative(mid, p)
    jump = np.linalg.norm(np.diff(dp, axis=0), axis=1) / (0.5 * (h[:-1] + h[1:]))
    at_break = np.concatenate([[jump[0]], jump, [jump[-1]]]) if jump.size else np.ones(2)
    rho = (0.5 * (at_break[:-1] + at_break[1:])) ** (1.0 / (p + 1))
    rho = rho + 1e-3 * rho.max() + 1e-300  # a floor: no span may get an unbounded width
    mass = np.concatenate([[0.0], np.cumsum(rho * h)])
    lo, hi = 1, breaks.size - 2  # spans: known to fail below lo (none tried yet), known to work at hi + 1
    while lo <= hi:
        progress.step(breaks.size - 2 - (hi - lo), breaks.size - 2)
        n = (lo + hi) // 2
        done = None
        # Equidistributed knots, then uniform ones (what OCC uses; better when stage 1 was misled).
        for cuts in (np.interp(np.linspace(0, mass[-1], n + 1)[1:-1], mass, breaks), np.linspace(0, 1, n + 1)[1:-1]):
            knots = np.concatenate([np.zeros(p + 1), cuts, np.ones(p + 1)])
            for start in (t_best, u0):
                if done is None and np.all(np.diff(cuts) > 0) and schoenberg_whitney(knots, p, start):
                    c, t, dist = _fit_round(q, start, knots, p, corrections)
                    done = _certified(c, q, t, dist, tol)
        if done:
            best = done
            hi = n - 1
        else:
            lo = n + 1
    return best


def _prune(q, tol, p, best, corrections, progress):
    """Stage 3 of :func:`approximate`: drop interior knots one at a time while the refit stays proven."""
    curve, _, t = best
    knots = curve.knots
    i = p + 1
    while i < knots.size - p - 1:
        progress.step(i, knots.size - p - 1)
        trial = np.delete(knots, i)
        done = None
        if schoenberg_whitney(trial, p, t):
            c, t2, dist = _fit_round(q, t, trial, p, corrections)
            done = _certified(c, q, t2, dist, tol)
        if done:
            best, knots, t = done, trial, done[2]
        else:
            i += 1
    return best


def _fit_round(q, u, knots, p, corrections, weight=1e-3):
    """Least squares at ``u``, then ``corrections`` rounds of projection and a squared-distance refit.

    The refits minimize ``sum |S_k (C(t_k) - Q_k)|^2`` with ``S_k = I - (1 - sqrt(weight)) T_k T_k^T`` (T_k the
    unit tangent at the foot): the normal part of each residual counts fully, the tangential one with
    ``weight``. Plain least squares (weight 1) moves the feet and the curve in slow alternation; a small
    weight lets the curve slide along itself (the squared-distance minimization of Wang, Pottmann and Liu).
    The round keeps the curve with the smallest largest distance.
    """
    ctrl = least_squares(q, u, knots, p)
    curve = BSplineCurve(p, knots, ctrl)
    t, dist = project(curve, q, u)
    best = (curve, t, dist)
    for _ in range(corrections):
        ctrl = _squared_distance_fit(q, t, knots, p, curve, weight)
        if ctrl is None:  # the feet no longer fix every pole: the best round so far stands
            break
        trial = BSplineCurve(p, knots, ctrl)
        t, dist = project(trial, q, t)
        curve = trial
        if dist.max() < best[2].max():
            best = (curve, t, dist)
    return best


def _squared_distance_fit(q, t, knots, p, curve, weight):
    """Control points minimizing ``sum |S_k (C(t_k) - Q_k)|^2`` (see :func:`_fit_round`), ends fixed; ``None``
    when the normal equations are singular in floating point.

    That happens although the feet pass :func:`schoenberg_whitney` (found by make fuzz): after projection two
    knots 3e-6 apart each carry a foot exactly on them, and the elimination meets an exact zero pivot.
    """
    m, d = q.shape
    count = knots.size - p - 1
    check_array_size((m, count * d * d), "points: the squared-distance system")
    n = basis_matrix(knots, p, count, t)
    tan = _values(curve, t, 1)[1]
    norm = np.linalg.norm(tan, axis=1, keepdims=True)
    tan = np.divide(tan, norm, out=np.zeros_like(tan), where=norm > 0)
    # Normal equations sum_k (N_k N_k^T) (x) M_k, M_k = S_k^T S_k = I - (1 - weight) T_k T_k^T: assembled
    # from the dense basis matrix (m x count), cheaper than a least-squares solve of the (m d) x (count d)
    # system; the conditioning grows by 1/weight = 1e3 in the tangent directions, harmless here.
    mk = np.eye(d)[None] - (1.0 - weight) * tan[:, :, None] * tan[:, None, :]
    nm = (n[:, :, None, None] * mk[:, None, :, :]).reshape(m, count * d * d)
    lhs = (n.T @ nm).reshape(count, count, d, d).transpose(0, 2, 1, 3).reshape(count * d, count * d)
    rhs = (n.T @ np.einsum("kab,kb->ka", mk, q)).reshape(-1)
    free = np.ones(count * d, dtype=bool)
    free[:d] = free[-d:] = False
    ends = np.concatenate([q[0], q[-1]])
    sub = lhs[np.ix_(free, free)]
    try:
        x = np.linalg.solve(sub, rhs[free] - lhs[np.ix_(free, ~free)] @ ends)
    except np.linalg.LinAlgError:
        return None
    if not np.all(np.isfinite(x)):
        return None
    out = np.empty(count * d)
    out[free], out[~free] = x, ends
    return out.reshape(count, d)


def _new_knots(knots, p, t, dist, tol, room):
    """One knot in each span whose worst point exceeds tol (and half the overall worst), if it keeps rank."""
    breaks = np.unique(knots)
    span = np.clip(np.searchsorted(breaks, t, side="right") - 1, 0, breaks.size - 2)
    worst = np.zeros(breaks.size - 1)
    np.maximum.at(worst, span, dist)
    cut = max(tol, 0.5 * dist.max())
    order = np.argsort(-worst)
    new = []
    for s in order:
        if worst[s] <= cut or len(new) >= room:
            break
        inside = span == s
        ts, ws = t[inside], dist[inside] ** 2
        o = np.argsort(ts)
        cum = np.cumsum(ws[o])
        x = float(ts[o][np.searchsorted(cum, 0.5 * cum[-1])])
        lo, hi = breaks[s], breaks[s + 1]
        if not lo < x < hi:
            x = 0.5 * (lo + hi)
        trial = np.sort(np.concatenate([knots, new, [x]]))
        if schoenberg_whitney(trial, p, t):
            new.append(x)
    return np.asarray(new, dtype=float)


# --- fairing (§11.4) ------------------------------------------------------------------------------
def fair(points, weight, degree=3, parametrization="chord", tol=None, knots=None, interior=None, order=2,
         progress=None):
    """Faired fit (11.7): minimize (11.1) + ``weight * integral |C^(order)|^2`` with the ends and end tangents fixed.

    ``order=2`` is the bending energy of (11.6); ``order=3`` penalizes the variation of curvature (for an
    arc-length-like parametrization ``C''' ~ (kappa' N + ...)``), which spreads curvature changes evenly.

    ``tol=None`` keeps the curve interpolating every point (the constraints of §11.4.1, Lagrange
    multipliers), so the energy only decides the free control points. With ``tol`` the weight is halved
    until every point is proven within ``tol`` (:func:`distance_bound`). The end tangents are those of the
    unfaired fit (:func:`interpolate`, or the least-squares fit on the same knots). ``knots`` default to
    uniform with ``interior`` interior knots (``2 * len(points)`` when interpolating, so there are free
    control points to fair). Returns ``(curve, bound)`` with ``bound`` the proven largest point distance.
    ``progress`` (default :func:`cagd_wb.core.progress.current`) gets a step before each halving of the weight.
    """
    progress = progress or current()
    p = as_degree(degree, "degree", minimum=2)
    check_parametrization(parametrization)
    q = check_fit_points(points, p)
    c = as_real(weight, "weight", lo=0.0)
    order = as_count(order, "order", minimum=1, maximum=p, error=DegreeError)
    u = parameters(q, parametrization)
    m = q.shape[0]
    if knots is None:
        n_int = (2 * m if tol is None else max(m // 2, 1)) if interior is None else \
            as_count(interior, "interior", minimum=0)
        knots = np.concatenate([np.zeros(p + 1), np.linspace(0, 1, n_int + 2)[1:-1], np.ones(p + 1)])
    knots = np.asarray(knots, dtype=float)
    count = knots.size - p - 1
    if tol is None:
        ref = interpolate(q, p, parametrization)
        d0 = ref.derivative(np.array([0.0, 1.0]))
        curve = BSplineCurve(p, knots, _fair_constrained(q, u, knots, p, c, d0, q, u, order=order))
        return curve, float(distance_bound(curve, q, u).max())
    tol = as_tolerance(tol, "tol")
    ref = BSplineCurve(p, knots, least_squares(q, u, knots, p))
    d0 = ref.derivative(np.array([0.0, 1.0]))
    w = c
    for halvings in range(FAIR_HALVINGS):
        progress.step(halvings, FAIR_HALVINGS)
        ctrl = _fair_constrained(q, u, knots, p, w, d0, q[[0, -1]], u[[0, -1]], lsq=True, order=order)
        curve = BSplineCurve(p, knots, ctrl)
        t, _ = project(curve, q, u)
        bound = float(distance_bound(curve, q, t).max())
        if bound <= tol:
            return curve, bound
        w *= 0.5
    raise ConvergenceError(f"tol: the fit on {count} control points stays farther than tol = {tol:g} "
                           f"from the points even without fairing")


def _fair_constrained(q, u, knots, p, c, end_ders, cq, cu, lsq=False, order=2):
    """Solve the KKT system of §11.4.1: energy (+ LSQ) with point constraints ``C(cu) = cq`` and end derivatives."""
    count = knots.size - p - 1
    h = c * fairing_matrix(knots, p, count, order)
    rhs = np.zeros((count, q.shape[1]))
    if lsq:
        a = basis_matrix(knots, p, count, u)
        h = h + a.T @ a
        rhs = a.T @ q
    cons = np.vstack([basis_matrix(knots, p, count, cu), basis_matrix(knots, p, count, [0.0, 1.0], k=1)])
    crhs = np.vstack([cq, end_ders])
    # Equilibrate: the energy grows like h^(1 - 2 order) and derivative rows like 1/h; scaling the objective and
    # each constraint row leaves the minimizer alone but keeps lstsq's rank cut from dropping constraints.
    s = max(1.0, float(np.abs(h).max()))
    h, rhs = h / s, rhs / s
    rows = np.abs(cons).max(axis=1, keepdims=True)
    cons, crhs = cons / rows, crhs / rows
    kkt = np.block([[2 * h, cons.T], [cons, np.zeros((cons.shape[0], cons.shape[0]))]])
    sol = np.linalg.lstsq(kkt, np.vstack([2 * rhs, crhs]), rcond=None)[0]
    return sol[:count]

"""B-spline curves and surfaces, polynomial and rational (seed ch. 6, §15.6).

A B-spline of degree p with control points ``P_0..P_n`` has a full knot vector ``t_0..t_(n+p+1)``
(clamped, unclamped, or periodic) and the domain ``[t_p, t_(n+1)]``. Control point ``P_i`` is the
polar value (blossom) ``f(t_(i+1), ..., t_(i+p))`` of every segment it influences (§6.1, §6.11).
Evaluation uses the Cox-de Boor recurrence, vectorized over parameter arrays; rational B-splines work in
homogeneous coordinates ``(w P, w)``. Objects are immutable values.

Every public entry validates its arguments through :mod:`cagd_wb.core.validate`; curvature, normals and
combs follow the rule of :func:`cagd_wb.core.bezier.frenet` (cusps included) and are scale invariant.
"""
import math

import numpy as np

from cagd_wb.core.bezier import (MAX_CUSP_ORDER, MAX_SAMPLES, BezierCurve, check_domain, comb_from_frame, frenet,
                                 normalized_points)
from cagd_wb.core.elements import Locator, PatchGrid, evaluate_patch_grid, evaluate_patches, evaluate_pieces
from cagd_wb.core.rational import curve_derivatives, surface_derivatives
from cagd_wb.core.validate import (MAX_DEGREE, as_array, as_count, as_degree, as_interval, as_order, as_points,
                                   as_real, as_weights, check_array_size, check_budget)
from cagd_wb.errors import DegreeError, DomainError, GeometryError, KnotVectorError

EPS = np.finfo(float).eps
#: Work bound of :meth:`BSplineCurve.elevate` in blossom steps (about 7 microseconds each, measured): a
#: 5-point cubic with one interior knot elevated by 10 costs 1.9e5 (1.8 s), by 14 about 8e5; by 15 it is refused.
MAX_ELEVATION_WORK = 1e6
#: Highest derivative order of a rational surface (the quotient rule of rational.py costs O(order^4)).
MAX_RATIONAL_ORDER = 20
#: Work bound of :meth:`BSplineCurve.refine` in copied control points (10^4 knots into a short curve: 1e8).
MAX_REFINE_WORK = 1e8


def validate_points(points, min_rows=1, name="points"):
    """Control points ``(n+1, dim)`` (:func:`cagd_wb.core.validate.as_points`)."""
    return as_points(points, name, min_rows=min_rows)


def validate_weights(weights, count, name="weights"):
    """Positive finite weights (:func:`cagd_wb.core.validate.as_weights`)."""
    return as_weights(weights, count, name)


# --- knot vectors ---------------------------------------------------------------------------------
def validate_knots(knots, degree, count, what="knots"):
    """Check a full knot vector for ``count`` control points of ``degree``; names the first fault."""
    degree = as_degree(degree, "degree", minimum=1)
    k = as_array(knots, what, finite=False)
    if k.ndim != 1:
        raise KnotVectorError(f"{what}: must be one-dimensional, got shape {k.shape}")
    if count < degree + 1:
        raise GeometryError(f"degree {degree} needs at least {degree + 1} control points, got {count}")
    if k.size != count + degree + 1:
        raise KnotVectorError(f"{what}: has {k.size} knots; {count} control points of degree {degree} "
                              f"need {count + degree + 1}")
    if not np.all(np.isfinite(k)):
        raise KnotVectorError(f"{what}: knot {int(np.argwhere(~np.isfinite(k))[0][0])} is not finite")
    dec = np.flatnonzero(np.diff(k) < 0)
    if dec.size:
        i = int(dec[0]) + 1
        raise KnotVectorError(f"{what}: decreases at index {i} ({k[i]:g} < {k[i - 1]:g})")
    if k[degree] >= k[count]:
        raise KnotVectorError(f"{what}: has an empty domain [t_{degree}, t_{count}]")
    # A knot of multiplicity > p+1 inside would break the curve into unrelated pieces.
    vals, mult = np.unique(k, return_counts=True)
    if np.any(mult > degree + 1):
        bad = vals[np.argmax(mult > degree + 1)]
        raise KnotVectorError(f"{what}: knot {bad:g} has multiplicity {mult.max()} > degree + 1 = {degree + 1}")
    return k


def clamped_knots(degree, count, interior=None, domain=(0.0, 1.0)):
    """Clamped knot vector (Bézier end conditions, §6.6) with uniform or given interior knots."""
    degree = as_degree(degree, "degree", minimum=1)
    count = as_count(count, "count", degree + 1, error=GeometryError)
    a, b = _domain(domain)
    if interior is not None:
        interior = as_array(interior, "interior", ndim=1)
    if interior is None:
        interior = np.linspace(a, b, count - degree + 1)[1:-1]
    return np.concatenate([np.full(degree + 1, a), np.asarray(interior, float), np.full(degree + 1, b)])


def _domain(domain, name="domain"):
    return as_interval(domain, name)


def find_span(knots, degree, u):
    """Index ``i`` with ``t_i <= u < t_(i+1)`` in ``[p, n]`` (the last span includes the domain's end)."""
    knots = np.asarray(knots)
    n = knots.size - degree - 2
    span = np.clip(np.searchsorted(knots, u, side="right") - 1, degree, n)
    # At the domain's end (and only there) the span found can be empty; take the last nonempty one.
    empty = knots[span] == knots[span + 1]
    if np.any(empty):
        back = np.clip(np.searchsorted(knots, u, side="left") - 1, degree, n)
        span = np.where(empty, back, span)
    return span


def basis_funs(knots, degree, span, u):
    """Nonzero basis functions ``N_(span-p..span),p(u)``, shape ``(len(u), p+1)`` (Cox-de Boor, §6.14.3)."""
    u = np.atleast_1d(np.asarray(u, dtype=float))
    span = np.atleast_1d(span)
    m = u.size
    n = np.zeros((m, degree + 1))
    n[:, 0] = 1.0
    left = np.empty((m, degree + 1))
    right = np.empty((m, degree + 1))
    for j in range(1, degree + 1):
        left[:, j] = u - knots[span + 1 - j]
        right[:, j] = knots[span + j] - u
        saved = np.zeros(m)
        for r in range(j):
            # N/denom could overflow on a tiny span; right/denom and left/denom lie in [0, 1].
            denom = right[:, r + 1] + left[:, j - r]
            nz = denom != 0
            a = np.divide(right[:, r + 1], denom, out=np.zeros(m), where=nz)
            b = np.divide(left[:, j - r], denom, out=np.zeros(m), where=nz)
            nr = n[:, r].copy()
            n[:, r] = saved + a * nr
            saved = b * nr
        n[:, j] = saved
    return n


def ders_basis_funs(knots, degree, span, u, k):
    """Basis functions and their derivatives up to order k: shape ``(k+1, len(u), p+1)``.

    The derivative of a B-spline basis function is a difference of lower-degree ones (§6.10); orders
    above the degree are zero (the array is allocated, so k is bounded by the memory limit).
    """
    k = as_order(k, "k")
    u = np.atleast_1d(np.asarray(u, dtype=float))
    check_array_size((k + 1, u.size, degree + 1), "ders_basis_funs")
    span = np.atleast_1d(span)
    m, p = u.size, degree
    ndu = np.zeros((p + 1, p + 1, m))
    ndu[0, 0] = 1.0
    left = np.empty((p + 1, m))
    right = np.empty((p + 1, m))
    for j in range(1, p + 1):
        left[j] = u - knots[span + 1 - j]
        right[j] = knots[span + j] - u
        saved = np.zeros(m)
        for r in range(j):
            ndu[j, r] = right[r + 1] + left[j - r]
            nz = ndu[j, r] != 0
            a = np.divide(right[r + 1], ndu[j, r], out=np.zeros(m), where=nz)
            b = np.divide(left[j - r], ndu[j, r], out=np.zeros(m), where=nz)
            ndu[r, j] = saved + a * ndu[r, j - 1]
            saved = b * ndu[r, j - 1]
        ndu[j, j] = saved
    ders = np.zeros((k + 1, m, p + 1))
    for j in range(p + 1):
        ders[0, :, j] = ndu[j, p]
    for r in range(p + 1):
        s1, s2 = 0, 1
        a = np.zeros((2, p + 1, m))
        a[0, 0] = 1.0
        for kk in range(1, min(k, p) + 1):
            d = np.zeros(m)
            rk, pk = r - kk, p - kk
            if r >= kk:
                a[s2, 0] = np.divide(a[s1, 0], ndu[pk + 1, rk], out=np.zeros(m), where=ndu[pk + 1, rk] != 0)
                d = a[s2, 0] * ndu[rk, pk]
            j1 = 1 if rk >= -1 else -rk
            j2 = kk - 1 if r - 1 <= pk else p - r
            for j in range(j1, j2 + 1):
                den = ndu[pk + 1, rk + j]
                a[s2, j] = np.divide(a[s1, j] - a[s1, j - 1], den, out=np.zeros(m), where=den != 0)
                d += a[s2, j] * ndu[rk + j, pk]
            if r <= pk:
                a[s2, kk] = np.divide(-a[s1, kk - 1], ndu[pk + 1, r], out=np.zeros(m), where=ndu[pk + 1, r] != 0)
                d += a[s2, kk] * ndu[r, pk]
            ders[kk, :, r] = d
            s1, s2 = s2, s1
    fac = float(p)
    for kk in range(1, k + 1):
        ders[kk] *= fac
        fac *= p - kk
    return ders


def basis_matrix(knots, degree, count, u, k=0):
    """Dense matrix of the k-th derivatives of all ``count`` basis functions at ``u``: ``(len(u), count)``."""
    k = as_order(k, "k")
    u = np.atleast_1d(np.asarray(u, dtype=float))
    check_array_size((u.size, count), "basis_matrix")
    if k > degree:
        return np.zeros((u.size, count))
    span = find_span(knots, degree, u)
    vals = ders_basis_funs(knots, degree, span, u, k)[k] if k else basis_funs(knots, degree, span, u)
    out = np.zeros((u.size, count))
    cols = span[:, None] - degree + np.arange(degree + 1)[None, :]
    np.put_along_axis(out, cols, vals, axis=1)
    return out


def knot_intervals(knots):
    """Knot-interval form (§6.13): the differences ``d_i = t_(i+1) - t_i``."""
    return np.diff(as_array(knots, "knots", ndim=1))


def knots_from_intervals(intervals, start=0.0):
    """The knot vector whose knot intervals are ``intervals`` (§6.13), starting at ``start``."""
    d = as_array(intervals, "intervals", ndim=1)
    if np.any(d < 0):
        raise KnotVectorError(f"intervals: knot interval {int(np.argmax(d < 0))} is negative")
    return as_real(start, "start") + np.concatenate([[0.0], np.cumsum(d)])


def _insert_homogeneous(knots, degree, ctrl, u, r):
    """Boehm knot insertion (§6.7) of ``u`` r times into homogeneous control points ``ctrl`` (any trailing shape)."""
    k = np.asarray(knots, dtype=float)
    p = degree
    for _ in range(r):
        s = int(np.sum(k == u))
        if s >= p:
            raise KnotVectorError(f"r: knot {u:g} already has multiplicity {s}; a B-spline of degree {p} "
                                  f"allows at most {p}")
        i = int(np.searchsorted(k, u, side="right") - 1)
        # New points Q_j = (1-a_j) P_(j-1) + a_j P_j, a_j = (u - t_j)/(t_(j+p) - t_j), j = i-p+1..i-s;
        # P_0..P_(i-p) and P_(i-s)..P_n are kept.
        j = np.arange(i - p + 1, i - s + 1)
        alpha = (u - k[j]) / (k[j + p] - k[j])
        alpha = alpha.reshape((-1,) + (1,) * (ctrl.ndim - 1))
        new = (1 - alpha) * ctrl[j - 1] + alpha * ctrl[j]
        ctrl = np.concatenate([ctrl[: i - p + 1], new, ctrl[i - s:]], axis=0)
        k = np.insert(k, i + 1, u)
    return k, ctrl


def widest_span(knots, degree, lo, hi):
    """The nonempty span of the domain overlapping [lo, hi] the most (the widest if none overlaps).

    Blossoms may be evaluated through any span a control point influences, but a short span makes the
    de Boor steps extrapolate with factors of (span width)^-1: the widest one is the stable choice.
    """
    k = np.asarray(knots)
    n = k.size - degree - 2
    s = np.arange(degree, n + 1)
    overlap = np.minimum(k[s + 1], hi) - np.maximum(k[s], lo)
    width = k[s + 1] - k[s]
    score = np.where(width > 0, np.where(overlap > 0, overlap, -1.0 / (1.0 + width)), -np.inf)
    return int(s[np.argmax(score)])


def _blossom_segment(knots, degree, ctrl, span, args):
    """Blossom (§6.11) of the polynomial segment on ``[t_span, t_(span+1)]`` at the p arguments ``args``.

    The de Boor recursion with a different argument on each level: level r uses ``args[r-1]``.
    """
    p = degree
    d = ctrl[span - p: span + 1].astype(float).copy()
    for r in range(1, p + 1):
        u = args[r - 1]
        for j in range(p, r - 1, -1):
            i = span - p + j
            den = knots[i + p - r + 1] - knots[i]
            a = 0.0 if den == 0 else (u - knots[i]) / den
            d[j] = (1 - a) * d[j - 1] + a * d[j]
    return d[p]


class BSplineCurve:
    """A B-spline curve (ch. 6) of degree p, any dimension, optionally rational.

    ``periodic=True`` marks a closed curve stored unclamped with its first p control points repeated at
    the end (so evaluation is the ordinary one); :meth:`periodic_from` builds one from distinct points.
    """

    def __init__(self, degree, knots, points, weights=None, periodic=False):
        p = as_points(points, "points", min_rows=2)
        self._degree = as_degree(degree, "degree", minimum=1)
        self._knots = validate_knots(knots, self._degree, p.shape[0])
        self._points = p
        self._weights = None if weights is None else as_weights(weights, p.shape[0], "weights")
        self._periodic = bool(periodic)
        if self._periodic:
            d = self._degree
            if not np.allclose(p[:d], p[-d:], rtol=0, atol=1e-12 * max(1.0, np.abs(p).max())):
                raise GeometryError("a periodic B-spline stores its first p control points again at the end")
        for a in (self._knots, self._points) + (() if self._weights is None else (self._weights,)):
            a.flags.writeable = False

    # --- values --------------------------------------------------------------------------------
    degree = property(lambda self: self._degree)
    knots = property(lambda self: self._knots)
    points = property(lambda self: self._points)
    weights = property(lambda self: self._weights, doc="The weights, or ``None`` when polynomial.")
    periodic = property(lambda self: self._periodic)
    is_rational = property(lambda self: self._weights is not None)
    dim = property(lambda self: self._points.shape[1])

    @property
    def domain(self):
        return float(self._knots[self._degree]), float(self._knots[self._points.shape[0]])

    def homogeneous(self):
        w = np.ones(self._points.shape[0]) if self._weights is None else self._weights
        return np.hstack([self._points * w[:, None], w[:, None]])

    def _from_h(self, degree, knots, h, periodic=False):
        if self._weights is None:
            return BSplineCurve(degree, knots, h[:, :-1], None, periodic)
        return BSplineCurve(degree, knots, h[:, :-1] / h[:, -1:], h[:, -1], periodic)

    @classmethod
    def periodic_from(cls, degree, points, weights=None, knots=None):
        """A closed periodic B-spline through the cyclic control polygon ``points`` (§6.5).

        ``knots`` are the ``len(points)+1`` knots of one period (uniform when omitted).
        """
        degree = as_degree(degree, "degree", minimum=1)
        p = as_points(points, "points", min_rows=degree + 1)
        m = p.shape[0]
        period = np.arange(m + 1, dtype=float) / m if knots is None else as_array(knots, "knots", ndim=1)
        if period.size != m + 1:
            raise KnotVectorError(f"knots: a periodic B-spline with {m} points needs {m + 1} knots per period")
        if weights is not None:
            weights = as_weights(weights, m, "weights")
        length = period[-1] - period[0]
        full = np.concatenate([period[0] - length + period[m - degree:m] - period[0],
                               period, period[-1] + period[1:degree + 1] - period[0]])
        pts = np.vstack([p, p[:degree]])
        w = None if weights is None else np.concatenate([weights, np.asarray(weights)[:degree]])
        return cls(degree, full, pts, w, periodic=True)

    # --- evaluation ----------------------------------------------------------------------------
    def _params(self, t):
        a, b = self.domain
        return check_domain(t, a, b)

    def evaluate(self, t):
        """Points at ``t`` (Cox-de Boor basis times control points): ``(len(t), dim)`` or ``(dim,)``."""
        return self._eval_ders(t, 0)[0]

    def _order(self, k):
        """Any order >= 0 for polynomial curves (above the degree: zero without work), at most
        MAX_DEGREE for rational ones (the quotient rule costs O(k^2))."""
        return as_order(k, "k", maximum=None if self._weights is None else MAX_DEGREE)

    def derivatives(self, t, k=1):
        """``[C, C', ..., C^(k)]`` at ``t``: shape ``(k+1, len(t), dim)``."""
        k = self._order(k)
        t = np.atleast_1d(self._params(t))
        check_array_size((k + 1, t.size, self.dim), "derivatives")
        if self._weights is None and k > self._degree:
            out = np.zeros((k + 1, t.size, self.dim))
            out[:self._degree + 1] = self._eval_ders(t, self._degree)
            return out
        return self._eval_ders(t, k)

    def _pieces(self):
        """``(breaks, rows, locator)``: the Bézier pieces' (homogeneous when rational) points, one row a span,
        and the span lookup table; cached on this immutable object."""
        cache = getattr(self, "_piece_cache", None)
        if cache is None:
            pieces = self.to_bezier()
            breaks = np.array([pc.interval[0] for pc in pieces] + [pieces[-1].interval[1]])
            rows = np.array([(pc.homogeneous() if self.is_rational else pc.points).ravel() for pc in pieces])
            cache = self._piece_cache = (breaks, rows, Locator(breaks))
        return cache

    def _eval_points(self, t):
        """Points through the cached Bézier pieces (:func:`cagd_wb.core.elements.evaluate_pieces`)."""
        return self._eval_ders(t, 0)[0]

    def _eval_ders(self, t, k):
        """``[C, C', ..., C^(k)]`` through the cached Bézier pieces: the Bernstein basis of the local parameter
        and its derivatives (hodograph rule, §2.7) times the piece's points; rational curves by the quotient
        rule on the homogeneous pieces. Equal to Cox-de Boor (§6.2) to rounding."""
        scalar = np.ndim(t) == 0
        u = np.atleast_1d(self._params(t)).ravel()
        breaks, rows, locator = self._pieces()
        nets = rows.reshape(rows.shape[0], self._degree + 1, -1)
        out = evaluate_pieces(breaks, nets, u, k, locator)
        if self._weights is not None:
            out = out[:, :, :-1] / out[0][None, :, -1:] if k == 0 else curve_derivatives(out)
        return out[:, 0] if scalar else out

    def derivative(self, t, k=1):
        """The k-th derivative at ``t`` (for rational curves by the quotient rule; zero above the degree)."""
        k = self._order(k)
        if self._weights is None and k > self._degree:
            u = self._params(t)
            return np.zeros(np.shape(u) + (self.dim,))
        d = self._eval_ders(t, k)
        return d[k]

    def _normalized(self):
        """``(curve, e, f)``: this curve with points ``(P - P_0) / 2**e`` and knots ``/ 2**f`` (exact scalings
        that leave the curvature times 2**e unchanged), cached."""
        cache = getattr(self, "_norm_cache", None)
        if cache is None:
            q, e = normalized_points(self._points)
            a, b = self.domain
            f = int(np.frexp(max(abs(a), abs(b), b - a))[1])
            c = BSplineCurve(self._degree, np.ldexp(self._knots, -f), q, self._weights, self._periodic)
            cache = self._norm_cache = (c, e, f)
        return cache

    def frame(self, t):
        """``(T, N, kappa)`` by the rule of :func:`cagd_wb.core.bezier.frenet` (cusps and zero legs included;
        at the domain's end the limit from the left), invariant under scaling of the curve."""
        u = np.atleast_1d(self._params(t))
        c, e, f = self._normalized()
        s = np.ldexp(u, -f)
        p = self._degree
        d = c._eval_ders(s, 2)[1:]
        span = find_span(c.knots, p, s)
        width = c.knots[span + 1] - c.knots[span]
        wmin = 1.0 if self._weights is None else float(self._weights.min())

        def vanish(k):
            # Rounding of a k-th derivative: a few (p+1) eps of the largest the span's basis allows. On a
            # span so short that this overflows, only exact zeros count (never every row a cusp).
            v = np.array([8 * (p + 1) * EPS * math.perm(p, j) * 2.0 ** j / wmin / width ** j
                          if j <= p else 0.0 * width for j in range(1, k + 1)])
            return np.where(np.isfinite(v), v, 0.0)
        side = np.where(u >= self.domain[1], -1, 1)
        with np.errstate(over="ignore"):
            v2 = vanish(2)
        tan, nrm, kap = frenet(d, v2, side)
        cusp = np.linalg.norm(d[0], axis=1) <= v2[0]
        if cusp.any():
            k = max(2, min(p, MAX_CUSP_ORDER))
            dc = c.derivatives(s[cusp], k)[1:]
            with np.errstate(over="ignore"):
                vk = vanish(k)[:, cusp]
            tan[cusp], nrm[cusp], kap[cusp] = frenet(dc, vk, side[cusp])
        kap = np.ldexp(kap, -e)
        if np.ndim(t) == 0:
            return tan[0], nrm[0], kap[0]
        return tan, nrm, kap

    def curvature(self, t):
        """Curvature (signed for planar curves), as for Bézier curves (§2.9.3): scale invariant, and at
        cusps the limit of :func:`cagd_wb.core.bezier.frenet` (never NaN)."""
        return self.frame(t)[2]

    def normal(self, t):
        """Unit normals by the rule of :func:`cagd_wb.core.bezier.frenet` (planar: the tangent turned left)."""
        return self.frame(t)[1]

    def curvature_comb(self, teeth=50, length=1.0, t=None):
        """Curvature-comb samples (§2.11): ``(base_points, tips, curvature)`` (zero teeth at cusps)."""
        a, b = self.domain
        length = as_real(length, "length")
        if t is None:
            t = np.linspace(a, b, as_count(teeth, "teeth", 1, MAX_SAMPLES))
        else:
            t = np.atleast_1d(self._params(t))
            as_count(t.size, "t (its length)", 0, MAX_SAMPLES)
        tan, nrm, kap = self.frame(t)
        return comb_from_frame(self.evaluate(t), nrm, kap, length)

    def blossom(self, args, span=None):
        """Polar value ``f(args)`` (§6.1, §6.11) of the segment on span ``span`` (the first span by default)."""
        args = list(np.atleast_1d(as_array(args, "args")).ravel())
        if len(args) != self._degree:
            raise DegreeError(f"args: the blossom of degree {self._degree} takes {self._degree} arguments, "
                              f"got {len(args)}")
        n = self._points.shape[0] - 1
        span = self._degree if span is None else as_count(span, "span", self._degree, n, error=KnotVectorError)
        ctrl = self._points if self._weights is None else self.homogeneous()
        v = _blossom_segment(self._knots, self._degree, ctrl, span, args)
        return v if self._weights is None else v[:-1] / v[-1]

    # --- knot operations -----------------------------------------------------------------------
    def insert_knot(self, u, r=1):
        """Insert knot ``u`` r times (Boehm, §6.7): the same curve, r more control points."""
        a, b = self.domain
        u = float(check_domain(as_real(u, "u", error=DomainError), a, b, "u"))
        r = as_count(r, "r", 0, error=KnotVectorError)  # too many: the multiplicity check stops it
        k, h = _insert_homogeneous(self._knots, self._degree, self.homogeneous(), u, r)
        return self._from_h(self._degree, k, h)

    def refine(self, new_knots):
        """Knot refinement (§6.7): insert every knot of ``new_knots`` (a sorted list, repeats allowed)."""
        k, h = self._knots, self.homogeneous()
        new = np.atleast_1d(check_domain(new_knots, *self.domain, what="new_knots")).ravel()
        check_array_size((new.size + h.shape[0], h.shape[1]), "refine")
        # One Boehm insertion copies the knots and points: m insertions cost about m (n + m) copies.
        check_budget(float(new.size) * (new.size + h.shape[0]), MAX_REFINE_WORK, "new_knots", unit="point copies")
        for u in np.sort(new):
            k, h = _insert_homogeneous(k, self._degree, h, float(u), 1)
        return self._from_h(self._degree, k, h)

    def to_bezier(self):
        """Bézier extraction (§6.3): one :class:`BezierCurve` per nonempty knot span, on its own interval."""
        p = self._degree
        k, h = self._knots, self.homogeneous()
        a, b = self.domain
        for u in np.unique(k[(k > a) & (k < b)]):
            s = int(np.sum(k == u))
            if s < p:
                k, h = _insert_homogeneous(k, p, h, float(u), p - s)
        # Clamp the ends too (unclamped and periodic curves): insert a and b up to multiplicity p.
        for u in (a, b):
            s = int(np.sum(k == u))
            if s < p:
                k, h = _insert_homogeneous(k, p, h, float(u), p - s)
        pieces = []
        breaks = np.unique(k[(k >= a) & (k <= b)])
        for lo, hi in zip(breaks[:-1], breaks[1:]):
            # With every knot of multiplicity p, the span's p+1 control points are its Bézier points.
            span = int(np.searchsorted(k, lo, side="right") - 1)
            seg = h[span - p: span + 1]
            pieces.append(BezierCurve.from_homogeneous(seg, (float(lo), float(hi)), self.is_rational))
        return pieces

    def elevate(self, r=1):
        """Degree elevation by r (§6.13.5) through blossoms: every distinct knot gains multiplicity r.

        The elevated blossom is the average of the original blossom over the ways of dropping r of its
        p+r arguments; applied once per degree step. ``degree + r <= MAX_DEGREE`` and the estimated
        blossom steps at most ``MAX_ELEVATION_WORK`` (a ResourceError names r otherwise).
        """
        r = as_order(r, "r", maximum=MAX_DEGREE - self._degree)
        distinct = np.unique(self._knots).size
        count, work = self._points.shape[0], 0.0
        for j in range(r):
            p = self._degree + j
            count += distinct
            work += count * (p + 1) * p * p
            check_budget(work, MAX_ELEVATION_WORK, f"r: elevating by {r}", unit="blossom steps")
        curve = self
        for _ in range(r):
            curve = curve._elevate_once()
        return curve

    def _elevate_once(self):
        p, k = self._degree, self._knots
        vals, mult = np.unique(k, return_counts=True)
        nk = np.repeat(vals, mult + 1)
        a, b = self.domain
        # Keep exactly p+1 knots up to the last copy of a and from the first copy of b: more (an
        # unclamped curve's doubled outer knots) would add control points whose basis functions miss
        # the domain, defined only by extrapolating a piece.
        last_a = int(np.flatnonzero(nk == a)[-1])
        first_b = int(np.flatnonzero(nk == b)[0])
        nk = nk[last_a - (p + 1): first_b + p + 2]
        count = nk.size - (p + 1) - 1
        h = self.homogeneous()
        out = np.empty((count, h.shape[1]))
        for j in range(count):
            args = nk[j + 1: j + p + 2]
            # Any span of the new basis function's support [nk_j, nk_(j+p+2)] serves; take the widest.
            span = widest_span(k, p, nk[j], nk[j + p + 2])
            acc = np.zeros(h.shape[1])
            for i in range(p + 1):
                acc += _blossom_segment(k, p, h, span, np.delete(args, i))
            out[j] = acc / (p + 1)
        return self._from_h(p + 1, nk, out)

    def hodograph(self):
        """The derivative of a polynomial B-spline (§6.10): degree p-1, points p(P_(i+1)-P_i)/(t_(i+p+1)-t_(i+1))."""
        if self._weights is not None:
            raise GeometryError("the hodograph of a rational B-spline is not a B-spline of degree p-1")
        p, k = self._degree, self._knots
        if p < 2:
            raise DegreeError("the hodograph of a degree-1 B-spline is piecewise constant (degree 0)")
        den = k[p + 1: k.size - 1] - k[1: k.size - p - 1]
        diff = np.diff(self._points, axis=0)
        q = np.where(den[:, None] > 0, p * diff / np.where(den[:, None] > 0, den[:, None], 1.0), 0.0)
        return BSplineCurve(p - 1, k[1:-1], q)

    def knot_intervals(self):
        """Knot intervals ``d_i = t_(i+1) - t_i`` (§6.13)."""
        return knot_intervals(self._knots)

    @classmethod
    def from_knot_intervals(cls, degree, intervals, points, weights=None, start=0.0):
        """A B-spline given in knot-interval form (§6.13)."""
        return cls(degree, knots_from_intervals(intervals, start), points, weights)

    @classmethod
    def from_bezier(cls, curve):
        """A Bézier curve as a clamped B-spline on the same interval."""
        if not isinstance(curve, BezierCurve):
            raise GeometryError(f"curve: expected a BezierCurve, got {type(curve).__name__}")
        a, b = curve.interval
        k = np.concatenate([np.full(curve.degree + 1, a), np.full(curve.degree + 1, b)])
        return cls(curve.degree, k, curve.points, curve.weights)

    def transform(self, matrix, offset=None):
        """Affine image ``A P + b`` applied to the control points."""
        a = as_points(matrix, "matrix")
        if a.shape[1] != self.dim:
            raise GeometryError(f"matrix: must have {self.dim} columns, got shape {a.shape}")
        b = np.zeros(a.shape[0]) if offset is None else as_array(offset, "offset", ndim=1)
        if b.shape != (a.shape[0],):
            raise GeometryError(f"offset: must have shape ({a.shape[0]},), got {b.shape}")
        return BSplineCurve(self._degree, self._knots, self._points @ a.T + b, self._weights, self._periodic)

    def remove_knot(self, u, num=1, tol=None):
        """This curve with the interior knot ``u`` removed ``num`` times, within ``tol`` (§11.1 example 4).

        ``tol=None``: only exact removals (to rounding). Raises :class:`KnotVectorError` when fewer copies can
        go; :func:`cagd_wb.core.knot_removal.remove_knot` returns the partial result and the proven bound.
        """
        from cagd_wb.core import knot_removal  # knot_removal builds on this module
        return knot_removal.require_removed(knot_removal.remove_knot(self, u, num, tol), num, u, tol)


class BSplineSurface:
    """A tensor-product B-spline surface (§15.6), optionally rational; points ``(nu, nv, dim)``."""

    def __init__(self, degree_u, degree_v, knots_u, knots_v, points, weights=None,
                 periodic_u=False, periodic_v=False):
        p = as_array(points, "points", finite=False)
        if p.ndim != 3 or min(p.shape) < 1:
            raise GeometryError(f"points: surface control points must have shape (nu, nv, dim), got {p.shape}")
        if not np.all(np.isfinite(p)):
            i, j = np.argwhere(~np.isfinite(p).all(axis=2))[0]
            raise GeometryError(f"points: control point ({i}, {j}) is not finite (non-finite coordinate)")
        self._pu = as_degree(degree_u, "degree_u", minimum=1)
        self._pv = as_degree(degree_v, "degree_v", minimum=1)
        self._ku = validate_knots(knots_u, self._pu, p.shape[0], "knots_u")
        self._kv = validate_knots(knots_v, self._pv, p.shape[1], "knots_v")
        self._points = p
        self._weights = None if weights is None else as_weights(weights, p.shape[:2], "weights")
        self._periodic = (bool(periodic_u), bool(periodic_v))
        for a in (self._ku, self._kv, self._points) + (() if self._weights is None else (self._weights,)):
            a.flags.writeable = False

    degree_u = property(lambda self: self._pu)
    degree_v = property(lambda self: self._pv)
    knots_u = property(lambda self: self._ku)
    knots_v = property(lambda self: self._kv)
    points = property(lambda self: self._points)
    weights = property(lambda self: self._weights)
    is_rational = property(lambda self: self._weights is not None)
    periodic_u = property(lambda self: self._periodic[0])
    periodic_v = property(lambda self: self._periodic[1])
    dim = property(lambda self: self._points.shape[2])

    @property
    def domain(self):
        nu, nv = self._points.shape[:2]
        return ((float(self._ku[self._pu]), float(self._ku[nu])), (float(self._kv[self._pv]), float(self._kv[nv])))

    def homogeneous(self):
        w = np.ones(self._points.shape[:2]) if self._weights is None else self._weights
        return np.concatenate([self._points * w[..., None], w[..., None]], axis=2)

    def _ctrl(self):
        return self._points if self._weights is None else self.homogeneous()

    def _uv(self, u, v):
        (a, b), (c, d) = self.domain
        u = np.atleast_1d(check_domain(u, a, b, "u"))
        v = np.atleast_1d(check_domain(v, c, d, "v"))
        if u.shape != v.shape:
            raise GeometryError(f"v: u and v must have equal lengths, got {u.shape} and {v.shape}")
        return u.ravel(), v.ravel()

    def _patches(self):
        """Bézier patches of every span pair, cached on this immutable object (§6.3 on both directions).

        Returns ``(grid, nets)``: the :class:`~cagd_wb.core.elements.PatchGrid` of the span breaks and the
        nets ``(patches, p+1, q+1, d)``, homogeneous when rational (``d = dim + 1``), patch ``(i, j)`` being
        number ``i * (spans in v) + j``.
        """
        cache = getattr(self, "_patch_cache", None)
        if cache is None:
            pieces = self.to_bezier()
            bu = np.unique([p[0][0] for p in pieces] + [pieces[-1][0][1]])
            bv = np.unique([p[1][0] for p in pieces] + [pieces[-1][1][1]])
            d = self._ctrl().shape[2]
            nets = np.empty((bu.size - 1, bv.size - 1, self._pu + 1, self._pv + 1, d))
            for (u0, _), (v0, _), h in pieces:
                i = int(np.searchsorted(bu, u0))
                j = int(np.searchsorted(bv, v0))
                nets[i, j] = h if self._weights is not None else h[..., :-1]
            cache = (PatchGrid((self._pu, self._pv), bu, bv), nets.reshape((-1,) + nets.shape[2:]))
            self._patch_cache = cache
        return cache

    def _patch_ders(self, u, v, order, chunk=1 << 18):
        """Homogeneous (or Cartesian, when polynomial) partials ``(order+1, order+1, N, d)`` through the
        patches, in chunks of ``chunk`` points so that memory stays flat for any N."""
        grid, nets = self._patches()
        # polynomial partials of order above p + q vanish: compute only up to there
        eff = order if self._weights is not None else min(order, self._pu + self._pv)
        out = np.zeros((order + 1, order + 1, u.size, nets.shape[-1]))
        for s in range(0, u.size, chunk):
            out[:eff + 1, :eff + 1, s:s + chunk] = evaluate_patches(grid, nets, u[s:s + chunk], v[s:s + chunk], eff)
        return out

    def evaluate(self, u, v):
        """Points at the pairs ``(u[i], v[i])``: shape ``(N, dim)`` (or ``(dim,)`` for scalars).

        Each point is evaluated on the Bézier patch of its span pair: the tensor Bernstein basis of the local
        parameters times that patch's net (:func:`cagd_wb.core.elements.evaluate_patches`), equal to
        Cox-de Boor to rounding; rational surfaces divide by the weight (§15.2).
        """
        scalar = np.ndim(u) == 0 and np.ndim(v) == 0
        u, v = self._uv(u, v)
        check_array_size((u.size, self._ctrl().shape[2]), "evaluate")
        out = self._patch_ders(u, v, 0)[0, 0]
        if self._weights is not None:
            out = out[:, :-1] / out[:, -1:]
        return out[0] if scalar else out

    def evaluate_grid(self, u, v):
        """Points on the grid ``u x v``: shape ``(len(u), len(v), dim)``.

        Through the Bézier patches with the tensor structure (:func:`cagd_wb.core.elements.evaluate_patch_grid`):
        the u-contraction once per u value and patch row, then one matrix product per patch column.
        """
        (a, b), (c, d) = self.domain
        u = np.atleast_1d(check_domain(u, a, b, "u")).ravel()
        v = np.atleast_1d(check_domain(v, c, d, "v")).ravel()
        check_array_size((u.size, v.size, self._ctrl().shape[2]), "evaluate_grid")
        grid, nets = self._patches()
        pts = evaluate_patch_grid(grid, nets, u, v, 0, rational=self._weights is not None)[0]
        return np.moveaxis(pts, 0, -1)

    def derivatives(self, u, v, order=1):
        """Partial derivatives ``D[k, l] = d^(k+l) S / du^k dv^l`` for ``k + l <= order``.

        Shape ``(order+1, order+1, N, dim)``; entries with ``k + l > order`` are zero. Through the Bézier
        patches (hodograph rule, §2.7, in each direction); rational surfaces by the quotient rule. ``order`` is
        at most MAX_DEGREE (``MAX_RATIONAL_ORDER`` = 20 for rational surfaces, whose quotient rule costs
        O(order^4)), and the result must fit the memory limit.
        """
        order = as_order(order, "order", maximum=MAX_DEGREE if self._weights is None else MAX_RATIONAL_ORDER)
        u, v = self._uv(u, v)
        check_array_size((order + 1, order + 1, u.size, self._ctrl().shape[2]), "derivatives")
        out = self._patch_ders(u, v, order)
        if self._weights is not None:
            out = surface_derivatives(out)
        return out

    def normal(self, u, v):
        """Unit normals ``S_u x S_v / |S_u x S_v|`` (§15.3), 3-D surfaces; see :func:`unit_normals`."""
        if self.dim != 3:
            raise GeometryError(f"points: normals need a 3-D surface, got dimension {self.dim}")
        d = self.derivatives(u, v, 1)
        return unit_normals(d[1, 0], d[0, 1])

    def insert_knot_u(self, u, r=1):
        """Insert a u knot r times (Boehm on every column)."""
        u = float(check_domain(as_real(u, "u", error=DomainError), *self.domain[0], "u"))
        r = as_count(r, "r", 0, error=KnotVectorError)
        k, h = _insert_homogeneous(self._ku, self._pu, self.homogeneous(), u, r)
        return self._from_h(k, self._kv, h)

    def insert_knot_v(self, v, r=1):
        """Insert a v knot r times (Boehm on every row)."""
        v = float(check_domain(as_real(v, "v", error=DomainError), *self.domain[1], "v"))
        r = as_count(r, "r", 0, error=KnotVectorError)
        k, h = _insert_homogeneous(self._kv, self._pv, np.swapaxes(self.homogeneous(), 0, 1), v, r)
        return self._from_h(self._ku, k, np.swapaxes(h, 0, 1))

    def _from_h(self, ku, kv, h):
        if self._weights is None:
            return BSplineSurface(self._pu, self._pv, ku, kv, h[..., :-1])
        return BSplineSurface(self._pu, self._pv, ku, kv, h[..., :-1] / h[..., -1:], h[..., -1])

    def to_bezier(self):
        """Bézier extraction: ``[((u0, u1), (v0, v1), homogeneous points (p+1, q+1, dim+1))]`` per nonempty patch."""
        surf = self
        (a, b), (c, d) = self.domain
        for kn, p, ins, lo, hi in ((self._ku, self._pu, "insert_knot_u", a, b),
                                   (self._kv, self._pv, "insert_knot_v", c, d)):
            for x in np.unique(kn[(kn >= lo) & (kn <= hi)]):
                cur = surf._ku if ins == "insert_knot_u" else surf._kv
                s = int(np.sum(cur == x))
                if s < p:
                    surf = getattr(surf, ins)(float(x), p - s)
        h = surf.homogeneous()
        patches = []
        bu = np.unique(surf._ku[(surf._ku >= a) & (surf._ku <= b)])
        bv = np.unique(surf._kv[(surf._kv >= c) & (surf._kv <= d)])
        for u0, u1 in zip(bu[:-1], bu[1:]):
            iu = int(np.searchsorted(surf._ku, u0, side="right") - 1)
            for v0, v1 in zip(bv[:-1], bv[1:]):
                iv = int(np.searchsorted(surf._kv, v0, side="right") - 1)
                patches.append(((float(u0), float(u1)), (float(v0), float(v1)),
                                h[iu - self._pu: iu + 1, iv - self._pv: iv + 1].copy()))
        return patches


    def remove_knot_u(self, u, num=1, tol=None):
        """This surface with the interior u knot ``u`` removed ``num`` times within ``tol`` (§11.1 example 4)."""
        from cagd_wb.core import knot_removal  # knot_removal builds on this module
        return knot_removal.require_removed(knot_removal.remove_knot_u(self, u, num, tol), num, u, tol)

    def remove_knot_v(self, v, num=1, tol=None):
        """This surface with the interior v knot ``v`` removed ``num`` times within ``tol`` (§11.1 example 4)."""
        from cagd_wb.core import knot_removal  # knot_removal builds on this module
        return knot_removal.require_removed(knot_removal.remove_knot_v(self, v, num, tol), num, v, tol, "v")

    def curvatures(self, u, v):
        """``(K, H, k1, k2)``: Gaussian, mean and principal (``k1 >= k2``) curvatures at ``(u[i], v[i])`` (§15.9).

        Delegates to :func:`cagd_wb.core.surface_curvature.surface_curvatures`; 3-D surfaces only.
        """
        from cagd_wb.core import surface_curvature  # surface_curvature builds on this module
        if self.dim != 3:
            raise GeometryError(f"curvatures: the surface must be 3-D, it has dimension {self.dim}")
        return surface_curvature.surface_curvatures(self, u, v)


def unit_normals(su, sv):
    """``S_u x S_v`` normalized, row by row, scaled before the product (no overflow or underflow at 1e+-300).

    Where the cross product vanishes (a degenerate corner or a collapsed edge) the normal is undefined and
    the zero vector is returned, never NaN.
    """
    su, sv = np.atleast_2d(su), np.atleast_2d(sv)
    a = np.ldexp(su, -np.frexp(np.abs(su).max(axis=1))[1][:, None])
    b = np.ldexp(sv, -np.frexp(np.abs(sv).max(axis=1))[1][:, None])
    n = np.cross(a, b)
    n = np.ldexp(n, -np.frexp(np.abs(n).max(axis=1))[1][:, None])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return np.where(length > 0, n / np.where(length > 0, length, 1.0), 0.0)

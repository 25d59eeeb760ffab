"""B-spline curves and surfaces, polynomial and rational (seed ch. 6, §15.6).

This module holds :class:`BSplineCurve`; the surface is in :mod:`cagd_wb.core.bspline_surface` and the knot
and basis layer in :mod:`cagd_wb.core.knots`, both re-exported here (their public names import from
``cagd_wb.core.bspline`` as before).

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

from cagd_wb.core.bezier import (
    MAX_CUSP_ORDER,
    MAX_SAMPLES,
    BezierCurve,
    check_domain,
    comb_from_frame,
    frenet,
    normalized_points,
)
from cagd_wb.core.bspline_surface import MAX_RATIONAL_ORDER, BSplineSurface, unit_normals
from cagd_wb.core.elements import Locator, evaluate_pieces
from cagd_wb.core.knots import (
    EPS,
    basis_funs,
    basis_matrix,
    blossom_segment,
    clamped_knots,
    ders_basis_funs,
    find_span,
    insert_homogeneous,
    knot_intervals,
    knots_from_intervals,
    validate_knots,
    validate_points,
    validate_weights,
    widest_span,
)
from cagd_wb.core.rational import curve_derivatives
from cagd_wb.core.validate import (
    MAX_DEGREE,
    as_array,
    as_count,
    as_degree,
    as_order,
    as_points,
    as_real,
    as_weights,
    check_array_size,
    check_budget,
)
from cagd_wb.errors import DegreeError, DomainError, GeometryError, KnotVectorError

__all__ = ["BSplineCurve", "BSplineSurface", "EPS", "MAX_ELEVATION_WORK", "MAX_RATIONAL_ORDER", "MAX_REFINE_WORK",
           "basis_funs", "basis_matrix", "clamped_knots", "ders_basis_funs", "find_span", "knot_intervals",
           "knots_from_intervals", "unit_normals", "validate_knots", "validate_points", "validate_weights",
           "widest_span"]

#: Work bound of :meth:`BSplineCurve.elevate` in blossom steps (about 7 microseconds each, measured): a
#: 5-point cubic with one interior knot elevated by 10 costs 1.9e5 (1.8 s), by 14 about 8e5; by 15 it is refused.
MAX_ELEVATION_WORK = 1e6
#: Work bound of :meth:`BSplineCurve.refine` in copied control points (10^4 knots into a short curve: 1e8).
MAX_REFINE_WORK = 1e8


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
        v = blossom_segment(self._knots, self._degree, ctrl, span, args)
        return v if self._weights is None else v[:-1] / v[-1]

    # --- knot operations -----------------------------------------------------------------------
    def insert_knot(self, u, r=1):
        """Insert knot ``u`` r times (Boehm, §6.7): the same curve, r more control points."""
        a, b = self.domain
        u = float(check_domain(as_real(u, "u", error=DomainError), a, b, "u"))
        r = as_count(r, "r", 0, error=KnotVectorError)  # too many: the multiplicity check stops it
        k, h = insert_homogeneous(self._knots, self._degree, self.homogeneous(), u, r)
        return self._from_h(self._degree, k, h)

    def refine(self, new_knots):
        """Knot refinement (§6.7): insert every knot of ``new_knots`` (a sorted list, repeats allowed)."""
        k, h = self._knots, self.homogeneous()
        new = np.atleast_1d(check_domain(new_knots, *self.domain, what="new_knots")).ravel()
        check_array_size((new.size + h.shape[0], h.shape[1]), "refine")
        # One Boehm insertion copies the knots and points: m insertions cost about m (n + m) copies.
        check_budget(float(new.size) * (new.size + h.shape[0]), MAX_REFINE_WORK, "new_knots", unit="point copies")
        for u in np.sort(new):
            k, h = insert_homogeneous(k, self._degree, h, float(u), 1)
        return self._from_h(self._degree, k, h)

    def to_bezier(self):
        """Bézier extraction (§6.3): one :class:`BezierCurve` per nonempty knot span, on its own interval."""
        p = self._degree
        k, h = self._knots, self.homogeneous()
        a, b = self.domain
        for u in np.unique(k[(k > a) & (k < b)]):
            s = int(np.sum(k == u))
            if s < p:
                k, h = insert_homogeneous(k, p, h, float(u), p - s)
        # Clamp the ends too (unclamped and periodic curves): insert a and b up to multiplicity p.
        for u in (a, b):
            s = int(np.sum(k == u))
            if s < p:
                k, h = insert_homogeneous(k, p, h, float(u), p - s)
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
                acc += blossom_segment(k, p, h, span, np.delete(args, i))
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



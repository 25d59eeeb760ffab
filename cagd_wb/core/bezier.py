"""Bézier curves, polynomial and rational, in any dimension (seed ch. 2).

``BezierCurve(points, weights=None, interval=(0, 1))`` is the curve ``P_[t0,t1](t)`` of (2.3), or its
rational form (§2.9) when weights are given. Rational work happens in homogeneous coordinates
``(w P, w)`` so that one code path serves both. Objects are immutable values.

Every public entry validates its arguments through :mod:`cagd_wb.core.validate` and raises a
:mod:`cagd_wb.errors` exception that names the argument. Curvature, tangents and normals follow one rule,
:func:`frenet` (also at cusps and zero-length legs); see docs/kernel.md.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.frenet import (MAX_CUSP_ORDER, comb_from_derivatives, comb_from_frame,  # noqa: F401 (re-exported)
                                 curvature_from_derivatives, curvature_vector, frenet)
from cagd_wb.core.rational import curve_derivatives
from cagd_wb.core.validate import (MAX_DEGREE, as_count, as_interval, as_order, as_params, as_points, as_real,
                                   as_tolerance, as_weights, check_array_size)
from cagd_wb.errors import ConvergenceError, DegreeError, DomainError, GeometryError

#: Relative slack on the parameter domain: parameters this close outside it are clamped, not refused.
DOMAIN_SLACK = 1e-12
EPS = np.finfo(float).eps
#: Most comb teeth / samples one call computes (a comb of 1e7 teeth took 2.8 GB).
MAX_SAMPLES = 1_000_000
#: Largest number of quadrature panels :func:`adaptive_length` refines at once (its work bound).
MAX_PANELS = 4096
#: Smallest relative tolerance of :func:`adaptive_length`: the panel sums carry a few roundings each and
#: the error estimate compares two of them, so 16 eps is what double precision can certify.
LENGTH_TOL_FLOOR = 16 * EPS


def validate_points(points, min_rows=1, name="points"):
    """Control points ``(n+1, dim)``: :func:`cagd_wb.core.validate.as_points` (kept for old callers)."""
    return as_points(points, name, min_rows=min_rows)


def validate_weights(weights, count, name="weights"):
    """Positive finite weights ``(count,)``: :func:`cagd_wb.core.validate.as_weights` (kept for old callers)."""
    return as_weights(weights, count, name)


def check_domain(t, lo, hi, what="t"):
    """Clamp parameters within ``DOMAIN_SLACK`` of ``[lo, hi]``; raise :class:`DomainError` further out."""
    a, scalar = as_params(t, what)
    t = a[0] if scalar else a
    slack = DOMAIN_SLACK * max(1.0, abs(hi - lo), abs(lo), abs(hi))
    t_min, t_max = (t.min(), t.max()) if np.size(t) else (lo, hi)
    if t_min < lo - slack or t_max > hi + slack:
        bad = t[(t < lo - slack) | (t > hi + slack)].ravel()[0]
        raise DomainError(f"{what}: parameter {bad:.17g} is outside the domain [{lo:g}, {hi:g}]")
    # clip (a copy as large as t) only when some parameter lies in the slack: the common case allocates nothing
    return np.clip(t, lo, hi) if (t_min < lo or t_max > hi) else t


def _interval(interval, name="interval"):
    """A parameter interval ``(t0, t1)`` of finite numbers with t0 < t1."""
    return as_interval(interval, name)


def _end(end):
    """``end`` is 0 (the start) or 1 (the end)."""
    return as_count(end, "end", 0, 1, error=DomainError)


def _exponent(x):
    """``e`` with ``max|x| / 2**e`` in [0.5, 1) (0 for an all-zero x): scaling by 2**-e is exact."""
    m = float(np.max(np.abs(x))) if np.size(x) else 0.0
    return int(np.frexp(m)[1]) if m > 0 else 0


def normalized_points(points):
    """``(Q, e)`` with ``Q = (P - P_0) / 2**e`` of size about 1 (both steps exact up to the one rounding of
    the differences). Curvature is translation invariant and scales as 1/size: ``kappa_P = kappa_Q / 2**e``,
    so computing it on Q avoids the overflow and underflow of ``|P'|^3`` for curves of size 1e-300 or 1e300.
    """
    p = np.asarray(points, dtype=float)
    e0 = _exponent(p)
    q = np.ldexp(p, -e0)
    q = q - q[0]
    e1 = _exponent(q)
    return np.ldexp(q, -e1), e0 + e1


class BezierCurve:
    """A Bézier curve ``P_[t0,t1](t) = sum B_i^n(u) P_i`` with ``u = (t-t0)/(t1-t0)`` (2.2), (2.3).

    With ``weights`` it is the rational curve of §2.9; weights must be positive.
    """

    def __init__(self, points, weights=None, interval=(0.0, 1.0)):
        p = as_points(points, "points", min_rows=2)
        if p.shape[0] - 1 > MAX_DEGREE:
            raise DegreeError(f"points: degree {p.shape[0] - 1} is above MAX_DEGREE = {MAX_DEGREE}")
        self._points = p
        self._weights = None if weights is None else as_weights(weights, p.shape[0], "weights")
        self._interval = _interval(interval)
        self._points.flags.writeable = False
        if self._weights is not None:
            self._weights.flags.writeable = False

    # --- values --------------------------------------------------------------------------------
    @property
    def points(self):
        return self._points

    @property
    def weights(self):
        """The weights, or ``None`` for a polynomial curve."""
        return self._weights

    @property
    def is_rational(self):
        return self._weights is not None

    @property
    def degree(self):
        return self._points.shape[0] - 1

    @property
    def dim(self):
        return self._points.shape[1]

    @property
    def interval(self):
        return self._interval

    def homogeneous(self):
        """Homogeneous control points ``(w P, w)``, shape ``(n+1, dim+1)``."""
        return bn.homogeneous(self._points, self._weights)

    @classmethod
    def from_homogeneous(cls, h, interval=(0.0, 1.0), rational=True):
        h = as_points(h, "h", min_rows=2)
        if h.shape[1] < 2:
            raise GeometryError(f"h: homogeneous points need at least 2 coordinates, got shape {h.shape}")
        if not rational:
            return cls(h[:, :-1], interval=interval)
        return cls(bn.project(h), h[:, -1], interval=interval)

    def _local(self, t, extrapolate):
        t0, t1 = self._interval
        if extrapolate:
            a, scalar = as_params(t, "t")
            t = a[0] if scalar else a
        else:
            t = check_domain(t, t0, t1)
        return (t - t0) / (t1 - t0)

    # --- evaluation ----------------------------------------------------------------------------
    def evaluate(self, t, extrapolate=False):
        """Points at parameters ``t``: shape ``(len(t), dim)``, or ``(dim,)`` for a scalar t."""
        u = self._local(t, extrapolate)
        if self._weights is None:
            return bn.evaluate(self._points, u)
        return bn.project(bn.evaluate(self.homogeneous(), u))

    def _order(self, k):
        """A derivative order: any integer >= 0 for polynomial curves (orders above the degree are zero
        and cost nothing), at most MAX_DEGREE for rational ones (the quotient rule costs O(k^2))."""
        return as_order(k, "k", maximum=None if self._weights is None else MAX_DEGREE)

    def derivatives(self, t, k=1, extrapolate=False):
        """``[P, P', ..., P^(k)]`` at ``t``, shape ``(k+1, len(t), dim)`` (quotient rule for rational curves)."""
        k = self._order(k)
        u = np.atleast_1d(self._local(t, extrapolate))
        check_array_size((k + 1, u.size, self.dim), "derivatives")
        scale = 1.0 / (self._interval[1] - self._interval[0])
        ctrl = self._points if self._weights is None else self.homogeneous()
        top = min(k, self.degree) if self._weights is None else k
        ders = np.zeros((k + 1, u.size, ctrl.shape[1]))
        for j in range(top + 1):
            ders[j] = bn.evaluate(bn.hodograph(ctrl, j), u) * scale ** j
        ders = ders if self._weights is None else curve_derivatives(ders)
        if not np.all(np.isfinite(ders)):
            raise GeometryError(f"k: a derivative of order <= {k} overflows double precision on this curve")
        return ders

    def derivative(self, t, k=1, extrapolate=False):
        """The k-th derivative with respect to t (§2.7; for rational curves the quotient rule of §2.9.2).

        For a polynomial curve and ``k > degree`` the result is zero, computed without work.
        """
        k = self._order(k)
        if self._weights is None:
            u = self._local(t, extrapolate)
            if k > self.degree:
                return np.zeros(np.shape(u) + (self.dim,))
            scale = 1.0 / (self._interval[1] - self._interval[0])
            d = bn.evaluate(bn.hodograph(self._points, k), u) * scale ** k
            if not np.all(np.isfinite(d)):
                raise GeometryError(f"k: the derivative of order {k} overflows double precision on this curve")
            return d
        d = self.derivatives(t, k, extrapolate)[k]
        return d[0] if np.ndim(t) == 0 else d

    def hodograph(self):
        """The derivative of a polynomial curve as a Bézier curve of degree n-1 (§2.7)."""
        if self._weights is not None:
            raise GeometryError("the hodograph of a rational curve is not a Bézier curve of degree n-1; "
                                "use derivative(t)")
        if self.degree < 1:
            raise DegreeError("a degree-0 curve has no hodograph")
        scale = 1.0 / (self._interval[1] - self._interval[0])
        pts = bn.hodograph(self._points) * scale
        if pts.shape[0] == 1:
            pts = np.vstack([pts, pts])  # constant derivative, kept as a degree-1 curve
        return BezierCurve(pts, interval=self._interval)

    def _normalized(self):
        """``(ctrl, e)``: control points (homogeneous when rational) of ``(P - P_0) / 2**e``, cached."""
        cache = getattr(self, "_norm_cache", None)
        if cache is None:
            q, e = normalized_points(self._points)
            ctrl = q if self._weights is None else bn.homogeneous(q, self._weights)
            cache = self._norm_cache = (ctrl, e)
        return cache

    def _local_derivatives(self, u, k):
        """``[Q', ..., Q^(k)]`` of the normalized curve with respect to the local parameter u, and the
        thresholds under which each counts as zero (a few roundings of its evaluation)."""
        ctrl, _ = self._normalized()
        n = self.degree
        ders = np.zeros((k + 1, u.size, ctrl.shape[1]))
        vanish = np.zeros(k)
        wmin = 1.0 if self._weights is None else float(self._weights.min())
        for j in range(min(k, n) + 1):
            hod = bn.hodograph(ctrl, j)
            ders[j] = bn.evaluate(hod, u)
            if j:
                # de Casteljau errs by about (n+1) eps times the largest coefficient; the quotient rule
                # of a rational curve divides by w and mixes lower orders (the factor 2**j).
                vanish[j - 1] = 8 * (n + 1) * EPS * float(np.abs(hod).max()) * 2.0 ** j / wmin
        if self._weights is not None:
            ders = curve_derivatives(ders)
        return ders[1:], vanish

    def frame(self, t, extrapolate=False):
        """``(T, N, kappa)`` at ``t`` by the kernel's one rule (:func:`frenet`), invariant under scaling.

        T is the unit tangent (direction of travel), N the unit normal (planar: T turned left by 90
        degrees; 3-D and higher: the principal normal, zero where the curve is straight), kappa the
        curvature (signed for planar curves). At a cusp or a zero-length leg (P' = 0) they are the limits
        from the side of increasing t (at the end t1: from the side of decreasing t); see :func:`frenet`.
        """
        u = np.atleast_1d(self._local(t, extrapolate))
        check_array_size((max(3, min(self.degree, MAX_CUSP_ORDER)), u.size, self.dim + 1), "frame")
        ders, vanish = self._local_derivatives(u, 2)
        side = np.where(u >= 1.0, -1, 1)
        cusp = np.linalg.norm(ders[0], axis=1) <= vanish[0]
        tan, nrm, kap = frenet(ders, vanish, side)
        if cusp.any():  # the rule needs the derivatives up to the degree there (rare: exact zeros or noise)
            k = max(2, min(self.degree, MAX_CUSP_ORDER))
            dc, vc = self._local_derivatives(u[cusp], k)
            tan[cusp], nrm[cusp], kap[cusp] = frenet(dc, vc, side[cusp])
        kap = np.ldexp(kap, -self._normalized()[1])
        if np.ndim(t) == 0:
            return tan[0], nrm[0], kap[0]
        return tan, nrm, kap

    def curvature(self, t, extrapolate=False):
        """Curvature ``|P' x P''| / |P'|^3`` (§2.9.3); signed (positive turning left) for planar curves.

        Computed on ``(P - P_0) / 2**e`` and scaled back, so that curvature(s C) = curvature(C) / s to
        rounding for any s whose result is representable. At a cusp or zero-length leg it is the limit of
        :func:`frenet` (never NaN: +-inf at a true cusp, 0 where the curve is straight to the degree).
        """
        return self.frame(t, extrapolate)[2]

    def normal(self, t, extrapolate=False):
        """Unit normals by the rule of :func:`frenet` (planar: the tangent turned left)."""
        return self.frame(t, extrapolate)[1]

    def endpoint_curvature(self, end=0):
        """Curvature at ``t0`` (end=0) or ``t1`` (end=1) by (2.13): ``w0 w2 / w1^2 (n-1)/n h / a^2``.

        Unsigned; ``a`` is the length of the first leg and ``h`` the distance of P_2 from its line, both
        measured on ``(P - P_0) / 2**e`` (exact scaling, so 1e-300 and 1e300 curves work). When the first leg
        has zero length (2.13) does not apply and the result is ``|curvature|`` at that end by the cusp
        rule of :func:`frenet`.
        """
        end = _end(end)
        n = self.degree
        if n < 2:
            return 0.0
        q, e = normalized_points(self._points)
        p = q if end == 0 else q[::-1]
        w = np.ones(n + 1) if self._weights is None else (self._weights if end == 0 else self._weights[::-1])
        leg = p[1] - p[0]
        a = np.linalg.norm(leg)
        if a == 0:
            return float(abs(self.curvature(self._interval[end])))
        v = p[2] - p[0]
        # h as the norm of the residual orthogonal to the leg (sqrt(|v|^2 - (v.leg)^2/a^2) would cancel).
        h = np.linalg.norm(v - np.dot(v, leg) / a ** 2 * leg)
        return float(np.ldexp(w[0] * w[2] / w[1] ** 2 * (n - 1) / n * h / a ** 2, -e))

    def endpoint_derivatives(self, end=0):
        """``(P', P'')`` at an end by (2.11) and (2.12) (with respect to t, towards the curve's direction)."""
        end = _end(end)
        n = self.degree
        p = self._points if end == 0 else self._points[::-1]
        w = np.ones(n + 1) if self._weights is None else (self._weights if end == 0 else self._weights[::-1])
        h = self._interval[1] - self._interval[0]
        d1 = w[1] / w[0] * n / h * (p[1] - p[0])
        if n < 2:
            d2 = -2 * n / h ** 2 * w[1] / w[0] * (n * w[1] - w[0]) / w[0] * (p[1] - p[0])
        else:
            d2 = (n * (n - 1) / h ** 2 * w[2] / w[0] * (p[2] - p[0])
                  - 2 * n / h ** 2 * w[1] / w[0] * (n * w[1] - w[0]) / w[0] * (p[1] - p[0]))
        if end == 1:
            d1 = -d1
        return d1, d2

    def curvature_comb(self, teeth=50, length=1.0, t=None):
        """Curvature-comb samples (§2.11): ``(base_points, tips, curvature)``.

        Tooth i has length ``length * |k_i| / max|k|`` and points away from the centre of curvature;
        the rule of :func:`comb_from_frame` applies at cusps (zero teeth where the curvature is infinite).
        """
        t0, t1 = self._interval
        length = as_real(length, "length")
        if t is None:
            t = np.linspace(t0, t1, as_count(teeth, "teeth", 1, MAX_SAMPLES))
        else:
            t = np.atleast_1d(as_params(t, "t")[0])
            as_count(t.size, "t (its length)", 0, MAX_SAMPLES)
        tan, nrm, kap = self.frame(t)
        return comb_from_frame(self.evaluate(t), nrm, kap, length)

    # --- construction of new curves ------------------------------------------------------------
    def _like(self, h):
        return BezierCurve.from_homogeneous(h, self._interval, self.is_rational)

    def subdivide(self, t):
        """Split at ``t`` by de Casteljau (§2.3): ``(left on [t0, t], right on [t, t1])``."""
        t0, t1 = self._interval
        t = float(check_domain(as_real(t, "t", error=DomainError), t0, t1))
        if t in (t0, t1):
            raise DomainError(f"cannot subdivide at the end parameter {t}")
        left, right = bn.subdivide(self.homogeneous(), (t - t0) / (t1 - t0))
        mk = BezierCurve.from_homogeneous
        return mk(left, (t0, t), self.is_rational), mk(right, (t, t1), self.is_rational)

    def split(self, ts):
        """Pieces between the increasing parameters ``ts`` inside the interval."""
        t0, t1 = self._interval
        ts = np.atleast_1d(check_domain(ts, t0, t1, "ts")).ravel()
        if ts.size and (np.any(np.diff(ts) <= 0) or ts[0] <= t0 or ts[-1] >= t1):
            raise DomainError(f"ts: split parameters must increase strictly inside ({t0:g}, {t1:g})")
        pieces = bn.subdivide_many(self.homogeneous(), (ts - t0) / (t1 - t0))
        bounds = np.concatenate([[t0], ts, [t1]])
        return [BezierCurve.from_homogeneous(p, (a, b), self.is_rational)
                for p, a, b in zip(pieces, bounds[:-1], bounds[1:])]

    def segment(self, a, b):
        """The piece over [a, b] (any finite a < b, also beyond the interval) as a curve on [a, b]."""
        a, b = _interval((a, b), "b")
        t0, t1 = self._interval
        h = bn.segment(self.homogeneous(), (a - t0) / (t1 - t0), (b - t0) / (t1 - t0))
        return BezierCurve.from_homogeneous(h, (a, b), self.is_rational)

    def elevate(self, r=1):
        """Degree elevation by ``r`` (§2.4; §2.9.1 in homogeneous form): the same curve.

        ``r`` is an integer >= 0 with ``degree + r <= MAX_DEGREE`` (1000); otherwise a DegreeError names r.
        """
        r = as_order(r, "r", maximum=MAX_DEGREE - self.degree)
        return self._like(bn.elevate(self.homogeneous(), r))

    def reduce(self, r=1):
        """Least-squares degree reduction of a polynomial curve: ``(curve, L2 error)``."""
        if self.is_rational:
            raise GeometryError("least-squares degree reduction is defined here for polynomial curves")
        r = as_order(r, "r", maximum=self.degree - 1)
        q, err = bn.reduce_degree(self._points, r)
        return BezierCurve(q, interval=self._interval), err

    def reparametrize(self, a, b):
        """The same control points on the interval [a, b] (§2.2, §2.13): ``Q(s) = P(t(s))`` affinely."""
        return BezierCurve(self._points, self._weights, _interval((a, b), "b"))

    def rational_reparametrize(self, b):
        """Scale weight i by ``b**i`` (§2.13): the same curve segment, another parametrization (b > 0)."""
        b = as_real(b, "b")
        if b <= 0:
            raise GeometryError(f"b: rational reparametrization needs b > 0 here, got {b}")
        with np.errstate(over="ignore", under="ignore"):
            w = (np.ones(self.degree + 1) if self._weights is None else self._weights) * b ** np.arange(self.degree + 1)
        if not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise GeometryError(f"b: the weights times b**i leave double precision (b = {b:g}, degree {self.degree})")
        return BezierCurve(self._points, w, self._interval)

    def reverse(self):
        t0, t1 = self._interval
        w = None if self._weights is None else self._weights[::-1]
        return BezierCurve(self._points[::-1], w, (t0, t1))

    def transform(self, matrix, offset=None):
        """Affine image ``A P + b`` (affine invariance, ch. 1): applied to control points."""
        a, b = _affine(matrix, offset, self.dim)
        return BezierCurve(self._points @ a.T + b, self._weights, self._interval)

    # --- measures ------------------------------------------------------------------------------
    def arc_length(self, a=None, b=None, tol=1e-12):
        """Length between parameters a and b by adaptive 10-point Gauss-Legendre quadrature of |P'|.

        ``tol`` is relative to the length, at least ``LENGTH_TOL_FLOOR`` (16 eps). a and b lie in the
        interval; ``a > b`` gives the negative of the length from b to a (an integral's orientation),
        ``a == b`` gives 0. The speed is integrated on ``(P - P_0) / 2**e`` and the result scaled back,
        so curves of size 1e-300 or 1e300 neither underflow nor overflow. At most ``MAX_PANELS`` panels a
        level and 40 levels: a ConvergenceError names tol when that is not enough.
        """
        t0, t1 = self._interval
        a = t0 if a is None else float(check_domain(as_real(a, "a", error=DomainError), t0, t1, "a"))
        b = t1 if b is None else float(check_domain(as_real(b, "b", error=DomainError), t0, t1, "b"))
        tol = as_tolerance(tol, "tol", floor=LENGTH_TOL_FLOOR, why="relative rounding of the panel sums")
        if a == b:
            return 0.0
        if a > b:
            return -self.arc_length(b, a, tol)
        ctrl, e = self._normalized()
        q = BezierCurve.from_homogeneous(ctrl, self._interval, self.is_rational) if self.is_rational else \
            BezierCurve(ctrl, interval=self._interval)
        return float(np.ldexp(adaptive_length(lambda t: np.linalg.norm(q.derivative(t), axis=-1), a, b, tol), e))

    def bounding_box(self):
        """Tight axis-aligned box ``(lo, hi)``: the ends and the interior extrema of every coordinate.

        Extrema solve ``x'(t) = 0``; for rational curves ``X' w - X w' = 0`` (a degree 2n-1 Bernstein product,
        §9.3). The roots come from :func:`cagd_wb.core.roots.bernstein_roots` on those Bernstein coefficients
        (power-basis roots missed extrema from degree 40 on). A coordinate whose extremum equation is above
        ``ROOT_MAX_DEGREE`` or whose roots do not converge gets the range of its control points instead
        (the convex hull property: always an enclosure, not always tight).
        """
        from cagd_wb.core.roots import ROOT_MAX_DEGREE, bernstein_roots
        h = self.homogeneous()
        w = h[:, -1]
        t0, t1 = self._interval
        ends = self.evaluate(np.array([t0, t1]))
        lo, hi = ends.min(axis=0), ends.max(axis=0)
        for c in range(self.dim):
            x = h[:, c]
            if (self.degree - 1 if self._weights is None else 2 * self.degree - 1) > ROOT_MAX_DEGREE:
                lo[c], hi[c] = self._points[:, c].min(), self._points[:, c].max()
                continue
            if self._weights is None:
                num = bn.hodograph(x)
            else:
                num = bn.multiply(bn.hodograph(x), w) - bn.multiply(x, bn.hodograph(w))
            if not np.any(num):
                continue  # constant coordinate: the ends are the range
            try:
                u = bernstein_roots(num)
            except ConvergenceError:
                lo[c], hi[c] = self._points[:, c].min(), self._points[:, c].max()
                continue
            if u.size:
                vals = self.evaluate(t0 + u * (t1 - t0))[:, c]
                lo[c], hi[c] = min(lo[c], vals.min()), max(hi[c], vals.max())
        return lo, hi

    def continuity(self, other, tol=1e-9):
        """Continuity with ``other`` starting where this curve ends (§2.10): ``{"C": k, "G": k}``.

        C^k compares derivatives with respect to the global parameter (2.14); G^1 asks for one tangent
        line (same direction), G^2 for one centre of curvature as well. ``-1`` means not even C^0/G^0.
        """
        if not isinstance(other, BezierCurve):
            raise GeometryError(f"other: expected a BezierCurve, got {type(other).__name__}")
        if other.dim != self.dim:
            raise GeometryError(f"other: dimension {other.dim} differs from this curve's {self.dim}")
        tol = as_tolerance(tol, "tol")
        n = min(self.degree, other.degree)
        d_end = self.derivatives(self._interval[1], n)[:, 0]
        d_start = other.derivatives(other.interval[0], n)[:, 0]
        size = max(1.0, np.abs(self._points).max(), np.abs(other.points).max())
        c = -1
        for k in range(n + 1):
            scale = size * max(1.0, np.linalg.norm(d_end[k]), np.linalg.norm(d_start[k]))
            if np.linalg.norm(d_end[k] - d_start[k]) <= tol * scale:
                c = k
            else:
                break
        g = -1
        if np.linalg.norm(d_end[0] - d_start[0]) <= tol * size:
            g = 0
            t1, t2 = d_end[1], d_start[1]
            n1, n2 = np.linalg.norm(t1), np.linalg.norm(t2)
            if n1 > 0 and n2 > 0 and np.linalg.norm(t1 / n1 - t2 / n2) <= tol:
                g = 1
                if n >= 2:
                    k1 = curvature_vector(t1, d_end[2])
                    k2 = curvature_vector(t2, d_start[2])
                    if np.linalg.norm(k1 - k2) <= tol * max(1.0, np.linalg.norm(k1)):
                        g = 2
        return {"C": c, "G": g}


# --- free functions shared by curve types ---------------------------------------------------------
def _affine(matrix, offset, dim):
    a = np.asarray(as_points(matrix, "matrix"))
    if a.shape[1] != dim:
        raise GeometryError(f"matrix: must have {dim} columns for points of dimension {dim}, got shape {a.shape}")
    if offset is None:
        return a, np.zeros(a.shape[0])
    b = np.asarray(as_points(np.atleast_2d(offset), "offset"))[0]
    if b.shape != (a.shape[0],) or np.ndim(offset) != 1:
        raise GeometryError(f"offset: must have shape ({a.shape[0]},), got {np.shape(offset)}")
    return a, b


_GL_X, _GL_W = np.polynomial.legendre.leggauss(10)


def adaptive_length(speed, a, b, tol, depth=40, max_panels=MAX_PANELS):
    """``integral_a^b speed(t) dt`` by adaptive Gauss-Legendre (vectorized over the panels of each level).

    ``tol`` is relative to the integral (at least ``LENGTH_TOL_FLOOR``): a panel of width w is accepted when
    its 10-point and two-halves estimates differ by at most ``tol * w/(b-a) * estimate``. Work bound: at
    most ``depth`` levels and ``max_panels`` open panels a level (ConvergenceError beyond, naming tol);
    after ``depth`` levels the finest estimate is accepted. ``a > b`` integrates backwards (negative).
    """
    a, b = as_real(a, "a"), as_real(b, "b")
    tol = as_tolerance(tol, "tol", floor=LENGTH_TOL_FLOOR, why="relative rounding of the panel sums")
    depth = as_count(depth, "depth", 1, 60)
    max_panels = as_count(max_panels, "max_panels", 1, 1 << 20)
    if a == b:
        return 0.0
    if a > b:
        return -adaptive_length(speed, b, a, tol, depth, max_panels)

    def gl(l, h):
        x = 0.5 * (h - l)[:, None] * _GL_X[None, :] + 0.5 * (h + l)[:, None]
        v = speed(x.ravel()).reshape(x.shape)
        return 0.5 * (h - l) * (v @ _GL_W)

    lo, hi = np.array([a]), np.array([b])
    total = 0.0
    ref = None
    for _ in range(depth):
        mid = 0.5 * (lo + hi)
        whole = gl(lo, hi)
        halves = gl(lo, mid) + gl(mid, hi)
        if ref is None:
            ref = abs(float(halves.sum()))
        done = np.abs(whole - halves) <= tol * ref * (hi - lo) / (b - a)
        total += halves[done].sum()
        lo, hi = np.concatenate([lo[~done], mid[~done]]), np.concatenate([mid[~done], hi[~done]])
        if lo.size == 0:
            return float(total)
        if lo.size > max_panels:
            raise ConvergenceError(f"tol: arc length to relative {tol:.3g} needs more than {max_panels} "
                                   "panels at once; use a larger tol")
    return float(total + gl(lo, hi).sum())  # depth exhausted: accept the finest estimate


def circular_arc(center, radius, start, end):
    """A circular arc as a rational quadratic Bézier curve (§2.12), for |end - start| < pi.

    Control points: the ends and the intersection of their tangents; weights ``1, cos(theta/2), 1``.
    """
    start, end = as_real(start, "start"), as_real(end, "end")
    radius = as_real(radius, "radius")
    if radius <= 0:
        raise GeometryError(f"radius: must be > 0, got {radius:g}")
    sweep = end - start
    if not 0 < abs(sweep) < math.pi:
        raise GeometryError(f"end: a rational quadratic arc needs 0 < |end - start| < pi, got {sweep}; "
                            "use circle_arcs()")
    c = as_points(np.atleast_2d(center), "center", dim=2)[0]
    if np.ndim(center) != 1:
        raise GeometryError(f"center: expected a 2-D point, got shape {np.shape(center)}")
    half = 0.5 * sweep
    mid = start + half
    p0 = c + radius * np.array([math.cos(start), math.sin(start)])
    p2 = c + radius * np.array([math.cos(end), math.sin(end)])
    p1 = c + radius / math.cos(half) * np.array([math.cos(mid), math.sin(mid)])
    return BezierCurve([p0, p1, p2], [1.0, math.cos(half), 1.0])


def circle_arcs(center, radius, start, end, max_sweep=2 * math.pi / 3):
    """An arc of any sweep as a list of rational quadratic pieces of at most ``max_sweep`` each."""
    start, end = as_real(start, "start"), as_real(end, "end")
    max_sweep = as_real(max_sweep, "max_sweep")
    if not 0 < max_sweep < math.pi:
        raise GeometryError(f"max_sweep: must lie in (0, pi), got {max_sweep:g}")
    if start == end:
        raise GeometryError("end: equals start; an arc needs a nonzero sweep")
    count = as_count(max(1, math.ceil(abs(end - start) / max_sweep - 1e-12)), "end (pieces of the sweep)",
                     1, MAX_SAMPLES)
    angles = np.linspace(start, end, count + 1)
    return [circular_arc(center, radius, a, b) for a, b in zip(angles[:-1], angles[1:])]

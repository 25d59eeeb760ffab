"""Bézier curves, polynomial and rational, in any dimension (seed ch. 2).

``BezierCurve(points, weights=None, interval=(0, 1))`` is the curve ``P_[t0,t1](t)`` of (2.3), or its
rational form (§2.9) when weights are given. Rational work happens in homogeneous coordinates
``(w P, w)`` so that one code path serves both. Objects are immutable values.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.rational import curve_derivatives
from cagd_wb.errors import DegreeError, DomainError, GeometryError

#: Relative slack on the parameter domain: parameters this close outside it are clamped, not refused.
DOMAIN_SLACK = 1e-12


def validate_points(points, min_rows=1, name="control points"):
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[0] < min_rows or p.shape[1] < 1:
        raise GeometryError(f"{name} must have shape (n+1, dim) with at least {min_rows} rows, got {p.shape}")
    bad = ~np.isfinite(p)
    if bad.any():
        raise GeometryError(f"{name}: non-finite coordinate at index {int(np.argwhere(bad)[0][0])}")
    return p


def validate_weights(weights, count):
    w = np.asarray(weights, dtype=float)
    if w.shape != (count,):
        raise GeometryError(f"weights must have shape ({count},), got {w.shape}")
    if not np.all(np.isfinite(w)):
        raise GeometryError(f"weight {int(np.argwhere(~np.isfinite(w))[0][0])} is not finite")
    if np.any(w <= 0):
        i = int(np.argwhere(w <= 0)[0][0])
        raise GeometryError(f"weight {i} is {w[i]:g}; weights must be > 0")
    return w


def check_domain(t, lo, hi, what="parameter"):
    """Clamp parameters within ``DOMAIN_SLACK`` of ``[lo, hi]``; raise :class:`DomainError` further out."""
    t = np.asarray(t, dtype=float)
    slack = DOMAIN_SLACK * max(1.0, abs(hi - lo), abs(lo), abs(hi))
    if not np.all(np.isfinite(t)):
        raise DomainError(f"{what} is not finite")
    if np.any(t < lo - slack) or np.any(t > hi + slack):
        bad = t[(t < lo - slack) | (t > hi + slack)].ravel()[0]
        raise DomainError(f"{what} {bad:.17g} is outside the domain [{lo:g}, {hi:g}]")
    return np.clip(t, lo, hi)


class BezierCurve:
    """A Bézier curve ``P_[t0,t1](t) = sum B_i^n(u) P_i`` with ``u = (t-t0)/(t1-t0)`` (2.2), (2.3).

    With ``weights`` it is the rational curve of §2.9; weights must be positive.
    """

    def __init__(self, points, weights=None, interval=(0.0, 1.0)):
        p = validate_points(points, min_rows=2)
        self._points = p
        self._weights = None if weights is None else validate_weights(weights, p.shape[0])
        t0, t1 = float(interval[0]), float(interval[1])
        if not (np.isfinite(t0) and np.isfinite(t1)) or t1 <= t0:
            raise DomainError(f"parameter interval must satisfy t0 < t1, got [{t0}, {t1}]")
        self._interval = (t0, t1)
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
        h = np.asarray(h, dtype=float)
        if not rational:
            return cls(h[:, :-1], interval=interval)
        return cls(bn.project(h), h[:, -1], interval=interval)

    def _local(self, t, extrapolate):
        t = np.asarray(t, dtype=float)
        t0, t1 = self._interval
        if not extrapolate:
            t = check_domain(t, t0, t1)
        return (t - t0) / (t1 - t0)

    # --- evaluation ----------------------------------------------------------------------------
    def evaluate(self, t, extrapolate=False):
        """Points at parameters ``t``: shape ``(len(t), dim)``, or ``(dim,)`` for a scalar t."""
        u = self._local(t, extrapolate)
        if self._weights is None:
            return bn.evaluate(self._points, u)
        return bn.project(bn.evaluate(self.homogeneous(), u))

    def derivatives(self, t, k=1, extrapolate=False):
        """``[P, P', ..., P^(k)]`` at ``t``, shape ``(k+1, len(t), dim)`` (quotient rule for rational curves)."""
        u = np.atleast_1d(self._local(t, extrapolate))
        scale = 1.0 / (self._interval[1] - self._interval[0])
        ctrl = self._points if self._weights is None else self.homogeneous()
        ders = np.array([bn.evaluate(bn.hodograph(ctrl, j), u) * scale ** j for j in range(k + 1)])
        return ders if self._weights is None else curve_derivatives(ders)

    def derivative(self, t, k=1, extrapolate=False):
        """The k-th derivative with respect to t (§2.7; for rational curves the quotient rule of §2.9.2)."""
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

    def curvature(self, t, extrapolate=False):
        """Curvature ``|P' x P''| / |P'|^3`` (§2.9.3); signed (positive turning left) for planar curves."""
        d = self.derivatives(t, 2, extrapolate)
        k = curvature_from_derivatives(d[1], d[2])
        return k[0] if np.ndim(t) == 0 else k

    def endpoint_curvature(self, end=0):
        """Curvature at ``t0`` (end=0) or ``t1`` (end=1) by (2.13): ``w0 w2 / w1^2 (n-1)/n h / a^2``.

        Unsigned; ``a`` is the length of the first leg and ``h`` the distance of P_2 from its line.
        """
        n = self.degree
        if n < 2:
            return 0.0
        p = self._points if end == 0 else self._points[::-1]
        w = np.ones(n + 1) if self._weights is None else (self._weights if end == 0 else self._weights[::-1])
        leg = p[1] - p[0]
        a = np.linalg.norm(leg)
        if a == 0:
            raise GeometryError("the first leg of the control polygon has zero length; (2.13) does not apply")
        v = p[2] - p[0]
        # h as the norm of the residual orthogonal to the leg (sqrt(|v|^2 - (v.leg)^2/a^2) would cancel).
        h = np.linalg.norm(v - np.dot(v, leg) / a ** 2 * leg)
        return float(w[0] * w[2] / w[1] ** 2 * (n - 1) / n * h / a ** 2)

    def endpoint_derivatives(self, end=0):
        """``(P', P'')`` at an end by (2.11) and (2.12) (with respect to t, towards the curve's direction)."""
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

        Tooth i has length ``length * |k_i| / max|k|`` and points away from the centre of curvature.
        """
        t0, t1 = self._interval
        t = np.linspace(t0, t1, teeth) if t is None else np.asarray(t, dtype=float)
        d = self.derivatives(t, 2)
        return comb_from_derivatives(d[0], d[1], d[2], length)

    # --- construction of new curves ------------------------------------------------------------
    def _like(self, h):
        return BezierCurve.from_homogeneous(h, self._interval, self.is_rational)

    def subdivide(self, t):
        """Split at ``t`` by de Casteljau (§2.3): ``(left on [t0, t], right on [t, t1])``."""
        t0, t1 = self._interval
        t = float(check_domain(t, t0, t1))
        if t in (t0, t1):
            raise DomainError(f"cannot subdivide at the end parameter {t}")
        left, right = bn.subdivide(self.homogeneous(), (t - t0) / (t1 - t0))
        mk = BezierCurve.from_homogeneous
        return mk(left, (t0, t), self.is_rational), mk(right, (t, t1), self.is_rational)

    def split(self, ts):
        """Pieces between the increasing parameters ``ts`` inside the interval."""
        t0, t1 = self._interval
        ts = np.asarray(ts, dtype=float)
        pieces = bn.subdivide_many(self.homogeneous(), (ts - t0) / (t1 - t0))
        bounds = np.concatenate([[t0], ts, [t1]])
        return [BezierCurve.from_homogeneous(p, (a, b), self.is_rational)
                for p, a, b in zip(pieces, bounds[:-1], bounds[1:])]

    def segment(self, a, b):
        """The piece over [a, b] (any a < b, also beyond the interval) as a curve on [a, b]."""
        t0, t1 = self._interval
        h = bn.segment(self.homogeneous(), (a - t0) / (t1 - t0), (b - t0) / (t1 - t0))
        return BezierCurve.from_homogeneous(h, (a, b), self.is_rational)

    def elevate(self, r=1):
        """Degree elevation by ``r`` (§2.4; §2.9.1 in homogeneous form): the same curve."""
        return self._like(bn.elevate(self.homogeneous(), r))

    def reduce(self, r=1):
        """Least-squares degree reduction of a polynomial curve: ``(curve, L2 error)``."""
        if self.is_rational:
            raise GeometryError("least-squares degree reduction is defined here for polynomial curves")
        q, err = bn.reduce_degree(self._points, r)
        return BezierCurve(q, interval=self._interval), err

    def reparametrize(self, a, b):
        """The same control points on the interval [a, b] (§2.2, §2.13): ``Q(s) = P(t(s))`` affinely."""
        return BezierCurve(self._points, self._weights, (a, b))

    def rational_reparametrize(self, b):
        """Scale weight i by ``b**i`` (§2.13): the same curve segment, another parametrization (b > 0)."""
        if b <= 0:
            raise GeometryError(f"rational reparametrization needs b > 0 here, got {b}")
        w = (np.ones(self.degree + 1) if self._weights is None else self._weights) * b ** np.arange(self.degree + 1)
        return BezierCurve(self._points, w, self._interval)

    def reverse(self):
        t0, t1 = self._interval
        w = None if self._weights is None else self._weights[::-1]
        return BezierCurve(self._points[::-1], w, (t0, t1))

    def transform(self, matrix, offset=None):
        """Affine image ``A P + b`` (affine invariance, ch. 1): applied to control points."""
        a = np.asarray(matrix, dtype=float)
        b = np.zeros(a.shape[0]) if offset is None else np.asarray(offset, dtype=float)
        return BezierCurve(self._points @ a.T + b, self._weights, self._interval)

    # --- measures ------------------------------------------------------------------------------
    def arc_length(self, a=None, b=None, tol=1e-12):
        """Length between parameters a and b by adaptive 10-point Gauss-Legendre quadrature of |P'|."""
        t0, t1 = self._interval
        a = t0 if a is None else a
        b = t1 if b is None else b
        return adaptive_length(lambda t: np.linalg.norm(self.derivative(t), axis=-1), a, b, tol)

    def bounding_box(self):
        """Tight axis-aligned box ``(lo, hi)``: the ends and the interior extrema of every coordinate.

        Extrema solve ``x'(t) = 0``; for rational curves ``X' w - X w' = 0`` (a degree 2n-1 Bernstein product, §9.3).
        """
        h = self.homogeneous()
        w = h[:, -1]
        cand = [np.array([0.0, 1.0])]
        for c in range(self.dim):
            x = h[:, c]
            if self._weights is None:
                num = bn.hodograph(x)
            else:
                num = bn.multiply(bn.hodograph(x), w) - bn.multiply(x, bn.hodograph(w))
            cand.append(_real_roots_01(num))
        u = np.unique(np.concatenate(cand))
        t0, t1 = self._interval
        pts = self.evaluate(t0 + u * (t1 - t0))
        return pts.min(axis=0), pts.max(axis=0)

    def continuity(self, other, tol=1e-9):
        """Continuity with ``other`` starting where this curve ends (§2.10): ``{"C": k, "G": k}``.

        C^k compares derivatives with respect to the global parameter (2.14); G^1 asks for one tangent
        line (same direction), G^2 for one centre of curvature as well. ``-1`` means not even C^0/G^0.
        """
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
def curvature_from_derivatives(d1, d2):
    """Curvature from first and second derivatives, shape ``(N,)``; signed for planar curves."""
    d1 = np.atleast_2d(d1)
    d2 = np.atleast_2d(d2)
    speed = np.linalg.norm(d1, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        if d1.shape[1] == 2:
            cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        elif d1.shape[1] == 3:
            cross = np.linalg.norm(np.cross(d1, d2), axis=1)
        else:  # |P''_perp| |P'|; sqrt(|P'|^2 |P''|^2 - (P'.P'')^2) would lose half the digits
            perp = d2 - (np.sum(d1 * d2, axis=1) / speed ** 2)[:, None] * d1
            cross = np.linalg.norm(perp, axis=1) * speed
        return cross / speed ** 3


def curvature_vector(d1, d2):
    """``kappa N``: the component of P'' normal to P', divided by |P'|^2."""
    s2 = np.dot(d1, d1)
    return (d2 - np.dot(d1, d2) / s2 * d1) / s2


def comb_from_derivatives(p, d1, d2, length):
    """Comb teeth (§2.11) from points and derivatives: ``(base, tips, curvature)``."""
    speed2 = np.sum(d1 * d1, axis=1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        kvec = (d2 - np.sum(d1 * d2, axis=1, keepdims=True) / speed2 * d1) / speed2
    kappa = np.linalg.norm(kvec, axis=1)
    kmax = np.nanmax(kappa) if kappa.size else 0.0
    if not np.isfinite(kmax) or kmax == 0:
        return p, p.copy(), kappa
    # Away from the centre of curvature: against the curvature vector.
    tips = p - kvec / kmax * length
    return p, tips, kappa


_GL_X, _GL_W = np.polynomial.legendre.leggauss(10)


def adaptive_length(speed, a, b, tol, depth=40):
    """``integral_a^b speed(t) dt`` by adaptive Gauss-Legendre (vectorized over the panels of each level)."""
    panels = [(a, b)]
    total = 0.0
    for _ in range(depth):
        if not panels:
            break
        lo = np.array([p[0] for p in panels])
        hi = np.array([p[1] for p in panels])
        mid = 0.5 * (lo + hi)

        def gl(l, h):
            x = 0.5 * (h - l)[:, None] * _GL_X[None, :] + 0.5 * (h + l)[:, None]
            v = speed(x.ravel()).reshape(x.shape)
            return 0.5 * (h - l) * (v @ _GL_W)

        whole = gl(lo, hi)
        halves = gl(lo, mid) + gl(mid, hi)
        done = np.abs(whole - halves) <= tol * max(1.0, abs(b - a)) * (hi - lo) / max(abs(b - a), 1e-300)
        total += halves[done].sum()
        panels = [(l, m) for l, m, d in zip(lo, mid, done) if not d] + \
                 [(m, h) for m, h, d in zip(mid, hi, done) if not d]
    for l, h in panels:  # depth exhausted: accept the finest estimate
        x = 0.5 * (h - l) * _GL_X + 0.5 * (h + l)
        total += 0.5 * (h - l) * float(speed(x) @ _GL_W)
    return float(total)


def _real_roots_01(coeffs):
    """Real roots in [0, 1] of a scalar Bernstein polynomial (for extrema; polished by Newton)."""
    c = np.asarray(coeffs, dtype=float)
    if np.all(np.abs(c) <= 1e-300):
        return np.array([])
    a = bn.bernstein_to_power(c)
    nz = np.flatnonzero(np.abs(a) > 1e-14 * np.abs(a).max())
    if nz.size == 0 or nz[-1] == 0:
        return np.array([])
    r = np.roots(a[: nz[-1] + 1][::-1])
    r = r[np.abs(r.imag) < 1e-7].real
    r = r[(r >= -1e-9) & (r <= 1 + 1e-9)]
    d = bn.hodograph(c)
    for _ in range(3):  # Newton polish in Bernstein form
        f = bn.evaluate(c, r)
        fp = bn.evaluate(d, r) if d.shape[0] else np.zeros_like(r)
        step = np.where(fp != 0, f / np.where(fp == 0, 1, fp), 0)
        r = r - step
    return np.clip(r, 0, 1)


def circular_arc(center, radius, start, end):
    """A circular arc as a rational quadratic Bézier curve (§2.12), for |end - start| < pi.

    Control points: the ends and the intersection of their tangents; weights ``1, cos(theta/2), 1``.
    """
    sweep = end - start
    if not 0 < abs(sweep) < math.pi:
        raise GeometryError(f"a rational quadratic arc needs 0 < |sweep| < pi, got {sweep}; use circle_arcs()")
    c = np.asarray(center, dtype=float)
    half = 0.5 * sweep
    mid = start + half
    p0 = c + radius * np.array([math.cos(start), math.sin(start)])
    p2 = c + radius * np.array([math.cos(end), math.sin(end)])
    p1 = c + radius / math.cos(half) * np.array([math.cos(mid), math.sin(mid)])
    return BezierCurve([p0, p1, p2], [1.0, math.cos(half), 1.0])


def circle_arcs(center, radius, start, end, max_sweep=2 * math.pi / 3):
    """An arc of any sweep as a list of rational quadratic pieces of at most ``max_sweep`` each."""
    count = max(1, math.ceil(abs(end - start) / max_sweep - 1e-12))
    angles = np.linspace(start, end, count + 1)
    return [circular_arc(center, radius, a, b) for a, b in zip(angles[:-1], angles[1:])]

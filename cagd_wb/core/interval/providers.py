"""Curve providers for certified bands (seed §12.4): rigorous enclosures of a curve's derivatives over ranges.

A provider has ``domain``, ``dim``, ``breaks`` (parameters where the curve is less smooth than C^(N-1)),
``cell_bounds(ta, tb, k)`` (an Interval (M, dim) enclosing P^(k) over every cell [ta_i, tb_i]) and
``point_ders(t, K, side)`` (enclosures of P^(0..K) at nodes), and optionally ``unit`` (the power of two the curve
was divided by), ``size``, ``slack`` (the rounding of a foreign evaluator, which the band also covers),
``cell_edges`` and ``rowwise`` (bounds of every row computed alone).

- :class:`Spans`: Bézier spans with interval homogeneous control points (Bézier and B-spline curves, polynomial
  or rational); B-spline spans from blossoms (§6.1) evaluated in interval arithmetic.
- :class:`Arc` and :class:`ArcProvider`: circular and elliptic arcs by the interval cosine and sine.
- :class:`LineProvider`: ``origin + t direction``.
- :class:`CallableCurve` and :class:`DuckProvider`: any object with ``domain`` and ``derivative_bounds(a, b, k)``
  (the curve protocol of :mod:`cagd_wb.core.interval.band`), e.g. an offset curve.
- :func:`provider_for` picks one. FreeCAD edges and Part curves are the OCC bridge's:
  :func:`cagd_wb.occ.interval_edges.edge_provider`.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.interval.arith import Interval, iv
from cagd_wb.core.interval.bernstein import iv_de_casteljau_split, iv_evaluate_rows
from cagd_wb.core.interval.rounding import EPS
from cagd_wb.core.validate import as_array, as_real
from cagd_wb.errors import CertificationError, DomainError, GeometryError

#: Parameters at which :func:`evaluator_slack` samples each span for the largest foreign rounding error.
SLACK_SAMPLES = 65


def quotient_rule(hd):
    """Interval quotient rule: from homogeneous [H^(j)] (list of Interval (M, d+1)) to [P^(j)] (M, d)."""
    a = [h[:, :-1] for h in hd]
    w = [h[:, -1:] for h in hd]
    if np.any(w[0].lo <= 0):
        raise CertificationError("the weight enclosure reaches 0; the rational curve cannot be bounded here")
    out = []
    for k in range(len(hd)):
        v = a[k]
        for j in range(1, k + 1):
            v = v - (w[j] * out[k - j]) * float(math.comb(k, j))
        out.append(v / w[0])
    return out


class Spans:
    """Bézier spans ``(T0, T1, H)`` with interval homogeneous control points H (n+1, d+1).

    Held stacked: ``T0``, ``T1`` (S,) and the j-th homogeneous hodographs of every span as one Interval
    ``(S, n+1-j, d+1)`` (the stacked Bézier layout), so every query runs over all spans in numpy.
    ``spans`` gives the list form."""

    def __init__(self, spans, rational, breaks):
        T0 = np.array([float(s[0]) for s in spans])
        T1 = np.array([float(s[1]) for s in spans])
        H = Interval.trusted(np.stack([s[2].lo for s in spans]), np.stack([s[2].hi for s in spans]))
        self._setup(T0, T1, H, rational, breaks)

    @classmethod
    def stacked(cls, T0, T1, H, rational, breaks):
        """From stacked spans: ``T0``, ``T1`` (S,), ``H`` an Interval (S, n+1, d+1) (trusted, internal)."""
        obj = object.__new__(cls)
        obj._setup(np.asarray(T0, float), np.asarray(T1, float), H, rational, breaks)
        return obj

    #: Bounds of every row are computed alone (one call for many cells gives the same numbers as many calls).
    rowwise = True

    def _setup(self, T0, T1, H, rational, breaks):
        self.T0, self.T1, self.H = T0, T1, H
        self.rational = rational
        self.dim = H.shape[2] - 1
        self.domain = (float(T0[0]), float(T1[-1]))
        self.breaks = np.asarray(breaks, dtype=float)
        self.starts = T0
        self.cell_edges = np.concatenate([T0, T1[-1:]])
        # Interval hodographs of every span at once (§12.2.5), along the control-point axis.
        self._hod = [H]
        for _ in range(H.shape[1] - 1):
            h = self._hod[-1]
            self._hod.append((h[:, 1:] - h[:, :-1]) * float(h.shape[1] - 1))
        mags = np.maximum(np.abs(H.lo), np.abs(H.hi))                       # (S, n+1, d+1)
        self.size = float((mags[:, :, :-1] / np.maximum(mags[:, :, -1:], 1e-300)).max())
        self.slack = float(evaluator_slack(T0, T1, H.mid(), rational).max())
        self._L = iv(T1) - T0                                              # span lengths, enclosed

    @property
    def spans(self):
        return [(float(a), float(b), Interval.trusted(lo, hi))
                for a, b, lo, hi in zip(self.T0, self.T1, self.H.lo, self.H.hi)]

    def _span_of(self, t, side):
        if side == "left":
            i = np.searchsorted(self.starts, t, side="left") - 1
        else:
            i = np.searchsorted(self.starts, t, side="right") - 1
        return np.clip(i, 0, len(self.T0) - 1)

    def _finish(self, hd):
        if self.rational:
            return quotient_rule(hd)
        return [h[:, :-1] for h in hd]

    def cell_bounds(self, ta, tb, k):
        """Enclosure of P^(k) over each cell [ta_i, tb_i] (cells inside one span): Interval (M, dim)."""
        ta, tb = np.asarray(ta, float), np.asarray(tb, float)
        idx = self._span_of(0.5 * ta + 0.5 * tb, "right")
        T0 = self.T0[idx]
        L = Interval.trusted(self._L.lo[idx], self._L.hi[idx])
        ua = ((iv(ta) - T0) / L).lo
        ub = ((iv(tb) - T0) / L).hi
        with np.errstate(divide="ignore", invalid="ignore"):
            s_par = np.nextafter(np.where(ub != 0, ua / ub, 0.0), -np.inf)
        hd = []
        for j in range(k + 1):
            # (12.68)-(12.69): the j-th hodograph of the whole span (scaled once), cut to the cell by
            # interval de Casteljau, then its convex hull. Differencing the cell's own control points
            # instead would divide rounding by the cell length^j and lose everything on small cells.
            if (j >= len(self._hod)) or (not self.rational and j < k):
                z = np.zeros((ta.size, self.dim + 1))   # polynomial: only the k-th is needed
                hd.append(Interval.trusted(z, z.copy()))
                continue
            hj = self._hod[j]
            ctrl = Interval.trusted(hj.lo[idx], hj.hi[idx])
            left, _ = iv_de_casteljau_split(ctrl, ub)
            _, seg = iv_de_casteljau_split(left, s_par)    # covers u in [s ub, ub], which holds [ua, ub]
            hull = Interval.trusted(seg.lo.min(axis=1), seg.hi.max(axis=1))
            hd.append(hull / (L ** j).reshape(-1, 1) if j else hull)
        return hd[k][:, :-1] if not self.rational else quotient_rule(hd)[k]

    def point_ders(self, t, K, side):
        """Enclosures of P^(j)(t), j = 0..K, at the nodes t: list of Interval (M, dim)."""
        t = np.asarray(t, float)
        idx = self._span_of(t, side)
        L = Interval.trusted(self._L.lo[idx], self._L.hi[idx])
        u = (iv(t) - self.T0[idx]) / L
        hd = []
        for j in range(K + 1):
            if j >= len(self._hod):
                z = np.zeros((t.size, self.dim + 1))
                hd.append(Interval.trusted(z, z.copy()))
                continue
            hj = self._hod[j]
            v = iv_evaluate_rows(Interval.trusted(hj.lo[idx], hj.hi[idx]), u)
            hd.append(v / (L ** j).reshape(-1, 1) if j else v)
        return self._finish(hd)


def evaluator_slack(T0, T1, h, rational):
    """Rounding error of a foreign floating-point evaluator on each span, which the band also covers: (S,).

    ``T0``, ``T1`` (S,), ``h`` the spans' homogeneous control points (S, n+1, d+1). OpenCASCADE evaluates
    B-spline and Bézier spans from a cached local power-basis (Taylor) form, whose
    rounding error at u is about ``eps sum_j |a_j| u^j`` (a_j the span's power coefficients; we measured
    0.33-0.46 times ``eps sum |a_j|`` for degrees 5-25), divided by the weight ``w(u)`` for a rational span,
    and it rounds the local parameter, moving the point by up to ``eps |t| / (T1 - T0) |P'|``. Four times the
    sum of both, with the maximum over u taken on :data:`SLACK_SAMPLES`
    samples of the span. Dividing by ``w(u)`` and not by the
    smallest control weight keeps the floor scale-invariant: weights (1, 1e-300, 1) draw an ordinary curve.
    """
    eps = EPS
    T0, T1 = np.asarray(T0, float)[:, None], np.asarray(T1, float)[:, None]
    n = h.shape[1] - 1
    u = np.linspace(0.0, 1.0, SLACK_SAMPLES)
    # (3.3) Bernstein to power basis, the matrix of bernstein.bernstein_to_power, on every span at once.
    m = np.array([[math.comb(n, i) * (-1) ** (i - k) * math.comb(i, k) if k <= i else 0.0 for k in range(n + 1)]
                  for i in range(n + 1)])
    a = np.abs(m @ h)                                              # (S, n+1, d+1)
    horner_num = np.abs(np.vander(u, n + 1, increasing=True)) @ a  # (S, 65, d+1): sum_j |a_j| u^j
    if n:
        v = bn.basis(n, u) @ h
        dv = bn.basis(n - 1, u) @ (n * np.diff(h, axis=1))
    else:
        v = np.repeat(h, u.size, axis=1)
        dv = np.zeros_like(v)
    if rational:
        w = v[:, :, -1]
        pts = v[:, :, :-1] / w[:, :, None]
        big = np.abs(pts).max(axis=(1, 2))[:, None]
        horner = ((horner_num[:, :, :-1].max(axis=2) + big * horner_num[:, :, -1]) / w).max(axis=1)
        speed = np.abs(dv[:, :, :-1] - dv[:, :, -1:] * pts).max(axis=2) / w
    else:
        horner = horner_num[:, :, :-1].max(axis=(1, 2))
        speed = np.abs(dv[:, :, :-1]).max(axis=2)
    # The local parameter u = (t - T0)/(T1 - T0) errs by about eps ((|t| + |T0|)/(T1 - T0) + u).
    par = (np.abs(T0 + u * (T1 - T0)) + np.abs(T0)) / (T1 - T0) + u
    dp = (par * speed).max(axis=1) * 1.5
    return 4.0 * eps * (horner + dp)


def pow2_unit(values):
    """The power of two nearest above ``max |values|`` (1 for zeros): dividing by it is exact (barring
    underflow far below the curve's size), so the whole computation runs at size ~1 whatever the scale."""
    m = float(np.abs(values).max()) if np.size(values) else 0.0
    if not (m > 0 and math.isfinite(m)):
        return 1.0
    return math.ldexp(1.0, math.frexp(m)[1])


def scaled_homogeneous(points, weights):
    """``(H, unit)``: homogeneous control points of the curve shrunk by ``unit`` (a power of two), as an
    Interval enclosing ``(w P / unit, w)`` with the weights normalized to max 1 (the curve does not change).
    Without this a curve of size 1e300, or with weights of 1e200, overflows ``w P`` and its hodographs."""
    pts = np.asarray(points, dtype=float)
    unit = pow2_unit(pts)
    p = pts / unit
    if weights is None:
        h = np.hstack([p, np.ones((p.shape[0], 1))])
        return Interval.trusted(h, h.copy()), unit
    w = np.asarray(weights, dtype=float)
    w = w / pow2_unit(w)
    with np.errstate(under="ignore"):
        pw = p * w[:, None]
    lo = np.hstack([np.where(pw == 0, pw, np.nextafter(pw, -np.inf)), w[:, None]])
    hi = np.hstack([np.where(pw == 0, pw, np.nextafter(pw, np.inf)), w[:, None]])
    return Interval.trusted(lo, hi), unit


def _bezier_provider(curve, N):
    H, unit = scaled_homogeneous(curve.points, curve.weights)
    T0, T1 = curve.interval
    prov = Spans([(T0, T1, H)], curve.is_rational, [T0, T1])
    prov.unit = unit
    return prov


def bspline_spans(curve, H=None):
    """Interval Bézier extraction of a B-spline: control point i of span j is the blossom
    ``P(k_j^(p-i), k_(j+1)^i)`` (§6.1), by de Boor's recursion in interval arithmetic.
    ``H``: the (scaled) homogeneous control points as an Interval (default: the curve's own).

    Returns ``(T0, T1, B)``: the spans' knot intervals (S,) and their control boxes, an Interval
    (S, p+1, d+1). The recursion runs on all spans, all blossoms and all points of a level at once (each
    box gets the same operations, in the same order, as one blossom at a time would give it)."""
    p = curve.degree
    k = np.asarray(curve.knots, dtype=float)
    if H is None:
        h = curve.homogeneous()
        H = Interval.trusted(h, h.copy())
    count = H.shape[0]
    js = np.array([j for j in range(p, count) if k[j + 1] > k[j]], dtype=int)
    a, b = k[js], k[js + 1]
    rows = np.arange(p + 1)
    ctrl = js[:, None] - p + rows[None, :]                              # (S, p+1): the span's points
    shape = (js.size, p + 1, p + 1, H.shape[1])                         # (span, blossom i, point r, coord)
    d = Interval.trusted(np.broadcast_to(H.lo[ctrl][:, None], shape).copy(),
                         np.broadcast_to(H.hi[ctrl][:, None], shape).copy())
    for lev in range(1, p + 1):
        # Blossom i has arguments a (p - i times) then b (i times); level lev uses the lev-th.
        u = np.where(lev - 1 < p - rows[None, :], a[:, None], b[:, None])[:, :, None]   # (S, p+1, 1)
        r = np.arange(lev, p + 1)
        ii = ctrl[:, r]                                                 # (S, R) knot indices
        den = (iv(k[ii + p + 1 - lev]) - k[ii])[:, None, :]
        alpha = ((iv(np.broadcast_to(u, (js.size, p + 1, r.size)).copy()) - k[ii][:, None, :]) / den)
        alpha = alpha.reshape(js.size, p + 1, r.size, 1)
        new = (1.0 - alpha) * d[:, :, r - 1] + alpha * d[:, :, r]
        d.lo[:, :, r], d.hi[:, :, r] = new.lo, new.hi
    return a, b, Interval.trusted(d.lo[:, :, p].copy(), d.hi[:, :, p].copy())


def _bspline_provider(curve, N):
    H, unit = scaled_homogeneous(curve.points, curve.weights)
    T0, T1, B = bspline_spans(curve, H)
    p = curve.degree
    k = np.asarray(curve.knots, dtype=float)
    a, b = curve.domain
    breaks = [a, b]
    for u in np.unique(k[(k > a) & (k < b)]):
        mult = int(np.sum(k == u))
        if p - mult < N - 1:
            breaks.append(float(u))
    prov = Spans.stacked(T0, T1, B, curve.is_rational, np.unique(breaks))
    prov.unit = unit
    return prov


class Arc:
    """A circular or elliptic arc ``C + a cos(theta) X + b sin(theta) Y`` for theta in [start, end].

    ``center`` (dim 2 or 3), ``radius`` (a; ``minor_radius`` b defaults to a), ``xaxis``/``yaxis``
    (default the coordinate axes). Parametrized by the angle, like OpenCASCADE's Geom_Circle/Geom_Ellipse.
    """

    def __init__(self, center, radius, start, end, xaxis=None, yaxis=None, minor_radius=None):
        c = as_array(center, "center", finite=False)
        if c.ndim != 1 or c.size not in (2, 3) or not np.all(np.isfinite(c)):
            raise GeometryError(f"center: an arc center must be a finite 2-D or 3-D point, got {center!r}")
        r = as_real(radius, "radius")
        rb = r if minor_radius is None else as_real(minor_radius, "minor_radius")
        if not (np.isfinite(r) and r > 0 and np.isfinite(rb) and rb > 0):
            raise GeometryError(f"radius: arc radii must be finite and > 0, got {radius}, {minor_radius}")
        s, e = as_real(start, "start", error=DomainError), as_real(end, "end", error=DomainError)
        if not (np.isfinite(s) and np.isfinite(e) and e > s):
            raise DomainError(f"arc angles must satisfy start < end, got [{start}, {end}]")
        eye = np.eye(c.size)
        x = eye[0] if xaxis is None else np.asarray(xaxis, dtype=float)
        y = eye[1] if yaxis is None else np.asarray(yaxis, dtype=float)
        if x.shape != c.shape or y.shape != c.shape or not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
            raise GeometryError("arc axes must be finite vectors of the center's dimension")
        self.center, self.radius, self.minor_radius = c, r, rb
        self.xaxis, self.yaxis = x, y
        self.domain = (s, e)
        self.dim = c.size

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)
        tt = np.atleast_1d(t)[:, None]
        p = self.center + self.radius * np.cos(tt) * self.xaxis + self.minor_radius * np.sin(tt) * self.yaxis
        return p[0] if t.ndim == 0 else p

    def derivative(self, t, k=1):
        t = np.asarray(t, dtype=float)
        tt = np.atleast_1d(t)[:, None] + k * np.pi / 2
        p = self.radius * np.cos(tt) * self.xaxis + self.minor_radius * np.sin(tt) * self.yaxis
        return p[0] if t.ndim == 0 else p


class ArcProvider:
    rowwise = True

    def __init__(self, arc):
        self.arc = arc
        self.dim = arc.dim
        self.domain = arc.domain
        self.breaks = np.array(arc.domain)
        self.unit = pow2_unit(np.concatenate([arc.center, [max(arc.radius, arc.minor_radius)
                                                           * max(np.abs(arc.xaxis).max(), np.abs(arc.yaxis).max())]]))
        # Work at size ~1 (exact power-of-two scaling): no overflow for radii of 1e300.
        self._c, self._ra, self._rb = arc.center / self.unit, arc.radius / self.unit, arc.minor_radius / self.unit
        self.size = float(np.abs(self._c).max() + max(self._ra, self._rb)
                          * max(np.abs(arc.xaxis).max(), np.abs(arc.yaxis).max()))
        tmax = max(abs(arc.domain[0]), abs(arc.domain[1]), 1.0)
        self.slack = float(16 * 2.0 ** -52 * self.size * (1.0 + tmax))

    def _bounds(self, th, k):
        c, s = th.cos(), th.sin()
        # d^k/dt^k (cos, sin) cycles through (cos, sin), (-sin, cos), (-cos, -sin), (sin, -cos).
        cx, sy = [(c, s), (-s, c), (-c, -s), (s, -c)][k % 4]
        a = self.arc
        v = (cx.reshape(-1, 1) * self._ra) * a.xaxis[None, :] + (sy.reshape(-1, 1) * self._rb) * a.yaxis[None, :]
        return v + self._c[None, :] if k == 0 else v

    def cell_bounds(self, ta, tb, k):
        return self._bounds(Interval.trusted(np.asarray(ta, float), np.asarray(tb, float)), k)

    def point_ders(self, t, K, side):
        t = np.asarray(t, float)
        th = Interval.trusted(t, t.copy())
        return [self._bounds(th, j) for j in range(K + 1)]


class LineProvider:
    """``P(t) = origin + t direction`` (OpenCASCADE's Geom_Line parametrization)."""

    rowwise = True

    def __init__(self, origin, direction, domain):
        o, d = np.asarray(origin, float), np.asarray(direction, float)
        self.unit = pow2_unit(np.concatenate([o, d * max(abs(float(domain[0])), abs(float(domain[1])), 1.0)]))
        self.o, self.d = o / self.unit, d / self.unit
        self.dim = self.o.size
        self.domain = (float(domain[0]), float(domain[1]))
        self.breaks = np.array(self.domain)
        self.size = float(np.abs(self.o).max() + np.abs(self.d).max() * max(abs(self.domain[0]), abs(self.domain[1])))
        self.slack = float(16 * 2.0 ** -52 * self.size)

    def _b(self, t, k):
        m = t.shape[0]
        if k == 0:
            return t.reshape(-1, 1) * self.d[None, :] + self.o[None, :]
        if k == 1:
            return iv(np.broadcast_to(self.d, (m, self.dim)).copy())
        return iv(np.zeros((m, self.dim)))

    def cell_bounds(self, ta, tb, k):
        return self._b(Interval.trusted(np.asarray(ta, float), np.asarray(tb, float)), k)

    def point_ders(self, t, K, side):
        t = np.asarray(t, float)
        return [self._b(Interval.trusted(t, t.copy()), j) for j in range(K + 1)]


class CallableCurve:
    """Adapter to the curve protocol from plain functions.

    ``evaluate(t)`` gives nominal points (N, dim); ``derivative_bounds(a, b, k) -> (lo, hi)`` must be a
    rigorous enclosure of P^(k) on [a, b] (see the module docstring); ``breakpoints`` optional.
    """

    def __init__(self, evaluate, derivative_bounds, domain, dim=None, breakpoints=()):
        self._evaluate = evaluate
        self._bounds = derivative_bounds
        self.domain = (float(domain[0]), float(domain[1]))
        if not self.domain[1] > self.domain[0]:
            raise DomainError(f"domain must satisfy t0 < t1, got {domain}")
        self.dim = int(dim) if dim is not None else int(np.atleast_2d(evaluate(np.array([self.domain[0]]))).shape[1])
        self.breakpoints = tuple(breakpoints)

    def evaluate(self, t):
        return self._evaluate(t)

    def derivative_bounds(self, a, b, k):
        return self._bounds(a, b, k)


class DuckProvider:
    def __init__(self, obj):
        self.obj = obj
        self.domain = (float(obj.domain[0]), float(obj.domain[1]))
        dim = getattr(obj, "dim", None)
        if dim is None:
            lo, _ = obj.derivative_bounds(self.domain[0], self.domain[0], 0)
            dim = np.asarray(lo).size
        self.dim = int(dim)
        br = [self.domain[0], self.domain[1]] + [float(x) for x in getattr(obj, "breakpoints", ()) or ()]
        self.breaks = np.unique(np.clip(br, *self.domain))
        lo, hi = obj.derivative_bounds(self.domain[0], self.domain[1], 0)
        with np.errstate(invalid="ignore"):
            mag = np.nanmax(np.abs(np.concatenate([np.atleast_1d(lo), np.atleast_1d(hi)])))
        # Bounds are divided by a power of two (rounded outward, for underflow) so the band works at size ~1.
        self.unit = pow2_unit([mag]) if np.isfinite(mag) else 1.0
        self.size = float(mag) / self.unit if np.isfinite(mag) else 1.0

    def _many(self, a, b, k):
        lo, hi = self._many_raw(a, b, k)
        if self.unit != 1.0:
            with np.errstate(invalid="ignore", under="ignore"):
                lo, hi = lo / self.unit, hi / self.unit
            lo, hi = np.nextafter(lo, -np.inf), np.nextafter(hi, np.inf)
        return lo, hi

    def _many_raw(self, a, b, k):
        many = getattr(self.obj, "derivative_bounds_many", None)
        if many is not None:
            try:
                lo, hi = many(a, b, k)
            except CertificationError:
                lo = hi = None
            if lo is not None:
                return np.asarray(lo, float).reshape(a.size, self.dim), np.asarray(hi, float).reshape(a.size, self.dim)
        lo = np.empty((a.size, self.dim))
        hi = np.empty((a.size, self.dim))
        for i in range(a.size):
            try:
                l, h = self.obj.derivative_bounds(float(a[i]), float(b[i]), k)
                lo[i], hi[i] = np.asarray(l, float).ravel(), np.asarray(h, float).ravel()
            except CertificationError:
                lo[i], hi[i] = -np.inf, np.inf
        return lo, hi

    def cell_bounds(self, ta, tb, k):
        lo, hi = self._many(np.asarray(ta, float), np.asarray(tb, float), k)
        return Interval.trusted(np.where(np.isnan(lo), -np.inf, lo), np.where(np.isnan(hi), np.inf, hi))

    def point_ders(self, t, K, side):
        t = np.asarray(t, float)
        return [self.cell_bounds(t, t, j) for j in range(K + 1)]


def provider_for(curve, N=4):
    """The rigorous-enclosure provider for a supported curve (see :func:`approximate`)."""
    if isinstance(curve, BezierCurve):
        return _bezier_provider(curve, N)
    if isinstance(curve, BSplineCurve):
        return _bspline_provider(curve, N)
    if isinstance(curve, Arc):
        return ArcProvider(curve)
    if isinstance(curve, (Spans, ArcProvider, LineProvider, DuckProvider)):
        return curve
    if hasattr(curve, "derivative_bounds") and hasattr(curve, "domain"):
        return DuckProvider(curve)
    raise GeometryError(f"approximate() does not know {type(curve).__name__}: give a BezierCurve, BSplineCurve, "
                        "Arc, or an object with domain and derivative_bounds(a, b, k); FreeCAD edges and Part "
                        "curves go through cagd_wb.occ.interval_edges.approximate")


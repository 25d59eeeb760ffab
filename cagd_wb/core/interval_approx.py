"""Certified interval splines around curves (seed §12.4, with ch. 13's rounding): :func:`approximate`.

``approximate(curve, tol)`` returns an :class:`IntervalSpline`: pieces ``(t0, t1, ib)`` where ``ib`` is an
:class:`~cagd_wb.core.interval.IntervalBezier` of degree N (4 by default) on [0, 1] whose box
``[P](u)`` contains the curve point ``P(t0 + u (t1 - t0))`` for every u in [0, 1], in floating point,
and whose box diagonal is at most ``tol`` everywhere.

Method
------
Each piece is the symmetric Hermite interval polynomial (12.49)-(12.52), for N = 4 exactly the seed's
(12.77): the Hermite interpolant of degree N-1 to the values and the first m = N/2 - 1 derivatives at
both ends, degree-elevated once, plus the remainder ``[P^(N)] h^N (-1)^(m+1) / (C(N, m+1) N!)`` on the
middle box only (12.64). Neighbouring pieces share their end data, so their center curves join C^m
(C¹ for N = 4) except where the curve itself is less smooth.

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
cells are refined wherever a piece spans fewer than 8 of them, so the grid costs little.

Every box is also widened by ``2^-42`` times the piece's coordinate size (about 1000 ulps), and at
least by the rounding error of a power-basis evaluator on the curve's spans (see
:func:`_evaluator_slack`: OpenCASCADE's cached Taylor form loses ``~0.4 eps sum |a_j|``, 3e-10 for a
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

:class:`CallableCurve` adapts a plain function and a derivative-bound function to this protocol.
"""
import math

import numpy as np

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.interval import (Interval, IntervalBezier, _iv, _iv_de_casteljau_split, _iv_elevate,
                                   _iv_evaluate_rows, _max_basis, _up, eval_rounding, interval_basis,
                                   interval_const, stack)
from cagd_wb.core.validate import as_array, as_count, as_degree, as_params, as_real, as_tolerance
from cagd_wb.errors import (CertificationError, DegreeError, DomainError, GeometryError, ResourceError,
                            ToleranceError)

#: Relative widening of every box (see the module docstring).
PAD = 2.0 ** -42
#: Smallest tol accepted, relative to the curve's coordinate size.
MIN_REL_TOL = 2.0 ** -36
_MIN_CELLS = 16
#: Default most pieces of a band (the work bound of :func:`approximate`).
MAX_PIECES = 20000
#: Highest interval degree N accepted (the Hermite remainder's N! and C(N, N/2) stay exact doubles).
_MAX_BAND_DEGREE = 20


def _norm_rows(w):
    """Euclidean norms of the rows of ``w`` without overflow of the squares (scaled by the row maximum)."""
    m = np.abs(w).max(axis=1)
    r = m * np.sqrt(np.sum((w / np.where(m > 0, m, 1.0)[:, None]) ** 2, axis=1))
    return np.where(np.isfinite(m), r, np.inf)


# --- providers: rigorous derivative enclosures ---------------------------------------------------------
def _quotient(hd):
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


class _Spans:
    """Bézier spans ``(T0, T1, H)`` with interval homogeneous control points H (n+1, d+1).

    Held stacked: ``T0``, ``T1`` (S,) and the j-th homogeneous hodographs of every span as one Interval
    ``(S, n+1-j, d+1)`` (the stacked Bézier layout), so every query runs over all spans in numpy.
    ``spans`` gives the list form."""

    def __init__(self, spans, rational, breaks):
        T0 = np.array([float(s[0]) for s in spans])
        T1 = np.array([float(s[1]) for s in spans])
        H = Interval._raw(np.stack([s[2].lo for s in spans]), np.stack([s[2].hi for s in spans]))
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
        self.slack = float(_evaluator_slack(T0, T1, H.mid(), rational).max())
        self._L = _iv(T1) - T0                                              # span lengths, enclosed

    @property
    def spans(self):
        return [(float(a), float(b), Interval._raw(lo, hi))
                for a, b, lo, hi in zip(self.T0, self.T1, self.H.lo, self.H.hi)]

    def _span_of(self, t, side):
        if side == "left":
            i = np.searchsorted(self.starts, t, side="left") - 1
        else:
            i = np.searchsorted(self.starts, t, side="right") - 1
        return np.clip(i, 0, len(self.T0) - 1)

    def _finish(self, hd):
        if self.rational:
            return _quotient(hd)
        return [h[:, :-1] for h in hd]

    def cell_bounds(self, ta, tb, k):
        """Enclosure of P^(k) over each cell [ta_i, tb_i] (cells inside one span): Interval (M, dim)."""
        ta, tb = np.asarray(ta, float), np.asarray(tb, float)
        idx = self._span_of(0.5 * ta + 0.5 * tb, "right")
        T0 = self.T0[idx]
        L = Interval._raw(self._L.lo[idx], self._L.hi[idx])
        ua = ((_iv(ta) - T0) / L).lo
        ub = ((_iv(tb) - T0) / L).hi
        with np.errstate(divide="ignore", invalid="ignore"):
            s_par = np.nextafter(np.where(ub != 0, ua / ub, 0.0), -np.inf)
        hd = []
        for j in range(k + 1):
            # (12.68)-(12.69): the j-th hodograph of the whole span (scaled once), cut to the cell by
            # interval de Casteljau, then its convex hull. Differencing the cell's own control points
            # instead would divide rounding by the cell length^j and lose everything on small cells.
            if (j >= len(self._hod)) or (not self.rational and j < k):
                z = np.zeros((ta.size, self.dim + 1))   # polynomial: only the k-th is needed
                hd.append(Interval._raw(z, z.copy()))
                continue
            hj = self._hod[j]
            ctrl = Interval._raw(hj.lo[idx], hj.hi[idx])
            left, _ = _iv_de_casteljau_split(ctrl, ub)
            _, seg = _iv_de_casteljau_split(left, s_par)    # covers u in [s ub, ub], which holds [ua, ub]
            hull = Interval._raw(seg.lo.min(axis=1), seg.hi.max(axis=1))
            hd.append(hull / (L ** j).reshape(-1, 1) if j else hull)
        return hd[k][:, :-1] if not self.rational else _quotient(hd)[k]

    def point_ders(self, t, K, side):
        """Enclosures of P^(j)(t), j = 0..K, at the nodes t: list of Interval (M, dim)."""
        t = np.asarray(t, float)
        idx = self._span_of(t, side)
        L = Interval._raw(self._L.lo[idx], self._L.hi[idx])
        u = (_iv(t) - self.T0[idx]) / L
        hd = []
        for j in range(K + 1):
            if j >= len(self._hod):
                z = np.zeros((t.size, self.dim + 1))
                hd.append(Interval._raw(z, z.copy()))
                continue
            hj = self._hod[j]
            v = _iv_evaluate_rows(Interval._raw(hj.lo[idx], hj.hi[idx]), u)
            hd.append(v / (L ** j).reshape(-1, 1) if j else v)
        return self._finish(hd)


def _evaluator_slack(T0, T1, h, rational):
    """Rounding error of a foreign floating-point evaluator on each span, which the band also covers: (S,).

    ``T0``, ``T1`` (S,), ``h`` the spans' homogeneous control points (S, n+1, d+1). OpenCASCADE evaluates
    B-spline and Bézier spans from a cached local power-basis (Taylor) form, whose
    rounding error at u is about ``eps sum_j |a_j| u^j`` (a_j the span's power coefficients; we measured
    0.33-0.46 times ``eps sum |a_j|`` for degrees 5-25), divided by the weight ``w(u)`` for a rational span,
    and it rounds the local parameter, moving the point by up to ``eps |t| / (T1 - T0) |P'|``. Four times the
    sum of both, with the maximum over u taken on 65 samples of the span. Dividing by ``w(u)`` and not by the
    smallest control weight keeps the floor scale-invariant: weights (1, 1e-300, 1) draw an ordinary curve.
    """
    from cagd_wb.core import bernstein as bn
    eps = 2.0 ** -52
    T0, T1 = np.asarray(T0, float)[:, None], np.asarray(T1, float)[:, None]
    n = h.shape[1] - 1
    u = np.linspace(0.0, 1.0, 65)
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


def _pow2_unit(values):
    """The power of two nearest above ``max |values|`` (1 for zeros): dividing by it is exact (barring
    underflow far below the curve's size), so the whole computation runs at size ~1 whatever the scale."""
    m = float(np.abs(values).max()) if np.size(values) else 0.0
    if not (m > 0 and math.isfinite(m)):
        return 1.0
    return math.ldexp(1.0, math.frexp(m)[1])


def _scaled_homogeneous(points, weights):
    """``(H, unit)``: homogeneous control points of the curve shrunk by ``unit`` (a power of two), as an
    Interval enclosing ``(w P / unit, w)`` with the weights normalized to max 1 (the curve does not change).
    Without this a curve of size 1e300, or with weights of 1e200, overflows ``w P`` and its hodographs."""
    pts = np.asarray(points, dtype=float)
    unit = _pow2_unit(pts)
    p = pts / unit
    if weights is None:
        h = np.hstack([p, np.ones((p.shape[0], 1))])
        return Interval._raw(h, h.copy()), unit
    w = np.asarray(weights, dtype=float)
    w = w / _pow2_unit(w)
    with np.errstate(under="ignore"):
        pw = p * w[:, None]
    lo = np.hstack([np.where(pw == 0, pw, np.nextafter(pw, -np.inf)), w[:, None]])
    hi = np.hstack([np.where(pw == 0, pw, np.nextafter(pw, np.inf)), w[:, None]])
    return Interval._raw(lo, hi), unit


def _bezier_provider(curve, N):
    H, unit = _scaled_homogeneous(curve.points, curve.weights)
    T0, T1 = curve.interval
    prov = _Spans([(T0, T1, H)], curve.is_rational, [T0, T1])
    prov.unit = unit
    return prov


def _bspline_spans(curve, H=None):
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
        H = Interval._raw(h, h.copy())
    count = H.shape[0]
    js = np.array([j for j in range(p, count) if k[j + 1] > k[j]], dtype=int)
    a, b = k[js], k[js + 1]
    rows = np.arange(p + 1)
    ctrl = js[:, None] - p + rows[None, :]                              # (S, p+1): the span's points
    shape = (js.size, p + 1, p + 1, H.shape[1])                         # (span, blossom i, point r, coord)
    d = Interval._raw(np.broadcast_to(H.lo[ctrl][:, None], shape).copy(),
                      np.broadcast_to(H.hi[ctrl][:, None], shape).copy())
    for lev in range(1, p + 1):
        # Blossom i has arguments a (p - i times) then b (i times); level lev uses the lev-th.
        u = np.where(lev - 1 < p - rows[None, :], a[:, None], b[:, None])[:, :, None]   # (S, p+1, 1)
        r = np.arange(lev, p + 1)
        ii = ctrl[:, r]                                                 # (S, R) knot indices
        den = (_iv(k[ii + p + 1 - lev]) - k[ii])[:, None, :]
        alpha = ((_iv(np.broadcast_to(u, (js.size, p + 1, r.size)).copy()) - k[ii][:, None, :]) / den)
        alpha = alpha.reshape(js.size, p + 1, r.size, 1)
        new = (1.0 - alpha) * d[:, :, r - 1] + alpha * d[:, :, r]
        d.lo[:, :, r], d.hi[:, :, r] = new.lo, new.hi
    return a, b, Interval._raw(d.lo[:, :, p].copy(), d.hi[:, :, p].copy())


def _bspline_provider(curve, N):
    H, unit = _scaled_homogeneous(curve.points, curve.weights)
    T0, T1, B = _bspline_spans(curve, H)
    p = curve.degree
    k = np.asarray(curve.knots, dtype=float)
    a, b = curve.domain
    breaks = [a, b]
    for u in np.unique(k[(k > a) & (k < b)]):
        mult = int(np.sum(k == u))
        if p - mult < N - 1:
            breaks.append(float(u))
    prov = _Spans.stacked(T0, T1, B, curve.is_rational, np.unique(breaks))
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


class _ArcProvider:
    rowwise = True

    def __init__(self, arc):
        self.arc = arc
        self.dim = arc.dim
        self.domain = arc.domain
        self.breaks = np.array(arc.domain)
        self.unit = _pow2_unit(np.concatenate([arc.center, [max(arc.radius, arc.minor_radius)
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
        return self._bounds(Interval._raw(np.asarray(ta, float), np.asarray(tb, float)), k)

    def point_ders(self, t, K, side):
        t = np.asarray(t, float)
        th = Interval._raw(t, t.copy())
        return [self._bounds(th, j) for j in range(K + 1)]


class _LineProvider:
    """``P(t) = origin + t direction`` (OpenCASCADE's Geom_Line parametrization)."""

    rowwise = True

    def __init__(self, origin, direction, domain):
        o, d = np.asarray(origin, float), np.asarray(direction, float)
        self.unit = _pow2_unit(np.concatenate([o, d * max(abs(float(domain[0])), abs(float(domain[1])), 1.0)]))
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
            return _iv(np.broadcast_to(self.d, (m, self.dim)).copy())
        return _iv(np.zeros((m, self.dim)))

    def cell_bounds(self, ta, tb, k):
        return self._b(Interval._raw(np.asarray(ta, float), np.asarray(tb, float)), k)

    def point_ders(self, t, K, side):
        t = np.asarray(t, float)
        return [self._b(Interval._raw(t, t.copy()), j) for j in range(K + 1)]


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


class _DuckProvider:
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
        self.unit = _pow2_unit([mag]) if np.isfinite(mag) else 1.0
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
        return Interval._raw(np.where(np.isnan(lo), -np.inf, lo), np.where(np.isnan(hi), np.inf, hi))

    def point_ders(self, t, K, side):
        t = np.asarray(t, float)
        return [self.cell_bounds(t, t, j) for j in range(K + 1)]


def provider_for(curve, N=4):
    """The rigorous-enclosure provider for a supported curve (see :func:`approximate`)."""
    from cagd_wb.core.bspline import BSplineCurve
    if isinstance(curve, BezierCurve):
        return _bezier_provider(curve, N)
    if isinstance(curve, BSplineCurve):
        return _bspline_provider(curve, N)
    if isinstance(curve, Arc):
        return _ArcProvider(curve)
    if isinstance(curve, (_Spans, _ArcProvider, _LineProvider, _DuckProvider)):
        return curve
    if hasattr(curve, "derivative_bounds") and hasattr(curve, "domain"):
        return _DuckProvider(curve)
    if hasattr(curve, "ParameterRange") or type(curve).__module__.startswith("Part"):
        # A FreeCAD edge or Part curve: converted by the OCC bridge (imported only here, lazily).
        from cagd_wb.occ.interval_edges import edge_provider
        return edge_provider(curve, N)
    raise GeometryError(f"approximate() does not know {type(curve).__name__}: give a BezierCurve, BSplineCurve, "
                        "Arc, a FreeCAD edge, or an object with domain and derivative_bounds(a, b, k)")


# --- the band ------------------------------------------------------------------------------------------
class IntervalSpline:
    """A certified tolerance band: interval Bézier pieces over consecutive parameter ranges (§12.4).

    ``pieces``: list of ``(t0, t1, ib)``; ``ib`` on [0, 1] covers the curve's parameters t0..t1.
    ``gaps``: parameter ranges that could not be certified (only with ``allow_gaps=True``).
    """

    def __init__(self, nodes_list, lo, hi, tol, diag, gaps=(), dim=None):
        self._t0 = np.asarray([a for a, _ in nodes_list], dtype=float)
        self._t1 = np.asarray([b for _, b in nodes_list], dtype=float)
        self._lo = np.asarray(lo, dtype=float)     # (P, N+1, dim)
        self._hi = np.asarray(hi, dtype=float)
        self._diag = np.asarray(diag, dtype=float)
        self.tol = float(tol)
        self.gaps = list(gaps)
        self._pieces = [(float(a), float(b), IntervalBezier.from_interval(Interval._raw(l, h)))
                        for a, b, l, h in zip(self._t0, self._t1, self._lo, self._hi)]

    @property
    def pieces(self):
        return list(self._pieces)

    @property
    def degree(self):
        return self._lo.shape[1] - 1

    @property
    def dim(self):
        return self._lo.shape[2]

    @property
    def domain(self):
        return float(self._t0[0]), float(self._t1[-1])

    @property
    def nodes(self):
        return np.concatenate([self._t0, self._t1[-1:]])

    def __len__(self):
        return len(self._pieces)

    def __repr__(self):
        return f"IntervalSpline({len(self)} pieces, degree {self.degree}, tol {self.tol:g})"

    def widen(self, radius):
        """A tolerance zone: every control box grown by ``radius`` (scalar or per coordinate) on each side.

        For t in [0, 1] the Bernstein basis sums to 1, so every box ``[P](t)`` grows by exactly
        ``[-radius, radius]`` (12.13), (12.23): the zone holds every point within ``radius`` (per coordinate)
        of the curve point of the same parameter. ``max_width`` grows by ``2 |radius|``.
        """
        try:
            r = np.broadcast_to(as_array(radius, "radius", finite=False), (self.dim,))
        except ValueError:
            raise ToleranceError(f"radius: expected a number or {self.dim} numbers, got {radius!r}") from None
        except GeometryError as exc:
            raise ToleranceError(str(exc)) from None
        if not np.all(np.isfinite(r)) or np.any(r < 0):
            raise ToleranceError(f"radius: the zone radius must be finite and >= 0, got {radius!r}")
        lo = np.nextafter(self._lo - r, -np.inf)
        hi = np.nextafter(self._hi + r, np.inf)
        diag = _up(self._diag + _up(2.0 * np.sqrt(np.sum(r * r)) * (1 + 2.0 ** -48)))
        return IntervalSpline(list(zip(self._t0, self._t1)), lo, hi, self.tol + 2 * float(np.sqrt(np.sum(r * r))),
                              diag, self.gaps)

    def max_width(self):
        """Rigorous upper bound of the largest box diagonal over the whole band (<= tol)."""
        return float(self._diag.max())

    def piece_widths(self):
        """Rigorous upper bound of the largest box diagonal of each piece."""
        return self._diag.copy()

    def _locate(self, t):
        t = as_params(t, "t")[0].ravel()
        a, b = self.domain
        slack = 1e-12 * max(1.0, abs(a), abs(b))
        if np.any(t < a - slack) or np.any(t > b + slack):
            bad = t[(t < a - slack) | (t > b + slack)][0]
            raise DomainError(f"parameter {bad:.17g} is outside the band's domain [{a:g}, {b:g}]")
        t = np.clip(t, a, b)
        idx = np.clip(np.searchsorted(self._t0, t, side="right") - 1, 0, len(self._pieces) - 1)
        # Gaps: a parameter in a gap has no piece.
        inside = (t >= self._t0[idx]) & (t <= self._t1[idx])
        return t, idx, inside

    def evaluate_interval(self, t, chunk=100000):
        """Boxes at parameters t as an Interval (N, dim); infinite boxes where t falls in a gap."""
        t, idx, inside = self._locate(t)
        lo = np.empty((t.size, self.dim))
        hi = np.empty((t.size, self.dim))
        n = self.degree
        for s in range(0, t.size, chunk):
            tt, ii = t[s:s + chunk], idx[s:s + chunk]
            t0, t1 = self._t0[ii], self._t1[ii]
            u = (_iv(tt) - t0) / (_iv(t1) - t0)       # the exact local parameter, enclosed
            b = interval_basis(n, u)                  # (M, n+1)
            acc = None
            for k in range(n + 1):
                term = b[:, k:k + 1] * Interval._raw(self._lo[ii, k], self._hi[ii, k])
                acc = term if acc is None else acc + term
            lo[s:s + chunk], hi[s:s + chunk] = acc.lo, acc.hi
        lo[~inside], hi[~inside] = -np.inf, np.inf
        return Interval._raw(lo, hi)

    def evaluate(self, t):
        """``(lo, hi)``, each (N, dim): the box holding the curve point at each parameter t."""
        v = self.evaluate_interval(t)
        return v.lo, v.hi

    def encloses(self, points, t):
        """For each (point, parameter) pair: is the point in the band's box at that parameter? (N,) bools.

        False inside a gap (a range that could not be certified has no box).
        """
        p = np.atleast_2d(as_array(points, "points"))
        lo, hi = self.evaluate(t)
        if p.shape != lo.shape:
            raise GeometryError(f"points must have shape {lo.shape}, got {p.shape}")
        return np.all((lo <= p) & (p <= hi) & np.isfinite(lo), axis=1)

    def excess(self, points, t):
        """How far each point lies outside its box (0 inside): the distance to the box."""
        p = np.atleast_2d(as_array(points, "points"))
        lo, hi = self.evaluate(t)
        if p.shape != lo.shape:
            raise GeometryError(f"points must have shape {lo.shape}, got {p.shape}")
        d = np.maximum(np.maximum(lo - p, p - hi), 0.0)
        return np.linalg.norm(d, axis=1)

    def center_curves(self):
        """The center curves (12.23) of the pieces as core BezierCurves on their parameter ranges."""
        return [BezierCurve(0.5 * l + 0.5 * h, interval=(a, b))
                for a, b, l, h in zip(self._t0, self._t1, self._lo, self._hi)]

    def center_points(self, per_piece=12):
        """Points of the center curves (12.23) at ``per_piece + 1`` equally spaced parameters of every piece,
        the shared node once: (pieces * per_piece + 1, dim), the values of :meth:`center_curves`."""
        from cagd_wb.core import bernstein as bn
        per_piece = as_count(per_piece, "per_piece", minimum=1, maximum=4096)
        t = np.linspace(self._t0, self._t1, per_piece + 1, axis=1)                # (P, per_piece + 1)
        u = (t - self._t0[:, None]) / (self._t1 - self._t0)[:, None]
        b = bn.basis(self.degree, u.ravel()).reshape(u.shape + (self.degree + 1,))
        pts = b @ (0.5 * self._lo + 0.5 * self._hi)                                 # (P, per_piece + 1, dim)
        return np.concatenate([pts[0], pts[1:, 1:].reshape(-1, self.dim)])

    def center_bspline(self):
        """The center curve as one B-spline of degree N (every node of multiplicity N: exact, C⁰ form)."""
        from cagd_wb.core.bspline import BSplineCurve
        n = self.degree
        pts = [0.5 * self._lo[0, 0] + 0.5 * self._hi[0, 0]]
        for l, h in zip(self._lo, self._hi):
            pts.extend(list(0.5 * l[1:] + 0.5 * h[1:]))
        nodes = self.nodes
        knots = np.concatenate([[nodes[0]] * (n + 1)] + [[x] * n for x in nodes[1:-1]] + [[nodes[-1]] * (n + 1)])
        return BSplineCurve(n, knots, np.array(pts))

    def envelope_sides(self):
        """Planar bands: ``(left, right)`` lists of BezierCurves along the whole band (§12.2.4)."""
        left, right = self.envelope_side_polygons()
        return [BezierCurve(p) for p in left], [BezierCurve(p) for p in right]

    def envelope_side_polygons(self):
        """:meth:`envelope_sides` as control polygons: ``(left, right)`` lists of (k+1, 2) arrays, each the
        control points of a Bézier curve on [0, 1] (for building many edges without a core curve each)."""
        if self.dim != 2:
            raise GeometryError(f"the envelope (§12.2.4) is built for planar interval curves, got dim {self.dim}")
        simple, corners = self._monotone_corners()
        general = self._envelope_tangent_pieces(np.flatnonzero(~simple))
        left, right = [], []
        for i in range(len(self._pieces)):
            if simple[i]:
                # No horizontal or vertical tangency inside the piece: one corner curve a side (the general
                # method's result for a piece without cuts).
                (lx, ly), (rx, ry) = corners[i]
                l = [np.column_stack([(self._hi if lx else self._lo)[i, :, 0],
                                      (self._hi if ly else self._lo)[i, :, 1]])]
                r = [np.column_stack([(self._hi if rx else self._lo)[i, :, 0],
                                      (self._hi if ry else self._lo)[i, :, 1]])]
            else:
                l, r = general[i]
            for side, new in ((left, l), (right, r)):
                if side:
                    # A tangency exactly at a node switches corners between pieces: join with the box edge.
                    # (A polynomial curve's end control points are its values at the ends, exactly.)
                    a, b = side[-1][-1], new[0][0]
                    if np.linalg.norm(b - a) > 1e-12 * max(1.0, np.abs(a).max()):
                        side.append(np.array([a, b]))
                side += new
        return left, right

    def _envelope_tangent_pieces(self, which):
        """:meth:`IntervalBezier.envelope_sides` of the pieces ``which`` (those that may have a horizontal or
        vertical tangency): ``{piece: (left, right)}``, lists of control polygons. The cuts are found piece by
        piece; the corner curves of all sub-intervals are cut out at once, by the blossoms ``P(a^(n-i), b^i)`` of
        §6.1 on stacked (sub-intervals, n+1, 2 dim) boxes (the operations of ``BezierCurve.segment``, so the
        same points). The cuts use the root finder of :meth:`IntervalBezier.envelope_sides`, for the same cuts."""
        from cagd_wb.core import bernstein as bn
        from cagd_wb.core.bezier import _real_roots_01
        n = self.degree
        subs = []                              # (piece, a, b, left corner, right corner)
        hods = np.diff(Interval._raw(self._lo, self._hi).mid(), axis=1) * max(n, 1)   # center hodographs
        for i in which:
            hod = hods[i]
            cuts = [0.0, 1.0]
            if n >= 2:
                for k in range(2):
                    if np.all(hod[:, k] > 0) or np.all(hod[:, k] < 0):
                        continue   # Bernstein coefficients of one strict sign: no root in [0, 1] (convex hull)
                    r = _real_roots_01(hod[:, k])
                    cuts.extend(r[(r > 1e-12) & (r < 1 - 1e-12)].tolist())
            cuts = np.unique(np.array(cuts))
            mids = 0.5 * (cuts[:-1] + cuts[1:])
            v = np.atleast_2d(bn.evaluate(hod, mids)) if n >= 1 else np.zeros((mids.size, 2))
            for a, b, (vx, vy) in zip(cuts[:-1], cuts[1:], v):
                sx, sy = (1.0 if vx >= 0 else -1.0), (1.0 if vy >= 0 else -1.0)
                # The corner furthest along the left normal (-sy, sx), and its opposite on the right.
                lc = (1 if -sy > 0 else 0, 1 if sx > 0 else 0)
                subs.append((int(i), float(a), float(b), lc, (1 - lc[0], 1 - lc[1])))
        if not subs:
            return {}
        piece = np.array([x[0] for x in subs])
        a = np.array([x[1] for x in subs])
        b = np.array([x[2] for x in subs])
        both = np.concatenate([self._lo[piece], self._hi[piece]], axis=2)        # (K, n+1, 4): lo x, y, hi x, y
        seg = _blossom_segments(both, a, b)
        out = {int(i): ([], []) for i in which}
        prev = {}
        for s_i, (i, aa, bb, lc, rc) in enumerate(subs):
            left, right = out[i]
            pts = both[s_i]

            def corner(cr, p=pts):   # C order: evaluate's matrix product then rounds as for a corner curve
                return np.ascontiguousarray(p[:, [2 * cr[0], 2 * cr[1] + 1]])

            if i in prev and prev[i][0] != lc:   # a tangency: a box edge joins the two corner curves
                basis = bn.basis(n, np.array([aa]))    # bernstein.evaluate's product, the basis made once
                for side, old, new in ((left, prev[i][0], lc), (right, prev[i][1], rc)):
                    p0, p1 = (basis @ corner(old))[0], (basis @ corner(new))[0]
                    if np.linalg.norm(p1 - p0) > 0:
                        side.append(np.array([p0, p1]))
            for side, cr in ((left, lc), (right, rc)):
                whole = (aa, bb) == (0.0, 1.0)
                side.append(corner(cr) if whole else seg[s_i][:, [2 * cr[0], 2 * cr[1] + 1]])
            prev[i] = (lc, rc)
        return out

    def _monotone_corners(self):
        """``(simple, corners)`` for every piece: simple when both coordinates of the center curve's hodograph
        have Bernstein coefficients of one strict sign (no root in [0, 1], so no tangency cut); corners are the
        left and right corners ``((x, y), (x, y))`` (1 = hi) of the direction of travel, as in
        :meth:`IntervalBezier.envelope_sides`."""
        c = Interval._raw(self._lo, self._hi).mid()                          # centers (12.21)
        n = self.degree
        hod = np.diff(c, axis=1) * max(n, 1)                                  # (P, n, 2)
        pos, neg = np.all(hod > 0, axis=1), np.all(hod < 0, axis=1)           # (P, 2)
        simple = np.all(pos | neg, axis=1) & (n >= 1)
        sx, sy = np.where(pos[:, 0], 1.0, -1.0), np.where(pos[:, 1], 1.0, -1.0)
        lc = np.column_stack([(-sy > 0).astype(int), (sx > 0).astype(int)])
        corners = [((int(a), int(b)), (1 - int(a), 1 - int(b))) for a, b in lc]
        return simple, corners

    def envelope_polygons(self):
        """:meth:`envelope` as control polygons (arrays (k+1, 2), Bézier curves on [0, 1]): the same loop."""
        from cagd_wb.core.interval import close_polygons
        left, right = self.envelope_side_polygons()
        c0 = self._pieces[0][2].center()
        c1 = self._pieces[-1][2].center()
        return close_polygons(left, right, c0[1] - c0[0], c1[-1] - c1[-2])

    def envelope(self):
        """Planar bands: the boundary as a closed loop of core BezierCurves (§12.2.4)."""
        from cagd_wb.core.interval import close_envelope
        left, right = self.envelope_sides()
        c0 = self._pieces[0][2].center()
        c1 = self._pieces[-1][2].center()
        return close_envelope(left, right, c0[1] - c0[0], c1[-1] - c1[-2])

    def corner_curves(self):
        """All 2^dim corner curves of every piece (for drawing 3-D bands): list of lists of BezierCurves."""
        import itertools
        out = []
        for _, _, ib in self._pieces:
            out.append([ib.corner_curve(c) for c in itertools.product((0, 1), repeat=self.dim)])
        return out

    def _stacked(self):
        """All pieces' control boxes as one Interval (P, N+1, dim) (the stacked Bézier layout)."""
        return Interval._raw(self._lo, self._hi)

    def piece_boxes(self, u):
        """Boxes of every piece at local parameters ``u`` in [0, 1]: ``(lo, hi)``, each (pieces, len(u), dim),
        the same boxes as ``ib.evaluate(u)`` of each piece, in one evaluation."""
        u = as_params(u, "u")[0].ravel()
        P = len(self._pieces)
        rows = np.repeat(np.arange(P), u.size)
        v = _iv_evaluate_rows(Interval._raw(self._lo[rows], self._hi[rows]), np.tile(u, P))
        return v.lo.reshape(P, u.size, -1), v.hi.reshape(P, u.size, -1)

    def _box_samples(self, samples):
        cache = self.__dict__.setdefault("_sample_cache", {})
        if samples not in cache:
            u = np.linspace(0.0, 1.0, samples + 1)
            P = len(self._pieces)
            rows = np.repeat(np.arange(P), u.size)
            v = _iv_evaluate_rows(Interval._raw(self._lo[rows], self._hi[rows]), np.tile(u, P))
            cache[samples] = (v.lo, v.hi)
        return cache[samples]

    def _nearest_box(self, p, samples, chunk=256):
        """``(dist, best)``: the distance from each point to the nearest of the sampled boxes, and that box's
        index (the first of equals), as a search of every box would give them.

        Pieces are screened by the hull of their sampled boxes: its distance is at most that of any of its
        boxes (also in floating point: every step is monotone), so a piece whose hull lies further than a box
        already measured holds no nearer box and is skipped."""
        lo, hi = self._box_samples(samples)
        P, S = len(self._pieces), samples + 1
        blo, bhi = lo.reshape(P, S, -1), hi.reshape(P, S, -1)
        hlo, hhi = blo.min(axis=1), bhi.max(axis=1)                              # (P, dim) hulls
        dist = np.empty(len(p))
        best = np.empty(len(p), dtype=int)
        for s in range(0, len(p), chunk):
            q = p[s:s + chunk]
            g = np.maximum(np.maximum(hlo[None] - q[:, None], q[:, None] - hhi[None]), 0.0)
            h2 = np.einsum("ijk,ijk->ij", g, g)                                 # (Q, P) hull distances^2
            near = h2.argmin(axis=1)
            g = np.maximum(np.maximum(blo[near] - q[:, None], q[:, None] - bhi[near]), 0.0)
            bound = np.einsum("ijk,ijk->ij", g, g).min(axis=1)                  # a box's distance^2
            pi, pc = np.nonzero(h2 <= bound[:, None])                           # point-major, pieces ascending
            g = np.maximum(np.maximum(blo[pc] - q[pi][:, None], q[pi][:, None] - bhi[pc]), 0.0)
            d2 = np.einsum("ijk,ijk->ij", g, g)                                 # (pairs, S)
            m, am = d2.min(axis=1), d2.argmin(axis=1)
            starts = np.flatnonzero(np.r_[True, pi[1:] != pi[:-1]])
            gmin = np.minimum.reduceat(m, starts)
            ismin = m == np.repeat(gmin, np.diff(np.r_[starts, m.size]))
            first = np.minimum.reduceat(np.where(ismin, np.arange(m.size), m.size), starts)
            best[s:s + chunk] = pc[first] * S + am[first]
            dist[s:s + chunk] = np.sqrt(gmin)
        return dist, best

    def _sharpen_basis(self, samples):
        """The interval basis at the 129 parameters around every sampled box j (they depend on j only):
        Interval ((samples + 1) * 129, N + 1), kept with the band (a value, like the sampled boxes)."""
        cache = self.__dict__.setdefault("_sharpen_cache", {})
        if samples not in cache:
            j = np.arange(samples + 1)
            u = np.linspace(np.maximum(j - 1, 0), np.minimum(j + 1, samples), 129, axis=1) / samples
            cache[samples] = interval_basis(self.degree, u.ravel())
        return cache[samples]

    def _sharpen(self, p, dist, best, samples, chunk=256):
        """Distance bounds sharpened near the best sampled box: 128 more boxes around it (points with dist > 0)."""
        todo = np.flatnonzero(dist > 0)
        for s in range(0, todo.size, chunk):
            ii = todo[s:s + chunk]
            piece, j = np.divmod(best[ii], samples + 1)
            sel = (j[:, None] * 129 + np.arange(129)[None, :]).ravel()
            rows = np.repeat(piece, 129)
            v = _iv_evaluate_rows(Interval._raw(self._lo[rows], self._hi[rows]), None,
                                  basis=self._sharpen_basis(samples)[sel])
            blo, bhi = v.lo.reshape(ii.size, 129, -1), v.hi.reshape(ii.size, 129, -1)
            q = p[ii][:, None, :]
            gap = np.maximum(np.maximum(blo - q, q - bhi), 0.0)
            dist[ii] = np.minimum(dist[ii], np.sqrt(np.einsum("kij,kij->ki", gap, gap).min(axis=1)))
        return dist

    def _search(self, q, depth, chunk=1024):
        """``(found, maybe)`` for points q (Q, dim): subdivision search of every piece at once, level by level.

        A sub-piece whose hull misses a point is dropped for it; the box of the piece at the sub-piece's
        middle parameter certifies "inside" (found); a point still in a hull at ``depth`` is undecided (maybe).
        """
        found = np.zeros(len(q), dtype=bool)
        maybe = np.zeros(len(q), dtype=bool)
        for s in range(0, len(q), chunk):
            f, m = self._search_chunk(q[s:s + chunk], depth)
            found[s:s + chunk], maybe[s:s + chunk] = f, m
        return found, maybe

    def _search_chunk(self, q, depth):
        P = len(self._pieces)
        found = np.zeros(len(q), dtype=bool)
        maybe = np.zeros(len(q), dtype=bool)
        clo, chi = self._lo, self._hi
        piece = np.arange(P)
        ua, ub = np.zeros(P), np.ones(P)
        for lev in range(depth + 1):
            hlo, hhi = clo.min(axis=1), chi.max(axis=1)                       # (K, dim) hulls
            hit = np.all((q[None] >= hlo[:, None]) & (q[None] <= hhi[:, None]), axis=2) & ~found[None]   # (K, Q)
            live = hit.any(axis=1)
            if not live.any():
                break
            k = np.flatnonzero(live)
            hit, clo, chi, piece, ua, ub = hit[k], clo[k], chi[k], piece[k], ua[k], ub[k]
            um = 0.5 * (ua + ub)
            box = _iv_evaluate_rows(Interval._raw(self._lo[piece], self._hi[piece]), um)
            inside = hit & np.all((q[None] >= box.lo[:, None]) & (q[None] <= box.hi[:, None]), axis=2)
            found |= inside.any(axis=0)
            hit &= ~inside
            live = hit.any(axis=1)
            if lev >= depth:
                maybe |= hit.any(axis=0)
                break
            k = np.flatnonzero(live)
            if not k.size:
                break
            left, right = _iv_de_casteljau_split(Interval._raw(clo[k], chi[k]), np.full(k.size, 0.5))
            clo = np.concatenate([left.lo, right.lo])
            chi = np.concatenate([left.hi, right.hi])
            piece = np.concatenate([piece[k], piece[k]])
            ua, ub = np.concatenate([ua[k], um[k]]), np.concatenate([um[k], ub[k]])
        return found, maybe

    def classify_points(self, points, samples=64, depth=12):
        """Parameter-free test: does each point lie in the region the band covers (the union of its boxes)?

        Returns ``(status, distance)``: status 1 certainly inside (in some box ``[P](t)`` at a sampled t),
        -1 certainly outside (outside a rigorous hull of every piece's boxes, refined by subdivision),
        0 undecided at this resolution; distance is an upper bound of the distance to the region (0 inside),
        from ``samples`` boxes a piece sharpened by 128 more around the nearest one.
        """
        p = np.atleast_2d(as_array(points, "points"))
        samples = as_count(samples, "samples", minimum=1, maximum=4096)
        depth = as_count(depth, "depth", minimum=0, maximum=40)
        if p.shape[1] != self.dim:
            raise GeometryError(f"points must have {self.dim} coordinates, got {p.shape[1]}")
        dist, best = self._nearest_box(p, samples)
        dist = self._sharpen(p, dist, best, samples)
        status = np.where(dist == 0, 1, 0)
        todo = np.flatnonzero(status == 0)
        if todo.size:
            found, maybe = self._search(p[todo], depth)
            status[todo[found]] = 1
            dist[todo[found]] = 0.0
            status[todo[~found & ~maybe]] = -1
        return status, dist


# --- approximate ---------------------------------------------------------------------------------------
def _hermite_pieces(Ld, Rd, bound, hh, N):
    """Vectorized (12.51)+(12.52): interval control boxes (N+1, P, dim) of every piece."""
    m = N // 2 - 1
    n = 2 * m + 1
    Lu = [Ld[j] * (hh ** j) for j in range(m + 1)]
    Ru = [Rd[j] * (hh ** j) for j in range(m + 1)]
    b = [None] * (n + 1)
    for k in range(m + 1):
        accl = accr = None
        for j in range(k + 1):
            cst = interval_const(math.comb(k, j) * math.factorial(n - j), math.factorial(n))
            tl = cst * Lu[j]
            tr = cst * Ru[j] * float((-1) ** j)
            accl = tl if accl is None else accl + tl
            accr = tr if accr is None else accr + tr
        b[k], b[n - k] = accl, accr
    coef = _iv_elevate(stack(b))
    kappa = interval_const((-1) ** (m + 1), math.comb(N, m + 1) * math.factorial(N))
    rem = bound * (hh ** N) * kappa
    mid = coef[m + 1] + rem
    lo, hi = coef.lo.copy(), coef.hi.copy()
    lo[m + 1], hi[m + 1] = mid.lo, mid.hi
    return lo, hi


def _greedy(t, rlo, rhi, target, N, extra=0.0, limit=None):
    """Longest feasible runs of cells from the left: node indices into t (``extra``: width added per coordinate).

    A cell that fails alone is a one-cell bad piece; runs of them are taken in one step (vectorized), so a
    coarse grid costs no Python loop per cell. With ``limit``, gives up (returns ``(None, bad)``) as soon as
    more than ``limit`` feasible pieces are found."""
    kappa = 1.0 / (math.comb(N, N // 2) * math.factorial(N)) * _max_basis(N)[N // 2]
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
            window = min(M - i, 16)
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
                window = min(M - i, window * 4)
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
    return size * unit, slack * unit, max(MIN_REL_TOL * size, 64.0 * slack) * unit


def _check_degree(degree):
    N = as_degree(degree, "degree", minimum=2, maximum=_MAX_BAND_DEGREE)
    if N % 2:
        raise DegreeError(f"degree: the interval degree must be even and >= 2 (Hermite order N/2 - 1), got {N}")
    return N


def certifiable_tol(curve, degree=4):
    """The smallest ``tol`` that :func:`approximate` accepts for ``curve``: below it the boxes would be
    dominated by rounding (of our arithmetic, or of a power-basis evaluator such as OpenCASCADE's)."""
    return _tol_floor(provider_for(curve, _check_degree(degree)))[2]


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
    """Split every cell marked in ``refine`` into four (vectorized); bounds recomputed on the new cells only."""
    k = np.where(refine, 4, 1)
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


def approximate(curve, tol, degree=4, domain=None, allow_gaps=False, max_pieces=MAX_PIECES):
    """Certified interval spline (§12.4) around ``curve``, every box diagonal <= ``tol``.

    ``curve``: a core :class:`~cagd_wb.core.bezier.BezierCurve` (polynomial or rational),
    :class:`~cagd_wb.core.bspline.BSplineCurve`, :class:`Arc`, a FreeCAD edge or Part curve (through
    :mod:`cagd_wb.occ.interval_edges`), or any object following the curve protocol (module docstring),
    e.g. an offset curve. ``degree``: N, even >= 2 (Hermite order N/2 - 1; 4 is the seed's (12.77)).
    ``domain``: a sub-range of the curve's parameters. ``allow_gaps``: instead of raising
    :class:`~cagd_wb.errors.CertificationError` where the derivative bound cannot be certified, leave those
    ranges out and list them in ``band.gaps``.

    Work is bounded by ``max_pieces``: the cell grid never exceeds ``16 max_pieces`` cells, nor the greedy
    pass ``4 max_pieces`` pieces, nor the band ``max_pieces`` pieces; beyond that a :class:`ResourceError`
    names ``max_pieces`` (a 1e6-radian arc at tol 1e-3 needs about 1.5e6 pieces). The computation runs on
    the curve divided by a power of two (exact), so it behaves the same at size 1e-300 and 1e300.
    """
    tol = as_tolerance(tol, "tol")
    N = _check_degree(degree)
    max_pieces = as_count(max_pieces, "max_pieces", minimum=1, error=ResourceError)
    if not isinstance(allow_gaps, (bool, np.bool_)):
        raise GeometryError(f"allow_gaps: expected True or False, got {allow_gaps!r}")
    prov = provider_for(curve, N)
    a, b = prov.domain
    if domain is not None:
        a, b = _check_domain(domain, a, b)
    size, slack_u, floor = _tol_floor(prov)
    if tol < floor:
        raise ToleranceError(f"tol: {tol:g} is below what double precision can certify for this curve (size "
                             f"{size:g}, evaluator rounding {slack_u:.2g}): use tol >= {floor:.3g}")
    unit = float(getattr(prov, "unit", 1.0))
    tol_s = tol / unit                       # a power of two: exact
    slack = float(getattr(prov, "slack", 0.0))
    psize = float(getattr(prov, "size", 1.0))
    cell_budget = _MIN_CELLS * max_pieces
    breaks = np.asarray(prov.breaks, dtype=float)
    breaks = np.unique(np.concatenate([[a, b], breaks[(breaks > a) & (breaks < b)]]))
    if breaks.size - 1 > max_pieces:
        raise _too_many(tol, max_pieces, f"{breaks.size - 1} parameter ranges between breakpoints")
    target = 0.97 * tol_s
    extra = 2.0 * max(slack, PAD * psize) * (1 + 1e-6)
    node_runs = []    # (t array of nodes) per certified run
    gaps = []
    cells_used = 0
    rowwise = getattr(prov, "rowwise", False)
    grids = []
    edges = np.asarray(getattr(prov, "cell_edges", ()), dtype=float)
    for ra, rb in zip(breaks[:-1], breaks[1:]):
        t = np.linspace(ra, rb, 17)
        t[-1] = rb
        # Cells never straddle a span boundary (the N-th derivative jumps there).
        grids.append(np.unique(np.concatenate([t, edges[(edges > ra) & (edges < rb)]])))
    first = _run_cell_bounds(prov, grids, N) if rowwise else None
    whole = _whole_runs(grids, first, target, N, extra) if rowwise else np.zeros(len(grids), dtype=bool)
    for r_i, (ra, rb) in enumerate(zip(breaks[:-1], breaks[1:])):
        t = grids[r_i]
        if first is not None:
            rlo, rhi = first[r_i]
        else:
            R = prov.cell_bounds(t[:-1], t[1:], N)
            rlo, rhi = R.lo.copy(), R.hi.copy()
        if whole[r_i]:
            # One piece over the whole run, of enough cells: what the greedy pass returns, without refining.
            cells_used += len(t) - 1
            node_runs.append((np.array([0, len(t) - 1]), t, rlo, rhi))
            continue
        min_cell = max(abs(rb - ra), abs(ra), abs(rb)) * 2.0 ** -40
        for _ in range(40):
            idx, bad = _greedy(t, rlo, rhi, target, N, extra, limit=4 * max_pieces)
            if idx is None:
                raise _too_many(tol, max_pieces, f"more than {4 * max_pieces} pieces on a grid of {len(t) - 1} cells")
            counts = np.diff(idx)
            refine = np.repeat(counts < _MIN_CELLS, counts)
            refine &= np.diff(t) > min_cell
            if not refine.any():
                break
            grown = cells_used + len(t) - 1 + 3 * int(refine.sum())
            if grown > cell_budget:
                raise _too_many(tol, max_pieces, f"the cell grid would pass {cell_budget} cells")
            t, rlo, rhi = _refine_cells(prov, t, rlo, rhi, refine, N)
        cells_used += len(t) - 1
        idx, bad = _greedy(t, rlo, rhi, target, N, extra)
        if bad:
            # Cells that cannot meet tol at the finest resolution: no certified bound there.
            bad_ranges = _merge([(t[i], t[i + 1]) for i in bad])
            if not allow_gaps:
                r0 = bad_ranges[0]
                raise CertificationError(f"could not certify a derivative bound on [{r0[0]:.9g}, {r0[1]:.9g}] "
                                         "(a cusp or singularity?); pass allow_gaps=True to leave it out")
            gaps += bad_ranges
            # Split the run around the bad cells.
            bad_set = set(bad)
            seg = []
            for p_i in range(len(idx) - 1):
                i0, i1 = idx[p_i], idx[p_i + 1]
                if i0 in bad_set and i1 - i0 == 1:
                    if len(seg) > 1:
                        node_runs.append((np.array(seg), t, rlo, rhi))
                    seg = []
                    continue
                if not seg:
                    seg = [i0]
                seg.append(i1)
            if len(seg) > 1:
                node_runs.append((np.array(seg), t, rlo, rhi))
        else:
            node_runs.append((idx, t, rlo, rhi))
    if not node_runs:
        raise CertificationError("no part of the curve could be certified")
    ranges, los, his, diags = [], [], [], []
    # Providers whose bounds are computed row by row (the same numbers in one call as in many) build every
    # piece of every run at once; others run by run, as their bound functions were asked before.
    groups = [node_runs] if rowwise else [[run] for run in node_runs]
    for group in groups:
        # Piece bounds: hull of the cells' enclosures.
        pieces = []
        for idx, t, rlo, rhi in group:
            pieces += [(t[i0], t[i1], rlo[i0:i1].min(axis=0), rhi[i0:i1].max(axis=0))
                       for i0, i1 in zip(idx[:-1], idx[1:])]
        for _ in range(60):
            if len(ranges) + len(pieces) > max_pieces:
                raise _too_many(tol, max_pieces, f"{len(ranges) + len(pieces)} pieces")
            lo, hi, diag = _build(prov, pieces, N, slack)
            over = diag > tol_s
            if not over.any():
                break
            pieces = _split_pieces(prov, pieces, over, N, tol, rowwise)
        else:
            raise CertificationError(f"tol {tol:g} could not be met after 60 rounds of splitting")
        ranges += [(pc[0], pc[1]) for pc in pieces]
        los.append(lo)
        his.append(hi)
        diags.append(diag)
    lo = np.concatenate([np.moveaxis(x, 0, 1) for x in los])
    hi = np.concatenate([np.moveaxis(x, 0, 1) for x in his])
    diag = np.concatenate(diags)
    if unit != 1.0:   # back to the curve's units: multiplying by a power of two is exact
        with np.errstate(over="ignore"):
            lo, hi, diag = lo * unit, hi * unit, diag * unit
        if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
            raise ResourceError("the band's boxes overflow double precision (the curve reaches the largest double)")
    return IntervalSpline(ranges, lo, hi, tol, diag, gaps)


def _run_cell_bounds(prov, grids, N):
    """``[(rlo, rhi)]``: the N-th derivative bounds of the cells of every grid, in one call (row-wise providers)."""
    ta = np.concatenate([t[:-1] for t in grids])
    tb = np.concatenate([t[1:] for t in grids])
    R = prov.cell_bounds(ta, tb, N)
    cuts = np.cumsum([len(t) - 1 for t in grids])[:-1]
    return list(zip(np.split(R.lo, cuts), np.split(R.hi, cuts)))


def _whole_runs(grids, bounds, target, N, extra):
    """For each run: does every prefix of its cells pass the greedy test, over at least ``_MIN_CELLS`` cells?

    Then :func:`_greedy` takes the whole run as one piece (it accepts the longest run of passing prefixes)
    and no cell is refined. Runs of one cell count are tested together, with the greedy pass's arithmetic
    (the same running hulls and widths, element by element)."""
    kappa = 1.0 / (math.comb(N, N // 2) * math.factorial(N)) * _max_basis(N)[N // 2]
    out = np.zeros(len(grids), dtype=bool)
    sizes = np.array([len(t) - 1 for t in grids])
    for M in np.unique(sizes):
        if M < _MIN_CELLS:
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


def _blossom_segments(ctrl, a, b):
    """Control points of the pieces over [a_k, b_k] of the curves ctrl (K, n+1, d), each reparametrized to
    [0, 1]: point i is the blossom ``P(a^(n-i), b^i)`` (§6.1), de Casteljau with one argument a level, as in
    :func:`cagd_wb.core.bernstein.segment`, on every curve and every point at once."""
    K, n1, _ = ctrl.shape
    n = n1 - 1
    rows = np.arange(n1)
    pts = np.broadcast_to(ctrl[:, None], (K, n1) + ctrl.shape[1:]).copy()     # (K, i, points, d)
    for lev in range(n):
        u = np.where(lev < n - rows[None, :], a[:, None], b[:, None])[:, :, None, None]
        pts = pts[:, :, :-1] + u * (pts[:, :, 1:] - pts[:, :, :-1])
    return pts[:, :, 0]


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
    hh = (_iv(t1) - t0).reshape(-1, 1)
    with np.errstate(invalid="ignore", over="ignore"):
        lo, hi = _hermite_pieces(Ld, Rd, Interval._raw(blo, bhi), hh, N)
    scale = np.maximum(np.abs(lo), np.abs(hi)).max(axis=(0, 2))          # (P,)
    pad = _up(np.maximum(PAD * scale, slack))[None, :, None]
    lo, hi = np.nextafter(lo - pad, -np.inf), np.nextafter(hi + pad, np.inf)
    w = _up(hi - lo)
    mags = np.maximum(np.abs(lo), np.abs(hi)).max(axis=0)                 # (P, dim)
    # max_t sum w_k B_k(t) <= c + sum (w_k - c) max B_k with c = min_k w_k (the basis sums to 1): exact for the
    # uniform pad, (12.64) for the middle box.
    c = w.min(axis=0)
    W = _up((c + ((w - c) * _max_basis(N)[:, None, None]).sum(axis=0) + eval_rounding(N, mags)) * (1 + 2.0 ** -46))
    with np.errstate(invalid="ignore", over="ignore"):
        diag = _up(np.sqrt(np.sum(W * W, axis=1)) * (1 + 2.0 ** -48))
    diag = np.where(np.isfinite(diag), diag, np.inf)
    return lo, hi, diag

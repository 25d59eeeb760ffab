"""Interval Bézier curves (seed §12.2): :class:`IntervalBezier`, its envelope (§12.2.4), :func:`close_envelope`.

A Bézier curve with box control points (12.15), any dimension; evaluation inside and outside [0, 1]
(12.25)-(12.29), subdivision (12.19)-(12.20), elevation, hodograph (§12.2.5), width (12.10), envelope (§12.2.4),
containment of points and of whole curves. Built on the low-level API :mod:`cagd_wb.core.interval.bernstein`.
"""
import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.interval.arith import Interval, iv, stack
from cagd_wb.core.interval.bernstein import (eval_rounding, iv_de_casteljau_split, iv_elevate, iv_evaluate,
                                             iv_hodograph, iv_multiply, max_basis, real_roots_01, round_up)
from cagd_wb.core.validate import MAX_DEGREE, as_array, as_count, as_order, as_params, as_points, as_real
from cagd_wb.errors import DegreeError, DomainError, GeometryError


class IntervalBezier:
    """An interval Bézier curve ``[P](t) = sum [P_k] B_k^n(t)`` (12.15) with box control points.

    ``IntervalBezier(lo, hi)``: the box corners, arrays of shape ``(n+1, dim)`` with ``lo <= hi``.
    For ``t`` in [0, 1] the curve's value is the box ``[sum lo_k B_k, sum hi_k B_k]`` (12.8), (12.23);
    outside it the error grows as in (12.27)-(12.28). Every result is an enclosure in floating point.
    """

    def __init__(self, lo, hi=None):
        lo = as_array(lo, "lo", finite=False)
        hi = lo if hi is None else as_array(hi, "hi", finite=False)
        for name, a in (("lo", lo), ("hi", hi)):
            if a.ndim != 2 or a.shape[0] < 1 or a.shape[1] < 1:
                raise GeometryError(f"interval control points ({name}) must have shape (n+1, dim), got {a.shape}")
            bad = ~np.isfinite(a)
            if bad.any():
                raise GeometryError(f"interval control point {int(np.argwhere(bad)[0][0])} ({name}) is not finite")
        if lo.shape != hi.shape:
            raise GeometryError(f"lo and hi must have the same shape, got {lo.shape} and {hi.shape}")
        if np.any(lo > hi):
            k = int(np.argwhere(lo > hi)[0][0])
            raise GeometryError(f"interval control point {k} has lo > hi")
        self._c = Interval.trusted(lo.copy(), hi.copy())
        self._c.lo.flags.writeable = False
        self._c.hi.flags.writeable = False

    @classmethod
    def from_interval(cls, ctrl):
        """From an :class:`Interval` of shape (n+1, dim) (trusted: produced by rigorous operations)."""
        obj = object.__new__(cls)
        obj._c = Interval.trusted(np.array(ctrl.lo, dtype=float), np.array(ctrl.hi, dtype=float))
        obj._c.lo.flags.writeable = False
        obj._c.hi.flags.writeable = False
        return obj

    @classmethod
    def from_bezier(cls, curve):
        """A degenerate interval curve equal to a polynomial core :class:`BezierCurve` (on its [0, 1] form)."""
        if curve.weights is not None:
            raise GeometryError("a rational curve is not a polynomial interval curve; use approximate()")
        return cls(curve.points, curve.points)

    @classmethod
    def centered(cls, center, error):
        """From centered form ``center_k + e_k [i]`` (12.21)."""
        return cls.from_interval(Interval.centered(np.asarray(center, float), np.asarray(error, float)))

    # --- values --------------------------------------------------------------------------------
    @property
    def lo(self):
        return self._c.lo

    @property
    def hi(self):
        return self._c.hi

    @property
    def control(self):
        """The control boxes as an :class:`Interval` of shape (n+1, dim)."""
        return self._c

    @property
    def degree(self):
        return self._c.shape[0] - 1

    @property
    def dim(self):
        return self._c.shape[1]

    def center(self):
        """Center control points (12.21): the center curve of (12.23)."""
        return self._c.mid()

    def error(self):
        """Error vectors ``e_k`` (12.21), rounded up."""
        return self._c.rad()

    def center_curve(self):
        """The center curve ``[P]-bar(t)`` (12.23) as a core :class:`BezierCurve`."""
        c = self.center()
        if c.shape[0] == 1:
            c = np.vstack([c, c])
        return BezierCurve(c)

    def __repr__(self):
        return f"IntervalBezier(degree={self.degree}, dim={self.dim})"

    # --- evaluation (12.25)-(12.29) ------------------------------------------------------------
    def evaluate_interval(self, t):
        """``[P](t)`` as an :class:`Interval` of shape (N, dim) for a scalar, array or Interval t."""
        if isinstance(t, Interval):
            return iv_evaluate(self._c, t.reshape(-1))
        t, _ = as_params(t, "t")
        return iv_evaluate(self._c, t.ravel())

    def evaluate(self, t, chunk=200000):
        """``(lo, hi)``, each (N, dim): the box ``[P](t)`` at every t (any real t; (12.27) outside [0, 1])."""
        t = as_params(t, "t")[0].ravel()
        lo = np.empty((t.size, self.dim))
        hi = np.empty((t.size, self.dim))
        for s in range(0, t.size, chunk):
            v = self.evaluate_interval(t[s:s + chunk])
            lo[s:s + chunk], hi[s:s + chunk] = v.lo, v.hi
        return lo, hi

    def contains(self, points, t):
        """For each (point, parameter) pair: does the point lie in the box ``[P](t)``? Bool array (N,)."""
        p = np.atleast_2d(as_array(points, "points"))
        t = as_params(t, "t")[0].ravel()
        if p.shape != (t.size, self.dim):
            raise GeometryError(f"points must have shape ({t.size}, {self.dim}), got {p.shape}")
        lo, hi = self.evaluate(t)
        return np.all((lo <= p) & (p <= hi), axis=1)

    # --- measures ------------------------------------------------------------------------------
    def width(self):
        """(12.10) per coordinate: ``integral_0^1 (p_max - p_min) dt = sum (b_k - a_k) / (n+1)`` (rounded up)."""
        w = round_up(self._c.hi - self._c.lo)
        return round_up(round_up(w.sum(axis=0) * (1 + 2.0 ** -50)) / (self.degree + 1))

    def max_box_width(self):
        """Upper bound of ``max_[0,1] (hi(t) - lo(t))`` per coordinate, as :meth:`evaluate` returns it.

        ``sum w_k max B_k^n`` bounds the exact box; :func:`eval_rounding` adds the outward rounding of the
        evaluation itself.
        """
        w = round_up(self._c.hi - self._c.lo)
        c = w.min(axis=0)   # the basis sums to 1: a width common to every box adds exactly itself
        exact = c + ((w - c) * max_basis(self.degree)[:, None]).sum(axis=0)
        return round_up((exact + eval_rounding(self.degree, self._c.mag().max(axis=0))) * (1 + 2.0 ** -48))

    def max_diagonal(self):
        """Upper bound of the largest box diagonal ``|hi(t) - lo(t)|`` over [0, 1]."""
        w = self.max_box_width()
        return float(round_up(np.sqrt(np.sum(w * w)) * (1 + 2.0 ** -48)))

    # --- new curves ----------------------------------------------------------------------------
    def subdivide(self, t):
        """Interval de Casteljau at t (12.19)-(12.20): ``(left on [0, t], right on [t, 1])``, each on [0, 1].

        No ballooning for t in (0, 1) (§12.2.3); outside [0, 1] the pieces are valid but inflate.
        """
        t = as_real(t, "t", error=DomainError)
        if t in (0.0, 1.0):
            raise DomainError(f"t: cannot subdivide at t = {t}")
        ctrl = self._c.reshape(1, *self._c.shape)
        left, right = iv_de_casteljau_split(ctrl, np.array([t]))
        return IntervalBezier.from_interval(left[0]), IntervalBezier.from_interval(right[0])

    def segment(self, a, b):
        """The piece over [a, b] (0 <= a < b <= 1) reparametrized to [0, 1], enclosing every curve of the set."""
        a, b = as_real(a, "a", error=DomainError), as_real(b, "b", error=DomainError)
        if not 0.0 <= a < b <= 1.0:
            raise DomainError(f"segment needs 0 <= a < b <= 1, got [{a}, {b}]")
        cur = self
        if b < 1.0:
            cur, _ = cur.subdivide(b)
        if a > 0.0:
            # (a / b) rounded: the split lands within an ulp of a; the enclosure is of the piece actually cut.
            _, cur = cur.subdivide(a / b)
        return cur

    def elevate(self, r=1):
        """Degree elevation by r (§2.4 on intervals): the same set of curves, r more boxes."""
        r = as_order(r, "r", maximum=MAX_DEGREE)
        c = self._c
        for _ in range(r):
            c = iv_elevate(c)
        return IntervalBezier.from_interval(c)

    def hodograph(self):
        """Interval hodograph (§12.2.5): boxes ``n ([P_(k+1)] - [P_k])`` bounding the tangent of every curve
        with ``P_k in [P_k]`` (not of a curve whose control points move with t; see the seed's caveat)."""
        if self.degree < 1:
            raise DegreeError("a degree-0 interval curve has no hodograph")
        return IntervalBezier.from_interval(iv_hodograph(self._c))

    def translate(self, box):
        """Add an interval (or vector) to every control box: ``[P_k] + [v]`` (12.13)."""
        return IntervalBezier.from_interval(self._c + iv(box))

    # --- containment ---------------------------------------------------------------------------
    def contains_curve(self, curve, max_depth=24, slack=0.0, max_nodes=4000):
        """Does ``curve(t)`` lie in ``[P](t)`` for every t in [0, 1] (curve on its own interval mapped to [0, 1])?

        ``curve`` is a core :class:`BezierCurve` (polynomial or rational) or IntervalBezier-free array of
        control points. Certified with interval Bernstein coefficients: ``Q - Lo >= 0`` and ``Hi - Q >= 0``
        (times the weight for rational Q), refined by subdivision. Returns ``(inside, t, excess)``:
        ``(True, None, 0.0)`` certified inside; ``(False, t, d)`` certified outside at parameter ``t`` by
        ``d``; ``(None, t, 0.0)`` undecided within ``max_depth`` subdivisions or ``max_nodes`` tests (a
        curve touching the boundary). ``slack`` >= 0 widens the band for the test (touching counts inside).
        """
        max_depth = as_count(max_depth, "max_depth", minimum=0, maximum=60)
        max_nodes = as_count(max_nodes, "max_nodes", minimum=1, maximum=10 ** 7)
        slack = as_real(slack, "slack", lo=0.0)
        if isinstance(curve, BezierCurve):
            h = curve.homogeneous()
            rational = curve.is_rational
        else:
            pts = as_points(curve, "curve")
            h = np.hstack([pts, np.ones((len(pts), 1))])
            rational = False
        if h.shape[1] - 1 != self.dim:
            raise GeometryError(f"curve has dimension {h.shape[1] - 1}, the interval curve {self.dim}")
        q = iv(h[:, :-1])
        w = iv(h[:, -1:])
        lo, hi = iv(self._c.lo - slack), iv(self._c.hi + slack)
        if rational:
            wlo, whi = iv_multiply(w, lo), iv_multiply(w, hi)
        else:
            wlo, whi = lo, hi
        # Bring both to one degree.
        while q.shape[0] < wlo.shape[0]:
            q = iv_elevate(q)
        while wlo.shape[0] < q.shape[0]:
            wlo, whi = iv_elevate(wlo), iv_elevate(whi)
        diffs = stack([q - wlo, whi - q], axis=0)          # (2, m+1, dim): both must be >= 0
        d = Interval.trusted(np.moveaxis(diffs.lo, 1, 0).reshape(q.shape[0], -1),
                             np.moveaxis(diffs.hi, 1, 0).reshape(q.shape[0], -1))   # (m+1, 2*dim)
        stackq = [(d, 0.0, 1.0, 0)]
        undecided = None
        nodes = 0
        while stackq:
            c, a, b, depth = stackq.pop()
            nodes += 1
            if np.all(c.lo >= 0):
                continue
            # Any end coefficient is the exact value there: certified outside when its upper bound < 0.
            for idx, tt in ((0, a), (-1, b)):
                if np.any(c.hi[idx] < 0):
                    return False, tt, float(-c.hi[idx].min())
            mid = iv_evaluate(c, np.array([0.5]))
            if np.any(mid.hi[0] < 0):
                return False, 0.5 * (a + b), float(-mid.hi[0].min())
            if depth >= max_depth or nodes >= max_nodes:
                undecided = undecided if undecided is not None else 0.5 * (a + b)
                continue
            left, right = iv_de_casteljau_split(c.reshape(1, *c.shape), np.array([0.5]))
            m = 0.5 * (a + b)
            stackq.append((right[0], m, b, depth + 1))
            stackq.append((left[0], a, m, depth + 1))
        if undecided is not None:
            return None, undecided, 0.0
        return True, None, 0.0

    # --- envelope (§12.2.4) --------------------------------------------------------------------
    def corner_curve(self, corner):
        """The Bézier curve through one corner of every box: ``corner`` is a tuple of 0 (lo) / 1 (hi)."""
        pts = np.where(np.asarray(corner, dtype=bool)[None, :], self.hi, self.lo)
        if pts.shape[0] == 1:
            pts = np.vstack([pts, pts])
        return BezierCurve(pts)

    def envelope_sides(self):
        """The two sides of the region's boundary (§12.2.4) for a planar curve.

        Returns ``(left, right, breaks)``: ``left`` and ``right`` are lists of core BezierCurves (corner curves
        over parameter sub-intervals, and degree-1 segments at horizontal/vertical tangencies of the center
        curve) running from t = 0 to t = 1, on the left and on the right of the direction of travel.
        """
        if self.dim != 2:
            raise GeometryError(f"the envelope (§12.2.4) is built for planar interval curves, got dim {self.dim}")
        c = self.center()
        hod = np.diff(c, axis=0) * max(self.degree, 1)
        cuts = [0.0, 1.0]
        if self.degree >= 2:
            for k in range(2):
                r = real_roots_01(hod[:, k])
                cuts.extend(r[(r > 1e-12) & (r < 1 - 1e-12)].tolist())
        cuts = np.unique(np.array(cuts))

        def direction(t):
            v = bn.evaluate(hod, t) if self.degree >= 1 else np.zeros(2)
            return np.where(v >= 0, 1.0, -1.0)

        left, right = [], []
        prev = None
        corner_curves = {}

        def corner_curve(corner):     # each corner curve built once (a value)
            if corner not in corner_curves:
                corner_curves[corner] = self.corner_curve(corner)
            return corner_curves[corner]

        for a, b in zip(cuts[:-1], cuts[1:]):
            sx, sy = direction(0.5 * (a + b))
            # The corner furthest along the left normal (-sy, sx), and its opposite on the right.
            lc = (1 if -sy > 0 else 0, 1 if sx > 0 else 0)
            rc = (1 - lc[0], 1 - lc[1])
            if prev is not None and prev[0] != lc:   # a tangency: a box edge joins the two corner curves
                for side, old, new in ((left, prev[0], lc), (right, prev[1], rc)):
                    p0 = corner_curve(old).evaluate(a)
                    p1 = corner_curve(new).evaluate(a)
                    if np.linalg.norm(p1 - p0) > 0:
                        side.append(BezierCurve([p0, p1], interval=(0.0, 1.0)))
            for side, corner in ((left, lc), (right, rc)):
                cc = corner_curve(corner)
                side.append(cc.segment(a, b).reparametrize(0.0, 1.0) if (a, b) != (0.0, 1.0) else cc)
            prev = (lc, rc)
        return left, right, cuts

    def envelope(self):
        """The boundary of the region covered for t in [0, 1] (§12.2.4), a closed loop of core BezierCurves.

        Left side forward, the end box's leading edges, right side backward, the start box's trailing
        edges. Corner curves have the curve's degree; straight segments appear at horizontal and vertical
        tangencies ("equal in width to twice the interval error") and at the two end caps.
        """
        left, right, _ = self.envelope_sides()
        c = self.center()
        d0, d1 = (c[1] - c[0], c[-1] - c[-2]) if self.degree >= 1 else (np.ones(2), np.ones(2))
        return close_envelope(left, right, d0, d1)


def close_envelope(left, right, d_start, d_end):
    """Join a left and a right side (lists of BezierCurves, both from start to end) into a closed loop.

    The end cap runs over the end box's leading corner (furthest along ``d_end``), the start cap over
    the start box's trailing corner (furthest against ``d_start``).
    """
    loop = list(left)
    end_l, end_r = left[-1].evaluate(left[-1].interval[1]), right[-1].evaluate(right[-1].interval[1])
    start_l, start_r = left[0].evaluate(left[0].interval[0]), right[0].evaluate(right[0].interval[0])

    def cap(p, q, d, sign):
        # Along two box edges: p -> corner -> q, where the corner shares one coordinate with each.
        c1, c2 = np.array([q[0], p[1]]), np.array([p[0], q[1]])
        corner = c1 if sign * np.dot(c1 - c2, d) >= 0 else c2
        segs = []
        for a, b in ((p, corner), (corner, q)):
            if np.linalg.norm(b - a) > 0:
                segs.append(BezierCurve([a, b]))
        return segs

    loop += cap(end_l, end_r, np.asarray(d_end, float), 1.0)
    loop += [c.reverse() for c in reversed(right)]
    loop += cap(start_r, start_l, np.asarray(d_start, float), -1.0)
    return loop


def close_polygons(left, right, d_start, d_end):
    """:func:`close_envelope` on control polygons (arrays (k+1, 2) of Bézier curves on [0, 1], whose end
    control points are their end values): the same closed loop, as polygons."""
    loop = list(left)
    end_l, end_r = left[-1][-1], right[-1][-1]
    start_l, start_r = left[0][0], right[0][0]

    def cap(p, q, d, sign):
        c1, c2 = np.array([q[0], p[1]]), np.array([p[0], q[1]])
        corner = c1 if sign * np.dot(c1 - c2, d) >= 0 else c2
        return [np.array([a, b]) for a, b in ((p, corner), (corner, q)) if np.linalg.norm(b - a) > 0]

    loop += cap(end_l, end_r, np.asarray(d_end, float), 1.0)
    loop += [p[::-1] for p in reversed(right)]
    loop += cap(start_r, start_l, np.asarray(d_start, float), -1.0)
    return loop


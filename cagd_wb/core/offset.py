"""Offset curves of planar curves (seed ch. 8): exact offsets, cusps, certified approximation, trimming.

``OffsetCurve(base, distance)`` is the exact offset (8.2)

    O(t) = P(t) + d (y'(t), -x'(t)) / sqrt(x'(t)^2 + y'(t)^2)

of a planar polynomial or rational Bézier curve or B-spline curve ``P``. A positive distance lies on the
right of the direction of travel, the seed's sign and OCC's ``Part.OffsetCurve(curve, d, Vector(0, 0, 1))``.
Curves in 3-D are accepted when they lie in a plane ``z = const`` (the result keeps that z).

With the signed curvature ``kappa = (x'y'' - y'x'') / |P'|^3`` (positive turning left) the Frenet formulas
give ``O' = P' (1 + d kappa)``: the offset runs parallel to the base where ``1 + d kappa > 0`` and backwards
between two cusps, where the radius of curvature on the offset side is smaller than ``|d|`` (§8, fig. 8.2).

- :meth:`OffsetCurve.cusps` solves ``1 + d kappa = 0``. That equation holds a square root; squared it is the
  Bernstein polynomial ``f = d^2 K^2 - (D.D)^3`` (degree 6n-6 for a polynomial piece of degree n, with
  ``D = P'`` and ``K = x'y'' - y'x''``; degree 12n-6 for a rational piece with ``D = H'w - Hw'`` and
  ``K = w^3 det(H, H', H'')``), whose roots with ``d K < 0`` are the cusps. The roots come from the
  Bernstein root finder (ch. 9) and are polished by Newton's method on ``f`` (simple roots: the other factor
  ``d K + |D|^3`` is ``2 d K != 0`` there).
- :meth:`OffsetCurve.approximate` fits a B-spline of any degree >= 2 by least squares with knots equidistributed
  by ``|O^(p+1)|^(1/(p+1))``, broken at cusps (C0, the cusp point exact) and with span boundaries at
  inflections and at the base's knots, and proves its distance from the exact offset with interval
  arithmetic (ch. 12) with outward rounding: for every parameter box ``[t]`` with centre m,
  ``E([t]) ⊂ E(m) + (O'([t]) - A'([t])) ([t] - m)`` (the mean value form), where ``O'`` is enclosed from
  interval Bernstein bounds of ``P'`` and ``P''`` (ch. 12, (12.69)), intersected with the second-order
  form ``E(m) + E'(m) ([t] - m) + E''([t]) ([t] - m)^2 / 2`` (``O''`` through ``P'''`` as well), and the
  boxes are bisected until the bound is certified (each round bounds the boxes of all spans in one pass).
  The bound returned is a proven upper bound of ``max_t |A(t) - O(t)|`` for the exact mathematical curves (the B-spline with its stored floating-point poles).
- :meth:`OffsetCurve.trimmed` removes local loops (between cusps) and global self-intersections: the
  approximant is split at its self-intersections and a piece is kept when its points lie at distance
  ``|d|`` (not closer) from the base curve.

Wires with corners are offset by :func:`offset_wire` with arc, miter or extension joins.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve, basis_funs, find_span
from cagd_wb.core.validate import as_array, as_count, as_degree, as_order, as_params, as_real, as_tolerance
from cagd_wb.errors import (CertificationError, ConvergenceError, DomainError, GeometryError, ResourceError,
                            ToleranceError)

EPS = np.finfo(float).eps
#: Offset smoothness (C^k) that interval bands may assume between :attr:`OffsetCurve.breakpoints`.
_BAND_SMOOTHNESS = 5
#: Highest derivative order of :meth:`OffsetCurve.derivative_bounds`.
_MAX_BOUND_ORDER = 8
#: Smallest tolerance relative to the offset's coordinate size ``max |P| + |d|`` (about 65536 ulps): below it
#: the rounding of the exact offset (8.2) and of its interval enclosure dominates, and neither the fit nor the
#: certificate converges (the same floor as :data:`cagd_wb.core.interval_approx.MIN_REL_TOL`).
MIN_REL_TOL = 2.0 ** -36
#: Most B-spline spans of one cusp-free run of an approximation (the dense least-squares fit and the
#: certificate are bounded by it); beyond it a ResourceError names the tolerance.
MAX_SPANS = 20000
#: Highest degree of an offset approximation.
MAX_FIT_DEGREE = 15
#: Largest offset coordinate size ``max |P| + |d|`` that :meth:`OffsetCurve.approximate` accepts (2^500).
_MAX_FIT_SIZE = 2.0 ** 500


# --- root finding -----------------------------------------------------------------------------------

def _trapezoid(y, x):
    """The trapezoid rule (np.trapz is deprecated in numpy 2, np.trapezoid missing in numpy 1.24)."""
    return float(np.sum((y[1:] + y[:-1]) * np.diff(x)) / 2)

def _roots01(coeffs):
    """Real roots in [0, 1] of a scalar Bernstein polynomial by the Bernstein root finder (ch. 9, §9.2)."""
    c = np.asarray(coeffs, dtype=float)
    if c.size == 0 or np.abs(c).max() == 0.0:
        return np.array([])
    if np.all(c > 0) or np.all(c < 0):
        return np.array([])     # one sign: no root in [0, 1] (convex hull, (12.69)); most pieces of a long base
    from cagd_wb.core.roots import bernstein_roots
    return np.asarray(bernstein_roots(c, (0.0, 1.0)), dtype=float).ravel()


def _elev_to(c, n):
    c = np.asarray(c, dtype=float)
    m = c.shape[0] - 1
    return c if m == n else bn.elevate(c, n - m)


def _sub(a, b):
    n = max(a.shape[0], b.shape[0]) - 1
    return _elev_to(a, n) - _elev_to(b, n)


def _add(a, b):
    n = max(a.shape[0], b.shape[0]) - 1
    return _elev_to(a, n) + _elev_to(b, n)


mul = bn.multiply


# --- the base curve ---------------------------------------------------------------------------------
def _planar(base):
    """``(2-D copy of base, z)``: z is None for a 2-D base; a 3-D base must lie in a plane z = const."""
    if isinstance(base, OffsetCurve):
        raise GeometryError("an OffsetCurve is not a Bézier or B-spline base curve; offset its base instead")
    if not isinstance(base, (BezierCurve, BSplineCurve)):
        raise GeometryError(f"an offset needs a BezierCurve or BSplineCurve base, got {type(base).__name__}")
    pts = base.points
    if pts.shape[1] == 2:
        return base, None
    if pts.shape[1] != 3:
        raise GeometryError(f"offsets are planar: the base curve has dimension {pts.shape[1]}, not 2 or 3")
    z = pts[:, 2]
    scale = max(1.0, np.abs(pts).max())
    if np.abs(z - z[0]).max() > 1e-12 * scale:
        i = int(np.argmax(np.abs(z - z[0])))
        raise GeometryError(f"the base curve is not planar in z = const: control point {i} has z = {z[i]:.17g} "
                            f"but control point 0 has z = {z[0]:.17g}")
    if isinstance(base, BezierCurve):
        return BezierCurve(pts[:, :2], base.weights, base.interval), float(z[0])
    return BSplineCurve(base.degree, base.knots, pts[:, :2], base.weights), float(z[0])


def _domain(curve):
    return curve.interval if isinstance(curve, BezierCurve) else curve.domain


def _bezier_pieces(curve):
    return [curve] if isinstance(curve, BezierCurve) else curve.to_bezier()


class _Piece:
    """One Bézier piece of the base on ``[a, b]`` and its Bernstein polynomials in the local parameter u.

    ``D`` (2 rows of coefficients) is the hodograph, or its numerator ``H'w - Hw'`` for a rational piece,
    ``C`` the numerator of ``x'y'' - y'x''`` (``det(H, H', H'')`` when rational) and ``K`` is ``C`` (``C w^3``),
    so that the signed curvature is ``K / |D|^3`` exactly.
    """

    def __init__(self, bez):
        self.bez = bez
        self.a, self.b = bez.interval
        self.rational = bez.is_rational
        h = bez.homogeneous()
        self.h = h
        n = bez.degree
        if not self.rational:
            p = bez.points
            d1 = bn.hodograph(p)
            d2 = bn.hodograph(p, 2) if n >= 2 else np.zeros((1, 2))
            self.D = [d1[:, 0], d1[:, 1]]
            self.C = _sub(mul(d1[:, 0], d2[:, 1]), mul(d1[:, 1], d2[:, 0]))
            self.K = self.C
        else:
            hx, hy, w = h[:, 0], h[:, 1], h[:, 2]
            h1 = bn.hodograph(h)
            h2 = bn.hodograph(h, 2) if n >= 2 else np.zeros((1, 3))
            self.D = [_sub(mul(h1[:, 0], w), mul(hx, h1[:, 2])), _sub(mul(h1[:, 1], w), mul(hy, h1[:, 2]))]
            m = lambda a, b, c: mul(mul(a, b), c)  # noqa: E731
            self.C = _add(_sub(_add(m(hx, h1[:, 1], h2[:, 2]), m(hy, h1[:, 2], h2[:, 0])),
                               _add(m(hx, h1[:, 2], h2[:, 1]), m(hy, h1[:, 0], h2[:, 2]))),
                          _sub(m(w, h1[:, 0], h2[:, 1]), m(w, h1[:, 1], h2[:, 0])))
            self.K = mul(self.C, mul(mul(w, w), w))
        self.S2 = _add(mul(self.D[0], self.D[0]), mul(self.D[1], self.D[1]))

    def to_global(self, u):
        return self.a + (self.b - self.a) * np.asarray(u, dtype=float)

    def cusp_polynomial(self, d):
        """``d^2 K^2 - (D.D)^3`` in Bernstein form (see the module docstring), divided by ``2^(2e)`` with
        ``2^e`` about the larger of ``|d K|`` and ``|D|^3``: the roots are the same, and a distance of 1e300
        (``d^2`` overflows) or a curve of size 1e-200 (``(D.D)^3`` underflows) stays in range."""
        kmax = float(np.abs(self.K).max())
        smax = float(np.abs(self.S2).max())
        lk = math.log2(abs(d)) + math.log2(kmax) if kmax > 0 else -math.inf
        ls = 1.5 * math.log2(smax) if smax > 0 else -math.inf
        e = int(round(max(lk, ls))) if math.isfinite(max(lk, ls)) else 0
        a = self.K * math.ldexp(d, -e)
        b = self.S2 * 2.0 ** (-2.0 * e / 3.0)
        return _sub(mul(a, a), mul(mul(b, b), b))


def _check_hodograph(piece):
    """Raise when the hodograph vanishes in the piece (common root of both coordinates of D)."""
    dx, dy = piece.D
    scale = max(np.abs(dx).max(), np.abs(dy).max())
    where = f"on [{piece.a:g}, {piece.b:g}]"
    if scale == 0.0:
        raise GeometryError(f"the hodograph is identically zero {where}: the base curve is a point")
    for first, second in ((dx, dy), (dy, dx)):
        if np.abs(first).max() <= 1e-14 * scale:
            continue
        for r in _roots01(first):
            if abs(bn.de_casteljau(second, r)) <= 1e-9 * scale:
                raise GeometryError(f"the hodograph has zero length at t = {piece.to_global(r):.12g}: the offset "
                                    f"normal is undefined there; split the base curve at that parameter")
        break


# --- vectorized interval arithmetic with outward rounding (ch. 12, (12.3)) --------------------------
def _down(x):
    return np.nextafter(x, -np.inf)


def _up(x):
    return np.nextafter(x, np.inf)


class _I:
    """Intervals ``[lo, hi]`` over arrays; every operation rounds outward by one ulp (rigorous enclosure)."""
    __slots__ = ("lo", "hi")

    def __init__(self, lo, hi=None):
        self.lo = np.asarray(lo, dtype=float)
        self.hi = self.lo if hi is None else np.asarray(hi, dtype=float)

    def __getitem__(self, item):
        return _I(self.lo[item], self.hi[item])

    def __add__(self, o):
        o = o if isinstance(o, _I) else _I(o)
        return _I(_down(self.lo + o.lo), _up(self.hi + o.hi))

    __radd__ = __add__

    def __sub__(self, o):
        o = o if isinstance(o, _I) else _I(o)
        return _I(_down(self.lo - o.hi), _up(self.hi - o.lo))

    def __rsub__(self, o):
        return _I(o) - self

    def __neg__(self):
        return _I(-self.hi, -self.lo)

    def __mul__(self, o):
        o = o if isinstance(o, _I) else _I(o)
        p = (self.lo * o.lo, self.lo * o.hi, self.hi * o.lo, self.hi * o.hi)
        return _I(_down(np.minimum(np.minimum(p[0], p[1]), np.minimum(p[2], p[3]))),
                  _up(np.maximum(np.maximum(p[0], p[1]), np.maximum(p[2], p[3]))))

    __rmul__ = __mul__

    def sqr(self):
        a, b = self.lo * self.lo, self.hi * self.hi
        lo = np.where((self.lo <= 0) & (self.hi >= 0), 0.0, _down(np.minimum(a, b)))
        return _I(lo, _up(np.maximum(a, b)))

    def recip_pos(self):
        """``1 / [lo, hi]`` for a positive interval (raises when it contains zero)."""
        if np.any(self.lo <= 0):
            raise CertificationError("an interval denominator contains zero (the hodograph may vanish)")
        return _I(_down(1.0 / self.hi), _up(1.0 / self.lo))

    def sqrt(self):
        return _I(_down(np.sqrt(np.maximum(self.lo, 0.0))), _up(np.sqrt(self.hi)))

    def mag(self):
        return np.maximum(np.abs(self.lo), np.abs(self.hi))


def _enclose_segments(c, u0, u1):
    """Enclosures ``(lo, hi)`` (M, dim) of M polynomials over the u-boxes ``[u0_k, u1_k]`` (one pass for all).

    ``c`` (M, n+1, dim) holds the Bernstein coefficients on [0, 1] of the polynomial of box k. Two de Casteljau
    subdivisions (§2.4) give the Bernstein coefficients of the segment: at ``u1`` (left part, ``[0, u1]``), then
    of that part at ``r = u0/u1`` rounded down, so that the segment ``[r u1, u1]`` holds ``[u0, u1]``; their hull
    bounds the polynomial there (convex hull, (12.69)). Each level is a convex combination erring by at most
    ``4 u max|c|`` (u = eps/2: ``1 - s``, two products, a sum); the ``2n`` levels are covered by the a-priori
    slack ``(8n + 16) eps max|c|``, twice the bound, plus 1e-300 for underflow.
    """
    n = c.shape[1] - 1
    mag = np.abs(c).max(axis=1)
    slack = (8 * n + 16) * EPS * mag + 1e-300
    if n == 0:
        v = c[:, 0]
        return _I(_down(v - slack), _up(v + slack))
    s = u1[:, None, None]
    q = 1.0 - s
    pts, left = c, [c[:, :1]]
    for _ in range(n):
        pts = q * pts[:, :-1] + s * pts[:, 1:]
        left.append(pts[:, :1])
    pos = u1 > 0
    r = np.where(pos, np.clip(_down(u0 / np.where(pos, u1, 1.0)), 0.0, 1.0), 0.0)
    s = r[:, None, None]
    q = 1.0 - s
    pts = np.concatenate(left, axis=1)
    right = [pts[:, -1:]]
    for _ in range(n):
        pts = q * pts[:, :-1] + s * pts[:, 1:]
        right.append(pts[:, -1:])
    seg = np.concatenate(right, axis=1)
    return _I(_down(seg.min(axis=1) - slack), _up(seg.max(axis=1) + slack))


def _coef_slack(c, order):
    """Rounding error of hodograph coefficients ``n(n-1).. Delta^k`` computed in floating point."""
    n = c.shape[0] - 1
    return (2 ** order) * math.perm(n, order) * (order + 1) * 2 * EPS * np.abs(c).max(axis=0)


def _cols(iv):
    """The columns of an (M, dim) interval as a list of (M,) intervals."""
    return [_I(iv.lo[:, j], iv.hi[:, j]) for j in range(iv.lo.shape[1])]


def _recip_masked(iv, bad):
    """``1 / [lo, hi]`` where ``lo > 0``; elsewhere a placeholder, and ``bad`` (M,) is set there (in place)."""
    ok = iv.lo > 0
    bad |= ~ok
    lo = np.where(ok, iv.lo, 1.0)
    hi = np.where(ok, iv.hi, 1.0)
    return _I(_down(1.0 / hi), _up(1.0 / lo))


def _to_unit(t, a, h, down):
    """``u = (t - a)/(b - a)`` pushed outward, clipped to [0, 1]; ``h`` is ``b - a`` rounded to nearest.

    Three roundings (``b - a``, ``t - a``, the quotient) err by at most ``3u |v| + O(u^2)``, and one ulp
    is at least ``u |v|`` (u = 2^-53): four ulps cover them.
    """
    v = (t - a) / h
    for _ in range(4):
        v = _down(v) if down else _up(v)
    return np.clip(v, 0.0, 1.0)


class _BaseGroup:
    """Base pieces of one degree and kind, stacked for batched enclosures: homogeneous coefficients ``H``
    (G, n+1, 3) and their first three hodographs with the slack of their floating-point differences."""

    def __init__(self, pieces, index):
        self.index = np.asarray(index)
        self.rational = pieces[0].rational
        n = pieces[0].bez.degree
        hs = [p.h for p in pieces]
        self.H = np.stack(hs)
        self.H1 = np.stack([bn.hodograph(h) for h in hs])
        self.H2 = np.stack([bn.hodograph(h, 2) if n >= 2 else np.zeros((1, 3)) for h in hs])
        self.S1 = np.stack([_coef_slack(h, 1) for h in hs])
        self.S2 = np.stack([_coef_slack(h, 2) for h in hs])
        self.H3 = np.stack([bn.hodograph(h, 3) if n >= 3 else np.zeros((1, 3)) for h in hs])
        self.S3 = np.stack([_coef_slack(h, 3) for h in hs])
        self.a = np.array([p.a for p in pieces])
        self.h = np.array([p.b - p.a for p in pieces])
        # d/dt = (1/h) d/du with h = b - a enclosed (b - a is rounded to nearest: one ulp each way holds it).
        self.inv_lo = _down(1.0 / _up(self.h))
        self.inv_hi = _up(1.0 / _down(self.h))


def _base_groups(oc):
    """The base pieces grouped by (degree, rational), kept on the OffsetCurve (an immutable value)."""
    groups = getattr(oc, "_cert_groups", None)
    if groups is None:
        keys = {}
        for i, p in enumerate(oc._pieces):
            keys.setdefault((p.bez.degree, p.rational), []).append(i)
        groups = [_BaseGroup([oc._pieces[i] for i in idx], idx) for idx in keys.values()]
        oc._cert_groups = groups
    return groups


def _enclose_widened(c, slack, u0, u1):
    iv = _enclose_segments(c, u0, u1)
    return _I(_down(iv.lo - slack), _up(iv.hi + slack))


def _offset_box_terms(g, loc, d, t0, t1, m):
    """For boxes in base group ``g`` (``loc``: local piece indices): enclosures of the offset's t-derivatives.

    Returns ``(o0, o1m, o1, o2, bad)``: ``O(m)``, ``O'(m)``, ``O'([t])``, ``O''([t])`` as (x, y) pairs of
    intervals, and ``bad`` where a denominator (``w`` or ``|P'|``) could not be certified positive. With the
    u-derivatives of the base piece, ``O = P + d J(P')/|P'|``, ``O' = P' f`` with ``f = 1 + d kappa``,
    ``kappa = c/s^3``, ``c = P' x P''``, ``s = |P'|`` (8.2), and ``O'' = P'' f + d kappa' P'`` with
    ``kappa' = (c' s^2 - 3 c (P'.P''))/s^5``, ``c' = P' x P'''``; ``d/dt = (1/h) d/du``. A rational piece goes
    through the quotient rule ``P = H/w``, ``P' = (H' - w'P)/w``, ``P'' = (H'' - 2w'P' - w''P)/w``,
    ``P''' = (H''' - 3w'P'' - 3w''P' - w'''P)/w``. Points m and boxes are evaluated together (first M
    entries: the points).
    """
    M = t0.size
    a, h = g.a[loc], g.h[loc]
    u0 = np.concatenate([_to_unit(m, a, h, True), _to_unit(t0, a, h, True)])
    u1 = np.concatenate([_to_unit(m, a, h, False), _to_unit(t1, a, h, False)])
    loc2 = np.concatenate([loc, loc])
    bad2 = np.zeros(2 * M, dtype=bool)
    h0 = _cols(_enclose_segments(g.H[loc2], u0, u1))
    h1 = _cols(_enclose_widened(g.H1[loc2], g.S1[loc2], u0, u1))
    h2 = _cols(_enclose_widened(g.H2[loc2], g.S2[loc2], u0, u1))
    h3 = _cols(_enclose_widened(g.H3[loc2], g.S3[loc2], u0, u1))
    if g.rational:
        w1, w2, w3 = h1[2], h2[2], h3[2]
        rw = _recip_masked(h0[2], bad2)
        p0 = [v * rw for v in h0[:2]]
        p1 = [(v - w1 * p) * rw for v, p in zip(h1[:2], p0)]
        p2 = [(v - 2.0 * (w1 * q) - w2 * p) * rw for v, p, q in zip(h2[:2], p0, p1)]
        p3 = [(v - 3.0 * (w1 * r) - 3.0 * (w2 * q) - w3 * p) * rw for v, p, q, r in zip(h3[:2], p0, p1, p2)]
    else:
        p0, p1, p2, p3 = h0[:2], h1[:2], h2[:2], h3[:2]
    (x1, y1), (x2, y2), (x3, y3) = p1, p2, p3
    s2 = x1.sqr() + y1.sqr()
    rs = _recip_masked(s2.sqrt(), bad2)
    rs2 = rs.sqr()
    c = x1 * y2 - y1 * x2
    fac = 1.0 + d * (c * (rs * rs2))
    inv = _I(g.inv_lo[loc2], g.inv_hi[loc2])
    o1 = [(x1 * fac) * inv, (y1 * fac) * inv]
    pt, bx = slice(None, M), slice(M, None)
    o0 = ((p0[0] + d * (y1 * rs))[pt], (p0[1] - d * (x1 * rs))[pt])
    # The second derivative on the boxes only.
    x1, y1, x2, y2, x3, y3, s2, rs, rs2, c, fac = (v[bx] for v in (x1, y1, x2, y2, x3, y3, s2, rs, rs2, c, fac))
    c1 = x1 * y3 - y1 * x3
    dot = x1 * x2 + y1 * y2
    kp = (c1 * s2 - 3.0 * (c * dot)) * (rs * rs2.sqr())
    inv2 = inv[bx].sqr()
    o2 = ((x2 * fac + d * (kp * x1)) * inv2, (y2 * fac + d * (kp * y1)) * inv2)
    return o0, (o1[0][pt], o1[1][pt]), (o1[0][bx], o1[1][bx]), o2, bad2[pt] | bad2[bx]


# --- the offset curve ----------------------------------------------------------------------------
class OffsetCurve:
    """The exact offset (8.2) of a planar Bézier, rational Bézier or B-spline curve at signed distance d.

    ``distance > 0`` is on the right of the direction of travel (seed, OCC with direction +Z). The base must
    be tangent-continuous with a nowhere-vanishing hodograph (the normal of (8.2) must exist); a corner raises
    :class:`GeometryError` naming the parameter (offset such profiles with :func:`offset_wire`).
    """

    def __init__(self, base, distance):
        base2, z = _planar(base)
        d = as_real(distance, "distance")
        self._base, self._base2, self._z, self._d = base, base2, z, d
        self._pieces = [_Piece(b) for b in _bezier_pieces(base2)]
        for p in self._pieces:
            _check_hodograph(p)
        self._check_corners()
        self._cusps = None
        self._approx = {}

    def _check_corners(self):
        for left, right in zip(self._pieces[:-1], self._pieces[1:]):
            t = right.a
            t1 = left.bez.derivative(left.b)
            t2 = right.bez.derivative(right.a)
            n1, n2 = np.linalg.norm(t1), np.linalg.norm(t2)
            if np.dot(t1, t2) <= 0 or abs(t1[0] * t2[1] - t1[1] * t2[0]) > 1e-9 * n1 * n2:
                raise GeometryError(f"the base curve has a corner at t = {t:.12g} (tangent not continuous); "
                                    "offset it as a wire with joins (offset_wire)")

    # --- values --------------------------------------------------------------------------------
    base = property(lambda self: self._base)
    distance = property(lambda self: self._d)
    domain = property(lambda self: _domain(self._base2))
    pieces = property(lambda self: [p.bez for p in self._pieces])

    def _lift(self, xy):
        if self._z is None:
            return xy
        return np.concatenate([xy, np.full(xy.shape[:-1] + (1,), self._z)], axis=-1)

    def _base_ders(self, t, k):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        stack = self._piece_stack()
        a, b = self.domain
        if stack is None or k > 3 or not t.size or not (t.min() >= a and t.max() <= b):
            return self._base2.derivatives(t, k)   # rational, or out of the domain (it raises there)
        starts, h, hods = stack
        i = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, starts.size - 1)
        u = ((t - starts[i]) / h[i])[:, None, None]
        out = np.zeros((k + 1, t.size, 2))
        for j in range(min(k, len(hods) - 1) + 1):
            pts = hods[j][i]
            for _ in range(pts.shape[1] - 1):         # de Casteljau (2.4) on the j-th hodograph
                pts = pts[:, :-1] + u * (pts[:, 1:] - pts[:, :-1])
            out[j] = pts[:, 0]
        return out

    def _piece_stack(self):
        """``(starts, lengths, [hodographs j = 0..min(n, 3)])`` of a polynomial base of one degree, the
        j-th hodograph (S, n+1-j, 2) already divided by ``h^j`` (d/dt = (1/h) d/du), for evaluating the base
        at many parameters without the B-spline's per-call validation (None for a rational base)."""
        if not hasattr(self, "_stack"):
            pcs = self._pieces
            if any(p.rational for p in pcs) or len({p.bez.degree for p in pcs}) != 1:
                self._stack = None
            else:
                c = np.stack([p.bez.points for p in pcs])
                starts = np.array([p.a for p in pcs])
                h = np.array([p.b - p.a for p in pcs])
                hods = [c]
                for _ in range(min(c.shape[1] - 1, 3)):
                    n = hods[-1].shape[1] - 1
                    hods.append(n * np.diff(hods[-1], axis=1) / h[:, None, None])
                self._stack = (starts, h, hods)
        return self._stack

    def derivatives(self, t, k=1):
        """``[O, O', ..., O^(k)]`` at t for k <= 2, shape ``(k+1, len(t), dim)``.

        ``O' = P' (1 + d kappa)`` and ``O'' = P'' (1 + d kappa) + d kappa' P'`` with
        ``kappa = c/s^3``, ``c = x'y'' - y'x''``, ``kappa' = (c' s^2 - 3 c (P'.P''))/s^5``, ``c' = x'y''' - y'x'''``.
        """
        k = as_order(k, "k", maximum=2)
        t = as_params(t, "t")[0]
        dd = self._base_ders(t, max(k, 1) + (1 if k >= 1 else 0))
        p, p1 = dd[0], dd[1]
        s2 = np.sum(p1 * p1, axis=1)
        s = np.sqrt(s2)
        d = self._d
        normal = np.stack([p1[:, 1], -p1[:, 0]], axis=1) / s[:, None]
        out = [p + d * normal]
        if k >= 1:
            p2 = dd[2]
            c = p1[:, 0] * p2[:, 1] - p1[:, 1] * p2[:, 0]
            kappa = c / (s2 * s)
            fac = 1.0 + d * kappa
            out.append(p1 * fac[:, None])
            if k >= 2:
                p3 = dd[3]
                c1 = p1[:, 0] * p3[:, 1] - p1[:, 1] * p3[:, 0]
                kp = (c1 * s2 - 3.0 * c * np.sum(p1 * p2, axis=1)) / (s2 * s2 * s)
                out.append(p2 * fac[:, None] + d * kp[:, None] * p1)
        # The base lies in the plane z = const: z is constant, so its derivatives are 0.
        res = np.array([self._lift(o) if j == 0 else self._lift_zero(o) for j, o in enumerate(out)])
        return res

    def _lift_zero(self, xy):
        if self._z is None:
            return xy
        return np.concatenate([xy, np.zeros(xy.shape[:-1] + (1,))], axis=-1)

    def evaluate(self, t):
        """Points of the exact offset (8.2), shape ``(len(t), dim)`` or ``(dim,)`` for a scalar t."""
        if self._d == 0.0:
            return self._base.evaluate(t)
        v = self.derivatives(t, 0)[0]
        return v[0] if np.ndim(t) == 0 else v

    def derivative(self, t, k=1):
        v = self.derivatives(t, k)[k]
        return v[0] if np.ndim(t) == 0 else v

    def curvature(self, t):
        """Signed curvature of the offset, ``kappa / (1 + d kappa)`` (infinite at a cusp)."""
        kb = self._base2.curvature(as_params(t, "t")[0])
        with np.errstate(divide="ignore", invalid="ignore"):
            k = kb / (1.0 + self._d * kb)
        return k[0] if np.ndim(t) == 0 else k

    def speed_factor(self, t):
        """``1 + d kappa(t)``: positive where the offset runs along the base, negative between cusps."""
        kb = self._base2.curvature(as_params(t, "t")[0])
        v = 1.0 + self._d * kb
        return v[0] if np.ndim(t) == 0 else v

    # --- cusps, inflections, gouging --------------------------------------------------------------
    def cusps(self):
        """Sorted parameters where the offset's speed vanishes: ``1 + d kappa = 0`` (radius of curvature = |d|).

        Roots of the squared Bernstein polynomial ``d^2 K^2 - |D|^6`` with the sign condition ``d K < 0``.
        """
        if self._cusps is not None:
            return self._cusps.copy()
        d = self._d
        found = []
        if d != 0.0:
            for p in self._pieces:
                if p.bez.degree < 2 and not p.rational:
                    continue
                f = p.cusp_polynomial(d)
                for r in _roots01(f):
                    kval = bn.de_casteljau(p.K, r)
                    if d * kval < 0:
                        found.append(p.to_global(r))
        found = self._polish_cusps(np.array(found, dtype=float))
        self._cusps = _dedupe(found, self.domain)
        return self._cusps.copy()

    def _polish_cusps(self, ts):
        """Newton's method on the unsquared ``g = 1 + d kappa`` (its root is better conditioned than the
        square's), all cusps at once: at most 3 steps each, a step taken only when it moves by at most 1e-6
        of the domain and does not increase ``|g|``. The base is evaluated once a step for all cusps."""
        if ts.size == 0:
            return []
        a, b = self.domain
        d = self._d
        t = ts.copy()
        live = np.ones(t.size, dtype=bool)
        with np.errstate(all="ignore"):
            for _ in range(3):
                i = np.flatnonzero(live)
                if not i.size:
                    break
                dd = self._base_ders(t[i], 3)
                p1, p2, p3 = dd[1], dd[2], dd[3]
                s2 = np.einsum("ij,ij->i", p1, p1)
                c = p1[:, 0] * p2[:, 1] - p1[:, 1] * p2[:, 0]
                c1 = p1[:, 0] * p3[:, 1] - p1[:, 1] * p3[:, 0]
                g = 1.0 + d * c / s2 ** 1.5
                dg = d * (c1 * s2 - 3.0 * c * np.einsum("ij,ij->i", p1, p2)) / s2 ** 2.5
                zero = dg == 0.0
                nt = np.minimum(np.maximum(t[i] - g / np.where(zero, 1.0, dg), a), b)
                far = np.abs(nt - t[i]) > 1e-6 * max(1.0, b - a)
                worse = np.abs(self.speed_factor(nt)) > np.abs(g)
                stop = zero | far | worse
                live[i[stop]] = False
                t[i[~stop]] = nt[~stop]
        return [float(x) for x in t]

    def inflections(self):
        """Sorted parameters where the base's curvature changes sign (roots of ``x'y'' - y'x''``)."""
        found = []
        for p in self._pieces:
            if np.abs(p.C).max() <= 1e-14 * max(1.0, np.abs(p.S2).max()):
                continue  # a straight piece
            for r in _roots01(p.C):
                found.append(p.to_global(r))
        a, b = self.domain
        found = [t for t in _dedupe(found, self.domain) if a < t < b]
        return np.array(found)

    def gouging(self):
        """Parameter intervals where a cutter of radius |d| on the offset side gouges (``1 + d kappa < 0``).

        Returns ``[(t0, t1, min_radius)]``: between consecutive cusps (or the domain ends) where the base's
        radius of curvature on the offset side is below |d|, with the smallest radius of curvature there.
        """
        a, b = self.domain
        breaks = np.concatenate([[a], self.cusps(), [b]])
        out = []
        for lo, hi in zip(breaks[:-1], breaks[1:]):
            if hi <= lo:
                continue
            mid = 0.5 * (lo + hi)
            if self.speed_factor(mid) < 0:
                t = np.linspace(lo, hi, 201)
                kb = np.abs(self._base2.curvature(t))
                out.append((float(lo), float(hi), float(1.0 / kb.max())))
        return out

    # --- certified approximation -----------------------------------------------------------------
    def approximate(self, tol, degree=3):
        """A B-spline within ``tol`` of the exact offset: ``(BSplineCurve, error_bound)``.

        ``error_bound`` is proven with interval arithmetic (see the module docstring): it bounds
        ``max_t |A(t) - O(t)|`` over the whole domain, and is at most ``tol``. The B-spline has the base's
        parameter domain; it is C0 at cusps (whose points it interpolates) and smooth elsewhere.
        """
        tol = as_tolerance(tol, "tol", floor=self.certifiable_tol(), why=self._floor_reason())
        degree = as_degree(degree, "degree", minimum=2, maximum=MAX_FIT_DEGREE)
        if self._size() > _MAX_FIT_SIZE:
            # The fit's finite differences and squared distances would overflow double precision.
            raise GeometryError(f"distance: offset coordinates of size {self._size():.3g} (distance {self._d:g}) "
                                f"are beyond what approximate() handles (at most {_MAX_FIT_SIZE:.3g}); scale the "
                                "curve and the distance down")
        if self._d == 0.0:
            return _as_bspline(self._base), 0.0
        key = (tol, degree)
        if key not in self._approx:  # an immutable value: the result can be kept
            self._approx[key] = _approximate(self, tol, degree)
        return self._approx[key]

    def certifiable_tol(self):
        """The smallest tolerance :meth:`approximate` and :meth:`trimmed` accept: ``2^-36 (max |P| + |d|)``
        (:data:`MIN_REL_TOL`); scale-invariant, and large for a distance far beyond the curve's size."""
        return MIN_REL_TOL * self._size()

    def _size(self):
        return float(np.abs(self._base2.points).max()) + abs(self._d)

    def _floor_reason(self):
        return f"offset coordinates of size {self._size():.3g}"

    def certify(self, spline, tol=None, max_boxes=400000):
        """A proven upper bound of ``max_t |spline(t) - O(t)|`` (spline on the base's domain).

        ``spline``: a polynomial BSplineCurve or BezierCurve in the offset's plane (2-D, or 3-D with every
        control point at the base's z); a curve leaving that plane raises :class:`GeometryError`.
        """
        sp = _spline_in_plane(spline, self._z, "spline")
        if tol is not None:
            tol = as_tolerance(tol, "tol")
        max_boxes = as_count(max_boxes, "max_boxes", minimum=1, error=ResourceError)
        return _certify(self, sp, tol, max_boxes)

    def trimmed(self, tol):
        """The offset with local loops and global self-intersections removed: a list of BSplineCurve.

        Each piece is within ``tol`` of the exact offset; closed base curves give closed results where the
        pieces meet across the seam.
        """
        tol = as_tolerance(tol, "tol", floor=2.0 * self.certifiable_tol(), why=self._floor_reason())
        if self._d == 0.0:
            return [_as_bspline(self._base)]
        if _is_closed(_as_bspline(self._base2)) and erased_by_offset([self._base2], self._d) is not None:
            return []   # an inward offset beyond the inradius: nothing is left (see erased_by_offset)
        spline, _ = self.approximate(0.5 * tol)
        return _trim_chain([_as_2d(spline)], [self._base2], abs(self._d), tol, self._z,
                           closed=_is_closed(spline))


    # --- rigorous derivative enclosures: the curve protocol of cagd_wb.core.interval_approx -------------
    @property
    def dim(self):
        """2 for a 2-D base, 3 for a base in a plane z = const."""
        return 2 if self._z is None else 3

    @property
    def breakpoints(self):
        """Base knots where the offset is less than C^5 (a band of degree N <= 6 never crosses them).

        At a knot of multiplicity m of a degree-p base, P is C^(p-m) and O = P + d N(P') is C^(p-m-1).
        """
        base = self._base2
        if isinstance(base, BezierCurve):
            return ()
        a, b = base.domain
        k = np.asarray(base.knots, dtype=float)
        out = []
        for u in np.unique(k[(k > a) & (k < b)]):
            if base.degree - int(np.sum(k == u)) - 1 < _BAND_SMOOTHNESS:
                out.append(float(u))
        return tuple(out)

    def derivative_bounds(self, a, b, k):
        """``(lo, hi)`` (dim,): a rigorous enclosure of ``O^(k)(t)`` for every t in [a, b] (``a == b``: a point).

        See :meth:`derivative_bounds_many`. Infinite bounds where ``|P'|`` cannot be certified non-zero.
        """
        lo, hi = self.derivative_bounds_many(np.array([a], dtype=float), np.array([b], dtype=float), k)
        return lo[0], hi[0]

    def derivative_bounds_many(self, a, b, k):
        """Enclosures of ``O^(k)`` over the cells ``[a_i, b_i]``: ``(lo, hi)``, each ``(M, dim)``.

        ``P^(j)`` (j <= k + 1) is enclosed over each cell by interval de Casteljau on the base's hodographs
        (12.68)-(12.69), rational pieces through the quotient rule on the homogeneous hodographs
        (:mod:`cagd_wb.core.interval_approx`), all outward rounded. These boxes hold the Taylor
        coefficients ``P^(j)(t)/j!`` at every t of the cell; truncated Taylor series with interval
        coefficients then give ``N = J P' (P'.P')^(-1/2)``: the Cauchy product for ``S = P'.P'``, the power
        recurrence ``n s_0 r_n = sum_(j=1..n) (j/2 - n) s_j r_(n-j)`` for ``R = S^(-1/2)`` and a Cauchy
        product for ``J P' R``, so that ``O^(k) = P^(k) + d k! N_k`` (8.2). A cell crossing a base knot is
        split there and the parts hulled; a point at a knot gets the hull of both one-sided limits. Where
        the enclosure of ``P'.P'`` reaches 0 (the normal may not exist) the bounds are infinite.
        """
        k = as_order(k, "k", maximum=_MAX_BOUND_ORDER)
        a = np.atleast_1d(as_array(a, "a", finite=False)).ravel()
        b = np.atleast_1d(as_array(b, "b", finite=False)).ravel()
        if a.shape != b.shape:
            raise GeometryError(f"derivative_bounds_many needs equal-length a and b, got {a.size} and {b.size}")
        if np.any(~np.isfinite(a) | ~np.isfinite(b)) or np.any(a > b):
            raise GeometryError("derivative bound cells need finite a <= b")
        t0, t1 = self.domain
        if a.size and (a.min() < t0 or b.max() > t1):
            raise DomainError(f"derivative bound cells leave the domain [{t0}, {t1}]")
        lo = np.full((a.size, 2), np.inf)
        hi = np.full((a.size, 2), -np.inf)
        provs = self._span_providers()
        for T0, T1, prov in provs:
            point = a == b
            on = np.where(point, (a >= T0) & (a <= T1), (a < T1) & (b > T0))
            sel = np.flatnonzero(on)
            if not sel.size:
                continue
            ua, ub = np.maximum(a[sel], T0), np.minimum(b[sel], T1)
            ivl, ivh = _offset_series_bounds(prov, ua, ub, k, self._d)
            lo[sel] = np.minimum(lo[sel], ivl)
            hi[sel] = np.maximum(hi[sel], ivh)
        bad = ~(np.isfinite(lo) & np.isfinite(hi))
        lo[bad], hi[bad] = -np.inf, np.inf
        if self._z is not None:
            z = self._z if k == 0 else 0.0
            lo = np.hstack([lo, np.full((a.size, 1), z)])
            hi = np.hstack([hi, np.full((a.size, 1), z)])
        return lo, hi

    def _span_providers(self):
        """``[(T0, T1, single-span interval provider)]`` for the base's Bézier spans (cached: a value)."""
        if getattr(self, "_spanprov", None) is None:
            from cagd_wb.core.interval_approx import _Spans, provider_for
            from cagd_wb.core.interval import Interval
            whole = provider_for(self._base2)
            # The provider works on the curve divided by ``unit`` (a power of two): undo it exactly here.
            u = float(getattr(whole, "unit", 1.0))
            scale = np.concatenate([np.full(whole.dim, u), [1.0]])
            self._spanprov = [(T0, T1, _Spans([(T0, T1, Interval._raw(H.lo * scale, H.hi * scale))],
                                              whole.rational, [T0, T1]))
                              for T0, T1, H in whole.spans]
        return self._spanprov


def _check_tol(tol):
    return as_tolerance(tol, "tol")


def _spline_in_plane(spline, z, name):
    """``spline`` as a 2-D polynomial B-spline; a 3-D one must lie in the plane of the offset (z = const)."""
    if isinstance(spline, BezierCurve):
        spline = BSplineCurve.from_bezier(spline)
    if not isinstance(spline, BSplineCurve):
        raise GeometryError(f"{name}: expected a BSplineCurve or BezierCurve, got {type(spline).__name__}")
    pts = spline.points
    if pts.shape[1] == 3:
        ref = 0.0 if z is None else z
        dev = np.abs(pts[:, 2] - ref)
        if dev.max() > 1e-12 * max(1.0, np.abs(pts).max()):
            i = int(np.argmax(dev))
            raise GeometryError(f"{name}: not in the offset's plane z = {ref:.17g}: control point {i} has "
                                f"z = {pts[i, 2]:.17g} (offsets are planar; a certificate of the xy part alone "
                                "would hide the z error)")
    elif pts.shape[1] != 2:
        raise GeometryError(f"{name}: offsets are planar, got a curve of dimension {pts.shape[1]}")
    return _as_2d(spline)


def _dedupe(ts, domain):
    a, b = domain
    out = []
    for t in sorted(float(x) for x in ts):
        if out and abs(t - out[-1]) <= 1e-11 * max(1.0, b - a):
            continue
        out.append(t)
    return np.array(out)


def _as_bspline(curve):
    if isinstance(curve, BSplineCurve):
        return curve
    return BSplineCurve.from_bezier(curve)


def _as_2d(curve):
    if curve.points.shape[1] == 2:
        return curve
    return BSplineCurve(curve.degree, curve.knots, curve.points[:, :2], curve.weights)


def _lift_bspline(curve, z):
    if z is None:
        return curve
    pts = np.hstack([curve.points, np.full((curve.points.shape[0], 1), z)])
    return BSplineCurve(curve.degree, curve.knots, pts, curve.weights)


def _is_closed(curve):
    a, b = curve.domain
    p, k = curve.degree, np.asarray(curve.knots)
    if np.all(k[:p + 1] == a) and np.all(k[-p - 1:] == b):
        # Clamped: the ends are the end poles (evaluating a 2000-pole spline built its Bézier pieces first).
        pa, pb = curve.points[0], curve.points[-1]
    else:
        pa, pb = curve.evaluate(a), curve.evaluate(b)
    return bool(np.linalg.norm(pa - pb) <= 1e-9 * max(1.0, np.abs(curve.points).max()))


# --- fitting ---------------------------------------------------------------------------------------
def _base_breaks(oc, degree):
    """Base knots inside the domain with the multiplicity the approximant needs there.

    At a knot where the base is C^k the offset is C^(k-1); the approximant gets multiplicity
    ``degree - (k-1)`` (at least 1, the span boundary).
    """
    base = oc._base2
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
            w = _trapezoid(self.rho[sel], self.tm[sel]) if sel.sum() > 1 else mean * (b - a)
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
    all of them in one pass of :func:`_certify_runs` a round and add spans to the runs whose proven bound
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
        part = _join([splines[r] for r in todo])
        got = _certify_runs(runs[0].oc, part, tol, [runs[r].lo for r in todo] + [runs[todo[-1]].hi])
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


def _approximate(oc, tol, degree):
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
    spline = _join(parts)
    return _lift_bspline(spline, oc._z), float(total_bound)


def _join(parts):
    """Join clamped B-splines end to start: C0, knot multiplicity p at the joints (the cusps)."""
    spline = parts[0]
    p = spline.degree
    for s in parts[1:]:
        knots = np.concatenate([spline.knots[:-1], s.knots[p + 1:]])
        spline = BSplineCurve(p, knots, np.vstack([spline.points, s.points[1:]]))
    return spline



# --- certification ---------------------------------------------------------------------------------
class _SpanStack:
    """The approximant's Bézier spans stacked for batched enclosures: coefficients (S, p+1, 2), hodographs."""

    def __init__(self, spline):
        if spline.weights is not None and np.ptp(spline.weights) > 0:
            raise GeometryError("certify() bounds a polynomial B-spline; this one is rational")
        H, self.a, self.b = _extract_homogeneous(spline)      # all spans in one batch (§6.3)
        self.C = (H[:, :, :-1] / H[:, :, -1:])[:, :, :2]
        p = self.C.shape[1] - 1
        S = self.C.shape[0]
        self.C1 = p * np.diff(self.C, axis=1) if p else np.zeros((S, 1, 2))
        # _coef_slack for every span at once: 2^k n!/(n-k)! (k+1) 2 eps max|c| (k = 1, 2).
        mag = np.abs(self.C).max(axis=1)
        self.S1 = (2 ** 1) * math.perm(p, 1) * 2 * 2 * EPS * mag
        self.C2 = p * (p - 1) * np.diff(self.C, 2, axis=1) if p >= 2 else np.zeros((S, 1, 2))
        self.S2 = (2 ** 2) * math.perm(p, 2) * 3 * 2 * EPS * mag
        self.h = self.b - self.a
        self.inv_lo = _down(1.0 / _up(self.h))
        self.inv_hi = _up(1.0 / _down(self.h))


def _initial_boxes(sp, breaks):
    """Four boxes per span, split at the base's piece boundaries (a box must lie in one base piece)."""
    edges = [np.linspace(a, b, 5) for a, b in zip(sp.a, sp.b)]
    t0 = np.concatenate([e[:-1] for e in edges])
    t1 = np.concatenate([e[1:] for e in edges])
    si = np.repeat(np.arange(sp.a.size), 4)
    for u in breaks:
        cut = (t0 < u) & (u < t1)
        if cut.any():
            t0, t1, si = (np.concatenate([t0, np.full(int(cut.sum()), u)]), np.concatenate([np.where(cut, u, t1), t1[cut]]),
                          np.concatenate([si, si[cut]]))
    return t0, t1, si


def _certify(oc, spline, tol=None, max_boxes=400000):
    """Proven upper bound of ``max |spline(t) - O(t)|`` by the interval mean value form on t-boxes.

    Boxes start as four per span of the spline (split at the base's piece boundaries); every box lies in
    one span and one base piece. A box whose bound exceeds the target (``1.1 x the largest sampled error``,
    clamped to ``[tol/20, tol]``) is bisected until none does or the box budget is spent; the result is the
    largest bound of the final boxes (infinite when a box cannot be bounded, e.g. where the hodograph
    vanishes). Each bisection round bounds all open boxes of all spans at once (:func:`_round_bounds`).
    """
    d = oc._d
    (a, b), (s0, s1) = oc.domain, spline.domain
    if s0 < a or s1 > b:
        raise DomainError(f"the spline's domain [{s0:g}, {s1:g}] leaves the offset's domain [{a:g}, {b:g}]")
    sp = _SpanStack(spline)
    groups = _base_groups(oc)
    starts = np.array([p.a for p in oc._pieces])
    t0, t1, si = _initial_boxes(sp, starts[1:])
    us = np.linspace(0.0, 1.0, 33)
    sample = np.minimum(sp.a[:, None] + sp.h[:, None] * us[None, :], sp.b[:, None]).ravel()
    vals = np.einsum("uk,skd->sud", bn.basis(sp.C.shape[1] - 1, us), sp.C).reshape(-1, 2)
    measured = float(np.linalg.norm(vals - oc.derivatives(sample, 0)[0][:, :2], axis=1).max())
    target = 1.1 * measured + 1e-300
    if tol is not None:
        # Refining far below the tolerance buys nothing: 5% of tol is tight enough.
        target = min(max(target, 0.05 * tol), tol)
    elif measured < 1e-14 * max(1.0, np.abs(spline.points).max()):
        target = 1e-13 * max(1.0, np.abs(spline.points).max())
    final = []
    total = 0
    while t0.size:
        total += t0.size
        bnd = _round_bounds(groups, starts, sp, d, t0, t1, si)
        over = bnd > target
        final.append(bnd[~over])
        if not over.any():
            break
        if total > max_boxes or np.any((t1 - t0)[over] <= 1e-15 * np.maximum(1.0, np.abs(t0[over]))):
            final.append(bnd[over])
            break
        t0, t1, si = t0[over], t1[over], si[over]
        m = 0.5 * (t0 + t1)
        t0, t1, si = np.concatenate([t0, m]), np.concatenate([m, t1]), np.concatenate([si, si])
    vals = [f.max() for f in final if f.size]
    return float(_up(max(vals))) if vals else 0.0


def _certify_runs(oc, spline, tol, cuts, max_boxes=400000):
    """:func:`_certify` of the parts of ``spline`` between consecutive ``cuts`` (the runs), all parts in
    one pass a bisection round: ``(R,)`` proven bounds, one a part. Every part keeps its own target
    (1.1 x its own largest sampled error, clamped to ``[tol/20, tol]``), box budget and stop, so each
    bound is the one :func:`_certify` gives that part alone."""
    d = oc._d
    sp = _SpanStack(spline)
    groups = _base_groups(oc)
    starts = np.array([p.a for p in oc._pieces])
    cuts = np.asarray(cuts, dtype=float)
    R = cuts.size - 1
    run_of = lambda t: np.clip(np.searchsorted(cuts, t, side="right") - 1, 0, R - 1)  # noqa: E731
    t0, t1, si = _initial_boxes(sp, starts[1:])
    us = np.linspace(0.0, 1.0, 33)
    sample = np.minimum(sp.a[:, None] + sp.h[:, None] * us[None, :], sp.b[:, None]).ravel()
    vals = np.einsum("uk,skd->sud", bn.basis(sp.C.shape[1] - 1, us), sp.C).reshape(-1, 2)
    err = np.linalg.norm(vals - oc.derivatives(sample, 0)[0][:, :2], axis=1).reshape(sp.a.size, -1).max(axis=1)
    span_run = run_of(0.5 * (sp.a + sp.b))
    measured = np.zeros(R)
    np.maximum.at(measured, span_run, err)
    target = np.minimum(np.maximum(1.1 * measured + 1e-300, 0.05 * tol), tol)
    best = np.zeros(R)
    total = np.zeros(R, dtype=np.int64)
    while t0.size:
        run = span_run[si]
        np.add.at(total, run, 1)
        bnd = _round_bounds(groups, starts, sp, d, t0, t1, si)
        over = bnd > target[run]
        np.maximum.at(best, run[~over], bnd[~over])
        if not over.any():
            break
        tiny = over & ((t1 - t0) <= 1e-15 * np.maximum(1.0, np.abs(t0)))
        stop = np.zeros(R, dtype=bool)
        stop[run[tiny]] = True
        stop |= total > max_boxes
        done = over & stop[run]
        np.maximum.at(best, run[done], bnd[done])
        go = over & ~stop[run]
        t0, t1, si = t0[go], t1[go], si[go]
        m = 0.5 * (t0 + t1)
        t0, t1, si = np.concatenate([t0, m]), np.concatenate([m, t1]), np.concatenate([si, si])
    return _up(best)


def _round_bounds(groups, starts, sp, d, t0, t1, si):
    """Upper bounds of ``|A(t) - O(t)|`` on every box ``[t0, t1]`` (span ``si``), all boxes in one pass.

    With ``E = A - O``, m the box's midpoint and r its radius, two enclosures of ``E([t])``, intersected:
    the mean value form ``E(m) + E'([t]) [-r, r]`` (12.21)-(12.24) and the second-order Taylor form
    ``E(m) + E'(m) [-r, r] + E''([t]) [0, r^2] / 2``, whose excess shrinks like ``r^3`` instead of ``r^2``
    (the widths of the separate enclosures of A' and O' no longer multiply r). Every term is an
    outward-rounded enclosure; NaN or an uncertified denominator gives infinity.
    """
    m = 0.5 * (t0 + t1)
    M = t0.size
    with np.errstate(all="ignore"):
        a, h = sp.a[si], sp.h[si]
        si2 = np.concatenate([si, si])
        u0 = np.concatenate([_to_unit(m, a, h, True), _to_unit(t0, a, h, True)])
        u1 = np.concatenate([_to_unit(m, a, h, False), _to_unit(t1, a, h, False)])
        pt, bx = slice(None, M), slice(M, None)
        a0 = _cols(_enclose_segments(sp.C[si], u0[pt], u1[pt]))
        inv = _I(sp.inv_lo[si2], sp.inv_hi[si2])
        a1 = [v * inv for v in _cols(_enclose_widened(sp.C1[si2], sp.S1[si2], u0, u1))]
        inv2 = inv[bx].sqr()
        a2 = [v * inv2 for v in _cols(_enclose_widened(sp.C2[si], sp.S2[si], u0[bx], u1[bx]))]
        r = np.maximum(_up(m - t0), _up(t1 - m))
        rad = _I(-r, r)
        rad2 = _I(np.zeros_like(r), _up(r * r))
        pidx = np.clip(np.searchsorted(starts, m, side="right") - 1, 0, starts.size - 1)
        bnd = np.empty(M)
        for g in groups:
            if len(groups) == 1:
                sel, loc = slice(None), pidx
            else:
                sel = np.flatnonzero(np.isin(pidx, g.index))
                loc = np.searchsorted(g.index, pidx[sel])
            o0, o1m, o1, o2, bad = _offset_box_terms(g, loc, d, t0[sel], t1[sel], m[sel])
            mag2 = None
            for j in range(2):
                e0 = a0[j][sel] - o0[j]
                first = e0 + (a1[j][bx][sel] - o1[j]) * rad[sel]
                second = e0 + (a1[j][pt][sel] - o1m[j]) * rad[sel] + (0.5 * (a2[j][sel] - o2[j])) * rad2[sel]
                e = _I(np.maximum(first.lo, second.lo), np.minimum(first.hi, second.hi))
                mag2 = e.sqr() if mag2 is None else mag2 + e.sqr()
            b = _up(np.sqrt(mag2.hi))
            b[bad] = np.inf
            bnd[sel] = b
    return np.where(np.isnan(bnd), np.inf, bnd)


# --- interval Taylor series for the band protocol ------------------------------------------------------
def _offset_series(enc, K, d):
    """Interval Taylor arithmetic: from enclosures ``enc[j]`` of ``P^(j)`` (j <= K + 1, Interval (M, 2)) the
    enclosures of ``O^(j)``, j = 0..K, as (lo, hi) arrays (K+1, M, 2); ``ok`` (M,) False where ``|P'|`` may be 0.
    """
    from cagd_wb.core.interval import Interval
    fact = [float(math.factorial(j)) for j in range(K + 1)]
    # Taylor coefficients of P' at any t of the cell: P^(j+1)(t) / j! (factorials are exact doubles).
    dx = [enc[j + 1][:, 0] / fact[j] for j in range(K + 1)]
    dy = [enc[j + 1][:, 1] / fact[j] for j in range(K + 1)]
    s = []
    for n in range(K + 1):                        # S = P'.P' (Cauchy product, symmetric terms once)
        acc = None
        for i in range((n + 1) // 2):
            term = (dx[i] * dx[n - i] + dy[i] * dy[n - i]) * 2.0
            acc = term if acc is None else acc + term
        if n % 2 == 0:
            h = n // 2
            sq = dx[h] ** 2 + dy[h] ** 2
            acc = sq if acc is None else acc + sq
        s.append(acc)
    ok = s[0].lo > 0
    s0 = Interval._raw(np.where(ok, s[0].lo, 1.0), np.where(ok, s[0].hi, 1.0))
    r = [s0.sqrt().reciprocal()]                 # R = S^(-1/2): n s_0 r_n = sum_j (j/2 - n) s_j r_(n-j)
    for n in range(1, K + 1):
        acc = None
        for j in range(1, n + 1):
            term = (s[j] * r[n - j]) * (0.5 * j - n)
            acc = term if acc is None else acc + term
        r.append(acc / (s0 * float(n)))
    lo = np.empty((K + 1,) + enc[0].shape)
    hi = np.empty_like(lo)
    dd = Interval(d)
    for k in range(K + 1):
        nx = ny = None                           # N_k = (J P' R)_k, J(x, y) = (y, -x)
        for i in range(k + 1):
            tx, ty = dy[i] * r[k - i], dx[i] * r[k - i]
            nx = tx if nx is None else nx + tx
            ny = ty if ny is None else ny + ty
        scale = dd * fact[k]
        ox = enc[k][:, 0] + scale * nx
        oy = enc[k][:, 1] - scale * ny
        lo[k] = np.stack([ox.lo, oy.lo], axis=1)
        hi[k] = np.stack([ox.hi, oy.hi], axis=1)
    return lo, hi, ok


def _offset_series_bounds(prov, ua, ub, k, d):
    """Enclosures (lo, hi), each (M, 2), of ``O^(k)`` over cells ``[ua, ub]`` inside one span.

    Cells of positive width also get the mean value form ``O^(k)(m) + O^(k+1)([t]) ([t] - m)`` (12.21)-(12.24)
    and keep the intersection of both: the direct series overestimates the width of ``O^(k)([t])`` by a
    factor of a few hundred (dependency), the mean value form only by that of the radius times ``O^(k+1)``.
    """
    from cagd_wb.core.interval import Interval
    m = ua.size
    with np.errstate(all="ignore"):
        try:
            if d == 0.0:
                e = prov.cell_bounds(ua, ub, k)
                return e.lo, e.hi
            wide = ub > ua
            K = k + 1 if wide.any() else k
            enc = [prov.cell_bounds(ua, ub, j) for j in range(K + 2)]
            lo_all, hi_all, ok = _offset_series(enc, K, d)
            lo, hi = lo_all[k], hi_all[k]
            if K > k:
                w = np.flatnonzero(wide)
                mid = np.clip(0.5 * ua[w] + 0.5 * ub[w], ua[w], ub[w])
                rad = _up(np.maximum(_up(mid - ua[w]), _up(ub[w] - mid)))
                penc = [prov.cell_bounds(mid, mid, j) for j in range(k + 2)]
                plo, phi, pok = _offset_series(penc, k, d)
                der = Interval._raw(lo_all[k + 1][w], hi_all[k + 1][w])
                mv = Interval._raw(plo[k], phi[k]) + der * Interval._raw(-rad[:, None], rad[:, None])
                good = pok & ok[w]
                g = w[good]
                lo[g] = np.maximum(lo[g], mv.lo[good])
                hi[g] = np.minimum(hi[g], mv.hi[good])
        except CertificationError:
            if m == 1:
                return np.full((1, 2), -np.inf), np.full((1, 2), np.inf)
            parts = [_offset_series_bounds(prov, ua[i:i + 1], ub[i:i + 1], k, d) for i in range(m)]
            return np.vstack([p[0] for p in parts]), np.vstack([p[1] for p in parts])
    bad = ~ok | np.isnan(lo).any(axis=1) | np.isnan(hi).any(axis=1)
    lo[bad], hi[bad] = -np.inf, np.inf
    return lo, hi

# --- trimming --------------------------------------------------------------------------------------
def _hull_box(h):
    pts = h[:, :-1] / h[:, -1:]
    return pts.min(axis=0), pts.max(axis=0)


def _split_half(h):
    """``bn.subdivide(h, 0.5)`` without re-validating the (already valid) coefficients."""
    n = h.shape[0] - 1
    left = np.empty_like(h)
    right = np.empty_like(h)
    pts = h
    left[0], right[n] = pts[0], pts[n]
    for j in range(1, n + 1):
        pts = pts[:-1] + 0.5 * (pts[1:] - pts[:-1])
        left[j] = pts[0]
        right[n - j] = pts[-1]
    return left, right


#: Most subdivision steps for one pair of spans in :func:`self_intersections` (coincident spans, as the
#: opposite sides of a 30 x 20 rectangle offset by 10, would otherwise subdivide along their whole overlap).
MAX_PAIR_NODES = 4096
#: More candidate crossings than this for one pair of spans means the spans overlap (run along each other).
_OVERLAP_CANDIDATES = 64


def _intersect_spans(h1, h2, scale, depth=0, box1=(0.0, 1.0), box2=(0.0, 1.0), out=None, budget=None):
    """Intersections of two Bézier spans (homogeneous control points on [0, 1]) by subdivision (§7.5).

    Boxes that still overlap when small (or nearly flat) are handed to Newton's method on
    ``c1(s) - c2(t) = 0``; results are local parameters ``(s, t)``. At most :data:`MAX_PAIR_NODES`
    subdivision steps (``budget``, a one-element list, counts them down).
    """
    out = [] if out is None else out
    budget = [MAX_PAIR_NODES] if budget is None else budget
    budget[0] -= 1
    if budget[0] < 0:
        return out
    lo1, hi1 = _hull_box(h1)
    lo2, hi2 = _hull_box(h2)
    slack = 1e-12 * scale
    if np.any(lo1 > hi2 + slack) or np.any(lo2 > hi1 + slack):
        return out
    size1, size2 = np.max(hi1 - lo1), np.max(hi2 - lo2)
    if max(size1, size2) < 1e-4 * scale or depth > 40:
        out.append((0.5 * sum(box1), 0.5 * sum(box2), box1, box2))
        return out
    if size1 >= size2:
        l, r = _split_half(h1)
        m = 0.5 * sum(box1)
        _intersect_spans(l, h2, scale, depth + 1, (box1[0], m), box2, out, budget)
        _intersect_spans(r, h2, scale, depth + 1, (m, box1[1]), box2, out, budget)
    else:
        l, r = _split_half(h2)
        m = 0.5 * sum(box2)
        _intersect_spans(h1, l, scale, depth + 1, box1, (box2[0], m), out, budget)
        _intersect_spans(h1, r, scale, depth + 1, box1, (m, box2[1]), out, budget)
    return out


def _halves_many(h):
    """``bn.subdivide(h_k, 0.5)`` for stacked coefficients h (N, n+1, dim): ``(left, right)``."""
    n = h.shape[1] - 1
    left = np.empty_like(h)
    right = np.empty_like(h)
    pts = h
    left[:, 0], right[:, n] = pts[:, 0], pts[:, n]
    for j in range(1, n + 1):
        pts = pts[:, :-1] + 0.5 * (pts[:, 1:] - pts[:, :-1])
        left[:, j] = pts[:, 0]
        right[:, n - j] = pts[:, -1]
    return left, right


def _batch_candidates(spans, pairs, scale):
    """:func:`_intersect_spans` for all span pairs at once, breadth first: each level bounds, tests and halves
    the boxes of every pair in one numpy pass (pairs grouped by the two degrees). The same tests and
    leaves as the recursion; a pair that would spend more than :data:`MAX_PAIR_NODES` steps is handed to
    :func:`_intersect_spans` itself (whose budget cuts the search in its own depth-first order)."""
    out = [[] for _ in range(len(pairs))]
    groups = {}
    for k, (i, j) in enumerate(pairs):
        groups.setdefault((spans[i][3].shape, spans[j][3].shape), []).append(k)
    slack, small = 1e-12 * scale, 1e-4 * scale
    for idx in groups.values():
        idx = np.asarray(idx)
        h1 = np.stack([spans[int(pairs[k][0])][3] for k in idx])
        h2 = np.stack([spans[int(pairs[k][1])][3] for k in idx])
        pid = idx.copy()
        box = np.tile([0.0, 1.0, 0.0, 1.0], (idx.size, 1))
        used = np.zeros(len(pairs), dtype=np.int64)
        fallback = np.zeros(len(pairs), dtype=bool)
        depth = 0
        while pid.size:
            np.add.at(used, pid, 1)
            over = used[pid] > MAX_PAIR_NODES
            if over.any():
                fallback[pid[over]] = True
            keep = ~fallback[pid]
            pid, h1, h2, box = pid[keep], h1[keep], h2[keep], box[keep]
            p1 = h1[:, :, :-1] / h1[:, :, -1:]
            p2 = h2[:, :, :-1] / h2[:, :, -1:]
            lo1, hi1, lo2, hi2 = p1.min(axis=1), p1.max(axis=1), p2.min(axis=1), p2.max(axis=1)
            meet = ~(np.any(lo1 > hi2 + slack, axis=1) | np.any(lo2 > hi1 + slack, axis=1))
            size1, size2 = np.max(hi1 - lo1, axis=1), np.max(hi2 - lo2, axis=1)
            leaf = meet & ((np.maximum(size1, size2) < small) | (depth > 40))
            for k, b in zip(pid[leaf], box[leaf]):
                out[k].append((0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), (b[0], b[1]), (b[2], b[3])))
            go = meet & ~leaf
            pid, h1, h2, box, first = pid[go], h1[go], h2[go], box[go], (size1 >= size2)[go]
            m1, m2 = 0.5 * (box[:, 0] + box[:, 1]), 0.5 * (box[:, 2] + box[:, 3])
            l1, r1 = _halves_many(h1[first])
            l2, r2 = _halves_many(h2[~first])
            f, s_ = first, ~first
            bl, br = box.copy(), box.copy()
            bl[f, 1], br[f, 0] = m1[f], m1[f]
            bl[s_, 3], br[s_, 2] = m2[s_], m2[s_]
            nh1 = np.concatenate([l1, r1, h1[s_], h1[s_]])
            nh2 = np.concatenate([h2[f], h2[f], l2, r2])
            box = np.concatenate([bl[f], br[f], bl[s_], br[s_]])
            pid = np.concatenate([pid[f], pid[f], pid[s_], pid[s_]])
            h1, h2 = nh1, nh2
            depth += 1
        for k in np.flatnonzero(fallback):
            i, j = pairs[k]
            out[k] = _intersect_spans(spans[int(i)][3], spans[int(j)][3], scale)
    for k in range(len(out)):
        out[k].sort()        # the depth-first order: by the first span's parameter, then the second's
    return out


def _point_ders_many(h, u):
    """Points and derivatives of stacked homogeneous Bézier spans h (N, n+1, dim+1) on [0, 1] at u (N,).

    One de Casteljau run (2.4) a span, without re-validation (the spans were validated when built): the
    next-to-last level gives the hodograph ``n (b1 - b0)`` (2.7); then the quotient rule.
    """
    n = h.shape[1] - 1
    pts = h
    uu = u[:, None, None]
    for _ in range(n - 1):
        pts = pts[:, :-1] + uu * (pts[:, 1:] - pts[:, :-1])
    if n == 0:
        v, d = pts[:, 0], np.zeros_like(pts[:, 0])
    else:
        v = pts[:, 0] + u[:, None] * (pts[:, 1] - pts[:, 0])
        d = n * (pts[:, 1] - pts[:, 0])
    p = v[:, :-1] / v[:, -1:]
    return p, (d[:, :-1] - d[:, -1:] * p) / v[:, -1:]


def _newton_many(spans, jobs, scale):
    """Newton's method on ``c1(s) - c2(t) = 0`` from every job ``(i, j, _, s, t)`` at once (jobs grouped by
    the spans' shapes): at most 30 steps, stopping at a singular Jacobian or a step below 1e-15, dropping a
    start that leaves [-0.05, 1.05]^2; accepted when the clipped points are within 1e-9 scale. Returns
    ``(s, t)`` or None per job."""
    out = [None] * len(jobs)
    groups = {}
    for k, (i, j, _, _, _) in enumerate(jobs):
        groups.setdefault((spans[i][3].shape, spans[j][3].shape), []).append(k)
    for idx in groups.values():
        h1 = np.stack([spans[jobs[k][0]][3] for k in idx])
        h2 = np.stack([spans[jobs[k][1]][3] for k in idx])
        s = np.array([jobs[k][3] for k in idx], dtype=float)
        t = np.array([jobs[k][4] for k in idx], dtype=float)
        live = np.ones(len(idx), dtype=bool)
        lost = np.zeros(len(idx), dtype=bool)
        with np.errstate(all="ignore"):
            for _ in range(30):
                a = np.flatnonzero(live)
                if not a.size:
                    break
                p1, d1 = _point_ders_many(h1[a], s[a])
                p2, d2 = _point_ders_many(h2[a], t[a])
                f = p1 - p2
                det = d2[:, 0] * d1[:, 1] - d1[:, 0] * d2[:, 1]
                sing = np.abs(det) < 1e-300
                live[a[sing]] = False
                a, f, d1, d2, det = a[~sing], f[~sing], d1[~sing], d2[~sing], det[~sing]
                ds = (f[:, 0] * d2[:, 1] - f[:, 1] * d2[:, 0]) / det
                dt = (f[:, 0] * d1[:, 1] - d1[:, 0] * f[:, 1]) / det
                s[a] += ds
                t[a] += dt
                out_box = ~((-0.05 <= s[a]) & (s[a] <= 1.05) & (-0.05 <= t[a]) & (t[a] <= 1.05))
                lost[a[out_box]] = True
                live[a[out_box]] = False
                live[a[~out_box & (np.abs(ds) + np.abs(dt) < 1e-15)]] = False
        s, t = np.clip(s, 0.0, 1.0), np.clip(t, 0.0, 1.0)
        p1, _ = _point_ders_many(h1, s)
        p2, _ = _point_ders_many(h2, t)
        good = ~lost & (np.linalg.norm(p1 - p2, axis=1) <= 1e-9 * scale)
        for k, g, sv, tv in zip(idx, good, s, t):
            out[k] = (float(sv), float(tv)) if g else None
    return out


def _span_list(elements):
    spans = []
    for e, el in enumerate(elements):
        H, lo, hi = _extract_homogeneous(el)
        spans.extend((e, float(a), float(b), h) for a, b, h in zip(lo, hi, H))
    return spans


def _evaluate_extracted(extracted, t):
    """Points at parameters t (inside the domain) of a curve given by :func:`_extract_homogeneous`:
    de Casteljau (2.4) on the span of each t, then the projection."""
    H, lo, hi = extracted
    i = np.clip(np.searchsorted(lo, t, side="right") - 1, 0, lo.size - 1)
    u = ((t - lo[i]) / (hi[i] - lo[i]))[:, None, None]
    pts = H[i]
    for _ in range(pts.shape[1] - 1):
        pts = pts[:, :-1] + u * (pts[:, 1:] - pts[:, :-1])
    return pts[:, 0, :-1] / pts[:, 0, -1:]


def _extract_homogeneous(curve):
    """Bézier extraction (§6.3) of a B-spline in one batch: ``(H (S, p+1, dim+1), lo (S,), hi (S,))``.

    The Bézier points of the span ``[u_s, u_(s+1)]`` are the blossoms ``b(u_s^(p-j), u_(s+1)^j)``
    (de Boor's algorithm with varying arguments), evaluated for all spans and all j at once; the same
    points as :meth:`BSplineCurve.to_bezier` (knot insertion) to rounding, without its loop over knots.
    """
    p, k, h = curve.degree, np.asarray(curve.knots, dtype=float), curve.homogeneous()
    a, b = curve.domain
    lo_idx = np.flatnonzero((k[:-1] < k[1:]) & (k[:-1] >= a) & (k[1:] <= b))
    if p == 0:
        return h[lo_idx][:, None], k[lo_idx], k[lo_idx + 1]
    u0, u1 = k[lo_idx], k[lo_idx + 1]
    S, J = lo_idx.size, p + 1
    # args[s, j, r]: r-th blossom argument of Bézier point j of span s.
    r = np.arange(p)
    args = np.where(r[None, None, :] < (p - np.arange(J))[None, :, None], u0[:, None, None], u1[:, None, None])
    g = lo_idx[:, None] - p + np.arange(J)[None, :]                       # (S, p+1) global pole indices
    c = np.broadcast_to(h[g][:, None], (S, J, J, h.shape[1])).copy()     # (S, j, i, dim+1)
    for lev in range(1, p + 1):
        i = np.arange(lev, p + 1)
        gi = g[:, i]                                                      # (S, len(i))
        left, right = k[gi], k[gi + p + 1 - lev]
        x = args[:, :, lev - 1][:, :, None]
        alpha = (x - left[:, None, :]) / (right - left)[:, None, :]
        c[:, :, i] = (1.0 - alpha)[..., None] * c[:, :, i - 1] + alpha[..., None] * c[:, :, i]
    return c[:, :, p], u0, u1


def self_intersections(elements, closed=False):
    """Crossings of a chain of planar B-splines (with each other and themselves, between spans).

    Returns ``[(e1, t1, e2, t2)]``: element index and global parameter of both branches. Points that are
    only the shared end of consecutive spans (or of the last and first span of a closed chain) are not
    crossings.
    """
    spans = _span_list(elements)
    scale = max(1.0, max(np.abs(el.points).max() for el in elements))
    boxes = np.array([np.concatenate(_hull_box(s[3])) for s in spans])
    slack = 1e-12 * scale
    ov = ((boxes[:, None, 0] <= boxes[None, :, 2] + slack) & (boxes[None, :, 0] <= boxes[:, None, 2] + slack) &
          (boxes[:, None, 1] <= boxes[None, :, 3] + slack) & (boxes[None, :, 1] <= boxes[:, None, 3] + slack))
    n = len(spans)
    found = []
    pairs = np.argwhere(np.triu(ov, 1))     # row-major: the order of the double loop it replaced
    all_cands = _batch_candidates(spans, pairs, scale)
    jobs = []       # (i, j, adjacent, s, t): Newton starts, in the order the per-pair loop took them
    for (i, j), cands in zip(pairs, all_cands):
        i, j = int(i), int(j)
        adjacent = j == i + 1 or (closed and i == 0 and j == n - 1)
        if adjacent:
            # Boxes at the shared end of consecutive spans are that shared point (tangent-continuous
            # offsets: Newton there has a singular Jacobian and ran its 30 steps for nothing).
            at_end = (lambda b1, b2: b1[1] == 1.0 and b2[0] == 0.0) if j == i + 1 else \
                (lambda b1, b2: b1[0] == 0.0 and b2[1] == 1.0)
            cands = [cd for cd in cands if not at_end(cd[2], cd[3])]
        if len(cands) > _OVERLAP_CANDIDATES:
            # The spans run along each other: their crossings are the ends of the overlap.
            cands = sorted(cands)
            cands = [cands[0], cands[-1]]
        jobs.extend((i, j, adjacent, s, t) for s, t, _, _ in cands)
    for (i, j, adjacent, _, _), res in zip(jobs, _newton_many(spans, jobs, scale)):
        if res is None:
            continue
        e1, a1, b1, _ = spans[i]
        e2, a2, b2, _ = spans[j]
        s, t = res
        if adjacent:
            p_shared = (s > 1 - 1e-7 and t < 1e-7) if j == i + 1 else (s < 1e-7 and t > 1 - 1e-7)
            if p_shared:
                continue
        t1g, t2g = a1 + s * (b1 - a1), a2 + t * (b2 - a2)
        if any(x[0] == e1 and x[2] == e2 and abs(x[1] - t1g) < 1e-9 and abs(x[3] - t2g) < 1e-9
               for x in found):
            continue
        found.append((e1, t1g, e2, t2g))
    return found


def distance_to_curve(curve, point):
    """Smallest distance from ``point`` to a planar Bézier or B-spline curve (exact foot points).

    Foot points solve ``(P(u) - Q) . P'(u) = 0``; for a rational piece the numerator
    ``(H - Q w) . (H'w - Hw')`` (degree 3n-1) is used. Roots come from the Bernstein root finder.
    """
    q = as_array(point, "point", ndim=1)
    if q.size not in (2, 3):
        raise GeometryError(f"point: expected 2 or 3 coordinates, got {q.size}")
    return float(distances_to_curve(curve, q[None, :2])[0])


def distances_to_curve(curve, points):
    """:func:`distance_to_curve` for many points (M, 2) at once: ``(M,)`` exact distances.

    The Bézier pieces are extracted once; a piece is solved for a point only when the distance to its
    control points' bounding box (a lower bound: the convex hull property, weights > 0) is within the best
    distance found so far from samples of the curve (an upper bound), so a point usually solves one or two
    pieces of a long B-spline instead of all of them.
    """
    q = as_array(points, "points", ndim=2)
    if q.shape[1] not in (2, 3):
        raise GeometryError(f"points: expected 2 or 3 coordinates a point, got {q.shape[1]}")
    q = q[:, :2]
    curve = _planar(curve)[0]
    pieces = [_Piece(b) for b in _bezier_pieces(curve)]
    pts = [bn.project(p.h) for p in pieces]
    lo = np.array([p.min(axis=0) for p in pts])
    hi = np.array([p.max(axis=0) for p in pts])
    us = np.linspace(0.0, 1.0, 9)
    samples = np.concatenate([bn.project(bn.evaluate(p.h, us)) for p in pieces])
    best = np.empty(len(q))
    for s0 in range(0, len(q), 256):
        qq = q[s0:s0 + 256]
        best[s0:s0 + 256] = np.sqrt(((qq[:, None, :] - samples[None]) ** 2).sum(axis=2).min(axis=1))
    gap = np.maximum(np.maximum(lo[None] - q[:, None], q[:, None] - hi[None]), 0.0)
    lower = np.sqrt((gap ** 2).sum(axis=2))                  # (M, pieces)
    mm, kk = np.nonzero(lower <= best[:, None])
    if not any(p.rational for p in pieces) and len({p.bez.degree for p in pieces}) == 1:
        # All pairs at once (a piece pruned here has distance >= its box's, above the samples' best).
        dist, ok = _foot_distances(np.stack([p.bez.points for p in pieces]), kk, q[mm])
        np.minimum.at(best, mm[ok], dist[ok])
        mm, kk = mm[~ok], kk[~ok]
    for m, k in zip(mm, kk):
        best[m] = min(best[m], _piece_distance(pieces[k], q[m]))
    return best


def _power_matrix(n):
    """``M`` with ``a = M b``: power-basis coefficients of a degree-n Bernstein polynomial on [0, 1]
    (``a_k = C(n, k) sum_i (-1)^(k-i) C(k, i) b_i``, §2.15)."""
    m = np.zeros((n + 1, n + 1))
    for k in range(n + 1):
        for i in range(k + 1):
            m[k, i] = math.comb(n, k) * math.comb(k, i) * (-1) ** (k - i)
    return m


def _foot_distances(points, piece, q):
    """Distances from ``q[j]`` (J, 2) to polynomial Bézier pieces ``points[piece[j]]`` ((K, n+1, 2)) in one
    batch: the foot-point condition ``(P(u) - q) . P'(u) = 0`` in power form (degree 2n - 1), its roots as
    the eigenvalues of stacked companion matrices, one Newton step on them, and the ends u = 0, 1.

    Every candidate is a point of the piece, so the minimum is never below the true distance; every real
    root in [0, 1] is a candidate (eigenvalues near the real axis are kept, their real part clipped), so it
    is the true distance to rounding. Returns ``(distances, ok)``: ``ok`` False where the leading
    coefficient is too small for a companion matrix (those go through :func:`_piece_distance`).
    """
    n = points.shape[1] - 1
    a = np.einsum("ki,sid->skd", _power_matrix(n), points)[piece]      # (J, n+1, 2)
    r = a.copy()
    r[:, 0] -= q
    da = a[:, 1:] * np.arange(1, n + 1)[None, :, None]                 # P' in power form
    deg = 2 * n - 1
    f = np.zeros((piece.size, deg + 1))
    for i in range(n + 1):
        for j in range(n):
            f[:, i + j] += np.einsum("jd,jd->j", r[:, i], da[:, j])
    top = f[:, -1]
    ok = np.abs(top) > 1e-9 * np.abs(f).max(axis=1)
    cand = [np.zeros((piece.size, 1)), np.ones((piece.size, 1))]
    if deg >= 1 and ok.any():
        comp = np.zeros((piece.size, deg, deg))
        comp[:, 1:, :-1] = np.eye(deg - 1)[None]
        comp[:, :, -1] = -f[:, :-1] / np.where(ok, top, 1.0)[:, None]
        ev = np.linalg.eigvals(np.where(ok[:, None, None], comp, 0.0))
        near = (np.abs(ev.imag) < 0.1) & (ev.real > -0.1) & (ev.real < 1.1)
        u = np.clip(np.where(near, ev.real, 0.0), 0.0, 1.0)
        fu = _polyval(f, u)
        dfu = _polyval(f[:, 1:] * np.arange(1, deg + 1)[None], u)
        step = np.where(dfu != 0, fu / np.where(dfu != 0, dfu, 1.0), 0.0)
        cand += [u, np.clip(u - step, 0.0, 1.0)]
    u = np.concatenate(cand, axis=1)                                   # (J, C)
    pts = np.stack([_polyval(a[:, :, 0], u), _polyval(a[:, :, 1], u)], axis=2)
    dist = np.sqrt(((pts - q[:, None, :]) ** 2).sum(axis=2)).min(axis=1)
    return dist, ok | (deg < 1)


def _polyval(c, u):
    """Horner's rule for power-basis rows ``c`` (J, k) at parameters ``u`` (J, C)."""
    out = np.broadcast_to(c[:, -1:], u.shape).copy()
    for j in range(c.shape[1] - 2, -1, -1):
        out = out * u + c[:, j:j + 1]
    return out


def _piece_distance(piece, q):
    h = piece.h
    rel = [h[:, 0] - q[0] * h[:, 2], h[:, 1] - q[1] * h[:, 2]]
    f = _add(mul(rel[0], piece.D[0]), mul(rel[1], piece.D[1]))
    us = np.concatenate([[0.0, 1.0], _roots01(f) if np.abs(f).max() > 0 else []])
    pts = bn.project(bn.evaluate(h, us))
    return float(np.linalg.norm(pts - q, axis=1).min())


# --- loops erased by an inward offset -------------------------------------------------------------
def _polyline(curves, per_span=64):
    """Points along a chain of planar curves (``per_span`` chords a Bézier span), and the largest distance
    of a chord's midpoint parameter from its chord (the polyline's deviation, estimated at the midpoints)."""
    pts, dev = [], 0.0
    for c in curves:
        for bez in _bezier_pieces(c):
            a, b = bez.interval
            u = np.linspace(a, b, 2 * per_span + 1)
            v = bez.evaluate(u)[:, :2]
            ends, mids = v[::2], v[1::2]
            dev = max(dev, float(np.linalg.norm(mids - 0.5 * (ends[1:] + ends[:-1]), axis=1).max()))
            pts.append(ends if not pts else ends[1:])
    return np.vstack(pts), dev


def _polyline_distance(q, poly):
    """Distance from points q (G, 2) to a closed polyline (S+1, 2 with last = first), and inside flags."""
    a, b = poly[:-1], poly[1:]
    ab = b - a
    L2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    out = np.empty(len(q))
    inside = np.zeros(len(q), dtype=bool)
    step = max(1, 2 ** 18 // max(len(a), 1))     # (step, chords) temporaries of at most 2 MiB each
    for s in range(0, len(q), step):
        qq = q[s:s + step, None, :]
        t = np.clip(np.einsum("gij,ij->gi", qq - a[None], ab) / L2, 0.0, 1.0)
        foot = a[None] + t[..., None] * ab[None]
        out[s:s + step] = np.sqrt(np.min(np.sum((qq - foot) ** 2, axis=2), axis=1))
        # Even-odd rule: crossings of the ray to +x.
        y0, y1 = a[None, :, 1], b[None, :, 1]
        cross = (y0 > qq[..., 1]) != (y1 > qq[..., 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = a[None, :, 0] + (qq[..., 1] - y0) * ab[None, :, 0] / (y1 - y0)
        inside[s:s + step] = (np.sum(cross & (xc > qq[..., 0]), axis=1) % 2) == 1
    return out, inside


_DIRS = np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [1, -1], [-1, 1], [-1, -1]], dtype=float)


def _pattern_search(best, r, step, stop, value, steps):
    """Maximize ``value`` (points (8, 2) -> values (8,)) from ``best`` by the 8-direction pattern search."""
    for _ in range(steps):
        cand = best + step * _DIRS
        v = value(cand)
        k = int(np.argmax(v))
        if v[k] > r:
            best, r = cand[k], float(v[k])
        else:
            step *= 0.5
            if step < stop:
                break
    return best, r


def _loop_polyline(curves, chords=1024):
    """``(2-D curves, closed polyline, its chord deviation, orientation)`` of a closed chain."""
    if isinstance(curves, (BezierCurve, BSplineCurve)):
        curves = [curves]
    flat = [_planar(c)[0] for c in curves]
    if not flat:
        raise GeometryError("curves: a loop needs at least one curve")
    spans = sum(len(_bezier_pieces(c)) for c in flat)
    poly, dev = _polyline(flat, per_span=max(2, min(64, chords // max(spans, 1))))
    poly = np.vstack([poly, poly[:1]])
    area = 0.5 * float(np.sum(poly[:-1, 0] * poly[1:, 1] - poly[1:, 0] * poly[:-1, 1]))
    return flat, poly, dev, (1 if area >= 0 else -1)


def loop_inradius(curves, refine=False):
    """``(radius, centre, orientation)`` of a closed chain of planar curves: the radius of the largest circle
    inside the loop (its inradius: an inward offset by at least this much leaves nothing), the circle's
    centre, and +1 for a counter-clockwise loop, -1 for a clockwise one.

    The centre is searched on a polyline of about 1024 chords (at most 64 a span; a 32 x 32 grid, then a
    pattern search); the radius is the exact distance from that centre to the curves
    (:func:`distance_to_curve`), so it is a lower bound of the inradius, within about the polyline's chord
    deviation of it. ``refine``: search on a polyline of 8192 chords instead. Bounded work:
    ``O((grid + 1600) x chords)`` and one exact distance.
    """
    flat, poly, dev, orient = _loop_polyline(curves, 8192 if refine else 1024)
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    g = np.linspace(0.0, 1.0, 34)[1:-1]
    gx, gy = np.meshgrid(lo[0] + g * (hi[0] - lo[0]), lo[1] + g * (hi[1] - lo[1]))
    q = np.stack([gx.ravel(), gy.ravel()], axis=1)
    dist, inside = _polyline_distance(q, poly)
    if not inside.any():
        return 0.0, 0.5 * (lo + hi), orient
    k = int(np.argmax(np.where(inside, dist, -1.0)))
    scale = max(1.0, float(np.abs(poly).max()))

    def on_polyline(c):
        d2, in2 = _polyline_distance(c, poly)
        return np.where(in2, d2, -1.0)

    best, _ = _pattern_search(q[k], float(dist[k]), float(np.max(hi - lo)) / 33, 1e-12 * scale, on_polyline, 200)
    r = min(distance_to_curve(b, best) for b in flat)
    return float(r), best, orient


def erased_by_offset(curves, distance):
    """The inradius when an offset by ``distance`` erases a closed chain of planar curves, else None.

    An inward offset (``distance < 0`` for a counter-clockwise loop, > 0 for a clockwise one: positive is the
    right of travel) by at least the inradius leaves nothing but, at equality, a degenerate medial point or
    segment. Decided on the exact distance from the best centre found (:func:`loop_inradius`, on a finer
    polyline when the distance is within 1 % of it), to ``1e-9`` of the profile's size.
    """
    d = as_real(distance, "distance")
    if d * _loop_polyline(curves)[3] >= 0:
        return None        # outward: nothing to erase (and no inradius search)
    r, _, orient = loop_inradius(curves)
    scale = max(1.0, max(float(np.abs(_planar(c)[0].points).max()) for c in curves))
    eps = 1e-9 * scale
    if abs(d) < r - eps and abs(d) < 0.99 * r:
        return None
    if abs(d) < r - eps or abs(d) < 1.01 * r:
        r = loop_inradius(curves, refine=True)[0]
    return r if abs(d) >= r - eps else None


def subcurve(curve, s, e):
    """The part of a B-spline between parameters s < e, as a clamped B-spline on [s, e] (knot insertion)."""
    if not isinstance(curve, BSplineCurve):
        raise GeometryError(f"curve: expected a BSplineCurve, got {type(curve).__name__}")
    s, e = as_real(s, "s", error=DomainError), as_real(e, "e", error=DomainError)
    if not curve.domain[0] <= s < e <= curve.domain[1]:
        raise DomainError(f"s, e: need {curve.domain[0]:g} <= s < e <= {curve.domain[1]:g}, got [{s:g}, {e:g}]")
    p = curve.degree
    a, b = curve.domain
    c = curve
    for u in (s, e):
        if a < u < b:
            m = int(np.sum(c.knots == u))
            if m < p:
                c = c.insert_knot(u, p - m)
    k = c.knots
    # Pole j is the blossom at k[j+1..j+p]; the one at (s, ..., s) starts the piece.
    first = int(np.searchsorted(k, s, side="right")) - 1 - p
    inner = k[(k > s) & (k < e)]
    knots = np.concatenate([[s] * (p + 1), inner, [e] * (p + 1)])
    count = knots.size - p - 1
    pts = c.points[first:first + count]
    w = None if c.weights is None else c.weights[first:first + count]
    return BSplineCurve(p, knots, pts, w)


def _trim_chain(elements, bases, radius, tol, z, closed=False):
    """Split the chain at its crossings and keep the pieces at distance ``radius`` from the bases."""
    cross = self_intersections(elements, closed)
    breaks = [set() for _ in elements]
    for e1, t1, e2, t2 in cross:
        breaks[e1].add(t1)
        breaks[e2].add(t2)
    pieces = []  # (element, lo, hi, keep)
    for e, el in enumerate(elements):
        a, b = el.domain
        ts = [a] + sorted(t for t in breaks[e] if a < t < b) + [b]
        cut = [(lo, hi) for lo, hi in zip(ts[:-1], ts[1:]) if hi - lo > 1e-12 * max(1.0, b - a)]
        if not cut:
            continue
        probe_t = np.concatenate([lo + (hi - lo) * np.array([0.25, 0.5, 0.75]) for lo, hi in cut])
        probes = _evaluate_extracted(_extract_homogeneous(el), probe_t)
        for k, (lo, hi) in enumerate(cut):
            pieces.append([e, lo, hi, probes[3 * k:3 * k + 3]])
    # Three probes a piece, all pieces against every base in one batch (bounded by the pieces' boxes).
    if pieces:
        probes = np.vstack([pc[3] for pc in pieces])[:, :2]
        dist = np.min([distances_to_curve(bc, probes) for bc in bases], axis=0).reshape(len(pieces), 3)
        for pc, dd in zip(pieces, dist):
            pc[3] = int(np.sum(dd >= radius - tol)) >= 2
    # Merge neighbouring kept pieces of one element.
    merged = []
    for pc in pieces:
        if merged and merged[-1][0] == pc[0] and merged[-1][3] and pc[3] and merged[-1][2] == pc[1]:
            merged[-1][2] = pc[2]
        else:
            merged.append(list(pc))
    kept = [pc for pc in merged if pc[3]]
    out = [subcurve(elements[e], lo, hi) for e, lo, hi, _ in kept]
    # A closed single-element chain kept across its seam: join the last piece and the first.
    if closed and len(elements) == 1 and len(kept) >= 2:
        a, b = elements[0].domain
        if kept[0][1] == a and kept[-1][2] == b:
            first, last = out[0], out[-1]
            shift = b - a
            moved = BSplineCurve(first.degree, first.knots + shift, first.points, first.weights)
            out = [_join_rational(last, moved)] + out[1:-1]
    return [_lift_bspline(c, z) for c in out]


def _join_rational(c1, c2):
    p = c1.degree
    knots = np.concatenate([c1.knots[:-1], c2.knots[p + 1:]])
    pts = np.vstack([c1.points, c2.points[1:]])
    w = None
    if c1.weights is not None or c2.weights is not None:
        w1 = np.ones(c1.points.shape[0]) if c1.weights is None else c1.weights
        w2 = np.ones(c2.points.shape[0]) if c2.weights is None else c2.weights
        w = np.concatenate([w1, w2[1:] * (w1[-1] / w2[0])])
    return BSplineCurve(p, knots, pts, w)


# --- wires with joins ------------------------------------------------------------------------------
JOINS = ("arc", "miter", "extension")


def _line(p, q, degree=1):
    return BSplineCurve(1, [0.0, 0.0, 1.0, 1.0], np.array([p, q], dtype=float))


def offset_wire(curves, distance, tol, join="arc", closed=None):
    """Offset a chain of planar curves (end of each = start of the next) with joins at its corners.

    Each curve is offset by :meth:`OffsetCurve.approximate`; where consecutive offsets leave a gap (the
    corner turns away from the offset side) the gap is closed by ``join``: ``"arc"`` a circular arc of
    radius |d| about the corner (rational quadratic, §2.12), ``"miter"`` the two end tangents extended
    until they meet (a sharp corner; ``"extension"`` when they are nearly parallel), ``"extension"`` the end
    tangents extended by |d| and joined by a straight segment (a clipped miter). Overlaps at the other
    corners, local loops and global self-intersections are then trimmed as in :meth:`OffsetCurve.trimmed`.
    Returns the list of trimmed B-spline pieces (offset pieces and joins) in chain order.
    """
    tol = _check_tol(tol)
    if isinstance(curves, (BezierCurve, BSplineCurve)):
        curves = [curves]
    if join not in JOINS:
        raise GeometryError(f"unknown join {join!r}; use one of {', '.join(JOINS)}")
    if not curves:
        raise GeometryError("offset_wire needs at least one curve")
    flat = [_planar(c) for c in curves]
    z = flat[0][1]
    bases = [f[0] for f in flat]
    d = as_real(distance, "distance")
    scale = max(1.0, max(np.abs(b.points).max() for b in bases))
    ends = [(b.evaluate(_domain(b)[0]), b.evaluate(_domain(b)[1])) for b in bases]
    for i in range(len(bases) - 1):
        if np.linalg.norm(ends[i][1] - ends[i + 1][0]) > 1e-7 * scale:
            raise GeometryError(f"curve {i + 1} does not start where curve {i} ends (gap "
                                f"{np.linalg.norm(ends[i][1] - ends[i + 1][0]):.3g}); orient the wire's curves in order")
    if closed is None:
        closed = bool(np.linalg.norm(ends[-1][1] - ends[0][0]) <= 1e-7 * scale)
    if d == 0.0:
        return [_lift_bspline(_as_bspline(b), z) for b in bases]
    if closed and erased_by_offset(bases, d) is not None:
        return []   # an inward offset beyond the inradius: nothing is left
    offs = [_as_2d(OffsetCurve(b, d).approximate(0.5 * tol)[0]) for b in bases]
    elements = []
    count = len(bases)
    for i in range(count):
        elements.append(offs[i])
        if i == count - 1 and not closed:
            break
        j = (i + 1) % count
        b1, b2 = bases[i], bases[j]
        corner = b1.evaluate(_domain(b1)[1])
        t1 = b1.derivative(_domain(b1)[1])
        t2 = b2.derivative(_domain(b2)[0])
        t1, t2 = t1 / np.linalg.norm(t1), t2 / np.linalg.norm(t2)
        e1 = offs[i].evaluate(offs[i].domain[1])
        s2 = offs[j].evaluate(offs[j].domain[0])
        if np.linalg.norm(e1 - s2) <= 1e-9 * scale:
            continue
        turn = t1[0] * t2[1] - t1[1] * t2[0]
        if d * turn <= 0 and np.dot(t1, t2) > -0.999999:
            continue  # the offsets overlap at this corner: trimming cuts them at their crossing
        elements.extend(_join_elements(join, corner, e1, s2, t1, t2, abs(d)))
    return _trim_chain(elements, bases, abs(d), tol, z, closed=closed)


def _join_elements(join, corner, e1, s2, t1, t2, r):
    from cagd_wb.core.bezier import circle_arcs
    if join == "arc":
        a0 = math.atan2(*(e1 - corner)[::-1])
        a1 = math.atan2(*(s2 - corner)[::-1])
        sweep = (a1 - a0 + math.pi) % (2 * math.pi) - math.pi
        if abs(sweep) >= math.pi - 1e-12:
            sweep = math.copysign(math.pi, -(t1[0] * t2[1] - t1[1] * t2[0]) or 1.0)
        arcs = circle_arcs(corner, r, a0, a0 + sweep)
        return [BSplineCurve.from_bezier(a) for a in arcs]
    if join == "miter":
        mat = np.array([t1, -t2]).T
        if abs(np.linalg.det(mat)) > 1e-3:
            s, _ = np.linalg.solve(mat, s2 - e1)
            if s > 0:
                m = e1 + s * t1
                return [_line(e1, m), _line(m, s2)]
    x1, x2 = e1 + r * t1, s2 - r * t2
    return [_line(e1, x1), _line(x1, x2), _line(x2, s2)]

"""Areas, centroids and moments of plane regions bounded by (rational) Bézier and B-spline edges (seed ch. 20).

Every quantity is a contour integral (Green's theorem) of a polynomial ``g(x, y)`` against ``dx`` or ``dy``:
area ``= contour x dy``, ``int x dA = contour x^2/2 dy``, ``int y dA = -contour y^2/2 dx``,
``int x^2 dA = contour x^3/3 dy``, ``int xy dA = contour x^2 y/2 dy``, ``int y^2 dA = -contour y^3/3 dx``;
the area under a curve (20.13) is ``int y dx`` and the volume of revolution (20.18) ``pi int y^2 dx``.

Polynomial pieces integrate exactly (§20.2: products of Bernstein polynomials, hodographs, and
``int_0^1 sum c_i B_i^N = sum c_i / (N+1)``). A rational piece ``R`` of degree r is written as a hybrid curve
(20.2)-(20.6) of even degree n with moving control point ``M(t)`` at ``m = n/2``; replacing ``M`` by the centre
``c`` of its control points' box gives a polynomial ``P`` with ``|P - R| <= max B_m^n * Delta`` (20.7)-(20.9),
``Delta`` the box's half-widths. With ``P(0) = R(0)``, ``P(1) = R(1)``, integration by parts gives for one
term (the seed's (20.27)-(20.29) in general form)

    |int g(R) dy_R - int g(P) dy_P| <= Dy (Gx |x_R'| + Gy |y_R'|) + (Gx Dx + Gy Dy) |y_P'|,

with ``Dx, Dy`` the bounds on ``|P - R|``, ``Gx, Gy`` bounds on ``|dg/dx|, |dg/dy|`` over a box holding both
curves, ``|R'| <= r (max w / min w)^2 max|Delta R_i|`` (20.21) and ``|P'| <= n max|Delta P_i|`` (20.19). A
piece whose bound exceeds its share of ``tol`` is halved (the bounds shrink, §20.4).

Rigour: Bézier extraction of B-splines, the hybrid points, the subdivisions and the polynomial integrals
all run in outward-rounded interval arithmetic (:class:`cagd_wb.core.interval.Interval`), so the result is an
enclosure of the exact integral for the edges as stored (float control points, weights and knots taken as
exact). A gap between consecutive edges (at most 1e-9 of the size) is closed by a straight segment.
"""
import math
import time

import numpy as np

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.interval import Interval, stack
from cagd_wb.core.validate import as_count, as_tolerance
from cagd_wb.errors import ConvergenceError, GeometryError

#: The integrands, as (coefficient, power of x, power of y, against 'x' or 'y') terms.
QUANTITIES = {
    "area": [(1.0, 1, 0, "y")],
    "sx": [(0.5, 2, 0, "y")],            # int x dA
    "sy": [(-0.5, 0, 2, "x")],           # int y dA
    "ixx": [(1.0 / 3.0, 3, 0, "y")],     # int x^2 dA
    "ixy": [(0.5, 2, 1, "y")],           # int x y dA
    "iyy": [(-1.0 / 3.0, 0, 3, "x")],    # int y^2 dA
}
#: Powers of the size L in each quantity (the tolerance of a quantity is tol * L^(power - 2)).
POWER = {"area": 2, "sx": 3, "sy": 3, "ixx": 4, "ixy": 4, "iyy": 4, "under": 2, "volume": 3}
MAX_DEPTH = 40


# --- interval Bernstein arithmetic ----------------------------------------------------------------
def _binom(n):
    return np.array([math.comb(n, i) for i in range(n + 1)], dtype=float)


def _iv_mul(a, b):
    """Bernstein product (§9.3) of two interval coefficient vectors."""
    m, n = a.shape[0] - 1, b.shape[0] - 1
    sa, sb = a * _binom(m), b * _binom(n)
    outer = sa[:, None] * sb[None, :]
    parts = []
    for k in range(m + n + 1):
        i = np.arange(max(0, k - n), min(m, k) + 1)
        parts.append(outer[i, k - i].sum(axis=0))
    return stack(parts) / _binom(m + n)


def _iv_hodograph(a):
    n = a.shape[0] - 1
    return (a[1:] - a[:-1]) * float(n)


def _iv_integral(a):
    """``int_0^1 sum a_i B_i^N dt = sum a_i / (N + 1)`` (§2.16)."""
    return a.sum(axis=0) / float(a.shape[0])


def _iv_split(h):
    """De Casteljau at 1/2 of interval homogeneous points ``(r+1, 3)``: the two halves."""
    rows = [h[i] for i in range(h.shape[0])]
    left, right = [rows[0]], [rows[-1]]
    while len(rows) > 1:
        rows = [(rows[i] + rows[i + 1]) * 0.5 for i in range(len(rows) - 1)]
        left.append(rows[0])
        right.append(rows[-1])
    return stack(left), stack(right[::-1])


def _iv_pieces(curve):
    """Interval homogeneous Bézier pieces ``(p+1, 3)`` of a 2-D Bézier or B-spline curve (Boehm in intervals)."""
    h = curve.homogeneous()
    if isinstance(curve, BezierCurve):
        return [Interval(h)], curve.is_rational
    p = curve.degree
    k = np.asarray(curve.knots, dtype=float)
    rows = [Interval(x) for x in h]
    a, b = curve.domain
    targets = [(u, p) for u in np.unique(k[(k > a) & (k < b)])] + [(a, p), (b, p)]
    for u, want in targets:
        while int(np.sum(k == u)) < want:
            s = int(np.sum(k == u))
            i = int(np.searchsorted(k, u, side="right") - 1)
            new = []
            for j in range(i - p + 1, i - s + 1):
                alpha = (Interval(u) - k[j]) / (Interval(k[j + p]) - k[j])
                new.append(rows[j - 1] * (1.0 - alpha) + rows[j] * alpha)
            rows = rows[: i - p + 1] + new + rows[i - s:]
            k = np.insert(k, i + 1, u)
    pieces = []
    for lo, hi in zip(np.unique(k[(k >= a) & (k <= b)])[:-1], np.unique(k[(k >= a) & (k <= b)])[1:]):
        span = int(np.searchsorted(k, lo, side="right") - 1)
        pieces.append(stack(rows[span - p: span + 1]))
    return pieces, curve.is_rational


# --- one polynomial piece -------------------------------------------------------------------------
def _powers(c, top):
    out = [Interval(np.ones(1))]
    for _ in range(top):
        out.append(_iv_mul(out[-1], c))
    return out


def _poly_integral(x, y, terms):
    """Enclosure of ``sum coef int x^a y^b d(var)`` over the polynomial piece with coefficients x, y."""
    top = max(max(a, b) for _, a, b, _ in terms)
    px, py = _powers(x, top), _powers(y, top)
    dx, dy = _iv_hodograph(x), _iv_hodograph(y)
    total = Interval(0.0)
    for coef, a, b, var in terms:
        f = _iv_mul(_iv_mul(px[a], py[b]), dx if var == "x" else dy)
        total = total + _iv_integral(f) * coef
    return total


# --- hybrid curves (20.2)-(20.9) ------------------------------------------------------------------
def hybrid(points, weights, n):
    """Hybrid form (20.4)-(20.6) of the rational Bézier curve: ``(P, M)`` as interval arrays.

    ``P`` has ``n + 1`` rows (row ``m = n // 2`` is unused, the moving point's place); ``M`` the ``r + 1``
    points of the moving control point, a rational curve with the same weights (20.3).
    """
    R = points if isinstance(points, Interval) else Interval(np.asarray(points, dtype=float))
    w = weights if isinstance(weights, Interval) else Interval(np.asarray(weights, dtype=float))
    r = R.shape[0] - 1
    m = n // 2
    cr, cn = _binom(r), _binom(n)
    P = [None] * (n + 1)
    P[0] = R[0]
    for k in range(1, m):                                    # (20.4)
        acc = Interval(np.zeros(2))
        for j in range(1, min(r, k) + 1):
            acc = acc + (R[j] - P[k - j]) * (w[j] * (cr[j] * cn[k - j]))
        P[k] = R[0] + acc / (w[0] * cn[k])
    P[n] = R[r]
    for k in range(n + r - 1, m + r, -1):                    # (20.5), i = k - r from n-1 down to m+1
        i = k - r
        acc = Interval(np.zeros(2))
        for j in range(max(0, k - n), r):
            acc = acc + (R[j] - P[k - j]) * (w[j] * (cr[j] * cn[k - j]))
        P[i] = R[r] + acc / (w[r] * cn[i])
    M = []
    for i in range(r + 1):                                   # (20.6)
        k = i + m
        acc = Interval(np.zeros(2))
        for j in range(max(0, k - n), min(r, k) + 1):
            if j != i:
                acc = acc + (R[j] - P[k - j]) * (w[j] * (cr[j] * cn[k - j]))
        M.append(R[i] + acc / (w[i] * (cn[m] * cr[i])))
    P[m] = Interval(np.zeros(2))
    return P, stack(M)


def _rational_piece(h, terms_by_q, n):
    """Enclosure and truncation bound of every quantity over one rational piece (interval homogeneous h)."""
    w = h[:, 2]
    R = stack([stack([h[i, 0] / w[i], h[i, 1] / w[i]]) for i in range(h.shape[0])])
    P, M = hybrid(R, w, n)
    m = n // 2
    box = Interval.hull_of(M, axis=0)
    c = box.mid()
    delta = np.maximum(_up(box.hi - c), _up(c - box.lo))
    P[m] = Interval(c)
    Pi = stack(P)
    bm = Interval(float(math.comb(n, m))) * (Interval(float(m)) / n) ** m * (Interval(float(n - m)) / n) ** (n - m)
    D = (bm * Interval(delta)).hi                                          # (20.7)-(20.9): |P - R| per axis
    ratio = (Interval(float(np.max(w.hi))) / Interval(float(np.min(w.lo)))) ** 2
    dR = (ratio * Interval(_iv_hodograph(R).mag().max(axis=0))).hi          # (20.21)-(20.22): r (w+/w-)^2 |dR|
    dP = _iv_hodograph(Pi).mag().max(axis=0)                                               # (20.19)-(20.20)
    hull = Interval.hull_of(R, axis=0).hull(Interval.hull_of(Pi, axis=0))
    out = {}
    for q, terms in terms_by_q.items():
        val = _poly_integral(Pi[:, 0], Pi[:, 1], terms)
        err = 0.0
        for coef, a, b, var in terms:
            gx = (_mono(hull, a - 1, b) * (coef * a)).mag() if a else 0.0
            gy = (_mono(hull, a, b - 1) * (coef * b)).mag() if b else 0.0
            v = 0 if var == "x" else 1
            e = Interval(D[v]) * (Interval(gx) * dR[0] + Interval(gy) * dR[1]) + \
                (Interval(gx) * D[0] + Interval(gy) * D[1]) * dP[v]
            err = float(_up(err + e.hi))
        out[q] = (val, err)
    return out


def _up(x):
    return np.nextafter(x, np.inf)


def _mono(box, a, b):
    """``x^a y^b`` over the box (interval)."""
    return box[0] ** a * box[1] ** b


# --- regions --------------------------------------------------------------------------------------
class RegionProperties:
    """Area, first and second moments of a plane region with proven error bounds.

    ``values[q]`` and ``bounds[q]`` for q in :data:`QUANTITIES` (moments about the origin); ``enclosures[q]``
    the intervals ``value +- bound``. :attr:`centroid` and :meth:`central_moments` are derived in interval
    arithmetic from the enclosures.
    """

    def __init__(self, enclosures, pieces):
        self.enclosures = enclosures
        self.values = {q: float(iv.mid()) for q, iv in enclosures.items()}
        self.bounds = {q: float(iv.rad()) for q, iv in enclosures.items()}
        self.pieces = pieces

    area = property(lambda self: self.values["area"])

    @property
    def centroid(self):
        """``(x, y)`` and the bound on each coordinate."""
        a = self.enclosures["area"]
        cx, cy = self.enclosures["sx"] / a, self.enclosures["sy"] / a
        return np.array([float(cx.mid()), float(cy.mid())]), np.array([float(cx.rad()), float(cy.rad())])

    def central_moments(self):
        """``(int (x-cx)^2, int (x-cx)(y-cy), int (y-cy)^2) dA`` and their bounds."""
        e = self.enclosures
        a = e["area"]
        xx = e["ixx"] - e["sx"] * e["sx"] / a
        xy = e["ixy"] - e["sx"] * e["sy"] / a
        yy = e["iyy"] - e["sy"] * e["sy"] / a
        return (np.array([float(v.mid()) for v in (xx, xy, yy)]), np.array([float(v.rad()) for v in (xx, xy, yy)]))


def check_loop(edges, name="edges"):
    """2-D Bézier/B-spline edges, each ending where the next starts (to 1e-9 of the size): the gaps."""
    if isinstance(edges, (BezierCurve, BSplineCurve)):
        edges = [edges]
    edges = list(edges)
    if not edges:
        raise GeometryError(f"{name}: a region needs at least one edge")
    for i, e in enumerate(edges):
        if not isinstance(e, (BezierCurve, BSplineCurve)):
            raise GeometryError(f"{name}: edge {i} is a {type(e).__name__}, not a BezierCurve or BSplineCurve")
        if e.dim != 2:
            raise GeometryError(f"{name}: edge {i} has dimension {e.dim}; regions are planar (2-D)")
    ends = [(e.evaluate(e.interval[0] if isinstance(e, BezierCurve) else e.domain[0]),
             e.evaluate(e.interval[1] if isinstance(e, BezierCurve) else e.domain[1])) for e in edges]
    size = max(float(np.abs(e.points).max()) for e in edges) + 1.0
    gaps = []
    for i in range(len(edges)):
        a, b = ends[i][1], ends[(i + 1) % len(edges)][0]
        g = float(np.linalg.norm(a - b))
        if g > 1e-9 * size:
            raise GeometryError(f"{name}: edge {i} ends at ({a[0]:.6g}, {a[1]:.6g}) but edge "
                                f"{(i + 1) % len(edges)} starts at ({b[0]:.6g}, {b[1]:.6g}); the loop is not closed")
        gaps.append((a, b))
    return edges, gaps


def contour_integrals(edges, quantities, tol, hybrid_degree=8, closed=True):
    """Enclosures of ``{q: sum over edges}`` of the contour integrals ``quantities[q]`` (a terms list)."""
    n = as_count(hybrid_degree, "hybrid_degree", minimum=2, maximum=40)
    if n % 2:
        raise GeometryError(f"hybrid_degree: must be even (the moving point sits at n/2, (20.7)), got {n}")
    size = max(float(np.abs(e.points).max()) for e in edges) + 1e-300
    tols = {q: tol * size ** (POWER.get(q, 2) - 2) for q in quantities}
    total = {q: Interval(0.0) for q in quantities}
    work = []
    for e in edges:
        pieces, rational = _iv_pieces(e)
        work += [(h, rational, 0) for h in pieces]
    share = 1.0 / max(len(work), 1)
    count = 0
    while work:
        h, rational, depth = work.pop()
        if not rational:
            x, y = h[:, 0], h[:, 1]
            for q, terms in quantities.items():
                total[q] = total[q] + _poly_integral(x, y, terms)
            count += 1
            continue
        res = _rational_piece(h, quantities, n)
        budget = share * 0.5 ** depth
        if all(err <= tols[q] * budget for q, (_, err) in res.items()):
            for q, (val, err) in res.items():
                total[q] = total[q] + val.widen(err)
            count += 1
            continue
        if depth >= MAX_DEPTH:
            raise ConvergenceError(f"tol: {MAX_DEPTH} halvings of a rational edge do not reach tol = {tol:g}")
        left, right = _iv_split(h)
        work += [(left, True, depth + 1), (right, True, depth + 1)]
    if closed:
        total = _close_gaps(total, quantities, edges)
    return total, count


def _close_gaps(total, quantities, edges):
    """Add the straight segments closing the gaps between consecutive edges (usually of length 0)."""
    _, gaps = check_loop(edges)
    for a, b in gaps:
        if np.array_equal(a, b):
            continue
        seg = Interval(np.array([a, b]))
        for q, terms in quantities.items():
            total[q] = total[q] + _poly_integral(seg[:, 0], seg[:, 1], terms)
    return total


def region_properties(edges, tol=1e-9, holes=(), hybrid_degree=8):
    """Area, centroid and second moments of the region bounded by ``edges`` (minus ``holes``), proven.

    ``edges`` is one closed loop of 2-D :class:`BezierCurve`/:class:`BSplineCurve` edges, in order (either
    orientation); each hole another loop. ``tol`` bounds the error of the area (absolute; the moments get
    ``tol * L^(k-2)``, L the size of the control points, k the moment's power of length), though exact
    (polynomial) edges give only rounding. Returns :class:`RegionProperties`.
    """
    tol = as_tolerance(tol, "tol")
    outer, _ = check_loop(edges)
    loops = [outer] + [check_loop(h, f"holes[{i}]")[0] for i, h in enumerate(holes)]
    acc, pieces = None, 0
    for k, loop in enumerate(loops):
        enc, count = contour_integrals(loop, QUANTITIES, tol / len(loops), hybrid_degree)
        pieces += count
        sign = -1.0 if enc["area"].mid() < 0 else 1.0   # clockwise loops integrate to minus the region
        if k:
            sign = -sign
        enc = {q: iv * sign for q, iv in enc.items()}
        acc = enc if acc is None else {q: acc[q] + enc[q] for q in acc}
    return RegionProperties(acc, pieces)


def area_under(curve, tol=1e-9, hybrid_degree=8, volume=False):
    """``int y dx`` along the curve (20.13), or the volume of revolution ``pi int y^2 dx`` (20.18).

    Returns ``(value, bound)`` with the exact value proven within ``bound``.
    """
    tol = as_tolerance(tol, "tol")
    edges, _ = _single(curve)
    q = "volume" if volume else "under"
    terms = [(math.pi, 0, 2, "x")] if volume else [(1.0, 0, 1, "x")]
    enc, _ = contour_integrals(edges, {q: terms}, tol, hybrid_degree, closed=False)
    iv = enc[q]
    if volume:  # pi is not a float: widen by its rounding (|pi - float(pi)| < 2^-51), times int y^2 dx
        iv = iv.widen(abs(float(iv.mid())) * 2.0 ** -50)
    return float(iv.mid()), float(iv.rad())


def _single(curve):
    if not isinstance(curve, (BezierCurve, BSplineCurve)):
        raise GeometryError(f"curve: expected a BezierCurve or BSplineCurve, got {type(curve).__name__}")
    if curve.dim != 2:
        raise GeometryError(f"curve: must be 2-D, got dimension {curve.dim}")
    return [curve], None


# --- the seed's comparison methods (§20.4) --------------------------------------------------------
def simpson_area(curve, m, volume=False):
    """Composite Simpson's rule for ``int y x' dt`` (or ``pi int y^2 x' dt``) with m (even) intervals.

    No error bound: §20.4 compares m and 2m intervals as a heuristic; see :func:`simpson_to`.
    """
    m = as_count(m, "m", minimum=2)
    m += m % 2
    a, b = (curve.interval if isinstance(curve, BezierCurve) else curve.domain)
    t = np.linspace(a, b, m + 1)
    d = curve.derivatives(t, 1)
    f = (np.pi * d[0][:, 1] ** 2 if volume else d[0][:, 1]) * d[1][:, 0]
    wts = np.ones(m + 1)
    wts[1:-1:2], wts[2:-1:2] = 4.0, 2.0
    return float((b - a) / (3 * m) * (wts @ f))


def simpson_to(curve, tol, volume=False, max_m=1 << 20):
    """Simpson with m doubled until two results differ by less than tol (the seed's heuristic): ``(value, m)``."""
    tol = as_tolerance(tol, "tol")
    m, prev = 2, simpson_area(curve, 2, volume)
    while m < max_m:
        m *= 2
        cur = simpson_area(curve, m, volume)
        if abs(cur - prev) < tol:
            return cur, m
        prev = cur
    raise ConvergenceError(f"tol: Simpson with {max_m} intervals does not settle to {tol:g}")


def trapezoid_area(curve, m):
    """Trapezoid rule on m equal parameter steps of a Bézier curve, with the seed's bound (§20.4).

    Each step's piece lies in the convex hull of its control points, so the region between the piece and
    its chord, hence the trapezoid's error, is at most the hull's area (for an x-monotone curve).
    Returns ``(value, bound)``.
    """
    if not isinstance(curve, BezierCurve) or curve.dim != 2:
        raise GeometryError("curve: the trapezoid bound is for 2-D Bézier curves")
    m = as_count(m, "m", minimum=1)
    ts = np.linspace(0.0, 1.0, m + 1)[1:-1]
    pieces = curve.split(ts) if ts.size else [curve]
    value, bound = 0.0, 0.0
    for pc in pieces:
        p0, p1 = pc.points[0], pc.points[-1]
        value += 0.5 * (p0[1] + p1[1]) * (p1[0] - p0[0])
        bound += _hull_area(pc.points)
    return value, bound


def trapezoid_to(curve, tol, max_m=1 << 20):
    """Trapezoid with m doubled until the hull bound is below tol: ``(value, bound, m)``."""
    tol = as_tolerance(tol, "tol")
    m = 1
    while m <= max_m:
        v, b = trapezoid_area(curve, m)
        if b <= tol:
            return v, b, m
        m *= 2
    raise ConvergenceError(f"tol: the trapezoid bound stays above {tol:g} with {max_m} steps")


def _hull_area(pts):
    """Area of the convex hull of 2-D points (monotone chain)."""
    p = sorted(map(tuple, np.asarray(pts, dtype=float)))
    if len(p) < 3:
        return 0.0

    def half(seq):
        out = []
        for q in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (q[1] - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (q[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(q)
        return out
    hull = half(p)[:-1] + half(p[::-1])[:-1]
    x, y = np.array(hull).T
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def compare_methods(curve, tol, volume=False, repeats=3):
    """The seed's Tables 20.1/20.2 for one curve: rows ``(method, value, bound or None, seconds)``."""
    rows = []
    for name, fn in (("hybrid degree 8", lambda: area_under(curve, tol, 8, volume)),
                     ("hybrid degree 6", lambda: area_under(curve, tol, 6, volume)),
                     ("simpson", lambda: (simpson_to(curve, tol, volume)[0], None)),
                     ("trapezoid", lambda: trapezoid_to(curve, tol)[:2] if not volume else (None, None))):
        best = math.inf
        for _ in range(repeats):
            t0 = time.perf_counter()
            val, bnd = fn()
            best = min(best, time.perf_counter() - t0)
        rows.append((name, val, bnd, best))
    return rows

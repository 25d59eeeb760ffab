"""Low-level API of :mod:`cagd_wb.core.offset`: the base curve's Bézier pieces and the small curve helpers
that the package's modules share (contract: arguments are already validated, nothing here re-validates).

- ``planar(base)``: the 2-D copy of a planar base and its z; ``domain_of``, ``bezier_pieces``.
- ``BasePiece``: one Bézier piece of the base with the Bernstein polynomials of its hodograph ``D``,
  curvature numerator ``C`` / ``K`` and ``S2 = D.D`` (the cusp polynomial of ch. 8 is built from them).
- ``check_hodograph``, ``roots01`` (Bernstein roots in [0, 1], ch. 9), ``poly_add``, ``poly_sub``,
  ``elevate_to``, ``trapezoid``, ``dedupe``.
- B-spline helpers: ``as_bspline``, ``as_2d``, ``lift_bspline``, ``is_closed``, ``spline_in_plane``,
  ``extract_homogeneous`` and ``evaluate_extracted`` (batched Bézier extraction, §6.3), ``subcurve``.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.knots import insert_homogeneous
from cagd_wb.core.roots import bernstein_roots
from cagd_wb.core.validate import as_real, as_tolerance
from cagd_wb.errors import DomainError, GeometryError

EPS = np.finfo(float).eps

# --- polynomials -----------------------------------------------------------------------------------

def trapezoid(y, x):
    """The trapezoid rule (np.trapz is deprecated in numpy 2, np.trapezoid missing in numpy 1.24)."""
    return float(np.sum((y[1:] + y[:-1]) * np.diff(x)) / 2)

def roots01(coeffs):
    """Real roots in [0, 1] of a scalar Bernstein polynomial by the Bernstein root finder (ch. 9, §9.2)."""
    c = np.asarray(coeffs, dtype=float)
    if c.size == 0 or np.abs(c).max() == 0.0:
        return np.array([])
    if np.all(c > 0) or np.all(c < 0):
        return np.array([])     # one sign: no root in [0, 1] (convex hull, (12.69)); most pieces of a long base
    return np.asarray(bernstein_roots(c, (0.0, 1.0)), dtype=float).ravel()


def halves(c):
    """De Casteljau halves (§2.4) of stacked Bernstein coefficients ``c`` (k, n+1, ...), split along axis 1:
    ``(left, right)``, the coefficients on [0, 1/2] and [1/2, 1]."""
    n = c.shape[1] - 1
    left, right = np.empty_like(c), np.empty_like(c)
    pts = c
    left[:, 0], right[:, n] = pts[:, 0], pts[:, n]
    for j in range(1, n + 1):
        pts = 0.5 * (pts[:, :-1] + pts[:, 1:])
        left[:, j], right[:, n - j] = pts[:, 0], pts[:, -1]
    return left, right


def de_casteljau_rows(c, u):
    """Values of the scalar Bernstein polynomials ``c[k]`` (k, n+1) at ``u[k]`` (de Casteljau, (2.4))."""
    pts = c
    uu = u[:, None]
    for _ in range(c.shape[1] - 1):
        pts = pts[:, :-1] + uu * (pts[:, 1:] - pts[:, :-1])
    return pts[:, 0]


def _value_slope(c, u):
    """Values and u-derivatives of the scalar Bernstein polynomials ``c[k]`` at ``u[k]`` (de Casteljau, (2.4);
    the derivative ``n (b_1 - b_0)`` from the next-to-last level, (2.7))."""
    n = c.shape[1] - 1
    pts = c
    uu = u[:, None]
    for _ in range(n - 1):
        pts = pts[:, :-1] + uu * (pts[:, 1:] - pts[:, :-1])
    if n == 0:
        return pts[:, 0], np.zeros(u.size)
    return pts[:, 0] + u * (pts[:, 1] - pts[:, 0]), n * (pts[:, 1] - pts[:, 0])


def _bracketed_newton(c, lo, hi, sign_lo, steps=100):
    """The root in ``(lo, hi)`` of each polynomial ``c[k]``, which has the sign ``sign_lo`` at lo and the other
    sign at hi: Newton's method kept inside the bracket (a step leaving it is a bisection step), the bracket
    shrunk at every step, until the step stops moving the iterate (a few ulps) or the bracket is an ulp."""
    x = 0.5 * (lo + hi)
    live = np.ones(x.size, dtype=bool)
    with np.errstate(all="ignore"):
        for _ in range(steps):
            k = np.flatnonzero(live)
            if not k.size:
                break
            f, df = _value_slope(c[k], x[k])
            s = np.sign(f)
            lo[k] = np.where(s == sign_lo[k], x[k], lo[k])
            hi[k] = np.where((s != sign_lo[k]) & (s != 0), x[k], hi[k])
            newton = x[k] - f / df
            inside = np.isfinite(newton) & (newton > lo[k]) & (newton < hi[k])
            nx = np.where(inside, newton, 0.5 * (lo[k] + hi[k]))
            tiny = 2 * EPS * np.maximum(np.abs(x[k]), 1e-300)
            stop = (s == 0) | (np.abs(nx - x[k]) <= tiny) | (hi[k] - lo[k] <= tiny)
            x[k] = np.where(s == 0, x[k], nx)
            live[k[stop]] = False
    return x


def _sign_variations(c):
    """Sign changes along each row of ``c``, zeros skipped (Descartes' rule of signs, §9.2)."""
    s = np.sign(c)
    idx = np.where(s != 0, np.arange(c.shape[1])[None, :], 0)
    np.maximum.accumulate(idx, axis=1, out=idx)
    f = np.take_along_axis(s, idx, axis=1)
    return np.sum(f[:, 1:] * f[:, :-1] < 0, axis=1)


#: Halvings before an interval that still may hold several roots is taken as one (multiple) root.
ROOT_LEVELS = 52


def stacked_roots01(C):
    """Real roots in [0, 1] of many scalar Bernstein polynomials at once, the rows of ``C`` (S, n+1) (ch. 9,
    §9.2, vectorized): ``(row, u)`` arrays, sorted by row, then u.

    Halving isolates the roots: an interval whose coefficients keep one sign holds none (convex hull,
    (12.69)); one sign change with nonzero end coefficients means exactly one (Descartes' rule of signs in
    the Bernstein basis), found by Newton's method kept inside the bracket, on the row's own coefficients
    (de Casteljau, (2.4)), to a few ulps. An interval still undecided after :data:`ROOT_LEVELS` halvings (a
    multiple root or a cluster of roots) gives its midpoint once. Exact zeros at 0, 1 or a halving point are roots.
    """
    C = np.asarray(C, dtype=float)
    S, m = C.shape
    scale = np.abs(C).max(axis=1)
    ok = scale > 0
    # A power-of-two scale a row (exact): the signs and roots do not change.
    Cn = np.ldexp(C, -np.frexp(np.where(ok, scale, 1.0))[1][:, None])
    found_r, found_u = [], []
    for col, u in ((0, 0.0), (m - 1, 1.0)):
        z = np.flatnonzero(ok & (Cn[:, col] == 0))
        found_r.append(z), found_u.append(np.full(z.size, u))
    row = np.flatnonzero(ok)
    a, w, c = np.zeros(row.size), np.ones(row.size), Cn[row]
    iso = []
    for level in range(ROOT_LEVELS + 1):
        if not row.size:
            break
        var = _sign_variations(c)
        simple = (var == 1) & (c[:, 0] != 0) & (c[:, -1] != 0)
        iso.append((row[simple], a[simple], a[simple] + w[simple], np.sign(c[simple, 0])))
        more = (var >= 1) & ~simple
        row, a, w, c = row[more], a[more], w[more], c[more]
        if level == ROOT_LEVELS:
            found_r.append(row), found_u.append(a + 0.5 * w)
            break
        left, right = halves(c)
        mid = left[:, -1] == 0
        found_r.append(row[mid]), found_u.append(a[mid] + 0.5 * w[mid])
        row, a, w, c = (np.concatenate([row, row]), np.concatenate([a, a + 0.5 * w]), np.concatenate([w, w]) * 0.5,
                        np.concatenate([left, right]))
    if iso:
        r = np.concatenate([x[0] for x in iso])
        lo, hi = np.concatenate([x[1] for x in iso]), np.concatenate([x[2] for x in iso])
        sa = np.concatenate([x[3] for x in iso])
        found_r.append(r), found_u.append(_bracketed_newton(Cn[r], lo, hi, sa))
    r, u = np.concatenate(found_r).astype(int), np.concatenate(found_u)
    order = np.lexsort((u, r))
    return r[order], u[order]


def elevate_to(c, n):
    c = np.asarray(c, dtype=float)
    m = c.shape[0] - 1
    return c if m == n else bn.elevate(c, n - m)


def poly_sub(a, b):
    n = max(a.shape[0], b.shape[0]) - 1
    return elevate_to(a, n) - elevate_to(b, n)


def poly_add(a, b):
    n = max(a.shape[0], b.shape[0]) - 1
    return elevate_to(a, n) + elevate_to(b, n)


mul = bn.multiply


# --- the base curve ---------------------------------------------------------------------------------
def planar(base):
    """``(2-D copy of base, z)``: z is None for a 2-D base; a 3-D base must lie in a plane z = const."""
    if type(base).__name__ == "OffsetCurve":    # by name: this low-level module does not import the class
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


def domain_of(curve):
    return curve.interval if isinstance(curve, BezierCurve) else curve.domain


def bezier_pieces(curve):
    """The Bézier pieces of a curve: itself, or the spans of a B-spline by batched extraction (§6.3, the
    points of :meth:`BSplineCurve.to_bezier` to rounding, without its knot insertions one by one)."""
    if isinstance(curve, BezierCurve):
        return [curve]
    H, lo, hi = extract_homogeneous(curve)
    if curve.weights is None:
        return [BezierCurve(h[:, :-1], None, (a, b)) for h, a, b in zip(H, lo.tolist(), hi.tolist())]
    return [BezierCurve(h[:, :-1] / h[:, -1:], h[:, -1], (a, b)) for h, a, b in zip(H, lo.tolist(), hi.tolist())]


class BasePiece:
    """One Bézier piece of the base on ``[a, b]`` and its Bernstein polynomials in the local parameter u.

    ``D`` (2 rows of coefficients) is the hodograph, or its numerator ``H'w - Hw'`` for a rational piece,
    ``C`` the numerator of ``x'y'' - y'x''`` (``det(H, H', H'')`` when rational) and ``K`` is ``C`` (``C w^3``),
    so that the signed curvature is ``K / |D|^3`` exactly.
    """

    def __init__(self, bez, polys=None):
        self.bez = bez
        self.a, self.b = bez.interval
        self.rational = bez.is_rational
        h = bez.homogeneous()
        self.h = h
        n = bez.degree
        if polys is not None:       # ``(D, C, S2)`` computed for many pieces at once (:func:`base_pieces`)
            self.D, self.C, self.S2 = polys
            self.K = self.C
            return
        if not self.rational:
            p = bez.points
            d1 = bn.hodograph(p)
            d2 = bn.hodograph(p, 2) if n >= 2 else np.zeros((1, 2))
            self.D = [d1[:, 0], d1[:, 1]]
            self.C = poly_sub(mul(d1[:, 0], d2[:, 1]), mul(d1[:, 1], d2[:, 0]))
            self.K = self.C
        else:
            hx, hy, w = h[:, 0], h[:, 1], h[:, 2]
            h1 = bn.hodograph(h)
            h2 = bn.hodograph(h, 2) if n >= 2 else np.zeros((1, 3))
            self.D = [poly_sub(mul(h1[:, 0], w), mul(hx, h1[:, 2])), poly_sub(mul(h1[:, 1], w), mul(hy, h1[:, 2]))]
            m = lambda a, b, c: mul(mul(a, b), c)  # noqa: E731
            self.C = poly_add(poly_sub(poly_add(m(hx, h1[:, 1], h2[:, 2]), m(hy, h1[:, 2], h2[:, 0])),
                               poly_add(m(hx, h1[:, 2], h2[:, 1]), m(hy, h1[:, 0], h2[:, 2]))),
                          poly_sub(m(w, h1[:, 0], h2[:, 1]), m(w, h1[:, 1], h2[:, 0])))
            self.K = mul(self.C, mul(mul(w, w), w))
        self.S2 = poly_add(mul(self.D[0], self.D[0]), mul(self.D[1], self.D[1]))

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
        return poly_sub(mul(a, a), mul(mul(b, b), b))


def base_pieces(curve):
    """The :class:`BasePiece` list of a 2-D base curve. Polynomial pieces of one degree get their hodograph,
    curvature numerator and ``D.D`` in one pass over the stacked coefficients (the same products, elementwise,
    as one piece at a time)."""
    bez = bezier_pieces(curve)
    if len(bez) < 2 or any(b.is_rational for b in bez) or len({b.degree for b in bez}) != 1 or bez[0].degree < 2:
        return [BasePiece(b) for b in bez]
    P = np.stack([b.points for b in bez], axis=1)            # (n+1, S, 2): the coefficient axis first
    n = P.shape[0] - 1
    d1 = n * np.diff(P, axis=0)
    d2 = (n - 1) * np.diff(d1, axis=0)
    C = mul(d1[..., 0], d2[..., 1]) - mul(d1[..., 1], d2[..., 0])
    S2 = mul(d1[..., 0], d1[..., 0]) + mul(d1[..., 1], d1[..., 1])
    return [BasePiece(b, ([d1[:, k, 0], d1[:, k, 1]], C[:, k], S2[:, k])) for k, b in enumerate(bez)]


def _by_length(pieces, key):
    """Indices of ``pieces`` grouped by the length of ``key(piece)`` (stackable Bernstein coefficients)."""
    groups = {}
    for i, p in enumerate(pieces):
        groups.setdefault(len(key(p)), []).append(i)
    return [np.array(g) for g in groups.values()]


def check_hodographs(pieces):
    """:func:`check_hodograph` for every piece, the roots of all pieces' hodographs found at once
    (:func:`stacked_roots01`); a failing piece is named by :func:`check_hodograph` itself."""
    for idx in _by_length(pieces, lambda p: p.D[0]):
        dx = np.stack([pieces[i].D[0] for i in idx])
        dy = np.stack([pieces[i].D[1] for i in idx])
        mx, my = np.abs(dx).max(axis=1), np.abs(dy).max(axis=1)
        scale = np.maximum(mx, my)
        if np.any(scale == 0.0):
            check_hodograph(pieces[idx[int(np.argmax(scale == 0.0))]])
        use_x = ~(mx <= 1e-14 * scale)
        first = np.where(use_x[:, None], dx, dy)
        second = np.where(use_x[:, None], dy, dx)
        r, u = stacked_roots01(first)
        bad = np.abs(de_casteljau_rows(second[r], u)) <= 1e-9 * scale[r]
        for k in np.unique(r[bad]):
            check_hodograph(pieces[idx[k]])


def check_hodograph(piece):
    """Raise when the hodograph vanishes in the piece (common root of both coordinates of D)."""
    dx, dy = piece.D
    scale = max(np.abs(dx).max(), np.abs(dy).max())
    where = f"on [{piece.a:g}, {piece.b:g}]"
    if scale == 0.0:
        raise GeometryError(f"the hodograph is identically zero {where}: the base curve is a point")
    for first, second in ((dx, dy), (dy, dx)):
        if np.abs(first).max() <= 1e-14 * scale:
            continue
        for r in roots01(first):
            if abs(bn.de_casteljau(second, r)) <= 1e-9 * scale:
                raise GeometryError(f"the hodograph has zero length at t = {piece.to_global(r):.12g}: the offset "
                                    f"normal is undefined there; split the base curve at that parameter")
        break

def check_tol(tol):
    return as_tolerance(tol, "tol")


def spline_in_plane(spline, z, name):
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
    return as_2d(spline)


def dedupe(ts, domain):
    a, b = domain
    out = []
    for t in sorted(float(x) for x in ts):
        if out and abs(t - out[-1]) <= 1e-11 * max(1.0, b - a):
            continue
        out.append(t)
    return np.array(out)


def as_bspline(curve):
    if isinstance(curve, BSplineCurve):
        return curve
    return BSplineCurve.from_bezier(curve)


def as_2d(curve):
    if curve.points.shape[1] == 2:
        return curve
    return BSplineCurve(curve.degree, curve.knots, curve.points[:, :2], curve.weights)


def lift_bspline(curve, z):
    if z is None:
        return curve
    pts = np.hstack([curve.points, np.full((curve.points.shape[0], 1), z)])
    return BSplineCurve(curve.degree, curve.knots, pts, curve.weights)


def is_closed(curve):
    a, b = curve.domain
    p, k = curve.degree, np.asarray(curve.knots)
    if np.all(k[:p + 1] == a) and np.all(k[-p - 1:] == b):
        # Clamped: the ends are the end poles (evaluating a 2000-pole spline built its Bézier pieces first).
        pa, pb = curve.points[0], curve.points[-1]
    else:
        pa, pb = curve.evaluate(a), curve.evaluate(b)
    return bool(np.linalg.norm(pa - pb) <= 1e-9 * max(1.0, np.abs(curve.points).max()))


def evaluate_extracted(extracted, t):
    """Points at parameters t (inside the domain) of a curve given by :func:`extract_homogeneous`:
    de Casteljau (2.4) on the span of each t, then the projection."""
    H, lo, hi = extracted
    i = np.clip(np.searchsorted(lo, t, side="right") - 1, 0, lo.size - 1)
    u = ((t - lo[i]) / (hi[i] - lo[i]))[:, None, None]
    pts = H[i]
    for _ in range(pts.shape[1] - 1):
        pts = pts[:, :-1] + u * (pts[:, 1:] - pts[:, :-1])
    return pts[:, 0, :-1] / pts[:, 0, -1:]


def extract_homogeneous(curve):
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


def subcurve(curve, s, e):
    """The part of a B-spline between parameters s < e, as a clamped B-spline on [s, e] (knot insertion)."""
    if not isinstance(curve, BSplineCurve):
        raise GeometryError(f"curve: expected a BSplineCurve, got {type(curve).__name__}")
    s, e = as_real(s, "s", error=DomainError), as_real(e, "e", error=DomainError)
    if not curve.domain[0] <= s < e <= curve.domain[1]:
        raise DomainError(f"s, e: need {curve.domain[0]:g} <= s < e <= {curve.domain[1]:g}, got [{s:g}, {e:g}]")
    p = curve.degree
    k, pts, w = _local_window(curve, s, e)
    a, b = k[p], k[-p - 1]
    new = [u for u in (s, e) if a < u < b for _ in range(max(0, p - int(np.sum(k == u))))]
    if new:
        # Boehm insertions one by one, s before e, on the window's homogeneous points (BSplineCurve.refine's
        # steps without building a validated curve at each stage).
        h = np.hstack([pts * (1.0 if w is None else w[:, None]), np.ones((pts.shape[0], 1)) if w is None
                       else w[:, None]])
        for u in new:
            k, h = insert_homogeneous(k, p, h, float(u), 1)
        pts, w = (h[:, :-1], None) if w is None else (h[:, :-1] / h[:, -1:], h[:, -1])
    # Pole j is the blossom at k[j+1..j+p]; the one at (s, ..., s) starts the piece.
    first = int(np.searchsorted(k, s, side="right")) - 1 - p
    inner = k[(k > s) & (k < e)]
    knots = np.concatenate([[s] * (p + 1), inner, [e] * (p + 1)])
    count = knots.size - p - 1
    return BSplineCurve(p, knots, pts[first:first + count], None if w is None else w[first:first + count])


def _local_window(curve, s, e):
    """The part of a clamped B-spline on the spans from the last one starting before s to the first one
    ending after e (the same poles and knots there: knot insertion at s and e only changes poles of those
    spans), so that :func:`subcurve` of a long spline inserts into a few poles instead of all of them."""
    p, k, n = curve.degree, np.asarray(curve.knots, dtype=float), curve.points.shape[0]
    lo = max(p, int(np.searchsorted(k, s, side="left")) - 1)
    hi = min(n - 1, int(np.searchsorted(k, e, side="right")) - 1)
    w = None if curve.weights is None else np.asarray(curve.weights, dtype=float)[lo - p:hi + 1]
    return k[lo - p:hi + p + 2], np.asarray(curve.points, dtype=float)[lo - p:hi + 1], w

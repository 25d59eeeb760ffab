"""Curves with rational offsets (seed ch. 8, last paragraphs): Pythagorean-hodograph quintics and parabolas.

A Pythagorean-hodograph (PH) curve (Farouki) has ``x'^2 + y'^2 = sigma(t)^2`` for a polynomial sigma, so the
unit normal of (8.2) is rational and every offset is a rational Bézier curve. The planar PH quintic comes
from a complex quadratic ``w(t) = u(t) + i v(t)`` (Bernstein coefficients ``w0, w1, w2``) through
``P'(t) = w(t)^2``: ``x' = u^2 - v^2``, ``y' = 2uv``, ``sigma = u^2 + v^2`` (degree 4). The offset at distance d,

    O(t) = (sigma P + d (y', -x')) / sigma,

is a rational Bézier curve of degree 9 (numerator 5 + 4, denominator sigma elevated).

A parabola is not PH in its own parameter but becomes one after a rational reparametrization: with
``|P'(t)|^2 = |B|^2 ((t - t*)^2 + beta^2)`` the substitution ``t = t* + beta (s^2 - 1) / (2 s)`` (s > 0) gives
``|P'| = |B| beta (s^2 + 1) / (2 s)``, and the offset is a rational curve in s of degree 6 (the seed quotes
degree 8 for the offset of a parabola; the construction here gives degree 6, and ``.elevate(2)`` of it is a
degree-8 form).
"""
import cmath

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.validate import as_params, as_points, as_real
from cagd_wb.errors import DomainError, GeometryError


def _point2(x, name):
    """A finite point of the plane (extra coordinates are refused, not dropped)."""
    p = as_points(np.atleast_2d(x) if np.ndim(x) == 1 else x, name)
    if p.shape != (1, 2):
        raise GeometryError(f"{name}: expected a point (x, y), got shape {np.shape(x)}")
    return p[0]


def _complex3(w, name="w"):
    """Three finite complex numbers."""
    if w is None or isinstance(w, (str, bytes)):
        raise GeometryError(f"{name}: expected three complex numbers, got {w!r}")
    try:
        a = np.asarray(w)
    except ValueError:
        raise GeometryError(f"{name}: ragged input, expected three complex numbers") from None
    if a.dtype.kind not in "biufc":
        raise GeometryError(f"{name}: expected three complex numbers, got {a.dtype} data")
    a = a.astype(complex).ravel()
    if a.size != 3 or not np.all(np.isfinite(a)):
        raise GeometryError(f"{name}: a PH quintic needs three finite complex preimage coefficients, got {w}")
    return a


class PHQuintic:
    """A planar PH quintic from its complex preimage ``w = (w0, w1, w2)`` and start point ``p0``.

    ``curve`` is the polynomial BezierCurve of degree 5 with ``P' = w^2`` on [0, 1].
    """

    def __init__(self, p0, w):
        w = _complex3(w)
        p0 = _point2(p0, "p0")
        self.w = w
        self.u, self.v = w.real.copy(), w.imag.copy()
        dx = bn.multiply(self.u, self.u) - bn.multiply(self.v, self.v)
        dy = 2.0 * bn.multiply(self.u, self.v)
        hod = np.stack([dx, dy], axis=1)  # degree 4
        self.curve = BezierCurve(p0 + bn.integral(hod))  # (2.19): P_i = P_0 + sum_{j<i} h_j / 5
        self.sigma = bn.multiply(self.u, self.u) + bn.multiply(self.v, self.v)
        if np.all(np.abs(self.sigma) == 0):
            raise GeometryError("the preimage is zero: the PH quintic is a point")

    def arc_length(self, t=1.0):
        """Exact arc length from 0 to t: the integral of the polynomial sigma (2.19), t in [0, 1]."""
        t = as_real(t, "t", 0.0, 1.0, error=DomainError)
        return float(bn.de_casteljau(bn.integral(self.sigma), t))

    def bending_energy(self):
        """``∫ kappa^2 ds = ∫ (x'y'' - y'x'')^2 / sigma^5 dt`` by 64-point Gauss-Legendre quadrature."""
        x, wts = np.polynomial.legendre.leggauss(64)
        t = 0.5 * (x + 1.0)
        d = self.curve.derivatives(t, 2)
        cross = d[1][:, 0] * d[2][:, 1] - d[1][:, 1] * d[2][:, 0]
        sig = bn.de_casteljau(self.sigma, t)
        return float(0.5 * np.sum(wts * cross ** 2 / sig ** 5))

    def offset(self, distance):
        """The exact offset at signed distance d (right of travel, (8.2)): rational of degree 9.

        Homogeneous form ``(sigma P + d (y', -x'), sigma)``. sigma > 0 on [0, 1] but its Bernstein
        coefficients may not all be positive; the curve is then split (de Casteljau, §2.3) until they
        are, and the result is a rational BSplineCurve of degree 9 with C0 knots; otherwise a BezierCurve.
        """
        from cagd_wb.core.bspline import BSplineCurve
        d = as_real(distance, "distance")
        p = self.curve.points
        hod = bn.hodograph(p)  # degree 4, equals w^2
        num = bn.multiply(self.sigma, p) + d * bn.elevate(np.stack([hod[:, 1], -hod[:, 0]], axis=1), 5)
        hom = np.hstack([num, bn.elevate(self.sigma, 5)[:, None]])
        for level in range(12):
            count = 2 ** level
            pieces = bn.subdivide_many(hom, np.arange(1, count) / count) if count > 1 else [hom]
            if all(np.all(pc[:, 2] > 0) for pc in pieces):
                break
        else:
            raise GeometryError("the PH speed polynomial vanishes on [0, 1]: the quintic has a cusp")
        if count == 1:
            return BezierCurve(hom[:, :2] / hom[:, 2:], hom[:, 2])
        h = np.vstack([pieces[0]] + [pc[1:] for pc in pieces[1:]])
        knots = np.concatenate([[0.0] * 10] + [[k / count] * 9 for k in range(1, count)] + [[1.0] * 10])
        return BSplineCurve(9, knots, h[:, :2] / h[:, 2:], h[:, 2])


def ph_quintic_hermite(p0, p1, d0, d1):
    """Farouki-Neff C1 Hermite interpolation by a PH quintic: ends p0, p1, end derivatives d0, d1.

    With ``w0 = sqrt(d0)``, ``w2 = ±sqrt(d1)`` (complex), the condition ``∫ w^2 = p1 - p0`` is the quadratic
    ``2 w1^2 + 3 (w0 + w2) w1 + 3 (w0^2 + w2^2) + w0 w2 - 15 (p1 - p0) = 0``; of the four solutions the
    one of least bending energy ``∫ kappa^2 ds`` is returned (the "good" interpolant, without loops).
    """
    z0, z1 = complex(*_point2(p0, "p0")), complex(*_point2(p1, "p1"))
    e0, e1 = complex(*_point2(d0, "d0")), complex(*_point2(d1, "d1"))
    if e0 == 0 or e1 == 0:
        raise GeometryError(f"{'d0' if e0 == 0 else 'd1'}: PH Hermite interpolation needs nonzero end derivatives")
    best = None
    w0 = cmath.sqrt(e0)
    for w2 in (cmath.sqrt(e1), -cmath.sqrt(e1)):
        disc = cmath.sqrt(9 * (w0 + w2) ** 2 - 8 * (3 * (w0 ** 2 + w2 ** 2) + w0 * w2 - 15 * (z1 - z0)))
        for sgn in (1, -1):
            w1 = (-3 * (w0 + w2) + sgn * disc) / 4
            ph = PHQuintic((z0.real, z0.imag), [w0, w1, w2])
            energy = ph.bending_energy()
            if best is None or energy < best[0]:
                best = (energy, ph)
    return best[1]


def parabola_offset(curve, distance):
    """Exact rational offset of a parabola (a polynomial quadratic Bézier): ``(offset, s0, s1)``.

    ``offset`` is a rational BezierCurve of degree 6 on the interval ``[s0, s1]`` of the parameter s with
    ``t(s) = t* + beta (s^2 - 1)/(2 s)``; :func:`parabola_parameter` maps t to s.
    """
    t_star, beta, a, b = _parabola_data(curve)
    d = as_real(distance, "distance")
    s0, s1 = parabola_parameter(curve, 0.0), parabola_parameter(curve, 1.0)
    h = s1 - s0
    P = np.polynomial.polynomial
    s = np.array([s0, h])  # s = s0 + h sigma, in the local parameter sigma of [s0, s1]
    num_t = P.polyadd(P.polyadd(beta * P.polymul(s, s), 2 * t_star * s), [-beta])  # N(s)
    den_t = 2 * s                                                                  # M(s)
    quad = P.polyadd(P.polymul(s, s), [1.0])                                       # s^2 + 1
    pts = curve.points
    one_m = P.polysub(den_t, num_t)
    pnum = [P.polyadd(P.polyadd(pts[0, k] * P.polymul(one_m, one_m), 2 * pts[1, k] * P.polymul(num_t, one_m)),
                      pts[2, k] * P.polymul(num_t, num_t)) for k in range(2)]
    nb = np.linalg.norm(b)
    ja, jb = np.array([a[1], -a[0]]), np.array([b[1], -b[0]])
    nrm = [P.polyadd(ja[k] * den_t, jb[k] * num_t) for k in range(2)]
    hx = [P.polyadd(nb * beta * P.polymul(pnum[k], quad), d * P.polymul(nrm[k], P.polymul(den_t, den_t)))
          for k in range(2)]
    hw = nb * beta * P.polymul(P.polymul(den_t, den_t), quad)

    def bern(c):
        c = np.concatenate([np.asarray(c, float), np.zeros(7 - len(c))])[:7]
        return bn.power_to_bernstein(c)

    hom = np.stack([bern(hx[0]), bern(hx[1]), bern(hw)], axis=1)
    if np.any(hom[:, 2] <= 0):
        raise GeometryError("internal: non-positive weight in the parabola offset")
    return BezierCurve(hom[:, :2] / hom[:, 2:], hom[:, 2], interval=(s0, s1)), s0, s1


def parabola_parameter(curve, t):
    """The parameter s > 0 of :func:`parabola_offset` for the parabola's parameter t."""
    t_star, beta, _, _ = _parabola_data(curve)
    t, scalar = as_params(t, "t")
    t = t[0] if scalar else t
    x = (t - t_star) / beta
    return x + np.sqrt(x * x + 1.0)


def parabola_t(curve, s):
    """The parabola's parameter t for s: ``t = t* + beta (s^2 - 1)/(2 s)``."""
    t_star, beta, _, _ = _parabola_data(curve)
    s, scalar = as_params(s, "s")
    if np.any(s <= 0):
        raise DomainError(f"s: the parabola parameter s must be > 0, got {s[s <= 0].ravel()[0]:g}")
    s = s[0] if scalar else s
    return t_star + beta * (s * s - 1.0) / (2.0 * s)


def _parabola_data(curve):
    if not isinstance(curve, BezierCurve) or curve.degree != 2 or curve.is_rational:
        raise GeometryError("curve: parabola_offset needs a polynomial quadratic BezierCurve")
    pts = curve.points[:, :2]
    t0, t1 = curve.interval
    if (t0, t1) != (0.0, 1.0):
        raise GeometryError("curve: parabola_offset expects a quadratic on the interval [0, 1]")
    a = 2 * (pts[1] - pts[0])
    b = 2 * (pts[2] - 2 * pts[1] + pts[0])
    bb = float(np.dot(b, b))
    cross = float(a[0] * b[1] - a[1] * b[0])
    scale = max(1.0, float(np.abs(pts).max())) ** 2
    if bb <= 1e-24 * scale or abs(cross) <= 1e-14 * scale:
        raise GeometryError("curve: the quadratic is a straight line (collinear control points), not a parabola")
    return -float(np.dot(a, b)) / bb, abs(cross) / bb, a, b

"""Ground truth for intersection tests in exact rational arithmetic (Python ``fractions``).

A hit of two polynomial Bézier curves with dyadic (hence exactly representable) control points is certified by
the Krawczyk operator (interval Newton) evaluated with :class:`~fractions.Fraction` endpoints, so that no
rounding enters anywhere: starting from our double answer, Newton's method in exact arithmetic gives a centre z
(rounded to a 2^-110 grid to keep the fractions small), and with the box ``X = z + [-r, r]^2``,
``K(X) = z - Y F(z) + (I - Y J(X)) (X - z)`` inside the interior of X proves that X holds exactly one root of
``F(s, t) = P(s) - Q(t)`` (Krawczyk 1969, Moore). Y is any matrix (here a rounded inverse of J(z)), and J(X)
encloses the Jacobian over X by interval de Casteljau.
"""
from fractions import Fraction

GRID = Fraction(1, 2 ** 110)
RADIUS = Fraction(1, 2 ** 90)


def _round(x):
    return Fraction(round(x / GRID)) * GRID


def casteljau(b, t):
    """Exact value of the Bernstein polynomial with Fraction coefficients ``b`` at the Fraction ``t``."""
    b = list(b)
    for _ in range(len(b) - 1):
        b = [bi + t * (bj - bi) for bi, bj in zip(b, b[1:])]
    return b[0]


def hodograph(b):
    n = len(b) - 1
    return [n * (bj - bi) for bi, bj in zip(b, b[1:])] or [Fraction(0)]


def _imul(a, b):
    ps = [a[0] * b[0], a[0] * b[1], a[1] * b[0], a[1] * b[1]]
    return (min(ps), max(ps))


def _iadd(a, b):
    return (a[0] + b[0], a[1] + b[1])


def _isub(a, b):
    return (a[0] - b[1], a[1] - b[0])


def icasteljau(b, t):
    """An interval holding the polynomial's values for every t in the interval ``t`` (interval de Casteljau)."""
    b = [(c, c) for c in b]
    for _ in range(len(b) - 1):
        b = [_iadd(bi, _imul(t, _isub(bj, bi))) for bi, bj in zip(b, b[1:])]
    return b[0]


class Pair:
    """Two planar polynomial Bézier curves with exact (Fraction) control points."""

    def __init__(self, P, Q):
        self.px = [Fraction(float(p[0])) for p in P]
        self.py = [Fraction(float(p[1])) for p in P]
        self.qx = [Fraction(float(q[0])) for q in Q]
        self.qy = [Fraction(float(q[1])) for q in Q]
        self.dpx, self.dpy = hodograph(self.px), hodograph(self.py)
        self.dqx, self.dqy = hodograph(self.qx), hodograph(self.qy)

    def F(self, s, t):
        return (casteljau(self.px, s) - casteljau(self.qx, t), casteljau(self.py, s) - casteljau(self.qy, t))

    def J(self, s, t):
        return ((casteljau(self.dpx, s), -casteljau(self.dqx, t)), (casteljau(self.dpy, s), -casteljau(self.dqy, t)))

    def newton(self, s, t, steps=3):
        s, t = Fraction(s), Fraction(t)
        for _ in range(steps):
            f0, f1 = self.F(s, t)
            (a, b), (c, d) = self.J(s, t)
            det = a * d - b * c
            if det == 0:
                return None
            s, t = _round(s - (d * f0 - b * f1) / det), _round(t - (a * f1 - c * f0) / det)
        return s, t

    def certify(self, s, t):
        """``(s*, t*)`` Fractions within RADIUS of the unique exact root near the double answer ``(s, t)``,
        or None when the Krawczyk test fails (no root there, or not a simple one)."""
        z = self.newton(s, t)
        if z is None:
            return None
        zs, zt = z
        r = RADIUS
        Xs, Xt = (zs - r, zs + r), (zt - r, zt + r)
        (a, b), (c, d) = self.J(zs, zt)
        det = float(a * d - b * c)
        if det == 0.0:
            return None
        # Y: the inverse of J(z) rounded to double (any Y is valid; a good one makes K(X) small).
        Y = ((Fraction(float(d) / det), Fraction(-float(b) / det)),
             (Fraction(-float(c) / det), Fraction(float(a) / det)))
        JX = ((icasteljau(self.dpx, Xs), _isub((0, 0), icasteljau(self.dqx, Xt))),
              (icasteljau(self.dpy, Xs), _isub((0, 0), icasteljau(self.dqy, Xt))))
        f = self.F(zs, zt)
        dev = ((-r, r), (-r, r))
        K = []
        for i, zi in enumerate((zs, zt)):
            centre = zi - (Y[i][0] * f[0] + Y[i][1] * f[1])
            acc = (centre, centre)
            for j in range(2):
                m = (Fraction(int(i == j)), Fraction(int(i == j)))
                for k in range(2):
                    yk = Y[i][k]
                    m = _isub(m, _imul((yk, yk), JX[k][j]))
                acc = _iadd(acc, _imul(m, dev[j]))
            K.append(acc)
        if Xs[0] < K[0][0] and K[0][1] < Xs[1] and Xt[0] < K[1][0] and K[1][1] < Xt[1]:
            return zs, zt
        return None


def ulps(x, exact):
    """Distance of the double x from the exact Fraction, in units in the last place of the exact value (the
    certified root is known to RADIUS, far below one ULP of any parameter above 2^-60)."""
    import math
    e = float(exact)
    unit = math.ulp(e) if e != 0.0 else math.ulp(0.0)
    return float(abs(Fraction(x) - exact) / Fraction(unit))

"""Vectorized interval arithmetic with outward rounding (ch. 12, (12.3)), the fast unchecked kind the offset
certificate needs: no validation, every operation rounds its ends outward by one ulp.

Low-level API of :mod:`cagd_wb.core.offset`: ``RoundedInterval`` (arrays ``lo``, ``hi``), ``round_down``,
``round_up``. This is the one module of the package that defines them: after the interval package lands they
become ``cagd_wb.core.interval.arith.FastInterval`` (same API) with one import line changed here.
"""
import numpy as np

EPS = np.finfo(float).eps


def round_down(x):
    """The next double below x (an outward rounding step)."""
    return np.nextafter(x, -np.inf)


def round_up(x):
    """The next double above x."""
    return np.nextafter(x, np.inf)


class RoundedInterval:
    """Intervals ``[lo, hi]`` over arrays; every operation rounds outward by one ulp (rigorous enclosure)."""
    __slots__ = ("lo", "hi")

    def __init__(self, lo, hi=None):
        self.lo = np.asarray(lo, dtype=float)
        self.hi = self.lo if hi is None else np.asarray(hi, dtype=float)

    def __getitem__(self, item):
        return RoundedInterval(self.lo[item], self.hi[item])

    def __add__(self, o):
        o = o if isinstance(o, RoundedInterval) else RoundedInterval(o)
        return RoundedInterval(round_down(self.lo + o.lo), round_up(self.hi + o.hi))

    __radd__ = __add__

    def __sub__(self, o):
        o = o if isinstance(o, RoundedInterval) else RoundedInterval(o)
        return RoundedInterval(round_down(self.lo - o.hi), round_up(self.hi - o.lo))

    def __rsub__(self, o):
        return RoundedInterval(o) - self

    def __neg__(self):
        return RoundedInterval(-self.hi, -self.lo)

    def __mul__(self, o):
        o = o if isinstance(o, RoundedInterval) else RoundedInterval(o)
        p = (self.lo * o.lo, self.lo * o.hi, self.hi * o.lo, self.hi * o.hi)
        return RoundedInterval(round_down(np.minimum(np.minimum(p[0], p[1]), np.minimum(p[2], p[3]))),
                               round_up(np.maximum(np.maximum(p[0], p[1]), np.maximum(p[2], p[3]))))

    __rmul__ = __mul__

    def sqr(self):
        a, b = self.lo * self.lo, self.hi * self.hi
        lo = np.where((self.lo <= 0) & (self.hi >= 0), 0.0, round_down(np.minimum(a, b)))
        return RoundedInterval(lo, round_up(np.maximum(a, b)))

    def sqrt(self):
        return RoundedInterval(round_down(np.sqrt(np.maximum(self.lo, 0.0))), round_up(np.sqrt(self.hi)))

    def mag(self):
        return np.maximum(np.abs(self.lo), np.abs(self.hi))

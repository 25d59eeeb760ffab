"""Interval arithmetic with outward rounding (seed (12.1)-(12.5), (12.21)-(12.24), ch. 13).

- :class:`Interval`: arrays of closed intervals ``[lo, hi]``, IEEE 1788 set-based, validated at construction,
  every operation rounded outward (:mod:`.rounding`); ``cos``, ``sin``, ``exp``, ``log`` and real powers widened
  by the library margin.
- :class:`FastInterval`: the same outward rounding on ``+ - *``, ``sqr``, ``sqrt`` without validation, special
  cases or infinities (the lean variant for inner loops whose inputs are finite by construction).
- :func:`iv` (coerce to an Interval), :func:`interval_const`, :func:`iv_pi`, :func:`iv_e`, :func:`stack`,
  :func:`stack_cols`.
"""
import math

import numpy as np

from cagd_wb.core.interval.rounding import MAX, TINY, lib_hi, lib_lo, round_down, round_up
from cagd_wb.core.validate import as_array, as_real
from cagd_wb.errors import DomainError, GeometryError

_NEG = -np.inf
_POS = np.inf


def _as_float(x, name="value"):
    """A real float array (NaN refused; infinities allowed as interval bounds), via the shared validation."""
    a = as_array(x, name, finite=False)
    if np.isnan(a).any():
        raise GeometryError(f"{name} contains NaN")
    return a


def _first(mask):
    """Index of the first True of a boolean array (``()`` for a 0-d array), for messages."""
    mask = np.asarray(mask)
    if mask.ndim == 0:
        return ()
    i = np.unravel_index(int(np.argmax(mask)), mask.shape)
    return i[0] if len(i) == 1 else i


#: Largest finite double.


def _mul(a, b, c, d):
    """``[a, b] * [c, d]`` (12.3), rounded outward, with the 1788 rule ``0 * inf = 0``.

    Rounding to nearest is monotone, so the rounded extreme products, one ulp outward, enclose the exact
    ones (an overflow to inf steps back to the largest double, which is still below the exact value).
    ``0 * inf`` (NaN in IEEE 754) needs no candidate of its own: ``fmin``/``fmax`` skip it, and the zero end
    point meets the other factor's other end point in a product that is 0 or covers 0 (an infinite one,
    with the opposite sign). Only when all four products are NaN, one factor is [0, 0]: the result is [0, 0].
    """
    with np.errstate(invalid="ignore", over="ignore", under="ignore"):
        p1, p2, p3, p4 = a * c, a * d, b * c, b * d
    lo = np.fmin(np.fmin(p1, p2), np.fmin(p3, p4))
    hi = np.fmax(np.fmax(p1, p2), np.fmax(p3, p4))
    nan = np.isnan(lo)
    lo, hi = round_down(lo), round_up(hi)
    if nan.any():
        lo, hi = np.where(nan, 0.0, lo), np.where(nan, 0.0, hi)
    return Interval.trusted(lo, hi)


def _div(a, b, c, d):
    """``[a, b] / [c, d]`` for a divisor without 0, rounded outward. ``inf / inf`` (NaN) is never an extreme:
    the quotients with a finite end point of the other factor reach 0 and inf there, so it is skipped."""
    with np.errstate(invalid="ignore", over="ignore", under="ignore", divide="ignore"):
        q1, q2, q3, q4 = a / c, a / d, b / c, b / d
    lo = np.fmin(np.fmin(q1, q2), np.fmin(q3, q4))
    hi = np.fmax(np.fmax(q1, q2), np.fmax(q3, q4))
    return Interval.trusted(round_down(lo), round_up(hi))


def _power_enclosure(x, k):
    """``[x]^k`` for float end points x (array) and an integer k >= 1, by squaring in interval arithmetic."""
    base = Interval.trusted(x, x)
    out = None
    while k:
        if k & 1:
            out = base if out is None else out * base
        k >>= 1
        if k:
            base = base * base
    return out


def _exponent(k):
    """A real exponent (int or float); an Interval, NaN, inf or a non-number is refused."""
    if isinstance(k, Interval):
        raise DomainError("exponent: an interval exponent is not supported; give a real number")
    return as_real(k, "exponent", error=DomainError)


class Interval:
    """An array of closed intervals ``[lo, hi]`` (12.1) with outward-rounded arithmetic (12.3), (13.5).

    ``Interval(lo, hi)`` takes arrays of one shape (or broadcastable); ``Interval(x)`` is the degenerate
    interval ``[x, x]`` (12.4). Operations accept intervals or plain numbers (degenerate intervals) and
    broadcast like numpy. Instances are immutable values.
    """

    __slots__ = ("lo", "hi")
    __array_priority__ = 1000  # numpy scalars and arrays on the left defer to our reflected operators

    def __init__(self, lo, hi=None):
        lo = _as_float(lo, "interval lower bound")
        hi = lo if hi is None else _as_float(hi, "interval upper bound")
        try:
            lo, hi = np.broadcast_arrays(lo, hi)
        except ValueError:
            raise GeometryError(f"interval bounds: shapes {lo.shape} and {hi.shape} do not broadcast") from None
        if np.any(lo == _POS) or np.any(hi == _NEG):
            raise GeometryError("interval bounds: a lower bound of +inf or an upper bound of -inf is not an interval "
                                "(IEEE 1788 intervals are sets of real numbers; use a finite bound)")
        if np.any(lo > hi):
            i = np.unravel_index(int(np.argmax(lo > hi)), lo.shape) if lo.ndim else ()
            raise GeometryError(f"interval lower bound exceeds upper bound at index {i}: "
                                f"[{float(lo[i]):.17g}, {float(hi[i]):.17g}]")
        self.lo = np.array(lo, dtype=float)
        self.hi = np.array(hi, dtype=float)
        self.lo.flags.writeable = False
        self.hi.flags.writeable = False

    @classmethod
    def trusted(cls, lo, hi):
        """Build from float arrays ``lo <= hi`` without validation (the results of rigorous operations, valid by
        construction; the low-level API of :mod:`cagd_wb.core.interval.bernstein` builds its boxes so)."""
        obj = object.__new__(cls)
        obj.lo = lo
        obj.hi = hi
        return obj

    @classmethod
    def centered(cls, center, error):
        """``c + e [i]`` with ``[i] = [-1, 1]`` (12.21), rounded outward."""
        c = _as_float(center, "center")
        e = _as_float(error, "error")
        if np.any(e < 0):
            raise GeometryError("the error of a centered interval must be >= 0")
        return cls.trusted(round_down(c - e), round_up(c + e))

    @classmethod
    def hull_of(cls, values, axis=0):
        """The smallest interval holding all ``values`` along ``axis`` (a float array or an Interval)."""
        if isinstance(values, Interval):
            return cls.trusted(values.lo.min(axis=axis), values.hi.max(axis=axis))
        v = _as_float(values)
        return cls.trusted(v.min(axis=axis), v.max(axis=axis))

    # --- array behaviour -----------------------------------------------------------------------
    @property
    def shape(self):
        return self.lo.shape

    @property
    def ndim(self):
        return self.lo.ndim

    def __len__(self):
        return len(self.lo)

    def __getitem__(self, item):
        return Interval.trusted(self.lo[item], self.hi[item])

    def reshape(self, *shape):
        return Interval.trusted(self.lo.reshape(*shape), self.hi.reshape(*shape))

    def __repr__(self):
        if self.lo.ndim == 0:
            return f"Interval([{self.lo:.17g}, {self.hi:.17g}])"
        return f"Interval(lo={self.lo!r}, hi={self.hi!r})"

    # --- centered form (12.21) -----------------------------------------------------------------
    def mid(self):
        """The center of (12.21) (nearest float; not an enclosure). IEEE 1788 ``mid``: 0 for the entire line,
        the largest finite double (with the sign) for a half-line."""
        with np.errstate(invalid="ignore"):
            m = 0.5 * self.lo + 0.5 * self.hi
        lo_inf, hi_inf = np.isinf(self.lo), np.isinf(self.hi)
        if np.any(lo_inf | hi_inf):
            m = np.where(lo_inf & hi_inf, 0.0, np.where(lo_inf, -MAX, np.where(hi_inf, MAX, m)))
        return m

    def rad(self):
        """The error ``e`` of (12.21), rounded up: ``[lo, hi] subset of mid + rad [i]``."""
        m = self.mid()
        return round_up(np.maximum(round_up(self.hi - m), round_up(m - self.lo)))

    def width(self):
        """``hi - lo`` rounded up."""
        return round_up(self.hi - self.lo)

    def mag(self):
        """``max |x|`` over the interval."""
        return np.maximum(np.abs(self.lo), np.abs(self.hi))

    def mig(self):
        """``min |x|`` over the interval (0 when it contains 0)."""
        return np.where((self.lo <= 0) & (self.hi >= 0), 0.0, np.minimum(np.abs(self.lo), np.abs(self.hi)))

    def contains(self, x):
        """Elementwise ``lo <= x <= hi``."""
        x = np.asarray(x, dtype=float)
        return (self.lo <= x) & (x <= self.hi)

    def contains_zero(self):
        return (self.lo <= 0) & (self.hi >= 0)

    def encloses(self, other):
        """Elementwise: ``other`` (an Interval) lies inside this interval."""
        return (self.lo <= other.lo) & (other.hi <= self.hi)

    def hull(self, other):
        other = iv(other)
        return Interval.trusted(np.minimum(self.lo, other.lo), np.maximum(self.hi, other.hi))

    def widen(self, amount):
        """``[lo - amount, hi + amount]`` rounded outward (amount >= 0)."""
        amount = _as_float(amount, "amount")
        if np.any(amount < 0):
            raise GeometryError(f"amount: must be >= 0, got {amount.ravel()[np.argmax(amount.ravel() < 0)]}")
        return Interval.trusted(round_down(self.lo - amount), round_up(self.hi + amount))

    # --- arithmetic (12.3) with outward rounding (13.5), IEEE 1788 set-based ------------------------
    def __neg__(self):
        return Interval.trusted(-self.hi, -self.lo)

    def __pos__(self):
        return self

    def __add__(self, other):
        o = iv(other, "operand")
        return Interval.trusted(round_down(self.lo + o.lo), round_up(self.hi + o.hi))

    __radd__ = __add__

    def __sub__(self, other):
        o = iv(other, "operand")
        # lo - hi never meets inf - inf: a lower bound is < +inf and an upper bound > -inf (1788 intervals).
        return Interval.trusted(round_down(self.lo - o.hi), round_up(self.hi - o.lo))

    def __rsub__(self, other):
        return iv(other, "operand") - self

    def __mul__(self, other):
        o = iv(other, "operand")
        return _mul(self.lo, self.hi, o.lo, o.hi)

    __rmul__ = __mul__

    def reciprocal(self):
        """``1 / [a, b]`` (12.3), IEEE 1788 set-based: ``[1/b, 1/a]`` when 0 is not in [a, b]; ``[1/b, +inf]`` for
        ``a = 0 < b``, ``[-inf, 1/a]`` for ``a < 0 = b``, the entire line when ``a < 0 < b``. ``1/[0, 0]`` is the
        empty set, which is refused with :class:`DomainError`."""
        a, b = self.lo, self.hi
        zero = (a == 0) & (b == 0)
        if np.any(zero):
            raise DomainError(f"division by the interval [0, 0] at index {_first(zero)}: the result is the empty "
                              "set (IEEE 1788)")
        with np.errstate(divide="ignore", over="ignore"):
            lo = np.where(b == 0, _NEG, np.where((a < 0) & (b > 0), _NEG, round_down(1.0 / b)))
            hi = np.where(a == 0, _POS, np.where((a < 0) & (b > 0), _POS, round_up(1.0 / a)))
        return Interval.trusted(lo, hi)

    def __truediv__(self, other):
        o = iv(other, "divisor")
        c, d = o.lo, o.hi
        has_zero = (c <= 0) & (d >= 0)
        if not np.any(has_zero):
            return _div(self.lo, self.hi, c, d)
        # Divisors holding 0: a [1/d, 1/c] with the 1788 reciprocal (half-lines or the entire line);
        # 0 * inf counts as 0, so [0, 0] / [c, d] = [0, 0] for any divisor other than [0, 0].
        safe_c, safe_d = np.where(has_zero, 1.0, c), np.where(has_zero, 1.0, d)
        direct = _div(self.lo, self.hi, safe_c, safe_d)
        zero_part = self * o.reciprocal() if np.all(has_zero) else \
            self * Interval.trusted(np.where(has_zero, c, 1.0), np.where(has_zero, d, 1.0)).reciprocal()
        return Interval.trusted(np.where(has_zero, zero_part.lo, direct.lo),
                                np.where(has_zero, zero_part.hi, direct.hi))

    def __rtruediv__(self, other):
        return iv(other, "operand") / self

    def __pow__(self, k):
        """``x ** k``: IEEE 1788 ``pown`` for integer k, ``pow`` for real k (domain ``x >= 0``, and ``x > 0``
        when k < 0), rounded outward.

        Integer powers are monotone on ``|x|`` (even k) or on x (odd k), so the result is the power of the end
        points, each enclosed by exponentiation by squaring in interval arithmetic (no libm). ``pown(x, 0) = 1``;
        negative k is ``1 / pown(x, -k)`` with the 1788 reciprocal. A real power restricts x to its domain
        (the 1788 rule) and raises :class:`DomainError` when nothing is left (the result would be empty).
        """
        y = _exponent(k)
        if float(y).is_integer() and abs(y) < 2.0 ** 63:
            return self._pown(int(y))
        return self._powr(float(y))

    def _pown(self, k):
        if k == 0:
            return Interval.trusted(np.ones_like(self.lo), np.ones_like(self.hi))
        if k < 0:
            return self._pown(-k).reciprocal()
        if k % 2 == 0:
            a, b = self.mig(), self.mag()          # x^k = |x|^k, increasing in |x|
        else:
            a, b = self.lo, self.hi                # increasing in x
        lo = np.where(a == 0, 0.0, _power_enclosure(a, k).lo)     # 0^k = 0 exactly
        hi = np.where(b == 0, 0.0, _power_enclosure(b, k).hi)
        return Interval.trusted(np.maximum(lo, 0.0) if k % 2 == 0 else lo, hi)

    def _powr(self, y):
        a, b = self.lo, self.hi
        empty = (b < 0) | ((b <= 0) & (y < 0))
        if np.any(empty):
            i = _first(empty)
            raise DomainError(f"x ** {y:g}: the interval [{float(a[i]):g}, {float(b[i]):g}] lies outside the domain "
                              f"x {'>' if y < 0 else '>='} 0 of a real power (IEEE 1788 pow); the result is empty")
        a = np.maximum(a, 0.0)                     # the 1788 domain restriction
        with np.errstate(divide="ignore", over="ignore", under="ignore"):
            pa, pb = np.power(a, y), np.power(b, y)
        if y > 0:
            lo, hi = np.where(a == 0, 0.0, lib_lo(pa)), lib_hi(pb)
        else:
            lo, hi = lib_lo(pb), np.where(a == 0, _POS, lib_hi(pa))
        return Interval.trusted(np.maximum(lo, 0.0), hi)

    def sqrt(self):
        """``sqrt`` on the 1788 domain ``x >= 0`` (the negative part of the interval is dropped); an interval
        entirely below 0 raises :class:`DomainError` (the result would be empty)."""
        if np.any(self.hi < 0):
            i = _first(self.hi < 0)
            raise DomainError(f"sqrt: the interval [{float(self.lo[i]):g}, {float(self.hi[i]):g}] lies below 0, "
                              "outside the domain of the square root (IEEE 1788: the result is empty)")
        # IEEE 754 sqrt is correctly rounded: one ulp outward encloses the exact root.
        return Interval.trusted(np.maximum(round_down(np.sqrt(np.maximum(self.lo, 0.0))), 0.0),
                                round_up(np.sqrt(self.hi)))

    def abs(self):
        return Interval.trusted(self.mig(), self.mag())

    def sum(self, axis=0):
        """Rigorous sum along ``axis``: the float sum widened by the bound ``2 gamma_n sum |x|``.

        Any summation order has error <= gamma_(n-1) sum |x_i| with gamma_n = n u / (1 - n u), u = 2^-53
        (Higham, Accuracy and Stability, (4.4)); doubling covers the rounding of the bound itself. An
        overflow of the float sum (inf - inf in the bound) gives the half-line it cannot exclude.
        """
        n = self.lo.shape[axis]
        if n == 0:
            shape = np.delete(np.array(self.lo.shape), axis)
            return Interval.trusted(np.zeros(shape), np.zeros(shape))
        u = 2.0 ** -53
        g = 2.0 * n * u / (1.0 - n * u)
        with np.errstate(invalid="ignore", over="ignore"):
            slo, shi = self.lo.sum(axis=axis), self.hi.sum(axis=axis)
            elo = g * np.abs(self.lo).sum(axis=axis) + n * TINY
            ehi = g * np.abs(self.hi).sum(axis=axis) + n * TINY
            lo, hi = round_down(slo - elo), round_up(shi + ehi)
        return Interval.trusted(np.where(np.isnan(lo), _NEG, lo), np.where(np.isnan(hi), _POS, hi))

    # --- elementary functions (library accuracy <= 1 ulp; widened by 4) ---------------------------
    def exp(self):
        """``exp``, rounded outward; an overflow gives ``+inf`` as the upper bound (never NaN)."""
        with np.errstate(over="ignore", under="ignore"):
            ea, eb = np.exp(self.lo), np.exp(self.hi)
        return Interval.trusted(np.maximum(lib_lo(ea), 0.0), lib_hi(eb))

    def log(self):
        """Natural logarithm on the 1788 domain ``x > 0``; an interval with no positive point raises
        :class:`DomainError` (the result would be empty), ``log(0) = -inf`` as a lower bound."""
        if np.any(self.hi <= 0):
            i = _first(self.hi <= 0)
            raise DomainError(f"log: the interval [{float(self.lo[i]):g}, {float(self.hi[i]):g}] has no point > 0, "
                              "outside the domain of the logarithm (IEEE 1788: the result is empty)")
        with np.errstate(divide="ignore"):
            la, lb = np.log(np.maximum(self.lo, 0.0)), np.log(self.hi)
        return Interval.trusted(lib_lo(la), lib_hi(lb))

    def cos(self):
        """Interval cosine: the end values, and +-1 where the interval (possibly) holds a multiple of pi.

        Whether ``[a, b]`` holds ``k pi`` is decided with a fuzz larger than the rounding of ``x / pi``,
        so the answer errs only towards including the extremum (a wider, still valid, enclosure).
        """
        finite = np.isfinite(self.lo) & np.isfinite(self.hi)
        a, b = np.where(finite, self.lo, 0.0), np.where(finite, self.hi, 0.0)
        ca, cb = np.cos(a), np.cos(b)
        lo = lib_lo(np.minimum(ca, cb))
        hi = lib_hi(np.maximum(ca, cb))
        fuzz = 1e-9 * (1.0 + np.maximum(np.abs(a), np.abs(b)))
        ka = np.ceil(a / math.pi - fuzz)    # smallest k with k pi >= a (possibly one too small)
        kb = np.floor(b / math.pi + fuzz)   # largest k with k pi <= b (possibly one too large)
        has_k = kb >= ka
        even = has_k & ((kb - ka >= 1) | (np.mod(ka, 2) == 0))   # some even multiple: cos = 1
        odd = has_k & ((kb - ka >= 1) | (np.mod(ka, 2) == 1))    # some odd multiple: cos = -1
        # Unbounded, at least a period wide, or so large that k pi is no longer resolved: [-1, 1].
        wide = ~finite | ((b - a) >= 2 * math.pi) | (np.maximum(np.abs(a), np.abs(b)) > 2.0 ** 50)
        hi = np.where(even | wide, 1.0, np.minimum(hi, 1.0))
        lo = np.where(odd | wide, -1.0, np.maximum(lo, -1.0))
        return Interval.trusted(lo, hi)

    def sin(self):
        """``sin x = cos(x - pi/2)``, with the shift enclosed (pi/2 is not a float)."""
        half_pi = Interval.trusted(round_down(math.pi / 2), round_up(math.pi / 2))
        shifted = self - half_pi
        return shifted.cos()


def iv(x, name="value"):
    """Coerce to an Interval (finite numbers become degenerate intervals; inf is not a real number)."""
    if isinstance(x, Interval):
        return x
    if type(x) is float or (type(x) is np.ndarray and x.dtype == np.float64):
        a = np.asarray(x)   # the common case, without the general validation's conversions
    else:
        a = _as_float(x, name)
    if not np.all(np.isfinite(a)):
        raise GeometryError(f"{name}: {a[~np.isfinite(a)].ravel()[0]} is not a real number; for an unbounded "
                            "interval give Interval(lo, hi) with an infinite bound")
    return Interval.trusted(a, a.copy())


def interval_const(num, den=1):
    """An enclosure of the rational ``num / den`` (exact integers): ``[down(q), up(q)]`` unless exact."""
    if isinstance(num, bool) or isinstance(den, bool) or not (isinstance(num, (int, np.integer))
                                                             and isinstance(den, (int, np.integer))):
        raise GeometryError(f"num, den: expected integers, got {num!r} and {den!r}")
    if den == 0:
        raise DomainError("den: the denominator of a rational constant must not be 0")
    q = num / den
    if float(q) * den == num and abs(num) < 2 ** 53 and abs(den) < 2 ** 53:
        return Interval.trusted(np.asarray(q, dtype=float), np.asarray(q, dtype=float))
    return Interval.trusted(round_down(np.asarray(q, dtype=float)), round_up(np.asarray(q, dtype=float)))


def iv_pi():
    """An enclosure of pi: ``math.pi`` is pi rounded to nearest, so one ulp either side holds it."""
    return Interval.trusted(round_down(np.asarray(math.pi)), round_up(np.asarray(math.pi)))


def iv_e():
    """An enclosure of e."""
    return Interval(1.0).exp()


def stack(intervals, axis=0):
    """``np.stack`` for Intervals."""
    return Interval.trusted(np.stack([iv(i).lo for i in intervals], axis=axis),
                            np.stack([iv(i).hi for i in intervals], axis=axis))


def stack_cols(parts):
    """Concatenate Intervals of shape (M, k_i) along axis 1."""
    return Interval.trusted(np.concatenate([p.lo for p in parts], axis=1),
                            np.concatenate([p.hi for p in parts], axis=1))




class FastInterval:
    """Arrays of intervals ``[lo, hi]`` whose ``+ - *`` round outward by one ulp (12.3), (13.5): no validation.

    The lean variant of :class:`Interval` for inner loops on finite data: ``FastInterval(lo, hi=None)`` keeps the
    arrays as given (``hi`` defaults to ``lo``, the degenerate interval, sharing its array); operands that are
    not FastIntervals are taken as degenerate intervals. No IEEE 1788 special cases: infinities, NaN and
    ``lo > hi`` are the caller's to exclude, and products use ``np.minimum``/``np.maximum`` of the four end point
    products (a NaN propagates). Division is not offered (multiply by an enclosed reciprocal).
    """

    __slots__ = ("lo", "hi")

    def __init__(self, lo, hi=None):
        self.lo = np.asarray(lo, dtype=float)
        self.hi = self.lo if hi is None else np.asarray(hi, dtype=float)

    def __getitem__(self, item):
        return FastInterval(self.lo[item], self.hi[item])

    def __add__(self, o):
        o = o if isinstance(o, FastInterval) else FastInterval(o)
        return FastInterval(round_down(self.lo + o.lo), round_up(self.hi + o.hi))

    __radd__ = __add__

    def __sub__(self, o):
        o = o if isinstance(o, FastInterval) else FastInterval(o)
        return FastInterval(round_down(self.lo - o.hi), round_up(self.hi - o.lo))

    def __rsub__(self, o):
        return FastInterval(o) - self

    def __neg__(self):
        return FastInterval(-self.hi, -self.lo)

    def __mul__(self, o):
        o = o if isinstance(o, FastInterval) else FastInterval(o)
        p = (self.lo * o.lo, self.lo * o.hi, self.hi * o.lo, self.hi * o.hi)
        return FastInterval(round_down(np.minimum(np.minimum(p[0], p[1]), np.minimum(p[2], p[3]))),
                            round_up(np.maximum(np.maximum(p[0], p[1]), np.maximum(p[2], p[3]))))

    __rmul__ = __mul__

    def sqr(self):
        """``[x]^2`` (tighter than ``x * x``: 0 when the interval holds 0)."""
        a, b = self.lo * self.lo, self.hi * self.hi
        lo = np.where((self.lo <= 0) & (self.hi >= 0), 0.0, round_down(np.minimum(a, b)))
        return FastInterval(lo, round_up(np.maximum(a, b)))

    def sqrt(self):
        """``sqrt`` of the part of the interval at or above 0 (IEEE 754 sqrt is correctly rounded)."""
        return FastInterval(round_down(np.sqrt(np.maximum(self.lo, 0.0))), round_up(np.sqrt(self.hi)))

    def mag(self):
        """``max |x|`` over the interval."""
        return np.maximum(np.abs(self.lo), np.abs(self.hi))

"""Interval arithmetic with outward rounding, interval Bézier curves, interval polynomial approximants.

Seed ch. 12 (interval Bézier curves) and ch. 13 (floating point error).

Rigour
------
Every operation of :class:`Interval` rounds its result outward with ``np.nextafter``: IEEE 754 ``+ - * /``
and ``sqrt`` are correctly rounded (round to nearest), so the exact result lies within half an ulp of the
computed one and one step outward encloses it. This is the machine form of (13.5)-(13.8): the rectangle of
the exact operation fattened by its rounding error. ``cos``, ``sin`` and ``exp`` come from the C library,
which is accurate to within one ulp on the platforms we run on (glibc documents <= 1 ulp for these); they
are widened by four ulps (plus the smallest normal number) to keep a margin. Everything built on top
(de Casteljau, elevation, hodographs, the Hermite approximants) uses only these operations, so an
enclosure computed here holds in floating point, not just in exact arithmetic.

Names
-----
- :class:`Interval`: arrays of intervals ``[lo, hi]`` (12.1)-(12.5), centered form (12.21)-(12.24).
- :class:`IntervalBezier`: a Bézier curve with box control points (12.15), any dimension; evaluation
  inside and outside [0, 1] (12.25)-(12.29), subdivision (12.19)-(12.20), elevation, hodograph (§12.2.5),
  width (12.10), envelope (§12.2.4), containment of points and of whole curves.
- :func:`lagrange_interval` (12.42)/(12.43), :func:`hermite_interval` (12.46)-(12.52) with the special
  cases :func:`linear_interval` (12.59) and :func:`hermite_quartic` (12.63), :func:`bernstein_derivative_bounds`
  (12.69).
- :func:`approximate` (§12.4): certified interval splines around curves; see :mod:`cagd_wb.core.interval_approx`.
"""
import math

import numpy as np

from cagd_wb.core.validate import (MAX_DEGREE, as_array, as_count, as_degree, as_order, as_params, as_points,
                                   as_real)
from cagd_wb.errors import CertificationError, DegreeError, DomainError, GeometryError

_NEG = -np.inf
_POS = np.inf
#: Smallest positive normal double: the absolute slack added to library functions near zero.
_TINY = np.finfo(float).tiny


def _down(x):
    return np.nextafter(x, _NEG)


def _up(x):
    return np.nextafter(x, _POS)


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
_MAX = np.finfo(float).max


def _lib_lo(v):
    """A lower bound of the exact value of a libm result ``v`` (<= 1 ulp off): 4 ulps and the smallest normal
    below it; an overflow (``+inf``) stands for a value above the largest double, which is its lower bound."""
    with np.errstate(invalid="ignore", over="ignore"):
        w = v - 4.0 * np.abs(np.spacing(v)) - _TINY
    return np.where(np.isfinite(v), w, np.where(v > 0, _MAX, _NEG))


def _lib_hi(v):
    """An upper bound of the exact value of a libm result ``v`` (see :func:`_lib_lo`)."""
    with np.errstate(invalid="ignore", over="ignore"):
        w = v + 4.0 * np.abs(np.spacing(v)) + _TINY
    return np.where(np.isfinite(v), w, np.where(v < 0, -_MAX, _POS))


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
    lo, hi = _down(lo), _up(hi)
    if nan.any():
        lo, hi = np.where(nan, 0.0, lo), np.where(nan, 0.0, hi)
    return Interval._raw(lo, hi)


def _div(a, b, c, d):
    """``[a, b] / [c, d]`` for a divisor without 0, rounded outward. ``inf / inf`` (NaN) is never an extreme:
    the quotients with a finite end point of the other factor reach 0 and inf there, so it is skipped."""
    with np.errstate(invalid="ignore", over="ignore", under="ignore", divide="ignore"):
        q1, q2, q3, q4 = a / c, a / d, b / c, b / d
    lo = np.fmin(np.fmin(q1, q2), np.fmin(q3, q4))
    hi = np.fmax(np.fmax(q1, q2), np.fmax(q3, q4))
    return Interval._raw(_down(lo), _up(hi))


def _power_enclosure(x, k):
    """``[x]^k`` for float end points x (array) and an integer k >= 1, by squaring in interval arithmetic."""
    base = Interval._raw(x, x)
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
    def _raw(cls, lo, hi):
        """Build without validation (internal: results of operations are valid by construction)."""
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
        return cls._raw(_down(c - e), _up(c + e))

    @classmethod
    def hull_of(cls, values, axis=0):
        """The smallest interval holding all ``values`` along ``axis`` (a float array or an Interval)."""
        if isinstance(values, Interval):
            return cls._raw(values.lo.min(axis=axis), values.hi.max(axis=axis))
        v = _as_float(values)
        return cls._raw(v.min(axis=axis), v.max(axis=axis))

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
        return Interval._raw(self.lo[item], self.hi[item])

    def reshape(self, *shape):
        return Interval._raw(self.lo.reshape(*shape), self.hi.reshape(*shape))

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
            m = np.where(lo_inf & hi_inf, 0.0, np.where(lo_inf, -_MAX, np.where(hi_inf, _MAX, m)))
        return m

    def rad(self):
        """The error ``e`` of (12.21), rounded up: ``[lo, hi] subset of mid + rad [i]``."""
        m = self.mid()
        return _up(np.maximum(_up(self.hi - m), _up(m - self.lo)))

    def width(self):
        """``hi - lo`` rounded up."""
        return _up(self.hi - self.lo)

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
        other = _iv(other)
        return Interval._raw(np.minimum(self.lo, other.lo), np.maximum(self.hi, other.hi))

    def widen(self, amount):
        """``[lo - amount, hi + amount]`` rounded outward (amount >= 0)."""
        amount = _as_float(amount, "amount")
        if np.any(amount < 0):
            raise GeometryError(f"amount: must be >= 0, got {amount.ravel()[np.argmax(amount.ravel() < 0)]}")
        return Interval._raw(_down(self.lo - amount), _up(self.hi + amount))

    # --- arithmetic (12.3) with outward rounding (13.5), IEEE 1788 set-based ------------------------
    def __neg__(self):
        return Interval._raw(-self.hi, -self.lo)

    def __pos__(self):
        return self

    def __add__(self, other):
        o = _iv(other, "operand")
        return Interval._raw(_down(self.lo + o.lo), _up(self.hi + o.hi))

    __radd__ = __add__

    def __sub__(self, other):
        o = _iv(other, "operand")
        # lo - hi never meets inf - inf: a lower bound is < +inf and an upper bound > -inf (1788 intervals).
        return Interval._raw(_down(self.lo - o.hi), _up(self.hi - o.lo))

    def __rsub__(self, other):
        return _iv(other, "operand") - self

    def __mul__(self, other):
        o = _iv(other, "operand")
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
            lo = np.where(b == 0, _NEG, np.where((a < 0) & (b > 0), _NEG, _down(1.0 / b)))
            hi = np.where(a == 0, _POS, np.where((a < 0) & (b > 0), _POS, _up(1.0 / a)))
        return Interval._raw(lo, hi)

    def __truediv__(self, other):
        o = _iv(other, "divisor")
        c, d = o.lo, o.hi
        has_zero = (c <= 0) & (d >= 0)
        if not np.any(has_zero):
            return _div(self.lo, self.hi, c, d)
        # Divisors holding 0: a [1/d, 1/c] with the 1788 reciprocal (half-lines or the entire line);
        # 0 * inf counts as 0, so [0, 0] / [c, d] = [0, 0] for any divisor other than [0, 0].
        safe_c, safe_d = np.where(has_zero, 1.0, c), np.where(has_zero, 1.0, d)
        direct = _div(self.lo, self.hi, safe_c, safe_d)
        zero_part = self * o.reciprocal() if np.all(has_zero) else \
            self * Interval._raw(np.where(has_zero, c, 1.0), np.where(has_zero, d, 1.0)).reciprocal()
        return Interval._raw(np.where(has_zero, zero_part.lo, direct.lo), np.where(has_zero, zero_part.hi, direct.hi))

    def __rtruediv__(self, other):
        return _iv(other, "operand") / self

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
            return Interval._raw(np.ones_like(self.lo), np.ones_like(self.hi))
        if k < 0:
            return self._pown(-k).reciprocal()
        if k % 2 == 0:
            a, b = self.mig(), self.mag()          # x^k = |x|^k, increasing in |x|
        else:
            a, b = self.lo, self.hi                # increasing in x
        lo = np.where(a == 0, 0.0, _power_enclosure(a, k).lo)     # 0^k = 0 exactly
        hi = np.where(b == 0, 0.0, _power_enclosure(b, k).hi)
        return Interval._raw(np.maximum(lo, 0.0) if k % 2 == 0 else lo, hi)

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
            lo, hi = np.where(a == 0, 0.0, _lib_lo(pa)), _lib_hi(pb)
        else:
            lo, hi = _lib_lo(pb), np.where(a == 0, _POS, _lib_hi(pa))
        return Interval._raw(np.maximum(lo, 0.0), hi)

    def sqrt(self):
        """``sqrt`` on the 1788 domain ``x >= 0`` (the negative part of the interval is dropped); an interval
        entirely below 0 raises :class:`DomainError` (the result would be empty)."""
        if np.any(self.hi < 0):
            i = _first(self.hi < 0)
            raise DomainError(f"sqrt: the interval [{float(self.lo[i]):g}, {float(self.hi[i]):g}] lies below 0, "
                              "outside the domain of the square root (IEEE 1788: the result is empty)")
        # IEEE 754 sqrt is correctly rounded: one ulp outward encloses the exact root.
        return Interval._raw(np.maximum(_down(np.sqrt(np.maximum(self.lo, 0.0))), 0.0), _up(np.sqrt(self.hi)))

    def abs(self):
        return Interval._raw(self.mig(), self.mag())

    def sum(self, axis=0):
        """Rigorous sum along ``axis``: the float sum widened by the bound ``2 gamma_n sum |x|``.

        Any summation order has error <= gamma_(n-1) sum |x_i| with gamma_n = n u / (1 - n u), u = 2^-53
        (Higham, Accuracy and Stability, (4.4)); doubling covers the rounding of the bound itself. An
        overflow of the float sum (inf - inf in the bound) gives the half-line it cannot exclude.
        """
        n = self.lo.shape[axis]
        if n == 0:
            shape = np.delete(np.array(self.lo.shape), axis)
            return Interval._raw(np.zeros(shape), np.zeros(shape))
        u = 2.0 ** -53
        g = 2.0 * n * u / (1.0 - n * u)
        with np.errstate(invalid="ignore", over="ignore"):
            slo, shi = self.lo.sum(axis=axis), self.hi.sum(axis=axis)
            elo = g * np.abs(self.lo).sum(axis=axis) + n * _TINY
            ehi = g * np.abs(self.hi).sum(axis=axis) + n * _TINY
            lo, hi = _down(slo - elo), _up(shi + ehi)
        return Interval._raw(np.where(np.isnan(lo), _NEG, lo), np.where(np.isnan(hi), _POS, hi))

    # --- elementary functions (library accuracy <= 1 ulp; widened by 4) ---------------------------
    @staticmethod
    def _lib_lo(v):
        return _lib_lo(v)

    @staticmethod
    def _lib_hi(v):
        return _lib_hi(v)

    def exp(self):
        """``exp``, rounded outward; an overflow gives ``+inf`` as the upper bound (never NaN)."""
        with np.errstate(over="ignore", under="ignore"):
            ea, eb = np.exp(self.lo), np.exp(self.hi)
        return Interval._raw(np.maximum(_lib_lo(ea), 0.0), _lib_hi(eb))

    def log(self):
        """Natural logarithm on the 1788 domain ``x > 0``; an interval with no positive point raises
        :class:`DomainError` (the result would be empty), ``log(0) = -inf`` as a lower bound."""
        if np.any(self.hi <= 0):
            i = _first(self.hi <= 0)
            raise DomainError(f"log: the interval [{float(self.lo[i]):g}, {float(self.hi[i]):g}] has no point > 0, "
                              "outside the domain of the logarithm (IEEE 1788: the result is empty)")
        with np.errstate(divide="ignore"):
            la, lb = np.log(np.maximum(self.lo, 0.0)), np.log(self.hi)
        return Interval._raw(_lib_lo(la), _lib_hi(lb))

    def cos(self):
        """Interval cosine: the end values, and +-1 where the interval (possibly) holds a multiple of pi.

        Whether ``[a, b]`` holds ``k pi`` is decided with a fuzz larger than the rounding of ``x / pi``,
        so the answer errs only towards including the extremum (a wider, still valid, enclosure).
        """
        finite = np.isfinite(self.lo) & np.isfinite(self.hi)
        a, b = np.where(finite, self.lo, 0.0), np.where(finite, self.hi, 0.0)
        ca, cb = np.cos(a), np.cos(b)
        lo = Interval._lib_lo(np.minimum(ca, cb))
        hi = Interval._lib_hi(np.maximum(ca, cb))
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
        return Interval._raw(lo, hi)

    def sin(self):
        """``sin x = cos(x - pi/2)``, with the shift enclosed (pi/2 is not a float)."""
        half_pi = Interval._raw(_down(math.pi / 2), _up(math.pi / 2))
        shifted = self - half_pi
        return shifted.cos()


def _iv(x, name="value"):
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
    return Interval._raw(a, a.copy())


def interval_const(num, den=1):
    """An enclosure of the rational ``num / den`` (exact integers): ``[down(q), up(q)]`` unless exact."""
    if isinstance(num, bool) or isinstance(den, bool) or not (isinstance(num, (int, np.integer))
                                                             and isinstance(den, (int, np.integer))):
        raise GeometryError(f"num, den: expected integers, got {num!r} and {den!r}")
    if den == 0:
        raise DomainError("den: the denominator of a rational constant must not be 0")
    q = num / den
    if float(q) * den == num and abs(num) < 2 ** 53 and abs(den) < 2 ** 53:
        return Interval._raw(np.asarray(q, dtype=float), np.asarray(q, dtype=float))
    return Interval._raw(_down(np.asarray(q, dtype=float)), _up(np.asarray(q, dtype=float)))


def iv_pi():
    """An enclosure of pi: ``math.pi`` is pi rounded to nearest, so one ulp either side holds it."""
    return Interval._raw(_down(np.asarray(math.pi)), _up(np.asarray(math.pi)))


def iv_e():
    """An enclosure of e."""
    return Interval(1.0).exp()


def stack(intervals, axis=0):
    """``np.stack`` for Intervals."""
    return Interval._raw(np.stack([_iv(i).lo for i in intervals], axis=axis),
                         np.stack([_iv(i).hi for i in intervals], axis=axis))


# --- Bernstein machinery on interval coefficients ---------------------------------------------------
def interval_basis(n, t):
    """Rigorous enclosures of ``B_k^n(t)`` (12.7), shape ``(len(t), n+1)``, for any real (or interval) t.

    Triangular recurrence ``B_k^n = (1-t) B_k^(n-1) + t B_(k-1)^(n-1)`` in interval arithmetic.
    """
    n = as_degree(n, "n")
    t = _iv(t, "t")
    t = t.reshape(-1, 1) if t.ndim <= 1 else t
    s = 1.0 - t
    m = t.shape[0]
    lo = np.zeros((m, n + 1))
    hi = np.zeros((m, n + 1))
    lo[:, 0] = 1.0
    hi[:, 0] = 1.0
    b = Interval._raw(lo[:, :1], hi[:, :1])
    for j in range(1, n + 1):
        zero = Interval._raw(np.zeros((m, 1)), np.zeros((m, 1)))
        left = stack_cols([b, zero])   # B_k^(j-1), k = 0..j (last is 0)
        right = stack_cols([zero, b])  # B_(k-1)^(j-1)
        b = s * left + t * right
    return b


def stack_cols(parts):
    return Interval._raw(np.concatenate([p.lo for p in parts], axis=1),
                         np.concatenate([p.hi for p in parts], axis=1))


def _binom_iv(n, k):
    return Interval._raw(np.asarray(float(math.comb(n, k))), np.asarray(float(math.comb(n, k))))


def eval_rounding(n, size):
    """Upper bound of the extra width that outward rounding adds when a degree-n interval curve with
    coefficients of magnitude <= ``size`` is evaluated on [0, 1] (basis recurrence, products, the
    rigorous sum): about ``(n+2)^2`` ulps of ``size``; we allow eight times that."""
    return 8.0 * (n + 2) ** 2 * 2.0 ** -52 * np.asarray(size, dtype=float) + 1e-300


def _max_basis(n):
    """Upper bounds of ``max_[0,1] B_k^n`` = ``C(n,k) (k/n)^k (1-k/n)^(n-k)``, rounded up generously."""
    if n == 0:
        return np.ones(1)
    k = np.arange(n + 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        v = np.array([math.comb(n, i) * (i / n) ** i * (1 - i / n) ** (n - i) for i in k])
    return v * (1 + 1e-12) + 1e-300


def _iv_de_casteljau_split(ctrl, t):
    """Interval de Casteljau (12.19)-(12.20) at t (float array (M,) or scalar) on ctrl (M, n+1, d).

    Uses the affine map (1-t) P0 + t P1 (12.22), whose width for t in [0, 1] is (1-t) e0 + t e1: no
    ballooning inside [0, 1] (§12.2.3). Returns (left, right), each (M, n+1, d).
    """
    n = ctrl.shape[1] - 1
    t = _iv(np.asarray(t, dtype=float)).reshape(-1, 1, 1)
    s = 1.0 - t
    left_lo, left_hi = np.empty_like(ctrl.lo), np.empty_like(ctrl.hi)
    right_lo, right_hi = np.empty_like(ctrl.lo), np.empty_like(ctrl.hi)
    pts = ctrl
    left_lo[:, 0], left_hi[:, 0] = pts.lo[:, 0], pts.hi[:, 0]
    right_lo[:, n], right_hi[:, n] = pts.lo[:, n], pts.hi[:, n]
    for j in range(1, n + 1):
        pts = s * pts[:, :-1] + t * pts[:, 1:]
        left_lo[:, j], left_hi[:, j] = pts.lo[:, 0], pts.hi[:, 0]
        right_lo[:, n - j], right_hi[:, n - j] = pts.lo[:, -1], pts.hi[:, -1]
    return Interval._raw(left_lo, left_hi), Interval._raw(right_lo, right_hi)


def _iv_elevate(ctrl, axis=0):
    """Degree elevation by one of interval coefficients (n+1, ...) -> (n+2, ...): rigorous constants."""
    n = ctrl.shape[0] - 1
    rows = []
    for i in range(n + 2):
        a = interval_const(i, n + 1)
        if i == 0:
            rows.append(ctrl[0])
        elif i == n + 1:
            rows.append(ctrl[n])
        else:
            rows.append(a * ctrl[i - 1] + (1.0 - a) * ctrl[i])
    return stack(rows)


def _iv_hodograph(ctrl):
    """``n (P_(k+1) - P_k)`` (§12.2.5) along axis 0; a degree-0 input gives one zero row."""
    n = ctrl.shape[0] - 1
    if n == 0:
        z = np.zeros((1,) + ctrl.shape[1:])
        return Interval._raw(z, z.copy())
    return (ctrl[1:] - ctrl[:-1]) * float(n)


def _iv_multiply(a, b):
    """Product of two interval Bernstein polynomials (§9.3) along axis 0 (shapes (m+1, ...), (n+1, ...))."""
    m, n = a.shape[0] - 1, b.shape[0] - 1
    out = []
    for k in range(m + n + 1):
        acc = None
        for i in range(max(0, k - n), min(m, k) + 1):
            c = interval_const(math.comb(m, i) * math.comb(n, k - i), math.comb(m + n, k))
            term = c * (a[i] * b[k - i])
            acc = term if acc is None else acc + term
        out.append(acc)
    return stack(out)


def _iv_evaluate(ctrl, t):
    """``sum [P_k] [B_k(t)]`` for ctrl (n+1, d) at t (N,) (float or Interval): Interval (N, d).

    The exact set of (12.29) for every real t (each [P_k] appears once), up to rounding, which is
    enclosed: the result is rigorous inside and outside [0, 1].
    """
    n = ctrl.shape[0] - 1
    b = interval_basis(n, t)                          # (N, n+1)
    lo = np.zeros((b.shape[0], ctrl.shape[1]))
    hi = np.zeros_like(lo)
    acc = Interval._raw(lo, hi)
    terms = []
    for k in range(n + 1):
        terms.append(b[:, k:k + 1] * ctrl[k:k + 1])
    return stack(terms, axis=0).sum(axis=0) if terms else acc


def _iv_evaluate_rows(ctrl, t, basis=None):
    """:func:`_iv_evaluate` with one curve per parameter: ctrl (N, n+1, d) (the stacked Bézier layout), t (N,)
    (float or Interval): Interval (N, d), row i the box of curve i at t_i (the same operations per box).
    ``basis``: ``interval_basis(n, t)`` when the caller has it already (t is then ignored)."""
    n = ctrl.shape[1] - 1
    b = interval_basis(n, t) if basis is None else basis    # (N, n+1)
    terms = [b[:, k:k + 1] * ctrl[:, k] for k in range(n + 1)]
    return stack(terms, axis=0).sum(axis=0)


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
        self._c = Interval._raw(lo.copy(), hi.copy())
        self._c.lo.flags.writeable = False
        self._c.hi.flags.writeable = False

    @classmethod
    def from_interval(cls, ctrl):
        """From an :class:`Interval` of shape (n+1, dim) (trusted: produced by rigorous operations)."""
        obj = object.__new__(cls)
        obj._c = Interval._raw(np.array(ctrl.lo, dtype=float), np.array(ctrl.hi, dtype=float))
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
        from cagd_wb.core.bezier import BezierCurve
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
            return _iv_evaluate(self._c, t.reshape(-1))
        t, _ = as_params(t, "t")
        return _iv_evaluate(self._c, t.ravel())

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
        w = _up(self._c.hi - self._c.lo)
        return _up(_up(w.sum(axis=0) * (1 + 2.0 ** -50)) / (self.degree + 1))

    def max_box_width(self):
        """Upper bound of ``max_[0,1] (hi(t) - lo(t))`` per coordinate, as :meth:`evaluate` returns it.

        ``sum w_k max B_k^n`` bounds the exact box; :func:`eval_rounding` adds the outward rounding of the
        evaluation itself.
        """
        w = _up(self._c.hi - self._c.lo)
        c = w.min(axis=0)   # the basis sums to 1: a width common to every box adds exactly itself
        exact = c + ((w - c) * _max_basis(self.degree)[:, None]).sum(axis=0)
        return _up((exact + eval_rounding(self.degree, self._c.mag().max(axis=0))) * (1 + 2.0 ** -48))

    def max_diagonal(self):
        """Upper bound of the largest box diagonal ``|hi(t) - lo(t)|`` over [0, 1]."""
        w = self.max_box_width()
        return float(_up(np.sqrt(np.sum(w * w)) * (1 + 2.0 ** -48)))

    # --- new curves ----------------------------------------------------------------------------
    def subdivide(self, t):
        """Interval de Casteljau at t (12.19)-(12.20): ``(left on [0, t], right on [t, 1])``, each on [0, 1].

        No ballooning for t in (0, 1) (§12.2.3); outside [0, 1] the pieces are valid but inflate.
        """
        t = as_real(t, "t", error=DomainError)
        if t in (0.0, 1.0):
            raise DomainError(f"t: cannot subdivide at t = {t}")
        ctrl = self._c.reshape(1, *self._c.shape)
        left, right = _iv_de_casteljau_split(ctrl, np.array([t]))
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
            c = _iv_elevate(c)
        return IntervalBezier.from_interval(c)

    def hodograph(self):
        """Interval hodograph (§12.2.5): boxes ``n ([P_(k+1)] - [P_k])`` bounding the tangent of every curve
        with ``P_k in [P_k]`` (not of a curve whose control points move with t; see the seed's caveat)."""
        if self.degree < 1:
            raise DegreeError("a degree-0 interval curve has no hodograph")
        return IntervalBezier.from_interval(_iv_hodograph(self._c))

    def translate(self, box):
        """Add an interval (or vector) to every control box: ``[P_k] + [v]`` (12.13)."""
        return IntervalBezier.from_interval(self._c + _iv(box))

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
        from cagd_wb.core.bezier import BezierCurve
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
        q = _iv(h[:, :-1])
        w = _iv(h[:, -1:])
        lo, hi = _iv(self._c.lo - slack), _iv(self._c.hi + slack)
        if rational:
            wlo, whi = _iv_multiply(w, lo), _iv_multiply(w, hi)
        else:
            wlo, whi = lo, hi
        # Bring both to one degree.
        while q.shape[0] < wlo.shape[0]:
            q = _iv_elevate(q)
        while wlo.shape[0] < q.shape[0]:
            wlo, whi = _iv_elevate(wlo), _iv_elevate(whi)
        diffs = stack([q - wlo, whi - q], axis=0)          # (2, m+1, dim): both must be >= 0
        d = Interval._raw(np.moveaxis(diffs.lo, 1, 0).reshape(q.shape[0], -1),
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
            mid = _iv_evaluate(c, np.array([0.5]))
            if np.any(mid.hi[0] < 0):
                return False, 0.5 * (a + b), float(-mid.hi[0].min())
            if depth >= max_depth or nodes >= max_nodes:
                undecided = undecided if undecided is not None else 0.5 * (a + b)
                continue
            left, right = _iv_de_casteljau_split(c.reshape(1, *c.shape), np.array([0.5]))
            m = 0.5 * (a + b)
            stackq.append((right[0], m, b, depth + 1))
            stackq.append((left[0], a, m, depth + 1))
        if undecided is not None:
            return None, undecided, 0.0
        return True, None, 0.0

    # --- envelope (§12.2.4) --------------------------------------------------------------------
    def corner_curve(self, corner):
        """The Bézier curve through one corner of every box: ``corner`` is a tuple of 0 (lo) / 1 (hi)."""
        from cagd_wb.core.bezier import BezierCurve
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
        from cagd_wb.core.bezier import BezierCurve, _real_roots_01
        if self.dim != 2:
            raise GeometryError(f"the envelope (§12.2.4) is built for planar interval curves, got dim {self.dim}")
        c = self.center()
        hod = np.diff(c, axis=0) * max(self.degree, 1)
        cuts = [0.0, 1.0]
        if self.degree >= 2:
            for k in range(2):
                r = _real_roots_01(hod[:, k])
                cuts.extend(r[(r > 1e-12) & (r < 1 - 1e-12)].tolist())
        cuts = np.unique(np.array(cuts))
        from cagd_wb.core import bernstein as bn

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
    from cagd_wb.core.bezier import BezierCurve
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


# --- interval polynomial approximants (§12.3) ---------------------------------------------------------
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


def bernstein_derivative_bounds(coeffs, r):
    """(12.69): ``n!/(n-r)! [min_k Delta^r p_k, max_k Delta^r p_k]`` bounds ``f^(r)`` on [0, 1], rigorously.

    ``coeffs``: Bernstein coefficients (n+1,) or (n+1, dim), floats or an Interval. Returns an Interval of
    shape () or (dim,). Zero when r > n.
    """
    c = _iv(coeffs, "coeffs") if not isinstance(coeffs, Interval) else coeffs
    r = as_order(r, "r", maximum=MAX_DEGREE)
    if c.ndim == 0:
        raise GeometryError("coeffs: expected at least one Bernstein coefficient (an array), got a number")
    n = c.shape[0] - 1
    if r > n:
        z = np.zeros(c.shape[1:])
        return Interval._raw(z, z.copy())
    d = c
    for _ in range(r):
        d = d[1:] - d[:-1]
    scale = float(math.perm(n, r))
    return Interval.hull_of(d * scale, axis=0)


def hermite_interval(left, right, bound, h=1.0):
    """Symmetric Hermite interval polynomial (12.49)-(12.52) of degree N = n+1 = 2m+2 on [0, 1].

    ``left[j]`` and ``right[j]`` (j = 0..m) are f^(j) at the ends of a parameter interval of length h
    (floats or Intervals, shape (m+1,) or (m+1, dim)); ``bound`` encloses f^(N) on it. Returns the
    IntervalBezier of degree N on [0, 1] that contains f(t0 + u h) for u in [0, 1]: the interpolant (12.51)
    elevated once, plus the remainder (12.52) on the middle coefficient only (12.64).
    """
    L = _iv(left) if not isinstance(left, Interval) else left
    R = _iv(right) if not isinstance(right, Interval) else right
    if L.shape != R.shape:
        raise GeometryError(f"left and right data must have one shape, got {L.shape} and {R.shape}")
    scalar = L.ndim == 1
    if scalar:
        L, R = L.reshape(-1, 1), R.reshape(-1, 1)
    m = L.shape[0] - 1
    n = 2 * m + 1
    N = n + 1
    hh = _iv(h)
    # Derivatives with respect to the local parameter u in [0, 1]: f^(j) h^j.
    Lu = stack([L[j] * hh ** j for j in range(m + 1)])
    Ru = stack([R[j] * hh ** j for j in range(m + 1)])
    b = [None] * (n + 1)
    for k in range(m + 1):
        accl, accr = None, None
        for j in range(k + 1):
            # Bernstein coefficient from Taylor data: C(k, j) (n-j)!/n! f^(j) (power-to-Bernstein, §3.3).
            cst = interval_const(math.comb(k, j) * math.factorial(n - j), math.factorial(n))
            tl = cst * Lu[j]
            tr = cst * Ru[j] * float((-1) ** j)
            accl = tl if accl is None else accl + tl
            accr = tr if accr is None else accr + tr
        b[k] = accl
        b[n - k] = accr
    coef = _iv_elevate(stack(b))
    # Remainder t^(m+1) (t-1)^(m+1) f^(N)/N! = (-1)^(m+1) B_(m+1)^N / C(N, m+1) f^(N)/N!  (12.52).
    kappa = interval_const((-1) ** (m + 1), math.comb(N, m + 1) * math.factorial(N))
    bnd = _iv(bound) if not isinstance(bound, Interval) else bound
    rem = bnd.reshape(-1) * (hh ** N) * kappa
    mid = coef[m + 1] + rem
    lo, hi = coef.lo.copy(), coef.hi.copy()
    lo[m + 1], hi[m + 1] = mid.lo, mid.hi
    return IntervalBezier.from_interval(Interval._raw(lo, hi))


def linear_interval(f0, f1, d2):
    """(12.57)-(12.59): the quadratic interval polynomial from the end values and ``[f'']``."""
    return hermite_interval(stack([_iv(f0)]), stack([_iv(f1)]), d2)


def hermite_quartic(f0, df0, f1, df1, d4, h=1.0):
    """(12.62)-(12.63): the quartic interval polynomial from end values, end derivatives and ``[f^(4)]``."""
    return hermite_interval(stack([_iv(f0), _iv(df0)]), stack([_iv(f1), _iv(df1)]), d4, h)


def lagrange_interval(nodes, values, bound, a=None, b=None):
    """(12.42)-(12.43): degree n+1 interval polynomial on [a, b] from n+1 nodes and ``[f^(n+1)]``.

    ``values`` (n+1,) or (n+1, dim) at ``nodes``; ``bound`` encloses f^(n+1) on [a, b]. The Lagrange
    interpolant is formed in Bernstein form by solving the collocation system in floating point; its
    rounding is certified through the interval residuals ``r_k = f_k - F(t_k)``, spread by a rigorous bound
    of the Lebesgue function (interval Bernstein coefficients of the Lagrange basis, convex hull), which
    is added to every coefficient. The remainder ``prod (t - t_k)`` is expanded exactly in interval
    Bernstein form (a product of linear interval polynomials). Returns an IntervalBezier on [0, 1]
    (``u = (t - a)/(b - a)``).
    """
    x = as_array(nodes, "nodes", ndim=1)
    f = as_array(values, "values")
    if f.shape[:1] != x.shape:
        raise GeometryError(f"values: expected {x.size} rows (one a node), got shape {f.shape}")
    scalar = f.ndim == 1
    f = f.reshape(len(x), -1)
    n = len(x) - 1
    a = float(x.min()) if a is None else float(a)
    b = float(x.max()) if b is None else float(b)
    if not (b > a) or np.any(np.diff(np.sort(x)) <= 0):
        raise GeometryError("Lagrange nodes must be distinct and the interval nondegenerate")
    if np.any(x < a) or np.any(x > b):
        raise DomainError("Lagrange nodes must lie in [a, b]")
    ab = _iv(b) - _iv(a)
    u = (_iv(x) - a) / ab                                   # interval local nodes
    from cagd_wb.core import bernstein as bn
    M = bn.basis(n, u.mid())
    coeff = np.linalg.solve(M, f)                            # float interpolant, degree n
    cif = _iv(coeff)
    resid = _iv(f) - _iv_evaluate(cif, u)                    # (n+1, dim) rigorous residuals
    rmax = resid.mag().max(axis=0)
    # Lebesgue function bound: sum_k |L_k(u)| <= sum_k max|coefficients of L_k| (convex hull), with the
    # float L_k coefficients corrected by their own residual the same way (|error| <= cond * u; doubled).
    linv = np.linalg.inv(M)
    leb = np.abs(linv).max(axis=0).sum() * 2.0 + 1.0
    err = _up(rmax * leb)
    cif = cif.widen(err)
    # Remainder: [f^(n+1)]/(n+1)! prod (t - t_k) = [f^(n+1)] (b-a)^(n+1)/(n+1)! prod (u - u_k).
    prod = stack([0.0 - u[0], 1.0 - u[0]]).reshape(2, 1)
    for k in range(1, n + 1):
        prod = _iv_multiply(prod, stack([0.0 - u[k], 1.0 - u[k]]).reshape(2, 1))
    scale = (ab ** (n + 1)) * interval_const(1, math.factorial(n + 1))
    bnd = _iv(bound) if not isinstance(bound, Interval) else bound
    rem = prod * (bnd.reshape(1, -1) * scale)                # (n+2, dim)
    total = _iv_elevate(cif) + rem
    ib = IntervalBezier.from_interval(total)
    return ib if not scalar else ib


def approximate(curve, tol, **options):
    """Certified interval spline around ``curve`` with every box diagonal <= ``tol`` (§12.4).

    See :func:`cagd_wb.core.interval_approx.approximate` for the accepted curves and options.
    """
    from cagd_wb.core.interval_approx import approximate as _approximate
    return _approximate(curve, tol, **options)

"""Outward rounding (seed ch. 13): one step of ``np.nextafter`` down or up, and the margins of libm results.

IEEE 754 ``+ - * /`` and ``sqrt`` are correctly rounded (round to nearest), so the exact result lies within half
an ulp of the computed one and one step outward encloses it: the machine form of (13.5)-(13.8). ``cos``, ``sin``,
``exp``, ``log`` and ``pow`` come from the C library, accurate to within one ulp on the platforms we run on (glibc
documents <= 1 ulp for these): :func:`lib_lo` and :func:`lib_hi` widen them by four ulps plus the smallest normal
number to keep a margin.
"""
import numpy as np

#: Machine epsilon, ``2^-52`` (the unit roundoff is half of it).
EPS = 2.0 ** -52
#: Smallest positive normal double: the absolute slack added to library functions near zero.
TINY = np.finfo(float).tiny
#: Largest finite double.
MAX = np.finfo(float).max


def round_down(x):
    """The next double below ``x`` (elementwise): a lower bound of any exact value that rounds to ``x``."""
    return np.nextafter(x, -np.inf)


def round_up(x):
    """The next double above ``x`` (elementwise): an upper bound of any exact value that rounds to ``x``."""
    return np.nextafter(x, np.inf)


def lib_lo(v):
    """A lower bound of the exact value of a libm result ``v`` (<= 1 ulp off): 4 ulps and the smallest normal
    below it; an overflow (``+inf``) stands for a value above the largest double, which is its lower bound."""
    with np.errstate(invalid="ignore", over="ignore"):
        w = v - 4.0 * np.abs(np.spacing(v)) - TINY
    return np.where(np.isfinite(v), w, np.where(v > 0, MAX, -np.inf))


def lib_hi(v):
    """An upper bound of the exact value of a libm result ``v`` (see :func:`lib_lo`)."""
    with np.errstate(invalid="ignore", over="ignore"):
        w = v + 4.0 * np.abs(np.spacing(v)) + TINY
    return np.where(np.isfinite(v), w, np.where(v < 0, -MAX, np.inf))

"""One validation layer for every public entry of the kernel.

Each helper takes the raw argument and its *name*, and returns a clean value or raises a
:mod:`cagd_wb.errors` exception whose message starts with that name and says what is wrong:
``points: row 1 has 1 coordinate, row 0 has 2``. Nothing here is clever; what matters is that the
same input gets the same answer everywhere.

- :func:`as_array`, :func:`as_points`, :func:`as_weights`: real, finite float arrays of a given shape.
- :func:`as_params`: finite parameters (scalar or array), with a scalar flag.
- :func:`as_real`: one finite real number (bounds on it optional); :func:`as_interval`: a pair a < b.
- :func:`as_order`, :func:`as_count`: non-negative / bounded integers (derivative orders, degrees,
  sample counts); floats that are whole numbers are accepted, ``1.5``, ``True`` and ``-1`` are not.
- :func:`as_tolerance`: a finite tolerance ``> 0``, optionally above a certifiable floor.
- :func:`check_budget`: refuse an allocation or a work count above a documented limit *before* doing it.
"""
import math
import numbers

import numpy as np

from cagd_wb.errors import (DegreeError, DomainError, GeometryError, ResourceError, ToleranceError)

#: Largest array the kernel allocates for one result (bytes). Above it the caller gets a
#: :class:`ResourceError` that says how much was asked for; chunk the work or lower the count.
MAX_BYTES = 2 * 1024 ** 3

#: Largest polynomial degree the kernel accepts. Bernstein conversions lose all digits far below this
#: (binomials overflow double at n = 1030), and every algorithm here is at least O(n^2) in it.
MAX_DEGREE = 1000


def _real_array(x, name):
    """``x`` as a float array, refusing None, strings, objects, ragged lists and complex numbers."""
    if x is None:
        raise GeometryError(f"{name}: got None, expected numbers")
    if isinstance(x, (str, bytes)):
        raise GeometryError(f"{name}: got a string {x[:20]!r}, expected numbers")
    try:
        a = np.asarray(x)
    except ValueError:  # numpy >= 1.24 refuses ragged nested sequences
        a = None
    if a is None or a.dtype == object:
        raise GeometryError(f"{name}: {_ragged_detail(x)}")
    if np.iscomplexobj(a):
        raise GeometryError(f"{name}: complex values are not allowed")
    if a.dtype.kind not in "biuf":
        raise GeometryError(f"{name}: expected numbers, got {a.dtype.kind!r} data ({a.dtype})")
    return a.astype(float, copy=False)


def _ragged_detail(x):
    """Say which row of a nested sequence has another length (or is not a number)."""
    try:
        rows = list(x)
    except TypeError:
        return f"expected numbers, got {type(x).__name__}"
    lengths = []
    for i, r in enumerate(rows):
        if r is None or isinstance(r, (str, bytes)):
            return f"row {i} is {r!r}, expected numbers"
        try:
            lengths.append(len(r))
        except TypeError:
            lengths.append(None)
    for i, n in enumerate(lengths):
        if n != lengths[0]:
            def count(m):
                return "a number" if m is None else f"{m} coordinate{'s' if m != 1 else ''}"
            return f"ragged input: row {i} has {count(n)}, row 0 has {count(lengths[0])}"
    return "expected a rectangular array of numbers"


def _first_bad(mask):
    idx = np.argwhere(mask)[0]
    return int(idx[0]) if idx.size == 1 else tuple(int(i) for i in idx)


def as_array(x, name, ndim=None, finite=True):
    """A real float array (optionally of ``ndim`` dimensions) with only finite entries."""
    a = _real_array(x, name)
    if ndim is not None and a.ndim != ndim:
        raise GeometryError(f"{name}: expected {ndim} dimension{'s' if ndim != 1 else ''}, got shape {a.shape}")
    if finite and a.size and not np.all(np.isfinite(a)):
        bad = ~np.isfinite(a)
        raise GeometryError(f"{name}: non-finite value {a[bad].ravel()[0]} at index {_first_bad(bad)}")
    return a


def as_points(points, name="points", min_rows=1, dim=None):
    """Control points: a finite ``(n+1, dim)`` array with at least ``min_rows`` rows."""
    p = _real_array(points, name)
    if p.ndim != 2 or p.shape[0] < min_rows or p.shape[1] < 1:
        raise GeometryError(f"{name}: must have shape (n+1, dim) with at least {min_rows} row"
                            f"{'s' if min_rows != 1 else ''}, got {p.shape}")
    if dim is not None and p.shape[1] not in np.atleast_1d(dim):
        raise GeometryError(f"{name}: points must have {dim} coordinates, got {p.shape[1]}")
    bad = ~np.isfinite(p)
    if bad.any():
        raise GeometryError(f"{name}: non-finite coordinate at row {_first_bad(bad.any(axis=1))}")
    return p


def as_weights(weights, count, name="weights"):
    """Positive finite weights of shape ``(count,)`` (or ``count`` a shape tuple)."""
    shape = (count,) if isinstance(count, numbers.Integral) else tuple(count)
    w = _real_array(weights, name)
    if w.shape != shape:
        raise GeometryError(f"{name}: must have shape {shape}, got {w.shape}")
    bad = ~np.isfinite(w)
    if bad.any():
        raise GeometryError(f"{name}: weight {_first_bad(bad)} is not finite")
    if np.any(w <= 0):
        i = _first_bad(w <= 0)
        raise GeometryError(f"{name}: weight {i} is {w[i]:g}; weights must be > 0")
    return w


def as_params(t, name="t"):
    """Finite parameters: ``(array of ndim >= 1, was_scalar)``."""
    a = _real_array(t, name)
    # min and max propagate NaN and keep inf: two reductions, no boolean array as large as t (issue 14, memory)
    if a.size and not (np.isfinite(a.min()) and np.isfinite(a.max())):
        raise DomainError(f"{name}: parameter {a[~np.isfinite(a)].ravel()[0]} is not finite")
    return np.atleast_1d(a), a.ndim == 0


def _float_of(x, name, error, wanted):
    """``float(x)`` for a real number (not a bool, string or complex); otherwise ``error`` saying ``wanted``."""
    if isinstance(x, (bool, np.bool_)) or x is None or isinstance(x, (str, bytes, complex)):
        raise error(f"{name}: {wanted}, got {x!r}")
    try:
        return float(x)
    except (TypeError, ValueError):
        raise error(f"{name}: {wanted}, got {type(x).__name__}") from None


def as_real(x, name, lo=None, hi=None, error=GeometryError):
    """One finite real number, optionally in ``[lo, hi]``."""
    v = _float_of(x, name, error, "expected a real number")
    if not math.isfinite(v):
        raise error(f"{name}: must be finite, got {v}")
    if lo is not None and v < lo:
        raise error(f"{name}: must be >= {lo:g}, got {v:g}")
    if hi is not None and v > hi:
        raise error(f"{name}: must be <= {hi:g}, got {v:g}")
    return v


def as_interval(pair, name, error=DomainError):
    """A parameter interval ``(a, b)`` of finite real numbers with ``a < b``."""
    try:
        a, b = pair
    except (TypeError, ValueError):
        raise error(f"{name}: expected a pair (a, b), got {pair!r}") from None
    a, b = as_real(a, name, error=error), as_real(b, name, error=error)
    if not a < b:
        raise error(f"{name}: parameter interval must satisfy a < b, got [{a:g}, {b:g}]")
    return a, b


def as_count(n, name, minimum=0, maximum=None, error=GeometryError):
    """An integer in ``[minimum, maximum]``: a count, an order, a degree, a multiplicity."""
    if isinstance(n, (bool, np.bool_)) or n is None:
        raise error(f"{name}: expected an integer, got {n!r}")
    if isinstance(n, numbers.Integral):
        v = int(n)
    elif isinstance(n, numbers.Real) and math.isfinite(float(n)) and float(n).is_integer():
        v = int(n)
    else:
        raise error(f"{name}: expected an integer, got {n!r}")
    if v < minimum:
        raise error(f"{name}: must be >= {minimum}, got {v}")
    if maximum is not None and v > maximum:
        raise error(f"{name}: must be <= {maximum}, got {v}")
    return v


def as_order(k, name="k", maximum=None):
    """A derivative order or repetition count ``>= 0``."""
    return as_count(k, name, 0, maximum, error=DegreeError)


def as_degree(n, name="degree", minimum=0, maximum=MAX_DEGREE):
    """A polynomial degree in ``[minimum, MAX_DEGREE]``."""
    return as_count(n, name, minimum, maximum, error=DegreeError)


def as_tolerance(tol, name="tol", floor=None, why=None):
    """A finite tolerance ``> 0``; with ``floor`` (what double precision can certify), ``tol >= floor``."""
    t = _float_of(tol, name, ToleranceError, "must be a positive number")
    if not math.isfinite(t) or t <= 0:
        raise ToleranceError(f"{name}: must be a finite number > 0, got {t}")
    if floor is not None and t < floor:
        reason = f" ({why})" if why else ""
        raise ToleranceError(f"{name}: {t:.3g} is below what double precision can certify here{reason}; "
                             f"use {name} >= {floor:.2g}")
    return t


def check_budget(amount, limit, what, unit="bytes"):
    """Raise :class:`ResourceError` when ``amount`` (bytes or work units) exceeds ``limit``, before any work."""
    if amount > limit:
        if unit == "bytes":
            raise ResourceError(f"{what}: needs {_size(amount)}, above the limit of {_size(limit)}")
        raise ResourceError(f"{what}: needs {amount:.3g} {unit}, above the limit of {limit:.3g}")
    return amount


def check_array_size(shape, what, itemsize=8, limit=MAX_BYTES):
    """Refuse to allocate an array of ``shape`` (float64 by default) above ``limit`` bytes."""
    n = 1
    for s in shape:
        n *= int(s)
    return check_budget(n * itemsize, limit, what)


def _size(nbytes):
    for unit in ("bytes", "KiB", "MiB", "GiB", "TiB"):
        if nbytes < 1024 or unit == "TiB":
            return f"{nbytes:.3g} {unit}" if unit != "bytes" else f"{int(nbytes)} bytes"
        nbytes /= 1024
    return f"{nbytes:.3g} TiB"


def freeze(*arrays):
    """Make each array (``None`` skipped) read-only: the immutable values of ``core`` hand out their arrays."""
    for a in arrays:
        if a is not None:
            a.flags.writeable = False

"""Curve-line intersection (§9.5): the roots of the line's equation along the curve.

Public names: :func:`intersect_line`.
"""
import numpy as np

from cagd_wb.core.intersect.curves import as_curve
from cagd_wb.core.roots import bernstein_roots
from cagd_wb.core.validate import as_array
from cagd_wb.errors import GeometryError

__all__ = ["intersect_line"]


def _line_coefficients(line):
    """``(a, b, c)`` with ``a^2 + b^2 = 1`` of a line given as ``(a, b, c)`` or two points."""
    arr = as_array(line, "line")
    if arr.shape == (2, 2):
        p0, p1 = arr
        d = p1 - p0
        if not np.any(d):
            raise GeometryError("the two points defining the line coincide")
        abc = np.array([-d[1], d[0], d[1] * p0[0] - d[0] * p0[1]])
    elif arr.shape == (3,):
        abc = arr
        if not np.any(abc[:2]):
            raise GeometryError("line (a, b, c) needs (a, b) != (0, 0)")
    else:
        raise GeometryError(f"a line is (a, b, c) or two points, got shape {arr.shape}")
    return abc / np.hypot(abc[0], abc[1])


def intersect_line(curve, line, multiplicities=False):
    """Parameters where a (rational) Bézier or B-spline curve meets the line ``a x + b y + c = 0`` (§9.5).

    ``line`` is ``(a, b, c)`` or two points ``((x0, y0), (x1, y1))``. The roots of ``f_i = w_i (a x_i + b y_i + c)``
    (ch. 9) are the parameters; a curve lying on the line raises :class:`GeometryError`.
    """
    abc = _line_coefficients(line)
    roots, mults = [], []
    for h, a0, a1, _ in as_curve(curve, "curve"):
        f = h @ abc  # w_i (a x_i + b y_i + c)
        if np.all(np.abs(f) <= 1e-14 * max(1.0, np.abs(h).max())):
            raise GeometryError("the curve lies on the line: every parameter is an intersection")
        r, m = bernstein_roots(f, multiplicities=True)
        roots += list(a0 + (a1 - a0) * r)
        mults += list(m)
    roots, mults = np.array(roots), np.array(mults, dtype=int)
    if roots.size:
        order = np.argsort(roots)
        roots, mults = roots[order], mults[order]
        keep = np.concatenate([[True], np.diff(roots) > 1e-12 * max(1.0, np.abs(roots).max())])
        roots, mults = roots[keep], mults[keep]
    return (roots, mults) if multiplicities else roots

"""Offsets of wires (chains of planar curves) with arc, miter or extension joins at their corners.

Public: :func:`offset_wire`, :data:`JOINS`.
"""
import math

import numpy as np

from cagd_wb.core.bezier import BezierCurve, circle_arcs
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.offset.base import as_2d, as_bspline, check_tol, domain_of, lift_bspline, planar
from cagd_wb.core.offset.curve import OffsetCurve
from cagd_wb.core.offset.loops import erased_by_offset
from cagd_wb.core.offset.trim import trim_chain
from cagd_wb.core.validate import as_real
from cagd_wb.errors import GeometryError

JOINS = ("arc", "miter", "extension")


def _line(p, q, degree=1):
    return BSplineCurve(1, [0.0, 0.0, 1.0, 1.0], np.array([p, q], dtype=float))


def offset_wire(curves, distance, tol, join="arc", closed=None):
    """Offset a chain of planar curves (end of each = start of the next) with joins at its corners.

    Each curve is offset by :meth:`OffsetCurve.approximate`; where consecutive offsets leave a gap (the
    corner turns away from the offset side) the gap is closed by ``join``: ``"arc"`` a circular arc of
    radius |d| about the corner (rational quadratic, §2.12), ``"miter"`` the two end tangents extended
    until they meet (a sharp corner; ``"extension"`` when they are nearly parallel), ``"extension"`` the end
    tangents extended by |d| and joined by a straight segment (a clipped miter). Overlaps at the other
    corners, local loops and global self-intersections are then trimmed as in :meth:`OffsetCurve.trimmed`.
    Returns the list of trimmed B-spline pieces (offset pieces and joins) in chain order.
    """
    tol = check_tol(tol)
    if isinstance(curves, (BezierCurve, BSplineCurve)):
        curves = [curves]
    if join not in JOINS:
        raise GeometryError(f"unknown join {join!r}; use one of {', '.join(JOINS)}")
    if not curves:
        raise GeometryError("offset_wire needs at least one curve")
    flat = [planar(c) for c in curves]
    z = flat[0][1]
    bases = [f[0] for f in flat]
    d = as_real(distance, "distance")
    scale = max(1.0, max(np.abs(b.points).max() for b in bases))
    ends = [(b.evaluate(domain_of(b)[0]), b.evaluate(domain_of(b)[1])) for b in bases]
    for i in range(len(bases) - 1):
        if np.linalg.norm(ends[i][1] - ends[i + 1][0]) > 1e-7 * scale:
            raise GeometryError(f"curve {i + 1} does not start where curve {i} ends (gap "
                                f"{np.linalg.norm(ends[i][1] - ends[i + 1][0]):.3g}); "
                                "orient the wire's curves in order")
    if closed is None:
        closed = bool(np.linalg.norm(ends[-1][1] - ends[0][0]) <= 1e-7 * scale)
    if d == 0.0:
        return [lift_bspline(as_bspline(b), z) for b in bases]
    if closed and erased_by_offset(bases, d) is not None:
        return []   # an inward offset beyond the inradius: nothing is left
    offs = [as_2d(OffsetCurve(b, d).approximate(0.5 * tol)[0]) for b in bases]
    elements = []
    count = len(bases)
    for i in range(count):
        elements.append(offs[i])
        if i == count - 1 and not closed:
            break
        j = (i + 1) % count
        b1, b2 = bases[i], bases[j]
        corner = b1.evaluate(domain_of(b1)[1])
        t1 = b1.derivative(domain_of(b1)[1])
        t2 = b2.derivative(domain_of(b2)[0])
        t1, t2 = t1 / np.linalg.norm(t1), t2 / np.linalg.norm(t2)
        e1 = offs[i].evaluate(offs[i].domain[1])
        s2 = offs[j].evaluate(offs[j].domain[0])
        if np.linalg.norm(e1 - s2) <= 1e-9 * scale:
            continue
        turn = t1[0] * t2[1] - t1[1] * t2[0]
        if d * turn <= 0 and np.dot(t1, t2) > -0.999999:
            continue  # the offsets overlap at this corner: trimming cuts them at their crossing
        elements.extend(_join_elements(join, corner, e1, s2, t1, t2, abs(d)))
    return trim_chain(elements, bases, abs(d), tol, z, closed=closed)


def _join_elements(join, corner, e1, s2, t1, t2, r):
    if join == "arc":
        a0 = math.atan2(*(e1 - corner)[::-1])
        a1 = math.atan2(*(s2 - corner)[::-1])
        sweep = (a1 - a0 + math.pi) % (2 * math.pi) - math.pi
        if abs(sweep) >= math.pi - 1e-12:
            sweep = math.copysign(math.pi, -(t1[0] * t2[1] - t1[1] * t2[0]) or 1.0)
        arcs = circle_arcs(corner, r, a0, a0 + sweep)
        return [BSplineCurve.from_bezier(a) for a in arcs]
    if join == "miter":
        mat = np.array([t1, -t2]).T
        if abs(np.linalg.det(mat)) > 1e-3:
            s, _ = np.linalg.solve(mat, s2 - e1)
            if s > 0:
                m = e1 + s * t1
                return [_line(e1, m), _line(m, s2)]
    x1, x2 = e1 + r * t1, s2 - r * t2
    return [_line(e1, x1), _line(x1, x2), _line(x2, s2)]

"""Offset curves of planar curves (seed ch. 8): exact offsets, cusps, certified approximation, trimming.

``OffsetCurve(base, distance)`` is the exact offset (8.2)

    O(t) = P(t) + d (y'(t), -x'(t)) / sqrt(x'(t)^2 + y'(t)^2)

of a planar polynomial or rational Bézier curve or B-spline curve ``P``. A positive distance lies on the
right of the direction of travel, the seed's sign and OCC's ``Part.OffsetCurve(curve, d, Vector(0, 0, 1))``.
Curves in 3-D are accepted when they lie in a plane ``z = const`` (the result keeps that z).

With the signed curvature ``kappa = (x'y'' - y'x'') / |P'|^3`` (positive turning left) the Frenet formulas
give ``O' = P' (1 + d kappa)``: the offset runs parallel to the base where ``1 + d kappa > 0`` and backwards
between two cusps, where the radius of curvature on the offset side is smaller than ``|d|`` (§8, fig. 8.2).

- :meth:`OffsetCurve.cusps` solves ``1 + d kappa = 0``. That equation holds a square root; squared it is the
  Bernstein polynomial ``f = d^2 K^2 - (D.D)^3`` (degree 6n-6 for a polynomial piece of degree n, with
  ``D = P'`` and ``K = x'y'' - y'x''``; degree 12n-6 for a rational piece with ``D = H'w - Hw'`` and
  ``K = w^3 det(H, H', H'')``), whose roots with ``d K < 0`` are the cusps. The roots come from the
  Bernstein root finder (ch. 9) and are polished by Newton's method on ``f`` (simple roots: the other factor
  ``d K + |D|^3`` is ``2 d K != 0`` there).
- :meth:`OffsetCurve.approximate` fits a B-spline of any degree >= 2 by least squares with knots equidistributed
  by ``|O^(p+1)|^(1/(p+1))``, broken at cusps (C0, the cusp point exact) and with span boundaries at
  inflections and at the base's knots, and proves its distance from the exact offset with interval
  arithmetic (ch. 12) with outward rounding: for every parameter box ``[t]`` with centre m,
  ``E([t]) ⊂ E(m) + (O'([t]) - A'([t])) ([t] - m)`` (the mean value form), where ``O'`` is enclosed from
  interval Bernstein bounds of ``P'`` and ``P''`` (ch. 12, (12.69)), intersected with the second-order
  form ``E(m) + E'(m) ([t] - m) + E''([t]) ([t] - m)^2 / 2`` (``O''`` through ``P'''`` as well), and the
  boxes are bisected until the bound is certified (each round bounds the boxes of all spans in one pass).
  The bound returned is a proven upper bound of ``max_t |A(t) - O(t)|`` for the exact mathematical curves
  (the B-spline with its stored floating-point poles).
- :meth:`OffsetCurve.trimmed` removes local loops (between cusps) and global self-intersections: the
  approximant is split at its crossings (found by :mod:`cagd_wb.core.intersect`) and a piece is kept when its
  points lie at distance ``|d|`` (not closer) from the base curve; it returns ``(pieces, bound)``.

Wires with corners are offset by :func:`offset_wire` with arc, miter or extension joins.

Modules (one step a module; the names below are re-exported here):

- :mod:`.curve`: :class:`OffsetCurve` (the exact offset, cusps, inflections, gouging, the band protocol);
- :mod:`.fit`: the least-squares approximation (:data:`MAX_SPANS`, :data:`MAX_FIT_DEGREE`);
- :mod:`.certify`: its proven bound (mean value and second-order forms on parameter boxes);
- :mod:`.trim`: :func:`chain_crossings` and the trimming of a chain;
- :mod:`.wire`: :func:`offset_wire` with :data:`JOINS`;
- helpers: :mod:`.base` (the low-level API: base pieces, curve helpers, :func:`subcurve`),
  :mod:`.series` (interval Taylor series), :mod:`.distance`
  (:func:`distance_to_curve`, :func:`distances_to_curve`), :mod:`.loops` (:func:`loop_inradius`,
  :func:`erased_by_offset`).
"""
from cagd_wb.core.offset.base import subcurve
from cagd_wb.core.offset.curve import MIN_REL_TOL, OffsetCurve
from cagd_wb.core.offset.distance import distance_to_curve, distances_to_curve
from cagd_wb.core.offset.fit import MAX_FIT_DEGREE, MAX_SPANS
from cagd_wb.core.offset.loops import erased_by_offset, loop_inradius
from cagd_wb.core.offset.trim import chain_crossings
from cagd_wb.core.offset.wire import JOINS, offset_wire

__all__ = ["OffsetCurve", "offset_wire", "JOINS", "chain_crossings", "subcurve", "distance_to_curve",
           "distances_to_curve", "loop_inradius", "erased_by_offset", "MIN_REL_TOL", "MAX_SPANS", "MAX_FIT_DEGREE"]

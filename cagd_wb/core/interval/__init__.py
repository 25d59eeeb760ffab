"""Interval arithmetic with outward rounding, interval Bézier curves, interval polynomial approximants and certified
tolerance bands (seed ch. 12 and ch. 13). See ``docs/interval.md``.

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

Modules (each imports only those above it)
------------------------------------------
- :mod:`.rounding`: :func:`round_down`, :func:`round_up`, ``EPS``, the libm margins.
- :mod:`.arith`: :class:`Interval` (12.1)-(12.5), centered form (12.21)-(12.24); :class:`FastInterval`, the
  unchecked variant for inner loops; :func:`interval_const`, :func:`iv_pi`, :func:`iv_e`, :func:`stack`.
- :mod:`.bernstein`: the low-level API (as dhermes/bezier's ``hazmat``): interval basis, de Casteljau,
  elevation, hodograph, products and evaluation on interval coefficients, trusting their input.
- :mod:`.bezier`: :class:`IntervalBezier` (12.15), evaluation (12.25)-(12.29), subdivision (12.19)-(12.20),
  width (12.10), envelope (§12.2.4), containment.
- :mod:`.approximants`: :func:`hermite_boxes` / :func:`hermite_interval` (12.46)-(12.52) with
  :func:`linear_interval` (12.59) and :func:`hermite_quartic` (12.63), :func:`lagrange_interval` (12.42)/(12.43),
  :func:`bernstein_derivative_bounds` (12.69).
- :mod:`.providers`: rigorous derivative enclosures of curves (:class:`Spans`, :class:`Arc`,
  :class:`LineProvider`, :class:`CallableCurve`, :func:`provider_for`).
- :mod:`.spline`: :class:`IntervalSpline`, the certified band.
- :mod:`.band`: :func:`approximate` (§12.4) in named steps, :func:`certifiable_tol`.

FreeCAD edges and Part curves enter through the OCC bridge, :func:`cagd_wb.occ.interval_edges.approximate`.
"""
from cagd_wb.core.interval.approximants import (bernstein_derivative_bounds, hermite_boxes, hermite_interval,
                                                hermite_quartic, lagrange_interval, linear_interval)
from cagd_wb.core.interval.arith import FastInterval, Interval, interval_const, iv, iv_e, iv_pi, stack, stack_cols
from cagd_wb.core.interval.band import MAX_PIECES, MIN_REL_TOL, PAD, approximate, certifiable_tol
from cagd_wb.core.interval.bernstein import eval_rounding, interval_basis
from cagd_wb.core.interval.bezier import IntervalBezier, close_envelope, close_polygons
from cagd_wb.core.interval.providers import Arc, CallableCurve, LineProvider, Spans, provider_for
from cagd_wb.core.interval.rounding import round_down, round_up
from cagd_wb.core.interval.spline import IntervalSpline

__all__ = ["Interval", "FastInterval", "IntervalBezier", "IntervalSpline", "approximate", "certifiable_tol",
           "bernstein_derivative_bounds", "hermite_boxes", "hermite_interval", "hermite_quartic", "lagrange_interval",
           "linear_interval", "interval_const", "iv", "iv_e", "iv_pi", "stack", "stack_cols", "eval_rounding",
           "interval_basis", "close_envelope", "close_polygons", "Arc", "CallableCurve", "LineProvider", "Spans",
           "provider_for", "round_down", "round_up", "MAX_PIECES", "MIN_REL_TOL", "PAD"]

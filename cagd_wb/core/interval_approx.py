"""Certified interval splines around curves (seed §12.4): the former module, kept so that its imports keep working.

The code lives in the package :mod:`cagd_wb.core.interval`: :func:`approximate` and :func:`certifiable_tol` in
:mod:`cagd_wb.core.interval.band` (the method, the curve protocol and the named constants are documented there),
:class:`IntervalSpline` in :mod:`cagd_wb.core.interval.spline`, the curve providers (:class:`Arc`,
:class:`CallableCurve`, :class:`Spans`, :class:`LineProvider`, :func:`provider_for`) in
:mod:`cagd_wb.core.interval.providers`. FreeCAD edges are no longer dispatched here: use
:func:`cagd_wb.occ.interval_edges.approximate`. New code imports from :mod:`cagd_wb.core.interval`.
"""
from cagd_wb.core.interval.band import MAX_PIECES, MIN_REL_TOL, PAD, approximate, certifiable_tol
from cagd_wb.core.interval.providers import Arc, CallableCurve, LineProvider, Spans, provider_for
from cagd_wb.core.interval.spline import IntervalSpline

__all__ = ["approximate", "certifiable_tol", "IntervalSpline", "Arc", "CallableCurve", "Spans", "LineProvider",
           "provider_for", "MAX_PIECES", "MIN_REL_TOL", "PAD"]

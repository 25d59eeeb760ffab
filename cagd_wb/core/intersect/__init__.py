"""Planar curve intersection (seed ch. 7, §9.5, ch. 17): Bézier clipping and its three rivals.

``intersect(c1, c2, method="clip")`` returns the parameter pairs ``(s, t)`` with ``c1(s) = c2(t)``, sorted by s,
for polynomial and rational Bézier curves and B-spline curves (through Bézier extraction, §6.3; parameters are
mapped back to the B-spline's). Methods (the four of §7.4 and Table 7.1):

- ``"clip"``: Bézier clipping with fat lines (§7.7), :mod:`.clip`; vectorized over every live pair of
  sub-curves. Its batch form for many pairs at once is :func:`intersect_batch` (:mod:`.batch`).
- ``"subdivision"``: Bézier subdivision (§7.5), :mod:`.subdivision`.
- ``"interval"``: interval subdivision (§7.6), :mod:`.interval_method`.
- ``"implicit"``: implicitization in Bézier form (§17.6) of the first curve (degree <= 5, §7.4),
  :mod:`.implicit`.

Every candidate is polished by Newton's method on the curves themselves (:mod:`.newton`); a tangency is
reported once with its order of contact (:mod:`.contact`); coincident pieces are found first (:func:`overlaps`,
:mod:`.overlaps`); crossings are polished with the compensated residual to within a few ULP (:mod:`.exact`);
bit-equal exact points (:func:`exact_points`) are answers as they are. The order of work is in
:mod:`.pipeline`. Curve-line intersection is §9.5 (:func:`intersect_line`), self-intersections
:func:`self_intersections`. Every loop has a bound on work and raises ConvergenceError.

The engines share one stacked array layout ``(coordinate, control point, curve)``: :mod:`.layout` is the
package's low-level API (de Casteljau, halves, segments, evaluation, the fan clip, hodograph cones).
This module holds only the public API, re-exported from the modules.
"""
from cagd_wb.core.intersect.batch import CONE_LIMIT, MONOTONE_DEGREE, intersect_batch
from cagd_wb.core.intersect.clip import CONTACT_GAP, CONTACT_WIDTH, MAX_ROUNDS, MAX_TASKS, PTOL
from cagd_wb.core.intersect.curves import MAX_INTERSECT_DEGREE, exact_points
from cagd_wb.core.intersect.implicit import implicit_matrix_forms
from cagd_wb.core.intersect.line import intersect_line
from cagd_wb.core.intersect.newton import TANGENT_TOL
from cagd_wb.core.intersect.overlaps import overlaps
from cagd_wb.core.intersect.pipeline import CLIP_CHUNK, METHODS, SNAP_WIDTH, Intersections, intersect, intersections
from cagd_wb.core.intersect.self_intersect import self_intersections
from cagd_wb.core.roots import bernstein_roots

__all__ = ["intersect", "intersections", "overlaps", "bernstein_roots", "intersect_line", "self_intersections",
           "intersect_batch", "Intersections", "METHODS", "MAX_TASKS", "MAX_INTERSECT_DEGREE", "exact_points",
           "implicit_matrix_forms", "MAX_ROUNDS", "PTOL", "TANGENT_TOL", "CONTACT_WIDTH", "CONTACT_GAP",
           "CLIP_CHUNK", "SNAP_WIDTH", "CONE_LIMIT", "MONOTONE_DEGREE"]

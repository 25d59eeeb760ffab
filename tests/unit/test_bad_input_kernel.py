"""Bad input to the curve/surface kernel (issue 11): every public entry answers with a cagd_wb.errors exception
that names the argument, in bounded time. Each row: (id, callable, exception class, regex the message must match).

The regex starts with the argument's name as the validation layer (`cagd_wb.core.validate`) writes it:
``"<name>: <problem>"``.
"""
import numpy as np
import pytest

from cagd_wb.core import bernstein as bn
from cagd_wb.core import bezier as bz
from cagd_wb.core import bspline as bs
from cagd_wb.core import ph
from cagd_wb.core import rational
from cagd_wb.core import roots
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface
from cagd_wb.errors import (ConvergenceError, DegreeError, DomainError, GeometryError, KnotVectorError,
                            ResourceError, ToleranceError)

NAN, INF = float("nan"), float("inf")
CUBIC = BezierCurve([[0, 0], [1, 2], [3, -1], [4, 1]])
RATIONAL = BezierCurve([[0, 0], [1, 2], [3, -1], [4, 1]], [1, 2, 0.5, 1])
PARABOLA = BezierCurve([[0, 0], [1, 2], [2, 0]])
SPLINE = BSplineCurve(3, [0, 0, 0, 0, 0.5, 1, 1, 1, 1], [[0, 0], [1, 2], [2, -1], [3, 1], [4, 0]])
KNOTS = [0, 0, 0, 0, 1, 1, 1, 1]
SURF = BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], np.arange(12.0).reshape(2, 2, 3))
PATCH = BezierSurface(np.arange(12.0).reshape(2, 2, 3))
PH = ph.PHQuintic([0, 0], [1 + 0.5j, 0.3 - 1j, 1.2 + 0.2j])

CASES = [
    # --- the examples of issue 11 ------------------------------------------------------------------
    ("bezier ragged", lambda: BezierCurve([[0, 0], [1], [2, 0]]), GeometryError, r"points: ragged input: row 1"),
    ("derivative k=-1", lambda: CUBIC.derivative(0.5, k=-1), DegreeError, r"k: must be >= 0"),
    ("elevate 1.5", lambda: CUBIC.elevate(1.5), DegreeError, r"r: expected an integer"),
    ("insert_knot r=-1", lambda: SPLINE.insert_knot(0.3, -1), KnotVectorError, r"r: must be >= 0"),
    ("elevate 1e6", lambda: CUBIC.elevate(10 ** 6), DegreeError, r"r: must be <= 997"),
    ("spline elevate 1e6", lambda: SPLINE.elevate(10 ** 6), DegreeError, r"r: must be <= 997"),
    ("spline elevate over budget", lambda: SPLINE.elevate(40), ResourceError, r"r: elevating by 40"),
    ("arc_length tol nan", lambda: CUBIC.arc_length(tol=NAN), ToleranceError, r"tol: must be a finite number"),
    ("arc_length tol -1", lambda: CUBIC.arc_length(tol=-1), ToleranceError, r"tol: must be a finite number"),
    ("arc_length tol floor", lambda: CUBIC.arc_length(tol=1e-17), ToleranceError, r"tol: .*use tol >= 3\.6e-15"),
    ("roots degree 2000", lambda: roots.bernstein_roots(np.ones(2001) - np.arange(2001) % 2 * 2), DegreeError,
     r"coeffs: degree 2000 is above ROOT_MAX_DEGREE = 256"),
    # --- BezierCurve ---------------------------------------------------------------------------------
    ("bezier None", lambda: BezierCurve(None), GeometryError, r"points: got None"),
    ("bezier string", lambda: BezierCurve("abc"), GeometryError, r"points: got a string"),
    ("bezier complex", lambda: BezierCurve([[1j, 0], [1, 1]]), GeometryError, r"points: complex"),
    ("bezier object", lambda: BezierCurve([[0, 0], [None, 1]]), GeometryError, r"points:"),
    ("bezier one point", lambda: BezierCurve([[0, 0]]), GeometryError, r"points: .*at least 2"),
    ("bezier nan", lambda: BezierCurve([[0, 0], [NAN, 1]]), GeometryError, r"points: non-finite"),
    ("bezier above MAX_DEGREE", lambda: BezierCurve(np.zeros((1002, 2))), DegreeError, r"points: degree 1001"),
    ("bezier weights shape", lambda: BezierCurve([[0, 0], [1, 1]], [1, 1, 1]), GeometryError, r"weights: must have"),
    ("bezier weights negative", lambda: BezierCurve([[0, 0], [1, 1]], [1, -1]), GeometryError, r"weights: weight 1"),
    ("bezier weights nan", lambda: BezierCurve([[0, 0], [1, 1]], [1, NAN]), GeometryError, r"weights: weight 1"),
    ("bezier interval empty", lambda: BezierCurve([[0, 0], [1, 1]], interval=(1, 1)), DomainError, r"interval:"),
    ("bezier interval nan", lambda: BezierCurve([[0, 0], [1, 1]], interval=(0, NAN)), DomainError, r"interval:"),
    ("bezier interval scalar", lambda: BezierCurve([[0, 0], [1, 1]], interval=3), DomainError, r"interval:"),
    ("evaluate nan", lambda: CUBIC.evaluate(NAN), DomainError, r"t: parameter nan is not finite"),
    ("evaluate inf extrapolate", lambda: CUBIC.evaluate(INF, extrapolate=True), DomainError, r"t: parameter inf"),
    ("evaluate string", lambda: CUBIC.evaluate("x"), GeometryError, r"t: got a string"),
    ("evaluate outside", lambda: CUBIC.evaluate(1.5), DomainError, r"t: parameter 1.5 is outside"),
    ("derivatives k=0.5", lambda: CUBIC.derivatives(0.5, k=0.5), DegreeError, r"k: expected an integer"),
    ("derivatives k=True", lambda: CUBIC.derivatives(0.5, k=True), DegreeError, r"k: expected an integer"),
    ("derivatives k memory", lambda: CUBIC.derivatives(0.5, k=10 ** 9), ResourceError, r"derivatives: needs"),
    ("rational derivative k big", lambda: RATIONAL.derivative(0.5, k=10 ** 7), DegreeError, r"k: must be <= 1000"),
    ("subdivide nan", lambda: CUBIC.subdivide(NAN), DomainError, r"t: must be finite"),
    ("subdivide at end", lambda: CUBIC.subdivide(1.0), DomainError, r"end parameter"),
    ("split unsorted", lambda: CUBIC.split([0.6, 0.3]), DomainError, r"ts: split parameters"),
    ("segment reversed", lambda: CUBIC.segment(0.7, 0.2), DomainError, r"b: parameter interval"),
    ("segment nan", lambda: CUBIC.segment(0.2, NAN), DomainError, r"b:"),
    ("reduce too far", lambda: CUBIC.reduce(3), DegreeError, r"r: must be <= 2"),
    ("reduce negative", lambda: CUBIC.reduce(-1), DegreeError, r"r: must be >= 0"),
    ("reparametrize empty", lambda: CUBIC.reparametrize(2, 2), DomainError, r"b:"),
    ("rational_reparametrize 0", lambda: CUBIC.rational_reparametrize(0), GeometryError, r"b: .*b > 0"),
    ("rational_reparametrize nan", lambda: CUBIC.rational_reparametrize(NAN), GeometryError, r"b: must be finite"),
    ("rational_reparametrize overflow", lambda: CUBIC.rational_reparametrize(1e200), GeometryError, r"b: the weights"),
    ("transform shape", lambda: CUBIC.transform(np.eye(3)), GeometryError, r"matrix: must have 2 columns"),
    ("transform offset", lambda: CUBIC.transform(np.eye(2), [1, 2, 3]), GeometryError, r"offset: must have shape"),
    ("arc_length a nan", lambda: CUBIC.arc_length(NAN, 1.0), DomainError, r"a: must be finite"),
    ("arc_length b outside", lambda: CUBIC.arc_length(0.0, 2.0), DomainError, r"b: parameter 2 is outside"),
    ("arc_length tol None", lambda: CUBIC.arc_length(tol=None), ToleranceError, r"tol: must be a positive number"),
    ("endpoint_curvature end 2", lambda: CUBIC.endpoint_curvature(2), DomainError, r"end: must be <= 1"),
    ("endpoint_derivatives end -1", lambda: CUBIC.endpoint_derivatives(-1), DomainError, r"end: must be >= 0"),
    ("comb teeth 0", lambda: CUBIC.curvature_comb(teeth=0), GeometryError, r"teeth: must be >= 1"),
    ("comb teeth 1e9", lambda: CUBIC.curvature_comb(teeth=10 ** 9), GeometryError, r"teeth: must be <= 1000000"),
    ("comb teeth 2.5", lambda: CUBIC.curvature_comb(teeth=2.5), GeometryError, r"teeth: expected an integer"),
    ("comb length nan", lambda: CUBIC.curvature_comb(length=NAN), GeometryError, r"length: must be finite"),
    ("curvature nan", lambda: CUBIC.curvature([0.5, NAN]), DomainError, r"t: parameter nan"),
    ("continuity other", lambda: CUBIC.continuity("curve"), GeometryError, r"other: expected a BezierCurve"),
    ("continuity tol", lambda: CUBIC.continuity(CUBIC, tol=-1), ToleranceError, r"tol:"),
    ("from_homogeneous ragged", lambda: BezierCurve.from_homogeneous([[0, 1], [1]]), GeometryError, r"h: ragged"),
    ("circular_arc radius", lambda: bz.circular_arc([0, 0], -1, 0, 1), GeometryError, r"radius: must be > 0"),
    ("circular_arc sweep", lambda: bz.circular_arc([0, 0], 1, 0, 4), GeometryError, r"end: .*\|end - start\|"),
    ("circular_arc nan", lambda: bz.circular_arc([0, 0], 1, NAN, 1), GeometryError, r"start: must be finite"),
    ("circular_arc center", lambda: bz.circular_arc([0, 0, 0], 1, 0, 1), GeometryError, r"center:"),
    ("circle_arcs huge sweep", lambda: bz.circle_arcs([0, 0], 1, 0, 1e12), GeometryError, r"end \(pieces"),
    ("circle_arcs max_sweep", lambda: bz.circle_arcs([0, 0], 1, 0, 1, max_sweep=0), GeometryError, r"max_sweep:"),
    ("adaptive_length tol", lambda: bz.adaptive_length(np.abs, 0, 1, NAN), ToleranceError, r"tol:"),
    ("adaptive_length bound", lambda: bz.adaptive_length(np.abs, 0, INF, 1e-9), GeometryError, r"b: must be finite"),
    ("adaptive_length panels", lambda: bz.adaptive_length(lambda t: np.sin(1e6 * t) + 1, 0, 1, 1e-14, max_panels=8),
     ConvergenceError, r"tol: arc length"),
    ("frenet shape", lambda: bz.frenet([[1.0, 0.0]]), GeometryError, r"ders:"),
    # --- bernstein -----------------------------------------------------------------------------------
    ("basis n=-1", lambda: bn.basis(-1, 0.5), DegreeError, r"n: must be >= 0"),
    ("basis n=2.5", lambda: bn.basis(2.5, 0.5), DegreeError, r"n: expected an integer"),
    ("basis n huge", lambda: bn.basis(10 ** 9, 0.5), DegreeError, r"n: must be <= 1000"),
    ("basis t nan", lambda: bn.basis(3, NAN), DomainError, r"t: parameter nan"),
    ("basis_derivatives k", lambda: bn.basis_derivatives(3, 0.5, -2), DegreeError, r"k: must be >= 0"),
    ("binomials", lambda: bn.binomials(-3), DegreeError, r"n: must be >= 0"),
    ("as_coefficients nan", lambda: bn.as_coefficients([[NAN, 1.0]]), GeometryError, r"coeffs: non-finite"),
    ("de_casteljau ragged", lambda: bn.de_casteljau([[0, 1], [2]], 0.5), GeometryError, r"coeffs: ragged"),
    ("de_casteljau t inf", lambda: bn.de_casteljau([0, 1], INF), DomainError, r"t: parameter inf"),
    ("evaluate complex", lambda: bn.evaluate([1j, 2], 0.5), GeometryError, r"coeffs: complex"),
    ("horner None", lambda: bn.horner(None, 0.5), GeometryError, r"coeffs: got None"),
    ("subdivide t nan", lambda: bn.subdivide([0, 1, 2], NAN), GeometryError, r"t: must be finite"),
    ("subdivide_many order", lambda: bn.subdivide_many([[0, 0], [1, 1]], [0.5, 0.3]), GeometryError, r"ts:"),
    ("segment a nan", lambda: bn.segment([0, 1, 2], NAN, 1), GeometryError, r"a: must be finite"),
    ("blossom count", lambda: bn.blossom([0, 1, 2], [0.5]), DegreeError, r"us: blossom of degree 2"),
    ("blossom nan", lambda: bn.blossom([0, 1, 2], [0.5, NAN]), DomainError, r"us: parameter nan"),
    ("elevation_matrix", lambda: bn.elevation_matrix(3, -1), DegreeError, r"r: must be >= 0"),
    ("elevate r float", lambda: bn.elevate([0, 1], 0.5), DegreeError, r"r: expected an integer"),
    ("elevate r huge", lambda: bn.elevate([0, 1], 10 ** 6), DegreeError, r"r: elevating degree 1 by 1000000"),
    ("reduce_degree", lambda: bn.reduce_degree([0, 1, 2], 3), DegreeError, r"r: cannot reduce degree 2 by 3"),
    ("hodograph k", lambda: bn.hodograph([0, 1, 2], -1), DegreeError, r"k: must be >= 0"),
    ("power_to_bernstein", lambda: bn.power_to_bernstein("12"), GeometryError, r"a: got a string"),
    ("bernstein_to_power", lambda: bn.bernstein_to_power([INF]), GeometryError, r"p: non-finite"),
    ("multiply shapes", lambda: bn.multiply(np.zeros((2, 2)), np.zeros((2, 3))), GeometryError, r"b: shape"),
    ("multiply degree", lambda: bn.multiply(np.zeros(600), np.zeros(600)), DegreeError, r"b: the product"),
    ("integral", lambda: bn.integral([[0, 1], [1]]), GeometryError, r"coeffs: ragged"),
    ("definite_integral", lambda: bn.definite_integral([]), GeometryError, r"coeffs: must have shape"),
    ("product_matrix_entry", lambda: bn.product_matrix_entry(2, 2, 3, 0), GeometryError, r"i: must be <= 2"),
    ("gram_matrix", lambda: bn.gram_matrix(-1, 2), DegreeError, r"m: must be >= 0"),
    ("forward_difference 0", lambda: bn.forward_difference([0, 1], 0), GeometryError, r"steps: must be >= 1"),
    ("forward_difference huge", lambda: bn.forward_difference([0, 1], 10 ** 12), ResourceError,
     r"forward_difference: needs"),
    ("forward_difference work", lambda: bn.forward_difference([0, 1, 2, 3], 10 ** 7), ResourceError,
     r"steps: needs .* difference steps"),
    ("basis work", lambda: bn.basis(1000, np.linspace(0, 1, 10 ** 4)), ResourceError, r"basis: needs"),
    ("de_casteljau work", lambda: bn.de_casteljau(np.zeros(1001), np.linspace(0, 1, 10 ** 4)), ResourceError,
     r"de_casteljau: needs"),
    ("homogeneous weights", lambda: bn.homogeneous([[0, 0], [1, 1]], [1, 0]), GeometryError, r"weights: weight 1"),
    ("project weight 0", lambda: bn.project([[1.0, 0.0]]), GeometryError, r"h: a homogeneous point has weight 0"),
    # --- roots ---------------------------------------------------------------------------------------
    ("roots curve coeffs", lambda: roots.bernstein_roots(np.zeros((3, 2)) + 1), GeometryError, r"coeffs: scalar"),
    ("roots nan", lambda: roots.bernstein_roots([1.0, NAN, 2.0]), GeometryError, r"coeffs: non-finite"),
    ("roots interval", lambda: roots.bernstein_roots([1.0, -1.0], interval=(1.0, 1.0)), DomainError, r"interval:"),
    ("roots interval nan", lambda: roots.bernstein_roots([1.0, -1.0], interval=(0, NAN)), DomainError,
     r"interval: must be finite"),
    ("roots method", lambda: roots.bernstein_roots([1.0, -1.0], method="magic"), GeometryError, r"method:"),
    ("roots rtol nan", lambda: roots.bernstein_roots([1.0, -1.0], rtol=NAN), ToleranceError, r"rtol:"),
    ("roots rtol floor", lambda: roots.bernstein_roots([1.0, -1.0], rtol=1e-20), ToleranceError,
     r"rtol: .*use rtol >= 2\.2e-16"),
    ("roots rtol 1", lambda: roots.bernstein_roots([1.0, -1.0], rtol=2.0), ToleranceError, r"rtol: .* < 1"),
    ("roots max_work", lambda: roots.bernstein_roots([1.0, -1.0], max_work=-5), ConvergenceError, r"max_work:"),
    ("roots work bound", lambda: roots.bernstein_roots(roots.from_roots(np.arange(1, 21) / 20), max_work=3),
     ConvergenceError, r"work bound"),
    ("from_roots nan", lambda: roots.from_roots([0.5, NAN]), DomainError, r"roots: parameter nan"),
    ("from_roots many", lambda: roots.from_roots(np.linspace(0, 1, 300)), DegreeError, r"roots: 300 roots"),
    ("hull_clip shape", lambda: roots.hull_clip([[1.0]]), GeometryError, r"y: hull_clip needs"),
    ("sign_changes None", lambda: roots.sign_changes(None), GeometryError, r"coeffs: got None"),
    ("compensated t nan", lambda: roots.compensated_de_casteljau([0, 1], NAN), DomainError, r"u: parameter nan"),
    ("condition_bound", lambda: roots.condition_bound([0, "a"], 0.5), GeometryError, r"coeffs:"),
    ("illinois max_iter", lambda: roots.illinois([1.0, -1.0], [0.0], [1.0], max_iter=0), ConvergenceError,
     r"max_iter: must be >= 1"),
    ("illinois brackets", lambda: roots.illinois([1.0, -1.0], [0.0, 0.1], [1.0]), GeometryError, r"v:"),
    ("real_roots_in", lambda: roots.real_roots_in([[1, 2]]), GeometryError, r"coeffs: scalar"),
    # --- BSplineCurve --------------------------------------------------------------------------------
    ("spline degree 0", lambda: BSplineCurve(0, [0, 1, 2, 3, 4], np.zeros((4, 2))), DegreeError,
     r"degree: must be >= 1"),
    ("spline degree 2.5", lambda: BSplineCurve(2.5, KNOTS, np.zeros((4, 2))), DegreeError, r"degree: expected"),
    ("spline degree None", lambda: BSplineCurve(None, KNOTS, np.zeros((4, 2))), DegreeError, r"degree: expected"),
    ("spline knots string", lambda: BSplineCurve(3, "abc", np.zeros((4, 2))), GeometryError, r"knots: got a string"),
    ("spline knots nan", lambda: BSplineCurve(3, [0, 0, 0, 0, NAN, 1, 1, 1, 1], np.zeros((5, 2))),
     KnotVectorError, r"knots: knot 4 is not finite"),
    ("spline knots decrease", lambda: BSplineCurve(3, [0, 0, 0, 0, 0.5, 0.4, 1, 1], np.zeros((4, 2))),
     KnotVectorError, r"knots: decreases at index 5"),
    ("spline knots count", lambda: BSplineCurve(3, [0, 0, 0, 0, 1, 1, 1], np.zeros((4, 2))), KnotVectorError,
     r"knots: has 7 knots"),
    ("spline points ragged", lambda: BSplineCurve(3, KNOTS, [[0, 0], [1], [2, 0], [3, 0]]), GeometryError,
     r"points: ragged"),
    ("spline weights", lambda: BSplineCurve(3, KNOTS, np.zeros((4, 2)), [1, 1, 0, 1]), GeometryError,
     r"weights: weight 2"),
    ("spline evaluate nan", lambda: SPLINE.evaluate([0.5, NAN]), DomainError, r"t: parameter nan"),
    ("spline evaluate outside", lambda: SPLINE.evaluate([0.5, 1.2]), DomainError, r"t: parameter 1.2"),
    ("spline derivative k", lambda: SPLINE.derivative(0.5, k=-1), DegreeError, r"k: must be >= 0"),
    ("spline derivatives k memory", lambda: SPLINE.derivatives(0.5, k=10 ** 9), ResourceError, r"derivatives:"),
    ("spline insert_knot nan", lambda: SPLINE.insert_knot(NAN), DomainError, r"u: must be finite"),
    ("spline insert_knot 1.5", lambda: SPLINE.insert_knot(0.3, 1.5), KnotVectorError, r"r: expected an integer"),
    ("spline insert_knot many", lambda: SPLINE.insert_knot(0.3, 10 ** 9), KnotVectorError, r"r: knot 0.3 already"),
    ("spline refine nan", lambda: SPLINE.refine([0.2, NAN]), DomainError, r"new_knots: parameter nan"),
    ("spline refine work", lambda: SPLINE.refine(np.linspace(0.1, 0.9, 10 ** 5)), ResourceError,
     r"new_knots: needs .* point copies"),
    ("spline elevate -1", lambda: SPLINE.elevate(-1), DegreeError, r"r: must be >= 0"),
    ("spline blossom count", lambda: SPLINE.blossom([0.5]), DegreeError, r"args: the blossom of degree 3"),
    ("spline blossom span", lambda: SPLINE.blossom([0.1, 0.2, 0.3], span=99), KnotVectorError, r"span: must be <="),
    ("spline comb teeth", lambda: SPLINE.curvature_comb(teeth=-3), GeometryError, r"teeth: must be >= 1"),
    ("spline transform", lambda: SPLINE.transform(np.eye(3)), GeometryError, r"matrix: must have 2 columns"),
    ("spline periodic_from", lambda: BSplineCurve.periodic_from(3, [[0, 0], [1, 0]]), GeometryError, r"points:"),
    ("spline periodic knots", lambda: BSplineCurve.periodic_from(2, np.eye(3), knots=[0, 1]), KnotVectorError,
     r"knots: a periodic"),
    ("spline from_bezier", lambda: BSplineCurve.from_bezier(SPLINE), GeometryError, r"curve: expected a BezierCurve"),
    ("spline from_knot_intervals", lambda: BSplineCurve.from_knot_intervals(1, [1, -1, 1], np.zeros((2, 2))),
     KnotVectorError, r"intervals: knot interval 1 is negative"),
    ("clamped_knots count", lambda: bs.clamped_knots(3, 2), GeometryError, r"count: must be >= 4"),
    ("clamped_knots domain", lambda: bs.clamped_knots(3, 4, domain=(1, 0)), DomainError, r"domain:"),
    ("ders_basis_funs k", lambda: bs.ders_basis_funs(np.array(KNOTS, float), 3, np.array([3]), 0.5, -1),
     DegreeError, r"k: must be >= 0"),
    ("basis_matrix k", lambda: bs.basis_matrix(np.array(KNOTS, float), 3, 4, 0.5, 1.5), DegreeError, r"k:"),
    ("knot_intervals", lambda: bs.knot_intervals([[0, 1]]), GeometryError, r"knots: expected 1 dimension"),
    # --- surfaces ------------------------------------------------------------------------------------
    ("surface points shape", lambda: BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], np.zeros((2, 2))),
     GeometryError, r"points: surface control points"),
    ("surface points nan", lambda: BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], np.full((2, 2, 3), NAN)),
     GeometryError, r"points: control point \(0, 0\)"),
    ("surface degree", lambda: BSplineSurface(1.5, 1, [0, 0, 1, 1], [0, 0, 1, 1], np.zeros((2, 2, 3))),
     DegreeError, r"degree_u: expected an integer"),
    ("surface knots_v", lambda: BSplineSurface(1, 1, [0, 0, 1, 1], [0, 1, 0, 1], np.zeros((2, 2, 3))),
     KnotVectorError, r"knots_v: decreases"),
    ("surface weights", lambda: BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], np.zeros((2, 2, 3)),
                                               [[1, 1], [1, -1]]), GeometryError, r"weights: weight \(1, 1\)"),
    ("surface evaluate lengths", lambda: SURF.evaluate([0.1, 0.2], [0.3]), GeometryError, r"v: u and v"),
    ("surface evaluate nan", lambda: SURF.evaluate(NAN, 0.5), DomainError, r"u: parameter nan"),
    ("surface grid nan", lambda: SURF.evaluate_grid([0.5], [NAN]), DomainError, r"v: parameter nan"),
    ("surface derivatives order", lambda: SURF.derivatives(0.5, 0.5, order=-1), DegreeError, r"order: must be >= 0"),
    ("surface derivatives memory", lambda: SURF.derivatives(0.5, 0.5, order=10 ** 5), DegreeError,
     r"order: must be <="),
    ("surface derivatives rational", lambda: BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], np.zeros((2, 2, 3)),
                                                            np.ones((2, 2))).derivatives(0.5, 0.5, 21),
     DegreeError, r"order: must be <= 20"),
    ("surface derivatives array", lambda: BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], np.zeros((2, 2, 3)))
     .derivatives(np.full(10 ** 4, 0.5), np.full(10 ** 4, 0.5), 1000), ResourceError, r"derivatives: needs"),
    ("surface insert_knot_u", lambda: SURF.insert_knot_u(0.5, -1), KnotVectorError, r"r: must be >= 0"),
    ("surface insert_knot_v nan", lambda: SURF.insert_knot_v(NAN), DomainError, r"v: must be finite"),
    ("patch shape", lambda: BezierSurface(np.zeros((1, 2, 3))), GeometryError, r"points: patch control points"),
    ("patch nan", lambda: BezierSurface(np.full((2, 2, 3), INF)), GeometryError, r"points: control point \(0, 0\)"),
    ("patch complex", lambda: BezierSurface(np.zeros((2, 2, 3)) * 1j), GeometryError, r"points: complex"),
    ("patch weights", lambda: BezierSurface(np.zeros((2, 2, 3)), [[1, 1], [1, 0]]), GeometryError, r"weights:"),
    ("patch evaluate", lambda: PATCH.evaluate(0.5, NAN), DomainError, r"t: parameter nan"),
    ("patch evaluate lengths", lambda: PATCH.evaluate([0.5, 0.1], 0.5), GeometryError, r"t: s and t"),
    ("patch derivatives order", lambda: PATCH.derivatives(0.5, 0.5, order=0.5), DegreeError, r"order: expected"),
    ("patch subdivide_s", lambda: PATCH.subdivide_s(NAN), DomainError, r"s: must be finite"),
    ("patch subdivide_t", lambda: PATCH.subdivide_t(1.0), DomainError, r"t: a split parameter"),
    # --- rational, ph --------------------------------------------------------------------------------
    ("curve_derivatives shape", lambda: rational.curve_derivatives(np.ones((2, 3))), GeometryError, r"hders:"),
    ("curve_derivatives weight 0", lambda: rational.curve_derivatives(np.zeros((2, 1, 3))), GeometryError,
     r"hders: the weight vanishes"),
    ("surface_derivatives square", lambda: rational.surface_derivatives(np.ones((2, 1, 1, 3))), GeometryError,
     r"hders: expected a square"),
    ("ph w", lambda: ph.PHQuintic([0, 0], [1, 2]), GeometryError, r"w: a PH quintic needs three"),
    ("ph w string", lambda: ph.PHQuintic([0, 0], "abc"), GeometryError, r"w: expected three complex"),
    ("ph p0", lambda: ph.PHQuintic([0, 0, 5], [1, 2, 3]), GeometryError, r"p0: expected a point"),
    ("ph arc_length t", lambda: PH.arc_length(NAN), DomainError, r"t: must be finite"),
    ("ph offset distance", lambda: PH.offset(INF), GeometryError, r"distance: must be finite"),
    ("ph hermite d1", lambda: ph.ph_quintic_hermite([0, 0], [1, 0], [1, 0], [0, 0]), GeometryError, r"d1: "),
    ("ph hermite p1", lambda: ph.ph_quintic_hermite([0, 0], [NAN, 0], [1, 0], [1, 0]), GeometryError, r"p1: "),
    ("parabola_offset distance", lambda: ph.parabola_offset(PARABOLA, NAN), GeometryError, r"distance:"),
    ("parabola_offset line", lambda: ph.parabola_offset(BezierCurve([[0, 0], [1, 1], [2, 2]]), 0.5),
     GeometryError, r"curve: the quadratic is a straight line"),
    ("parabola_parameter t", lambda: ph.parabola_parameter(PARABOLA, NAN), DomainError, r"t: parameter nan"),
    ("parabola_t s", lambda: ph.parabola_t(PARABOLA, -1.0), DomainError, r"s: the parabola parameter"),
]


@pytest.mark.parametrize("call, error, match", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_names_the_argument(call, error, match):
    with pytest.raises(error, match=match) as info:
        call()
    assert type(info.value) is error  # the exact class, not a subclass or a sibling caught by CagdError


# --- the examples that used to hang or answer wrongly, with what they give now --------------------------
def test_derivative_orders_above_the_degree_are_zero_without_work():
    # k = 10**7 used to build 10**7 hodographs; above the degree the derivative of a polynomial is 0.
    assert np.array_equal(CUBIC.derivative(0.5, k=10 ** 7), np.zeros(2))
    assert np.array_equal(CUBIC.derivative([0.2, 0.5], k=4), np.zeros((2, 2)))
    assert np.array_equal(SPLINE.derivative(0.5, k=10 ** 7), np.zeros(2))
    assert np.array_equal(bn.hodograph([0.0, 1.0, 5.0], 10 ** 7), np.zeros(1))
    d = CUBIC.derivatives(0.5, k=6)
    assert d.shape == (7, 1, 2) and not np.any(d[4:])


def test_arc_length_with_reversed_bounds_is_negative():
    # The documented choice: arc_length(a, b) = -arc_length(b, a), like an integral; a == b gives 0.
    forward = CUBIC.arc_length(0.2, 0.8)
    assert CUBIC.arc_length(0.8, 0.2) == -forward
    assert CUBIC.arc_length(0.5, 0.5) == 0.0
    assert forward > 0


def test_roots_at_the_maximum_degree_finish():
    # Degree 256 (ROOT_MAX_DEGREE) is accepted; the answer is checked by the sign of p beside each root.
    rng = np.random.default_rng(7)
    c = rng.standard_normal(roots.ROOT_MAX_DEGREE + 1)
    r = roots.bernstein_roots(c)
    assert np.all(np.diff(r) > 0)
    left, right = np.clip(r - 1e-9, 0, 1), np.clip(r + 1e-9, 0, 1)
    vl, vr = roots.compensated_de_casteljau(c, left), roots.compensated_de_casteljau(c, right)
    assert np.all(vl * vr <= 0)


def test_elevation_within_the_budget_is_exact():
    # Within MAX_ELEVATION_WORK the elevated curve is the same curve (rounding of a few blossom steps:
    # the points are O(1) and each blossom is p+1 averages of de Boor values, 1e-12 absolute is 1e4 eps).
    e = SPLINE.elevate(2)
    t = np.linspace(0, 1, 33)
    assert e.degree == 5 and np.allclose(e.evaluate(t), SPLINE.evaluate(t), rtol=0, atol=1e-12)


def test_polynomial_surface_derivatives_above_the_degree_are_zero():
    d = SURF.derivatives([0.3], [0.6], order=6)
    assert d.shape == (7, 7, 1, 3) and not np.any(d[2:]) and not np.any(d[:, 2:])
    assert np.allclose(d[1, 1], SURF.derivatives([0.3], [0.6], order=2)[1, 1])


# --- property tests: whatever comes in, the answer is a result or a cagd_wb error naming the argument -------
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from strategies import examples  # noqa: E402
from cagd_wb.errors import CagdError  # noqa: E402

junk_scalar = st.one_of(st.none(), st.text(max_size=3), st.complex_numbers(allow_nan=True),
                        st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 5), st.booleans())
junk = st.recursive(junk_scalar, lambda inner: st.lists(inner, max_size=4), max_leaves=12)


@given(junk)
@examples(60)
def test_any_points_give_a_curve_or_a_named_error(points):
    try:
        c = BezierCurve(points)
    except CagdError as e:
        assert str(e).startswith("points:")
    else:
        assert c.points.ndim == 2 and np.all(np.isfinite(c.points))


bad_orders = st.one_of(st.integers(max_value=-1), st.floats(allow_nan=True).filter(lambda x: not float(x).is_integer()
                                                                                   if np.isfinite(x) else True),
                       st.none(), st.text(max_size=2), st.booleans())


@given(bad_orders)
@examples(40)
def test_bad_orders_are_degree_errors_naming_the_argument(k):
    for call, name in ((lambda: CUBIC.derivative(0.5, k), "k"), (lambda: CUBIC.elevate(k), "r"),
                       (lambda: SPLINE.derivatives(0.5, k), "k"), (lambda: bn.hodograph([0, 1], k), "k")):
        with pytest.raises(DegreeError, match=f"^{name}: "):
            call()


@given(st.one_of(st.floats(max_value=0.0), st.just(float("nan")), st.just(float("inf")), st.none(),
                 st.text(max_size=2)))
@examples(30)
def test_bad_tolerances_are_tolerance_errors(tol):
    with pytest.raises(ToleranceError, match="^tol: "):
        CUBIC.arc_length(tol=tol)

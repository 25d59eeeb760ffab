"""Curves in: validation, Bézier pieces, exact points and the similarity normalization of the intersectors.

Every method works on the Bézier pieces of its inputs (B-splines through Bézier extraction, §6.3) in
homogeneous coordinates ``(w x, w y, w)`` (§3.4), moved into the unit box by one similarity per call so that
tolerances and rounding margins are relative to the size of the curves (parameters are unchanged).

Public names: :func:`as_curve`, :func:`check_degree`, :func:`exact_points`, :func:`normalizer`,
:func:`normalize`, :func:`normalize_stack`, :func:`evaluate`, :func:`span`, :func:`box_meet`,
``MAX_INTERSECT_DEGREE``.
"""
import numpy as np

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.intersect.pieces import bezier_pieces, spline_points
from cagd_wb.core.validate import as_points
from cagd_wb.errors import DegreeError, GeometryError

__all__ = ["as_curve", "check_degree", "exact_points", "normalizer", "normalize", "normalize_stack", "evaluate",
           "span", "box_meet", "MAX_INTERSECT_DEGREE"]

#: Largest degree a curve may have here: Bernstein coefficients of degree n lose about log2(C(n, n/2)) bits in
#: clipping and implicitization; above 30 the fat lines are mostly rounding. Split such curves first.
MAX_INTERSECT_DEGREE = 30


def as_curve(c, name):
    """Bézier pieces ``[(homogeneous points (n+1, 3), t0, t1, rational)]`` of a planar curve, validated: finite
    control points, degree 1..MAX_INTERSECT_DEGREE, planar, not of zero length. Errors name the curve."""
    if isinstance(c, BSplineCurve):
        check_degree(c.degree, name)
        as_points(c.points, f"{name} control points")
        pts, weights, lo, hi = _spline_pieces(c)
    elif isinstance(c, BezierCurve):
        check_degree(c.degree, name)
        as_points(c.points, f"{name} control points")
        pts, weights = c.points[None], None if c.weights is None else c.weights[None]
        lo, hi = [c.interval[0]], [c.interval[1]]
    else:
        try:
            arr = np.asarray(c, dtype=float)
        except (TypeError, ValueError):
            raise GeometryError(f"{name} must be a BezierCurve, a BSplineCurve or an (n+1, 2) array of control "
                                f"points, got {type(c).__name__}") from None
        if arr.ndim != 2 or arr.shape[0] < 2:
            raise DegreeError(f"{name} needs at least 2 control points (degree >= 1), got shape {arr.shape}")
        check_degree(arr.shape[0] - 1, name)
        pts, weights, lo, hi = as_points(arr, f"{name} control points")[None], None, [0.0], [1.0]
    pts = _planar(pts, name)
    w = np.ones(pts.shape[:2]) if weights is None else weights
    H = np.concatenate([pts * w[:, :, None], w[:, :, None]], axis=2)
    allpts = (H[:, :, :2] / H[:, :, 2:]).reshape(-1, 2)
    if np.ptp(allpts, axis=0).max() <= 1e-14 * max(1.0, np.abs(allpts).max()):
        raise GeometryError(f"{name} is degenerate: a zero-length curve (all control points coincide at "
                            f"{allpts[0].tolist()})")
    return [(H[i], lo[i], hi[i], weights is not None) for i in range(H.shape[0])]


def _planar(pts, name):
    """The (x, y) of control points ``(S, n+1, 2 or 3)``; 3-D points must lie in one plane z = const."""
    if pts.shape[2] == 3:
        size = np.maximum(1.0, np.abs(pts).max(axis=(1, 2)))
        if np.any(np.ptp(pts[:, :, 2], axis=1) > 1e-12 * size):
            raise GeometryError(f"{name} is not planar in z = const; intersection here is planar (ch. 7)")
        return pts[:, :, :2]
    if pts.shape[2] != 2:
        raise GeometryError(f"{name} must be planar (2D points), got dimension {pts.shape[2]}")
    return pts


def _spline_pieces(c):
    """``(points (S, p+1, dim), weights (S, p+1) or None, t0 (S,), t1 (S,))``: the Bézier pieces of a B-spline
    curve, all spans at once by blossoms (:func:`~cagd_wb.core.intersect.pieces.bezier_pieces`); periodic
    curves by ``to_bezier``."""
    if c.periodic:
        pieces = c.to_bezier()
        weights = None if not c.is_rational else np.stack([b.weights for b in pieces])
        return (np.stack([b.points for b in pieces]), weights, [b.interval[0] for b in pieces],
                [b.interval[1] for b in pieces])
    H, lo, hi = bezier_pieces(c.degree, c.knots, c.homogeneous())
    lo, hi = lo.tolist(), hi.tolist()
    if not c.is_rational:
        return H[:, :, :-1], None, lo, hi
    return H[:, :, :-1] / H[:, :, -1:], H[:, :, -1], lo, hi


def check_degree(n, name):
    """DegreeError naming ``name`` unless ``1 <= n <= MAX_INTERSECT_DEGREE``."""
    if n < 1:
        raise DegreeError(f"{name} needs degree >= 1, got {n}")
    if n > MAX_INTERSECT_DEGREE:
        raise DegreeError(f"{name} has degree {n}, above {MAX_INTERSECT_DEGREE}, the largest intersection accepts "
                          "(Bernstein clipping loses its digits there); split or approximate the curve first")


def exact_points(c):
    """``[(parameter, (x, y))]``: the control points that the curve passes through, with their exact parameters.

    A Bézier curve interpolates its end points (§2.2); a B-spline its control point ``P_i`` at a knot of
    multiplicity >= p at ``t_(i+1) = ... = t_(i+p)`` (§6.3), which includes clamped ends. These points and
    parameters are inputs, not results, so an intersection there can be reported without any rounding.
    """
    if isinstance(c, BSplineCurve):
        if c.periodic:
            return []
        p, k, pts = c.degree, np.asarray(c.knots), np.asarray(c.points)[:, :2]
        a, b = c.domain
        out = []
        for i in range(pts.shape[0]):
            if i + p < k.size and k[i + 1] == k[i + p] and a <= k[i + 1] <= b:
                out.append((float(k[i + 1]), pts[i]))
        return out
    if isinstance(c, BezierCurve):
        a, b = c.interval
        return [(float(a), c.points[0, :2]), (float(b), c.points[-1, :2])]
    arr = np.asarray(c, dtype=float)
    return [(0.0, arr[0, :2]), (1.0, arr[-1, :2])]


def normalizer(*curves):
    """A similarity ``x -> (x - c) / r`` taking all control points of the pieces (:func:`as_curve`) of the
    curves into the unit box (parameters unchanged): ``(c, r)``."""
    stacks = [np.stack([h for h, *_ in cur]) for cur in curves]  # a curve's pieces share one degree
    pts = np.concatenate([(H[:, :, :2] / H[:, :, 2:]).reshape(-1, 2) for H in stacks])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = 0.5 * (lo + hi)
    r = max(0.5 * float(np.max(hi - lo)), 1e-300)
    return centre, r


def normalize_stack(H, centre, r):
    """:func:`normalize` on an array of pieces ``(S, n+1, 3)`` (the same arithmetic, piece by piece)."""
    out = H.copy()
    out[:, :, :2] = (H[:, :, :2] - centre * H[:, :, 2:]) / r
    return out


def normalize(h, centre, r):
    """The homogeneous control points ``h`` (n+1, 3) moved by the similarity of :func:`normalizer`."""
    out = h.copy()
    out[:, :2] = (h[:, :2] - centre * h[:, 2:]) / r
    return out


def evaluate(c, s):
    """Points ``(len(s), 2)`` of the input curve at the parameters s."""
    if isinstance(c, BSplineCurve) and not c.periodic:
        return spline_points(c, s)[:, :2]  # de Boor at the few points: no Bézier extraction of a long curve
    if isinstance(c, (BezierCurve,)) or hasattr(c, "evaluate"):
        pts = np.asarray(c.evaluate(s))
    else:
        pts = BezierCurve(np.asarray(c, dtype=float)).evaluate(s)
    return pts[:, :2]


def span(c):
    """The length of the parameter domain of the input curve (1 for control point arrays)."""
    if hasattr(c, "domain"):
        a, b = c.domain
        return b - a
    if hasattr(c, "interval"):
        a, b = c.interval
        return b - a
    return 1.0


def box_meet(h1, h2, margin):
    """True when the boxes of the (projected) control points of two homogeneous curves meet within margin."""
    x1 = h1[:, :2] / h1[:, 2:]
    x2 = h2[:, :2] / h2[:, 2:]
    return bool(np.all((x1.min(0) <= x2.max(0) + margin) & (x2.min(0) <= x1.max(0) + margin)))

"""Planar curve intersection (seed ch. 7, §9.5, ch. 17): Bézier clipping and its three rivals.

``intersect(c1, c2, method="clip")`` returns the parameter pairs ``(s, t)`` with ``c1(s) = c2(t)``, sorted by s,
for polynomial and rational Bézier curves and B-spline curves (through Bézier extraction, §6.3; parameters are
mapped back to the B-spline's). Methods (the four of §7.4 and Table 7.1):

- ``"clip"``: Bézier clipping with fat lines (§7.7): each curve is clipped to the part whose explicit distance
  curve (7.10) has its convex hull inside the other curve's fat line (7.6), parallel and perpendicular to its
  chord (§7.7.4); rational curves are clipped against each bounding line separately (§7.7.6); a clip that
  removes less than 20 % splits the longer curve (§7.7.5). Vectorized over every live pair of sub-curves,
  which is also the batch form :func:`intersect_batch`.
- ``"subdivision"``: Bézier subdivision (§7.5): bounding boxes of control polygons, halving both curves,
  line segments once flat.
- ``"interval"``: interval subdivision (§7.6): split at horizontal and vertical tangents, then boxes spanned
  by the ends of monotone pieces, halved by evaluation only.
- ``"implicit"``: implicitization in Bézier form (§17.6) of the first curve (degree <= 5, §7.4), the second
  substituted (§7.3, §17.8) into a degree mn Bernstein polynomial whose roots (ch. 9) are the t values;
  s comes from the inversion null vector (17.10), (17.12).

Every candidate is polished by Newton's method on the curves themselves. A tangency (the curves' tangents
parallel at the point, an intersection of multiplicity >= 2, §7.1) is reported once, refined on the system
``c1(s) = c2(t), c1'(s) x c2'(t) = 0``. Coincident pieces are found first (:func:`overlaps`): two algebraic curves
that share more than mn points share a component (Bezout, §7.1), so they are reported as parameter ranges and the
rest of the curves is intersected normally. Curve-line intersection is §9.5 (:func:`intersect_line`),
self-intersections :func:`self_intersections`. Every loop has a bound on work and raises ConvergenceError.

Issue 15 (to the last bit): bit-equal exact points (:func:`exact_points`) are answers as they are; crossings are
polished with the compensated residual (:mod:`cagd_wb.core.intersect.exact`, §13) to within a few ULP; hits at a
piece end that lies on the other curve get the end's exact parameter; the clip engine cuts contact regions out
around tangencies (:func:`_contact_regions`) instead of halving them to the work bound, and every tangency
carries its order of contact (:mod:`cagd_wb.core.intersect.contact`) and an accuracy of ``eps^(1/(k+1))``.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.roots import EPS, bernstein_roots, hull_clip
from cagd_wb.core.intersect.contact import contact_order
from cagd_wb.core.intersect.exact import polish_on_end, polish_stack, residual_norm
from cagd_wb.core.intersect.pairs import box_pairs, maybe_overlapping, piece_boxes
from cagd_wb.core.intersect.pieces import bezier_pieces, spline_points
from cagd_wb.core.validate import as_array, as_count, as_points, as_tolerance, as_weights
from cagd_wb.errors import ConvergenceError, DegreeError, GeometryError

__all__ = ["intersect", "intersections", "overlaps", "bernstein_roots", "intersect_line", "self_intersections",
           "intersect_batch", "Intersections", "METHODS", "MAX_TASKS", "MAX_INTERSECT_DEGREE", "exact_points"]

METHODS = ("clip", "subdivision", "interval", "implicit")
#: Work bound: live sub-curve pairs per curve pair before a ConvergenceError (or, in batch, the careful path).
MAX_TASKS = 4000
#: Rounds of clipping (or levels of subdivision) before a ConvergenceError.
MAX_ROUNDS = 400
#: Parameter width at which clipping hands a box to Newton's method.
PTOL = 1e-8
#: Relative angle below which an intersection counts as a tangency.
TANGENT_TOL = 1e-6


# --- curves in, curves out ----------------------------------------------------------------------
class _Piece:
    """One Bézier piece of an input curve: normalized homogeneous control points and its parameter map."""
    __slots__ = ("h", "a", "b", "index")

    def __init__(self, h, a, b, index):
        self.h, self.a, self.b, self.index = h, a, b, index


#: Largest degree a curve may have here: Bernstein coefficients of degree n lose about log2(C(n, n/2)) bits in
#: clipping and implicitization; above 30 the fat lines are mostly rounding. Split such curves first.
MAX_INTERSECT_DEGREE = 30


def _as_curve(c, name):
    """Bézier pieces ``[(homogeneous points (n+1, 3), t0, t1, rational)]`` of a planar curve, validated: finite
    control points, degree 1..MAX_INTERSECT_DEGREE, planar, not of zero length. Errors name the curve."""
    from cagd_wb.core.bspline import BSplineCurve  # local: bspline imports bezier
    if isinstance(c, BSplineCurve):
        _check_degree(c.degree, name)
        as_points(c.points, f"{name} control points")
        pts, weights, lo, hi = _spline_pieces(c)
    elif isinstance(c, BezierCurve):
        _check_degree(c.degree, name)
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
        _check_degree(arr.shape[0] - 1, name)
        pts, weights, lo, hi = as_points(arr, f"{name} control points")[None], None, [0.0], [1.0]
    if pts.shape[2] == 3:
        size = np.maximum(1.0, np.abs(pts).max(axis=(1, 2)))
        if np.any(np.ptp(pts[:, :, 2], axis=1) > 1e-12 * size):
            raise GeometryError(f"{name} is not planar in z = const; intersection here is planar (ch. 7)")
        pts = pts[:, :, :2]
    elif pts.shape[2] != 2:
        raise GeometryError(f"{name} must be planar (2D points), got dimension {pts.shape[2]}")
    w = np.ones(pts.shape[:2]) if weights is None else weights
    H = np.concatenate([pts * w[:, :, None], w[:, :, None]], axis=2)
    allpts = (H[:, :, :2] / H[:, :, 2:]).reshape(-1, 2)
    if np.ptp(allpts, axis=0).max() <= 1e-14 * max(1.0, np.abs(allpts).max()):
        raise GeometryError(f"{name} is degenerate: a zero-length curve (all control points coincide at "
                            f"{allpts[0].tolist()})")
    return [(H[i], lo[i], hi[i], weights is not None) for i in range(H.shape[0])]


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


def _check_degree(n, name):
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
    from cagd_wb.core.bspline import BSplineCurve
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


def _normalizer(*curves):
    """A similarity ``x -> (x - c) / r`` taking all control points into the unit box (parameters unchanged)."""
    stacks = [np.stack([h for h, *_ in cur]) for cur in curves]  # a curve's pieces share one degree
    pts = np.concatenate([(H[:, :, :2] / H[:, :, 2:]).reshape(-1, 2) for H in stacks])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = 0.5 * (lo + hi)
    r = max(0.5 * float(np.max(hi - lo)), 1e-300)
    return centre, r


def _apply_stack(H, centre, r):
    """:func:`_apply` on a stack ``(S, n+1, 3)`` (the same arithmetic, piece by piece)."""
    out = H.copy()
    out[:, :, :2] = (H[:, :, :2] - centre * H[:, :, 2:]) / r
    return out


def _apply(h, centre, r):
    out = h.copy()
    out[:, :2] = (h[:, :2] - centre * h[:, 2:]) / r
    return out


# --- vectorized Bézier tools on stacks (K, n+1, 3) -------------------------------------------------
def _left(P, u):
    """Left parts on [0, u] of every curve of the stack (de Casteljau, 2.4)."""
    n = P.shape[1] - 1
    out = np.empty_like(P)
    pts = P
    out[:, 0] = P[:, 0]
    uu = u[:, None, None]
    for j in range(1, n + 1):
        pts = pts[:, :-1] + uu * (pts[:, 1:] - pts[:, :-1])
        out[:, j] = pts[:, 0]
    return out


def _right(P, u):
    n = P.shape[1] - 1
    out = np.empty_like(P)
    pts = P
    out[:, n] = P[:, n]
    uu = u[:, None, None]
    for j in range(1, n + 1):
        pts = pts[:, :-1] + uu * (pts[:, 1:] - pts[:, :-1])
        out[:, n - j] = pts[:, -1]
    return out


def _segment(P, a, b):
    """The pieces over [a, b] of every curve of the stack, reparametrized to [0, 1]."""
    Q = _left(P, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(b > 0, a / b, 0.0)
    return _right(Q, r)


def _halves(P):
    n = P.shape[1] - 1
    left = np.empty_like(P)
    right = np.empty_like(P)
    pts = P
    left[:, 0], right[:, n] = P[:, 0], P[:, n]
    for j in range(1, n + 1):
        pts = 0.5 * (pts[:, :-1] + pts[:, 1:])
        left[:, j] = pts[:, 0]
        right[:, n - j] = pts[:, -1]
    return left, right


def _eval_d1(P, u):
    """Cartesian points and first derivatives of every rational curve of the stack at its own u."""
    pts = P
    uu = u[:, None, None]
    n = P.shape[1] - 1
    for _ in range(n - 1):
        pts = pts[:, :-1] + uu * (pts[:, 1:] - pts[:, :-1])
    h = pts[:, 0] + u[:, None] * (pts[:, 1] - pts[:, 0])
    dh = n * (pts[:, 1] - pts[:, 0])
    w = h[:, 2:3]
    x = h[:, :2] / w
    dx = (dh[:, :2] - x * dh[:, 2:3]) / w
    return x, dx


def _eval_d2(P, u):
    """Points, first and second derivatives (for the tangency system)."""
    n = P.shape[1] - 1
    uu = u[:, None, None]
    pts = P
    for _ in range(max(n - 2, 0)):
        pts = pts[:, :-1] + uu * (pts[:, 1:] - pts[:, :-1])
    if n == 1:
        h = pts[:, 0] + u[:, None] * (pts[:, 1] - pts[:, 0])
        d1 = pts[:, 1] - pts[:, 0]
        d2 = np.zeros_like(d1)
    else:
        a = pts[:, 0] + u[:, None] * (pts[:, 1] - pts[:, 0])
        b = pts[:, 1] + u[:, None] * (pts[:, 2] - pts[:, 1])
        h = a + u[:, None] * (b - a)
        d1 = n * (b - a)
        d2 = n * (n - 1) * (pts[:, 2] - 2 * pts[:, 1] + pts[:, 0])
    w, w1, w2 = h[:, 2:3], d1[:, 2:3], d2[:, 2:3]
    x = h[:, :2] / w
    x1 = (d1[:, :2] - x * w1) / w
    x2 = (d2[:, :2] - 2 * x1 * w1 - x * w2) / w
    return x, x1, x2


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


# --- Bézier clipping (§7.7), vectorized over live pairs --------------------------------------------
_XS = {}


def _ray_clip(y):
    """The clip of §7.7.8: the range of u where the explicit curve ``(i/n, y_i)`` can reach ``y <= 0``.

    From ``E_0`` (above the axis) the lines ``E_0 E_i`` fan out; the steepest one bounds the convex hull from
    below, so where it meets the axis is a safe left clip (the seed's V_i), likewise from ``E_n`` on the right.
    O(n) per row instead of the exact hull's O(n^2), and equal to it in most cases (Fig. 7.13).
    Returns ``(lo, hi)``, ``lo > hi`` when every ``y_i > 0``.
    """
    m = y.shape[1]
    xs = _XS.get(m)
    if xs is None:
        xs = _XS[m] = np.linspace(0.0, 1.0, m)
    y0 = y[:, :1]
    yn = y[:, -1:]
    with np.errstate(divide="ignore", invalid="ignore"):
        left = np.where(y < y0, xs * (y0 / (y0 - y)), np.inf)
        right = np.where(y < yn, 1.0 - (1.0 - xs) * (yn / (yn - y)), -np.inf)
    lo = np.where(y0[:, 0] <= 0, 0.0, left[:, 1:].min(axis=1))
    hi = np.where(yn[:, 0] <= 0, 1.0, right[:, :-1].max(axis=1))
    empty = ~(y <= 0).any(axis=1)
    lo = np.where(empty, np.inf, lo)
    hi = np.where(empty, -np.inf, hi)
    return lo, hi


def _clip_range(A, B, delta, perpendicular=True, exact=True):
    """The range of u on each curve of stack A that can meet the fat lines (§7.7.1, §7.7.4) of stack B.

    Distances of A's homogeneous control points to a line are ``w_i (a x_i + b y_i + c)`` (§7.7.6); the part of
    A outside the band ``dmin <= d <= dmax`` is cut off line by line with :func:`hull_clip`.
    """
    K = A.shape[0]
    bc = B[:, :, :2] / B[:, :, 2:3]
    b0 = bc[:, 0]
    d = bc[:, -1] - b0
    ln = np.hypot(d[:, 0], d[:, 1])
    ext = np.abs(bc - b0[:, None]).max(axis=(1, 2))
    weak = ln <= 1e-3 * ext
    if weak.any():  # closed or nearly closed piece: the chord's direction means little, use the farthest point
        far = np.argmax(np.sum((bc - b0[:, None]) ** 2, axis=2), axis=1)
        dd = bc[np.arange(K), far] - b0
        d = np.where(weak[:, None], dd, d)
        ln = np.hypot(d[:, 0], d[:, 1])
    ok = ln > 0
    d = np.where(ok[:, None], d / np.where(ok, ln, 1.0)[:, None], np.array([1.0, 0.0]))
    normals = (np.stack([-d[:, 1], d[:, 0]], axis=1), d) if perpendicular else (np.stack([-d[:, 1], d[:, 0]], axis=1),)
    rows = []
    W = A[:, :, 2]
    for nv in normals:
        db = np.einsum("kid,kd->ki", bc - b0[:, None], nv)
        dmin = db.min(axis=1) - delta
        dmax = db.max(axis=1) + delta
        e = np.einsum("kid,kd->ki", A[:, :, :2] - b0[:, None] * A[:, :, 2:3], nv)
        rows.append(e - dmax[:, None] * W)  # <= 0 inside
        rows.append(dmin[:, None] * W - e)  # <= 0 inside
    lo, hi = (hull_clip if exact else _ray_clip)(np.concatenate(rows, axis=0))
    lo = lo.reshape(-1, K).max(axis=0)
    hi = hi.reshape(-1, K).min(axis=0)
    return np.clip(lo, 0.0, 1.0), np.clip(hi, 0.0, 1.0), lo <= hi


def _cone(c):
    """Chord direction and half-angle of the cone holding the hodograph's control vectors (polynomial rows)."""
    x = c[:, :, :2]
    d = np.diff(x, axis=1)
    u = x[:, -1] - x[:, 0]
    ln = np.hypot(u[:, 0], u[:, 1])
    u = u / np.where(ln > 0, ln, 1.0)[:, None]
    dot = np.einsum("kid,kd->ki", d, u)
    crs = np.abs(d[..., 0] * u[:, None, 1] - d[..., 1] * u[:, None, 0])
    ang = np.arctan2(crs, dot)
    ang = np.where((crs == 0) & (dot == 0), 0.0, ang)
    return u, np.where(ln > 0, ang.max(axis=1), np.pi)


def _at_most_one(cp, cq):
    """True where two polynomial sub-curves can meet at most once (sound test, see below).

    If the cone of P's hodograph vectors and the cone of Q's never hold parallel directions, two common points
    would give parallel chords ``P(s2) - P(s1) = Q(t2) - Q(t1)`` from the two cones: impossible.
    """
    poly = np.all(cp[:, :, 2] == 1.0, axis=1) & np.all(cq[:, :, 2] == 1.0, axis=1)
    up, ap = _cone(cp)
    uq, aq = _cone(cq)
    theta = np.arctan2(np.abs(_cross(up, uq)), np.abs(np.einsum("kd,kd->k", up, uq)))
    return poly & (ap < 0.5) & (aq < 0.5) & (ap + aq < theta - 1e-9)


def _clip_engine(P, Q, ptol=PTOL, max_tasks=MAX_TASKS, max_rounds=MAX_ROUNDS, raise_on_work=True,
                 perpendicular=True, exact=True, shortcut=True, regions=None, delta=None):
    """Bézier clipping of the pairs ``(P[k], Q[k])`` (stacks of normalized homogeneous control points).

    Returns ``(pair, s, t, hard)``: candidate boxes' centres (local parameters on [0, 1]) and a boolean array
    of the pairs that exceeded the work bound (only when ``raise_on_work`` is False). With a list ``regions``,
    stalled boxes are searched for tangencies (:func:`_contact_regions`) and each contact region found is
    appended as ``(pair, s, t, rho_s, rho_t)`` and cut out of the pair's boxes. ``delta`` (the fat lines'
    rounding margin) defaults to :func:`_clip_delta` of the whole stack.
    """
    K = P.shape[0]
    if delta is None:
        delta = float(_clip_delta(P, Q).max())
    pid = np.arange(K)
    cp, cq = P.copy(), Q.copy()
    s0, s1 = np.zeros(K), np.ones(K)
    t0, t1 = np.zeros(K), np.ones(K)
    out_p, out_s, out_t = [], [], []
    hard = np.zeros(K, dtype=bool)
    for _ in range(max_rounds):
        if pid.size == 0:
            break
        a, b, ok = _clip_range(cp, cq, delta, perpendicular, exact)
        if not ok.all():
            pid, cp, cq, s0, s1, t0, t1, a, b = (x[ok] for x in (pid, cp, cq, s0, s1, t0, t1, a, b))
        kp = b - a
        cp = _segment(cp, a, b)
        s0, s1 = s0 + (s1 - s0) * a, s0 + (s1 - s0) * b
        if pid.size == 0:
            break
        c, d, ok = _clip_range(cq, cp, delta, perpendicular, exact)
        if not ok.all():
            pid, cp, cq, s0, s1, t0, t1, c, d, kp = (x[ok] for x in (pid, cp, cq, s0, s1, t0, t1, c, d, kp))
        kq = d - c
        cq = _segment(cq, c, d)
        t0, t1 = t0 + (t1 - t0) * c, t0 + (t1 - t0) * d
        if shortcut and pid.size:
            # A sub-pair whose tangent cones cannot be parallel meets at most once: Newton finishes it.
            one = _at_most_one(cp, cq)
            if one.any():
                idx = np.flatnonzero(one)
                half = np.full(idx.size, 0.5)
                u, v, res, _ = _newton(cp[idx], cq[idx], half, half, steps=2)
                hit = res <= 1e-13
                if hit.any():
                    h = idx[hit]
                    out_p.append(pid[h])
                    out_s.append(s0[h] + (s1[h] - s0[h]) * u[hit])
                    out_t.append(t0[h] + (t1[h] - t0[h]) * v[hit])
                    keep = np.ones(pid.size, dtype=bool)
                    keep[h] = False
                    pid, cp, cq, s0, s1, t0, t1, kp, kq = (x[keep] for x in (pid, cp, cq, s0, s1, t0, t1, kp, kq))
        done = (s1 - s0 <= ptol) & (t1 - t0 <= ptol)
        if done.any():
            out_p.append(pid[done])
            out_s.append(0.5 * (s0[done] + s1[done]))
            out_t.append(0.5 * (t0[done] + t1[done]))
            keep = ~done
            pid, cp, cq, s0, s1, t0, t1, kp, kq = (x[keep] for x in (pid, cp, cq, s0, s1, t0, t1, kp, kq))
        # §7.7.5: a clip that keeps more than 80 % of both curves means several intersections: split.
        split = (kp > 0.8) & (kq > 0.8)
        if regions is not None and ((kp > 0.5) | (kq > 0.5)).any():
            # A tangency: clipping stalls where the curves stay within rounding of each other (a width of about
            # eps^(1/(k+1)) for contact order k), and halving there multiplies sub-pairs. Find the contact point
            # on the tangency system, report it, and cut its contact region out of every live box of that pair.
            cand = (np.maximum(kp, kq) > 0.5) & (s1 - s0 <= CONTACT_WIDTH) & (t1 - t0 <= CONTACT_WIDTH)
            if cand.any():
                idx = np.flatnonzero(cand)
                found = _contact_regions(P, Q, pid[idx], s0[idx], s1[idx], t0[idx], t1[idx], delta, regions)
                src = np.arange(pid.size)  # where each box after the cuts comes from (-1: a new one)
                for k, sc, tc, rs, rt in found:
                    regions.append((k, sc, tc, rs, rt))
                    pid, s0, s1, t0, t1, src = _cut_box(pid, s0, s1, t0, t1, src, k, sc - rs, sc + rs, tc - rt,
                                                        tc + rt)
                if found:
                    # Every box of a pair that was cut is segmented anew from the pair's curves and resumes by
                    # halving next round (its clip ratios are unknown); the other pairs of the stack go on as
                    # they were, so a pair's work does not depend on what else is in the stack.
                    redo = np.isin(pid, [f[0] for f in found])
                    old = src[~redo]
                    ncp, ncq = np.empty((pid.size,) + cp.shape[1:]), np.empty((pid.size,) + cq.shape[1:])
                    ncp[~redo], ncq[~redo] = cp[old], cq[old]
                    ncp[redo], ncq[redo] = _segment(P[pid[redo]], s0[redo], s1[redo]), _segment(Q[pid[redo]],
                                                                                                t0[redo], t1[redo])
                    cp, cq = ncp, ncq
                    nsplit = np.zeros(pid.size, dtype=bool)
                    nsplit[~redo] = split[old]
                    split = nsplit
        if split.any():
            sp = split & ((s1 - s0) >= (t1 - t0))
            sq = split & ~sp
            parts = [~split]
            new = []
            if sp.any():
                l, r = _halves(cp[sp])
                m = 0.5 * (s0[sp] + s1[sp])
                new.append((pid[sp], l, cq[sp], s0[sp], m, t0[sp], t1[sp]))
                new.append((pid[sp], r, cq[sp], m, s1[sp], t0[sp], t1[sp]))
            if sq.any():
                l, r = _halves(cq[sq])
                m = 0.5 * (t0[sq] + t1[sq])
                new.append((pid[sq], cp[sq], l, s0[sq], s1[sq], t0[sq], m))
                new.append((pid[sq], cp[sq], r, s0[sq], s1[sq], m, t1[sq]))
            keep = parts[0]
            cols = [(pid[keep], cp[keep], cq[keep], s0[keep], s1[keep], t0[keep], t1[keep])] + new
            pid, cp, cq, s0, s1, t0, t1 = (np.concatenate([col[i] for col in cols]) for i in range(7))
            counts = np.bincount(pid, minlength=K)
            over = counts > max_tasks
            if over.any():
                if raise_on_work:
                    raise ConvergenceError(f"Bézier clipping exceeded its work bound of {max_tasks} live sub-curve "
                                           "pairs (coincident pieces or a cluster of intersections?)")
                hard |= over
                keep = ~over[pid]
                pid, cp, cq, s0, s1, t0, t1 = (x[keep] for x in (pid, cp, cq, s0, s1, t0, t1))
    else:
        if pid.size:
            if raise_on_work:
                raise ConvergenceError(f"Bézier clipping did not converge in {max_rounds} rounds")
            hard[pid] = True
    cat = (lambda xs, dt=float: np.concatenate(xs) if xs else np.zeros(0, dtype=dt))
    return cat(out_p, int), cat(out_s), cat(out_t), hard


def _clip_delta(P, Q):
    """The rounding margin of the fat lines of each pair of the stacks: 64 eps times the size (at least 1)."""
    size = np.maximum(np.abs(P[:, :, :2] / P[:, :, 2:]).max(axis=(1, 2)),
                      np.abs(Q[:, :, :2] / Q[:, :, 2:]).max(axis=(1, 2)))
    return 64 * EPS * np.maximum(1.0, size)


# --- contact regions (tangencies) inside the clipping engine -----------------------------------------------
#: Parameter width below which a stalled sub-pair is searched for a tangency.
CONTACT_WIDTH = 0.125
#: Distance (unit-box units) that the curves reach on both sides of a cut-out contact region: far above the
#: fat lines' rounding margin, so that the boxes around the region separate in a few rounds of clipping.
CONTACT_GAP = 1e-7


def _tangent_points(P, Q, s, t, steps=80, screen=8):
    """Gauss-Newton on ``P(s) - Q(t) = 0, P'(s) x Q'(t) = 0`` (§7.3.1) for stacks of candidates at once.

    Returns ``(s, t, residual, sin)``. Converges quadratically onto a contact of order 1 and linearly (to the
    conditioning limit) onto higher ones. Candidates stop when their step falls below 1e-13, and after
    every ``screen`` steps those whose tangents are still far from parallel (sin > 1e-3) or whose points are still
    apart (distance > 1e-6) stop too: no tangency is near them."""
    s, t = s.copy(), t.copy()
    live = np.arange(s.size)
    for it in range(steps):
        if live.size == 0:
            break
        ls, lt = s[live], t[live]
        x, x1, x2 = _eval_d2(P[live], ls)
        y, y1, y2 = _eval_d2(Q[live], lt)
        f0, f1, f2 = x[:, 0] - y[:, 0], x[:, 1] - y[:, 1], _cross(x1, y1)
        j00, j01, j10, j11 = x1[:, 0], -y1[:, 0], x1[:, 1], -y1[:, 1]
        j20, j21 = _cross(x2, y1), _cross(x1, y2)
        a00 = j00 * j00 + j10 * j10 + j20 * j20
        a01 = j00 * j01 + j10 * j11 + j20 * j21
        a11 = j01 * j01 + j11 * j11 + j21 * j21
        g0 = j00 * f0 + j10 * f1 + j20 * f2
        g1 = j01 * f0 + j11 * f1 + j21 * f2
        det = a00 * a11 - a01 * a01
        ok = np.abs(det) > 1e-300
        det = np.where(ok, det, 1.0)
        ns = np.where(ok, ls - (a11 * g0 - a01 * g1) / det, ls)
        nt = np.where(ok, lt - (a00 * g1 - a01 * g0) / det, lt)
        good = np.isfinite(ns) & np.isfinite(nt)
        ns = np.minimum(np.maximum(np.where(good, ns, ls), 0.0), 1.0)
        nt = np.minimum(np.maximum(np.where(good, nt, lt), 0.0), 1.0)
        moving = np.abs(ns - ls) + np.abs(nt - lt) > 1e-13  # below any contact's conditioning limit
        s[live], t[live] = ns, nt
        if (it + 1) % screen == 0:
            sin = np.abs(f2) / np.maximum(np.hypot(j00, j10) * np.hypot(j01, j11), 1e-300)
            moving &= (sin <= 1e-3) & (np.hypot(f0, f1) <= 1e-6)
        live = live[moving]
    x, dx = _eval_d1(P, s)
    y, dy = _eval_d1(Q, t)
    res = np.hypot(*(x - y).T)
    sin = np.abs(_cross(dx, dy)) / np.maximum(np.hypot(*dx.T) * np.hypot(*dy.T), 1e-300)
    return s, t, res, sin


#: Grid of parameter offsets on which the distance between the curves is sampled around a contact point.
_OFFSETS = np.logspace(-10, 0, 201)


def _gaps(A, B, u, v, sign_v):
    """Distances (2, H) from ``A(u + h)`` and ``A(u - h)`` to the curve B, h on ``_OFFSETS`` (NaN off [0, 1]);
    foot points by projection, starting from ``v`` moved along with A."""
    hs = _OFFSETS
    out = np.full((2, hs.size), np.nan)
    Ak = np.broadcast_to(A, (hs.size,) + A.shape)
    Bk = np.broadcast_to(B, (hs.size,) + B.shape)
    _, dp0 = _eval_d1(A[None], np.array([u]))
    _, dq0 = _eval_d1(B[None], np.array([v]))
    ratio = np.hypot(*dp0[0]) / max(np.hypot(*dq0[0]), 1e-300)
    for side, sg in enumerate((1.0, -1.0)):
        uu = u + sg * hs
        inside = (uu >= 0.0) & (uu <= 1.0)
        if not inside.any():
            continue
        p, _ = _eval_d1(Ak, np.clip(uu, 0.0, 1.0))
        vv = np.clip(v + sg * sign_v * hs * ratio, 0.0, 1.0)
        for _ in range(10):
            q, dq = _eval_d1(Bk, vv)
            vv = np.clip(vv + np.einsum("kd,kd->k", p - q, dq) / np.maximum(np.einsum("kd,kd->k", dq, dq), 1e-300),
                         0.0, 1.0)
        q, _ = _eval_d1(Bk, vv)
        out[side] = np.where(inside, np.hypot(*(p - q).T), np.nan)
    return out


def _first_above(d, gap, floor=0.0):
    """Offset at which a sampled distance first reaches ``gap`` (0 where that side does not exist, the last
    offset if never), or where it first falls back to half its running maximum above ``floor`` (a second
    contact lies beyond: the region ends at the hump between them)."""
    ok = np.isfinite(d)
    if not ok.any():
        return 0.0
    top = 0.0
    for j in np.flatnonzero(ok):
        if d[j] >= gap:
            return float(_OFFSETS[j])
        if top > floor and d[j] < 0.5 * top:
            return float(_OFFSETS[j - 1])
        top = max(top, d[j])
    return float(_OFFSETS[np.flatnonzero(ok)[-1]])


def _level_offset(d, level):
    """Offset where the sampled distance first reaches ``level``, interpolated linearly in (log h, log d) between
    the grid points around it (d grows like h^(k+1) there); 0 where the side does not exist."""
    ok = np.isfinite(d)
    if not ok.any():
        return 0.0
    k = np.flatnonzero(ok & (d >= level))
    if k.size == 0:
        return float(_OFFSETS[np.flatnonzero(ok)[-1]])
    j = int(k[0])
    if j == 0 or not ok[j - 1] or d[j - 1] <= 0:
        return float(_OFFSETS[j])
    la, lb = math.log(d[j - 1]), math.log(d[j])
    ha, hb = math.log(_OFFSETS[j - 1]), math.log(_OFFSETS[j])
    w = (math.log(level) - la) / (lb - la) if lb > la else 1.0
    return float(math.exp(ha + w * (hb - ha)))


def _contact_regions(P, Q, pid, s0, s1, t0, t1, delta, known=()):
    """Tangencies in the stalled boxes: ``[(pair, s, t, rho_s, rho_t)]``, one per contact region.

    The tangency system (:func:`_tangent_points`) locates a point of the region; since a contact of order k is
    only determined to eps^(1/(k+1)), the point is then centred in the parameter range where the curves stay
    within ``100 delta`` of each other (on each curve separately: both ends of that range move by the same
    amount when the distance grows like |u|^(k+1) on both sides), and the region cut out reaches to where
    the curves are ``CONTACT_GAP`` apart, so that the rest separates by clipping in a few rounds. Points
    inside a region already known are the same contact."""
    sc, tc = 0.5 * (s0 + s1), 0.5 * (t0 + t1)
    s, t, res, sin = _tangent_points(P[pid], Q[pid], sc, tc)
    ws, wt = s1 - s0, t1 - t0
    inside = (s >= s0 - ws) & (s <= s1 + ws) & (t >= t0 - wt) & (t <= t1 + wt)
    ok = inside & (res <= 1e3 * delta) & (sin <= 1e-6)
    regions = []
    for i in np.flatnonzero(ok):
        k = int(pid[i])
        if any(r[0] == k and abs(r[1] - s[i]) <= r[3] and abs(r[2] - t[i]) <= r[4] for r in list(known) + regions):
            continue
        _, dx = _eval_d1(P[k][None], s[i:i + 1])
        _, dy = _eval_d1(Q[k][None], t[i:i + 1])
        sign = 1.0 if float(dx[0] @ dy[0]) >= 0 else -1.0
        si, ti = float(s[i]), float(t[i])
        dp = _gaps(P[k], Q[k], si, ti, sign)
        dq = _gaps(Q[k], P[k], ti, si, sign)
        near = 100 * delta
        si = min(max(si + 0.5 * (_level_offset(dp[0], near) - _level_offset(dp[1], near)), 0.0), 1.0)
        ti = min(max(ti + 0.5 * (_level_offset(dq[0], near) - _level_offset(dq[1], near)), 0.0), 1.0)
        gap = max(CONTACT_GAP, 1e4 * delta)
        rs = max(_first_above(dp[0], gap, near), _first_above(dp[1], gap, near))
        rt = max(_first_above(dq[0], gap, near), _first_above(dq[1], gap, near))
        regions.append((k, si, ti, rs, rt))
    return regions


def _cut_box(pid, s0, s1, t0, t1, src, k, a, b, c, d):
    """Remove the rectangle ``[a, b] x [c, d]`` from every box of pair k: a box S x T meeting it becomes
    ``(S minus [a, b]) x T`` and ``(S within [a, b]) x (T minus [c, d])`` (up to four boxes). ``src`` follows
    the boxes kept (the new ones get -1)."""
    hit = (pid == k) & (s0 < b) & (s1 > a) & (t0 < d) & (t1 > c)
    if not hit.any():
        return pid, s0, s1, t0, t1, src
    rows = [(pid[~hit], s0[~hit], s1[~hit], t0[~hit], t1[~hit], src[~hit])]
    for i in np.flatnonzero(hit):
        pieces = []
        if s0[i] < a:
            pieces.append((s0[i], min(s1[i], a), t0[i], t1[i]))
        if s1[i] > b:
            pieces.append((max(s0[i], b), s1[i], t0[i], t1[i]))
        ma, mb = max(s0[i], a), min(s1[i], b)
        if mb > ma:
            if t0[i] < c:
                pieces.append((ma, mb, t0[i], min(t1[i], c)))
            if t1[i] > d:
                pieces.append((ma, mb, max(t0[i], d), t1[i]))
        for x in pieces:
            rows.append((np.array([k]),) + tuple(np.array([v]) for v in x) + (np.array([-1]),))
    return tuple(np.concatenate([r[j] for r in rows]) for j in range(6))


# --- Newton polishing and tangencies ---------------------------------------------------------------
def _newton(P, Q, s, t, steps=8):
    """Newton's method on ``P(s) - Q(t) = 0`` for each candidate (stacks aligned with s, t)."""
    s, t = s.copy(), t.copy()
    for _ in range(steps):
        x, dx = _eval_d1(P, s)
        y, dy = _eval_d1(Q, t)
        f = x - y
        det = dx[:, 0] * (-dy[:, 1]) - (-dy[:, 0]) * dx[:, 1]
        ok = np.abs(det) > 1e-300
        sd = np.where(ok, det, 1.0)
        ds = (f[:, 0] * (-dy[:, 1]) - (-dy[:, 0]) * f[:, 1]) / sd
        dt = (dx[:, 0] * f[:, 1] - f[:, 0] * dx[:, 1]) / sd
        ns = np.where(ok, s - ds, s)
        nt = np.where(ok, t - dt, t)
        # Newton steps that leave the curves (by more than a hair) are refused: the box centre is kept.
        inside = (ns >= -1e-9) & (ns <= 1 + 1e-9) & (nt >= -1e-9) & (nt <= 1 + 1e-9) & np.isfinite(ns) & np.isfinite(nt)
        s = np.where(inside, np.clip(ns, 0, 1), s)
        t = np.where(inside, np.clip(nt, 0, 1), t)
    x, dx = _eval_d1(P, s)
    y, dy = _eval_d1(Q, t)
    res = np.hypot(*(x - y).T)
    sin = np.abs(_cross(dx, dy)) / np.maximum(np.hypot(*dx.T) * np.hypot(*dy.T), 1e-300)
    return s, t, res, sin


def _tangent_point(P, Q, s, t, steps=30):
    """Gauss-Newton on ``P(s) - Q(t) = 0, P'(s) x Q'(t) = 0`` (a tangency, §7.3.1), one candidate (1-stacks)."""
    s, t = np.array([s], float), np.array([t], float)
    for _ in range(steps):
        x, x1, x2 = _eval_d2(P, s)
        y, y1, y2 = _eval_d2(Q, t)
        f = np.array([x[0, 0] - y[0, 0], x[0, 1] - y[0, 1], _cross(x1, y1)[0]])
        J = np.array([[x1[0, 0], -y1[0, 0]], [x1[0, 1], -y1[0, 1]],
                      [_cross(x2, y1)[0], _cross(x1, y2)[0]]])
        step, *_ = np.linalg.lstsq(J, -f, rcond=None)
        ns, nt = s + step[0], t + step[1]
        if not (np.isfinite(ns).all() and np.isfinite(nt).all()):
            break
        s, t = np.clip(ns, 0, 1), np.clip(nt, 0, 1)
        if np.abs(step).max() <= 1e-16:
            break
    x, _ = _eval_d1(P, s)
    y, _ = _eval_d1(Q, t)
    return float(s[0]), float(t[0]), float(np.hypot(*(x - y)[0]))


def _newton_all(jobs):
    """:func:`_newton` of the candidates of every ``(P, Q, s, t)`` of ``jobs`` as one stack (the steps run
    candidate by candidate, so each job gets what a run of its own gives); a list of ``(s, t, res, sin)``."""
    live = [k for k, (_, _, s, _) in enumerate(jobs) if s.size]
    out = [None] * len(jobs)
    if not live:
        return out
    P = np.concatenate([np.broadcast_to(jobs[k][0], (jobs[k][2].size,) + jobs[k][0].shape) for k in live])
    Q = np.concatenate([np.broadcast_to(jobs[k][1], (jobs[k][2].size,) + jobs[k][1].shape) for k in live])
    s, t, res, sin = _newton(P, Q, np.concatenate([jobs[k][2] for k in live]),
                             np.concatenate([jobs[k][3] for k in live]))
    cut = np.cumsum([0] + [jobs[k][2].size for k in live])
    for m, k in enumerate(live):
        sl = slice(cut[m], cut[m + 1])
        out[k] = (s[sl], t[sl], res[sl], sin[sl])
    return out


def _finish(P, Q, s, t, res_tol, merge_tol=1e-9, regions=(), newton=None):
    """Polish candidates of one piece pair, drop the false ones, merge duplicates and tangency clusters.

    ``regions`` are contact regions ``(s, t, rho_s, rho_t)`` found by clipping: their centres are tangencies
    as they are, and candidates polished into a region are that tangency again. Returns ``(s, t, tangent)``
    arrays, sorted by s. ``newton``: the result of :func:`_newton` on the candidates, when already done.
    """
    s, t, tan = _finish_candidates(P, Q, s, t, res_tol, merge_tol, newton)
    if not regions:
        return s, t, tan
    keep = np.ones(s.size, dtype=bool)
    for sr, tr, rs, rt in regions:
        keep &= ~((np.abs(s - sr) <= rs) & (np.abs(t - tr) <= rt))
    s = np.concatenate([s[keep], [r[0] for r in regions]])
    t = np.concatenate([t[keep], [r[1] for r in regions]])
    tan = np.concatenate([tan[keep], np.ones(len(regions), dtype=bool)])
    order = np.lexsort((t, s))
    return s[order], t[order], tan[order]


def _finish_candidates(P, Q, s, t, res_tol, merge_tol, newton=None):
    if s.size == 0:
        return np.zeros(0), np.zeros(0), np.zeros(0, dtype=bool)
    if newton is None:
        Pk = np.broadcast_to(P, (s.size,) + P.shape)
        Qk = np.broadcast_to(Q, (s.size,) + Q.shape)
        newton = _newton(Pk, Qk, s, t)
    s, t, res, sin = (x.copy() for x in newton)
    good = res <= res_tol
    # Newton converges only linearly onto a tangency (a double root, singular Jacobian): a candidate left short
    # with nearly parallel tangents gets the tangency system instead.
    near = ~good & (sin <= 1e-2) & (res <= 1e-4)
    for k in np.flatnonzero(near):
        ss, tt, r = _tangent_point(P[None], Q[None], s[k], t[k])
        if r <= res_tol:
            s[k], t[k], sin[k], good[k] = ss, tt, 0.0, True
    s, t, sin = s[good], t[good], sin[good]
    if s.size == 0:
        return s, t, np.zeros(0, dtype=bool)
    tan = sin <= TANGENT_TOL
    order = np.lexsort((t, s))
    s, t, tan = s[order], t[order], tan[order]
    out_s, out_t, out_tan = [], [], []
    i = 0
    while i < s.size:
        j = i + 1
        # Tangent candidates cluster within the width where the curves stay closer than rounding.
        while j < s.size:
            tol = 1e-5 if (tan[i:j].any() or tan[j]) else merge_tol
            if abs(s[j] - s[j - 1]) > tol or abs(t[j] - t[i]) > tol:
                break
            j += 1
        if tan[i:j].any():
            k = i + int(np.argmin(np.abs(s[i:j] - np.median(s[i:j]))))
            ss, tt, r = _tangent_point(P[None], Q[None], s[k], t[k])
            if r <= res_tol:
                out_s.append(ss), out_t.append(tt), out_tan.append(True)
            else:
                out_s.append(s[k]), out_t.append(t[k]), out_tan.append(True)
        else:
            out_s.append(s[i]), out_t.append(t[i]), out_tan.append(False)
        i = j
    return np.array(out_s), np.array(out_t), np.array(out_tan, dtype=bool)


# --- subdivision (§7.5) and interval subdivision (§7.6) ----------------------------------------------
def _seg_hits(p0, p1, q0, q1):
    """Intersection parameters of segments p0p1 and q0q1 (stacks); NaN where they do not cross."""
    d1, d2, r = p1 - p0, q1 - q0, q0 - p0
    den = _cross(d1, d2)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = _cross(r, d2) / den
        v = _cross(r, d1) / den
    # Nearly parallel (tangent) flat pieces: take the closest approach of their midpoints.
    par = np.abs(den) <= 1e-12 * np.hypot(*d1.T) * np.hypot(*d2.T)
    u = np.where(par, 0.5, u)
    v = np.where(par, 0.5, v)
    ok = (u >= -1e-9) & (u <= 1 + 1e-9) & (v >= -1e-9) & (v <= 1 + 1e-9)
    return np.where(ok, np.clip(u, 0, 1), np.nan), np.where(ok, np.clip(v, 0, 1), np.nan)


def _seg_closest(p0, p1, q0, q1):
    """Closest approach of segments p0p1 and q0q1 (stacks), over the four end-to-segment distances:
    ``(u, v, distance)``."""
    def foot(a, b, x):
        d = b - a
        dd = np.maximum(np.einsum("kd,kd->k", d, d), 1e-300)
        return np.clip(np.einsum("kd,kd->k", x - a, d) / dd, 0.0, 1.0)
    cands = []
    for u_fixed, pt in ((0.0, p0), (1.0, p1)):
        v = foot(q0, q1, pt)
        cands.append((np.full(v.shape, u_fixed), v, np.hypot(*(q0 + v[:, None] * (q1 - q0) - pt).T)))
    for v_fixed, pt in ((0.0, q0), (1.0, q1)):
        u = foot(p0, p1, pt)
        cands.append((u, np.full(u.shape, v_fixed), np.hypot(*(p0 + u[:, None] * (p1 - p0) - pt).T)))
    us, vs, ds = (np.stack(x) for x in zip(*cands))
    k = np.argmin(ds, axis=0)
    idx = np.arange(us.shape[1])
    return us[k, idx], vs[k, idx], ds[k, idx]


def _subdivision(P, Q, flat=1e-7, max_tasks=MAX_TASKS, max_levels=60):
    """§7.5: boxes of the control polygons; halve both curves; flat pieces meet as line segments."""
    cp, cq = P[None].copy(), Q[None].copy()
    s0, s1 = np.zeros(1), np.ones(1)
    t0, t1 = np.zeros(1), np.ones(1)
    out_s, out_t = [], []
    margin = 64 * EPS
    for _ in range(max_levels):
        if s0.size == 0:
            break
        xp = cp[:, :, :2] / cp[:, :, 2:]
        xq = cq[:, :, :2] / cq[:, :, 2:]
        lo_p, hi_p = xp.min(axis=1), xp.max(axis=1)
        lo_q, hi_q = xq.min(axis=1), xq.max(axis=1)
        meet = np.all((lo_p <= hi_q + margin) & (lo_q <= hi_p + margin), axis=1)
        cp, cq, xp, xq, s0, s1, t0, t1 = (x[meet] for x in (cp, cq, xp, xq, s0, s1, t0, t1))
        fp = _flatness(xp) <= flat
        fq = _flatness(xq) <= flat
        both = fp & fq
        if both.any():
            u, v = _seg_hits(xp[both, 0], xp[both, -1], xq[both, 0], xq[both, -1])
            # Flat pieces that touch (a tangency) may have chords that miss by up to the flatness: their closest
            # approach is a candidate too (the polish decides).
            nu, nv, dist = _seg_closest(xp[both, 0], xp[both, -1], xq[both, 0], xq[both, -1])
            miss = ~np.isfinite(u) & (dist <= 4 * flat)
            u, v = np.where(miss, nu, u), np.where(miss, nv, v)
            hit = np.isfinite(u)
            out_s.append((s0[both] + (s1[both] - s0[both]) * u)[hit])
            out_t.append((t0[both] + (t1[both] - t0[both]) * v)[hit])
        rest = ~both
        cp, cq, s0, s1, t0, t1 = (x[rest] for x in (cp, cq, s0, s1, t0, t1))
        if s0.size == 0:
            break
        if s0.size * 4 > max_tasks:
            raise ConvergenceError(f"Bézier subdivision exceeded its work bound of {max_tasks} sub-curve pairs")
        pl, pr = _halves(cp)
        ql, qr = _halves(cq)
        sm, tm = 0.5 * (s0 + s1), 0.5 * (t0 + t1)
        cp = np.concatenate([pl, pl, pr, pr])
        cq = np.concatenate([ql, qr, ql, qr])
        s0, s1 = np.concatenate([s0, s0, sm, sm]), np.concatenate([sm, sm, s1, s1])
        t0, t1 = np.concatenate([t0, tm, t0, tm]), np.concatenate([tm, t1, tm, t1])
    else:
        raise ConvergenceError(f"Bézier subdivision did not finish in {max_levels} levels")
    cat = (lambda xs: np.concatenate(xs) if xs else np.zeros(0))
    return cat(out_s), cat(out_t)


def _flatness(x):
    """Largest distance of the control points from the chord (the flatness test of §7.5), per curve."""
    d = x[:, -1] - x[:, 0]
    ln = np.hypot(d[:, 0], d[:, 1])
    rel = x - x[:, :1]
    dist_chord = np.abs(_cross(rel, d[:, None, :])) / np.maximum(ln, 1e-300)[:, None]
    dist_pt = np.hypot(rel[..., 0], rel[..., 1])
    return np.where(ln[:, None] > 0, dist_chord, dist_pt).max(axis=1)


def _monotone_breaks(h):
    """Parameters in (0, 1) where x' or y' vanishes (§7.6): roots of ``X'W - XW'`` and ``Y'W - YW'``."""
    w = h[:, 2]
    out = []
    for c in range(2):
        x = h[:, c]
        if np.allclose(w, w[0]):
            num = bn.hodograph(x)
        else:
            num = bn.multiply(bn.hodograph(x), w) - bn.multiply(x, bn.hodograph(w))
        if np.any(np.abs(num) > 1e-14 * max(1.0, np.abs(num).max())) and num.size > 1:
            r = bernstein_roots(num)
            out.append(r[(r > 1e-12) & (r < 1 - 1e-12)])
    return np.unique(np.concatenate(out)) if out else np.zeros(0)


def _interval(P, Q, small=1e-7, max_tasks=MAX_TASKS, max_levels=80):
    """§7.6: monotone pieces; the ends of a monotone piece span its bounding box; halve by evaluation."""
    def pieces(h):
        br = np.concatenate([[0.0], _monotone_breaks(h), [1.0]])
        return br[:-1], br[1:]

    def ev(h, u):
        return bn.project(bn.horner(h, u))

    a0, a1 = pieces(P)
    b0, b1 = pieces(Q)
    s0 = np.repeat(a0, b0.size)
    s1 = np.repeat(a1, b0.size)
    t0 = np.tile(b0, a0.size)
    t1 = np.tile(b1, a0.size)
    ps0, ps1, qt0, qt1 = ev(P, s0), ev(P, s1), ev(Q, t0), ev(Q, t1)
    out_s, out_t = [], []
    margin = 64 * EPS
    for _ in range(max_levels):
        if s0.size == 0:
            break
        lo_p, hi_p = np.minimum(ps0, ps1), np.maximum(ps0, ps1)
        lo_q, hi_q = np.minimum(qt0, qt1), np.maximum(qt0, qt1)
        meet = np.all((lo_p <= hi_q + margin) & (lo_q <= hi_p + margin), axis=1)
        s0, s1, t0, t1, ps0, ps1, qt0, qt1 = (x[meet] for x in (s0, s1, t0, t1, ps0, ps1, qt0, qt1))
        sp = np.hypot(*(ps1 - ps0).T) <= small
        sq = np.hypot(*(qt1 - qt0).T) <= small
        both = sp & sq
        if both.any():
            u, v = _seg_hits(ps0[both], ps1[both], qt0[both], qt1[both])
            # A tangency at the end of a monotone piece (an extremum): the chords may touch only within rounding.
            nu, nv, dist = _seg_closest(ps0[both], ps1[both], qt0[both], qt1[both])
            miss = ~np.isfinite(u) & (dist <= small)
            u, v = np.where(miss, nu, u), np.where(miss, nv, v)
            hit = np.isfinite(u)
            out_s.append((s0[both] + (s1[both] - s0[both]) * u)[hit])
            out_t.append((t0[both] + (t1[both] - t0[both]) * v)[hit])
        rest = ~both
        s0, s1, t0, t1, ps0, ps1, qt0, qt1 = (x[rest] for x in (s0, s1, t0, t1, ps0, ps1, qt0, qt1))
        if s0.size == 0:
            break
        if s0.size * 4 > max_tasks:
            raise ConvergenceError(f"interval subdivision exceeded its work bound of {max_tasks} box pairs")
        sm, tm = 0.5 * (s0 + s1), 0.5 * (t0 + t1)
        pm, qm = ev(P, sm), ev(Q, tm)
        s0, s1 = np.concatenate([s0, s0, sm, sm]), np.concatenate([sm, sm, s1, s1])
        t0, t1 = np.concatenate([t0, tm, t0, tm]), np.concatenate([tm, t1, tm, t1])
        ps0, ps1 = np.concatenate([ps0, ps0, pm, pm]), np.concatenate([pm, pm, ps1, ps1])
        qt0, qt1 = np.concatenate([qt0, qm, qt0, qm]), np.concatenate([qm, qt1, qm, qt1])
    else:
        raise ConvergenceError(f"interval subdivision did not finish in {max_levels} levels")
    cat = (lambda xs: np.concatenate(xs) if xs else np.zeros(0))
    return cat(out_s), cat(out_t)


# --- implicitization (§17.6) -------------------------------------------------------------------------
def implicit_matrix_forms(h):
    """The Bézout matrix of §17.6 as linear forms: array ``(n, n, 3)``; ``M(X, Y, W) = forms @ (X, Y, W)``.

    ``l_km(X) = C(n,k) C(n,m) det[X; P_k; P_m]`` in homogeneous coordinates, ``L_ij = sum_{m <= min(i,j),
    k+m = i+j+1} l_km``; row r, column c hold ``L_(n-1-r, n-1-c)`` so that ``M (s^(n-1), s^(n-2)(1-s), ...,
    (1-s)^(n-1)) = 0`` on the curve (17.10), (17.12), and ``det M = 0`` is the implicit equation.
    """
    n = h.shape[0] - 1
    lkm = {}
    for k in range(n + 1):
        for m in range(k):
            lkm[k, m] = math.comb(n, k) * math.comb(n, m) * np.cross(h[k], h[m])
    forms = np.zeros((n, n, 3))
    for i in range(n):
        for j in range(n):
            acc = np.zeros(3)
            for m in range(min(i, j) + 1):
                k = i + j + 1 - m
                if k <= n and k > m:
                    acc += lkm[k, m]
            forms[n - 1 - i, n - 1 - j] = acc
    return forms


def _poly_det(M):
    """Determinant of a square matrix of Bernstein polynomials (entries ``(deg+1,)``), by Laplace on column sets."""
    n = len(M)
    memo = {}

    def minor(row, cols):
        if row == n:
            return np.array([1.0])
        key = (row, cols)
        if key in memo:
            return memo[key]
        acc = None
        sign = 1.0
        for idx, c in enumerate(cols):
            term = bn.multiply(M[row][c], minor(row + 1, cols[:idx] + cols[idx + 1:]))
            term = term if sign > 0 else -term
            acc = term if acc is None else acc + term
            sign = -sign
        memo[key] = acc
        return acc
    return minor(0, tuple(range(n)))


def _implicit(P, Q):
    """§7.4 / §17.8: implicitize P (degree <= 5), substitute Q, roots in t, inversion for s."""
    n = P.shape[0] - 1
    if n > 5:
        raise DegreeError(f"implicitization is reliable only up to degree 5 in double precision (§7.4); "
                          f"curve 1 has degree {n}; use method='clip'")
    forms = implicit_matrix_forms(P)
    M = [[Q @ forms[r, c] for c in range(n)] for r in range(n)]
    g = _poly_det(M)
    if not np.any(np.abs(g) > 1e-13 * np.abs(g).max(initial=0.0)) or not np.any(g):
        return np.zeros(0), np.zeros(0), True  # the second curve lies on the first one's algebraic curve
    rtol = 1e3 * g.size * EPS
    ts, mults = bernstein_roots(g, multiplicities=True, rtol=rtol)
    s_out, t_out = [], []
    for t in ts:
        q = bn.de_casteljau(Q, t)
        A = np.tensordot(forms, q, axes=([2], [0]))
        if n == 1:
            cands = [_project_param(P, q[:2] / q[2])]
        else:
            _, _, vt = np.linalg.svd(A)
            v = vt[-1]
            cands = []
            for i in range(n - 1):
                den = v[i] + v[i + 1]
                if abs(den) > 1e-8 * np.abs(v).max():
                    cands.append(v[i] / den)
            if not cands:
                cands = [_project_param(P, q[:2] / q[2])]
        for s in cands[:1]:
            if -1e-7 <= s <= 1 + 1e-7:
                s_out.append(min(max(s, 0.0), 1.0))
                t_out.append(t)
    return np.array(s_out), np.array(t_out), False


def _project_param(h, p):
    """Parameter of the point of the Bézier curve ``h`` (homogeneous) closest to p: roots of (C - p).C' = 0."""
    x = h[:, :2]
    w = h[:, 2]
    # C = X/W, C' = (X'W - XW')/W^2: (X - pW).(X'W - XW') = 0 is polynomial.
    xw = [bn.multiply(bn.hodograph(x[:, c]), w) - bn.multiply(x[:, c], bn.hodograph(w)) for c in range(2)]
    f = sum(bn.multiply(x[:, c] - p[c] * w, xw[c]) for c in range(2))
    cands = [0.0, 1.0]
    if np.any(f):
        cands += list(bernstein_roots(f))
    cands = np.array(cands)
    pts = bn.project(bn.de_casteljau(h, cands))
    return float(cands[np.argmin(np.hypot(*(pts - p).T))])


# --- overlaps (coincident pieces) --------------------------------------------------------------------
def _piece_overlaps(P, Q, tol):
    """Coincident ranges of two Bézier pieces: ends of the shared piece are ends of one of them (§7.1)."""
    contacts = []
    for u, h_from, h_to, first in ((0.0, P, Q, True), (1.0, P, Q, True), (0.0, Q, P, False), (1.0, Q, P, False)):
        pt = bn.project(bn.de_casteljau(h_from, u))
        v = _project_param(h_to, pt)
        q = bn.project(bn.de_casteljau(h_to, v))
        if np.hypot(*(q - pt)) <= tol:
            contacts.append((u, v) if first else (v, u))
    uniq = []
    for c in contacts:
        if all(abs(c[0] - d[0]) > 1e-9 or abs(c[1] - d[1]) > 1e-9 for d in uniq):
            uniq.append(c)
    found = []
    bez = (P.shape[0] - 1) * (Q.shape[0] - 1)
    for i in range(len(uniq)):
        for j in range(i + 1, len(uniq)):
            (sa, ta), (sb, tb) = sorted([uniq[i], uniq[j]])
            if sb - sa <= 1e-9 or abs(tb - ta) <= 1e-9:
                continue
            # More than mn shared points of two degree m, n curves mean a shared component (Bezout).
            k = bez + 2
            ss = sa + (sb - sa) * (np.arange(1, k + 1) / (k + 1))
            pts = bn.project(bn.de_casteljau(P, ss))
            okay = True
            for p, fr in zip(pts, np.arange(1, k + 1) / (k + 1)):
                v = _project_param_near(Q, p, ta + (tb - ta) * fr, min(ta, tb), max(ta, tb))
                q = bn.project(bn.de_casteljau(Q, v))
                if np.hypot(*(q - p)) > tol:
                    okay = False
                    break
            if okay:
                found.append(((sa, sb), (ta, tb)))
    return found


def _project_param_near(h, p, guess, lo, hi):
    """Closest point on the sub-range [lo, hi] (global roots, then restricted)."""
    v = _project_param_range(h, p, lo, hi)
    return v if v is not None else guess


def _project_param_range(h, p, lo, hi):
    x = h[:, :2]
    w = h[:, 2]
    xw = [bn.multiply(bn.hodograph(x[:, c]), w) - bn.multiply(x[:, c], bn.hodograph(w)) for c in range(2)]
    f = sum(bn.multiply(x[:, c] - p[c] * w, xw[c]) for c in range(2))
    cands = [lo, hi]
    if np.any(f):
        r = bernstein_roots(f)
        cands += list(r[(r >= lo) & (r <= hi)])
    cands = np.array(cands)
    pts = bn.project(bn.de_casteljau(h, cands))
    return float(cands[np.argmin(np.hypot(*(pts - p).T))])


# --- the public functions ---------------------------------------------------------------------------
class Intersections:
    """The full answer of :func:`intersections`, parameters in the input curves' own parametrization.

    - ``params (k, 2)``: ``(s, t)`` of each isolated common point, sorted by s; ``points (k, 2)`` on curve 1.
    - ``contact (k,)``: the order of contact, 0 for a transversal crossing, k >= 1 where the curves touch with
      k matching derivatives (an intersection of multiplicity k + 1, §7.1); ``tangent`` is ``contact >= 1``.
    - ``exact (k,)``: True where the answer is an input, not a computation: a shared end or interpolated
      control point (bit-equal), or an end of one curve that lies on the other (that parameter is the end's).
    - ``accuracy (k,)``: the stated error bound of the parameters: 0 for exact ones, 4 ULP for crossings,
      ``eps^(1/(k+1))`` (the conditioning limit of a contact of order k) for tangencies.
    - ``overlaps``: ``[((s0, s1), (t0, t1))]`` where the curves coincide (t0 belongs to s0); their ends are not
      repeated in ``params``.
    """

    def __init__(self, params, points, contact, overlaps, exact=None, accuracy=None):
        self.params, self.points, self.overlaps = params, points, overlaps
        self.contact = np.asarray(contact, dtype=int)
        self.tangent = self.contact >= 1
        k = self.params.shape[0]
        self.exact = np.zeros(k, dtype=bool) if exact is None else np.asarray(exact, dtype=bool)
        self.accuracy = np.zeros(k) if accuracy is None else np.asarray(accuracy, dtype=float)

    def __len__(self):
        return self.params.shape[0]

    def __repr__(self):
        return (f"Intersections({len(self)} points, {int(self.tangent.sum())} tangent, {int(self.exact.sum())} "
                f"exact, {len(self.overlaps)} overlaps)")


def _box_meet(h1, h2, margin):
    x1 = h1[:, :2] / h1[:, 2:]
    x2 = h2[:, :2] / h2[:, 2:]
    return bool(np.all((x1.min(0) <= x2.max(0) + margin) & (x2.min(0) <= x1.max(0) + margin)))


def _pair_candidates(P, Q, method, max_tasks):
    """``(s, t, regions)``: candidate parameters of one normalized piece pair, and (clipping only) the contact
    regions found on the way, ``[(s, t, rho_s, rho_t)]``."""
    if method == "clip" or method == "implicit":
        if method == "implicit":
            s, t, on_curve = _implicit(P, Q)
            if not on_curve:
                return s, t, []
        # (implicit: not caught as an overlap, the same algebraic curve on disjoint pieces; clipping decides)
        regions = []
        _, s, t, _ = _clip_engine(P[None], Q[None], max_tasks=max_tasks, regions=regions)
        return s, t, [r[1:] for r in regions]
    if method == "subdivision":
        return _subdivision(P, Q, max_tasks=max_tasks) + ([],)
    return _interval(P, Q, max_tasks=max_tasks) + ([],)


#: Piece pairs clipped together in one run of the engine (bounds the live sub-pairs at this many times max_tasks).
CLIP_CHUNK = 256


def _all_candidates(pairs, method, max_tasks):
    """:func:`_pair_candidates` of every ``(P, Q)`` of ``pairs``, in order. Bézier clipping runs the pairs of one
    shape and one rounding margin as one stack (the engine works pair by pair inside the stack, so each pair's
    candidates and contact regions are those of a run on its own)."""
    if method != "clip":
        return [_pair_candidates(P, Q, method, max_tasks) for P, Q in pairs]
    out = [None] * len(pairs)
    groups = {}
    shapes = {}
    for k, (P, Q) in enumerate(pairs):
        shapes.setdefault((P.shape, Q.shape), []).append(k)
    for (sp, sq), members in shapes.items():
        deltas = _clip_delta(np.stack([pairs[k][0] for k in members]), np.stack([pairs[k][1] for k in members]))
        for k, delta in zip(members, deltas.tolist()):
            groups.setdefault((sp, sq, delta), []).append(k)
    for (_, _, delta), members in groups.items():
        for c in range(0, len(members), CLIP_CHUNK):
            idx = members[c:c + CLIP_CHUNK]
            regions = []
            P = np.stack([pairs[k][0] for k in idx])
            Q = np.stack([pairs[k][1] for k in idx])
            pid, s, t, _ = _clip_engine(P, Q, max_tasks=max_tasks, regions=regions, delta=delta)
            for m, k in enumerate(idx):
                mine = pid == m
                out[k] = (s[mine], t[mine], [r[1:] for r in regions if r[0] == m])
    return out


def _sub_ranges(ranges):
    """The complement in [0, 1] of a union of ranges, as a list of (a, b) with b - a > 0."""
    pts = sorted((min(r), max(r)) for r in ranges)
    out, cur = [], 0.0
    for a, b in pts:
        if a > cur + 1e-12:
            out.append((cur, a))
        cur = max(cur, b)
    if cur < 1 - 1e-12:
        out.append((cur, 1.0))
    return out


def intersections(c1, c2, method="clip", tol=1e-9, max_tasks=MAX_TASKS):
    """All intersections of two planar curves, with contact orders, exact flags and coincident ranges.

    ``tol`` is the distance (relative to the size of the curves) under which points count as common.
    Order of work: (1) bit-equal exact points (shared ends, interpolated control points) are answers as they
    are; (2) coincident pieces (:func:`overlaps`); (3) the chosen method finds candidates on the similarity-
    normalized pieces, which :func:`_finish` polishes and classifies; (4) crossings are polished again on the
    original control points with the compensated residual (:func:`~cagd_wb.core.intersect.exact.polish`), and
    a hit at an end of either piece whose end lies on the other curve gets the end's exact parameter.
    """
    if method not in METHODS:
        raise GeometryError(f"unknown intersection method {method!r}; use one of {', '.join(METHODS)}")
    tol = as_tolerance(tol, "tol")
    max_tasks = as_count(max_tasks, "max_tasks", minimum=1)
    A0 = _as_curve(c1, "curve 1")
    B0 = _as_curve(c2, "curve 2")
    centre, r = _normalizer(A0, B0)
    HA = _apply_stack(np.stack([h for h, *_ in A0]), centre, r)
    HB = _apply_stack(np.stack([h for h, *_ in B0]), centre, r)
    A = [(h, a, b) for h, (_, a, b, _) in zip(HA, A0)]
    B = [(h, a, b) for h, (_, a, b, _) in zip(HB, B0)]
    res_tol = max(tol, 1e-12)
    rows = _exact_rows(c1, c2)  # (s, t, contact, exact)
    ovl = []
    # Only piece pairs whose control-point boxes meet (sort and sweep), and the coincident-piece search only
    # where two piece ends lie near the other piece's hull (:mod:`cagd_wb.core.intersect.pairs`).
    ia, ib = box_pairs(*piece_boxes(HA), *piece_boxes(HB), 1e-9)
    search = maybe_overlapping(HA[ia], HB[ib], tol)
    jobs = []  # (piece of curve 1, piece of curve 2, sub-piece of P, its range u0, u1)
    for i, j, look in zip(ia.tolist(), ib.tolist(), search.tolist()):
        hp, a0, a1 = A[i]
        hq, b0, b1 = B[j]
        local_ovl = _piece_overlaps(hp, hq, tol) if look else []
        for (sa, sb), (ta, tb) in local_ovl:
            ovl.append([_at(a0, a1, sa), _at(a0, a1, sb), _at(b0, b1, ta), _at(b0, b1, tb)])
        if not local_ovl:
            jobs.append((i, j, hp, 0.0, 1.0))
            continue
        for u, v in _sub_ranges([o[0] for o in local_ovl]):
            hs = bn.segment(hp, u, v)
            if _box_meet(hs, hq, 1e-9):
                jobs.append((i, j, hs, u, v))
    found = _all_candidates([(hs, B[j][0]) for _, j, hs, _, _ in jobs], method, max_tasks)
    newton = _newton_all([(hs, B[j][0], s, t) for (_, j, hs, _, _), (s, t, _) in zip(jobs, found)])
    done = []  # (job, s, t, contact order) with the crossings polished below, all pairs as one stack
    for k, ((i, j, hs, u0, u1), (s, t, regions), nw) in enumerate(zip(jobs, found, newton)):
        s, t, tan = _finish(hs, B[j][0], s, t, res_tol, regions=regions, newton=nw)
        s = u0 + (u1 - u0) * s
        if s.size:
            done.append((k, s, t, _contact_orders(A[i][0], B[j][0], s, t, tan)))
    _polish_crossings([(A0[jobs[k][0]][0], B0[jobs[k][1]][0], s, t, order == 0) for k, s, t, order in done])
    for k, s, t, order in done:
        i, j = jobs[k][0], jobs[k][1]
        (_, a0, a1), (_, b0, b1) = A[i], B[j]
        for si, ti, ki, ex in zip(*_snap_all(A0[i][0], B0[j][0], s, t, order)):
            rows.append((_at(a0, a1, si), _at(b0, b1, ti), ki, ex))
    ovl = _join_ranges(ovl)
    arr = np.array(rows, dtype=float).reshape(-1, 4)
    arr = _drop_in_overlaps(arr, ovl, c1, c2)
    arr = _dedupe(arr, c1, c2)
    params = arr[:, :2]
    contact = arr[:, 2].astype(int)
    exact = arr[:, 3].astype(bool)
    points = _evaluate(c1, params[:, 0]) if len(arr) else np.zeros((0, 2))
    accuracy = np.where(exact, 0.0, np.where(contact >= 1, EPS ** (1.0 / (contact + 1.0)),
                                             4 * np.spacing(np.abs(params).max(axis=1, initial=0.0))))
    return Intersections(params, points, contact, [((a, b), (c, d)) for a, b, c, d in ovl], exact, accuracy)


def _at(a0, a1, u):
    """The global parameter of the local ``u`` on a piece over ``[a0, a1]``; the ends map exactly."""
    if u == 0.0:
        return float(a0)
    if u == 1.0:
        return float(a1)
    return float(a0 + (a1 - a0) * u)


def _exact_rows(c1, c2):
    """Rows ``(s, t, contact, True)`` for the bit-equal exact points of the two curves (see :func:`exact_points`).

    Their contact order is measured where the curves leave the point; a shared end of two edges of a smooth
    wire is a tangency (contact >= 1)."""
    rows = []
    for u, p in exact_points(c1):
        for v, q in exact_points(c2):
            if p[0] == q[0] and p[1] == q[1]:
                rows.append((u, v, _contact_at(c1, c2, u, v), True))
    return rows


def _contact_at(c1, c2, u, v):
    """Contact order of the curves at their common point ``c1(u) = c2(v)`` (global parameters)."""
    A, B = _as_curve(c1, "curve 1"), _as_curve(c2, "curve 2")
    centre, r = _normalizer(A, B)

    def piece(pieces, x):
        for h, a, b, _ in pieces:
            if a <= x <= b:
                return _apply(h, centre, r), (0.0 if x == a else 1.0 if x == b else (x - a) / (b - a))
        h, a, b, _ = pieces[-1]
        return _apply(h, centre, r), 1.0
    hp, s = piece(A, u)
    hq, t = piece(B, v)
    _, _, _, sin = _newton(hp[None], hq[None], np.array([s]), np.array([t]), steps=0)
    return contact_order(hp, hq, s, t) if sin[0] <= 1e-4 else 0


def _contact_orders(hp, hq, s, t, tan):
    """The order of contact of each candidate of one piece pair (normalized pieces): 0 where not tangent, and
    a near-parallel candidate with one root in its disc is a (very shallow) crossing too."""
    return np.array([contact_order(hp, hq, float(si), float(ti)) if g else 0 for si, ti, g in zip(s, t, tan)],
                    dtype=int)


def _polish_crossings(items):
    """Compensated Newton polishing (:func:`~cagd_wb.core.intersect.exact.polish_stack`) of the crossings of
    every ``(ho, hr, s, t, cross)`` of ``items`` at once, in place: ``ho``, ``hr`` are the pieces' original
    homogeneous control points (unnormalized, so that no rounding of the normalization enters)."""
    items = [it for it in items if it[4].any()]
    if not items:
        return
    H1 = np.concatenate([np.broadcast_to(ho, (int(c.sum()),) + ho.shape) for ho, _, _, _, c in items])
    H2 = np.concatenate([np.broadcast_to(hr, (int(c.sum()),) + hr.shape) for _, hr, _, _, c in items])
    group = np.concatenate([np.full(int(c.sum()), g) for g, (*_, c) in enumerate(items)])
    s, t = polish_stack(H1, H2, np.concatenate([it[2][it[4]] for it in items]),
                        np.concatenate([it[3][it[4]] for it in items]), group)
    for g, (_, _, si, ti, c) in enumerate(items):
        mine = group == g
        si[c], ti[c] = s[mine], t[mine]


def _snap_all(ho, hr, s, t, order):
    """Final answers of one piece pair: ``(s, t, contact, exact)`` lists in the pieces' local parameters, each
    hit next to a piece end tried on the end (:func:`_snap_to_ends`)."""
    out_s, out_t, out_k, out_e = [], [], [], []
    for i in range(s.size):
        si, ti, ex = _snap_to_ends(ho, hr, float(s[i]), float(t[i]))
        out_s.append(si), out_t.append(ti), out_k.append(int(order[i])), out_e.append(ex)
    return out_s, out_t, out_k, out_e


#: Parameter distance from a piece end within which a hit is tried on the end itself.
SNAP_WIDTH = 1e-6


def _snap_to_ends(ho, hr, s, t):
    """``(s, t, exact)``: a hit next to an end of either piece moves onto the end when that end lies on the other
    curve to rounding (the compensated distance at the end, with the other parameter re-solved, is at most a
    few rounding units of the point's size and the parameter's ULP times the speed)."""
    for which in (0, 1):
        u = s if which == 0 else t
        for end in (0.0, 1.0):
            if abs(u - end) > SNAP_WIDTH:
                continue
            if which == 0:
                v, dist = polish_on_end(ho, hr, end, t)
            else:
                v, dist = polish_on_end(hr, ho, end, s)
            here = residual_norm(ho, hr, np.array([s]), np.array([t]))[0]
            h_end, h_other = (ho, hr) if which == 0 else (hr, ho)
            size = float(np.abs(h_end[:, :2] / h_end[:, 2:]).max() + np.abs(h_other[:, :2] / h_other[:, 2:]).max())
            speed = float(np.abs(np.diff(h_other[:, :2] / h_other[:, 2:], axis=0)).max()) * h_other.shape[0]
            if dist <= max(here, 4 * EPS * size + 2 * np.spacing(max(abs(v), 1e-300)) * speed):
                if which == 0:
                    s, t = end, v
                else:
                    s, t = v, end
                return s, t, True
    return s, t, False


def _join_ranges(out):
    """Overlap ranges ``[s0, s1, t0, t1]`` of consecutive B-spline pieces joined where they continue each other."""
    out = sorted(out)
    joined = []
    for o in out:
        if joined and abs(o[0] - joined[-1][1]) <= 1e-12 * max(1.0, abs(o[0])) and \
                abs(o[2] - joined[-1][3]) <= 1e-9 * max(1.0, abs(o[2])):
            joined[-1][1], joined[-1][3] = o[1], o[3]
        else:
            joined.append(list(o))
    return joined


def _drop_in_overlaps(arr, ovl, c1, c2):
    """Rows that lie on a coincident range (its ends, the joints of pieces inside it) belong to the overlap."""
    if not ovl or arr.shape[0] == 0:
        return arr
    w1, w2 = 1e-9 * _span(c1), 1e-9 * _span(c2)
    keep = np.ones(arr.shape[0], dtype=bool)
    for s0, s1, t0, t1 in ovl:
        on_s = (arr[:, 0] >= min(s0, s1) - w1) & (arr[:, 0] <= max(s0, s1) + w1)
        on_t = (arr[:, 1] >= min(t0, t1) - w2) & (arr[:, 1] <= max(t0, t1) + w2)
        keep &= ~(on_s & on_t)
    return arr[keep]


def _evaluate(c, s):
    from cagd_wb.core.bspline import BSplineCurve  # local: bspline imports bezier
    if isinstance(c, BSplineCurve) and not c.periodic:
        return spline_points(c, s)[:, :2]  # de Boor at the few points: no Bézier extraction of a long curve
    if isinstance(c, (BezierCurve,)) or hasattr(c, "evaluate"):
        pts = np.asarray(c.evaluate(s))
    else:
        pts = BezierCurve(np.asarray(c, dtype=float)).evaluate(s)
    return pts[:, :2]


def _dedupe(arr, c1, c2):
    """Merge rows ``(s, t, contact, exact)`` found twice (shared piece ends, split points, exact points found
    again by the method): an exact row wins, the highest contact order stays; sorted by s."""
    if arr.shape[0] == 0:
        return arr
    arr = arr[np.lexsort((-arr[:, 3], arr[:, 1], arr[:, 0]))]
    span1, span2 = _span(c1), _span(c2)
    keep = []
    for i in range(arr.shape[0]):
        for j in keep:
            near = 1e-5 if (arr[i, 2] or arr[j, 2]) else 1e-9
            if abs(arr[i, 0] - arr[j, 0]) <= near * span1 and abs(arr[i, 1] - arr[j, 1]) <= near * span2:
                if arr[i, 3] and not arr[j, 3]:
                    arr[j, :2], arr[j, 3] = arr[i, :2], 1.0
                arr[j, 2] = max(arr[j, 2], arr[i, 2])
                break
        else:
            keep.append(i)
    out = arr[keep]
    return out[np.lexsort((out[:, 1], out[:, 0]))]


def _span(c):
    if hasattr(c, "domain"):
        a, b = c.domain
        return b - a
    if hasattr(c, "interval"):
        a, b = c.interval
        return b - a
    return 1.0


def intersect(c1, c2, method="clip", tol=1e-9, max_tasks=MAX_TASKS):
    """``(k, 2)`` array of ``(s, t)`` with ``c1(s) = c2(t)``, sorted by s (ch. 7).

    ``method`` is ``"clip"`` (§7.7), ``"subdivision"`` (§7.5), ``"interval"`` (§7.6) or ``"implicit"`` (§7.4,
    curve 1 of degree <= 5). A tangency appears once; for coincident curves the ends of the shared piece appear.
    More than ``max_tasks`` live sub-problems raise :class:`ConvergenceError`.
    """
    return intersections(c1, c2, method, tol, max_tasks).params


def overlaps(c1, c2, tol=1e-9):
    """Parameter ranges ``[((s0, s1), (t0, t1)), ...]`` where the curves coincide (t0 belongs to s0)."""
    tol = as_tolerance(tol, "tol")
    A = _as_curve(c1, "curve 1")
    B = _as_curve(c2, "curve 2")
    centre, r = _normalizer(A, B)
    HA = _apply_stack(np.stack([h for h, *_ in A]), centre, r)
    HB = _apply_stack(np.stack([h for h, *_ in B]), centre, r)
    ia, ib = box_pairs(*piece_boxes(HA), *piece_boxes(HB), 1e-9)  # the pairs whose boxes meet (sort and sweep)
    search = maybe_overlapping(HA[ia], HB[ib], tol)
    out = []
    for i, j in zip(ia[search].tolist(), ib[search].tolist()):
        (_, a0, a1, _), (_, b0, b1, _) = A[i], B[j]
        for (sa, sb), (ta, tb) in _piece_overlaps(HA[i], HB[j], tol):
            out.append([a0 + (a1 - a0) * sa, a0 + (a1 - a0) * sb, b0 + (b1 - b0) * ta, b0 + (b1 - b0) * tb])
    return [((a, b), (c, d)) for a, b, c, d in _join_ranges(out)]


def intersect_line(curve, line, multiplicities=False):
    """Parameters where a (rational) Bézier or B-spline curve meets the line ``a x + b y + c = 0`` (§9.5).

    ``line`` is ``(a, b, c)`` or two points ``((x0, y0), (x1, y1))``. The roots of ``f_i = w_i (a x_i + b y_i + c)``
    (ch. 9) are the parameters; a curve lying on the line raises :class:`GeometryError`.
    """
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
    abc = abc / np.hypot(abc[0], abc[1])
    roots, mults = [], []
    for h, a0, a1, _ in _as_curve(curve, "curve"):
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


def self_intersections(curve, tol=1e-9, max_depth=30):
    """``(k, 2)`` array of ``(s, t)``, ``s < t``, where a planar curve crosses itself.

    The curve is split until every piece's hodograph lies in an open half-plane (then the piece is monotone in
    one direction and cannot meet itself); every pair of pieces is intersected by Bézier clipping and the
    shared ends of neighbouring pieces are dropped.
    """
    tol = as_tolerance(tol, "tol")
    max_depth = as_count(max_depth, "max_depth", minimum=1, maximum=60)
    pieces = _as_curve(curve, "curve")
    centre, r = _normalizer(pieces)
    simple = []
    for h, a0, a1, _ in pieces:
        stack = [(_apply(h, centre, r), a0, a1, 0)]
        while stack:
            hh, u0, u1, depth = stack.pop()
            if depth >= max_depth or _monotone(hh):
                simple.append((hh, u0, u1))
                continue
            left, right = bn.subdivide(hh, 0.5)
            m = 0.5 * (u0 + u1)
            stack += [(right, m, u1, depth + 1), (left, u0, m, depth + 1)]
    simple.sort(key=lambda p: p[1])
    rows = []
    for i in range(len(simple)):
        for j in range(i + 1, len(simple)):
            hp, a0, a1 = simple[i]
            hq, b0, b1 = simple[j]
            if not _box_meet(hp, hq, 1e-9):
                continue
            if _piece_overlaps(hp, hq, tol):
                raise GeometryError("the curve retraces itself (a piece coincides with another one)")
            _, s, t, _ = _clip_engine(hp[None], hq[None])
            s, t, _ = _finish(hp, hq, s, t, max(tol, 1e-12))
            for si, ti in zip(s, t):
                gs, gt = a0 + (a1 - a0) * si, b0 + (b1 - b0) * ti
                if abs(gt - gs) > 1e-7 * max(1.0, abs(a1 - a0)) and not (abs(si - 1) < 1e-9 and abs(ti) < 1e-9):
                    rows.append((gs, gt))
    if not rows:
        return np.zeros((0, 2))
    arr = np.array(sorted(rows))
    keep = [0]
    for k in range(1, len(arr)):
        if np.abs(arr[k] - arr[keep[-1]]).max() > 1e-8:
            keep.append(k)
    return arr[keep]


def _monotone(h):
    """True when the hodograph's control vectors lie in an open half-plane (§2.7): the piece is monotone in
    some direction and cannot meet itself. Rational: the Bernstein coefficients of ``X'W - XW'``."""
    w = h[:, 2]
    if np.allclose(w, w[0]):
        d = np.diff(h[:, :2] / h[:, 2:], axis=0)
    else:
        d = np.stack([bn.multiply(bn.hodograph(h[:, c]), w) - bn.multiply(h[:, c], bn.hodograph(w))
                      for c in range(2)], axis=1)
    d = d[np.hypot(d[:, 0], d[:, 1]) > 1e-14 * max(1.0, np.abs(d).max())]
    if d.shape[0] == 0:
        return False
    ang = np.sort(np.mod(np.arctan2(d[:, 1], d[:, 0]), 2 * np.pi))
    gaps = np.diff(np.concatenate([ang, [ang[0] + 2 * np.pi]]))
    return bool(gaps.max() > np.pi + 1e-9)


# --- polynomial batch engine: Bézier clipping with the pair population as numpy's fast axis ---------------
# Stacks are (2, n+1, K): coordinate, control point, pair. Every operation of a round then runs on contiguous
# rows of K values, and a round costs the same few dozen numpy calls whatever K is.
_COLS = {}
_BINOMS = {}


def _col(m):
    xs = _COLS.get(m)
    if xs is None:
        xs = _COLS[m] = np.linspace(0.0, 1.0, m)[:, None]
    return xs


def _binoms(n):
    b = _BINOMS.get(n)
    if b is None:
        b = _BINOMS[n] = [float(math.comb(n, i)) for i in range(n + 1)]
    return b


def _fan_clip(y):
    """:func:`_ray_clip` on the columns of ``y`` (m, K): the clip of §7.7.8 from both ends."""
    m = y.shape[0]
    xs = _col(m)
    y0 = y[:1]
    yn = y[-1:]
    with np.errstate(divide="ignore", invalid="ignore"):
        left = np.where(y[1:] < y0, xs[1:] * (y0 / (y0 - y[1:])), np.inf).min(axis=0)
        right = np.where(y[:-1] < yn, 1.0 - (1.0 - xs[:-1]) * (yn / (yn - y[:-1])), -np.inf).max(axis=0)
    return np.where(y0[0] <= 0, 0.0, left), np.where(yn[0] <= 0, 1.0, right)


def _de_casteljau_left(C, u, tmp):
    """Left parts on [0, u] of the stack C (2, n+1, J) (de Casteljau, 2.4), in place on one work array."""
    n = C.shape[1] - 1
    left = np.empty_like(C)
    work = C.copy()
    left[:, 0] = C[:, 0]
    for j in range(1, n + 1):
        m = n + 1 - j
        w, t = work[:, :m], tmp[:, :m]
        np.subtract(work[:, 1:m + 1], w, out=t)
        t *= u
        w += t
        left[:, j] = work[:, 0]
    return left


def _de_casteljau_right(C, u, tmp):
    """Right parts on [u, 1] of the stack C; overwrites C."""
    n = C.shape[1] - 1
    out = np.empty_like(C)
    out[:, n] = C[:, n]
    for j in range(1, n + 1):
        m = n + 1 - j
        w, t = C[:, :m], tmp[:, :m]
        np.subtract(C[:, 1:m + 1], w, out=t)
        t *= u
        w += t
        out[:, n - j] = C[:, m - 1]
    return out


def _poly_segment(C, a, b):
    """The pieces over ``[a, b]`` of the stack ``C`` (2, n+1, J), on [0, 1]: de Casteljau (2.4) at b, then
    the right part of that at a / b. Columns with ``b = 1`` (or ``a = 0``) skip the first (second) pass when
    they are many: a clip often keeps one end."""
    J = C.shape[2]
    out = C.copy()
    cut = b < 1.0
    cols = np.flatnonzero(cut) if cut.sum() < 0.8 * J else None
    if cols is None:
        out = _de_casteljau_left(C, b, np.empty_like(C))
    elif cols.size:
        sub = C[:, :, cols]
        out[:, :, cols] = _de_casteljau_left(sub, b[cols], np.empty_like(sub))
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(b > 0, a / b, 0.0)
    cut = r > 0.0
    cols = np.flatnonzero(cut) if cut.sum() < 0.8 * J else None
    if cols is None:
        return _de_casteljau_right(out, r, np.empty_like(out))
    if cols.size:
        sub = out[:, :, cols]
        out[:, :, cols] = _de_casteljau_right(sub, r[cols], np.empty_like(sub))
    return out


def _poly_halves(C):
    n = C.shape[1] - 1
    left = np.empty_like(C)
    right = np.empty_like(C)
    pts = C
    left[:, 0], right[:, n] = C[:, 0], C[:, n]
    for j in range(1, n + 1):
        pts = 0.5 * (pts[:, :-1] + pts[:, 1:])
        left[:, j] = pts[:, 0]
        right[:, n - j] = pts[:, -1]
    return left, right


def _bernstein_rows(C, u):
    """Values (d, K) of the Bernstein stack ``C`` (d, n+1, K) at ``u`` ((K,) or (d, K)): sum c_i C(n,i) u^i
    (1-u)^(n-i) by the nested scheme without division, O(n) rows instead of de Casteljau's O(n^2); on [0, 1]
    its rounding error is of the size of de Casteljau's."""
    n = C.shape[1] - 1
    if n == 0:
        return C[:, 0] + 0.0 * u
    s = 1.0 - u
    bc = _binoms(n)
    acc = C[:, 0] * s
    un = u
    for i in range(1, n):
        acc = (acc + (bc[i] * un) * C[:, i]) * s
        un = un * u
    return acc + un * C[:, n]


def _elevate_rows(C):
    """Degree elevation by one (§2.4) along axis 1 of a stack (d, n+1, K)."""
    n = C.shape[1] - 1
    out = np.empty((C.shape[0], n + 2) + C.shape[2:])
    out[:, 0] = C[:, 0]
    out[:, -1] = C[:, -1]
    if n > 0:
        r = (np.arange(1, n + 1) / (n + 1.0))[:, None]
        out[:, 1:-1] = r * C[:, :-1] + (1.0 - r) * C[:, 1:]
    return out


def _poly_newton(A, B, s, t, steps):
    """Newton's method on ``A(s) = B(t)`` for polynomial stacks; returns ``s, t, residual, A'(s), B'(t)``.

    With equal degrees the curves and their hodographs (raised to the same degree) are one stack of 8 rows:
    a step is one pass of :func:`_bernstein_rows`."""
    n, m = A.shape[1] - 1, B.shape[1] - 1
    dA = n * (A[:, 1:] - A[:, :-1])
    dB = m * (B[:, 1:] - B[:, :-1])
    if n == m:
        S = np.concatenate([A, B, _elevate_rows(dA), _elevate_rows(dB)], axis=0)

        def ev(s, t):
            v = _bernstein_rows(S, np.stack([s, s, t, t, s, s, t, t]))
            return v[0:2] - v[2:4], v[4:6], v[6:8]
    else:
        def ev(s, t):
            return _bernstein_rows(A, s) - _bernstein_rows(B, t), _bernstein_rows(dA, s), _bernstein_rows(dB, t)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        for _ in range(steps):
            s = np.minimum(np.maximum(s, -0.5), 1.5)  # a step far off the piece is lost anyway: stay finite
            t = np.minimum(np.maximum(t, -0.5), 1.5)
            f, dx, dy = ev(s, t)
            det = dy[0] * dx[1] - dx[0] * dy[1]
            ok = np.abs(det) > 1e-300
            sd = np.where(ok, det, 1.0)
            s = np.where(ok, s - (dy[0] * f[1] - f[0] * dy[1]) / sd, s)
            t = np.where(ok, t - (dx[0] * f[1] - f[0] * dx[1]) / sd, t)
        f, dx, dy = ev(s, t)
        res = np.hypot(f[0], f[1])
    return s, t, res, dx, dy


def _poly_cone(C):
    """The tightest cone about the chord holding the hodograph vectors of each curve of the stack (2, n+1, J):
    ``(centre angle, half-width)`` of the range of their directions (pi where it is not inside a half-plane
    around the chord). Two pieces whose cones, as sets of lines (directions mod pi), are disjoint cannot have
    parallel tangents and meet at most once (see :func:`_at_most_one`)."""
    d = C[:, 1:] - C[:, :-1]
    u = C[:, -1] - C[:, 0]
    ln = np.hypot(u[0], u[1])
    u = u / np.where(ln > 0, ln, 1.0)
    phi = np.arctan2(u[0] * d[1] - u[1] * d[0], d[0] * u[0] + d[1] * u[1])
    lo, hi = phi.min(axis=0), phi.max(axis=0)
    zero = (d[0] == 0) & (d[1] == 0)  # a repeated control point adds no direction
    if zero.any():
        lo = np.where(zero, np.inf, phi).min(axis=0)
        hi = np.where(zero, -np.inf, phi).max(axis=0)
    alpha = np.arctan2(u[1], u[0])
    half = 0.5 * (hi - lo)
    ok = (ln > 0) & (lo > -0.5 * np.pi) & (hi < 0.5 * np.pi)
    return alpha + 0.5 * (lo + hi), np.where(ok, half, np.pi)


def _poly_fat_lines(S, delta, tight=True):
    """The fat line (7.6) parallel to the chord of every curve of the stack ``S`` (2, n+1, J): unit normal
    ``(a, b)``, offset ``c`` (distance ``a x + b y + c``) and band ``[dmin, dmax]``.

    For degree 2 or 3 the chord's end distances vanish and the band is the tighter one of Sederberg and
    Nishita (1990): ``d_1 / 2`` for a quadratic; for a cubic 3/4 of the extreme inner distance when
    ``d_1 d_2 > 0`` (``B_1 + B_2 <= 3/4``), else 4/9 (``max B_1 = 4/9``).
    """
    x0, y0 = S[0, 0], S[1, 0]
    dx, dy = S[0, -1] - x0, S[1, -1] - y0
    ln = np.hypot(dx, dy)
    closed = ln <= 1e-9
    if closed.any():  # a closed piece: any direction gives a valid (if wide) fat line
        ln = np.where(closed, 1.0, ln)
        dx = np.where(closed, 0.0, dx)
        dy = np.where(closed, -1.0, dy)
    a = -dy / ln
    b = dx / ln
    c = -(a * x0 + b * y0)
    d = a * S[0] + b * S[1] + c
    n = S.shape[1] - 1
    if tight and n in (2, 3):
        e = np.maximum(np.abs(d[0]), np.abs(d[-1])) + delta  # the end distances vanish up to rounding
        if n == 2:
            dmin = 0.5 * np.minimum(d[1], 0.0) - e
            dmax = 0.5 * np.maximum(d[1], 0.0) + e
        else:
            f = np.where(d[1] * d[2] > 0, 0.75, 4.0 / 9.0)
            dmin = f * np.minimum(np.minimum(d[1], d[2]), 0.0) - e
            dmax = f * np.maximum(np.maximum(d[1], d[2]), 0.0) + e
        if closed.any():
            dmin = np.where(closed, d.min(axis=0) - delta, dmin)
            dmax = np.where(closed, d.max(axis=0) + delta, dmax)
    else:
        dmin = d.min(axis=0) - delta
        dmax = d.max(axis=0) + delta
    return a, b, c, dmin, dmax


def _clip_to(T, L, delta):
    """``lo, hi, ok`` of every curve of the stack T inside the fat line of the matching curve of L: the
    distances of T's control points to L's chord are an explicit curve (7.10), clipped by one fan (§7.7.8)
    against both bounding lines; ``ok`` False where no part of T can lie in the fat line."""
    if T.shape[0] == 3:
        # Homogeneous stacks (w x, w y, w) of rational curves: L's fat line from its Cartesian control points with
        # the plain band (the tight cubic factors hold for polynomial distance curves only), and T's distances
        # weighted, w_i (a x_i + b y_i + c - dmax) <= 0 inside, which has the sign of the rational distance
        # curve (§7.7.6, weights > 0).
        a, b, c, dmin, dmax = _poly_fat_lines(L[:2] / L[2:3], delta, tight=False)
        d = a * T[0] + b * T[1] + c * T[2]
        rows = np.concatenate([d - dmax * T[2], dmin * T[2] - d], axis=1)
    else:
        a, b, c, dmin, dmax = _poly_fat_lines(L, delta)
        d = a * T[0] + b * T[1] + c
        rows = np.concatenate([d - dmax, dmin - d], axis=1)  # <= 0 inside
    J = T.shape[2]
    lo, hi = _fan_clip(rows)
    some = (rows <= 0).any(axis=0)
    lo = np.maximum(np.maximum(lo[:J], lo[J:]), 0.0)
    hi = np.minimum(np.minimum(hi[:J], hi[J:]), 1.0)
    return lo, hi, (lo <= hi) & some[:J] & some[J:]


def _apply_clip(S, lo, hi, lo0, hi0, skip=None):
    """Segment the curves of S to their clips ``[lo, hi]`` and map the parameter boxes ``[lo0, hi0]``; the
    columns in ``skip`` stay as they are (their pair is split next, §7.7.5: the de Casteljau work of a clip
    that keeps more than 80 % is better spent on the halves). Returns ``S, lo0, hi0``."""
    if skip is not None and skip.any():
        lo, hi = np.where(skip, 0.0, lo), np.where(skip, 1.0, hi)
        cols = np.flatnonzero(~skip)
        if cols.size:
            S = S.copy()
            S[:, :, cols] = _poly_segment(S[:, :, cols], lo[cols], hi[cols])
    else:
        S = _poly_segment(S, lo, hi)
    w = hi0 - lo0
    return S, lo0 + w * lo, lo0 + w * hi


#: Largest half-angle of a hodograph cone for the one-crossing test of the batch engine: uniqueness needs only
#: < pi/2 (a convex cone); the limit keeps Newton's start from the sub-pair's centre good.
CONE_LIMIT = 1.5


def _poly_engine(C1, C2, ptol=PTOL, max_tasks=64, max_rounds=MAX_ROUNDS, newton_steps=4, simultaneous=None):
    """Bézier clipping (§7.7) of the polynomial pairs ``(C1[..., k], C2[..., k])``, stacks (2, n+1, K) of one
    degree (raise the lower one first).

    Both curves of a pair live in one stack ``S = [A | B]`` (2, n+1, 2K). A round clips every curve to its
    partner's fat line (§7.7.1, §7.7.8) and segments it, either both at once against the partners' fat lines
    from the start of the round (``simultaneous``, the default up to degree 3: one pass of numpy calls for
    all curves) or A first and B against A's clipped fat line (fewer rounds for wavy high-degree curves).
    Newton's method then finishes every sub-pair that can meet at most once (accepted only when it converges
    inside the sub-pair); boxes narrower than ``ptol`` are candidates; where the clips kept more than 80 %
    the longer curve is split (§7.7.5).
    Returns ``(pair, s, t, converged, hard)``: hits and candidates (``converged`` False: a box centre that
    still needs polishing) and the pairs that exceeded ``max_tasks`` live sub-pairs or ``max_rounds``.
    """
    K = C1.shape[2]
    rational = C1.shape[0] == 3
    if simultaneous is None:
        simultaneous = C1.shape[1] <= 4
    delta = 64 * EPS * max(1.0, float(np.abs(C1).max()), float(np.abs(C2).max()))
    pid = np.arange(K)
    S = np.concatenate([C1, C2], axis=2)
    lo0 = np.zeros(2 * K)  # [s0 | t0]
    hi0 = np.ones(2 * K)   # [s1 | t1]
    out_p, out_s, out_t, out_c = [], [], [], []
    hard = np.zeros(K, dtype=bool)
    for _ in range(max_rounds):
        if K == 0:
            break
        if simultaneous:
            lo, hi, ok = _clip_to(S, np.concatenate([S[:, :, K:], S[:, :, :K]], axis=2), delta)
            ok = ok[:K] & ok[K:]
            if not ok.all():
                both = np.concatenate([ok, ok])
                pid, S, lo0, hi0, lo, hi = pid[ok], S[:, :, both], lo0[both], hi0[both], lo[both], hi[both]
                K = pid.size
                if K == 0:
                    break
            kept = hi - lo
            weak = (kept[:K] > 0.8) & (kept[K:] > 0.8)
            S, lo0, hi0 = _apply_clip(S, lo, hi, lo0, hi0, np.concatenate([weak, weak]))
        else:
            la, ha, ok = _clip_to(S[:, :, :K], S[:, :, K:], delta)
            if not ok.all():
                both = np.concatenate([ok, ok])
                pid, S, lo0, hi0, la, ha = pid[ok], S[:, :, both], lo0[both], hi0[both], la[ok], ha[ok]
                K = pid.size
                if K == 0:
                    break
            A, l0, h0 = _apply_clip(S[:, :, :K], la, ha, lo0[:K], hi0[:K])
            B, m0, g0, kp = S[:, :, K:], lo0[K:], hi0[K:], ha - la
            lb, hb, ok = _clip_to(B, A, delta)
            if not ok.all():
                pid, A, B, l0, h0, m0, g0, kp, lb, hb = (x[..., ok] for x in (pid, A, B, l0, h0, m0, g0, kp, lb, hb))
                K = pid.size
                if K == 0:
                    break
            weak = (kp > 0.8) & (hb - lb > 0.8)
            B, m0, g0 = _apply_clip(B, lb, hb, m0, g0, weak)
            S = np.concatenate([A, B], axis=2)
            lo0, hi0 = np.concatenate([l0, m0]), np.concatenate([h0, g0])
            kept = np.concatenate([kp, np.where(weak, 1.0, hb - lb)])
        keep = None
        if rational:  # (the hodograph of a rational curve is not its control point differences: no cone test)
            one = np.zeros(K, dtype=bool)
        else:
            centre, ang = _poly_cone(S)
            gap = np.mod(centre[:K] - centre[K:] + 0.5 * np.pi, np.pi) - 0.5 * np.pi  # angle between the lines
            ap, aq = ang[:K], ang[K:]
            one = (ap < CONE_LIMIT) & (aq < CONE_LIMIT) & (ap + aq < np.abs(gap) - 1e-9)  # see _at_most_one
        if one.any():
            idx = np.flatnonzero(one)
            half = np.full(idx.size, 0.5)
            uu, vv, res, _, _ = _poly_newton(S[:, :, idx], S[:, :, idx + K], half, half, newton_steps)
            # The sub-pair holds at most one common point: one that Newton finds inside it is the one.
            hit = (res <= 1e-13) & (uu >= -1e-9) & (uu <= 1 + 1e-9) & (vv >= -1e-9) & (vv <= 1 + 1e-9)
            if hit.any():
                h = idx[hit]
                out_p.append(pid[h])
                out_s.append(lo0[h] + (hi0[h] - lo0[h]) * uu[hit])
                out_t.append(lo0[h + K] + (hi0[h + K] - lo0[h + K]) * vv[hit])
                out_c.append(np.ones(h.size, dtype=bool))
                keep = np.ones(K, dtype=bool)
                keep[h] = False
        width = hi0 - lo0
        done = (width[:K] <= ptol) & (width[K:] <= ptol)
        if keep is not None:
            done &= keep
        if done.any():
            out_p.append(pid[done])
            mid = 0.5 * (lo0 + hi0)
            out_s.append(mid[:K][done])
            out_t.append(mid[K:][done])
            out_c.append(np.zeros(int(done.sum()), dtype=bool))
            keep = ~done if keep is None else keep & ~done
        if keep is not None:
            both = np.concatenate([keep, keep])
            pid, S, lo0, hi0, kept, width = pid[keep], S[:, :, both], lo0[both], hi0[both], kept[both], width[both]
            K = pid.size
        split = (kept[:K] > 0.8) & (kept[K:] > 0.8)
        if split.any():
            sp = split & (width[:K] >= width[K:])
            sq = split & ~sp
            rest = ~split
            A, B = S[:, :, :K], S[:, :, K:]
            la, ha, lb, hb = lo0[:K], hi0[:K], lo0[K:], hi0[K:]
            blocks = [(pid[rest], A[:, :, rest], B[:, :, rest], la[rest], ha[rest], lb[rest], hb[rest])]
            if sp.any():
                l, r = _poly_halves(A[:, :, sp])
                m = 0.5 * (la[sp] + ha[sp])
                other = B[:, :, sp]
                blocks.append((pid[sp], l, other, la[sp], m, lb[sp], hb[sp]))
                blocks.append((pid[sp], r, other, m, ha[sp], lb[sp], hb[sp]))
            if sq.any():
                l, r = _poly_halves(B[:, :, sq])
                m = 0.5 * (lb[sq] + hb[sq])
                other = A[:, :, sq]
                blocks.append((pid[sq], other, l, la[sq], ha[sq], lb[sq], m))
                blocks.append((pid[sq], other, r, la[sq], ha[sq], m, hb[sq]))
            pid = np.concatenate([x[0] for x in blocks])
            S = np.concatenate([x[1] for x in blocks] + [x[2] for x in blocks], axis=2)
            lo0 = np.concatenate([x[3] for x in blocks] + [x[5] for x in blocks])
            hi0 = np.concatenate([x[4] for x in blocks] + [x[6] for x in blocks])
            K = pid.size
            over = np.bincount(pid, minlength=hard.size) > max_tasks
            if over.any():
                hard |= over
                keep = ~over[pid]
                both = np.concatenate([keep, keep])
                pid, S, lo0, hi0 = pid[keep], S[:, :, both], lo0[both], hi0[both]
                K = pid.size
    else:
        hard[pid] = True
    cat = (lambda xs, dt=float: np.concatenate(xs) if xs else np.zeros(0, dtype=dt))
    return cat(out_p, int), cat(out_s), cat(out_t), cat(out_c, bool), hard


# --- monotone splitting (§7.6) for the batch engine ---------------------------------------------------------
#: Degree from which the batch splits curves at their x and y extrema before clipping by default. Measured on the
#: bench pairs (degrees 3-10) the split costs more than the clipping it saves (0.6-0.8x), so it is opt-in
#: (``intersect_batch(..., monotone=True)``) until a profile says otherwise.
MONOTONE_DEGREE = MAX_INTERSECT_DEGREE + 1


_GRIDS = {}


def _interior_roots(R, steps=4):
    """Sign changes in (0, 1) of the Bernstein polynomials in the columns of R (d+1, J): ``(col, t)``.

    The polynomials are sampled on 4d + 4 points by one matrix product (the Bernstein basis there, (2.1)), each
    sign change between neighbours is placed by a few Illinois steps (regula falsi that keeps its bracket).
    Two roots closer than the grid can be missed; that only leaves a piece that is not monotone, which the
    clipping engine handles like any other: the split points serve speed, not correctness."""
    d = R.shape[0] - 1
    g = _GRIDS.get(d)
    if g is None:
        u = np.linspace(0.0, 1.0, 4 * d + 5)
        basis = np.stack([math.comb(d, i) * u ** i * (1 - u) ** (d - i) for i in range(d + 1)], axis=1)
        g = _GRIDS[d] = (u, basis)
    u, basis = g
    V = basis @ R  # (G, J)
    neg = V < 0
    k, c = np.nonzero(neg[1:] != neg[:-1])
    if c.size == 0:
        return c, np.zeros(0)
    u0, u1, f0, f1 = u[k], u[k + 1], V[k, c], V[k + 1, c]
    w = R[:, c]
    for _ in range(steps):
        den = f1 - f0
        m = np.where(den != 0, u0 - f0 * (u1 - u0) / np.where(den != 0, den, 1.0), 0.5 * (u0 + u1))
        m = np.minimum(np.maximum(m, u0), u1)
        v = _bernstein_rows(w[None], m)[0]
        right = (v < 0) == (f0 < 0)  # the root lies right of m
        u0, f0, f1 = np.where(right, m, u0), np.where(right, v, f0), np.where(right, 0.5 * f1, f1)
        u1, f1, f0 = np.where(right, u1, m), np.where(right, f1, v), np.where(right, f0, 0.5 * f0)
    t = 0.5 * (u0 + u1)
    inner = (t > 1e-9) & (t < 1 - 1e-9)
    return c[inner], t[inner]


def _monotone_pieces(C):
    """Split every curve of the stack C (2, n+1, K) at the interior zeros of x' and y' (§7.6): pieces whose
    hodographs lie in one quadrant. Returns ``(pieces (2, n+1, M), owner (M,), lo (M,), hi (M,))``, sorted by
    owner then parameter."""
    K = C.shape[2]
    D = np.diff(C, axis=1)  # the hodograph's Bernstein coefficients, up to the factor n
    c, t = _interior_roots(np.concatenate([D[0], D[1]], axis=1))  # x' and y' in one stack
    col = np.concatenate([np.arange(K), c % K])
    brk = np.concatenate([np.zeros(K), t])
    order = np.lexsort((brk, col))
    col, brk = col[order], brk[order]
    nxt = np.concatenate([brk[1:], [1.0]])
    last = np.concatenate([col[1:] != col[:-1], [True]])
    hi = np.where(last, 1.0, nxt)
    keep = hi - brk > 1e-12
    col, lo, hi = col[keep], brk[keep], hi[keep]
    return _poly_segment(C[:, :, col], lo, hi), col, lo, hi


def _monotone_engine(E1, E2):
    """:func:`_poly_engine` on the pairs of monotone pieces (:func:`_monotone_pieces`) whose control polygons'
    boxes meet; parameters mapped back to the whole curves. Pieces of the two curves with hodographs in
    quadrants that hold no common line meet at most once, which the engine's cone test sees at once, and the
    others clip quickly: their fat lines are thin. Returns what :func:`_poly_engine` returns, per curve pair."""
    K = E1.shape[2]
    A, oa, la, ha = _monotone_pieces(E1)
    B, ob, lb, hb = _monotone_pieces(E2)
    ca, cb = np.bincount(oa, minlength=K), np.bincount(ob, minlength=K)
    sb = np.concatenate([[0], np.cumsum(cb)[:-1]])
    reps = cb[oa]                                  # each piece of A meets every piece of B of its pair
    ia = np.repeat(np.arange(oa.size), reps)
    first = np.repeat(np.cumsum(reps) - reps, reps)
    ib = sb[oa[ia]] + (np.arange(ia.size) - first)
    lo_a, hi_a = A.min(axis=1), A.max(axis=1)
    lo_b, hi_b = B.min(axis=1), B.max(axis=1)
    margin = 1e-12
    meet = np.all((lo_a[:, ia] <= hi_b[:, ib] + margin) & (lo_b[:, ib] <= hi_a[:, ia] + margin), axis=0)
    ia, ib = ia[meet], ib[meet]
    pid, s, t, conv, hard_pieces = _poly_engine(A[:, :, ia], B[:, :, ib])
    owner = oa[ia]
    hard = np.zeros(K, dtype=bool)
    hard[owner[hard_pieces]] = True
    s = la[ia[pid]] + (ha[ia[pid]] - la[ia[pid]]) * s
    t = lb[ib[pid]] + (hb[ib[pid]] - lb[ib[pid]]) * t
    del ca
    return owner[pid], s, t, conv, hard


# --- batch form ------------------------------------------------------------------------------------
def intersect_batch(P, Q, wP=None, wQ=None, tol=1e-9, monotone=None):
    """Intersections of many pairs at once: ``P`` (N, n+1, 2) and ``Q`` (N, m+1, 2) control points.

    Returns ``(pair, params)``: ``pair`` (K,) the index of the pair, ``params`` (K, 2) the ``(s, t)`` values on
    [0, 1], sorted by pair then s. Bézier clipping runs on all pairs together (one numpy operation serves every
    live sub-problem); pairs with a tangency, a coincident piece or a work overflow take the careful path of
    :func:`intersections`.
    """
    P = as_array(P, "P")
    Q = as_array(Q, "Q")
    tol = as_tolerance(tol, "tol")
    if P.ndim != 3 or Q.ndim != 3 or P.shape[0] != Q.shape[0] or P.shape[2] != 2 or Q.shape[2] != 2:
        raise GeometryError(f"intersect_batch takes (N, n+1, 2) and (N, m+1, 2) arrays, got {P.shape}, {Q.shape}")
    if P.shape[1] < 2 or Q.shape[1] < 2:
        raise DegreeError("every curve needs degree >= 1")
    _check_degree(P.shape[1] - 1, "P")
    _check_degree(Q.shape[1] - 1, "Q")
    N = P.shape[0]
    if N == 0:
        return np.zeros(0, dtype=int), np.zeros((0, 2))
    w1 = np.ones(P.shape[:2]) if wP is None else as_weights(wP, P.shape[:2], "wP")
    w2 = np.ones(Q.shape[:2]) if wQ is None else as_weights(wQ, Q.shape[:2], "wQ")
    # Per-pair similarity normalization (parameters unchanged), on stacks (2, n+1, N) whose last axis is
    # contiguous (reductions over the control points of (N, n+1, 2) arrays are many times slower).
    T1 = np.ascontiguousarray(P.transpose(2, 1, 0))
    T2 = np.ascontiguousarray(Q.transpose(2, 1, 0))
    lo1, hi1, lo2, hi2 = T1.min(axis=1), T1.max(axis=1), T2.min(axis=1), T2.max(axis=1)
    lo, hi = np.minimum(lo1, lo2), np.maximum(hi1, hi2)
    centre = 0.5 * (lo + hi)
    rad = np.maximum(0.5 * (hi - lo).max(axis=0), 1e-300)
    for name, lo_, hi_ in (("P", lo1, hi1), ("Q", lo2, hi2)):
        degenerate = (hi_ - lo_).max(axis=0) <= 1e-14 * rad
        if degenerate.any():
            raise GeometryError(f"{name}[{int(np.argmax(degenerate))}] is degenerate: a zero-length curve (all "
                                "control points coincide)")
    C1 = (T1 - centre[:, None]) / rad
    C2 = (T2 - centre[:, None]) / rad
    if monotone is None:
        monotone = max(P.shape[1], Q.shape[1]) - 1 >= MONOTONE_DEGREE
    if wP is None and wQ is None:
        # Polynomial pairs: the engine with the pairs as the contiguous axis, the tight cubic fat lines and the
        # O(n) clip of §7.7.8; hits Newton finished inside a one-crossing sub-pair need no polish.
        n, m = C1.shape[1] - 1, C2.shape[1] - 1
        E1, E2 = C1, C2
        if n < m:  # one degree for the engine's single stack (degree elevation, §2.4, is exact up to rounding)
            E1 = np.einsum("ij,djk->dik", bn.elevation_matrix(n, m - n), C1)
        elif m < n:
            E2 = np.einsum("ij,djk->dik", bn.elevation_matrix(m, n - m), C2)
        if monotone:
            pid, s, t, conv, hard = _monotone_engine(E1, E2)
        else:
            pid, s, t, conv, hard = _poly_engine(E1, E2)
        if (~conv).any():
            k = np.flatnonzero(~conv)
            s[k], t[k], _, _, _ = _poly_newton(C1[:, :, pid[k]], C2[:, :, pid[k]], s[k], t[k], 3)
        # One more step for every hit (from a residual <= 1e-13 it reaches rounding level); hits a hair off
        # [0, 1] (an intersection at an end) are put on it and evaluated again.
        s, t, res, dx, dy = _poly_newton(C1[:, :, pid], C2[:, :, pid], s, t, 1)
        off = (s < 0) | (s > 1) | (t < 0) | (t > 1)
        if off.any():
            k = np.flatnonzero(off)
            s[k], t[k] = np.minimum(np.maximum(s[k], 0.0), 1.0), np.minimum(np.maximum(t[k], 0.0), 1.0)
            _, _, res[k], dx[:, k], dy[:, k] = _poly_newton(C1[:, :, pid[k]], C2[:, :, pid[k]], s[k], t[k], 0)
        sin = np.abs(dx[0] * dy[1] - dx[1] * dy[0]) / np.maximum(np.hypot(dx[0], dx[1]) * np.hypot(dy[0], dy[1]),
                                                                  1e-300)
    else:
        Pn, Qn = C1.transpose(2, 1, 0), C2.transpose(2, 1, 0)
        HP = np.concatenate([Pn * w1[..., None], w1[..., None]], axis=2)
        HQ = np.concatenate([Qn * w2[..., None], w2[..., None]], axis=2)
        # Rational pairs: the same engine on homogeneous stacks (3, n+1, K) (weighted distances to the plain fat
        # line, §7.7.6); every candidate box is polished by Newton on the rational curves.
        H1 = np.ascontiguousarray(HP.transpose(2, 1, 0))
        H2 = np.ascontiguousarray(HQ.transpose(2, 1, 0))
        n, m = H1.shape[1] - 1, H2.shape[1] - 1
        if n < m:
            H1 = np.einsum("ij,djk->dik", bn.elevation_matrix(n, m - n), H1)
        elif m < n:
            H2 = np.einsum("ij,djk->dik", bn.elevation_matrix(m, n - m), H2)
        pid, s, t, _, hard = _poly_engine(H1, H2)
        s, t, res, sin = _newton(HP[pid], HQ[pid], s, t, steps=4)
    good = res <= max(tol, 1e-12)
    pid, s, t, sin = pid[good], s[good], t[good], sin[good]
    hard[pid[sin <= TANGENT_TOL]] = True
    keep = ~hard[pid]
    pid, s, t = pid[keep], s[keep], t[keep]
    order = np.lexsort((t, s, pid))
    pid, s, t = pid[order], s[order], t[order]
    if pid.size > 1:
        dup = (pid[1:] == pid[:-1]) & (np.abs(s[1:] - s[:-1]) <= 1e-9) & (np.abs(t[1:] - t[:-1]) <= 1e-9)
        first = np.concatenate([[True], ~dup])
        pid, s, t = pid[first], s[first], t[first]
    out_p, out_prm = [pid], [np.stack([s, t], axis=1)]
    for k in np.flatnonzero(hard):
        c1 = BezierCurve(P[k], None if wP is None else w1[k])
        c2 = BezierCurve(Q[k], None if wQ is None else w2[k])
        prm = intersect(c1, c2, tol=tol)
        out_p.append(np.full(prm.shape[0], k, dtype=int))
        out_prm.append(prm)
    pid = np.concatenate(out_p)
    prm = np.concatenate(out_prm)
    order = np.lexsort((prm[:, 0], pid))
    return pid[order], prm[order]

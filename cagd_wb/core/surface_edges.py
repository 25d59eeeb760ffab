"""Lines on tensor-product surfaces: exact isocurves, and the C^n order of a join between two Bézier patches.

- :func:`isocurve`: the curve ``S(u, v0)`` (or ``S(u0, v)``) of a :class:`BSplineSurface` as an exact
  :class:`BSplineCurve`: its control points are the surface's columns (rows) blended by the basis in the
  fixed parameter, in homogeneous coordinates for rational surfaces.
- :func:`join_continuity` (§15.5): two patches are C^n across a common edge "if and only if every pair of
  adjacent control curves are C^n". With patch A ending at ``s = 1`` and B starting at ``s = 0``, the k-th
  s-derivatives along the edge are Bézier curves in t with coefficients
  ``m_A!/(m_A-k)! nabla^k A_(m_A, j)`` and ``m_B!/(m_B-k)! Delta^k B_(0, j)``; C^k holds when these agree
  for every order up to k (after raising both to one t-degree).
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import check_domain
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface, basis_matrix
from cagd_wb.core.validate import as_order, as_tolerance
from cagd_wb.errors import GeometryError

EDGES = ("s0", "s1", "t0", "t1")


def isocurve(surface, direction, value):
    """The isocurve of a :class:`BSplineSurface`: ``direction="u"`` gives ``u -> S(u, value)``, ``"v"`` gives
    ``v -> S(value, v)``; exact (same degree and knots as the surface in the free direction)."""
    if not isinstance(surface, BSplineSurface):
        raise GeometryError(f"surface: expected a BSplineSurface, got {type(surface).__name__}")
    if direction not in ("u", "v"):
        raise GeometryError(f"direction: must be 'u' or 'v', got {direction!r}")
    (a, b), (c, d) = surface.domain
    h = surface.homogeneous()
    if direction == "u":
        x = float(check_domain(value, c, d, "value"))
        blend = basis_matrix(surface.knots_v, surface.degree_v, h.shape[1], [x])[0]
        ctrl, degree, knots = np.einsum("l,kld->kd", blend, h), surface.degree_u, surface.knots_u
    else:
        x = float(check_domain(value, a, b, "value"))
        blend = basis_matrix(surface.knots_u, surface.degree_u, h.shape[0], [x])[0]
        ctrl, degree, knots = np.einsum("k,kld->ld", blend, h), surface.degree_v, surface.knots_v
    if surface.weights is None:
        return BSplineCurve(degree, knots, ctrl[:, :-1])
    return BSplineCurve(degree, knots, ctrl[:, :-1] / ctrl[:, -1:], ctrl[:, -1])


def _oriented(points, edge, end, name):
    """The net turned so that ``edge`` is at s = 1 (``end="last"``) or s = 0 (``end="first"``)."""
    if edge not in EDGES:
        raise GeometryError(f"{name}: must be one of {', '.join(EDGES)}, got {edge!r}")
    p = points if edge[0] == "s" else np.swapaxes(points, 0, 1)
    at_last = edge[1] == "1"
    if at_last != (end == "last"):
        p = p[::-1]
    return p


def _derivative_curves(net, k, at_last):
    """Bézier coefficients (in t) of the k-th s-derivative along the edge s = 1 (or s = 0)."""
    m = net.shape[0] - 1
    if k > m:
        return np.zeros((net.shape[1], net.shape[2]))
    rows = net[m - k:] if at_last else net[: k + 1]
    diff = rows
    for _ in range(k):
        diff = diff[1:] - diff[:-1]
    return math.factorial(m) / math.factorial(m - k) * diff[0]


def join_continuity(a, b, edge_a="s1", edge_b="s0", max_order=None, tol=1e-9):
    """``(n, deviations)``: the largest n with the polynomial patches a, b joined C^n across their edge.

    ``edge_a``/``edge_b`` name the common edge of each patch (``"s1"``: s = 1, ...); the parameter along
    the edge may run the same way or opposite (found from the edge points). ``deviations[k]`` is the
    largest coefficient difference of the k-th cross derivatives, relative to their size or the patches'
    size, whichever is larger. The orders up to ``max_order`` (default: the larger cross degree) are checked;
    C^k needs ``deviations[0..k] <= tol``. Raises :class:`GeometryError` when the edges do not coincide.
    """
    for name, patch in (("a", a), ("b", b)):
        if not isinstance(patch, BezierSurface):
            raise GeometryError(f"{name}: expected a BezierSurface, got {type(patch).__name__}")
        if patch.is_rational:
            raise GeometryError(f"{name}: rational patches are not supported (parametric C^n of polynomials)")
    tol = as_tolerance(tol, "tol")
    pa = _oriented(a.points, edge_a, "last", "edge_a")
    pb = _oriented(b.points, edge_b, "first", "edge_b")
    scale = max(float(np.abs(pa).max()), float(np.abs(pb).max()), 1e-300)
    ea, eb = pa[-1], pb[0]
    # Raise the edges to one t-degree before comparing them (and every cross derivative).
    na, nb = pa.shape[1] - 1, pb.shape[1] - 1
    n = max(na, nb)

    def raise_t(c, deg):
        return bn.elevate(c, n - deg) if n > deg else c

    gap_same = np.abs(raise_t(ea, na) - raise_t(eb, nb)).max()
    gap_flip = np.abs(raise_t(ea, na) - raise_t(eb[::-1], nb)).max()
    if min(gap_same, gap_flip) > tol * scale:
        raise GeometryError(f"b: its edge {edge_b} does not coincide with a's edge {edge_a} "
                            f"(largest control-point gap {min(gap_same, gap_flip):.3g})")
    if gap_flip < gap_same:
        pb = pb[:, ::-1]
    top = max(pa.shape[0], pb.shape[0]) - 1
    max_order = top if max_order is None else as_order(max_order, "max_order", maximum=top)
    deviations = []
    for k in range(max_order + 1):
        da = raise_t(_derivative_curves(pa, k, True), na)
        db = raise_t(_derivative_curves(pb, k, False), nb)
        size = max(float(np.abs(da).max()), float(np.abs(db).max()), scale)
        deviations.append(float(np.abs(da - db).max()) / size)
    order = -1
    for dev in deviations:
        if dev > tol:
            break
        order += 1
    return order, deviations

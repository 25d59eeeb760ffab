"""Gordon surfaces: one B-spline surface through a network of curves (Gordon 1969; beyond the seeds).

Given u-curves ``C_i(u)`` (i = 0..m-1) and v-curves ``D_j(v)`` (j = 0..n-1) that meet, ``C_i`` at ``D_j``,
the Gordon surface is the Boolean sum of two skinning interpolants and their tensor product:

    ``G = P_v[C] + P_u[D] - P_u P_v[X]``,

where ``P_v`` interpolates in v at the parameters ``V_i`` of the u-curves, ``P_u`` in u at the parameters
``U_j`` of the v-curves, and ``X_ij`` are the intersection points. With the same interpolation operators in
all three terms, ``G(u, V_i) = C_i(u)`` and ``G(U_j, v) = D_j(v)`` hold exactly when the network meets exactly.

Steps: (1) each curve is mapped to the domain [0, 1]; (2) every pair ``(C_i, D_j)`` is intersected (closest
points of samples, then Gauss-Newton); a pair farther apart than ``tol`` raises :class:`GeometryError`
naming the pair and the gap; (3) compatibility: ``U_j`` is the mean over i of the parameters where ``C_i``
meets ``D_j`` (``V_i`` likewise); a curve whose intersection parameters differ from them is reparametrized
exactly by the piecewise-affine map sending ``U_j`` to its own parameters (knots inserted to multiplicity p
there, then moved: the same point set, parametrically C0 at those knots); (4) the curves of one direction are
raised to one degree and refined to one knot vector; (5) the three terms are raised to common degrees and
knots and summed.
"""
import numpy as np

from cagd_wb.core.bspline import BSplineCurve, BSplineSurface, basis_matrix
from cagd_wb.core.validate import as_degree, as_tolerance
from cagd_wb.errors import GeometryError

EPS = np.finfo(float).eps


# --- curves ---------------------------------------------------------------------------------------
def _check_curves(curves, name):
    try:
        curves = list(curves)
    except TypeError:
        raise GeometryError(f"{name}: expected a list of BSplineCurve, got {type(curves).__name__}") from None
    if len(curves) < 2:
        raise GeometryError(f"{name}: a network needs at least 2 curves a direction, got {len(curves)}")
    for k, c in enumerate(curves):
        if not isinstance(c, BSplineCurve):
            raise GeometryError(f"{name}[{k}]: expected a BSplineCurve, got {type(c).__name__}")
        if c.is_rational:
            raise GeometryError(f"{name}[{k}]: rational curves are not supported (the Boolean sum mixes weights)")
        if c.periodic:
            raise GeometryError(f"{name}[{k}]: periodic curves are not supported; pass a clamped curve")
        if c.dim != 3:
            raise GeometryError(f"{name}[{k}]: curves must be 3-D, got dimension {c.dim}")
    return [_unit_domain(c) for c in curves]


def _unit_domain(c):
    """The curve on [0, 1] (knots mapped affinely), clamped."""
    a, b = c.domain
    k = (c.knots - a) / (b - a)
    k[c.degree], k[c.points.shape[0]] = 0.0, 1.0   # the domain's ends exactly, whatever the rounding
    return _clamp(BSplineCurve(c.degree, k, c.points))


def _clamp(c):
    """The same curve with clamped ends (Bézier end conditions): knots 0 and 1 of multiplicity p+1.

    With 0 and 1 at multiplicity p, the basis functions on [0, 1] do not depend on the knots outside it,
    so those are replaced by 0 and 1 and the control points of no influence dropped.
    """
    p = c.degree
    for u in (0.0, 1.0):
        s = int(np.sum(c.knots == u))
        if s < p:
            c = c.insert_knot(u, p - s)
    k, pts = c.knots, c.points
    lo = int(np.flatnonzero(k == 0.0)[-1]) - p
    hi = int(np.flatnonzero(k == 1.0)[0])
    return BSplineCurve(p, np.clip(k[lo: hi + p + 1], 0.0, 1.0), pts[lo: hi])


# --- intersections --------------------------------------------------------------------------------
def _closest(c, d, samples=96):
    """Parameters ``(s, t)`` and the gap of the closest points of curves c and d (both on [0, 1])."""
    s = np.linspace(0.0, 1.0, samples * max(1, c.points.shape[0] // 4 + 1))
    t = np.linspace(0.0, 1.0, samples * max(1, d.points.shape[0] // 4 + 1))
    pc, pd = c.evaluate(s), d.evaluate(t)
    d2 = ((pc[:, None, :] - pd[None, :, :]) ** 2).sum(axis=2)
    i, j = np.unravel_index(np.argmin(d2), d2.shape)
    x, y = s[i], t[j]
    for _ in range(30):
        dc, dd = c.derivatives(x, 1), d.derivatives(y, 1)
        r = dc[0, 0] - dd[0, 0]
        jac = np.stack([dc[1, 0], -dd[1, 0]], axis=1)
        step, *_ = np.linalg.lstsq(jac, -r, rcond=None)
        nx, ny = float(np.clip(x + step[0], 0, 1)), float(np.clip(y + step[1], 0, 1))
        if abs(nx - x) <= 4 * EPS and abs(ny - y) <= 4 * EPS:
            x, y = nx, ny
            break
        x, y = nx, ny
    gap = float(np.linalg.norm(c.evaluate(x) - d.evaluate(y)))
    return x, y, gap


def intersect_network(u_curves, v_curves, tol):
    """``(S, T, gaps)``: ``C_i(S[i, j])`` meets ``D_j(T[i, j])`` with distance ``gaps[i, j] <= tol``."""
    m, n = len(u_curves), len(v_curves)
    s, t, gaps = np.zeros((m, n)), np.zeros((m, n)), np.zeros((m, n))
    for i, c in enumerate(u_curves):
        for j, d in enumerate(v_curves):
            s[i, j], t[i, j], gaps[i, j] = _closest(c, d)
            if gaps[i, j] > tol:
                raise GeometryError(f"u_curves[{i}] and v_curves[{j}] do not intersect: their closest points are "
                                    f"{gaps[i, j]:.3g} apart, above tol = {tol:.3g}")
    return s, t, gaps


# --- reparametrization and compatibility ----------------------------------------------------------
def _reparametrize(c, own, target, name):
    """The curve ``c(phi(x))``, phi piecewise affine with ``phi(target_j) = own_j`` (and 0 -> 0, 1 -> 1)."""
    tiny = 64 * EPS
    # Intersections at the curve's ends are the breakpoints 0 and 1 themselves.
    inner = [(x, y) for x, y in zip(target, own)
             if not ((x <= tiny and y <= tiny) or (x >= 1 - tiny and y >= 1 - tiny))]
    xs = np.array([0.0] + [x for x, _ in inner] + [1.0])
    ys = np.array([0.0] + [y for _, y in inner] + [1.0])
    if np.any(np.diff(ys) <= 0) or np.any(np.diff(xs) <= 0):
        raise GeometryError(f"{name}: meets the curves of the other direction in another order than the rest "
                            f"of the network (intersection parameters {np.round(own, 6).tolist()})")
    p = c.degree
    inner = ys[1:-1]
    for y in inner:
        s = int(np.sum(c.knots == y))
        if s < p:
            c = c.insert_knot(float(y), p - s)
    # phi^-1 maps the curve's knots onto the network's parameters, affine between the breakpoints.
    k = np.interp(c.knots, ys, xs)
    return BSplineCurve(p, k, c.points)


def _compatible(curves):
    """The curves at one degree and on one knot vector (degree elevation, then knot refinement, §6.7)."""
    p = max(c.degree for c in curves)
    curves = [_clamp(c.elevate(p - c.degree)) if c.degree < p else c for c in curves]
    merged = {}
    for c in curves:
        vals, mult = np.unique(c.knots, return_counts=True)
        for v, mm in zip(vals, mult):
            merged[v] = max(merged.get(v, 0), int(mm))
    out = []
    for c in curves:
        vals, mult = np.unique(c.knots, return_counts=True)
        have = dict(zip(vals.tolist(), mult.tolist()))
        new = [v for v, mm in merged.items() for _ in range(mm - have.get(v, 0))]
        out.append(c.refine(sorted(new)) if new else c)
    return out


# --- interpolation --------------------------------------------------------------------------------
def interpolation_knots(params, degree):
    """Clamped knots by averaging (the parameters' moving means), for interpolation at ``params``."""
    n = params.size
    inner = [params[j: j + degree].mean() for j in range(1, n - degree)]
    return np.concatenate([np.zeros(degree + 1), inner, np.ones(degree + 1)])


def interpolate(params, values, degree):
    """``(knots, points)`` of the degree-``degree`` B-spline through ``values[k]`` at ``params[k]``."""
    knots = interpolation_knots(params, degree)
    a = basis_matrix(knots, degree, params.size, params)
    flat = values.reshape(values.shape[0], -1)
    return knots, np.linalg.solve(a, flat).reshape(values.shape)


# --- surfaces -------------------------------------------------------------------------------------
def _elevate_surface(p, q, ku, kv, net, to_p, to_q):
    """Raise a polynomial surface to degrees (to_p, to_q) through curve elevation of rows and columns."""
    nu, nv, d = net.shape
    if to_p > p:
        c = BSplineCurve(p, ku, net.reshape(nu, nv * d)).elevate(to_p - p)
        ku, net, p = c.knots, c.points.reshape(-1, nv, d), to_p
        nu = net.shape[0]
    if to_q > q:
        c = BSplineCurve(q, kv, np.swapaxes(net, 0, 1).reshape(nv, nu * d)).elevate(to_q - q)
        kv, net, q = c.knots, np.swapaxes(c.points.reshape(-1, nu, d), 0, 1), to_q
    return p, q, ku, kv, net


def _refine_surface(p, q, ku, kv, net, tu, tv):
    """Insert knots so the knot vectors become ``tu``, ``tv`` (supersets of ``ku``, ``kv``)."""
    nu, nv, d = net.shape

    def missing(have, want):
        vals, mult = np.unique(have, return_counts=True)
        got = dict(zip(vals.tolist(), mult.tolist()))
        wv, wm = np.unique(want, return_counts=True)
        return sorted(v for v, mm in zip(wv.tolist(), wm.tolist()) for _ in range(mm - got.get(v, 0)))

    new_u = missing(ku, tu)
    if new_u:
        c = BSplineCurve(p, ku, net.reshape(nu, nv * d)).refine(new_u)
        ku, net = c.knots, c.points.reshape(-1, nv, d)
        nu = net.shape[0]
    new_v = missing(kv, tv)
    if new_v:
        c = BSplineCurve(q, kv, np.swapaxes(net, 0, 1).reshape(nv, nu * d)).refine(new_v)
        kv, net = c.knots, np.swapaxes(c.points.reshape(-1, nu, d), 0, 1)
    return ku, kv, net


def _union_knots(vectors):
    merged = {}
    for k in vectors:
        vals, mult = np.unique(k, return_counts=True)
        for v, mm in zip(vals.tolist(), mult.tolist()):
            merged[v] = max(merged.get(v, 0), mm)
    return np.array(sorted(v for v, mm in merged.items() for _ in range(mm)))


def gordon(u_curves, v_curves, tol=None, degree=3, return_info=False):
    """The B-spline surface through a network of curves (module docstring), on the domain [0, 1]^2.

    ``tol``: the largest gap allowed between curves that should meet; by default ``1e-7`` times the
    diagonal of the network's bounding box. ``degree``: the skinning degree across the curves (at most
    count - 1). With ``return_info`` the result is ``(surface, info)``, info holding the tolerance used
    (``"tol"``), the largest gap found (``"max_gap"``) and the network parameters ``"U"``, ``"V"``.
    The surface reproduces the curves to rounding when the gaps are zero; otherwise to about the gaps times
    the interpolation's Lebesgue constant.
    """
    cu = _check_curves(u_curves, "u_curves")
    cv = _check_curves(v_curves, "v_curves")
    degree = as_degree(degree, "degree", minimum=1, maximum=9)
    pts = np.vstack([c.points for c in cu + cv])
    diag = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))
    if diag == 0:
        raise GeometryError("u_curves: the network has no extent (every control point coincides)")
    tol = 1e-7 * diag if tol is None else as_tolerance(tol, "tol", floor=64 * EPS * diag,
                                                           why="the rounding of evaluating the curves")
    s, t, gaps = intersect_network(cu, cv, tol)
    m, n = s.shape
    big_u, big_v = s.mean(axis=0), t.mean(axis=1)
    for label, vals in (("v_curves", big_u), ("u_curves", big_v)):
        if np.any(np.diff(vals) <= 0):
            raise GeometryError(f"{label}: the curves must be given in the order they cross the other direction "
                                f"(mean intersection parameters {np.round(vals, 6).tolist()})")
    cu = [c if np.allclose(s[i], big_u, rtol=0, atol=4 * EPS) else
          _reparametrize(c, s[i], big_u, f"u_curves[{i}]") for i, c in enumerate(cu)]
    cv = [c if np.allclose(t[:, j], big_v, rtol=0, atol=4 * EPS) else
          _reparametrize(c, t[:, j], big_v, f"v_curves[{j}]") for j, c in enumerate(cv)]
    cu, cv = _compatible(cu), _compatible(cv)
    qs, ps = min(degree, m - 1), min(degree, n - 1)
    # Skinning across the u-curves (in v), across the v-curves (in u), and the tensor product of points.
    kv_s, net1 = interpolate(big_v, np.array([c.points for c in cu]), qs)
    net1 = np.swapaxes(net1, 0, 1)                                         # (nu_c, m, 3)
    ku_s, net2 = interpolate(big_u, np.array([c.points for c in cv]), ps)  # (n, nv_c, 3)
    x = 0.5 * (np.array([[cu[i].evaluate(big_u[j]) for j in range(n)] for i in range(m)]) +
               np.array([[cv[j].evaluate(big_v[i]) for j in range(n)] for i in range(m)]))  # (m, n, 3)
    _, tmp = interpolate(big_u, np.swapaxes(x, 0, 1), ps)                  # (n, m, 3) in u
    _, net3 = interpolate(big_v, np.swapaxes(tmp, 0, 1), qs)               # (m, n, 3) in v
    net3 = np.swapaxes(net3, 0, 1)                                          # (n, m, 3)
    terms = [(cu[0].degree, qs, cu[0].knots, kv_s, net1),
             (ps, cv[0].degree, ku_s, cv[0].knots, net2),
             (ps, qs, ku_s, kv_s, net3)]
    pu, pv = max(tt[0] for tt in terms), max(tt[1] for tt in terms)
    terms = [_elevate_surface(*tt[:5], pu, pv) for tt in terms]
    tu = _union_knots([tt[2] for tt in terms])
    tv = _union_knots([tt[3] for tt in terms])
    nets = [_refine_surface(tt[0], tt[1], tt[2], tt[3], tt[4], tu, tv)[2] for tt in terms]
    surface = BSplineSurface(pu, pv, tu, tv, nets[0] + nets[1] - nets[2])
    if return_info:
        return surface, {"tol": tol, "max_gap": float(gaps.max()), "U": big_u, "V": big_v}
    return surface

"""Curvature of surfaces (seed §15.9): parametric, at the corners of rational patches, and implicit.

Parametric surfaces (any with second derivatives): the fundamental forms (15.48), (15.49) give the
Gaussian curvature (15.46), the mean curvature (15.47) and, through Remark 3 of §15.9.1, the principal
curvatures and directions. Instead of ``k = H +- sqrt(H^2 - K)``, which loses all digits near an umbilic
(H^2 and K agree there), the shape operator is written as a symmetric 2x2 matrix ``[[a, b], [b, c]]`` in
the orthonormal tangent frame ``e1 = r_u/|r_u|``, ``e2 = n x e1``, and its eigenvalues are
``(a+c)/2 +- hypot((a-c)/2, b)``: the same numbers without the cancellation.

The normal is ``n = r_u x r_v / |r_u x r_v|``, the orientation OCC's ``GeomLProp_SLProps`` uses, so the
signs of H, k1 and k2 match ``Part.Surface.curvature``. ``k1 >= k2`` always.

Corner formulas: (15.54)-(15.55) for tensor-product rational Bézier patches, (15.59)-(15.60) for
triangular ones, both at the corner ``(u, v) = (0, 0)`` from control-net quantities only.
Remark 2 (any point by subdivision): :func:`curvatures_by_subdivision`.
Implicit surfaces: (15.61), (15.62) from the gradient and Hessian of ``f``.
"""
import numpy as np

from cagd_wb.core.validate import as_array, as_degree, as_points, as_real, as_weights
from cagd_wb.errors import GeometryError


# --- parametric surfaces --------------------------------------------------------------------------
def _derivative_stack(ru, rv, ruu, ruv, rvv, name):
    arrs = []
    for label, x in (("S_u", ru), ("S_v", rv), ("S_uu", ruu), ("S_uv", ruv), ("S_vv", rvv)):
        a = as_array(x, f"{name} {label}")
        a = np.atleast_2d(a)
        if a.ndim != 2 or a.shape[1] != 3:
            raise GeometryError(f"{name} {label}: must have shape (N, 3), got {np.shape(x)}")
        arrs.append(a)
    n = arrs[0].shape[0]
    for label, a in zip(("S_v", "S_uu", "S_uv", "S_vv"), arrs[1:]):
        if a.shape[0] != n:
            raise GeometryError(f"{name} {label}: has {a.shape[0]} rows, S_u has {n}")
    return arrs


def fundamental_forms(ru, rv, ruu, ruv, rvv):
    """``(E, F, G, L, M, N, n)``: first (15.48) and second (15.49) fundamental forms and the unit normal.

    Raises :class:`GeometryError` where ``r_u x r_v = 0`` (a singular point: no tangent plane).
    """
    ru, rv, ruu, ruv, rvv = _derivative_stack(ru, rv, ruu, ruv, rvv, "derivatives")
    cross = np.cross(ru, rv)
    w = np.linalg.norm(cross, axis=1)
    scale = np.linalg.norm(ru, axis=1) * np.linalg.norm(rv, axis=1)
    bad = ~(w > 1e-14 * scale)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise GeometryError(f"derivatives: S_u x S_v vanishes at point {i}; the surface has no normal there")
    nrm = cross / w[:, None]
    e = np.einsum("ij,ij->i", ru, ru)
    f = np.einsum("ij,ij->i", ru, rv)
    g = np.einsum("ij,ij->i", rv, rv)
    ll = np.einsum("ij,ij->i", ruu, nrm)
    mm = np.einsum("ij,ij->i", ruv, nrm)
    nn = np.einsum("ij,ij->i", rvv, nrm)
    return e, f, g, ll, mm, nn, nrm


def _shape_operator(ru, rv, ruu, ruv, rvv):
    """Shape operator ``[[a, b], [b, c]]`` in the frame ``e1 = r_u/|r_u|``, ``e2 = n x e1``, and the frame.

    With ``W = |r_u x r_v|``: ``e2 = (E r_v - F r_u) / (sqrt(E) W)``, so
    ``a = L/E``, ``b = (M E - L F)/(E W)``, ``c = (L F^2 - 2 M F E + N E^2)/(E W^2)`` (II in that basis).
    """
    e, f, g, ll, mm, nn, nrm = fundamental_forms(ru, rv, ruu, ruv, rvv)
    ru, rv = np.atleast_2d(ru), np.atleast_2d(rv)
    w = np.linalg.norm(np.cross(ru, rv), axis=1)
    se = np.sqrt(e)
    e1 = ru / se[:, None]
    e2 = np.cross(nrm, e1)
    a = ll / e
    b = (mm * e - ll * f) / (e * w)
    c = (ll * f * f - 2.0 * mm * f * e + nn * e * e) / (e * w * w)
    return a, b, c, e1, e2, nrm


def curvatures_from_derivatives(ru, rv, ruu, ruv, rvv):
    """``(K, H, k1, k2)`` from first and second partial derivatives, each ``(N, 3)`` (15.46), (15.47).

    ``K = LN - M^2 / (EG - F^2)`` and ``H = (LG - 2MF + NE) / (2(EG - F^2))`` are computed as the
    determinant and half trace of the shape operator; ``k1 >= k2`` are its eigenvalues (Remark 3).
    """
    a, b, c, *_ = _shape_operator(ru, rv, ruu, ruv, rvv)
    h = 0.5 * (a + c)
    r = np.hypot(0.5 * (a - c), b)
    k1, k2 = h + r, h - r
    # k1 k2 is the determinant a c - b^2 without its cancellation near umbilics.
    return k1 * k2, h, k1, k2


def principal_directions(ru, rv, ruu, ruv, rvv):
    """``(d1, d2)``: unit 3-D principal directions of ``k1`` and ``k2`` (Remark 3 of §15.9.1), ``(N, 3)`` each.

    The eigenvector of ``[[a, b], [b, c]]`` for the larger eigenvalue makes the angle
    ``phi = atan2(2b, a - c) / 2`` with ``e1``; at an umbilic (``a = c``, ``b = 0``) every direction is
    principal and ``e1`` is returned.
    """
    a, b, c, e1, e2, _ = _shape_operator(ru, rv, ruu, ruv, rvv)
    phi = 0.5 * np.arctan2(2.0 * b, a - c)
    cs, sn = np.cos(phi)[:, None], np.sin(phi)[:, None]
    return cs * e1 + sn * e2, -sn * e1 + cs * e2


def _second_derivatives(surface, u, v):
    """``(S_u, S_v, S_uu, S_uv, S_vv)`` from ``surface.derivatives(u, v, order=2)``.

    Accepts both layouts in the kernel: the array ``D[k, l]`` of B-spline and Bézier surfaces, and the tuple
    ``(S, S_s, S_t, S_ss, S_st, S_tt)`` of T-splines (B-spline surfaces evaluate through their Bézier
    patches, :func:`cagd_wb.core.elements.evaluate_patches`).
    """
    d = surface.derivatives(u, v, order=2)
    if isinstance(d, tuple):
        _, ru, rv, ruu, ruv, rvv = d
        return ru, rv, ruu, ruv, rvv
    d = np.asarray(d)
    return d[1, 0], d[0, 1], d[2, 0], d[1, 1], d[0, 2]


def surface_curvatures(surface, u, v):
    """``(K, H, k1, k2)`` at the parameter pairs ``(u[i], v[i])`` of any 3-D surface with second derivatives.

    Works for :class:`BSplineSurface`, :class:`BezierSurface` and T-splines (their ``derivatives(u, v,
    order=2)`` validate the parameters). Each result has shape ``(N,)``.
    """
    return curvatures_from_derivatives(*_second_derivatives(surface, u, v))


def surface_principal_directions(surface, u, v):
    """``(d1, d2)`` principal directions of ``k1 >= k2`` at ``(u[i], v[i])``; see :func:`principal_directions`."""
    return principal_directions(*_second_derivatives(surface, u, v))


# --- corner formulas (§15.9.1, §15.9.2) -------------------------------------------------------------
def _corner_frame(p00, p10, p01):
    a, b = p10 - p00, p01 - p00
    axb = np.cross(a, b)
    area2 = float(np.dot(axb, axb))
    scale = float(np.dot(a, a) * np.dot(b, b))
    if not area2 > 1e-28 * scale or scale == 0:
        raise GeometryError("points: the corner points P00, P10, P01 are collinear; the corner has no tangent plane")
    return a, b, axb / np.sqrt(area2), area2


def corner_curvatures(points, weights=None):
    """``(K, H)`` at the corner ``(0, 0)`` of a tensor-product rational Bézier patch (15.54), (15.55).

    ``points`` has shape ``(n+1, m+1, 3)`` (degree n in u, m in v, n, m >= 2 unless the patch is flat in
    that direction: degree 1 gives the factor (n-1)/n = 0). ``h_ij`` are signed distances of ``P_ij`` from
    the plane of ``P00, P10, P01``, positive on the side of ``a x b`` (15.50).

    (15.54) as printed has a misplaced fraction bar; this is the form that (15.52), (15.53) substituted in
    (15.46) give: ``K = (w00/(w10 w01))^2 ((n-1)/n (m-1)/m w20 w02 h20 h02 - w11^2 h11^2) / |a x b|^2``.
    """
    p = as_array(points, "points", ndim=3)
    if p.shape[2] != 3 or p.shape[0] < 2 or p.shape[1] < 2:
        raise GeometryError(f"points: must have shape (n+1, m+1, 3) with n, m >= 1, got {p.shape}")
    w = np.ones(p.shape[:2]) if weights is None else as_weights(weights, p.shape[:2])
    n, m = p.shape[0] - 1, p.shape[1] - 1
    a, b, unit, area2 = _corner_frame(p[0, 0], p[1, 0], p[0, 1])

    def h(i, j):
        return float(np.dot(p[i, j] - p[0, 0], unit))

    fn = (n - 1) / n
    fm = (m - 1) / m
    t20 = fn * w[2, 0] * h(2, 0) if n >= 2 else 0.0
    t02 = fm * w[0, 2] * h(0, 2) if m >= 2 else 0.0
    t11 = w[1, 1] * h(1, 1)
    w00, w10, w01 = w[0, 0], w[1, 0], w[0, 1]
    k_g = (w00 / (w10 * w01)) ** 2 * (t20 * t02 - t11 ** 2) / area2
    k_m = (w00 / (w10 ** 2 * w01 ** 2)
           * (w01 ** 2 * np.dot(b, b) * t20 - 2 * w10 * w01 * np.dot(a, b) * t11 + w10 ** 2 * np.dot(a, a) * t02)
           / (2 * area2))
    return float(k_g), float(k_m)


def triangular_corner_curvatures(points, degree, weights=None):
    """``(K, H)`` at the corner ``(u, v) = (0, 0)`` (the vertex ``P_(0,0,n)``) of a triangular rational patch.

    (15.59), (15.60) with the patch of (15.58): ``points[idx(i, j, k)]`` in the order
    ``[(i, j, n-i-j) for i in range(n+1) for j in range(n+1-i)]``, u pairing with i and v with j.
    (15.60) as printed has ``w_(00(n-1))^2`` where the substitution of (15.52), (15.53) gives ``w_(01(n-1))^2``;
    the latter is used.
    """
    n = as_degree(degree, "degree", minimum=1)
    count = (n + 1) * (n + 2) // 2
    p = as_points(points, "points", dim=3)
    if p.shape[0] != count:
        raise GeometryError(f"points: a degree-{n} triangular patch has {count} points, got {p.shape[0]}")
    w = np.ones(count) if weights is None else as_weights(weights, count)
    index = {ij: r for r, ij in enumerate((i, j) for i in range(n + 1) for j in range(n + 1 - i))}
    p00, p10, p01 = p[index[0, 0]], p[index[1, 0]], p[index[0, 1]]
    a, b, unit, area2 = _corner_frame(p00, p10, p01)
    if n < 2:
        return 0.0, 0.0

    def h(i, j):
        return float(np.dot(p[index[i, j]] - p00, unit))

    c = (n - 1) / n
    w00, w10, w01 = w[index[0, 0]], w[index[1, 0]], w[index[0, 1]]
    w20, w02, w11 = w[index[2, 0]], w[index[0, 2]], w[index[1, 1]]
    k_g = c ** 2 * (w00 / (w10 * w01)) ** 2 * (w20 * w02 * h(2, 0) * h(0, 2) - w11 ** 2 * h(1, 1) ** 2) / area2
    k_m = (c * w00 / (w10 ** 2 * w01 ** 2)
           * (w01 ** 2 * np.dot(b, b) * w20 * h(2, 0) - 2 * w10 * w01 * np.dot(a, b) * w11 * h(1, 1)
              + w10 ** 2 * np.dot(a, a) * w02 * h(0, 2))
           / (2 * area2))
    return float(k_g), float(k_m)


# --- implicit surfaces (§15.9.3) --------------------------------------------------------------------
def implicit_curvatures(gradient, hessian):
    """``(K, H)`` of the implicit surface ``f = 0`` from ``grad f`` ``(N, 3)`` and ``Hess f`` ``(N, 3, 3)``.

    (15.62) and (15.61), with ``lambda = |grad f|``. H is positive where the surface bends away from
    ``grad f``: the unit sphere ``x^2 + y^2 + z^2 - 1`` has ``K = 1`` and ``H = 1``.
    """
    g = np.atleast_2d(as_array(gradient, "gradient"))
    hs = as_array(hessian, "hessian")
    if hs.ndim == 2:
        hs = hs[None]
    if g.ndim != 2 or g.shape[1] != 3:
        raise GeometryError(f"gradient: must have shape (N, 3), got {np.shape(gradient)}")
    if hs.shape != (g.shape[0], 3, 3):
        raise GeometryError(f"hessian: must have shape ({g.shape[0]}, 3, 3), got {np.shape(hessian)}")
    lam = np.linalg.norm(g, axis=1)
    if np.any(lam == 0):
        i = int(np.flatnonzero(lam == 0)[0])
        raise GeometryError(f"gradient: vanishes at point {i}; the implicit surface is singular there")
    fx, fy, fz = g.T
    fxx, fyy, fzz = hs[:, 0, 0], hs[:, 1, 1], hs[:, 2, 2]
    fxy, fyz, fxz = hs[:, 0, 1], hs[:, 1, 2], hs[:, 0, 2]
    k_m = (fzz * (fy ** 2 + fx ** 2) - 2 * fx * fy * fxy + fxx * (fy ** 2 + fz ** 2) - 2 * fy * fz * fyz
           + fyy * (fx ** 2 + fz ** 2) - 2 * fz * fx * fxz) / (2 * lam ** 3)
    k_g = (-2 * fx * fy * fxy * fzz + fyy * fxx * fz ** 2 - 2 * fy * fz * fyz * fxx + fzz * fyy * fx ** 2
           - 2 * fz * fx * fxz * fyy + fxx * fzz * fy ** 2 - fx ** 2 * fyz ** 2 - fy ** 2 * fxz ** 2
           - fz ** 2 * fxy ** 2 + 2 * fx * fy * fxz * fyz + 2 * fy * fz * fxy * fxz
           + 2 * fx * fz * fxy * fyz) / lam ** 4
    return k_g, k_m


def curvatures_by_subdivision(patch, u, v):
    """``(K, H)`` at ``(u, v)`` of a (rational) :class:`BezierSurface` by Remark 2 of §15.9.1.

    The patch is split at (u, v) by de Casteljau; the piece with (u, v) at a corner is reoriented so that
    corner is its ``P00`` and (15.54)-(15.55) are applied. Reversing one parameter direction reverses the
    normal, so H changes sign once for each direction reversed. Curvature does not change under the affine
    reparametrizations involved. Scalars ``u``, ``v`` in [0, 1].
    """
    u = as_real(u, "u", 0.0, 1.0)
    v = as_real(v, "v", 0.0, 1.0)
    piece, flips = patch, 0
    left, right = piece.subdivide_s(u) if 0.0 < u < 1.0 else (piece, piece)
    piece = right if u < 1.0 else left
    low, high = piece.subdivide_t(v) if 0.0 < v < 1.0 else (piece, piece)
    piece = high if v < 1.0 else low
    pts = piece.points
    w = piece.weights
    if u == 1.0:
        pts, w, flips = pts[::-1], (None if w is None else w[::-1]), flips + 1
    if v == 1.0:
        pts, w, flips = pts[:, ::-1], (None if w is None else w[:, ::-1]), flips + 1
    k_g, k_m = corner_curvatures(pts, w)
    return k_g, (-k_m if flips % 2 else k_m)

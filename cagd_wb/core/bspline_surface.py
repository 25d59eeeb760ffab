"""Tensor-product B-spline surfaces, polynomial and rational (seed §15.6), evaluated through their Bézier
patches (:mod:`cagd_wb.core.elements`). Re-exported by :mod:`cagd_wb.core.bspline`.
"""

import numpy as np

from cagd_wb.core.bezier import check_domain
from cagd_wb.core.elements import PatchGrid, evaluate_patch_grid, evaluate_patches
from cagd_wb.core.knots import insert_homogeneous, validate_knots
from cagd_wb.core.rational import surface_derivatives
from cagd_wb.core.validate import (
    MAX_DEGREE,
    as_array,
    as_count,
    as_degree,
    as_order,
    as_real,
    as_weights,
    check_array_size,
)
from cagd_wb.errors import DomainError, GeometryError, KnotVectorError

#: Highest derivative order of a rational surface (the quotient rule of rational.py costs O(order^4)).
MAX_RATIONAL_ORDER = 20


class BSplineSurface:
    """A tensor-product B-spline surface (§15.6), optionally rational; points ``(nu, nv, dim)``."""

    def __init__(self, degree_u, degree_v, knots_u, knots_v, points, weights=None,
                 periodic_u=False, periodic_v=False):
        p = as_array(points, "points", finite=False)
        if p.ndim != 3 or min(p.shape) < 1:
            raise GeometryError(f"points: surface control points must have shape (nu, nv, dim), got {p.shape}")
        if not np.all(np.isfinite(p)):
            i, j = np.argwhere(~np.isfinite(p).all(axis=2))[0]
            raise GeometryError(f"points: control point ({i}, {j}) is not finite (non-finite coordinate)")
        self._pu = as_degree(degree_u, "degree_u", minimum=1)
        self._pv = as_degree(degree_v, "degree_v", minimum=1)
        self._ku = validate_knots(knots_u, self._pu, p.shape[0], "knots_u")
        self._kv = validate_knots(knots_v, self._pv, p.shape[1], "knots_v")
        self._points = p
        self._weights = None if weights is None else as_weights(weights, p.shape[:2], "weights")
        self._periodic = (bool(periodic_u), bool(periodic_v))
        for a in (self._ku, self._kv, self._points) + (() if self._weights is None else (self._weights,)):
            a.flags.writeable = False

    degree_u = property(lambda self: self._pu)
    degree_v = property(lambda self: self._pv)
    knots_u = property(lambda self: self._ku)
    knots_v = property(lambda self: self._kv)
    points = property(lambda self: self._points)
    weights = property(lambda self: self._weights)
    is_rational = property(lambda self: self._weights is not None)
    periodic_u = property(lambda self: self._periodic[0])
    periodic_v = property(lambda self: self._periodic[1])
    dim = property(lambda self: self._points.shape[2])

    @property
    def domain(self):
        nu, nv = self._points.shape[:2]
        return ((float(self._ku[self._pu]), float(self._ku[nu])), (float(self._kv[self._pv]), float(self._kv[nv])))

    def homogeneous(self):
        w = np.ones(self._points.shape[:2]) if self._weights is None else self._weights
        return np.concatenate([self._points * w[..., None], w[..., None]], axis=2)

    def _ctrl(self):
        return self._points if self._weights is None else self.homogeneous()

    def _uv(self, u, v):
        (a, b), (c, d) = self.domain
        u = np.atleast_1d(check_domain(u, a, b, "u"))
        v = np.atleast_1d(check_domain(v, c, d, "v"))
        if u.shape != v.shape:
            raise GeometryError(f"v: u and v must have equal lengths, got {u.shape} and {v.shape}")
        return u.ravel(), v.ravel()

    def _patches(self):
        """Bézier patches of every span pair, cached on this immutable object (§6.3 on both directions).

        Returns ``(grid, nets)``: the :class:`~cagd_wb.core.elements.PatchGrid` of the span breaks and the
        nets ``(patches, p+1, q+1, d)``, homogeneous when rational (``d = dim + 1``), patch ``(i, j)`` being
        number ``i * (spans in v) + j``.
        """
        cache = getattr(self, "_patch_cache", None)
        if cache is None:
            pieces = self.to_bezier()
            bu = np.unique([p[0][0] for p in pieces] + [pieces[-1][0][1]])
            bv = np.unique([p[1][0] for p in pieces] + [pieces[-1][1][1]])
            d = self._ctrl().shape[2]
            nets = np.empty((bu.size - 1, bv.size - 1, self._pu + 1, self._pv + 1, d))
            for (u0, _), (v0, _), h in pieces:
                i = int(np.searchsorted(bu, u0))
                j = int(np.searchsorted(bv, v0))
                nets[i, j] = h if self._weights is not None else h[..., :-1]
            cache = (PatchGrid((self._pu, self._pv), bu, bv), nets.reshape((-1,) + nets.shape[2:]))
            self._patch_cache = cache
        return cache

    def _patch_ders(self, u, v, order, chunk=1 << 18):
        """Homogeneous (or Cartesian, when polynomial) partials ``(order+1, order+1, N, d)`` through the
        patches, in chunks of ``chunk`` points so that memory stays flat for any N."""
        grid, nets = self._patches()
        # polynomial partials of order above p + q vanish: compute only up to there
        eff = order if self._weights is not None else min(order, self._pu + self._pv)
        out = np.zeros((order + 1, order + 1, u.size, nets.shape[-1]))
        for s in range(0, u.size, chunk):
            out[:eff + 1, :eff + 1, s:s + chunk] = evaluate_patches(grid, nets, u[s:s + chunk], v[s:s + chunk], eff)
        return out

    def evaluate(self, u, v):
        """Points at the pairs ``(u[i], v[i])``: shape ``(N, dim)`` (or ``(dim,)`` for scalars).

        Each point is evaluated on the Bézier patch of its span pair: the tensor Bernstein basis of the local
        parameters times that patch's net (:func:`cagd_wb.core.elements.evaluate_patches`), equal to
        Cox-de Boor to rounding; rational surfaces divide by the weight (§15.2).
        """
        scalar = np.ndim(u) == 0 and np.ndim(v) == 0
        u, v = self._uv(u, v)
        check_array_size((u.size, self._ctrl().shape[2]), "evaluate")
        out = self._patch_ders(u, v, 0)[0, 0]
        if self._weights is not None:
            out = out[:, :-1] / out[:, -1:]
        return out[0] if scalar else out

    def evaluate_grid(self, u, v):
        """Points on the grid ``u x v``: shape ``(len(u), len(v), dim)``.

        Through the Bézier patches with the tensor structure (:func:`cagd_wb.core.elements.evaluate_patch_grid`):
        the u-contraction once per u value and patch row, then one matrix product per patch column.
        """
        (a, b), (c, d) = self.domain
        u = np.atleast_1d(check_domain(u, a, b, "u")).ravel()
        v = np.atleast_1d(check_domain(v, c, d, "v")).ravel()
        check_array_size((u.size, v.size, self._ctrl().shape[2]), "evaluate_grid")
        grid, nets = self._patches()
        pts = evaluate_patch_grid(grid, nets, u, v, 0, rational=self._weights is not None)[0]
        return np.moveaxis(pts, 0, -1)

    def derivatives(self, u, v, order=1):
        """Partial derivatives ``D[k, l] = d^(k+l) S / du^k dv^l`` for ``k + l <= order``.

        Shape ``(order+1, order+1, N, dim)``; entries with ``k + l > order`` are zero. Through the Bézier
        patches (hodograph rule, §2.7, in each direction); rational surfaces by the quotient rule. ``order`` is
        at most MAX_DEGREE (``MAX_RATIONAL_ORDER`` = 20 for rational surfaces, whose quotient rule costs
        O(order^4)), and the result must fit the memory limit.
        """
        order = as_order(order, "order", maximum=MAX_DEGREE if self._weights is None else MAX_RATIONAL_ORDER)
        u, v = self._uv(u, v)
        check_array_size((order + 1, order + 1, u.size, self._ctrl().shape[2]), "derivatives")
        out = self._patch_ders(u, v, order)
        if self._weights is not None:
            out = surface_derivatives(out)
        return out

    def normal(self, u, v):
        """Unit normals ``S_u x S_v / |S_u x S_v|`` (§15.3), 3-D surfaces; see :func:`unit_normals`."""
        if self.dim != 3:
            raise GeometryError(f"points: normals need a 3-D surface, got dimension {self.dim}")
        d = self.derivatives(u, v, 1)
        return unit_normals(d[1, 0], d[0, 1])

    def insert_knot_u(self, u, r=1):
        """Insert a u knot r times (Boehm on every column)."""
        u = float(check_domain(as_real(u, "u", error=DomainError), *self.domain[0], "u"))
        r = as_count(r, "r", 0, error=KnotVectorError)
        k, h = insert_homogeneous(self._ku, self._pu, self.homogeneous(), u, r)
        return self._from_h(k, self._kv, h)

    def insert_knot_v(self, v, r=1):
        """Insert a v knot r times (Boehm on every row)."""
        v = float(check_domain(as_real(v, "v", error=DomainError), *self.domain[1], "v"))
        r = as_count(r, "r", 0, error=KnotVectorError)
        k, h = insert_homogeneous(self._kv, self._pv, np.swapaxes(self.homogeneous(), 0, 1), v, r)
        return self._from_h(self._ku, k, np.swapaxes(h, 0, 1))

    def _from_h(self, ku, kv, h):
        if self._weights is None:
            return BSplineSurface(self._pu, self._pv, ku, kv, h[..., :-1])
        return BSplineSurface(self._pu, self._pv, ku, kv, h[..., :-1] / h[..., -1:], h[..., -1])

    def to_bezier(self):
        """Bézier extraction: ``[((u0, u1), (v0, v1), homogeneous points (p+1, q+1, dim+1))]`` per nonempty patch."""
        surf = self
        (a, b), (c, d) = self.domain
        for kn, p, ins, lo, hi in ((self._ku, self._pu, "insert_knot_u", a, b),
                                   (self._kv, self._pv, "insert_knot_v", c, d)):
            for x in np.unique(kn[(kn >= lo) & (kn <= hi)]):
                cur = surf._ku if ins == "insert_knot_u" else surf._kv
                s = int(np.sum(cur == x))
                if s < p:
                    surf = getattr(surf, ins)(float(x), p - s)
        h = surf.homogeneous()
        patches = []
        bu = np.unique(surf._ku[(surf._ku >= a) & (surf._ku <= b)])
        bv = np.unique(surf._kv[(surf._kv >= c) & (surf._kv <= d)])
        for u0, u1 in zip(bu[:-1], bu[1:]):
            iu = int(np.searchsorted(surf._ku, u0, side="right") - 1)
            for v0, v1 in zip(bv[:-1], bv[1:]):
                iv = int(np.searchsorted(surf._kv, v0, side="right") - 1)
                patches.append(((float(u0), float(u1)), (float(v0), float(v1)),
                                h[iu - self._pu: iu + 1, iv - self._pv: iv + 1].copy()))
        return patches


    def remove_knot_u(self, u, num=1, tol=None):
        """This surface with the interior u knot ``u`` removed ``num`` times within ``tol`` (§11.1 example 4)."""
        from cagd_wb.core import knot_removal  # knot_removal builds on this module
        return knot_removal.require_removed(knot_removal.remove_knot_u(self, u, num, tol), num, u, tol)

    def remove_knot_v(self, v, num=1, tol=None):
        """This surface with the interior v knot ``v`` removed ``num`` times within ``tol`` (§11.1 example 4)."""
        from cagd_wb.core import knot_removal  # knot_removal builds on this module
        return knot_removal.require_removed(knot_removal.remove_knot_v(self, v, num, tol), num, v, tol, "v")

    def curvatures(self, u, v):
        """``(K, H, k1, k2)``: Gaussian, mean and principal (``k1 >= k2``) curvatures at ``(u[i], v[i])`` (§15.9).

        Delegates to :func:`cagd_wb.core.surface_curvature.surface_curvatures`; 3-D surfaces only.
        """
        from cagd_wb.core import surface_curvature  # surface_curvature builds on this module
        if self.dim != 3:
            raise GeometryError(f"curvatures: the surface must be 3-D, it has dimension {self.dim}")
        return surface_curvature.surface_curvatures(self, u, v)


def unit_normals(su, sv):
    """``S_u x S_v`` normalized, row by row, scaled before the product (no overflow or underflow at 1e+-300).

    Where the cross product vanishes (a degenerate corner or a collapsed edge) the normal is undefined and
    the zero vector is returned, never NaN.
    """
    su, sv = np.atleast_2d(su), np.atleast_2d(sv)
    a = np.ldexp(su, -np.frexp(np.abs(su).max(axis=1))[1][:, None])
    b = np.ldexp(sv, -np.frexp(np.abs(sv).max(axis=1))[1][:, None])
    n = np.cross(a, b)
    n = np.ldexp(n, -np.frexp(np.abs(n).max(axis=1))[1][:, None])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return np.where(length > 0, n / np.where(length > 0, length, 1.0), 0.0)

"""Free-form deformation (seed ch. 14): a Bézier lattice that moves points, and curves and surfaces exactly.

A :class:`Lattice` is a parallelepiped ``origin + s S + t T + u U`` (``0 <= s, t, u <= 1``; in the plane just
``S, T``) with a tensor-product Bézier volume of degrees ``(l, m, n)`` over it, the trivariate form of (14.2):

    X(s, t, u) = sum_ijk B_i^l(s) B_j^m(t) B_k^n(u) w_ijk P_ijk / sum_ijk B_i^l(s) B_j^m(t) B_k^n(u) w_ijk.

The local coordinates of a point are (14.1) generalized to skew axes: ``x - origin = s S + t T + u U``. With
the undisplaced control points (14.3) and unit weights the map is the identity.

Exact deformation by composition
--------------------------------
The local coordinates are affine in the point, so along a Bézier curve ``C(t) = h(t) / w(t)`` of degree d
the products ``w s(C)`` and ``w (1 - s(C))`` are Bernstein polynomials of degree d whose coefficients are
``w_i s(P_i)`` and ``w_i (1 - s(P_i))``. Then ``w^l B_i^l(s(C)) = C(l, i) (w s)^i (w (1 - s))^(l-i)`` is a
polynomial of degree ``l d``, and the deformed curve is the rational Bézier curve of degree ``(l + m + n) d``
with homogeneous points ``sum_ijk [w^l B_i^l] [w^m B_j^m] [w^n B_k^n] (w_ijk P_ijk, w_ijk)`` (the common factor
``w^(l+m+n)`` cancels). A coordinate that is constant along a polynomial curve contributes degree 0: a line
``s = const`` of the seed's 2-D example maps to a Bézier curve of degree n (§14.0.1), with points
``H_j(s)``. Surfaces are the same with tensor-product Bernstein products, B-splines piece by piece (Bézier
extraction, §6.3) and reassembled with every break of full multiplicity, which is exact. The composition
needs the shape inside the lattice: its control points must be (then the convex hull puts the curve there),
since outside it :meth:`Lattice.deform` leaves points where they are and the map is only piecewise
polynomial.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.bspline import BSplineCurve, BSplineSurface
from cagd_wb.core.validate import (MAX_DEGREE, as_array, as_degree, as_points, as_weights, check_array_size,
                                   check_budget, freeze)
from cagd_wb.errors import DegreeError, DomainError, GeometryError

#: Local coordinates this far outside [0, 1] (relative) still count as inside (rounding of (14.1)).
INSIDE_SLACK = 1e-12
#: Work limit of one exact deformation (coefficient products), a few seconds of numpy.
WORK_LIMIT = 2e10


class Lattice:
    """An FFD lattice: ``Lattice(origin, axes, degrees, points=None, weights=None)``.

    ``origin`` is a point of dimension D (2 or 3); ``axes`` the D edge vectors S, T(, U) as rows; ``degrees``
    ``(l, m(, n))``. ``points`` (shape ``(l+1, m+1, n+1, D)``) default to the undisplaced lattice (14.3),
    ``weights`` to 1. Immutable; :meth:`moved` and :meth:`with_points` return new lattices.
    """

    def __init__(self, origin, axes, degrees, points=None, weights=None):
        o = as_array(origin, "origin", ndim=1)
        if o.size not in (2, 3):
            raise GeometryError(f"origin: a lattice is 2-D or 3-D, got {o.size} coordinates")
        dim = o.size
        a = as_array(axes, "axes", ndim=2)
        if a.shape != (dim, dim):
            raise GeometryError(f"axes: expected {dim} axes of {dim} coordinates, got shape {a.shape}")
        _check_axes(a)
        try:
            degs = tuple(degrees)
        except TypeError:
            raise DegreeError(f"degrees: expected {dim} degrees, got {degrees!r}") from None
        if len(degs) != dim:
            raise DegreeError(f"degrees: expected {dim} degrees (one an axis), got {len(degs)}")
        degs = tuple(as_degree(d, f"degrees[{i}]", minimum=1, maximum=64) for i, d in enumerate(degs))
        shape = tuple(d + 1 for d in degs)
        if points is None:
            grids = np.meshgrid(*[np.linspace(0, 1, d + 1) for d in degs], indexing="ij")
            local = np.stack(grids, axis=-1)
            pts = o + local @ a
        else:
            pts = as_array(points, "points")
            if pts.shape != shape + (dim,):
                raise GeometryError(f"points: expected shape {shape + (dim,)}, got {pts.shape}")
        self._origin, self._axes, self._degrees = o, a, degs
        self._points = np.array(pts, dtype=float)
        self._weights = None if weights is None else as_weights(weights, shape, "weights").copy()
        self._inverse = np.linalg.inv(a)
        freeze(self._origin, self._axes, self._points, self._weights)

    origin = property(lambda self: self._origin)
    axes = property(lambda self: self._axes)
    degrees = property(lambda self: self._degrees)
    points = property(lambda self: self._points)
    weights = property(lambda self: self._weights)
    dim = property(lambda self: self._origin.size)
    is_rational = property(lambda self: self._weights is not None)

    def with_points(self, points, weights=None):
        """The same region with other control points (and weights)."""
        return Lattice(self._origin, self._axes, self._degrees, points, weights if weights is not None
                       else self._weights)

    def moved(self, index, displacement):
        """The lattice with control point ``index`` (a tuple ``(i, j[, k])``) displaced by ``displacement``."""
        idx = tuple(int(i) for i in index)
        if len(idx) != self.dim or any(not 0 <= i <= d for i, d in zip(idx, self._degrees)):
            raise GeometryError(f"index: {index!r} is not a control point of a lattice of degrees {self._degrees}")
        d = as_array(displacement, "displacement", ndim=1)
        if d.size != self.dim:
            raise GeometryError(f"displacement: expected {self.dim} coordinates, got {d.size}")
        pts = self._points.copy()
        pts[idx] += d
        return self.with_points(pts)

    def homogeneous(self):
        w = np.ones(self._points.shape[:-1]) if self._weights is None else self._weights
        return np.concatenate([self._points * w[..., None], w[..., None]], axis=-1)

    # --- points -----------------------------------------------------------------------------------
    def local(self, points, name="points"):
        """Local coordinates (14.1): ``(N, D)`` with ``x = origin + sum_a s_a axes[a]``."""
        x = as_points(points, name, dim=self.dim)
        return (x - self._origin) @ self._inverse

    def inside(self, local):
        return np.all((local >= -INSIDE_SLACK) & (local <= 1 + INSIDE_SLACK), axis=-1)

    def deform(self, points):
        """Deformed points (14.2); points outside the lattice's region are not moved (§14)."""
        x = as_points(points, "points", dim=self.dim)
        s = self.local(x)
        out = x.copy()
        ins = self.inside(s)
        if ins.any():
            out[ins] = self.evaluate(np.clip(s[ins], 0.0, 1.0))
        return out

    def evaluate(self, local):
        """The lattice's Bézier volume at local coordinates ``(N, D)`` in [0, 1]^D."""
        s = np.asarray(local, dtype=float)
        h = self.homogeneous()
        out = h
        for a, d in enumerate(self._degrees):
            b = bn.basis(d, s[:, a])                                     # (N, d+1)
            out = np.einsum("ni,ni...->n...", b, out) if a else np.einsum("ni,i...->n...", b, out)
        return out[:, :-1] / out[:, -1:]

    # --- exact composition ------------------------------------------------------------------------
    def deform_bezier(self, curve):
        """The deformed :class:`BezierCurve`, exactly: degree ``d (l + m + n)`` (less along constant coordinates)."""
        if not isinstance(curve, BezierCurve):
            raise GeometryError(f"curve: expected a BezierCurve, got {type(curve).__name__}")
        h = curve.homogeneous()
        const = self._constant_axes(curve.points, curve.is_rational)
        self._check_inside(curve.points, "curve")
        out = self._compose(h, 1, const)
        return BezierCurve.from_homogeneous(out, curve.interval, rational=curve.is_rational or self.is_rational)

    def deform_curve(self, curve):
        """A deformed Bézier or B-spline curve, exactly (B-splines piece by piece, breaks of full multiplicity)."""
        if isinstance(curve, BezierCurve):
            return self.deform_bezier(curve)
        if not isinstance(curve, BSplineCurve):
            raise GeometryError(f"curve: expected a BezierCurve or BSplineCurve, got {type(curve).__name__}")
        self._check_inside(curve.points, "curve")
        const = self._constant_axes(curve.points, curve.is_rational)
        pieces = curve.to_bezier()
        rational = curve.is_rational or self.is_rational
        nets = [self._compose(pc.homogeneous(), 1, const) for pc in pieces]
        e = nets[0].shape[0] - 1
        h = np.vstack([nets[0]] + [n[1:] for n in nets[1:]])
        breaks = [pc.interval[0] for pc in pieces[1:]]
        a, b = curve.domain
        knots = np.concatenate([np.full(e + 1, a), np.repeat(breaks, e), np.full(e + 1, b)])
        return _curve_from_h(e, knots, h, rational)

    def deform_surface(self, surface):
        """A deformed Bézier or B-spline surface, exactly: degrees ``(p, q) (l + m + n)`` at most."""
        if isinstance(surface, BezierSurface):
            self._check_inside(surface.points.reshape(-1, surface.dim), "surface")
            const = self._constant_axes(surface.points.reshape(-1, surface.dim), surface.is_rational)
            out = self._compose(surface.homogeneous(), 2, const)
            rat = surface.is_rational or self.is_rational
            return BezierSurface(out[..., :-1] / out[..., -1:], out[..., -1] if rat else None)
        if not isinstance(surface, BSplineSurface):
            raise GeometryError(f"surface: expected a BezierSurface or BSplineSurface, got {type(surface).__name__}")
        flat = surface.points.reshape(-1, surface.dim)
        self._check_inside(flat, "surface")
        const = self._constant_axes(flat, surface.is_rational)
        patches = surface.to_bezier()
        bu = sorted({p[0][0] for p in patches})
        bv = sorted({p[1][0] for p in patches})
        nets = {}
        for (u0, _), (v0, _), h in patches:
            nets[bu.index(u0), bv.index(v0)] = self._compose(h, 2, const)
        eu, ev = nets[0, 0].shape[0] - 1, nets[0, 0].shape[1] - 1
        grid = np.empty((len(bu) * eu + 1, len(bv) * ev + 1, surface.dim + 1))
        for (i, j), n in nets.items():
            grid[i * eu: i * eu + eu + 1, j * ev: j * ev + ev + 1] = n
        (a, b), (c, d) = surface.domain
        ku = np.concatenate([np.full(eu + 1, a), np.repeat(bu[1:], eu), np.full(eu + 1, b)])
        kv = np.concatenate([np.full(ev + 1, c), np.repeat(bv[1:], ev), np.full(ev + 1, d)])
        rat = surface.is_rational or self.is_rational
        w = grid[..., -1]
        return BSplineSurface(eu, ev, ku, kv, grid[..., :-1] / w[..., None], w if rat else None)

    def _check_inside(self, points, name):
        s = (np.asarray(points, dtype=float) - self._origin) @ self._inverse
        bad = ~self.inside(s)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            row = s[i]
            axis = int(np.argmax((row < -INSIDE_SLACK) | (row > 1 + INSIDE_SLACK)))
            raise DomainError(f"{name}: control point {i} lies outside the lattice (local coordinate {axis} is "
                              f"{row[axis]:.6g}, not in [0, 1]); the exact deformation needs the whole shape "
                              f"inside (enlarge the lattice)")

    def _constant_axes(self, points, rational):
        """Axes along which every control point has the same local coordinate (only for polynomial shapes)."""
        if rational:
            return np.zeros(self.dim, dtype=bool)
        s = (np.asarray(points, dtype=float) - self._origin) @ self._inverse
        const = np.all(s == s[:1], axis=0)
        return const if not const.all() else np.zeros(self.dim, dtype=bool)  # a point keeps its degree

    def _compose(self, h, naxes, const):
        """Homogeneous net of the deformed piece: ``h`` has ``naxes`` Bernstein axes and D+1 coordinates."""
        pts = h[..., :-1] / h[..., -1:]
        w = h[..., -1]
        s = (pts - self._origin) @ self._inverse               # (..., D) local coordinates of the control points
        sizes = h.shape[:naxes]
        total = sum(L for L, c in zip(self._degrees, const) if not c)
        for n in sizes:
            if (n - 1) * total > MAX_DEGREE:
                raise DegreeError(f"degrees: the deformed degree {(n - 1) * total} exceeds {MAX_DEGREE}")
        check_array_size([(n - 1) * total + 1 for n in sizes] + [h.shape[-1]], "deformed control net")
        # Each lattice point costs D products of polynomials of up to prod(result sizes) coefficients.
        result = float(np.prod([(n - 1) * total + 1 for n in sizes]))
        check_budget(float(np.prod([d + 1 for d in self._degrees])) * self.dim * result ** 2,
                     WORK_LIMIT, "lattice: the exact deformation", unit="operations")
        factors = []
        for a, L in enumerate(self._degrees):
            if const[a]:
                x = float(s.reshape(-1, self.dim)[0, a])
                vals = bn.basis(L, np.array([x]))[0]
                factors.append([np.full((1,) * naxes, v) for v in vals])
            else:
                sig, tau = w * s[..., a], w * (1.0 - s[..., a])
                factors.append(_bernstein_factors(sig, tau, L, naxes))
        lat = self.homogeneous()
        # Contract the last lattice axis with constants first, then multiply polynomials inwards.
        acc = None
        for idx in np.ndindex(*lat.shape[:-1]):
            term = _product([factors[a][i] for a, i in enumerate(idx)], naxes)
            contrib = term[..., None] * lat[idx]
            acc = contrib if acc is None else acc + contrib
        return acc


def _check_axes(a):
    """Each axis nonzero and independent of the ones before it (Gram-Schmidt); names the first bad axis."""
    basis = []
    for i, v in enumerate(a):
        n = float(np.linalg.norm(v))
        if n == 0:
            raise GeometryError(f"axes: axis {i} has zero length (degenerate lattice)")
        r = v.copy()
        for e in basis:
            r = r - (r @ e) * e
        if np.linalg.norm(r) <= 1e-12 * n:
            which = "parallel to axis 0" if i == 1 else f"in the span of axes 0..{i - 1}"
            raise GeometryError(f"axes: axis {i} lies {which} (degenerate lattice)")
        basis.append(r / np.linalg.norm(r))


def _multiply(a, b, naxes):
    """Product of tensor-product Bernstein polynomials (§9.3 on each axis); trailing dims broadcast."""
    sa, sb = a.copy(), b.copy()
    for ax in range(naxes):
        shp = [1] * a.ndim
        shp[ax] = -1
        sa = sa * bn.binomials(a.shape[ax] - 1).reshape(shp)
        sb = sb * bn.binomials(b.shape[ax] - 1).reshape(shp)
    out_shape = tuple(a.shape[i] + b.shape[i] - 1 for i in range(naxes))
    c = np.zeros(out_shape + np.broadcast_shapes(a.shape[naxes:], b.shape[naxes:]))
    for idx in np.ndindex(*a.shape[:naxes]):
        sl = tuple(slice(i, i + b.shape[k]) for k, i in enumerate(idx))
        c[sl] += sa[idx] * sb
    for ax in range(naxes):
        shp = [1] * c.ndim
        shp[ax] = -1
        c = c / bn.binomials(out_shape[ax] - 1).reshape(shp)
    return c


def _bernstein_factors(sig, tau, L, naxes):
    """``C(L, i) sig^i tau^(L-i)``, i = 0..L: the factors ``w^L B_i^L(s)`` of degree ``L d`` (powers cached)."""
    one = np.ones((1,) * naxes)
    ps, pt = [one], [one]
    for _ in range(L):
        ps.append(_multiply(ps[-1], sig, naxes))
        pt.append(_multiply(pt[-1], tau, naxes))
    return [math.comb(L, i) * _multiply(ps[i], pt[L - i], naxes) for i in range(L + 1)]


def _product(polys, naxes):
    out = polys[0]
    for p in polys[1:]:
        out = _multiply(out, p, naxes)
    return out


def _curve_from_h(degree, knots, h, rational):
    w = h[:, -1]
    return BSplineCurve(degree, knots, h[:, :-1] / w[:, None], w if rational else None)

"""The exact offset (8.2) of a planar curve, its cusps and inflections: :class:`OffsetCurve` (seed ch. 8).

``O(t) = P(t) + d (y'(t), -x'(t)) / sqrt(x'(t)^2 + y'(t)^2)`` for a planar polynomial or rational Bézier or
B-spline curve ``P``; a positive distance lies on the right of the direction of travel. With the signed
curvature ``kappa = (x'y'' - y'x'') / |P'|^3`` the Frenet formulas give ``O' = P' (1 + d kappa)``: the offset
runs backwards between two cusps, where the radius of curvature on the offset side is below ``|d|``.
Cusps are the roots with ``d K < 0`` of the Bernstein polynomial ``d^2 K^2 - (D.D)^3`` (see
:meth:`~cagd_wb.core.offset.base.BasePiece.cusp_polynomial`), polished by Newton's method.

The class delegates: :mod:`.fit` (the approximation), :mod:`.certify` (its proven bound), :mod:`.trim`
(loops and self-intersections), :mod:`.series` (the interval-band protocol), :mod:`.loops` (inradius).
"""
import math

import numpy as np

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.offset.base import (as_2d, as_bspline, base_pieces, check_hodographs, de_casteljau_rows, dedupe,
                                      domain_of, is_closed, mul, planar, poly_sub, spline_in_plane, stacked_roots01)
from cagd_wb.core.offset.certify import certify_bound, group_pieces
from cagd_wb.core.offset.fit import MAX_FIT_DEGREE, approximate_offset
from cagd_wb.core.offset.loops import erased_by_offset
from cagd_wb.core.offset.series import offset_series_bounds, span_providers
from cagd_wb.core.offset.trim import trim_chain
from cagd_wb.core.validate import as_array, as_count, as_degree, as_order, as_params, as_real, as_tolerance
from cagd_wb.errors import DomainError, GeometryError, ResourceError

#: Offset smoothness (C^k) that interval bands may assume between :attr:`OffsetCurve.breakpoints`.
_BAND_SMOOTHNESS = 5
#: Highest derivative order of :meth:`OffsetCurve.derivative_bounds`.
_MAX_BOUND_ORDER = 8
#: Smallest tolerance relative to the offset's coordinate size ``max |P| + |d|`` (about 65536 ulps): below it
#: the rounding of the exact offset (8.2) and of its interval enclosure dominates, and neither the fit nor the
#: certificate converges (the same floor as :data:`cagd_wb.core.interval_approx.MIN_REL_TOL`).
MIN_REL_TOL = 2.0 ** -36
#: Largest offset coordinate size ``max |P| + |d|`` that :meth:`OffsetCurve.approximate` accepts (2^500).
_MAX_FIT_SIZE = 2.0 ** 500


def _stack_groups(pieces, key=lambda p: (len(p.K), len(p.S2))):
    """Indices of ``pieces`` grouped so that their polynomials stack (equal lengths)."""
    groups = {}
    for i, p in enumerate(pieces):
        groups.setdefault(key(p), []).append(i)
    return list(groups.values())


def _to_global(pieces, r, u):
    a = np.array([p.a for p in pieces])
    b = np.array([p.b for p in pieces])
    return list(a[r] + (b[r] - a[r]) * u)


def _cusp_roots(pieces, d):
    """Cusp parameters of pieces whose polynomials stack: the roots of the cusp polynomials
    (:meth:`BasePiece.cusp_polynomial`, one scale a piece) with ``d K < 0``, all pieces at once."""
    K = np.stack([p.K for p in pieces])
    S2 = np.stack([p.S2 for p in pieces])
    kmax, smax = np.abs(K).max(axis=1), np.abs(S2).max(axis=1)
    with np.errstate(divide="ignore"):
        lk = np.where(kmax > 0, math.log2(abs(d)) + np.log2(kmax), -np.inf)
        ls = np.where(smax > 0, 1.5 * np.log2(smax), -np.inf)
    top = np.maximum(lk, ls)
    e = np.where(np.isfinite(top), np.round(np.where(np.isfinite(top), top, 0.0)), 0.0).astype(int)
    ka = (K * np.ldexp(d, -e)[:, None]).T
    sb = (S2 * 2.0 ** (-2.0 * e / 3.0)[:, None]).T
    f = poly_sub(mul(ka, ka), mul(mul(sb, sb), sb)).T
    r, u = stacked_roots01(f)
    keep = d * de_casteljau_rows(K[r], u) < 0
    return _to_global(pieces, r[keep], u[keep])


class OffsetCurve:
    """The exact offset (8.2) of a planar Bézier, rational Bézier or B-spline curve at signed distance d.

    ``distance > 0`` is on the right of the direction of travel (seed, OCC with direction +Z). The base must
    be tangent-continuous with a nowhere-vanishing hodograph (the normal of (8.2) must exist); a corner raises
    :class:`GeometryError` naming the parameter (offset such profiles with :func:`offset_wire`).
    """

    def __init__(self, base, distance):
        base2, z = planar(base)
        d = as_real(distance, "distance")
        self._base, self._base2, self._z, self._d = base, base2, z, d
        self._pieces = base_pieces(base2)
        check_hodographs(self._pieces)
        self._check_corners()
        self._cusps = None
        self._approx = {}
        self._groups = None
        self._spanprov = None

    def _check_corners(self):
        """Raise at a joint of two pieces where the tangent is not continuous (checked on all joints at once:
        end tangents ``n (p_n - p_(n-1)) / h`` of polynomial pieces, ``bez.derivative`` of rational ones)."""
        pcs = self._pieces
        if len(pcs) < 2:
            return
        if any(p.rational for p in pcs):
            t1 = np.array([p.bez.derivative(p.b) for p in pcs[:-1]])
            t2 = np.array([p.bez.derivative(p.a) for p in pcs[1:]])
        else:
            t1 = np.array([p.bez.degree * (p.bez.points[-1] - p.bez.points[-2]) / (p.b - p.a) for p in pcs[:-1]])
            t2 = np.array([p.bez.degree * (p.bez.points[1] - p.bez.points[0]) / (p.b - p.a) for p in pcs[1:]])
        n1, n2 = np.linalg.norm(t1, axis=1), np.linalg.norm(t2, axis=1)
        bad = ((np.einsum("ij,ij->i", t1, t2) <= 0)
               | (np.abs(t1[:, 0] * t2[:, 1] - t1[:, 1] * t2[:, 0]) > 1e-9 * n1 * n2))
        if bad.any():
            t = pcs[int(np.argmax(bad)) + 1].a
            raise GeometryError(f"the base curve has a corner at t = {t:.12g} (tangent not continuous); "
                                "offset it as a wire with joins (offset_wire)")

    # --- values --------------------------------------------------------------------------------
    base = property(lambda self: self._base)
    distance = property(lambda self: self._d)
    domain = property(lambda self: domain_of(self._base2))
    pieces = property(lambda self: [p.bez for p in self._pieces])
    #: The base's Bézier pieces with their hodograph polynomials (:class:`~cagd_wb.core.offset.base.BasePiece`).
    base_pieces = property(lambda self: self._pieces)
    #: The base as a 2-D curve (its xy part), and the z of its plane (None for a 2-D base).
    base_2d = property(lambda self: self._base2)
    plane_z = property(lambda self: self._z)

    @property
    def base_groups(self):
        """The base pieces stacked by (degree, rational) for the certificate (:func:`.certify.group_pieces`),
        built once (the OffsetCurve is an immutable value)."""
        if self._groups is None:
            self._groups = group_pieces(self._pieces)
        return self._groups

    def _lift(self, xy):
        if self._z is None:
            return xy
        return np.concatenate([xy, np.full(xy.shape[:-1] + (1,), self._z)], axis=-1)

    def _base_ders(self, t, k):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        stack = self._piece_stack()
        a, b = self.domain
        if stack is None or k > 3 or not t.size or not (t.min() >= a and t.max() <= b):
            return self._base2.derivatives(t, k)   # rational, or out of the domain (it raises there)
        starts, h, hods = stack
        i = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, starts.size - 1)
        u = ((t - starts[i]) / h[i])[:, None, None]
        out = np.zeros((k + 1, t.size, 2))
        for j in range(min(k, len(hods) - 1) + 1):
            pts = hods[j][i]
            for _ in range(pts.shape[1] - 1):         # de Casteljau (2.4) on the j-th hodograph
                pts = pts[:, :-1] + u * (pts[:, 1:] - pts[:, :-1])
            out[j] = pts[:, 0]
        return out

    def _piece_stack(self):
        """``(starts, lengths, [hodographs j = 0..min(n, 3)])`` of a polynomial base of one degree, the
        j-th hodograph (S, n+1-j, 2) already divided by ``h^j`` (d/dt = (1/h) d/du), for evaluating the base
        at many parameters without the B-spline's per-call validation (None for a rational base)."""
        if not hasattr(self, "_stack"):
            pcs = self._pieces
            if any(p.rational for p in pcs) or len({p.bez.degree for p in pcs}) != 1:
                self._stack = None
            else:
                c = np.stack([p.bez.points for p in pcs])
                starts = np.array([p.a for p in pcs])
                h = np.array([p.b - p.a for p in pcs])
                hods = [c]
                for _ in range(min(c.shape[1] - 1, 3)):
                    n = hods[-1].shape[1] - 1
                    hods.append(n * np.diff(hods[-1], axis=1) / h[:, None, None])
                self._stack = (starts, h, hods)
        return self._stack

    def derivatives(self, t, k=1):
        """``[O, O', ..., O^(k)]`` at t for k <= 2, shape ``(k+1, len(t), dim)``.

        ``O' = P' (1 + d kappa)`` and ``O'' = P'' (1 + d kappa) + d kappa' P'`` with
        ``kappa = c/s^3``, ``c = x'y'' - y'x''``, ``kappa' = (c' s^2 - 3 c (P'.P''))/s^5``, ``c' = x'y''' - y'x'''``.
        """
        k = as_order(k, "k", maximum=2)
        t = as_params(t, "t")[0]
        dd = self._base_ders(t, max(k, 1) + (1 if k >= 1 else 0))
        p, p1 = dd[0], dd[1]
        s2 = np.sum(p1 * p1, axis=1)
        s = np.sqrt(s2)
        d = self._d
        normal = np.stack([p1[:, 1], -p1[:, 0]], axis=1) / s[:, None]
        out = [p + d * normal]
        if k >= 1:
            p2 = dd[2]
            c = p1[:, 0] * p2[:, 1] - p1[:, 1] * p2[:, 0]
            kappa = c / (s2 * s)
            fac = 1.0 + d * kappa
            out.append(p1 * fac[:, None])
            if k >= 2:
                p3 = dd[3]
                c1 = p1[:, 0] * p3[:, 1] - p1[:, 1] * p3[:, 0]
                kp = (c1 * s2 - 3.0 * c * np.sum(p1 * p2, axis=1)) / (s2 * s2 * s)
                out.append(p2 * fac[:, None] + d * kp[:, None] * p1)
        # The base lies in the plane z = const: z is constant, so its derivatives are 0.
        res = np.array([self._lift(o) if j == 0 else self._lift_zero(o) for j, o in enumerate(out)])
        return res

    def _lift_zero(self, xy):
        if self._z is None:
            return xy
        return np.concatenate([xy, np.zeros(xy.shape[:-1] + (1,))], axis=-1)

    def evaluate(self, t):
        """Points of the exact offset (8.2), shape ``(len(t), dim)`` or ``(dim,)`` for a scalar t."""
        if self._d == 0.0:
            return self._base.evaluate(t)
        v = self.derivatives(t, 0)[0]
        return v[0] if np.ndim(t) == 0 else v

    def derivative(self, t, k=1):
        v = self.derivatives(t, k)[k]
        return v[0] if np.ndim(t) == 0 else v

    def curvature(self, t):
        """Signed curvature of the offset, ``kappa / (1 + d kappa)`` (infinite at a cusp)."""
        kb = self._base_curvature(as_params(t, "t")[0])
        with np.errstate(divide="ignore", invalid="ignore"):
            k = kb / (1.0 + self._d * kb)
        return k[0] if np.ndim(t) == 0 else k

    def _base_curvature(self, t):
        """The base's signed curvature ``(x'y'' - y'x'') / |P'|^3`` at t (the hodograph never vanishes: it
        was checked at construction)."""
        dd = self._base_ders(t, 2)
        p1, p2 = dd[1], dd[2]
        return (p1[:, 0] * p2[:, 1] - p1[:, 1] * p2[:, 0]) / np.einsum("ij,ij->i", p1, p1) ** 1.5

    def speed_factor(self, t):
        """``1 + d kappa(t)``: positive where the offset runs along the base, negative between cusps."""
        kb = self._base_curvature(as_params(t, "t")[0])
        v = 1.0 + self._d * kb
        return v[0] if np.ndim(t) == 0 else v

    # --- cusps, inflections, gouging --------------------------------------------------------------
    def cusps(self):
        """Sorted parameters where the offset's speed vanishes: ``1 + d kappa = 0`` (radius of curvature = |d|).

        Roots of the squared Bernstein polynomial ``d^2 K^2 - |D|^6`` with the sign condition ``d K < 0``.
        """
        if self._cusps is not None:
            return self._cusps.copy()
        d = self._d
        found = []
        if d != 0.0:
            curved = [p for p in self._pieces if p.bez.degree >= 2 or p.rational]
            for idx in _stack_groups(curved):
                found.extend(_cusp_roots([curved[i] for i in idx], d))
        found = self._polish_cusps(np.array(found, dtype=float))
        self._cusps = dedupe(found, self.domain)
        return self._cusps.copy()

    def _polish_cusps(self, ts):
        """Newton's method on the unsquared ``g = 1 + d kappa`` (its root is better conditioned than the
        square's), all cusps at once: at most 3 steps each, a step taken only when it moves by at most 1e-6
        of the domain and does not increase ``|g|``. The base is evaluated once a step for all cusps."""
        if ts.size == 0:
            return []
        a, b = self.domain
        d = self._d
        t = ts.copy()
        live = np.ones(t.size, dtype=bool)
        with np.errstate(all="ignore"):
            for _ in range(3):
                i = np.flatnonzero(live)
                if not i.size:
                    break
                dd = self._base_ders(t[i], 3)
                p1, p2, p3 = dd[1], dd[2], dd[3]
                s2 = np.einsum("ij,ij->i", p1, p1)
                c = p1[:, 0] * p2[:, 1] - p1[:, 1] * p2[:, 0]
                c1 = p1[:, 0] * p3[:, 1] - p1[:, 1] * p3[:, 0]
                g = 1.0 + d * c / s2 ** 1.5
                dg = d * (c1 * s2 - 3.0 * c * np.einsum("ij,ij->i", p1, p2)) / s2 ** 2.5
                zero = dg == 0.0
                nt = np.minimum(np.maximum(t[i] - g / np.where(zero, 1.0, dg), a), b)
                far = np.abs(nt - t[i]) > 1e-6 * max(1.0, b - a)
                worse = np.abs(self.speed_factor(nt)) > np.abs(g)
                stop = zero | far | worse
                live[i[stop]] = False
                t[i[~stop]] = nt[~stop]
        return [float(x) for x in t]

    def inflections(self):
        """Sorted parameters where the base's curvature changes sign (roots of ``x'y'' - y'x''``)."""
        found = []
        curved = [p for p in self._pieces if not np.abs(p.C).max() <= 1e-14 * max(1.0, np.abs(p.S2).max())]
        for idx in _stack_groups(curved, lambda p: (len(p.C),)):       # (straight pieces are left out)
            group = [curved[i] for i in idx]
            r, u = stacked_roots01(np.stack([p.C for p in group]))
            found.extend(_to_global(group, r, u))
        a, b = self.domain
        found = [t for t in dedupe(found, self.domain) if a < t < b]
        return np.array(found)

    def gouging(self):
        """Parameter intervals where a cutter of radius |d| on the offset side gouges (``1 + d kappa < 0``).

        Returns ``[(t0, t1, min_radius)]``: between consecutive cusps (or the domain ends) where the base's
        radius of curvature on the offset side is below |d|, with the smallest radius of curvature there.
        """
        a, b = self.domain
        breaks = np.concatenate([[a], self.cusps(), [b]])
        out = []
        for lo, hi in zip(breaks[:-1], breaks[1:]):
            if hi <= lo:
                continue
            mid = 0.5 * (lo + hi)
            if self.speed_factor(mid) < 0:
                t = np.linspace(lo, hi, 201)
                kb = np.abs(self._base2.curvature(t))
                out.append((float(lo), float(hi), float(1.0 / kb.max())))
        return out

    # --- certified approximation -----------------------------------------------------------------
    def approximate(self, tol, degree=3):
        """A B-spline within ``tol`` of the exact offset: ``(BSplineCurve, error_bound)``.

        ``error_bound`` is proven with interval arithmetic (see the module docstring): it bounds
        ``max_t |A(t) - O(t)|`` over the whole domain, and is at most ``tol``. The B-spline has the base's
        parameter domain; it is C0 at cusps (whose points it interpolates) and smooth elsewhere.
        """
        tol = as_tolerance(tol, "tol", floor=self.certifiable_tol(), why=self._floor_reason())
        degree = as_degree(degree, "degree", minimum=2, maximum=MAX_FIT_DEGREE)
        if self._size() > _MAX_FIT_SIZE:
            # The fit's finite differences and squared distances would overflow double precision.
            raise GeometryError(f"distance: offset coordinates of size {self._size():.3g} (distance {self._d:g}) "
                                f"are beyond what approximate() handles (at most {_MAX_FIT_SIZE:.3g}); scale the "
                                "curve and the distance down")
        if self._d == 0.0:
            return as_bspline(self._base), 0.0
        key = (tol, degree)
        if key not in self._approx:  # an immutable value: the result can be kept
            self._approx[key] = approximate_offset(self, tol, degree)
        return self._approx[key]

    def certifiable_tol(self):
        """The smallest tolerance :meth:`approximate` and :meth:`trimmed` accept: ``2^-36 (max |P| + |d|)``
        (:data:`MIN_REL_TOL`); scale-invariant, and large for a distance far beyond the curve's size."""
        return MIN_REL_TOL * self._size()

    def _size(self):
        return float(np.abs(self._base2.points).max()) + abs(self._d)

    def _floor_reason(self):
        return f"offset coordinates of size {self._size():.3g}"

    def certify(self, spline, tol=None, max_boxes=400000):
        """A proven upper bound of ``max_t |spline(t) - O(t)|`` (spline on the base's domain).

        ``spline``: a polynomial BSplineCurve or BezierCurve in the offset's plane (2-D, or 3-D with every
        control point at the base's z); a curve leaving that plane raises :class:`GeometryError`.
        """
        sp = spline_in_plane(spline, self._z, "spline")
        if tol is not None:
            tol = as_tolerance(tol, "tol")
        max_boxes = as_count(max_boxes, "max_boxes", minimum=1, error=ResourceError)
        return certify_bound(self, sp, tol, max_boxes)

    def trimmed(self, tol):
        """The offset with local loops and global self-intersections removed: ``(pieces, bound)``.

        ``pieces`` is a list of BSplineCurve, cut from the certified approximation at ``tol / 2``; ``bound``
        is that approximation's proven bound (at most ``tol / 2``; 0 for ``d = 0`` or an erased loop). Each
        piece is within ``tol`` of the exact offset (the cut's knot insertion rounds far below ``tol / 2``);
        closed base curves give closed results where the pieces meet across the seam.
        """
        tol = as_tolerance(tol, "tol", floor=2.0 * self.certifiable_tol(), why=self._floor_reason())
        if self._d == 0.0:
            return [as_bspline(self._base)], 0.0
        if is_closed(as_bspline(self._base2)) and erased_by_offset([self._base2], self._d) is not None:
            return [], 0.0   # an inward offset beyond the inradius: nothing is left (see erased_by_offset)
        spline, bound = self.approximate(0.5 * tol)
        pieces = trim_chain([as_2d(spline)], [self._base2], abs(self._d), tol, self._z, closed=is_closed(spline))
        return pieces, bound

    # --- rigorous derivative enclosures: the curve protocol of cagd_wb.core.interval_approx -------------
    @property
    def dim(self):
        """2 for a 2-D base, 3 for a base in a plane z = const."""
        return 2 if self._z is None else 3

    @property
    def breakpoints(self):
        """Base knots where the offset is less than C^5 (a band of degree N <= 6 never crosses them).

        At a knot of multiplicity m of a degree-p base, P is C^(p-m) and O = P + d N(P') is C^(p-m-1).
        """
        base = self._base2
        if isinstance(base, BezierCurve):
            return ()
        a, b = base.domain
        k = np.asarray(base.knots, dtype=float)
        out = []
        for u in np.unique(k[(k > a) & (k < b)]):
            if base.degree - int(np.sum(k == u)) - 1 < _BAND_SMOOTHNESS:
                out.append(float(u))
        return tuple(out)

    def derivative_bounds(self, a, b, k):
        """``(lo, hi)`` (dim,): a rigorous enclosure of ``O^(k)(t)`` for every t in [a, b] (``a == b``: a point).

        See :meth:`derivative_bounds_many`. Infinite bounds where ``|P'|`` cannot be certified non-zero.
        """
        lo, hi = self.derivative_bounds_many(np.array([a], dtype=float), np.array([b], dtype=float), k)
        return lo[0], hi[0]

    def derivative_bounds_many(self, a, b, k):
        """Enclosures of ``O^(k)`` over the cells ``[a_i, b_i]``: ``(lo, hi)``, each ``(M, dim)``.

        ``P^(j)`` (j <= k + 1) is enclosed over each cell by interval de Casteljau on the base's hodographs
        (12.68)-(12.69), rational pieces through the quotient rule on the homogeneous hodographs
        (:mod:`cagd_wb.core.interval_approx`), all outward rounded. These boxes hold the Taylor
        coefficients ``P^(j)(t)/j!`` at every t of the cell; truncated Taylor series with interval
        coefficients then give ``N = J P' (P'.P')^(-1/2)``: the Cauchy product for ``S = P'.P'``, the power
        recurrence ``n s_0 r_n = sum_(j=1..n) (j/2 - n) s_j r_(n-j)`` for ``R = S^(-1/2)`` and a Cauchy
        product for ``J P' R``, so that ``O^(k) = P^(k) + d k! N_k`` (8.2). A cell crossing a base knot is
        split there and the parts hulled; a point at a knot gets the hull of both one-sided limits. Where
        the enclosure of ``P'.P'`` reaches 0 (the normal may not exist) the bounds are infinite.
        """
        k = as_order(k, "k", maximum=_MAX_BOUND_ORDER)
        a = np.atleast_1d(as_array(a, "a", finite=False)).ravel()
        b = np.atleast_1d(as_array(b, "b", finite=False)).ravel()
        if a.shape != b.shape:
            raise GeometryError(f"derivative_bounds_many needs equal-length a and b, got {a.size} and {b.size}")
        if np.any(~np.isfinite(a) | ~np.isfinite(b)) or np.any(a > b):
            raise GeometryError("derivative bound cells need finite a <= b")
        t0, t1 = self.domain
        if a.size and (a.min() < t0 or b.max() > t1):
            raise DomainError(f"derivative bound cells leave the domain [{t0}, {t1}]")
        lo = np.full((a.size, 2), np.inf)
        hi = np.full((a.size, 2), -np.inf)
        provs = self._span_providers()
        for T0, T1, prov in provs:
            point = a == b
            on = np.where(point, (a >= T0) & (a <= T1), (a < T1) & (b > T0))
            sel = np.flatnonzero(on)
            if not sel.size:
                continue
            ua, ub = np.maximum(a[sel], T0), np.minimum(b[sel], T1)
            ivl, ivh = offset_series_bounds(prov, ua, ub, k, self._d)
            lo[sel] = np.minimum(lo[sel], ivl)
            hi[sel] = np.maximum(hi[sel], ivh)
        bad = ~(np.isfinite(lo) & np.isfinite(hi))
        lo[bad], hi[bad] = -np.inf, np.inf
        if self._z is not None:
            z = self._z if k == 0 else 0.0
            lo = np.hstack([lo, np.full((a.size, 1), z)])
            hi = np.hstack([hi, np.full((a.size, 1), z)])
        return lo, hi

    def _span_providers(self):
        """``[(T0, T1, single-span interval provider)]`` for the base's Bézier spans (cached: a value)."""
        if self._spanprov is None:
            self._spanprov = span_providers(self._base2)
        return self._spanprov

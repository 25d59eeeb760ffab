"""The certified band (seed §12.4): :class:`IntervalSpline`, interval Bézier pieces over consecutive parameter
ranges, as :func:`cagd_wb.core.interval.band.approximate` builds it.

Queries run on the stacked layout ``(pieces, N+1, dim)``: boxes at parameters (:meth:`IntervalSpline.evaluate`),
containment of (point, parameter) pairs, parameter-free classification of points (:meth:`classify_points`, by
sampled boxes, piece hulls and subdivision), center curves, the planar envelope (§12.2.4) and widening to a
tolerance zone (12.13).
"""
import itertools

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.interval.arith import Interval, iv
from cagd_wb.core.interval.bernstein import (interval_basis, iv_de_casteljau_split, iv_evaluate_rows, real_roots_01,
                                             round_up)
from cagd_wb.core.interval.bezier import IntervalBezier, close_envelope, close_polygons
from cagd_wb.core.validate import as_array, as_count, as_params
from cagd_wb.errors import DomainError, GeometryError, ToleranceError

#: Boxes evaluated around the nearest sampled box of a point, to sharpen its distance bound.
SHARPEN_BOXES = 129
#: Points handled at once by the nearest-box search and the sharpening (bounds the (points, pieces) arrays).
POINT_CHUNK = 256
#: Points handled at once by the subdivision search of :meth:`IntervalSpline.classify_points`.
SEARCH_CHUNK = 1024


class IntervalSpline:
    """A certified tolerance band: interval Bézier pieces over consecutive parameter ranges (§12.4).

    ``pieces``: list of ``(t0, t1, ib)``; ``ib`` on [0, 1] covers the curve's parameters t0..t1.
    ``gaps``: parameter ranges that could not be certified (only with ``allow_gaps=True``).
    """

    def __init__(self, nodes_list, lo, hi, tol, diag, gaps=()):
        self._t0 = np.asarray([a for a, _ in nodes_list], dtype=float)
        self._t1 = np.asarray([b for _, b in nodes_list], dtype=float)
        self._lo = np.asarray(lo, dtype=float)     # (P, N+1, dim)
        self._hi = np.asarray(hi, dtype=float)
        self._diag = np.asarray(diag, dtype=float)
        self.tol = float(tol)
        self.gaps = list(gaps)
        self._pieces = [(float(a), float(b), IntervalBezier.from_interval(Interval.trusted(l, h)))
                        for a, b, l, h in zip(self._t0, self._t1, self._lo, self._hi)]

    @property
    def pieces(self):
        return list(self._pieces)

    @property
    def degree(self):
        return self._lo.shape[1] - 1

    @property
    def dim(self):
        return self._lo.shape[2]

    @property
    def domain(self):
        return float(self._t0[0]), float(self._t1[-1])

    @property
    def nodes(self):
        return np.concatenate([self._t0, self._t1[-1:]])

    def __len__(self):
        return len(self._pieces)

    def __repr__(self):
        return f"IntervalSpline({len(self)} pieces, degree {self.degree}, tol {self.tol:g})"

    def widen(self, radius):
        """A tolerance zone: every control box grown by ``radius`` (scalar or per coordinate) on each side.

        For t in [0, 1] the Bernstein basis sums to 1, so every box ``[P](t)`` grows by exactly
        ``[-radius, radius]`` (12.13), (12.23): the zone holds every point within ``radius`` (per coordinate)
        of the curve point of the same parameter. ``max_width`` grows by ``2 |radius|``.
        """
        try:
            r = np.broadcast_to(as_array(radius, "radius", finite=False), (self.dim,))
        except ValueError:
            raise ToleranceError(f"radius: expected a number or {self.dim} numbers, got {radius!r}") from None
        except GeometryError as exc:
            raise ToleranceError(str(exc)) from None
        if not np.all(np.isfinite(r)) or np.any(r < 0):
            raise ToleranceError(f"radius: the zone radius must be finite and >= 0, got {radius!r}")
        lo = np.nextafter(self._lo - r, -np.inf)
        hi = np.nextafter(self._hi + r, np.inf)
        diag = round_up(self._diag + round_up(2.0 * np.sqrt(np.sum(r * r)) * (1 + 2.0 ** -48)))
        return IntervalSpline(list(zip(self._t0, self._t1)), lo, hi, self.tol + 2 * float(np.sqrt(np.sum(r * r))),
                              diag, self.gaps)

    def max_width(self):
        """Rigorous upper bound of the largest box diagonal over the whole band (<= tol)."""
        return float(self._diag.max())

    def piece_widths(self):
        """Rigorous upper bound of the largest box diagonal of each piece."""
        return self._diag.copy()

    def _locate(self, t):
        t = as_params(t, "t")[0].ravel()
        a, b = self.domain
        slack = 1e-12 * max(1.0, abs(a), abs(b))
        if np.any(t < a - slack) or np.any(t > b + slack):
            bad = t[(t < a - slack) | (t > b + slack)][0]
            raise DomainError(f"parameter {bad:.17g} is outside the band's domain [{a:g}, {b:g}]")
        t = np.clip(t, a, b)
        idx = np.clip(np.searchsorted(self._t0, t, side="right") - 1, 0, len(self._pieces) - 1)
        # Gaps: a parameter in a gap has no piece.
        inside = (t >= self._t0[idx]) & (t <= self._t1[idx])
        return t, idx, inside

    def evaluate_interval(self, t, chunk=100000):
        """Boxes at parameters t as an Interval (N, dim); infinite boxes where t falls in a gap."""
        t, idx, inside = self._locate(t)
        lo = np.empty((t.size, self.dim))
        hi = np.empty((t.size, self.dim))
        n = self.degree
        for s in range(0, t.size, chunk):
            tt, ii = t[s:s + chunk], idx[s:s + chunk]
            t0, t1 = self._t0[ii], self._t1[ii]
            u = (iv(tt) - t0) / (iv(t1) - t0)       # the exact local parameter, enclosed
            b = interval_basis(n, u)                  # (M, n+1)
            acc = None
            for k in range(n + 1):
                term = b[:, k:k + 1] * Interval.trusted(self._lo[ii, k], self._hi[ii, k])
                acc = term if acc is None else acc + term
            lo[s:s + chunk], hi[s:s + chunk] = acc.lo, acc.hi
        lo[~inside], hi[~inside] = -np.inf, np.inf
        return Interval.trusted(lo, hi)

    def evaluate(self, t):
        """``(lo, hi)``, each (N, dim): the box holding the curve point at each parameter t."""
        v = self.evaluate_interval(t)
        return v.lo, v.hi

    def encloses(self, points, t):
        """For each (point, parameter) pair: is the point in the band's box at that parameter? (N,) bools.

        False inside a gap (a range that could not be certified has no box).
        """
        p = np.atleast_2d(as_array(points, "points"))
        lo, hi = self.evaluate(t)
        if p.shape != lo.shape:
            raise GeometryError(f"points must have shape {lo.shape}, got {p.shape}")
        return np.all((lo <= p) & (p <= hi) & np.isfinite(lo), axis=1)

    def excess(self, points, t):
        """How far each point lies outside its box (0 inside): the distance to the box."""
        p = np.atleast_2d(as_array(points, "points"))
        lo, hi = self.evaluate(t)
        if p.shape != lo.shape:
            raise GeometryError(f"points must have shape {lo.shape}, got {p.shape}")
        d = np.maximum(np.maximum(lo - p, p - hi), 0.0)
        return np.linalg.norm(d, axis=1)

    def center_curves(self):
        """The center curves (12.23) of the pieces as core BezierCurves on their parameter ranges."""
        return [BezierCurve(0.5 * l + 0.5 * h, interval=(a, b))
                for a, b, l, h in zip(self._t0, self._t1, self._lo, self._hi)]

    def center_points(self, per_piece=12):
        """Points of the center curves (12.23) at ``per_piece + 1`` equally spaced parameters of every piece,
        the shared node once: (pieces * per_piece + 1, dim), the values of :meth:`center_curves`."""
        per_piece = as_count(per_piece, "per_piece", minimum=1, maximum=4096)
        t = np.linspace(self._t0, self._t1, per_piece + 1, axis=1)                # (P, per_piece + 1)
        u = (t - self._t0[:, None]) / (self._t1 - self._t0)[:, None]
        b = bn.basis(self.degree, u.ravel()).reshape(u.shape + (self.degree + 1,))
        pts = b @ (0.5 * self._lo + 0.5 * self._hi)                                 # (P, per_piece + 1, dim)
        return np.concatenate([pts[0], pts[1:, 1:].reshape(-1, self.dim)])

    def center_bspline(self):
        """The center curve as one B-spline of degree N (every node of multiplicity N: exact, C⁰ form)."""
        n = self.degree
        pts = [0.5 * self._lo[0, 0] + 0.5 * self._hi[0, 0]]
        for l, h in zip(self._lo, self._hi):
            pts.extend(list(0.5 * l[1:] + 0.5 * h[1:]))
        nodes = self.nodes
        knots = np.concatenate([[nodes[0]] * (n + 1)] + [[x] * n for x in nodes[1:-1]] + [[nodes[-1]] * (n + 1)])
        return BSplineCurve(n, knots, np.array(pts))

    def envelope_sides(self):
        """Planar bands: ``(left, right)`` lists of BezierCurves along the whole band (§12.2.4)."""
        left, right = self.envelope_side_polygons()
        return [BezierCurve(p) for p in left], [BezierCurve(p) for p in right]

    def envelope_side_polygons(self):
        """:meth:`envelope_sides` as control polygons: ``(left, right)`` lists of (k+1, 2) arrays, each the
        control points of a Bézier curve on [0, 1] (for building many edges without a core curve each)."""
        if self.dim != 2:
            raise GeometryError(f"the envelope (§12.2.4) is built for planar interval curves, got dim {self.dim}")
        simple, corners = self._monotone_corners()
        general = self._envelope_tangent_pieces(np.flatnonzero(~simple))
        left, right = [], []
        for i in range(len(self._pieces)):
            if simple[i]:
                # No horizontal or vertical tangency inside the piece: one corner curve a side (the general
                # method's result for a piece without cuts).
                (lx, ly), (rx, ry) = corners[i]
                l = [np.column_stack([(self._hi if lx else self._lo)[i, :, 0],
                                      (self._hi if ly else self._lo)[i, :, 1]])]
                r = [np.column_stack([(self._hi if rx else self._lo)[i, :, 0],
                                      (self._hi if ry else self._lo)[i, :, 1]])]
            else:
                l, r = general[i]
            for side, new in ((left, l), (right, r)):
                if side:
                    # A tangency exactly at a node switches corners between pieces: join with the box edge.
                    # (A polynomial curve's end control points are its values at the ends, exactly.)
                    a, b = side[-1][-1], new[0][0]
                    if np.linalg.norm(b - a) > 1e-12 * max(1.0, np.abs(a).max()):
                        side.append(np.array([a, b]))
                side += new
        return left, right

    def _envelope_tangent_pieces(self, which):
        """:meth:`IntervalBezier.envelope_sides` of the pieces ``which`` (those that may have a horizontal or
        vertical tangency): ``{piece: (left, right)}``, lists of control polygons. The cuts are found piece by
        piece; the corner curves of all sub-intervals are cut out at once, by the blossoms ``P(a^(n-i), b^i)`` of
        §6.1 on stacked (sub-intervals, n+1, 2 dim) boxes (the operations of ``BezierCurve.segment``, so the
        same points). The cuts use the root finder of :meth:`IntervalBezier.envelope_sides`, for the same cuts."""
        n = self.degree
        subs = []                              # (piece, a, b, left corner, right corner)
        hods = np.diff(Interval.trusted(self._lo, self._hi).mid(), axis=1) * max(n, 1)   # center hodographs
        for i in which:
            hod = hods[i]
            cuts = [0.0, 1.0]
            if n >= 2:
                for k in range(2):
                    if np.all(hod[:, k] > 0) or np.all(hod[:, k] < 0):
                        continue   # Bernstein coefficients of one strict sign: no root in [0, 1] (convex hull)
                    r = real_roots_01(hod[:, k])
                    cuts.extend(r[(r > 1e-12) & (r < 1 - 1e-12)].tolist())
            cuts = np.unique(np.array(cuts))
            mids = 0.5 * (cuts[:-1] + cuts[1:])
            v = np.atleast_2d(bn.evaluate(hod, mids)) if n >= 1 else np.zeros((mids.size, 2))
            for a, b, (vx, vy) in zip(cuts[:-1], cuts[1:], v):
                sx, sy = (1.0 if vx >= 0 else -1.0), (1.0 if vy >= 0 else -1.0)
                # The corner furthest along the left normal (-sy, sx), and its opposite on the right.
                lc = (1 if -sy > 0 else 0, 1 if sx > 0 else 0)
                subs.append((int(i), float(a), float(b), lc, (1 - lc[0], 1 - lc[1])))
        if not subs:
            return {}
        piece = np.array([x[0] for x in subs])
        a = np.array([x[1] for x in subs])
        b = np.array([x[2] for x in subs])
        both = np.concatenate([self._lo[piece], self._hi[piece]], axis=2)        # (K, n+1, 4): lo x, y, hi x, y
        seg = blossom_segments(both, a, b)
        out = {int(i): ([], []) for i in which}
        prev = {}
        for s_i, (i, aa, bb, lc, rc) in enumerate(subs):
            left, right = out[i]
            pts = both[s_i]

            def corner(cr, p=pts):   # C order: evaluate's matrix product then rounds as for a corner curve
                return np.ascontiguousarray(p[:, [2 * cr[0], 2 * cr[1] + 1]])

            if i in prev and prev[i][0] != lc:   # a tangency: a box edge joins the two corner curves
                basis = bn.basis(n, np.array([aa]))    # bernstein.evaluate's product, the basis made once
                for side, old, new in ((left, prev[i][0], lc), (right, prev[i][1], rc)):
                    p0, p1 = (basis @ corner(old))[0], (basis @ corner(new))[0]
                    if np.linalg.norm(p1 - p0) > 0:
                        side.append(np.array([p0, p1]))
            for side, cr in ((left, lc), (right, rc)):
                whole = (aa, bb) == (0.0, 1.0)
                side.append(corner(cr) if whole else seg[s_i][:, [2 * cr[0], 2 * cr[1] + 1]])
            prev[i] = (lc, rc)
        return out

    def _monotone_corners(self):
        """``(simple, corners)`` for every piece: simple when both coordinates of the center curve's hodograph
        have Bernstein coefficients of one strict sign (no root in [0, 1], so no tangency cut); corners are the
        left and right corners ``((x, y), (x, y))`` (1 = hi) of the direction of travel, as in
        :meth:`IntervalBezier.envelope_sides`."""
        c = Interval.trusted(self._lo, self._hi).mid()                          # centers (12.21)
        n = self.degree
        hod = np.diff(c, axis=1) * max(n, 1)                                  # (P, n, 2)
        pos, neg = np.all(hod > 0, axis=1), np.all(hod < 0, axis=1)           # (P, 2)
        simple = np.all(pos | neg, axis=1) & (n >= 1)
        sx, sy = np.where(pos[:, 0], 1.0, -1.0), np.where(pos[:, 1], 1.0, -1.0)
        lc = np.column_stack([(-sy > 0).astype(int), (sx > 0).astype(int)])
        corners = [((int(a), int(b)), (1 - int(a), 1 - int(b))) for a, b in lc]
        return simple, corners

    def envelope_polygons(self):
        """:meth:`envelope` as control polygons (arrays (k+1, 2), Bézier curves on [0, 1]): the same loop."""
        left, right = self.envelope_side_polygons()
        c0 = self._pieces[0][2].center()
        c1 = self._pieces[-1][2].center()
        return close_polygons(left, right, c0[1] - c0[0], c1[-1] - c1[-2])

    def envelope(self):
        """Planar bands: the boundary as a closed loop of core BezierCurves (§12.2.4)."""
        left, right = self.envelope_sides()
        c0 = self._pieces[0][2].center()
        c1 = self._pieces[-1][2].center()
        return close_envelope(left, right, c0[1] - c0[0], c1[-1] - c1[-2])

    def corner_curves(self):
        """All 2^dim corner curves of every piece (for drawing 3-D bands): list of lists of BezierCurves."""
        out = []
        for _, _, ib in self._pieces:
            out.append([ib.corner_curve(c) for c in itertools.product((0, 1), repeat=self.dim)])
        return out

    def piece_boxes(self, u):
        """Boxes of every piece at local parameters ``u`` in [0, 1]: ``(lo, hi)``, each (pieces, len(u), dim),
        the same boxes as ``ib.evaluate(u)`` of each piece, in one evaluation."""
        u = as_params(u, "u")[0].ravel()
        P = len(self._pieces)
        rows = np.repeat(np.arange(P), u.size)
        v = iv_evaluate_rows(Interval.trusted(self._lo[rows], self._hi[rows]), np.tile(u, P))
        return v.lo.reshape(P, u.size, -1), v.hi.reshape(P, u.size, -1)

    def _box_samples(self, samples):
        cache = self.__dict__.setdefault("_sample_cache", {})
        if samples not in cache:
            u = np.linspace(0.0, 1.0, samples + 1)
            P = len(self._pieces)
            rows = np.repeat(np.arange(P), u.size)
            v = iv_evaluate_rows(Interval.trusted(self._lo[rows], self._hi[rows]), np.tile(u, P))
            cache[samples] = (v.lo, v.hi)
        return cache[samples]

    def _nearest_box(self, p, samples, chunk=POINT_CHUNK):
        """``(dist, best)``: the distance from each point to the nearest of the sampled boxes, and that box's
        index (the first of equals), as a search of every box would give them.

        Pieces are screened by the hull of their sampled boxes: its distance is at most that of any of its
        boxes (also in floating point: every step is monotone), so a piece whose hull lies further than a box
        already measured holds no nearer box and is skipped."""
        lo, hi = self._box_samples(samples)
        P, S = len(self._pieces), samples + 1
        blo, bhi = lo.reshape(P, S, -1), hi.reshape(P, S, -1)
        hlo, hhi = blo.min(axis=1), bhi.max(axis=1)                              # (P, dim) hulls
        dist = np.empty(len(p))
        best = np.empty(len(p), dtype=int)
        for s in range(0, len(p), chunk):
            q = p[s:s + chunk]
            g = np.maximum(np.maximum(hlo[None] - q[:, None], q[:, None] - hhi[None]), 0.0)
            h2 = np.einsum("ijk,ijk->ij", g, g)                                 # (Q, P) hull distances^2
            near = h2.argmin(axis=1)
            g = np.maximum(np.maximum(blo[near] - q[:, None], q[:, None] - bhi[near]), 0.0)
            bound = np.einsum("ijk,ijk->ij", g, g).min(axis=1)                  # a box's distance^2
            pi, pc = np.nonzero(h2 <= bound[:, None])                           # point-major, pieces ascending
            g = np.maximum(np.maximum(blo[pc] - q[pi][:, None], q[pi][:, None] - bhi[pc]), 0.0)
            d2 = np.einsum("ijk,ijk->ij", g, g)                                 # (pairs, S)
            m, am = d2.min(axis=1), d2.argmin(axis=1)
            starts = np.flatnonzero(np.r_[True, pi[1:] != pi[:-1]])
            gmin = np.minimum.reduceat(m, starts)
            ismin = m == np.repeat(gmin, np.diff(np.r_[starts, m.size]))
            first = np.minimum.reduceat(np.where(ismin, np.arange(m.size), m.size), starts)
            best[s:s + chunk] = pc[first] * S + am[first]
            dist[s:s + chunk] = np.sqrt(gmin)
        return dist, best

    def _sharpen_basis(self, samples):
        """The interval basis at the :data:`SHARPEN_BOXES` parameters around every sampled box j (they depend on
        j only): Interval ((samples + 1) * SHARPEN_BOXES, N + 1), kept with the band (a value, like the sampled
        boxes)."""
        cache = self.__dict__.setdefault("_sharpen_cache", {})
        if samples not in cache:
            j = np.arange(samples + 1)
            u = np.linspace(np.maximum(j - 1, 0), np.minimum(j + 1, samples), SHARPEN_BOXES, axis=1) / samples
            cache[samples] = interval_basis(self.degree, u.ravel())
        return cache[samples]

    def _sharpen(self, p, dist, best, samples, chunk=POINT_CHUNK):
        """Distance bounds sharpened near the best sampled box: ``SHARPEN_BOXES - 1`` more boxes around it (points
        with dist > 0)."""
        todo = np.flatnonzero(dist > 0)
        for s in range(0, todo.size, chunk):
            ii = todo[s:s + chunk]
            piece, j = np.divmod(best[ii], samples + 1)
            sel = (j[:, None] * SHARPEN_BOXES + np.arange(SHARPEN_BOXES)[None, :]).ravel()
            rows = np.repeat(piece, SHARPEN_BOXES)
            v = iv_evaluate_rows(Interval.trusted(self._lo[rows], self._hi[rows]), None,
                                 basis=self._sharpen_basis(samples)[sel])
            blo, bhi = v.lo.reshape(ii.size, SHARPEN_BOXES, -1), v.hi.reshape(ii.size, SHARPEN_BOXES, -1)
            q = p[ii][:, None, :]
            gap = np.maximum(np.maximum(blo - q, q - bhi), 0.0)
            dist[ii] = np.minimum(dist[ii], np.sqrt(np.einsum("kij,kij->ki", gap, gap).min(axis=1)))
        return dist

    def _search(self, q, depth, chunk=SEARCH_CHUNK):
        """``(found, maybe)`` for points q (Q, dim): subdivision search of every piece at once, level by level.

        A sub-piece whose hull misses a point is dropped for it; the box of the piece at the sub-piece's
        middle parameter certifies "inside" (found); a point still in a hull at ``depth`` is undecided (maybe).
        """
        found = np.zeros(len(q), dtype=bool)
        maybe = np.zeros(len(q), dtype=bool)
        for s in range(0, len(q), chunk):
            f, m = self._search_chunk(q[s:s + chunk], depth)
            found[s:s + chunk], maybe[s:s + chunk] = f, m
        return found, maybe

    def _search_chunk(self, q, depth):
        P = len(self._pieces)
        found = np.zeros(len(q), dtype=bool)
        maybe = np.zeros(len(q), dtype=bool)
        clo, chi = self._lo, self._hi
        piece = np.arange(P)
        ua, ub = np.zeros(P), np.ones(P)
        for lev in range(depth + 1):
            hlo, hhi = clo.min(axis=1), chi.max(axis=1)                       # (K, dim) hulls
            hit = np.all((q[None] >= hlo[:, None]) & (q[None] <= hhi[:, None]), axis=2) & ~found[None]   # (K, Q)
            live = hit.any(axis=1)
            if not live.any():
                break
            k = np.flatnonzero(live)
            hit, clo, chi, piece, ua, ub = hit[k], clo[k], chi[k], piece[k], ua[k], ub[k]
            um = 0.5 * (ua + ub)
            box = iv_evaluate_rows(Interval.trusted(self._lo[piece], self._hi[piece]), um)
            inside = hit & np.all((q[None] >= box.lo[:, None]) & (q[None] <= box.hi[:, None]), axis=2)
            found |= inside.any(axis=0)
            hit &= ~inside
            live = hit.any(axis=1)
            if lev >= depth:
                maybe |= hit.any(axis=0)
                break
            k = np.flatnonzero(live)
            if not k.size:
                break
            left, right = iv_de_casteljau_split(Interval.trusted(clo[k], chi[k]), np.full(k.size, 0.5))
            clo = np.concatenate([left.lo, right.lo])
            chi = np.concatenate([left.hi, right.hi])
            piece = np.concatenate([piece[k], piece[k]])
            ua, ub = np.concatenate([ua[k], um[k]]), np.concatenate([um[k], ub[k]])
        return found, maybe

    def classify_points(self, points, samples=64, depth=12):
        """Parameter-free test: does each point lie in the region the band covers (the union of its boxes)?

        Returns ``(status, distance)``: status 1 certainly inside (in some box ``[P](t)`` at a sampled t),
        -1 certainly outside (outside a rigorous hull of every piece's boxes, refined by subdivision),
        0 undecided at this resolution; distance is an upper bound of the distance to the region (0 inside),
        from ``samples`` boxes a piece sharpened by 128 more around the nearest one.
        """
        p = np.atleast_2d(as_array(points, "points"))
        samples = as_count(samples, "samples", minimum=1, maximum=4096)
        depth = as_count(depth, "depth", minimum=0, maximum=40)
        if p.shape[1] != self.dim:
            raise GeometryError(f"points must have {self.dim} coordinates, got {p.shape[1]}")
        dist, best = self._nearest_box(p, samples)
        dist = self._sharpen(p, dist, best, samples)
        status = np.where(dist == 0, 1, 0)
        todo = np.flatnonzero(status == 0)
        if todo.size:
            found, maybe = self._search(p[todo], depth)
            status[todo[found]] = 1
            dist[todo[found]] = 0.0
            status[todo[~found & ~maybe]] = -1
        return status, dist



def blossom_segments(ctrl, a, b):
    """Control points of the pieces over [a_k, b_k] of the curves ctrl (K, n+1, d), each reparametrized to
    [0, 1]: point i is the blossom ``P(a^(n-i), b^i)`` (§6.1), de Casteljau with one argument a level, as in
    :func:`cagd_wb.core.bernstein.segment`, on every curve and every point at once."""
    K, n1, _ = ctrl.shape
    n = n1 - 1
    rows = np.arange(n1)
    pts = np.broadcast_to(ctrl[:, None], (K, n1) + ctrl.shape[1:]).copy()     # (K, i, points, d)
    for lev in range(n):
        u = np.where(lev < n - rows[None, :], a[:, None], b[:, None])[:, :, None, None]
        pts = pts[:, :, :-1] + u * (pts[:, :, 1:] - pts[:, :, :-1])
    return pts[:, :, 0]



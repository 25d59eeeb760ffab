"""T-splines on general T-mesh domains (a union of faces: concave corners, holes), read from TS0200.

The surface is (15.7), ``P(s, t) = sum_i w_i P_i B_i(s, t) / sum_i w_i B_i(s, t)``, with each ``B_i`` the
product (15.9) of univariate B-splines over the local knot vectors that Rule 1 (§15.7.1) gives in the
extended mesh of :mod:`.halfedge`. Evaluation goes through Bézier extraction (§15.8): every face is cut by
the knot lines of the blending functions over it into elements, and on each element the Bernstein
coefficients of every ``B_i`` (blossoms, :func:`.blend.bezier_coefficients`) give one rational Bézier net.
"""
import json
from math import comb

import numpy as np

from cagd_wb.core.bspline import BSplineSurface
from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.tspline import tsm as tsmio
from cagd_wb.core.tspline.blend import basis_function, bezier_coefficients
from cagd_wb.core.tspline.halfedge import HalfEdgeMesh
from cagd_wb.core.tspline import catmull_clark, tsm_refine
from cagd_wb.core.tspline.rule1 import Rule1
from cagd_wb.core.tspline.surface import TSpline
from cagd_wb.errors import CagdError, ConvergenceError, DomainError, FormatError, GeometryError

MAX_SPLITS = 40  # knot insertions per face to make the weights positive (each halves an element)


class GeneralTSpline(TSpline, suffix=".tsm"):
    """A T-spline read from a TS0200 ``.tsm`` file, on any union of faces in the parameter plane.

    Names shared with :class:`TSpline`: ``control_points``, ``weights``, ``degree``, ``count``,
    ``evaluate``, ``derivatives``, ``normal``, ``to_bezier_patches``, ``to_bspline_patches``, ``save``;
    new here: ``faces()`` (``(F, 4)`` rectangles ``[s0, s1, t0, t1]``), ``local_knots(k)``, ``star_points``,
    ``units``, ``tsm`` (the file's records, kept for the round trip).
    """

    def __init__(self, tsm, points=None, weights=None):
        self.tsm = tsm
        self._hm = HalfEdgeMesh(tsm)
        grips = self.mesh.grips()
        raw = np.array([p if p is not None else (0.0, 0.0, 0.0, 1.0) for p in tsm.points], dtype=float)
        self.used = np.array([g is not None for g in grips], dtype=bool)  # grips that enter the surface
        pts = raw[:, :3] if points is None else np.asarray(points, dtype=float)
        w = raw[:, 3] if weights is None else np.asarray(weights, dtype=float)
        if pts.shape != (raw.shape[0], 3) or w.shape != (raw.shape[0],):
            raise GeometryError(f"points must be ({raw.shape[0]}, 3) and weights ({raw.shape[0]},)")
        bad = self.used & ~(np.isfinite(w) & (w > 0))
        if bad.any():
            k = int(np.argwhere(bad)[0][0])
            raise tsm.error(tsm.at("0g", k), f"grip {k} has weight {w[k]:g}; weights must be finite and > 0")
        if not np.all(np.isfinite(pts)):
            raise GeometryError(f"control point {int(np.argwhere(~np.isfinite(pts).all(1))[0][0])} is not finite")
        self._points, self._weights = pts, w
        self._points.flags.writeable = False
        self._weights.flags.writeable = False
        p = self.mesh.degree
        self._degree = (p, p)
        self.rule1 = Rule1(self.mesh, grips)
        self._vectors = self.rule1.vectors()
        self._cache = {}

    @classmethod
    def from_bytes(cls, data, name="<tsm>"):
        """A T-spline from the bytes of a TS0200 file (:func:`.tsm.parse`)."""
        return cls(tsmio.parse(data, name))

    # --- data ------------------------------------------------------------------------------------
    mesh = property(lambda self: self._hm)
    degree = property(lambda self: self._degree)
    control_points = property(lambda self: self._points)
    weights = property(lambda self: self._weights)
    count = property(lambda self: self._points.shape[0])
    units = property(lambda self: self.tsm.units)

    @property
    def star_points(self):
        """``{vertex: valence}`` of the star points; the faces around them are left out of the domain."""
        return dict(self.mesh.stars)

    @property
    def left_out(self):
        """One message a face left out of the domain (around star points), naming vertex and valence; empty
        when the whole model converts."""
        return [f"face {f} left out: {why} (not converted; star_face_points gives its Catmull-Clark limit points)"
                for f, why in sorted(self.mesh.left_out.items())]

    @property
    def edges(self):
        """The control net: ``(E, 2)`` grip pairs joined by an edge of the extended T-mesh."""
        return self.rule1.pairs.copy()

    @property
    def anchors(self):
        """Index anchors ``(n, 2)``: rank of each grip's extended coordinate ``(knot, offset)`` among all of
        them, per direction (an index space holding every zero-interval line); -1 for unused grips."""
        out = np.full((self.count, 2), -1, dtype=np.int64)
        for axis in (0, 1):
            keys = sorted({c[axis] for c in self.rule1.coords.values()})
            rank = {k: r for r, k in enumerate(keys)}
            for g, c in self.rule1.coords.items():
                out[g, axis] = rank[c[axis]]
        return out

    def t_junctions(self):
        """Grip numbers of the T-junctions (prime grips of vertices on a straight side of a face)."""
        return self.mesh.t_junctions()

    def classify(self, tol=1e-12):
        """``standard`` (all weights 1 and sum B_i = 1), ``semi-standard`` (sum w_i B_i = 1), else
        ``non-standard`` (§15.7.6), from the Bernstein coefficients of the denominator on every element."""
        w = self.nets[..., 3]
        if np.abs(w - 1).max() > tol:
            return "non-standard"
        return "standard" if np.all(self._weights[self.used] == 1) else "semi-standard"

    def is_analysis_suitable(self):
        """True when no horizontal T-junction extension meets a vertical one in the extended mesh (the grip
        blocks' zero-interval lines are knot lines too: :meth:`Rule1.extensions`); topology only, cached."""
        if "suitable" not in self._cache:
            self._cache["suitable"] = not self.rule1.meeting_extensions()
        return self._cache["suitable"]

    def faces(self):
        """Face rectangles ``(F, 4)`` of ``[s0, s1, t0, t1]`` (knot coordinates)."""
        return self.mesh.face_boxes.copy()

    def domain(self):
        b = self.mesh.face_boxes
        return (float(b[:, 0].min()), float(b[:, 1].max())), (float(b[:, 2].min()), float(b[:, 3].max()))

    def local_knots(self, k):
        """Rule-1 knot vectors ``(s_k, t_k)`` (15.10), (15.11) of grip k."""
        return self._vectors[int(k)]

    def homogeneous(self):
        return np.concatenate([self._points * self._weights[:, None], self._weights[:, None]], axis=1)

    def anchor_values(self):
        out = np.full((self.count, 2), np.nan)
        for g, (S, T) in self.rule1.coords.items():
            out[g] = (S[0], T[0])
        return out

    # --- extraction ------------------------------------------------------------------------------
    @property
    def _funcs(self):
        if "funcs" not in self._cache:
            ids = np.array(sorted(self._vectors), dtype=np.int64)
            ks = np.array([self._vectors[g][0] for g in ids])
            kt = np.array([self._vectors[g][1] for g in ids])
            self._cache["funcs"] = (ids, ks, kt)
        return self._cache["funcs"]

    def _face_lines(self, box):
        ids, ks, kt = self._funcs
        s0, s1, t0, t1 = box
        on = (ks[:, 0] < s1) & (ks[:, -1] > s0) & (kt[:, 0] < t1) & (kt[:, -1] > t0)
        su = np.unique(np.concatenate([[s0, s1], ks[on].ravel()]))
        tu = np.unique(np.concatenate([[t0, t1], kt[on].ravel()]))
        return su[(su >= s0) & (su <= s1)], tu[(tu >= t0) & (tu <= t1)]

    def _element(self, a0, a1, b0, b1):
        """Function numbers and tensor Bernstein coefficients ``(m, p+1, q+1)`` of every B_i on one element."""
        ids, ks, kt = self._funcs
        on = np.nonzero((ks[:, 0] < a1) & (ks[:, -1] > a0) & (kt[:, 0] < b1) & (kt[:, -1] > b0))[0]
        m = on.size
        cs = bezier_coefficients(ks[on], np.full(m, a0), np.full(m, a1))
        ct = bezier_coefficients(kt[on], np.full(m, b0), np.full(m, b1))
        return ids[on], cs[:, :, None] * ct[:, None, :]

    @property
    def elements(self):
        """``[(face number, (s0, s1), (t0, t1), functions, coefficients)]`` for every element."""
        if "elements" not in self._cache:
            out = []
            for f, box in enumerate(self.mesh.face_boxes):
                su, tu = self._face_lines(box)
                for a in range(su.size - 1):
                    for b in range(tu.size - 1):
                        fn, c = self._element(su[a], su[a + 1], tu[b], tu[b + 1])
                        out.append((f, (float(su[a]), float(su[a + 1])), (float(tu[b]), float(tu[b + 1])), fn, c))
            self._cache["elements"] = out
            self._cache["boxes"] = np.array([(s[0], s[1], t[0], t[1]) for _, s, t, _, _ in out])
        return self._cache["elements"]

    def partition_of_unity(self):
        """Largest ``|sum_i B_i - 1|`` over the Bernstein coefficients of every element (exact: the sum is 1
        on an element iff all its Bernstein coefficients are 1)."""
        return max(float(np.abs(c.sum(axis=0) - 1.0).max()) for *_, c in self.elements)

    @property
    def nets(self):
        """Homogeneous Bézier nets ``(elements, p+1, q+1, 4)``."""
        if "nets" not in self._cache:
            hp = self.homogeneous()
            self._cache["nets"] = np.array([np.einsum("mij,mk->ijk", c, hp[fn]) for *_, fn, c in self.elements])
        return self._cache["nets"]

    # --- evaluation ------------------------------------------------------------------------------
    def _locate(self, s, t):
        self.elements
        boxes = self._cache["boxes"]
        (S0, S1), (T0, T1) = self.domain()
        slack = 1e-12 * max(1.0, S1 - S0, T1 - T0)
        out = np.full(s.size, -1, dtype=np.int64)
        for lo in range(0, s.size, 4096):
            ss, tt = s[lo:lo + 4096, None], t[lo:lo + 4096, None]
            hit = ((boxes[:, 0] - slack <= ss) & (ss <= boxes[:, 1] + slack)
                   & (boxes[:, 2] - slack <= tt) & (tt <= boxes[:, 3] + slack))
            any_ = hit.any(axis=1)
            out[lo:lo + 4096] = np.where(any_, hit.argmax(axis=1), -1)
        if np.any(out < 0):
            k = int(np.argwhere(out < 0)[0][0])
            raise DomainError(f"(s, t) = ({s[k]:.17g}, {t[k]:.17g}) lies in no face of the T-mesh (ts.faces())")
        return out

    def _params(self, s, t):
        s = np.atleast_1d(np.asarray(s, dtype=float)).ravel()
        t = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
        if s.shape != t.shape:
            raise GeometryError(f"s and t must have the same length, got {s.size} and {t.size}")
        if not (np.all(np.isfinite(s)) and np.all(np.isfinite(t))):
            raise DomainError("s or t is not finite")
        return s, t

    def _hders(self, s, t, order):
        s, t = self._params(s, t)
        el = self._locate(s, t)
        boxes = self._cache["boxes"][el]
        u = np.clip((s - boxes[:, 0]) / (boxes[:, 1] - boxes[:, 0]), 0.0, 1.0)
        v = np.clip((t - boxes[:, 2]) / (boxes[:, 3] - boxes[:, 2]), 0.0, 1.0)
        p, q = self.degree
        powers = np.arange(order + 1)[:, None, None]
        bu = _bernstein_ders(p, u, order) / ((boxes[:, 1] - boxes[:, 0])[None, :, None] ** powers)
        bv = _bernstein_ders(q, v, order) / ((boxes[:, 3] - boxes[:, 2])[None, :, None] ** powers)
        nets = self.nets[el]  # (N, p+1, q+1, 4)
        out = np.zeros((order + 1, order + 1, s.size, 4))
        for a in range(order + 1):
            for b in range(order + 1 - a):
                out[a, b] = np.einsum("ni,nj,nijk->nk", bu[a], bv[b], nets)
        return out

    def evaluate(self, s, t):
        """Points ``(N, 3)`` of (15.7); :class:`DomainError` for parameters outside every face."""
        h = self._hders(s, t, 0)[0, 0]
        return h[:, :3] / h[:, 3:]

    def derivatives(self, s, t, order=1):
        """``(S, S_s, S_t)`` (order 1) by the quotient rule on the homogeneous derivatives."""
        if order not in (1, 2):
            raise GeometryError(f"order must be 1 or 2, got {order!r}")
        h = self._hders(s, t, order)
        w = h[..., 3:]
        S = h[0, 0, :, :3] / w[0, 0]
        Ss = (h[1, 0, :, :3] - w[1, 0] * S) / w[0, 0]
        St = (h[0, 1, :, :3] - w[0, 1] * S) / w[0, 0]
        out = (S, Ss, St)
        if order == 2:
            Sss = (h[2, 0, :, :3] - 2 * w[1, 0] * Ss - w[2, 0] * S) / w[0, 0]
            Sst = (h[1, 1, :, :3] - w[1, 0] * St - w[0, 1] * Ss - w[1, 1] * S) / w[0, 0]
            Stt = (h[0, 2, :, :3] - 2 * w[0, 1] * St - w[0, 2] * S) / w[0, 0]
            out += (Sss, Sst, Stt)
        return out

    def evaluate_direct(self, s, t):
        """(15.7) summed over every blending function (15.9) without extraction: slow, for checks."""
        s, t = self._params(s, t)
        self._locate(s, t)
        hp = self.homogeneous()
        num = np.zeros((s.size, 4))
        for g, (ks, kt) in self._vectors.items():
            num += (basis_function(ks, s) * basis_function(kt, t))[:, None] * hp[g]
        return num[:, :3] / num[:, 3:]

    def blending_sum(self, s, t):
        """``sum_i B_i(s, t)`` (weights left out): 1 on the domain for a T-spline with partition of unity."""
        s, t = self._params(s, t)
        out = np.zeros(s.size)
        for g, (ks, kt) in self._vectors.items():
            out += basis_function(ks, s) * basis_function(kt, t)
        return out

    # --- conversion ------------------------------------------------------------------------------
    def _face_nets(self, f):
        """Breaks ``(su, tu)`` and homogeneous nets ``(na, nb, p+1, q+1, 4)`` of face f, with knots inserted
        (elements halved) until every weight is positive (item 3 of issue 13)."""
        box = self.mesh.face_boxes[f]
        su, tu = self._face_lines(box)
        hp = self.homogeneous()
        p, q = self.degree
        first = [k for k, e in enumerate(self.elements) if e[0] == f]  # elements are made face by face, s-major
        for attempt in range(MAX_SPLITS):
            if attempt == 0:
                nets = self.nets[first].reshape(su.size - 1, tu.size - 1, p + 1, q + 1, 4)
            else:
                nets = np.empty((su.size - 1, tu.size - 1, p + 1, q + 1, 4))
                for a in range(su.size - 1):
                    for b in range(tu.size - 1):
                        fn, c = self._element(su[a], su[a + 1], tu[b], tu[b + 1])
                        nets[a, b] = np.einsum("mij,mk->ijk", c, hp[fn])
            w = nets[..., 3]
            bad = np.argwhere((w <= 0).any(axis=(2, 3)))
            if bad.size == 0:
                return su, tu, nets
            self._check_denominator(su, tu, bad, nets)
            a_set = sorted({int(a) for a, _ in bad})
            b_set = sorted({int(b) for _, b in bad})
            su = np.unique(np.concatenate([su, [(su[a] + su[a + 1]) / 2 for a in a_set]]))
            tu = np.unique(np.concatenate([tu, [(tu[b] + tu[b + 1]) / 2 for b in b_set]]))
        a, b = bad[0]
        raise ConvergenceError(f"face {f}: weights stay <= 0 near (s, t) = ({su[a]:g}, {tu[b]:g}) after "
                               f"{MAX_SPLITS} knot insertions")

    def _check_denominator(self, su, tu, bad, nets):
        """Raise where the denominator of (15.7) itself is <= 0 (then no knot insertion helps)."""
        p, q = self.degree
        x = np.linspace(0.0, 1.0, 9)
        bu = _bernstein_ders(p, x, 0)[0]
        bv = _bernstein_ders(q, x, 0)[0]
        for a, b in bad:
            den = bu @ nets[a, b, :, :, 3] @ bv.T
            if den.min() <= 0:
                i, j = np.unravel_index(np.argmin(den), den.shape)
                s = su[a] + x[i] * (su[a + 1] - su[a])
                t = tu[b] + x[j] * (tu[b + 1] - tu[b])
                raise GeometryError(f"the denominator of (15.7) is {den[i, j]:.3g} <= 0 at (s, t) = ({s:g}, {t:g}): "
                                    f"the weights make the surface undefined there")

    def to_bezier_patches(self):
        """``[(BezierSurface, (s0, s1), (t0, t1))]``: one exact patch per element, with positive weights."""
        out = []
        for f in range(len(self.mesh.face_boxes)):
            su, tu, nets = self._face_nets(f)
            for a in range(su.size - 1):
                for b in range(tu.size - 1):
                    h = nets[a, b]
                    w = h[..., 3]
                    rational = not np.allclose(w, 1.0, rtol=0, atol=1e-13)
                    out.append((BezierSurface(h[..., :3] / w[..., None], w if rational else None),
                                (float(su[a]), float(su[a + 1])), (float(tu[b]), float(tu[b + 1]))))
        return out

    def to_bspline_patches(self, check=True):
        """``[(BSplineSurface, (s0, s1), (t0, t1))]``, one exact B-spline a face (its element breaks as knots
        of multiplicity p, so each element's Bézier net is kept as it is): the patches tile the domain."""
        p, q = self.degree
        out = []
        for f in range(len(self.mesh.face_boxes)):
            su, tu, nets = self._face_nets(f)
            na, nb = su.size - 1, tu.size - 1
            X = np.empty((na * p + 1, nb * q + 1, 4))
            for a in range(na):
                for b in range(nb):
                    X[a * p:a * p + p + 1, b * q:b * q + q + 1] = nets[a, b]
            ku = np.concatenate([[su[0]] * (p + 1), np.repeat(su[1:-1], p), [su[-1]] * (p + 1)])
            kv = np.concatenate([[tu[0]] * (q + 1), np.repeat(tu[1:-1], q), [tu[-1]] * (q + 1)])
            w = X[..., 3]
            rational = not np.allclose(w, 1.0, rtol=0, atol=1e-13)
            srf = BSplineSurface(p, q, ku, kv, X[..., :3] / w[..., None], w if rational else None)
            out.append((srf, (float(su[0]), float(su[-1])), (float(tu[0]), float(tu[-1]))))
        return out

    # --- i/o ------------------------------------------------------------------------------------
    def save(self, path):
        """Write TS0200 (``.tsm``: the file's records in their order, the ``0g`` grips from this T-spline's
        points, every other record byte for byte) or cagd-tmesh v2 (``.json``)."""
        low = str(path).lower()
        if low.endswith(".json"):
            with open(path, "w") as fh:
                json.dump(self.to_dict(), fh)
            return
        if not low.endswith(".tsm"):
            raise CagdError(f"a T-spline read from TS0200 saves as .tsm or .json, not {path!r}")
        with open(path, "wb") as fh:
            fh.write(self.to_tsm_bytes())

    def to_tsm_bytes(self):
        pts = [tuple(p) + (w,) for p, w in zip(self._points.tolist(), self._weights.tolist())]
        return tsmio.render(self.tsm, pts)

    def with_points(self, points, weights=None):
        """The same T-mesh with other grips: topology, Rule 1 and the element coefficients are shared, only
        the Bézier nets are recomputed (moving a grip in the GUI costs one multiplication)."""
        pts = np.array(points, dtype=float)
        w = np.array(self._weights if weights is None else weights, dtype=float)
        if pts.shape != self._points.shape or w.shape != self._weights.shape:
            raise GeometryError(f"points must be {self._points.shape} and weights {self._weights.shape}, got "
                                f"{pts.shape} and {w.shape}")
        bad = self.used & ~(np.isfinite(w) & (w > 0))
        if bad.any():
            k = int(np.argwhere(bad)[0][0])
            raise GeometryError(f"weight of grip {k} is {w[k]:g}; weights must be finite and > 0")
        if not np.all(np.isfinite(pts)):
            raise GeometryError(f"control point {int(np.argwhere(~np.isfinite(pts).all(1))[0][0])} is not finite")
        new = object.__new__(GeneralTSpline)
        new.__dict__.update(self.__dict__)
        pts.flags.writeable = False
        w.flags.writeable = False
        new._points, new._weights = pts, w
        new._cache = {k: v for k, v in self._cache.items() if k in ("funcs", "elements", "boxes", "suitable")}
        return new

    def with_point(self, k, point=None, weight=None):
        k = int(k)
        if not 0 <= k < self.count:
            raise GeometryError(f"grip {k} does not exist (0..{self.count - 1})")
        pts, w = self._points.copy(), self._weights.copy()
        if point is not None:
            pts[k] = point
        if weight is not None:
            w[k] = weight
        return self.with_points(pts, w)

    def to_dict(self):
        """cagd-tmesh version 2: the TS0200 text (bytes as Latin-1, so comments in any encoding survive)."""
        return {"format": "cagd-tmesh", "version": 2, "tsm": self.to_tsm_bytes().decode("latin-1")}

    def __repr__(self):
        return (f"GeneralTSpline({self.tsm.name!r}, degree={self.degree}, control points={self.count}, "
                f"faces={len(self.mesh.face_boxes)})")

    def _unsupported(self, what):
        raise GeometryError(f"{what} needs a rectangular index-space T-spline; this one was read from "
                            f"{self.tsm.name} (use to_bspline_patches / to_bezier_patches)")

    def to_bspline(self):
        self._unsupported("to_bspline (one surface)")

    def is_linearly_independent(self):
        self._unsupported("is_linearly_independent")

    knots_s = property(lambda self: self._unsupported("knots_s (index-space knot columns)"))
    knots_t = property(lambda self: self._unsupported("knots_t (index-space knot rows)"))
    index_vectors = property(lambda self: self._unsupported("index_vectors"))
    extraction = property(lambda self: self._unsupported("extraction (use elements)"))

    def evaluate_grid(self, s, t, order=0):
        """On the grid ``s x t`` (every point in a face, else :class:`DomainError`): points
        ``(len(s), len(t), 3)``; with ``order=1`` also S_s and S_t."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        t = np.atleast_1d(np.asarray(t, dtype=float))
        S, T = np.meshgrid(s, t, indexing="ij")
        shape = S.shape + (3,)
        if order == 0:
            return self.evaluate(S.ravel(), T.ravel()).reshape(shape)
        P, Ps, Pt = self.derivatives(S.ravel(), T.ravel())
        return P.reshape(shape), Ps.reshape(shape), Pt.reshape(shape)

    def star_face_points(self, face, level=3):
        """Catmull-Clark limit points ``(2^level + 1, 2^level + 1, 3)`` of a face left out around a star point
        (or any face with a uniform quad ring; :func:`.catmull_clark.face_limit_points`)."""
        return catmull_clark.face_limit_points(self, int(face), level)

    def insert(self, points):
        """A refined T-spline with the same surface holding control points at the knot coordinates
        ``[(s, t), ...]``, each on an interior edge (:func:`.tsm_refine.insert`)."""
        return tsm_refine.insert(self, points)


def _bernstein_ders(n, u, order):
    """Bernstein basis of degree n and its derivatives up to ``order`` on [0, 1]: ``(order+1, N, n+1)``."""
    u = np.asarray(u, dtype=float)
    out = np.zeros((order + 1, u.size, n + 1))
    for d in range(order + 1):
        m = n - d
        if m < 0:
            break
        k = np.arange(m + 1)
        base = np.array([comb(m, i) for i in range(m + 1)], dtype=float) * u[:, None] ** k * (1 - u[:, None]) ** (m - k)
        # d-th derivative: n!/(n-d)! sum_j (-1)^(d-j) C(d, j) B_(i-j)^(n-d)
        coef = 1.0
        for i in range(d):
            coef *= n - i
        for j in range(d + 1):
            sign = (-1) ** (d - j) * comb(d, j)
            out[d][:, j:j + m + 1] += coef * sign * base
    return out


def load(path):
    """A :class:`GeneralTSpline` from a ``.tsm`` file (TS0200)."""
    try:
        with open(path, "rb") as fh:
            data = fh.read(tsmio.MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise FormatError(f"cannot read {path}: {exc.strerror}") from None
    if len(data) > tsmio.MAX_FILE_BYTES:
        raise FormatError(f"{path}: larger than the limit of {tsmio.MAX_FILE_BYTES} bytes for a .tsm")
    return from_bytes(data, str(path))


def from_bytes(data, name="<tsm>"):
    """A :class:`GeneralTSpline` from the bytes of a TS0200 file."""
    return GeneralTSpline.from_bytes(data, name)

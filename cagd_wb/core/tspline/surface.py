"""The rational T-spline surface (seed §15.7.1, (15.7)-(15.9)).

``P(s, t) = sum_i w_i P_i B_i(s, t) / sum_i w_i B_i(s, t)`` with ``B_i`` the product of the univariate
basis functions over the local knot vectors that Rule 1 infers from the T-mesh (:mod:`.tmesh`).
Evaluation goes through Bézier extraction (:mod:`.extract`): the extraction operators depend on the
topology only and are shared by every T-spline derived from this one by moving control points.

Layering: this module sits above the algorithms it delegates to (:mod:`.convert`, :mod:`.patches`,
:mod:`.editing`, :mod:`.refine`, :mod:`.io`); none of them imports it. They read a T-spline through its
public attributes and build new ones through the class they are given (``type(ts).from_mesh``, ``cls``).
A subclass for a file format (``GeneralTSpline`` for TS0200 ``.tsm``, :mod:`.general`) registers its suffix
when it is defined (``class GeneralTSpline(TSpline, suffix=".tsm")``), so :meth:`TSpline.load` and
:meth:`TSpline.from_dict` reach it without this module importing the subclass's (the package's
``__init__`` imports both, so the registration has happened before any T-spline module is used).
"""
import numpy as np

from cagd_wb.core.bezier import check_domain
from cagd_wb.core.tspline import convert, editing, io, patches, refine
from cagd_wb.core.tspline import extract as ex
from cagd_wb.core.tspline.blend import basis_function
from cagd_wb.core.tspline.rows import Rows
from cagd_wb.core.tspline.tmesh import TMesh, check_points
from cagd_wb.errors import GeometryError


class TSpline:
    """A T-spline of odd degree ``(p, q)`` over a T-mesh in index space.

    ``TSpline(degree, knots_s, knots_t, anchors, points, weights=None, edges=())``: ``anchors`` ``(n, 2)``
    integer index coordinates, ``points`` ``(n, 3)`` Cartesian control points, ``weights`` ``(n,)``
    positive, ``edges`` pairs of vertex numbers. See ``docs/formats.md`` for the index-space conventions.
    """

    file_formats = {}  # file suffix -> the subclass that reads it (registered by __init_subclass__)

    def __init_subclass__(cls, suffix=None, **kwargs):
        super().__init_subclass__(**kwargs)
        if suffix is not None:
            TSpline.file_formats[suffix] = cls

    def __init__(self, degree, knots_s, knots_t, anchors, points, weights=None, edges=(), _mesh=None,
                 _vectors=None):
        mesh = _mesh if _mesh is not None else TMesh(degree, knots_s, knots_t, anchors, edges)
        self._mesh = mesh
        pts, w = check_points(points, weights, mesh.ij.shape[0])
        pts.flags.writeable = False
        w.flags.writeable = False
        self._prow, self._wrow = Rows.of(pts), Rows.of(w)
        self._kv_rows = self._vector_rows(_vectors if _vectors is not None else mesh.key_vectors())
        self._cache = {}  # depends on the control points (Bézier nets)
        self._topo = {}  # depends on the topology only (extraction, dense Rule 1): shared

    @classmethod
    def from_mesh(cls, mesh, points, weights, vectors=None, topo=None, trusted=False):
        """A T-spline on the :class:`TMesh` ``mesh``. ``vectors``: Rule 1 as line keys (``mesh.key_vectors()``).
        ``trusted``: points and weights are fresh float arrays already checked by the caller (refinement), not
        re-validated."""
        if trusted:
            ts = cls.__new__(cls)
            ts._mesh = mesh
            for a in (points, weights):
                if not isinstance(a, Rows):
                    a.flags.writeable = False
            ts._prow, ts._wrow = Rows.of(points), Rows.of(weights)
            ts._kv_rows = cls._vector_rows(vectors if vectors is not None else mesh.key_vectors())
            ts._cache = {}
            ts._topo = {}
        else:
            ts = cls(None, None, None, None, points, weights, _mesh=mesh, _vectors=vectors)
        if topo is not None:
            ts._topo = topo
        return ts

    @staticmethod
    def _vector_rows(vectors):
        sv, tv = vectors
        for a in (sv, tv):
            if not isinstance(a, Rows):
                a.flags.writeable = False
        return Rows.of(sv), Rows.of(tv)

    # per-point data in row blocks (:mod:`.rows`): a refinement copies only the blocks it changes
    _points = property(lambda self: self._prow.array(), lambda self, a: setattr(self, "_prow", Rows.of(a)))
    _weights = property(lambda self: self._wrow.array(), lambda self, a: setattr(self, "_wrow", Rows.of(a)))
    _kv = property(lambda self: (self._kv_rows[0].array(), self._kv_rows[1].array()))
    # the same, public for the modules that build refined T-splines (:mod:`.refine`) and cache per topology
    point_rows = property(lambda self: self._prow, doc="control points as :class:`.rows.Rows` blocks")
    weight_rows = property(lambda self: self._wrow, doc="weights as :class:`.rows.Rows` blocks")
    key_vector_rows = property(lambda self: self._kv_rows,
                               doc="Rule-1 vectors as line keys ``(s, t)``, :class:`.rows.Rows` blocks")
    topology_cache = property(lambda self: self._topo,
                              doc="dict of results that depend on the topology only (shared by moved copies)")

    # --- data --------------------------------------------------------------------------------
    mesh = property(lambda self: self._mesh)
    degree = property(lambda self: self._mesh.degree)
    knots_s = property(lambda self: self._mesh.knots_s)
    knots_t = property(lambda self: self._mesh.knots_t)
    anchors = property(lambda self: self._mesh.ij)
    control_points = property(lambda self: self._points)
    weights = property(lambda self: self._weights)
    count = property(lambda self: len(self._prow))

    @property
    def edges(self):
        return self._mesh.edges()

    @property
    def index_vectors(self):
        """Rule-1 local knot vectors as index lines: ``(n, p+2)``, ``(n, q+2)`` (from the line keys on
        first use, shared by every T-spline on the same mesh)."""
        if "dense" not in self._topo:
            self._topo["dense"] = self._mesh.to_dense(self._kv)
        return self._topo["dense"]

    def local_knots(self, k):
        """Knot vectors ``(s_k, t_k)`` (15.10), (15.11) of the blending function of vertex k."""
        sv, tv = self.index_vectors
        return self.knots_s[sv[k]], self.knots_t[tv[k]]

    def anchor_values(self):
        """Knot coordinates ``(n, 2)`` of the control points (their pre-images, §15.7.1)."""
        return np.stack([self.knots_s[self.anchors[:, 0]], self.knots_t[self.anchors[:, 1]]], axis=1)

    def domain(self):
        p, q = self.degree
        ks, kt = self.knots_s, self.knots_t
        return (float(ks[p]), float(ks[ks.size - 1 - p])), (float(kt[q]), float(kt[kt.size - 1 - q]))

    def homogeneous(self):
        return np.concatenate([self._points * self._weights[:, None], self._weights[:, None]], axis=1)

    # --- evaluation --------------------------------------------------------------------------
    @property
    def extraction(self):
        if "ext" not in self._topo:
            sv, tv = self.index_vectors
            parent = self._topo.get("inherit", {}).get("ext")
            self._topo["ext"] = ex.Extraction(self.degree, self.knots_s, self.knots_t, sv, tv, self.domain(), parent)
        return self._topo["ext"]

    def inherit(self, parent):
        """Let this T-spline (a refinement of ``parent``) reuse what ``parent`` has computed where the refinement
        did not change it: the 1-D Bézier coefficients of unchanged functions, the nets of unchanged elements
        (:meth:`.extract.Extraction.nets`) and the patch matrices of unchanged patch knots
        (:func:`.patches.patch_plan`). Nothing is computed here; the hint is dropped once used."""
        topo = parent.topology_cache
        if "ext" in topo:
            plan = (topo["patches"], topo["ext"].su, topo["ext"].tu) if "patches" in topo else None
            self._topo["inherit"] = {"ext": topo["ext"], "nets": parent._cache.get("nets"),
                                     "rows": (parent.point_rows, parent.weight_rows), "plan": plan}

    @property
    def nets(self):
        """Homogeneous Bézier nets of the elements ``(elements, p+1, q+1, 4)``."""
        if "nets" not in self._cache:
            pending = self._cache.pop("pending", None)
            if pending is None:
                self._cache["nets"] = self.extraction.nets(self.homogeneous(), self._parent_nets())
            else:  # moved points (with_point): the parent's nets plus the changes, applied on first use
                nets = pending[0].copy()
                for k, delta in pending[1]:
                    self.extraction.update_nets(nets, k, delta)
                self._cache["nets"] = nets
        return self._cache["nets"]

    def _parent_nets(self):
        """``(extraction, nets, homogeneous points)`` of the parent (:meth:`inherit`), or ``None``; used once."""
        hint = self._topo.get("inherit")
        if not hint or hint.get("nets") is None:
            return None
        ext = self.extraction
        pr, wr = hint.pop("rows")
        nets = hint.pop("nets")
        w = wr.array()
        return hint.pop("ext", ext), nets, np.concatenate([pr.array() * w[:, None], w[:, None]], axis=1)

    @property
    def polynomial_nets(self):
        """Cartesian Bézier nets when the denominator of (15.7) is 1 on every element (to 1e-14: standard
        or semi-standard weights, §15.7.6), else ``None``; the polynomial case skips the quotient."""
        if "poly" not in self._cache:
            nets = self.nets
            w = nets[..., -1]
            self._cache["poly"] = nets[..., :-1] / w[..., None] if np.all(np.abs(w - 1.0) <= 1e-14) else None
        return self._cache["poly"]

    def _st(self, s, t):
        (s0, s1), (t0, t1) = self.domain()
        s = np.atleast_1d(np.asarray(s, dtype=float)).ravel()
        t = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
        if s.shape != t.shape:
            raise GeometryError(f"s and t must have the same length, got {s.size} and {t.size}")
        return check_domain(s, s0, s1, "s"), check_domain(t, t0, t1, "t")

    def _hders(self, s, t, order):
        s, t = self._st(s, t)
        return ex.evaluate_scattered(self.extraction, self.nets, s, t, order)

    def evaluate(self, s, t):
        """Points ``(N, 3)`` of (15.7) at equal-length arrays ``s``, ``t``."""
        poly = self.polynomial_nets
        if poly is not None:
            s, t = self._st(s, t)
            return ex.evaluate_scattered(self.extraction, poly, s, t, 0)[0, 0]
        return ex.cartesian(self._hders(s, t, 0), 0)

    def derivatives(self, s, t, order=1):
        """``(S, S_s, S_t)`` for ``order=1``; ``order=2`` adds ``(S_ss, S_st, S_tt)``."""
        poly = self.polynomial_nets
        if poly is not None:
            s, t = self._st(s, t)
            d = ex.evaluate_scattered(self.extraction, poly, s, t, order)
        else:
            d = ex.cartesian(self._hders(s, t, order), order)
        out = (d[0, 0], d[1, 0], d[0, 1])
        if order >= 2:
            out += (d[2, 0], d[1, 1], d[0, 2])
        return out

    def normal(self, s, t):
        """Unit normals ``S_s x S_t / |S_s x S_t|`` (§15.3)."""
        _, ds, dt = self.derivatives(s, t)
        n = np.cross(ds, dt)
        return n / np.linalg.norm(n, axis=1, keepdims=True)

    def evaluate_grid(self, s, t, order=0):
        """On the grid ``s x t``: points ``(len(s), len(t), 3)``; with ``order=1`` also S_s and S_t."""
        (s0, s1), (t0, t1) = self.domain()
        s = check_domain(np.atleast_1d(np.asarray(s, dtype=float)), s0, s1, "s")
        t = check_domain(np.atleast_1d(np.asarray(t, dtype=float)), t0, t1, "t")
        out = [np.moveaxis(x, 0, -1) for x in ex.evaluate_grid(self.extraction, self.nets, s, t, order)]
        return out[0] if order == 0 else tuple(out)

    def blending(self, k, s, t):
        """``B_k(s, t)`` (15.9) evaluated directly from its local knot vectors (no extraction)."""
        ks, kt = self.local_knots(k)
        return basis_function(ks, s) * basis_function(kt, t)

    def evaluate_direct(self, s, t):
        """(15.7) summed over every blending function, without extraction: slow, for checks."""
        s, t = self._st(s, t)
        num = np.zeros((s.size, 4))
        hp = self.homogeneous()
        for k in range(self.count):
            b = self.blending(k, s, t)
            if np.any(b):
                num += b[:, None] * hp[k]
        return num[:, :3] / num[:, 3:]

    # --- editing -----------------------------------------------------------------------------
    def with_point(self, k, point=None, weight=None):
        """A new T-spline with control point k moved (and/or reweighted): shares the extraction and
        updates only the Bézier nets of the elements in B_k's support."""
        k = int(k)
        if not 0 <= k < self.count:
            raise GeometryError(f"vertex {k} does not exist (0..{self.count - 1})")
        pts = self._points.copy()
        w = self._weights.copy()
        if point is not None:
            pts[k] = np.asarray(point, dtype=float)
        if weight is not None:
            w[k] = float(weight)
        new = TSpline.from_mesh(self._mesh, pts, w, self._kv_rows, self._topo)
        base = self._cache.get("nets")
        pending = self._cache.get("pending") if base is None else (base, [])
        if pending is not None and len(pending[1]) < 256:  # else a fresh multiplication is as cheap
            delta = np.append(pts[k] * w[k], w[k]) - np.append(self._points[k] * self._weights[k], self._weights[k])
            new._cache["pending"] = (pending[0], pending[1] + [(k, delta)])
        return new

    def patch_influence(self, k):
        """``[(patch, i0, j0, C_k)]``: the coefficients of blending function k in the spline spaces of the
        B-spline patches (:func:`cagd_wb.core.tspline.editing.patch_influence`), so that moving control point
        k by the homogeneous change ``d`` moves patch poles ``[i0.., j0..]`` by ``C_k d``. Per topology, cached
        per k (shared by every T-spline on the same mesh)."""
        k = int(k)
        if not 0 <= k < self.count:
            raise GeometryError(f"vertex {k} does not exist (0..{self.count - 1})")
        cache = self._topo.setdefault("influence", {})
        if k not in cache:
            cache[k] = editing.patch_influence(self.extraction, patches.patch_plan(self), self.degree, k)
        return cache[k]

    def with_points(self, points, weights=None):
        """A new T-spline on the same T-mesh (same extraction) with all control points replaced."""
        return TSpline.from_mesh(self._mesh, points, self._weights if weights is None else weights,
                             self._kv_rows, self._topo)

    # --- conversions and i/o (implemented in sibling modules) --------------------------------
    def to_dict(self):
        return io.to_dict(self)

    @classmethod
    def from_dict(cls, d):
        return io.from_dict(d, cls, TSpline.file_formats)

    def save(self, path):
        io.save(self, path)

    @classmethod
    def load(cls, path):
        return io.load(path, cls, TSpline.file_formats)

    def to_bspline(self):
        return convert.to_bspline(self)

    @classmethod
    def from_bspline(cls, surface):
        return convert.from_bspline(surface, cls)

    def to_bezier_patches(self):
        return convert.to_bezier_patches(self)

    def to_bspline_patches(self, check=True):
        """``[(BSplineSurface, (s0, s1), (t0, t1))]``: exact B-spline patches tiling the domain."""
        return patches.to_bspline_patches(self, check)

    def classify(self):
        """Standard / semi-standard / non-standard (§15.7.6): a property of ``M_(1,n)``, so of the topology
        only (cached per topology)."""
        if "classify" not in self._topo:
            self._topo["classify"] = convert.classify(self)
        return self._topo["classify"]

    def is_analysis_suitable(self):
        """No horizontal T-junction extension meets a vertical one (topology only, cached)."""
        if "suitable" not in self._topo:
            self._topo["suitable"] = convert.is_analysis_suitable(self)
        return self._topo["suitable"]

    def is_linearly_independent(self):
        return convert.is_linearly_independent(self)

    def insert(self, points):
        """A refined T-spline with the same surface holding control points at the given knot coordinates
        ``[(s, t), ...]`` (each on an existing edge), by the local refinement of §15.7.5."""
        return refine.insert(self, points)

    def __repr__(self):
        return f"TSpline(degree={self.degree}, control points={self.count}, domain={self.domain()})"

    @staticmethod
    def simplify(surface, tol, norm="max"):
        """A T-spline with proven ``max |S - T| <= tol`` and few control points, from a B-spline surface or
        a T-spline ``surface`` (seed §15.7, Figs. 15.10-15.12; :mod:`.simplify`)."""
        # simplify.py (another engineer's module) builds T-splines itself, so it sits above this module;
        # this convenience entry imports it on use (the one function-level import left in the package).
        from cagd_wb.core.tspline import simplify
        return simplify.simplify(surface, tol, norm)

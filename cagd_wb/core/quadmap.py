"""Birational quadrilateral maps (seed ch. 21).

A planar quad ``Q00, Q10, Q01, Q11`` defines the bilinear map (21.1), generally 2:1 with an inverse that
needs a square root. Giving the corners weights that satisfy (21.6),

    w00 w11 / (w01 w10) = rho = |Q01 Q00 Q10| |Q10 Q11 Q01| / (|Q11 Q01 Q00| |Q00 Q10 Q11|),

makes the rational bilinear map (21.2) birational: the s-isoparameter lines form a pencil through the axis
point ``A_s`` and the t-isoparameter lines a pencil through ``A_t`` (21.3), and the inverse is rational
linear, (21.8)-(21.11).

Notation used throughout: ``|ABC|`` is the triple product of homogeneous points ``(x, y, 1)``, i.e. twice the
signed area of triangle ABC. The *turn* at a corner is the triple product of the corner with its two
neighbours along the boundary ``Q00 -> Q10 -> Q11 -> Q01``:

    T00 = |Q01 Q00 Q10|,  T10 = |Q00 Q10 Q11|,  T11 = |Q10 Q11 Q01|,  T01 = |Q11 Q01 Q00|,

so (21.6) reads ``w00 w11 T01 T10 = w01 w10 T00 T11`` and the affine weights (21.13) are
``w00 : w10 : w01 : w11 = T11 : T01 : T10 : T00``. All four turns share a sign for a convex quad; one
differs at the concave corner of a non-convex quad (rho < 0, a negative weight, Fig. 21.4.a); two differ for
a twisted (self-intersecting) quad (Fig. 21.4.b); a zero turn means three collinear corners (Fig. 21.3), whose
middle corner gets weight 0.

Expanding ``A_s`` and ``A_t`` with ``(A x B) x (C x D) = (A.(B x D)) C - (A.(B x C)) D`` turns the inversion
equations into two edge-line functions each:

    (21.8)  s = a L0 / (a L0 - b L1),  a = -w01 T11, b = -w11 T01
    (21.9)  s = a L0 / (a L0 - b L1),  a = -w00 T10, b = -w10 T00
    (21.10) t = a M0 / (a M0 - b M1),  a =  w10 T11, b =  w11 T10
    (21.11) t = a M0 / (a M0 - b M1),  a =  w00 T01, b =  w01 T00

with ``L0 = |Q00 Q01 P|`` (edge s = 0), ``L1 = |Q10 Q11 P|`` (edge s = 1), ``M0 = |Q00 Q10 P|`` (edge t = 0),
``M1 = |Q01 Q11 P|`` (edge t = 1). Nothing here passes through the axis points, which go to infinity as the
quad approaches a parallelogram: the inverse stays as well conditioned as the edge distances are.
"""
import math

import numpy as np

from cagd_wb.core.validate import MAX_BYTES, as_array, as_count, as_points, as_real, as_tolerance, check_budget
from cagd_wb.errors import DomainError, GeometryError, ResourceError, ToleranceError, TopologyError

#: Corner names in the order of the public arrays.
CORNERS = ("00", "10", "01", "11")
#: Relative tolerance for (21.6) when all four weights are given.
WEIGHT_RTOL = 1e-12
#: Two corners closer than this fraction of the quad's size (its larger bounding-box side) coincide.
DEGENERATE_RTOL = 1e-12
#: A turn (twice a triangle's area) below this many rounding units of size**2 is zero: three corners collinear.
COLLINEAR_ULPS = 64.0
#: Points closer to the singular line than this many rounding units (of the line's terms) are flagged.
SINGULAR_ULPS = 16.0

#: Most points one isoparameter line is sampled at (:meth:`BirationalQuad.s_isoline`).
MAX_ISOLINE_POINTS = 10 ** 6
#: Most Newton steps of the comparison peer :func:`bilinear_inverse_newton`.
MAX_NEWTON_ITERATIONS = 100
#: Most quads of a :class:`QuadMesh`: mesh_weights grows it one quad at a time (quadratic in Python) and
#: the inverse locates points quad by quad; 1000 quads take a few seconds. Vertices: at most 4 per quad.
MAX_MESH_QUADS = 1000
#: Longest side of a warped raster (pixels); the memory estimate :func:`warp_bytes` is checked as well.
MAX_RASTER_SIDE = 16384

_EPS = np.finfo(float).eps


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def _pow2_scale(x):
    """The power of two ``h`` with ``x / h`` in ``[0.5, 1)`` (``1`` for ``x == 0``): scaling by it is exact."""
    if not x > 0:
        return 1.0
    _, e = math.frexp(x)
    return math.ldexp(1.0, min(e, 1023))


def _unit(h):
    """``h / |h|`` without overflow or underflow of the squares (norm of the vector divided by its max first)."""
    h = np.asarray(h, dtype=float)
    m = float(np.max(np.abs(h)))
    if not m > 0 or not math.isfinite(m):
        return h
    h = h / m
    return h / np.linalg.norm(h)


def _corner_index(k, name="solve"):
    if isinstance(k, str):
        if k not in CORNERS:
            raise GeometryError(f"{name}: corner {k!r} is not one of {', '.join(CORNERS)}")
        return CORNERS.index(k)
    k = as_count(k, name, 0, 3)
    return k


def validate_corners(corners, name="corners"):
    """Corners as a ``(4, 2)`` float array; raise :class:`GeometryError` (naming ``name``) on a wrong shape,
    non-numbers, non-finite or coincident corners. Coincidence is relative to the quad's size."""
    q = as_array(corners, name, finite=False)
    if q.shape != (4, 2):
        raise GeometryError(f"{name}: must have shape (4, 2) in the order Q00, Q10, Q01, Q11, got {q.shape}")
    bad = ~np.isfinite(q)
    if bad.any():
        i = int(np.argwhere(bad)[0][0])
        raise GeometryError(f"{name}: corner Q{CORNERS[i]} has a non-finite coordinate: {q[i].tolist()}")
    _, _, ql = local_frame(q, name)
    size = float(np.max(np.ptp(ql, axis=0)))
    for i in range(4):
        for j in range(i + 1, 4):
            if np.max(np.abs(ql[i] - ql[j])) <= DEGENERATE_RTOL * size:
                raise GeometryError(f"{name}: corners Q{CORNERS[i]} and Q{CORNERS[j]} coincide at {q[i].tolist()}")
    return q


def local_frame(corners, name="corners"):
    """``(c, h, local)``: the centre ``c`` of the corners' bounding box, a power of two ``h`` with
    ``size / h`` in [0.5, 1) (size: the box's larger side) and the local corners ``(Q - c) / h``.

    Every predicate and coefficient of this module is computed from the local corners, so nothing depends on
    the position or scale of the quad: ``s Q + c`` gives the same local corners up to the rounding of ``s Q + c``
    itself, and division by ``h`` is exact (no overflow at 1e200, no underflow at 1e-200)."""
    q = np.asarray(corners, dtype=float)
    lo, hi = q.min(axis=0), q.max(axis=0)
    c = 0.5 * lo + 0.5 * hi  # no overflow of lo + hi near the largest double
    with np.errstate(over="ignore"):
        size = float(np.max(hi - lo))
    if not math.isfinite(size):
        raise GeometryError(f"{name}: the quad's extent {size} overflows double precision")
    h = _pow2_scale(size)
    return c, h, (q - c) / h


def turns(corners):
    """The four turns ``(T00, T10, T01, T11)`` of the module docstring, each from differences of corners
    (in the units of the corners: area; use :func:`local_turns` for scale-free values)."""
    q = np.asarray(corners, dtype=float)
    q00, q10, q01, q11 = q

    def tri(a, b, c):  # |ABC| = (B - A) x (C - A)
        return _cross(b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1])
    return np.array([tri(q01, q00, q10), tri(q00, q10, q11), tri(q11, q01, q00), tri(q10, q11, q01)])


def local_turns(corners, name="corners"):
    """``(turns, zero)``: the turns of the local corners (:func:`local_frame`), with those that are zero up to
    rounding (``|T| <= COLLINEAR_ULPS eps size**2``, relative to the quad's size) set to exactly 0, and the mask of
    them. Raises :class:`GeometryError` when two or more vanish (all four corners on a line)."""
    q = validate_corners(corners, name)
    _, _, ql = local_frame(q, name)
    tr = turns(ql)
    size2 = float(np.max(np.ptp(ql, axis=0))) ** 2  # in [0.25, 1)
    # each turn is (B - A) x (C - A) of local corners (each rounded once): at most 5 roundings of size**2
    zero = np.abs(tr) <= COLLINEAR_ULPS * _EPS * size2
    if zero.sum() >= 2:
        raise GeometryError(f"{name}: all four corners are collinear; the quad has no area")
    tr[zero] = 0.0
    return tr, zero


def rho(corners):
    """The constant of (21.6), from the local turns; ``inf`` or ``0`` when three corners are collinear."""
    t00, t10, t01, t11 = local_turns(corners)[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        return float((t00 / t01) * (t11 / t10))


def _kind(tr, zero):
    if zero.any():
        return "collinear3"
    neg = int((tr < 0).sum())
    return {0: "convex", 4: "convex", 1: "concave", 3: "concave", 2: "twisted"}[neg]


def classify(corners):
    """``'convex'``, ``'concave'``, ``'twisted'`` or ``'collinear3'`` (three corners on a line, Fig. 21.3)."""
    return _kind(*local_turns(corners))


def default_free_corner(corners):
    """The corner whose weight (21.6) solves by default: a collinear middle corner (weight 0, Fig. 21.3),
    else the concave corner (negative weight, Fig. 21.4.a), else Q01 as in the seed's example."""
    tr, zero = local_turns(corners)
    kind = _kind(tr, zero)
    if kind == "collinear3":
        return int(np.argmax(zero))
    if kind == "concave":
        neg = tr < 0
        return int(np.argmax(neg if neg.sum() == 1 else ~neg))
    return 2


def _pow2_weights(w):
    """``(w / 2**k, 2**k)`` with ``max |w / 2**k|`` in [0.5, 1): exact, and the same map (21.2)."""
    k = _pow2_scale(float(np.max(np.abs(w))))
    return w / k, k


def solve_weight(corners, weights, free, name="free"):
    """Solve (21.6) ``w00 w11 T01 T10 = w01 w10 T00 T11`` for the weight at corner ``free``; the other three
    weights must be finite. Computed from the local turns as ``(w_a / w_o) w_b (T_a / T_c) (T_b / T_d)``: no
    product of four numbers, so nothing overflows or underflows whatever the quad's scale."""
    k = _corner_index(free, name)
    tr, _ = local_turns(corners)
    w = as_array(weights, "weights", finite=False)
    if w.shape != (4,):
        raise GeometryError(f"weights: must have shape (4,) in the order w00, w10, w01, w11, got {w.shape}")
    others = [i for i in range(4) if i != k]
    if not np.all(np.isfinite(w[others])):
        i = next(i for i in others if not np.isfinite(w[i]))
        raise GeometryError(f"weights: w{CORNERS[i]} is {w[i]}; the three weights not solved must be finite")
    w = w.copy()
    t00, t10, t01, t11 = tr
    other = w[3 - k]  # the weight sharing k's side of (21.6): 00 <-> 11, 10 <-> 01
    if k in (0, 3):  # w_k w_other T01 T10 = w01 w10 T00 T11
        coef_turns, rhs_turns, pair = (t01, t10), (t00, t11), (w[1], w[2])
    else:            # w_k w_other T00 T11 = w00 w11 T01 T10
        coef_turns, rhs_turns, pair = (t00, t11), (t01, t10), (w[0], w[3])
    if other == 0 or coef_turns[0] == 0 or coef_turns[1] == 0:
        raise GeometryError(f"{name}: (21.6) cannot be solved for w{CORNERS[k]}: its coefficient vanishes "
                            f"(a collinear corner or a zero weight); solve another corner's weight")
    with np.errstate(over="ignore", under="ignore"):
        w[k] = (pair[0] / other) * pair[1] * ((rhs_turns[0] / coef_turns[0]) * (rhs_turns[1] / coef_turns[1]))
    if not np.isfinite(w[k]):
        raise GeometryError(f"weights: the solved weight w{CORNERS[k]} overflows (weights {w.tolist()})")
    return w


class BirationalQuad:
    """The rational bilinear map (21.2) of a planar quad with weights satisfying (21.6).

    ``corners`` is ``(4, 2)`` in the order Q00, Q10, Q01, Q11. ``weights`` may be ``None`` (three weights 1,
    the fourth solved by (21.6); which one: ``solve``, else :func:`default_free_corner`), a ``(4,)`` array with
    one NaN (that one is solved), a ``(4,)`` array with ``solve=k`` (entry ``k`` is replaced by the solution),
    or four weights that satisfy (21.6) to ``WEIGHT_RTOL``. Weights may be negative (non-convex quads) and one
    may be zero (three collinear corners); the map is then still birational but the square's image is not the
    quad (see the seed, §21.2).

    Everything is computed in the local frame of :func:`local_frame` (corners relative to the centre, divided
    by a power of two near the size) with weights divided by a power of two near their largest: the map of
    ``a Q + c`` is ``a map(Q) + c`` to rounding for any ``a`` in [1e-200, 1e200] and any translation ``c``.
    """

    __slots__ = ("_q", "_w", "_c", "_h", "_ql", "_wn", "_tr", "_wk", "_kind", "_inv", "_sing", "_pairs")

    def __init__(self, corners, weights=None, solve=None):
        q = validate_corners(corners).copy()  # our own (read-only) copy, never the caller's array
        tr, zero = local_turns(q)
        kind = _kind(tr, zero)
        if weights is None:
            w = np.ones(4)
            free = default_free_corner(q) if solve is None else _corner_index(solve)
        else:
            w = as_array(weights, "weights", finite=False).copy()
            if w.shape != (4,):
                raise GeometryError(f"weights: must have shape (4,) in the order w00, w10, w01, w11, got {w.shape}")
            nan = np.isnan(w)
            if solve is not None:
                free = _corner_index(solve)
                nan[free] = False
            elif nan.sum() == 1:
                free = int(np.argmax(nan))
                nan[free] = False
            else:
                free = None
            if nan.any() or not np.all(np.isfinite(np.where(np.arange(4) == free, 0.0, w))):
                raise GeometryError("weights: must be finite (one NaN marks the weight to solve by (21.6))")
        if free is not None:
            w = solve_weight(q, w, free, name="solve")
        if (w == 0).sum() > 1:
            raise GeometryError(f"weights: {w.tolist()}: more than one is zero, the map collapses an edge")
        wn, wk = _pow2_weights(w)
        lhs, rhs = wn[0] * wn[3] * tr[2] * tr[1], wn[2] * wn[1] * tr[0] * tr[3]
        if abs(lhs - rhs) > WEIGHT_RTOL * max(abs(lhs), abs(rhs)) or (lhs == 0 and rhs == 0 and kind != "collinear3"):
            raise GeometryError(f"weights: {w.tolist()} violate (21.6): w00 w11 T01 T10 = {lhs:.17g} but "
                                f"w01 w10 T00 T11 = {rhs:.17g} (local turns); pass solve=<corner> to solve one")
        self._q = q
        self._w = w
        self._kind = kind
        self._q.setflags(write=False)
        self._w.setflags(write=False)
        self._c, self._h, self._ql = local_frame(q)
        self._wn, self._wk = wn, wk
        self._tr = tr
        self._build()

    # ------------------------------------------------------------------ construction helpers
    def _build(self):
        t00, t10, t01, t11 = self._tr
        w00, w10, w01, w11 = self._wn
        s_pairs = [(-w01 * t11, -w11 * t01), (-w00 * t10, -w10 * t00)]      # (21.8), (21.9)
        t_pairs = [(w10 * t11, w11 * t10), (w00 * t01, w01 * t00)]          # (21.10), (21.11)
        # valid pair: the one whose smaller coefficient is larger (Fig. 21.3: one pair is 0/0)
        ks = int(np.argmax([min(abs(a), abs(b)) for a, b in s_pairs]))
        kt = int(np.argmax([min(abs(a), abs(b)) for a, b in t_pairs]))
        self._pairs = (ks, kt)
        (sa, sb), (ta, tb) = s_pairs[ks], t_pairs[kt]
        q00, q10, q01, q11 = self._ql

        def line(a, b):  # |A B P| as affine coefficients (cx, cy, c1) in local coordinates
            ex, ey = b[0] - a[0], b[1] - a[1]
            return np.array([-ey, ex, _cross(ex, ey, -a[0], -a[1])])
        l0, l1 = line(q00, q01), line(q10, q11)
        m0, m1 = line(q00, q10), line(q01, q11)
        ns, ds = sa * l0, sa * l0 - sb * l1
        nt, dt = ta * m0, ta * m0 - tb * m1
        # singular line (§21.3): through A_s and A_t
        a_s, a_t = self._axis_local()
        sing = np.cross(a_s, a_t)
        # columns: [N_s, N_t, D_s, D_t, singular]; rows: x, y, constant, all on local coordinates (P - c) / h
        self._inv = np.stack([ns, nt, ds, dt, sing], axis=1)
        self._sing = sing

    def _axis_local(self):
        """``A_s``, ``A_t`` (21.3) in local homogeneous coordinates, expanded so that no cross product of
        nearly parallel lines is formed."""
        ql = np.hstack([self._ql, np.ones((4, 1))])
        q00, q10, q01, q11 = ql
        t00, t10, t01, t11 = self._tr
        # A_s = (Q00 x Q01) x (Q10 x Q11) = |Q00 Q01 Q11| Q10 - |Q00 Q01 Q10| Q11 = -T01 Q10 + T00 Q11
        # A_t = (Q00 x Q10) x (Q01 x Q11) = |Q00 Q10 Q11| Q01 - |Q00 Q10 Q01| Q11 = T10 Q01 - T00 Q11
        a_s = -t01 * q10 + t00 * q11
        a_t = t10 * q01 - t00 * q11
        return a_s, a_t

    # ------------------------------------------------------------------ properties
    @property
    def corners(self):
        return self._q

    @property
    def weights(self):
        """Weights ``(w00, w10, w01, w11)``."""
        return self._w

    @property
    def centre(self):
        """The origin of the local frame (the centre of the corners' bounding box, :func:`local_frame`)."""
        return self._c.copy()

    @property
    def unit(self):
        """The power of two that local coordinates are measured in (:func:`local_frame`)."""
        return self._h

    @property
    def kind(self):
        """``'convex'``, ``'concave'``, ``'twisted'`` or ``'collinear3'``."""
        return self._kind

    @property
    def rho(self):
        """The constant of (21.6)."""
        t00, t10, t01, t11 = self._tr
        with np.errstate(divide="ignore", invalid="ignore"):
            return float((t00 / t01) * (t11 / t10))

    @property
    def inversion_equations(self):
        """Which equations invert s and t: e.g. ``('21.9', '21.10')``."""
        return (("21.8", "21.9")[self._pairs[0]], ("21.10", "21.11")[self._pairs[1]])

    @staticmethod
    def affine_weights(corners):
        """The weights (21.13) that make the map (21.2) projective (no ``st`` term, (21.12)), scaled to
        max |w| = 1 with w00 > 0: ``w00 : w10 : w01 : w11 = |Q10 Q01 Q11| : |Q00 Q01 Q11| : |Q00 Q11 Q10| :
        |Q00 Q01 Q10| = T11 : T01 : T10 : T00`` (local turns, so any scale works)."""
        t00, t10, t01, t11 = local_turns(corners)[0]
        w = np.array([t11, t01, t10, t00])
        w = w / w[np.argmax(np.abs(w))]
        if w[0] < 0:
            w = -w
        return w

    @classmethod
    def affine(cls, corners):
        """The quad with the affine weights (21.13)."""
        return cls(corners, cls.affine_weights(corners))

    def __repr__(self):
        return f"BirationalQuad(corners={self._q.tolist()}, weights={self._w.tolist()})"

    def __eq__(self, other):
        return (isinstance(other, BirationalQuad) and np.array_equal(self._q, other._q)
                and np.array_equal(self._w, other._w))

    def __hash__(self):
        return hash((self._q.tobytes(), self._w.tobytes()))

    # ------------------------------------------------------------------ forward map
    @staticmethod
    def _params(s, t):
        s = as_array(s, "s", finite=False)
        t = as_array(t, "t", finite=False)
        for name, a in (("s", s), ("t", t)):
            if a.size and not np.all(np.isfinite(a)):
                raise DomainError(f"{name}: parameter {a[~np.isfinite(a)].ravel()[0]} is not finite")
        try:
            shape = np.broadcast_shapes(s.shape, t.shape)
        except ValueError:
            raise DomainError(f"s, t: shapes {s.shape} and {t.shape} do not broadcast") from None
        # forward and jacobian hold about 16 floats a parameter pair at their peak
        check_budget(8 * 16 * int(np.prod(shape)), MAX_BYTES, f"s, t: {int(np.prod(shape))} parameter pairs")
        s, t = np.broadcast_arrays(s, t)
        return s.ravel(), t.ravel()

    def _local_homogeneous(self, s, t):
        """``(H, W)`` of (21.2) on local corners and normalised weights: ``H`` ``(N, 2)``, ``W`` ``(N,)``."""
        su, tu = 1.0 - s, 1.0 - t
        b = np.stack([su * tu, s * tu, su * t, s * t], axis=1) * self._wn
        return b @ self._ql, b.sum(axis=1)

    def forward_homogeneous(self, s, t):
        """Homogeneous ``(w x, w y, w)`` of (21.2) with the given weights, shape ``(N, 3)``, in coordinates
        relative to :attr:`centre` (add ``w * centre`` for world coordinates; :meth:`forward` does)."""
        s, t = self._params(s, t)
        hl, wl = self._local_homogeneous(s, t)
        k = self._wk
        return np.hstack([hl * (self._h * k), (wl * k)[:, None]])

    def forward(self, s, t):
        """``Point(Q(s, t))`` of (21.2), shape ``(N, 2)``. NaN at the blow-up point, inf on ``W = 0``.
        Evaluated on the local corners and normalised weights, then ``c + h x`` (``h x`` exact)."""
        s, t = self._params(s, t)
        hl, wl = self._local_homogeneous(s, t)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            return (hl / wl[:, None]) * self._h + self._c

    def jacobian(self, s, t):
        """``dQ/d(s, t)`` of (21.2), shape ``(N, 2, 2)`` with ``[:, :, 0] = dQ/ds``, by the quotient rule."""
        s, t = self._params(s, t)
        hl, wl = self._local_homogeneous(s, t)
        qh = np.hstack([self._ql, np.ones((4, 1))]) * self._wn[:, None]
        hs = np.outer(1 - t, qh[1] - qh[0]) + np.outer(t, qh[3] - qh[2])
        ht = np.outer(1 - s, qh[2] - qh[0]) + np.outer(s, qh[3] - qh[1])
        w = wl[:, None]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            ds = (hs[:, :2] * w - hl * hs[:, 2:]) / (w * w)
            dt = (ht[:, :2] * w - hl * ht[:, 2:]) / (w * w)
        return np.stack([ds, dt], axis=2) * self._h

    # ------------------------------------------------------------------ inverse map
    @staticmethod
    def _points(points, name="points"):
        p = as_array(points, name, finite=False)
        if p.ndim == 1:
            p = p[None, :]
        if p.ndim != 2 or p.shape[1] not in (2, 3):
            raise GeometryError(f"{name}: must have shape (N, 2) (or (N, 3) with z ignored), got {p.shape}")
        if p.shape[1] == 3:
            p = p[:, :2]
        # the inverse holds about 12 floats a point at its peak
        check_budget(8 * 12 * p.shape[0], MAX_BYTES, f"{name}: {p.shape[0]} points")
        return p

    def inverse(self, points, return_singular=False):
        """``(s, t)`` of each point, shape ``(N, 2)``, by the rational linear inversion equations (21.8)-(21.11)
        (the valid pair chosen as in Fig. 21.3). Points on the singular line (§21.3) have no unique pre-image:
        they get NaN and, with ``return_singular=True``, a True flag in the returned mask ``(st, mask)``.
        A non-finite point gives NaN (and is flagged). Points mapped to a parameter at infinity give ``±inf``."""
        p = self._points(points)
        m = self._inv
        # local coordinates, as the coefficients: one rounding in the subtraction, the division by h is exact.
        # Column views and scalar coefficients: numpy broadcasting over a length-2 last axis is several times
        # slower than these whole-column operations.
        with np.errstate(over="ignore", invalid="ignore"):
            dx = (p[:, 0] - self._c[0]) / self._h
            dy = (p[:, 1] - self._c[1]) / self._h

        def affine(j):
            r = dx * m[0, j]
            r += dy * m[1, j]
            r += m[2, j]
            return r
        st = np.empty((p.shape[0], 2))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            np.divide(affine(0), affine(2), out=st[:, 0])
            np.divide(affine(1), affine(3), out=st[:, 1])
            g = np.abs(affine(4))
            lx, ly, lc = abs(m[0, 4]), abs(m[1, 4]), abs(m[2, 4])
            # coarse test with the largest |d| (a few reductions), refined only on the few candidates
            r = max(np.abs(dx).max(), np.abs(dy).max()) if p.shape[0] else 0.0
            cand = ~(g > SINGULAR_ULPS * _EPS * (lc + (lx + ly) * r))  # non-finite points are candidates too
        mask = np.zeros(p.shape[0], dtype=bool)
        if cand.any():
            idx = np.flatnonzero(cand)
            with np.errstate(over="ignore", invalid="ignore"):
                fine = SINGULAR_ULPS * _EPS * (lc + lx * np.abs(dx[idx]) + ly * np.abs(dy[idx]))
            hit = ~(g[idx] > fine) | ~np.isfinite(dx[idx] + dy[idx])
            mask[idx[hit]] = True
            st[idx[hit]] = np.nan
        if return_singular:
            return st, mask
        return st

    def is_singular(self, points):
        """True for points on the singular line ``Line(A_s x A_t)`` (§21.3), to rounding."""
        return self.inverse(points, return_singular=True)[1]

    # ------------------------------------------------------------------ §21.1, §21.3
    def axis_points(self):
        """``(A_s, A_t)`` of (21.3) as homogeneous triples in world coordinates (``c = 0``: at infinity).

        ``A_s`` is where the edge lines s = 0 (Q00 Q01) and s = 1 (Q10 Q11) meet, the axis of the
        s-isoparameter pencil; ``A_t`` that of the t-pencil. They equal the seed's
        ``(Q~00 x Q~01) x (Q~10 x Q~11)`` up to the factor ``w00 w10 w01 w11`` (which is 0 with a zero weight)
        and are normalised to unit length.
        """
        out = []
        for a in self._axis_local():
            h = np.array([a[0] * self._h + self._c[0] * a[2], a[1] * self._h + self._c[1] * a[2], a[2]])
            out.append(_unit(h))
        return tuple(out)

    def singular_line(self):
        """The line ``Line(A_s x A_t)`` (§21.3) as world coefficients ``(a, b, c)`` of ``a x + b y + c = 0``,
        normalised to unit length."""
        lx, ly, lc = self._sing
        # on local coordinates (P - c) / h; times h: lx x + ly y + (h lc - lx cx - ly cy)
        return _unit(np.array([lx, ly, lc * self._h - lx * self._c[0] - ly * self._c[1]]))

    def blowup_point(self):
        """``(s_hat, t_hat)``: the parameter that blows up to the singular line (§21.3). Evaluated as the
        s-equation at ``A_t`` and the t-equation at ``A_s``; may be infinite."""
        a_s, a_t = self._axis_local()
        hs, ht = a_t @ self._inv, a_s @ self._inv
        with np.errstate(divide="ignore", invalid="ignore"):
            return float(hs[0] / hs[2]), float(ht[1] / ht[3])

    # ------------------------------------------------------------------ drawing helpers
    def s_isoline(self, s, n=2):
        """Points of the s-isoparameter line at ``s`` for ``t`` in [0, 1] (a straight segment through A_s)."""
        s = as_real(s, "s", error=DomainError)
        t = np.linspace(0.0, 1.0, as_count(n, "n", 2, MAX_ISOLINE_POINTS))
        return self.forward(np.full_like(t, s), t)

    def t_isoline(self, t, n=2):
        """Points of the t-isoparameter line at ``t`` for ``s`` in [0, 1] (a straight segment through A_t)."""
        t = as_real(t, "t", error=DomainError)
        s = np.linspace(0.0, 1.0, as_count(n, "n", 2, MAX_ISOLINE_POINTS))
        return self.forward(s, np.full_like(s, t))

    def to_bezier_surface(self, z=0.0):
        """The same map as a core rational :class:`~cagd_wb.core.bezier_surface.BezierSurface` of degree
        (1, 1) in the plane ``z`` (u = s, v = t), for OCC. Its weights must share a sign (a common sign
        change leaves (21.2) unchanged); a concave quad's negative weight or a zero weight cannot go there."""
        from cagd_wb.core.bezier_surface import BezierSurface
        z = as_real(z, "z")
        w = self._w if self._w[0] > 0 else -self._w
        if np.any(w <= 0):
            raise GeometryError(f"a rational Bézier patch needs weights of one sign; these are {self._w.tolist()} "
                                f"({self._kind} quad)")
        poles, _ = self.homogeneous_poles()
        poles[..., 2] = z
        return BezierSurface(poles, np.array([[w[0], w[2]], [w[1], w[3]]]))

    def homogeneous_poles(self):
        """``(2, 2, 3)`` poles ``(x, y, 0)`` indexed ``[i, j]`` for Q_ij and ``(2, 2)`` weights: the 1x1 rational
        Bézier patch of (21.2) with u = s, v = t."""
        poles = np.zeros((2, 2, 3))
        wts = np.zeros((2, 2))
        for k, (i, j) in enumerate([(0, 0), (1, 0), (0, 1), (1, 1)]):
            poles[i, j, :2] = self._q[k]
            wts[i, j] = self._w[k]
        return poles, wts


# ====================================================================== inverse bilinear (comparison peers)
def bilinear_forward(corners, s, t):
    """The plain bilinear map (21.1), shape ``(N, 2)``."""
    q = validate_corners(corners)
    s, t = BirationalQuad._params(s, t)
    s, t = s[:, None], t[:, None]
    return q[0] * ((1 - s) * (1 - t)) + q[1] * (s * (1 - t)) + q[2] * ((1 - s) * t) + q[3] * (s * t)


def bilinear_inverse_roots(corners, points):
    """Both pre-images of each point under the plain bilinear map (21.1), closed form (the square root of
    [Wol90]): returns ``(N, 2, 2)`` with ``[:, k] = (s, t)`` of root ``k`` (NaN where there is none; the
    linear case of a trapezoid gives one root twice). This is the comparison peer of the bench."""
    q = validate_corners(corners)
    p = BirationalQuad._points(points)
    e = q[1] - q[0]
    f = q[2] - q[0]
    g = q[0] - q[1] - q[2] + q[3]
    hx, hy = p[:, 0] - q[0, 0], p[:, 1] - q[0, 1]
    # P - Q00 = e s + f t + g s t; eliminate s: k2 t^2 + k1 t + k0 = 0
    k2 = _cross(g[0], g[1], f[0], f[1])
    k1 = _cross(e[0], e[1], f[0], f[1]) + (hx * g[1] - hy * g[0])
    k0 = hx * e[1] - hy * e[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        if abs(k2) <= 1e-14 * (abs(k1).max() if np.size(k1) else 1.0):
            t1 = -k0 / k1
            t2 = t1
        else:
            disc = np.sqrt(k1 * k1 - 4.0 * k0 * k2)
            # the stable pair of quadratic roots (no cancellation between -k1 and the root)
            qq = -0.5 * (k1 + np.copysign(disc, k1))
            t1 = qq / k2
            t2 = k0 / qq
        out = np.empty((p.shape[0], 2, 2))
        for k, tk in enumerate((t1, t2)):
            dx, dy = e[0] + g[0] * tk, e[1] + g[1] * tk
            use_x = np.abs(dx) >= np.abs(dy)
            sk = np.where(use_x, (hx - f[0] * tk) / dx, (hy - f[1] * tk) / dy)
            out[:, k, 0] = sk
            out[:, k, 1] = tk
    return out


def bilinear_inverse_newton(corners, points, iterations=8):
    """Newton's method on (21.1) from the centre of the square, a fixed number of vectorised steps;
    the second comparison peer."""
    q = validate_corners(corners)
    p = BirationalQuad._points(points)
    iterations = as_count(iterations, "iterations", 0, MAX_NEWTON_ITERATIONS)
    e = q[1] - q[0]
    f = q[2] - q[0]
    g = q[0] - q[1] - q[2] + q[3]
    hx, hy = p[:, 0] - q[0, 0], p[:, 1] - q[0, 1]
    s = np.full(p.shape[0], 0.5)
    t = np.full(p.shape[0], 0.5)
    for _ in range(iterations):
        rx = e[0] * s + f[0] * t + g[0] * s * t - hx
        ry = e[1] * s + f[1] * t + g[1] * s * t - hy
        ja, jb = e[0] + g[0] * t, f[0] + g[0] * s
        jc, jd = e[1] + g[1] * t, f[1] + g[1] * s
        det = ja * jd - jb * jc
        s = s - (jd * rx - jb * ry) / det
        t = t - (ja * ry - jc * rx) / det
    return np.stack([s, t], axis=1)


# ====================================================================== quad meshes (§21.5)
class QuadMesh:
    """A planar quad mesh with one weight per vertex chosen so that every quad satisfies (21.6) and the
    piecewise map is C⁰ (shared vertices share weights, so shared edges have one rational parametrisation).

    ``vertices`` ``(V, 2)``; ``quads`` ``(F, 4)`` vertex indices in the order Q00, Q10, Q01, Q11 of each quad;
    ``weights`` ``(V,)`` or ``None`` for :func:`mesh_weights`.
    """

    def __init__(self, vertices, quads, weights=None):
        v, f = _validate_mesh(vertices, quads)
        w = mesh_weights(v, f) if weights is None else as_array(weights, "weights").copy()
        if w.shape != (v.shape[0],):
            raise GeometryError(f"weights: must have shape ({v.shape[0]},), one per vertex, got {w.shape}")
        self._v, self._f, self._w = v.copy(), f, w
        for a in (self._v, f, w):
            a.setflags(write=False)
        self._maps = tuple(BirationalQuad(v[quad], w[quad]) for quad in f)
        self._lo = np.array([v[quad].min(axis=0) for quad in f])
        self._hi = np.array([v[quad].max(axis=0) for quad in f])

    @property
    def vertices(self):
        return self._v

    @property
    def quads(self):
        return self._f

    @property
    def weights(self):
        return self._w

    @property
    def maps(self):
        """One :class:`BirationalQuad` per quad."""
        return self._maps

    def forward(self, quad, s, t):
        """Points of quad(s) ``quad`` (scalar or ``(N,)``) at ``(s, t)``, shape ``(N, 2)``."""
        s, t = BirationalQuad._params(s, t)
        k = as_array(quad, "quad")
        if k.size and not np.all(k == np.round(k)):
            raise DomainError(f"quad: index {k[k != np.round(k)].ravel()[0]} is not an integer")
        try:
            s, t, k = np.broadcast_arrays(s, t, k.ravel())
        except ValueError:
            raise DomainError(f"quad: {k.size} indices for {s.size} parameters") from None
        if np.any((k < 0) | (k >= len(self._maps))):
            bad = k[(k < 0) | (k >= len(self._maps))][0]
            raise DomainError(f"quad: index {bad:g} is outside 0..{len(self._maps) - 1}")
        quad = k.astype(np.int64)
        out = np.full((s.shape[0], 2), np.nan)
        for k in np.unique(quad):
            sel = quad == k
            out[sel] = self._maps[k].forward(s[sel], t[sel])
        return out

    def inverse(self, points, tol=1e-12):
        """Point location plus the rational inverse: ``(quad, st)`` with ``quad`` ``(N,)`` (-1 outside the
        mesh) and ``st`` ``(N, 2)`` (NaN outside). A point on a shared edge goes to the lowest quad index.
        ``tol`` (a fraction of the unit square, in (0, 0.5)) widens the square to accept points on its edges."""
        tol = as_tolerance(tol, "tol")
        if tol >= 0.5:
            raise ToleranceError(f"tol: {tol:g} is a fraction of the unit square and must be < 0.5")
        p = BirationalQuad._points(points)
        quad = np.full(p.shape[0], -1)
        st = np.full((p.shape[0], 2), np.nan)
        size = float(np.max(np.ptp(self._v, axis=0)))
        pad = tol * size
        for k, m in enumerate(self._maps):
            todo = np.flatnonzero((quad < 0) & np.all(p >= self._lo[k] - pad, axis=1)
                                  & np.all(p <= self._hi[k] + pad, axis=1))
            if todo.size == 0:
                continue
            r = m.inverse(p[todo])
            inside = np.all((r >= -tol) & (r <= 1 + tol), axis=1)
            quad[todo[inside]] = k
            st[todo[inside]] = np.clip(r[inside], 0.0, 1.0)
        return quad, st


def _validate_mesh(vertices, quads):
    v = as_points(vertices, "vertices", min_rows=4, dim=2)
    if v.shape[0] > 4 * MAX_MESH_QUADS:
        raise ResourceError(f"vertices: {v.shape[0]} vertices, above the limit of {4 * MAX_MESH_QUADS}")
    try:
        f = as_array(quads, "quads")
    except GeometryError as exc:
        f = _big_indices(quads, exc)
    if f.ndim != 2 or f.shape[1] != 4 or f.shape[0] == 0:
        raise TopologyError(f"quads: must have shape (F, 4) with F >= 1, got {f.shape}")
    if f.shape[0] > MAX_MESH_QUADS:
        raise ResourceError(f"quads: {f.shape[0]} quads, above the limit of {MAX_MESH_QUADS}")
    if not np.all(f == np.round(f)):
        raise TopologyError(f"quads: vertex index {f[f != np.round(f)][0]} is not an integer")
    if f.min() < 0 or f.max() >= v.shape[0]:
        bad = f[(f < 0) | (f >= v.shape[0])][0]
        raise TopologyError(f"quads: a quad refers to vertex {bad:.0f}, outside 0..{v.shape[0] - 1}")
    f = f.astype(np.int64)
    for k, quad in enumerate(f):
        if len(set(quad.tolist())) != 4:
            raise TopologyError(f"quad {k} repeats a vertex: {quad.tolist()}")
        try:
            validate_corners(v[quad], "corners")
            if classify(v[quad]) == "collinear3":
                raise GeometryError("three of its corners are collinear")
        except GeometryError as exc:
            raise GeometryError(f"quads: quad {k}: {exc}") from None
    return v, f


def _big_indices(quads, exc):
    """Index lists that numpy holds as Python objects (integers beyond int64, such as 10**30) as floats, so
    that the range check can name them; anything else keeps the validation error."""
    if isinstance(quads, (str, bytes)) or quads is None:
        raise TopologyError(str(exc)) from None
    try:
        f = np.array(quads, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise TopologyError(str(exc)) from None
    if not np.all(np.isfinite(f)):
        raise TopologyError(str(exc)) from None
    return f


def mesh_weights(vertices, quads):
    """Vertex weights for a C⁰ birational quad mesh, grown one quad at a time (§21.5).

    The first quad gets weights 1 at three corners and (21.6) for the fourth; every further quad (taken in
    breadth-first order over shared edges, preferring quads with the most known vertices) keeps its known
    weights, sets all but one unknown to 1 and solves the last by (21.6). A quad whose four weights are all
    known already must satisfy (21.6); otherwise :class:`TopologyError` names it. Returns ``(V,)``.
    """
    v, f = _validate_mesh(vertices, quads)
    nv, nf = v.shape[0], f.shape[0]
    w = np.full(nv, np.nan)
    done = np.zeros(nf, dtype=bool)
    edge_quads = {}
    for k, quad in enumerate(f):
        a, b, c, d = quad.tolist()
        for e in ((a, b), (b, d), (d, c), (c, a)):
            edge_quads.setdefault(frozenset(e), []).append(k)
    neighbours = [set() for _ in range(nf)]
    for ks in edge_quads.values():
        for k in ks:
            neighbours[k].update(x for x in ks if x != k)
    while not done.all():
        frontier = [k for k in range(nf) if not done[k] and any(done[n] for n in neighbours[k])]
        if not frontier:  # a new component
            frontier = [int(np.argmin(done))]
        known = [int(np.isfinite(w[f[k]]).sum()) for k in frontier]
        # the most known vertices, but fewer than four if any such quad exists
        order = sorted(range(len(frontier)), key=lambda i: (known[i] == 4, -known[i], frontier[i]))
        k = frontier[order[0]]
        quad = f[k]
        wq = w[quad]
        unknown = np.flatnonzero(np.isnan(wq))
        if unknown.size:
            corners = v[quad]
            free = default_free_corner(corners)
            if free not in unknown:
                free = int(unknown[-1])
            for i in unknown:
                if i != free:
                    wq[i] = 1.0
            try:
                wq = solve_weight(corners, wq, free)
            except GeometryError as exc:
                raise TopologyError(f"quads: quad {k}: {exc}") from None
            w[quad] = wq
        else:
            tr = local_turns(v[quad])[0]
            wn = _pow2_weights(wq)[0]
            lhs, rhs = wn[0] * wn[3] * tr[2] * tr[1], wn[2] * wn[1] * tr[0] * tr[3]
            if abs(lhs - rhs) > 1e3 * _EPS * max(abs(lhs), abs(rhs)):
                raise TopologyError(f"quads: quad {k} closes a cycle: its four vertex weights are fixed by its "
                                    f"neighbours and violate (21.6) ({lhs:.6g} vs {rhs:.6g}); no C0 vertex "
                                    f"weights exist for this growth order")
        done[k] = True
    return w


# ====================================================================== image warping (texture mapping)
def sample_texture(texture, u, v):
    """Bilinear samples of ``texture`` ``(H, W, C)`` at texture coordinates ``u`` (left to right) and ``v``
    (bottom to top) in [0, 1]; outside [0, 1] or NaN gives zeros (transparent). Returns ``(N, C)`` floats."""
    tex = _texture(texture)
    h, w = tex.shape[:2]
    u, v = as_array(u, "u", finite=False).ravel(), as_array(v, "v", finite=False).ravel()
    if u.shape != v.shape:
        raise DomainError(f"u, v: {u.size} and {v.size} values; give one v per u")
    check_budget(8 * (10 + 5 * tex.shape[2]) * u.size, MAX_BYTES, f"u, v: {u.size} samples")
    ok = (u >= 0) & (u <= 1) & (v >= 0) & (v <= 1)  # False for NaN
    x = np.where(ok, u, 0.0) * (w - 1)
    y = (1.0 - np.where(ok, v, 0.0)) * (h - 1)  # row 0 is the top of the image
    x0, y0 = np.minimum(np.floor(x).astype(int), w - 2 if w > 1 else 0), \
        np.minimum(np.floor(y).astype(int), h - 2 if h > 1 else 0)
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    out = (tex[y0, x0] * (1 - fx) * (1 - fy) + tex[y0, x1] * fx * (1 - fy)
           + tex[y1, x0] * (1 - fx) * fy + tex[y1, x1] * fx * fy)
    out[~ok] = 0.0
    return out


def _texture(texture):
    tex = as_array(texture, "texture")
    if tex.ndim != 3 or min(tex.shape) < 1:
        raise GeometryError(f"texture: must have shape (H, W, C), got {tex.shape}")
    check_budget(tex.nbytes, MAX_BYTES, "texture")
    return tex


def _raster(bbox, shape, channels=4):
    """Validated ``((x0, y0, x1, y1), (H, W))``; refuses a raster whose warp would need more than MAX_BYTES."""
    b = as_array(bbox, "bbox")
    if b.shape != (4,):
        raise GeometryError(f"bbox: must be (xmin, ymin, xmax, ymax), got shape {b.shape}")
    if not (b[2] > b[0] and b[3] > b[1]):
        raise GeometryError(f"bbox: needs xmin < xmax and ymin < ymax, got {b.tolist()}")
    if isinstance(shape, (str, bytes)) or np.ndim(shape) != 1 or len(shape) != 2:
        raise GeometryError(f"shape: must be (H, W), got {shape!r}")
    h, w = as_count(shape[0], "shape[0] (H)", 1), as_count(shape[1], "shape[1] (W)", 1)
    if max(h, w) > MAX_RASTER_SIDE:
        raise ResourceError(f"shape: {h} x {w} pixels; each side must be <= {MAX_RASTER_SIDE}")
    check_budget(warp_bytes((h, w), channels), MAX_BYTES, f"shape: a warp of {h} x {w} pixels")
    return tuple(float(x) for x in b), (h, w)


def warp_bytes(shape, channels=4):
    """Memory a warp of ``shape = (H, W)`` pixels and ``channels`` channels needs at its peak, in bytes:
    pixel centres (2 floats a pixel), the grids they are made of (2), (s, t) (2), the inverse's temporaries
    (about 8), and the sampler's indices, fractions and four weighted taps (about 8 + 5 C)."""
    h, w = (int(x) for x in shape)
    return h * w * 8 * (22 + 5 * int(channels))


def pixel_centres(bbox, shape):
    """World coordinates ``(H*W, 2)`` of the pixel centres of a raster ``shape = (H, W)`` covering
    ``bbox = (xmin, ymin, xmax, ymax)``, row 0 at the top."""
    (x0, y0, x1, y1), (h, w) = _raster(bbox, shape)
    xs = x0 + (np.arange(w) + 0.5) * (x1 - x0) / w
    ys = y1 - (np.arange(h) + 0.5) * (y1 - y0) / h
    gx, gy = np.meshgrid(xs, ys)
    return np.stack([gx.ravel(), gy.ravel()], axis=1)


def warp_image(quad, texture, bbox, shape):
    """Inverse-mapping image warp: every output pixel centre P goes to ``(s, t) = quad.inverse(P)`` by the
    rational linear inverse (21.8)-(21.11) and samples ``texture`` at ``(u, v) = (s, t)``; pixels outside the
    square's image (or on the singular line) stay transparent. Returns ``(H, W, C)`` floats."""
    if not isinstance(quad, BirationalQuad):
        raise GeometryError(f"quad: expected a BirationalQuad, got {type(quad).__name__}")
    tex = _texture(texture)
    bbox, shape = _raster(bbox, shape, tex.shape[2])
    st = quad.inverse(pixel_centres(bbox, shape))
    return sample_texture(tex, st[:, 0], st[:, 1]).reshape(shape[0], shape[1], tex.shape[2])


def warp_image_mesh(mesh, texture, bbox, shape, quad_uv):
    """The same warp for a :class:`QuadMesh`: point location plus the rational inverse per pixel; quad ``k``
    shows the texture rectangle ``quad_uv[k] = ((u0, v0), (u1, v1))``, ``u = u0 + s (u1 - u0)``."""
    if not isinstance(mesh, QuadMesh):
        raise GeometryError(f"mesh: expected a QuadMesh, got {type(mesh).__name__}")
    tex = _texture(texture)
    bbox, shape = _raster(bbox, shape, tex.shape[2])
    uv = as_array(quad_uv, "quad_uv")
    if uv.shape != (len(mesh.maps), 2, 2):
        raise GeometryError(f"quad_uv: must have shape ({len(mesh.maps)}, 2, 2), got {uv.shape}")
    k, st = mesh.inverse(pixel_centres(bbox, shape))
    inside = k >= 0
    u = np.full(k.shape, np.nan)
    v = np.full(k.shape, np.nan)
    kk = k[inside]
    u[inside] = uv[kk, 0, 0] + st[inside, 0] * (uv[kk, 1, 0] - uv[kk, 0, 0])
    v[inside] = uv[kk, 0, 1] + st[inside, 1] * (uv[kk, 1, 1] - uv[kk, 0, 1])
    return sample_texture(tex, u, v).reshape(shape[0], shape[1], tex.shape[2])

"""One birational quad (seed §21.1-§21.3): the predicates of four corners (turns, kind, rho), the weight solved
by (21.6), and :class:`BirationalQuad` with its forward map (21.2) and rational linear inverse (21.8)-(21.11).

The notation (turns ``T``, the edge-line functions ``L0, L1, M0, M1``) is the package's, :mod:`cagd_wb.core.quadmap`.
``parameter_pairs`` and ``point_rows`` are the argument checks that the package's other modules share.
"""
import math

import numpy as np

from cagd_wb.core.bezier_surface import BezierSurface
from cagd_wb.core.validate import MAX_BYTES, as_array, as_count, as_real, check_budget
from cagd_wb.errors import DomainError, GeometryError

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
#: Points per block of :meth:`BirationalQuad.inverse`: a block's work arrays (about 12 floats a point) stay in
#: the processor's cache, where one numpy pass over all points would stream each temporary through memory.
INVERSE_BLOCK = 16384

#: Most points one isoparameter line is sampled at (:meth:`BirationalQuad.s_isoline`).
MAX_ISOLINE_POINTS = 10 ** 6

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


def pow2_weights(w):
    """Weights scaled by a power of two, as every computation of the package uses them: ``(w / 2**k, 2**k)``
    with ``max |w / 2**k|`` in [0.5, 1): exact, and the same map (21.2)."""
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


def parameter_pairs(s, t):
    """``(s, t)`` as two flat float arrays of one length (broadcast), refusing non-finite values and a pair
    count beyond the memory budget; messages name ``s`` and ``t``."""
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


def point_rows(points, name="points"):
    """Points as an ``(N, 2)`` float array (a single point, or ``(N, 3)`` with z ignored, accepted), within the
    memory budget of an inverse; non-finite points are kept (the inverse flags them)."""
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

    __slots__ = ("_q", "_w", "_c", "_h", "_ql", "_wn", "_tr", "_wk", "_kind", "_inv", "_sing", "_pairs",
                 "_rows")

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
        wn, wk = pow2_weights(w)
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
        # N_s, N_t, D_s, D_t as rows (4, 1) on world offsets P - c: the x and y coefficients divided by h, which
        # is exact (a power of two), so that (P - c) (a / h) rounds as ((P - c) / h) a does
        self._rows = (self._inv[0, :4, None] / self._h, self._inv[1, :4, None] / self._h, self._inv[2, :4, None])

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
    def _local_homogeneous(self, s, t):
        """``(H, W)`` of (21.2) on local corners and normalised weights: ``H`` ``(N, 2)``, ``W`` ``(N,)``."""
        su, tu = 1.0 - s, 1.0 - t
        b = np.stack([su * tu, s * tu, su * t, s * t], axis=1) * self._wn
        return b @ self._ql, b.sum(axis=1)

    def forward_homogeneous(self, s, t):
        """Homogeneous ``(w x, w y, w)`` of (21.2) with the given weights, shape ``(N, 3)``, in coordinates
        relative to :attr:`centre` (add ``w * centre`` for world coordinates; :meth:`forward` does)."""
        s, t = parameter_pairs(s, t)
        hl, wl = self._local_homogeneous(s, t)
        k = self._wk
        return np.hstack([hl * (self._h * k), (wl * k)[:, None]])

    def forward(self, s, t):
        """``Point(Q(s, t))`` of (21.2), shape ``(N, 2)``. NaN at the blow-up point, inf on ``W = 0``.
        Evaluated on the local corners and normalised weights, then ``c + h x`` (``h x`` exact)."""
        s, t = parameter_pairs(s, t)
        hl, wl = self._local_homogeneous(s, t)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            return (hl / wl[:, None]) * self._h + self._c

    def jacobian(self, s, t):
        """``dQ/d(s, t)`` of (21.2), shape ``(N, 2, 2)`` with ``[:, :, 0] = dQ/ds``, by the quotient rule."""
        s, t = parameter_pairs(s, t)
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
    def inverse(self, points, return_singular=False):
        """``(s, t)`` of each point, shape ``(N, 2)``, by the rational linear inversion equations (21.8)-(21.11)
        (the valid pair chosen as in Fig. 21.3). Points on the singular line (§21.3) have no unique pre-image:
        they get NaN and, with ``return_singular=True``, a True flag in the returned mask ``(st, mask)``.
        A non-finite point gives NaN (and is flagged). Points mapped to a parameter at infinity give ``±inf``.

        The points go in blocks of :data:`INVERSE_BLOCK` (:meth:`_inverse_block`): the same arithmetic, but each
        block's temporaries stay in the cache. The result is the transpose of a ``(2, N)`` array (s and t each
        contiguous), so that no interleaved copy is made."""
        p = point_rows(points)
        n = p.shape[0]
        out = np.empty((2, n))
        mask = np.zeros(n, dtype=bool)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            for lo in range(0, n, INVERSE_BLOCK):
                hi = min(lo + INVERSE_BLOCK, n)
                self._inverse_block(p[lo:hi], out[:, lo:hi], mask[lo:hi])
        st = out.T
        if return_singular:
            return st, mask
        return st

    def _inverse_block(self, p, st_rows, mask):
        """(21.8)-(21.11) on the points ``p`` of one block, into ``st_rows`` (``(2, n)``: s, t) and ``mask``."""
        # offsets from the local frame's centre as rows (2, n): one rounding each; the coefficients carry the exact
        # 1 / h. Rows and (4, 1) coefficient columns: numpy broadcasting over a length-2 last axis is several
        # times slower than whole-row operations.
        d = np.subtract(p.T, self._c[:, None], out=np.empty((2, p.shape[0])))
        dx, dy = d
        ax, ay, ak = self._rows
        f = ax * dx  # rows N_s, N_t, D_s, D_t
        f += ay * dy
        f += ak
        np.divide(f[:2], f[2:], out=st_rows)
        if not self._clear_of_singular_line(d.min(axis=1), d.max(axis=1)):
            self._flag_singular(dx / self._h, dy / self._h, st_rows.T, mask)

    def _clear_of_singular_line(self, lo, hi):
        """True when no point whose offsets from the centre lie in the box ``lo..hi`` (``(2,)`` each) can be flagged
        by :meth:`_flag_singular`: the singular line's function is affine, so on the box of the local points it
        lies between its values at the box's corners. Those must share a sign and exceed twice the flagging
        threshold of the farthest point (twice: the rounding of these few terms, and of each point's, stays below
        a quarter of it)."""
        h = self._h
        x0, y0, x1, y1 = float(lo[0]) / h, float(lo[1]) / h, float(hi[0]) / h, float(hi[1]) / h
        if not math.isfinite(x0 + x1 + y0 + y1):
            return False  # a non-finite point: the per-point test decides
        gx, gy, gc = (float(x) for x in self._inv[:, 4])
        far = max(-x0, x1, -y0, y1)
        thr = 2.0 * SINGULAR_ULPS * _EPS * (abs(gc) + (abs(gx) + abs(gy)) * far)
        g = [gx * x + gy * y + gc for x in (x0, x1) for y in (y0, y1)]
        return min(g) > thr or max(g) < -thr

    def _flag_singular(self, dx, dy, st, mask):
        """Flag (and set to NaN) the points whose local offsets ``dx, dy`` lie on the singular line to rounding:
        ``|g| <= SINGULAR_ULPS eps (|gc| + |gx dx| + |gy dy|)`` for its function ``g = gx dx + gy dy + gc``;
        a coarse test with the largest offset first, refined only on the few candidates."""
        m = self._inv
        g = dx * m[0, 4]
        g += dy * m[1, 4]
        g += m[2, 4]
        g = np.abs(g)
        lx, ly, lc = abs(m[0, 4]), abs(m[1, 4]), abs(m[2, 4])
        r = max(np.abs(dx).max(), np.abs(dy).max()) if dx.size else 0.0
        cand = ~(g > SINGULAR_ULPS * _EPS * (lc + (lx + ly) * r))  # non-finite points are candidates too
        if not cand.any():
            return
        idx = np.flatnonzero(cand)
        fine = SINGULAR_ULPS * _EPS * (lc + lx * np.abs(dx[idx]) + ly * np.abs(dy[idx]))
        hit = ~(g[idx] > fine) | ~np.isfinite(dx[idx] + dy[idx])
        mask[idx[hit]] = True
        st[idx[hit]] = np.nan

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

"""C⁰ meshes of birational quads (seed §21.5): one weight per vertex so that every quad satisfies (21.6) and
shared edges have one rational parametrisation.

- ``mesh_weights(vertices, quads)``: the weights, grown one quad at a time over shared edges.
- ``QuadMesh(vertices, quads, weights=None)``: the piecewise map, ``forward`` per quad and ``inverse`` with
  point location.
"""
import numpy as np

from cagd_wb.core.quadmap.quad import (
    BirationalQuad,
    classify,
    default_free_corner,
    local_turns,
    parameter_pairs,
    point_rows,
    pow2_weights,
    solve_weight,
    validate_corners,
)
from cagd_wb.core.validate import as_array, as_points, as_tolerance
from cagd_wb.errors import DomainError, GeometryError, ResourceError, ToleranceError, TopologyError

#: Most quads of a :class:`QuadMesh`: mesh_weights grows it one quad at a time (quadratic in Python) and
#: the inverse locates points quad by quad; 1000 quads take a few seconds. Vertices: at most 4 per quad.
MAX_MESH_QUADS = 1000

EPS = np.finfo(float).eps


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
        s, t = parameter_pairs(s, t)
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
        p = point_rows(points)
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
            wn = pow2_weights(wq)[0]
            lhs, rhs = wn[0] * wn[3] * tr[2] * tr[1], wn[2] * wn[1] * tr[0] * tr[3]
            if abs(lhs - rhs) > 1e3 * EPS * max(abs(lhs), abs(rhs)):
                raise TopologyError(f"quads: quad {k} closes a cycle: its four vertex weights are fixed by its "
                                    f"neighbours and violate (21.6) ({lhs:.6g} vs {rhs:.6g}); no C0 vertex "
                                    f"weights exist for this growth order")
        done[k] = True
    return w

"""Polynomial interpolation (seed ch. 10; seed 002 "Lagrange interpolation").

- :func:`undetermined_coefficients` (§10.1): the degree-n polynomial through n+1 points at given parameters,
  in power form or as Bézier control points; :func:`solve_conditions` (§10.7) takes any mix of point,
  derivative and directional conditions (points with normals, Hermite).
- :func:`lagrange_basis`, :func:`lagrange` (§10.2): ``L_i^n(t) = prod_(j != i) (t - t_j) / (t_i - t_j)``.
- :func:`divided_differences`, :func:`newton_evaluate`, :func:`extend_table` (§10.3): Newton form and the
  seed's evaluation by extending the divided difference table.
- :func:`neville` (§10.4): Aitken's lemma, the whole triangle of intermediate points.
- :func:`error_bound`, :func:`node_polynomial_max`, :func:`chebyshev_nodes` (§10.6, (10.1), (10.5), (10.6));
  :func:`segments_for_tolerance` ((10.2)-(10.4)): line segments (or bisections) for a Bézier curve within eps.
- :func:`hermite` (§10.7): the cubic Hermite curve as a :class:`BezierCurve`;
  :func:`points_and_normals`: a planar curve through points, perpendicular to given normals there.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.validate import as_array, as_count, as_degree, as_points, as_real, as_tolerance
from cagd_wb.errors import DegreeError, GeometryError


def _params(params, count, name="params"):
    t = as_array(params, name, ndim=1)
    if t.size != count:
        raise GeometryError(f"{name}: expected {count} parameters (one a point), got {t.size}")
    order = np.argsort(t, kind="stable")
    same = np.flatnonzero(np.diff(t[order]) == 0)
    if same.size:
        i, j = sorted((int(order[same[0]]), int(order[same[0] + 1])))
        raise GeometryError(f"{name}: parameters {i} and {j} are equal ({t[i]:g}); interpolation needs distinct ones")
    return t


def _points(points, min_rows=1):
    q = as_points(points, "points", min_rows=min_rows)
    return q


# --- §10.1 undetermined coefficients ----------------------------------------------------------------
def undetermined_coefficients(points, params, basis="power"):
    """The polynomial of degree n through the n+1 points at ``params`` (§10.1).

    ``basis="power"``: coefficients ``a_0..a_n`` (rows) of ``a_0 + a_1 t + ... + a_n t^n``;
    ``basis="bernstein"``: the Bézier control points on ``[min t, max t]`` (returned as a :class:`BezierCurve`).
    """
    q = _points(points)
    t = _params(params, q.shape[0])
    n = q.shape[0] - 1
    if basis == "power":
        m = np.vander(t, n + 1, increasing=True)
        return np.linalg.solve(m, q)
    if basis == "bernstein":
        a, b = float(t.min()), float(t.max())
        if n == 0:
            raise DegreeError("points: a Bézier curve needs at least 2 points")
        m = bn.basis(n, (t - a) / (b - a))
        return BezierCurve(np.linalg.solve(m, q), interval=(a, b))
    raise GeometryError(f"basis: must be 'power' or 'bernstein', got {basis!r}")


def solve_conditions(degree, conditions, interval=(0.0, 1.0)):
    """The Bézier curve of ``degree`` on ``interval`` meeting linear conditions (§10.7, undetermined coefficients).

    Each condition is ``(t, k, value)``: ``P^(k)(t) = value`` (a point for k = 0, a tangent for k = 1), or
    ``(t, k, value, direction)``: ``direction . P^(k)(t) = value`` (a scalar; e.g. ``N . P'(t) = 0`` for a
    normal). The scalar equations must determine the control points: as many independent equations as
    unknowns, else :class:`GeometryError` says how many are missing or which are inconsistent.
    """
    n = as_degree(degree, "degree", minimum=1)
    a, b = (as_real(x, "interval") for x in interval)
    if not b > a:
        raise GeometryError(f"interval: must have a < b, got ({a:g}, {b:g})")
    conds = list(conditions)
    if not conds:
        raise GeometryError("conditions: none given")
    dim = None
    for c in conds:
        if len(c) == 3:
            dim = np.atleast_1d(np.asarray(c[2], dtype=float)).size
            break
        if len(c) == 4:
            dim = np.atleast_1d(np.asarray(c[3], dtype=float)).size
            break
    rows, rhs = [], []
    for idx, c in enumerate(conds):
        if len(c) not in (3, 4):
            raise GeometryError(f"conditions: condition {idx} must be (t, k, value) or (t, k, value, direction)")
        t = as_real(c[0], f"conditions[{idx}] t")
        k = as_count(c[1], f"conditions[{idx}] k", maximum=n, error=DegreeError)
        # d^k/dt^k of B_i^n((t - a)/(b - a)): the Bernstein derivative times (b - a)^-k.
        basis = bn.basis_derivatives(n, np.array([(t - a) / (b - a)]), k)[0] / (b - a) ** k if k else \
            bn.basis(n, np.array([(t - a) / (b - a)]))[0]
        if len(c) == 3:
            v = as_array(c[2], f"conditions[{idx}] value", ndim=1)
            if v.size != dim:
                raise GeometryError(f"conditions[{idx}] value: expected {dim} coordinates, got {v.size}")
            for d in range(dim):
                row = np.zeros((n + 1) * dim)
                row[d::dim] = basis
                rows.append(row)
                rhs.append(v[d])
        else:
            direction = as_array(c[3], f"conditions[{idx}] direction", ndim=1)
            if direction.size != dim:
                raise GeometryError(f"conditions[{idx}] direction: expected {dim} coordinates, got {direction.size}")
            rows.append(np.kron(basis, direction))
            rhs.append(as_real(c[2], f"conditions[{idx}] value"))
    m, r = np.array(rows), np.array(rhs)
    unknowns = (n + 1) * dim
    rank = np.linalg.matrix_rank(m)
    if rank < unknowns:
        raise GeometryError(f"conditions: they fix {rank} of the {unknowns} coordinates of a degree-{n} curve; "
                            f"add {unknowns - rank} independent scalar conditions or lower the degree")
    x, *_ = np.linalg.lstsq(m, r, rcond=None)
    res = np.abs(m @ x - r)
    scale = 1.0 + np.abs(r).max()
    if res.max() > 1e-9 * scale * np.linalg.cond(m):
        raise GeometryError(f"conditions: inconsistent (condition {int(np.argmax(res))} of the scalar "
                            f"equations misses by {res.max():.3g})")
    return BezierCurve(x.reshape(n + 1, dim), interval=(a, b))


# --- §10.2 Lagrange -------------------------------------------------------------------------------
def lagrange_basis(params, t):
    """``L_i^n(t)`` (§10.2) for all i at the parameters t: shape ``(len(t), n+1)``; the rows sum to 1."""
    nodes = _params(params, np.size(params))
    t = np.atleast_1d(as_array(t, "t"))
    diff = t[:, None] - nodes[None, :]                              # (m, n+1)
    denom = np.array([np.prod(np.delete(nodes[i] - nodes, i)) for i in range(nodes.size)])
    out = np.empty((t.size, nodes.size))
    for i in range(nodes.size):
        out[:, i] = np.prod(np.delete(diff, i, axis=1), axis=1) / denom[i]
    return out


def lagrange(points, params, t):
    """``P(t) = sum L_i^n(t) P_i`` (§10.2): the interpolating curve's points at t."""
    q = _points(points)
    _params(params, q.shape[0])
    return lagrange_basis(params, t) @ q


def lagrange_power_coefficients(params):
    """Power coefficients of every ``L_i^n`` (row i: constant term first), as in seed 002's worked example."""
    nodes = _params(params, np.size(params))
    out = []
    for i in range(nodes.size):
        others = np.delete(nodes, i)
        poly = np.poly(others)[::-1] / np.prod(nodes[i] - others)   # increasing powers
        out.append(poly)
    return np.array(out)


# --- §10.3 Newton ---------------------------------------------------------------------------------
def divided_differences(params, values):
    """The divided difference table (§10.3): ``table[k][i] = f_(i..i+k)``; the Newton coefficients are
    ``a_k = table[k][0]``."""
    q = _points(values)
    t = _params(params, q.shape[0])
    table = [q.copy()]
    for k in range(1, q.shape[0]):
        prev = table[-1]
        table.append((prev[1:] - prev[:-1]) / (t[k:] - t[:-k])[:, None])
    return table


def newton_coefficients(params, values):
    """``a_0..a_n`` of ``p(t) = a_0 + a_1 (t - t_0) + ... + a_n (t - t_0)...(t - t_(n-1))``."""
    return np.array([row[0] for row in divided_differences(params, values)])


def newton_evaluate(params, coefficients, t):
    """Nested evaluation of the Newton form (O(n) a point, §10.5)."""
    nodes = as_array(params, "params", ndim=1)
    a = np.asarray(coefficients, dtype=float)
    t = np.atleast_1d(as_array(t, "t"))
    out = np.repeat(a[-1][None], t.size, axis=0)
    for k in range(a.shape[0] - 2, -1, -1):
        out = a[k] + (t - nodes[k])[:, None] * out
    return out


def extend_table(params, values, tau):
    """The seed's evaluation by a new row of the divided difference table (§10.3, second example).

    With the n-th differences constant, the new row's entries are found from the top down: returns
    ``[c_0, ..., c_(n-1)]`` with ``c_(n-1) = P(tau)``.
    """
    table = divided_differences(params, values)
    t = np.asarray(params, dtype=float)
    n = len(table) - 1
    tau = as_real(tau, "tau")
    last = [table[k][-1] for k in range(n + 1)]                     # f_(n-k..n)
    c = last[n]
    out = []
    for k in range(n - 1, -1, -1):
        c = last[k] + (tau - t[n - k]) * c
        out.append(c)
    return out


# --- §10.4 Neville --------------------------------------------------------------------------------
def neville(points, params, tau):
    """Neville's scheme (§10.4, Aitken's lemma): the triangle of points ``p_(i..k)(tau)``, last row = P(tau).

    Returns a list of levels: level 0 the points, level r the ``p_(i..i+r)(tau)``.
    """
    q = _points(points)
    t = _params(params, q.shape[0])
    tau = as_real(tau, "tau")
    levels = [q.copy()]
    for r in range(1, q.shape[0]):
        p = levels[-1]
        lo, hi = t[:-r], t[r:]
        levels.append(((hi - tau)[:, None] * p[:-1] - (lo - tau)[:, None] * p[1:]) / (hi - lo)[:, None])
    return levels


# --- §10.6 error bounds, Chebyshev ----------------------------------------------------------------
def node_polynomial(nodes, x):
    """``(x - x_0)(x - x_1)...(x - x_n)``."""
    x = np.atleast_1d(np.asarray(x, dtype=float))
    return np.prod(x[:, None] - np.asarray(nodes, dtype=float)[None, :], axis=1)


def error_bound(derivative_bound, nodes, x):
    """(10.1): ``|f(x) - p(x)| <= max|f^(n+1)| / (n+1)! * |prod (x - x_i)|`` for n+1 nodes."""
    m = as_real(derivative_bound, "derivative_bound", lo=0.0)
    nodes = np.asarray(nodes, dtype=float)
    return m / math.factorial(nodes.size) * np.abs(node_polynomial(nodes, x))


def chebyshev_nodes(count, a=0.0, b=1.0):
    """(10.6): ``x_i = (a+b)/2 + (b-a)/2 cos((2i+1) pi / (2 count))``, i = 0..count-1, ascending.

    They minimize ``max |prod (x - x_i)|`` on [a, b], to ``2 ((b - a)/4)^count`` (:func:`node_polynomial_max`).
    """
    count = as_count(count, "count", minimum=1)
    i = np.arange(count)
    return np.sort(0.5 * (a + b) + 0.5 * (b - a) * np.cos((2 * i + 1) * np.pi / (2 * count)))


def node_polynomial_max(count, a=0.0, b=1.0):
    """The Chebyshev nodes' ``max |prod (x - x_i)|`` on [a, b]: ``2 ((b - a) / 4)^count`` (§10.6.1)."""
    return 2.0 * ((b - a) / 4.0) ** as_count(count, "count", minimum=1)


def second_derivative_bounds(curve):
    """(10.2)-(10.3): ``L = n (n-1) max |P_(i+2) - 2 P_(i+1) + P_i|`` per coordinate (polynomial Bézier)."""
    if not isinstance(curve, BezierCurve) or curve.is_rational:
        raise GeometryError("curve: the bounds (10.2)-(10.3) are for polynomial Bézier curves")
    p = curve.points
    n = p.shape[0] - 1
    if n < 2:
        return np.zeros(p.shape[1])
    a, b = curve.interval
    return n * (n - 1) * np.abs(p[2:] - 2 * p[1:-1] + p[:-2]).max(axis=0) / (b - a) ** 2


def segments_for_tolerance(curve, eps):
    """``(m, r)``: line segments (uniform in t) and bisection depth keeping a Bézier curve within eps (10.4).

    ``m >= sqrt(|L| / (8 eps))`` with L from (10.2)-(10.3) on the parameter interval scaled to [0, 1].
    """
    eps = as_tolerance(eps, "eps")
    a, b = curve.interval
    ell = float(np.linalg.norm(second_derivative_bounds(curve))) * (b - a) ** 2
    m = max(1, math.ceil(math.sqrt(ell / (8 * eps))))
    r = max(0, math.ceil(math.log2(m))) if m > 1 else 0
    return m, r


# --- §10.7 Hermite, points with normals -------------------------------------------------------------
def hermite(p0, p1, d0, d1, interval=(0.0, 1.0)):
    """The cubic Hermite curve (§10.7): ``P(0)``, ``P(1)``, ``P'(0)``, ``P'(1)``, as a Bézier curve.

    On [0, 1] its points are ``P0, P0 + D0/3, P1 - D1/3, P1``; on another interval the tangents (with
    respect to t) are scaled by its length.
    """
    q = as_points([p0, p1], "points")
    d = as_points([d0, d1], "tangents", dim=q.shape[1])
    a, b = (as_real(x, "interval") for x in interval)
    h = (b - a) / 3.0
    return BezierCurve(np.array([q[0], q[0] + h * d[0], q[1] - h * d[1], q[1]]), interval=(a, b))


def hermite_basis(t):
    """The cubic Hermite blending functions ``(2t^3-3t^2+1, -2t^3+3t^2, t^3-2t^2+t, t^3-t^2)`` (§10.7)."""
    t = np.atleast_1d(as_array(t, "t"))
    return np.stack([2 * t ** 3 - 3 * t ** 2 + 1, -2 * t ** 3 + 3 * t ** 2, t ** 3 - 2 * t ** 2 + t, t ** 3 - t ** 2],
                    axis=1)


def points_and_normals(points, normals, params=None, degree=None):
    """A planar Bézier curve through the points whose normal at each is the given one (§10.7).

    Conditions ``P(t_i) = Q_i`` and ``N_i . P'(t_i) = 0``: 3 scalar equations a point, so degree
    ``ceil(3 k / 2) - 1`` for k points by default; an odd count leaves one coordinate free, fixed by asking
    also ``T_i . P'(t_i) = |Q_k - Q_0|`` at the first point (a tangent length, with ``T`` the normal turned
    by -90 degrees, so that the curve runs with the normal on its left). ``params`` default to chord length.
    """
    q = as_points(points, "points", min_rows=2, dim=2)
    nrm = as_points(normals, "normals", min_rows=q.shape[0], dim=2)
    if nrm.shape[0] != q.shape[0]:
        raise GeometryError(f"normals: expected {q.shape[0]} (one a point), got {nrm.shape[0]}")
    zero = np.flatnonzero(np.linalg.norm(nrm, axis=1) == 0)
    if zero.size:
        raise GeometryError(f"normals: normal {int(zero[0])} is the zero vector")
    k = q.shape[0]
    if params is None:
        chord = np.linalg.norm(np.diff(q, axis=0), axis=1)
        if np.any(chord == 0):
            i = int(np.flatnonzero(chord == 0)[0]) + 1
            raise GeometryError(f"points: point {i} repeats point {i - 1} (zero chord)")
        t = np.concatenate([[0.0], np.cumsum(chord)]) / chord.sum()
    else:
        t = _params(params, k)
    n = math.ceil(3 * k / 2) - 1 if degree is None else as_degree(degree, "degree", minimum=1)
    conds = [(ti, 0, qi) for ti, qi in zip(t, q)] + [(ti, 1, 0.0, ni) for ti, ni in zip(t, nrm)]
    if 2 * (n + 1) > 3 * k:
        tangent = np.array([nrm[0, 1], -nrm[0, 0]]) / np.linalg.norm(nrm[0])
        conds.append((t[0], 1, float(np.linalg.norm(q[-1] - q[0])) * (t.max() - t.min()) ** -1, tangent))
    return solve_conditions(n, conds, (float(t.min()), float(t.max())))

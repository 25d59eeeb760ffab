"""Polynomial interpolation (seed ch. 10, seed 002): the seed's worked examples are the tests."""
import numpy as np
import pytest

from cagd_wb.core import interpolate as ip
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.errors import DegreeError, GeometryError, ToleranceError

EPS = np.finfo(float).eps
# §10.1 / §10.2 example: four points at t = 0, 1/4, 3/4, 1.
Q = np.array([[0.0, 0.0], [2.0, 2.0], [0.0, 3.0], [2.0, 4.0]])
T = np.array([0.0, 0.25, 0.75, 1.0])
# §10.3 / §10.4 example: t = 0, 1, 3, 4.
QN = np.array([[0.0, 0.0], [3.0, 3.0], [5.0, 3.0], [7.0, 0.0]])
TN = np.array([0.0, 1.0, 3.0, 4.0])
# Solving a 4 x 4 system with entries <= 64/27 and values <= 4: a few dozen roundings of numbers <= 50.
TOL = 64 * EPS * 50


def test_undetermined_coefficients_power_basis_10_1():
    a = ip.undetermined_coefficients(Q, T, "power")
    assert np.allclose(a[:, 0], [0, 18, -48, 32], rtol=0, atol=TOL)
    assert np.allclose(a[:, 1], [0, 12, -56 / 3, 32 / 3], rtol=0, atol=TOL)


def test_undetermined_coefficients_bernstein_10_1():
    c = ip.undetermined_coefficients(Q, T, "bernstein")
    assert np.allclose(c.points[:, 0], [0, 6, -4, 2], rtol=0, atol=TOL)
    assert np.allclose(c.points[:, 1], [0, 4, 16 / 9, 4], rtol=0, atol=TOL)


def test_lagrange_basis_10_2_and_same_curve():
    t = np.linspace(0, 1, 9)
    b = ip.lagrange_basis(T, t)
    expect = np.stack([-16 / 3 * (t - .25) * (t - .75) * (t - 1), 32 / 3 * t * (t - .75) * (t - 1),
                       -32 / 3 * t * (t - .25) * (t - 1), 16 / 3 * t * (t - .25) * (t - .75)], axis=1)
    assert np.allclose(b, expect, rtol=0, atol=8 * EPS * 10)
    a = ip.undetermined_coefficients(Q, T, "power")
    power = np.vander(t, 4, increasing=True) @ a
    assert np.allclose(ip.lagrange(Q, T, t), power, rtol=0, atol=TOL)


def test_seed_002_uniform_lagrange_basis():
    c = ip.lagrange_power_coefficients([0, 1, 2, 3])
    expect = np.array([[1, -11 / 6, 1, -1 / 6], [0, 3, -5 / 2, 1 / 2],
                       [0, -3 / 2, 2, -1 / 2], [0, 1 / 3, -1 / 2, 1 / 6]])
    assert np.allclose(c, expect, rtol=0, atol=16 * EPS * 6)
    # A partition of unity: the columns sum to 1 + 0 t + 0 t^2 + 0 t^3 (affine invariance).
    assert np.allclose(c.sum(axis=0), [1, 0, 0, 0], rtol=0, atol=16 * EPS * 6)
    pts = np.array([[1, 1], [2, 3], [4, -1], [4.6, 1.5]])
    assert np.allclose(ip.lagrange(pts, [0, 1, 2, 3], [0, 1, 2, 3]), pts, rtol=0, atol=16 * EPS * 6)


def test_newton_10_3():
    a = ip.newton_coefficients(TN, QN)
    assert np.allclose(a, [[0, 0], [3, 3], [-2 / 3, -1], [1 / 4, 0]], rtol=0, atol=TOL)
    assert np.allclose(ip.newton_evaluate(TN, a, 2.0), [[25 / 6, 4]], rtol=0, atol=TOL)


def test_newton_extended_table_10_3():
    c = ip.extend_table(TN, QN, 2.0)
    assert np.allclose(c, [[7 / 12, -1], [17 / 12, -2], [25 / 6, 4]], rtol=0, atol=TOL)


def test_neville_10_4():
    lv = ip.neville(QN, TN, 2.0)
    assert np.allclose(lv[1], [[6, 6], [4, 3], [3, 6]], rtol=0, atol=TOL)
    assert np.allclose(lv[2], [[14 / 3, 4], [11 / 3, 4]], rtol=0, atol=TOL)
    assert np.allclose(lv[3], [[25 / 6, 4]], rtol=0, atol=TOL)


def test_error_bound_10_1_holds_for_sin():
    nodes = ip.chebyshev_nodes(6, 0.0, 2.0)
    x = np.linspace(0, 2, 401)
    p = ip.lagrange(np.sin(nodes)[:, None], nodes, x)[:, 0]
    bound = ip.error_bound(1.0, nodes, x)      # |sin^(6)| <= 1
    assert np.all(np.abs(np.sin(x) - p) <= bound + 32 * EPS)


@pytest.mark.parametrize("count", [4, 10, 20])
def test_chebyshev_nodes_minimize_the_node_polynomial_10_6(count):
    x = np.linspace(0, 1, 20001)
    cheb = np.abs(ip.node_polynomial(ip.chebyshev_nodes(count), x)).max()
    uniform = np.abs(ip.node_polynomial(np.linspace(0, 1, count), x)).max()
    assert cheb <= ip.node_polynomial_max(count) * (1 + 1e-12)
    assert cheb >= ip.node_polynomial_max(count) * (1 - 1e-6)   # the max is attained at the extrema of T_n
    assert cheb < uniform


def test_segments_for_tolerance_10_4():
    c = BezierCurve([[0, 0], [1, 3], [3, -2], [4, 1]])
    for eps in (1e-1, 1e-3):
        m, r = ip.segments_for_tolerance(c, eps)
        t = np.linspace(0, 1, m + 1)
        knots = c.evaluate(t)
        s = np.linspace(0, 1, 20 * m + 1)
        seg = np.minimum((s * m).astype(int), m - 1)
        lam = s * m - seg
        chord = (1 - lam)[:, None] * knots[seg] + lam[:, None] * knots[seg + 1]
        assert np.linalg.norm(c.evaluate(s) - chord, axis=1).max() <= eps
        assert 2 ** r >= m


def test_hermite_10_7():
    p0, p1, d0, d1 = np.array([0, 0.0]), np.array([3, 1.0]), np.array([1, 2.0]), np.array([2, -1.0])
    c = ip.hermite(p0, p1, d0, d1)
    t = np.linspace(0, 1, 11)
    h = ip.hermite_basis(t)
    expect = h[:, :1] * p0 + h[:, 1:2] * p1 + h[:, 2:3] * d0 + h[:, 3:4] * d1
    assert np.allclose(c.evaluate(t), expect, rtol=0, atol=16 * EPS * 4)
    assert np.allclose(c.derivative(np.array([0.0, 1.0])), [d0, d1], rtol=0, atol=16 * EPS * 4)


def test_solve_conditions_points_and_slopes_10_7():
    """P(t1), P(t2), P'(t3), P'(t4) determine a cubic."""
    conds = [(0.0, 0, [0, 0]), (1.0, 0, [2, 1]), (0.3, 1, [1, 1]), (0.8, 1, [1, -2])]
    c = ip.solve_conditions(3, conds)
    assert np.allclose(c.evaluate(np.array([0.0, 1.0])), [[0, 0], [2, 1]], rtol=0, atol=1e-13)
    assert np.allclose(c.derivative(np.array([0.3, 0.8])), [[1, 1], [1, -2]], rtol=0, atol=1e-12)


def test_points_and_normals():
    q = np.array([[0, 0], [1, 0.5], [2, 0.2], [3, 1.0]])
    nrm = np.array([[-0.3, 1], [0, 1], [0.2, 1], [-0.5, 1]])
    c = ip.points_and_normals(q, nrm)
    chord = np.linalg.norm(np.diff(q, axis=0), axis=1)
    t = np.concatenate([[0], np.cumsum(chord)]) / chord.sum()
    assert np.allclose(c.evaluate(t), q, rtol=0, atol=1e-10)
    d = c.derivative(t)
    assert np.abs(np.einsum("ij,ij->i", d, nrm)).max() <= 1e-9


def test_bad_input():
    with pytest.raises(GeometryError, match="params: parameters 1 and 2 are equal"):
        ip.lagrange(Q, [0, 0.5, 0.5, 1], 0.3)
    with pytest.raises(GeometryError, match="params: expected 4 parameters"):
        ip.neville(Q, [0, 1], 0.5)
    with pytest.raises(GeometryError, match="points: non-finite coordinate at row 1"):
        ip.undetermined_coefficients([[0, 0], [np.nan, 1]], [0, 1])
    with pytest.raises(GeometryError, match="conditions: they fix 6 of the 8"):
        ip.solve_conditions(3, [(0.0, 0, [0, 0]), (1.0, 0, [2, 1]), (0.5, 0, [1, 1])])
    with pytest.raises(DegreeError, match=r"conditions\[0\] k"):
        ip.solve_conditions(2, [(0.0, 3, [0, 0])])
    with pytest.raises(ToleranceError, match="eps"):
        ip.segments_for_tolerance(BezierCurve([[0, 0], [1, 1]]), 0)
    with pytest.raises(GeometryError, match="normals: normal 1 is the zero vector"):
        ip.points_and_normals([[0, 0], [1, 1]], [[0, 1], [0, 0]])

"""Bernstein-basis algorithms (seed ch. 2, 3, 4, 9.3) against their definitions."""
import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from cagd_wb.core import bernstein as bn
from cagd_wb.errors import DegreeError, GeometryError
from strategies import params, points


def _trapezoid(y, x):
    """The trapezoid rule (np.trapz is deprecated in numpy 2, np.trapezoid missing in numpy 1.24)."""
    return np.sum((y[1:] + y[:-1]) * np.diff(x)) / 2


@given(st.integers(0, 20), st.lists(params, min_size=1, max_size=20))
def test_partition_of_unity_and_nonnegative(n, ts):
    b = bn.basis(n, ts)
    assert np.allclose(b.sum(axis=1), 1.0, atol=1e-14)
    assert np.all(b >= 0)


@given(st.integers(0, 12), params)
def test_basis_matches_definition(n, t):
    expect = [math.comb(n, i) * (1 - t) ** (n - i) * t ** i for i in range(n + 1)]
    assert np.allclose(bn.basis(n, t)[0], expect, atol=1e-14)


@given(points(), st.lists(params, min_size=1, max_size=10))
def test_de_casteljau_horner_and_basis_agree(p, ts):
    ref = bn.de_casteljau(p, ts)
    scale = 1 + np.abs(p).max()
    assert np.allclose(bn.evaluate(p, ts), ref, atol=1e-12 * scale)
    assert np.allclose(bn.horner(p, ts), ref, atol=1e-11 * scale)


@given(points(), params, st.lists(params, min_size=1, max_size=10))
def test_subdivision_leaves_curve_unchanged(p, tau, ts):
    tau = min(max(tau, 0.01), 0.99)
    left, right = bn.subdivide(p, tau)
    ts = np.asarray(ts)
    scale = 1 + np.abs(p).max()
    assert np.allclose(bn.evaluate(left, ts), bn.evaluate(p, tau * ts), atol=1e-11 * scale)
    assert np.allclose(bn.evaluate(right, ts), bn.evaluate(p, tau + (1 - tau) * ts), atol=1e-11 * scale)


@given(points(), st.integers(1, 4), st.lists(params, min_size=1, max_size=10))
def test_elevation_and_exact_reduction(p, r, ts):
    e = bn.elevate(p, r)
    assert e.shape[0] == p.shape[0] + r
    scale = 1 + np.abs(p).max()
    assert np.allclose(bn.evaluate(e, ts), bn.evaluate(p, ts), atol=1e-12 * scale)
    q, err = bn.reduce_degree(e, r)
    assert np.allclose(q, p, atol=1e-8 * scale)
    assert err <= 1e-8 * scale


def test_reduction_is_the_l2_best_approximation():
    # Degree-3 polynomial t^3 reduced to degree 2: the L2 residual must be orthogonal to all quadratics.
    p = bn.power_to_bernstein([0, 0, 0, 1.0])
    q, err = bn.reduce_degree(p, 1)
    t = np.linspace(0, 1, 20001)
    resid = bn.evaluate(p, t) - bn.evaluate(q, t)
    for i in range(3):
        assert abs(_trapezoid(resid * bn.basis(2, t)[:, i], t)) < 1e-8
    assert err == pytest.approx(np.sqrt(_trapezoid(resid ** 2, t)), rel=1e-6)


@given(points(n_min=3), st.lists(params, min_size=1, max_size=5))
def test_hodograph_is_the_derivative(p, ts):
    h = 1e-6
    ts = np.clip(ts, h, 1 - h)
    fd = (bn.evaluate(p, ts + h) - bn.evaluate(p, ts - h)) / (2 * h)
    assert np.allclose(bn.evaluate(bn.hodograph(p), ts), fd, atol=1e-6 * (1 + np.abs(p).max()) * p.shape[0] ** 2)
    d2 = bn.basis_derivatives(p.shape[0] - 1, ts, 2) @ p
    assert np.allclose(d2, bn.evaluate(bn.hodograph(p, 2), ts), atol=1e-9 * (1 + np.abs(p).max()) * p.shape[0] ** 3)


def test_basis_conversion_examples_of_section_3_3():
    # §3.3.1: Bernstein (1, 3, 4, 6, 8) -> power (1, 8, -6, 8, -3).
    assert np.allclose(bn.bernstein_to_power([1, 3, 4, 6, 8]), [1, 8, -6, 8, -3])
    # §3.3.2: the rational cubic in power form -> P = (1,2),(3,4),(4,3),(3,1), w = 1, 3, 1, 2.
    h = bn.power_to_bernstein(np.array([[1, 2, 1], [24, 30, 6], [-39, -57, -12], [20, 27, 7]], float))
    assert np.allclose(h[:, 2], [1, 3, 1, 2])
    assert np.allclose(h[:, :2] / h[:, 2:], [[1, 2], [3, 4], [4, 3], [3, 1]])


@given(st.lists(st.floats(-5, 5), min_size=1, max_size=10))
def test_power_bernstein_round_trip(a):
    assert np.allclose(bn.bernstein_to_power(bn.power_to_bernstein(a)), a, atol=1e-9)


@given(st.lists(st.floats(-5, 5), min_size=1, max_size=6), st.lists(st.floats(-5, 5), min_size=1, max_size=6),
       st.lists(params, min_size=1, max_size=8))
def test_product(a, b, ts):
    c = bn.multiply(a, b)
    assert c.shape[0] == len(a) + len(b) - 1
    assert np.allclose(bn.evaluate(c, ts), bn.evaluate(a, ts) * bn.evaluate(b, ts), atol=1e-10)


@given(st.lists(st.floats(-5, 5), min_size=1, max_size=8), params)
def test_integral(p, t):
    q = bn.integral(p)
    assert bn.evaluate(q, 0.0) == 0.0
    assert np.isclose(bn.evaluate(q, 1.0), bn.definite_integral(p))
    x = np.linspace(0, t, 2001)
    assert np.isclose(bn.evaluate(q, t), _trapezoid(bn.evaluate(p, x), x), atol=1e-5)


@given(points(), st.integers(1, 200))
def test_forward_difference(p, steps):
    ref = bn.evaluate(p, np.arange(steps + 1) / steps)
    assert np.allclose(bn.forward_difference(p, steps), ref, atol=1e-8 * (1 + np.abs(p).max()))


def test_blossom_diagonal_and_symmetry():
    rng = np.random.default_rng(3)
    p = rng.random((4, 2))
    assert np.allclose(bn.blossom(p, [0.3] * 3), bn.evaluate(p, 0.3))
    assert np.allclose(bn.blossom(p, [0.1, 0.5, 0.9]), bn.blossom(p, [0.9, 0.1, 0.5]))
    assert np.allclose(bn.blossom(p, [0, 0, 1]), p[1])
    assert np.allclose(bn.segment(p, 0.2, 0.7)[0], bn.evaluate(p, 0.2))


def test_bad_input():
    with pytest.raises(DegreeError):
        bn.basis(-1, 0.5)
    with pytest.raises(GeometryError):
        bn.as_coefficients([[np.nan, 1.0]])
    with pytest.raises(GeometryError):
        bn.subdivide_many([[0, 0], [1, 1]], [0.5, 0.3])

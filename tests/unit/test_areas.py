"""Areas and moments with proven bounds (seed ch. 20): hybrid curves, the semicircle example, exact references."""
from fractions import Fraction

import numpy as np
import pytest

from cagd_wb.core import areas
from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve, circular_arc
from cagd_wb.core.bspline import BSplineCurve, clamped_knots
from cagd_wb.errors import GeometryError, ToleranceError

SEMI = BezierCurve([[0, 0], [0, 1], [1, 1], [1, 0]], [1, 1 / 3, 1 / 3, 1])   # Figure 20.6: radius 1/2


def test_semicircle_is_a_semicircle():
    t = np.linspace(0, 1, 33)
    assert np.abs(np.linalg.norm(SEMI.evaluate(t) - [0.5, 0], axis=1) - 0.5).max() <= 4e-16


@pytest.mark.parametrize("tol", [1e-3, 1e-6])
def test_seed_example_2_semicircle_area_and_volume(tol):
    """§20.4: the area under the semicircle is pi/8; revolved about x it is a sphere of volume pi/6."""
    value, bound = areas.area_under(SEMI, tol)
    assert bound <= tol
    assert abs(value - np.pi / 8) <= bound
    value, bound = areas.area_under(SEMI, tol, volume=True)
    assert bound <= tol * 1.0  # volume tol scales with L^(3-2), L = 1 here
    assert abs(value - np.pi / 6) <= bound


def test_hybrid_form_reproduces_the_rational_curve():
    """(20.2): sum_{i != m} B_i^n P_i + B_m^n M(t) equals R(t) (to the hybrid's interval radii)."""
    for n in (2, 4, 6, 8):
        P, M = areas.hybrid(SEMI.points, SEMI.weights, n)
        m = n // 2
        t = np.linspace(0, 1, 11)
        pts = np.array([p.mid() for p in P])
        mt = BezierCurve(M.mid(), SEMI.weights).evaluate(t)
        b = bn.basis(n, t)
        h = b @ pts + b[:, m:m + 1] * mt
        assert np.abs(h - SEMI.evaluate(t)).max() <= 1e-14


def test_truncation_bound_20_7():
    """Replacing M by its box centre moves the curve by at most C(n, n/2)/2^n * Delta (20.7)-(20.9)."""
    n = 6
    P, M = areas.hybrid(SEMI.points, SEMI.weights, n)
    lo, hi = M.lo.min(axis=0), M.hi.max(axis=0)
    c, delta = 0.5 * (lo + hi), 0.5 * (hi - lo)
    pts = np.array([p.mid() for p in P])
    pts[n // 2] = c
    t = np.linspace(0, 1, 401)
    dev = np.abs(bn.basis(n, t) @ pts - SEMI.evaluate(t))
    bound = 20 / 64 * delta
    assert np.all(dev.max(axis=0) <= bound * (1 + 1e-12) + 1e-15)


def exact_loop_integrals(edges):
    """All six quantities in exact rational arithmetic for polynomial Bézier edges (Bernstein in Fractions)."""
    def mul(a, b):
        m, n = len(a) - 1, len(b) - 1
        from math import comb
        c = [Fraction(0)] * (m + n + 1)
        for i in range(m + 1):
            for j in range(n + 1):
                c[i + j] += Fraction(comb(m, i) * comb(n, j), comb(m + n, i + j)) * a[i] * b[j]
        return c

    def power(a, k):
        out = [Fraction(1)]
        for _ in range(k):
            out = mul(out, a)
        return out
    total = {q: Fraction(0) for q in areas.QUANTITIES}
    for e in edges:
        x = [Fraction(float(v)) for v in e.points[:, 0]]
        y = [Fraction(float(v)) for v in e.points[:, 1]]
        n = len(x) - 1
        dx = [n * (x[i + 1] - x[i]) for i in range(n)]
        dy = [n * (y[i + 1] - y[i]) for i in range(n)]
        for q, terms in areas.QUANTITIES.items():
            for coef, a, b, var in terms:
                f = mul(mul(power(x, a), power(y, b)), dx if var == "x" else dy)
                total[q] += Fraction(coef) * sum(f) / len(f)
    return total


def test_polynomial_region_against_exact_rationals():
    edges = [BezierCurve([[1, 0], [1.2, 0.6], [0, 1]]),
             BezierCurve([[0, 1], [-0.5, 1.2], [-1.2, 0.5], [-1, -1]]),
             BezierCurve([[-1, -1], [0.2, -1.1], [1, 0]])]
    props = areas.region_properties(edges, 1e-12)
    exact = exact_loop_integrals(edges)
    for q in areas.QUANTITIES:
        # Coefficients 1/3 are not floats: the exact integrand uses Fraction(float(1/3)), as ours does.
        assert abs(Fraction(props.values[q]) - exact[q]) <= Fraction(props.bounds[q])
        assert props.bounds[q] <= 1e-13


def test_bspline_edge_matches_its_bezier_pieces():
    sp = BSplineCurve(3, clamped_knots(3, 5), [[0, 1], [-0.5, 1.2], [-1.2, 0.5], [-1.3, -0.6], [-1, -1]])
    closing = BezierCurve([[-1, -1], [0, 1]])
    a = areas.region_properties([sp, closing], 1e-12)
    b = areas.region_properties(sp.to_bezier() + [closing], 1e-12)
    assert abs(a.area - b.area) <= a.bounds["area"] + b.bounds["area"]


def unit_circle(r=1.0, reverse=False):
    arcs = [circular_arc([0, 0], r, k * 2 * np.pi / 3, (k + 1) * 2 * np.pi / 3) for k in range(3)]
    if reverse:
        arcs = [BezierCurve(a.points[::-1], a.weights[::-1]) for a in arcs[::-1]]
    return arcs


def test_circle_area_centroid_and_moments():
    props = areas.region_properties(unit_circle(), 1e-12)
    assert abs(props.area - np.pi) <= props.bounds["area"] + 4e-16 * 4
    c, cb = props.centroid
    assert np.all(np.abs(c) <= cb + 1e-15)
    # int x^2 dA = int y^2 dA = pi/4 for the unit disk.
    for q in ("ixx", "iyy"):
        assert abs(props.values[q] - np.pi / 4) <= props.bounds[q] + 4e-16
    assert abs(props.values["ixy"]) <= props.bounds["ixy"] + 1e-16


def test_annulus_with_a_clockwise_hole():
    props = areas.region_properties(unit_circle(), 1e-10, holes=[unit_circle(0.5, reverse=True)])
    assert abs(props.area - 0.75 * np.pi) <= props.bounds["area"] + 1e-15


def test_trapezoid_bound_and_simpson():
    exact = np.pi / 8
    for m in (4, 16, 64):
        v, b = areas.trapezoid_area(SEMI, m)
        assert abs(v - exact) <= b
    v, m = areas.simpson_to(SEMI, 1e-8)
    assert abs(v - exact) <= 1e-6  # the seed's heuristic: no bound, only a check that it converges
    rows = areas.compare_methods(SEMI, 1e-3, repeats=1)
    assert [r[0] for r in rows] == ["hybrid degree 8", "hybrid degree 6", "simpson", "trapezoid"]
    assert all(abs(r[1] - exact) <= r[2] for r in rows if r[2] is not None)


def test_bad_input():
    open_loop = [BezierCurve([[0, 0], [1, 0]]), BezierCurve([[1, 0.5], [0, 0]])]
    with pytest.raises(GeometryError, match="edges: edge 0 ends at .* but edge 1 starts"):
        areas.region_properties(open_loop)
    with pytest.raises(GeometryError, match="edges: edge 0 has dimension 3"):
        areas.region_properties([BezierCurve([[0, 0, 0], [1, 0, 0]])])
    with pytest.raises(ToleranceError, match="tol"):
        areas.region_properties(unit_circle(), tol=0.0)
    with pytest.raises(GeometryError, match="hybrid_degree: must be even"):
        areas.area_under(SEMI, 1e-3, hybrid_degree=5)
    with pytest.raises(GeometryError, match="edges: edge 1 is a str"):
        areas.region_properties([BezierCurve([[0, 0], [1, 0]]), "x"])

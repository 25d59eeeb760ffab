"""OffsetCurve as a curve of the band protocol: rigorous derivative bounds (8.2) and approximate(OffsetCurve)."""
import math

import numpy as np
import pytest
from hypothesis import assume, given, strategies as st

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.interval import approximate
from cagd_wb.core.offset import OffsetCurve
from cagd_wb.errors import CertificationError, DegreeError, DomainError, GeometryError

CUBIC = np.array([[0, 0], [1, 2], [3, 2], [4, 0.0]])
BASES = {
    "bezier": BezierCurve(CUBIC),
    "rational": BezierCurve(CUBIC, [1.0, 2.0, 0.5, 1.0]),
    "bspline": BSplineCurve(3, [0, 0, 0, 0, 1, 2, 3, 3, 3, 3], [[0, 0], [1, 2], [2, 2.5], [3, 1], [4, 2], [5, 0]]),
    "rational bspline": BSplineCurve(3, [0, 0, 0, 0, .4, 1, 1, 1, 1], [[0, 0], [1, 2], [2, -1], [3, 1], [4, 0]],
                                     [1, 0.6, 1.8, 0.9, 1]),
    "3-D z = 2": BezierCurve(np.column_stack([CUBIC, np.full(4, 2.0)])),
    "quadratic bspline (C1)": BSplineCurve(2, [0, 0, 0, 1, 2, 2, 2], [[0, 0], [1, 1.5], [2.5, 1], [3, -0.5]]),
}


def _inside_outside_gaps(band, oc, t):
    inside = band.encloses(oc.evaluate(t), t)
    in_gap = np.zeros(t.size, dtype=bool)
    for a, b in band.gaps:
        in_gap |= (t >= a) & (t <= b)
    return inside, in_gap


@pytest.mark.parametrize("name", list(BASES))
@pytest.mark.parametrize("d", [0.25, -0.6])
def test_band_encloses_dense_exact_offset_samples(name, d):
    oc = OffsetCurve(BASES[name], d)
    tol = 1e-3
    band = approximate(oc, tol)
    assert band.dim == oc.dim and band.domain == oc.domain and not band.gaps
    a, b = oc.domain
    rng = np.random.default_rng(7)
    t = np.concatenate([np.linspace(a, b, 6001), rng.uniform(a, b, 3000), band.nodes, oc.cusps()])
    inside = band.encloses(oc.evaluate(t), t)
    assert inside.all(), f"{(~inside).sum()} escapes at t = {t[~inside][:3]}"
    lo, hi = band.evaluate(t)
    assert np.linalg.norm(hi - lo, axis=1).max() <= band.max_width() <= tol
    # Pieces never cross a breakpoint (a base knot where the offset is less than C^5).
    nodes = set(band.nodes.tolist())
    assert all(u in nodes for u in oc.breakpoints)


def test_band_through_offset_cusps():
    # A parabola offset on its concave side beyond the radius of curvature 1/2: a swallowtail with two cusps.
    # The parametrization O(t) stays smooth there (O' = P'(1 + d kappa) merely vanishes), so the band holds it.
    oc = OffsetCurve(BezierCurve([[-1, 1], [0, -1], [1, 1.0]]), -0.8)
    cusps = oc.cusps()
    assert cusps.size == 2
    band = approximate(oc, 2e-4)
    t = np.concatenate([np.linspace(0, 1, 20001), cusps, cusps + 1e-9, cusps - 1e-9])
    assert band.encloses(oc.evaluate(t), t).all() and band.max_width() <= 2e-4
    lo, hi = oc.derivative_bounds(cusps[0], cusps[0], 1)
    assert np.all(lo <= 0) and np.all(hi >= 0)         # O'(cusp) = 0 is enclosed


def test_near_singular_base_refuses_or_reports_gaps():
    # |P'| ~ 1e-7 near t = 1/2 (the base almost has a cusp): the normal turns by pi within ~1e-7, and no
    # double-precision band of tol 1e-3 can be certified there.
    oc = OffsetCurve(BezierCurve([[0, 0], [1, 1], [0, 1 + 1e-7], [1, 0.0]]), 0.1)
    with pytest.raises(CertificationError, match="allow_gaps"):
        approximate(oc, 1e-3)
    band = approximate(oc, 1e-3, allow_gaps=True)
    assert band.gaps and all(0.49 < a <= b < 0.51 for a, b in band.gaps)
    t = np.linspace(0, 1, 20001)
    inside, in_gap = _inside_outside_gaps(band, oc, t)
    assert in_gap.sum() < t.size * 1e-3 and (inside | in_gap).all()
    lo, hi = band.evaluate(np.array([0.5 * sum(band.gaps[0])]))
    assert np.all(np.isinf(lo)) and np.all(np.isinf(hi))


def test_bounds_where_the_hodograph_enclosure_reaches_zero_are_infinite():
    oc = OffsetCurve(BezierCurve([[0, 0], [1, 1], [0, 1 + 1e-7], [1, 0.0]]), 0.1)
    lo, hi = oc.derivative_bounds(0.4, 0.6, 2)          # |P'| enclosure over the cell contains 0
    assert np.all(lo == -np.inf) and np.all(hi == np.inf)
    lo, hi = oc.derivative_bounds(0.0, 0.3, 2)          # away from it: finite
    assert np.isfinite(lo).all() and np.isfinite(hi).all()


def _mean_value_refs(oc, a, b):
    """Values that must lie in the enclosure of O^(k) over [a_i, b_i], k = 1..4 (mean value theorem, per component).

    ``(f(b) - f(a))/(b - a) = f'(xi)`` for f = O, O', O''; and ``2 f[a, m, b] = f''(xi)`` for f = O''.
    Evaluated in floating point: their rounding (about eps |f| / h^k) is the returned slack.
    """
    a, b = np.atleast_1d(a), np.atleast_1d(b)
    m = 0.5 * (a + b)
    h = (b - a)[:, None]
    fa, fm, fb = (oc.derivatives(x, 2) for x in (a, m, b))       # (3, M, dim) each
    refs = {1: (fb[0] - fa[0]) / h, 2: (fb[1] - fa[1]) / h, 3: (fb[2] - fa[2]) / h,
            4: (fb[2] - 2 * fm[2] + fa[2]) / (0.5 * h) ** 2}
    mag = [np.maximum(np.abs(fa[j]), np.abs(fb[j])).max(axis=1, keepdims=True) for j in range(3)]
    mag[2] = np.maximum(mag[2], np.abs(fm[2]).max(axis=1, keepdims=True))
    slack = {1: mag[0] / h, 2: mag[1] / h, 3: mag[2] / h, 4: 4 * mag[2] / (0.5 * h) ** 2}
    return refs, {k: 64 * np.finfo(float).eps * v for k, v in slack.items()}


@pytest.mark.parametrize("name", list(BASES))
def test_derivative_bounds_contain_analytic_and_divided_differences(name):
    oc = OffsetCurve(BASES[name], 0.35)
    a0, b0 = oc.domain
    rng = np.random.default_rng(11)
    t = rng.uniform(a0, b0, 200)
    exact = oc.derivatives(t, 2)
    for k in range(3):
        lo, hi = oc.derivative_bounds_many(t, t, k)
        scale = 1e-12 * max(1.0, np.abs(exact[k]).max())
        assert np.all(lo <= exact[k]) and np.all(exact[k] <= hi)
        assert (hi - lo).max() <= 1e3 * scale, "point enclosures are tight"
    a = rng.uniform(a0, b0 - 1e-2, 60)
    b = np.minimum(b0, a + rng.uniform(1e-2, 0.2, 60))
    refs, slack = _mean_value_refs(oc, a, b)
    # The mean value theorem needs O^(k-1) continuous on [a, b]: higher orders only inside a span.
    knots = np.array(oc.breakpoints)
    smooth = ~np.any((knots[None, :] > a[:, None]) & (knots[None, :] < b[:, None]), axis=1)
    assert smooth.sum() >= 20
    for k in range(1, 5):
        sel = np.ones(a.size, bool) if k == 1 else smooth
        lo, hi = oc.derivative_bounds_many(a[sel], b[sel], k)
        assert np.all(lo <= refs[k][sel] + slack[k][sel]) and np.all(refs[k][sel] - slack[k][sel] <= hi), k
    lo, hi = oc.derivative_bounds_many(a, b, 0)
    for i in range(0, a.size, 6):
        p = oc.evaluate(np.linspace(a[i], b[i], 50))
        assert np.all(lo[i] <= p) and np.all(p <= hi[i])


def test_point_bounds_at_a_c1_knot_hold_both_one_sided_limits():
    base = BASES["quadratic bspline (C1)"]
    oc = OffsetCurve(base, 0.3)
    assert oc.breakpoints == (1.0,)
    left, right = base.to_bezier()
    d_left = OffsetCurve(left, 0.3).derivatives(np.array([1.0]), 1)[1][0]
    d_right = OffsetCurve(right, 0.3).derivatives(np.array([1.0]), 1)[1][0]
    assert np.abs(d_left - d_right).max() > 1e-3          # O' jumps: kappa jumps at a C1 knot
    lo, hi = oc.derivative_bounds(1.0, 1.0, 1)
    for v in (d_left, d_right):
        assert np.all(lo <= v) and np.all(v <= hi)


def test_zero_distance_is_the_base_and_three_d_keeps_z():
    base = BASES["bspline"]
    lo, hi = OffsetCurve(base, 0.0).derivative_bounds(0.5, 0.7, 2)
    s = np.linspace(0.5, 0.7, 41)
    d2 = base.derivative(s, 2)
    assert np.all(lo <= d2) and np.all(d2 <= hi)
    oc = OffsetCurve(BASES["3-D z = 2"], 0.2)
    assert oc.dim == 3
    lo, hi = oc.derivative_bounds(0.1, 0.2, 0)
    assert lo[2] == hi[2] == 2.0
    lo, hi = oc.derivative_bounds(0.1, 0.2, 3)
    assert lo[2] == hi[2] == 0.0


def test_bad_requests_raise():
    oc = OffsetCurve(BASES["bezier"], 0.2)
    with pytest.raises(DegreeError, match="k"):
        oc.derivative_bounds(0.1, 0.2, 9)
    with pytest.raises(GeometryError, match="a <= b"):
        oc.derivative_bounds(0.3, 0.2, 1)
    with pytest.raises(DomainError, match="domain"):
        oc.derivative_bounds(-0.1, 0.2, 1)
    with pytest.raises(GeometryError, match="equal-length"):
        oc.derivative_bounds_many(np.zeros(2), np.ones(3), 1)


@given(pts=st.lists(st.tuples(st.floats(-3, 3), st.floats(-3, 3)), min_size=3, max_size=6),
       w=st.lists(st.floats(0.3, 3.0), min_size=6, max_size=6), rational=st.booleans(),
       d=st.floats(-1.5, 1.5), cell=st.tuples(st.floats(0, 1), st.floats(0.02, 0.3)))
def test_property_bounds_contain_derivatives(pts, w, rational, d, cell):
    p = np.array(pts)
    assume(np.linalg.norm(np.diff(p, axis=0), axis=1).min() > 0.05)
    base = BezierCurve(p, np.array(w[:len(pts)]) if rational else None)
    try:
        oc = OffsetCurve(base, d)
    except GeometryError:
        assume(False)
    a = min(cell[0], 1 - cell[1])
    b = a + cell[1]
    refs, slack = _mean_value_refs(oc, a, b)
    for k in range(1, 5):
        lo, hi = oc.derivative_bounds(a, b, k)
        assert np.all(lo <= refs[k] + slack[k]) and np.all(refs[k] - slack[k] <= hi)
    t = np.linspace(a, b, 9)
    ex = oc.derivatives(t, 2)
    for k in range(3):
        lo, hi = oc.derivative_bounds_many(t, t, k)
        ok = np.isfinite(lo).all(axis=1)
        assert np.all(lo[ok] <= ex[k][ok]) and np.all(ex[k][ok] <= hi[ok])
        lo, hi = oc.derivative_bounds(a, b, k)
        assert np.all(lo <= ex[k]) and np.all(ex[k] <= hi)


def test_higher_orders_match_taylor_coefficients_of_a_circle():
    # Offset of a (rational quadratic) quarter circle of radius 1 by d is a circle of radius 1 + d about the
    # same centre; its parametrization is the base's, scaled: O^(k) = (1 + d) P^(k) exactly (centre 0).
    base = BezierCurve([[1, 0], [1, 1], [0, 1.0]], [1, math.sqrt(0.5), 1])
    d = -0.4                                          # the right of travel (counter-clockwise) is inside
    oc = OffsetCurve(base, d)
    t = np.linspace(0, 1, 33)
    for k in range(5):
        lo, hi = oc.derivative_bounds_many(t, t, k)
        ref = (1 + d) * base.derivative(t, k) if k else (1 + d) * base.evaluate(t)
        tol = 1e-9 * max(1.0, np.abs(ref).max())
        assert np.all(lo <= ref + tol) and np.all(ref - tol <= hi)
        assert (hi - lo).max() <= 1e-6 * max(1.0, np.abs(ref).max())

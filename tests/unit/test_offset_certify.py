"""Batched certification of offset approximations (issue 4): segment enclosures, boxes across base knots."""
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.offset import OffsetCurve
from cagd_wb.core.offset.certify import _enclose_segments, _offset_box_terms
from cagd_wb.errors import GeometryError

coords = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


@given(hnp.arrays(np.float64, st.tuples(st.integers(1, 6), st.integers(1, 7), st.integers(1, 3)), elements=coords),
       st.data())
def test_segment_enclosures_hold_the_polynomial(c, data):
    """Every box's enclosure holds the polynomial at its ends, its midpoint and random points inside."""
    m = c.shape[0]
    ends = data.draw(hnp.arrays(np.float64, (m, 2), elements=st.floats(0, 1)))
    u0, u1 = ends.min(axis=1), ends.max(axis=1)
    iv = _enclose_segments(c, u0, u1)
    assert iv.lo.shape == iv.hi.shape == (m, c.shape[2])
    for k in range(m):
        u = np.concatenate([[u0[k], u1[k], 0.5 * (u0[k] + u1[k])], u0[k] + (u1[k] - u0[k]) * np.linspace(0, 1, 9)])
        v = bn.evaluate(c[k], u)
        # The float evaluation errs by a few ulps of max|c|: compare with that margin on the sample side.
        err = 64 * np.finfo(float).eps * np.abs(c[k]).max(axis=0)
        assert np.all(v >= iv.lo[k] - err) and np.all(v <= iv.hi[k] + err)
    # Tightness: the enclosure of a degenerate box is within rounding of the value.
    point = _enclose_segments(c, u0, u0)
    assert np.all(point.hi - point.lo <= 64 * (c.shape[1] + 2) * np.finfo(float).eps * np.abs(c).max(axis=1) + 1e-290)


def test_certify_boxes_are_split_at_base_knots():
    """A spline whose spans straddle the base's knots (a single Bézier span) is still bounded over the whole
    domain: the bound holds against dense samples and exceeds the largest sampled error."""
    base = BSplineCurve(3, [0, 0, 0, 0, 0.3, 0.7, 1, 1, 1, 1],
                        np.array([[0, 0], [1, 1.5], [2, -0.5], [3, 1.0], [4, 0.2], [5, 0.8]]))
    oc = OffsetCurve(base, 0.15)
    t = np.linspace(0, 1, 9)
    pts = oc.evaluate(t)
    # A deliberately coarse single-span cubic (least squares through nine offset points).
    mat = bn.basis(3, t)
    poles, *_ = np.linalg.lstsq(mat, pts, rcond=None)
    coarse = BSplineCurve(3, [0, 0, 0, 0, 1, 1, 1, 1], poles)
    bound = oc.certify(coarse)
    dense = np.linspace(0, 1, 20001)
    measured = np.linalg.norm(coarse.evaluate(dense) - oc.evaluate(dense), axis=1).max()
    assert np.isfinite(bound) and bound >= measured
    assert bound <= 1.5 * measured  # refined down to the 1.1 x sampled error target


@pytest.mark.parametrize("weights", [None, [1.0, 0.7, 1.4, 1.0]])
def test_batched_bound_covers_dense_error(weights):
    """Rational and polynomial bases, both signs of d: bound >= dense measured error, bound <= tol."""
    base = BezierCurve(np.array([[0, 0], [1, 2], [3, -1], [4, 1.0]]), weights)
    for d in (0.2, -0.3):
        oc = OffsetCurve(base, d)
        spline, bound = oc.approximate(1e-5)
        dense = np.linspace(0, 1, 40001)
        measured = np.linalg.norm(spline.evaluate(dense) - oc.evaluate(dense), axis=1).max()
        assert measured <= bound <= 1e-5


def test_certify_rejects_a_rational_spline():
    oc = OffsetCurve(BezierCurve(np.array([[0, 0], [1, 2], [3, -1], [4, 1.0]])), 0.2)
    sp = BSplineCurve(2, [0, 0, 0, 1, 1, 1], np.array([[0, 0], [1, 1], [2, 0.0]]), [1.0, 2.0, 1.0])
    with pytest.raises(GeometryError, match="rational"):
        oc.certify(sp)


@pytest.mark.parametrize("weights", [None, [1.0, 0.6, 1.7, 0.9]])
@pytest.mark.parametrize("d", [0.25, -0.4])
def test_box_terms_enclose_the_offset_derivatives(weights, d):
    """The enclosures used by the certificate hold O(m), O'(m), O'(t) and O''(t) of the exact offset
    (derivatives (8.2) evaluated in floating point, compared with a margin of a few ulps)."""
    from cagd_wb.core.offset.certify import _base_groups
    oc = OffsetCurve(BezierCurve(np.array([[0, 0], [1, 2], [3, -1], [4, 1.0]]), weights), d)
    (g,) = _base_groups(oc)
    t0 = np.linspace(0, 1, 41)[:-1]
    t1 = t0 + 1.0 / 40
    m = 0.5 * (t0 + t1)
    o0, o1m, o1, o2, bad = _offset_box_terms(g, np.zeros(t0.size, dtype=int), d, t0, t1, m)
    assert not bad.any()
    at_m = oc.derivatives(m, 2)
    inside = t0[:, None] + (t1 - t0)[:, None] * np.linspace(0, 1, 7)[None, :]
    ders = oc.derivatives(inside.ravel(), 2)
    for j in range(2):
        for iv, val in ((o0[j], at_m[0][:, j]), (o1m[j], at_m[1][:, j])):
            margin = 1e-12 * (1 + np.abs(val))
            assert np.all(iv.lo <= val + margin) and np.all(val - margin <= iv.hi)
        for iv, val in ((o1[j], ders[1][:, j].reshape(inside.shape)), (o2[j], ders[2][:, j].reshape(inside.shape))):
            margin = 1e-10 * (1 + np.abs(val))
            assert np.all(iv.lo[:, None] <= val + margin) and np.all(val - margin <= iv.hi[:, None])
        # Not vacuous: the O'' enclosures over boxes of width 1/40 stay finite and moderately tight.
        assert np.all(np.isfinite(o2[j].lo)) and np.all(o2[j].hi - o2[j].lo < 50 * (1 + np.abs(ders[2][:, j]).max()))


def test_certify_rejects_a_spline_beyond_the_domain():
    from cagd_wb.errors import DomainError
    oc = OffsetCurve(BezierCurve(np.array([[0, 0], [1, 2], [3, -1], [4, 1.0]])), 0.2)
    sp = BSplineCurve(2, [0, 0, 0, 1.5, 1.5, 1.5], np.array([[0, 0], [1, 1], [2, 0.0]]))
    with pytest.raises(DomainError, match="leaves the offset's domain"):
        oc.certify(sp)


def test_inflection_at_a_subnormal_parameter():
    """Found by hypothesis: an inflection at t = 1.2e-309 made a span of subnormal length (1/h overflows,
    the bound was infinite and certification failed). Such a span boundary is dropped."""
    pts = np.array([[0, 0], [0, -1.0], [-1.21661946e-309, 0], [1, 0]])
    oc = OffsetCurve(BezierCurve(pts), 1.0)
    spline, bound = oc.approximate(1e-3, degree=2)
    dense = np.linspace(0, 1, 20001)
    measured = np.linalg.norm(spline.evaluate(dense) - oc.evaluate(dense), axis=1).max()
    assert measured <= bound <= 1e-3

"""Exact rational offsets (seed ch. 8): PH quintics (Farouki) and parabolas."""
import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import pytest

from cagd_wb.core import bernstein as bn
from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.offset import OffsetCurve
from cagd_wb.core.ph import PHQuintic, parabola_offset, parabola_parameter, parabola_t, ph_quintic_hermite
from cagd_wb.errors import GeometryError
from strategies import examples

vec = hnp.arrays(np.float64, (2,), elements=st.floats(-3, 3))


@examples(30)
@given(vec, vec, vec, vec, st.floats(-1, 1))
def test_ph_hermite_interpolates_and_offsets_exactly(p0, p1, d0, d1, d):
    assume(np.linalg.norm(d0) > 0.2 and np.linalg.norm(d1) > 0.2 and np.linalg.norm(p1 - p0) > 0.2)
    ph = ph_quintic_hermite(p0, p1, d0, d1)
    c = ph.curve
    assert c.degree == 5
    assert np.allclose(c.evaluate(0.0), p0, atol=1e-12) and np.allclose(c.evaluate(1.0), p1, atol=1e-11)
    assert np.allclose(c.derivative(0.0), d0, atol=1e-11) and np.allclose(c.derivative(1.0), d1, atol=1e-11)
    t = np.linspace(0, 1, 41)
    speed = np.linalg.norm(c.derivative(t), axis=1)
    assume(speed.min() > 1e-3 * speed.max())
    assert np.allclose(speed, bn.de_casteljau(ph.sigma, t), atol=1e-11 * (1 + speed.max()))  # |P'| = sigma
    off = ph.offset(d)
    assert off.degree == 9 and off.weights is not None
    assert np.allclose(off.evaluate(t), OffsetCurve(c, d).evaluate(t), atol=1e-10 * (1 + np.abs(c.points).max()))


def test_ph_arc_length_is_polynomial():
    ph = PHQuintic([0, 0], [1 + 0.5j, 0.3 - 1j, 1.2 + 0.2j])
    assert abs(ph.arc_length() - ph.curve.arc_length(tol=1e-14)) < 1e-12


def test_ph_bad_input():
    with pytest.raises(GeometryError):
        PHQuintic([0, 0], [1, 2])
    with pytest.raises(GeometryError):
        ph_quintic_hermite([0, 0], [1, 1], [0, 0], [1, 0])


@given(hnp.arrays(np.float64, (3, 2), elements=st.floats(-4, 4)), st.floats(-2, 2))
def test_parabola_offset_exact(pts, d):
    a = pts[1] - pts[0]
    b = pts[2] - pts[1]
    assume(abs(a[0] * b[1] - a[1] * b[0]) > 0.05 * (1 + np.abs(pts).max()) ** 2)
    par = BezierCurve(pts)
    off, s0, s1 = parabola_offset(par, d)
    assert off.degree == 6 and off.interval == (s0, s1) and 0 < s0 < s1
    s = np.linspace(s0, s1, 31)
    t = parabola_t(par, s)
    assert np.allclose(parabola_parameter(par, t), s, rtol=1e-12)
    assert np.allclose(off.evaluate(s), OffsetCurve(par, d).evaluate(t), atol=1e-9 * (1 + np.abs(pts).max()))
    # The seed's degree-8 form is the same curve.
    assert np.allclose(off.elevate(2).evaluate(s), off.evaluate(s), atol=1e-10 * (1 + np.abs(pts).max()))


def test_parabola_rejects_lines():
    with pytest.raises(GeometryError, match="straight line"):
        parabola_offset(BezierCurve([[0, 0], [1, 1], [2, 2]]), 0.5)

"""Conversion never fails on a positive denominator (issue 13, item 3): knots are inserted until every
B-spline / Bézier weight is positive; a denominator <= 0 is an error that says where."""
import numpy as np
import pytest

from cagd_wb.core.bspline import BSplineSurface
from cagd_wb.core.tspline import TSpline
from cagd_wb.core.tspline.positive import positive_weights
from cagd_wb.errors import GeometryError

EPS = np.finfo(float).eps
KNOTS = np.array([0, 0, 0, 0, 1.5, 3, 3, 3, 3], dtype=float)


def rational_point(ku, kv, H, u, v):
    num = BSplineSurface(3, 3, ku, kv, H).evaluate(u, v)
    return num[:, :3] / num[:, 3:]


def homogeneous(weights, seed=0):
    P = np.random.default_rng(seed).normal(size=weights.shape + (3,))
    return np.concatenate([P * weights[..., None], weights[..., None]], axis=-1)


def test_zero_and_negative_weights_are_removed_by_knot_insertion():
    w = np.ones((5, 5))
    w[2, 2], w[1, 3] = 0.0, -0.2  # the denominator stays > 0: one cubic B-spline is < 1 everywhere
    H = homogeneous(w)
    ku, kv, H2 = positive_weights(3, 3, KNOTS, KNOTS, H)
    assert H2[..., 3].min() > 0 and ku.size > KNOTS.size
    rng = np.random.default_rng(1)
    u, v = rng.uniform(0, 3, 400), rng.uniform(0, 3, 400)
    # Boehm insertion: each new coefficient is a convex combination (2 roundings a step, <= 8 steps here);
    # the quotient adds 2 more: 32 roundings of the largest homogeneous coordinate, over the smallest weight
    before, after = rational_point(KNOTS, KNOTS, H, u, v), rational_point(ku, kv, H2, u, v)
    den = BSplineSurface(3, 3, KNOTS, KNOTS, H[..., 3:]).evaluate(u, v).min()
    assert np.abs(before - after).max() <= 32 * EPS * np.abs(H).max() / den


def test_a_vanishing_denominator_is_named():
    w = np.ones((5, 5))
    w[2, 2] = -5.0
    with pytest.raises(GeometryError, match=r"denominator of \(15.7\) is -?\d.* <= 0 at \(s, t\) = \(1.5, 1.5\)"):
        positive_weights(3, 3, KNOTS, KNOTS, homogeneous(w))


def test_a_tspline_whose_denominator_vanishes_on_its_boundary_says_where():
    """A zero-interval clamp line present only in the lowest rows: every blending function vanishes on the
    boundary s = 0 above them, so (15.7) is 0/0 there and no B-spline form exists."""
    ks = [0, 0, 0, 0, 0.5, 1, 2, 3, 3, 3, 3]
    kt = [0, 0, 0, 0, 1, 2, 3, 4, 4, 4, 4]
    anchors = [(i, j) for i in range(2, 9) for j in range(2, 9) if i != 3 or j in (2, 3)]
    idx = {a: k for k, a in enumerate(anchors)}
    edges = []
    for i, j in anchors:
        right = [ii for ii in range(i + 1, 9) if (ii, j) in idx]
        if right:
            edges.append((idx[i, j], idx[right[0], j]))
        if (i, j + 1) in idx:
            edges.append((idx[i, j], idx[i, j + 1]))
    pts = np.array([[ks[i], kt[j], np.sin(i + j)] for i, j in anchors])
    ts = TSpline((3, 3), ks, kt, np.array(anchors), pts, None, np.array(edges))
    for convert in (ts.to_bspline, ts.to_bezier_patches, ts.to_bspline_patches):
        with pytest.raises(GeometryError, match=r"denominator of \(15.7\) is .* at \(s, t\) = \(0, "):
            convert()

"""Areas and moments against OCC's Face.Area / CenterOfMass / MatrixOfInertia.

OCC integrates with a fixed Gauss order and gives no bound. On these faces it is off by up to 2.5e-7 of the
area, 8.5e-7 in the centroid and 4.5e-6 (relative) in the inertia matrix, measured against our proven
enclosures, which an independent order-200 Gauss-Legendre area and the disk's closed forms confirm to 1e-12.
So OCC is compared with 1e-6 (area, centroid) and 1e-5 (inertia) relative: what OCC's quadrature gives,
not what ours needs.
"""
import numpy as np
import pytest

from cagd_wb.core import areas
from cagd_wb.core.bezier import BezierCurve, circular_arc
from cagd_wb.core.bspline import BSplineCurve, clamped_knots
from cagd_wb.occ import to_part
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()
OCC_REL = 1e-6
OCC_INERTIA_REL = 1e-5


def loops():
    sp = BSplineCurve(3, clamped_knots(3, 5), [[0, 1], [-0.5, 1.2], [-1.2, 0.5], [-1.3, -0.6], [-1, -1]])
    back = BezierCurve([[-1, -1], [0.2, -1.1], [1, 0]])
    arc = circular_arc([0, 0], 1.0, 0.0, np.pi / 2)
    arc = BezierCurve(np.vstack([arc.points[:2], [[0.0, 1.0]]]), arc.weights)  # end exactly at (0, 1)
    yield "rational", [arc, sp, back]
    yield "polynomial", [BezierCurve([[1, 0], [1.2, 0.6], [0, 1]]), sp, back]
    yield "disk", [circular_arc([0.3, -0.2], 0.7, k * 2 * np.pi / 3, (k + 1) * 2 * np.pi / 3) for k in range(3)]


def gauss_area(edges, n=200):
    x, w = np.polynomial.legendre.leggauss(n)
    total = 0.0
    for e in edges:
        for piece in (e.to_bezier() if isinstance(e, BSplineCurve) else [e]):
            a, b = piece.interval
            d = piece.derivatives(a + (b - a) * (x + 1) / 2, 1)
            total += (b - a) / 2 * float(w @ (d[0][:, 0] * d[1][:, 1]))
    return total


@pytest.mark.parametrize("name,edges", list(loops()))
def test_area_centroid_inertia_like_occ(name, edges):
    props = areas.region_properties(edges, 1e-12)
    face = Part.Face(Part.Wire([to_part(e, three_d=True).toShape() for e in edges]))
    a = props.area
    assert props.bounds["area"] <= 1e-11
    # Gauss-Legendre of order 200 per Bézier piece is exact for these degrees up to rounding (~1e-15 a node).
    assert abs(gauss_area(edges) - a) <= props.bounds["area"] + 1e-12
    assert abs(face.Area - a) <= OCC_REL * a
    c, cb = props.centroid
    com = np.array([face.CenterOfMass.x, face.CenterOfMass.y])
    assert np.all(np.abs(com - c) <= OCC_REL * (1 + np.abs(c)) + cb)
    (xx, xy, yy), mb = props.central_moments()
    m = face.MatrixOfInertia
    # OCC's matrix about the centre of mass, for a face in z = 0: A11 = int (y-cy)^2, A22 = int (x-cx)^2,
    # A12 = -int (x-cx)(y-cy).
    scale = xx + yy
    assert abs(m.A11 - yy) <= OCC_INERTIA_REL * scale + mb[2]
    assert abs(m.A22 - xx) <= OCC_INERTIA_REL * scale + mb[0]
    assert abs(m.A12 + xy) <= OCC_INERTIA_REL * scale + mb[1]
    if name == "disk":  # closed forms: area pi r^2, centre (0.3, -0.2), central moments pi r^4 / 4, 0
        r = 0.7
        assert abs(a - np.pi * r * r) <= props.bounds["area"] + 4 * np.spacing(a)
        assert np.all(np.abs(c - [0.3, -0.2]) <= cb + 4 * np.spacing(1.0))
        assert abs(xx - np.pi * r ** 4 / 4) <= mb[0] + 4 * np.spacing(1.0)
        assert abs(yy - np.pi * r ** 4 / 4) <= mb[2] + 4 * np.spacing(1.0)

"""A triangular Bézier patch held by OCC: to_tensor() -> Part.BezierSurface, evaluated by OCC at (s, t)."""
import numpy as np
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from strategies import examples
from cagd_wb.core.triangular import TriangularBezier
from cagd_wb.occ import to_part
from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()
EPS = np.finfo(float).eps


@examples(30)
@given(st.integers(1, 8), st.booleans(), st.data())
def test_occ_evaluates_the_converted_patch(n, rational, data):
    count = (n + 1) * (n + 2) // 2
    pts = data.draw(hnp.arrays(np.float64, (count, 3), elements=st.floats(-10, 10)))
    w = data.draw(hnp.arrays(np.float64, (count,), elements=st.floats(0.2, 5.0))) if rational else None
    patch = TriangularBezier(pts, w)
    geom = to_part(patch.to_tensor())
    s = np.array(data.draw(st.lists(st.floats(0, 1), min_size=5, max_size=5)))
    t = np.array(data.draw(st.lists(st.floats(0, 1), min_size=5, max_size=5)))
    ours = patch.evaluate(np.clip(patch.tensor_to_barycentric(s, t), 0, None))
    occ = np.array([[q.x, q.y, q.z] for q in (geom.value(float(a), float(b)) for a, b in zip(s, t))])
    # OCC evaluates (n+1)^2 homogeneous terms, we (n+1)(n+2)/2 after (n+1) bi-blossom terms; each a convex
    # combination of points of size |P|, the projection scaled by the weight ratio rho.
    rho = 1.0 if w is None else w.max() / w.min()
    tol = 8 * ((n + 1) ** 2 + 3 * count) * EPS * np.abs(pts).max() * rho ** 2
    assert np.all(np.abs(ours - occ) <= tol)

"""T-spline geometry for the demo (seed ch. 22): ``demo_tspline(doc)`` builds a refined T-spline feature with
its net (``python -m cagd_wb demo``).
"""
import numpy as np


def demo_tspline(doc):
    """A default patch refined at three points (T-junctions in the net), and its exact B-spline faces."""
    from cagd_wb.features import tspline
    obj = tspline.make_tspline(doc, name="DemoTSpline")
    tspline.insert_points(obj, [(0.25, 0.5)])
    tspline.insert_points(obj, [(0.75, 0.5)])
    ts = obj.Proxy.tspline(obj)
    centre = int(np.argmin(np.abs(ts.anchor_values() - 0.5).sum(axis=1)))  # the control point at (0.5, 0.5)
    tspline.move_point(obj, centre, (4.0, 4.0, 6.0))
    obj.Label = "T-spline (refined, one point lifted)"
    doc.recompute()

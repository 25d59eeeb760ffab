"""Document-building fixtures of the checks: the objects that benches and verifications put into a FreeCAD
document before they time or compare a feature. Geometry that demos and tests share lives in
:mod:`cagd_wb.samples`; this module only wraps it (or plain Part geometry) into document objects.

- ``shape_feature(doc, name, shape)``: a ``Part::Feature`` holding ``shape``.
- ``random_walk_edge(poles, rng, offset)``: a planar cubic B-spline edge through a random walk of ``poles``
  points (x evenly in [0, 100], unit normal steps in y): the heavy edge of issue 14.
- ``random_walk_feature(doc, name, poles, rng, offset)``: that edge in a ``Part::Feature``.
"""
import numpy as np

from cagd_wb.occ.freecad import import_freecad


def shape_feature(doc, name, shape):
    """A ``Part::Feature`` named ``name`` in ``doc`` holding ``shape``."""
    obj = doc.addObject("Part::Feature", name)
    obj.Shape = shape
    return obj


def random_walk_edge(poles=200, rng=None, offset=(0.0, 0.0)):
    """A planar cubic B-spline edge through ``poles`` random-walk points (x in [0, 100], unit normal steps in
    y, shifted by ``offset``); ``rng`` defaults to ``numpy.random.default_rng(1)``."""
    FreeCAD, Part = import_freecad()
    rng = rng or np.random.default_rng(1)
    x = np.linspace(0.0, 100.0, poles)
    y = np.cumsum(rng.normal(0.0, 1.0, poles)) + offset[1]
    geom = Part.BSplineCurve()
    geom.buildFromPoles([FreeCAD.Vector(float(a) + offset[0], float(b), 0.0) for a, b in zip(x, y)], False, 3)
    return geom.toShape()


def random_walk_feature(doc, name, poles=200, rng=None, offset=(0.0, 0.0)):
    """A ``Part::Feature`` holding :func:`random_walk_edge`."""
    return shape_feature(doc, name, random_walk_edge(poles, rng, offset))

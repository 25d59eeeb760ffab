"""Edges to kernel curves: exact (rational) conversion of arcs and conics, as every feature relies on it."""
import numpy as np

from cagd_wb.occ.freecad import import_freecad
from cagd_wb.occ.shapes import edge_nurbs

FreeCAD, Part = import_freecad()
V = FreeCAD.Vector


def _on_circle(curve, center, radius):
    t = np.linspace(*curve.domain, 101)
    return np.abs(np.linalg.norm(curve.evaluate(t) - center, axis=1) - radius).max()


def test_arc_edge_converts_exactly():
    arc = Part.ArcOfCircle(Part.Circle(V(1, 2, 0), V(0, 0, 1), 3.0), 0.3, 2.9).toShape()
    c = edge_nurbs(arc)
    assert c.is_rational
    assert _on_circle(c, [1, 2, 0], 3.0) < 1e-12
    ends = c.evaluate(np.array(c.domain))
    expect = np.array([[v.X, v.Y, v.Z] for v in arc.Vertexes])
    assert np.abs(np.sort(ends, axis=0) - np.sort(expect, axis=0)).max() < 1e-12


def test_offset_feature_chain_keeps_arcs_exact():
    from cagd_wb.features.offset import core_chain
    arc = Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 2.0), 0.0, 1.5).toShape()
    line = Part.LineSegment(arc.Vertexes[-1].Point, V(-3, 4, 0)).toShape()
    chain = core_chain([arc, line])
    assert len(chain) == 2
    arcs = [c for c in chain if c.is_rational]
    assert len(arcs) == 1 and _on_circle(arcs[0], [0, 0, 0], 2.0) < 1e-12
    # one chain: each piece starts where the previous one ends
    assert np.linalg.norm(chain[0].evaluate(chain[0].domain[1]) - chain[1].evaluate(chain[1].domain[0])) < 1e-12

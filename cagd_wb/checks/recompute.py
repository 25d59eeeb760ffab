"""Bench entries for interactive work: each feature's recompute, timed through FreeCAD's own ``recompute``.

A user drags a vertex or edits a property and waits for the 3D view: that wait is one ``doc.recompute()`` of
the touched feature. Every row builds its document once (App side, in this process, as ``freecadcmd`` would),
touches the feature, and times the recompute (median of repeats). The peer of each row is the interactive
target of 0.3 s; the ratio is ``0.3 s / ours`` (above 1 meets it).

Inputs are the README tour's and the heavy ones a user meets: a planar B-spline edge of 200 poles.
"""
import numpy as np

from cagd_wb.checks._timing import median_time
from cagd_wb.checks.fixtures import random_walk_feature
from cagd_wb.occ.freecad import import_freecad

TARGET = 0.3  # seconds: the wait a user accepts after an edit


def _time_recompute(doc, feature, touch, repeats):
    """Median seconds of ``doc.recompute()`` after ``touch()`` changed an input of ``feature``."""
    def run():
        touch()
        doc.recompute()
        if "Invalid" in feature.State:
            raise RuntimeError(f"{feature.Label} failed to recompute: {feature.State}")
    run()
    return median_time(run, repeats=repeats, min_time=0.0)


def _row(name, seconds):
    return {"benchmark": f"recompute: {name}", "ours": seconds, "peer": TARGET, "peer_name": "target 0.3 s",
            "unit": "s", "higher_is_better": False}


def _jiggle(obj):
    """A touch that changes the source edge's placement a little and back, alternately."""
    FreeCAD, _ = import_freecad()
    state = {"up": False}

    def touch():
        state["up"] = not state["up"]
        obj.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 1e-3 if state["up"] else 0.0, 0), FreeCAD.Rotation())
    return touch


def bench_recompute(quick):
    """Recompute times of the curve, comb, band and band-check features on a 200-pole planar edge, of a
    quad map and of a 30 x 30 T-spline, against the interactive target."""
    FreeCAD, Part = import_freecad()
    from cagd_wb.features import curves, interval, quadmap
    repeats = 3 if quick else 5
    rows = []
    doc = FreeCAD.newDocument("CagdBenchRecompute")
    try:
        edge = random_walk_feature(doc, "Edge200", 200)
        doc.recompute()
        comb = curves.make_comb(doc, (edge, "Edge1"))
        doc.recompute()
        rows.append(_row("curvature comb (default density) on a 200-pole edge",
                         _time_recompute(doc, comb, _jiggle(edge), repeats)))
        band = interval.make_band(doc, (edge, "Edge1"), tolerance=0.5)
        doc.recompute()
        rows.append(_row("tolerance band (tol 0.5) around a 200-pole edge",
                         _time_recompute(doc, band, _jiggle(edge), repeats)))
        probe = random_walk_feature(doc, "Probe200", 200, np.random.default_rng(1), offset=(0.0, 0.2))
        doc.recompute()
        check = interval.make_check(doc, band, (probe, "Edge1"))
        doc.recompute()
        rows.append(_row("band check (default samples) of a 200-pole edge",
                         _time_recompute(doc, check, _jiggle(probe), repeats)))
        quad = quadmap.make_quad(doc, corners=[[0, 0], [4, 0], [0, 3], [5, 4]])
        doc.recompute()
        weights = {"up": False}

        def touch_quad():
            weights["up"] = not weights["up"]
            quad.Corners = [FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(4, 0, 0), FreeCAD.Vector(0, 3, 0),
                            FreeCAD.Vector(5.0 + (0.01 if weights["up"] else 0.0), 4, 0)]
        rows.append(_row("birational quad (corner moved)", _time_recompute(doc, quad, touch_quad, repeats)))
        points = curves.make_bspline(doc, points=np.random.default_rng(2).uniform(0, 100, (200, 3)))
        doc.recompute()
        state = {"up": False}

        def touch_points():
            state["up"] = not state["up"]
            pts = list(points.Points)
            pts[100] = FreeCAD.Vector(pts[100].x, pts[100].y + (0.5 if state["up"] else -0.5), pts[100].z)
            points.Points = pts
        rows.append(_row("B-spline curve of 200 poles (one pole moved)",
                         _time_recompute(doc, points, touch_points, repeats)))
        rows.extend(_tspline_rows(doc, repeats))
    finally:
        FreeCAD.closeDocument(doc.Name)
    return rows


def _tspline_rows(doc, repeats):
    """A 30 x 30 bicubic T-spline feature (from a random B-spline surface): recompute after moving one control
    point, and after inserting one point (a new T-junction)."""
    from cagd_wb.core.bspline import BSplineSurface, clamped_knots
    from cagd_wb.core.tspline import TSpline
    from cagd_wb.features import tspline as ft
    rng = np.random.default_rng(3)
    n = 30
    g = np.stack(np.meshgrid(np.linspace(0, 100, n), np.linspace(0, 100, n), indexing="ij"), axis=-1)
    pts = np.concatenate([g, rng.normal(0.0, 2.0, (n, n, 1))], axis=-1)
    ts = TSpline.from_bspline(BSplineSurface(3, 3, clamped_knots(3, n), clamped_knots(3, n), pts))
    obj = ft.make_tspline(doc, ts, name="TSpline30")
    doc.recompute()
    state = {"up": False}

    def touch_move():
        state["up"] = not state["up"]
        p = obj.Points[400]
        ft.move_point(obj, 400, (p.x, p.y, p.z + (0.5 if state["up"] else -0.5)))
    rows = [_row("T-spline 30x30 (one control point moved)", _time_recompute(doc, obj, touch_move, repeats))]
    base = ft.tspline_of(obj)
    spans = iter(range(4, n - 4))

    def touch_insert():
        i = next(spans)  # a new T-junction in another span at every repeat: each one changes the topology
        ft.insert_points(obj, [(0.5 * (base.knots_s[i] + base.knots_s[i + 1]), base.knots_t[15])])
    rows.append(_row("T-spline 30x30 (one point inserted)", _time_recompute(doc, obj, touch_insert, repeats)))
    return rows

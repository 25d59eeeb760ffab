"""Offset feature (seed ch. 8, issue 4): ``CAGD::Offset`` of edges, a wire or a sketch.

The source edges are linked (never copied) and converted to kernel B-splines through :mod:`cagd_wb.occ`; the
offset comes from :mod:`cagd_wb.core.offset`: one edge gives :meth:`OffsetCurve.trimmed` (or the certified
approximation with its loops when ``Trim`` is off), several edges in a chain give :func:`offset_wire` with the
chosen ``Join``. Results written back: the cusp points (drawn by the view provider), the proven error bound,
the largest deviation of the exact offset from ``Part.OffsetCurve`` and the pole count.
Offsets are planar: the edges must lie in a plane z = const (the XY plane of a sketch without rotation).
Every Part call (ordering edges, converting them, ``Part.OffsetCurve``, the result shape) goes through
:mod:`cagd_wb.occ.offset`; the demo geometry is in :mod:`cagd_wb.samples.offset`.
"""
import numpy as np

from cagd_wb.core.offset import JOINS, OffsetCurve, erased_by_offset, offset_wire
from cagd_wb.errors import GeometryError, SelectionError, ToleranceError
from cagd_wb.features.base import Prop, ProxyBase, report, sub_links
from cagd_wb.occ.freecad import import_freecad
from cagd_wb.occ import shapes
from cagd_wb.occ.offset import edge_curve, occ_offset_points, pieces_shape, reverse, sorted_edge_groups


def source_edges(links):
    """The ``Part.Edge`` list of a PropertyLinkSubList value: named edges, or every edge of an object."""
    edges = [e for _, e in shapes.linked_edges(links)]
    if not edges:
        raise SelectionError("no edges to offset: link edges, a wire or a sketch in Source")
    return edges


def _end(c, which):
    """The start (``which`` 0) or end (1) point of a kernel B-spline: its end pole where the knots are clamped
    (evaluating a 200-pole spline first built all its Bézier pieces), else evaluated."""
    p, k = c.degree, np.asarray(c.knots)
    ends = k[:p + 1] if which == 0 else k[-p - 1:]
    if np.all(ends == ends[0]):
        return np.array(c.points[0 if which == 0 else -1], dtype=float)
    return c.evaluate(c.domain[which])


def core_chain(edges):
    """Kernel B-splines of the edges, ordered and oriented into one chain (end of each = start of the next)."""
    groups = sorted_edge_groups(edges)
    if len(groups) != 1:
        raise GeometryError(f"the edges form {len(groups)} separate chains; offset one connected chain at a time")
    chain, prev_end = [], None
    for e in groups[0]:
        # Exact (rational where needed): Curve.toBSpline(first, last) approximates arcs (~4e-8 mm off).
        c = edge_curve(e)
        if prev_end is not None:
            start, end = _end(c, 0), _end(c, 1)
            if np.linalg.norm(end - prev_end) < np.linalg.norm(start - prev_end):
                c = reverse(c)
        elif len(groups[0]) > 1:
            nxt = groups[0][1]
            pts = [np.array([v.X, v.Y, v.Z]) for v in nxt.Vertexes]
            start, end = _end(c, 0), _end(c, 1)
            if min(np.linalg.norm(start - p) for p in pts) < min(np.linalg.norm(end - p) for p in pts):
                c = reverse(c)
        prev_end = _end(c, 1)
        chain.append(c)
    return chain


def is_closed_chain(chain):
    """Does the chain end where it starts (a closed loop: a circle, a rectangle sketch)?"""
    start, end = _end(chain[0], 0), _end(chain[-1], 1)
    scale = max(1.0, max(float(np.abs(c.points).max()) for c in chain))
    return bool(np.linalg.norm(start - end) <= 1e-7 * scale)


def occ_deviation(curve, distance, samples=64, offset=None):
    """Largest distance between our exact offset and ``Part.OffsetCurve`` at ``samples`` parameters
    (``offset``: the ``OffsetCurve(curve, distance)`` when the caller has it already)."""
    oc = OffsetCurve(curve, distance) if offset is None else offset
    t = np.linspace(*oc.domain, samples)
    ours = oc.evaluate(t)[:, :2]
    return float(np.abs(ours - occ_offset_points(curve, distance, t)).max())


class OffsetProxy(ProxyBase):
    TYPE = "CAGD::Offset"
    ICON = "CAGD_Offset"
    VIEW_PROVIDER = "cagd_wb.gui.viewproviders.offset:ViewProviderOffset"
    PROPERTIES = [
        Prop("App::PropertyLinkSubListGlobal", "Source", "Offset",
             "edges, a wire or a sketch to offset (one connected chain, in a plane z = const)"),
        Prop("App::PropertyFloat", "Distance", "Offset",
             "signed distance: positive on the right of the direction of travel (outside of a counter-clockwise "
             "profile)", 1.0),
        Prop("App::PropertyFloat", "Tolerance", "Offset",
             "largest distance between the B-spline result and the exact offset (proven)", 1e-3),
        Prop("App::PropertyEnumeration", "Join", "Offset", "how gaps at corners are closed: arc, miter, extension",
             "arc", choices=JOINS),
        Prop("App::PropertyBool", "Trim", "Offset", "remove local loops and self-intersections", True),
        Prop("App::PropertyVectorList", "CuspPoints", "Result", "points where the offset has a cusp", [], 1),
        Prop("App::PropertyFloat", "ErrorBound", "Result", "proven bound of the distance to the exact offset",
             0.0, 1),
        Prop("App::PropertyFloat", "DeviationOCC", "Result",
             "largest distance between the exact offset and Part.OffsetCurve (sampled)", 0.0, 1),
        Prop("App::PropertyInteger", "Poles", "Result", "control points of the result", 0, 1),
        Prop("App::PropertyString", "Status", "Result",
             "what the last recompute found (for example that an inward offset erases the whole loop)", "", 1),
    ]

    def build(self, obj):
        FreeCAD, _ = import_freecad()
        d, tol = float(obj.Distance), float(obj.Tolerance)
        if not np.isfinite(tol) or tol <= 0:
            raise ToleranceError(f"Tolerance must be > 0, got {tol}")
        if not np.isfinite(d):
            raise GeometryError(f"Distance must be a finite number, got {d}")
        chain = core_chain(source_edges(obj.Source))
        z = float(chain[0].points[0, 2]) if chain[0].points.shape[1] == 3 else 0.0
        erased = erased_by_offset(chain, d) if d != 0.0 and obj.Trim and is_closed_chain(chain) else None
        if erased is not None:
            # Nothing is left: an empty shape, and the reason in Status and the Report view.
            msg = f"offset {d:g} erases the whole loop (inradius {erased:.6g}); the result is empty"
            for name, value in (("CuspPoints", []), ("ErrorBound", 0.0), ("DeviationOCC", 0.0), ("Poles", 0),
                                ("Status", msg)):
                self._set(obj, name, value)
            report("warning", f"{obj.Label}: {msg}")
            return pieces_shape([])
        cusps, bound, dev = [], 0.0, 0.0
        # One OffsetCurve an edge: it keeps its cusps and approximations (an immutable value), which the
        # trimming and the reported bound then reuse instead of recomputing them.
        offsets = [OffsetCurve(c, d) for c in chain]
        if d != 0.0:
            for c, oc in zip(chain, offsets):
                cusps.extend(oc.evaluate(oc.cusps()).reshape(-1, oc.evaluate(oc.domain[0]).size))
                dev = max(dev, occ_deviation(c, d, offset=oc))
        if len(chain) == 1:
            oc = offsets[0]
            if obj.Trim:
                pieces, bound = oc.trimmed(tol)   # the proven bound of the approximation they are cut from
            else:
                spline, bound = oc.approximate(tol)
                pieces = [spline]
        else:
            pieces = offset_wire(chain, d, tol, join=str(obj.Join))
            bound = tol if d != 0.0 else 0.0
        if not pieces:
            raise GeometryError("the trimmed offset is empty (the distance exceeds the profile's size)")
        self._set(obj, "CuspPoints", [FreeCAD.Vector(float(p[0]), float(p[1]), float(p[2]) if len(p) > 2 else z)
                                      for p in cusps])
        self._set(obj, "ErrorBound", float(bound))
        self._set(obj, "DeviationOCC", float(dev))
        self._set(obj, "Poles", int(sum(p.points.shape[0] for p in pieces)))
        self._set(obj, "Status", f"{len(pieces)} piece{'s' if len(pieces) != 1 else ''}")
        return pieces_shape(pieces)

    @staticmethod
    def _set(obj, name, value):
        if getattr(obj, name) != value:
            setattr(obj, name, value)


def make_offset(doc, source, distance=1.0, tolerance=1e-3, join="arc", trim=True, name="Offset"):
    """An offset of ``source = [(obj, ["Edge1", ...]), (sketch, [])]`` (or one object / one pair)."""
    links = sub_links(source)
    obj = OffsetProxy.create(doc, name, label="Offset")
    obj.Source = links
    obj.Distance = float(distance)
    obj.Tolerance = float(tolerance)
    obj.Join = str(join)
    obj.Trim = bool(trim)
    return obj

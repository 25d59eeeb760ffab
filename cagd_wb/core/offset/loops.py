"""Loops erased by an inward offset: the inradius of a closed chain of planar curves.

Public: :func:`loop_inradius`, :func:`erased_by_offset`.
"""
import numpy as np

from cagd_wb.core.bezier import BezierCurve
from cagd_wb.core.bspline import BSplineCurve
from cagd_wb.core.offset.base import bezier_pieces, planar
from cagd_wb.core.offset.distance import distance_to_curve
from cagd_wb.core.validate import as_real
from cagd_wb.errors import GeometryError

def _polyline(curves, per_span=64):
    """Points along a chain of planar curves (``per_span`` chords a Bézier span), and the largest distance
    of a chord's midpoint parameter from its chord (the polyline's deviation, estimated at the midpoints)."""
    pts, dev = [], 0.0
    for c in curves:
        for bez in bezier_pieces(c):
            a, b = bez.interval
            u = np.linspace(a, b, 2 * per_span + 1)
            v = bez.evaluate(u)[:, :2]
            ends, mids = v[::2], v[1::2]
            dev = max(dev, float(np.linalg.norm(mids - 0.5 * (ends[1:] + ends[:-1]), axis=1).max()))
            pts.append(ends if not pts else ends[1:])
    return np.vstack(pts), dev


def _polyline_distance(q, poly):
    """Distance from points q (G, 2) to a closed polyline (S+1, 2 with last = first), and inside flags."""
    a, b = poly[:-1], poly[1:]
    ab = b - a
    L2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    out = np.empty(len(q))
    inside = np.zeros(len(q), dtype=bool)
    step = max(1, 2 ** 18 // max(len(a), 1))     # (step, chords) temporaries of at most 2 MiB each
    for s in range(0, len(q), step):
        qq = q[s:s + step, None, :]
        t = np.clip(np.einsum("gij,ij->gi", qq - a[None], ab) / L2, 0.0, 1.0)
        foot = a[None] + t[..., None] * ab[None]
        out[s:s + step] = np.sqrt(np.min(np.sum((qq - foot) ** 2, axis=2), axis=1))
        # Even-odd rule: crossings of the ray to +x.
        y0, y1 = a[None, :, 1], b[None, :, 1]
        cross = (y0 > qq[..., 1]) != (y1 > qq[..., 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = a[None, :, 0] + (qq[..., 1] - y0) * ab[None, :, 0] / (y1 - y0)
        inside[s:s + step] = (np.sum(cross & (xc > qq[..., 0]), axis=1) % 2) == 1
    return out, inside


_DIRS = np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [1, -1], [-1, 1], [-1, -1]], dtype=float)


def _pattern_search(best, r, step, stop, value, steps):
    """Maximize ``value`` (points (8, 2) -> values (8,)) from ``best`` by the 8-direction pattern search."""
    for _ in range(steps):
        cand = best + step * _DIRS
        v = value(cand)
        k = int(np.argmax(v))
        if v[k] > r:
            best, r = cand[k], float(v[k])
        else:
            step *= 0.5
            if step < stop:
                break
    return best, r


def _loop_polyline(curves, chords=1024):
    """``(2-D curves, closed polyline, its chord deviation, orientation)`` of a closed chain."""
    if isinstance(curves, (BezierCurve, BSplineCurve)):
        curves = [curves]
    flat = [planar(c)[0] for c in curves]
    if not flat:
        raise GeometryError("curves: a loop needs at least one curve")
    spans = sum(len(bezier_pieces(c)) for c in flat)
    poly, dev = _polyline(flat, per_span=max(2, min(64, chords // max(spans, 1))))
    poly = np.vstack([poly, poly[:1]])
    area = 0.5 * float(np.sum(poly[:-1, 0] * poly[1:, 1] - poly[1:, 0] * poly[:-1, 1]))
    return flat, poly, dev, (1 if area >= 0 else -1)


def loop_inradius(curves, refine=False):
    """``(radius, centre, orientation)`` of a closed chain of planar curves: the radius of the largest circle
    inside the loop (its inradius: an inward offset by at least this much leaves nothing), the circle's
    centre, and +1 for a counter-clockwise loop, -1 for a clockwise one.

    The centre is searched on a polyline of about 1024 chords (at most 64 a span; a 32 x 32 grid, then a
    pattern search); the radius is the exact distance from that centre to the curves
    (:func:`distance_to_curve`), so it is a lower bound of the inradius, within about the polyline's chord
    deviation of it. ``refine``: search on a polyline of 8192 chords instead. Bounded work:
    ``O((grid + 1600) x chords)`` and one exact distance.
    """
    flat, poly, dev, orient = _loop_polyline(curves, 8192 if refine else 1024)
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    g = np.linspace(0.0, 1.0, 34)[1:-1]
    gx, gy = np.meshgrid(lo[0] + g * (hi[0] - lo[0]), lo[1] + g * (hi[1] - lo[1]))
    q = np.stack([gx.ravel(), gy.ravel()], axis=1)
    dist, inside = _polyline_distance(q, poly)
    if not inside.any():
        return 0.0, 0.5 * (lo + hi), orient
    k = int(np.argmax(np.where(inside, dist, -1.0)))
    scale = max(1.0, float(np.abs(poly).max()))

    def on_polyline(c):
        d2, in2 = _polyline_distance(c, poly)
        return np.where(in2, d2, -1.0)

    best, _ = _pattern_search(q[k], float(dist[k]), float(np.max(hi - lo)) / 33, 1e-12 * scale, on_polyline, 200)
    r = min(distance_to_curve(b, best) for b in flat)
    return float(r), best, orient


def erased_by_offset(curves, distance):
    """The inradius when an offset by ``distance`` erases a closed chain of planar curves, else None.

    An inward offset (``distance < 0`` for a counter-clockwise loop, > 0 for a clockwise one: positive is the
    right of travel) by at least the inradius leaves nothing but, at equality, a degenerate medial point or
    segment. Decided on the exact distance from the best centre found (:func:`loop_inradius`, on a finer
    polyline when the distance is within 1 % of it), to ``1e-9`` of the profile's size.
    """
    d = as_real(distance, "distance")
    if d * _loop_polyline(curves)[3] >= 0:
        return None        # outward: nothing to erase (and no inradius search)
    r, _, orient = loop_inradius(curves)
    scale = max(1.0, max(float(np.abs(planar(c)[0].points).max()) for c in curves))
    eps = 1e-9 * scale
    if abs(d) < r - eps and abs(d) < 0.99 * r:
        return None
    if abs(d) < r - eps or abs(d) < 1.01 * r:
        r = loop_inradius(curves, refine=True)[0]
    return r if abs(d) >= r - eps else None



"""Bézier extraction of a B-spline curve for intersection: every span at once, by blossoms (§6.3, §6.11).

The Bézier points of the segment on the span ``[t_i, t_(i+1)]`` are the blossom values
``b_k = f(t_i, ..., t_i, t_(i+1), ..., t_(i+1))`` (p - k times t_i, k times t_(i+1); §6.11). The de Boor
recursion with a different argument on each level evaluates them; here it runs on all spans and all k at once
(arrays ``(spans, p+1, p+1-r, dim)``), p levels of a few numpy operations each, instead of one Boehm insertion
(§6.7) after another, each of which copies the whole control polygon. Every step is a convex combination
(the arguments lie in the span), as with knot insertion; where an argument equals a knot the factor is exactly
0 or 1, so clamped ends and control points at knots of multiplicity p come out bit-exact.
"""
import numpy as np

__all__ = ["bezier_pieces", "spline_points"]


def bezier_pieces(degree, knots, h):
    """``(H, lo, hi)``: homogeneous Bézier points ``H (S, p+1, d)`` of the S nonempty spans of the domain
    ``[t_p, t_(n+1)]`` of the B-spline with homogeneous control points ``h (n+1, d)``, and the spans' ends."""
    p = int(degree)
    t = np.asarray(knots, dtype=float)
    n = h.shape[0] - 1
    spans = np.arange(p, n + 1)
    spans = spans[t[spans + 1] > t[spans]]
    lo, hi = t[spans], t[spans + 1]
    k = np.arange(p + 1)
    # d[s, k, j] = P_(i-p+j) of span s (the same for every k).
    d = h[spans[:, None] + np.arange(-p, 1)[None, :]]                      # (S, p+1, dim)
    d = np.broadcast_to(d[:, None], (spans.size, p + 1, p + 1, h.shape[1])).copy()
    for r in range(1, p + 1):
        # Level r uses t_(i+1) for the first k arguments, t_i for the others (the blossom is symmetric);
        # d_j <- (1 - a_j) d_(j-1) + a_j d_j for j = r..p, a_j = (u - t_(i-p+j)) / (t_(i+j-r+1) - t_(i-p+j)).
        u = np.where(r <= k[None, :], hi[:, None], lo[:, None])           # (S, p+1)
        j = np.arange(r, p + 1)
        left = t[spans[:, None] - p + j[None, :]]                           # (S, p+1-r)
        right = t[spans[:, None] + j[None, :] - r + 1]
        alpha = ((u[:, :, None] - left[:, None, :]) / (right - left)[:, None, :])[..., None]
        d[:, :, r:] = (1 - alpha) * d[:, :, r - 1:-1] + alpha * d[:, :, r:]
    return d[:, :, p], lo, hi


def spline_points(curve, u):
    """Points ``(len(u), dim)`` of a B-spline curve at the parameters ``u`` by de Boor's algorithm (§6.2),
    vectorized over u, without a Bézier extraction (a few points of a long curve cost O(p^2) each)."""
    p = curve.degree
    t = np.asarray(curve.knots, dtype=float)
    h = curve.homogeneous()
    n = h.shape[0] - 1
    u = np.atleast_1d(np.asarray(u, dtype=float))
    # The span t_i <= u < t_(i+1) within [p, n]; the domain's right end belongs to the last nonempty span.
    span = np.clip(np.searchsorted(t, u, side="right") - 1, p, n)
    last = p + int(np.flatnonzero(t[p + 1:n + 2] > t[p:n + 1])[-1])
    span = np.minimum(span, last)
    d = h[span[:, None] + np.arange(-p, 1)[None, :]].copy()                # (m, p+1, dim+1)
    for r in range(1, p + 1):
        j = np.arange(r, p + 1)
        left = t[span[:, None] - p + j[None, :]]
        right = t[span[:, None] + j[None, :] - r + 1]
        alpha = ((u[:, None] - left) / (right - left))[..., None]
        d[:, r:] = (1 - alpha) * d[:, r - 1:-1] + alpha * d[:, r:]
    out = d[:, p]
    return out[:, :-1] if curve.weights is None else out[:, :-1] / out[:, -1:]

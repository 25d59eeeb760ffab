"""T-spline blending functions (seed (15.9)-(15.11)) and their refinement (§6.14.2, (15.14)-(15.17)).

A blending function is ``B_i(s, t) = N[s_i0 .. s_i,p+1](s) N[t_i0 .. t_i,q+1](t)``, the product of two
univariate B-spline basis functions over local knot vectors of ``p + 2`` knots.
"""
import numpy as np


def basis_function(knots, s):
    """``N[s_0, ..., s_(n+1)](s)`` of degree n = len(knots) - 2 (§6.14.2), vectorized over ``s``.

    ``knots`` may be ``(n+2,)`` (one function) or ``(m, n+2)`` (one function per parameter, same
    length as ``s``). Cox-de Boor recurrence (6.14) with the half-open convention, except that the
    right end of the support counts as inside when the last knot interval is non-empty (so that a
    function ending on the domain boundary takes its limit value there).
    """
    k = np.asarray(knots, dtype=float)
    s = np.atleast_1d(np.asarray(s, dtype=float))
    if k.ndim == 1:
        k = np.broadcast_to(k, (s.size, k.size))
    n = k.shape[1] - 2
    # degree 0 pieces
    b = ((k[:, :-1] <= s[:, None]) & (s[:, None] < k[:, 1:])).astype(float)
    at_end = (s == k[:, -1])
    if at_end.any():
        rows = np.nonzero(at_end)[0]
        for r in rows:
            idx = np.nonzero(k[r, :-1] < k[r, -1])[0]
            if idx.size:
                b[r, idx[-1]] = 1.0
    for d in range(1, n + 1):
        nb = np.zeros((s.size, b.shape[1] - 1))
        for i in range(b.shape[1] - 1):
            den1 = k[:, i + d] - k[:, i]
            den2 = k[:, i + d + 1] - k[:, i + 1]
            with np.errstate(divide="ignore", invalid="ignore"):
                a1 = np.where(den1 > 0, (s - k[:, i]) / np.where(den1 > 0, den1, 1), 0.0)
                a2 = np.where(den2 > 0, (k[:, i + d + 1] - s) / np.where(den2 > 0, den2, 1), 0.0)
            nb[:, i] = a1 * b[:, i] + a2 * b[:, i + 1]
        b = nb
    return b[:, 0]


def bezier_coefficients(knots, x0, x1):
    """Bernstein coefficients of ``N[knots]`` on ``[x0, x1]``, for many functions at once.

    ``knots`` ``(m, n+2)``, ``x0``, ``x1`` ``(m,)`` with ``x0 < x1`` inside one knot interval of each
    function (or outside its support, giving zeros). The function is the scalar B-spline with knots
    ``[s_0]*n + knots + [s_(n+1)]*n`` and coefficient 1 at position n; coefficient l on ``[x0, x1]`` is
    its blossom ``f(x0^(n-l), x1^l)`` (§6.14: basis functions as explicit B-spline curves, evaluated by
    the polar form), computed by de Boor's algorithm on the span that holds ``[x0, x1]``.
    Returns ``(m, n+1)``.
    """
    k = np.asarray(knots, dtype=float)
    m, n = k.shape[0], k.shape[1] - 2
    x0 = np.asarray(x0, dtype=float)
    x1 = np.asarray(x1, dtype=float)
    K = np.concatenate([np.repeat(k[:, :1], n, axis=1), k, np.repeat(k[:, -1:], n, axis=1)], axis=1)
    mid = 0.5 * (x0 + x1)
    # span mu with K[mu] <= mid < K[mu+1], searched among n .. 2n (the spans of the support)
    mu = n + np.sum(k[:, 1:n + 1] <= mid[:, None], axis=1)
    inside = (mid > k[:, 0]) & (mid < k[:, -1])
    rows = np.arange(m)
    out = np.zeros((m, n + 1))
    for l in range(n + 1):
        args = [x0] * (n - l) + [x1] * l
        # control points d_(mu-n .. mu): 1 at index n, else 0
        d = np.zeros((m, n + 1))
        for jj in range(n + 1):
            d[:, jj] = (mu - n + jj == n).astype(float)
        for r in range(1, n + 1):
            u = args[r - 1]
            for jj in range(n, r - 1, -1):
                j = mu - n + jj
                lo = K[rows, j]
                hi = K[rows, j + n + 1 - r]
                den = hi - lo
                with np.errstate(divide="ignore", invalid="ignore"):
                    al = np.where(den > 0, (u - lo) / np.where(den > 0, den, 1), 0.0)
                d[:, jj] = (1 - al) * d[:, jj - 1] + al * d[:, jj]
        out[:, l] = np.where(inside, d[:, n], 0.0)
    return out


def split(knots, pos, k):
    """Insert knot value ``k`` after position ``pos`` of a local knot vector ``s_0 .. s_(n+1)`` (§6.14.2).

    ``N[s](x) = c N[s_0..s_pos, k, .., s_n](x) + d N[s_1..s_pos, k, .., s_(n+1)](x)`` with
    ``c = (k - s_0)/(s_n - s_0)`` unless the knot lands after ``s_n`` (then ``c = 1``) and
    ``d = (s_(n+1) - k)/(s_(n+1) - s_1)`` unless it lands before ``s_1`` (then ``d = 1``): these are
    (15.14)-(15.17) for cubics. A coefficient whose new function has an empty support is 0.
    Returns ``(c, d)``.
    """
    s = [float(x) for x in knots]
    n = len(s) - 2
    if pos >= n:
        c = 1.0
    else:
        den = s[n] - s[0]
        c = (k - s[0]) / den if den > 0 else 0.0
    if pos <= 0:
        d = 1.0
    else:
        den = s[n + 1] - s[1]
        d = (s[n + 1] - k) / den if den > 0 else 0.0
    return c, d


def refine_1d(knots_idx, target_idx, values):
    """Write ``N[values[knots_idx]]`` in the basis over every length-(n+2) window of ``target_idx``.

    ``knots_idx`` must be a subsequence of the sorted index list ``target_idx`` with the same ends.
    Returns ``{start position in target_idx: coefficient}`` from repeated :func:`split` (knot
    insertion of the missing indices, left to right).
    """
    pieces = {tuple(knots_idx): 1.0}
    target = list(target_idx)
    for t in target:
        new = {}
        for vec, coef in pieces.items():
            if t in vec or t < vec[0] or t > vec[-1]:
                new[vec] = new.get(vec, 0.0) + coef
                continue
            pos = max(i for i, x in enumerate(vec) if x < t)
            c, d = split(values[list(vec)], pos, values[t])
            v1 = vec[:pos + 1] + (t,) + vec[pos + 1:-1]
            v2 = vec[1:pos + 1] + (t,) + vec[pos + 1:]
            if c:
                new[v1] = new.get(v1, 0.0) + coef * c
            if d:
                new[v2] = new.get(v2, 0.0) + coef * d
        pieces = new
    where = {x: i for i, x in enumerate(target)}
    return {where[v[0]]: c for v, c in pieces.items()}

"""Interval Taylor series of the offset for the band protocol of :mod:`cagd_wb.core.interval_approx`
(:meth:`OffsetCurve.derivative_bounds_many`): enclosures of ``O^(k)`` over parameter cells (ch. 12).

``P^(j)`` is enclosed over each cell by interval de Casteljau on the base's hodographs (12.68)-(12.69); the
Cauchy product gives ``S = P'.P'``, the power recurrence ``n s_0 r_n = sum_(j=1..n) (j/2 - n) s_j r_(n-j)``
gives ``R = S^(-1/2)``, and ``O^(k) = P^(k) + d k! (J P' R)_k`` (8.2).
"""
import math

import numpy as np

from cagd_wb.core.interval import Interval, Spans, provider_for, round_up
from cagd_wb.errors import CertificationError


def span_providers(base2):
    """``[(T0, T1, single-span interval provider)]`` for the Bézier spans of the 2-D base ``base2``."""
    whole = provider_for(base2)
    # The provider works on the curve divided by ``unit`` (a power of two): undo it exactly here.
    u = float(getattr(whole, "unit", 1.0))
    scale = np.concatenate([np.full(whole.dim, u), [1.0]])
    return [(T0, T1, Spans([(T0, T1, Interval.trusted(H.lo * scale, H.hi * scale))], whole.rational, [T0, T1]))
            for T0, T1, H in whole.spans]


def _offset_series(enc, K, d):
    """Interval Taylor arithmetic: from enclosures ``enc[j]`` of ``P^(j)`` (j <= K + 1, Interval (M, 2)) the
    enclosures of ``O^(j)``, j = 0..K, as (lo, hi) arrays (K+1, M, 2); ``ok`` (M,) False where ``|P'|`` may be 0.
    """
    fact = [float(math.factorial(j)) for j in range(K + 1)]
    # Taylor coefficients of P' at any t of the cell: P^(j+1)(t) / j! (factorials are exact doubles).
    dx = [enc[j + 1][:, 0] / fact[j] for j in range(K + 1)]
    dy = [enc[j + 1][:, 1] / fact[j] for j in range(K + 1)]
    s = []
    for n in range(K + 1):                        # S = P'.P' (Cauchy product, symmetric terms once)
        acc = None
        for i in range((n + 1) // 2):
            term = (dx[i] * dx[n - i] + dy[i] * dy[n - i]) * 2.0
            acc = term if acc is None else acc + term
        if n % 2 == 0:
            h = n // 2
            sq = dx[h] ** 2 + dy[h] ** 2
            acc = sq if acc is None else acc + sq
        s.append(acc)
    ok = s[0].lo > 0
    s0 = Interval.trusted(np.where(ok, s[0].lo, 1.0), np.where(ok, s[0].hi, 1.0))
    r = [s0.sqrt().reciprocal()]                 # R = S^(-1/2): n s_0 r_n = sum_j (j/2 - n) s_j r_(n-j)
    for n in range(1, K + 1):
        acc = None
        for j in range(1, n + 1):
            term = (s[j] * r[n - j]) * (0.5 * j - n)
            acc = term if acc is None else acc + term
        r.append(acc / (s0 * float(n)))
    lo = np.empty((K + 1,) + enc[0].shape)
    hi = np.empty_like(lo)
    dd = Interval(d)
    for k in range(K + 1):
        nx = ny = None                           # N_k = (J P' R)_k, J(x, y) = (y, -x)
        for i in range(k + 1):
            tx, ty = dy[i] * r[k - i], dx[i] * r[k - i]
            nx = tx if nx is None else nx + tx
            ny = ty if ny is None else ny + ty
        scale = dd * fact[k]
        ox = enc[k][:, 0] + scale * nx
        oy = enc[k][:, 1] - scale * ny
        lo[k] = np.stack([ox.lo, oy.lo], axis=1)
        hi[k] = np.stack([ox.hi, oy.hi], axis=1)
    return lo, hi, ok


def offset_series_bounds(prov, ua, ub, k, d):
    """Enclosures (lo, hi), each (M, 2), of ``O^(k)`` over cells ``[ua, ub]`` inside one span.

    Cells of positive width also get the mean value form ``O^(k)(m) + O^(k+1)([t]) ([t] - m)`` (12.21)-(12.24)
    and keep the intersection of both: the direct series overestimates the width of ``O^(k)([t])`` by a
    factor of a few hundred (dependency), the mean value form only by that of the radius times ``O^(k+1)``.
    """
    m = ua.size
    with np.errstate(all="ignore"):
        try:
            if d == 0.0:
                e = prov.cell_bounds(ua, ub, k)
                return e.lo, e.hi
            wide = ub > ua
            K = k + 1 if wide.any() else k
            enc = [prov.cell_bounds(ua, ub, j) for j in range(K + 2)]
            lo_all, hi_all, ok = _offset_series(enc, K, d)
            lo, hi = lo_all[k], hi_all[k]
            if K > k:
                w = np.flatnonzero(wide)
                mid = np.clip(0.5 * ua[w] + 0.5 * ub[w], ua[w], ub[w])
                rad = round_up(np.maximum(round_up(mid - ua[w]), round_up(ub[w] - mid)))
                penc = [prov.cell_bounds(mid, mid, j) for j in range(k + 2)]
                plo, phi, pok = _offset_series(penc, k, d)
                der = Interval.trusted(lo_all[k + 1][w], hi_all[k + 1][w])
                mv = Interval.trusted(plo[k], phi[k]) + der * Interval.trusted(-rad[:, None], rad[:, None])
                good = pok & ok[w]
                g = w[good]
                lo[g] = np.maximum(lo[g], mv.lo[good])
                hi[g] = np.minimum(hi[g], mv.hi[good])
        except CertificationError:
            if m == 1:
                return np.full((1, 2), -np.inf), np.full((1, 2), np.inf)
            parts = [offset_series_bounds(prov, ua[i:i + 1], ub[i:i + 1], k, d) for i in range(m)]
            return np.vstack([p[0] for p in parts]), np.vstack([p[1] for p in parts])
    bad = ~ok | np.isnan(lo).any(axis=1) | np.isnan(hi).any(axis=1)
    lo[bad], hi[bad] = -np.inf, np.inf
    return lo, hi


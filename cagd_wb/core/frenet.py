"""The Frenet frame, curvature and curvature combs from derivatives (seed §2.9.3, §2.11): the kernel's one
rule for regular points, cusps and zero-length legs, invariant under the scale of the curve.

Used by every curve class (:class:`cagd_wb.core.bezier.BezierCurve`, :class:`cagd_wb.core.bspline.BSplineCurve`,
offsets) and re-exported by :mod:`cagd_wb.core.bezier`.
"""
import math

import numpy as np

from cagd_wb.core.validate import as_real
from cagd_wb.errors import GeometryError

EPS = np.finfo(float).eps
#: Highest derivative order the cusp rule of :func:`frenet` looks at (exact for degrees up to it).
MAX_CUSP_ORDER = 64

_TAYLOR = [1.0] + [2.0 * math.factorial(j) ** 2 / math.factorial(2 * j) for j in range(1, MAX_CUSP_ORDER + 1)]


def frenet(ders, vanish=None, side=1):
    """Unit tangent, unit normal and curvature from derivatives: the kernel's one rule, cusps included.

    ``ders`` is ``[P', P'', ..., P^(K)]`` (K >= 2), each of shape ``(N, dim)`` (or ``(dim,)``); ``vanish``
    holds K thresholds under which ``|P^(k)|`` counts as zero (default: exact zeros only); ``side`` is +1
    (the limit from increasing parameters: how the curve leaves the point) or -1 (how it arrives), a
    scalar or one a row. Returns ``(T, N, kappa)`` of shapes ``(N, dim), (N, dim), (N,)``; never NaN.

    - Regular point (``|P'|`` above its threshold): ``T = P'/|P'|``, ``kappa = |P' x P''| / |P'|^3``
      (§2.9.3), signed (positive turning left) for planar curves.
    - Cusp or zero-length leg (``P' = 0``): let ``P^(j)`` be the first derivative that does not vanish
      and ``P^(m)`` the first after it with a component ``b`` normal to ``P^(j)`` (above its threshold
      and 8 eps of its size). Near the point ``P(t+h) - P(t) = P^(j) h^j/j! + b h^m/m! + ...``, so T is
      the direction of ``P^(j)`` (reversed when arriving with j even) and the limit of the curvature is
      ``2 (j!)^2/(2j)! |b| / |P^(j)|^2`` if m = 2j, 0 if m > 2j or no such m (straight to that order),
      and infinite if m < 2j (a true cusp: +-inf for planar curves, by the side the curve bends to).
      All derivatives vanishing (a point) gives T = N = 0 and kappa = 0.
    - N: for planar curves T turned left by 90 degrees (so ``kappa N`` is the curvature vector); in
      3-D and higher the principal normal (towards the bending side), zero where the curve is straight.

    Derivatives are scaled a row and an order at a time by powers of two before any product, so the
    result is the same for a curve of size 1e-300 or 1e300 (the curvature scales as 1/size, exactly).
    """
    d = np.asarray(ders, dtype=float)
    if d.ndim == 2:
        d = d[:, None, :]
    if d.ndim != 3 or d.shape[0] < 2:
        raise GeometryError(f"ders: expected [P', P'', ...] of shape (K >= 2, N, dim), got {d.shape}")
    d = d[:MAX_CUSP_ORDER]
    k_count, rows, dim = d.shape
    thr = np.zeros((k_count, rows)) if vanish is None else \
        np.broadcast_to(np.asarray(vanish, dtype=float)[:k_count].reshape(k_count, -1), (k_count, rows))
    side = np.broadcast_to(np.where(np.asarray(side) < 0, -1, 1), (rows,))
    orders = np.arange(1, k_count + 1)
    # Arriving (side -1) is leaving along the reversed parameter: P^(k) -> (-1)^k P^(k).
    flip = np.where(side[None, :] < 0, np.where(orders[:, None] % 2 == 1, -1.0, 1.0), 1.0)
    d = d * flip[..., None]
    ex = np.frexp(np.abs(d).max(axis=2))[1]                      # (K, N): |P^(k)| = 2**ex * |dn|
    dn = np.ldexp(d, -ex[..., None])
    norms = np.linalg.norm(dn, axis=2)
    alive = np.ldexp(norms, ex) > thr
    has_j = alive.any(axis=0)
    j = np.argmax(alive, axis=0)                                  # 0-based: order j+1
    r = np.arange(rows)
    nj = np.where(has_j, norms[j, r], 1.0)
    e = np.where(has_j[:, None], dn[j, r] / nj[:, None], 0.0)    # unit direction of P^(j)
    # Components of every order normal to e, and whether they count (above threshold and rounding of e).
    perp = dn - np.einsum("knd,nd->kn", dn, e)[..., None] * e[None]
    pn = np.linalg.norm(perp, axis=2)
    if dim == 2:
        cross = e[None, :, 0] * dn[..., 1] - e[None, :, 1] * dn[..., 0]
        pn = np.abs(cross)
    later = orders[:, None] > (j + 1)[None, :]
    regular = j == 0
    # At a regular point any normal component counts (the plain formula); at a cusp only one above the
    # rounding of its evaluation and of the direction e.
    noise = np.where(regular[None, :], -1.0, thr)
    relative = np.where(regular[None, :], 0.0, 8 * EPS * norms)
    bent = later & (np.ldexp(pn, ex) > noise) & (pn > relative) & has_j[None, :]
    has_m = bent.any(axis=0)
    m = np.argmax(bent, axis=0)
    jj, mm = j + 1, m + 1
    with np.errstate(over="ignore", under="ignore"):
        finite = np.ldexp(np.array(_TAYLOR)[np.minimum(jj, MAX_CUSP_ORDER)] * pn[m, r] / nj ** 2,
                          ex[m, r] - 2 * ex[j, r])
    kappa = np.where(~has_m | (mm > 2 * jj), 0.0, np.where(mm == 2 * jj, finite, np.inf))
    kappa = np.where(has_j, kappa, 0.0)
    if dim == 2:
        kappa = kappa * np.where(has_m & (cross[m, r] < 0), -1.0, 1.0)
    return _oriented_frame(e, perp[m, r], has_m, kappa, side)


def _oriented_frame(e, pm, has_m, kappa, side):
    """``(T, N, kappa)`` from the leaving direction ``e``, the bending component ``pm`` and the side: planar
    curves turn T left for N and flip all three when arriving; in 3-D N is the unit bending direction."""
    if e.shape[1] == 2:
        nrm = np.stack([-e[:, 1], e[:, 0]], axis=1)
        back = side < 0
        tan = np.where(back[:, None], -e, e)
        nrm = np.where(back[:, None], -nrm, nrm)
        return tan, nrm, np.where(back, -kappa, kappa) + 0.0
    tan = np.where((side < 0)[:, None], -e, e)
    pm_norm = np.linalg.norm(pm, axis=1)
    nrm = np.where((has_m & (pm_norm > 0))[:, None], pm / np.where(pm_norm > 0, pm_norm, 1.0)[:, None], 0.0)
    return tan, nrm, kappa + 0.0


def curvature_from_derivatives(d1, d2, *higher, vanish=None, side=1):
    """Curvature from first and second (and optionally higher) derivatives, shape ``(N,)``; signed for
    planar curves. The rule of :func:`frenet`: pass the derivatives up to the degree for the exact limit
    at cusps (missing ones count as zero). Invariant under scaling (no overflow of ``|P'|^3``)."""
    return frenet([np.atleast_2d(d1), np.atleast_2d(d2)] + [np.atleast_2d(h) for h in higher], vanish, side)[2]


def curvature_vector(d1, d2):
    """``kappa N``: the component of P'' normal to P', divided by |P'|^2 (zero vector where P' = 0)."""
    tan, nrm, kap = frenet([np.atleast_2d(d1), np.atleast_2d(d2)])
    out = np.where(np.isfinite(kap)[:, None], kap[:, None] * nrm, 0.0)
    return out[0] if np.ndim(d1) == 1 else out


def comb_from_frame(p, normal, kappa, length):
    """Comb teeth (§2.11) from points, normals and curvatures of :func:`frenet`: ``(base, tips, |kappa|)``.

    Tooth i is ``-length * kappa_i N_i / max|kappa|`` (away from the centre of curvature), the maximum
    taken over the finite curvatures. A tooth where the curvature is infinite (a cusp) has length 0 and
    reports ``|kappa| = inf``; a straight curve has only zero teeth.
    """
    p = np.atleast_2d(np.asarray(p, dtype=float))
    kappa = np.atleast_1d(np.asarray(kappa, dtype=float))
    normal = np.atleast_2d(np.asarray(normal, dtype=float))
    length = as_real(length, "length")
    fin = np.isfinite(kappa)
    kmax = float(np.abs(kappa[fin]).max()) if fin.any() else 0.0
    if kmax == 0:
        return p, p.copy(), np.abs(kappa)
    ratio = np.where(fin, kappa, 0.0) / kmax
    return p, p - (ratio * length)[:, None] * normal, np.abs(kappa)


def comb_from_derivatives(p, d1, d2, length, *higher, vanish=None):
    """Comb teeth (§2.11) from points and derivatives: ``(base, tips, |curvature|)``, by :func:`frenet`
    and :func:`comb_from_frame` (zero teeth at cusps, never NaN)."""
    tan, nrm, kap = frenet([np.atleast_2d(d1), np.atleast_2d(d2)] + [np.atleast_2d(h) for h in higher], vanish)
    return comb_from_frame(p, nrm, kap, length)

"""The proven bound of T-spline simplification (:mod:`.simplify`): ``max |S - T|`` over the whole domain from
the Bézier nets of both surfaces on their common elements, with every rounding counted.

On one element ``T = N_T / W_T`` and ``S = N_S / W_S``, so ``T - S = (N_T W_S - N_S W_T) / (W_T W_S)``; the
numerator's Bernstein coefficients are exact products of the nets (:func:`product`), its norm is at most the
largest coefficient norm (convex hull), each denominator at least its smallest coefficient, and the rounding
of extraction and products is bounded from magnitude nets (:func:`gamma`). Re-exported by :mod:`.simplify`.
"""
import math

import numpy as np

from cagd_wb.errors import GeometryError

U = np.finfo(float).eps / 2  # unit roundoff


def gamma(k):
    """Higham's ``gamma_k = k u / (1 - k u)``: relative error bound of k roundings of nonnegative terms."""
    return k * U / (1.0 - k * U)


# --- the proof -----------------------------------------------------------------------------------
def product(a, b):
    """Bernstein coefficients of the product of tensor-product polynomials, per element.

    ``a`` ``(E, p+1, q+1, d)``, ``b`` ``(E, p+1, q+1)`` -> ``(E, 2p+1, 2q+1, d)``:
    ``c_ij = sum_(k+l=i, r+s=j) C(p,k) C(p,l) C(q,r) C(q,s) / (C(2p,i) C(2q,j)) a_kr b_ls`` (seed's
    product of Bernstein polynomials, applied in both directions)."""
    E, p1, q1, d = a.shape
    p, q = p1 - 1, q1 - 1
    bp = np.array([math.comb(p, k) for k in range(p1)], dtype=float)
    bq = np.array([math.comb(q, k) for k in range(q1)], dtype=float)
    scale = bp[:, None] * bq[None, :]
    # elements last, so every operation runs on contiguous rows of E numbers
    a2 = np.ascontiguousarray((a * scale[None, :, :, None]).transpose(1, 2, 3, 0))  # (p+1, q+1, d, E)
    b2 = np.ascontiguousarray((b * scale[None]).transpose(1, 2, 0))[:, :, None, :]  # (p+1, q+1, 1, E)
    out = np.zeros((2 * p + 1, 2 * q + 1, d, E))
    for k in range(p1):
        for r in range(q1):
            out[k:k + p1, r:r + q1] += a2[k, r] * b2
    den = np.array([math.comb(2 * p, i) for i in range(2 * p + 1)], dtype=float)[:, None] * \
        np.array([math.comb(2 * q, j) for j in range(2 * q + 1)], dtype=float)[None, :]
    return (out / den[:, :, None, None]).transpose(3, 0, 1, 2)


def _same_elements(a, b):
    ea, eb = a.extraction, b.extraction
    if a.degree != b.degree or not (np.array_equal(ea.su, eb.su) and np.array_equal(ea.tu, eb.tu)):
        raise GeometryError("the two T-splines must share degree and Bézier elements (the same knot lines)")
    return ea


def _rounding_count(ts):
    """Roundings in one extraction net coefficient: de Boor's blossom of each 1-D coefficient (p levels,
    at most 7 roundings each on nonnegative terms, counted 8), the product of the two (1) and the
    homogeneous point (1), and the sum over the F functions of the element (F)."""
    ext = ts.extraction
    p, q = ts.degree
    f = int(np.max(np.diff(ext.ptr)))
    return 8 * p + 8 * q + 2 + f


def padded(ext):
    """The extraction per element, padded to the most functions ``k`` of one element: coefficients
    ``(E, k, (p+1)(q+1))`` (the outer products of the 1-D ones, zero in the padding) and function numbers
    ``(E, k)`` (``n`` in the padding: the caller appends a zero row)."""
    cells = ext.ptr.size - 1
    kmax = int(np.diff(ext.ptr).max())
    loc = np.arange(ext.func.size) - ext.ptr[ext.cell]
    A = np.zeros((cells, kmax, ext.cs.shape[1] * ext.ct.shape[1]))
    A[ext.cell, loc] = (ext.cs[:, :, None] * ext.ct[:, None, :]).reshape(ext.func.size, -1)
    F = np.full((cells, kmax), -1, dtype=np.int64)
    F[ext.cell, loc] = ext.func
    return A, F


def net_pair(ts):
    """``(nets, magnitude nets, rounding count)`` of a T-spline: the homogeneous Bézier nets
    ``(E, p+1, q+1, 4)`` (15.7)-(15.8), the same sums over ``|c| |h|`` (which bound ``|net|`` and scale
    its rounding) and :func:`_rounding_count`. One batched matrix product per element: the sum over
    its F functions (in any order: the rounding count does not depend on it)."""
    p, q = ts.degree
    A, F = padded(ts.extraction)
    h = ts.homogeneous()
    hh = np.concatenate([np.concatenate([h, np.abs(h)], axis=1), np.zeros((1, 8))])
    F = np.where(F < 0, h.shape[0], F)
    N = np.matmul(A.transpose(0, 2, 1), hh[F]).reshape(A.shape[0], p + 1, q + 1, 8)
    return N[..., :4], N[..., 4:], _rounding_count(ts)


def element_bounds(ts, reference, reference_nets=None):
    """Proven bounds ``(E,)`` of ``max |ts - reference|`` on each Bézier element (both T-splines on the
    same knot lines). ``inf`` where a denominator cannot be certified positive. ``reference_nets``:
    :func:`net_pair` of the reference, when the caller compares many T-splines with one reference."""
    _same_elements(ts, reference)
    p, q = ts.degree
    hs, ms, ks = net_pair(ts)
    hr, mr, kr = net_pair(reference) if reference_nets is None else reference_nets
    gk = gamma(max(ks, kr))
    gp = gamma((p + 1) * (q + 1) + 4)  # product: 3 products, one sum of (p+1)(q+1) terms, one division
    num = product(hs[..., :3], hr[..., 3]) - product(hr[..., :3], hs[..., 3])
    mag = product(ms[..., :3], mr[..., 3]) + product(mr[..., :3], ms[..., 3])
    # |computed - exact| of each product coefficient: the operands' errors (gamma_k each, on magnitudes)
    # and the product's own rounding; the subtraction adds one rounding of the result (gamma_1 below)
    err = (2 * gk + gk * gk + gp) * (1 + gp) * mag
    dn = np.linalg.norm(num, axis=-1) * (1 + gamma(5)) + np.linalg.norm(err, axis=-1) * (1 + gamma(5))
    top = dn.reshape(dn.shape[0], -1).max(axis=1) + gamma(1) * np.linalg.norm(mag, axis=-1).reshape(
        dn.shape[0], -1).max(axis=1)
    wt = (hs[..., 3] - gk * ms[..., 3] * (1 + gk)).reshape(dn.shape[0], -1).min(axis=1)
    wr = (hr[..., 3] - gk * mr[..., 3] * (1 + gk)).reshape(dn.shape[0], -1).min(axis=1)
    den = wt * wr * (1 - gamma(4))
    out = np.full(dn.shape[0], np.inf)
    ok = (wt > 0) & (wr > 0)
    out[ok] = top[ok] / den[ok] * (1 + gamma(2))
    return out


def error_bound(ts, reference, reference_nets=None):
    """Proven bound of ``max |ts(s,t) - reference(s,t)|`` over the whole domain (Euclidean norm)."""
    return float(element_bounds(ts, reference, reference_nets).max())


# --- the input -----------------------------------------------------------------------------------

"""Derivatives of rational curves and surfaces from their homogeneous derivatives.

A rational point is ``P = H / w`` with ``H = (w x, w y, ...)``. Leibniz' rule on ``H = w P`` gives
``P^(k) = (H^(k) - sum_{j=1..k} C(k, j) w^(j) P^(k-j)) / w``, the general form of the quotient rule
the seed uses for (2.10)-(2.12).
"""
import math

import numpy as np

from cagd_wb.core.validate import as_array
from cagd_wb.errors import GeometryError


def _homogeneous_derivatives(hders, ndim):
    h = as_array(hders, "hders")
    if h.ndim != ndim or h.shape[-1] < 2:
        raise GeometryError(f"hders: expected {ndim} dimensions with the weight last, got shape {h.shape}")
    w0 = h[(0,) * (ndim - 2)][..., -1]
    if np.any(w0 == 0):
        raise GeometryError("hders: the weight vanishes at a point (a point at infinity)")
    return h


def curve_derivatives(hders):
    """Cartesian derivatives ``[P, P', ..., P^(K)]`` from homogeneous ``[H, H', ..., H^(K)]``.

    Each ``hders[k]`` has shape ``(N, dim+1)`` (last column the weight); returns shape ``(K+1, N, dim)``.
    """
    hders = _homogeneous_derivatives(hders, 3)
    a, w = hders[..., :-1], hders[..., -1:]
    out = np.empty_like(a)
    for k in range(hders.shape[0]):
        v = a[k].copy()
        for j in range(1, k + 1):
            v -= math.comb(k, j) * w[j] * out[k - j]
        out[k] = v / w[0]
    return out


def surface_derivatives(hders):
    """Cartesian ``S_(k,l)`` from homogeneous ``H_(k,l)``, arrays of shape ``(K+1, K+1, N, dim+1)``.

    ``S_(k,l) = (H_(k,l) - sum_{(i,j) != (0,0)} C(k,i) C(l,j) w_(i,j) S_(k-i,l-j)) / w``.
    """
    hders = _homogeneous_derivatives(hders, 4)
    if hders.shape[0] != hders.shape[1]:
        raise GeometryError(f"hders: expected a square (K+1, K+1, N, dim+1) table, got shape {hders.shape}")
    a, w = hders[..., :-1], hders[..., -1:]
    kk = hders.shape[0]
    out = np.zeros_like(a)
    for k in range(kk):
        for l in range(kk - k):
            v = a[k, l].copy()
            for i in range(k + 1):
                for j in range(l + 1):
                    if i or j:
                        v -= math.comb(k, i) * math.comb(l, j) * w[i, j] * out[k - i, l - j]
            out[k, l] = v / w[0, 0]
    return out

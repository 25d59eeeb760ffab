"""Implicitization (§17.6, §7.4): the first curve (degree <= 5) as the determinant of its Bézout matrix, the second
substituted (§7.3, §17.8) into a degree mn Bernstein polynomial whose roots (ch. 9) are the t values; s comes
from the inversion null vector (17.10), (17.12).

Public names: :func:`implicit_matrix_forms`, :func:`implicit_candidates`, ``MAX_IMPLICIT_DEGREE``.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.intersect.overlaps import project_param
from cagd_wb.core.roots import EPS, bernstein_roots
from cagd_wb.errors import DegreeError

__all__ = ["implicit_matrix_forms", "implicit_candidates", "MAX_IMPLICIT_DEGREE", "MAX_CONTACT"]

#: Highest degree of the first curve that implicitization handles reliably in double precision (§7.4).
MAX_IMPLICIT_DEGREE = 5
#: Highest derivative of the resultant whose roots are candidates (contact orders up to 4 found).
MAX_CONTACT = 4


def implicit_matrix_forms(h):
    """The Bézout matrix of §17.6 as linear forms: array ``(n, n, 3)``; ``M(X, Y, W) = forms @ (X, Y, W)``.

    ``l_km(X) = C(n,k) C(n,m) det[X; P_k; P_m]`` in homogeneous coordinates, ``L_ij = sum_{m <= min(i,j),
    k+m = i+j+1} l_km``; row r, column c hold ``L_(n-1-r, n-1-c)`` so that ``M (s^(n-1), s^(n-2)(1-s), ...,
    (1-s)^(n-1)) = 0`` on the curve (17.10), (17.12), and ``det M = 0`` is the implicit equation.
    """
    n = h.shape[0] - 1
    lkm = {}
    for k in range(n + 1):
        for m in range(k):
            lkm[k, m] = math.comb(n, k) * math.comb(n, m) * np.cross(h[k], h[m])
    forms = np.zeros((n, n, 3))
    for i in range(n):
        for j in range(n):
            acc = np.zeros(3)
            for m in range(min(i, j) + 1):
                k = i + j + 1 - m
                if k <= n and k > m:
                    acc += lkm[k, m]
            forms[n - 1 - i, n - 1 - j] = acc
    return forms


def _poly_det(M):
    """Determinant of a square matrix of Bernstein polynomials (entries ``(deg+1,)``), by Laplace on column sets."""
    n = len(M)
    memo = {}

    def minor(row, cols):
        if row == n:
            return np.array([1.0])
        key = (row, cols)
        if key in memo:
            return memo[key]
        acc = None
        sign = 1.0
        for idx, c in enumerate(cols):
            term = bn.multiply(M[row][c], minor(row + 1, cols[:idx] + cols[idx + 1:]))
            term = term if sign > 0 else -term
            acc = term if acc is None else acc + term
            sign = -sign
        memo[key] = acc
        return acc
    return minor(0, tuple(range(n)))


def _inversion(P, forms, q):
    """The parameter s of the point q (homogeneous) on P: from the null vector of ``M(q)`` (17.10), (17.12), or
    by projection when it says nothing (degree 1, or a vanishing denominator)."""
    n = P.shape[0] - 1
    if n > 1:
        _, _, vt = np.linalg.svd(np.tensordot(forms, q, axes=([2], [0])))
        v = vt[-1]
        for i in range(n - 1):
            den = v[i] + v[i + 1]
            if abs(den) > 1e-8 * np.abs(v).max():
                return v[i] / den
    return project_param(P, q[:2] / q[2])


def _root_candidates(g):
    """Candidate t values from the Bernstein polynomial g: its roots, and the roots of its derivatives up to
    order ``MAX_CONTACT`` (a contact of order k is a root of multiplicity k + 1, which rounding of the
    determinant may split into a cluster or lift off the axis; its k-th derivative still has a simple root
    nearby). False candidates are dropped by Newton's method on the curves (:func:`~.tangency.finish`)."""
    rtol = 1e3 * g.size * EPS
    ts, _ = bernstein_roots(g, multiplicities=True, rtol=rtol)
    out = [np.asarray(ts, dtype=float)]
    d = g
    for _ in range(MAX_CONTACT):
        if d.size <= 2:
            break
        d = bn.hodograph(d)
        if not np.any(d):
            break
        out.append(np.asarray(bernstein_roots(d), dtype=float))
    return np.unique(np.concatenate(out))


def implicit_candidates(P, Q):
    """``(s, t, on_curve)``: §7.4 / §17.8 on the homogeneous curves P (degree <= 5) and Q; ``on_curve`` True
    when Q lies on P's algebraic curve (every t is a root: the caller decides by clipping)."""
    n = P.shape[0] - 1
    if n > MAX_IMPLICIT_DEGREE:
        raise DegreeError(f"implicitization is reliable only up to degree 5 in double precision (§7.4); "
                          f"curve 1 has degree {n}; use method='clip'")
    forms = implicit_matrix_forms(P)
    M = [[Q @ forms[r, c] for c in range(n)] for r in range(n)]
    g = _poly_det(M)
    if not np.any(np.abs(g) > 1e-13 * np.abs(g).max(initial=0.0)) or not np.any(g):
        return np.zeros(0), np.zeros(0), True  # the second curve lies on the first one's algebraic curve
    s_out, t_out = [], []
    for t in _root_candidates(g):
        s = _inversion(P, forms, bn.de_casteljau(Q, t))
        if -1e-7 <= s <= 1 + 1e-7:
            s_out.append(min(max(s, 0.0), 1.0))
            t_out.append(t)
    return np.array(s_out), np.array(t_out), False

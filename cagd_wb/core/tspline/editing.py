"""What one control point of a T-spline contributes to the poles of its B-spline patches (seed (15.7)-(15.9)).

The patches of :mod:`.patches` hold, per rectangle of elements, the poles ``C = A^+ X B^+T`` with ``X`` the
elements' homogeneous Bézier nets and ``A^+``, ``B^+`` left inverses of the patch's B-spline-to-Bézier
matrices. ``X`` is linear in the homogeneous control points, ``X = sum_k X_k (w_k P_k, w_k)`` with ``X_k``
the Bézier coefficients of the blending function ``B_k`` (15.9), so moving control point k by the homogeneous
change ``d`` changes the patch's poles by ``C_k d`` with ``C_k = A^+ X_k B^+T``: the coefficients of ``B_k``
in the patch's spline space. ``B_k`` vanishes outside its support, and a B-spline basis is locally linearly
independent, so ``C_k`` is zero (exactly, not to rounding) outside the poles whose basis functions overlap
that support: only that window is kept. This is what makes an edit cost its support, not the surface.
"""
import numpy as np


def _window(knots, degree, lo, hi):
    """Poles ``[i0, i1)`` of a B-spline over ``knots`` whose basis support meets the open interval (lo, hi)."""
    n = knots.size - degree - 1
    first, last = knots[:n], knots[degree + 1:degree + 1 + n]
    hit = np.nonzero((first < hi) & (last > lo))[0]
    return int(hit[0]), int(hit[-1]) + 1


def patch_influence(ext, plan, degree, k):
    """``[(patch, i0, j0, C_k)]``: for each patch of ``plan`` (:func:`.patches.patch_plan`) that the support of
    ``B_k`` meets, the window ``C_k`` ``(ni, nj)`` of its coefficients in the patch's spline space, placed at
    poles ``i0.., j0..`` (see the module docstring). ``ext`` is the T-spline's :class:`.extract.Extraction`."""
    p, q = degree
    na, nb = ext.shape
    m = np.nonzero(ext.func == k)[0]
    a, b = ext.cell[m] // nb, ext.cell[m] % nb
    out = []
    for r, ((a0, a1, b0, b1), ku, kv, _, _, Ai, Bi) in enumerate(plan):
        sel = (a >= a0) & (a < a1) & (b >= b0) & (b < b1)
        if not sel.any():
            continue
        la, lb = a[sel] - a0, b[sel] - b0
        ra, rb = int(la.min()), int(lb.min())
        ea, eb = int(la.max()) + 1 - ra, int(lb.max()) + 1 - rb
        xk = np.zeros((ea * p + 1, eb * q + 1))  # B_k's Bézier coefficients on its elements of this patch
        cs, ct = ext.cs[m[sel]], ext.ct[m[sel]]
        rows = (la - ra)[:, None] * p + np.arange(p + 1)  # (e, p+1)
        cols = (lb - rb)[:, None] * q + np.arange(q + 1)
        xk[rows[:, :, None], cols[:, None, :]] = cs[:, :, None] * ct[:, None, :]
        i0, i1 = _window(ku, p, ext.su[a0 + ra], ext.su[a0 + ra + ea])
        j0, j1 = _window(kv, q, ext.tu[b0 + rb], ext.tu[b0 + rb + eb])
        left = Ai[i0:i1, ra * p:(ra + ea) * p + 1]
        right = Bi[j0:j1, rb * q:(rb + eb) * q + 1]
        out.append((r, i0, j0, left @ xk @ right.T))
    return out

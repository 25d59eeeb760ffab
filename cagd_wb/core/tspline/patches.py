"""A T-spline as a few exact B-spline patches, each as small as the local knot structure allows (§15.7.6).

``to_bspline`` extends every knot line across the whole domain (``M_(1,n)``): one face, but a T-junction
far away costs a full row of control points everywhere. Here the domain is cut into rectangles of
elements, and each rectangle gets its own B-spline with only the knot lines its surface needs.

Which knot lines a rectangle needs follows from the blending functions (15.9): across an element break
``x`` a function whose local knot vector holds x r times is ``C^(p-r)`` (§6.14; a function that ends at x
counts too), and a function without x is polynomial there. So on element row b the surface is at least
``C^(p - m(x, b))`` across x, with ``m(x, b)`` the largest such r among the functions on the elements
beside the break. A rectangle's s knot vector takes each interior break x with multiplicity
``max_b m(x, b)`` over its rows (breaks with 0 drop out) and is clamped at its ends; likewise in t. The
tensor-product spline space over a rectangular grid is the space of piecewise polynomials with those
smoothness conditions along whole grid lines, so the rectangle's surface lies in it exactly: no
approximation. The poles come from the elements' Bézier nets through a left inverse of the knot-insertion
matrix from the patch's knots to the Bézier knots (exact, residual checked).

The rectangles come from guillotine cuts chosen greedily to lower the total pole count, starting from the
whole domain, so a mesh that is a tensor grid stays one patch and regions separated by T-junction lines
become separate faces when that saves control points.
"""
import numpy as np

from cagd_wb.core.tspline.positive import positive_weights

from cagd_wb.core.bspline import BSplineSurface
from cagd_wb.core.tspline.blend import bezier_coefficients
from cagd_wb.core.tspline.convert import extended_shape
from cagd_wb.errors import GeometryError


def break_multiplicities(ts):
    """``(ms, mt)``: ``ms[x, b]`` the multiplicity s-break x (index into ``extraction.su``) needs on element
    row b, ``mt[a, y]`` the multiplicity t-break y needs on element column a (the largest count of the
    break value in the local knot vectors of the functions on the elements beside it)."""
    ext = ts.extraction
    na, nb = ext.shape
    sv, tv = ts.index_vectors
    ks, kt = ts.knots_s[sv], ts.knots_t[tv]
    f, cell = ext.func, ext.cell
    a, b = cell // nb, cell % nb
    ks_f, kt_f = ks[f], kt[f]
    ms = _group_max((na + 1, nb), [((a + side) * nb + b, np.sum(ks_f == ext.su[a + side][:, None], axis=1))
                                   for side in (0, 1)])
    mt = _group_max((na, nb + 1), [(a * (nb + 1) + b + side, np.sum(kt_f == ext.tu[b + side][:, None], axis=1))
                                   for side in (0, 1)])
    return ms, mt


def _group_max(shape, parts):
    """Array of ``shape`` (zeros) holding at each flat index the largest value given for it: ``parts`` is a
    list of ``(flat indices, values >= 0)`` (one sort instead of ``np.maximum.at``)."""
    idx = np.concatenate([i for i, _ in parts])
    val = np.concatenate([v for _, v in parts])
    order = np.lexsort((val, idx))
    idx, val = idx[order], val[order]
    last = np.r_[idx[1:] != idx[:-1], True]  # the largest value of each index comes last
    out = np.zeros(int(np.prod(shape)), dtype=np.int64)
    out[idx[last]] = val[last]
    return out.reshape(shape)


class _Plan:
    """Greedy guillotine partition of the element grid that lowers the pole count."""

    def __init__(self, ms, mt, degree):
        self.ms, self.mt = ms, mt
        self.p, self.q = degree

    def mult(self, a0, a1, b0, b1):
        """Multiplicities of the interior s-breaks a0+1..a1-1 and t-breaks b0+1..b1-1 of a rectangle."""
        return self.ms[a0 + 1:a1, b0:b1].max(axis=1), self.mt[a0:a1, b0 + 1:b1].max(axis=0)

    def cost(self, a0, a1, b0, b1):
        us, ut = self.mult(a0, a1, b0, b1)
        if np.any(us > self.p) or np.any(ut > self.q):
            return np.inf  # a discontinuity inside: the patch must be cut there
        return float((self.p + 1 + us.sum()) * (self.q + 1 + ut.sum()))

    def split(self, a0, a1, b0, b1):
        """The rectangles of the greedy partition of ``[a0, a1) x [b0, b1)``: the cut (first in s, then in t,
        the first of equal costs) that lowers the pole count most, recursively."""
        whole = self.cost(a0, a1, b0, b1)
        best = (whole, None)
        for axis, costs in ((0, self._cut_costs(self.ms[:, b0:b1], self.mt[a0:a1, b0 + 1:b1], a0, a1, self.p,
                                                self.q)),
                            (1, self._cut_costs(self.mt[a0:a1, :].T, self.ms[a0 + 1:a1, b0:b1].T, b0, b1, self.q,
                                                self.p))):
            if costs.size:
                k = int(np.argmin(costs))
                if costs[k] < best[0]:
                    best = (float(costs[k]), (axis, (a0 if axis == 0 else b0) + 1 + k))
        if best[1] is None:
            return [(a0, a1, b0, b1)]
        axis, c = best[1]
        if axis == 0:
            return self.split(a0, c, b0, b1) + self.split(c, a1, b0, b1)
        return self.split(a0, a1, b0, c) + self.split(a0, a1, c, b1)

    @staticmethod
    def _cut_costs(along, across, a0, a1, p, q):
        """Costs ``cost(left) + cost(right)`` of every cut ``c`` in ``a0+1 .. a1-1`` along one axis, at once.
        ``along[x, :]``: the multiplicities of break x (of this axis) on the rectangle's rows; ``across[a, :]``:
        those of the other axis's interior breaks on element a of this axis (rows ``a0 .. a1-1``). The same
        integer sums as :meth:`cost` on each half, so the same numbers."""
        n = a1 - a0 - 1  # candidate cuts
        if n <= 0:
            return np.zeros(0)
        m = along[a0 + 1:a1].max(axis=1) if along.shape[1] else np.zeros(a1 - a0 - 1, dtype=np.int64)
        # breaks a0+1 .. c-1 on the left of cut c (c = a0+1+k: the first k), c+1 .. a1-1 on the right
        sum_m = np.r_[0, np.cumsum(m)]
        over = np.r_[0, np.cumsum(m > p)]
        left_us, right_us = sum_m[:n], sum_m[-1] - sum_m[1:n + 1]
        left_bad, right_bad = over[:n] > 0, (over[-1] - over[1:n + 1]) > 0
        if across.shape[1]:
            lo = np.maximum.accumulate(across, axis=0)[:n]  # elements a0 .. c-1
            hi = np.maximum.accumulate(across[::-1], axis=0)[::-1][1:]  # elements c .. a1-1
            left_ut, right_ut = lo.sum(axis=1), hi.sum(axis=1)
            left_bad |= np.any(lo > q, axis=1)
            right_bad |= np.any(hi > q, axis=1)
        else:
            left_ut = right_ut = np.zeros(n, dtype=np.int64)
        left = np.where(left_bad, np.inf, ((p + 1 + left_us) * (q + 1 + left_ut)).astype(float))
        right = np.where(right_bad, np.inf, ((p + 1 + right_us) * (q + 1 + right_ut)).astype(float))
        return left + right


def _clamped(br, mult, degree):
    """Knot vector over the breaks ``br`` (ends clamped, interior break k repeated ``mult[k-1]`` times)."""
    inner = np.repeat(br[1:-1], mult)
    return np.concatenate([[br[0]] * (degree + 1), inner, [br[-1]] * (degree + 1)])


def _to_bezier_matrix(knots, br, degree):
    """Matrix ``(len(br)-1) * degree + 1`` x ``n`` taking B-spline coefficients over ``knots`` to the
    Bézier points of the pieces on ``br`` (shared ends), from the blossoms of each basis function."""
    n = knots.size - degree - 1
    ne = br.size - 1
    f = np.repeat(np.arange(n), ne)
    e = np.tile(np.arange(ne), n)
    c = bezier_coefficients(knots[f[:, None] + np.arange(degree + 2)], br[e], br[e + 1])  # (n*ne, deg+1)
    a = np.zeros((ne * degree + 1, n))
    rows = e[:, None] * degree + np.arange(degree + 1)
    a[rows, f[:, None]] = c  # the shared end of two pieces gets the same value from both
    return a


def _sandwich(L, X, R):
    """``L X R^T`` on the first two axes of ``X`` (two matrix products)."""
    y = np.tensordot(L, X, axes=(1, 0))  # (l, b, d)
    return np.tensordot(y, R, axes=(1, 1)).transpose(0, 2, 1)  # (l, r, d)


def patch_plan(ts):
    """The rectangles ``(a0, a1, b0, b1)`` of elements and, per rectangle, its knot vectors and the left
    inverses that give its poles from the Bézier nets. Depends on the topology only (cached)."""
    topo = ts.topology_cache
    if "patches" in topo:
        return topo["patches"]
    ext = ts.extraction
    p, q = ts.degree
    ms, mt = break_multiplicities(ts)
    rects = _Plan(ms, mt, (p, q)).split(0, ext.shape[0], 0, ext.shape[1])
    # the matrices of a knot vector over the same breaks as a patch of the parent topology (a refinement,
    # TSpline.inherit) are the parent's: a new knot line changes only the patches it crosses
    known_s, known_t = {}, {}
    parent, su, tu = topo.get("inherit", {}).pop("plan", None) or ([], None, None)
    for (a0, a1, b0, b1), ku, kv, A, B, Ai, Bi in parent:
        known_s[ku.tobytes(), su[a0:a1 + 1].tobytes()] = (A, Ai)
        known_t[kv.tobytes(), tu[b0:b1 + 1].tobytes()] = (B, Bi)
    plan = []
    for a0, a1, b0, b1 in rects:
        us, ut = _Plan(ms, mt, (p, q)).mult(a0, a1, b0, b1)
        bs, bt = ext.su[a0:a1 + 1], ext.tu[b0:b1 + 1]
        ku, kv = _clamped(bs, us, p), _clamped(bt, ut, q)
        A, Ai = _matrices(known_s, ku, bs, p)
        B, Bi = _matrices(known_t, kv, bt, q)
        plan.append(((a0, a1, b0, b1), ku, kv, A, B, Ai, Bi))
    topo["patches"] = plan
    return plan


def _matrices(known, knots, br, degree):
    """``(A, pinv(A))`` of :func:`_to_bezier_matrix` for ``knots`` over the breaks ``br``, from ``known`` (keyed
    by the bytes of both) when a parent patch had the same knots over the same breaks."""
    got = known.get((knots.tobytes(), br.tobytes()))
    if got is not None:
        return got
    A = _to_bezier_matrix(knots, br, degree)
    return A, np.linalg.pinv(A)


def to_bspline_patches(ts, check=True):
    """``[(BSplineSurface, (s0, s1), (t0, t1))]``: exact B-spline patches that tile the domain, each with
    only the knot lines its region needs (rational when the weights require it). With ``check`` the
    patch's Bézier nets are compared with the T-spline's (relative 1e-11 of the net size)."""
    nets = ts.nets
    ext = ts.extraction
    p, q = ts.degree
    na, nb = ext.shape
    grid = nets.reshape(na, nb, p + 1, q + 1, -1)
    out = []
    for (a0, a1, b0, b1), ku, kv, A, B, Ai, Bi in patch_plan(ts):
        blk = grid[a0:a1, b0:b1]  # (ea, eb, p+1, q+1, 4)
        ea, eb = a1 - a0, b1 - b0
        X = np.empty((ea * p + 1, eb * q + 1, blk.shape[-1]))
        for i in range(p + 1):
            for j in range(q + 1):
                X[i:i + ea * p:p, j:j + eb * q:q] = blk[:, :, i, j]
        C = _sandwich(Ai, X, Bi)
        if check:
            back = _sandwich(A, C, B)
            dev = float(np.abs(back - X).max())
            if dev > 1e-11 * max(1.0, float(np.abs(X).max())):
                raise GeometryError(f"patch [{ext.su[a0]:g}, {ext.su[a1]:g}] x [{ext.tu[b0]:g}, {ext.tu[b1]:g}] "
                                    f"does not reproduce its Bézier nets (deviation {dev:.3g})")
        if np.any(C[..., -1] <= 0):  # item 3 of issue 13: exact knot insertion until every weight is > 0
            ku, kv, C = positive_weights(p, q, ku, kv, C, f"patch [{ext.su[a0]:g}, {ext.su[a1]:g}] x "
                                                         f"[{ext.tu[b0]:g}, {ext.tu[b1]:g}]")
        w = C[..., -1]
        rational = not np.allclose(w, 1.0, rtol=0, atol=1e-13)
        srf = BSplineSurface(p, q, ku, kv, C[..., :-1] / w[..., None], w if rational else None)
        out.append((srf, (float(ext.su[a0]), float(ext.su[a1])), (float(ext.tu[b0]), float(ext.tu[b1]))))
    return out


def pole_counts(ts):
    """Control points: ``{"tspline": n, "bspline": all-lines-extended count, "patches": sum over patches,
    "faces": number of patches}`` (the seed's head-model comparison, §15.7)."""
    nu, nv = extended_shape(ts)
    plan = patch_plan(ts)
    return {"tspline": int(ts.count), "bspline": int(nu * nv),
            "patches": int(sum(A.shape[1] * B.shape[1] for _, _, _, A, B, _, _ in plan)), "faces": len(plan)}

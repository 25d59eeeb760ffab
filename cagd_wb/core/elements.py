"""Vectorized evaluation of piecewise Bézier forms: the extracted form of B-spline curves and surfaces.

A B-spline curve is a sequence of Bézier pieces over its knot intervals (§6.3); a B-spline surface a grid of
Bézier patches over its span pairs. Evaluating through the pieces needs no knot arithmetic per point: find
the piece, map the parameter to [0, 1], and contract the Bernstein basis (2.2) with the piece's points.

Everything runs channels first (one contiguous vector operation per basis function and coordinate), and
the piece of each parameter comes from a lookup table (:class:`Locator`) instead of a binary search.

- :class:`Locator`: the piece index of many parameters.
- :func:`bernstein_rows`, :func:`basis_rows`: ``B_i^n(u)`` and its derivatives as rows ``(n+1, m)``.
- :func:`hodograph_tables`, :func:`evaluate_pieces`: a curve's points and derivatives ``(k+1, N, d)`` from its
  pieces.
- :class:`PatchGrid` and :func:`evaluate_patches`: a surface's partial derivatives ``(k+1, k+1, N, d)``
  from its patches at scattered points; :func:`evaluate_patch_grid` on a parameter grid, using the tensor
  structure.
"""
import math

import numpy as np

from cagd_wb.errors import GeometryError


class Locator:
    """Piece index along one direction through a uniform lookup table (no binary search per point).

    ``br`` are the piece breaks. A parameter x falls in bin ``k = floor((x - x0) * scale)`` (clipped), and every
    interior break b in bin ``k_b`` by the same formula. Floating-point multiplication is monotone, so a break
    with ``k_b < k`` is <= x and one with ``k_b > k`` is > x, whatever the rounding: the table holds the count
    of breaks in lower bins, and only breaks in x's own bin need comparing. The table has at least twice as
    many bins as the domain is wide in units of the shortest piece (up to ``cap``), so a bin holds at most one
    break and one comparison finishes the search; the (rare) bins that hold several fall back to
    ``searchsorted``. Returns the same index as ``searchsorted(br, x, 'right') - 1`` clipped to the pieces, so a
    parameter on a break belongs to the piece on its right (the last break to the last piece).
    """

    def __init__(self, br, cap=1 << 16):
        br = np.asarray(br, dtype=float)
        self.br = br
        self.n = br.size - 1
        x0, x1 = float(br[0]), float(br[-1])
        ratio = 2.0 * (x1 - x0) / float(np.diff(br).min())  # inf for a subnormal-wide piece
        size = cap if not ratio < cap else max(16, math.ceil(ratio))
        self.size, self.x0, self.scale = size, x0, size / (x1 - x0)
        kb = self._bins(br[1:-1])  # the bins of the interior breaks, non-decreasing
        k = np.arange(size)
        self.table = np.searchsorted(kb, k, side="left").astype(np.int64)
        count = np.searchsorted(kb, k, side="right") - self.table
        self.multi = count > 1
        self.any_multi = bool(self.multi.any())
        # the one break of a bin that holds one (+inf where it holds none: no comparison succeeds)
        self.split = np.full(size, np.inf)
        one = count == 1
        self.split[one] = br[1:-1][self.table[one]]

    def _bins(self, x):
        k = ((x - self.x0) * self.scale).astype(np.int64)
        return np.clip(k, 0, self.size - 1, out=k)

    def __call__(self, x):
        k = self._bins(x)
        # np.take, not fancy indexing: the same gather at about twice the speed on 1-D tables
        a = np.take(self.table, k)
        a += x >= np.take(self.split, k)
        if self.any_multi:
            m = np.flatnonzero(self.multi[k])
            if m.size:
                a[m] = np.clip(np.searchsorted(self.br, x[m], side="right") - 1, 0, self.n - 1)
        return a


def bernstein_rows(n, u, out=None):
    """``B_i^n(u)`` (2.2) as rows ``out[i]``, shape ``(n+1, m)``.

    From powers of u and 1-u: for u in [0, 1] every term is a product of numbers in [0, 1] times a binomial,
    so there is no cancellation and the error is a few ulps.
    """
    out = np.empty((n + 1, u.size)) if out is None else out
    w = 1.0 - u
    if n == 0:
        out[0] = 1.0
        return out
    if n == 1:
        out[0] = w
        out[1] = u
        return out
    if n == 3:
        u2, w2 = u * u, w * w
        np.multiply(w2, w, out=out[0])
        np.multiply(w2, u, out=out[1])
        out[1] *= 3.0
        np.multiply(u2, w, out=out[2])
        out[2] *= 3.0
        np.multiply(u2, u, out=out[3])
        return out
    pu, pw = [np.ones_like(u)], [np.ones_like(u)]
    for _ in range(n):
        pu.append(pu[-1] * u)
        pw.append(pw[-1] * w)
    for i in range(n + 1):
        np.multiply(pu[i], pw[n - i], out=out[i])
        if 0 < i < n:
            out[i] *= math.comb(n, i)
    return out


def basis_rows(deg, u, order, inv=None):
    """The Bernstein basis and its derivatives with respect to the global parameter, as a list of
    ``(deg+1, m)`` rows: entry k is the k-th derivative (the hodograph rule of §2.7; ``inv`` is
    1 / (piece width) per parameter, needed when ``order > 0``)."""
    m = u.size
    out = [bernstein_rows(deg, u)]
    for k in range(1, order + 1):
        d = np.zeros((deg + 1, m))
        if k <= deg:
            low = bernstein_rows(deg - k, u)
            # k-th derivative of B_i^n: n!/(n-k)! sum_j (-1)^(k-j) C(k, j) B_(i-j)^(n-k)
            for j in range(k + 1):
                d[j:j + deg - k + 1] += ((-1) ** (k - j) * math.comb(k, j)) * low
            d *= math.perm(deg, k) * inv ** k
        out.append(d)
    return out


def hodograph_tables(nets, breaks, order):
    """Per derivative order k <= min(order, p), the coefficient table ``(p-k+1, d, pieces)`` of the k-th
    derivative of every piece in the Bernstein basis of degree p-k: the hodograph rule (§2.7) applied k times,
    ``(p-k+1) (P_(i+1) - P_i) / width``, so that evaluation needs only the lower-degree basis."""
    p = nets.shape[1] - 1
    with np.errstate(over="ignore"):  # a subnormal-wide piece: its derivatives are huge (inf), as they are
        scale = 1.0 / np.diff(breaks)
    tables = [np.ascontiguousarray(np.moveaxis(nets, 0, -1))]  # (p+1, d, pieces)
    for k in range(1, min(order, p) + 1):
        prev = tables[-1]
        with np.errstate(over="ignore", invalid="ignore"):
            tables.append(np.ascontiguousarray((prev[1:] - prev[:-1]) * ((p - k + 1) * scale)))
    return tables


def evaluate_pieces(breaks, nets, t, order=0, locator=None, slab=65536):
    """Values and derivatives ``(order+1, N, d)`` at ``t`` of the piecewise Bézier curve whose piece ``e``
    over ``[breaks[e], breaks[e+1]]`` has the points ``nets[e]`` ``(p+1, d)``.

    Per slab of parameters: the piece of each parameter, its local parameter, and for each derivative order
    k the Bernstein rows of degree p-k against the piece's hodograph coefficients (:func:`hodograph_tables`):
    for every coordinate and basis function one gather from the small coefficient table and one
    multiply-add (channels first, all contiguous). ``t`` must lie in ``[breaks[0], breaks[-1]]``.
    """
    nel, p1, d = nets.shape
    p = p1 - 1
    loc = locator if locator is not None else Locator(breaks)
    width = np.diff(breaks)
    tables = hodograph_tables(nets, breaks, order)
    n = t.size
    out = np.empty((order + 1, d, n))
    out[p + 1:] = 0.0  # derivatives above the degree
    for i0 in range(0, n, slab):
        sl = slice(i0, i0 + slab)
        a = loc(t[sl])
        # a division, not a multiplication by 1/w: 1/w overflows on subnormal widths
        u = (t[sl] - np.take(breaks, a)) / np.take(width, a)
        for k, table in enumerate(tables):
            rows = bernstein_rows(p - k, u)
            dst = out[k, :, sl]
            for c in range(d):
                acc = dst[c]
                np.multiply(rows[0], np.take(table[0, c], a), out=acc)
                for i in range(1, p - k + 1):
                    acc += rows[i] * np.take(table[i, c], a)
    return np.ascontiguousarray(np.moveaxis(out, 1, 2))


class PatchGrid:
    """A rectangular grid of Bézier patches of degrees ``(p, q)`` over the breaks ``su`` x ``tu``; patch
    ``(a, b)`` is number ``a * (len(tu) - 1) + b``."""

    def __init__(self, degree, su, tu):
        self.degree = (int(degree[0]), int(degree[1]))
        self.su = np.asarray(su, dtype=float)
        self.tu = np.asarray(tu, dtype=float)
        self.shape = (self.su.size - 1, self.tu.size - 1)
        self.ws, self.wt = np.diff(self.su), np.diff(self.tu)
        with np.errstate(over="ignore"):  # 1/w overflows on subnormal widths: only derivatives use it (and are huge)
            self.inv_s, self.inv_t = 1.0 / self.ws, 1.0 / self.wt
        self.locators = (Locator(self.su), Locator(self.tu))

    def locate(self, s, t):
        """Patch indices, local parameters and patch widths ``(a, b, u, v, ws, wt)`` of the points."""
        a, b = self.locators[0](s), self.locators[1](t)
        ds, dt = np.take(self.ws, a), np.take(self.wt, b)
        return a, b, (s - np.take(self.su, a)) / ds, (t - np.take(self.tu, b)) / dt, ds, dt


def tensor_rows(grid, u, v, ia, ib, order, out=None):
    """Tensor-product basis rows ``(len(pairs), (p+1)(q+1), m)`` for the derivative pairs ``(k, l)``,
    ``k + l <= order``."""
    p, q = grid.degree
    bu = basis_rows(p, u, order, np.take(grid.inv_s, ia) if order else None)
    bv = basis_rows(q, v, order, np.take(grid.inv_t, ib) if order else None)
    pairs = [(k, l) for k in range(order + 1) for l in range(order + 1 - k)]
    tb = np.empty((len(pairs), (p + 1) * (q + 1), u.size)) if out is None else out
    for r, (k, l) in enumerate(pairs):
        for i in range(p + 1):
            for j in range(q + 1):
                np.multiply(bu[k][i], bv[l][j], out=tb[r, i * (q + 1) + j])
    return pairs, tb


def evaluate_patches(grid, nets, s, t, order=0, slab=32768):
    """Partial derivatives ``H_(k,l)`` ``(order+1, order+1, N, d)`` (``k + l <= order`` filled, the rest 0)
    at the scattered points ``(s[i], t[i])`` of the patches ``nets`` ``(patches, p+1, q+1, d)`` of ``grid``.

    When patches hold many points, the points are sorted by patch (a radix sort of small integers) and each
    patch's net meets all its points in one matrix product ``net^T (tensor basis rows)``, in slabs of whole
    patches whose buffers stay in cache. When patches hold few points, each point's net is gathered and
    contracted by one batched product per slab instead (no Python loop over patches).
    """
    p, q = grid.degree
    na, nb = grid.shape
    nel = nets.shape[0]
    d = nets.shape[-1]
    K = (p + 1) * (q + 1)
    flat = nets.reshape(nel, K, d)
    n = s.size
    out = np.zeros((order + 1, order + 1, n, d))
    pairs = [(k, l) for k in range(order + 1) for l in range(order + 1 - k)]
    views = [out[k, l] for k, l in pairs]
    if n == 0:
        return out
    ia, ib = grid.locators[0](s), grid.locators[1](t)
    ids = ia * nb + ib
    if n < 24 * nel:  # few points per patch: gather each point's net
        for i0 in range(0, n, slab):
            sl = slice(i0, i0 + slab)
            a, b = ia[sl], ib[sl]
            u = (s[sl] - np.take(grid.su, a)) / np.take(grid.ws, a)
            v = (t[sl] - np.take(grid.tu, b)) / np.take(grid.wt, b)
            _, tb = tensor_rows(grid, u, v, a, b, order)
            X = np.take(flat, ids[sl], axis=0)  # (m, K, d)
            for r, dst in enumerate(views):
                dst[sl] = np.matmul(tb[r].T[:, None, :], X)[:, 0]
        return out
    perm = _sort_by_patch(ids, ia, ib, nel, na, nb)
    cnt = np.bincount(ids, minlength=nel)
    ptr = np.zeros(nel + 1, dtype=np.int64)
    np.cumsum(cnt, out=ptr[1:])
    used = np.flatnonzero(cnt)
    ends = ptr[used + 1]
    # sorted order: parameters gathered once, patch coordinates repeated run by run (no gathers)
    a_s = np.repeat(used // nb, cnt[used])
    b_s = np.repeat(used % nb, cnt[used])
    u = (np.take(s, perm) - grid.su[a_s]) / grid.ws[a_s]
    v = (np.take(t, perm) - grid.tu[b_s]) / grid.wt[b_s]
    tbuf = np.empty((len(pairs), K, slab))
    rbuf = np.empty((len(pairs), d, slab))
    k0 = 0
    while k0 < used.size:
        i0 = int(ptr[used[k0]])
        k1 = max(int(np.searchsorted(ends, i0 + slab, side="right")), k0 + 1)
        i1 = int(ends[k1 - 1])
        m = i1 - i0
        if m > tbuf.shape[2]:  # one patch with more points than a slab
            tbuf = np.empty((len(pairs), K, m))
            rbuf = np.empty((len(pairs), d, m))
        sl = slice(i0, i1)
        _, tb = tensor_rows(grid, u[sl], v[sl], a_s[sl], b_s[sl], order, tbuf[:, :, :m])
        res = rbuf[:, :, :m]
        for e in used[k0:k1].tolist():
            j0, j1 = int(ptr[e]) - i0, int(ptr[e + 1]) - i0
            np.matmul(flat[e].T, tb[:, :, j0:j1], out=res[:, :, j0:j1])
        idx = perm[sl]
        for r, dst in enumerate(views):
            for c in range(d):  # column by column: a scatter of contiguous values
                dst[:, c][idx] = res[r, c]
        k0 = k1
    return out


def _sort_by_patch(ids, ia, ib, nel, na, nb):
    """A stable permutation sorting the points by patch: radix sorts of 16-bit keys where they fit."""
    if nel < 32767:
        return np.argsort(ids.astype(np.int16), kind="stable")
    if na < 32767 and nb < 32767:  # two stable radix passes: by t-patch, then by s-patch
        o1 = np.argsort(ib.astype(np.int16), kind="stable")
        return o1[np.argsort(np.take(ia, o1).astype(np.int16), kind="stable")]
    return np.argsort(ids, kind="stable")


def _grid_bases(deg, u, order, width):
    """Bernstein basis and its derivatives w.r.t. the global parameter, points first ``(len(u), deg+1)``."""
    return [b.T for b in basis_rows(deg, u, order, 1.0 / width if order else None)]


def _element_columns(b, nb):
    """``(e, cols)`` for each element column ``e < nb`` that holds grid columns: the indices ``j`` with
    ``b[j] == e``, as a slice when they are contiguous (a slice gives views to write into)."""
    order = np.argsort(b, kind="stable")
    starts = np.searchsorted(b[order], np.arange(nb + 1))
    for e in range(nb):
        cols = order[starts[e]:starts[e + 1]]
        if cols.size == 0:
            continue
        if np.all(np.diff(cols) == 1):
            cols = slice(int(cols[0]), int(cols[-1]) + 1)
        yield e, cols


def evaluate_patch_grid(grid, nets, s, t, order=0, rational=True):
    """Cartesian points (and for ``order=1`` the first partials) on the parameter grid ``s x t`` of the
    patches ``nets`` ``(patches, p+1, q+1, d)`` of ``grid``, channels first: a list of ``(d', ns, nt)``
    arrays ``[P]`` or ``[P, P_s, P_t]``. With ``rational`` the nets are homogeneous (``d' = d - 1``).

    Uses the tensor structure: the s-contraction is done once per s value and element row, then one
    matrix product per element row handles all t values in it; the rational quotient ((2.10)'s rule) is
    applied block by block while the block is in cache.
    """
    p, q = grid.degree
    na, nb = grid.shape
    order = min(int(order), 1)
    if not rational:
        return _grid_polynomial(grid, nets, s, t, order)
    d = nets.shape[-1]
    a, _, u, _, ds, _ = grid.locate(s, np.full(s.shape, grid.tu[0]))
    _, b, _, v, _, dt = grid.locate(np.full(t.shape, grid.su[0]), t)
    bu = _grid_bases(p, u, order, ds)
    bv = _grid_bases(q, v, order, dt)
    xs = []
    for k in range(order + 1):
        # x[b, j, d, s] = sum_i bu[k][s, i] net[a(s), b, i, j, d]
        x = np.empty((nb, q + 1, d, s.size))
        for e in range(na):
            rows = np.nonzero(a == e)[0]
            if rows.size:
                blk = nets[e * nb:(e + 1) * nb]  # (nb, p+1, q+1, d)
                x[..., rows] = np.tensordot(blk, bu[k][rows], axes=([1], [1]))
        xs.append(x)
    out = [np.empty((d - 1, s.size, t.size)) for _ in range(1 + 2 * order)]
    for e, cols in _element_columns(b, nb):

        def block(x, basis):
            # (d*s, j) @ (j, c): the product comes out in the output's own (d, s, c) order, no transpose
            return (x[e].reshape(q + 1, d * s.size).T @ basis[cols].T).reshape(d, s.size, -1)

        h = block(xs[0], bv[0])
        w = h[-1]
        if np.any(w <= 0):
            raise GeometryError("the denominator (the weight function) is not positive at some grid point")
        view = isinstance(cols, slice)  # a slice gives views to write into; an index array gives copies
        dst = [o[:, :, cols] if view else np.empty((d - 1, s.size, len(cols))) for o in out]
        pt = dst[0]
        np.divide(h[:-1], w, out=pt)
        if order:
            for m, (xk, basis) in enumerate(((xs[1], bv[0]), (xs[0], bv[1])), start=1):
                hd = block(xk, basis)
                tmp = hd[-1] * pt
                np.subtract(hd[:-1], tmp, out=tmp)
                np.divide(tmp, w, out=dst[m])
        if not view:
            for o, x in zip(out, dst):
                o[:, :, cols] = x
    return out


def _grid_polynomial(grid, nets, s, t, order):
    p, q = grid.degree
    d = nets.shape[-1]
    na, nb = grid.shape
    a, _, u, _, ds, _ = grid.locate(s, np.full(s.shape, grid.tu[0]))
    _, b, _, v, _, dt = grid.locate(np.full(t.shape, grid.su[0]), t)
    bu = _grid_bases(p, u, order, ds)
    bv = _grid_bases(q, v, order, dt)
    sord = np.argsort(a, kind="stable")
    sstart = np.searchsorted(a[sord], np.arange(na + 1))
    out = [np.empty((d, s.size, t.size)) for _ in range(1 + 2 * order)]
    pairs = [(0, 0, 0)] + ([(1, 1, 0), (2, 0, 1)] if order else [])
    xs = {}
    for k in sorted({pk for _, pk, _ in pairs}):
        x = np.empty((nb, q + 1, d, s.size))
        for e in range(na):
            rows = sord[sstart[e]:sstart[e + 1]]
            if rows.size:
                x[..., rows] = np.tensordot(nets[e * nb:(e + 1) * nb], bu[k][rows], axes=([1], [1]))
        xs[k] = x
    for e, cols in _element_columns(b, nb):
        for m, k, l in pairs:
            # out[m] as (d*s, t): the block (d*s, j) @ (j, c) lands in place, in the output's order (a
            # transposed copy of every block cost 4-5x the products themselves)
            xe = xs[k][e].reshape(q + 1, d * s.size).T
            flat = out[m].reshape(d * s.size, t.size)
            if isinstance(cols, slice):
                np.matmul(xe, bv[l][cols].T, out=flat[:, cols])
            else:
                flat[:, cols] = xe @ bv[l][cols].T
    return out

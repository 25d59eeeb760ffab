"""Bézier extraction of a T-spline and its vectorized evaluation (seed (15.7)-(15.9), §15.8).

The domain is cut by every distinct knot value of ``knots_s`` and ``knots_t`` into elements on which
each blending function is one polynomial. For element e and each blending function i supported on it,
the extraction stores the 1-D Bernstein coefficients of ``N[s_i]`` on the element's s-interval and of
``N[t_i]`` on its t-interval (their outer product is the row of the extraction operator). The
operator depends on the topology only; the element's homogeneous Bézier net
``sum_i (outer product) (w_i P_i, w_i)`` is a multiplication, redone when control points move.
"""
import math

import numpy as np

from cagd_wb.core.rational import surface_derivatives
from cagd_wb.core.tspline.blend import bezier_coefficients
from cagd_wb.errors import GeometryError


class Extraction:
    """Extraction operators of a T-spline topology: per element, functions and 1-D coefficients."""

    def __init__(self, degree, knots_s, knots_t, sv, tv, domain):
        p, q = degree
        (s0, s1), (t0, t1) = domain
        su = np.unique(knots_s)
        tu = np.unique(knots_t)
        self.su = su[(su >= s0) & (su <= s1)]
        self.tu = tu[(tu >= t0) & (tu <= t1)]
        self.degree = (p, q)
        na, nb = self.su.size - 1, self.tu.size - 1
        self.shape = (na, nb)
        self.inv_s, self.inv_t = 1.0 / np.diff(self.su), 1.0 / np.diff(self.tu)
        self._locators = None
        ks = np.asarray(knots_s)[sv]  # (n, p+2) knot values
        kt = np.asarray(knots_t)[tv]
        ia, ca = self._pieces(ks, self.su)
        ib, cb = self._pieces(kt, self.tu)
        # pair every s-piece of function f with every t-piece of f
        fs, fa, cs = ia[0], ia[1], ca
        ft, fb, ct = ib[0], ib[1], cb
        order_t = np.argsort(ft, kind="stable")
        ft, fb, ct = ft[order_t], fb[order_t], ct[order_t]
        n = sv.shape[0]
        start_t = np.searchsorted(ft, np.arange(n + 1))
        cnt = start_t[fs + 1] - start_t[fs]
        rep_s = np.repeat(np.arange(fs.size), cnt)
        offs = np.arange(rep_s.size) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        idx_t = start_t[fs[rep_s]] + offs
        func = fs[rep_s]
        cell = fa[rep_s] * nb + fb[idx_t]
        order = np.argsort(cell, kind="stable")
        self.func = func[order]
        self.cell = cell[order]
        self.cs = cs[rep_s][order]
        self.ct = ct[idx_t][order]
        self.ptr = np.searchsorted(self.cell, np.arange(na * nb + 1))
        if np.any(np.diff(self.ptr) == 0):
            e = int(np.argwhere(np.diff(self.ptr) == 0)[0][0])
            a, b = divmod(e, nb)
            raise GeometryError(f"no blending function is supported on the element [{self.su[a]:g}, "
                                f"{self.su[a + 1]:g}] x [{self.tu[b]:g}, {self.tu[b + 1]:g}]: the denominator "
                                f"of (15.7) vanishes there")

    @staticmethod
    def _pieces(kv, br):
        """All (function, interval) pairs with the function supported on the interval, and coefficients."""
        lo = np.searchsorted(br, kv[:, 0], side="left")
        hi = np.searchsorted(br, kv[:, -1], side="left")  # intervals lo .. hi-1 lie in the support
        lo = np.clip(lo - 1, 0, None)  # support may start before the domain
        hi = np.clip(hi + 1, None, br.size - 1)
        cnt = np.clip(hi - lo, 0, None)
        f = np.repeat(np.arange(kv.shape[0]), cnt)
        a = np.repeat(lo, cnt) + (np.arange(f.size) - np.repeat(np.cumsum(cnt) - cnt, cnt))
        c = bezier_coefficients(kv[f], br[a], br[a + 1])
        keep = np.any(c != 0, axis=1)
        return (f[keep], a[keep]), c[keep]

    def nets(self, hpoints):
        """Homogeneous Bézier nets ``(na*nb, p+1, q+1, 4)`` from homogeneous control points ``(n, 4)``."""
        p, q = self.degree
        out = np.zeros((self.ptr.size - 1, p + 1, q + 1, hpoints.shape[1]))
        chunk = 200000
        for c0 in range(0, self.func.size, chunk):
            sl = slice(c0, c0 + chunk)
            contrib = np.einsum("mi,mj,md->mijd", self.cs[sl], self.ct[sl], hpoints[self.func[sl]])
            cells = self.cell[sl]  # sorted, so each cell is one contiguous run
            starts = np.r_[0, np.nonzero(np.diff(cells))[0] + 1]
            out[cells[starts]] += np.add.reduceat(contrib, starts, axis=0)
        return out

    def update_nets(self, nets, k, delta):
        """Add the change ``delta`` (4,) of homogeneous control point ``k`` to the nets (in place)."""
        m = np.nonzero(self.func == k)[0]
        np.add.at(nets, self.cell[m], np.einsum("mi,mj,d->mijd", self.cs[m], self.ct[m], delta))

    @property
    def locators(self):
        """Lookup tables for the element index in s and in t (built on first use)."""
        if self._locators is None:
            self._locators = (Locator(self.su), Locator(self.tu))
        return self._locators

    def locate(self, s, t):
        a = np.clip(np.searchsorted(self.su, s, side="right") - 1, 0, self.shape[0] - 1)
        b = np.clip(np.searchsorted(self.tu, t, side="right") - 1, 0, self.shape[1] - 1)
        ds = self.su[a + 1] - self.su[a]
        dt = self.tu[b + 1] - self.tu[b]
        return a, b, (s - self.su[a]) / ds, (t - self.tu[b]) / dt, ds, dt


def bernstein_basis(n, u):
    """``B_i^n(u)`` ``(len(u), n+1)`` from powers of u and 1-u (for u in [0, 1] every term is a product
    of numbers in [0, 1] times a binomial: no cancellation, error a few ulps)."""
    w = 1.0 - u
    pu, pw = [np.ones_like(u)], [np.ones_like(u)]
    for _ in range(n):
        pu.append(pu[-1] * u)
        pw.append(pw[-1] * w)
    return np.stack([math.comb(n, i) * pu[i] * pw[n - i] for i in range(n + 1)], axis=1)


def _bases(deg, u, order, scale):
    """Bernstein basis and its derivatives w.r.t. the global parameter (the hodograph rule, §2.7)."""
    out = [bernstein_basis(deg, u)]
    for k in range(1, order + 1):
        if k > deg:
            out.append(np.zeros((u.size, deg + 1)))
            continue
        low = bernstein_basis(deg - k, u)
        # k-th derivative of B_i^n: n!/(n-k)! sum_j (-1)^(k-j) C(k, j) B_(i-j)^(n-k)
        d = np.zeros((u.size, deg + 1))
        for j in range(k + 1):
            c = (-1) ** (k - j) * math.comb(k, j)
            d[:, j:j + deg - k + 1] += c * low
        out.append(d * (math.perm(deg, k) / scale[:, None] ** k))
    return out


class Locator:
    """Element index along one direction through a uniform lookup table (no binary search per point).

    ``br`` are the element breaks. Bin k of the table covers ``[x0 + k w, x0 + (k+1) w)`` with w at most
    half the shortest element where the table size allows, so a bin holds at most one break and one
    comparison finishes the search; points in the (rare) bins that hold several breaks fall back to
    ``searchsorted``. Returns the same index as ``searchsorted(br, x, 'right') - 1`` clipped to the
    elements, so a parameter on a break belongs to the element on its right (the last break to the last
    element).
    """

    def __init__(self, br, cap=1 << 16):
        br = np.asarray(br, dtype=float)
        self.br = br
        self.n = br.size - 1
        x0, x1 = float(br[0]), float(br[-1])
        width = float(np.diff(br).min())
        size = int(min(cap, max(16, math.ceil(2.0 * (x1 - x0) / width))))
        self.size, self.x0, self.scale = size, x0, size / (x1 - x0)
        starts = x0 + np.arange(size + 1) / self.scale
        lo = np.clip(np.searchsorted(br, starts[:-1], side="right") - 1, 0, self.n - 1)
        hi = np.clip(np.searchsorted(br, starts[1:], side="right") - 1, 0, self.n - 1)
        self.table = lo.astype(np.int64)
        self.multi = (hi - lo) > 1
        self.any_multi = bool(self.multi.any())
        self.next = br[1:].copy()
        self.next[-1] = np.inf  # the last element takes the domain end

    def __call__(self, x):
        k = ((x - self.x0) * self.scale).astype(np.int64)
        np.clip(k, 0, self.size - 1, out=k)
        a = self.table[k]
        a += x >= self.next[a]
        if self.any_multi:
            m = np.flatnonzero(self.multi[k])
            if m.size:
                a[m] = np.clip(np.searchsorted(self.br, x[m], side="right") - 1, 0, self.n - 1)
        return a


def _bernstein_rows(n, u, out):
    """``B_i^n(u)`` as rows ``out[i]`` (channels first: each row a contiguous vector operation)."""
    w = 1.0 - u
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


def _basis_rows(deg, u, order, inv):
    """Rows of the Bernstein basis and its derivatives w.r.t. the global parameter: a list of
    ``(deg+1, m)`` arrays, entry k the k-th derivative (hodograph rule, §2.7; ``inv`` = 1 / interval)."""
    m = u.size
    out = [_bernstein_rows(deg, u, np.empty((deg + 1, m)))]
    for k in range(1, order + 1):
        d = np.zeros((deg + 1, m))
        if k <= deg:
            low = _bernstein_rows(deg - k, u, np.empty((deg - k + 1, m)))
            # k-th derivative of B_i^n: n!/(n-k)! sum_j (-1)^(k-j) C(k, j) B_(i-j)^(n-k)
            for j in range(k + 1):
                d[j:j + deg - k + 1] += ((-1) ** (k - j) * math.comb(k, j)) * low
            d *= math.perm(deg, k) * inv ** k
        out.append(d)
    return out


def _tensor_rows(ext, u, v, ia, ib, order, out=None):
    """Tensor-product basis rows ``(len(pairs), (p+1)(q+1), m)`` for the derivative pairs (k, l)."""
    p, q = ext.degree
    bu = _basis_rows(p, u, order, ext.inv_s[ia] if order else None)
    bv = _basis_rows(q, v, order, ext.inv_t[ib] if order else None)
    pairs = [(k, l) for k in range(order + 1) for l in range(order + 1 - k)]
    tb = np.empty((len(pairs), (p + 1) * (q + 1), u.size)) if out is None else out
    for r, (k, l) in enumerate(pairs):
        for i in range(p + 1):
            for j in range(q + 1):
                np.multiply(bu[k][i], bv[l][j], out=tb[r, i * (q + 1) + j])
    return pairs, tb


def evaluate_scattered(ext, nets, s, t, order=0, slab=32768):
    """Partial derivatives ``H_(k,l)`` ``(order+1, order+1, N, d)`` (k + l <= order filled) of the
    Bézier nets ``nets`` ``(elements, p+1, q+1, d)`` at scattered points (15.7)-(15.8).

    Each point's element comes from a lookup table (:class:`Locator`). When elements hold many points,
    the points are sorted by element (a radix sort of small integers) and each element's net meets all
    its points in one matrix product ``net^T (tensor basis rows)``; the work runs in slabs of whole
    elements of about ``slab`` points whose buffers stay in cache, the basis built channels first (one
    contiguous vector operation per basis function). When elements hold few points, each point's net is
    gathered and contracted by one batched product per slab instead (no Python loop over elements).
    """
    p, q = ext.degree
    na, nb = ext.shape
    nel = nets.shape[0]
    d = nets.shape[-1]
    K = (p + 1) * (q + 1)
    flat = nets.reshape(nel, K, d)
    n = s.size
    out = np.zeros((order + 1, order + 1, n, d))  # entries with k + l > order stay 0
    pairs = [(k, l) for k in range(order + 1) for l in range(order + 1 - k)]
    views = [out[k, l] for k, l in pairs]
    if n == 0:
        return out
    ia, ib = ext.locators[0](s), ext.locators[1](t)
    ids = ia * nb + ib
    if n < 24 * nel:  # few points per element: gather each point's net
        for i0 in range(0, n, slab):
            sl = slice(i0, i0 + slab)
            a, b = ia[sl], ib[sl]
            u = (s[sl] - ext.su[a]) * ext.inv_s[a]
            v = (t[sl] - ext.tu[b]) * ext.inv_t[b]
            _, tb = _tensor_rows(ext, u, v, a, b, order)
            X = np.take(flat, ids[sl], axis=0)  # (m, K, d)
            for r, dst in enumerate(views):
                dst[sl] = np.matmul(tb[r].T[:, None, :], X)[:, 0]
        return out
    if nel < 32767:  # radix sort of 16-bit keys
        perm = np.argsort(ids.astype(np.int16), kind="stable")
    elif na < 32767 and nb < 32767:  # two stable radix passes: by t-element, then by s-element
        o1 = np.argsort(ib.astype(np.int16), kind="stable")
        perm = o1[np.argsort(np.take(ia, o1).astype(np.int16), kind="stable")]
    else:
        perm = np.argsort(ids, kind="stable")
    cnt = np.bincount(ids, minlength=nel)
    ptr = np.zeros(nel + 1, dtype=np.int64)
    np.cumsum(cnt, out=ptr[1:])
    used = np.flatnonzero(cnt)
    ends = ptr[used + 1]
    # sorted order: parameters gathered once, element coordinates repeated run by run (no gathers)
    a_s = np.repeat(used // nb, cnt[used])
    b_s = np.repeat(used % nb, cnt[used])
    u = (np.take(s, perm) - ext.su[a_s]) * ext.inv_s[a_s]
    v = (np.take(t, perm) - ext.tu[b_s]) * ext.inv_t[b_s]
    tbuf = np.empty((len(pairs), K, slab))
    rbuf = np.empty((len(pairs), d, slab))
    k0 = 0
    while k0 < used.size:
        i0 = int(ptr[used[k0]])
        k1 = max(int(np.searchsorted(ends, i0 + slab, side="right")), k0 + 1)
        i1 = int(ends[k1 - 1])
        m = i1 - i0
        if m > tbuf.shape[2]:  # one element with more points than a slab
            tbuf = np.empty((len(pairs), K, m))
            rbuf = np.empty((len(pairs), d, m))
        sl = slice(i0, i1)
        _, tb = _tensor_rows(ext, u[sl], v[sl], a_s[sl], b_s[sl], order, tbuf[:, :, :m])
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


def evaluate_grid(ext, nets, s, t, order=0):
    """Cartesian points (and for ``order=1`` the first partials) on the grid ``s x t``, channels first:
    a list of ``(3, ns, nt)`` arrays ``[P]`` or ``[P, P_s, P_t]``.

    Uses the tensor structure: the s-contraction is done once per s value and element row, then one
    matrix product per element row handles all t values in it; the rational quotient ((2.10)'s rule) is
    applied block by block while the block is in cache.
    """
    p, q = ext.degree
    na, nb = ext.shape
    order = min(int(order), 1)
    w = nets[..., -1]
    if np.all(np.abs(w - 1.0) <= 1e-14):
        # every element's denominator net is 1 to rounding: the denominator is the constant 1 (a standard or
        # semi-standard T-spline with its partition-of-unity weights, §15.7.6): evaluate the polynomial
        # patches with Cartesian Bézier points (error below 1e-14 relative)
        return _grid_polynomial(ext, nets[..., :-1] / w[..., None], s, t, order)
    d = nets.shape[-1]
    a, _, u, _, ds, _ = ext.locate(s, np.full(s.shape, ext.tu[0]))
    _, b, _, v, _, dt = ext.locate(np.full(t.shape, ext.su[0]), t)
    bu = _bases(p, u, order, ds)
    bv = _bases(q, v, order, dt)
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
    tord = np.argsort(b, kind="stable")
    starts = np.searchsorted(b[tord], np.arange(nb + 1))
    for e in range(nb):
        cols = tord[starts[e]:starts[e + 1]]
        if cols.size == 0:
            continue
        if np.all(np.diff(cols) == 1):
            cols = slice(int(cols[0]), int(cols[-1]) + 1)

        def block(x, basis):
            xe = x[e].reshape(q + 1, d * s.size)  # (j, d*s)
            return (basis[cols] @ xe).reshape(-1, d, s.size).transpose(1, 2, 0)  # (d, s, c)

        h = block(xs[0], bv[0])
        w = h[-1]
        if np.any(w <= 0):
            raise GeometryError("the denominator of (15.7) is not positive at some grid point")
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


def _grid_polynomial(ext, nets, s, t, order):
    p, q = ext.degree
    d = nets.shape[-1]
    na, nb = ext.shape
    a, _, u, _, ds, _ = ext.locate(s, np.full(s.shape, ext.tu[0]))
    _, b, _, v, _, dt = ext.locate(np.full(t.shape, ext.su[0]), t)
    bu = _bases(p, u, order, ds)
    bv = _bases(q, v, order, dt)
    sord = np.argsort(a, kind="stable")
    sstart = np.searchsorted(a[sord], np.arange(na + 1))
    tord = np.argsort(b, kind="stable")
    tstart = np.searchsorted(b[tord], np.arange(nb + 1))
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
    for e in range(nb):
        cols = tord[tstart[e]:tstart[e + 1]]
        if cols.size == 0:
            continue
        if np.all(np.diff(cols) == 1):
            cols = slice(int(cols[0]), int(cols[-1]) + 1)
        for m, k, l in pairs:
            y = (bv[l][cols] @ xs[k][e].reshape(q + 1, d * s.size)).reshape(-1, d, s.size)
            out[m][:, :, cols] = y.transpose(1, 2, 0)
    return out


def cartesian(h, order):
    """Cartesian derivatives from homogeneous ones (quotient rule of :mod:`cagd_wb.core.rational`)."""
    w = h[0, 0, ..., -1]
    if np.any(w <= 0):
        raise GeometryError("the denominator of (15.7) is not positive at some evaluated point")
    if order == 0:
        return h[0, 0, ..., :-1] / w[..., None]
    shape = h.shape
    flat = h.reshape(shape[0], shape[1], -1, shape[-1])
    return surface_derivatives(flat).reshape(shape[:-1] + (shape[-1] - 1,))

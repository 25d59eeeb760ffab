"""Bézier extraction of a T-spline and its vectorized evaluation (seed (15.7)-(15.9), §15.8).

The domain is cut by every distinct knot value of ``knots_s`` and ``knots_t`` into elements on which
each blending function is one polynomial. For element e and each blending function i supported on it,
the extraction stores the 1-D Bernstein coefficients of ``N[s_i]`` on the element's s-interval and of
``N[t_i]`` on its t-interval (their outer product is the row of the extraction operator). The
operator depends on the topology only; the element's homogeneous Bézier net
``sum_i (outer product) (w_i P_i, w_i)`` is a multiplication, redone when control points move.
"""
import numpy as np

from cagd_wb.core.elements import Locator, evaluate_patch_grid, evaluate_patches
from cagd_wb.core.rational import surface_derivatives
from cagd_wb.core.tspline.blend import bezier_coefficients
from cagd_wb.errors import GeometryError


class Extraction:
    """Extraction operators of a T-spline topology: per element, functions and 1-D coefficients."""

    def __init__(self, degree, knots_s, knots_t, sv, tv, domain, parent=None):
        p, q = degree
        (s0, s1), (t0, t1) = domain
        su = np.unique(knots_s)
        tu = np.unique(knots_t)
        self.su = su[(su >= s0) & (su <= s1)]
        self.tu = tu[(tu >= t0) & (tu <= t1)]
        self.degree = (p, q)
        na, nb = self.su.size - 1, self.tu.size - 1
        self.shape = (na, nb)
        self.ws, self.wt = np.diff(self.su), np.diff(self.tu)
        self.inv_s, self.inv_t = 1.0 / self.ws, 1.0 / self.wt
        self._locators = None
        ks = np.asarray(knots_s)[sv]  # (n, p+2) knot values
        kt = np.asarray(knots_t)[tv]
        self.ks, self.kt = ks, kt
        reuse_s = reuse_t = None
        if parent is not None:  # a refined topology: the 1-D pieces of unchanged functions are the parent's
            reuse_s = (parent.pieces_s, parent.su, _changed_rows(ks, parent.ks))
            reuse_t = (parent.pieces_t, parent.tu, _changed_rows(kt, parent.kt))
        ia, ca = self._pieces(ks, self.su, reuse_s)
        ib, cb = self._pieces(kt, self.tu, reuse_t)
        self.pieces_s, self.pieces_t = (ia[0], ia[1], ca), (ib[0], ib[1], cb)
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
    def _pieces(kv, br, reuse=None):
        """All (function, interval) pairs with the function supported on the interval, and coefficients.

        ``reuse``: ``((f, a, c), old breaks, changed)``, the pieces of a parent topology, its breaks and a
        mask of the functions whose knot vectors differ from the parent's: an unchanged function keeps its
        coefficients on every interval that is not split by a new break (the same numbers as a fresh
        computation, row by row), so only the changed functions and the split intervals are computed."""
        lo = np.searchsorted(br, kv[:, 0], side="left")
        hi = np.searchsorted(br, kv[:, -1], side="left")  # intervals lo .. hi-1 lie in the support
        lo = np.clip(lo - 1, 0, None)  # support may start before the domain
        hi = np.clip(hi + 1, None, br.size - 1)
        cnt = np.clip(hi - lo, 0, None)
        f = np.repeat(np.arange(kv.shape[0]), cnt)
        a = np.repeat(lo, cnt) + (np.arange(f.size) - np.repeat(np.cumsum(cnt) - cnt, cnt))
        old = interval_map(br, reuse[1]) if reuse is not None else None
        if old is None:
            c = bezier_coefficients(kv[f], br[a], br[a + 1])
        else:
            (of, oa, oc), _, changed = reuse
            known = ~changed[f] & (old[a] >= 0)  # unchanged function on an interval of the parent's
            new_of_old = np.full(reuse[1].size - 1, -1)
            new_of_old[old[old >= 0]] = np.nonzero(old >= 0)[0]
            mapped = new_of_old[oa] >= 0
            keys_old = of[mapped] * br.size + new_of_old[oa[mapped]]  # sorted: (function, interval) order
            keys = f * br.size + a
            c = np.zeros((f.size, kv.shape[1] - 1))
            if keys_old.size:
                pos = np.minimum(np.searchsorted(keys_old, keys), keys_old.size - 1)
                found = known & (keys_old[pos] == keys)
                c[found] = oc[mapped][pos[found]]  # a known pair the parent dropped had zero coefficients
            todo = ~known
            if todo.any():
                c[todo] = bezier_coefficients(kv[f[todo]], br[a[todo]], br[a[todo] + 1])
        keep = np.any(c != 0, axis=1)
        return (f[keep], a[keep]), c[keep]

    def nets(self, hpoints, parent=None):
        """Homogeneous Bézier nets ``(na*nb, p+1, q+1, 4)`` from homogeneous control points ``(n, 4)``.

        ``parent``: ``(extraction, nets, hpoints)`` of another topology (the one a refinement started from):
        an element that is one of the parent's, with the same functions and coefficients on it and the same
        points, takes the parent's net (the same sum); only the other elements are summed here."""
        p, q = self.degree
        out = np.zeros((self.ptr.size - 1, p + 1, q + 1, hpoints.shape[1]))
        pairs = None  # all
        stale = self._stale(parent, hpoints) if parent is not None else None
        if stale is not None:
            old_cell, stale = stale
            out[~stale] = parent[1][old_cell[~stale]]
            pairs = np.nonzero(stale[self.cell])[0]
        func, cell = (self.func, self.cell) if pairs is None else (self.func[pairs], self.cell[pairs])
        cs, ct = (self.cs, self.ct) if pairs is None else (self.cs[pairs], self.ct[pairs])
        chunk = 200000
        for c0 in range(0, func.size, chunk):
            sl = slice(c0, c0 + chunk)
            contrib = np.einsum("mi,mj,md->mijd", cs[sl], ct[sl], hpoints[func[sl]])
            cells = cell[sl]  # sorted, so each cell is one contiguous run
            starts = np.r_[0, np.nonzero(np.diff(cells))[0] + 1]
            out[cells[starts]] += np.add.reduceat(contrib, starts, axis=0)
        return out

    def _stale(self, parent, hpoints):
        """``(old cell per element or -1, stale mask)`` against ``parent`` (see :meth:`nets`), or ``None``."""
        ext, nets, hp = parent
        ma, mb = interval_map(self.su, ext.su), interval_map(self.tu, ext.tu)
        if ma is None or mb is None or ext.degree != self.degree or nets is None or hp.shape[1] != hpoints.shape[1]:
            return None
        nb_old = ext.shape[1]
        old_cell = np.where((ma[:, None] >= 0) & (mb[None, :] >= 0), ma[:, None] * nb_old + mb[None, :], -1).ravel()
        stale = old_cell < 0
        changed = _changed_rows(self.ks, ext.ks) | _changed_rows(self.kt, ext.kt) | _changed_rows(hpoints, hp)
        stale[self.cell[changed[self.func]]] = True  # where a changed function now lives
        gone = np.ones(ext.ks.shape[0], dtype=bool)  # parent functions that are not here unchanged
        n0 = min(gone.size, changed.size)
        gone[:n0] = changed[:n0]
        new_cell = np.full(ext.ptr.size - 1, -1)
        new_cell[old_cell[old_cell >= 0]] = np.nonzero(old_cell >= 0)[0]
        where = new_cell[ext.cell[gone[ext.func]]]
        stale[where[where >= 0]] = True  # where a changed function lived
        return old_cell, stale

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


def _changed_rows(rows, parent_rows):
    """Mask of the rows of ``rows`` that differ from ``parent_rows`` (rows beyond the parent's are new)."""
    n0 = min(rows.shape[0], parent_rows.shape[0])
    out = np.ones(rows.shape[0], dtype=bool)
    out[:n0] = np.any(rows[:n0] != parent_rows[:n0], axis=1)
    return out


def interval_map(br, old_br):
    """For each interval of the breaks ``br``: the interval of ``old_br`` it equals, or -1 (an interval split
    by a new break). ``None`` when ``br`` does not hold every old break (then nothing can be reused)."""
    pos = np.searchsorted(br, old_br)
    if pos.size and (pos[-1] >= br.size or not np.array_equal(br[np.minimum(pos, br.size - 1)], old_br)):
        return None
    out = np.full(br.size - 1, -1)
    whole = pos[1:] == pos[:-1] + 1  # old interval k is still one interval
    out[pos[:-1][whole]] = np.nonzero(whole)[0]
    return out


def evaluate_scattered(ext, nets, s, t, order=0, slab=32768):
    """Partial derivatives ``H_(k,l)`` ``(order+1, order+1, N, d)`` (k + l <= order filled) of the Bézier
    nets ``nets`` ``(elements, p+1, q+1, d)`` at scattered points (15.7)-(15.8): the elements form a grid of
    Bézier patches, evaluated by :func:`cagd_wb.core.elements.evaluate_patches`."""
    return evaluate_patches(ext, nets, s, t, order, slab)


def evaluate_grid(ext, nets, s, t, order=0):
    """Cartesian points (and for ``order=1`` the first partials) on the grid ``s x t``, channels first:
    a list of ``(3, ns, nt)`` arrays ``[P]`` or ``[P, P_s, P_t]`` (:func:`cagd_wb.core.elements.evaluate_patch_grid`).
    """
    w = nets[..., -1]
    if np.all(np.abs(w - 1.0) <= 1e-14):
        # every element's denominator net is 1 to rounding: the denominator is the constant 1 (a standard or
        # semi-standard T-spline with its partition-of-unity weights, §15.7.6): evaluate the polynomial
        # patches with Cartesian Bézier points (error below 1e-14 relative)
        return evaluate_patch_grid(ext, nets[..., :-1] / w[..., None], s, t, order, rational=False)
    return evaluate_patch_grid(ext, nets, s, t, order, rational=True)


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

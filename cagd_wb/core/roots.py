"""Real roots of polynomials in Bernstein form on an interval (seed ch. 9, §2.15).

A polynomial ``p(t) = sum c_i B_i^n(u)``, ``u = (t - t0)/(t1 - t0)``, is the explicit Bézier curve
``(t, p(t))`` of §2.15 with control points ``(t0 + i/n (t1 - t0), c_i)``. Its roots on ``[t0, t1]`` are
found without leaving the Bernstein basis, which is better conditioned there than the power basis (ch. 9):

- ``method="subdivide"`` (default), the combined subdivide & derivative algorithm of §9.2: de Casteljau
  bisection isolates roots by the variation-diminishing property (one sign change in the coefficients
  means exactly one root); where bisection stops making progress, the roots of the derivative split the
  interval into monotone pieces and reveal multiple roots (``|p(c)|`` within the running error bound at a
  critical point ``c``). Isolated roots are refined by the modified regula falsi (Illinois) method.
- ``method="hull"``, convex hull marching with deflation (§9.1): the left-most crossing of the control
  polygon's convex hull with the t axis never skips a root; a converged root is deflated by (9.1).

Refinement evaluates the *original* coefficients by a compensated de Casteljau algorithm (error-free
transformations: the result is as accurate as if computed in twice the working precision), so the only
error left is the conditioning of the root with respect to the coefficients themselves: a simple root
moves by about ``eps * sum |c_i| B_i(r) / |p'(r)|`` when the coefficients are rounded, and that is the
accuracy reached (the Wilkinson polynomial with roots k/20 comes out within 1.3e-10, where numpy.roots
on the power form misses by 4e-3).

Public names: :func:`bernstein_roots`, :func:`hull_clip`, :func:`sign_changes`,
:func:`compensated_de_casteljau`, :func:`condition_bound`, :func:`from_roots`.
"""
import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.validate import as_array, as_count, as_interval, as_params, as_tolerance
from cagd_wb.errors import ConvergenceError, DegreeError, GeometryError, ToleranceError

EPS = np.finfo(float).eps
#: Default bound on de Casteljau subdivisions per call; beyond it a ConvergenceError names the bound.
MAX_WORK = 20000
#: Largest degree :func:`bernstein_roots` accepts. Each subdivision and each compensated evaluation costs
#: O(n^2), and at this degree a polynomial with 40 clustered roots already takes seconds; above it a
#: DegreeError says so (degree 2000 used to run for hours).
ROOT_MAX_DEGREE = 256
_SPLIT = 134217729.0  # 2**27 + 1, Dekker's splitting constant


# --- error-free transformations (compensated evaluation) ----------------------------------------
def _two_sum(a, b):
    s = a + b
    z = s - a
    return s, (a - (s - z)) + (b - z)


def _split(a):
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def _two_prod(a, b):
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, al * bl - (((p - ah * bh) - al * bh) - ah * bl)


def compensated_de_casteljau(coeffs, u):
    """``p(u)`` for scalar Bernstein ``coeffs`` on [0, 1] at every ``u``, by compensated de Casteljau.

    Each step ``b_i <- (1-u) b_i + u b_(i+1)`` of (2.4) is done with TwoSum/TwoProduct, and the rounding
    errors are carried along in a second array: the result equals the value computed in doubled
    precision, rounded once (about ``eps |p(u)| + (n eps)^2 sum |c_i| B_i(u)``).
    """
    c = _scalar_coefficients(coeffs)
    u = as_params(u, "u")[0].ravel()
    s, es = _two_sum(1.0, -u)
    b = np.broadcast_to(c[:, None], (c.size, u.size)).copy()
    e = np.zeros_like(b)
    for _ in range(c.size - 1):
        p1, q1 = _two_prod(s, b[:-1])
        p2, q2 = _two_prod(u, b[1:])
        nb, sg = _two_sum(p1, p2)
        e = s * e[:-1] + u * e[1:] + (q1 + q2 + sg + es * b[:-1])
        b = nb
    return b[0] + e[0]


def condition_bound(coeffs, u):
    """``sum |c_i| B_i^n(u)``: the size of the change of ``p(u)`` under relative coefficient perturbations.

    Times ``eps`` it bounds what rounding the coefficients does to the value; divided by ``|p'(r)|`` it
    is the conditioning of a simple root r (the quantity ch. 9 compares between bases).
    """
    return bn.evaluate(np.abs(bn.as_coefficients(coeffs)), np.atleast_1d(as_params(u, "u")[0]))


def sign_changes(coeffs):
    """Number of sign changes in the coefficient sequence, zeros skipped (variation diminishing, §9.2)."""
    c = bn.as_coefficients(coeffs, min_rows=0, max_degree=None)  # O(n): any length, empty too
    s = np.sign(c[c != 0])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def from_roots(roots, interval=(0.0, 1.0)):
    """Bernstein coefficients on ``interval`` of ``prod (t - r_k)`` (§9.4), by products of degree-one factors."""
    t0, t1 = _interval(interval)
    roots = as_params(roots, "roots")[0].ravel()
    if roots.size > ROOT_MAX_DEGREE:
        raise DegreeError(f"roots: {roots.size} roots give a degree above ROOT_MAX_DEGREE = {ROOT_MAX_DEGREE}")
    c = np.array([1.0])
    for r in roots:
        c = bn.multiply(c, np.array([t0 - r, t1 - r]))
    return c


# --- convex hull of an explicit Bézier curve against the axis (§9.1, §7.7.2) ------------------------
_PAIRS = {}


def _pairs(m):
    if m not in _PAIRS:
        i, j = np.triu_indices(m, 1)
        _PAIRS[m] = (i, j)
    return _PAIRS[m]


def hull_clip(y, x=None):
    """The t-range where the convex hull of the points ``(x_i, y_i)`` reaches ``y <= 0``.

    ``y`` has shape ``(N, m)`` (one explicit Bézier curve a row; ``x`` defaults to ``i/(m-1)``, the
    explicit curve of §2.15). Returns ``(lo, hi)`` arrays; rows whose hull lies wholly above the axis get
    ``lo = +inf, hi = -inf``. The hull meets ``y <= 0`` in the hull of the points below the axis and of
    the crossings of the segments joining a point below to a point above, so no hull is built.
    This is the clip of Bézier clipping (§7.7.2) and the marching step of §9.1.
    """
    y = np.atleast_2d(as_array(y, "y"))
    if y.ndim != 2 or y.shape[1] < 2:
        raise GeometryError(f"y: hull_clip needs rows of at least 2 ordinates, got shape {y.shape}")
    if x is not None:
        x = as_array(x, "x")
    m = y.shape[1]
    i, j = _pairs(m)
    if x is None:
        xs = np.linspace(0.0, 1.0, m)
        xi, dx = xs[i], xs[j] - xs[i]
        below = y <= 0
        anyb = below.any(axis=1)
        lo = np.where(anyb, xs[np.argmax(below, axis=1)], np.inf)
        hi = np.where(anyb, xs[m - 1 - np.argmax(below[:, ::-1], axis=1)], -np.inf)
    else:
        x = np.broadcast_to(x, y.shape)
        xi, dx = x[:, i], x[:, j] - x[:, i]
        below = y <= 0
        lo = np.where(below, x, np.inf).min(axis=1)
        hi = np.where(below, x, -np.inf).max(axis=1)
    yi = y[:, i]
    cross = below[:, i] != below[:, j]
    if cross.any():
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = xi + dx * (yi / (yi - y[:, j]))
        lo = np.minimum(lo, np.where(cross, xc, np.inf).min(axis=1))
        hi = np.maximum(hi, np.where(cross, xc, -np.inf).max(axis=1))
    return lo, hi


# --- the public root finder ----------------------------------------------------------------------
def bernstein_roots(coeffs, interval=(0.0, 1.0), multiplicities=False, method="subdivide", rtol=None,
                    max_work=MAX_WORK):
    """Sorted real roots on ``interval`` of ``p(t) = sum c_i B_i^n((t - t0)/(t1 - t0))`` (ch. 9).

    ``coeffs`` are the Bernstein coefficients over ``interval = (t0, t1)`` (§2.2), and roots are returned
    in that parameter. A multiple root is reported once; with ``multiplicities=True`` the result is
    ``(roots, mults)``. ``rtol`` is the relative uncertainty assumed in the coefficients (default a few
    times the rounding of the de Casteljau algorithm, ``4 (n+1) eps``): a critical point where
    ``|p| <= rtol * sum |c_i| B_i`` is a multiple root. ``method`` is ``"subdivide"`` (§9.2) or
    ``"hull"`` (§9.1). More than ``max_work`` subdivisions raise :class:`ConvergenceError`.

    Raises :class:`GeometryError` for non-finite coefficients or an identically zero polynomial (every t
    would be a root), :class:`DomainError` for an empty interval, :class:`DegreeError` above
    ``ROOT_MAX_DEGREE`` (256), :class:`ToleranceError` for an ``rtol`` that is not a finite number in
    ``[eps, 1)`` (below eps no coefficient could be that accurate).
    """
    c = bn.as_coefficients(coeffs, max_degree=None)
    if c.ndim == 1 and c.size - 1 > ROOT_MAX_DEGREE:
        raise DegreeError(f"coeffs: degree {c.size - 1} is above ROOT_MAX_DEGREE = {ROOT_MAX_DEGREE} "
                          "(the work grows as n^2 a subdivision)")
    c = _scalar_coefficients(c)
    t0, t1 = _interval(interval)
    if rtol is not None:
        rtol = as_tolerance(rtol, "rtol", floor=EPS, why="the coefficients carry at least one rounding")
        if rtol >= 1:
            raise ToleranceError(f"rtol: a relative uncertainty must be < 1, got {rtol:g}")
    max_work = as_count(max_work, "max_work", 1, error=ConvergenceError)
    if method not in ("subdivide", "hull"):
        raise GeometryError(f"method: unknown root method {method!r}; use 'subdivide' or 'hull'")
    scale = np.abs(c).max()
    if scale == 0:
        raise GeometryError("the polynomial is identically zero: every parameter is a root")
    # Scale by a power of two (exact, so the coefficients are not perturbed): roots are invariant, and the
    # error-free transformations stay away from overflow.
    c = np.ldexp(c, -int(np.frexp(scale)[1]))
    n = c.size - 1
    if rtol is None:
        rtol = 4.0 * (n + 1) * EPS
    if method == "subdivide":
        found = _Solver(rtol, max_work).solve(c)
    else:
        found = _hull_marching(c, rtol, max_work)
    found.sort()
    roots = np.array([r for r, _ in found], dtype=float)
    mults = np.array([m for _, m in found], dtype=int)
    roots = t0 + roots * (t1 - t0)
    if t1 != 1.0 or t0 != 0.0:
        roots = np.clip(roots, t0, t1)
    return (roots, mults) if multiplicities else roots


def _scalar_coefficients(coeffs):
    c = bn.as_coefficients(coeffs)
    if c.ndim != 1:
        raise GeometryError(f"coeffs: scalar coefficients of shape (n+1,) expected, got {c.shape}")
    return c


def _interval(interval):
    """A root interval ``(t0, t1)`` of finite numbers with t0 < t1."""
    return as_interval(interval, "interval")


def _deflate_ends(c):
    """Exact zero coefficients at the ends are roots at u = 0 / 1; deflate them by (9.1)."""
    found = []
    k = 0
    while k < c.size - 1 and c[k] == 0.0:
        k += 1
    if k:
        found.append((0.0, k))
        for _ in range(k):  # y_i^1 = n/(i+1) y_(i+1)
            n = c.size - 1
            c = n / np.arange(1, n + 1) * c[1:]
    k = 0
    while k < c.size - 1 and c[-1 - k] == 0.0:
        k += 1
    if k:
        found.append((1.0, k))
        for _ in range(k):
            n = c.size - 1
            c = n / np.arange(n, 0, -1) * c[:-1]
    return c, found


class _Solver:
    """The combined subdivide & derivative algorithm (§9.2), with a shared bound on work."""

    def __init__(self, rtol, max_work):
        self.rtol = rtol
        self.max_work = max_work
        self.work = 0

    def _count(self, k=1):
        self.work += k
        if self.work > self.max_work:
            raise ConvergenceError(f"Bernstein root finding exceeded its work bound of {self.max_work} "
                                   "subdivisions (a cluster of roots closer than rounding can separate?)")

    def solve(self, c):
        self.original = c
        c, found = _deflate_ends(c)
        self.deflated = c
        if c.size > 1:
            found += self._solve(c, 0.0, 1.0, c)
        return found

    def _bound(self, c, u):
        return self.rtol * condition_bound(c, u)

    def _solve(self, c, lo, hi, q):
        """Roots ``(u, mult)`` in the open interval (lo, hi) of the global polynomial ``c``; ``q`` is its piece."""
        n = c.size - 1
        if n == 0:
            return []
        if n == 1:
            a, b = q[0], q[1]
            if a == b or (a > 0) == (b > 0) or a == 0 or b == 0:
                return []
            return [(lo + (hi - lo) * a / (a - b), 1)]
        brackets, multiple = [], []
        stack = [(q, lo, hi, 0, sign_changes(q))]
        while stack:
            piece, a, b, stall, v = stack.pop()
            if v == 0:
                continue
            if v == 1 and piece[0] != 0 and piece[-1] != 0:
                brackets.append((a, b))
                continue
            if stall < 3 and b - a > 64 * EPS * max(1.0, abs(a)):
                m = self._split_point(c, piece, a, b)
                self._count()
                left, right = bn.subdivide(piece, m)
                mid = a + (b - a) * m
                for part, pa, pb in ((left, a, mid), (right, mid, b)):
                    pv = sign_changes(part)
                    stack.append((part, pa, pb, stall + 1 if pv == v else 0, pv))
            else:
                multiple += self._by_derivative(c, a, b, piece, brackets)
        return sorted(multiple + self._refine(c, brackets))

    def _split_point(self, c, piece, a, b):
        """Split near the middle where ``|p|`` is clearly nonzero, so that no root sits on a split."""
        cands = np.array([0.5, 0.4375, 0.5625, 0.375, 0.625])
        val = np.abs(bn.de_casteljau(piece, cands))
        # Plain de Casteljau errs by at most about 2 n eps sum |q_i| B_i: ask for a clear margin over it.
        ok = val > 64 * (piece.size + 1) * EPS * bn.de_casteljau(np.abs(piece), cands)
        return float(cands[np.argmax(ok)]) if ok.any() else 0.5

    def _by_derivative(self, c, a, b, piece, brackets):
        """§9.2: the roots of p' split (a, b) into monotone pieces; a critical point with p ~ 0 is a multiple root."""
        n = c.size - 1
        crit = self._solve(bn.hodograph(c), a, b, bn.hodograph(piece))
        self._count(len(crit) + 1)
        pts = [a] + [u for u, _ in crit] + [b]
        vals = compensated_de_casteljau(c, np.array(pts))
        vals[0], vals[-1] = piece[0], piece[-1]  # the piece's end coefficients are p(a), p(b)
        bounds = self._bound(c, np.array(pts))
        is_root = np.abs(vals) <= bounds
        is_root[0] = piece[0] == 0
        is_root[-1] = piece[-1] == 0
        found = []
        for k, (u, m) in enumerate(crit, start=1):
            if is_root[k]:
                found.append((u, min(m + 1, n)))
        for k in range(len(pts) - 1):
            if is_root[k] or is_root[k + 1]:
                continue
            if (vals[k] > 0) != (vals[k + 1] > 0):
                brackets.append((pts[k], pts[k + 1]))
        return found

    def _refine(self, c, brackets):
        if not brackets:
            return []
        u = np.array([br[0] for br in brackets])
        v = np.array([br[1] for br in brackets])
        if c is self.deflated and c.size != self.original.size:
            # Refine on the coefficients as given, since deflating an end root rounds them:
            # p(u) / (u^k (1-u)^l) is the deflated polynomial, with the original's rounding only.
            k = int(np.argmax(self.original != 0))
            l = int(np.argmax(self.original[::-1] != 0))
            orig = [float(x) for x in self.original]
            defl = [float(x) for x in c]
            d0, d1 = float(c[0]), float(c[-1])

            def f(_, w):
                if w <= 0.0:
                    return d0
                if w >= 1.0:
                    return d1
                den = w ** k * (1.0 - w) ** l
                if den < _DEFLATE_FLOOR:
                    # u^k (1-u)^l (and p(u) with it) would underflow, to 0 or to a subnormal with few bits
                    # left (found by make fuzz: a root bracket at u = 4.7e-156 with k = 2): the deflated
                    # coefficients, whose rounding is a few ulps of theirs, are the accurate form there.
                    return _fine_evaluator(defl)(defl, w)
                return _fine_evaluator(orig)(orig, w) / den
            return [(r, 1) for r in illinois(c, u, v, evaluate=f)]
        return [(r, 1) for r in illinois(c, u, v)]


#: Below this, ``u^k (1-u)^l`` is too close to the subnormal range (2^60 above the smallest normal float) for
#: the original coefficients to give the deflated polynomial to full precision.
_DEFLATE_FLOOR = 2.0 ** 60 * 2.2250738585072014e-308

#: Above this many coefficients the one-point evaluators run on numpy arrays (O(n) vector steps) instead
#: of Python lists (O(n^2) interpreted steps, 40 ms a call at degree 128).
_LIST_LIMIT = 24


def _plain_evaluator(c):
    if len(c) <= _LIST_LIMIT:
        return _dc
    arr = np.asarray(c, dtype=float)
    return lambda _, u: float(bn.de_casteljau(arr, u))


def _fine_evaluator(c):
    if len(c) <= _LIST_LIMIT:
        return _cdc
    arr = np.asarray(c, dtype=float)
    return lambda _, u: float(compensated_de_casteljau(arr, u)[0])


def _dc(c, u):
    """Plain de Casteljau (2.4) at one parameter on a list of floats (no numpy overhead for one point)."""
    s = 1.0 - u
    b = list(c)
    for k in range(len(b) - 1, 0, -1):
        b = [s * b[i] + u * b[i + 1] for i in range(k)]
    return b[0]


def _cdc(c, u):
    """Compensated de Casteljau at one parameter (the scalar twin of :func:`compensated_de_casteljau`)."""
    s = 1.0 - u
    z = s - 1.0
    es = (1.0 - (s - z)) + (-u - z)
    uh, ul = _split(u)
    sh, sl = _split(s)
    b = list(c)
    e = [0.0] * len(b)
    for k in range(len(b) - 1, 0, -1):
        nb, ne = [], []
        for i in range(k):
            x, y = b[i], b[i + 1]
            p1 = s * x
            xh, xl = _split(x)
            q1 = sl * xl - (((p1 - sh * xh) - sl * xh) - sh * xl)
            p2 = u * y
            yh, yl = _split(y)
            q2 = ul * yl - (((p2 - uh * yh) - ul * yh) - uh * yl)
            t = p1 + p2
            zz = t - p1
            sg = (p1 - (t - zz)) + (p2 - zz)
            nb.append(t)
            ne.append(s * e[i] + u * e[i + 1] + (q1 + q2 + sg + es * x))
        b, e = nb, ne
    return b[0] + e[0]


def _illinois_one(c, a, b, fa, fb, f, max_iter):
    """One bracket [a, b] with f(a) f(b) < 0; Illinois steps, a bisection when a bracket fails to halve."""
    side = 0
    width = b - a
    for it in range(max_iter):
        if b - a <= 2 * np.spacing(max(abs(a), abs(b))):
            break
        if fb != fa:
            w = (a * fb - b * fa) / (fb - fa)
        else:
            w = 0.5 * (a + b)
        if it % 4 == 3:
            if b - a > 0.5 * width:
                w = 0.5 * (a + b)
            width = b - a
        if not a < w < b:
            w = 0.5 * (a + b)
        fw = f(c, w)
        if fw == 0:
            return w, w, 0.0, 0.0
        if (fw > 0) == (fa > 0):
            a, fa = w, fw
            if side == -1:
                fb *= 0.5
            side = -1
        else:
            b, fb = w, fw
            if side == 1:
                fa *= 0.5
            side = 1
    return a, b, fa, fb


def illinois(c, u, v, max_iter=4400, evaluate=None):
    """Refine the roots of scalar Bernstein ``c`` (on [0, 1]) bracketed by ``u < v``.

    The modified regula falsi (Illinois) method named in §9.2, with a bisection step whenever a bracket
    fails to halve in four steps. It runs first on plain de Casteljau values, then on compensated ones
    (so the last digits are those of the doubled-precision value), to adjacent doubles or an exact zero.
    """
    cl = [float(x) for x in _scalar_coefficients(c)]
    max_iter = as_count(max_iter, "max_iter", 1, error=ConvergenceError)
    u, v = as_params(u, "u")[0].ravel(), as_params(v, "v")[0].ravel()
    if u.shape != v.shape:
        raise GeometryError(f"v: {v.size} bracket ends for {u.size} starts")
    fine = _fine_evaluator(cl) if evaluate is None else evaluate
    plain = _plain_evaluator(cl)
    out = []
    for a, b in zip(np.atleast_1d(u), np.atleast_1d(v)):
        a, b = float(a), float(b)
        fa, fb = fine(cl, a), fine(cl, b)
        if fa == 0 or fb == 0 or (fa > 0) == (fb > 0):
            out.append(a if abs(fa) <= abs(fb) else b)
            continue
        a, b, fa, fb = _illinois_one(cl, a, b, fa, fb, plain, max_iter)
        if fa == 0:
            out.append(a)
            continue
        # Plain values may have the wrong sign near the root; restart from honest signs.
        fa, fb = fine(cl, a), fine(cl, b)
        if fa == 0 or fb == 0 or (fa > 0) == (fb > 0):
            # The plain bracket lost the root to rounding: widen it geometrically on compensated values.
            lo, hi, step = a, b, max(b - a, 1e-300)
            flo, fhi = fa, fb
            for _ in range(60):
                step *= 4
                lo, hi = max(0.0, a - step), min(1.0, b + step)
                flo, fhi = fine(cl, lo), fine(cl, hi)
                if (flo > 0) != (fhi > 0) or flo == 0 or fhi == 0:
                    break
            a, b, fa, fb = lo, hi, flo, fhi
            if fa == 0 or fb == 0 or (fa > 0) == (fb > 0):
                out.append(a if abs(fa) <= abs(fb) else b)
                continue
        a, b, fa, fb = _illinois_one(cl, a, b, fa, fb, fine, max_iter)
        out.append(a if abs(fa) <= abs(fb) else b)
    return out


def _hull_marching(c, rtol, max_work):
    """Convex hull marching with deflation (§9.1): roots in ascending order.

    The left-most crossing of the convex hull of the explicit curve with the t axis bounds the next
    root from the left, so no root is skipped. Windows of ``f_[t_k, 1]`` are clipped from both sides
    by their hulls (the one-dimensional Bézier clip of §7.7.2) and halved when a clip gains less than
    20 %, left half first; a window narrower than rounding is a root, which is deflated out of
    ``f_[t_k, 1]`` by (9.1) before the march goes on (a multiple root comes back at the same place).
    """
    c, found = _deflate_ends(c)
    orig = c
    work = 0
    q = c.copy()  # f_[start, 1]; its degree drops with each deflation
    start = 0.0
    raw = []
    while q.size > 1:
        root = None
        side = q[0] > 0  # the sign of f left of every window: no root was found in between
        stack = [(0.0, 1.0)]
        while stack:
            a, b = stack.pop()
            work += 1
            if work > max_work:
                raise ConvergenceError(f"convex hull marching exceeded its work bound of {max_work} steps")
            piece = bn.segment(q, a, b) if (a, b) != (0.0, 1.0) else q
            if abs(piece[0]) <= rtol * np.abs(piece).max() or (piece[0] > 0) != side:
                root = a  # f(a) vanishes to rounding, or the march sneaked past a root at a (§9.1)
                break
            if piece[0] < 0:
                piece = -piece
            lo, hi = hull_clip(piece[None, :])
            if not np.isfinite(lo[0]):
                continue
            na, nb = a + (b - a) * lo[0], a + (b - a) * hi[0]
            if nb - na <= 4 * EPS * max(1.0, abs(start + (1 - start) * na)) or \
                    np.all(np.abs(piece) <= rtol * np.abs(q).max()):
                root = na
                break
            if nb - na > 0.8 * (b - a):
                m = 0.5 * (na + nb)
                stack.append((m, nb))
                stack.append((na, m))
            else:
                stack.append((na, nb))
        if root is None:
            break
        r = start + (1.0 - start) * root
        raw.append(r)
        if root > 0:
            _, q = bn.subdivide(q, root) if root < 1 else (None, q[-1:])
        start = r
        n = q.size - 1
        if n == 0:
            break
        q = n / np.arange(1, n + 1) * q[1:]  # deflation (9.1)
        # A multiple root leaves the deflated polynomial vanishing at start to about eps^(1/m).
        while q.size > 1 and abs(q[0]) <= np.sqrt(rtol) * np.abs(q).max():
            raw.append(r)
            n = q.size - 1
            q = n / np.arange(1, n + 1) * q[1:]
    merged = []
    for r in raw:
        if merged and abs(r - merged[-1][0]) <= 4 * rtol ** (1 / 3):
            merged[-1][1] += 1
        else:
            merged.append([r, 1])
    out = list(found)
    for r, m in merged:
        r = float(r)
        if m == 1 and 0.0 < r < 1.0:
            r = _polish(orig, r)
        out.append((r, int(m)))
    return out


def _polish(c, r, steps=3):
    """A few Newton steps on compensated values (for the marching method's simple roots)."""
    d = bn.hodograph(c)
    for _ in range(steps):
        f = float(compensated_de_casteljau(c, r)[0])
        fp = float(bn.de_casteljau(d, r))
        if fp == 0 or f == 0:
            break
        nr = r - f / fp
        if not (0.0 <= nr <= 1.0) or abs(nr - r) > 1e-6:
            break
        r = nr
    return r


def real_roots_in(coeffs, interval=(0.0, 1.0)):
    """Convenience: roots of ``coeffs`` on ``interval``, or an empty array if the polynomial vanishes."""
    c = _scalar_coefficients(coeffs)
    if not np.any(c):
        return np.array([])
    return bernstein_roots(c, interval)


__all__ = ["bernstein_roots", "hull_clip", "sign_changes", "compensated_de_casteljau", "condition_bound",
           "from_roots", "illinois", "real_roots_in", "MAX_WORK", "ROOT_MAX_DEGREE"]

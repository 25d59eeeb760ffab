"""The first phase of the batch engine: split every curve into pieces, drop the piece pairs that cannot meet, and
finish the pairs that meet once, before any clipping.

Pieces hold fewer wiggles than their curves: the hodograph cones of short pieces are narrow, so most piece pairs
that meet are certified to meet at most once (:func:`~.layout.at_most_one`) and are finished by Newton's method
from the crossing of their chords (:func:`screen`); most of the other pairs are told apart by their
control-point boxes (§7.5) or their fat lines (7.6) (:func:`apart`). The splits are of equal parameter length
(:func:`uniform_pieces`: one product with constant subdivision matrices, §2.4) or at the x and y extrema
(:func:`monotone_pieces`, §7.6). :func:`split_phase` runs a few levels of this; the batch clips what is left.

Public names: :func:`split_phase`, :func:`split_level`, :func:`uniform_pieces`, :func:`monotone_pieces`,
:func:`piece_pairs`, :func:`apart`, :func:`screen`.
"""
import math

import numpy as np

from cagd_wb.core import bernstein as bn
from cagd_wb.core.intersect.layout import at_most_one, bernstein_rows, chord_start, fat_lines, segment
from cagd_wb.core.intersect.newton import newton
from cagd_wb.core.roots import EPS

__all__ = ["split_phase", "split_level", "uniform_pieces", "monotone_pieces", "piece_pairs", "apart", "screen"]

_GRIDS = {}


def _interior_roots(R, steps=4):
    """Sign changes in (0, 1) of the Bernstein polynomials in the columns of R (d+1, J): ``(col, t)``.

    The polynomials are sampled on 4d + 4 points by one matrix product (the Bernstein basis there, (2.1)), each
    sign change between neighbours is placed by a few Illinois steps (regula falsi that keeps its bracket).
    Two roots closer than the grid can be missed; that only leaves a piece that is not monotone, which the
    clipping engine handles like any other: the split points serve speed, not correctness."""
    d = R.shape[0] - 1
    g = _GRIDS.get(d)
    if g is None:
        u = np.linspace(0.0, 1.0, 4 * d + 5)
        basis = np.stack([math.comb(d, i) * u ** i * (1 - u) ** (d - i) for i in range(d + 1)], axis=1)
        g = _GRIDS[d] = (u, basis)
    u, basis = g
    V = basis @ R  # (G, J)
    neg = V < 0
    k, c = np.nonzero(neg[1:] != neg[:-1])
    if c.size == 0:
        return c, np.zeros(0)
    u0, u1, f0, f1 = u[k], u[k + 1], V[k, c], V[k + 1, c]
    w = R[:, c]
    for _ in range(steps):
        den = f1 - f0
        m = np.where(den != 0, u0 - f0 * (u1 - u0) / np.where(den != 0, den, 1.0), 0.5 * (u0 + u1))
        m = np.minimum(np.maximum(m, u0), u1)
        v = bernstein_rows(w[None], m)[0]
        right = (v < 0) == (f0 < 0)  # the root lies right of m
        u0, f0, f1 = np.where(right, m, u0), np.where(right, v, f0), np.where(right, 0.5 * f1, f1)
        u1, f1, f0 = np.where(right, u1, m), np.where(right, f1, v), np.where(right, f0, 0.5 * f0)
    t = 0.5 * (u0 + u1)
    inner = (t > 1e-9) & (t < 1 - 1e-9)
    return c[inner], t[inner]


def monotone_pieces(C):
    """Split every curve of the stack C (2, n+1, K) at the interior zeros of x' and y' (§7.6): pieces whose
    hodographs lie in one quadrant. Returns ``(pieces (2, n+1, M), owner (M,), lo (M,), hi (M,))``, sorted by
    owner then parameter."""
    K = C.shape[2]
    D = np.diff(C, axis=1)  # the hodograph's Bernstein coefficients, up to the factor n
    c, t = _interior_roots(np.concatenate([D[0], D[1]], axis=1))  # x' and y' in one stack
    col = np.concatenate([np.arange(K), c % K])
    brk = np.concatenate([np.zeros(K), t])
    order = np.lexsort((brk, col))
    col, brk = col[order], brk[order]
    nxt = np.concatenate([brk[1:], [1.0]])
    last = np.concatenate([col[1:] != col[:-1], [True]])
    hi = np.where(last, 1.0, nxt)
    keep = hi - brk > 1e-12
    col, lo, hi = col[keep], brk[keep], hi[keep]
    return segment(C[:, :, col], lo, hi, skip_ends=True), col, lo, hi


_SPLITS = {}


def uniform_pieces(C, m):
    """Split every curve of the stack C (d, n+1, K) into m pieces of equal parameter length: one matrix product
    with the (constant) subdivision matrices of §2.4. Returns what :func:`monotone_pieces` returns."""
    n, K = C.shape[1] - 1, C.shape[2]
    M = _SPLITS.get((n, m))
    if M is None:
        eye = np.eye(n + 1)
        M = _SPLITS[n, m] = np.concatenate([bn.segment(eye, k / m, (k + 1) / m) for k in range(m)])
    pieces = np.matmul(M, C).reshape(C.shape[0], m, n + 1, K).transpose(0, 2, 3, 1)
    pieces = pieces.reshape(C.shape[0], n + 1, K * m)  # column k m + i: piece i of curve k
    lo = np.tile(np.arange(m) / m, K)
    hi = np.tile(np.arange(1, m + 1) / m, K)
    hi[m - 1::m] = 1.0
    return np.ascontiguousarray(pieces), np.repeat(np.arange(K), m), lo, hi


def piece_pairs(A, oa, B, ob, K):
    """The pairs ``(ia, ib)`` of pieces of the same curve pair whose control-point boxes meet, sorted (A, B:
    Cartesian stacks)."""
    lo_a, hi_a = A.min(axis=1), A.max(axis=1)
    lo_b, hi_b = B.min(axis=1), B.max(axis=1)
    margin = 1e-12
    cb = np.bincount(ob, minlength=K)
    if np.all(cb == cb[0]) and np.all(np.bincount(oa, minlength=K) == oa.size // K):
        # m pieces a curve (uniform splits): every piece pair of a curve pair as one (K, ma, mb) block.
        ma, mb = oa.size // K, cb[0]
        la, ha = lo_a.reshape(2, K, ma, 1), hi_a.reshape(2, K, ma, 1)
        lb, hb = lo_b.reshape(2, K, 1, mb), hi_b.reshape(2, K, 1, mb)
        k, i, j = np.nonzero(np.all((la <= hb + margin) & (lb <= ha + margin), axis=0))
        return k * ma + i, k * mb + j
    sb = np.concatenate([[0], np.cumsum(cb)[:-1]])
    reps = cb[oa]                                  # each piece of A meets every piece of B of its pair
    ia = np.repeat(np.arange(oa.size), reps)
    first = np.repeat(np.cumsum(reps) - reps, reps)
    ib = sb[oa[ia]] + (np.arange(ia.size) - first)
    meet = np.all((lo_a[:, ia] <= hi_b[:, ib] + margin) & (lo_b[:, ib] <= hi_a[:, ia] + margin), axis=0)
    return ia[meet], ib[meet]


def apart(A, B, delta, tight=True):
    """True where the curves of the Cartesian stacks A and B cannot meet: the control points of one lie wholly
    on one side of the other's fat line (7.6) (the clip of §7.7 would find nothing, without its divisions).
    For the control points of rational curves (positive weights: the curve lies in their convex hull, §3.4)
    ``tight`` must be False."""
    out = np.zeros(A.shape[2], dtype=bool)
    for T, L in ((A, B), (B, A)):
        a, b, c, dmin, dmax = fat_lines(L, delta, tight)
        d = a * T[0] + b * T[1] + c
        out |= (d.max(axis=0) < dmin) | (d.min(axis=0) > dmax)
    return out


def screen(A, B, ia, ib, steps):
    """The piece pairs ``(A[..., ia], B[..., ib])`` that meet at most once (:func:`~.layout.at_most_one`), solved
    by Newton's method from the chords' crossing (``steps`` steps at most): ``(done, s, t)``, the pairs whose
    Newton converged inside the pair and their local parameters."""
    Ap, Bp = A[:, :, ia], B[:, :, ib]
    one = np.flatnonzero(at_most_one(Ap, Bp, rational=Ap.shape[0] == 3))
    Ao, Bo = Ap[:, :, one], Bp[:, :, one]
    u, v, res, _, _ = newton(Ao, Bo, *chord_start(Ao, Bo), steps - 1, inside=False)
    late = np.flatnonzero(res > 1e-13)  # most converge a step early: the last step only for the others
    if late.size:
        u[late], v[late], res[late], _, _ = newton(Ao[:, :, late], Bo[:, :, late], u[late], v[late], 1,
                                                   inside=False)
    hit = (res <= 1e-13) & (u >= -1e-9) & (u <= 1 + 1e-9) & (v >= -1e-9) & (v <= 1 + 1e-9)
    return one[hit], u[hit], v[hit]


def _halving(C):
    return uniform_pieces(C, 2)


def split_level(A, B, split, steps=4):
    """One level of :func:`split_phase` on the pairs ``(A[..., k], B[..., k])``: split both curves, keep the
    piece pairs whose boxes meet and that are not apart (:func:`apart`), finish those that meet once
    (:func:`screen`). Returns ``(rest, done, ranges)``: ``rest = (PA, PB, pair, piece of A, piece of B)`` of
    the pairs left, ``done = (pair, s, t)`` (parameters on the pair's curves) and the pieces' ranges
    ``(la, ha, lb, hb)`` on their curves."""
    K = A.shape[2]
    PA, oa, la, ha = split(A)
    PB, ob, lb, hb = split(B)
    rational = PA.shape[0] == 3
    XA, XB = (PA[:2] / PA[2:], PB[:2] / PB[2:]) if rational else (PA, PB)
    ia, ib = piece_pairs(XA, oa, XB, ob, K)
    delta = 64 * EPS * max(1.0, float(np.abs(XA).max(initial=0.0)),
                           float(np.abs(XB).max(initial=0.0)))
    near = ~apart(XA[:, :, ia], XB[:, :, ib], delta, tight=not rational)
    ia, ib = ia[near], ib[near]
    done, u, v = screen(PA, PB, ia, ib, steps)
    rest = np.ones(ia.size, dtype=bool)
    rest[done] = False
    ja, jb = ia[done], ib[done]
    hits = (oa[ja], la[ja] + (ha[ja] - la[ja]) * u, lb[jb] + (hb[jb] - lb[jb]) * v)
    return (PA, PB, oa[ia[rest]], ia[rest], ib[rest]), hits, (la, ha, lb, hb)


def split_phase(E1, E2, split, levels, steps=4):
    """``levels`` of :func:`split_level` on the pairs ``(E1[..., k], E2[..., k])`` (``split(stack)`` gives
    ``(pieces, owner, lo, hi)`` at the first level, halves at the next ones).

    Returns ``(hits, rest)``: ``hits = (pair, s, t)`` found (parameters on the whole curves), and
    ``rest = (A, B, pair, a0, a1, b0, b1)``: the piece pairs left, their curve pair and their ranges on it."""
    K = E1.shape[2]
    owner = np.arange(K)
    A, B = E1, E2
    ga0, ga1, gb0, gb1 = np.zeros(K), np.ones(K), np.zeros(K), np.ones(K)  # the pieces' ranges on their curves
    out_p, out_s, out_t = [], [], []
    for level in range(levels):
        (PA, PB, pair, ia, ib), (hp, hs, ht), (la, ha, lb, hb) = split_level(A, B, split if level == 0 else
                                                                             _halving, steps)
        out_p.append(owner[hp])
        out_s.append(ga0[hp] + (ga1[hp] - ga0[hp]) * hs)
        out_t.append(gb0[hp] + (gb1[hp] - gb0[hp]) * ht)
        ga0, ga1 = ga0[pair] + (ga1[pair] - ga0[pair]) * la[ia], ga0[pair] + (ga1[pair] - ga0[pair]) * ha[ia]
        gb0, gb1 = gb0[pair] + (gb1[pair] - gb0[pair]) * lb[ib], gb0[pair] + (gb1[pair] - gb0[pair]) * hb[ib]
        owner, A, B = owner[pair], PA[:, :, ia], PB[:, :, ib]
        if owner.size == 0:
            break
    hits = (np.concatenate(out_p), np.concatenate(out_s), np.concatenate(out_t))
    return hits, (A, B, owner, ga0, ga1, gb0, gb1)

"""Newton's method for intersections (§7.3.1), on stacks of the package's layout (:mod:`.layout`).

- :func:`newton`: Newton's method on ``A(s) = B(t)``, every candidate of a stack at once; polynomial stacks
  (2 rows) are evaluated by the O(n) Bernstein scheme, homogeneous ones (3 rows) by de Casteljau.
- :func:`tangent_points` (a stack) and :func:`tangent_point` (one candidate): Gauss-Newton on the tangency
  system ``A(s) - B(t) = 0, A'(s) x B'(t) = 0``.

The last step of every method (``finish``: polish, drop false candidates, one report per contact) is in
:mod:`.tangency`.
"""
import numpy as np

from cagd_wb.core.intersect.layout import (bernstein_rows, binomial_scaled, cross, evaluate_d1, evaluate_d2, sine,
                                           to_stack)

__all__ = ["newton", "tangent_points", "tangent_point", "newton_all", "TANGENT_TOL"]

#: Relative angle below which an intersection counts as a tangency.
TANGENT_TOL = 1e-6


def _homogeneous_residual(A, B):
    def ev(s, t):
        x, dx, _ = evaluate_d1(A, s)
        y, dy, _ = evaluate_d1(B, t)
        return x - y, dx, dy
    return ev


def _polynomial_residual(A, B):
    """With equal degrees the curves are one stack of 4 rows and their hodographs another, their coefficients
    scaled by the binomials once: an evaluation is two passes of :func:`~.layout.bernstein_rows`."""
    n, m = A.shape[1] - 1, B.shape[1] - 1
    dA = n * (A[:, 1:] - A[:, :-1])
    dB = m * (B[:, 1:] - B[:, :-1])
    if n == m:
        S = binomial_scaled(np.concatenate([A, B], axis=0))
        dS = binomial_scaled(np.concatenate([dA, dB], axis=0))

        def ev(s, t):
            u = np.stack([s, s, t, t])
            v, d = bernstein_rows(S, u, scaled=True), bernstein_rows(dS, u, scaled=True)
            return v[0:2] - v[2:4], d[0:2], d[2:4]
        return ev

    def ev2(s, t):
        return bernstein_rows(A, s) - bernstein_rows(B, t), bernstein_rows(dA, s), bernstein_rows(dB, t)
    return ev2


def newton(A, B, s, t, steps=8, inside=True):
    """Newton's method on ``A(s) = B(t)`` for each candidate of the stacks ``A``, ``B`` (aligned with s, t).

    Returns ``(s, t, residual, A'(s), B'(t))``. ``inside`` (the careful path): a step that leaves the curves
    by more than a hair is refused and the start kept, the others are clipped onto [0, 1]. Otherwise (the
    batch) the iterates are only kept within [-0.5, 1.5] so that they stay finite: a step far off the piece
    is lost anyway, and the caller decides.
    """
    ev = _polynomial_residual(A, B) if A.shape[0] == 2 else _homogeneous_residual(A, B)
    s, t = s.copy(), t.copy()
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        for _ in range(steps):
            if not inside:
                s = np.minimum(np.maximum(s, -0.5), 1.5)
                t = np.minimum(np.maximum(t, -0.5), 1.5)
            f, dx, dy = ev(s, t)
            det = dy[0] * dx[1] - dx[0] * dy[1]
            ok = np.abs(det) > 1e-300
            sd = np.where(ok, det, 1.0)
            ns = np.where(ok, s - (dy[0] * f[1] - f[0] * dy[1]) / sd, s)
            nt = np.where(ok, t - (dx[0] * f[1] - f[0] * dx[1]) / sd, t)
            if inside:
                keep = (ns >= -1e-9) & (ns <= 1 + 1e-9) & (nt >= -1e-9) & (nt <= 1 + 1e-9) & np.isfinite(ns) \
                    & np.isfinite(nt)
                s = np.where(keep, np.clip(ns, 0, 1), s)
                t = np.where(keep, np.clip(nt, 0, 1), t)
            else:
                s, t = ns, nt
        f, dx, dy = ev(s, t)
        res = np.hypot(f[0], f[1])
    return s, t, res, dx, dy


def newton_all(jobs):
    """:func:`newton` of the candidates of every ``(P, Q, s, t)`` of ``jobs`` (P, Q: one homogeneous curve
    ``(n+1, 3)`` each) as one stack (the steps run candidate by candidate, so each job gets what a run of its
    own gives); a list of ``(s, t, res, sin)`` (None for jobs without candidates)."""
    live = [k for k, (_, _, s, _) in enumerate(jobs) if s.size]
    out = [None] * len(jobs)
    if not live:
        return out
    A = np.concatenate([_repeat(jobs[k][0], jobs[k][2].size) for k in live], axis=2)
    B = np.concatenate([_repeat(jobs[k][1], jobs[k][2].size) for k in live], axis=2)
    s, t, res, dx, dy = newton(A, B, np.concatenate([jobs[k][2] for k in live]),
                               np.concatenate([jobs[k][3] for k in live]))
    sin = sine(dx, dy)
    cut = np.cumsum([0] + [jobs[k][2].size for k in live])
    for m, k in enumerate(live):
        sl = slice(cut[m], cut[m + 1])
        out[k] = (s[sl], t[sl], res[sl], sin[sl])
    return out


def _repeat(h, k):
    """The stack of k copies of one curve ``(n+1, d)``."""
    return np.broadcast_to(h.T[:, :, None], h.T.shape + (k,))


def tangent_points(A, B, s, t, steps=80, screen=8):
    """Gauss-Newton on ``A(s) - B(t) = 0, A'(s) x B'(t) = 0`` (§7.3.1) for stacks of candidates at once.

    Returns ``(s, t, residual, sin)``. Converges quadratically onto a contact of order 1 and linearly (to the
    conditioning limit) onto higher ones. Candidates stop when their step falls below 1e-13, and after
    every ``screen`` steps those whose tangents are still far from parallel (sin > 1e-3) or whose points are still
    apart (distance > 1e-6) stop too: no tangency is near them."""
    s, t = s.copy(), t.copy()
    live = np.arange(s.size)
    for it in range(steps):
        if live.size == 0:
            break
        ls, lt = s[live], t[live]
        ns, nt, sin, dist = _gauss_newton_step(A[:, :, live], B[:, :, live], ls, lt)
        moving = np.abs(ns - ls) + np.abs(nt - lt) > 1e-13  # below any contact's conditioning limit
        s[live], t[live] = ns, nt
        if (it + 1) % screen == 0:
            moving &= (sin <= 1e-3) & (dist <= 1e-6)
        live = live[moving]
    x, dx, _ = evaluate_d1(A, s)
    y, dy, _ = evaluate_d1(B, t)
    return s, t, np.hypot(*(x - y)), sine(dx, dy)


def _gauss_newton_step(A, B, ls, lt):
    """One step of :func:`tangent_points` by the normal equations; ``(s, t, sin, distance)`` (the last two at
    the start of the step)."""
    x, x1, x2 = evaluate_d2(A, ls)
    y, y1, y2 = evaluate_d2(B, lt)
    f0, f1, f2 = x[0] - y[0], x[1] - y[1], cross(x1, y1)
    j00, j01, j10, j11 = x1[0], -y1[0], x1[1], -y1[1]
    j20, j21 = cross(x2, y1), cross(x1, y2)
    a00 = j00 * j00 + j10 * j10 + j20 * j20
    a01 = j00 * j01 + j10 * j11 + j20 * j21
    a11 = j01 * j01 + j11 * j11 + j21 * j21
    g0 = j00 * f0 + j10 * f1 + j20 * f2
    g1 = j01 * f0 + j11 * f1 + j21 * f2
    det = a00 * a11 - a01 * a01
    ok = np.abs(det) > 1e-300
    det = np.where(ok, det, 1.0)
    ns = np.where(ok, ls - (a11 * g0 - a01 * g1) / det, ls)
    nt = np.where(ok, lt - (a00 * g1 - a01 * g0) / det, lt)
    good = np.isfinite(ns) & np.isfinite(nt)
    ns = np.minimum(np.maximum(np.where(good, ns, ls), 0.0), 1.0)
    nt = np.minimum(np.maximum(np.where(good, nt, lt), 0.0), 1.0)
    sin = np.abs(f2) / np.maximum(np.hypot(j00, j10) * np.hypot(j01, j11), 1e-300)
    return ns, nt, sin, np.hypot(f0, f1)


def tangent_point(P, Q, s, t, steps=30):
    """Gauss-Newton on the tangency system for one candidate on the curves ``P``, ``Q`` (homogeneous
    ``(n+1, 3)``), each step a least-squares solve: ``(s, t, residual)``."""
    A, B = to_stack(P[None]), to_stack(Q[None])
    s, t = np.array([s], float), np.array([t], float)
    for _ in range(steps):
        x, x1, x2 = evaluate_d2(A, s)
        y, y1, y2 = evaluate_d2(B, t)
        f = np.array([x[0, 0] - y[0, 0], x[1, 0] - y[1, 0], cross(x1, y1)[0]])
        J = np.array([[x1[0, 0], -y1[0, 0]], [x1[1, 0], -y1[1, 0]],
                      [cross(x2, y1)[0], cross(x1, y2)[0]]])
        step, *_ = np.linalg.lstsq(J, -f, rcond=None)
        ns, nt = s + step[0], t + step[1]
        if not (np.isfinite(ns).all() and np.isfinite(nt).all()):
            break
        s, t = np.clip(ns, 0, 1), np.clip(nt, 0, 1)
        if np.abs(step).max() <= 1e-16:
            break
    x, _, _ = evaluate_d1(A, s)
    y, _, _ = evaluate_d1(B, t)
    return float(s[0]), float(t[0]), float(np.hypot(*(x - y)[:, 0]))

"""The plain bilinear map (21.1) of a quad and two classic inverses of it: the comparison peers of the
birational inverse (the bench's, :mod:`cagd_wb.checks.quadmap`).

- ``bilinear_forward(corners, s, t)``: (21.1).
- ``bilinear_inverse_roots(corners, points)``: both pre-images, closed form with a square root [Wol90].
- ``bilinear_inverse_newton(corners, points, iterations)``: Newton's method, a fixed number of steps.
"""
import numpy as np

from cagd_wb.core.quadmap.quad import parameter_pairs, point_rows, validate_corners
from cagd_wb.core.validate import as_count

#: Most Newton steps of the comparison peer :func:`bilinear_inverse_newton`.
MAX_NEWTON_ITERATIONS = 100


def bilinear_forward(corners, s, t):
    """The plain bilinear map (21.1), shape ``(N, 2)``."""
    q = validate_corners(corners)
    s, t = parameter_pairs(s, t)
    s, t = s[:, None], t[:, None]
    return q[0] * ((1 - s) * (1 - t)) + q[1] * (s * (1 - t)) + q[2] * ((1 - s) * t) + q[3] * (s * t)


def bilinear_inverse_roots(corners, points):
    """Both pre-images of each point under the plain bilinear map (21.1), closed form (the square root of
    [Wol90]): returns ``(N, 2, 2)`` with ``[:, k] = (s, t)`` of root ``k`` (NaN where there is none; the
    linear case of a trapezoid gives one root twice). This is the comparison peer of the bench."""
    q = validate_corners(corners)
    p = point_rows(points)
    e = q[1] - q[0]
    f = q[2] - q[0]
    g = q[0] - q[1] - q[2] + q[3]
    hx, hy = p[:, 0] - q[0, 0], p[:, 1] - q[0, 1]
    # P - Q00 = e s + f t + g s t; eliminate s: k2 t^2 + k1 t + k0 = 0
    k2 = g[0] * f[1] - g[1] * f[0]
    k1 = e[0] * f[1] - e[1] * f[0] + (hx * g[1] - hy * g[0])
    k0 = hx * e[1] - hy * e[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        if abs(k2) <= 1e-14 * (abs(k1).max() if np.size(k1) else 1.0):
            t1 = -k0 / k1
            t2 = t1
        else:
            disc = np.sqrt(k1 * k1 - 4.0 * k0 * k2)
            # the stable pair of quadratic roots (no cancellation between -k1 and the root)
            qq = -0.5 * (k1 + np.copysign(disc, k1))
            t1 = qq / k2
            t2 = k0 / qq
        out = np.empty((p.shape[0], 2, 2))
        for k, tk in enumerate((t1, t2)):
            dx, dy = e[0] + g[0] * tk, e[1] + g[1] * tk
            use_x = np.abs(dx) >= np.abs(dy)
            sk = np.where(use_x, (hx - f[0] * tk) / dx, (hy - f[1] * tk) / dy)
            out[:, k, 0] = sk
            out[:, k, 1] = tk
    return out


def bilinear_inverse_newton(corners, points, iterations=8):
    """Newton's method on (21.1) from the centre of the square, a fixed number of vectorised steps;
    the second comparison peer."""
    q = validate_corners(corners)
    p = point_rows(points)
    iterations = as_count(iterations, "iterations", 0, MAX_NEWTON_ITERATIONS)
    e = q[1] - q[0]
    f = q[2] - q[0]
    g = q[0] - q[1] - q[2] + q[3]
    hx, hy = p[:, 0] - q[0, 0], p[:, 1] - q[0, 1]
    s = np.full(p.shape[0], 0.5)
    t = np.full(p.shape[0], 0.5)
    for _ in range(iterations):
        rx = e[0] * s + f[0] * t + g[0] * s * t - hx
        ry = e[1] * s + f[1] * t + g[1] * s * t - hy
        ja, jb = e[0] + g[0] * t, f[0] + g[0] * s
        jc, jd = e[1] + g[1] * t, f[1] + g[1] * s
        det = ja * jd - jb * jc
        s = s - (jd * rx - jb * ry) / det
        t = t - (ja * ry - jc * rx) / det
    return np.stack([s, t], axis=1)

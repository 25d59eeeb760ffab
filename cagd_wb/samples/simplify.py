"""Surfaces for T-spline simplification (issue 16): a smooth bicubic base with a few small bumps, the kind of
surface whose detail sits in a few regions only (the bench, the tests, the GUI command's test input)."""
import numpy as np

from cagd_wb.core.bspline import BSplineSurface


def bump_surface(rng, n=40, bumps=2, amplitude=0.05, radius=0.03, size=1.0):
    """A clamped uniform bicubic ``BSplineSurface`` on [0, 1]^2 with ``n x n`` control points: the graph of
    ``0.2 sin(2x) cos(1.5y)`` plus ``bumps`` Gaussians ``amplitude exp(-d^2 / radius^2)`` at random centres,
    sampled at the Greville abscissae (so x and y are linear in the parameters); coordinates times ``size``."""
    knots = np.r_[[0.0] * 3, np.linspace(0.0, 1.0, n - 2), [1.0] * 3]
    g = np.array([knots[i + 1:i + 4].mean() for i in range(n)])
    X, Y = np.meshgrid(g, g, indexing="ij")
    Z = 0.2 * np.sin(2 * X) * np.cos(1.5 * Y)
    for _ in range(bumps):
        cx, cy = rng.uniform(0.2, 0.8, 2)
        Z = Z + amplitude * np.exp(-((X - cx) ** 2 + (Y - cy) ** 2) / radius ** 2)
    return BSplineSurface(3, 3, knots, knots, size * np.stack([X, Y, Z], axis=-1))

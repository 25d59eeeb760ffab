"""Entries of the birational quad maps (seed ch. 21).

- ``verify_quadmap``: on fresh random convex and twisted quads (weights by (21.6), all positive so OCC can hold
  them), our forward map (21.2) against OCC's evaluation of the same rational 1x1 ``Part.BezierSurface``
  (``value(u, v)``), and our inverse (21.8)-(21.11) against OCC's ``Surface.parameter(point)``; also the round
  trip forward(inverse(P)) in ulps of the point's size, and the C⁰ mesh against OCC patch by patch.
- ``bench_quadmap``: points per second of our inverse against OCC's ``parameter()``, against a lean numpy closed
  form of the plain bilinear inverse (:func:`lean_bilinear_inverse`: one root, no checks), against the closed
  form that returns both roots ([Wol90], :func:`cagd_wb.core.quadmap.bilinear_inverse_roots`) and against
  Newton's method, same run, same points.

The random quads and meshes are :mod:`cagd_wb.samples.quadmap`'s (the demo is there too).
"""
import time

import numpy as np

from cagd_wb.checks._timing import median_time
from cagd_wb.core import quadmap as qm
from cagd_wb.core.quadmap import BirationalQuad, QuadMesh
from cagd_wb.occ.freecad import import_freecad
from cagd_wb.samples.quadmap import grid_mesh, random_quad

EPS = np.finfo(float).eps


def part_surface(quad, z=0.0):
    """The rational 1x1 ``Part.BezierSurface`` of ``quad``, poles and weights set one by one (OCC counts
    from 1), independent of :func:`cagd_wb.occ.to_part`."""
    FreeCAD, Part = import_freecad()
    geom = Part.BezierSurface()  # 1x1 by default
    for k, (i, j) in enumerate([(1, 1), (2, 1), (1, 2), (2, 2)]):
        x, y = quad.corners[k]
        geom.setPole(i, j, FreeCAD.Vector(float(x), float(y), float(z)))
        geom.setWeight(i, j, float(quad.weights[k]))
    return geom


def verify_quadmap(rng):
    FreeCAD, _ = import_freecad()
    from cagd_wb.occ import to_part
    names = {"fwd": "forward (21.2) vs OCC BezierSurface.value, / max|P|",
             "inv": "inverse (21.8)-(21.11) vs OCC Surface.parameter, convex, |d(s,t)|",
             "invj": "inverse vs OCC Surface.parameter, all, |Q(ours) - Q(OCC)| in mm",
             "conv": "to_part(quad.to_bezier_surface()) vs setPole/setWeight",
             "rt": "round trip forward(inverse(P)) in ulps of max|P|",
             "mesh": "C0 quad mesh forward vs OCC, per patch, / max|P|"}
    worst = dict.fromkeys(names, 0.0)

    def keep(key, value):
        worst[key] = max(worst[key], float(value))
    cases = 0
    for _ in range(30):
        q = random_quad(rng)
        w = np.ones(4)
        w[rng.integers(0, 4, 3)] = rng.uniform(0.5, 2, 3)  # three chosen, one solved by (21.6)
        quad = BirationalQuad(q, w, solve=int(rng.integers(0, 4)))
        if np.any(quad.weights <= 0):
            quad = BirationalQuad(q)
        geom = part_surface(quad)
        st = rng.uniform(0.02, 0.98, (40, 2))
        ours = quad.forward(*st.T)
        scale = float(np.max(np.abs(ours)))
        occ = np.array([[v.x, v.y] for v in (geom.value(float(s), float(t)) for s, t in st)])
        keep("fwd", np.max(np.abs(ours - occ)) / scale)
        occ_st = np.array([geom.parameter(FreeCAD.Vector(float(x), float(y), 0.0)) for x, y in ours])
        d_st = quad.inverse(ours) - occ_st
        if quad.kind == "convex":
            keep("inv", np.max(np.abs(d_st)))
        # a twisted quad pinches the segment s = s_hat to A_t (§21.3): there (s, t) is ill conditioned, so
        # compare where the two answers land
        keep("invj", np.max(np.abs(quad.forward(*occ_st.T) - quad.forward(*(d_st + occ_st).T))))
        g2 = to_part(quad.to_bezier_surface())
        other = np.array([[v.x, v.y] for v in (g2.value(float(s), float(t)) for s, t in st[:5])])
        keep("conv", np.max(np.abs(other - occ[:5])) / scale)
        p = quad.forward(*rng.uniform(0, 1, (2000, 2)).T)
        keep("rt", np.max(np.abs(quad.forward(*quad.inverse(p).T) - p)) / (EPS * np.max(np.abs(p))))
        cases += 1
    for _ in range(3):
        v, f = grid_mesh(rng, 3, 3)
        mesh = QuadMesh(v, f)
        for k, m in enumerate(mesh.maps):
            geom = part_surface(m)
            st = rng.uniform(0, 1, (10, 2))
            occ = np.array([[p.x, p.y] for p in (geom.value(float(s), float(t)) for s, t in st)])
            keep("mesh", np.max(np.abs(mesh.forward(k, st[:, 0], st[:, 1]) - occ)) / np.max(np.abs(occ)))
    tols = {"fwd": 16 * EPS,
            # OCC's parameter() projects iteratively: its own tolerance, not ours, limits these rows
            # (near a twisted quad's pinch OCC stops at its Precision::Confusion, 1e-7 mm, off the point, while
            # ours lands on it: the round-trip row)
            "inv": 1e-9, "invj": 1e-7,
            "conv": 0.0, "rt": 8.0, "mesh": 16 * EPS}
    return [{"capability": f"quadmap.{names[k]}", "cases": cases, "max_dev": dev, "tol": tols[k]}
            for k, dev in worst.items()]


def lean_bilinear_inverse(corners, points):
    """The plain bilinear map's (21.1) inverse as a user would write it in numpy: the closed form [Wol90], one
    root, no validation, no singular or degenerate cases (a convex quad with no two edges parallel).

    ``P - Q00 = e s + f t + g s t``; eliminating s gives ``k2 t^2 + k1 t + k0 = 0`` with ``k2 = g x f``,
    ``k1 = e x f + h x g``, ``k0 = h x e`` (``h = P - Q00``). Inside a convex quad the discriminant stays positive
    and one branch of the root is the one in [0, 1] everywhere, so the branch is chosen once (at the quad's
    centre); then ``s = (h - f t) / (e + g t)`` on the coordinate where ``e`` is larger."""
    q = np.asarray(corners, dtype=float)
    e, f, g = q[1] - q[0], q[2] - q[0], q[0] - q[1] - q[2] + q[3]
    k2 = g[0] * f[1] - g[1] * f[0]
    kef = e[0] * f[1] - e[1] * f[0]
    c = 0.25 * (q[0] + q[1] + q[2] + q[3]) - q[0]  # the image of (1/2, 1/2), from Q00
    k1c, k0c = kef + (c[0] * g[1] - c[1] * g[0]), c[0] * e[1] - c[1] * e[0]
    sign = 1.0 if abs((np.sqrt(k1c * k1c - 4 * k0c * k2) - k1c) / (2 * k2) - 0.5) < 1e-9 else -1.0
    ax = 0 if abs(e[0]) >= abs(e[1]) else 1
    hx = points[:, 0] - q[0, 0]
    hy = points[:, 1] - q[0, 1]
    k1 = kef + (hx * g[1] - hy * g[0])
    k0 = hx * e[1] - hy * e[0]
    root = np.sqrt(k1 * k1 - (4 * k2) * k0)
    t = ((root - k1) if sign > 0 else -(root + k1)) / (2 * k2)
    s = ((hx if ax == 0 else hy) - f[ax] * t) / (e[ax] + g[ax] * t)
    return np.stack([s, t], axis=1)


def interleaved_medians(fns, repeats):
    """Median seconds of each of ``fns``, run in turn ``repeats`` times (ours and a peer see the same load)."""
    times = [[] for _ in fns]
    for _ in range(repeats):
        for k, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            times[k].append(time.perf_counter() - t0)
    return [sorted(t)[len(t) // 2] for t in times]


def bench_quadmap(quick):
    FreeCAD, _ = import_freecad()
    rng = np.random.default_rng(2024)
    q = np.array([(0, 0), (12, 0), (8, 6), (12, 4)], float)  # the seed's Fig. 21.1 quad
    quad = BirationalQuad(q)
    n = 20_000 if quick else 200_000
    st = rng.uniform(0.0, 1.0, (n, 2))
    pts = np.ascontiguousarray(quad.forward(*st.T))
    repeats = 3 if quick else 7
    t_ours = median_time(lambda: quad.inverse(pts), repeats=repeats)
    # the lean peer needs the plain bilinear map's points: the same parameters through (21.1)
    pts_bilinear = np.ascontiguousarray(qm.bilinear_forward(q, *st.T))
    t_ours_i, t_lean = interleaved_medians([lambda: quad.inverse(pts), lambda: lean_bilinear_inverse(q, pts_bilinear)],
                                           3 * repeats)
    t_roots = median_time(lambda: qm.bilinear_inverse_roots(q, pts), repeats=repeats)
    t_newton = median_time(lambda: qm.bilinear_inverse_newton(q, pts), repeats=repeats)
    # OCC one point at a time from Python, on a prefix of the same points
    geom = part_surface(quad)
    m = 300 if quick else 3000
    vecs = [FreeCAD.Vector(float(x), float(y), 0.0) for x, y in pts[:m]]
    t_occ = median_time(lambda: [geom.parameter(v) for v in vecs], repeats=3, min_time=0.0)
    rate = n / t_ours
    note = f"{n} points of the seed's quad; inverse (21.8)-(21.11) incl. the singular-line check"
    return [
        {"benchmark": "quadmap inverse vs OCC Surface.parameter", "ours": rate, "peer": m / t_occ,
         "peer_name": "OCC parameter()", "unit": "points/s", "higher_is_better": True, "note": note},
        {"benchmark": "quadmap inverse vs lean closed-form bilinear inverse", "ours": n / t_ours_i,
         "peer": n / t_lean, "peer_name": "numpy bilinear closed form (one root, no checks)", "unit": "points/s",
         "higher_is_better": True,
         "note": note + f"; interleaved with the peer, median of {3 * repeats}; the peer inverts the plain "
                        "bilinear map's image of the same parameters"},
        {"benchmark": "quadmap inverse vs closed-form bilinear inverse", "ours": rate, "peer": n / t_roots,
         "peer_name": "numpy bilinear closed form (both roots)", "unit": "points/s", "higher_is_better": True,
         "note": note},
        {"benchmark": "quadmap inverse vs Newton on the bilinear map", "ours": rate, "peer": n / t_newton,
         "peer_name": "numpy Newton, 8 steps", "unit": "points/s", "higher_is_better": True, "note": note},
    ]

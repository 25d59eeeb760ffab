"""Entries of the birational quad maps (seed ch. 21).

- ``verify_quadmap``: on fresh random convex and twisted quads (weights by (21.6), all positive so OCC can hold
  them), our forward map (21.2) against OCC's evaluation of the same rational 1x1 ``Part.BezierSurface``
  (``value(u, v)``), and our inverse (21.8)-(21.11) against OCC's ``Surface.parameter(point)``; also the round
  trip forward(inverse(P)) in ulps of the point's size, and the C⁰ mesh against OCC patch by patch.
- ``bench_quadmap``: points per second of our inverse against OCC's ``parameter()``, against the numpy closed
  form of the plain bilinear inverse (both roots, [Wol90]) and against Newton's method, same run, same points.
- ``demo_quadmap(doc)``: the seed's quad with its pencils, mapped points, and a warped texture on a quad and
  on a small quad mesh.
"""
import numpy as np

from cagd_wb.checks._timing import median_time
from cagd_wb.core import quadmap as qm
from cagd_wb.core.quadmap import BirationalQuad, QuadMesh
from cagd_wb.occ.freecad import import_freecad

EPS = np.finfo(float).eps


def random_quad(rng, kinds=("convex", "twisted")):
    """A random well-shaped quad of one of ``kinds`` anywhere within +-500, size 0.1..100."""
    while True:
        size = float(10 ** rng.uniform(-1, 2))
        ang = rng.uniform(0, 2 * np.pi)
        rot = np.array([[np.cos(ang), -np.sin(ang)], [np.sin(ang), np.cos(ang)]])
        unit = np.array([(0, 0), (1, 0), (0, 1), (1, 1)], float) + rng.uniform(-0.4, 0.4, (4, 2))
        if "twisted" in kinds and rng.random() < 0.3:
            unit = unit[[0, 1, 3, 2]]
        q = rng.uniform(-500, 500, 2) + (unit - 0.5) @ (rot * size).T
        try:
            kind = qm.classify(q)
        except Exception:
            continue
        if kind in kinds and np.min(np.abs(qm.turns(q))) > 0.05 * size * size:
            return q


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


def grid_mesh(rng, m=3, n=3, jitter=0.25):
    """A jittered m x n grid of quads: ``(vertices, quads)`` in the corner order Q00, Q10, Q01, Q11."""
    xs, ys = np.meshgrid(np.arange(m + 1, dtype=float), np.arange(n + 1, dtype=float), indexing="ij")
    v = np.stack([xs.ravel(), ys.ravel()], axis=1) + rng.uniform(-jitter, jitter, ((m + 1) * (n + 1), 2))
    idx = lambda i, j: i * (n + 1) + j  # noqa: E731
    f = [(idx(i, j), idx(i + 1, j), idx(i, j + 1), idx(i + 1, j + 1)) for i in range(m) for j in range(n)]
    return v, np.array(f)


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
        {"benchmark": "quadmap inverse vs closed-form bilinear inverse", "ours": rate, "peer": n / t_roots,
         "peer_name": "numpy bilinear closed form (both roots)", "unit": "points/s", "higher_is_better": True,
         "note": note},
        {"benchmark": "quadmap inverse vs Newton on the bilinear map", "ours": rate, "peer": n / t_newton,
         "peer_name": "numpy Newton, 8 steps", "unit": "points/s", "higher_is_better": True, "note": note},
    ]


def _demo_texture(folder=None):
    """Write the demo's checkerboard texture (numpy only) and return its path."""
    import os
    import tempfile
    from cagd_wb.features import quadmap as fq
    folder = folder or os.path.join(tempfile.gettempdir(), "cagd_wb_images")
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "quadmap_checker.png")
    fq.write_png(path, fq.checker_texture(256).astype(np.uint8))
    return path


def demo_quadmap(doc):
    """The seed's Fig. 21.1 quad (x5) with its pencils and axis points; a sketch mapped into the unit square and
    back; a checkerboard warped onto a concave-looking quad and onto a 3 x 2 quad mesh."""
    FreeCAD, Part = import_freecad()
    from cagd_wb.features import quadmap as fq
    quad = fq.make_quad(doc, corners=[(0, 0), (60, 0), (40, 30), (60, 20)], name="DemoQuad")
    quad.Label = "Birational quad (Fig. 21.2)"
    doc.recompute()
    sketch = doc.addObject("Sketcher::SketchObject", "DemoMapSketch")
    pts = [FreeCAD.Vector(x, y, 0) for x, y in [(12, 3), (50, 4), (44, 17), (25, 13), (12, 3)]]
    for a, b in zip(pts[:-1], pts[1:]):
        sketch.addGeometry(Part.LineSegment(a, b), False)
    sketch.addGeometry(Part.Circle(FreeCAD.Vector(40, 10, 0), FreeCAD.Vector(0, 0, 1), 4.0), False)
    doc.recompute()
    fq.make_map_points(doc, quad, [(sketch, "")], name="DemoMapPoints")
    texture = _demo_texture()
    target = fq.make_quad(doc, corners=[(0, -70), (70, -60), (10, -15), (55, -35)], name="DemoWarpQuad")
    target.Label = "Warp target quad"
    doc.recompute()
    fq.make_warped_image(doc, texture, quad=target, resolution=400, name="DemoWarpedImage")
    v, f = grid_mesh(np.random.default_rng(21), 3, 2, jitter=0.2)
    v = v * 25 + np.array([100.0, -70.0])
    fq.make_warped_image(doc, texture, mesh=(v, f, 3), resolution=400, name="DemoWarpedMesh")
    doc.recompute()

"""Quad-map geometry for demos, checks and tests (seed ch. 21): random quads, jittered quad meshes, the demo's
checkerboard texture and the demo document.

- ``random_quad(rng, kinds)``: a well-shaped convex or twisted quad (corner order Q00, Q10, Q01, Q11).
- ``grid_mesh(rng, m, n, jitter)``: a jittered m x n grid of quads, ``(vertices, quads)``.
- ``checker_texture(size)``: an RGBA test image (checkerboard, border, a marked corner, text);
  ``texture_file(folder)`` writes it as a PNG and returns the path.
- ``demo_quadmap(doc)``: the seed's quad with its pencils, mapped points, a warped texture on a quad and on a
  small quad mesh (``python -m cagd_wb demo``).
"""
import os
import tempfile

import numpy as np

from cagd_wb.core import quadmap as qm
from cagd_wb.errors import CagdError
from cagd_wb.png import FONT, write_png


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
        except CagdError:
            continue
        if kind in kinds and np.min(np.abs(qm.turns(q))) > 0.05 * size * size:
            return q


def grid_mesh(rng, m=3, n=3, jitter=0.25):
    """A jittered m x n grid of quads: ``(vertices, quads)`` in the corner order Q00, Q10, Q01, Q11."""
    xs, ys = np.meshgrid(np.arange(m + 1, dtype=float), np.arange(n + 1, dtype=float), indexing="ij")
    v = np.stack([xs.ravel(), ys.ravel()], axis=1) + rng.uniform(-jitter, jitter, ((m + 1) * (n + 1), 2))
    idx = lambda i, j: i * (n + 1) + j  # noqa: E731
    f = [(idx(i, j), idx(i + 1, j), idx(i, j + 1), idx(i + 1, j + 1)) for i in range(m) for j in range(n)]
    return v, np.array(f)


def checker_texture(size=256, squares=8, text="CAGD 21"):
    """A test texture: a two-colour checkerboard, a red border, coloured corners and ``text`` in the middle."""
    n = size
    y, x = np.mgrid[0:n, 0:n]
    check = ((x * squares // n) + (y * squares // n)) % 2
    img = np.zeros((n, n, 4))
    img[..., :3] = np.where(check[..., None] == 1, [40, 90, 200], [235, 235, 225])
    img[..., 3] = 255
    border = (x < n // 64 + 2) | (y < n // 64 + 2) | (x >= n - n // 64 - 2) | (y >= n - n // 64 - 2)
    img[border, :3] = [200, 30, 30]
    img[: n // 8, : n // 8, :3] = [250, 200, 0]  # top-left (s = 0, t = 1) marked yellow
    chars = [c for c in text]
    scale = max(1, n // (6 * len(chars) + 4))
    width = 6 * len(chars) * scale
    x0, y0 = (n - width) // 2, (n - 7 * scale) // 2
    img[y0 - scale: y0 + 8 * scale, x0 - scale: x0 + width, :3] = [255, 255, 255]
    for k, ch in enumerate(chars):
        rows = FONT.get(ch)
        if rows is None:
            continue
        bm = np.array([[c == "1" for c in r] for r in rows])
        big = np.kron(bm, np.ones((scale, scale), dtype=bool))
        block = img[y0: y0 + 7 * scale, x0 + 6 * k * scale: x0 + 6 * k * scale + 5 * scale]
        block[big, :3] = [0, 0, 0]
    return img


def texture_file(folder=None):
    """Write the demo's checkerboard texture (numpy only) into ``folder`` (default: a temporary folder) and
    return its path."""
    folder = folder or os.path.join(tempfile.gettempdir(), "cagd_wb_images")
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "quadmap_checker.png")
    write_png(path, checker_texture(256).astype(np.uint8))
    return path


def demo_quadmap(doc):
    """The seed's Fig. 21.1 quad (x5) with its pencils and axis points; a sketch mapped into the unit square and
    back; a checkerboard warped onto a concave-looking quad and onto a 3 x 2 quad mesh."""
    from cagd_wb.features import quadmap as fq
    from cagd_wb.occ.freecad import import_freecad
    FreeCAD, Part = import_freecad()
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
    texture = texture_file()
    target = fq.make_quad(doc, corners=[(0, -70), (70, -60), (10, -15), (55, -35)], name="DemoWarpQuad")
    target.Label = "Warp target quad"
    doc.recompute()
    fq.make_warped_image(doc, texture, quad=target, resolution=400, name="DemoWarpedImage")
    v, f = grid_mesh(np.random.default_rng(21), 3, 2, jitter=0.2)
    v = v * 25 + np.array([100.0, -70.0])
    fq.make_warped_image(doc, texture, mesh=(v, f, 3), resolution=400, name="DemoWarpedMesh")
    doc.recompute()

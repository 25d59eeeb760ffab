"""Point sets for the fitting demos and tests (seed ch. 10-11): a Points cloud, vertices and a point sketch
along wavy profiles."""
import numpy as np


def wave_cloud(doc, name="FitPoints", count=40, noise=0.0, seed=1):
    """A Points-workbench cloud along a wavy space curve (``noise`` mm of deterministic jitter)."""
    import FreeCAD
    import Points
    t = np.linspace(0.0, 1.0, int(count))
    pts = np.c_[100 * t, 25 * np.sin(5 * t) * np.exp(-t), 8 * t ** 2]
    if noise:
        pts = pts + noise * np.random.default_rng(seed).standard_normal(pts.shape) * [0, 1, 0]
    cloud = doc.addObject("Points::Feature", name)
    cloud.Points = Points.Points([FreeCAD.Vector(*map(float, p)) for p in pts])
    return cloud


def wave_vertices(doc, prefix="FitVertex", count=7):
    """``count`` Part::Vertex objects along an arc-like wave: ``[(obj, "Vertex1"), ...]``."""
    t = np.linspace(0.0, 1.0, int(count))
    out = []
    for i, (x, y) in enumerate(zip(80 * t, 30 * np.sin(np.pi * t) + 6 * np.sin(7 * t))):
        v = doc.addObject("Part::Vertex", f"{prefix}{i}")
        v.X, v.Y, v.Z = float(x), float(y), 0.0
        out.append((v, "Vertex1"))
    return out


def point_sketch(doc, name="FitSketch", count=14):
    """A sketch holding ``count`` points (``Part.Point`` geometries) along a bumpy profile."""
    import FreeCAD
    import Part
    import Sketcher  # noqa: F401  (registers Sketcher::SketchObject)
    sk = doc.addObject("Sketcher::SketchObject", name)
    t = np.linspace(0.0, 1.0, int(count))
    y = 20 * np.sin(2 * np.pi * t) + 4 * np.cos(11 * t)
    for x, yy in zip(90 * t, y):
        sk.addGeometry(Part.Point(FreeCAD.Vector(float(x), float(yy), 0.0)))
    return sk

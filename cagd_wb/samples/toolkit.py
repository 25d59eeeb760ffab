"""Toolkit geometry for the demo (issue 17): fits with whiskers and combs, an FFD lattice, region properties
(``python -m cagd_wb demo``). The kernel's verify and bench entries are in :mod:`cagd_wb.checks.toolkit`."""
from cagd_wb.samples.areas import slot_sketch
from cagd_wb.samples.fit import point_sketch, wave_cloud


def demo_fit(doc):
    """An approximation of a noisy cloud (whiskers) and a fairing of a sketch's points (combs before/after)."""
    from cagd_wb.features import fit
    cloud = wave_cloud(doc, "DemoFitCloud", count=150, noise=0.05)
    doc.recompute()
    fit.make_approximate(doc, [cloud], tolerance=0.1, name="DemoApproximate")
    sk = point_sketch(doc, "DemoFairPoints")
    doc.recompute()
    fit.make_fair(doc, [sk], weight=1e-2, tolerance=2.0, name="DemoFair")
    doc.recompute()


def demo_ffd(doc):
    """A cylinder deformed exactly by a (2, 2, 1) lattice with two points moved."""
    from cagd_wb.features import ffd
    cyl = doc.addObject("Part::Cylinder", "DemoFFDCylinder")
    cyl.Radius, cyl.Height = 10.0, 30.0
    doc.recompute()
    obj = ffd.make_ffd(doc, cyl, name="DemoFFD")
    doc.recompute()
    ffd.move_point(obj, (2, 2, 1), (0.0, 0.0, 12.0))
    ffd.move_point(obj, (1, 0, 0), (0.0, -8.0, 0.0))
    doc.recompute()


def demo_areas(doc):
    """Area, centroid and moments of a slot with a hole in a tilted sketch, beside OCC's."""
    from cagd_wb.features import areas
    sk = slot_sketch(doc, "DemoAreaProfile")
    areas.make_region(doc, (sk, ""), name="DemoRegion")
    doc.recompute()

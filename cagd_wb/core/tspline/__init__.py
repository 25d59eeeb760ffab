"""T-spline surfaces (seed §15.7): T-mesh with Rule 1, evaluation, local refinement, conversion, i/o.

``from cagd_wb.core.tspline import TSpline``; the interchange format is "cagd-tmesh" v1 (index space) and v2
(a TS0200 model), ``docs/formats.md``. ``TSpline.load("x.tsm")`` reads Rhino / Fusion T-Splines (TS0200) into a
``GeneralTSpline`` (:mod:`.general`), a ``TSpline`` on any union of faces.
"""
from cagd_wb.core.tspline.surface import TSpline
from cagd_wb.core.tspline import general  # noqa: F401  (registers GeneralTSpline for .tsm with TSpline.load)

__all__ = ["TSpline"]

"""T-spline surfaces (seed §15.7): T-mesh with Rule 1, evaluation, local refinement, conversion, i/o.

``from cagd_wb.core.tspline import TSpline``; the interchange format is "cagd-tmesh" v1
(``docs/formats.md``).
"""
from cagd_wb.core.tspline.surface import TSpline

__all__ = ["TSpline"]

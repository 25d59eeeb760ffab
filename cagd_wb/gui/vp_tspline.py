"""Old path of :mod:`cagd_wb.gui.viewproviders.tspline`: documents saved before the move name it (GuiDocument.xml).
It re-exports every view provider of the new module, so any document that names this path opens."""
from cagd_wb.gui.viewproviders.tspline import ViewProviderTSpline, ViewProviderTSplineSimplify  # noqa: F401

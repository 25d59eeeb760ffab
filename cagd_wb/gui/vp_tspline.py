"""Old path of :mod:`cagd_wb.gui.viewproviders.tspline`: documents saved before the move name it (GuiDocument.xml)."""
from cagd_wb.gui.viewproviders.tspline import ViewProviderTSpline, ViewProviderTSplineSimplify  # noqa: F401

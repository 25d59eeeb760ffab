"""Old path of :mod:`cagd_wb.gui.viewproviders.surfaces`: documents saved before the move name it (GuiDocument.xml)."""
from cagd_wb.gui.viewproviders.surfaces import (ViewProviderContinuity, ViewProviderGordon,  # noqa: F401
                                                ViewProviderIsocurves, ViewProviderLoop, ViewProviderSurfaceAnalysis,
                                                ViewProviderTriangularNet, colour_scale)

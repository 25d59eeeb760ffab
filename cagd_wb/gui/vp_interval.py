"""Old path of :mod:`cagd_wb.gui.viewproviders.interval`: documents saved before the move name it (GuiDocument.xml)."""
from cagd_wb.gui.viewproviders.interval import ViewProviderCheckInBand, ViewProviderToleranceBand  # noqa: F401

"""Old path of :mod:`cagd_wb.gui.viewproviders.areas`: documents saved before the move name it (GuiDocument.xml)."""
from cagd_wb.gui.viewproviders.areas import ViewProviderRegion  # noqa: F401

"""Old path of :mod:`cagd_wb.gui.viewproviders.ffd`: documents saved before the move name it (GuiDocument.xml)."""
from cagd_wb.gui.viewproviders.ffd import ViewProviderFFD, net_index  # noqa: F401

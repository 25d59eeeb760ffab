"""Old path of :mod:`cagd_wb.gui.viewproviders.offset`: documents saved before the move name it (GuiDocument.xml)."""
from cagd_wb.gui.viewproviders.offset import ViewProviderOffset  # noqa: F401

"""Old path of :mod:`cagd_wb.gui.viewproviders.intersect`: documents saved before the move name it (GuiDocument.xml)."""
from cagd_wb.gui.viewproviders.intersect import ViewProviderIntersect  # noqa: F401

"""Old path of :mod:`cagd_wb.gui.viewproviders.fit`: documents saved before the move name it (GuiDocument.xml)."""
from cagd_wb.gui.viewproviders.fit import ViewProviderFit, auto_scale, ramp, whisker_segments  # noqa: F401

"""Old path of :mod:`cagd_wb.gui.viewproviders.quadmap`: documents saved before the move name it (GuiDocument.xml)."""
from cagd_wb.gui.viewproviders.quadmap import (ViewProviderBirationalQuad, ViewProviderMapPoints,  # noqa: F401
                                               ViewProviderWarpedImage)

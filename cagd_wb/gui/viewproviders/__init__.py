"""View providers, one module a capability; :mod:`.base` holds the shared :class:`ViewProviderBase`.

``attach`` builds the Coin nodes (it also runs on restore, ``__init__`` does not) with the vocabulary of
:mod:`cagd_wb.gui.coin`; ``updateData`` refreshes them from the feature. The proxies hold no state of their own:
``dumps``/``loads`` return a tiny JSON dict. Double-click opens the object's task panel (``setEdit`` mode 0).

FreeCAD stores a view provider's module path in ``GuiDocument.xml``. Documents saved before the view providers
moved here name ``cagd_wb.gui.viewproviders`` (the curve view providers, re-exported below) and
``cagd_wb.gui.vp_<capability>`` (small alias modules kept for them).
"""
from cagd_wb.gui.coin import CURVE_RGB, POINT_RGB, POLYGON_RGB
from cagd_wb.gui.viewproviders.base import ViewProviderBase, ViewProviderDisplayMode
from cagd_wb.gui.viewproviders.curves import ENVELOPE_RGB, TOOTH_RGB, ViewProviderComb, ViewProviderControlPolygon

__all__ = ["ViewProviderBase", "ViewProviderDisplayMode", "ViewProviderControlPolygon", "ViewProviderComb",
           "CURVE_RGB", "POLYGON_RGB", "POINT_RGB", "TOOTH_RGB", "ENVELOPE_RGB"]

"""Task panels, one module a capability; :mod:`.base` holds :class:`TransactionPanel` (live preview, OK one
undoable transaction, Cancel restores everything), the property-bound form rows and :func:`tr`."""
from cagd_wb.gui.taskpanels.base import TransactionPanel, link_text, tr, value_expr

__all__ = ["TransactionPanel", "link_text", "tr", "value_expr"]

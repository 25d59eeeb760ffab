"""The FreeCAD GUI side.

- ``cmd_<capability>.py``: the commands, discovered by :mod:`.commands` (``BaseCommand``, ``CreateCommand``,
  transactions, echo, selection helpers);
- :mod:`.coin`: the shared Coin vocabulary (overlays, markers, lines, nets, labels, colours);
- :mod:`.viewproviders`: one module a capability on :class:`.viewproviders.base.ViewProviderBase`
  (``VIEW_PROPERTIES``, ``build``/``draw``); ``vp_<capability>.py`` are aliases of the old module paths, which
  documents saved before the move name;
- :mod:`.taskpanels`: one module a capability on :class:`.taskpanels.base.TransactionPanel`, and ``tr``;
- :mod:`.launch` runs the real GUI under Xvfb (importable without FreeCAD); :mod:`.testing` helps GUI scripts.

Nothing here is imported by the App-side layers (``features``, ``occ``, ``core``).
"""

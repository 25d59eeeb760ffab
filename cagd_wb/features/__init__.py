"""Document objects (App side): one FeaturePython proxy a concept, built on :class:`base.ProxyBase`.

Features hold their state in properties and compute geometry only through :mod:`cagd_wb.occ` and
:mod:`cagd_wb.core`; they never import the GUI (view providers are named by string, see ``base``).
"""

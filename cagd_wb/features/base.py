"""The shared FeaturePython proxy: properties, JSON state, schema migration, error handling.

A feature module subclasses :class:`ProxyBase`::

    class BezierCurveProxy(ProxyBase):
        TYPE = "CAGD::BezierCurve"        # stored in the document; never change it
        SCHEMA_VERSION = 1                 # bump when properties change; add a migrate_<n> step
        VIEW_PROVIDER = "cagd_wb.gui.viewproviders:ViewProviderControlPolygon"
        ICON = "CAGD_BezierCurve"
        PROPERTIES = [Prop("App::PropertyVectorList", "Points", "Curve", "control points", [])]

        def build(self, obj):              # compute and return a Part.Shape (via cagd_wb.occ / core)
            ...

    obj = BezierCurveProxy.create(doc, "BezierCurve")

Rules this class enforces, so features need not repeat them:
- State lives in properties. ``dumps``/``loads`` (FreeCAD 1.x) and ``__getstate__``/``__setstate__``
  (FreeCAD 0.20) return a small JSON dict, never a pickle; the proxy is rebuilt from it on restore.
- ``SchemaVersion`` (read-only, hidden) records the layout of the properties. ``onDocumentRestored``
  adds properties a newer schema introduced and runs ``migrate_<n>(obj)`` for each version ``n`` after the
  stored one, then writes the new version.
- ``onChanged`` ignores changes while the document restores (``'Restore' in obj.State``).
- ``execute`` calls ``build``; on error it keeps the previous shape, writes ``<Label>: <message>`` to the
  Report view and raises, so FreeCAD marks the object as failed and recompute reports it.
- The view provider is named by a string and imported only when the GUI is up: the App side never imports
  the GUI (FreeCAD does the same when it restores a document).
"""
import importlib

from cagd_wb.errors import CagdError


class Prop:
    """A property declaration: ``Prop(type, name, group, tooltip, default=None, mode=0, choices=None)``.

    ``mode``: 0 editable, 1 read-only, 2 hidden (``setEditorMode``). ``choices``: the values of an
    ``App::PropertyEnumeration`` (set before ``default``, and again on restore if a document lost them).
    """

    __slots__ = ("type", "name", "group", "tooltip", "default", "mode", "choices")

    def __init__(self, type, name, group, tooltip, default=None, mode=0, choices=None):
        self.type, self.name, self.group, self.tooltip = type, name, group, tooltip
        self.default, self.mode = default, mode
        self.choices = None if choices is None else [str(c) for c in choices]


def _freecad():
    import FreeCAD
    return FreeCAD


def report(kind, text):
    """Write a line to FreeCAD's Report view (``kind``: message, warning, error, log)."""
    try:
        console = _freecad().Console
    except ImportError:
        return
    fn = {"message": console.PrintMessage, "warning": console.PrintWarning,
          "error": console.PrintError, "log": console.PrintLog}[kind]
    fn(text if text.endswith("\n") else text + "\n")


class ProxyBase:
    TYPE = "CAGD::Base"
    SCHEMA_VERSION = 1
    PROPERTIES = []
    VIEW_PROVIDER = None  # "module:Class", instantiated on obj.ViewObject when the GUI is up
    ICON = None           # base name of resources/icons/<ICON>.svg, used by the view provider
    OBJECT_TYPE = "Part::FeaturePython"

    def __init__(self, obj):
        obj.Proxy = self
        self.ensure_properties(obj)
        obj.SchemaVersion = self.SCHEMA_VERSION

    # --- creation -------------------------------------------------------------------------------
    @classmethod
    def create(cls, doc, name=None, label=None, **values):
        """Add a new object of this kind to ``doc``, set ``values`` on its properties, attach the view provider."""
        obj = doc.addObject(cls.OBJECT_TYPE, name or cls.TYPE.split("::")[-1])
        cls(obj)
        if label:
            obj.Label = label
        for key, value in values.items():
            setattr(obj, key, value)
        attach_view_provider(obj, cls.VIEW_PROVIDER)
        return obj

    @classmethod
    def all_properties(cls):
        """The declared properties plus ``SchemaVersion``."""
        return [Prop("App::PropertyInteger", "SchemaVersion", "Base",
                     "layout version of this object's properties (managed by the workbench)", 0, 2)] + \
            list(cls.PROPERTIES)

    def ensure_properties(self, obj):
        """Add every declared property that ``obj`` lacks (with its default); returns the names added."""
        added = []
        for p in self.all_properties():
            if p.name in obj.PropertiesList:
                continue
            obj.addProperty(p.type, p.name, p.group, p.tooltip)
            if p.choices is not None:
                setattr(obj, p.name, list(p.choices))
            if p.default is not None:
                setattr(obj, p.name, p.default)
            if p.mode:
                obj.setEditorMode(p.name, p.mode)
            added.append(p.name)
        return added

    # --- state (JSON, never pickles) -------------------------------------------------------------
    def dumps(self):
        return {"type": self.TYPE, "schema": self.SCHEMA_VERSION}

    def loads(self, state):
        # Nothing to restore beyond the class: every value lives in a property.
        return None

    # FreeCAD 0.20 calls these two, 1.x calls dumps/loads; subclasses override dumps/loads only.
    def __getstate__(self):
        return self.dumps()

    def __setstate__(self, state):
        return self.loads(state)

    # --- document callbacks ---------------------------------------------------------------------
    def onDocumentRestored(self, obj):
        stored = obj.SchemaVersion if "SchemaVersion" in obj.PropertiesList else 0
        self.ensure_properties(obj)
        for p in self.all_properties():
            if p.choices is not None and not obj.getEnumerationsOfProperty(p.name):
                setattr(obj, p.name, list(p.choices))
        for version in range(stored + 1, self.SCHEMA_VERSION + 1):
            step = getattr(self, f"migrate_{version}", None)
            if step is not None:
                step(obj)
        if stored != self.SCHEMA_VERSION:
            obj.SchemaVersion = self.SCHEMA_VERSION
            report("log", f"{obj.Label}: migrated from schema {stored} to {self.SCHEMA_VERSION}")

    def onChanged(self, obj, prop):
        if "Restore" in obj.State:
            return
        self.changed(obj, prop)

    def changed(self, obj, prop):
        """Override instead of ``onChanged``: called for user changes only (not during restore)."""

    def execute(self, obj):
        try:
            shape = self.build(obj)
        except Exception as exc:
            # Keep the previous shape: the user sees the last good result and the failed mark.
            report("error", f"{obj.Label}: {message_of(exc)}")
            raise
        if shape is not None:
            obj.Shape = shape

    def build(self, obj):
        """Return the new ``Part.Shape`` for ``obj`` (or ``None`` to leave it); raise CagdError on bad input."""
        raise NotImplementedError


def message_of(exc):
    """The text a user should read for ``exc``: a CagdError's message as is, others with their type."""
    if isinstance(exc, CagdError):
        return str(exc)
    return f"{type(exc).__name__}: {exc}"


def attach_view_provider(obj, spec):
    """Instantiate the view provider ``"module:Class"`` on ``obj.ViewObject`` when the GUI is up."""
    if not spec or getattr(obj, "ViewObject", None) is None:
        return None
    try:
        if not _freecad().GuiUp:
            return None
    except ImportError:
        return None
    module, _, name = spec.partition(":")
    cls = getattr(importlib.import_module(module), name)
    return cls(obj.ViewObject)


def is_proxy(obj, proxy_type=None):
    """True when ``obj`` is one of ours (optionally of ``TYPE == proxy_type``)."""
    proxy = getattr(obj, "Proxy", None)
    if not isinstance(proxy, ProxyBase):
        return False
    return proxy_type is None or proxy.TYPE == proxy_type

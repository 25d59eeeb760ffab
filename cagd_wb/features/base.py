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
  stored one, then writes the new version. An object saved by a *newer* workbench (stored version above
  ``SCHEMA_VERSION``) is left exactly as stored: the Report view says "saved by a newer CAGD Workbench
  (schema N)" and ``execute`` refuses to recompute it. An enumeration whose stored index is out of range of
  its choices is reported the same way.
- ``onChanged`` ignores changes while the document restores (``'Restore' in obj.State``).
- ``execute`` runs ``build`` under a progress (:meth:`ProxyBase.progress`, FreeCAD's progress bar once the
  recompute lasts a second; see :mod:`cagd_wb.core.progress`): kernel loops that take ``progress=`` pick it up
  as :func:`cagd_wb.core.progress.current`. A cancelled recompute keeps the previous shape, writes one warning
  ``<Label>: recompute cancelled; the last good shape is kept`` and raises CancelledError (the object stays
  marked for a recompute).
- ``execute`` first checks what every feature needs (:meth:`ProxyBase.check_inputs`): the stored schema is
  not newer than this code's, every enumeration holds one of its choices, every editable number is finite
  and within its ``Prop(lo=, hi=)`` bounds, and no link property closes a cycle (a link to the object itself,
  or to an object that depends on it). Then it calls ``build``. On any error it keeps the previous shape,
  writes one line ``<Label>: <message>`` to the Report view (``PrintError``) and the traceback to the log
  (``PrintLog``), and raises the error, stripped of its inner frames, so FreeCAD marks the object as failed.
- The view provider is named by a string and imported only when the GUI is up: the App side never imports
  the GUI (FreeCAD does the same when it restores a document).
"""
import importlib
import math
import traceback

from cagd_wb.compat import FreeCADProgress
from cagd_wb.core.progress import running
from cagd_wb.errors import CagdError, CancelledError, FormatError, GeometryError, ResourceError, SelectionError


class Prop:
    """A property declaration: ``Prop(type, name, group, tooltip, default=None, mode=0, choices=None, lo=None,
    hi=None, error=None)``.

    ``mode``: 0 editable, 1 read-only, 2 hidden (``setEditorMode``). ``choices``: the values of an
    ``App::PropertyEnumeration`` (set before ``default``, and again on restore if a document lost them).
    ``lo``/``hi``: bounds of a number property that ``execute`` enforces (a spin box's range is only a hint:
    Python, the property editor and a restored file all bypass it). ``hi`` on a count is its hard maximum.
    ``error``: the CagdError class for a value out of bounds (default GeometryError below ``lo`` and
    ResourceError above ``hi``; a degree says DegreeError).
    """

    __slots__ = ("type", "name", "group", "tooltip", "default", "mode", "choices", "lo", "hi", "error")

    def __init__(self, type, name, group, tooltip, default=None, mode=0, choices=None, lo=None, hi=None,
                 error=None):
        self.type, self.name, self.group, self.tooltip = type, name, group, tooltip
        self.default, self.mode = default, mode
        self.choices = None if choices is None else [str(c) for c in choices]
        self.lo, self.hi, self.error = lo, hi, error


def add_missing_properties(container, props):
    """Add each :class:`Prop` of ``props`` that ``container`` (a document object or a view object) lacks,
    with its choices, default and editor mode; returns the names added. Present ones keep their values."""
    added = []
    for p in props:
        if p.name in container.PropertiesList:
            continue
        container.addProperty(p.type, p.name, p.group, p.tooltip)
        if p.choices is not None:
            setattr(container, p.name, list(p.choices))
        if p.default is not None:
            setattr(container, p.name, p.default)
        if p.mode:
            container.setEditorMode(p.name, p.mode)
        added.append(p.name)
    return added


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


def report_failure(obj, exc):
    """One line ``<Label>: <message>`` in the Report view (error) and the traceback of ``exc`` in the log."""
    line = f"{obj.Label}: {message_of(exc)}"
    report("error", line.replace("\n", " "))
    trace = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    report("log", f"{obj.Label}: recompute failed\n{trace}")
    return line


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
        return add_missing_properties(obj, self.all_properties())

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
        if stored > self.SCHEMA_VERSION:
            # Never relabel or migrate what a newer workbench wrote: its meaning is unknown here.
            report("error", f"{obj.Label}: {newer_schema_message(stored, self.SCHEMA_VERSION)}")
            return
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
        for p in self.all_properties():
            if p.choices is not None:
                problem = enumeration_problem(obj, p.name)
                if problem:
                    report("error", f"{obj.Label}: {problem}")
                    self.renew_enumeration(obj, p, problem)

    def renew_enumeration(self, obj, p, problem):
        """Make an enumeration restored out of range choosable again, and refuse to build until it is chosen.

        FreeCAD 1.0 leaves such a property unable to take any of its choices ("'4' is not part of the
        enumeration", even after its list is set again); one added anew takes them. It then holds its first
        choice, which the user never picked: ``execute`` refuses with ``problem`` until the property changes.
        """
        obj.removeProperty(p.name)
        self.ensure_properties(obj)
        self.__dict__.setdefault("unchosen", {})[p.name] = problem

    def onChanged(self, obj, prop):
        if "Restore" in obj.State:
            return
        self.__dict__.get("unchosen", {}).pop(prop, None)  # the user picked a choice (renew_enumeration)
        self.changed(obj, prop)

    def changed(self, obj, prop):
        """Override instead of ``onChanged``: called for user changes only (not during restore)."""

    def progress(self, obj):
        """The progress of a recompute of ``obj``: FreeCAD's progress bar once it lasts (Esc cancels)."""
        return FreeCADProgress(f"{obj.Label}: recompute")

    def execute(self, obj):
        try:
            self.check_inputs(obj)
            with running(self.progress(obj)):
                shape = self.build(obj)
        except CancelledError as exc:
            # The user stopped it: the last good shape stays, one line says so, no traceback in the log.
            report("warning", f"{obj.Label}: recompute cancelled; the last good shape is kept")
            raise exc.with_traceback(None) from None
        except Exception as exc:
            # Keep the previous shape: the user sees the last good result and the failed mark. One line for
            # the Report view, the traceback for the log; FreeCAD gets the error without the inner frames.
            report_failure(obj, exc)
            raise exc.with_traceback(None) from None
        if shape is not None:
            obj.Shape = shape

    def check_inputs(self, obj):
        """Refuse what no feature can build from: a newer schema, an enumeration out of range, a non-finite or
        out-of-bounds number, a link cycle. Each message names the property to fix."""
        stored = obj.SchemaVersion if "SchemaVersion" in obj.PropertiesList else 0
        if stored > self.SCHEMA_VERSION:
            raise FormatError(newer_schema_message(stored, self.SCHEMA_VERSION))
        for p in self.PROPERTIES:
            if p.name not in obj.PropertiesList:
                continue
            if p.choices is not None:
                problem = self.__dict__.get("unchosen", {}).get(p.name) or enumeration_problem(obj, p.name)
                if problem:
                    raise FormatError(problem)
            elif p.mode == 0:
                check_number(p, getattr(obj, p.name))
        check_links(obj)

    def build(self, obj):
        """Return the new ``Part.Shape`` for ``obj`` (or ``None`` to leave it); raise CagdError on bad input."""
        raise NotImplementedError


def newer_schema_message(stored, known):
    return (f"saved by a newer CAGD Workbench (schema {stored}); this version reads schema {known} and older: "
            "update the workbench to recompute it (the object is left as it was saved)")


def enumeration_problem(obj, name):
    """``None`` when enumeration ``name`` holds one of its choices, else the message that says why not.

    FreeCAD restores an index out of range of the choices as no value at all (the file's index is lost)."""
    choices = obj.getEnumerationsOfProperty(name) or []
    if getattr(obj, name) in choices:
        return None
    return (f"{name}: the stored choice is out of range of its {len(choices)} choices ({', '.join(choices)}); "
            "choose one of them")


_FLOAT_TYPES = ("Float", "Distance", "Length", "Angle", "Speed", "Acceleration", "Area", "Volume", "Quantity")


def _numbers(value):
    """The floats of a number, vector or list of them (flattened); ``None`` for anything else."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return [float(value)]
    if hasattr(value, "x") and hasattr(value, "y") and hasattr(value, "z"):
        return [float(value.x), float(value.y), float(value.z)]
    if hasattr(value, "Value") and isinstance(getattr(value, "Value"), (int, float)):  # a Quantity
        return [float(value.Value)]
    if isinstance(value, (list, tuple)):
        out = []
        for v in value:
            nums = _numbers(v)
            if nums is None:
                return None
            out.extend(nums)
        return out
    return None


def _where(prop, i, count):
    """Which entry of a list (or coordinate of a vector) the flat index ``i`` is, for a message."""
    if "Vector" in prop.type:
        axis = "xyz"[i % 3]
        return f" (vector {i // 3}, {axis})" if "List" in prop.type else f" ({axis})"
    return f" (entry {i})" if count > 1 else ""


def check_number(prop, value):
    """Refuse a non-finite number (or vector, or list of them) and one outside ``prop.lo``/``prop.hi``."""
    is_number = any(t in prop.type for t in _FLOAT_TYPES + ("Integer", "Vector"))
    nums = _numbers(value) if is_number else None
    if not nums:
        return
    for i, v in enumerate(nums):
        if not math.isfinite(v):
            raise GeometryError(f"{prop.name}: must be finite, got {v}{_where(prop, i, len(nums))}")
    if len(nums) != 1:
        return
    v = nums[0]
    shown = f"{int(v)}" if "Integer" in prop.type else f"{v:g}"
    if prop.lo is not None and v < prop.lo:
        raise (prop.error or GeometryError)(f"{prop.name}: must be >= {prop.lo:g}, got {shown}")
    if prop.hi is not None and v > prop.hi:
        raise (prop.error or ResourceError)(f"{prop.name}: {shown} is above the limit of {prop.hi:g}")


def sub_links(source):
    """``[(obj, [sub, ...])]`` for a ``PropertyLinkSubList`` from ``source``: one object, one ``(obj, subs)`` pair
    or a list of them, ``subs`` a name, a list of names or nothing. An object without sub-names gets ``[""]``
    (the whole object): an empty list would drop the link."""
    if not isinstance(source, list):
        source = [source]
    links = []
    for item in source:
        obj, subs = item if isinstance(item, (tuple, list)) else (item, [])
        subs = [subs] if isinstance(subs, str) else list(subs or [])
        links.append((obj, subs or [""]))
    return links


def linked_objects(value):
    """The document objects in a link property's value (an object, ``(obj, subs)``, lists of them)."""
    if value is None or isinstance(value, (str, bytes)):
        return []
    if hasattr(value, "Document") and hasattr(value, "OutList"):
        return [value]
    if isinstance(value, (list, tuple)):
        return [o for v in value for o in linked_objects(v)]
    return []


def _key(o):
    return (o.Document.Name, o.Name)


def link_path(starts, goal):
    """The labels along links from one of ``starts`` to ``goal`` (one breadth-first walk over ``OutList``
    from all of them), or ``None`` when ``goal`` is not reachable."""
    previous, labels, queue = {}, {}, []
    for o in starts:
        if _key(o) not in previous:
            previous[_key(o)], labels[_key(o)] = None, o.Label
            queue.append(o)
    for o in queue:  # the queue grows while it is walked: breadth first
        if _key(o) == _key(goal):
            path, key = [], _key(o)
            while key is not None:
                path.append(labels[key])
                key = previous[key]
            return path[::-1]
        for nxt in o.OutList:
            if _key(nxt) not in previous:
                previous[_key(nxt)], labels[_key(nxt)] = _key(o), nxt.Label
                queue.append(nxt)
    return None


def check_links(obj):
    """Refuse a link property that points at ``obj`` itself or at an object that depends on ``obj``."""
    for name in obj.PropertiesList:
        if "Link" not in obj.getTypeIdOfProperty(name):
            continue
        targets = [t for t in linked_objects(getattr(obj, name)) if hasattr(t, "OutList")]
        if any(_key(t) == _key(obj) for t in targets):
            raise SelectionError(f"{name}: links {obj.Label} to itself; link another object")
        path = link_path(targets, obj)
        if path is not None:
            cycle = " -> ".join([obj.Label] + path)
            raise SelectionError(f"{name}: {path[0]} depends on {obj.Label} (a link cycle: {cycle}); "
                                 "link an object that does not depend on this one")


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

"""The shared view-provider base: view properties, Coin life cycle, icon, editing, JSON state.

A view provider declares what it needs and fills in two methods::

    class ViewProviderOffset(ViewProviderBase):
        PANEL = "cagd_wb.gui.taskpanels.offset:OffsetPanel"     # double-click opens it (setEdit mode 0)
        VIEW_PROPERTIES = [Prop("App::PropertyBool", "ShowCusps", "CAGD", "mark the cusps", True)]
        REFRESH_ON = ("CuspPoints", "Shape")                      # data properties that redraw
        DEFAULTS = {"LineWidth": 2.5}                             # view settings of a new object

        def build(self, vobj):     # create the Coin nodes (runs in attach(), so on restore too)
            ...
        def draw(self):            # refresh them from self.Object
            ...

- ``VIEW_PROPERTIES`` are :class:`cagd_wb.features.base.Prop` declarations, added (with their defaults) when
  the object is created and when a document restores without them; a restored value is kept.
- ``attach`` builds the nodes, then draws; ``updateData`` redraws for the data properties in ``REFRESH_ON``;
  ``onChanged`` redraws when ``Visibility`` or one of the view properties changes. :meth:`refresh` is safe to
  call before ``attach`` (it does nothing then).
- ``DEFAULTS`` are set on a new object only (``__init__``), never on restore: the user's choices stay.
- The proxy holds no state that matters: ``dumps``/``loads`` return a tiny JSON dict.
"""
import importlib

import cagd_wb
from cagd_wb.features.base import Prop, add_missing_properties
from cagd_wb.gui import coin, commands


def toggle(name, tooltip, default=True):
    """A boolean view property in the "CAGD" group (an overlay's switch)."""
    return Prop("App::PropertyBool", name, "CAGD", tooltip, default)


def marker_size(name, what, default=9, hi=15):
    """A view property: the marker size of ``what`` in screen pixels (5 to ``hi``, in steps of 2)."""
    return Prop("App::PropertyIntegerConstraint", name, "CAGD", f"marker size of {what} in screen pixels",
                (default, 5, hi, 2))


class ViewProviderBase:
    """Icon from the feature's proxy, edit through a task panel, view properties, JSON state."""

    PANEL = None          # "module:Class" of the task panel opened by double-click
    VIEW_PROPERTIES = []  # [Prop]: view properties (added on creation and restore)
    REFRESH_ON = ()       # data properties whose change redraws the Coin nodes
    DEFAULTS = {}         # view property values of a new object

    def __init__(self, vobj):
        self.add_properties(vobj)
        for name, value in self.DEFAULTS.items():
            setattr(vobj, name, value)
        vobj.Proxy = self  # FreeCAD calls attach() now

    def view_properties(self, vobj):
        """The :class:`Prop` list for ``vobj`` (``VIEW_PROPERTIES``; a subclass may filter it)."""
        return self.VIEW_PROPERTIES

    def add_properties(self, vobj):
        add_missing_properties(vobj, self.view_properties(vobj))

    def attach(self, vobj):
        self.ViewObject = vobj
        self.Object = vobj.Object
        self.add_properties(vobj)
        self.build(vobj)
        self.built = True
        self.refresh()

    # --- Coin nodes --------------------------------------------------------------------------------
    def build(self, vobj):
        """Create the Coin nodes under ``vobj.RootNode`` (or a display mode). Nothing by default."""

    def draw(self):
        """Refresh the Coin nodes from ``self.Object`` and the view properties."""

    def refresh(self):
        if getattr(self, "built", False):
            self.draw()

    def shown(self, prop):
        """True when the object is visible and the boolean view property ``prop`` is on (absent: on)."""
        vobj = self.ViewObject
        return bool(vobj.Visibility and getattr(vobj, prop, True))

    def updateData(self, obj, prop):
        if prop in self.REFRESH_ON:
            self.refresh()

    def onChanged(self, vobj, prop):
        names = [p.name for p in self.VIEW_PROPERTIES]
        if prop in names or (names and prop == "Visibility"):
            self.refresh()

    # --- state -------------------------------------------------------------------------------------
    def dumps(self):
        return {"view": type(self).__name__}

    def loads(self, state):
        return None

    # FreeCAD 0.20 calls these two, 1.x calls dumps/loads.
    def __getstate__(self):
        return self.dumps()

    def __setstate__(self, state):
        return self.loads(state)

    def getIcon(self):
        obj = getattr(self, "Object", None)
        name = getattr(getattr(obj, "Proxy", None), "ICON", None)
        return cagd_wb.icon(name or "CAGD_Workbench")

    # --- editing -----------------------------------------------------------------------------------
    def doubleClicked(self, vobj):
        import FreeCADGui as Gui
        if self.PANEL is None:
            return False
        Gui.ActiveDocument.setEdit(vobj.Object, 0)
        return True

    def setEdit(self, vobj, mode=0):
        if mode != 0 or self.PANEL is None:
            return None  # FreeCAD's own edit modes (transform, colour) stay available
        module, _, name = self.PANEL.partition(":")
        panel_cls = getattr(importlib.import_module(module), name)
        creating = getattr(self, "creating", False)
        self.creating = False
        commands.show_panel(panel_cls(vobj.Object, creating=creating, in_edit=True))
        return True

    def unsetEdit(self, vobj, mode=0):
        if mode != 0 or self.PANEL is None:
            return None
        import FreeCADGui as Gui
        Gui.Control.closeDialog()
        return True

    def edit_new(self, vobj):
        """Open the panel for an object just created inside an open transaction (OK commits, Cancel aborts)."""
        import FreeCADGui as Gui
        self.creating = True
        Gui.ActiveDocument.setEdit(vobj.Object, 0)


class ViewProviderMarkedPoints(ViewProviderBase):
    """Part draws the shape; an overlay marks the points of the data property ``POINTS`` (markers ``STYLE``
    in ``RGB``), toggled by the view property ``SHOW``, sized by ``SIZE`` (both in ``VIEW_PROPERTIES``)."""

    POINTS, SHOW, SIZE = None, None, None
    STYLE, RGB = "CROSS", (0.85, 0.0, 0.0)

    def build(self, vobj):
        self.points = coin.Markers(self.RGB, self.STYLE, getattr(vobj, self.SIZE))
        self.coords, self.markers = self.points.coords, self.points.markers
        self.switch = coin.overlay(vobj, *self.points.nodes)

    def draw(self):
        pts = coin.xyz(getattr(self.Object, self.POINTS, []))
        self.points.set(pts)
        self.points.resize(getattr(self.ViewObject, self.SIZE))
        coin.show(self.switch, self.shown(self.SHOW) and pts)


class ViewProviderDisplayMode(ViewProviderBase):
    """A view provider that draws in its own display mode ``MODE`` (the nodes :meth:`build` returns)."""

    MODE = None

    def add_mode(self, vobj, root):
        vobj.addDisplayMode(root, self.MODE)

    def getDisplayModes(self, vobj):
        return [self.MODE]

    def getDefaultDisplayMode(self):
        return self.MODE

    def setDisplayMode(self, mode):
        return mode

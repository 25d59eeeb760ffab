"""View providers: the control polygon of a curve and the curvature comb, drawn with Coin.

- :class:`ViewProviderControlPolygon` (Bézier and B-spline curves): the curve is drawn by Part as usual;
  an overlay (``SoCoordinate3`` + ``SoIndexedLineSet`` + ``SoMarkerSet``, markers in screen pixels) shows
  the control polygon, toggled by the ``ShowControlPolygon`` view property.
- :class:`ViewProviderComb`: a "Comb" display mode drawing the teeth and, stronger, their envelope.

``attach`` builds the Coin nodes (it also runs on restore, ``__init__`` does not); ``updateData`` refreshes
them from the feature. The proxies hold no state of their own: ``dumps``/``loads`` return a tiny JSON dict.
Double-click opens the object's task panel (``setEdit`` mode 0).
"""
import importlib

import cagd_wb
from cagd_wb import compat

# Colours that read on FreeCAD's default (grey-blue gradient) and on a white background.
CURVE_RGB = (0.10, 0.30, 0.85)    # blue
POLYGON_RGB = (0.96, 0.47, 0.0)   # orange
POINT_RGB = (0.8, 0.0, 0.0)       # red
TOOTH_RGB = (0.30, 0.60, 0.02)    # green
ENVELOPE_RGB = (0.0, 0.35, 0.0)   # dark green


def _coin():
    from pivy import coin
    return coin


class ViewProviderBase:
    """Shared behaviour: icon from the feature's proxy, edit through a task panel, JSON state."""

    PANEL = None  # "module:Class" of the task panel opened by double-click

    def __init__(self, vobj):
        self.add_properties(vobj)
        vobj.Proxy = self  # FreeCAD calls attach() now

    def add_properties(self, vobj):
        """Add view properties (creation and restore); subclasses extend."""

    def attach(self, vobj):
        self.ViewObject = vobj
        self.Object = vobj.Object
        self.add_properties(vobj)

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

    # --- editing ---------------------------------------------------------------------------------
    def doubleClicked(self, vobj):
        import FreeCADGui as Gui
        if self.PANEL is None:
            return False
        Gui.ActiveDocument.setEdit(vobj.Object, 0)
        return True

    def setEdit(self, vobj, mode=0):
        if mode != 0 or self.PANEL is None:
            return None  # FreeCAD's own edit modes (transform, colour) stay available
        from cagd_wb.gui import commands
        module, _, name = self.PANEL.partition(":")
        panel_cls = getattr(importlib.import_module(module), name)
        creating = getattr(self, "_creating", False)
        self._creating = False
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
        self._creating = True
        Gui.ActiveDocument.setEdit(vobj.Object, 0)


class ViewProviderControlPolygon(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.curves:ControlPointsPanel"

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.LineWidth = 3.0  # view properties of a new object only; attach() leaves restored choices alone
        vobj.LineColor = CURVE_RGB
        vobj.PointSize = 1.0

    def add_properties(self, vobj):
        if "ShowControlPolygon" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowControlPolygon", "CAGD",
                             "draw the control polygon and its points")
            vobj.ShowControlPolygon = True
        if "ControlPointSize" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyIntegerConstraint", "ControlPointSize", "CAGD",
                             "marker size of the control points in screen pixels")
            vobj.ControlPointSize = (9, 5, 15, 2)

    def attach(self, vobj):
        super().attach(vobj)
        coin = _coin()
        self.switch = coin.SoSwitch()
        sep = coin.SoSeparator()
        pick = coin.SoPickStyle()
        pick.style = coin.SoPickStyle.UNPICKABLE  # an overlay: clicks go to the curve
        self.coords = coin.SoCoordinate3()
        style = coin.SoDrawStyle()
        style.lineWidth = 1.5
        style.linePattern = 0x0F0F
        line_color = coin.SoBaseColor()
        line_color.rgb = POLYGON_RGB
        self.lines = coin.SoIndexedLineSet()
        point_color = coin.SoBaseColor()
        point_color.rgb = POINT_RGB
        self.markers = coin.SoMarkerSet()
        self.markers.markerIndex = compat.marker_index("CIRCLE_FILLED", vobj.ControlPointSize)
        for node in (pick, self.coords, style, line_color, self.lines, point_color, self.markers):
            sep.addChild(node)
        self.switch.addChild(sep)
        vobj.RootNode.addChild(self.switch)
        self.refresh()

    def control_points(self):
        obj = self.Object
        return [(v.x, v.y, v.z) for v in getattr(obj, "Points", [])]

    def refresh(self):
        if not hasattr(self, "coords"):
            return
        pts = self.control_points()
        self.coords.point.setValues(0, len(pts), pts)
        self.coords.point.setNum(len(pts))
        index = list(range(len(pts))) + [-1] if len(pts) >= 2 else []
        self.lines.coordIndex.setValues(0, len(index), index)
        self.lines.coordIndex.setNum(len(index))
        self.markers.numPoints = len(pts)
        self.update_switch()

    def update_switch(self):
        vobj = self.ViewObject
        shown = bool(vobj.Visibility and getattr(vobj, "ShowControlPolygon", True))
        self.switch.whichChild = 0 if shown else -1

    def updateData(self, obj, prop):
        if prop in ("Points", "Shape"):
            self.refresh()

    def onChanged(self, vobj, prop):
        if not hasattr(self, "switch"):
            return
        if prop in ("Visibility", "ShowControlPolygon"):
            self.update_switch()
        elif prop == "ControlPointSize":
            self.markers.markerIndex = compat.marker_index("CIRCLE_FILLED", vobj.ControlPointSize)


class ViewProviderComb(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.curves:CombPanel"
    MODE = "Comb"

    def add_properties(self, vobj):
        if "ShowEnvelope" not in vobj.PropertiesList:
            vobj.addProperty("App::PropertyBool", "ShowEnvelope", "CAGD", "draw the line through the tooth tips")
            vobj.ShowEnvelope = True

    def attach(self, vobj):
        super().attach(vobj)
        coin = _coin()
        root = coin.SoSeparator()
        pick = coin.SoPickStyle()
        pick.style = coin.SoPickStyle.UNPICKABLE
        self.coords = coin.SoCoordinate3()
        tooth_style = coin.SoDrawStyle()
        tooth_style.lineWidth = 1.0
        tooth_color = coin.SoBaseColor()
        tooth_color.rgb = TOOTH_RGB
        self.teeth = coin.SoIndexedLineSet()
        self.envelope_switch = coin.SoSwitch()
        env = coin.SoSeparator()
        env_style = coin.SoDrawStyle()
        env_style.lineWidth = 2.0
        env_color = coin.SoBaseColor()
        env_color.rgb = ENVELOPE_RGB
        self.envelope = coin.SoIndexedLineSet()
        for node in (env_style, env_color, self.envelope):
            env.addChild(node)
        self.envelope_switch.addChild(env)
        for node in (pick, self.coords, tooth_style, tooth_color, self.teeth, self.envelope_switch):
            root.addChild(node)
        vobj.addDisplayMode(root, self.MODE)
        self.refresh()

    def getDisplayModes(self, vobj):
        return [self.MODE]

    def getDefaultDisplayMode(self):
        return self.MODE

    def setDisplayMode(self, mode):
        return mode

    def comb_lines(self):
        """``(teeth, tips)`` from the feature's shape: tooth segments and the envelope's points."""
        shape = getattr(self.Object, "Shape", None)
        if shape is None or shape.isNull() or not shape.SubShapes:
            return [], []
        parts = shape.SubShapes
        teeth = [(e.Vertexes[0].Point, e.Vertexes[-1].Point) for e in parts[0].Edges]
        tips = []
        if len(parts) > 1 and parts[1].Edges:  # the envelope: a polygon wire, edges in order
            edges = parts[1].Edges
            tips = [edges[0].Vertexes[0].Point] + [e.Vertexes[-1].Point for e in edges]
        return teeth, tips

    def refresh(self):
        if not hasattr(self, "coords"):
            return
        teeth, tips = self.comb_lines()
        pts = [tuple(p) for seg in teeth for p in seg] + [tuple(p) for p in tips]
        self.coords.point.setValues(0, len(pts), pts)
        self.coords.point.setNum(len(pts))
        idx = []
        for i in range(len(teeth)):
            idx += [2 * i, 2 * i + 1, -1]
        self.teeth.coordIndex.setValues(0, len(idx), idx)
        self.teeth.coordIndex.setNum(len(idx))
        start = 2 * len(teeth)
        env = list(range(start, start + len(tips))) + [-1] if len(tips) >= 2 else []
        self.envelope.coordIndex.setValues(0, len(env), env)
        self.envelope.coordIndex.setNum(len(env))
        self.envelope_switch.whichChild = 0 if getattr(self.ViewObject, "ShowEnvelope", True) else -1

    def updateData(self, obj, prop):
        if prop == "Shape":
            self.refresh()

    def onChanged(self, vobj, prop):
        if prop == "ShowEnvelope" and hasattr(self, "envelope_switch"):
            self.envelope_switch.whichChild = 0 if vobj.ShowEnvelope else -1

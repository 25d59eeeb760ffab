"""The shared Coin vocabulary of the view providers (as CurvesWB's ``CoinNodes.py``): so each view provider
says *what* it draws, in a few lines, and this module says *how*.

- :func:`coin` is pivy's ``coin`` module. It is imported when first used: pivy comes with FreeCAD's GUI,
  and these modules stay importable where it is absent (plain-Python tools, documentation).
- :func:`overlay` is the switch + separator + unpickable overlay: clicks go through to the shape Part draws.
- :class:`Markers` (points as markers sized in screen pixels), :class:`Lines` (an indexed line set in one
  colour and style) and :class:`Net` (a control net: lines and markers on one coordinate node) hold their
  nodes and refresh them from plain point lists.
- :func:`set_points`, :func:`set_index`, :func:`polyline_index`, :func:`pairs_index`: field updates.
- Styles: :data:`DASHED`, :data:`DOTTED` (line patterns), the marker names of :func:`cagd_wb.compat.marker_index`
  (``CIRCLE_FILLED``, ``CROSS``, ``DIAMOND_FILLED``, ``SQUARE_LINE``) and the colours shared by several
  view providers (:data:`CURVE_RGB`, :data:`POLYGON_RGB`, :data:`POINT_RGB`, :data:`ALERT_RGB`).
"""
import numpy as np

from cagd_wb import compat

# Colours that read on FreeCAD's default (grey-blue gradient) and on a white background.
CURVE_RGB = (0.10, 0.30, 0.85)    # blue: curves we draw
POLYGON_RGB = (0.96, 0.47, 0.0)   # orange: control polygons and nets
POINT_RGB = (0.8, 0.0, 0.0)       # red: control points
ALERT_RGB = (0.85, 0.0, 0.0)      # red: cusps, exits, crossings

DASHED = 0x0F0F   # SoDrawStyle.linePattern: dashes as long as the gaps
DOTTED = 0x00FF   # longer dashes, used for the centre curve of a band


def coin():
    """pivy's ``coin`` module (imported on first use, see the module's docstring)."""
    from pivy import coin as pivy_coin
    return pivy_coin


def colour(rgb):
    node = coin().SoBaseColor()
    node.rgb = tuple(rgb)
    return node


def line_style(width, pattern=None):
    """An ``SoDrawStyle`` of ``width`` pixels, solid or with a 16-bit ``pattern`` (:data:`DASHED`)."""
    node = coin().SoDrawStyle()
    node.lineWidth = float(width)
    if pattern is not None:
        node.linePattern = pattern
    return node


def group(*nodes, kind="SoSeparator"):
    """A new ``kind`` node (a separator unless told) holding ``nodes`` in order."""
    node = getattr(coin(), kind)()
    for child in nodes:
        node.addChild(child)
    return node


def unpickable():
    """An ``SoPickStyle`` that makes what follows it unpickable: clicks go to the shape underneath."""
    node = coin().SoPickStyle()
    node.style = coin().SoPickStyle.UNPICKABLE
    return node


def switch_of(*nodes):
    """An ``SoSwitch`` showing one separator that holds ``nodes``."""
    switch = group(group(*nodes), kind="SoSwitch")
    switch.whichChild = 0
    return switch


def overlay(vobj, *nodes):
    """Add ``switch -> separator -> (unpickable, *nodes)`` to ``vobj.RootNode``; returns the switch (shown).

    An overlay is not pickable: clicks and preselection go to the shape drawn by Part underneath."""
    switch = switch_of(unpickable(), *nodes)
    vobj.RootNode.addChild(switch)
    return switch


def show(switch, on):
    """Show (``on``) or hide the one child of ``switch``."""
    switch.whichChild = 0 if on else -1


def set_points(coords, points):
    """Replace the points of an ``SoCoordinate3`` (any iterable of 3-sequences)."""
    pts = [tuple(map(float, p)) for p in points]
    coords.point.setNum(len(pts))
    if pts:
        coords.point.setValues(0, len(pts), pts)


def set_index(lines, index):
    """Replace ``coordIndex`` of an indexed line (or face) set."""
    index = [int(i) for i in index]
    lines.coordIndex.setNum(len(index))
    if index:
        lines.coordIndex.setValues(0, len(index), index)


def polyline_index(count, start=0):
    """Line-set indices of one polyline through ``count`` points from ``start`` (none below 2 points)."""
    return list(range(start, start + count)) + [-1] if count >= 2 else []


def pairs_index(count, first=0):
    """Line-set indices of ``count`` segments ``(2k, 2k+1)``, ``k`` from ``first``."""
    return [i for k in range(first, first + count) for i in (2 * k, 2 * k + 1, -1)]


def ramp(stops, x):
    """``(N, 3)`` colours of values ``x`` in [0, 1] on the colour ``stops`` (``(k, 3)``, piecewise linear)."""
    stops = np.asarray(stops, dtype=float)
    pos = np.clip(np.asarray(x, dtype=float), 0.0, 1.0) * (len(stops) - 1)
    i = np.minimum(pos.astype(int), len(stops) - 2)
    f = (pos - i)[:, None]
    return stops[i] * (1 - f) + stops[i + 1] * f


def xyz(vectors):
    """``[(x, y, z)]`` of FreeCAD vectors."""
    return [(v.x, v.y, v.z) for v in vectors]


class Markers:
    """Points drawn as markers in screen pixels: ``SoCoordinate3`` + ``SoBaseColor`` + ``SoMarkerSet``.

    ``style`` is a marker name of FreeCAD's table (``CIRCLE_FILLED``, ``CROSS``, ...). ``nodes`` go into an
    :func:`overlay` or a :func:`group`; ``coords`` may be shared by passing one in."""

    def __init__(self, rgb, style, size, coords=None):
        c = coin()
        self.own_coords = coords is None
        self.coords = c.SoCoordinate3() if coords is None else coords
        self.markers = c.SoMarkerSet()
        self.style = style
        self.resize(size)
        self.nodes = ((self.coords,) if self.own_coords else ()) + (colour(rgb), self.markers)

    def resize(self, size):
        self.markers.markerIndex = compat.marker_index(self.style, int(size))

    def set(self, points):
        points = list(points)
        if self.own_coords:
            set_points(self.coords, points)
        self.markers.numPoints = len(points)


class Lines:
    """An ``SoIndexedLineSet`` in one colour and line style, on its own or a shared ``SoCoordinate3``."""

    def __init__(self, rgb, width, pattern=None, coords=None):
        self.own_coords = coords is None
        self.coords = coin().SoCoordinate3() if coords is None else coords
        self.lines = coin().SoIndexedLineSet()
        self.nodes = ((self.coords,) if self.own_coords else ()) + (line_style(width, pattern), colour(rgb),
                                                                    self.lines)

    def set(self, index, points=None):
        """New line-set ``index``; new ``points`` too when the coordinates are this node's own."""
        if self.own_coords and points is not None:
            set_points(self.coords, points)
        set_index(self.lines, index)


class Net:
    """A control net: lines (``line_rgb``, ``width``, ``pattern``) and point markers on one coordinate node."""

    def __init__(self, line_rgb, point_rgb, size, width=1.5, pattern=DASHED, style="CIRCLE_FILLED"):
        self.coords = coin().SoCoordinate3()
        self.edges = Lines(line_rgb, width, pattern, coords=self.coords)
        self.points = Markers(point_rgb, style, size, coords=self.coords)
        self.lines, self.markers = self.edges.lines, self.points.markers
        self.nodes = (self.coords,) + self.edges.nodes + self.points.nodes

    def set(self, points, index):
        points = list(points)
        set_points(self.coords, points)
        self.edges.set(index)
        self.points.set(points)

    def resize(self, size):
        self.points.resize(size)


class Label:
    """A text in screen-sized letters at a point: ``SoBaseColor`` + ``SoTranslation`` + ``SoText2`` in a
    separator (``node``)."""

    def __init__(self, rgb, position=(0.0, 0.0, 0.0), text=""):
        c = coin()
        self.where = c.SoTranslation()
        self.text = c.SoText2()
        self.node = group(colour(rgb), self.where, self.text)
        self.set(position, text)

    def set(self, position, text):
        self.where.translation = tuple(float(x) for x in position)
        self.text.string = text

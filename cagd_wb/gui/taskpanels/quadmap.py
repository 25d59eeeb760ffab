"""Task panels of the quad-map features (seed ch. 21, issue 5). Every change previews at once (live recompute).

- :class:`QuadPanel` (``CAGD::BirationalQuad``): the four weights w00, w10, w01, w11 (the three chosen ones
  editable, the solved one shown read-only with its value from (21.6)), the free (solved) corner, the number of
  isolines, show/hide of the pencils and their extensions; an info row with the weights, rho, the quad's kind
  (convex, concave, twisted, collinear3) and the axis points A_s, A_t (21.3).
- :class:`MapPointsPanel` (``CAGD::QuadMapPoints``): samples per edge, size and origin of the drawn unit square;
  an info row with the number of mapped points, the round-trip error and the points on the singular line.

The pencil toggles are view properties (not part of the document's transaction): Cancel restores them by hand.
"""
from cagd_wb import compat
from cagd_wb.core import quadmap as qm
from cagd_wb.errors import CagdError
from cagd_wb.features.quadmap import MAX_ISOLINES, MAX_SAMPLES
from cagd_wb.gui.taskpanels.base import TransactionPanel, link_text, spin_box, tr

CORNER_NAMES = ["Q00", "Q10", "Q01", "Q11"]


def solved_corner(obj):
    """Index (0..3, order Q00, Q10, Q01, Q11) of the corner whose weight (21.6) solves, or None if unknown."""
    if obj.FreeCorner != "auto":
        return CORNER_NAMES.index(obj.FreeCorner)
    try:
        pts, frame = obj.Proxy.frame(obj)
        return int(qm.default_free_corner(frame.to_local(pts)))
    except CagdError:  # an invalid quad: the status row says why
        return None


def _vec_text(v):
    """``(x, y, z)`` to 6 digits; a component below 1e-12 of the largest shows as 0 (rounding, not data)."""
    big = max(abs(v.x), abs(v.y), abs(v.z))
    x, y, z = (0.0 if abs(c) <= 1e-12 * big else c for c in (v.x, v.y, v.z))
    return f"({x:.6g}, {y:.6g}, {z:.6g})"


class QuadPanel(TransactionPanel):
    TITLE = "Birational quad"
    ICON = "CAGD_BirationalQuad"
    VIEW_PROPS = ("ShowPencils", "ShowExtensions")

    def add_rows(self, layout):
        _, _, QtWidgets = compat.qt()
        vobj = self.obj.ViewObject
        self.view_before = {p: getattr(vobj, p) for p in self.VIEW_PROPS if vobj is not None and hasattr(vobj, p)}
        self.text_row(layout, "Corners", link_text(self.obj.Source, "(stored corners)"))
        self.free = self.choice_row(layout, "FreeCorner", "the corner whose weight is solved from (21.6); auto: a "
                                    "collinear middle corner, else the concave one, else Q01", label="Solved corner")
        self.weights = []
        chosen = list(self.obj.ChosenWeights) or [1.0] * 4
        for i, name in enumerate(CORNER_NAMES):
            box = spin_box(-1e6, 1e6, 6, float(chosen[i]), tr(f"weight w{name[1:]} of corner {name}"))
            box.valueChanged.connect(lambda v, i=i: self.set_weight(i, float(v)))
            layout.addRow(f"w{name[1:]}", box)
            self.weights.append(box)
        self.isolines = self.int_row(layout, "Isolines", 2, MAX_ISOLINES, "isoparameter lines drawn per family")
        self.pencils = QtWidgets.QCheckBox(tr("Show the pencils and axis points"))
        self.pencils.setChecked(bool(self.view_before.get("ShowPencils", True)))
        self.pencils.toggled.connect(lambda b: self.set_view("ShowPencils", bool(b)))
        layout.addRow(self.pencils)
        self.extensions = QtWidgets.QCheckBox(tr("Extend the isolines to the axis points"))
        self.extensions.setChecked(bool(self.view_before.get("ShowExtensions", True)))
        self.extensions.toggled.connect(lambda b: self.set_view("ShowExtensions", bool(b)))
        layout.addRow(self.extensions)

    def set_weight(self, i, value):
        chosen = list(self.obj.ChosenWeights) or [1.0] * 4
        chosen[i] = value
        self.on_change("ChosenWeights", chosen)

    def set_view(self, name, value):
        vobj = self.obj.ViewObject
        if vobj is not None and hasattr(vobj, name):
            setattr(vobj, name, value)

    def show_info(self):
        self.sync_weights()
        super().show_info()

    def sync_weights(self):
        """The solved corner's box: read-only, showing the weight (21.6) gave; the others the chosen weights."""
        if not hasattr(self, "weights"):
            return
        free = solved_corner(self.obj)
        chosen = list(self.obj.ChosenWeights) or [1.0] * 4
        solved = list(self.obj.Weights)
        for i, box in enumerate(self.weights):
            is_free = i == free
            value = solved[i] if is_free and len(solved) == 4 else chosen[i]
            box.blockSignals(True)
            box.setValue(float(value))
            box.setEnabled(not is_free)
            box.blockSignals(False)

    def info_text(self):
        o = self.obj
        w = ", ".join(f"{x:.6g}" for x in o.Weights)
        finite = list(o.AxisFinite) or [False, False]
        axes = [(_vec_text(v) if ok else tr("at infinity")) for v, ok in zip((o.AxisS, o.AxisT), finite)]
        free = solved_corner(o)
        solved = CORNER_NAMES[free] if free is not None else "?"
        return (f"{tr('Weights')} (w00, w10, w01, w11): {w}    {tr('solved')}: {solved}\n"
                f"{tr('Kind')}: {o.Kind}    rho: {o.Rho:.6g}\n"
                f"A_s: {axes[0]}\nA_t: {axes[1]}")

    def reject(self):
        if self.closed:
            return True
        result = super().reject()
        if self.alive():  # an edit: the view toggles are not in the transaction
            vobj = self.obj.ViewObject
            for name, value in self.view_before.items():
                if getattr(vobj, name) != value:
                    setattr(vobj, name, value)
        return result


class MapPointsPanel(TransactionPanel):
    TITLE = "Map points"
    ICON = "CAGD_MapPoints"

    def add_rows(self, layout):
        o = self.obj
        self.text_row(layout, "Quad", link_text(o.Quad, "(none)"))
        mapped = "; ".join(s for s in (link_text(o.Points, ""), ", ".join(x.Label for x in o.Objects)) if s)
        self.text_row(layout, "Mapped", mapped or tr("(nothing)"))
        self.samples = self.int_row(layout, "Samples", 2, MAX_SAMPLES, "samples per edge")
        self.size = self.float_row(layout, "SquareSize", 0.0, 1e6, 4,
                                   "edge length of the drawn unit square (0: the quad's size)", label="Square size")
        self.placed = self.check_row(layout, "SquarePlaced", "Place the square at",
                                     "off: the square is drawn beside the quad")
        self.origin = []
        for k, axis in enumerate("xy"):
            box = spin_box(-1e6, 1e6, 4, float(getattr(o.SquareOrigin, axis)),
                           tr(f"{axis} of the square's lower left corner in the quad's plane coordinates"))
            box.valueChanged.connect(lambda v: self.set_origin())
            box.setEnabled(bool(o.SquarePlaced))
            self.placed.toggled.connect(box.setEnabled)
            layout.addRow(tr(f"Origin {axis}"), box)
            self.origin.append(box)

    def set_origin(self):
        import FreeCAD
        x, y = (float(b.value()) for b in self.origin)
        self.set_property("SquareOrigin", FreeCAD.Vector(x, y, 0.0), preview=False)
        self.placed.blockSignals(True)
        self.placed.setChecked(True)
        self.placed.blockSignals(False)
        self.on_change("SquarePlaced", True)

    def info_text(self):
        o = self.obj
        return (f"{tr('Mapped points')}: {len(o.Parameters)}    {tr('on the singular line')}: {o.Singular}\n"
                f"{tr('Round trip')} max |forward(inverse(P)) - P|: {o.RoundTrip:.3g} mm")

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
from cagd_wb.features.quadmap import MAX_ISOLINES, MAX_SAMPLES
from cagd_wb.gui.taskpanels import TransactionPanel

CORNER_NAMES = ["Q00", "Q10", "Q01", "Q11"]


def _tr(text):
    return compat.translate("CAGD", text)


def _source_text(links):
    names = []
    for obj, subs in links:
        names.append(f"{obj.Label} {', '.join(subs)}".strip())
    return "; ".join(names)


def _spin(lo, hi, decimals, value, tooltip):
    _, _, QtWidgets = compat.qt()
    box = QtWidgets.QDoubleSpinBox()
    box.setDecimals(decimals)
    box.setRange(lo, hi)
    box.setValue(float(value))
    box.setToolTip(tooltip)
    return box


def solved_corner(obj):
    """Index (0..3, order Q00, Q10, Q01, Q11) of the corner whose weight (21.6) solves, or None if unknown."""
    if obj.FreeCorner != "auto":
        return CORNER_NAMES.index(obj.FreeCorner)
    from cagd_wb.core import quadmap as qm
    from cagd_wb.errors import CagdError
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

    def build_form(self):
        _, _, QtWidgets = compat.qt()
        vobj = self.obj.ViewObject
        self.view_before = {p: getattr(vobj, p) for p in self.VIEW_PROPS if vobj is not None and hasattr(vobj, p)}
        form = QtWidgets.QWidget()
        layout = QtWidgets.QFormLayout(form)
        source = _source_text(self.obj.Source) or _tr("(stored corners)")
        layout.addRow(_tr("Corners"), QtWidgets.QLabel(source))
        self.free = QtWidgets.QComboBox()
        choices = list(self.obj.getEnumerationsOfProperty("FreeCorner"))
        self.free.addItems(choices)
        self.free.setCurrentIndex(choices.index(self.obj.FreeCorner))
        self.free.setToolTip(_tr("the corner whose weight is solved from (21.6); auto: a collinear middle "
                                 "corner, else the concave one, else Q01"))
        self.free.currentIndexChanged.connect(lambda i: self.on_change("FreeCorner", choices[i]))
        layout.addRow(_tr("Solved corner"), self.free)
        self.weights = []
        chosen = list(self.obj.ChosenWeights) or [1.0] * 4
        for i, name in enumerate(CORNER_NAMES):
            box = _spin(-1e6, 1e6, 6, chosen[i], _tr(f"weight w{name[1:]} of corner {name}"))
            box.valueChanged.connect(lambda v, i=i: self.set_weight(i, float(v)))
            layout.addRow(f"w{name[1:]}", box)
            self.weights.append(box)
        self.isolines = QtWidgets.QSpinBox()
        self.isolines.setRange(2, MAX_ISOLINES)
        self.isolines.setValue(min(max(2, int(self.obj.Isolines)), MAX_ISOLINES))
        self.isolines.setToolTip(_tr("isoparameter lines drawn per family"))
        self.isolines.valueChanged.connect(lambda n: self.on_change("Isolines", int(n)))
        layout.addRow(_tr("Isolines"), self.isolines)
        self.pencils = QtWidgets.QCheckBox(_tr("Show the pencils and axis points"))
        self.pencils.setChecked(bool(self.view_before.get("ShowPencils", True)))
        self.pencils.toggled.connect(lambda b: self.set_view("ShowPencils", bool(b)))
        layout.addRow(self.pencils)
        self.extensions = QtWidgets.QCheckBox(_tr("Extend the isolines to the axis points"))
        self.extensions.setChecked(bool(self.view_before.get("ShowExtensions", True)))
        self.extensions.toggled.connect(lambda b: self.set_view("ShowExtensions", bool(b)))
        layout.addRow(self.extensions)
        self.add_info_rows(layout)
        self.show_info()
        return form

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
        axes = [(_vec_text(v) if ok else _tr("at infinity")) for v, ok in zip((o.AxisS, o.AxisT), finite)]
        free = solved_corner(o)
        solved = CORNER_NAMES[free] if free is not None else "?"
        return (f"{_tr('Weights')} (w00, w10, w01, w11): {w}    {_tr('solved')}: {solved}\n"
                f"{_tr('Kind')}: {o.Kind}    rho: {o.Rho:.6g}\n"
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

    def build_form(self):
        _, _, QtWidgets = compat.qt()
        o = self.obj
        form = QtWidgets.QWidget()
        layout = QtWidgets.QFormLayout(form)
        layout.addRow(_tr("Quad"), QtWidgets.QLabel(o.Quad.Label if o.Quad is not None else _tr("(none)")))
        mapped = "; ".join(s for s in (_source_text(o.Points), ", ".join(x.Label for x in o.Objects)) if s)
        layout.addRow(_tr("Mapped"), QtWidgets.QLabel(mapped or _tr("(nothing)")))
        self.samples = QtWidgets.QSpinBox()
        self.samples.setRange(2, MAX_SAMPLES)
        self.samples.setValue(min(max(2, int(o.Samples)), MAX_SAMPLES))
        self.samples.setToolTip(_tr("samples per edge"))
        self.samples.valueChanged.connect(lambda n: self.on_change("Samples", int(n)))
        layout.addRow(_tr("Samples"), self.samples)
        self.size = _spin(0.0, 1e6, 4, o.SquareSize, _tr("edge length of the drawn unit square (0: the quad's size)"))
        self.size.valueChanged.connect(lambda v: self.on_change("SquareSize", float(v)))
        layout.addRow(_tr("Square size"), self.size)
        self.placed = QtWidgets.QCheckBox(_tr("Place the square at"))
        self.placed.setChecked(bool(o.SquarePlaced))
        self.placed.setToolTip(_tr("off: the square is drawn beside the quad"))
        self.placed.toggled.connect(lambda b: self.on_change("SquarePlaced", bool(b)))
        layout.addRow(self.placed)
        self.origin = []
        for k, axis in enumerate("xy"):
            box = _spin(-1e6, 1e6, 4, getattr(o.SquareOrigin, axis),
                        _tr(f"{axis} of the square's lower left corner in the quad's plane coordinates"))
            box.valueChanged.connect(lambda v: self.set_origin())
            box.setEnabled(bool(o.SquarePlaced))
            self.placed.toggled.connect(box.setEnabled)
            layout.addRow(_tr(f"Origin {axis}"), box)
            self.origin.append(box)
        self.add_info_rows(layout)
        self.show_info()
        return form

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
        return (f"{_tr('Mapped points')}: {len(o.Parameters)}    {_tr('on the singular line')}: {o.Singular}\n"
                f"{_tr('Round trip')} max |forward(inverse(P)) - P|: {o.RoundTrip:.3g} mm")

"""Task panel of the T-spline feature: edit the control net, insert control points, export.

- the table lists every control point with its index anchor (i, j), its knot coordinates (s, t) and its
  editable X, Y, Z, weight; an edit previews at once (only the Bézier nets around the point are
  re-multiplied);
- selecting a row puts a dragger on that control point in the 3D view: dragging it moves the point live;
- "Insert control point" picks an edge of the T-mesh and a position along it (in knot coordinates) and runs
  the local refinement of §15.7.5: the surface stays the same, the net gains the point (and whatever the
  rules need);
- "Export .json" writes the cagd-tmesh v1 document.

OK commits everything as one undoable transaction (echoed as a macro); Cancel restores the object.
"""
from cagd_wb import compat
from cagd_wb.core.tspline.general import GeneralTSpline
from cagd_wb.features.base import message_of
from cagd_wb.features.tspline import export_json, set_tspline
from cagd_wb.gui.taskpanels.base import TransactionPanel, spin_box, status_label, table, tr

COLUMNS = ("i", "j", "s", "t", "X", "Y", "Z", "Weight")


class TSplinePanel(TransactionPanel):
    TITLE = "T-spline control net"
    ICON = "CAGD_TSpline"

    def build_form(self):
        QtCore, _, QtWidgets = compat.qt()
        form = QtWidgets.QWidget()
        layout = QtWidgets.QVBoxLayout(form)
        self.info = QtWidgets.QLabel("")
        self.info.setWordWrap(True)
        layout.addWidget(self.info)
        self.table = table(COLUMNS, 220)
        self.table.setSelectionBehavior(QtWidgets.QAbstractItemView.SelectRows)
        layout.addWidget(self.table)
        box = QtWidgets.QGroupBox(tr("Insert control point"))
        row = QtWidgets.QFormLayout(box)
        self.edge = QtWidgets.QComboBox()
        self.edge.setToolTip(tr("the T-mesh edge to insert on (knot coordinates of its ends)"))
        row.addRow(tr("Edge"), self.edge)
        self.fraction = spin_box(0.0, 1.0, 4, 0.5,
                                 tr("position along the edge in its knot interval (0: first end, 1: second)"))
        self.fraction.setSingleStep(0.05)
        row.addRow(tr("Position"), self.fraction)
        self.insert_button = QtWidgets.QPushButton(tr("Insert"))
        self.insert_button.setToolTip(tr("local refinement (§15.7.5): the surface does not change"))
        self.insert_button.clicked.connect(self.on_insert)
        row.addRow(self.insert_button)
        layout.addWidget(box)
        self.export_button = QtWidgets.QPushButton(tr("Export .json…"))
        self.export_button.clicked.connect(self.on_export)
        layout.addWidget(self.export_button)
        self.status = status_label()
        layout.addWidget(self.status)
        self.fill()
        self.table.cellChanged.connect(self.on_cell)
        self.table.itemSelectionChanged.connect(self.on_select)
        return form

    # --- table <-> object ------------------------------------------------------------------------
    def tspline(self):
        return self.obj.Proxy.tspline(self.obj)

    def fill(self):
        QtCore, _, QtWidgets = compat.qt()
        try:
            ts = self.tspline()
        except Exception as exc:
            self.show_status(message_of(exc))
            return
        blocked = self.table.blockSignals(True)
        self.table.setRowCount(ts.count)
        st = ts.anchor_values()
        for k in range(ts.count):
            values = (int(ts.anchors[k, 0]), int(ts.anchors[k, 1]), st[k, 0], st[k, 1],
                      *ts.control_points[k], ts.weights[k])
            for c, value in enumerate(values):
                item = QtWidgets.QTableWidgetItem(f"{value:.6g}" if c >= 2 else str(value))
                if c < 4:
                    item.setFlags(item.flags() & ~QtCore.Qt.ItemIsEditable)
                self.table.setItem(k, c, item)
        self.table.blockSignals(blocked)
        self.edges = [(int(a), int(b)) for a, b in ts.edges.tolist() if not (st[a] == st[b]).all()]
        self.edge.clear()
        for a, b in self.edges:
            self.edge.addItem(f"{a}–{b}: ({st[a, 0]:.4g}, {st[a, 1]:.4g}) – ({st[b, 0]:.4g}, {st[b, 1]:.4g})")
        self.info.setText(f"<b>{self.obj.Label}</b>: {ts.count} " + tr("control points") + ", "
                          f"{ts.mesh.t_junctions().size} " + tr("T-junctions") + f", {ts.classify()}")

    def row_values(self, k):
        vals = []
        for c in range(4, 8):
            item = self.table.item(k, c)
            text = item.text() if item is not None else "0"
            try:
                vals.append(float(text))
            except ValueError:
                raise ValueError(f"row {k + 1}, {COLUMNS[c]}: {text!r} is not a number") from None
        return vals

    def on_cell(self, row, column):
        if column < 4:
            return
        try:
            x, y, z, w = self.row_values(row)
        except ValueError as exc:
            self.show_status(str(exc))
            return
        self.move(row, (x, y, z), w)

    def move(self, k, point, weight=None):
        """Move control point k (table edit or dragger) and preview."""
        import FreeCAD
        pts = list(self.obj.Points)
        pts[k] = FreeCAD.Vector(*point)
        self.set_property("Points", pts, preview=weight is None or weight == self.obj.Weights[k])
        if weight is not None and weight != self.obj.Weights[k]:
            w = list(self.obj.Weights)
            w[k] = float(weight)
            self.set_property("Weights", w)

    def on_select(self):
        rows = sorted({i.row() for i in self.table.selectedItems()})
        vp = self.obj.ViewObject.Proxy
        if len(rows) == 1:
            vp.show_dragger(rows[0], self.on_drag)
        else:
            vp.hide_dragger()

    def on_drag(self, k, point):
        self.move(k, point)
        blocked = self.table.blockSignals(True)
        for c, value in zip(range(4, 7), point):
            self.table.item(k, c).setText(f"{value:.6g}")
        self.table.blockSignals(blocked)

    # --- refinement and export -------------------------------------------------------------------
    def insert_at(self, s, t):
        """Insert a control point at knot coordinates (s, t) on an edge (local refinement)."""
        ts = self.tspline().insert([(float(s), float(t))])
        if not isinstance(ts, GeneralTSpline):  # a .tsm model keeps its records, not the index-space properties
            for name, value in _properties(ts).items():
                self.set_property(name, value, preview=False)
        set_tspline(self.obj, ts)
        ok = self.preview()
        self.fill()
        return ok

    def on_insert(self):
        k = self.edge.currentIndex()
        if not 0 <= k < len(self.edges):
            self.show_status(tr("pick an edge first"))
            return
        a, b = self.edges[k]
        st = self.tspline().anchor_values()
        f = self.fraction.value()
        s, t = st[a] * (1 - f) + st[b] * f
        try:
            self.insert_at(s, t)
        except Exception as exc:
            self.show_status(message_of(exc))

    def on_export(self):
        _, _, QtWidgets = compat.qt()
        path, _ = QtWidgets.QFileDialog.getSaveFileName(self.form, tr("Export T-mesh"), "", "cagd-tmesh (*.json)")
        if path:
            export_json(self.obj, path)

    def hide_dragger(self):
        try:
            vp = getattr(getattr(self.obj, "ViewObject", None), "Proxy", None)
        except ReferenceError:  # Cancel after create: the aborted transaction removed the object
            return
        if vp is not None and hasattr(vp, "hide_dragger"):
            vp.hide_dragger()

    def reject(self):
        self.hide_dragger()  # before the abort may delete the object
        return super().reject()

    def close(self):
        self.hide_dragger()
        super().close()


def _properties(ts):
    import FreeCAD
    return {"Degree": [int(d) for d in ts.degree], "KnotsS": [float(x) for x in ts.knots_s],
            "KnotsT": [float(x) for x in ts.knots_t], "Anchors": [int(x) for x in ts.anchors.ravel()],
            "Edges": [int(x) for x in ts.edges.ravel()],
            "Points": [FreeCAD.Vector(*map(float, p)) for p in ts.control_points],
            "Weights": [float(w) for w in ts.weights]}

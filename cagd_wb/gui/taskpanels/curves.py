"""Task panels of the curve features: control points in a table (Bézier, B-spline), comb scale and density."""
from cagd_wb import compat
from cagd_wb.gui.taskpanels.base import TransactionPanel, form_layout, link_text, status_label, table, tr

COLUMNS = ("X", "Y", "Z", "Weight")


class ControlPointsPanel(TransactionPanel):
    """Control points editable in a table, live preview; a B-spline also gets its degree."""

    TITLE = "Control points"

    def build_form(self):
        QtCore, _, QtWidgets = compat.qt()
        self.ICON = getattr(self.obj.Proxy, "ICON", self.ICON)
        self.links = list(self.obj.Vertices)
        form = QtWidgets.QWidget()
        layout = QtWidgets.QVBoxLayout(form)
        layout.addWidget(QtWidgets.QLabel(tr("Control points of") + f" <b>{self.obj.Label}</b>"))
        self.follow = QtWidgets.QCheckBox(tr("Follow the linked vertices"))
        self.follow.setToolTip(tr("While checked, the control points are the positions of the selected "
                                   "vertices; editing a point in the table unlinks them."))
        self.follow.setChecked(bool(self.links))
        self.follow.setEnabled(bool(self.links))
        self.follow.toggled.connect(self.on_follow)
        layout.addWidget(self.follow)
        self.table = table(COLUMNS, 180)
        self.table.horizontalHeader().setSectionResizeMode(QtWidgets.QHeaderView.Stretch)
        layout.addWidget(self.table)
        buttons = QtWidgets.QHBoxLayout()
        self.add_button = QtWidgets.QPushButton(tr("Add point"))
        self.remove_button = QtWidgets.QPushButton(tr("Remove point"))
        self.add_button.clicked.connect(self.on_add)
        self.remove_button.clicked.connect(self.on_remove)
        buttons.addWidget(self.add_button)
        buttons.addWidget(self.remove_button)
        layout.addLayout(buttons)
        self.degree = None
        if "Degree" in self.obj.PropertiesList:
            row = QtWidgets.QHBoxLayout()
            row.addWidget(QtWidgets.QLabel(tr("Degree")))
            self.degree = QtWidgets.QSpinBox()
            self.degree.setRange(1, 25)
            self.degree.setValue(int(self.obj.Degree))
            self.degree.valueChanged.connect(self.on_degree)
            row.addWidget(self.degree)
            layout.addLayout(row)
        self.status = status_label()
        layout.addWidget(self.status)
        self.fill_table()
        self.table.cellChanged.connect(self.on_cell)
        return form

    # --- table <-> object ------------------------------------------------------------------------
    def fill_table(self):
        QtCore, _, QtWidgets = compat.qt()
        pts = list(self.obj.Points)
        weights = list(self.obj.Weights) if len(self.obj.Weights) == len(pts) else [1.0] * len(pts)
        blocked = self.table.blockSignals(True)
        self.table.setRowCount(len(pts))
        linked = self.follow.isChecked()
        for i, (p, w) in enumerate(zip(pts, weights)):
            for j, value in enumerate((p.x, p.y, p.z, w)):
                item = QtWidgets.QTableWidgetItem(f"{value:.6g}")
                if linked and j < 3:
                    item.setFlags(item.flags() & ~QtCore.Qt.ItemIsEditable)
                self.table.setItem(i, j, item)
        self.table.blockSignals(blocked)
        self.remove_button.setEnabled(not linked and len(pts) > 2)
        self.add_button.setEnabled(not linked)

    def table_values(self):
        """``(points, weights)`` read from the table; raises ValueError naming a cell that is not a number."""
        import FreeCAD
        pts, weights = [], []
        for i in range(self.table.rowCount()):
            row = []
            for j in range(len(COLUMNS)):
                item = self.table.item(i, j)
                text = item.text() if item is not None else "1" if j == 3 else "0"
                try:
                    row.append(float(text))
                except ValueError:
                    raise ValueError(f"row {i + 1}, {COLUMNS[j]}: {text!r} is not a number") from None
            pts.append(FreeCAD.Vector(*row[:3]))
            weights.append(row[3])
        return pts, weights

    def apply_table(self):
        try:
            pts, weights = self.table_values()
        except ValueError as exc:
            self.show_status(str(exc))
            return
        if self.obj.Vertices:
            self.set_property("Vertices", [], preview=False)
        self.set_property("Points", pts, preview=False)
        rational = any(w != 1.0 for w in weights)
        if rational or len(self.obj.Weights):
            self.set_property("Weights", weights if rational else [], preview=False)
        self.preview()

    def on_cell(self, row, column):
        self.apply_table()

    def on_follow(self, checked):
        if checked:
            self.set_property("Vertices", self.links)
        else:
            self.set_property("Vertices", [])
        self.fill_table()

    def on_add(self):
        import FreeCAD
        pts = list(self.obj.Points)
        row = self.table.currentRow()
        i = row if 0 <= row < len(pts) - 1 else len(pts) - 2
        new = (pts[i] + pts[i + 1]) * 0.5
        pts.insert(i + 1, FreeCAD.Vector(new))
        weights = list(self.obj.Weights)
        if len(weights) == len(pts) - 1:
            weights.insert(i + 1, 1.0)
            self.set_property("Weights", weights, preview=False)
        self.set_property("Points", pts)
        self.fill_table()

    def on_remove(self):
        pts = list(self.obj.Points)
        row = self.table.currentRow()
        if len(pts) <= 2:
            return
        i = row if 0 <= row < len(pts) else len(pts) - 1
        del pts[i]
        weights = list(self.obj.Weights)
        if len(weights) == len(pts) + 1:
            del weights[i]
            self.set_property("Weights", weights, preview=False)
        self.set_property("Points", pts)
        self.fill_table()

    def on_degree(self, value):
        self.set_property("Degree", int(value))


class CombPanel(TransactionPanel):
    """Scale and density of a curvature comb, live preview."""

    TITLE = "Curvature comb"
    ICON = "CAGD_CurvatureComb"

    def build_form(self):
        form, layout = form_layout()
        self.text_row(layout, "Edge", link_text(self.obj.Edge, "(no edge)"))
        # Scale >= 0 (execute refuses a negative one); 0: automatic
        self.scale = self.float_row(layout, "Scale", 0.0, 1e9, 4,
                                    "tooth length per unit curvature (>= 0; 0: automatic)")
        self.density = self.int_row(layout, "Density", 2, 5000, "number of teeth")
        self.status = status_label()
        layout.addRow(self.status)
        return form

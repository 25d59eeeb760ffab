"""Task panel of ``CAGD::FFD``: lattice degrees and the lattice points in a table (live preview); the point of
the current row carries a dragger in the 3D view (drop it and the shape follows). OK is one undoable
transaction, Cancel restores the lattice."""
from cagd_wb import compat
from cagd_wb.gui.taskpanels.base import TransactionPanel, spin_box, table, tr

COLUMNS = ("i", "j", "k", "X", "Y", "Z")


class FFDPanel(TransactionPanel):
    TITLE = "FFD lattice"
    ICON = "CAGD_FFD"

    def build_form(self):
        _, _, QtWidgets = compat.qt()
        o = self.obj
        form = QtWidgets.QWidget()
        layout = QtWidgets.QVBoxLayout(form)
        src = o.Source.Label if o.Source is not None else tr("(nothing)")
        layout.addWidget(QtWidgets.QLabel(tr("Deforms") + f" <b>{src}</b>"))
        row = QtWidgets.QHBoxLayout()
        self.degrees = []
        for name, axis in (("DegreeU", "X"), ("DegreeV", "Y"), ("DegreeW", "Z")):
            box = spin_box(1, 6, None, int(getattr(o, name)), tr("lattice degree along") + " " + axis)
            box.valueChanged.connect(lambda v, n=name: self.on_degree(n, int(v)))
            row.addWidget(QtWidgets.QLabel(name[-1]))
            row.addWidget(box)
            self.degrees.append(box)
        layout.addLayout(row)
        self.table = table(COLUMNS, 220)
        self.table.horizontalHeader().setSectionResizeMode(QtWidgets.QHeaderView.Stretch)
        layout.addWidget(self.table)
        hint = QtWidgets.QLabel(tr("Edit a point, or drag the dragger on the current row's point."))
        hint.setWordWrap(True)
        layout.addWidget(hint)
        inner = QtWidgets.QFormLayout()
        layout.addLayout(inner)
        self.add_info_rows(inner)
        self.fill_table()
        self.table.cellChanged.connect(self.on_cell)
        self.table.currentCellChanged.connect(lambda r, c, pr, pc: self.attach_dragger(r))
        self.show_info()
        return form

    def view_provider(self):
        vobj = getattr(self.obj, "ViewObject", None)
        return getattr(vobj, "Proxy", None)

    def fill_table(self):
        QtCore, _, QtWidgets = compat.qt()
        o = self.obj
        m, n = int(o.DegreeV), int(o.DegreeW)
        pts = list(o.LatticePoints)
        blocked = self.table.blockSignals(True)
        self.table.setRowCount(len(pts))
        for r, p in enumerate(pts):
            i, rest = divmod(r, (m + 1) * (n + 1))
            j, k = divmod(rest, n + 1)
            for c, value in enumerate((i, j, k)):
                item = QtWidgets.QTableWidgetItem(str(value))
                item.setFlags(item.flags() & ~QtCore.Qt.ItemIsEditable)
                self.table.setItem(r, c, item)
            for c, value in enumerate((p.x, p.y, p.z)):
                self.table.setItem(r, 3 + c, QtWidgets.QTableWidgetItem(f"{value:.6g}"))
        self.table.blockSignals(blocked)

    def table_points(self):
        import FreeCAD
        pts = []
        for r in range(self.table.rowCount()):
            xyz = []
            for c in range(3, 6):
                text = self.table.item(r, c).text()
                try:
                    xyz.append(float(text))
                except ValueError:
                    raise ValueError(f"row {r + 1}, {COLUMNS[c]}: {text!r} is not a number") from None
            pts.append(FreeCAD.Vector(*xyz))
        return pts

    def on_cell(self, row, column):
        try:
            pts = self.table_points()
        except ValueError as exc:
            self.show_status(str(exc))
            return
        self.on_change("LatticePoints", pts)
        self.attach_dragger(self.table.currentRow())

    def on_degree(self, name, value):
        self.set_property(name, value, preview=False)
        self.set_property("LatticePoints", [], preview=True)  # the new degrees' undisplaced lattice
        self.changed["LatticePoints"] = list(self.obj.LatticePoints)
        self.fill_table()
        self.show_info()

    def attach_dragger(self, row):
        vp = self.view_provider()
        if vp is None or not hasattr(vp, "show_dragger") or row is None or row < 0:
            return None
        return vp.show_dragger(int(row), self.on_drop)

    def on_drop(self, index, xyz):
        """A dragged lattice point was dropped at ``xyz``: store it (live preview) and refresh the table."""
        import FreeCAD
        pts = list(self.obj.LatticePoints)
        if not 0 <= index < len(pts):
            return
        pts[index] = FreeCAD.Vector(*map(float, xyz))
        self.on_change("LatticePoints", pts)
        self.fill_table()

    def info_text(self):
        o = self.obj
        return (f"{o.DeformedFaces} {tr('faces')}, {o.DeformedEdges} {tr('free edges')} "
                f"{tr('deformed exactly')}; {tr('face degrees')} {o.Degrees or '-'}")

    def reject(self):
        """Cancel; a lattice created by the command also gives its source back its visibility (a view property,
        which the document's transaction does not restore)."""
        source = self.obj.Source if self.creating and self.alive() else None
        done = super().reject()
        if source is not None and getattr(source, "ViewObject", None) is not None:
            source.ViewObject.Visibility = True
        return done

    def close(self):
        if self.alive():
            vp = self.view_provider()
            if vp is not None and hasattr(vp, "hide_dragger"):
                vp.hide_dragger()
        super().close()

"""Task panel of ``CAGD::Intersect``: the method and end contacts; a table of every point with both
parameters and its tangency flag; OCC's intersectCC count and deviation. Every change previews at once."""
from cagd_wb import compat
from cagd_wb.gui.taskpanels import TransactionPanel

COLUMNS = ("Edge A", "Parameter A", "Edge B", "Parameter B", "Kind")


def _tr(text):
    return compat.translate("CAGD", text)


class IntersectPanel(TransactionPanel):
    TITLE = "Intersection"
    ICON = "CAGD_Intersect"

    def build_form(self):
        _, _, QtWidgets = compat.qt()
        form = QtWidgets.QWidget()
        layout = QtWidgets.QFormLayout(form)
        names = []
        for obj, subs in self.obj.Source:
            names.append(f"{obj.Label} {', '.join(s for s in subs if s)}".strip())
        source = QtWidgets.QLabel("; ".join(names) or _tr("(nothing)"))
        source.setWordWrap(True)
        layout.addRow(_tr("Source"), source)
        self.method = QtWidgets.QComboBox()
        methods = list(self.obj.getEnumerationsOfProperty("Method"))
        self.method.addItems(methods)
        self.method.setCurrentIndex(methods.index(self.obj.Method))
        self.method.setToolTip(_tr("clip: Bézier clipping (§7.7); subdivision (§7.5); interval (§7.6); "
                                   "implicit: implicitization (§7.4, degree <= 5)"))
        self.method.currentIndexChanged.connect(lambda i: self.on_change("Method", methods[i]))
        layout.addRow(_tr("Method"), self.method)
        self.ends = QtWidgets.QCheckBox(_tr("Report points where edges only meet at their ends"))
        self.ends.setChecked(bool(self.obj.EndContacts))
        self.ends.toggled.connect(lambda b: self.on_change("EndContacts", bool(b)))
        layout.addRow(self.ends)
        self.table = QtWidgets.QTableWidget(0, len(COLUMNS))
        self.table.setHorizontalHeaderLabels([_tr(c) for c in COLUMNS])
        view = QtWidgets.QAbstractItemView
        # PySide6 keeps the scoped name; older shims only the flat one.
        triggers = getattr(getattr(view, "EditTrigger", None), "NoEditTriggers", None)
        self.table.setEditTriggers(triggers if triggers is not None else view.NoEditTriggers)
        self.table.setMinimumHeight(160)
        layout.addRow(self.table)
        self.add_info_rows(layout)
        self.show_info()
        return form

    def rows(self):
        o = self.obj
        kinds = [_tr("tangent") if t else _tr("crossing") for t in o.Tangent]
        return list(zip(o.EdgeA, [f"{s:.12g}" for s in o.ParameterA], o.EdgeB,
                        [f"{t:.12g}" for t in o.ParameterB], kinds))

    def show_info(self):
        if not hasattr(self, "table"):
            return
        _, _, QtWidgets = compat.qt()
        rows = self.rows()
        self.table.setRowCount(len(rows))
        for r, row in enumerate(rows):
            for c, text in enumerate(row):
                self.table.setItem(r, c, QtWidgets.QTableWidgetItem(str(text)))
        self.table.resizeColumnsToContents()
        o = self.obj
        text = (f"{_tr('Points')}: {o.Count}    {_tr('Tangencies')}: {o.Tangencies}\n"
                f"{_tr('OCC intersectCC points')}: {o.CountOCC} ({_tr('a tangency counts twice there')})    "
                f"{_tr('largest distance to ours')}: {o.DeviationOCC:.3g} mm")
        if o.Overlaps:
            text += f"\n{_tr('Coincident')}: " + "; ".join(o.Overlaps)
        self.info.setText(text)

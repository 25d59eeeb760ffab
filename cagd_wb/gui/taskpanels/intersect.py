"""Task panel of ``CAGD::Intersect``: the method and end contacts; a summary line ("0 intersections", ...); a
table of every point with both parameters, its kind (crossing, or tangent with its contact order) and a mark
for shared vertices; OCC's intersectCC count and deviation. Every change previews at once."""
from cagd_wb import compat
from cagd_wb.gui.taskpanels import TransactionPanel

COLUMNS = ("Edge A", "Parameter A", "Edge B", "Parameter B", "Kind")


def _tr(text):
    return compat.translate("CAGD", text)


def kind_text(contact, shared):
    """``crossing``, ``tangent, contact order k``, with ``, shared vertex`` where the point is a vertex of both
    edges (exact)."""
    text = _tr("crossing") if contact <= 0 else f"{_tr('tangent, contact order')} {contact}"
    return text + (f", {_tr('shared vertex')}" if shared else "")


def rows_of(o):
    """Table rows ``(edge A, parameter A, edge B, parameter B, kind)`` of an intersection object (older
    documents without Contact/SharedVertex show tangent as order 1 until they recompute)."""
    n = len(o.EdgeA)
    contact = list(getattr(o, "Contact", []) or [])
    shared = list(getattr(o, "SharedVertex", []) or [])
    if len(contact) != n:
        contact = [1 if t else 0 for t in o.Tangent]
    if len(shared) != n:
        shared = [False] * n
    kinds = [kind_text(k, sv) for k, sv in zip(contact, shared)]
    return list(zip(o.EdgeA, [f"{s:.17g}" for s in o.ParameterA], o.EdgeB,
                    [f"{t:.17g}" for t in o.ParameterB], kinds))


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
        return rows_of(self.obj)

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
        status = getattr(o, "Status", "") or f"{o.Count} {_tr('intersections')}"
        text = (f"{status}\n{_tr('Points')}: {o.Count}    {_tr('Tangencies')}: {o.Tangencies}\n"
                f"{_tr('OCC intersectCC points')}: {o.CountOCC} ({_tr('a tangency counts twice there')})    "
                f"{_tr('largest distance to ours')}: {o.DeviationOCC:.3g} mm")
        if o.Overlaps:
            text += f"\n{_tr('Coincident')}: " + "; ".join(o.Overlaps)
        self.info.setText(text)

"""Task panel of ``CAGD::Intersect``: the method and end contacts; a summary line ("0 intersections", ...); a
table of every point with both parameters, its kind (crossing, or tangent with its contact order) and a mark
for shared vertices; OCC's intersectCC count and deviation. Every change previews at once."""
from cagd_wb import compat
from cagd_wb.gui.taskpanels.base import TransactionPanel, link_text, read_only_table, tr

COLUMNS = ("Edge A", "Parameter A", "Edge B", "Parameter B", "Kind")


def kind_text(contact, shared):
    """``crossing``, ``tangent, contact order k``, with ``, shared vertex`` where the point is a vertex of both
    edges (exact)."""
    text = tr("crossing") if contact <= 0 else f"{tr('tangent, contact order')} {contact}"
    return text + (f", {tr('shared vertex')}" if shared else "")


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

    def add_rows(self, layout):
        self.text_row(layout, "Source", link_text(self.obj.Source))
        self.method = self.choice_row(layout, "Method", "clip: Bézier clipping (§7.7); subdivision (§7.5); "
                                      "interval (§7.6); implicit: implicitization (§7.4, degree <= 5)")
        self.ends = self.check_row(layout, "EndContacts", "Report points where edges only meet at their ends")
        self.table = read_only_table(COLUMNS, 160)
        layout.addRow(self.table)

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
        status = getattr(o, "Status", "") or f"{o.Count} {tr('intersections')}"
        text = (f"{status}\n{tr('Points')}: {o.Count}    {tr('Tangencies')}: {o.Tangencies}\n"
                f"{tr('OCC intersectCC points')}: {o.CountOCC} ({tr('a tangency counts twice there')})    "
                f"{tr('largest distance to ours')}: {o.DeviationOCC:.3g} mm")
        if o.Overlaps:
            text += f"\n{tr('Coincident')}: " + "; ".join(o.Overlaps)
        self.info.setText(text)

"""The task-panel base: edit an object with a live preview; OK is one undoable transaction, Cancel undoes all.

:class:`TransactionPanel` is the base. A panel edits ``obj`` through :meth:`set_property` (which previews at
once by recomputing); OK echoes the final values with ``Gui.doCommand`` (so the edit replays as a macro) and
commits; Cancel aborts the transaction, which restores every property (and removes an object created by the
command that opened the panel: the command opens the transaction before it creates the object and passes
``creating=True``).

The form rows that bind a widget to a property (``float_row``, ``int_row``, ``choice_row``, ``check_row`` of
:class:`TransactionPanel`) read the property's value and preview every change; ``text_row`` shows a label.
:func:`tr` translates a panel's texts (context "CAGD"); the module's functions build the usual widgets.
"""
import cagd_wb
from cagd_wb import compat
from cagd_wb.features.base import message_of
from cagd_wb.gui import commands


def tr(text):
    """``text`` translated in the workbench's context "CAGD"."""
    return compat.translate("CAGD", text)


def link_text(links, empty="(nothing)"):
    """The labels of a link value, ``obj`` or ``(obj, [subs])`` or a list of those: ``"Sketch Edge1, Edge2"``;
    ``tr(empty)`` when there is none."""
    if links and not isinstance(links, list):
        links = [links]
    names = []
    for link in links or []:
        obj, subs = (link, []) if not isinstance(link, tuple) else (link[0], link[1])
        if obj is not None:
            subs = [subs] if isinstance(subs, str) else subs
            names.append(f"{obj.Label} {', '.join(s for s in subs if s)}".strip())
    return "; ".join(names) or tr(empty)


def status_label():
    """The red status line a panel shows when its recompute fails (hidden while empty)."""
    _, _, QtWidgets = compat.qt()
    label = QtWidgets.QLabel("")
    label.setStyleSheet("color: #c00000")
    label.setWordWrap(True)
    label.setVisible(False)
    return label


def table(columns, min_height):
    """A ``QTableWidget`` with the translated ``columns`` as its header."""
    _, _, QtWidgets = compat.qt()
    widget = QtWidgets.QTableWidget(0, len(columns))
    widget.setHorizontalHeaderLabels([tr(c) for c in columns])
    widget.setMinimumHeight(min_height)
    return widget


def read_only_table(columns, min_height):
    """A :func:`table` whose cells cannot be edited."""
    _, _, QtWidgets = compat.qt()
    widget = table(columns, min_height)
    view = QtWidgets.QAbstractItemView
    # PySide6 keeps the scoped name; older shims only the flat one.
    triggers = getattr(getattr(view, "EditTrigger", None), "NoEditTriggers", None)
    widget.setEditTriggers(triggers if triggers is not None else view.NoEditTriggers)
    return widget


def form_layout():
    """``(widget, QFormLayout)``: the usual body of a panel."""
    _, _, QtWidgets = compat.qt()
    form = QtWidgets.QWidget()
    return form, QtWidgets.QFormLayout(form)


def spin_box(lo, hi, decimals, value, tooltip):
    """A ``QDoubleSpinBox`` (``decimals`` is None: a ``QSpinBox``) with range, value and tooltip."""
    _, _, QtWidgets = compat.qt()
    box = QtWidgets.QSpinBox() if decimals is None else QtWidgets.QDoubleSpinBox()
    if decimals is not None:
        box.setDecimals(decimals)
    box.setRange(lo, hi)
    box.setValue(value)
    box.setToolTip(tooltip)
    return box


def value_expr(value):
    """Python source for a property value (vectors, links, numbers, lists of them) in echoed code."""
    import FreeCAD
    if isinstance(value, FreeCAD.Vector):
        return f"App.Vector({value.x!r}, {value.y!r}, {value.z!r})"
    if hasattr(value, "Document") and hasattr(value, "Name"):  # a document object
        return f"App.getDocument({value.Document.Name!r}).getObject({value.Name!r})"
    if isinstance(value, tuple):
        inner = ", ".join(value_expr(v) for v in value)
        return f"({inner},)" if len(value) == 1 else f"({inner})"
    if isinstance(value, list):
        return "[" + ", ".join(value_expr(v) for v in value) + "]"
    return repr(value)


class TransactionPanel:
    """Base of the workbench's task panels (``form`` is the widget; FreeCAD calls accept/reject)."""

    TITLE = "CAGD"
    ICON = "CAGD_Workbench"

    def __init__(self, obj, creating=False, in_edit=False):
        self.obj = obj
        self.doc = obj.Document
        self.creating = creating
        self.in_edit = in_edit
        self.changed = {}
        self.closed = False
        if not creating:
            self.doc.openTransaction(f"Edit {obj.Label}")
        self.form = self.build_form()
        _, QtGui, _ = compat.qt()
        self.form.setWindowTitle(tr(self.TITLE))
        self.form.setWindowIcon(QtGui.QIcon(cagd_wb.icon(self.ICON)))

    # --- subclass interface -------------------------------------------------------------------------
    def build_form(self):
        """The usual form: :meth:`add_rows`, then the info and status rows. Panels with another layout
        override this."""
        form, layout = form_layout()
        self.add_rows(layout)
        self.add_info_rows(layout)
        self.show_info()
        return form

    def add_rows(self, layout):
        """Add the panel's rows to the QFormLayout ``layout``."""
        raise NotImplementedError

    def set_property(self, name, value, preview=True):
        """Set ``obj.<name> = value`` now (preview) and remember it for the macro echoed at OK."""
        setattr(self.obj, name, value)
        self.changed[name] = value
        if preview:
            self.preview()

    def preview(self):
        """Recompute so the 3D view shows the edit; a failure shows in the panel, the last shape stays."""
        self.doc.recompute()
        failed = "Invalid" in self.obj.State or "Error" in self.obj.State
        self.show_status(self.failure_text() if failed else "")
        return not failed

    def failure_text(self):
        status = getattr(self.obj, "getStatusString", None)
        text = status() if status else "recompute failed"
        return f"Not valid: {text}"

    def add_info_rows(self, layout):
        """Append the panel's two message rows to a QFormLayout: ``info`` (figures of the result, from
        :meth:`info_text`) and ``status`` (red, shown only when the recompute fails)."""
        _, _, QtWidgets = compat.qt()
        self.info = QtWidgets.QLabel("")
        self.info.setWordWrap(True)
        layout.addRow(self.info)
        self.status = status_label()
        layout.addRow(self.status)

    # --- rows bound to a property (each change previews) ---------------------------------------------
    def text_row(self, layout, label, text):
        """A read-only row: ``tr(label)`` and a word-wrapped ``text``; returns the text's QLabel."""
        _, _, QtWidgets = compat.qt()
        shown = QtWidgets.QLabel(text)
        shown.setWordWrap(True)
        layout.addRow(tr(label), shown)
        return shown

    def float_row(self, layout, name, lo, hi, decimals, tooltip, label=None):
        """A spin box for float property ``name``, in a row labelled ``label`` (default: the name)."""
        box = spin_box(lo, hi, decimals, float(getattr(self.obj, name)), tr(tooltip))
        box.valueChanged.connect(lambda v: self.on_change(name, float(v)))
        layout.addRow(tr(label or name), box)
        return box

    def int_row(self, layout, name, lo, hi, tooltip, label=None):
        """A spin box for integer property ``name`` (its value clamped to ``lo..hi``)."""
        box = spin_box(lo, hi, None, min(max(lo, int(getattr(self.obj, name))), hi), tr(tooltip))
        box.valueChanged.connect(lambda v: self.on_change(name, int(v)))
        layout.addRow(tr(label or name), box)
        return box

    def choice_row(self, layout, name, tooltip, label=None):
        """A combo box of enumeration property ``name``'s choices."""
        _, _, QtWidgets = compat.qt()
        box = QtWidgets.QComboBox()
        choices = list(self.obj.getEnumerationsOfProperty(name))
        box.addItems(choices)
        box.setCurrentIndex(choices.index(getattr(self.obj, name)))
        box.setToolTip(tr(tooltip))
        box.currentIndexChanged.connect(lambda i: self.on_change(name, choices[i]))
        layout.addRow(tr(label or name), box)
        return box

    def check_row(self, layout, name, text, tooltip=None):
        """A check box for boolean property ``name``, a whole row."""
        _, _, QtWidgets = compat.qt()
        box = QtWidgets.QCheckBox(tr(text))
        box.setChecked(bool(getattr(self.obj, name)))
        if tooltip:
            box.setToolTip(tr(tooltip))
        box.toggled.connect(lambda b: self.on_change(name, bool(b)))
        layout.addRow(box)
        return box

    def on_change(self, name, value):
        """A widget changed property ``name``: set it (with preview) and refresh the info row."""
        self.set_property(name, value)
        self.show_info()

    def info_text(self):
        return ""

    def show_info(self):
        if hasattr(self, "info"):
            self.info.setText(self.info_text())

    def show_status(self, text):
        label = getattr(self, "status", None)
        if label is not None:
            label.setText(text)
            label.setVisible(bool(text))

    # --- FreeCAD's task dialog interface ------------------------------------------------------------
    def accept(self):
        if self.closed:
            return True
        if not self.preview():
            commands.tell_user(f"{self.obj.Label}: {self.failure_text()}; fix it or press Cancel", "error")
            return False
        try:
            for name, value in self.changed.items():
                commands.echo(f"{commands.obj_expr(self.obj)}.{name} = {value_expr(value)}")
            if self.changed:
                commands.echo(f"{commands.doc_expr(self.doc)}.recompute()")
        except Exception as exc:
            commands.tell_user(f"{self.obj.Label}: {message_of(exc)}", "error")
            return False
        self.doc.commitTransaction()
        self.close()
        return True

    def reject(self):
        if self.closed:
            return True
        # Abort before leaving edit mode: FreeCAD commits the open transaction when edit mode ends.
        self.doc.abortTransaction()
        self.close()
        return True

    def alive(self):
        """False once ``obj`` is gone (Cancel of a creation deletes it before :meth:`close` runs)."""
        try:
            return self.doc.getObject(self.obj.Name) is not None
        except (ReferenceError, RuntimeError):
            return False

    def close(self):
        """Leave edit mode and close the dialog. Overrides must not touch ``self.obj`` unless :meth:`alive`."""
        import FreeCADGui as Gui
        self.closed = True
        commands.panel_closed(self)
        gdoc = Gui.getDocument(self.doc.Name) if self.doc.Name in _open_documents() else None
        if self.in_edit and gdoc is not None and gdoc.getInEdit() is not None:
            gdoc.resetEdit()  # calls the view provider's unsetEdit, which closes the dialog
        Gui.Control.closeDialog()

    def isAllowedAlterDocument(self):
        return False

    def isAllowedAlterView(self):
        return True

    def isAllowedAlterSelection(self):
        return True


def _open_documents():
    import FreeCAD
    return FreeCAD.listDocuments()

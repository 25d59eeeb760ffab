"""Task panels: edit an object with a live preview; OK is one undoable transaction, Cancel undoes everything.

:class:`TransactionPanel` is the base. A panel edits ``obj`` through :meth:`set_property` (which previews at
once by recomputing); OK echoes the final values with ``Gui.doCommand`` (so the edit replays as a macro) and
commits; Cancel aborts the transaction, which restores every property (and removes an object created by the
command that opened the panel: the command opens the transaction before it creates the object and passes
``creating=True``).
"""
from cagd_wb import compat
from cagd_wb.features.base import message_of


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
        import cagd_wb
        _, QtGui, _ = compat.qt()
        self.form.setWindowTitle(compat.translate("CAGD", self.TITLE))
        self.form.setWindowIcon(QtGui.QIcon(cagd_wb.icon(self.ICON)))

    # --- subclass interface -------------------------------------------------------------------------
    def build_form(self):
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
        self.status = QtWidgets.QLabel("")
        self.status.setStyleSheet("color: #c00000")
        self.status.setWordWrap(True)
        self.status.setVisible(False)
        layout.addRow(self.status)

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
        from cagd_wb.gui import commands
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
        from cagd_wb.gui import commands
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

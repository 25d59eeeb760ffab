"""Command discovery and the shared command base. There is no central list of commands.

Every module ``cagd_wb/gui/cmd_<name>.py`` declares its own commands::

    from cagd_wb.compat import QT_TRANSLATE_NOOP
    from cagd_wb.gui.commands import CreateCommand

    TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD curves")        # toolbar the commands go in
    MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"),               # menu path (a list for a submenu)
            QT_TRANSLATE_NOOP("Workbench", "Curves")]
    ORDER = 10                                                      # modules are laid out by ORDER, then name

    class BezierCurveCommand(CreateCommand):
        NAME = "CAGD_BezierCurve"                                  # also the icon, resources/icons/<NAME>.svg
        MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_BezierCurve", "Bézier curve")
        TOOLTIP = QT_TRANSLATE_NOOP("CAGD_BezierCurve", "Select vertices in order: ...")

        MODULE, MAKE, TITLE = "cagd_wb.features.curves", "make_bezier", "Bézier curve"   # what it echoes

        def arguments(self, doc):          # the call's arguments; raise SelectionError("select ...") when wrong
            ...

        @classmethod
        def prepare_test(cls, doc):        # for tests/gui: build inputs in doc and select them
            ...

    COMMANDS = [BezierCurveCommand]                                 # the module's commands, in toolbar order

A command that echoes a ``make_*`` call (every command of the workbench does) subclasses :class:`CreateCommand`
and says which in one line, ``MODULE, MAKE, TITLE = ...``, and with what ``arguments(doc)``.

``InitGui.py`` calls :func:`register_all`, then :func:`toolbars` and :func:`menus`. The GUI test runs every
command of every discovered module after its ``prepare_test``; a command that opens a task panel registers it
with :func:`show_panel`, so the test (and any script) can reach it through :func:`active_panel`.

Commands hold no state. Document changes go through :func:`echo` (``Gui.doCommand``: they show in the Python
console and replay as macros) inside a transaction (:func:`transaction`), so one undo removes them.
"""
import contextlib
import importlib
import pkgutil

from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import CagdError, SelectionError
from cagd_wb.features.base import message_of, report

_registered = set()
_active_panel = [None]


def modules():
    """Every ``cagd_wb.gui.cmd_*`` module, imported, ordered by ``ORDER`` then name."""
    import cagd_wb.gui as pkg
    found = []
    for info in pkgutil.iter_modules(pkg.__path__):
        if info.name.startswith("cmd_"):
            found.append(importlib.import_module(f"{pkg.__name__}.{info.name}"))
    return sorted(found, key=lambda m: (getattr(m, "ORDER", 100), m.__name__))


def command_classes():
    """``[(module, command_class)]`` over every discovered module."""
    return [(m, c) for m in modules() for c in getattr(m, "COMMANDS", [])]


def register_all():
    """``Gui.addCommand`` every discovered command (once); returns the names."""
    import FreeCADGui as Gui
    names = []
    for _, cls in command_classes():
        if cls.NAME not in _registered:
            Gui.addCommand(cls.NAME, cls())
            _registered.add(cls.NAME)
        names.append(cls.NAME)
    return names


def _grouped(attr, default):
    groups = {}
    order = []
    for m in modules():
        key = getattr(m, attr, default)
        key = tuple(key) if isinstance(key, (list, tuple)) else (key,)
        if key not in groups:
            groups[key] = []
            order.append(key)
        groups[key].extend(c.NAME for c in getattr(m, "COMMANDS", []))
    return [(k, groups[k]) for k in order if groups[k]]


def toolbars():
    """``[(toolbar_name, [command names])]``; modules naming the same toolbar share it."""
    return [(k[0], names) for k, names in _grouped("TOOLBAR", QT_TRANSLATE_NOOP("Workbench", "CAGD"))]


def menus():
    """``[(menu path list, [command names])]`` for ``Workbench.appendMenu``."""
    return [(list(k), names) for k, names in _grouped("MENU", QT_TRANSLATE_NOOP("Workbench", "&CAGD"))]


# --- running commands ----------------------------------------------------------------------------
def echo(code):
    """Run ``code`` through ``Gui.doCommand``: shown in the Python console, recorded in macros."""
    import FreeCADGui as Gui
    Gui.doCommand(code)


def doc_expr(doc):
    """The Python expression that names ``doc`` in echoed code."""
    return f"App.getDocument({doc.Name!r})"


def obj_expr(obj):
    return f"{doc_expr(obj.Document)}.getObject({obj.Name!r})"


def link_expr(obj, subs):
    """The expression of a link ``(obj, subs)`` (``subs`` a name or a list of names)."""
    return f"({obj_expr(obj)}, {subs!r})"


def links_expr(links):
    """The expression of a list of links ``[(obj, subs)]``."""
    return "[" + ", ".join(link_expr(o, s) for o, s in links) + "]"


def group_by_object(picked):
    """``[(obj, [subs])]`` of picked ``(obj, sub)`` pairs, in pick order (an empty sub adds no name)."""
    groups, order = {}, []
    for obj, sub in picked:
        if obj.Name not in groups:
            groups[obj.Name] = (obj, [])
            order.append(obj.Name)
        if sub:
            groups[obj.Name][1].append(sub)
    return [groups[n] for n in order]


def has_elements(obj, kind):
    """True when ``obj`` has a non-null shape with some ``kind`` (``"Faces"``, ``"Edges"``, ``"Vertexes"``)."""
    shape = getattr(obj, "Shape", None)
    return shape is not None and not shape.isNull() and bool(getattr(shape, kind))


def grouped_selection(prefix, kind, what, empty=None):
    """``[(obj, [subs])]``: picked sub-elements starting with ``prefix`` grouped by object, or whole objects
    that have ``kind`` (``"Faces"``, ``"Edges"``); raises SelectionError naming ``what`` to select (``empty``:
    the message for an empty selection, ``"select <what>"`` by default)."""
    picked = complete_selection()
    if not picked:
        raise SelectionError(empty or f"select {what}")
    noun = prefix.lower()
    article = "an" if noun[0] in "aeiou" else "a"
    for obj, sub in picked:
        if sub and not sub.startswith(prefix):
            raise SelectionError(f"{obj.Label}.{sub} is not {article} {noun}; select {what}")
        if not sub and not has_elements(obj, kind):
            raise SelectionError(f"{obj.Label} has no {kind.lower()}; select {what}")
    return group_by_object(picked)


def select(doc, *items):
    """Recompute ``doc`` and select ``items`` in order: objects, or ``(obj, sub)`` pairs (test set-up)."""
    import FreeCADGui as Gui
    doc.recompute()
    Gui.Selection.clearSelection()
    for item in items:
        obj, sub = item if isinstance(item, tuple) else (item, "")
        Gui.Selection.addSelection(doc.Name, obj.Name, sub)


@contextlib.contextmanager
def transaction(doc, title):
    """``doc.openTransaction(title)``; commit on success, abort (leaving ``doc`` as it was) on any exception."""
    doc.openTransaction(title)
    try:
        yield
    except BaseException:
        doc.abortTransaction()
        raise
    doc.commitTransaction()


def create_in_transaction(doc, title, module, code, edit=True):
    """Echo ``import module`` and ``code`` (a make_* call, or a list of lines) in a new transaction, recompute.

    Nothing created, or a failed recompute, aborts the transaction (the document is as it was) and raises
    CagdError with the object's message. With ``edit`` the first new object's task panel opens inside the
    still-open transaction (OK commits it, Cancel removes every new object); otherwise it is committed.
    Returns the new objects.
    """
    from cagd_wb.errors import CagdError
    before = {o.Name for o in doc.Objects}
    doc.openTransaction(title)
    try:
        echo(f"import {module}")
        for line in ([code] if isinstance(code, str) else code):
            echo(line)
        echo(f"{doc_expr(doc)}.recompute()")
        created = new_objects(doc, before)
        if not created:
            raise CagdError(f"{title}: nothing was created")
        failed = failed_objects(created)
        if failed:
            raise CagdError(f"{failed[0].Label}: {failed[0].getStatusString()}")
    except Exception:
        doc.abortTransaction()
        raise
    if edit:
        created[0].ViewObject.Proxy.edit_new(created[0].ViewObject)
    else:
        doc.commitTransaction()
    return created


def new_objects(doc, before):
    """Objects of ``doc`` whose names are not in the set ``before``, in document order."""
    return [o for o in doc.Objects if o.Name not in before]


def failed_objects(objs):
    """The objects (of ``objs``) that recompute marked as failed."""
    return [o for o in objs if "Invalid" in o.State or "Error" in o.State]


def show_panel(panel):
    """Open ``panel`` in the task view and remember it for :func:`active_panel`."""
    import FreeCADGui as Gui
    Gui.Control.showDialog(panel)
    _active_panel[0] = panel
    return panel


def panel_closed(panel):
    """Called by a panel when it closes."""
    if _active_panel[0] is panel:
        _active_panel[0] = None


def active_panel():
    """The workbench's task panel that is open now, or ``None``."""
    import FreeCADGui as Gui
    if _active_panel[0] is not None and not Gui.Control.activeDialog():
        _active_panel[0] = None
    return _active_panel[0]


def tell_user(text, kind="warning"):
    """A message in the Report view and the status bar (a modal box would block scripts and tests)."""
    report(kind, text)
    try:
        import FreeCADGui as Gui
        window = Gui.getMainWindow()
    except (ImportError, AttributeError, RuntimeError):  # console mode: the Report line above is enough
        return
    if window is not None:
        window.statusBar().showMessage(text, 10000)


class BaseCommand:
    """A FreeCAD command; subclasses set ``NAME``, ``ICON``, ``MENU_TEXT``, ``TOOLTIP`` and implement ``run``."""

    NAME = None
    ICON = None  # resources/icons/<ICON>.svg; None: the icon named like the command
    MENU_TEXT = ""
    TOOLTIP = ""
    ACCEL = None
    NEEDS_DOCUMENT = True

    def GetResources(self):
        import cagd_wb
        res = {"MenuText": self.MENU_TEXT, "ToolTip": self.TOOLTIP, "Pixmap": cagd_wb.icon(self.ICON or self.NAME)}
        if self.ACCEL:
            res["Accel"] = self.ACCEL
        return res

    def IsActive(self):
        if not self.NEEDS_DOCUMENT:
            return True
        import FreeCAD
        return FreeCAD.ActiveDocument is not None

    def Activated(self):
        import FreeCAD
        import FreeCADGui as Gui
        doc = FreeCAD.ActiveDocument
        if self.NEEDS_DOCUMENT and doc is None:
            tell_user(f"{self.NAME}: open or create a document first")
            return
        if Gui.Control.activeDialog():
            tell_user(f"{self.NAME}: close the open task panel first (OK or Cancel)")
            return
        try:
            self.run(doc)
        except SelectionError as exc:
            tell_user(f"{self.NAME}: {exc}")
        except CagdError as exc:
            tell_user(f"{self.NAME}: {message_of(exc)}", "error")

    def run(self, doc):
        raise NotImplementedError

    @classmethod
    def prepare_test(cls, doc):
        """Build in ``doc`` what the command needs and select it (GUI tests call this before the command)."""


class CreateCommand(BaseCommand):
    """A command that echoes ``MODULE.MAKE(doc, <arguments>)`` in a new transaction named ``TITLE``, recomputes
    and, with ``EDIT``, opens the new object's task panel (OK commits, Cancel removes it).

    Every command of the workbench makes its objects with one ``make_*`` function and says which in one line,
    ``MODULE, MAKE, TITLE = ...``. Most only implement :meth:`arguments`; one that echoes several calls or asks
    the user first overrides :meth:`run` and builds its code with :meth:`call` and :meth:`create`.
    """

    MODULE = None  # e.g. "cagd_wb.features.curves"
    MAKE = None    # e.g. "make_bezier"
    TITLE = None   # the transaction's name (the undo menu shows it)
    EDIT = True

    def arguments(self, doc):
        """The call's arguments after the document, as source; reads the selection (SelectionError when wrong)."""
        raise NotImplementedError

    def call(self, doc, arguments=""):
        """The source of ``MODULE.MAKE(doc, arguments)`` (no arguments: the document alone)."""
        return f"{self.MODULE}.{self.MAKE}({doc_expr(doc)}{', ' if arguments else ''}{arguments})"

    def create(self, doc, code):
        """:func:`create_in_transaction` of ``code`` (one line or a list) with this command's title and module."""
        return create_in_transaction(doc, self.TITLE, self.MODULE, code, edit=self.EDIT)

    def run(self, doc):
        return self.create(doc, self.call(doc, self.arguments(doc)))[0]

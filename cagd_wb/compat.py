"""FreeCAD and Qt differences, found by probing features (never by comparing version strings).

Everything here is lazy: importing this module imports neither FreeCAD nor Qt, so the App side and
plain-Python tools can use it too.
"""
import time

from cagd_wb.core.progress import Progress


def QT_TRANSLATE_NOOP(context, text):  # noqa: N802 (the name translation tools scan for)
    """Mark ``text`` for translation in ``context`` and return it unchanged (Qt's lupdate finds it by name)."""
    return text


def translate(context, text):
    """``QCoreApplication.translate`` when Qt is up; ``text`` itself otherwise."""
    try:
        from PySide import QtCore
    except ImportError:
        return text
    return QtCore.QCoreApplication.translate(context, text)


# --- Qt ------------------------------------------------------------------------------------------
def qt():
    """``(QtCore, QtGui, QtWidgets)`` through FreeCAD's PySide shim.

    On FreeCAD 0.20 (PySide2) the widgets live in ``QtGui`` as well as ``QtWidgets``; on 1.x (PySide6) the
    shim's ``QtGui`` re-exports them. Either way ``QtWidgets`` is the module that has ``QTableWidget``.
    """
    from PySide import QtCore, QtGui
    try:
        from PySide import QtWidgets
    except ImportError:  # an old shim without QtWidgets: the widgets are in QtGui
        QtWidgets = QtGui
    if not hasattr(QtWidgets, "QTableWidget"):
        QtWidgets = QtGui
    return QtCore, QtGui, QtWidgets


# --- FreeCAD ------------------------------------------------------------------------------------
def complete_selection():
    """The selection in pick order, one ``(object, subelement)`` pair per picked item.

    ``Gui.Selection.getCompleteSelection()`` keeps pick order (one entry per sub-element) where it exists;
    ``getSelectionEx()`` groups by object and is the fallback.
    """
    import FreeCADGui as Gui
    out = []
    getter = getattr(Gui.Selection, "getCompleteSelection", None)
    if getter is not None:
        try:
            items = getter()
        except TypeError:
            items = getter(0)
        for s in items:
            obj = getattr(s, "Object", None)
            if obj is None:  # very old FreeCAD returned the objects themselves
                out.append((s, ""))
                continue
            subs = getattr(s, "SubElementNames", ()) or ("",)
            out.extend((obj, sub) for sub in subs)
        return out
    for s in Gui.Selection.getSelectionEx():
        subs = s.SubElementNames or ("",)
        out.extend((s.Object, sub) for sub in subs)
    return out


def marker_index(style="CIRCLE_FILLED", size=9):
    """A ``SoMarkerSet.markerIndex`` for the marker style and pixel size (FreeCAD's own marker table)."""
    import FreeCADGui as Gui
    getter = getattr(Gui, "getMarkerIndex", None)
    if getter is not None:
        return getter(style, size)
    from pivy import coin
    return getattr(coin.SoMarkerSet, f"{style}_{size}_{size}", coin.SoMarkerSet.CIRCLE_FILLED_9_9)


# --- progress -------------------------------------------------------------------------------------
class FreeCADProgress(Progress):
    """FreeCAD's progress bar for a computation that lasts (the :class:`cagd_wb.core.progress.Progress` protocol).

    Nothing shows during the first ``delay`` seconds: most recomputes end sooner. Then ``Base.ProgressIndicator``
    runs (FreeCAD's progress bar in the status bar, with the console's percentage in ``freecadcmd``), where
    Esc cancels: its ``next(True)`` raises ``Base.FreeCADAbort``, and the step after it raises CancelledError.
    Where the indicator is missing the GUI's status bar shows ``<label>: <n> %`` (no cancel there); without a
    GUI nothing shows.
    """

    SCALE = 100  # the indicator's steps: per cent

    def __init__(self, label, delay=1.0, clock=time.monotonic):
        self.label = label
        self.delay = float(delay)
        self.clock = clock
        self.started = clock()
        self.indicator = None
        self.status_bar = None
        self.position = 0
        self.cancelled = False

    def is_cancelled(self):
        return self.cancelled

    def report(self, done, total):
        if self.indicator is None and self.status_bar is None:
            if self.clock() - self.started < self.delay:
                return
            self.open()
        target = int(self.SCALE * min(1.0, done / total)) if total else self.position + 1
        if self.indicator is not None:
            self.advance(max(1, target - self.position))
        elif self.status_bar is not None:
            self.status_bar.showMessage(f"{self.label}: {min(target, self.SCALE)} %")
            self.position = target

    def open(self):
        import FreeCAD
        make = getattr(getattr(FreeCAD, "Base", None), "ProgressIndicator", None)
        if make is not None:
            self.indicator = make()
            self.indicator.start(self.label, self.SCALE)
            return
        if getattr(FreeCAD, "GuiUp", False):
            import FreeCADGui as Gui
            window = Gui.getMainWindow()
            self.status_bar = window.statusBar() if window is not None else None

    def advance(self, count):
        """``count`` steps of the indicator, each a chance for the user to cancel."""
        import FreeCAD
        abort = getattr(FreeCAD.Base, "FreeCADAbort", RuntimeError)
        try:
            for _ in range(min(count, self.SCALE)):
                self.indicator.next(True)
        except abort:
            self.cancelled = True
        self.position += count

    def finish(self):
        if self.indicator is not None:
            self.indicator.stop()
            self.indicator = None
        if self.status_bar is not None:
            self.status_bar.clearMessage()
            self.status_bar = None

"""FreeCAD and Qt differences, found by probing features (never by comparing version strings).

Everything here is lazy: importing this module imports neither FreeCAD nor Qt, so the App side and
plain-Python tools can use it too.
"""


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


def exec_dialog(dialog):
    """``exec()`` (PySide6) or ``exec_()`` (PySide2)."""
    run = getattr(dialog, "exec", None) or getattr(dialog, "exec_")
    return run()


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


def save_image(view, path, width, height, background="White"):
    """Render the 3D view offscreen into ``path`` (``saveImage``; a window grab shows the 3D area blank)."""
    view.saveImage(path, int(width), int(height), background)

"""Runs inside the FreeCAD GUI (``python -m cagd_wb demo --out DIR`` starts it through :mod:`.launch`).

Creates a document, calls every ``demo_*(doc)`` function of the modules of :mod:`cagd_wb.samples` (one module a
capability, in name order; :func:`demo_entries`), recomputes, saves
``demo.FCStd`` into ``$CAGD_DEMO_OUT`` and renders one ``<module>_<entry>.png`` per entry (the other objects
hidden, the view fitted; top view for flat results, isometric otherwise) and ``overview.png``, a contact sheet
of those renders. Prints a summary; exits non-zero if any entry raised or left an
object that failed to recompute.
"""
import importlib
import os
import pkgutil
import traceback

import FreeCAD
import FreeCADGui as Gui

import cagd_wb.samples as samples
from cagd_wb.gui import launch

WIDTH, HEIGHT = 1200, 800


def _flat(objs):
    """True when every shape of ``objs`` lies in a plane z = const (then the top view shows it best)."""
    zs = [o.Shape.BoundBox.ZLength for o in objs if hasattr(o, "Shape") and not o.Shape.isNull()]
    return bool(zs) and max(zs) < 1e-9


def render(path, objs):
    view = Gui.activeDocument().activeView()
    if _flat(objs):
        view.viewTop()
    else:
        view.viewIsometric()
    view.fitAll()
    Gui.updateGui()
    view.saveImage(path, WIDTH, HEIGHT, "White")
    return os.path.exists(path) and os.path.getsize(path) > 0


def contact_sheet(path, tiles, columns=2, scale=0.5):
    """``overview.png``: the per-entry renders side by side with their names (every entry's demo sits near
    the origin, so one render of everything would pile them up)."""
    from cagd_wb import compat
    QtCore, QtGui, _ = compat.qt()
    w, h, caption = int(WIDTH * scale), int(HEIGHT * scale), 28
    rows = (len(tiles) + columns - 1) // columns
    sheet = QtGui.QImage(columns * w, rows * (h + caption), QtGui.QImage.Format_RGB32)
    sheet.fill(QtGui.QColor("white"))
    painter = QtGui.QPainter(sheet)
    font = painter.font()
    font.setPixelSize(18)
    painter.setFont(font)
    for i, (name, file) in enumerate(tiles):
        x, y = (i % columns) * w, (i // columns) * (h + caption)
        painter.drawText(QtCore.QRect(x, y, w, caption), QtCore.Qt.AlignCenter, name)
        painter.drawImage(QtCore.QRect(x, y + caption, w, h), QtGui.QImage(file))
        painter.setPen(QtGui.QColor("#c0c0c0"))
        painter.drawRect(x, y, w - 1, h + caption - 1)
        painter.setPen(QtGui.QColor("black"))
    painter.end()
    return sheet.save(path)


def demo_entries():
    """``[(module_name, function_name, function)]``: every ``demo_*`` function defined in a module of
    :mod:`cagd_wb.samples`, sorted by module, then name."""
    out = []
    for info in sorted(pkgutil.iter_modules(samples.__path__), key=lambda m: m.name):
        mod = importlib.import_module(f"{samples.__name__}.{info.name}")
        for name in sorted(vars(mod)):
            fn = getattr(mod, name)
            if name.startswith("demo_") and callable(fn) and getattr(fn, "__module__", None) == mod.__name__:
                out.append((info.name, name, fn))
    return out


def main():
    out = os.path.abspath(os.environ.get("CAGD_DEMO_OUT", "demo"))
    os.makedirs(out, exist_ok=True)
    Gui.activateWorkbench("CagdWorkbench")
    doc = FreeCAD.newDocument("CAGD_demo")
    groups, rows = [], []
    for mod, name, fn in demo_entries():
        before = {o.Name for o in doc.Objects}
        row = {"entry": f"{mod}.{name}", "objects": 0, "failed": [], "error": None, "image": None}
        try:
            fn(doc)
            doc.recompute()
        except Exception as exc:  # one broken entry must not hide the others
            traceback.print_exc()
            row["error"] = f"{type(exc).__name__}: {exc}"
        created = [o for o in doc.Objects if o.Name not in before]
        row["objects"] = len(created)
        row["failed"] = [f"{o.Label}: {o.getStatusString()}" for o in created
                         if "Invalid" in o.State or "Error" in o.State]
        groups.append((row, created))
        rows.append(row)
    doc.recompute()
    Gui.Selection.clearSelection()
    path = os.path.join(out, "demo.FCStd")
    doc.saveAs(path)
    images = []
    shown = {o.Name: o.ViewObject.Visibility for o in doc.Objects}
    for row, created in groups:
        if not created:
            continue
        names = {o.Name for o in created}
        for o in doc.Objects:
            o.ViewObject.Visibility = shown[o.Name] and o.Name in names
        image = row["entry"].replace(".", "_") + ".png"
        if render(os.path.join(out, image), created):
            row["image"] = image
            images.append(image)
    for o in doc.Objects:
        o.ViewObject.Visibility = shown[o.Name]
    tiles = [(r["entry"], os.path.join(out, r["image"])) for r in rows if r["image"]]
    if tiles and contact_sheet(os.path.join(out, "overview.png"), tiles):
        images.insert(0, "overview.png")
    bad = [r for r in rows if r["error"] or r["failed"]]
    print(f"{'demo entry':<40} {'objects':>7}  result")
    for r in rows:
        result = "ok" if not (r["error"] or r["failed"]) else "FAIL " + (r["error"] or "; ".join(r["failed"]))
        print(f"{r['entry']:<40} {r['objects']:>7}  {result}")
    print(f"saved {path}; images: {', '.join(images)}")
    return {"exit_code": 1 if bad or not rows else 0, "entries": rows, "images": images, "document": path}


launch.run_in_gui(main)

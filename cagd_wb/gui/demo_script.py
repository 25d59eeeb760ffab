"""Runs inside the FreeCAD GUI (``python -m cagd_wb demo --out DIR`` starts it through :mod:`.launch`).

Creates a document, calls every ``demo_*(doc)`` entry of :mod:`cagd_wb.checks`, recomputes, saves
``demo.FCStd`` into ``$CAGD_DEMO_OUT`` and renders ``overview.png`` plus one ``<module>_<entry>.png`` per entry
(the other objects hidden, the view fitted). Prints a summary; exits non-zero if any entry raised or left an
object that failed to recompute.
"""
import os
import traceback

import FreeCAD
import FreeCADGui as Gui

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


def main():
    from cagd_wb.checks import entries
    out = os.path.abspath(os.environ.get("CAGD_DEMO_OUT", "demo"))
    os.makedirs(out, exist_ok=True)
    Gui.activateWorkbench("CagdWorkbench")
    doc = FreeCAD.newDocument("CAGD_demo")
    groups, rows = [], []
    for mod, name, fn in entries("demo_"):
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
    if render(os.path.join(out, "overview.png"), doc.Objects):
        images.append("overview.png")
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
    bad = [r for r in rows if r["error"] or r["failed"]]
    print(f"{'demo entry':<40} {'objects':>7}  result")
    for r in rows:
        result = "ok" if not (r["error"] or r["failed"]) else "FAIL " + (r["error"] or "; ".join(r["failed"]))
        print(f"{r['entry']:<40} {r['objects']:>7}  {result}")
    print(f"saved {path}; images: {', '.join(images)}")
    return {"exit_code": 1 if bad or not rows else 0, "entries": rows, "images": images, "document": path}


launch.run_in_gui(main)

"""GUI script of tests/gui/test_workbench.py: runs inside FreeCAD (one start for everything below).

1. the workbench activates; its toolbars and menus hold every discovered command
2. every command of every ``cagd_wb/gui/cmd_*.py`` runs on a document its ``prepare_test`` made; OK in the
   task panel commits one undoable transaction; the new objects recompute without error
3. Cancel in the task panel of a new object, and of an edit opened by double-click, leaves the document as it was;
   the table edit previews live; OK of an edit is one undo step
4. the echoed commands replay (a macro) to the same object
5. moving a linked vertex moves the curve and redraws the comb
6. undo/redo of a creation
7. bad input: nothing selected, a degenerate selection, an impossible degree: the message reaches the Report view
   and the document is unchanged (the feature keeps its last good shape); self-links (a comb on its own edge, a
   curve whose Vertices point at itself) are refused with one Report line naming the property
8. save, close, reopen, recompute: the same objects, proxies restored from JSON (no pickles), schema migrated
9. screenshots into $CAGD_SCREENSHOTS (docs/images): workbench.png and taskpanel.png
"""
import base64
import json
import os
import re
import tempfile
import zipfile

import FreeCAD
import FreeCADGui as Gui

from cagd_wb.gui import launch, testing

checks = testing.Checks()
guard = None  # testing.ModalGuard, started in main()


OUT = testing.screenshot_folder()


def lengths(doc):
    return {o.Name: o.Shape.Length for o in doc.Objects if hasattr(o, "Shape") and not o.Shape.isNull()}


def check_workbench():
    from cagd_wb import compat
    from cagd_wb.gui import commands
    with checks.step("workbench"):
        Gui.activateWorkbench("CagdWorkbench")
        checks.expect("activates", Gui.activeWorkbench().name() == "CagdWorkbench", Gui.activeWorkbench().name())
        names = [c.NAME for _, c in commands.command_classes()]
        known = Gui.listCommands()
        checks.expect("every discovered command is registered", all(n in known for n in names),
                      [n for n in names if n not in known])
        _, _, QtWidgets = compat.qt()
        bars = {b.windowTitle(): b for b in Gui.getMainWindow().findChildren(QtWidgets.QToolBar)}
        for title, cmds in commands.toolbars():
            bar = bars.get(title)
            checks.expect(f"toolbar {title!r} is shown", bar is not None and bar.isVisible(), sorted(bars))
            if bar is not None:
                held = [a.objectName() for a in bar.actions()]
                checks.expect(f"toolbar {title!r} holds its commands", all(n in held for n in cmds),
                              f"{held} vs {cmds}")
        menu_titles = [a.text() for a in Gui.getMainWindow().menuBar().actions()]
        checks.expect("CAGD menu", "&CAGD" in menu_titles or "CAGD" in menu_titles, menu_titles)
        return names


def run_command(doc, cls):
    """prepare_test, run, OK; returns the new objects."""
    from cagd_wb.gui import commands
    cls.prepare_test(doc)
    before = {o.Name for o in doc.Objects}
    undo = doc.UndoCount
    Gui.runCommand(cls.NAME)
    testing.settle()
    modal = guard.take()
    checks.expect("no modal dialog (prepare_test must make it unnecessary)", not modal, modal)
    panel = commands.active_panel()
    if panel is not None:
        checks.expect("accept returns True", panel.accept() is True)
        testing.settle()
    elif Gui.Control.activeDialog():
        checks.expect("the task dialog is registered with commands.show_panel", False)
        Gui.Control.closeDialog()
    created = commands.new_objects(doc, before)
    doc.recompute()
    checks.expect("creates objects", len(created) >= 1, [o.Name for o in created])
    checks.expect("new objects are valid", not commands.failed_objects(created),
                  [(o.Label, o.getStatusString()) for o in commands.failed_objects(created)])
    checks.expect("one undo step", doc.UndoCount == undo + 1, f"{undo} -> {doc.UndoCount} {doc.UndoNames[:3]}")
    checks.expect("task panel closed", not Gui.Control.activeDialog())
    return created


def check_commands(doc):
    from cagd_wb.gui import commands
    made = {}
    for module, cls in commands.command_classes():
        with checks.step(f"{cls.NAME}"):
            made[cls.NAME] = run_command(doc, cls)
    return made


def check_cancel_and_edit(doc, made):
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_curves import BezierCurveCommand
    with checks.step("cancel a new object"):
        BezierCurveCommand.prepare_test(doc)
        before, undo = testing.snapshot(doc), doc.UndoCount
        Gui.runCommand(BezierCurveCommand.NAME)
        panel = commands.active_panel()
        checks.expect("panel opened", panel is not None)
        panel.table.item(1, 1).setText("77")  # a live edit that Cancel must undo as well
        panel.reject()
        testing.settle()
        checks.expect("document as it was", not testing.diff(before, testing.snapshot(doc)),
                      testing.diff(before, testing.snapshot(doc))[:5])
        checks.expect("no undo step", doc.UndoCount == undo, f"{undo} -> {doc.UndoCount}")
        checks.expect("panel closed", not Gui.Control.activeDialog())
    bez = made.get("CAGD_BezierCurve", [None])[0]
    if bez is None:
        return
    with checks.step("edit by double-click, live preview, Cancel"):
        before, undo = testing.snapshot(doc), doc.UndoCount
        length = bez.Shape.Length
        checks.expect("double-click handled", bez.ViewObject.Proxy.doubleClicked(bez.ViewObject) is True)
        panel = commands.active_panel()
        checks.expect("panel opened in edit mode", panel is not None and not panel.creating)
        checks.expect("table shows the control points", panel.table.rowCount() == len(bez.Points))
        panel.table.item(1, 1).setText("60")
        testing.settle()
        checks.expect("live preview moves the curve", abs(bez.Shape.Length - length) > 1e-6,
                      f"{length} -> {bez.Shape.Length}")
        checks.expect("editing a point unlinks the vertices", len(bez.Vertices) == 0)
        checks.expect("control polygon follows", abs(bez.ViewObject.Proxy.coords.point.getValues()[1][1] - 60) < 1e-9)
        panel.reject()
        testing.settle()
        checks.expect("document as it was", not testing.diff(before, testing.snapshot(doc)),
                      testing.diff(before, testing.snapshot(doc))[:5])
        checks.expect("no undo step", doc.UndoCount == undo)
        checks.expect("edit mode left", Gui.ActiveDocument.getInEdit() is None)
    with checks.step("edit by double-click, OK, undo"):
        before, undo = testing.snapshot(doc), doc.UndoCount
        bez.ViewObject.Proxy.doubleClicked(bez.ViewObject)
        panel = commands.active_panel()
        panel.table.item(2, 0).setText("30")
        checks.expect("accept", panel.accept() is True)
        testing.settle()
        checks.expect("one undo step", doc.UndoCount == undo + 1, f"{undo} -> {doc.UndoCount}")
        checks.expect("point stored", abs(bez.Points[2].x - 30) < 1e-12, bez.Points[2])
        doc.undo()
        doc.recompute()
        checks.expect("undo restores", not testing.diff(before, testing.snapshot(doc)),
                      testing.diff(before, testing.snapshot(doc))[:5])


def check_macro_replay(doc):
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_curves import BSplineCurveCommand
    with checks.step("macro replay"):
        recorded = []
        original = commands.echo

        def recording(code):
            recorded.append(code)
            original(code)

        commands.echo = recording
        try:
            created = run_command(doc, BSplineCurveCommand)
        finally:
            commands.echo = original
        checks.expect("commands were echoed", any("make_bspline" in c for c in recorded), recorded)
        obj = created[0]
        name, points, degree = obj.Name, [tuple(p) for p in obj.Points], obj.Degree
        doc.undo()
        checks.expect("undo removed it", doc.getObject(name) is None)
        before = {o.Name for o in doc.Objects}
        namespace = {"App": FreeCAD, "Gui": Gui, "FreeCAD": FreeCAD, "FreeCADGui": Gui}
        for code in recorded:
            exec(code, namespace)
        again = commands.new_objects(doc, before)
        checks.expect("replay recreates it", len(again) == 1 and [tuple(p) for p in again[0].Points] == points
                      and again[0].Degree == degree, [o.Name for o in again])
        for o in again:
            doc.removeObject(o.Name)


def check_links(doc, made):
    with checks.step("linked vertices drive the curve and the comb"):
        spline = made.get("CAGD_BSplineCurve", [None])[0]
        linked = sum(len(subs) for _, subs in spline.Vertices) if spline is not None else 0
        checks.expect("B-spline links vertices", linked >= 2, spline.Vertices if spline is not None else None)
        from cagd_wb.features import curves
        comb = curves.make_comb(doc, (spline, "Edge1"))
        doc.recompute()
        sketch = spline.Vertices[0][0]
        vp = comb.ViewObject.Proxy
        tips_before = vp.coords.point.getValues()[-1]
        box = comb.Shape.BoundBox
        # move the sketch: every linked vertex moves with it
        sketch.Placement.Base = FreeCAD.Vector(0, 0, 10)
        doc.recompute()
        checks.expect("curve follows the vertices", abs(spline.Points[0].z - 10) < 1e-9, spline.Points[0])
        checks.expect("comb recomputed", abs(comb.Shape.BoundBox.ZMin - box.ZMin - 10) < 1e-9,
                      (box.ZMin, comb.Shape.BoundBox.ZMin))
        checks.expect("comb redrawn", abs(vp.coords.point.getValues()[-1][2] - tips_before[2] - 10) < 1e-9)
        sketch.Placement.Base = FreeCAD.Vector(0, 0, 0)
        doc.recompute()


def check_undo_redo(doc, made):
    with checks.step("undo/redo of a creation"):
        comb = made.get("CAGD_CurvatureComb", [None])[0]
        name = comb.Name
        # undo everything back to before the comb's creation, then redo it
        steps = 0
        while doc.getObject(name) is not None and doc.UndoCount:
            doc.undo()
            steps += 1
        checks.expect("undo removes the comb", doc.getObject(name) is None, steps)
        for _ in range(steps):
            doc.redo()
        doc.recompute()
        back = doc.getObject(name)
        checks.expect("redo restores it",
                      back is not None and "Invalid" not in back.State and len(back.Shape.Edges) > 0)
        checks.expect("restored proxy is ours", back is not None and type(back.Proxy).__name__ == "CurvatureCombProxy")


def nothing_selected(doc, cls):
    """With nothing selected a command either says what to select (and changes nothing), or opens what it
    creates without a selection (a task panel, a file dialog): then Cancel must leave the document as it was."""
    from cagd_wb.gui import commands
    Gui.Selection.clearSelection()
    before, undo = testing.snapshot(doc), doc.UndoCount
    seen = len(testing.report_text())
    Gui.runCommand(cls.NAME)
    testing.settle()
    modal = guard.take()
    panel = commands.active_panel()
    if panel is not None:
        panel.reject()
        testing.settle()
    elif Gui.Control.activeDialog():
        Gui.Control.closeDialog()
    said = testing.report_text()[seen:]
    told = f"{cls.NAME}: " in said and "select" in said
    checks.expect(f"{cls.NAME} with nothing selected says what to select, or opens a panel/dialog",
                  told or panel is not None or bool(modal), said[-300:])
    changes = testing.diff(before, testing.snapshot(doc))
    checks.expect(f"{cls.NAME} with nothing selected (and Cancel) changes nothing",
                  not changes and doc.UndoCount == undo and not Gui.Control.activeDialog(), changes[:5])


def check_bad_input(doc):
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_curves import BezierCurveCommand
    for _, cls in commands.command_classes():
        with checks.step(f"bad input / {cls.NAME}"):
            nothing_selected(doc, cls)
    with checks.step("bad input"):
        # the same vertex twice: a degenerate curve, refused with the kernel's message
        pts = [o for o in doc.Objects if o.TypeId == "Part::Vertex"]
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, pts[0].Name, "Vertex1")
        Gui.Selection.addSelection(doc.Name, pts[0].Name, "Vertex1")
        if len(FreeCAD.Gui.Selection.getCompleteSelection()) < 2:  # the selection refuses duplicates
            p = doc.addObject("Part::Vertex", "Duplicate")
            p.X, p.Y, p.Z = pts[0].X, pts[0].Y, pts[0].Z
            doc.recompute()
            Gui.Selection.addSelection(doc.Name, p.Name, "Vertex1")
        before, undo = testing.snapshot(doc), doc.UndoCount
        message = checks.provoke("all 2 control points coincide")
        Gui.runCommand(BezierCurveCommand.NAME)
        testing.settle()
        text = testing.report_text()
        checks.expect("degenerate selection reported", message in text, text[-300:])
        checks.expect("degenerate selection changes nothing",
                      not testing.diff(before, testing.snapshot(doc)) and doc.UndoCount == undo
                      and not Gui.Control.activeDialog(), testing.diff(before, testing.snapshot(doc))[:5])
        # an impossible degree on an existing B-spline: failed mark, message, last good shape kept
        spline = next(o for o in doc.Objects if getattr(getattr(o, "Proxy", None), "TYPE", "") == "CAGD::BSplineCurve")
        length = spline.Shape.Length
        message = checks.provoke("degree 12 needs at least 13 control points")
        spline.Degree = 12
        doc.recompute()
        text = testing.report_text()
        checks.expect("impossible degree marks the object", "Invalid" in spline.State, spline.State)
        checks.expect("its message reaches the Report view", message in text, text[-300:])
        checks.expect("the last good shape stays", abs(spline.Shape.Length - length) < 1e-12)
        spline.Degree = 3
        doc.recompute()
        checks.expect("fixing it recovers", "Invalid" not in spline.State)
    check_self_links(doc)


def _ours(doc, proxy_type):
    return [o for o in doc.Objects if getattr(getattr(o, "Proxy", None), "TYPE", "") == proxy_type]


def check_self_links(doc):
    """A link to the object itself: refused with one Report line that names the property, no traceback of
    the feature's inner frames in the Report view, the last good shape kept, and fixing the link recovers."""
    cases = [("CAGD::CurvatureComb", "Edge", lambda o: (o, ["Edge1"])),
             ("CAGD::BSplineCurve", "Vertices", lambda o: [(o, "Vertex1"), (o, "Vertex2")])]
    for proxy_type, prop, self_link in cases:
        with checks.step(f"self-link / {proxy_type} {prop}"):
            obj = _ours(doc, proxy_type)[0]
            good, edges, length = getattr(obj, prop), len(obj.Shape.Edges), obj.Shape.Length
            message = checks.provoke(f"{prop}: links {obj.Label} to itself; link another object")
            seen = len(testing.report_text())
            setattr(obj, prop, self_link(obj))
            doc.recompute()
            testing.settle()
            said = testing.report_text()[seen:]
            checks.expect("marked as failed", "Invalid" in obj.State, obj.State)
            checks.expect("the status names the property", obj.getStatusString() == message,
                          obj.getStatusString())
            # our line comes first; FreeCAD 1.0 closes its own record of the exception with the same words
            # ("Label: message"), 0.20 does not: the line stands once before the record, at most once after
            line = f"{obj.Label}: {message}"
            before, _, record = said.partition("Traceback")
            checks.expect("one Report line says so", before.count(line) == 1 and record.count(line) <= 1,
                          said[-600:])
            checks.expect("no inner frames in the Report view", "in build" not in said, said[-400:])
            checks.expect("the last good shape stays",
                          len(obj.Shape.Edges) == edges and obj.Shape.Length == length)
            setattr(obj, prop, good)
            doc.recompute()
            checks.expect("relinking recovers", "Invalid" not in obj.State, obj.getStatusString())


def check_save_reopen(doc):
    with checks.step("save, reopen, recompute"):
        folder = tempfile.mkdtemp(prefix="cagd-gui-")
        path = os.path.join(folder, "workbench.FCStd")
        ours = [o for o in doc.Objects if getattr(getattr(o, "Proxy", None), "TYPE", "").startswith("CAGD::")]
        ours[0].SchemaVersion = 0  # an "old" file: reopening must migrate it
        kinds = {o.Name: (type(o.Proxy).__name__, type(o.ViewObject.Proxy).__name__) for o in ours}
        before = lengths(doc)
        doc.saveAs(path)
        name = doc.Name
        FreeCAD.closeDocument(name)
        with zipfile.ZipFile(path) as z:
            for member in ("Document.xml", "GuiDocument.xml"):
                xml = z.read(member).decode()
                states = [chunk.split('"', 1)[0] for chunk in xml.split('<Python value="')[1:]]
                decoded = [json.loads(base64.b64decode(s)) for s in states]
                checks.expect(f"{member}: proxy states are JSON", len(decoded) >= len(ours) and
                              all(d is None or isinstance(d, dict) for d in decoded), decoded[:3])
        doc = FreeCAD.openDocument(path)
        doc.recompute()
        again = {o.Name: (type(getattr(o, "Proxy", None)).__name__, type(getattr(o.ViewObject, "Proxy", None)).__name__)
                 for o in doc.Objects if o.Name in kinds}
        checks.expect("same objects and proxies", again == kinds, (kinds, again))
        checks.expect("all valid after recompute", not [o.Name for o in doc.Objects if "Invalid" in o.State],
                      [(o.Name, o.getStatusString()) for o in doc.Objects if "Invalid" in o.State])
        after = lengths(doc)
        checks.expect("same geometry", all(abs(after.get(k, -1) - v) <= 1e-9 * max(1, v) for k, v in before.items()),
                      {k: (v, after.get(k)) for k, v in before.items() if abs(after.get(k, -1) - v) > 1e-9 * max(1, v)})
        checks.expect("schema migrated", all(o.SchemaVersion == o.Proxy.SCHEMA_VERSION for o in doc.Objects
                                             if o.Name in kinds))
        curve_types = ("CAGD::BezierCurve", "CAGD::BSplineCurve")
        checks.expect("control polygon rebuilt by attach()", all(
            o.ViewObject.Proxy.coords.point.getNum() == len(o.Points) for o in doc.Objects
            if o.Name in kinds and getattr(o.Proxy, "TYPE", "") in curve_types))
    with checks.step("reopen a file saved before the view providers moved"):
        check_old_module_paths(path, kinds)
        FreeCAD.setActiveDocument(doc.Name)
        Gui.setActiveDocument(doc.Name)
    return FreeCAD.ActiveDocument


NEW_MODULE = r'module="cagd_wb\.gui\.viewproviders\.([a-z_]+)"'


def old_module(match):
    """The module a view provider had before ``cagd_wb/gui/viewproviders/`` became a package."""
    name = match.group(1)
    return 'module="cagd_wb.gui.viewproviders"' if name == "curves" else f'module="cagd_wb.gui.vp_{name}"'


def check_old_module_paths(path, kinds):
    """``path`` with GuiDocument.xml naming the old modules (``cagd_wb.gui.viewproviders``, ``cagd_wb.gui.vp_*``)
    opens with the same view providers, their Coin nodes rebuilt."""
    old = path.replace(".FCStd", "-old-paths.FCStd")
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(old, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = src.read(item.filename)
            if item.filename == "GuiDocument.xml":
                text, count = re.subn(NEW_MODULE, old_module, data.decode())
                checks.expect("the file names the new modules", count >= len(kinds), count)
                data = text.encode()
            dst.writestr(item, data)
    doc = FreeCAD.openDocument(old)
    again = {o.Name: (type(getattr(o, "Proxy", None)).__name__, type(getattr(o.ViewObject, "Proxy", None)).__name__)
             for o in doc.Objects if o.Name in kinds}
    checks.expect("same view providers from the old module paths", again == kinds, (kinds, again))
    checks.expect("their Coin nodes rebuilt", all(getattr(doc.getObject(n).ViewObject.Proxy, "built", False)
                                                  for n in kinds))
    FreeCAD.closeDocument(doc.Name)


def _composite(path, size=(1400, 860)):
    """The main window with its 3D area (blank in a grab) painted from the view's own offscreen render."""
    from cagd_wb import compat
    QtCore, QtGui, QtWidgets = compat.qt()
    mw = Gui.getMainWindow()
    mw.showNormal()
    mw.resize(*size)
    for dock in mw.findChildren(QtWidgets.QDockWidget):
        if dock.objectName() in ("Python console", "Report view"):
            dock.hide()
    mw.statusBar().clearMessage()
    testing.settle(6)
    view = Gui.activeDocument().activeView()
    view.fitAll()
    testing.settle(3)
    # the 3D viewport: the largest OpenGL-backed widget inside the MDI area
    area = mw.findChild(QtWidgets.QMdiArea)
    candidates = [w for w in area.findChildren(QtWidgets.QWidget) if w.isVisible() and
                  ("GL" in w.metaObject().className() or "Quarter" in w.metaObject().className())]
    gl = max(candidates, key=lambda w: w.width() * w.height())
    shot = mw.grab()
    tmp = os.path.join(tempfile.mkdtemp(prefix="cagd-shot-"), "view.png")
    view.saveImage(tmp, gl.width(), gl.height(), "Current")
    painter = QtGui.QPainter(shot)
    painter.drawImage(gl.mapTo(mw, QtCore.QPoint(0, 0)), QtGui.QImage(tmp))
    painter.end()
    shot.save(path)
    return os.path.exists(path)


def check_screenshots(doc):
    from cagd_wb.features import curves
    from cagd_wb.gui import commands
    with checks.step("screenshots"):
        checks.extra["screenshots"] = [os.path.join(OUT, n) for n in ("workbench.png", "taskpanel.png")]
        for name in list(FreeCAD.listDocuments()):  # one document tab in the picture
            FreeCAD.closeDocument(name)
        shot = FreeCAD.newDocument("Curves")
        bez = curves.make_bezier(shot, points=[(0, 0, 0), (15, 40, 0), (45, -25, 0), (70, 30, 0), (90, 5, 0)])
        shot.recompute()
        curves.make_comb(shot, (bez, "Edge1"), density=96)
        shot.recompute()
        Gui.Selection.clearSelection()
        Gui.activeDocument().activeView().viewTop()
        checks.expect("workbench.png", _composite(os.path.join(OUT, "workbench.png")))
        bez.ViewObject.Proxy.doubleClicked(bez.ViewObject)
        testing.settle(4)
        checks.expect("taskpanel.png", _composite(os.path.join(OUT, "taskpanel.png")))
        panel = commands.active_panel()
        if panel is not None:
            panel.reject()


def main():
    global guard
    guard = testing.ModalGuard()
    check_workbench()
    # Every command adds one undo step and the checks count them: keep more than FreeCAD's default of 20
    # (App::Document reads MaxUndoSize when it is created; the test's home is thrown away afterwards).
    FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Document").SetInt("MaxUndoSize", 500)
    doc = FreeCAD.newDocument("Commands")
    made = check_commands(doc)
    check_cancel_and_edit(doc, made)
    check_macro_replay(doc)
    check_links(doc, made)
    check_undo_redo(doc, made)
    check_bad_input(doc)
    doc = check_save_reopen(doc)
    check_screenshots(doc)
    from cagd_wb.gui import commands
    return checks.results(commands=[c.NAME for _, c in commands.command_classes()])


launch.run_in_gui(main)

"""GUI script of tests/gui/test_quadmap_gui.py: the quad-map commands, view providers and screenshots.

1. CAGD_BirationalQuad from four selected vertices: weights by (21.6), pencil overlay nodes, axis markers; its
   task panel (solved weight read-only), OK commits one undo step
2. Cancel of a new quad after a previewed weight change: the document exactly as it was
3. double-click (setEdit) re-opens the quad's panel: free corner and pencil toggle preview, Cancel restores
   everything, an Isolines edit with OK is one undo step
4. CAGD_BirationalQuad from a quad face (a Part plane), and from a vertical box face (any orientation is planar)
5. CAGD_MapPoints on a sketch: parameters in the unit square, round trip, its panel previews, OK is one undo
   step; setEdit re-opens it and Cancel restores the document
4. bad input: nothing selected, three vertices: a message, the document unchanged
5. a warped image on a quad and on a quad mesh (texture node loaded)
6. save, reopen, recompute
7. screenshots into $CAGD_SCREENSHOTS (docs/images): quadmap_pencils.png, quadmap_warp.png
"""
import os
import tempfile

import FreeCAD
import FreeCADGui as Gui

from cagd_wb.gui import launch, testing

checks = testing.Checks()


def main():
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_quadmap import BirationalQuadCommand, MapPointsCommand
    from cagd_wb.gui.taskpanels.quadmap import MapPointsPanel, QuadPanel
    Gui.activateWorkbench("CagdWorkbench")
    doc = FreeCAD.newDocument("QuadMap")
    quad = None
    with checks.step("birational quad from four vertices"):
        BirationalQuadCommand.prepare_test(doc)
        before, undo = {o.Name for o in doc.Objects}, doc.UndoCount
        Gui.runCommand(BirationalQuadCommand.NAME)
        testing.settle()
        made = commands.new_objects(doc, before)
        checks.expect("one object", len(made) == 1, [o.Name for o in made])
        quad = made[0]
        checks.expect("valid", not commands.failed_objects(made), quad.getStatusString())
        checks.expect("w01 = 5/3 by (21.6)", abs(quad.Weights[2] - 5 / 3) < 1e-15, quad.Weights)
        checks.expect("kind convex", quad.Kind == "convex", quad.Kind)
        checks.expect("axis A_s = (60, 45)", (quad.AxisS - FreeCAD.Vector(60, 45, 0)).Length < 1e-9, quad.AxisS)
        checks.expect("axis A_t = (100, 0)", (quad.AxisT - FreeCAD.Vector(100, 0, 0)).Length < 1e-9, quad.AxisT)
        checks.expect("a rational Bezier face", quad.Shape.Faces and
                      quad.Shape.Faces[0].Surface.TypeId == "Part::GeomBezierSurface", quad.Shape.ShapeType)
        vp = quad.ViewObject.Proxy
        n_s = vp.families[0][0].point.getNum()
        checks.expect("pencil overlay holds the s-lines and extensions", n_s == 4 * quad.Isolines, n_s)
        checks.expect("two axis markers", vp.axis_markers.numPoints.getValue() == 2)
        checks.expect("overlay shown", vp.switch.whichChild.getValue() == 0)
        quad.ViewObject.ShowPencils = False
        checks.expect("ShowPencils toggles the overlay", vp.switch.whichChild.getValue() == -1)
        quad.ViewObject.ShowPencils = True
        panel = commands.active_panel()
        checks.expect("the command opens the quad panel", isinstance(panel, QuadPanel) and panel.creating,
                      type(panel).__name__)
        checks.expect("solved corner Q01: its weight box read-only, showing 5/3",
                      not panel.weights[2].isEnabled() and abs(panel.weights[2].value() - 5 / 3) < 1e-6
                      and all(panel.weights[i].isEnabled() for i in (0, 1, 3)), panel.weights[2].value())
        info = panel.info.text()
        checks.expect("info row: weights, kind, axis points",
                      "1.66667" in info and "convex" in info and "A_s: (60, 45, 0)" in info
                      and "A_t: (100, 0, 0)" in info, info)
        checks.expect("OK accepted", panel.accept() is True)
        testing.settle()
        checks.expect("panel closed", not Gui.Control.activeDialog())
        checks.expect("one undo step", doc.UndoCount == undo + 1, f"{undo} -> {doc.UndoCount}")
    with checks.step("cancel a new quad after a preview"):
        Gui.Selection.clearSelection()
        for i in range(4):
            Gui.Selection.addSelection(doc.Name, f"QuadCorner{i}", "Vertex1")
        before, undo = testing.snapshot(doc), doc.UndoCount
        Gui.runCommand(BirationalQuadCommand.NAME)
        testing.settle()
        panel = commands.active_panel()
        checks.expect("panel opened", isinstance(panel, QuadPanel))
        new = panel.obj
        w01 = new.Weights[2]
        panel.weights[0].setValue(2.0)
        checks.expect("w00 = 2 previews: w01 solves to twice its value",
                      new.Weights[0] == 2.0 and abs(new.Weights[2] - 2 * w01) < 1e-12, list(new.Weights))
        checks.expect("info row follows the preview", "2, 1, 3.33333" in panel.info.text(), panel.info.text())
        panel.reject()
        testing.settle()
        changes = testing.diff(before, testing.snapshot(doc))
        checks.expect("Cancel leaves the document exactly as it was", not changes, changes[:5])
        checks.expect("no undo step", doc.UndoCount == undo, f"{undo} -> {doc.UndoCount}")
        checks.expect("panel closed", not Gui.Control.activeDialog())
    with checks.step("double-click re-opens the quad panel"):
        before, undo = testing.snapshot(doc), doc.UndoCount
        checks.expect("doubleClicked handled", quad.ViewObject.Proxy.doubleClicked(quad.ViewObject) is True)
        testing.settle()
        panel = commands.active_panel()
        checks.expect("panel opened in edit mode", isinstance(panel, QuadPanel) and not panel.creating)
        weights = list(quad.Weights)
        panel.free.setCurrentIndex(panel.free.findText("Q11"))
        checks.expect("free corner Q11 previews: w11 solves, w01 = 1",
                      quad.Weights[2] == 1.0 and abs(quad.Weights[3] - weights[3]) > 1e-6
                      and not panel.weights[3].isEnabled() and panel.weights[2].isEnabled(), list(quad.Weights))
        panel.pencils.setChecked(False)
        checks.expect("the pencil toggle hides the overlay", vp.switch.whichChild.getValue() == -1)
        panel.reject()
        testing.settle()
        changes = testing.diff(before, testing.snapshot(doc))
        checks.expect("Cancel restores the document", not changes, changes[:5])
        checks.expect("Cancel restores the pencils", quad.ViewObject.ShowPencils and
                      vp.switch.whichChild.getValue() == 0)
        checks.expect("no undo step", doc.UndoCount == undo, f"{undo} -> {doc.UndoCount}")
        Gui.ActiveDocument.setEdit(quad, 0)
        testing.settle()
        panel = commands.active_panel()
        checks.expect("setEdit re-opens it", isinstance(panel, QuadPanel))
        panel.isolines.setValue(5)
        checks.expect("isolines preview", quad.Isolines == 5 and vp.families[0][0].point.getNum() == 20,
                      vp.families[0][0].point.getNum())
        checks.expect("OK accepted", panel.accept() is True)
        testing.settle()
        checks.expect("one undo step", doc.UndoCount == undo + 1, f"{undo} -> {doc.UndoCount}")
        checks.expect("panel closed", not Gui.Control.activeDialog() and not Gui.ActiveDocument.getInEdit())
    with checks.step("birational quad from a face"):
        plane = doc.addObject("Part::Plane", "QuadFace")
        plane.Length, plane.Width = 20.0, 10.0
        plane.Placement.Base = FreeCAD.Vector(-40, 0, 0)
        doc.recompute()
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, plane.Name, "Face1")
        before = {o.Name for o in doc.Objects}
        Gui.runCommand(BirationalQuadCommand.NAME)
        made = commands.new_objects(doc, before)
        checks.expect("made from the face", len(made) == 1 and made[0].Weights == [1.0] * 4,
                      [list(o.Weights) for o in made])
        checks.expect("same area", len(made) == 1 and abs(made[0].Shape.Area - 200) < 1e-9)
        panel = commands.active_panel()
        checks.expect("panel opened", isinstance(panel, QuadPanel) and panel.accept() is True)
    with checks.step("birational quad from a vertical box face"):
        box = doc.addObject("Part::Box", "QuadBox")
        box.Length, box.Width, box.Height = 30.0, 20.0, 10.0
        box.Placement.Base = FreeCAD.Vector(-40, 40, 0)
        doc.recompute()
        face = box.Shape.Face1  # the x = -40 side: normal -x, a vertical plane
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, box.Name, "Face1")
        before = {o.Name for o in doc.Objects}
        Gui.runCommand(BirationalQuadCommand.NAME)
        testing.settle()
        made = commands.new_objects(doc, before)
        checks.expect("made from the vertical face", len(made) == 1, [o.Name for o in made])
        checks.expect("valid: the face's own plane", made and not commands.failed_objects(made),
                      [o.getStatusString() for o in made])
        checks.expect("a rectangle: weights 1", len(made) == 1 and list(made[0].Weights) == [1.0] * 4,
                      [list(o.Weights) for o in made])
        checks.expect("same area as the face", len(made) == 1 and abs(made[0].Shape.Area - face.Area) < 1e-9,
                      [o.Shape.Area for o in made])
        checks.expect("in the face's plane x = -40", len(made) == 1 and
                      all(abs(v.X + 40) < 1e-9 for v in made[0].Shape.Vertexes))
        planes = [line for line in testing.report_text().splitlines() if "plane" in line and "[check]" not in line]
        checks.expect("no planarity error in the Report view", not any("not in one" in x for x in planes),
                      planes[-5:])
        panel = commands.active_panel()
        checks.expect("panel opened", isinstance(panel, QuadPanel) and panel.accept() is True)
    with checks.step("map points of a sketch"):
        MapPointsCommand.prepare_test(doc)
        before, undo = {o.Name for o in doc.Objects}, doc.UndoCount
        Gui.runCommand(MapPointsCommand.NAME)
        testing.settle()
        made = commands.new_objects(doc, before)
        checks.expect("one object", len(made) == 1, [o.Name for o in made])
        mp = made[0]
        params = [(p.x, p.y) for p in mp.Parameters]
        checks.expect("parameters inside the unit square", params and all(-1e-12 <= c <= 1 + 1e-12 for p in params
                                                                           for c in p), params[:3])
        checks.expect("round trip within 1e-12 mm", mp.RoundTrip < 1e-12, mp.RoundTrip)
        panel = commands.active_panel()
        checks.expect("the command opens the map-points panel", isinstance(panel, MapPointsPanel) and panel.creating)
        n = len(mp.Parameters)
        panel.samples.setValue(10)
        checks.expect("fewer samples preview", 0 < len(mp.Parameters) < n, f"{n} -> {len(mp.Parameters)}")
        checks.expect("info row counts them", f"Mapped points: {len(mp.Parameters)}" in panel.info.text(),
                      panel.info.text())
        checks.expect("OK accepted", panel.accept() is True)
        testing.settle()
        checks.expect("one undo step", doc.UndoCount == undo + 1, f"{undo} -> {doc.UndoCount}")
        checks.expect("samples kept", mp.Samples == 10, mp.Samples)
        before, undo = testing.snapshot(doc), doc.UndoCount
        Gui.ActiveDocument.setEdit(mp, 0)
        testing.settle()
        panel = commands.active_panel()
        checks.expect("setEdit re-opens it", isinstance(panel, MapPointsPanel) and not panel.creating)
        bb = mp.Shape.BoundBox
        panel.origin[0].setValue(500.0)
        checks.expect("moving the square previews", panel.placed.isChecked() and mp.SquarePlaced
                      and mp.Shape.BoundBox.XMax > bb.XMax + 100, mp.Shape.BoundBox)
        panel.reject()
        testing.settle()
        changes = testing.diff(before, testing.snapshot(doc))
        checks.expect("Cancel restores the document", not changes, changes[:5])
        checks.expect("no undo step", doc.UndoCount == undo, f"{undo} -> {doc.UndoCount}")
        checks.expect("panel closed", not Gui.Control.activeDialog())
    with checks.step("bad input"):
        before = testing.snapshot(doc)
        Gui.Selection.clearSelection()
        Gui.runCommand(BirationalQuadCommand.NAME)
        Gui.runCommand(MapPointsCommand.NAME)
        for i in range(3):
            Gui.Selection.addSelection(doc.Name, f"QuadCorner{i}", "Vertex1")
        Gui.runCommand(BirationalQuadCommand.NAME)
        text = testing.report_text()
        checks.expect("says what to select", "select four vertices in the order Q00, Q10, Q01, Q11" in text)
        checks.expect("says what MapPoints needs", "select one birational quad" in text)
        checks.expect("document unchanged", not testing.diff(before, testing.snapshot(doc)),
                      testing.diff(before, testing.snapshot(doc))[:5])
    warped = []
    with checks.step("warped images"):
        from cagd_wb.samples.quadmap import demo_quadmap
        before = {o.Name for o in doc.Objects}
        demo_quadmap(doc)
        doc.recompute()
        made = commands.new_objects(doc, before)
        checks.expect("demo objects valid", made and not commands.failed_objects(made),
                      [(o.Label, o.getStatusString()) for o in commands.failed_objects(made)])
        warped = [o for o in made if o.Name.startswith("DemoWarped")]
        checks.expect("two warped images", len(warped) == 2, [o.Name for o in warped])
        for o in warped:
            checks.expect(f"{o.Name} wrote its PNG", os.path.getsize(o.OutputFile) > 1000, o.OutputFile)
            checks.expect(f"{o.Name} texture node", o.ViewObject.Proxy.texture.filename.getValue() == o.OutputFile)
    with checks.step("screenshots"):
        quads = [o for o in doc.Objects if o.Name in ("DemoQuad", "DemoMapPoints", "DemoMapSketch")]
        checks.expect("quadmap_pencils.png", testing.screenshot(doc, "quadmap_pencils.png", quads, restore=True))
        targets = warped + [o for o in doc.Objects if o.Name == "DemoWarpQuad"]
        checks.expect("quadmap_warp.png", testing.screenshot(doc, "quadmap_warp.png", targets, restore=True))
    with checks.step("save and reopen"):
        path = os.path.join(tempfile.mkdtemp(), "quadmap.FCStd")
        weights = list(quad.Weights) if quad is not None else []
        name = quad.Name if quad is not None else "BirationalQuad"
        doc.saveAs(path)
        FreeCAD.closeDocument(doc.Name)
        doc = FreeCAD.openDocument(path)
        doc.recompute()
        q2 = doc.getObject(name)
        checks.expect("restored weights", q2 is not None and list(q2.Weights) == weights)
        checks.expect("proxy restored", q2 is not None and type(q2.Proxy).__name__ == "BirationalQuadProxy")
        checks.expect("overlay rebuilt on restore",
                      q2 is not None and q2.ViewObject.Proxy.axis_markers.numPoints.getValue() == 2)
        bad = [o.Label for o in doc.Objects if "Invalid" in o.State or "Error" in o.State]
        checks.expect("everything recomputes", not bad, bad)
    return checks.results()


launch.run_in_gui(main)

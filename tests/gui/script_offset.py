"""GUI script of tests/gui/test_offset_gui.py: the offset command, its task panel, view provider and screenshot.

1. CAGD_Offset on a sketch with a dented closed B-spline: one object, valid, cusps marked (Coin markers),
   proven bound within the tolerance, deviation from Part.OffsetCurve below 1e-9, one undo step
2. the task panel: changing the distance previews live; Cancel of an edit leaves the document as it was
3. an offset with its loops (Trim off) and the trimmed one; a wire (sketch square) with arc joins
4. bad input: nothing selected; a zero tolerance (the message reaches the Report view, the shape is kept)
5. save, reopen, recompute
6. screenshot into $CAGD_SCREENSHOTS (docs/images): offset_cusps.png (loops with cusps, and trimmed)
"""
import os
import tempfile

import FreeCAD
import FreeCADGui as Gui

from cagd_wb.gui import launch, testing

checks = testing.Checks()


def main():
    from cagd_wb.features import offset as fo
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_offset import OffsetCommand
    Gui.activateWorkbench("CagdWorkbench")
    doc = FreeCAD.newDocument("Offset")
    off = None
    with checks.step("offset command on a sketch"):
        OffsetCommand.prepare_test(doc)
        before, undo = {o.Name for o in doc.Objects}, doc.UndoCount
        Gui.runCommand(OffsetCommand.NAME)
        testing.settle()
        made = commands.new_objects(doc, before)
        checks.expect("one object", len(made) == 1, [o.Name for o in made])
        off = made[0]
        checks.expect("valid", not commands.failed_objects(made), off.getStatusString())
        checks.expect("cusps found", len(off.CuspPoints) == 8, len(off.CuspPoints))
        checks.expect("bound within tolerance", 0 < off.ErrorBound <= off.Tolerance, off.ErrorBound)
        checks.expect("exact offset equals Part.OffsetCurve", off.DeviationOCC < 1e-9, off.DeviationOCC)
        vp = off.ViewObject.Proxy
        checks.expect("cusp markers drawn", vp.markers.numPoints.getValue() == 8, vp.markers.numPoints.getValue())
        panel = commands.active_panel()
        checks.expect("task panel open", panel is not None)
        if panel is not None:
            panel.distance.setValue(-8.0)
            testing.settle()
            checks.expect("live preview", abs(off.Distance + 8.0) < 1e-12 and "Invalid" not in off.State,
                          off.getStatusString())
            checks.expect("panel shows the bound", "bound" in panel.info.text(), panel.info.text())
            panel.accept()
        testing.settle()
        checks.expect("one undo step", doc.UndoCount == undo + 1, doc.UndoCount - undo)
    with checks.step("cancel an edit"):
        snap = testing.snapshot(doc)
        Gui.ActiveDocument.setEdit(off, 0)
        testing.settle()
        panel = commands.active_panel()
        panel.distance.setValue(-5.0)
        testing.settle()
        panel.reject()
        testing.settle()
        checks.expect("document unchanged", not testing.diff(snap, testing.snapshot(doc)),
                      testing.diff(snap, testing.snapshot(doc)))
    sketch = doc.getObject("OffsetTestProfile")
    with checks.step("loops and trimmed, a wire with joins"):
        loops = fo.make_offset(doc, [(sketch, [])], distance=-10.0, trim=False, name="Loops")
        loops.Label = "Offset with loops"
        trimmed = fo.make_offset(doc, [(sketch, [])], distance=-10.0, trim=True, name="Trimmed")
        square = doc.addObject("Sketcher::SketchObject", "Square")
        import Part
        pts = [FreeCAD.Vector(x, y, 0) for x, y in [(50, -20), (90, -20), (90, 20), (50, 20)]]
        for a, b in zip(pts, pts[1:] + pts[:1]):
            square.addGeometry(Part.LineSegment(a, b), False)
        doc.recompute()
        wire = fo.make_offset(doc, [(square, [])], distance=4.0, join="arc", name="SquareOffset")
        doc.recompute()
        for o in (loops, trimmed, wire):
            checks.expect(f"{o.Name} valid", "Invalid" not in o.State and not o.Shape.isNull(), o.getStatusString())
        checks.expect("loops has one edge (untrimmed)", len(loops.Shape.Edges) == 1, len(loops.Shape.Edges))
        checks.expect("trimmed is shorter", trimmed.Shape.Length < loops.Shape.Length - 1,
                      (trimmed.Shape.Length, loops.Shape.Length))
        import math
        checks.expect("arc joins: perimeter + 2 pi d", abs(wire.Shape.Length - (160 + 8 * math.pi)) < 1e-4,
                      wire.Shape.Length)
        loops.ViewObject.LineColor = (0.9, 0.55, 0.0)
        loops.ViewObject.LineWidth = 1.5
        checks.expect("screenshot", testing.screenshot(doc, "offset_cusps.png", [sketch, loops, trimmed, wire]))
        for o in doc.Objects:
            o.ViewObject.Visibility = True
    with checks.step("bad input"):
        Gui.Selection.clearSelection()
        snap = testing.snapshot(doc)
        Gui.runCommand(OffsetCommand.NAME)
        testing.settle()
        checks.expect("nothing selected: message", "select edges, a wire or a sketch" in testing.report_text())
        checks.expect("nothing selected: unchanged", not testing.diff(snap, testing.snapshot(doc)))
        msg = checks.provoke("Tolerance must be > 0, got 0.0")
        shape_len = trimmed.Shape.Length
        trimmed.Tolerance = 0.0
        doc.recompute()
        testing.settle()
        checks.expect("zero tolerance: marked invalid", "Invalid" in trimmed.State or "Error" in trimmed.State,
                      trimmed.State)
        checks.expect("zero tolerance: message in Report view", msg in testing.report_text())
        checks.expect("shape kept", abs(trimmed.Shape.Length - shape_len) < 1e-9)
        trimmed.Tolerance = 1e-3
        doc.recompute()
    with checks.step("save and reopen"):
        name = off.Name if off is not None else "Offset"
        path = os.path.join(tempfile.mkdtemp(), "offset.FCStd")
        doc.saveAs(path)
        FreeCAD.closeDocument(doc.Name)
        doc2 = FreeCAD.openDocument(path)
        o = doc2.getObject(name)
        o.Distance = -9.0
        doc2.recompute()
        checks.expect("restored proxy recomputes", "Invalid" not in o.State and len(o.CuspPoints) == 8,
                      (o.State, len(o.CuspPoints)))
        checks.expect("restored view provider", hasattr(o.ViewObject.Proxy, "markers"))
    return checks.results()


launch.run_in_gui(main)

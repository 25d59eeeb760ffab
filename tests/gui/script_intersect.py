"""GUI script of tests/gui/test_intersect_gui.py: the intersection command, its panel, view provider, screenshot.

1. CAGD_Intersect on two sketch edges: one object, valid, five points, both parameters land on both edges,
   OCC's intersectCC finds the same points (count and distance), red markers drawn, one undo step
2. the task panel: its table lists the points; switching the method previews live with the same points
3. a whole sketch with a tangent line: every pair intersected, the tangency reported once (OCC: two points)
   and drawn as a diamond; moving the line in the sketch recomputes the points; end contacts
4. bad input: nothing selected; implicitization of a degree-5 edge against a cubic works, of a line against a
   degree-5 edge fails with the message in the Report view and the last points kept
5. save, reopen, recompute
6. screenshot into $CAGD_SCREENSHOTS (docs/images): intersect.png
"""
import os
import tempfile

import FreeCAD
import FreeCADGui as Gui

from cagd_wb.gui import launch, testing

checks = testing.Checks()


def on_edges(obj):
    """Largest distance between each point and both edges evaluated at its two parameters."""
    worst = 0.0
    sources = {}
    for o, subs in obj.Source:
        for i, e in enumerate(o.Shape.Edges):
            sources[f"{o.Label}.Edge{i + 1}"] = e
    for p, a, b, s, t in zip(obj.Points, obj.EdgeA, obj.EdgeB, obj.ParameterA, obj.ParameterB):
        worst = max(worst, (sources[a].valueAt(s) - p).Length, (sources[b].valueAt(t) - p).Length)
    return worst


def main():
    from cagd_wb.features import intersect as fi
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_intersect import IntersectCommand
    Gui.activateWorkbench("CagdWorkbench")
    doc = FreeCAD.newDocument("Intersect")
    obj = None
    with checks.step("intersect command on two sketch edges"):
        IntersectCommand.prepare_test(doc)
        before, undo = {o.Name for o in doc.Objects}, doc.UndoCount
        Gui.runCommand(IntersectCommand.NAME)
        testing.settle()
        made = commands.new_objects(doc, before)
        checks.expect("one object", len(made) == 1, [o.Name for o in made])
        obj = made[0]
        checks.expect("valid", not commands.failed_objects(made), obj.getStatusString())
        checks.expect("five points", obj.Count == 5 and len(obj.Shape.Vertexes) == 5, (obj.Count, obj.Shape))
        checks.expect("two parameters per point", len(obj.ParameterA) == len(obj.ParameterB) == 5)
        checks.expect("parameters land on both edges", on_edges(obj) < 1e-9, on_edges(obj))
        checks.expect("no tangency", obj.Tangencies == 0 and not any(obj.Tangent), obj.Tangent)
        checks.expect("OCC finds as many", obj.CountOCC == 5, obj.CountOCC)
        checks.expect("OCC's points are ours", obj.DeviationOCC < 1e-9, obj.DeviationOCC)
        vp = obj.ViewObject.Proxy
        checks.expect("crossing markers drawn", vp.crossings.numPoints.getValue() == 5,
                      vp.crossings.numPoints.getValue())
        checks.expect("markers shown", vp.switch.whichChild.getValue() == 0)
        panel = commands.active_panel()
        checks.expect("task panel open", panel is not None)
        if panel is not None:
            checks.expect("table lists the points", panel.table.rowCount() == 5, panel.table.rowCount())
            ref = list(obj.ParameterA)
            for method in ("subdivision", "interval", "implicit", "clip"):
                panel.method.setCurrentIndex(list(obj.getEnumerationsOfProperty("Method")).index(method))
                testing.settle()
                same = len(obj.ParameterA) == 5 and max(abs(a - b) for a, b in zip(obj.ParameterA, ref)) < 1e-9
                checks.expect(f"live preview with {method}: the same points", obj.Method == method and same,
                              (obj.Method, list(obj.ParameterA)))
            checks.expect("panel shows OCC's count", "intersectCC" in panel.info.text(), panel.info.text())
            checks.expect("accept", panel.accept() is True)
        testing.settle()
        checks.expect("one undo step", doc.UndoCount == undo + 1, doc.UndoCount - undo)
        checks.expect("panel closed", not Gui.Control.activeDialog())
    with checks.step("cancel an edit"):
        snap = testing.snapshot(doc)
        Gui.ActiveDocument.setEdit(obj, 0)
        testing.settle()
        panel = commands.active_panel()
        panel.ends.setChecked(True)
        testing.settle()
        panel.reject()
        testing.settle()
        checks.expect("document unchanged", not testing.diff(snap, testing.snapshot(doc)),
                      testing.diff(snap, testing.snapshot(doc)))
    sketch = None
    whole = None
    with checks.step("a whole sketch with a tangent line"):
        from cagd_wb.samples.intersect import crossing_sketch
        sketch = crossing_sketch(doc, "TangentSketch", tangent=True)
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, sketch.Name)
        before = {o.Name for o in doc.Objects}
        Gui.runCommand(IntersectCommand.NAME)
        testing.settle()
        panel = commands.active_panel()
        if panel is not None:
            panel.accept()
        testing.settle()
        made = commands.new_objects(doc, before)
        whole = made[0]
        whole.Label = "Intersection points"
        checks.expect("valid", "Invalid" not in whole.State, whole.getStatusString())
        checks.expect("5 + 2 crossings and 1 tangency", whole.Count == 8 and whole.Tangencies == 1,
                      (whole.Count, whole.Tangencies))
        k = list(whole.Tangent).index(True) if any(whole.Tangent) else -1
        checks.expect("the tangency lies on edges 2 and 3",
                      k >= 0 and whole.EdgeA[k].endswith("Edge2") and whole.EdgeB[k].endswith("Edge3"),
                      (list(whole.EdgeA), list(whole.EdgeB)))
        checks.expect("the tangency has contact order 1", k >= 0 and list(whole.Contact)[k] == 1,
                      list(whole.Contact))
        checks.expect("status line", whole.Status.startswith("8 intersections (1 tangent"), whole.Status)
        from cagd_wb.gui.taskpanels.intersect import rows_of
        checks.expect("table shows the contact order", any("contact order 1" in r[4] for r in rows_of(whole)),
                      [r[4] for r in rows_of(whole)])
        checks.expect("OCC reports more points (the tangency twice, or near it)", whole.CountOCC >= 8,
                      whole.CountOCC)
        checks.expect("OCC's crossings are ours", whole.DeviationOCC < 1e-9, whole.DeviationOCC)
        checks.expect("parameters land on the edges", on_edges(whole) < 1e-9, on_edges(whole))
        vp = whole.ViewObject.Proxy
        checks.expect("one framed diamond, seven dots", vp.tangents.numPoints.getValue() == 1 and
                      vp.rings.numPoints.getValue() == 1 and vp.crossings.numPoints.getValue() == 7,
                      (vp.tangents.numPoints.getValue(), vp.crossings.numPoints.getValue()))
        Gui.Selection.clearSelection()  # a selected sketch is drawn in the highlight colour
        sketch.ViewObject.LineColor = (0.1, 0.3, 0.85)
        sketch.ViewObject.LineWidth = 2.0
        checks.expect("screenshot", testing.screenshot(doc, "intersect.png", [sketch, whole]))
        for o in doc.Objects:
            o.ViewObject.Visibility = True
    with checks.step("follows the sketch"):
        import Part
        V = FreeCAD.Vector
        line = sketch.Geometry[2]
        y = line.StartPoint.y
        sketch.delGeometry(2)
        sketch.addGeometry(Part.LineSegment(V(line.StartPoint.x, y - 1, 0), V(line.EndPoint.x, y - 1, 0)), False)
        doc.recompute()
        on23 = [k for k in range(whole.Count) if whole.EdgeA[k].endswith("Edge2") and whole.EdgeB[k].endswith("Edge3")]
        checks.expect("the moved line crosses curve 2 twice instead of touching",
                      len(on23) == 2 and whole.Tangencies == 0, (whole.Count, whole.Tangencies, on23))
        sketch.addGeometry(Part.LineSegment(sketch.Geometry[0].EndPoint, V(90, 0, 0)), False)
        doc.recompute()
        n = whole.Count
        whole.EndContacts = True
        doc.recompute()
        checks.expect("end contacts add the joint", whole.Count == n + 1, (n, whole.Count))
        checks.expect("the joint is a shared vertex", sum(whole.SharedVertex) == 1 and
                      any("shared vertex" in r[4] for r in rows_of(whole)), list(whole.SharedVertex))
        whole.EndContacts = False
        doc.recompute()
    with checks.step("no intersection says so"):
        lonely = doc.addObject("Sketcher::SketchObject", "Apart")
        lonely.addGeometry(Part.LineSegment(V(0, 0, 0), V(10, 0, 0)), False)
        lonely.addGeometry(Part.LineSegment(V(0, 5, 0), V(10, 5, 0)), False)
        lonely.addGeometry(Part.LineSegment(V(10, 5, 0), V(20, 9, 0)), False)
        doc.recompute()
        apart = fi.make_intersect(doc, [(lonely, [])], name="ApartPoints")
        doc.recompute()
        checks.expect("0 intersections, end contact left out", apart.Count == 0 and
                      apart.Status.startswith("0 intersections") and "EndContacts" in apart.Status, apart.Status)
        checks.expect("0 intersections in the Report view", "0 intersections" in testing.report_text())
        doc.removeObject(apart.Name)
        doc.removeObject(lonely.Name)
        doc.recompute()
    with checks.step("bad input"):
        Gui.Selection.clearSelection()
        snap = testing.snapshot(doc)
        Gui.runCommand(IntersectCommand.NAME)
        testing.settle()
        checks.expect("nothing selected: message", "select two edges" in testing.report_text())
        checks.expect("nothing selected: unchanged", not testing.diff(snap, testing.snapshot(doc)))
        Gui.Selection.addSelection(doc.Name, sketch.Name, "Edge1")
        Gui.runCommand(IntersectCommand.NAME)
        testing.settle()
        checks.expect("one edge: message", "1 edges selected" in testing.report_text())
        checks.expect("one edge: unchanged", not testing.diff(snap, testing.snapshot(doc)))
        Gui.Selection.clearSelection()
        import Part
        V = FreeCAD.Vector
        high = doc.addObject("Sketcher::SketchObject", "HighDegree")
        spline = Part.BSplineCurve()
        spline.buildFromPoles([V(100 + 5 * i, (-1) ** i * 10, 0) for i in range(8)], False, 7)
        high.addGeometry(spline, False)
        high.addGeometry(Part.LineSegment(V(95, 1, 0), V(140, 2, 0)), False)
        doc.recompute()
        pair = fi.make_intersect(doc, [(high, [])], name="HighDegreeIntersect")
        doc.recompute()
        count = pair.Count
        checks.expect("degree 7 against a line", "Invalid" not in pair.State and count >= 1 and
                      pair.CountOCC == count and pair.DeviationOCC < 1e-9, (pair.State, count, pair.CountOCC))
        msg = checks.provoke("implicitization is reliable only up to degree 5 in double precision (§7.4); "
                             "curve 1 has degree 7; use method='clip'")
        pts = list(pair.Points)
        pair.Method = "implicit"
        doc.recompute()
        testing.settle()
        checks.expect("implicit on degree 7: marked invalid", "Invalid" in pair.State or "Error" in pair.State,
                      pair.State)
        checks.expect("implicit on degree 7: message in the Report view", msg in testing.report_text())
        checks.expect("last points kept", list(pair.Points) == pts and len(pair.Shape.Vertexes) == count,
                      len(pair.Shape.Vertexes))
        pair.Method = "clip"
        doc.recompute()
        checks.expect("valid again", "Invalid" not in pair.State, pair.State)
    with checks.step("save and reopen"):
        name = obj.Name
        path = os.path.join(tempfile.mkdtemp(), "intersect.FCStd")
        doc.saveAs(path)
        FreeCAD.closeDocument(doc.Name)
        doc2 = FreeCAD.openDocument(path)
        o = doc2.getObject(name)
        o.Method = "interval"
        doc2.recompute()
        checks.expect("restored proxy recomputes", "Invalid" not in o.State and o.Count == 5, (o.State, o.Count))
        checks.expect("restored view provider", hasattr(o.ViewObject.Proxy, "crossings"))
    return checks.results()


launch.run_in_gui(main)

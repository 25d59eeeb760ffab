"""GUI script of tests/gui/test_tspline.py: create, edit, drag, refine, bad input, save, reopen, screenshot.

1. CAGD_TSpline with nothing selected: a default patch, its panel opens, OK: one object, one undo step
2. edit in the panel: a table cell moves a control point (live preview), OK commits
3. drag a control point with the 3D dragger (its motion callback), the table follows
4. refine: insert a control point on an edge; the surface does not move; T-junctions drawn
5. bad input: a broken T-mesh keeps the last good shape and the message reaches the Report view
6. CAGD_TSpline from a selected B-spline face (the face is hidden), CAGD_TSplineToBSpline, CAGD_TSplineImport,
   demo_tspline
7. the Rhino samples (../shared/data/tsm): CAGD_TSplineImport, CAGD_TSplineToBSpline, STEP export and re-read
   compared, File -> Import registered, a missing file is a message; screenshot tspline_face.png
8. save, reopen: every T-mesh property equal, recompute valid, the same surface
9. screenshot docs/images/tspline.png
"""
import os
import tempfile

import FreeCAD
import FreeCADGui as Gui

from cagd_wb.gui import launch, testing

checks = testing.Checks()
OUT = testing.screenshot_folder()
PROPS = ("Degree", "KnotsS", "KnotsT", "Anchors", "Points", "Weights", "Edges")


def surface_points(obj, n=7):
    import numpy as np
    face = obj.Shape.Faces[0]
    u0, u1, v0, v1 = face.ParameterRange
    out = []
    for u in np.linspace(u0, u1, n):
        for v in np.linspace(v0, v1, n):
            out.append(tuple(face.Surface.value(float(u), float(v))))
    return np.array(out)


def main():
    import numpy as np
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_tspline import TSplineCommand, TSplineImportCommand, TSplineToBSplineCommand
    Gui.activateWorkbench("CagdWorkbench")
    doc = FreeCAD.newDocument("TSplines")
    ts_obj = None
    with checks.step("create a default patch"):
        Gui.Selection.clearSelection()
        before, undo = {o.Name for o in doc.Objects}, doc.UndoCount
        Gui.runCommand(TSplineCommand.NAME)
        testing.settle()
        panel = commands.active_panel()
        checks.expect("panel opened", panel is not None)
        checks.expect("table lists the control points", panel is not None and panel.table.rowCount() == 25)
        checks.expect("accept", panel is not None and panel.accept() is True)
        made = commands.new_objects(doc, before)
        checks.expect("one object", len(made) == 1, [o.Name for o in made])
        ts_obj = made[0]
        checks.expect("valid", not commands.failed_objects(made), ts_obj.getStatusString())
        checks.expect("one undo step", doc.UndoCount == undo + 1, f"{undo} -> {doc.UndoCount}")
        checks.expect("a shell of one B-spline face", ts_obj.Shape.ShapeType == "Shell" and
                      ts_obj.Shape.Faces[0].Surface.TypeId == "Part::GeomBSplineSurface", ts_obj.Shape.ShapeType)
        checks.expect("standard", ts_obj.Classification == "standard", ts_obj.Classification)
        vp = ts_obj.ViewObject.Proxy
        checks.expect("net drawn", vp.coords.point.getNum() == 25 and vp.lines.coordIndex.getNum() == 3 * 40,
                      (vp.coords.point.getNum(), vp.lines.coordIndex.getNum()))
        ts_obj.ViewObject.ShowNet = False
        checks.expect("ShowNet toggles the net", vp.switch.whichChild.getValue() == -1)
        ts_obj.ViewObject.ShowNet = True
    with checks.step("edit a control point in the table"):
        shape_before = surface_points(ts_obj)
        undo = doc.UndoCount
        checks.expect("double-click handled", ts_obj.ViewObject.Proxy.doubleClicked(ts_obj.ViewObject) is True)
        panel = commands.active_panel()
        checks.expect("panel in edit mode", panel is not None and not panel.creating)
        panel.table.item(5, 6).setText("9.5")  # row 5, Z
        testing.settle()
        checks.expect("live preview moved the surface", np.abs(surface_points(ts_obj) - shape_before).max() > 1e-3)
        checks.expect("point stored", abs(ts_obj.Points[5].z - 9.5) < 1e-12, ts_obj.Points[5])
        checks.expect("accept", panel.accept() is True)
        checks.expect("one undo step", doc.UndoCount == undo + 1, f"{undo} -> {doc.UndoCount}")
    with checks.step("drag a control point"):
        Gui.ActiveDocument.setEdit(ts_obj, 0)
        panel = commands.active_panel()
        panel.table.selectRow(6)
        testing.settle()
        vp = ts_obj.ViewObject.Proxy
        checks.expect("dragger shown on the selected point", vp.dragger is not None and vp.dragger_index == 6)
        if vp.dragger is not None:
            p = ts_obj.Points[6]
            vp.dragger.translation.setValue(p.x + 1.0, p.y, p.z + 2.0)
            vp._drag_cb(None, vp.dragger)
            testing.settle()
            checks.expect("point follows the dragger", abs(ts_obj.Points[6].z - (p.z + 2.0)) < 1e-9, ts_obj.Points[6])
            checks.expect("table follows", abs(float(panel.table.item(6, 6).text()) - (p.z + 2.0)) < 1e-4)
        checks.expect("accept", panel.accept() is True)
        checks.expect("dragger removed", ts_obj.ViewObject.Proxy.dragger is None)
    with checks.step("refine: insert a control point on an edge"):
        before_pts = surface_points(ts_obj)
        n0 = len(ts_obj.Points)
        undo = doc.UndoCount
        Gui.ActiveDocument.setEdit(ts_obj, 0)
        panel = commands.active_panel()
        checks.expect("edges listed", panel.edge.count() > 0)
        ok = panel.insert_at(0.25, 0.5) and panel.insert_at(0.75, 0.5)
        checks.expect("insertions valid", ok, panel.status.text())
        checks.expect("accept", panel.accept() is True)
        doc.recompute()
        checks.expect("more control points", len(ts_obj.Points) > n0, (n0, len(ts_obj.Points)))
        checks.expect("surface unchanged (1e-9)", np.abs(surface_points(ts_obj) - before_pts).max() < 1e-9,
                      float(np.abs(surface_points(ts_obj) - before_pts).max()))
        checks.expect("T-junctions counted", ts_obj.TJunctionCount > 0, ts_obj.TJunctionCount)
        vp = ts_obj.ViewObject.Proxy
        checks.expect("T-junctions marked", vp.tj_markers.numPoints.getValue() == ts_obj.TJunctionCount,
                      (vp.tj_markers.numPoints.getValue(), ts_obj.TJunctionCount))
        checks.expect("one undo step", doc.UndoCount == undo + 1, f"{undo} -> {doc.UndoCount}")
    with checks.step("a broken T-mesh keeps the last good shape"):
        area = ts_obj.Shape.Area
        msg = checks.provoke("is isolated (no edge)")
        doc.openTransaction("break")
        edges = list(ts_obj.Edges)
        centre = ts_obj.Proxy.tspline(ts_obj).mesh.vid[(4, 4)]  # an interior vertex: isolate it
        keep = [i for i in range(len(edges) // 2) if centre not in edges[2 * i:2 * i + 2]]
        ts_obj.Edges = [edges[j] for i in keep for j in (2 * i, 2 * i + 1)]
        doc.recompute()
        testing.settle()
        checks.expect("marked invalid", "Invalid" in ts_obj.State or "Error" in ts_obj.State, ts_obj.State)
        checks.expect("shape kept", abs(ts_obj.Shape.Area - area) < 1e-9)
        checks.expect("message in the Report view", msg in testing.report_text())
        doc.abortTransaction()
        doc.recompute()
        checks.expect("valid again", not ("Invalid" in ts_obj.State or "Error" in ts_obj.State), ts_obj.State)
    with checks.step("from a B-spline face, to B-spline faces, import, demo"):
        from cagd_wb.samples.tspline import demo_tspline
        for cls in (TSplineCommand, TSplineToBSplineCommand, TSplineImportCommand):
            cls.prepare_test(doc)
            before = {o.Name for o in doc.Objects}
            Gui.runCommand(cls.NAME)
            testing.settle()
            panel = commands.active_panel()
            if panel is not None:
                panel.accept()
            made = commands.new_objects(doc, before)
            checks.expect(f"{cls.NAME} made objects", len(made) >= 1 and not commands.failed_objects(made),
                          [(o.Name, o.getStatusString()) for o in made])
        face = doc.getObject("TSplineSourceFace")
        made_ts = [o for o in doc.Objects if o.Name.startswith("TSpline") and o.Name != ts_obj.Name and
                   getattr(getattr(o, "Proxy", None), "TYPE", "") == "CAGD::TSpline"]
        if face is not None and made_ts:
            src = face.Shape.Faces[0].Surface
            dst = made_ts[0].Shape.Faces[0].Surface
            dev = max((src.value(u, v) - dst.value(u, v)).Length for u in (0.1, 0.5, 0.9) for v in (0.2, 0.7))
            checks.expect("T-spline equals its source face", dev < 1e-9, dev)
        checks.expect("source face hidden under its T-spline", face is not None and not face.Visibility)
        before = {o.Name for o in doc.Objects}
        demo_tspline(doc)
        made = commands.new_objects(doc, before)
        checks.expect("demo valid", made and not commands.failed_objects(made))
    with checks.step("screenshot"):
        view = Gui.activeDocument().activeView()
        for o in doc.Objects:
            o.ViewObject.Visibility = o.Name == "DemoTSpline"
        view.viewIsometric()
        view.fitAll()
        testing.settle()
        os.makedirs(OUT, exist_ok=True)
        path = os.path.join(OUT, "tspline.png")
        view.saveImage(path, 1000, 700, "White")
        checks.expect("tspline.png written", os.path.getsize(path) > 5000)
        for o in doc.Objects:
            o.ViewObject.Visibility = True
    with checks.step("save and reopen"):
        path = os.path.join(tempfile.mkdtemp(), "tspline.FCStd")
        name = ts_obj.Name
        stored = {p: list(getattr(ts_obj, p)) for p in PROPS}
        pts_before = surface_points(ts_obj)
        doc.saveAs(path)
        FreeCAD.closeDocument(doc.Name)
        doc = FreeCAD.openDocument(path)
        doc.recompute()
        again = doc.getObject(name)
        checks.expect("object restored", again is not None and type(again.Proxy).__name__ == "TSplineProxy")
        for p in PROPS:
            checks.expect(f"{p} restored", again is not None and list(getattr(again, p)) == stored[p])
        bad = [o.Label for o in doc.Objects if "Invalid" in o.State or "Error" in o.State]
        checks.expect("recompute valid after reopen", not bad, bad)
        checks.expect("same surface", again is not None and np.abs(surface_points(again) - pts_before).max() < 1e-12)
        checks.expect("net rebuilt on restore", again is not None and
                      again.ViewObject.Proxy.coords.point.getNum() == len(again.Points))
    with checks.step("Rhino samples: import, convert, STEP"):
        rhino_samples(checks, np)
    return checks.results()


def rhino_samples(checks, np):
    """Import the three TS0200 samples into their own document, convert, export STEP, re-read, compare."""
    import Part
    from cagd_wb.core.tspline import TSpline
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_tspline import TSplineImportCommand, TSplineToBSplineCommand
    folder = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "data", "tsm")
    checks.expect("sample folder present", os.path.isdir(folder), folder)
    if not os.path.isdir(folder):
        return
    doc = FreeCAD.newDocument("RhinoSamples")
    checks.expect("File > Import knows .tsm", "cagd_wb.features.import_tsm" in FreeCAD.getImportType("tsm"),
                  FreeCAD.getImportType("tsm"))
    tmp = tempfile.mkdtemp(prefix="cagd_tsm_")
    for name, grips, faces in (("simple", 23, 3), ("mouse", 73, 12), ("face", 282, 135)):
        path = os.path.join(folder, name + ".tsm")
        before = {o.Name for o in doc.Objects}
        TSplineImportCommand.test_path = path
        Gui.runCommand(TSplineImportCommand.NAME)
        testing.settle()
        made = commands.new_objects(doc, before)
        checks.expect(f"{name}: one T-spline imported", len(made) == 1 and not commands.failed_objects(made),
                      [(o.Name, o.getStatusString()) for o in made])
        if len(made) != 1:
            continue
        obj = made[0]
        checks.expect(f"{name}: {grips} grips, {faces} B-spline faces", len(obj.Points) == grips and
                      obj.FaceCount == faces and len(obj.Shape.Faces) == faces, (len(obj.Points), obj.FaceCount))
        checks.expect(f"{name}: net drawn", obj.ViewObject.Proxy.coords.point.getNum() == grips)
        ts = TSpline.load(path)
        checks.expect(f"{name}: T-junctions marked", obj.ViewObject.Proxy.tj_markers.numPoints.getValue() ==
                      len(ts.t_junctions()), obj.ViewObject.Proxy.tj_markers.numPoints.getValue())
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, obj.Name)
        before = {o.Name for o in doc.Objects}
        Gui.runCommand(TSplineToBSplineCommand.NAME)
        testing.settle()
        conv = commands.new_objects(doc, before)
        checks.expect(f"{name}: converted", len(conv) == 1 and len(conv[0].Shape.Faces) == faces,
                      [o.Name for o in conv])
        if len(conv) != 1:
            continue
        shape = conv[0].Shape
        step = os.path.join(tmp, name + ".step")
        shape.exportStep(step)
        back = Part.read(step)
        checks.expect(f"{name}: STEP re-read has the faces", len(back.Faces) == faces, len(back.Faces))
        checks.expect(f"{name}: STEP area equal (1e-6)", abs(back.Area - shape.Area) <= 1e-6 * shape.Area,
                      (back.Area, shape.Area))
        dev = 0.0
        rng = np.random.default_rng(0)
        for f in back.Faces[:20]:
            u0, u1, v0, v1 = f.Surface.bounds()
            for u, v in zip(rng.uniform(u0, u1, 4), rng.uniform(v0, v1, 4)):
                p = f.Surface.value(float(u), float(v))
                dev = max(dev, float(np.abs(ts.evaluate([u], [v])[0] - np.array([p.x, p.y, p.z])).max()))
        checks.expect(f"{name}: STEP faces equal the T-spline (1e-6 of its size)",
                      dev <= 1e-6 * float(np.abs(ts.control_points).max()), dev)
        conv[0].ViewObject.Visibility = False
    msg = "no such file"  # a message, not a traceback: no provoke()
    before = {o.Name for o in doc.Objects}
    TSplineImportCommand.test_path = os.path.join(tmp, "missing.tsm")
    Gui.runCommand(TSplineImportCommand.NAME)
    testing.settle()
    checks.expect("missing file: nothing created", not commands.new_objects(doc, before))
    checks.expect("missing file: message in the Report view", msg in testing.report_text())
    Gui.Selection.clearSelection()  # the selection colour would hide the surface colour in the picture
    view = Gui.activeDocument().activeView()
    for o in doc.Objects:
        o.ViewObject.Visibility = o.Name.startswith("face") and getattr(getattr(o, "Proxy", None), "TYPE", "") == \
            "CAGD::TSpline"
    view.viewIsometric()
    view.fitAll()
    testing.settle()
    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, "tspline_face.png")
    view.saveImage(path, 1000, 700, "White")
    checks.expect("tspline_face.png written", os.path.getsize(path) > 5000)
    stored = {o.Name: (o.TsmData, [tuple(v) for v in o.Points], o.Shape.Area) for o in doc.Objects
              if getattr(getattr(o, "Proxy", None), "TYPE", "") == "CAGD::TSpline"}
    fcstd = os.path.join(tmp, "rhino.FCStd")
    doc.saveAs(fcstd)
    FreeCAD.closeDocument(doc.Name)
    doc = FreeCAD.openDocument(fcstd)
    doc.recompute()
    for name, (data, pts, area) in stored.items():
        o = doc.getObject(name)
        checks.expect(f"reopened {name}: records, grips and shape kept", o is not None and o.TsmData == data and
                      [tuple(v) for v in o.Points] == pts and abs(o.Shape.Area - area) <= 1e-9 * area and
                      "Invalid" not in o.State, None if o is None else o.State)


launch.run_in_gui(main)

"""GUI script of tests/gui/test_simplify_gui.py: CAGD_TSplineSimplify on a STEP model's dense bump face.

1. a 40 x 40 bicubic B-spline face with two bumps, written to STEP and read back (a STEP model's face)
2. CAGD_TSplineSimplify on it, Cancel: nothing left, the face shown again; then again, OK: the panel shows
   before/after counts and the proven bound; OK: one object, one
   undo step, fewer than 1/4 of the points, bound <= tolerance and >= the error measured on a grid, the net
   drawn with its T-junctions marked; the source face hidden
3. the panel again (double-click): a larger tolerance previews fewer points; Cancel restores the object
4. parametric: moving the STEP object simplifies again and the T-spline follows
5. a plane face: the Report view says it is not a B-spline and the command offers toBSpline (declined:
   nothing made; accepted: a valid T-spline); a zero tolerance: one Report line naming tol, shape kept
6. undo / redo of the creation
7. save, reopen: T-mesh, counts and bound equal, the link to the face restored, recompute valid
8. screenshot simplify.png: the input's net (left) and the simplified net (right) side by side, from the top
"""
import os
import tempfile

import FreeCAD
import FreeCADGui as Gui

from cagd_wb.gui import launch, testing

checks = testing.Checks()
OUT = testing.screenshot_folder()
PROPS = ("Degree", "KnotsS", "KnotsT", "Anchors", "Points", "Weights", "Edges")
SIZE = 100.0  # mm


def step_face(doc, n=40, seed=2):
    """The bump surface as a STEP file, read back as a Part feature (a STEP model's face)."""
    import numpy as np
    import Part
    from cagd_wb.occ import to_part
    from cagd_wb.samples.simplify import bump_surface
    srf = bump_surface(np.random.default_rng(seed), n, size=SIZE)
    path = os.path.join(tempfile.mkdtemp(prefix="cagd_simplify_"), "bumps.step")
    to_part(srf).toShape().exportStep(path)
    feat = doc.addObject("Part::Feature", "BumpsSTEP")
    feat.Shape = Part.read(path)
    doc.recompute()
    return feat


def measured(obj, m=81):
    """Largest distance between the source face's surface and the T-spline on an m x m grid of [0, 1]^2 (the
    bump surface's parameter domain)."""
    import numpy as np
    from cagd_wb.features.tspline_simplify import source_surface
    ref, ts = source_surface(obj), obj.Proxy.tspline(obj)
    u = np.linspace(0.0, 1.0, m)
    s, t = (x.ravel() for x in np.meshgrid(u, u, indexing="ij"))
    return float(np.linalg.norm(ref.evaluate(s, t) - ts.evaluate(s, t), axis=1).max())


def run_simplify(doc, select):
    """Select, run the command; returns (panel, new objects)."""
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_simplify import TSplineSimplifyCommand
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(doc.Name, *select)
    before = {o.Name for o in doc.Objects}
    Gui.runCommand(TSplineSimplifyCommand.NAME)
    testing.settle()
    return commands.active_panel(), before


def cancel_creation(doc, face):
    from cagd_wb.gui import commands
    undo = doc.UndoCount
    panel, before = run_simplify(doc, (face.Name, "Face1"))
    checks.expect("panel opened", panel is not None)
    checks.expect("source hidden under the preview", not face.Visibility)
    checks.expect("cancel", panel is not None and panel.reject() is True)
    testing.settle()
    checks.expect("cancel removes the new object", not commands.new_objects(doc, before),
                  [o.Name for o in commands.new_objects(doc, before)])
    checks.expect("cancel shows the face again", face.Visibility)
    checks.expect("cancel leaves no undo step", doc.UndoCount == undo, f"{undo} -> {doc.UndoCount}")


def create(doc, face):
    import numpy as np
    from cagd_wb.gui import commands
    undo = doc.UndoCount
    panel, before = run_simplify(doc, (face.Name, "Face1"))
    checks.expect("panel opened", panel is not None)
    text = panel.info.text() if panel is not None else ""
    checks.expect("panel shows before/after counts and the bound", "1600 \u2192" in text and "proven bound" in text,
                  text)
    checks.expect("accept", panel is not None and panel.accept() is True)
    made = commands.new_objects(doc, before)
    checks.expect("one object", len(made) == 1, [o.Name for o in made])
    obj = made[0]
    checks.expect("valid", not commands.failed_objects(made), obj.getStatusString())
    checks.expect("one undo step", doc.UndoCount == undo + 1, f"{undo} -> {doc.UndoCount}")
    checks.expect("input counted", obj.InputCount == 1600, obj.InputCount)
    checks.expect("<= 1/4 of the input's points", 4 * obj.ControlPointCount <= obj.InputCount, obj.ControlPointCount)
    poles = np.array([tuple(v) for row in face.Shape.Faces[0].Surface.getPoles() for v in row])
    diag = float(np.linalg.norm(poles.max(axis=0) - poles.min(axis=0)))
    checks.expect("tolerance 1e-3 of the diagonal", abs(obj.Tolerance - 1e-3 * diag) <= 1e-12 * diag,
                  (obj.Tolerance, diag))
    checks.expect("bound within the tolerance", 0 <= obj.Bound <= obj.Tolerance, (obj.Bound, obj.Tolerance))
    # evaluations of two bicubics at <= 100 mm: ~64 roundings each of points <= 100 (see the unit tests)
    slack = 4 * 64 * 1.2e-16 * SIZE
    err = measured(obj)
    checks.expect("bound >= measured error", err <= obj.Bound + slack, (err, obj.Bound))
    vp = obj.ViewObject.Proxy
    checks.expect("net drawn", vp.coords.point.getNum() == obj.ControlPointCount, vp.coords.point.getNum())
    checks.expect("T-junctions marked", obj.TJunctionCount > 0 and
                  vp.tj_markers.numPoints.getValue() == obj.TJunctionCount,
                  (vp.tj_markers.numPoints.getValue(), obj.TJunctionCount))
    checks.expect("source face hidden", not face.Visibility)
    checks.extra["counts"] = {"input": obj.InputCount, "ours": obj.ControlPointCount, "bound": obj.Bound,
                              "measured": err, "tolerance": obj.Tolerance, "t_junctions": obj.TJunctionCount}
    print(f"[simplify] {checks.extra['counts']}", flush=True)
    return obj


def edit_and_cancel(doc, obj):
    from cagd_wb.gui import commands
    stored = {p: list(getattr(obj, p)) for p in PROPS}
    count, tol, undo = obj.ControlPointCount, obj.Tolerance, doc.UndoCount
    checks.expect("double-click opens the panel", obj.ViewObject.Proxy.doubleClicked(obj.ViewObject) is True)
    panel = commands.active_panel()
    checks.expect("panel in edit mode", panel is not None and not panel.creating)
    if panel is None:
        return
    panel.tolerance.setValue(4 * tol)
    testing.settle()
    checks.expect("larger tolerance previews fewer points", obj.ControlPointCount < count,
                  (count, obj.ControlPointCount))
    checks.expect("panel info follows", f"\u2192 {obj.ControlPointCount} " in panel.info.text(), panel.info.text())
    checks.expect("cancel", panel.reject() is True)
    doc.recompute()
    checks.expect("cancel restores the T-mesh", {p: list(getattr(obj, p)) for p in PROPS} == stored)
    checks.expect("cancel restores the tolerance", obj.Tolerance == tol, obj.Tolerance)
    checks.expect("no undo step", doc.UndoCount == undo, f"{undo} -> {doc.UndoCount}")


def parametric(doc, face, obj):
    key = obj.SourceKey
    x0 = obj.Shape.BoundBox.XMin
    doc.openTransaction("move")
    face.Placement.Base = FreeCAD.Vector(0, 0, 5)
    doc.recompute()
    doc.commitTransaction()
    checks.expect("moving the face simplifies again", obj.SourceKey != key)
    checks.expect("the T-spline follows", abs(obj.Shape.BoundBox.ZMin - face.Shape.BoundBox.ZMin) < 1.0 and
                  abs(obj.Shape.BoundBox.XMin - x0) < 1e-6, (obj.Shape.BoundBox, face.Shape.BoundBox))
    checks.expect("still within the bound", "Invalid" not in obj.State and obj.Bound <= obj.Tolerance)
    doc.undo()
    doc.recompute()
    checks.expect("undo puts it back", obj.SourceKey == key, obj.SourceKey)


def bad_input(doc, obj):
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_simplify import TSplineSimplifyCommand
    box = doc.addObject("Part::Box", "Box")
    box.Placement.Base = FreeCAD.Vector(0, 150, 0)
    doc.recompute()
    TSplineSimplifyCommand.test_answer = False
    panel, before = run_simplify(doc, (box.Name, "Face1"))
    checks.expect("a plane: no panel, nothing made", panel is None and not commands.new_objects(doc, before))
    checks.expect("a plane: the Report view offers toBSpline", "not a B-spline face" in testing.report_text() and
                  "toBSpline" in testing.report_text())
    TSplineSimplifyCommand.test_answer = True
    panel, before = run_simplify(doc, (box.Name, "Face1"))
    checks.expect("a plane converted: panel", panel is not None and panel.accept() is True)
    made = commands.new_objects(doc, before)
    checks.expect("a plane converted: valid T-spline", len(made) == 1 and not commands.failed_objects(made) and
                  made[0].ConvertToBSpline, [(o.Name, o.getStatusString()) for o in made])
    for o in made:
        doc.removeObject(o.Name)
    doc.removeObject(box.Name)
    area = obj.Shape.Area
    msg = checks.provoke("tol")
    doc.openTransaction("zero tolerance")
    start = len(testing.report_text())
    obj.Tolerance = 0.0
    doc.recompute()
    testing.settle()
    # our line comes first; FreeCAD 1.0 closes its own record of the exception (after "Traceback") with the
    # same words, 0.20 does not: the line stands once before the record and at most once after it
    before, _, record = testing.report_text()[start:].partition("Traceback")
    lines = [ln for ln in before.splitlines() if f"{obj.Label}: {msg}: must be" in ln]
    again = [ln for ln in record.splitlines() if f"{obj.Label}: {msg}: must be" in ln]
    checks.expect("zero tolerance: marked invalid", "Invalid" in obj.State or "Error" in obj.State, obj.State)
    checks.expect("zero tolerance: shape kept", abs(obj.Shape.Area - area) < 1e-9)
    checks.expect("zero tolerance: one Report line naming tol", len(lines) == 1 and len(again) <= 1,
                  (lines, again))
    doc.abortTransaction()
    doc.recompute()
    checks.expect("valid again", not ("Invalid" in obj.State or "Error" in obj.State), obj.State)


def undo_redo(doc, obj):
    name = obj.Name
    undo = doc.UndoCount
    names = list(doc.UndoNames)
    checks.expect("the creation is the last undo step", names[:1] == ["Simplify T-spline"], names[:3])
    doc.undo()
    checks.expect("undo removes the object", doc.getObject(name) is None)
    doc.redo()
    doc.recompute()
    checks.expect("redo brings it back", doc.getObject(name) is not None and doc.UndoCount == undo)
    return doc.getObject(name)


def save_reopen(doc, obj):
    import numpy as np
    path = os.path.join(tempfile.mkdtemp(), "simplify.FCStd")
    name, source = obj.Name, obj.Source[0].Name
    stored = {p: list(getattr(obj, p)) for p in PROPS}
    result = (obj.InputCount, obj.ControlPointCount, obj.Bound, obj.Tolerance)
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    doc = FreeCAD.openDocument(path)
    again = doc.getObject(name)
    checks.expect("object restored", again is not None and type(again.Proxy).__name__ == "TSplineSimplifyProxy")
    for p in PROPS:
        checks.expect(f"{p} restored", again is not None and list(getattr(again, p)) == stored[p])
    again.touch()
    doc.recompute()
    checks.expect("recompute valid after reopen", not ("Invalid" in again.State or "Error" in again.State),
                  again.State)
    checks.expect("counts and bound kept", (again.InputCount, again.ControlPointCount) == result[:2] and
                  np.isclose(again.Bound, result[2], rtol=1e-12, atol=0) and again.Tolerance == result[3],
                  (again.InputCount, again.ControlPointCount, again.Bound))
    checks.expect("link to the face restored", again.Source[0].Name == source and list(again.Source[1]) == ["Face1"])
    checks.expect("net rebuilt on restore", again.ViewObject.Proxy.coords.point.getNum() == len(again.Points))
    return doc, again


def picture(doc, obj):
    """The input's net (left, a T-spline of the whole face) beside the simplified one (right), from the top."""
    from cagd_wb.features import tspline
    face = obj.Source[0]
    before = tspline.make_tspline(doc, face=(face, "Face1"), name="InputNet")
    before.Label = "input (1600 points)"
    before.Placement.Base = FreeCAD.Vector(-1.15 * SIZE, 0, 0)
    doc.recompute()
    for o in (before, obj):
        o.ViewObject.ControlPointSize = 5
        o.ViewObject.DisplayMode = "Shaded"  # no face edges: the seams of the exact patches are not T-mesh lines
    Gui.Selection.clearSelection()
    for o in doc.Objects:
        o.ViewObject.Visibility = o.Name in (before.Name, obj.Name)
    view = Gui.activeDocument().activeView()
    view.viewTop()
    view.fitAll()
    cam = view.getCameraNode()
    cam.height.setValue(cam.height.getValue() * 0.5)  # fitAll frames the bounding sphere: fill the picture
    testing.settle()
    path = os.path.join(OUT, "simplify.png")
    view.saveImage(path, 1600, 760, "White")
    checks.expect("simplify.png written", os.path.getsize(path) > 5000)
    checks.expect("the two nets do not overlap", before.Shape.BoundBox.XMax < obj.Shape.BoundBox.XMin,
                  (before.Shape.BoundBox.XMax, obj.Shape.BoundBox.XMin))


def main():
    Gui.activateWorkbench("CagdWorkbench")
    doc = FreeCAD.newDocument("Simplify")
    doc.UndoMode = 1
    face = step_face(doc)
    obj = None
    with checks.step("cancel a new simplification"):
        cancel_creation(doc, face)
    with checks.step("simplify a STEP face"):
        obj = create(doc, face)
    with checks.step("undo and redo"):
        obj = undo_redo(doc, obj)
    with checks.step("edit and cancel"):
        edit_and_cancel(doc, obj)
    with checks.step("parametric"):
        parametric(doc, face, obj)
    with checks.step("bad input"):
        bad_input(doc, obj)
    with checks.step("save and reopen"):
        doc, obj = save_reopen(doc, obj)
    with checks.step("picture"):
        picture(doc, obj)
    return checks.results()


launch.run_in_gui(main)

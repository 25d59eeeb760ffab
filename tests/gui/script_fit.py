"""GUI script of tests/gui/test_fit_gui.py: the curve-toolkit commands of issue 17 in the real GUI.

1. CAGD_Approximate on a point cloud: one valid object, bound <= tolerance, poles <= OCC's, the panel shows
   bound and pole counts and previews a tolerance change, whiskers drawn one a point with colours; one undo step
2. CAGD_Interpolate on picked vertices; CAGD_Fair on a sketch's points: combs before/after drawn
3. CAGD_FFD on a cylinder: lattice net drawn, the table edits a point (live preview), a dragged point dropped
   moves the shape; OK is one undo step
4. CAGD_Areas on a closed sketch: figures beside OCC's in the Report view and the panel
5. nothing selected: each command says what to select and changes nothing; a zero tolerance is reported;
   a recompute under FreeCAD's progress bar, and one cancelled (the last shape stays, one Report line)
6. save, reopen, recompute: the same figures, view providers rebuilt
7. screenshots into $CAGD_SCREENSHOTS (docs/images): fit_whiskers.png, fit_fair.png, fit_ffd.png, fit_areas.png,
   and the five icons side by side (fit_icons.png)
"""
import os
import tempfile

import FreeCAD
import FreeCADGui as Gui

from cagd_wb.gui import launch, testing

checks = testing.Checks()


def run(doc, cls, select=True):
    """prepare_test (when ``select``), run the command; returns (new objects, undo count before, panel)."""
    from cagd_wb.gui import commands
    if select:
        cls.prepare_test(doc)
    before, undo = {o.Name for o in doc.Objects}, doc.UndoCount
    Gui.runCommand(cls.NAME)
    testing.settle()
    made = commands.new_objects(doc, before)
    return made, undo, commands.active_panel()


def accept(doc, panel, undo):
    checks.expect("task panel open", panel is not None)
    if panel is not None:
        checks.expect("accept", panel.accept() is True)
    testing.settle()
    checks.expect("one undo step", doc.UndoCount == undo + 1, doc.UndoCount - undo)
    checks.expect("panel closed", not Gui.Control.activeDialog())


def shot(doc, name, objs, iso=False, size=(1100, 700)):
    """Like testing.screenshot, optionally from an isometric view (the FFD lattice is 3-D)."""
    view = Gui.activeDocument().activeView()
    keep = {o.Name for o in objs}
    shown = {o.Name: o.ViewObject.Visibility for o in doc.Objects}
    for o in doc.Objects:
        o.ViewObject.Visibility = o.Name in keep
    view.viewIsometric() if iso else view.viewTop()
    view.fitAll()
    testing.settle()
    path = os.path.join(testing.screenshot_folder(), name)
    view.saveImage(path, int(size[0]), int(size[1]), "White")
    for o in doc.Objects:
        o.ViewObject.Visibility = shown[o.Name]
    return os.path.exists(path) and os.path.getsize(path) > 5000


def icons_strip(names, path):
    """The icons rendered by Qt side by side (64 px each), so a human can look at them."""
    import cagd_wb
    from cagd_wb import compat
    QtCore, QtGui, _ = compat.qt()
    strip = QtGui.QPixmap(70 * len(names), 70)
    strip.fill(QtGui.QColor("white"))
    painter = QtGui.QPainter(strip)
    for i, n in enumerate(names):
        painter.drawPixmap(70 * i + 3, 3, QtGui.QIcon(cagd_wb.icon(n)).pixmap(64, 64))
    painter.end()
    return strip.save(path)


def main():
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_areas import AreasCommand
    from cagd_wb.gui.cmd_ffd import FFDCommand
    from cagd_wb.gui.cmd_fit import ApproximateCommand, FairCommand, InterpolateCommand
    Gui.activateWorkbench("CagdWorkbench")
    doc = FreeCAD.newDocument("Toolkit")
    objs = {}
    with checks.step("CAGD_Approximate"):
        made, undo, panel = run(doc, ApproximateCommand)
        checks.expect("one object", len(made) == 1, [o.Name for o in made])
        a = objs["approx"] = made[0]
        checks.expect("valid", not commands.failed_objects(made), a.getStatusString())
        checks.expect("bound <= tolerance", 0 < a.Bound <= a.Tolerance, (a.Bound, a.Tolerance))
        checks.expect("poles <= OCC's", 0 < a.Poles <= a.OccPoles, (a.Poles, a.OccPoles))
        if panel is not None:
            checks.expect("panel shows bound and OCC", "proven bound" in panel.info.text() and "OCC" in
                          panel.info.text(), panel.info.text())
            poles = a.Poles
            panel.tolerance.setValue(a.Tolerance * 0.5)  # still above the cloud's noise
            testing.settle()
            checks.expect("live preview: tighter tolerance, more poles", a.Poles > poles and a.Bound <= a.Tolerance,
                          (poles, a.Poles, a.Bound))
            checks.expect("panel follows", str(a.Poles) in panel.info.text(), panel.info.text())
            checks.expect("no oscillation", a.LengthRatio < 1.05, a.LengthRatio)
        vp = a.ViewObject.Proxy
        n = a.PointCount
        checks.expect("whiskers drawn, one a point", vp.whiskers.coordIndex.getNum() == 3 * n,
                      (vp.whiskers.coordIndex.getNum(), n))
        checks.expect("whisker colours, one a point", vp.whisker_material.diffuseColor.getNum() == n)
        checks.expect("points drawn", vp.markers.numPoints.getValue() == n)
        accept(doc, panel, undo)
        checks.expect("echoed for macros", "make_approximate" in _console_text(), "")
    with checks.step("CAGD_Interpolate"):
        made, undo, panel = run(doc, InterpolateCommand)
        i = objs["interp"] = made[0] if made else None
        checks.expect("valid interpolation", i is not None and not commands.failed_objects(made))
        checks.expect("through every vertex", i.PointCount == 7 and i.Bound <= 1e-9, (i.PointCount, i.Bound))
        accept(doc, panel, undo)
    with checks.step("CAGD_Fair"):
        made, undo, panel = run(doc, FairCommand)
        f = objs["fair"] = made[0] if made else None
        checks.expect("valid fairing", f is not None and not commands.failed_objects(made),
                      f.getStatusString() if f else "")
        checks.expect("within its tolerance", f.Bound <= f.Tolerance, (f.Bound, f.Tolerance))
        vp = f.ViewObject.Proxy
        counts = [teeth.coordIndex.getNum() for _, teeth, _, _ in vp.comb_nodes]
        checks.expect("combs before and after drawn", counts == [3 * f.CombTeeth] * 2, counts)
        checks.expect("combs shown", all(sw.whichChild.getValue() == 0 for *_, sw in vp.comb_nodes))
        if panel is not None:
            checks.expect("panel has the weight", panel.weight is not None)
        accept(doc, panel, undo)
    with checks.step("CAGD_FFD"):
        made, undo, panel = run(doc, FFDCommand)
        d = objs["ffd"] = made[0] if made else None
        checks.expect("valid lattice", d is not None and not commands.failed_objects(made))
        checks.expect("three faces deformed", d.DeformedFaces == 3, d.DeformedFaces)
        vp = d.ViewObject.Proxy
        checks.expect("lattice points drawn", vp.markers.numPoints.getValue() == len(d.LatticePoints) == 18)
        checks.expect("lattice net drawn", vp.lines.coordIndex.getNum() > 18, vp.lines.coordIndex.getNum())
        checks.expect("source hidden", not d.Source.ViewObject.Visibility)
        if panel is not None:
            checks.expect("table rows", panel.table.rowCount() == 18, panel.table.rowCount())
            top = 17  # (2, 2, 1): the last point
            area = d.Shape.Area
            panel.table.item(top, 5).setText(f"{d.LatticePoints[top].z + 12:.6g}")
            testing.settle()
            checks.expect("table edit previews", abs(d.Shape.Area - area) > 1e-3 and "Invalid" not in d.State,
                          (area, d.Shape.Area))
            panel.table.setCurrentCell(4, 3)
            testing.settle()
            checks.expect("dragger on the current point", vp.dragger is not None and vp.dragger_index == 4)
            p = d.LatticePoints[4]
            vp.dragger.translation.setValue(p.x, p.y + 8.0, p.z + 6.0)
            area = d.Shape.Area
            vp._finished(None, vp.dragger)  # what Coin calls when the drag ends
            testing.settle()
            # Coin's dragger holds single floats: the drop is the target to float32 rounding (2^-24 relative,
            # coordinates <= 60 here)
            f32 = 60 * 2.0 ** -24
            checks.expect("drop moves the point", abs(d.LatticePoints[4].z - (p.z + 6.0)) <= f32,
                          d.LatticePoints[4])
            checks.expect("drop deforms the shape", abs(d.Shape.Area - area) > 1e-3, (area, d.Shape.Area))
        accept(doc, panel, undo)
        checks.expect("dragger removed", vp.dragger is None)
        checks.expect("edits kept after OK", abs(d.LatticePoints[4].y - (p.y + 8.0)) <= f32)
    with checks.step("CAGD_FFD: Cancel"):
        FFDCommand.prepare_test(doc)
        snap = testing.snapshot(doc)
        src = doc.Objects[-1]
        made, undo, panel = run(doc, FFDCommand, select=False)
        checks.expect("panel open", panel is not None and len(made) == 1)
        checks.expect("source hidden while editing", not src.ViewObject.Visibility)
        if panel is not None:
            panel.table.item(3, 3).setText("-40")
            testing.settle()
            panel.reject()
        testing.settle()
        checks.expect("document as it was", not testing.diff(snap, testing.snapshot(doc)),
                      testing.diff(snap, testing.snapshot(doc))[:3])
        checks.expect("no undo step", doc.UndoCount == undo, doc.UndoCount - undo)
        checks.expect("source visible again", src.ViewObject.Visibility)
        doc.removeObject(src.Name)
    with checks.step("CAGD_Areas"):
        made, undo, panel = run(doc, AreasCommand)
        r = objs["areas"] = made[0] if made else None
        checks.expect("valid region", r is not None and not commands.failed_objects(made))
        checks.expect("area and bound", r.Area > 0 and 0 <= r.AreaBound < 1e-6, (r.Area, r.AreaBound))
        checks.expect("beside OCC", abs(r.AreaDifference) <= 1e-6 * r.Area, r.AreaDifference)
        checks.expect("figures in the Report view", "OCC" in testing.report_text() and
                      f"{r.Area:.10g}" in testing.report_text())
        if panel is not None:
            checks.expect("panel shows the figures", "centroid" in panel.info.text(), panel.info.text())
        accept(doc, panel, undo)
    with checks.step("nothing selected"):
        Gui.Selection.clearSelection()
        snap = testing.snapshot(doc)
        for cls in (ApproximateCommand, InterpolateCommand, FairCommand, FFDCommand, AreasCommand):
            Gui.runCommand(cls.NAME)
        testing.settle()
        text = testing.report_text()
        checks.expect("fit commands say what to select", "select vertices (in order), a sketch with points, "
                      "or a point cloud" in text)
        checks.expect("FFD says what to select", "select one Part object" in text)
        checks.expect("Areas says what to select", "select a planar face or a closed sketch" in text)
        checks.expect("document unchanged", not testing.diff(snap, testing.snapshot(doc)),
                      testing.diff(snap, testing.snapshot(doc))[:3])
    with checks.step("bad input"):
        a = objs["approx"]
        msg = checks.provoke("Tolerance must be > 0, got 0.0")
        length = a.Shape.Length
        a.Tolerance = 0.0
        doc.recompute()
        testing.settle()
        checks.expect("marked invalid", "Invalid" in a.State or "Error" in a.State, a.State)
        checks.expect("message in Report view", msg in testing.report_text())
        checks.expect("shape kept", abs(a.Shape.Length - length) < 1e-9)
        a.Tolerance = 0.05
        doc.recompute()
    with checks.step("progress and cancel"):
        check_progress(doc, objs["approx"])
    with checks.step("screenshots"):
        a, i, f, d, r = (objs[k] for k in ("approx", "interp", "fair", "ffd", "areas"))
        a.ViewObject.WhiskerScale = 0.0
        a.ViewObject.PointMarkerSize = 5  # 150 points: small markers leave the curve visible
        cloud = a.Sources[0][0]
        checks.expect("fit_whiskers.png", shot(doc, "fit_whiskers.png", [a]))
        checks.expect("fit_fair.png", shot(doc, "fit_fair.png", [f]))
        checks.expect("fit_ffd.png", shot(doc, "fit_ffd.png", [d], iso=True))
        sk = r.Source[0]
        sk.ViewObject.LineColor = (0.1, 0.3, 0.85)  # a sketch's default white vanishes on white
        sk.ViewObject.LineWidth = 2.0
        region = doc.addObject("Part::Face", "RegionFace")
        region.Sources = [sk]
        doc.recompute()
        region.ViewObject.ShapeColor = (0.7, 0.82, 0.95)
        checks.expect("fit_areas.png", shot(doc, "fit_areas.png", [r, sk, region]))
        checks.expect("fit_icons.png", icons_strip(["CAGD_Interpolate", "CAGD_Approximate", "CAGD_Fair", "CAGD_FFD",
                                                   "CAGD_Areas", "CAGD_BSplineCurve"],
                                                  os.path.join(testing.screenshot_folder(), "fit_icons.png")))
        checks.expect("cloud exists", cloud is not None)
    with checks.step("save and reopen"):
        names = {k: o.Name for k, o in objs.items()}
        figures = {k: _figures(o) for k, o in objs.items()}
        region_area = (objs["areas"].Area, objs["areas"].AreaBound)
        path = os.path.join(tempfile.mkdtemp(), "toolkit.FCStd")
        doc.saveAs(path)
        FreeCAD.closeDocument(doc.Name)
        doc2 = FreeCAD.openDocument(path)
        for o in doc2.Objects:
            o.touch()
        doc2.recompute()
        for k, name in names.items():
            o = doc2.getObject(name)
            checks.expect(f"{k} recomputes", o is not None and "Invalid" not in o.State, o.State if o else None)
            if k != "areas":
                checks.expect(f"{k}: same figures", _figures(o) == figures[k], (_figures(o), figures[k]))
            else:  # the sketch solver re-solves on reopen: its geometry may move by an ulp, the area by its bound
                checks.expect("areas: same area", abs(o.Area - region_area[0]) <= 2 * region_area[1],
                              (o.Area, region_area))
        checks.expect("view providers rebuilt", hasattr(doc2.getObject(names["approx"]).ViewObject.Proxy,
                                                        "whiskers") and
                      hasattr(doc2.getObject(names["ffd"]).ViewObject.Proxy, "lines"))
    return checks.results()


def check_progress(doc, a):
    """A recompute under FreeCAD's progress bar (shown at once: delay 0) ends valid; one cancelled by the user
    keeps the last shape, marks the object and says "cancelled" in the Report view."""
    from cagd_wb import compat
    from cagd_wb.core.progress import Cancellation
    from cagd_wb.features import base
    original = base.ProxyBase.progress
    shown = []

    class Watched(compat.FreeCADProgress):
        def report(self, done, total):
            super().report(done, total)
            shown.append(self.indicator is not None or self.status_bar is not None)

    try:
        base.ProxyBase.progress = lambda self, obj: Watched(f"{obj.Label}: recompute", delay=0.0)
        a.Tolerance = 0.04
        doc.recompute()
        testing.settle()
        checks.expect("recompute under the progress bar is valid", "Invalid" not in a.State, a.State)
        checks.expect("the fit's rounds drove the progress bar", shown and all(shown), shown)
        length, bound = a.Shape.Length, a.Bound
        msg = checks.provoke(f"{a.Label}: recompute: cancelled")
        base.ProxyBase.progress = lambda self, obj: Cancellation(f"{obj.Label}: recompute", cancel_after=2)
        a.Tolerance = 0.03
        doc.recompute()
        testing.settle()
        checks.expect("cancelled: marked", "Invalid" in a.State or "Error" in a.State, a.State)
        checks.expect("cancelled: the last shape stays", a.Shape.Length == length and a.Bound == bound)
        checks.expect("cancelled: one Report line", testing.report_text().count(
            f"{a.Label}: recompute cancelled; the last good shape is kept") == 1)
        checks.expect("cancelled: the error names it", msg in a.getStatusString(), a.getStatusString())
    finally:
        base.ProxyBase.progress = original
    a.Tolerance = 0.05
    doc.recompute()
    checks.expect("recomputes again after a cancel", "Invalid" not in a.State, a.State)


def _figures(o):
    if o is None:
        return None
    if "Bound" in o.PropertiesList:
        return (o.Bound, o.Poles, o.OccPoles)
    if "LatticePoints" in o.PropertiesList:
        return (len(o.LatticePoints), round(o.Shape.Area, 9))
    return (o.Area, o.AreaBound)


def _console_text():
    """The Python console's text (echoed commands land there)."""
    from cagd_wb import compat
    _, _, QtWidgets = compat.qt()
    for w in Gui.getMainWindow().findChildren(QtWidgets.QPlainTextEdit):
        if w.objectName() == "Python console":
            return w.toPlainText()
    return ""


launch.run_in_gui(main)

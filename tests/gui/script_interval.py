"""GUI script of tests/gui/test_interval_gui.py: tolerance band commands, panels, view providers, screenshot.

1. CAGD_ToleranceBand on an edge: one object, valid, planar, envelope a closed wire, boxes and center drawn
   (Coin nodes), the proven width within Tolerance + 2 Zone, one undo step; the panel previews live
2. the band follows its edge: moving a pole of the source recomputes the band
3. CAGD_CheckInBand with a probe that leaves the band: exits marked, verdict with a distance, red parts
4. bad input: nothing selected; a zero tolerance (message in the Report view, shape kept)
5. save, reopen, recompute
6. screenshot into $CAGD_SCREENSHOTS (docs/images): interval_band.png (the band, its boxes, the probe leaving)
"""
import os
import tempfile

import FreeCAD
import FreeCADGui as Gui

from cagd_wb.gui import launch, testing

checks = testing.Checks()


def main():
    from cagd_wb.features import interval as fi
    from cagd_wb.gui import commands
    from cagd_wb.gui.cmd_interval import CheckInBandCommand, ToleranceBandCommand
    Gui.activateWorkbench("CagdWorkbench")
    doc = FreeCAD.newDocument("Interval")
    band = None
    with checks.step("tolerance band command"):
        ToleranceBandCommand.prepare_test(doc)
        before, undo = {o.Name for o in doc.Objects}, doc.UndoCount
        Gui.runCommand(ToleranceBandCommand.NAME)
        testing.settle()
        made = commands.new_objects(doc, before)
        checks.expect("one object", len(made) == 1, [o.Name for o in made])
        band = made[0]
        checks.expect("valid", not commands.failed_objects(made), band.getStatusString())
        checks.expect("planar band", band.Planar)
        checks.expect("envelope is a closed wire", band.Shape.ShapeType == "Wire" and band.Shape.isClosed(),
                      band.Shape.ShapeType)
        bound = band.Tolerance + 2 * band.Zone * 2 ** 0.5
        checks.expect("proven width within Tolerance + zone", 0 < band.MaxWidth <= bound, (band.MaxWidth, bound))
        vp = band.ViewObject.Proxy
        checks.expect("center curve drawn", vp.center_coords.point.getNum() > 10, vp.center_coords.point.getNum())
        checks.expect("boxes drawn", vp.box_lines.coordIndex.getNum() > 20, vp.box_lines.coordIndex.getNum())
        panel = commands.active_panel()
        checks.expect("task panel open", panel is not None)
        if panel is not None:
            panel.zone.setValue(2.0)
            panel.tolerance.setValue(0.05)
            testing.settle()
            checks.expect("live preview", abs(band.Zone - 2.0) < 1e-12 and "Invalid" not in band.State,
                          band.getStatusString())
            checks.expect("panel shows pieces", "pieces" in panel.info.text(), panel.info.text())
            panel.accept()
        testing.settle()
        checks.expect("one undo step", doc.UndoCount == undo + 1, doc.UndoCount - undo)
    src = band.Source[0] if band is not None else None
    with checks.step("band follows its edge"):
        geom = src.Shape.Edges[0].Curve
        old_len = band.Shape.Length
        geom.setPole(3, FreeCAD.Vector(60, -45, 0))
        src.Shape = geom.toShape()
        doc.recompute()
        checks.expect("recomputed", "Invalid" not in band.State and abs(band.Shape.Length - old_len) > 1e-3,
                      (band.Shape.Length, old_len))
        geom.setPole(3, FreeCAD.Vector(60, -25, 0))
        src.Shape = geom.toShape()
        doc.recompute()
    chk = None
    with checks.step("check in band command"):
        probe = doc.getObject("BandTestProbe")
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, band.Name)
        Gui.Selection.addSelection(doc.Name, probe.Name, "Edge1")
        before, undo = {o.Name for o in doc.Objects}, doc.UndoCount
        Gui.runCommand(CheckInBandCommand.NAME)
        testing.settle()
        made = commands.new_objects(doc, before)
        checks.expect("one object", len(made) == 1, [o.Name for o in made])
        chk = made[0]
        checks.expect("valid", not commands.failed_objects(made), chk.getStatusString())
        checks.expect("probe leaves the band", not chk.Inside, chk.Verdict)
        checks.expect("exit points marked", len(chk.ExitPoints) >= 1 and
                      chk.ViewObject.Proxy.markers.numPoints.getValue() == len(chk.ExitPoints), len(chk.ExitPoints))
        checks.expect("verdict names where and how far", "leaves the band at" in chk.Verdict and
                      "largest distance" in chk.Verdict, chk.Verdict)
        checks.expect("distance reported", chk.MaxDistance > 0, chk.MaxDistance)
        checks.expect("outside parts drawn", len(chk.Shape.Edges) >= 1, len(chk.Shape.Edges))
        checks.expect("verdict in the Report view", "leaves the band" in testing.report_text())
        panel = commands.active_panel()
        checks.expect("task panel open", panel is not None)
        if panel is not None:
            checks.expect("panel shows the verdict", "leaves" in panel.info.text(), panel.info.text())
            panel.accept()
        testing.settle()
        checks.expect("one undo step", doc.UndoCount == undo + 1, doc.UndoCount - undo)
        # The source itself lies in its band.
        inner = fi.make_check(doc, band, (src, "Edge1"), name="SelfCheck")
        doc.recompute()
        checks.expect("source inside its band", inner.Inside, inner.Verdict)
        probe.ViewObject.LineColor = (0.1, 0.6, 0.1)
        probe.ViewObject.LineWidth = 2.0
        src.ViewObject.LineColor = (0.3, 0.3, 0.3)
        Gui.Selection.clearSelection()
        checks.expect("screenshot", testing.screenshot(doc, "interval_band.png", [band, probe, chk], size=(1200, 520)))
        for o in doc.Objects:
            o.ViewObject.Visibility = True
    with checks.step("two edges: two bands, Cancel removes both"):
        snap = testing.snapshot(doc)
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, src.Name, "Edge1")
        Gui.Selection.addSelection(doc.Name, "BandTestProbe", "Edge1")
        before = {o.Name for o in doc.Objects}
        Gui.runCommand(ToleranceBandCommand.NAME)
        testing.settle()
        made = commands.new_objects(doc, before)
        checks.expect("two bands", len(made) == 2 and not commands.failed_objects(made), [o.Name for o in made])
        panel = commands.active_panel()
        checks.expect("panel open", panel is not None)
        if panel is not None:
            panel.reject()
        testing.settle()
        checks.expect("cancel: document unchanged", not testing.diff(snap, testing.snapshot(doc)),
                      testing.diff(snap, testing.snapshot(doc)))
    with checks.step("bad input"):
        Gui.Selection.clearSelection()
        snap = testing.snapshot(doc)
        Gui.runCommand(ToleranceBandCommand.NAME)
        Gui.runCommand(CheckInBandCommand.NAME)
        testing.settle()
        checks.expect("nothing selected: message", "select one edge to put a tolerance band around"
                      in testing.report_text() and "select one tolerance band and one edge" in testing.report_text())
        checks.expect("nothing selected: unchanged", not testing.diff(snap, testing.snapshot(doc)))
        msg = checks.provoke("Tolerance: must be a finite number > 0, got 0.0")
        shape_len = band.Shape.Length
        band.Tolerance = 0.0
        doc.recompute()
        testing.settle()
        checks.expect("zero tolerance: marked invalid", "Invalid" in band.State or "Error" in band.State, band.State)
        checks.expect("zero tolerance: message in Report view", msg in testing.report_text())
        checks.expect("shape kept", abs(band.Shape.Length - shape_len) < 1e-9)
        band.Tolerance = 0.05
        doc.recompute()
    with checks.step("save and reopen"):
        names = (band.Name, chk.Name)
        path = os.path.join(tempfile.mkdtemp(), "interval.FCStd")
        doc.saveAs(path)
        FreeCAD.closeDocument(doc.Name)
        doc2 = FreeCAD.openDocument(path)
        b2, c2 = doc2.getObject(names[0]), doc2.getObject(names[1])
        b2.Zone = 1.5
        doc2.recompute()
        checks.expect("restored band recomputes", "Invalid" not in b2.State and b2.Pieces >= 1, b2.State)
        checks.expect("restored check recomputes", "Invalid" not in c2.State and c2.Verdict, c2.State)
        checks.expect("restored view providers", hasattr(b2.ViewObject.Proxy, "center_coords") and
                      hasattr(c2.ViewObject.Proxy, "markers"))
    return checks.results()


launch.run_in_gui(main)

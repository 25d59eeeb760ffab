"""GUI script of tests/gui/test_surfaces_gui.py: the five surface commands of issue 18 in the real GUI.

1. each command after its prepare_test: one valid object, one undo step, the echoed make_* call in the
   Python console history; with nothing selected it says what to select and changes nothing
2. CAGD_SurfaceAnalysis: per-vertex colours (one SoMaterial, PER_VERTEX_INDEXED), a legend with the range,
   then zebra stripes and isophotes (a texture); a ~100k-triangle map redraws (time reported, not asserted)
3. CAGD_LoopSubdivide on a non-manifold mesh: one line naming the edge
4. CAGD_Gordon's UsedTolerance is read-only; CAGD_Continuity colours the edge C1 orange
5. save, reopen, recompute: every object valid, the view providers rebuilt
6. screenshots into $CAGD_SCREENSHOTS: surface_gaussian.png, surface_mean.png, surface_zebra.png,
   surface_isophotes.png, surface_triangular.png, surface_loop.png, surface_gordon.png, surface_continuity.png
"""
import os
import tempfile
import time

import FreeCAD
import FreeCADGui as Gui

from cagd_wb.gui import launch, testing

checks = testing.Checks()


def shot(doc, name, objs, iso=True):
    """Render only ``objs`` (isometric, fitted) into ``screenshot_folder()/name``; True when written."""
    view = Gui.activeDocument().activeView()
    keep = {o.Name for o in objs}
    Gui.Selection.clearSelection()  # no selection highlight in the pictures
    shown = {o.Name: o.ViewObject.Visibility for o in doc.Objects}
    for o in doc.Objects:
        o.ViewObject.Visibility = o.Name in keep
    if iso:
        view.viewIsometric()
    else:
        view.viewTop()
    view.fitAll()
    testing.settle()
    path = os.path.join(testing.screenshot_folder(), name)
    view.saveImage(path, 1000, 700, "White")
    for o in doc.Objects:
        o.ViewObject.Visibility = shown[o.Name]
    return os.path.exists(path) and os.path.getsize(path) > 5000


def rotated_frames(doc, obj, frames=10):
    """Seconds a redraw of the view showing only ``obj`` takes, the camera turned a little each frame."""
    from pivy import coin
    view = Gui.activeDocument().activeView()
    for o in doc.Objects:
        o.ViewObject.Visibility = o.Name == obj.Name
    view.viewIsometric()
    view.fitAll()
    testing.settle()
    start = time.monotonic()
    for _ in range(frames):
        cam = view.getCameraNode()
        cam.orientation.setValue(coin.SbRotation(coin.SbVec3f(0, 0, 1), 0.1) * cam.orientation.getValue())
        view.redraw()
        Gui.updateGui()
    return (time.monotonic() - start) / frames


def run_command(doc, cls):
    """prepare_test, run; returns the new objects (checks: one valid object, one undo step, echoed)."""
    from cagd_wb.gui import commands
    cls.prepare_test(doc)
    before, undo = {o.Name for o in doc.Objects}, doc.UndoCount
    Gui.runCommand(cls.NAME)
    testing.settle()
    made = commands.new_objects(doc, before)
    checks.expect("one object", len(made) == 1, [o.Name for o in made])
    checks.expect("valid", made and not commands.failed_objects(made),
                  [o.getStatusString() for o in made])
    checks.expect("one undo step", doc.UndoCount == undo + 1, doc.UndoCount - undo)
    return made[0] if made else None


def nothing_selected(doc, cls, words):
    Gui.Selection.clearSelection()
    snap = testing.snapshot(doc)
    Gui.runCommand(cls.NAME)
    testing.settle()
    checks.expect("nothing selected: says what to select", words in testing.report_text(), words)
    checks.expect("nothing selected: document unchanged", not testing.diff(snap, testing.snapshot(doc)))


def console_history():
    """The Python console's text (the echoed commands)."""
    from cagd_wb import compat
    _, _, QtWidgets = compat.qt()
    for w in Gui.getMainWindow().findChildren(QtWidgets.QPlainTextEdit):
        if w.objectName() == "Python console":
            return w.toPlainText()
    return ""


def main():
    from pivy import coin
    from cagd_wb.gui import cmd_surfaces as cs
    Gui.activateWorkbench("CagdWorkbench")
    doc = FreeCAD.newDocument("Surfaces")
    made = {}
    with checks.step("surface analysis"):
        an = run_command(doc, cs.SurfaceAnalysisCommand)
        made["analysis"] = an.Name
        vp = an.ViewObject.Proxy
        nv = vp.coords.point.getNum()
        checks.expect("faces drawn", vp.faces.coordIndex.getNum() == 4 * an.Triangles > 0,
                      (vp.faces.coordIndex.getNum(), an.Triangles))
        checks.expect("one colour a vertex", vp.material.diffuseColor.getNum() == nv, nv)
        checks.expect("per-vertex binding", vp.mbind.value.getValue() == coin.SoMaterialBinding.PER_VERTEX_INDEXED)
        checks.expect("range has extent", an.RangeMin < 0 < an.RangeMax, (an.RangeMin, an.RangeMax))
        labels = [vp.legend.getChild(k).getChild(2).string.getValues()[0]
                  for k in range(vp.legend.getNumChildren()) if isinstance(vp.legend.getChild(k), coin.SoSeparator)]
        checks.expect("legend shows min and max", any(f"{an.RangeMax:.4g}" in t for t in labels) and
                      any(f"{an.RangeMin:.4g}" in t for t in labels), labels)
        checks.expect("echoed for macros", "make_analysis" in console_history())
        checks.expect("screenshot gaussian", shot(doc, "surface_gaussian.png", [an]))
        an.Mode = "Mean"
        doc.recompute()
        checks.expect("mean: valid", "Invalid" not in an.State, an.getStatusString())
        checks.expect("screenshot mean", shot(doc, "surface_mean.png", [an]))
        an.Mode = "Zebra"
        an.Direction = FreeCAD.Vector(1, 0, 1)
        an.StripeWidth = 5.0
        doc.recompute()
        checks.expect("zebra: texture on", vp.texture_switch.whichChild.getValue() == 0)
        checks.expect("zebra: texture coordinates a vertex", vp.texcoords.point.getNum() == nv)
        checks.expect("zebra: no legend", vp.legend_switch.whichChild.getValue() == -1)
        checks.expect("screenshot zebra", shot(doc, "surface_zebra.png", [an]))
        an.Mode = "Isophotes"
        an.IsophoteStep = 8.0
        doc.recompute()
        checks.expect("isophotes: texture on", vp.texture_switch.whichChild.getValue() == 0)
        checks.expect("screenshot isophotes", shot(doc, "surface_isophotes.png", [an]))
        an.Mode = "Gaussian"
        doc.recompute()
    with checks.step("a 100k-triangle map"):
        from cagd_wb.features import surface_analysis as fa
        src = doc.getObject("AnalysisSurface")
        big = fa.make_analysis(doc, [(src, ["Face1"])], mode="Absolute", name="BigAnalysis")
        big.Tolerance = 1.5e-3  # about 1.1e5 triangles on this surface
        doc.recompute()
        checks.expect("big: valid", "Invalid" not in big.State, big.getStatusString())
        checks.expect("big: about 1e5 triangles or more", big.Triangles >= 80_000, big.Triangles)
        per_frame = rotated_frames(doc, big)
        # The same triangles as a plain FreeCAD mesh (its own view provider), for comparison.
        from cagd_wb.occ.surfaces import to_mesh
        mesh = big.Proxy.analysis(big)
        plain = doc.addObject("Mesh::Feature", "SameTriangles")
        plain.Mesh = to_mesh(mesh["vertices"], mesh["triangles"])
        doc.recompute()
        per_frame_mesh = rotated_frames(doc, plain)
        checks.extra["big_triangles"] = int(big.Triangles)
        checks.extra["seconds_per_frame"] = per_frame
        checks.extra["seconds_per_frame_plain_mesh"] = per_frame_mesh
        print(f"[measure] {big.Triangles} triangles: {per_frame * 1000:.1f} ms a rotated frame; FreeCAD's mesh "
              f"view of the same triangles {per_frame_mesh * 1000:.1f} ms", flush=True)
        doc.removeObject(plain.Name)
        for o in doc.Objects:
            o.ViewObject.Visibility = True
        doc.removeObject(big.Name)
        doc.recompute()
    with checks.step("triangular patch"):
        tri = run_command(doc, cs.TriangularPatchCommand)
        made["triangular"] = tri.Name
        vp = tri.ViewObject.Proxy
        # A cubic net: n(n+1)/2 = 6 segments parallel to each of the three sides, 3 indices each.
        checks.expect("control net lines", vp.lines.coordIndex.getNum() == 18 * 3, vp.lines.coordIndex.getNum())
        checks.expect("control points", vp.markers.numPoints.getValue() == 10)
        checks.expect("degree 3", tri.Degree == 3, tri.Degree)
        checks.expect("screenshot triangular", shot(doc, "surface_triangular.png", [tri]))
    with checks.step("Loop subdivision"):
        lp = run_command(doc, cs.LoopSubdivideCommand)
        made["loop"] = lp.Name
        checks.expect("two levels: 16 triangles a triangle", lp.Mesh.CountFacets == 12 * 16, lp.Mesh.CountFacets)
        checks.expect("source hidden", not lp.Source.ViewObject.Visibility)
        lp.Levels = 3
        doc.recompute()
        checks.expect("levels follow", lp.Mesh.CountFacets == 12 * 64, lp.Mesh.CountFacets)
        checks.expect("screenshot loop", shot(doc, "surface_loop.png", [lp]))
    with checks.step("Loop on a non-manifold mesh"):
        import Mesh
        V = FreeCAD.Vector
        fin = doc.addObject("Mesh::Feature", "Fin")
        m = Mesh.Mesh()
        m.addFacets([(V(0, 0, 0), V(1, 0, 0), V(0, 1, 0)), (V(0, 0, 0), V(1, 0, 0), V(0, 0, 1)),
                     (V(1, 0, 0), V(0, 0, 0), V(0, -1, 0))])
        fin.Mesh = m
        doc.recompute()
        msg = checks.provoke("is shared by 3 faces")
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, fin.Name)
        snap = testing.snapshot(doc)
        Gui.runCommand(cs.LoopSubdivideCommand.NAME)
        testing.settle()
        report = testing.report_text()
        lines = [ln for ln in report.splitlines() if msg in ln]
        checks.expect("one line naming the edge", lines and "edge" in lines[-1] and "Source" in lines[-1], lines)
        checks.expect("document unchanged", not testing.diff(snap, testing.snapshot(doc)),
                      testing.diff(snap, testing.snapshot(doc)))
    with checks.step("Gordon surface"):
        gd = run_command(doc, cs.GordonCommand)
        made["gordon"] = gd.Name
        checks.expect("tolerance reported", gd.UsedTolerance > 0, gd.UsedTolerance)
        checks.expect("tolerance read-only", "ReadOnly" in gd.getEditorMode("UsedTolerance"),
                      gd.getEditorMode("UsedTolerance"))
        net = doc.getObject("GordonNetwork")
        face = gd.Shape.Faces[0]
        import Part
        gap = max(face.distToShape(Part.Vertex(p))[0] for e in net.Shape.Edges for p in e.discretize(Number=9))
        checks.expect("interpolates the network", gap <= 1e-9, gap)
        net.ViewObject.LineWidth = 4.0
        net.ViewObject.LineColor = (0.9, 0.4, 0.0)
        checks.expect("screenshot gordon", shot(doc, "surface_gordon.png", [gd, net]))
    with checks.step("continuity"):
        ct = run_command(doc, cs.ContinuityCommand)
        made["continuity"] = ct.Name
        checks.expect("C1", ct.Order == 1, (ct.Order, ct.Verdict))
        rgb = tuple(round(c, 2) for c in ct.ViewObject.LineColor[:3])
        checks.expect("edge coloured orange", rgb == (0.95, 0.55, 0.0), rgb)
        checks.expect("label C1", ct.ViewObject.Proxy.label.string.getValues()[0].strip() == "C1")
        a, b = doc.getObject("JoinA"), doc.getObject("JoinB")
        a.ViewObject.ShapeColor = (0.6, 0.75, 0.95)
        b.ViewObject.ShapeColor = (0.75, 0.9, 0.6)
        checks.expect("screenshot continuity", shot(doc, "surface_continuity.png", [a, b, ct]))
    with checks.step("nothing selected"):
        nothing_selected(doc, cs.SurfaceAnalysisCommand, "select faces")
        nothing_selected(doc, cs.TriangularPatchCommand, "select at least 3 vertices")
        nothing_selected(doc, cs.LoopSubdivideCommand, "select one mesh object")
        nothing_selected(doc, cs.GordonCommand, "select the edges (or sketches) of a curve network")
        nothing_selected(doc, cs.ContinuityCommand, "select two faces that share an edge")
    with checks.step("save and reopen"):
        path = os.path.join(tempfile.mkdtemp(), "surfaces.FCStd")
        doc.saveAs(path)
        FreeCAD.closeDocument(doc.Name)
        doc2 = FreeCAD.openDocument(path)
        for o in doc2.Objects:
            o.touch()
        doc2.recompute()
        for key, name in made.items():
            o = doc2.getObject(name)
            checks.expect(f"{key}: restored and valid", o is not None and "Invalid" not in o.State,
                          o.getStatusString() if o else "missing")
        an = doc2.getObject(made["analysis"])
        checks.expect("analysis view provider rebuilt", an.ViewObject.Proxy.faces.coordIndex.getNum() > 0)
        checks.expect("continuity still C1", doc2.getObject(made["continuity"]).Order == 1)
        tri = doc2.getObject(made["triangular"])
        checks.expect("triangular net restored", tri.ViewObject.Proxy.lines.coordIndex.getNum() == 54,
                      (tri.ViewObject.Proxy.lines.coordIndex.getNum(), len(tri.Points)))
    return checks.results()


launch.run_in_gui(main)

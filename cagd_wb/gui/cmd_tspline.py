"""T-spline commands (seed §15.7).

- ``CAGD_TSpline``: a T-spline from the selected B-spline face (odd degrees, e.g. cubic), or with nothing
  selected a default domed bicubic patch; its control-net panel opens (edit points and weights, drag them
  in the 3D view, insert control points on edges, export .json).
- ``CAGD_TSplineToBSpline``: the selected T-spline as a Part shell of B-spline faces (exact, §15.7.6), a plain
  Part feature ready for STEP/IGES/BREP export.
- ``CAGD_TSplineImport``: a T-spline from a cagd-tmesh ``.json``, a Rhino / Fusion ``.tsm`` (TS0200) or the
  workbench's own ``.ctsm``; a missing or bad file gives a message naming the file, line and record.

Editing an existing T-spline (double-click, or "Edit control net" in its context menu) opens the same panel;
inserting control points and exporting .json are in that panel and in the context menu, as they change or
read an object rather than create one. Every command echoes a ``cagd_wb.features.tspline`` call inside one
transaction (one undo step, replayable as a macro).
"""
import os
import tempfile

from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.features.base import is_proxy
from cagd_wb.gui import commands
from cagd_wb.gui.commands import CreateCommand, link_expr, obj_expr

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD T-splines")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "T-splines")]
ORDER = 60


class TSplineCommand(CreateCommand):
    NAME = "CAGD_TSpline"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_TSpline", "T-spline")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_TSpline",
                                "T-spline from the selected B-spline face (odd degrees), or a default bicubic\n"
                                "patch with nothing selected. Edit the control net, drag points, insert\n"
                                "control points on edges: the surface stays one exact B-spline face.")

    MODULE, MAKE, TITLE = "cagd_wb.features.tspline", "make_tspline", "T-spline"

    def arguments(self, doc):
        picked = complete_selection()
        faces = [(o, s) for o, s in picked if s.startswith("Face")]
        if not picked:
            return ""
        if len(faces) == 1 and len(picked) == 1:
            return f"face={link_expr(*faces[0])}"
        raise SelectionError("select one B-spline face (or nothing, for a default patch); "
                             f"{len(picked)} items selected")

    @classmethod
    def prepare_test(cls, doc):
        """A cubic B-spline face (Part feature), selected."""
        import FreeCAD
        import Part
        surf = Part.BSplineSurface()
        poles = [[FreeCAD.Vector(10 * i, 10 * j, 3.0 * ((i + j) % 3)) for j in range(5)] for i in range(5)]
        surf.buildFromPolesMultsKnots(poles, [4, 1, 4], [4, 1, 4], [0, 0.5, 1], [0, 0.5, 1], False, False, 3, 3)
        feat = doc.addObject("Part::Feature", "TSplineSourceFace")
        feat.Shape = surf.toShape()
        commands.select(doc, (feat, "Face1"))


class TSplineToBSplineCommand(CreateCommand):
    NAME = "CAGD_TSplineToBSpline"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_TSplineToBSpline", "T-spline to B-spline faces")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_TSplineToBSpline",
                                "Select a T-spline: makes a Part shell of B-spline faces equal to it (exact,\n"
                                "§15.7.6), a plain Part feature for STEP / IGES / BREP export.")

    MODULE, MAKE, TITLE = "cagd_wb.features.tspline", "make_bspline_faces", "T-spline to B-spline faces"
    EDIT = False

    def arguments(self, doc):
        picked = [o for o, _ in complete_selection()]
        ts = [o for o in picked if is_proxy(o, "CAGD::TSpline")]
        if len(ts) != 1 or len(picked) != 1:
            raise SelectionError(f"select one T-spline ({len(ts)} T-splines among {len(picked)} items selected)")
        return obj_expr(ts[0])

    @classmethod
    def prepare_test(cls, doc):
        from cagd_wb.features import tspline
        obj = tspline.make_tspline(doc, name="TSplineToConvert")
        tspline.insert_points(obj, [(0.25, 0.5)])
        commands.select(doc, obj)


class TSplineImportCommand(CreateCommand):
    NAME = "CAGD_TSplineImport"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_TSplineImport", "Import T-spline (.tsm, .json)")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_TSplineImport",
                                "Read a T-spline: Rhino / Fusion T-Splines .tsm (TS0200, any domain: holes,\n"
                                "concave corners), cagd-tmesh .json or .ctsm (docs/formats.md).")

    MODULE, MAKE, TITLE = "cagd_wb.features.tspline", "make_tspline", "Import T-spline"
    EDIT = False
    test_path = None  # set by prepare_test: the GUI test must not wait on a file dialog

    def run(self, doc):
        path = type(self).test_path
        type(self).test_path = None
        if path is None:
            from cagd_wb import compat
            _, _, QtWidgets = compat.qt()
            import FreeCADGui as Gui
            path, _ = QtWidgets.QFileDialog.getOpenFileName(Gui.getMainWindow(), "Import T-spline", "",
                                                            "T-splines (*.tsm *.json *.ctsm)")
            if not path:
                return
        check_file(path)
        name = os.path.splitext(os.path.basename(path))[0] or "TSpline"
        self.create(doc, self.call(doc, f"path={path!r}, name={name!r}"))

    @classmethod
    def prepare_test(cls, doc):
        from cagd_wb.core.tspline.samples import default_patch
        path = os.path.join(tempfile.mkdtemp(prefix="cagd_tsp_"), "imported.json")
        default_patch(20.0, 5).insert([(0.5, 0.25)]).save(path)
        cls.test_path = path


def check_file(path):
    """Read ``path`` once before anything is echoed, so that a missing or bad file is a message (FormatError
    names the file, line and record), never a traceback in the Python console."""
    from cagd_wb.core.tspline import TSpline
    from cagd_wb.errors import FormatError
    if not os.path.isfile(path):
        raise FormatError(f"cannot read {path}: no such file")
    TSpline.load(path)


COMMANDS = [TSplineCommand, TSplineToBSplineCommand, TSplineImportCommand]

# CAGD Workbench, App side (runs in freecadcmd too). FreeCAD exec's this file; keep it to a few lines.
# Registers the self-test module for `freecadcmd -t cagd_wb.selftest` once that module exists, and the
# Rhino / Fusion T-Splines importer (File -> Import / Open of .tsm).
import importlib.util
import FreeCAD

if importlib.util.find_spec("cagd_wb.selftest") is not None:
    FreeCAD.__unit_test__ += ["cagd_wb.selftest"]
FreeCAD.addImportType("T-Splines TS0200 (*.tsm)", "cagd_wb.features.import_tsm")

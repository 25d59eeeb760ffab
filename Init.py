# CAGD Workbench, App side (runs in freecadcmd too). FreeCAD exec's this file; keep it to a few lines.
# Registers the self-test module for `freecadcmd -t cagd_wb.selftest` once that module exists.
import importlib.util
import FreeCAD

if importlib.util.find_spec("cagd_wb.selftest") is not None:
    FreeCAD.__unit_test__ += ["cagd_wb.selftest"]

"""CAGD_TSplineSimplify in the real FreeCAD GUI under Xvfb (tests/gui/script_simplify.py), with its picture."""
from guitest import script_tests

run, test_exits_cleanly, test_no_traceback, test_every_check_passes, test_screenshots_written = script_tests(
    "script_simplify.py", min_checks=40, screenshots=["simplify.png"], timeout=900)

"""T-spline commands in the real FreeCAD GUI under Xvfb (tests/gui/script_tspline.py), with screenshots."""
from guitest import script_tests

run, test_exits_cleanly, test_no_traceback, test_every_check_passes, test_screenshots_written = script_tests(
    "script_tspline.py", min_checks=30, screenshots=['tspline.png', 'tspline_face.png'], timeout=600)

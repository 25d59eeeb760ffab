"""Quad-map commands in the real FreeCAD GUI under Xvfb (tests/gui/script_quadmap.py), with screenshots."""
from guitest import script_tests

run, test_exits_cleanly, test_no_traceback, test_every_check_passes, test_screenshots_written = script_tests(
    "script_quadmap.py", min_checks=20, screenshots=['quadmap_pencils.png', 'quadmap_warp.png'], timeout=240)

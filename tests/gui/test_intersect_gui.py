"""The intersection command in the real FreeCAD GUI under Xvfb (tests/gui/script_intersect.py), with screenshots."""
from guitest import script_tests

run, test_exits_cleanly, test_no_traceback, test_every_check_passes, test_screenshots_written = script_tests(
    "script_intersect.py", min_checks=25, screenshots=['intersect.png'], timeout=300)

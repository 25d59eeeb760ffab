"""The offset command in the real FreeCAD GUI under Xvfb (tests/gui/script_offset.py), with screenshots."""
from guitest import script_tests

run, test_exits_cleanly, test_no_traceback, test_every_check_passes, test_screenshots_written = script_tests(
    "script_offset.py", min_checks=15, screenshots=['offset_cusps.png'], timeout=300)

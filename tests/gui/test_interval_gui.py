"""The tolerance band commands in the real FreeCAD GUI under Xvfb (tests/gui/script_interval.py), with screenshots."""
from guitest import script_tests

run, test_exits_cleanly, test_no_traceback, test_every_check_passes, test_screenshots_written = script_tests(
    "script_interval.py", min_checks=15, screenshots=['interval_band.png'], timeout=300)

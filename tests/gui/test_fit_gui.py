"""The curve-toolkit commands of issue 17 in the real FreeCAD GUI under Xvfb (tests/gui/script_fit.py), with
screenshots (set $CAGD_SCREENSHOTS to keep them out of docs/images)."""
from guitest import script_tests

run, test_exits_cleanly, test_no_traceback, test_every_check_passes, test_screenshots_written = script_tests(
    "script_fit.py", min_checks=50,
    screenshots=["fit_whiskers.png", "fit_fair.png", "fit_ffd.png", "fit_areas.png", "fit_icons.png"], timeout=400)

"""The standard tests of a capability's GUI script (tests/gui/script_<name>.py), shared by its test module.

A module says ``run, test_exits_cleanly, test_no_traceback, test_every_check_passes, test_screenshots_written =
script_tests("script_x.py", min_checks=20, screenshots=["x.png"])``: one FreeCAD start for the module, and
the four checks every GUI script owes (clean exit, no unexpected traceback, every check ok, its screenshots
written by this run, in ``$CAGD_SCREENSHOTS`` or ``docs/images`` as the scripts write them).
"""
import os
import time

import pytest

from cagd_wb.gui import launch

HERE = os.path.dirname(os.path.abspath(__file__))


def screenshot_folder():
    return os.environ.get("CAGD_SCREENSHOTS") or os.path.join(launch.ROOT, "docs", "images")


def script_tests(script, min_checks, screenshots=(), timeout=300):
    @pytest.fixture(scope="module")
    def run():
        started = time.time()
        result = launch.run_freecad_gui(os.path.join(HERE, script), timeout=timeout)
        result.started = started
        return result

    def test_exits_cleanly(run):
        assert not run.timed_out, run.output[-3000:]
        assert run.returncode == 0, run.output[-3000:]
        assert run.results is not None, run.output[-3000:]

    def test_no_traceback(run):
        unexpected = launch.unexpected_tracebacks(run.output, (run.results or {}).get("expected_errors", []))
        assert not unexpected, "\n\n".join(unexpected)

    def test_every_check_passes(run):
        rows = (run.results or {}).get("checks", [])
        assert len(rows) > min_checks, f"only {len(rows)} checks ran"
        failed = [f"{r['name']}: {r['detail']}" for r in rows if not r["ok"]]
        assert not failed, "\n".join(failed)

    def test_screenshots_written(run):
        for name in screenshots:
            path = os.path.join(screenshot_folder(), name)
            assert os.path.getsize(path) > 5000, path
            assert os.path.getmtime(path) >= run.started - 1.0, f"{path} was not written by this run"

    return run, test_exits_cleanly, test_no_traceback, test_every_check_passes, test_screenshots_written

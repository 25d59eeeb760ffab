"""The intersection command in the real FreeCAD GUI under Xvfb (tests/gui/script_intersect.py), with a screenshot."""
import os

import pytest

from cagd_wb.gui import launch

HERE = os.path.dirname(os.path.abspath(__file__))


@pytest.fixture(scope="module")
def run():
    return launch.run_freecad_gui(os.path.join(HERE, "script_intersect.py"), timeout=300)


def test_exits_cleanly(run):
    assert not run.timed_out, run.output[-3000:]
    assert run.returncode == 0, run.output[-3000:]
    assert run.results is not None, run.output[-3000:]


def test_no_traceback(run):
    unexpected = launch.unexpected_tracebacks(run.output, (run.results or {}).get("expected_errors", []))
    assert not unexpected, "\n\n".join(unexpected)


def test_every_check_passes(run):
    rows = (run.results or {}).get("checks", [])
    assert len(rows) > 25, f"only {len(rows)} checks ran"
    failed = [f"{r['name']}: {r['detail']}" for r in rows if not r["ok"]]
    assert not failed, "\n".join(failed)


def test_screenshot_written(run):
    path = os.path.join(launch.ROOT, "docs", "images", "intersect.png")
    assert os.path.getsize(path) > 5000, path

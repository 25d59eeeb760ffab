"""The workbench in the real FreeCAD GUI under Xvfb: one FreeCAD start runs tests/gui/script_workbench.py.

The script activates the workbench, runs every command of every ``cagd_wb/gui/cmd_*.py`` module on a document
prepared by the command's ``prepare_test``, checks OK/Cancel/edit/undo/redo, macro replay, bad input, save and
reopen, and writes docs/images/workbench.png and taskpanel.png. Each check is a row in its JSON results.
"""
import ast
import os

import pytest

from cagd_wb.gui import launch

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "script_workbench.py")
GUI_DIR = os.path.join(launch.ROOT, "cagd_wb", "gui")


@pytest.fixture(scope="module")
def run():
    return launch.run_freecad_gui(SCRIPT, timeout=180)


def declared_commands():
    """Command names declared (``NAME = "CAGD_..."``) in the cmd_*.py modules, read without importing them."""
    names = []
    for fname in sorted(os.listdir(GUI_DIR)):
        if fname.startswith("cmd_") and fname.endswith(".py"):
            tree = ast.parse(open(os.path.join(GUI_DIR, fname), encoding="utf-8").read())
            for node in ast.walk(tree):
                if isinstance(node, ast.ClassDef):
                    for stmt in node.body:
                        if (isinstance(stmt, ast.Assign) and any(getattr(t, "id", "") == "NAME" for t in stmt.targets)
                                and isinstance(stmt.value, ast.Constant) and isinstance(stmt.value.value, str)):
                            names.append(stmt.value.value)
    return names


def test_freecad_exits_cleanly(run):
    assert not run.timed_out, run.output[-3000:]
    assert run.results is not None, "the script wrote no results:\n" + run.output[-3000:]
    assert "error" not in run.results, run.results.get("traceback", run.results)
    assert run.returncode == run.results["exit_code"], run.output[-3000:]  # 1 when a check failed


def test_no_traceback(run):
    expected = (run.results or {}).get("expected_errors", [])
    unexpected = launch.unexpected_tracebacks(run.output, expected)
    assert not unexpected, "\n\n".join(unexpected)


def test_every_check_passes(run):
    rows = (run.results or {}).get("checks", [])
    assert len(rows) > 50, f"only {len(rows)} checks ran"
    failed = [f"{r['name']}: {r['detail']}" for r in rows if not r["ok"]]
    assert not failed, "\n".join(failed)


def test_every_declared_command_ran(run):
    declared = declared_commands()
    assert declared, "no commands declared in cagd_wb/gui/cmd_*.py"
    ran = (run.results or {}).get("commands", [])
    assert sorted(ran) == sorted(declared)
    names = {r["name"].split(" / ")[0] for r in (run.results or {}).get("checks", [])}
    assert all(n in names for n in declared), [n for n in declared if n not in names]


def test_screenshots_written(run):
    """workbench.png (the README's picture) and taskpanel.png, written in this run (docs/images when writable)."""
    paths = (run.results or {}).get("screenshots", [])
    assert [os.path.basename(p) for p in paths] == ["workbench.png", "taskpanel.png"]
    for path in paths:
        assert os.path.exists(path) and os.path.getsize(path) > 10000, path
        assert os.path.getmtime(path) >= run.started - 1, f"{path} was not written by this run"

"""GUI support that runs without FreeCAD: command discovery, traceback filtering, the launcher's home check."""
import os

import pytest

from cagd_wb.gui import commands, launch

OUTPUT = """\
FreeCAD 0.20.2
Traceback (most recent call last):
  File "/x/cagd_wb/features/base.py", line 147, in execute
    shape = self.build(obj)
<class 'cagd_wb.errors.GeometryError'>: degree 12 needs at least 13 control points, got 5
Recompute failed! Please check report view.
Running the Python command 'CAGD_X' failed:
Traceback (most recent call last):
  File "/x/cmd.py", line 8, in Activated
    raise RuntimeError("boom")
RuntimeError: boom
"""


def test_tracebacks_are_split_into_blocks():
    blocks = launch.tracebacks(OUTPUT)
    assert len(blocks) == 2
    assert blocks[0].splitlines()[-1].startswith("<class 'cagd_wb.errors.GeometryError'>")
    assert blocks[1].splitlines()[-1] == "RuntimeError: boom"


def test_only_declared_cagd_errors_are_expected():
    assert launch.unexpected_tracebacks(OUTPUT, ["degree 12 needs at least 13"]) == [launch.tracebacks(OUTPUT)[1]]
    assert len(launch.unexpected_tracebacks(OUTPUT, [])) == 2
    # a message that matches a non-CAGD exception is not an excuse
    assert len(launch.unexpected_tracebacks(OUTPUT, ["boom"])) == 2


def test_discovery_finds_the_curve_commands_and_places_them():
    names = [c.NAME for _, c in commands.command_classes()]
    assert {"CAGD_BezierCurve", "CAGD_BSplineCurve", "CAGD_CurvatureComb"} <= set(names)
    assert len(names) == len(set(names)), "command names must be unique"
    bars = dict(commands.toolbars())
    assert bars["CAGD curves"][:3] == ["CAGD_BezierCurve", "CAGD_BSplineCurve", "CAGD_CurvatureComb"]
    menus = {tuple(k): v for k, v in commands.menus()}
    assert "CAGD_CurvatureComb" in menus[("&CAGD", "Curves")]
    for _, cls in commands.command_classes():
        res = cls().GetResources()
        assert res["MenuText"] and res["ToolTip"] and os.path.exists(res["Pixmap"]), cls.NAME
        assert cls.NAME.startswith("CAGD_")


def test_prepare_home_refuses_a_folder_outside_the_throwaway_home(tmp_path, monkeypatch):
    fake = tmp_path / "freecadcmd"
    fake.write_text("#!/bin/sh\necho CAGD-USER-APP-DATA=/root/.local/share/FreeCAD/\n")
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", f"{tmp_path}:{os.environ['PATH']}")
    home = tmp_path / "home"
    home.mkdir()
    env = launch._home_env(str(home), {})
    with pytest.raises(RuntimeError, match="outside the throwaway home"):
        launch.prepare_home(str(home), env)


def _fake_tools(tmp_path, xvfb_body):
    """Fake freecadcmd (reports a folder in $HOME) and xvfb-run on PATH: the launcher's plumbing without FreeCAD."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    tools = {"freecadcmd": 'echo "CAGD-USER-APP-DATA=$HOME/.local/share/FreeCAD/"\n',
             "freecad": "exit 0\n", "xvfb-run": xvfb_body}
    for name, body in tools.items():
        path = bin_dir / name
        path.write_text("#!/bin/sh\n" + body)
        path.chmod(0o755)
    return f"{bin_dir}:/usr/bin:/bin"


def test_run_collects_exit_code_output_and_results(tmp_path, monkeypatch):
    body = ('echo "args: $*"; echo "to stderr" >&2\n'
            'printf \'{"checks": [], "home": "%s"}\' "$HOME" > "$CAGD_GUI_RESULTS"\nexit 3\n')
    monkeypatch.setenv("PATH", _fake_tools(tmp_path, body))
    script = tmp_path / "script.py"
    script.write_text("")
    result = launch.run_freecad_gui(str(script), {"EXTRA": "1"}, timeout=30)
    assert result.returncode == 3 and not result.timed_out
    assert "to stderr" in result.output and str(script) in result.output
    assert result.results["checks"] == []
    home = result.results["home"]
    assert home != os.path.expanduser("~") and not os.path.exists(home), "the throwaway home is removed"


def test_timeout_kills_the_whole_process_group(tmp_path, monkeypatch):
    marker = tmp_path / "child.pid"
    body = f'sleep 60 & echo $! > {marker}\nwait\n'
    monkeypatch.setenv("PATH", _fake_tools(tmp_path, body))
    script = tmp_path / "script.py"
    script.write_text("")
    result = launch.run_freecad_gui(str(script), timeout=1.0)
    assert result.timed_out and result.returncode == -9 and "timeout" in result.output
    pid = int(marker.read_text())
    assert not _alive(pid), f"the script's child process {pid} survived the timeout"


def _alive(pid):
    """True while ``pid`` runs (a killed child not yet reaped by its new parent is a zombie: not alive)."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False

"""Run a script inside the real FreeCAD GUI under Xvfb, with the workbench installed in a throwaway home.

Outside FreeCAD (tests, ``python -m cagd_wb demo``)::

    result = run_freecad_gui("tests/gui/workbench_script.py", {"MY_VAR": "1"}, timeout=300)
    result.returncode, result.output, result.results   # exit code, stdout+stderr text, parsed JSON or None

Inside the script (it runs in FreeCAD after start-up)::

    from cagd_wb.gui import launch
    def main():
        ...                                   # the work; exceptions are reported, exit code 1
        return {"checks": [...]}              # written as JSON to $CAGD_GUI_RESULTS
    launch.run_in_gui(main)                  # schedules main() once the event loop runs, then exits

How FreeCAD runs ``freecad script.py`` (0.20 and 1.x): after start-up it *imports* the file as a module
(its folder goes on ``sys.path``, ``__name__`` is the file's base name) and, if that import raises, runs the
file a second time as ``__main__``. A script must therefore do no work at import time beyond scheduling it;
it must quit FreeCAD itself (the GUI otherwise keeps running), and exceptions inside GUI callbacks only print
a traceback: they never change the exit code. :func:`run_in_gui` handles all three.

The throwaway home: ``HOME``, ``XDG_CONFIG_HOME``/``XDG_DATA_HOME``/``XDG_CACHE_HOME`` (FreeCAD 0.20 derives
its user folders from them) and ``FREECAD_USER_HOME`` (read by FreeCAD 1.x) all point into a fresh temporary
folder. ``freecadcmd`` is asked, under that environment, where its user Mod folder is (never guessed); the
checkout is linked there as ``Mod/CAGD``, and the start-up workbench is preset so the Start page (a web
view) is not loaded. The user's real configuration is never read or written. The folder is removed afterwards.
"""
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import traceback

#: The checkout (the folder holding InitGui.py and package.xml).
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
RESULTS_ENV = "CAGD_GUI_RESULTS"
SCREEN = "1600x1000x24"


class GuiResult:
    """``returncode`` (int; -9 after a timeout), ``output`` (stdout+stderr text), ``results`` (JSON or None),
    ``seconds`` (wall time of the FreeCAD run), ``timed_out`` (bool), ``started`` (``time.time()`` at start)."""

    def __init__(self, returncode, output, results, seconds, timed_out, started=0.0):
        self.started = started
        self.returncode = returncode
        self.output = output
        self.results = results
        self.seconds = seconds
        self.timed_out = timed_out

    def __repr__(self):
        return (f"GuiResult(returncode={self.returncode}, seconds={self.seconds:.1f}, "
                f"timed_out={self.timed_out}, results={'yes' if self.results is not None else 'none'})")


def _tool(name, fallback=None):
    found = shutil.which(name)
    if found is None and fallback is None:
        raise FileNotFoundError(f"{name} not found on PATH; install it (apt-get install {name})")
    return found or fallback


def _home_env(home, extra):
    env = dict(os.environ)
    env.update({
        "HOME": home,
        "FREECAD_USER_HOME": home,
        "XDG_CONFIG_HOME": os.path.join(home, ".config"),
        "XDG_DATA_HOME": os.path.join(home, ".local", "share"),
        "XDG_CACHE_HOME": os.path.join(home, ".cache"),
        "XDG_RUNTIME_DIR": os.path.join(home, "runtime"),
        "QTWEBENGINE_DISABLE_SANDBOX": "1",
        "QT_QPA_PLATFORM": "xcb",
        "PYTHONDONTWRITEBYTECODE": "1",
    })
    env.setdefault("LANG", "C.UTF-8")
    for var in ("FREECAD_USER_DATA", "FREECAD_USER_TEMP", "DISPLAY", "WAYLAND_DISPLAY"):
        env.pop(var, None)
    env.update(extra or {})
    return env


_PREPARE = r"""
import FreeCAD
g = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/General")
g.SetString("AutoloadModule", "PartWorkbench")
FreeCAD.ParamGet("User parameter:BaseApp/Preferences/OutputWindow").SetBool("checkShowReportViewOnError", False)
FreeCAD.ParamGet("User parameter:BaseApp/Preferences/OutputWindow").SetBool("checkShowReportViewOnWarning", False)
print("CAGD-USER-APP-DATA=" + FreeCAD.getUserAppDataDir())
"""


def prepare_home(home, env, timeout=60):
    """Ask ``freecadcmd`` (under ``env``) for its user data folder, check it lies in ``home``, link the checkout.

    Returns the Mod folder. Raises RuntimeError if FreeCAD would use a folder outside ``home``.
    """
    os.makedirs(env["XDG_RUNTIME_DIR"], mode=0o700, exist_ok=True)
    script = os.path.join(home, "cagd_prepare.py")
    with open(script, "w") as fh:
        fh.write(_PREPARE)
    cmd = _tool("freecadcmd", shutil.which("FreeCADCmd"))
    out = subprocess.run([cmd, script], env=env, cwd=home, capture_output=True, text=True, timeout=timeout,
                         errors="replace")
    data = [ln.split("=", 1)[1] for ln in out.stdout.splitlines() if ln.startswith("CAGD-USER-APP-DATA=")]
    if not data:
        raise RuntimeError(f"freecadcmd did not report its user folder:\n{out.stdout}\n{out.stderr}")
    user_dir = os.path.realpath(data[0])
    if not (user_dir + os.sep).startswith(os.path.realpath(home) + os.sep):
        raise RuntimeError(f"FreeCAD would use {user_dir} outside the throwaway home {home}; refusing")
    mod = os.path.join(user_dir, "Mod")
    os.makedirs(mod, exist_ok=True)
    link = os.path.join(mod, "CAGD")
    if not os.path.islink(link):
        os.symlink(ROOT, link)
    return mod


def _kill_group(proc, grace=5.0):
    """SIGTERM the process group (xvfb-run cleans up Xvfb on TERM), then SIGKILL what is left."""
    for sig, wait in ((signal.SIGTERM, grace), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(wait)
            return
        except subprocess.TimeoutExpired:
            continue


def run_freecad_gui(script, env=None, timeout=300, keep_home=False):
    """Run ``script`` in ``freecad`` under ``xvfb-run -a`` (with openbox when installed); see the module doc.

    ``env`` adds variables; ``$CAGD_GUI_RESULTS`` names the JSON file the script writes (via
    :func:`run_in_gui` or :func:`write_results`). On timeout the whole process group is killed and
    ``returncode`` is -9. Returns a :class:`GuiResult`.
    """
    script = os.path.abspath(script)
    if not os.path.exists(script):
        raise FileNotFoundError(script)
    home = tempfile.mkdtemp(prefix="cagd-fc-home-")
    results_path = os.path.join(home, "results.json")
    full_env = _home_env(home, env)
    full_env[RESULTS_ENV] = results_path
    try:
        prepare_home(home, full_env)
        freecad = _tool("freecad", shutil.which("FreeCAD"))
        inner = f'exec {_q(freecad)} "$0"'
        if shutil.which("openbox"):
            # A window manager beside Xvfb: without one some dialogs and focus changes hang.
            inner = "openbox >/dev/null 2>&1 & " + inner
        # Start the display search at a random number: parallel `xvfb-run -a` calls race for :99.
        cmd = [_tool("xvfb-run"), "-a", "-n", str(random.randint(100, 4000)), "-s", f"-screen 0 {SCREEN}",
               "sh", "-c", inner, script]
        start = time.monotonic()
        started = time.time()
        proc = subprocess.Popen(cmd, env=full_env, cwd=home, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                start_new_session=True)
        timed_out = False
        try:
            raw, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            timed_out = True
            _kill_group(proc)
            raw, _ = proc.communicate()
            raw = (raw or b"") + f"\n[launch] FreeCAD killed after the {timeout:g} s timeout\n".encode()
        seconds = time.monotonic() - start
        results = None
        if os.path.exists(results_path):
            with open(results_path) as fh:
                try:
                    results = json.load(fh)
                except ValueError:
                    results = None
        code = -9 if timed_out else proc.returncode
        return GuiResult(code, raw.decode("utf-8", errors="replace"), results, seconds, timed_out, started)
    finally:
        if not keep_home:
            shutil.rmtree(home, ignore_errors=True)


TRACEBACK = "Traceback (most recent call last):"


def tracebacks(output):
    """Every traceback in ``output``: a list of text blocks, each ending with its exception line."""
    blocks, current = [], None
    for line in output.splitlines():
        if line.strip().endswith(TRACEBACK):
            if current:
                blocks.append("\n".join(current))
            current = [line]
        elif current is not None:
            current.append(line)
            if line and not line[0].isspace() and not line.startswith(("During handling", "The above")):
                blocks.append("\n".join(current))
                current = None
    if current:
        blocks.append("\n".join(current))
    return blocks


def unexpected_tracebacks(output, expected_errors=()):
    """Tracebacks in ``output`` except those of a ``cagd_wb.errors`` exception whose message is one of
    ``expected_errors`` (a GUI script lists the errors it provokes on purpose: FreeCAD prints the traceback of
    every failed recompute, and a bad-input test fails a recompute by design)."""
    out = []
    for block in tracebacks(output):
        last = block.splitlines()[-1]
        if "cagd_wb.errors." in last and any(msg and msg in last for msg in expected_errors):
            continue
        out.append(block)
    return out


def _q(text):
    return "'" + text.replace("'", "'\\''") + "'"


# --- inside the GUI ----------------------------------------------------------------------------
def write_results(data):
    """Write ``data`` as JSON to ``$CAGD_GUI_RESULTS`` (no-op when the variable is unset)."""
    path = os.environ.get(RESULTS_ENV)
    if path:
        tmp = path + ".tmp"
        with open(tmp, "w") as fh:
            json.dump(data, fh, indent=1, default=str)
        os.replace(tmp, path)


def quit_freecad(code):
    """Close every document without asking, flush, and end the process with ``code``."""
    try:
        import FreeCAD
        for name in list(FreeCAD.listDocuments()):
            FreeCAD.closeDocument(name)
    except Exception:  # already shutting down; the exit code below is what matters
        traceback.print_exc()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def run_in_gui(main, delay_ms=0):
    """Schedule ``main()`` on FreeCAD's event loop; write its return value as results and exit.

    Exit code: ``main``'s result may carry ``"exit_code"``; otherwise 0. An exception prints its traceback,
    writes ``{"error": ...}`` and exits with 1.
    """
    from PySide import QtCore

    def wrapper():
        try:
            data = main()
            code = int(data.get("exit_code", 0)) if isinstance(data, dict) else 0
            write_results(data)
        except BaseException as exc:  # report everything: the exit code is the only reliable signal
            traceback.print_exc()
            write_results({"error": f"{type(exc).__name__}: {exc}", "traceback": traceback.format_exc()})
            code = 1
        quit_freecad(code)

    QtCore.QTimer.singleShot(delay_ms, wrapper)

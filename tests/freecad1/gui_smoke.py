"""Does the FreeCAD GUI work under Xvfb here? Independent of the workbench (so a failure means Xvfb, GL, Qt
or FreeCAD itself, not our code). Exit 0 and one line of facts when it does; exit 1 saying why not.

Starts ``freecad`` under ``xvfb-run`` (with openbox), makes a box, renders the 3D view to a PNG and counts
the non-white pixels in it: a blank image (no OpenGL rendering) fails too. Used by ``run.sh`` inside the
FreeCAD 1.0 root before the GUI tests; runs on 0.20 as well.
"""
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile

SCRIPT = r'''
import json, os, sys, traceback
out = {"ok": False}
try:
    import FreeCAD, FreeCADGui
    from PySide import QtCore, QtGui
    doc = FreeCAD.newDocument("smoke")
    box = doc.addObject("Part::Box", "Box")
    doc.recompute()
    view = FreeCADGui.activeDocument().activeView()
    view.viewIsometric()
    view.fitAll()
    png = os.path.join(os.environ["SMOKE_DIR"], "shot.png")
    view.saveImage(png, 320, 240, "White")
    img = QtGui.QImage(png)
    white = QtGui.QColor("white").rgb()
    dark = sum(1 for x in range(0, img.width(), 2) for y in range(0, img.height(), 2) if img.pixel(x, y) != white)
    out.update(ok=dark > 100, freecad=".".join(FreeCAD.Version()[:3]), qt=QtCore.qVersion(),
               pyside=getattr(__import__("PySide"), "__version__", "?"), python=sys.version.split()[0],
               size=[img.width(), img.height()], nonwhite_samples=dark)
except Exception:
    out["error"] = traceback.format_exc()
with open(os.path.join(os.environ["SMOKE_DIR"], "smoke.json"), "w") as fh:
    json.dump(out, fh)
os._exit(0)
'''


def main():
    for tool in ("freecad", "xvfb-run", "xauth"):
        if shutil.which(tool) is None:
            print(f"gui smoke: {tool} not found (apt-get install freecad xvfb xauth)")
            return 1
    home = tempfile.mkdtemp(prefix="cagd-gui-smoke-")
    try:
        script = os.path.join(home, "smoke_script.py")
        with open(script, "w") as fh:
            fh.write(SCRIPT)
        env = dict(os.environ, HOME=home, FREECAD_USER_HOME=home, SMOKE_DIR=home, QTWEBENGINE_DISABLE_SANDBOX="1",
                   XDG_RUNTIME_DIR=os.path.join(home, "run"), XDG_CONFIG_HOME=os.path.join(home, ".config"),
                   XDG_DATA_HOME=os.path.join(home, ".local", "share"), QT_QPA_PLATFORM="xcb")
        os.makedirs(env["XDG_RUNTIME_DIR"], mode=0o700)
        inner = 'exec freecad "$0"'
        if shutil.which("openbox"):
            inner = "openbox >/dev/null 2>&1 & " + inner
        cmd = ["xvfb-run", "-a", "-n", str(random.randint(100, 4000)), "-s", "-screen 0 1280x1024x24",
               "sh", "-c", inner, script]
        try:
            proc = subprocess.run(cmd, env=env, cwd=home, capture_output=True, text=True, errors="replace",
                                  timeout=150)
            output = proc.stdout + proc.stderr
        except subprocess.TimeoutExpired as exc:
            print(f"gui smoke: FreeCAD under Xvfb did not finish in {exc.timeout} s")
            return 1
        result_file = os.path.join(home, "smoke.json")
        if not os.path.exists(result_file):
            print(f"gui smoke: FreeCAD under Xvfb wrote no result (exit {proc.returncode}); its output:\n{output}")
            return 1
        with open(result_file) as fh:
            result = json.load(fh)
        if not result.get("ok"):
            print(f"gui smoke: FAILED {json.dumps(result)}\nFreeCAD's output:\n{output}")
            return 1
        print("gui smoke: ok " + json.dumps({k: v for k, v in result.items() if k != "ok"}))
        return 0
    finally:
        shutil.rmtree(home, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())

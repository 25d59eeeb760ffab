"""Helpers for scripts that run inside the FreeCAD GUI under test (see tests/gui/README.md).

    from cagd_wb.gui import launch, testing
    checks = testing.Checks()
    def main():
        with checks.step("my command creates a curve"):      # an exception fails this step only
            ...
            checks.expect("one object more", len(doc.Objects) == n + 1, f"{len(doc.Objects)} objects")
        return checks.results()
    launch.run_in_gui(main)
"""
import contextlib
import time
import traceback


class Checks:
    """Collects ``{"name", "ok", "detail"}`` rows; :meth:`results` is what the pytest side reads."""

    def __init__(self):
        self.rows = []
        self.extra = {}
        self.start = time.monotonic()
        self._prefix = []
        self.expected_errors = []

    def provoke(self, message):
        """Declare that the next step fails a recompute on purpose with a CagdError containing ``message``:
        the traceback FreeCAD prints for it is then not counted (see ``launch.unexpected_tracebacks``)."""
        self.expected_errors.append(message)
        return message

    def expect(self, name, ok, detail=""):
        full = " / ".join(self._prefix + [name])
        self.rows.append({"name": full, "ok": bool(ok), "detail": str(detail)})
        print(f"[check] {'ok  ' if ok else 'FAIL'} {full}" + (f" ({detail})" if detail and not ok else ""),
              flush=True)
        return bool(ok)

    @contextlib.contextmanager
    def step(self, name):
        """A group of checks; an exception inside records a failed check with the traceback and continues."""
        self._prefix.append(name)
        try:
            yield
        except Exception as exc:
            self.rows.append({"name": " / ".join(self._prefix) + " / raised", "ok": False,
                              "detail": f"{type(exc).__name__}: {exc}\n{traceback.format_exc()}"})
            print(f"[check] FAIL {' / '.join(self._prefix)} raised {type(exc).__name__}: {exc}", flush=True)
        finally:
            self._prefix.pop()

    def results(self, **extra):
        failed = [r for r in self.rows if not r["ok"]]
        data = {"checks": self.rows, "failed": len(failed), "seconds": time.monotonic() - self.start,
                "expected_errors": self.expected_errors}
        data.update(self.extra)
        data.update(extra)
        data["exit_code"] = 1 if failed else 0
        return data


def settle(rounds=3):
    """Let Qt process pending events (the Report view, redraws)."""
    import FreeCADGui as Gui
    for _ in range(rounds):
        Gui.updateGui()


def report_text():
    """The Report view's text (after processing pending events)."""
    from cagd_wb import compat
    import FreeCADGui as Gui
    settle()
    _, _, QtWidgets = compat.qt()
    for w in Gui.getMainWindow().findChildren(QtWidgets.QTextEdit):
        if w.objectName() == "Report view":
            return w.toPlainText()
    return ""


def _value_text(value):
    """``repr`` of a property value, by value for objects whose repr is only their address.

    FreeCAD 1.0 returns a new ``App.Material`` on every read of ``ShapeMaterial``; its repr
    (``<Material object at 0x...>``) would differ between two reads of an unchanged document.
    """
    text = repr(value)
    if " at 0x" not in text:
        return text
    fields = {}
    for name in dir(value):
        if name.startswith("_"):
            continue
        try:
            attr = getattr(value, name)
        except Exception:
            continue
        if not callable(attr):
            fields[name] = repr(attr)
    return f"{type(value).__name__}{sorted(fields.items())}"


def snapshot(doc):
    """A comparable summary of ``doc``: object names, types, labels and every property value as text."""
    out = {}
    for o in doc.Objects:
        props = {}
        for p in o.PropertiesList:
            if p in ("Shape", "Proxy", "ExpressionEngine", "Label2"):
                continue
            try:
                props[p] = _value_text(getattr(o, p))
            except Exception as exc:  # a property that cannot be read is part of the state too
                props[p] = f"<{type(exc).__name__}>"
        shape = getattr(o, "Shape", None)
        if shape is not None and not shape.isNull():
            bb = shape.BoundBox
            props["Shape"] = f"{shape.ShapeType} {len(shape.Edges)} edges {bb.XMin:.9g} {bb.YMin:.9g} " \
                             f"{bb.ZMin:.9g} {bb.XMax:.9g} {bb.YMax:.9g} {bb.ZMax:.9g}"
        out[o.Name] = (o.TypeId, o.Label, props)
    return out


def diff(before, after):
    """Human-readable differences between two :func:`snapshot` results (empty when equal)."""
    lines = []
    for name in sorted(set(before) | set(after)):
        if name not in after:
            lines.append(f"{name} removed")
        elif name not in before:
            lines.append(f"{name} added")
        elif before[name] != after[name]:
            b, a = before[name][2], after[name][2]
            for p in sorted(set(a) | set(b)):
                if a.get(p) != b.get(p):
                    lines.append(f"{name}.{p}: {b.get(p)} -> {a.get(p)}")
    return lines


class ModalGuard:
    """Closes any modal dialog (file dialogs, message boxes) that would block the script, and remembers its
    title: a GUI test must never wait for a human. ``take()`` returns (and forgets) the titles seen."""

    def __init__(self, interval_ms=200):
        from cagd_wb import compat
        QtCore, _, QtWidgets = compat.qt()
        self._widgets = QtWidgets
        self.seen = []
        self.timer = QtCore.QTimer()
        self.timer.timeout.connect(self._poll)
        self.timer.start(interval_ms)

    def _poll(self):
        w = self._widgets.QApplication.activeModalWidget()
        if w is None:
            return
        self.seen.append(w.windowTitle() or w.metaObject().className())
        if isinstance(w, self._widgets.QDialog):
            w.done(0)  # like Cancel / Escape
        else:
            w.close()

    def take(self):
        seen, self.seen = self.seen, []
        return seen


def screenshot_folder():
    """``$CAGD_SCREENSHOTS``, else ``docs/images`` of the checkout when writable; a read-only checkout (the
    FreeCAD 1.0 root) gets a temporary folder: ``saveImage`` into an unwritable folder hangs the GUI."""
    import os
    import tempfile
    from cagd_wb.gui import launch
    folder = os.environ.get("CAGD_SCREENSHOTS") or os.path.join(launch.ROOT, "docs", "images")
    try:
        os.makedirs(folder, exist_ok=True)
        if os.access(folder, os.W_OK):
            return folder
    except OSError:
        pass
    return tempfile.mkdtemp(prefix="cagd-screenshots-")


def screenshot(doc, name, objs, size=(1000, 700), restore=False):
    """Render only ``objs`` of ``doc`` from the top, fitted, into ``screenshot_folder()/name``.

    ``restore`` puts every object's visibility back afterwards. True when a real PNG was written.
    """
    import os
    import FreeCADGui as Gui
    view = Gui.activeDocument().activeView()
    shown = {o.Name: o.ViewObject.Visibility for o in doc.Objects}
    keep = {o.Name for o in objs}
    for o in doc.Objects:
        o.ViewObject.Visibility = o.Name in keep
    view.viewTop()
    view.fitAll()
    settle()
    path = os.path.join(screenshot_folder(), name)
    view.saveImage(path, int(size[0]), int(size[1]), "White")
    if restore:
        for o in doc.Objects:
            o.ViewObject.Visibility = shown[o.Name]
    return os.path.exists(path) and os.path.getsize(path) > 5000

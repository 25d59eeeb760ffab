"""Progress and cancel of a recompute (issue 14 item 3), on the App side: every feature's execute runs its
build under a progress that kernel loops pick up; a cancelled recompute keeps the last good shape, writes one
Report line that says "cancelled" and raises CancelledError; FreeCAD's indicator is driven by percentages."""
import numpy as np
import pytest

from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

from cagd_wb import compat  # noqa: E402
from cagd_wb.core import progress  # noqa: E402
from cagd_wb.errors import CancelledError  # noqa: E402
from cagd_wb.features import base, fit  # noqa: E402
from cagd_wb.samples import fit as samples_fit  # noqa: E402


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("ProgressTest")
    name = d.Name
    yield d
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


@pytest.fixture
def reported(monkeypatch):
    """Every ``(kind, text)`` the features write to the Report view or the log."""
    lines = []
    monkeypatch.setattr(base, "report", lambda kind, text: lines.append((kind, text)))
    return lines


class Recorder(progress.Progress):
    def __init__(self):
        self.steps = []
        self.finished = False

    def report(self, done, total):
        self.steps.append((done, total))

    def finish(self):
        self.finished = True


def test_the_kernel_loop_of_a_feature_reports_to_the_recompute_progress(doc, monkeypatch):
    rec = Recorder()
    monkeypatch.setattr(base.ProxyBase, "progress", lambda self, obj: rec)
    obj = fit.make_approximate(doc, [samples_fit.wave_cloud(doc, count=150, noise=0.05)], tolerance=0.01)
    doc.recompute()
    assert "Invalid" not in obj.State
    assert rec.steps and rec.finished  # the fit's rounds went through execute's progress, then it closed


def test_a_cancelled_recompute_keeps_the_last_good_shape(doc, monkeypatch, reported):
    obj = fit.make_approximate(doc, [samples_fit.wave_cloud(doc, count=150, noise=0.05)], tolerance=0.01)
    doc.recompute()
    poles = obj.Shape.Edges[0].Curve.getPoles()
    bound = obj.Bound
    # the user presses Esc during the next recompute: the fit's second round raises
    monkeypatch.setattr(base.ProxyBase, "progress",
                        lambda self, o: progress.Cancellation(f"{o.Label}: recompute", cancel_after=2))
    obj.Tolerance = 0.001
    with pytest.raises(CancelledError):
        obj.Proxy.execute(obj)
    obj.touch()
    doc.recompute()
    assert "Invalid" in obj.State  # not up to date: a recompute without cancel builds it
    assert obj.Shape.Edges[0].Curve.getPoles() == poles and obj.Bound == bound  # exactly the last shape
    cancelled = [text for kind, text in reported if "cancelled" in text]
    assert cancelled and all(text == f"{obj.Label}: recompute cancelled; the last good shape is kept"
                             for text in cancelled)
    assert not [text for kind, text in reported if kind == "log"]  # no traceback for a cancel
    monkeypatch.undo()
    doc.recompute()
    assert "Invalid" not in obj.State and obj.Bound <= 0.001


class FakeIndicator:
    """Base.ProgressIndicator's interface; ``abort_at``: the call of ``next`` that raises FreeCAD's abort."""

    def __init__(self, abort_at=None):
        self.calls = []
        self.abort_at = abort_at

    def start(self, text, steps):
        self.calls.append(("start", text, steps))

    def next(self, can_abort=False):
        self.calls.append(("next", can_abort))
        if self.abort_at is not None and sum(c[0] == "next" for c in self.calls) >= self.abort_at:
            raise FreeCAD.Base.FreeCADAbort("Aborting...")

    def stop(self):
        self.calls.append(("stop",))


def test_freecad_progress_shows_only_after_its_delay_and_follows_the_percentage(monkeypatch):
    fake = FakeIndicator()
    monkeypatch.setattr(FreeCAD.Base, "ProgressIndicator", lambda: fake)
    now = [0.0]
    p = compat.FreeCADProgress("Fit: recompute", delay=1.0, clock=lambda: now[0])
    p.step(1, 10)
    assert fake.calls == []  # quick work shows nothing
    now[0] = 1.5
    p.step(5, 10)
    assert fake.calls[0] == ("start", "Fit: recompute", 100)
    assert sum(c[0] == "next" for c in fake.calls) == 50  # 5 of 10: half of the 100 steps
    p.step(6, None)  # an open-ended loop still moves the bar (and lets Esc through)
    assert sum(c[0] == "next" for c in fake.calls) == 51
    p.finish()
    assert fake.calls[-1] == ("stop",)


def test_escape_in_freecads_indicator_cancels_at_the_next_step(monkeypatch):
    fake = FakeIndicator(abort_at=3)
    monkeypatch.setattr(FreeCAD.Base, "ProgressIndicator", lambda: fake)
    p = compat.FreeCADProgress("Fit: recompute", delay=0.0)
    p.step(1, 100)
    p.step(2, 100)
    p.step(3, 100)  # the indicator saw Esc here
    with pytest.raises(CancelledError, match="Fit: recompute: cancelled"):
        p.step(4, 100)
    p.finish()
    assert ("stop",) in fake.calls
    assert np.all([c[1] is True for c in fake.calls if c[0] == "next"])  # every step may be aborted

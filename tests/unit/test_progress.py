"""The progress protocol (cagd_wb.core.progress) and the kernel loops that take it (cagd_wb.core.fit)."""
import numpy as np
import pytest

from cagd_wb.core import fit, progress
from cagd_wb.errors import CagdError, CancelledError


def spiral(m=200):
    t = np.linspace(0, 1, m)
    return np.c_[np.cos(3 * t) * (1 + t), np.sin(5 * t), 0.3 * t ** 2]


class Recorder(progress.Progress):
    """Keeps every ``(done, total)`` it is told."""

    def __init__(self):
        self.steps = []

    def report(self, done, total):
        self.steps.append((done, total))


def test_the_default_progress_does_nothing_and_never_cancels():
    p = progress.current()
    assert p is progress.NO_PROGRESS
    for k in range(5):
        p.step(k, 5)
    assert not p.is_cancelled()


def test_running_installs_a_progress_for_its_block_only():
    rec = Recorder()
    with progress.running(rec):
        assert progress.current() is rec
        with progress.running(progress.Cancellation()) as inner:
            assert progress.current() is inner
        assert progress.current() is rec
    assert progress.current() is progress.NO_PROGRESS


def test_a_cancellation_raises_at_the_next_step():
    c = progress.Cancellation("fit")
    c.step(0, 3)
    c.cancel()
    with pytest.raises(CancelledError, match="fit: cancelled"):
        c.step(1, 3)
    assert issubclass(CancelledError, CagdError)


def test_approximate_reports_its_rounds():
    rec = Recorder()
    curve, bound = fit.approximate(spiral(), 1e-3, progress=rec)
    assert bound <= 1e-3
    assert len(rec.steps) >= 2
    assert all(total is None or 0 <= done <= total for done, total in rec.steps)


def test_approximate_picks_up_the_current_progress():
    rec = Recorder()
    with progress.running(rec):
        fit.approximate(spiral(), 1e-3)
    assert rec.steps


def test_a_cancelled_approximation_returns_nothing():
    # cancel_after=2: the first refit runs, the second step raises, halfway through stage 1
    with pytest.raises(CancelledError, match="cancelled"):
        fit.approximate(spiral(), 1e-4, progress=progress.Cancellation("approximate", cancel_after=2))


def test_a_cancelled_fairing_returns_nothing():
    q = spiral(80) + 0.003 * np.sin(np.arange(80) * 2.1)[:, None]
    with pytest.raises(CancelledError, match="fair: cancelled"):
        fit.fair(q, 1e-2, tol=5e-3, progress=progress.Cancellation("fair", cancel_after=1))

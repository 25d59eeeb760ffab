"""Progress and cancellation of long computations: a tiny protocol the kernel loops call.

A long loop takes ``progress=None`` and reports each finished unit of work::

    from cagd_wb.core.progress import current

    def approximate(points, tol, ..., progress=None):
        progress = progress or current()
        for k in range(rounds):
            progress.step(k, rounds)   # raises CancelledError when the user cancelled
            ...

- :meth:`Progress.step` ``(done, total)`` says that ``done`` of about ``total`` units are finished (``total``
  may grow, as in a refinement that does not know its length). It raises :class:`cagd_wb.errors.CancelledError`
  when the work was cancelled; the loop lets it through, so nothing half-done is returned.
- :class:`Progress` itself does nothing and never cancels: the default of every loop.
- :func:`current` is the progress of the computation that runs now: the one a caller installed with
  ``with running(progress):`` (``ProxyBase.execute`` does this for every feature, with FreeCAD's progress bar),
  or the no-op default. It is scoped to that ``with`` block (a context variable): nothing outlives it.
- :class:`Cancellation` is a progress whose :meth:`~Cancellation.cancel` makes the next step raise (for
  scripts, and tests); ``cancel_after`` cancels at the n-th step, so a test can stop a loop halfway.

Pure Python: no FreeCAD here. The FreeCAD implementation (``Base.ProgressIndicator`` or the status bar) is
:class:`cagd_wb.compat.FreeCADProgress`.
"""
import contextlib
import contextvars

from cagd_wb.errors import CancelledError


class Progress:
    """The no-op progress: reports nothing, never cancels. Subclasses override :meth:`report` and
    :meth:`is_cancelled`."""

    label = ""

    def step(self, done, total=None):
        """``done`` of ``total`` units are finished; raises CancelledError when the work was cancelled."""
        if self.is_cancelled():
            raise CancelledError(f"{self.label or 'the computation'}: cancelled")
        self.report(done, total)

    def report(self, done, total):
        """Show ``done`` of ``total`` (nothing here)."""

    def is_cancelled(self):
        return False

    def finish(self):
        """The work ended (done, failed or cancelled): take down what :meth:`report` showed."""


class Cancellation(Progress):
    """A progress that can be cancelled: :meth:`cancel`, or ``cancel_after=n`` (the n-th step raises)."""

    def __init__(self, label="", cancel_after=None):
        self.label = label
        self.cancel_after = cancel_after
        self.steps = 0
        self.cancelled = False

    def cancel(self):
        self.cancelled = True

    def is_cancelled(self):
        self.steps += 1
        if self.cancel_after is not None and self.steps >= self.cancel_after:
            self.cancelled = True
        return self.cancelled


NO_PROGRESS = Progress()
_CURRENT = contextvars.ContextVar("cagd_wb_progress", default=NO_PROGRESS)


def current():
    """The progress of the computation running now (:func:`running`), or :data:`NO_PROGRESS`."""
    return _CURRENT.get()


@contextlib.contextmanager
def running(progress):
    """Make ``progress`` the :func:`current` one inside the ``with`` block; ``finish()`` it at the end."""
    token = _CURRENT.set(progress)
    try:
        yield progress
    finally:
        _CURRENT.reset(token)
        progress.finish()

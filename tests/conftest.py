"""Shared test setup: the checkout on sys.path, FreeCAD located, markers.

- ``tests/unit``: core only, no FreeCAD.
- ``tests/occ``: against FreeCAD's Part in this process (``FreeCAD`` imported here, before ``Part``).
- ``tests/gui``: the real FreeCAD GUI under Xvfb, driven through :mod:`cagd_wb.gui.launch`.
A test that needs FreeCAD fails (it is not skipped) when FreeCAD is missing, unless
``CAGD_ALLOW_NO_FREECAD=1`` says that this run is meant to go without it.
"""
import os
import sys
import tempfile

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)
UNIT = os.path.join(ROOT, "tests", "unit")  # the shared strategies and `examples` (occ tests use them too)
if UNIT not in sys.path:
    sys.path.insert(1, UNIT)

from cagd_wb.occ import freecad as _fc  # noqa: E402

try:
    from hypothesis import HealthCheck, settings
    # `make test`: the same examples on every run and every clean checkout (no example database, derandomized),
    # so a green run is reproducible. `make fuzz` (CAGD_HYPOTHESIS_PROFILE=fuzz): fresh random seeds and many
    # more examples; what it finds becomes a fixed regression test. Per-test counts go through
    # `strategies.examples(n)`, which the fuzz profile raises to its own count.
    settings.register_profile("ci", max_examples=60, deadline=None, derandomize=True, database=None,
                              print_blob=True, suppress_health_check=[HealthCheck.too_slow])
    settings.register_profile("fuzz", max_examples=int(os.environ.get("CAGD_FUZZ_EXAMPLES", "2000")),
                              deadline=None, derandomize=False, database=None, print_blob=True,
                              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                                     HealthCheck.filter_too_much])
    settings.load_profile(os.environ.get("CAGD_HYPOTHESIS_PROFILE", "ci"))
except ImportError:  # hypothesis is installed by `make test`; without it the property tests fail to import
    pass


def pytest_configure(config):
    # GUI tests render screenshots; a test run leaves the checkout clean, so they go to a temporary folder
    # unless CAGD_SCREENSHOTS says otherwise (`make screenshots` points it at docs/images).
    if not os.environ.get("CAGD_SCREENSHOTS"):
        os.environ["CAGD_SCREENSHOTS"] = tempfile.mkdtemp(prefix="cagd-screenshots-")
    config.addinivalue_line("markers", "freecad: needs FreeCAD's Part (OCC) in this process")
    config.addinivalue_line("markers", "gui: runs the real FreeCAD GUI under Xvfb")


def pytest_collection_modifyitems(config, items):
    for item in items:
        path = str(item.fspath)
        if os.sep + "occ" + os.sep in path:
            item.add_marker(pytest.mark.freecad)
        if os.sep + "gui" + os.sep in path:
            item.add_marker(pytest.mark.gui)


def pytest_ignore_collect(collection_path, config):
    """Without FreeCAD (only when explicitly allowed), do not even import the FreeCAD test modules."""
    if os.environ.get("CAGD_ALLOW_NO_FREECAD") == "1" and not _fc.available():
        parts = str(collection_path).split(os.sep)
        return "occ" in parts or "gui" in parts
    return None


if _fc.lib_folder():
    try:
        _fc.import_freecad()
    except ImportError:
        pass


def pytest_terminal_summary(terminalreporter):
    folder = os.environ.get("CAGD_SCREENSHOTS", "")
    if folder and os.path.isdir(folder) and os.listdir(folder):
        terminalreporter.write_line(f"screenshots of this run: {folder}")

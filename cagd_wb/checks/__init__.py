"""Verification and benchmark entries, one module a capability (demo entries live in :mod:`cagd_wb.samples`).

There is no central switch: every module in this package is discovered, and every function whose
name starts with ``verify_`` or ``bench_`` is an entry.

- ``verify_*(rng) -> list[dict]``: compute the same thing ours and OCC's way on fresh random input
  (``rng`` is a ``numpy.random.Generator``); each row is
  ``{"capability": str, "cases": int, "max_dev": float, "tol": float}`` (``ok`` is ``max_dev <= tol``).
- ``bench_*(quick) -> list[dict]``: side-by-side timings on the same data in the same run; each row is
  ``{"benchmark": str, "ours": float, "peer": float, "peer_name": str, "unit": str,
  "higher_is_better": bool}`` and optionally ``"note"``; the ratio is computed by the runner.

Modules here may use every layer (they are tools, not part of the layered stack); a module that
needs FreeCAD imports it through :mod:`cagd_wb.occ.freecad`.
"""
import importlib
import pkgutil


def modules():
    """Import and return every module of this package, sorted by name."""
    found = []
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if not info.name.startswith("_"):
            found.append(importlib.import_module(__name__ + "." + info.name))
    return found


def entries(prefix):
    """``[(module_name, function_name, function)]`` for every entry whose name starts with ``prefix``."""
    out = []
    for mod in modules():
        for name in sorted(vars(mod)):
            fn = getattr(mod, name)
            if name.startswith(prefix) and callable(fn) and getattr(fn, "__module__", None) == mod.__name__:
                out.append((mod.__name__.rsplit(".", 1)[1], name, fn))
    return out

"""A quick self-test inside FreeCAD: ``freecadcmd -t cagd_wb.selftest`` (or Test workbench → cagd_wb.selftest).

It runs every ``verify_*`` entry of :mod:`cagd_wb.checks` (ours against OCC on fresh random input) and fails
on any row beyond its tolerance: the same checks as ``python -m cagd_wb verify``, from inside FreeCAD.
The seed is printed; ``CAGD_SEED=N`` repeats a run.
"""
import os
import sys
import unittest

import numpy as np


class VerifyAgainstOCC(unittest.TestCase):
    """One test per verify entry."""


def _seed():
    text = os.environ.get("CAGD_SEED", "")
    return int(text) if text.strip() else int(np.random.SeedSequence().entropy % 2 ** 32)


SEED = _seed()


def _make_test(fn, index):
    def test(self):
        rows = fn(np.random.default_rng([SEED, index]))
        bad = [r for r in rows if not r["max_dev"] <= r["tol"]]
        self.assertFalse(bad, "beyond tolerance: " + "; ".join(
            f"{r['capability']} {r['max_dev']:.3e} > {r['tol']:.1e}" for r in bad))
    return test


def _register():
    from cagd_wb.checks import entries
    print(f"cagd_wb.selftest: seed {SEED} (repeat with CAGD_SEED={SEED})", file=sys.stderr)
    for index, (mod, name, fn) in enumerate(entries("verify_")):
        setattr(VerifyAgainstOCC, f"test_{mod}_{name[len('verify_'):]}", _make_test(fn, index))


_register()

"""Command line: ``python -m cagd_wb verify | bench [--quick] [--json FILE] [--md FILE] | demo --out DIR``.

Entries come from the modules of :mod:`cagd_wb.checks` (each capability registers its own).
Run with FreeCAD's Python (``/usr/bin/python3`` on Debian); FreeCAD's lib folder is found by
:mod:`cagd_wb.occ.freecad`.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import traceback

import numpy as np


def _run_verify(args):
    from cagd_wb.checks import entries
    rng = np.random.default_rng(args.seed)
    rows, failed = [], False
    for mod, name, fn in entries("verify_"):
        if args.only and args.only not in mod:
            continue
        try:
            got = fn(rng)
        except Exception as exc:  # a crashing check is a failed check, reported with its cause
            traceback.print_exc()
            got = [{"capability": f"{mod}.{name}", "cases": 0, "max_dev": math.inf, "tol": 0.0,
                    "error": f"{type(exc).__name__}: {exc}"}]
        for row in got:
            row["ok"] = bool(row["max_dev"] <= row["tol"]) and "error" not in row
            failed |= not row["ok"]
            rows.append(row)
    width = max([len(r["capability"]) for r in rows] + [10])
    print(f"{'capability':<{width}}  {'cases':>7}  {'max deviation':>13}  {'tolerance':>9}  ok")
    for r in rows:
        print(f"{r['capability']:<{width}}  {r['cases']:>7}  {r['max_dev']:>13.3e}  {r['tol']:>9.1e}  "
              f"{'ok' if r['ok'] else 'FAIL ' + r.get('error', '')}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    return 1 if failed else 0


def _markdown(rows):
    lines = ["| benchmark | ours | peer | peer value | unit | ratio (ours vs peer) |",
             "|---|---:|---|---:|---|---:|"]
    for r in rows:
        lines.append(f"| {r['benchmark']} | {r['ours']:.4g} | {r['peer_name']} | {r['peer']:.4g} | "
                     f"{r['unit']} | {r['ratio']:.3g}× |")
    return "\n".join(lines) + "\n"


def _run_bench(args):
    from cagd_wb.checks import entries
    rows = []
    for mod, name, fn in entries("bench_"):
        if args.only and args.only not in mod:
            continue
        print(f"# {mod}.{name}", file=sys.stderr, flush=True)
        for row in fn(args.quick):
            hib = row.get("higher_is_better", True)
            row["ratio"] = (row["ours"] / row["peer"]) if hib else (row["peer"] / row["ours"])
            rows.append(row)
    md = _markdown(rows)
    print(md)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    if args.md:
        with open(args.md, "w") as fh:
            fh.write(md)
    return 0


def _run_demo(args):
    """Build ``demo.FCStd`` in the real FreeCAD GUI under Xvfb and render PNGs into ``--out``."""
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gui", "demo_script.py")
    from cagd_wb.gui.launch import run_freecad_gui
    result = run_freecad_gui(script, {"CAGD_DEMO_OUT": out}, timeout=args.timeout)
    sys.stdout.write(result.output)
    if result.returncode != 0 or "Traceback" in result.output:
        print("demo failed", file=sys.stderr)
        return 1
    print(f"demo written to {out}")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m cagd_wb", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    v = sub.add_parser("verify", help="ours against OCC on fresh random input; exit 1 on any failure")
    v.add_argument("--seed", type=int, default=None)
    v.add_argument("--only", default="", help="run only the entries of modules whose name contains this")
    v.add_argument("--json")
    b = sub.add_parser("bench", help="speed ratios against peers measured in the same run")
    b.add_argument("--quick", action="store_true")
    b.add_argument("--only", default="")
    b.add_argument("--json")
    b.add_argument("--md")
    d = sub.add_parser("demo", help="build demo.FCStd in the FreeCAD GUI (Xvfb) and render it")
    d.add_argument("--out", default="demo")
    d.add_argument("--timeout", type=float, default=600)
    args = parser.parse_args(argv)
    return {"verify": _run_verify, "bench": _run_bench, "demo": _run_demo}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())

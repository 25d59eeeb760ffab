"""Command line: ``python -m cagd_wb verify | bench [--quick] [--json FILE] [--md FILE] | demo --out DIR``.

The verify and bench entries come from the modules of :mod:`cagd_wb.checks`, the demo entries from those of
:mod:`cagd_wb.samples` (each capability registers its own; see ``docs/architecture.md``).
Run with FreeCAD's Python (``/usr/bin/python3`` on Debian); FreeCAD's lib folder is found by
:mod:`cagd_wb.occ.freecad`.
"""
import argparse
import json
import math
import os
import sys
import traceback

import numpy as np


def _run_verify(args):
    from cagd_wb.checks import entries
    seed = args.seed if args.seed is not None else int(np.random.SeedSequence().entropy % 2 ** 32)
    print(f"verify: seed {seed} (repeat with --seed {seed})", flush=True)
    rng = np.random.default_rng(seed)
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
    """The bench table: ours, the peer of the row, and where measured OCC's compiled anchor (same run)."""
    lines = ["| benchmark | ours | peer | peer value | unit | ratio (ours vs peer) | vs OCC C++ |",
             "|---|---:|---|---:|---|---:|---:|"]
    for r in rows:
        if "anchor_ratio" in r:
            anchor = f"{r['anchor_ratio']:.3g}×"
        elif "anchor_note" in r:
            anchor = f"not measured ({r['anchor_note']})"
        else:
            anchor = "—"
        lines.append(f"| {r['benchmark']} | {r['ours']:.4g} | {r['peer_name']} | {r['peer']:.4g} | "
                     f"{r['unit']} | {r['ratio']:.3g}× | {anchor} |")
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
            if "anchor" in row:
                row["anchor_ratio"] = (row["ours"] / row["anchor"]) if hib else (row["anchor"] / row["ours"])
            rows.append(row)
    md = _markdown(rows)
    print(md)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    if args.plot:
        _plot(rows, args.plot)
    if args.md:
        with open(args.md, "w") as fh:
            fh.write(_page(md, args, rows))
    return 0


def _summary(rows):
    """The page's first lines in words: the rows that lead and trail OCC's compiled anchor, and the interactive
    recompute rows that meet or miss their 0.3 s target (all from this run's ratios)."""
    def names(sel):
        return "; ".join(f"{r['benchmark']} ({r[key]:.2g}×)" for r, key in sel) or "none"
    anchored = [r for r in rows if "anchor_ratio" in r]
    lead = [(r, "anchor_ratio") for r in anchored if r["anchor_ratio"] >= 1]
    trail = [(r, "anchor_ratio") for r in anchored if r["anchor_ratio"] < 1]
    waits = [r for r in rows if r.get("peer_name", "").startswith("target") or r.get("peer_name") == "issue 14 target"]
    met = [(r, "ratio") for r in waits if r["ratio"] >= 1]
    missed = [(r, "ratio") for r in waits if r["ratio"] < 1]
    unmeasured = [r["benchmark"] for r in rows if "anchor_note" in r]
    out = [f"**Against OCC's compiled C++ (same run, same parameters)** we lead on {len(lead)} of {len(anchored)} "
           f"rows: {names(lead)}. We trail on: {names(trail)}.", ""]
    if unmeasured:
        out += [f"Not measured against the C++ anchor (the row says why): {'; '.join(unmeasured)}.", ""]
    if waits:
        out += [f"**Interactive recomputes** (target 0.3 s): {len(met)} of {len(waits)} meet it; missed: "
                f"{names(missed)}.", ""]
    return out


def _page(table, args, rows=()):
    """``docs/benchmarks.md``: how the figures were made, a summary in words, the plot, the table."""
    import datetime
    import platform
    head = ["# Benchmarks", "",
            f"Made by `python -m cagd_wb bench{' --quick' if args.quick else ''}` on "
            f"{datetime.date.today().isoformat()} ({platform.machine()}, {os.cpu_count()} cores, Python "
            f"{platform.python_version()}, numpy {np.__version__}). Every ratio compares ours with a peer timed "
            "in the same run on the same data (median of repeats); ratios above 1 favour ours (for times and "
            "counts the ratio is peer / ours). These machines are shared and noisy: single runs scatter by "
            "tens of percent.", ""] + _summary(rows)
    if args.plot:
        rel = os.path.relpath(args.plot, os.path.dirname(os.path.abspath(args.md)))
        head += [f"![ratios, log scale]({rel})", ""]
    return "\n".join(head) + "\n" + table


def _plot(rows, path):
    """Horizontal bars of the ratios on a log scale, with the parity line."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = [f"{r['benchmark']} vs {r['peer_name']}" for r in rows]
    ratios = [max(r["ratio"], 1e-6) for r in rows]
    fig, ax = plt.subplots(figsize=(11, 0.28 * len(rows) + 1.2))
    colors = ["#2e7d32" if x >= 1 else "#c62828" for x in ratios]
    ax.barh(range(len(rows)), ratios, color=colors)
    ax.set_xscale("log")
    ax.axvline(1.0, color="black", lw=0.8)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels(labels, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel("ratio (ours vs peer, same run; > 1 favours ours)")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _run_demo(args):
    """Build ``demo.FCStd`` in the real FreeCAD GUI under Xvfb (``gui/demo_script.py``, which runs every
    ``demo_*`` of :mod:`cagd_wb.samples`) and render PNGs into ``--out``."""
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
    v.add_argument("--seed", type=int, default=None, help="random seed (printed; fresh when not given)")
    v.add_argument("--only", default="", help="run only the entries of modules whose name contains this")
    v.add_argument("--json")
    b = sub.add_parser("bench", help="speed ratios against peers measured in the same run")
    b.add_argument("--quick", action="store_true")
    b.add_argument("--only", default="")
    b.add_argument("--json")
    b.add_argument("--md", help="write a Markdown page (table, plot) to this file")
    b.add_argument("--plot", help="write a PNG plot of the ratios to this file")
    d = sub.add_parser("demo", help="build demo.FCStd in the FreeCAD GUI (Xvfb) and render it")
    d.add_argument("--out", default="demo")
    d.add_argument("--timeout", type=float, default=600)
    args = parser.parse_args(argv)
    return {"verify": _run_verify, "bench": _run_bench, "demo": _run_demo}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())

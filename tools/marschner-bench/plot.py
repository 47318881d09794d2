#!/usr/bin/python3
"""Plots the error-against-run-time frontier from marschner-bench's bench.json:
every path (mode and call) on the circular workload (the typical fibers made
circular: tables apply, and the quad reference holds the same model there; on
elliptical fibers the exact mode traces the cross section and the quad reference
takes eta*), as a point of ns per evaluation against each error, log-log,
four panels (implementation, approximation max relative, approximation
energy-weighted L1, physics L1 against the traced fiber), with the Pareto front
(no point both faster and more accurate) drawn through each.

usage: plot.py BENCH_JSON OUT_PNG   (Debian's python3-matplotlib)
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"kajiya-kay": "tab:orange", "cubic": "tab:blue", "exact": "tab:green"}
MARKERS = {"batch": "o", "single": "^", "dirs": "D", "scalar": "x",
           "table 1e-1": "s", "table 1e-2": "P", "table 1e-3": "*"}
PANELS = [("impl_err_max", "implementation: max relative vs own quad"),
          ("total_err_max", "approximation: max relative vs quad exact"),
          ("total_err_l1", "approximation: energy-weighted L1 vs quad exact"),
          ("phys_err_l1", "physics: L1 vs traced fiber (bin averages)")]
FLOOR = 1e-17


def frontier(points):
    """The points no other point beats in both time and error, by time."""
    front, best = [], float("inf")
    for ns, err in sorted(points):
        if err < best:
            front.append((ns, err))
            best = err
    return front


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1], encoding="utf-8") as f:
        bench = json.load(f)
    rows = [r for r in bench["rows"] if r["workload"] == "circular"]
    if not rows:
        sys.stderr.write(f"plot.py: {argv[1]} has no circular rows\n")
        return 1
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), dpi=100)
    for ax, (key, title) in zip(axes.flat, PANELS):
        points = []
        for r in rows:
            err = r[key]
            if err < 0:  # not measured
                continue
            err = max(err, FLOOR)
            points.append((r["ns_median"], err))
            ax.scatter(r["ns_median"], err, color=COLOURS[r["mode"]],
                       marker=MARKERS.get(r["call"], "o"), s=50,
                       label=f'{r["mode"]} {r["call"]}')
        if not points:
            ax.set_visible(False)
            continue
        front = frontier(points)
        ax.step([p[0] for p in front], [p[1] for p in front], where="post",
                color="grey", alpha=0.6, linewidth=1)
        if key == "phys_err_l1" and bench.get("trace_noise_l1", -1) > 0:
            ax.axhline(bench["trace_noise_l1"], color="grey", linestyle=":", linewidth=1)
            ax.text(ax.get_xlim()[0], bench["trace_noise_l1"], " trace noise", fontsize=7,
                    va="bottom", color="grey")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("ns per evaluation (median, one thread)", fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, loc="center right")
    fig.suptitle(f'libmarschner {bench["library"]}: error against run time '
                 '(typical fibers made circular)', fontsize=10)
    fig.subplots_adjust(left=0.07, right=0.84, top=0.92, bottom=0.07, hspace=0.3, wspace=0.25)
    tmp = argv[2] + ".tmp.png"
    fig.savefig(tmp)
    os.replace(tmp, argv[2])  # no half-written PNG
    print(f"wrote {argv[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

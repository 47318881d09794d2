#!/usr/bin/python3
"""Plots error against run time from marschner-bench's bench.json: one point per
evaluation mode and workload (batch calls), total error filled, implementation
error hollow, log-log.

usage: plot.py BENCH_JSON OUT_PNG   (Debian's python3-matplotlib)
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = {"typical": "o", "stiff": "s"}
COLOURS = {"kajiya-kay": "tab:orange", "cubic": "tab:blue", "exact": "tab:green"}


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1], encoding="utf-8") as f:
        rows = [r for r in json.load(f)["rows"] if r["call"] == "batch"]
    if not rows:
        sys.stderr.write(f"plot.py: {argv[1]} has no batch rows\n")
        return 1
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=100)
    for r in rows:
        m, c = MARKERS[r["workload"]], COLOURS[r["mode"]]
        ax.scatter(r["ns_median"], max(r["total_err_max"], 1e-17), marker=m, color=c, s=60,
                   label=f'{r["mode"]}, {r["workload"]}: total')
        ax.scatter(r["ns_median"], max(r["impl_err_max"], 1e-17), marker=m, facecolors="none",
                   edgecolors=c, s=60, label=f'{r["mode"]}, {r["workload"]}: implementation')
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("ns per evaluation (median, batch, one thread)")
    ax.set_ylabel("max relative error")
    ax.set_title("libmarschner: error against run time")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, loc="center left", bbox_to_anchor=(1.0, 0.5))
    fig.tight_layout()
    tmp = argv[2] + ".tmp.png"
    fig.savefig(tmp)
    os.replace(tmp, argv[2])  # no half-written PNG
    print(f"wrote {argv[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

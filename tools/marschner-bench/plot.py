#!/usr/bin/python3
"""Plots the error-against-run-time frontier from marschner-bench's bench.json:
every row as a point of ns per evaluation (per sample for the sampling rows)
against each error, log-log, one panel per error (implementation, approximation
max relative, approximation energy-weighted L1, and physics L1 against each
traced fiber), with the Pareto front (no point both faster and more accurate)
drawn through each panel's points. Colour is the mode, the marker the call,
the fill the workload: filled the circular fibers, hollow the typical
(elliptical) ones; a scene's plan and its full model are plotted on their own
workload (plans), in purple. The stiff workload is left out (its points measure
the stiff places, not the paths).

usage: plot.py BENCH_JSON OUT_PNG   (Debian's python3-matplotlib)
"""
import json
import os
import sys

try:
    import matplotlib
except ImportError:
    sys.exit("plot.py: needs matplotlib: Debian's python3-matplotlib "
             "(apt-get install python3-matplotlib), or matplotlib from PyPI")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

COLOURS = {"kajiya-kay": "tab:orange", "cubic": "tab:blue", "exact": "tab:green"}
PLAN_COLOUR = "tab:purple"
MARKERS = {"batch": "o", "single": "^", "dirs": "D", "scalar": "x",
           "table 1e-1": "s", "table 1e-2": "P", "table 1e-3": "*",
           "plan": "v", "sample": "h"}
FLOOR = 1e-17


def frontier(points):
    """The points no other point beats in both time and error, by time."""
    front, best = [], float("inf")
    for ns, err in sorted(points):
        if err < best:
            front.append((ns, err))
            best = err
    return front


def style(row):
    """Colour, marker and fill of a row's point."""
    scene = row["workload"] not in ("typical", "circular", "stiff")
    colour = PLAN_COLOUR if scene else COLOURS[row["mode"]]
    marker = MARKERS.get(row["call"], "o")
    filled = row["workload"] != "typical" and not (scene and row["call"] != "plan")
    return colour, marker, filled


def panel(ax, rows, value, title, noise=None):
    points = []
    for r in rows:
        err = value(r)
        if err is None:  # not measured (null in bench.json)
            continue
        err = max(err, FLOOR)
        points.append((r["ns_median"], err))
        colour, marker, filled = style(r)
        if marker == "x":
            ax.scatter(r["ns_median"], err, color=colour, marker=marker, s=40)
        else:
            ax.scatter(r["ns_median"], err, marker=marker, s=40,
                       facecolors=colour if filled else "none", edgecolors=colour)
    if not points:
        ax.set_visible(False)
        return
    front = frontier(points)
    ax.step([p[0] for p in front], [p[1] for p in front], where="post",
            color="grey", alpha=0.6, linewidth=1)
    if noise is not None and noise > 0:
        ax.axhline(noise, color="grey", linestyle=":", linewidth=1)
        ax.text(ax.get_xlim()[0], noise, " trace noise", fontsize=7, va="bottom", color="grey")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_title(title, fontsize=8)
    ax.set_xlabel("ns per evaluation or sample (median, one thread)", fontsize=7)
    ax.tick_params(labelsize=7)
    ax.grid(True, which="both", alpha=0.3)


def legend_handles():
    handles = [Line2D([], [], linestyle="", marker="o", color=c, label=m) for m, c in COLOURS.items()]
    handles.append(Line2D([], [], linestyle="", marker="v", color=PLAN_COLOUR,
                          label="scene (plan, full cubic hollow)"))
    handles += [Line2D([], [], linestyle="", marker=mk, color="black",
                       markerfacecolor="none" if mk != "x" else "black", label=call)
                for call, mk in MARKERS.items()]
    handles.append(Line2D([], [], linestyle="", marker="o", color="grey", label="circular fibers"))
    handles.append(Line2D([], [], linestyle="", marker="o", color="grey", markerfacecolor="none",
                          label="typical (elliptical)"))
    return handles


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1], encoding="utf-8") as f:
        bench = json.load(f)
    rows = [r for r in bench["rows"] if r["workload"] != "stiff"]
    if not rows:
        sys.stderr.write(f"plot.py: {argv[1]} has no rows to plot\n")
        return 1
    traces = bench.get("traces", [])
    panels = [(lambda r: r["impl_err_max"], "implementation: max relative vs own quad"),
              (lambda r: r["total_err_max"], "approximation: max relative vs quad exact"),
              (lambda r: r["total_err_l1"], "approximation: energy-weighted L1 vs quad exact")]
    for k, t in enumerate(traces):
        panels.append((lambda r, k=k: r["phys_err_l1"][k] if k < len(r["phys_err_l1"]) else None,
                       f'physics: L1 vs {t["label"]} ({t["quantity"]})', t["noise_l1"]))
    cols = 4 if len(panels) > 4 else 2
    nrows = (len(panels) + 1 + cols - 1) // cols  # one cell for the legend
    fig, axes = plt.subplots(nrows, cols, figsize=(4.4 * cols, 4.0 * nrows), dpi=100)
    cells = list(axes.flat)
    for ax, spec in zip(cells, panels):
        panel(ax, rows, spec[0], spec[1], spec[2] if len(spec) > 2 else None)
    for ax in cells[len(panels):]:
        ax.axis("off")
    cells[-1].legend(handles=legend_handles(), fontsize=8, loc="center", frameon=False, ncol=2)
    fig.suptitle(f'libmarschner {bench["library"]}: error against run time '
                 '(sample rows: ns per sample, error of the albedo estimate)', fontsize=10)
    fig.subplots_adjust(left=0.05, right=0.98, top=0.9, bottom=0.08, hspace=0.45, wspace=0.25)
    tmp = argv[2] + ".tmp.png"
    fig.savefig(tmp)
    os.replace(tmp, argv[2])  # no half-written PNG
    print(f"wrote {argv[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

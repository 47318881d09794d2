#!/usr/bin/python3
"""Plots N(phi) of the traced fiber and of the model, lobe by lobe, from the
tables that `marschner-compare --curves DIR` writes (docs/tables.md).

usage: plot-compare.py DIR [OUT_DIR]   (uses Debian's python3-numpy, python3-matplotlib)
"""
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LOBES = ["R", "TT", "TRT"]
COLOURS = {"R": "tab:blue", "TT": "tab:green", "TRT": "tab:red", "P3": "tab:purple"}


def read_table(path):
    """Reads a CSV table: '#' metadata lines, one header line, numeric rows."""
    meta, header, rows = {}, None, []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                key, eq, value = line[1:].partition("=")
                if eq:
                    meta[key.strip()] = value.strip()
                continue
            fields = [x.strip() for x in line.split(",")]
            if header is None:
                header = fields
                continue
            if len(fields) != len(header):
                raise ValueError(f"{path}:{number}: {len(fields)} fields, header has {len(header)}")
            rows.append([float(x) for x in fields])
    if header is None or not rows:
        raise ValueError(f"{path}: no samples")
    data = np.array(rows)
    if not np.all(np.isfinite(data)):
        raise ValueError(f"{path}: a value is not finite")
    return meta, {name: data[:, k] for k, name in enumerate(header)}


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    src = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) == 3 else src
    cases = sorted({os.path.basename(p).split("-trace-")[0] for p in glob.glob(os.path.join(src, "*-trace-all.csv"))})
    if not cases:
        sys.exit(f"plot-compare: no *-trace-all.csv tables in {src}")
    for case in cases:
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), sharex=True)
        meta, _ = read_table(os.path.join(src, f"{case}-trace-all.csv"))
        sigma = meta.get("sigma_a", "?,?,?").split(",")
        for c, (ax, channel) in enumerate(zip(axes, "RGB")):
            for lobe in LOBES + ["P3"]:
                _, t = read_table(os.path.join(src, f"{case}-trace-{lobe}.csv"))
                phi = t["phi_r"] - t["phi_i"]
                ax.plot(phi, t[channel], color=COLOURS[lobe], lw=1.2, label=f"trace {lobe}")
                if lobe in LOBES:
                    _, m = read_table(os.path.join(src, f"{case}-model-{lobe}.csv"))
                    ax.plot(m["phi_r"] - m["phi_i"], m[channel], color=COLOURS[lobe], lw=1.0,
                            ls="--", label=f"model {lobe}")
            ax.set_yscale("log")
            ax.set_ylim(1e-4, 10)
            ax.set_xlim(-180, 180)
            ax.set_xlabel("phi = phi_r - phi_i (deg)")
            ax.set_title(f"channel {channel}: sigma_a = {float(sigma[c]):g}")
            ax.grid(alpha=0.3)
        axes[0].set_ylabel("N(phi) (1/rad)")
        axes[0].legend(fontsize=7, ncol=2)
        fig.suptitle(f"{case}: traced fiber (solid) and model (dashed)")
        fig.tight_layout()
        path = os.path.join(out, f"{case}.png")
        fig.savefig(path, dpi=90)
        plt.close(fig)
        print(path)


if __name__ == "__main__":
    main()

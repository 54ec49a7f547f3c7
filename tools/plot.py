#!/usr/bin/env python3
"""Time-series plots of sempp runs (observables.csv, cells.csv), with the plotted series as CSV.

  tools/plot.py RUN [RUN ...] [--y COL,COL,...] [--cells COL] [--out FIG.png] [--csv SERIES.csv]

One run: each column against time, one panel per column (default: every column but time and stage).
Several runs (an ensemble, same times): the mean with a band of one standard deviation; the CSV holds
COL_mean and COL_sd. --cells COL: COL of cells.csv, one line per cell (one run).
Outputs default to RUN/plots/observables.png (.csv) or RUN/plots/cells_COL.png (.csv).
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_table(path):
    with open(path) as fh:
        rows = list(csv.reader(fh))
    if not rows:
        sys.exit(f"{path}: empty")
    header, data = rows[0], rows[1:]
    return header, [[float(v) for v in r] for r in data]


def column(header, data, name, path):
    if name not in header:
        sys.exit(f"{path}: no column \"{name}\" (columns: {', '.join(header)})")
    k = header.index(name)
    return [r[k] for r in data]


def write_series(path, columns):
    """columns: list of (name, values), all of the same length."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([n for n, _ in columns])
        for row in zip(*[v for _, v in columns]):
            w.writerow([repr(float(x)) for x in row])


def panels(n):
    fig, axes = plt.subplots(n, 1, figsize=(7, 2.2 * n + 0.6), sharex=True, squeeze=False)
    return fig, [a[0] for a in axes]


def plot_observables(runs, names, out_png, out_csv):
    tables = [read_table(os.path.join(r, "observables.csv")) for r in runs]
    header = tables[0][0]
    names = names or [c for c in header if c not in ("time", "stage")]
    times = [column(h, d, "time", r) for (h, d), r in zip(tables, runs)]
    if any(t != times[0] for t in times[1:]):
        sys.exit("the runs do not share their observation times: plot them one by one")
    t = times[0]
    series = [("time", t)]
    fig, axes = panels(len(names))
    for ax, name in zip(axes, names):
        values = [column(h, d, name, r) for (h, d), r in zip(tables, runs)]
        if len(runs) == 1:
            ax.plot(t, values[0], lw=1.2)
            series.append((name, values[0]))
        else:
            mean = [sum(v[i] for v in values) / len(values) for i in range(len(t))]
            sd = [math.sqrt(sum((v[i] - mean[i]) ** 2 for v in values) / (len(values) - 1)) for i in range(len(t))]
            ax.fill_between(t, [m - s for m, s in zip(mean, sd)], [m + s for m, s in zip(mean, sd)], alpha=0.3, lw=0)
            ax.plot(t, mean, lw=1.2)
            series += [(name + "_mean", mean), (name + "_sd", sd)]
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time (s)")
    if len(runs) > 1:
        axes[0].set_title(f"mean and one standard deviation of {len(runs)} runs")
    fig.tight_layout()
    fig.savefig(out_png, dpi=120)
    write_series(out_csv, series)


def plot_cells(run, name, out_png, out_csv):
    header, data = read_table(os.path.join(run, "cells.csv"))
    time, cell, value = (column(header, data, c, run) for c in ("time", "cell", name))
    by_cell = {}
    for t, c, v in zip(time, cell, value):
        by_cell.setdefault(int(c), []).append((t, v))
    fig, axes = panels(1)
    for c, points in sorted(by_cell.items()):
        axes[0].plot([p[0] for p in points], [p[1] for p in points], lw=1.0, label=f"cell {c}")
    axes[0].set_xlabel("time (s)")
    axes[0].set_ylabel(name)
    axes[0].grid(alpha=0.3)
    if len(by_cell) <= 10:
        axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_png, dpi=120)
    write_series(out_csv, [("time", time), ("cell", cell), (name, value)])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="run output directories")
    ap.add_argument("--y", help="columns of observables.csv, comma-separated")
    ap.add_argument("--cells", help="a column of cells.csv, one line per cell")
    ap.add_argument("--out", help="PNG file")
    ap.add_argument("--csv", help="CSV of the plotted series")
    a = ap.parse_args(argv)
    base = os.path.join(a.runs[0], "plots")
    os.makedirs(base, exist_ok=True)
    if a.cells:
        if len(a.runs) != 1:
            sys.exit("--cells plots one run")
        out = a.out or os.path.join(base, f"cells_{a.cells}.png")
        plot_cells(a.runs[0], a.cells, out, a.csv or os.path.splitext(out)[0] + ".csv")
    else:
        out = a.out or os.path.join(base, "observables.png")
        plot_observables(a.runs, a.y.split(",") if a.y else None, out, a.csv or os.path.splitext(out)[0] + ".csv")
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Proliferation (Sec. 4.3, Fig. 15) from a sempp run with the cell_cycle process.

  tools/figures/colony.py RUN [--out PNG] [--runs 2000]

Left: the number of cells over time against the expectation of the branching process with the
run's phase durations (Monte Carlo of the timers alone, numpy's generator, independent of sempp's),
with its 5-95 % band. Right: cells per phase and SCEs per cell (min, mean, max).
The PNG comes with a CSV of the plotted series.
"""
import argparse
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from figure_io import save  # noqa: E402


def rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def branching(cycle, t_end, runs, seed=1):
    """Cell counts on a 1 s grid: each cell runs its phases from `start`; at a cytokinesis phase's
    start it divides, both daughters share that phase's duration, then draw their own."""
    rng = np.random.default_rng(seed)
    names, actions, mean, sd, nxt = cycle["phases"], cycle["actions"], cycle["mean"], cycle["sd"], cycle["next"]
    index = {n: k for k, n in enumerate(names)}

    def draw(k):
        while True:
            d = mean[k] + sd[k] * rng.standard_normal()
            if d > 0:
                return d

    grid = np.arange(0.0, t_end + 1.0)
    counts = np.zeros((runs, grid.size))
    for r in range(runs):
        births, cells = [], [(0.0, index[cycle["start"]])]  # (phase start time, phase)
        while cells:
            t, k = cells.pop()
            if t > t_end:
                continue
            if actions[k] == "cytokinesis":
                births.append(t)
                d = draw(k)
                cells += [(t + d, index[nxt[k]])] * 2
            else:
                cells.append((t + draw(k), index[nxt[k]]))
        births = np.sort(births)
        counts[r] = 1 + np.searchsorted(births, grid, side="right")
    return grid, counts.mean(axis=0), np.percentile(counts, 5, axis=0), np.percentile(counts, 95, axis=0)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run")
    p.add_argument("--out", help="PNG file (default: RUN/colony.png)")
    p.add_argument("--runs", type=int, default=2000, help="Monte Carlo runs of the branching process")
    a = p.parse_args()
    with open(os.path.join(a.run, "manifest.json")) as fh:
        scenario = json.load(fh)["scenario"]
    cycle = scenario["processes"]["cell_cycle"]
    stages = [s for s in scenario["stages"] if "cell_cycle" in s.get("processes", [])]
    t0 = sum(s["duration"] for s in scenario["stages"][: scenario["stages"].index(stages[0])])
    obs = [r for r in rows(os.path.join(a.run, "observables.csv")) if float(r["time"]) >= t0]
    t = np.array([float(r["time"]) - t0 for r in obs])
    cells = np.array([float(r["cells"]) for r in obs])
    grid, mean, lo, hi = branching(cycle, float(t[-1]), a.runs)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    left.semilogy(t, cells, color="k", label="run")
    left.semilogy(grid, mean, "--", color="tab:blue", label="branching process (timers only)")
    left.fill_between(grid, lo, hi, color="tab:blue", alpha=0.2, label="5-95 %")
    left.set_xlabel("time in the cycle stage (s)")
    left.set_ylabel("cells")
    left.legend(fontsize=8)
    left.set_title("cell count")
    columns = [("t_s", list(t)), ("cells", list(cells))]
    for name in cycle["phases"]:
        v = [float(r["phase_" + name]) for r in obs]
        right.plot(t, v, label=f"in {name}")
        columns.append((f"phase_{name}", v))
    ax2 = right.twinx()
    for key, style in (("sce_per_cell_min", ":"), ("sce_per_cell_mean", "-"), ("sce_per_cell_max", ":")):
        v = [float(r[key]) for r in obs]
        ax2.plot(t, v, style, color="0.4")
        columns.append((key, v))
    ax2.set_ylabel("SCEs per cell (grey: min, mean, max)")
    right.set_xlabel("time in the cycle stage (s)")
    right.set_ylabel("cells per phase")
    right.legend(fontsize=8, loc="upper left")
    right.set_title("phases and cell size")
    out = a.out or os.path.join(a.run, "colony.png")
    columns += [("expected_cells", list(np.interp(t, grid, mean)))]
    save(out, fig, columns)
    print(out)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Figures 12-14 of the paper from sempp runs: migration in 2D and 3D, two-cell circling.

  tools/figures/remodeling.py migration RUN [--out PNG]
  tools/figures/remodeling.py circling RUN_A RUN_B RUN_C [--out PNG]

migration: the centroid's path (left) and its net displacement against the displacement the
           events predict, sum of (y_front - y_rear) / N (right), over the migration stage.
circling:  the migrating cell's path around the quiescent one, in the quiescent cell's frame
           (left), and the centre-to-centre distance with the contact flag (right), per variant.
Each PNG comes with a CSV of the plotted series.
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from figure_io import save  # noqa: E402

UM = 1e6


def rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def last_stage_start(run):
    """Start time of the run's last stage: the last row of the stage before it (rows at a stage
    boundary are written once, by the stage that ends there)."""
    obs = rows(os.path.join(run, "observables.csv"))
    last = max(float(r["stage"]) for r in obs)
    return max([float(r["time"]) for r in obs if float(r["stage"]) < last], default=0.0)



def migration(run, png):
    t0 = last_stage_start(run)
    cell = [r for r in rows(os.path.join(run, "cells.csv")) if r["cell"] == "0" and float(r["time"]) >= t0]
    t = [float(r["time"]) - t0 for r in cell]
    x0, y0 = float(cell[0]["x"]), float(cell[0]["y"])
    x = [(float(r["x"]) - x0) * UM for r in cell]
    y = [(float(r["y"]) - y0) * UM for r in cell]
    net = [float(r["net_displacement"]) * UM for r in cell]
    pred = [float(r["predicted_displacement"]) * UM for r in cell]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.plot(x, y, color="tab:blue")
    a.plot(x[0], y[0], "o", color="k", label="start")
    a.plot(x[-1], y[-1], "s", color="tab:red", label="end")
    a.set_aspect("equal", adjustable="datalim")
    a.set_xlabel("x (um)")
    a.set_ylabel("y (um)")
    a.set_title("centroid path")
    a.legend(fontsize=8)
    b.plot(t, net, label="measured net displacement")
    b.plot(t, pred, "--", label="predicted: sum (y_front - y_rear) / N")
    b.set_xlabel("time in the migration stage (s)")
    b.set_ylabel("displacement (um)")
    b.set_title(f"directionality {float(cell[-1]['directionality']):.2f}")
    b.legend(fontsize=8)
    save(png, fig, [("t_s", t), ("x_um", x), ("y_um", y), ("net_um", net), ("predicted_um", pred)])


def circling(runs, png):
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4.5))
    columns = []
    for run, label, color in zip(runs, "abc", ["tab:gray", "tab:blue", "tab:orange"]):
        t0 = last_stage_start(run)
        cells = [r for r in rows(os.path.join(run, "cells.csv")) if float(r["time"]) >= t0]
        q = {r["time"]: r for r in cells if r["cell"] == "0"}
        m = [r for r in cells if r["cell"] == "1" and r["time"] in q]
        dx = [(float(r["x"]) - float(q[r["time"]]["x"])) * UM for r in m]
        dy = [(float(r["y"]) - float(q[r["time"]]["y"])) * UM for r in m]
        a.plot(dx, dy, color=color, label=f"({label})")
        a.plot(dx[-1], dy[-1], "s", color=color)
        obs = [r for r in rows(os.path.join(run, "observables.csv")) if float(r["time"]) >= t0]
        t = [float(r["time"]) - t0 for r in obs]
        d = [float(r["pair_distance"]) * UM for r in obs]
        contact = [float(r["pair_contact"]) for r in obs]
        b.plot(t, d, color=color, label=f"({label}) in contact {100 * sum(contact) / len(contact):.0f} %")
        columns += [(f"{label}_dx_um", dx), (f"{label}_dy_um", dy), (f"{label}_t_s", t), (f"{label}_distance_um", d),
                    (f"{label}_contact", contact)]
    a.plot(0, 0, "o", color="k", label="quiescent cell")
    a.set_aspect("equal", adjustable="datalim")
    a.set_xlabel("x - x_quiescent (um)")
    a.set_ylabel("y - y_quiescent (um)")
    a.set_title("migrating cell around the quiescent one")
    a.legend(fontsize=8)
    b.set_xlabel("time in the migration stage (s)")
    b.set_ylabel("centre-to-centre distance (um)")
    b.set_title("(a) none, (b) remodeling by d, (c) by d_int")
    b.legend(fontsize=8)
    n = max(len(v) for _, v in columns)
    save(png, fig, [(name, list(v) + [""] * (n - len(v))) for name, v in columns])


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["migration", "circling"])
    p.add_argument("runs", nargs="+", help="run output directories")
    p.add_argument("--out", help="PNG file (default: RUN/<kind>.png)")
    a = p.parse_args()
    if a.kind == "migration" and len(a.runs) != 1:
        p.error("migration takes one run")
    if a.kind == "circling" and len(a.runs) != 3:
        p.error("circling takes three runs: variants (a), (b), (c)")
    out = a.out or os.path.join(a.runs[0], a.kind + ".png")
    migration(a.runs[0], out) if a.kind == "migration" else circling(a.runs, out)
    print(out)


if __name__ == "__main__":
    main()

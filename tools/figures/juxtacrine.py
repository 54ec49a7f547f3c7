#!/usr/bin/env python3
"""Patterning intensity I(t) of a juxtacrine ensemble (Figs. 17-18): the replica mean of each
variation against signaling time, from DIR/summary.csv of `sempp ensemble`.

    tools/figures/juxtacrine.py DIR/summary.csv KEY OUT.png [--stage K] [--title TEXT]

KEY is the varied key (a column of summary.csv; without it, one curve); --stage keeps the rows of that stage only (the
signaling stage of a multi-stage scenario)."""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_io  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def series(summary, key, stage):
    """{value: (signal times, mean I, sd I)} in the order the values first appear."""
    out = {}
    with open(summary, newline="") as fh:
        for row in csv.DictReader(fh):
            if stage is not None and round(float(row["stage_mean"])) != stage:
                continue
            t, m, s = out.setdefault(row.get(key, "-"), ([], [], []))
            t.append(float(row["signal_time_mean"]))
            m.append(float(row["intensity_mean"]))
            s.append(float(row["intensity_sd"]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("summary")
    ap.add_argument("key")
    ap.add_argument("out")
    ap.add_argument("--stage", type=int)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    data = series(a.summary, a.key, a.stage)
    if not data:
        sys.exit(f"{a.summary}: no rows (key {a.key}, stage {a.stage})")
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    columns = []
    for value, (t, m, s) in data.items():
        ax.plot(t, m, label=f"{a.key.split('.')[-1]} = {value}" if value != "-" else "mean of the replicas")
        columns += [(f"signal_time_{value}", t), (f"intensity_mean_{value}", m), (f"intensity_sd_{value}", s)]
    ax.set_xlabel("signaling time (min)")
    ax.set_ylabel("patterning intensity I (molecules)")
    ax.set_title(a.title)
    ax.legend(fontsize=8)
    figure_io.save(a.out, fig, columns)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Creep curves (Figs. 10-11): strain against time since the load was applied, one curve per
variation of each ensemble, from DIR/summary.csv of `sempp ensemble` (replica means), plus a
table of what the docs report: end-of-load strain, compliance, residual strain after unloading,
the log-log slope of the loading curve before and after 1 s (a power law J ~ t^0.24, Desprat et
al. 2005, has the same slope in both), fluctuations, and the response (creep, plastic flow as
reported by the run's `flowing`, rupture).

    tools/figures/creep.py OUT.png KEY SUMMARY[=LABEL]... [--title TEXT]

KEY is the varied key (a column of summary.csv; a summary without it is one curve, e.g. a control).
Curves of the second and later summaries are dashed, dotted, ..."""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_io  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def curves(summary, key):
    """{value: rows} with rows the dicts of summary.csv (floats) in time order; a summary without
    the column KEY (an ensemble that varied something else, or nothing) is one curve, value "-"."""
    out = {}
    with open(summary, newline="") as fh:
        for row in csv.DictReader(fh):
            value = row.get(key, "-")
            out.setdefault(value, []).append({k: float(v) for k, v in row.items() if k != key and v != "" and
                                              not k.startswith("processes.")})
    return out


def power_law_exponent(t, j):
    """Least-squares slope of log j against log t (points with t > 0 and j > 0)."""
    pts = [(math.log(a), math.log(b)) for a, b in zip(t, j) if a > 0 and b > 0]
    if len(pts) < 3:
        return math.nan
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sxx if sxx > 0 else math.nan


def roughness(values, width):
    """Root mean square of values minus their centred moving mean over `width` points."""
    h = width // 2
    res = [values[i] - sum(values[i - h:i + h + 1]) / (2 * h + 1) for i in range(h, len(values) - h)]
    return math.sqrt(sum(r * r for r in res) / len(res)) if res else math.nan


def load_onset(rows):
    """Time the load was applied: that of the last unloaded row before the first loaded one (a
    loaded stage's first row is the state the previous stage ended with); None if never loaded."""
    for prev, r in zip(rows, rows[1:]):
        if r["stress_mean"] > 0:
            return prev["time"]
    return None


def rate_ratio(loaded, t0):
    """Strain rate over the last second of the load over that of its first second (0 at t0)."""
    t1 = loaded[-1]["time"]
    span = min(1.0, 0.5 * (t1 - t0))
    if span <= 0:
        return math.nan
    first = next(r["strain_mean"] for r in loaded if r["time"] >= t0 + span - 1e-9)
    before_end = next(r["strain_mean"] for r in loaded if r["time"] >= t1 - span - 1e-9)
    return (loaded[-1]["strain_mean"] - before_end) / first if first > 0 else math.nan


def split_at(loaded, t0, lo, hi):
    """(times since t0, strains) of the loaded rows with lo < t - t0 <= hi."""
    pts = [(r["time"] - t0, r["strain_mean"]) for r in loaded if lo < r["time"] - t0 <= hi]
    return [p[0] for p in pts], [p[1] for p in pts]


def analyse(rows):
    """Creep numbers of one curve (strain 0 at the load onset by definition)."""
    t0 = load_onset(rows)
    if t0 is None:
        return None
    loaded = [r for r in rows if r["stress_mean"] > 0]
    t1 = loaded[-1]["time"]
    sigma = loaded[0]["stress_mean"]
    after = [r for r in rows if r["time"] > t1]
    dt = loaded[1]["time"] - loaded[0]["time"] if len(loaded) > 1 else math.nan
    window = max(3, int(round(0.5 / dt))) if dt == dt and dt > 0 else 3
    strain_load = [r["strain_mean"] for r in loaded]
    rupture = next((r["time"] - t0 for r in rows if r["time"] >= t0 and r.get("ruptured_mean", 0) > 0), None)
    end = strain_load[-1]
    return {
        "sigma": sigma,
        "end_of_load": end,
        "compliance": end / sigma,
        "residual": after[-1]["strain_mean"] / end if after and end == end and end != 0 else math.nan,
        # d ln(strain) / d ln(t) before and after 1 s: equal for a power law, the second ~0 for saturation
        "exponent_early": power_law_exponent(*split_at(loaded, t0, 0.0, 1.0)),
        "exponent_late": power_law_exponent(*split_at(loaded, t0, 1.0, math.inf)),
        # the run's own verdict, or the same test on the curve: the rate of the last second of the
        # load above 0.1 times that of the first second (processes.creep.flow_ratio's default)
        "flowing": rows[-1].get("flowing_mean", 0.0) > 0 or rate_ratio(loaded, t0) > 0.1,
        "roughness": roughness(strain_load[len(strain_load) // 2:], window),
        "rupture": rupture,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("key")
    ap.add_argument("summaries", nargs="+", metavar="SUMMARY[=LABEL]")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    columns = []
    styles = ["-", "--", ":", "-."]
    colors = {}  # one colour per value of KEY, the same in every ensemble
    print("| ensemble | " + a.key + " | sigma (Pa) | strain, end of load | compliance (1/Pa) | residual after unloading | "
          "exponent, t < 1 s | exponent, t > 1 s | roughness | response |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for k, spec in enumerate(a.summaries):
        path, _, label = spec.partition("=")
        label = label or os.path.basename(os.path.dirname(os.path.abspath(path)))
        data = curves(path, a.key)
        if not data:
            sys.exit(f"{path}: no rows for key {a.key}")
        for value, rows in data.items():
            stats = analyse(rows)
            if stats is None:
                sys.exit(f"{path}: {a.key} = {value} has no loaded rows (stress_mean > 0)")
            t0 = load_onset(rows)
            pts = [(0.0, 0.0)] + [(r["time"] - t0, r["strain_mean"]) for r in rows if r["time"] > t0]
            t, s = [p[0] for p in pts], [p[1] for p in pts]
            colour = colors.setdefault(value, f"C{len(colors) % 10}")
            ax.plot(t, s, styles[k % len(styles)], color=colour, lw=1.2,
                    label=f"{label}: {a.key.split('.')[-1]} = {value}" if value != "-" else label)
            columns += [(f"{label}_{value}_time", t), (f"{label}_{value}_strain", s)]
            r = stats["rupture"]
            response = f"rupture at {r:.2f} s" if r is not None else "plastic flow" if stats["flowing"] else "creep"
            print(f"| {label} | {value} | {stats['sigma']:g} | {stats['end_of_load']:.4f} | {stats['compliance']:.3g} | "
                  f"{stats['residual']:.3f} | {stats['exponent_early']:.3f} | {stats['exponent_late']:.3f} | "
                  f"{stats['roughness']:.2e} | {response} |")
    ax.set_xlabel("time since the load was applied (s)")
    ax.set_ylabel("strain (h - h0) / h0")
    ax.set_title(a.title)
    ax.legend(fontsize=7, ncol=2)
    figure_io.save(a.out, fig, columns)


if __name__ == "__main__":
    main()

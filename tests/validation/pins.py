#!/usr/bin/env python3
"""Validation pins: one number per experiment, guarded within 4 standard errors of its seed spread.

Each pin of pins.toml runs a seeded ensemble of a shipped scenario (shortened by `set`) through
`sempp ensemble`, reduces every run to one number (the `statistic`, a function below) and checks
that the mean over the runs lies within

    4 sd sqrt(1/replicas + 1/calibration_replicas)

of the reference: the mean and sd measured once over `calibration_replicas` other seeds (base
seed 1001). The test's seeds are 1 .. replicas, so the test is deterministic for a given binary,
while a change that moves the bits (a new kernel, another compiler) draws a new sample: the
tolerance covers that, and little more.

usage:
  pins.py SEMPP SOURCE_DIR [NAME ...]            check the pins (all, or those named)
  pins.py SEMPP SOURCE_DIR NAME --set KEY=VALUE  the same with an extra override (shows a pin failing)
  pins.py SEMPP SOURCE_DIR NAME --calibrate M    measure a reference: mean and sd over M seeds
"""
import argparse
import csv
import glob
import math
import os
import statistics
import subprocess
import sys
import tempfile
import tomllib

CALIBRATION_SEED = 1001
STANDARD_ERRORS = 4.0


# ---------------------------------------------------------------- reading a run

def table(run, name):
    with open(os.path.join(run, name)) as fh:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]


def stage_rows(rows, stage):
    return [r for r in rows if r["stage"] == stage]


def mean_over(rows, column, t0, t1):
    """Mean of a column over the rows with t0 <= time <= t1 (smooths the thermal noise)."""
    vals = [r[column] for r in rows if t0 - 1e-9 <= r["time"] <= t1 + 1e-9]
    if not vals:
        raise ValueError(f"no rows between {t0} and {t1} s")
    return sum(vals) / len(vals)


# ---------------------------------------------------------------- statistics (one number per run)

def juxtacrine_peak_time(run, p):
    """Time (min) of the maximum of the patterning intensity I (Eqs. 21-22): Fig. 17's peak."""
    rows = table(run, "observables.csv")
    peak = max(rows, key=lambda r: r["intensity"])
    return peak["signal_time"]


def juxtacrine_plateau(run, p):
    """I at the end of the run over the peak of I: Fig. 17's drop to the plateau."""
    rows = table(run, "observables.csv")
    return rows[-1]["intensity"] / max(r["intensity"] for r in rows)


def migration_path_speed(run, p):
    """Path length of the centroid over the migrate stage's duration (um/s): the events' speed,
    without the wandering of the direction that makes the net displacement vary from seed to seed."""
    last = table(run, "cells.csv")[-1]
    return last["path_length"] / p["duration"] * 1e6


def migration_over_prediction(run, p):
    """Measured displacement over the events' prediction sum (y_front - y_rear) / N (Sec. 4.2)."""
    last = table(run, "cells.csv")[-1]
    return last["net_displacement"] / last["predicted_displacement"]


def circling_distance(run, p):
    """Mean centroid distance of the pair over the migrate stage, in cell radii (Fig. 14b)."""
    rows = stage_rows(table(run, "observables.csv"), p["stage"])
    return sum(r["pair_distance"] for r in rows) / len(rows) / p["radius"]


def colony_doubling_time(run, p):
    """Doubling time (s) of the colony: 1 / slope of log2(cells) against time, least squares, over
    the proliferate stage from the first division on (Fig. 15's growth)."""
    rows = stage_rows(table(run, "observables.csv"), p["stage"])
    rows = [r for r in rows if r["cells"] >= 2]
    t = [r["time"] for r in rows]
    y = [math.log2(r["cells"]) for r in rows]
    tm, ym = sum(t) / len(t), sum(y) / len(y)
    slope = sum((a - tm) * (b - ym) for a, b in zip(t, y)) / sum((a - tm) ** 2 for a in t)
    return 1.0 / slope


def creep_strain(run, p):
    """Strain averaged over the window [at - window, at] (s): Figs. 9-10, the authors' protocol."""
    rows = table(run, "observables.csv")
    return mean_over(rows, "strain", p["at"] - p["window"], p["at"])


STATISTICS = {f.__name__: f for f in (juxtacrine_peak_time, juxtacrine_plateau, migration_path_speed,
                                      migration_over_prediction, circling_distance,
                                      colony_doubling_time, creep_strain)}


# ---------------------------------------------------------------- running

def ensemble(sempp, scenario, sets, replicas, seed, out):
    # One variation (frames off) replaces the file's own [ensemble] vary: only the seeds differ.
    args = [sempp, "ensemble", scenario, "--out", out, "--replicas", str(replicas), "--seed", str(seed),
            "--jobs", os.environ.get("SEMPP_PIN_JOBS", "0"), "--vary", "output.frames=false"]  # 0: every usable CPU
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, text=True, capture_output=True)
    if p.returncode != 0:
        raise RuntimeError(f"sempp ensemble failed ({p.returncode}):\n{p.stderr[-3000:]}")
    runs = sorted(glob.glob(os.path.join(out, "runs", "*", "r*[0-9]")), key=lambda d: int(d.rsplit("r", 1)[1]))
    if len(runs) != replicas:
        raise RuntimeError(f"expected {replicas} runs in {out}, found {len(runs)}")
    return runs


def values(sempp, source, pin, extra, replicas, seed, tmp, done):
    """The pin's statistic for each run; `done` keeps the ensembles already run, so that pins of
    the same scenario and settings reduce the same runs."""
    sets = pin.get("set", []) + extra
    key = (pin["scenario"], tuple(sets), replicas, seed)
    if key not in done:
        out = os.path.join(tmp, f"ensemble-{len(done)}")
        done[key] = ensemble(sempp, os.path.join(source, "scenarios", pin["scenario"]), sets, replicas, seed, out)
    runs = done[key]
    f = STATISTICS[pin["statistic"]]
    return [f(r, pin.get("parameters", {})) for r in runs]


def check(name, pin, vals):
    ref, sd, m = pin["reference"], pin["sd"], pin["calibration_replicas"]
    k = len(vals)
    mean = statistics.fmean(vals)
    tol = STANDARD_ERRORS * sd * math.sqrt(1.0 / k + 1.0 / m)
    ok = abs(mean - ref) <= tol
    print(f"{'ok  ' if ok else 'FAIL'} {name}: mean {mean:.6g} over {k} seeds (sd {statistics.stdev(vals):.3g}), "
          f"reference {ref:.6g} +- {tol:.3g} (4 s.e.; sd {sd:.3g} over {m} seeds); "
          f"off by {(mean - ref) / tol * STANDARD_ERRORS:+.2f} s.e.")
    print(f"     {pin['what']}; driven by {pin['driver']}")
    print("     per seed: " + ", ".join(f"{v:.4g}" for v in vals), flush=True)
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sempp")
    ap.add_argument("source")
    ap.add_argument("names", nargs="*", help="pins to run (default: all)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="extra override for every run")
    ap.add_argument("--calibrate", type=int, metavar="M", help="measure the reference over M seeds from 1001")
    a = ap.parse_args()

    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "pins.toml"), "rb") as fh:
        pins = tomllib.load(fh)["pin"]
    unknown = [n for n in a.names if n not in pins]
    if unknown:
        sys.exit(f"pins.py: no pin {', '.join(unknown)} (pins: {', '.join(pins)})")
    names = a.names or list(pins)
    failed, done = [], {}
    with tempfile.TemporaryDirectory(prefix="sempp-pins-") as tmp:
        for name in names:
            pin = pins[name]
            if a.calibrate:
                vals = values(a.sempp, a.source, pin, a.set, a.calibrate, CALIBRATION_SEED, tmp, done)
                print(f"[pin.{name}] reference = {statistics.fmean(vals):.6g}  sd = {statistics.stdev(vals):.3g}  "
                      f"calibration_replicas = {a.calibrate}")
                print("  per seed: " + ", ".join(f"{v:.4g}" for v in vals), flush=True)
                continue
            vals = values(a.sempp, a.source, pin, a.set, pin["replicas"], 1, tmp, done)
            if not check(name, pin, vals):
                failed.append(name)
    if failed:
        sys.exit(f"pins.py: {len(failed)} of {len(names)} pins outside 4 standard errors: {', '.join(failed)}")


if __name__ == "__main__":
    main()

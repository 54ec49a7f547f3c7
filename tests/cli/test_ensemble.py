#!/usr/bin/env python3
"""`sempp ensemble` end to end: seeds, variations, summary statistics, resume, failures, bad input.

usage: test_ensemble.py SEMPP_BINARY SOURCE_DIR
"""
import csv
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import unittest

SEMPP = None

# Two small 2D cells relaxing with thermal noise: 200 steps, a fraction of a second per run.
TINY = """[system]
dimension = 2
temperature = 298.0
[cell_types.cell]
elements = 20
[[cells]]
center = ["-12 um", "0 um"]
[[cells]]
center = ["12 um", "0 um"]
[[stages]]
name = "relax"
duration = 0.2
dt = 1e-3
[output]
frames = false
observable_interval = 0.05
checkpoint_interval = 0.1
"""
STRENGTH = "cell_types.cell.inter_strength"


def sempp(*args, check=True):
    p = subprocess.run([SEMPP, *args], text=True, capture_output=True)
    if check and p.returncode != 0:
        raise AssertionError(f"sempp {' '.join(args)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    return p


def slurp(path, mode="rb"):
    with open(path, mode) as fh:
        return fh.read()


def read_json(path):
    return json.loads(slurp(path, "r"))


def read_csv(path):
    """Header and rows as lists of strings."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def observables(run_dir):
    header, rows = read_csv(os.path.join(run_dir, "observables.csv"))
    return header, [[float(v) for v in r] for r in rows]


class Base(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sempp-ensemble-")
        self.file = self.write("tiny.toml", TINY)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def path(self, *parts):
        return os.path.join(self.tmp, *parts)

    def write(self, name, text):
        with open(self.path(name), "w") as fh:
            fh.write(text)
        return self.path(name)

    def run_dirs(self, out):
        """{variation: [replica dirs]} as found on disk."""
        runs = self.path(out, "runs")
        return {v: sorted(d for d in os.listdir(os.path.join(runs, v)) if not d.endswith(".log"))
                for v in sorted(os.listdir(runs))}


class TwoVariations(Base):
    """One ensemble, 2 values of the adhesion x 3 replicas, inspected by every test."""

    @classmethod
    def setUpClass(cls):
        cls.shared = tempfile.mkdtemp(prefix="sempp-ensemble-shared-")
        cls.scenario = os.path.join(cls.shared, "tiny.toml")
        with open(cls.scenario, "w") as fh:
            fh.write(TINY)
        cls.out = os.path.join(cls.shared, "ens")
        cls.proc = sempp("ensemble", cls.scenario, "--replicas", "3", "--vary", f"{STRENGTH}=0.2,0.6",
                         "--seed", "10", "--jobs", "2", "--out", cls.out)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.shared, ignore_errors=True)

    def run_dir(self, variation, k):
        return os.path.join(self.out, "runs", variation, f"r{k}")

    def test_one_progress_line_per_run_and_logs_not_on_the_terminal(self):
        lines = [line for line in self.proc.stdout.splitlines() if line.startswith("[")]
        self.assertEqual(len(lines), 6, self.proc.stdout)
        for n, line in enumerate(lines, 1):
            self.assertRegex(line, rf"^\[{n}/6\] inter_strength=0\.[26] r[012] finished \(\d+\.\d s\) \| {n} done, "
                                   rf"[0-2] running, 0 failed(, ETA \d+ s)?$")
        self.assertNotIn("run finished, output in", self.proc.stdout)  # the runs' own output goes to their logs
        self.assertEqual(self.proc.stderr, "")
        log = slurp(os.path.join(self.out, "runs", "inter_strength=0.2", "r1.log"), "r")
        self.assertRegex(log, r"run finished \(.* steps, .*\), output in ")

    def test_ensemble_json_records_runs_seeds_and_commands(self):
        e = read_json(os.path.join(self.out, "ensemble.json"))
        self.assertEqual(e["scenario_file"], self.scenario)
        self.assertEqual(e["replicas"], 3)
        self.assertEqual(e["seeds"], [10, 11, 12])
        self.assertEqual(e["varied_keys"], [STRENGTH])
        self.assertEqual([v["name"] for v in e["variations"]], ["inter_strength=0.2", "inter_strength=0.6"])
        self.assertEqual(e["variations"][1]["values"], {STRENGTH: "0.6"})
        self.assertIn("finished", e)
        self.assertEqual(len(e["runs"]), 6)
        for r in e["runs"]:
            self.assertEqual(r["status"], "finished")
            self.assertGreater(r["wall_seconds"], 0)
            self.assertEqual(r["seed"], 10 + r["replica"])
            value = r["variation"].split("=")[1]
            self.assertEqual(r["dir"], f"runs/{r['variation']}/r{r['replica']}")
            self.assertEqual(r["command"][1:], ["run", self.scenario, "--out", os.path.join(self.out, r["dir"]),
                                                "--seed", str(r["seed"]), "--threads", "1",
                                                "--set", f"{STRENGTH}={value}"])
            self.assertTrue(os.path.samefile(r["command"][0], SEMPP))

    def test_replicas_have_distinct_seeds_shared_across_variations(self):
        for v in ("inter_strength=0.2", "inter_strength=0.6"):
            seeds = [read_json(os.path.join(self.run_dir(v, k), "manifest.json"))["seed"] for k in range(3)]
            self.assertEqual(seeds, [10, 11, 12])
            tables = [slurp(os.path.join(self.run_dir(v, k), "observables.csv")) for k in range(3)]
            self.assertEqual(len(set(tables)), 3, "replicas with different seeds should differ")
        # Common random numbers: replica k starts from the same jittered state in both variations,
        # and the two variations then differ.
        for k in range(3):
            _, a = observables(self.run_dir("inter_strength=0.2", k))
            _, b = observables(self.run_dir("inter_strength=0.6", k))
            self.assertEqual(a[0], b[0])
            self.assertNotEqual(a[-1], b[-1])

    def test_summary_holds_mean_and_sample_sd_of_the_replicas(self):
        header, rows = read_csv(os.path.join(self.out, "summary.csv"))
        obs_header, _ = observables(self.run_dir("inter_strength=0.2", 0))
        others = [c for c in obs_header if c != "time"]
        self.assertEqual(header, [STRENGTH, "replicas", "time"] + [f"{c}_{s}" for c in others for s in ("mean", "sd")])
        self.assertEqual(len(rows), 2 * 5)  # t = 0, 0.05, ..., 0.2 for each variation
        for v, value in (("inter_strength=0.2", "0.2"), ("inter_strength=0.6", "0.6")):
            tables = [observables(self.run_dir(v, k))[1] for k in range(3)]
            mine = [r for r in rows if r[0] == value]
            self.assertEqual(len(mine), len(tables[0]))
            for i, row in enumerate(mine):
                self.assertEqual(row[1], "3")
                self.assertEqual(float(row[2]), tables[0][i][obs_header.index("time")])
                for c in others:
                    x = [t[i][obs_header.index(c)] for t in tables]
                    mean = float(row[header.index(c + "_mean")])
                    sd = float(row[header.index(c + "_sd")])
                    self.assertTrue(math.isclose(mean, statistics.mean(x), rel_tol=1e-12), (c, i, mean, x))
                    self.assertTrue(math.isclose(sd, statistics.stdev(x), rel_tol=1e-9, abs_tol=1e-300),
                                    (c, i, sd, x))
        rg_sd = [float(r[header.index("mean_rg_sd")]) for r in rows]
        self.assertTrue(all(s > 0 for s in rg_sd), "the noise should spread mean_rg")

    def test_a_replica_equals_a_plain_run_with_its_seed(self):
        plain = self.path("plain")
        sempp("run", self.scenario, "--out", plain, "--seed", "11", "--set", f"{STRENGTH}=0.6")
        for f in ("observables.csv", "cells.csv"):
            self.assertEqual(slurp(os.path.join(plain, f)), slurp(os.path.join(self.run_dir("inter_strength=0.6", 1), f)))


class FileTable(Base):
    def test_ensemble_table_is_used_and_the_command_line_replaces_it(self):
        f = self.write("with.toml", TINY + '[ensemble]\nreplicas = 2\nvary = ["system.temperature=0,298"]\n')
        check = sempp("check", f)
        self.assertIn("2 replicas x 2 variations = 4 runs", check.stdout)
        sempp("run", f, "--out", self.path("single"))  # `run` accepts the table and makes one run
        self.assertEqual(read_json(self.path("single", "manifest.json"))["status"], "finished")

        sempp("ensemble", f, "--out", self.path("a"))
        self.assertEqual(self.run_dirs("a"), {"temperature=0": ["r0", "r1"], "temperature=298": ["r0", "r1"]})
        self.assertEqual(read_csv(self.path("a", "summary.csv"))[0][:2], ["system.temperature", "replicas"])

        sempp("ensemble", f, "--out", self.path("b"), "--replicas", "3", "--vary", f"{STRENGTH}=0.3")
        self.assertEqual(self.run_dirs("b"), {"inter_strength=0.3": ["r0", "r1", "r2"]})
        header, rows = read_csv(self.path("b", "summary.csv"))
        self.assertEqual(header[:3], [STRENGTH, "replicas", "time"])
        self.assertNotIn("system.temperature", header)
        self.assertTrue(all(r[1] == "3" for r in rows))

        sempp("ensemble", f, "--out", self.path("c"), "--replicas", "1")  # replicas only: the file's vary stays
        self.assertEqual(self.run_dirs("c"), {"temperature=0": ["r0"], "temperature=298": ["r0"]})

    def test_no_variation_runs_replicas_of_the_base(self):
        sempp("ensemble", self.file, "--out", self.path("e"), "--replicas", "2")
        self.assertEqual(self.run_dirs("e"), {"base": ["r0", "r1"]})
        header, _ = read_csv(self.path("e", "summary.csv"))
        self.assertEqual(header[:2], ["replicas", "time"])
        seeds = [read_json(self.path("e", "runs", "base", f"r{k}", "manifest.json"))["seed"] for k in range(2)]
        self.assertEqual(seeds, [1, 2])  # base: system.seed

    def test_bad_entry_in_the_file_is_reported_by_check(self):
        f = self.write("bad.toml", TINY + '[ensemble]\nvary = ["system.temperatur=0,298"]\n')
        p = sempp("check", f, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn('ensemble.vary[0] = "system.temperatur=0,298"', p.stderr)
        self.assertIn('system.temperatur: unknown key; did you mean "temperature"?', p.stderr)
        f = self.write("bad2.toml", TINY + '[ensemble]\nvary = ["system.temperature"]\nreplicas = 0\n')
        p = sempp("check", f, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("ensemble.", p.stderr)


class Columns(Base):
    def test_union_of_observable_columns_and_array_values(self):
        out = self.path("e")
        sempp("ensemble", self.file, "--out", out, "--vary", 'stages.relax.processes=[],["density"]')
        self.assertEqual(self.run_dirs("e"), {"processes=density": ["r0"], "processes=none": ["r0"]})
        header, rows = read_csv(os.path.join(out, "summary.csv"))
        self.assertIn("mean_density_int_mean", header)
        k = header.index("mean_density_int_mean")
        plain = [r for r in rows if r[0] == "[]"]
        density = [r for r in rows if r[0] == '["density"]']
        self.assertEqual(len(plain), 5)
        self.assertEqual(len(density), 5)
        self.assertTrue(all(r[k] == "" and r[k + 1] == "" for r in plain))
        self.assertTrue(all(float(r[k]) > 0 and r[k + 1] == "0" for r in density))  # one replica: sd 0


class BadInput(Base):
    def expect_refused(self, *args, needles=()):
        out = self.path("never")
        p = sempp("ensemble", self.file, "--out", out, *args, check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        for n in needles:
            self.assertIn(n, p.stderr)
        self.assertFalse(os.path.exists(out), "no output directory for refused input")

    def test_bad_vary_entries_fail_before_the_output_directory_exists(self):
        self.expect_refused("--vary", "system.temperatur=1,2",
                            needles=["--vary system.temperatur=1,2", "unknown key", 'did you mean "temperature"?'])
        self.expect_refused("--vary", f"{STRENGTH}=0.2", "--vary", "cell_types.cell.elements=10,ten",
                            needles=["--vary cell_types.cell.elements=10,ten", "value ten", "expected an integer"])
        self.expect_refused("--vary", "stages.grow.dt=1e-3", needles=['no entry "grow" in stages'])
        self.expect_refused("--vary", "cell_types.cell.elements=0,10", needles=["value 0", "must be >= 1"])
        self.expect_refused("--vary", "system.temperature", needles=["expected KEY.PATH=V1,V2"])
        self.expect_refused("--vary", "system.temperature=1,,2", needles=["empty value"])
        self.expect_refused("--vary", "system.temperature=1,1", needles=["given twice"])
        self.expect_refused("--vary", "system.seed=1,2", needles=["--seed"])
        self.expect_refused("--vary", "system.temperature=1", "--vary", "system.temperature=2", needles=["varied twice"])
        self.expect_refused("--vary", "system.temperature=1,2", "--set", "system.temperature=3",
                            needles=["also given by --set"])

    def test_combinations_are_checked(self):
        # alpha < 2 e^rho holds for each value alone (with the other key at its default), not for alpha=5, rho=0.5.
        self.expect_refused("--vary", "cell_types.cell.alpha=1,5", "--vary", "cell_types.cell.rho=2,0.5",
                            needles=["variation alpha=5_rho=0.5", "must be < 2 e^rho"])

    def test_bad_options(self):
        self.expect_refused("--replicas", "0", needles=["--replicas must be >= 1"])
        self.expect_refused("--jobs", "-1", needles=["--jobs must be >= 0 (0: every usable CPU"])
        self.expect_refused("--jobs", "1000", needles=["--jobs 1000: this process may use"])
        self.expect_refused("--set", "system.dimenson=3", needles=["system.dimenson: unknown key"])

    def test_an_existing_ensemble_needs_resume(self):
        out = self.path("e")
        sempp("ensemble", self.file, "--out", out)
        p = sempp("ensemble", self.file, "--out", out, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("already holds an ensemble: use --resume", p.stderr)


class Resume(Base):
    def test_resume_keeps_finished_runs_and_completes_the_others(self):
        out = self.path("e")
        args = ("ensemble", self.file, "--out", out, "--replicas", "4", "--jobs", "2")
        sempp(*args)
        run = [self.path("e", "runs", "base", f"r{k}") for k in range(4)]
        before = [slurp(os.path.join(r, "observables.csv")) for r in run]
        summary = slurp(self.path("e", "summary.csv"))
        stamp = {k: os.stat(os.path.join(run[k], "manifest.json")).st_mtime_ns for k in (0, 3)}
        finished = {k: read_json(os.path.join(run[k], "manifest.json"))["finished"] for k in (0, 3)}
        # r1 vanished (never started); r2 was interrupted: its manifest still says running.
        shutil.rmtree(run[1])
        m = read_json(os.path.join(run[2], "manifest.json"))
        m["status"] = "running"
        with open(os.path.join(run[2], "manifest.json"), "w") as fh:
            json.dump(m, fh)

        p = sempp(*args, "--resume")
        self.assertIn("2 finished runs kept", p.stdout)
        self.assertEqual(len([line for line in p.stdout.splitlines() if line.startswith("[")]), 2)
        self.assertRegex(p.stdout, r"\[\d/2\] base r1 finished")
        self.assertRegex(p.stdout, r"\[\d/2\] base r2 finished")
        for k in (0, 3):
            self.assertEqual(os.stat(os.path.join(run[k], "manifest.json")).st_mtime_ns, stamp[k], "rerun")
            self.assertEqual(read_json(os.path.join(run[k], "manifest.json"))["finished"], finished[k])
        runs = {r["replica"]: r for r in read_json(self.path("e", "ensemble.json"))["runs"]}
        self.assertEqual([runs[k]["kept"] for k in range(4)], [True, False, False, True])
        self.assertNotIn("--resume", runs[1]["command"])  # from scratch
        self.assertIn("--resume", runs[2]["command"])  # from its checkpoint
        self.assertTrue(all(r["status"] == "finished" for r in runs.values()))
        for k in range(4):
            self.assertEqual(slurp(os.path.join(run[k], "observables.csv")), before[k], k)
        self.assertEqual(slurp(self.path("e", "summary.csv")), summary)

    def test_resume_refuses_finished_runs_of_another_scenario(self):
        out = self.path("e")
        sempp("ensemble", self.file, "--out", out)
        p = sempp("ensemble", self.file, "--out", out, "--resume", "--set", f"{STRENGTH}=0.9", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("holds a finished run of another scenario", p.stderr)


class Failures(Base):
    def test_a_failing_run_leaves_the_others_and_a_summary(self):
        # A sweep of the step guard: at 1e-6 r_eq every thermal step exceeds it, so those runs stop
        # at their first step (exit 1), which no check before the run can foresee.
        f = self.write("guard.toml", TINY)
        out = self.path("e")
        p = sempp("ensemble", f, "--out", out, "--replicas", "2", "--vary", "system.max_step_displacement=0.5,1e-6",
                  check=False)
        self.assertEqual(p.returncode, 1, p.stderr)
        failed = [line for line in p.stdout.splitlines() if " failed (" in line]
        self.assertEqual(len(failed), 2, p.stdout)
        for line in failed:
            self.assertRegex(line, r"^\[\d/4\] max_step_displacement=1e-6 r[01] failed \(exit 1\), see "
                                   r".*max_step_displacement=1e-6/r[01]\.log \| \d done, \d running, [12] failed")
        self.assertEqual(len([line for line in p.stdout.splitlines() if " finished (" in line]), 2)
        self.assertIn("max_step_displacement=1e-6 r0: exit 1", p.stderr)
        self.assertIn("max_step_displacement=1e-6 r1: exit 1", p.stderr)
        self.assertIn("more than the largest step allowed", p.stderr)
        self.assertIn("2 of 4 runs failed", p.stderr.splitlines()[-1])
        header, rows = read_csv(os.path.join(out, "summary.csv"))
        self.assertEqual(header[:3], ["system.max_step_displacement", "replicas", "time"])
        self.assertEqual(len(rows), 5)
        self.assertTrue(all(r[0] == "0.5" and r[1] == "2" for r in rows))
        status = {(r["variation"], r["replica"]): r["status"] for r in read_json(os.path.join(out, "ensemble.json"))["runs"]}
        self.assertEqual(status, {("max_step_displacement=0.5", 0): "finished", ("max_step_displacement=0.5", 1): "finished",
                                  ("max_step_displacement=1e-6", 0): "failed", ("max_step_displacement=1e-6", 1): "failed"})

    def test_a_variation_whose_start_would_fail_is_refused_before_any_run(self):
        # At 2 um the floor cuts through the cells: refused when planned, as `sempp run` refuses it.
        f = self.write("floor.toml", TINY + '[walls.floor]\naxis = "y"\nposition = -3e-5\nside = "above"\n')
        out = self.path("never")
        p = sempp("ensemble", f, "--out", out, "--vary", "walls.floor.position=-3e-5,2e-6", check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("variation position=2e-6: walls.floor: 26 elements are on the wrong side", p.stderr)
        self.assertFalse(os.path.exists(out), "no output directory for refused input")


if __name__ == "__main__":
    SEMPP = os.path.abspath(sys.argv[1])
    unittest.main(argv=[sys.argv[0]], verbosity=2)

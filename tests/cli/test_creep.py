#!/usr/bin/env python3
"""The creep experiment (Sec. 4.1), shortened: scenarios/creep.toml with N = 300 elements and short
stages (grow 20 s, relax 10 s, tag 1 s, load 3 s, recover 2 s, dt = 1e-3 s throughout; at this size
dt = 1e-4 s gives the same curve). Checks creep and recovery, the stress dependence, the load rules,
rupture detection and exact resume.

usage: test_creep.py SEMPP_BINARY SOURCE_DIR
"""
import csv
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

SEMPP = None
SCENARIO = None
SHORT = ["--set", "cell_types.cell.elements=300", "--set", "processes.creep.layer=2e-6",
         "--set", "stages.grow.duration=20", "--set", "stages.relax.duration=10",
         "--set", "stages.tag.duration=1", "--set", "stages.load.duration=3", "--set", "stages.recover.duration=2",
         "--set", "stages.tag.dt=1e-3", "--set", "stages.load.dt=1e-3", "--set", "stages.recover.dt=1e-3",
         "--set", "output.frames=false", "--set", "output.observable_interval=0.01",
         "--set", "output.checkpoint_interval=0.5"]
LOAD_START, LOAD_END, RECOVER_END = 31.0, 34.0, 36.0  # s


def run(out, *extra):
    p = subprocess.run([SEMPP, "run", SCENARIO, "--out", out, "--threads", "1", *SHORT, *extra],
                       text=True, capture_output=True)
    if p.returncode != 0:
        raise AssertionError(f"sempp run failed ({p.returncode}):\n{p.stderr}")
    return p


def table(out):
    with open(os.path.join(out, "observables.csv")) as fh:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]


def strain_at(rows, t, window=0.05):
    """Mean strain over [t - window, t] (smooths the thermal noise)."""
    vals = [r["strain"] for r in rows if t - window - 1e-9 <= r["time"] <= t + 1e-9]
    return sum(vals) / len(vals)


class Creep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="sempp-creep-")
        cls.runs = {}
        for name, extra in {"s15": ["--set", "processes.creep.stress=15"],
                            "s6": ["--set", "processes.creep.stress=6.59"],
                            "flow": ["--set", "processes.creep.stress=40"],
                            "printed": ["--set", "processes.creep.stress=15", "--set", "processes.creep.rule=printed"]}.items():
            out = os.path.join(cls.tmp, name)
            cls.runs[name] = (run(out, *extra), table(out), out)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_strain_rises_with_falling_rate_then_recovers_gradually(self):
        _, rows, _ = self.runs["s15"]
        self.assertTrue(all(math.isnan(r["strain"]) for r in rows if r["time"] < LOAD_START - 1e-9))
        s = {t: strain_at(rows, LOAD_START + t) for t in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0)}
        self.assertGreater(s[0.5], 0.005)
        self.assertGreater(s[3.0], s[1.5])                       # still rising
        self.assertGreater(s[1.5] - s[0.5], s[3.0] - s[2.0])     # the rate falls
        self.assertGreater(s[1.0] - s[0.5], s[3.0] - s[2.5])
        loaded = strain_at(rows, LOAD_END)
        after = strain_at(rows, LOAD_END + 0.25)
        self.assertLess(after, loaded)
        self.assertGreater(after, 0.3 * loaded)                  # delayed, not instantaneous: viscoelastic
        self.assertLess(strain_at(rows, RECOVER_END), 0.2 * loaded)
        self.assertTrue(all(r["ruptured"] == 0 and r["pieces"] == 1 for r in rows if r["stage"] >= 2))

    def test_plastic_flow_is_reported_when_the_rate_does_not_decay(self):
        proc, rows, _ = self.runs["flow"]
        self.assertIn("plastic flow, not creep", proc.stderr)
        self.assertEqual(rows[-1]["flowing"], 1.0)
        self.assertEqual(rows[-1]["ruptured"], 0.0)
        # the same verdict from the table: the last second's rise above 0.1 times the first second's
        first = strain_at(rows, LOAD_START + 1.0)
        last = strain_at(rows, LOAD_END) - strain_at(rows, LOAD_END - 1.0)
        self.assertGreater(last, 0.1 * first)
        for name in ("s15", "s6"):  # creep, not flow
            self.assertNotIn("plastic flow", self.runs[name][0].stderr)
            self.assertEqual(self.runs[name][1][-1]["flowing"], 0.0)

    def test_strain_grows_with_stress_at_a_similar_compliance(self):
        e15 = strain_at(self.runs["s15"][1], LOAD_END)
        e6 = strain_at(self.runs["s6"][1], LOAD_END)
        self.assertGreater(e15, e6)
        self.assertLess(abs((e15 / 15.0) / (e6 / 6.59) - 1.0), 0.3)

    def test_load_rules(self):
        rows = self.runs["s15"][1]
        load = [r for r in rows if LOAD_START + 0.01 <= r["time"] <= LOAD_END]
        unloaded = [r for r in rows if r["time"] > LOAD_END + 0.01]
        # plate: stress x measured projected area of the top layer, shared by its elements
        for r in load:
            self.assertEqual(r["stress"], 15.0)
            self.assertAlmostEqual(r["load"] * r["top_elements"] / r["plate_area"], 15.0, places=9)
            self.assertGreater(r["plate_area"], 0.5 * math.pi * (8.866e-6) ** 2 * 0.5)
        self.assertTrue(all(r["load"] == 0 and r["stress"] == 0 for r in unloaded))
        # printed: stress pi r_eq^2 per element, r_eq of N = 300 from Eq. 6 (3D, p_d = pi / (3 sqrt 2))
        r_eq = 2 * 10e-6 * (math.pi / (3 * math.sqrt(2)) / 300) ** (1 / 3)
        printed = [r for r in self.runs["printed"][1] if LOAD_START + 0.01 <= r["time"] <= LOAD_END]
        for r in printed:
            self.assertAlmostEqual(r["load"] / (15.0 * math.pi * r_eq ** 2), 1.0, places=9)

    def test_printed_rule_tears_the_top_layer_off_and_rupture_is_reported(self):
        proc, rows, out = self.runs["printed"]
        self.assertIn("creep: rupture", proc.stderr)
        with open(os.path.join(out, "manifest.json")) as fh:
            events = json.load(fh)["events"]
        rupture = [e for e in events if "rupture" in e["text"]]
        self.assertEqual(len(rupture), 1)
        t = rupture[0]["time"]
        self.assertTrue(LOAD_START < t < LOAD_END)
        self.assertTrue(all(math.isnan(r["strain"]) and r["ruptured"] == 1 for r in rows if r["time"] > t + 1e-9))
        self.assertTrue(all(r["ruptured"] == 0 for r in rows if r["time"] < t - 0.1 - 1e-9))
        start = next(r["height"] for r in rows if r["time"] >= LOAD_START)
        self.assertGreater(rows[-1]["height"], 2 * start)  # the torn-off plate went on

    def test_explicit_force_rule(self):
        out = os.path.join(self.tmp, "force")
        run(out, "--set", "processes.creep.rule=force", "--set", "processes.creep.force=2e-11",
            "--set", "stages.load.duration=1", "--set", "stages.recover.duration=0.1")
        rows = table(out)
        load = [r for r in rows if LOAD_START + 0.01 <= r["time"] <= LOAD_START + 1]
        self.assertTrue(load and all(r["load"] == 2e-11 for r in load))
        self.assertTrue(all(abs(r["plate_stress"] - 2e-11 * r["top_elements"] / r["plate_area"]) < 1e-9 for r in load))
        self.assertGreater(strain_at(rows, LOAD_START + 1), 0.005)

    def test_resume_after_sigkill_is_exact(self):
        full = self.runs["s15"][2]
        cut = os.path.join(self.tmp, "cut")
        extra = ["--set", "processes.creep.stress=15"]
        args = [SEMPP, "run", SCENARIO, "--out", cut, "--threads", "2", *SHORT, *extra]
        proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        obs = os.path.join(cut, "observables.csv")
        deadline = time.time() + 120
        while time.time() < deadline:  # wait until the load stage has a checkpoint behind it
            if os.path.exists(obs):
                with open(obs) as fh:
                    lines = fh.read().splitlines()
                if len(lines) > 2 and lines[-1].count(",") == lines[0].count(",") and float(lines[-1].split(",")[0]) > LOAD_START + 1.2:
                    break
            time.sleep(0.01)
        self.assertIsNone(proc.poll(), "the run finished before it could be killed")
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        subprocess.run(args + ["--resume"], check=True, capture_output=True)
        with open(obs, "rb") as a, open(os.path.join(full, "observables.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read())


if __name__ == "__main__":
    SEMPP, source = sys.argv[1], sys.argv[2]
    SCENARIO = os.path.join(source, "scenarios", "creep.toml")
    unittest.main(argv=[sys.argv[0]], verbosity=2)

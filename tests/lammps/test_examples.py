#!/usr/bin/env python3
"""The examples of lammps/examples/ run as their headers say, on 2 MPI ranks: each folder's
scenario becomes a data file (`sempp lammps-data`, after a native preparation where the example
has one), `sempp-lammps` runs its input script to the end (the colony, the juxtacrine tissue and
the migrating cell shortened with -var steps; the circling pair with and without remodeling),
and a dump written at the end converts back (`sempp from-lammps`) with every atom. The signaling
fixes and the cell fixes set up wrongly stop with messages that say what to change. The migrating
cell's speed under LAMMPS matches the native engine's over 6 seeds.

usage: test_examples.py SEMPP SEMPP_LAMMPS SOURCE_DIR
"""
import csv
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import unittest

SEMPP = SEMPP_LAMMPS = SOURCE = None


class Examples(unittest.TestCase):
    def run_example(self, name, scenario, script, data_args, prepare=None, extra=()):
        work = tempfile.mkdtemp(prefix=f"sempp-lammps-{name}-")
        self.addCleanup(shutil.rmtree, work, True)
        for f in os.listdir(os.path.join(SOURCE, "lammps", "examples", name)):
            shutil.copy(os.path.join(SOURCE, "lammps", "examples", name, f), work)
        if prepare:
            subprocess.run([SEMPP] + prepare, cwd=work, text=True, capture_output=True, check=True)
        out = subprocess.run([SEMPP, "lammps-data", scenario] + data_args, cwd=work, text=True,
                             capture_output=True, check=True).stdout
        atoms = int(re.search(r"(\d+) elements written", out).group(1))
        with open(os.path.join(work, script), "a") as fh:  # a full-precision dump of the end state
            fh.write("\nwrite_dump all custom end.dump id mol type x y z d_phi i_phistate d_radius modify format float %.17g\n")
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1")
        p = subprocess.run(["mpirun", "--oversubscribe", "-np", "2", SEMPP_LAMMPS, "-in", script, "-log", "log.lammps"]
                           + list(extra), cwd=work, text=True, capture_output=True, env=env)
        self.assertEqual(p.returncode, 0, p.stdout[-2000:] + p.stderr[-2000:])
        loops = re.findall(r"Loop time of [\d.eE+-]+ on 2 procs for (\d+) steps with (\d+) atoms", p.stdout)
        self.assertTrue(loops, p.stdout[-2000:])
        back = subprocess.run([SEMPP, "from-lammps", scenario, "end.dump", "-o", "end.ckpt"], cwd=work, text=True,
                              capture_output=True, check=True).stdout
        self.assertIn(f"{loops[-1][1]} elements", back)
        return atoms, loops, p.stdout

    def prepared_example(self, name, scenario, data, overrides):
        # A scratch copy of lammps/examples/NAME after its native preparation (`sempp run SCENARIO
        # --set` each of `overrides`) and with its data file written from it.
        work = tempfile.mkdtemp(prefix=f"sempp-lammps-{name}-")
        self.addCleanup(shutil.rmtree, work, True)
        shutil.copytree(os.path.join(SOURCE, "lammps", "examples", name), work, dirs_exist_ok=True)
        subprocess.run([SEMPP, "run", scenario, "--out", "prep", "--threads", "1"]
                       + [a for o in overrides for a in ("--set", o)],
                       cwd=work, capture_output=True, check=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
        subprocess.run([SEMPP, "lammps-data", "prep/scenario.toml", "--state", "prep/checkpoint/state.ckpt", "-o",
                        data], cwd=work, capture_output=True, check=True)
        return work

    def expect_stops(self, work, cases):
        # Each case's input script stops at once, with its message.
        env = dict(os.environ, OMP_NUM_THREADS="1")
        for name, (text, message) in cases.items():
            with open(os.path.join(work, "in.bad"), "w") as fh:
                fh.write(text)
            p = subprocess.run([SEMPP_LAMMPS, "-in", "in.bad", "-var", "steps", "10", "-log", "none"], cwd=work,
                               text=True, capture_output=True, env=env)
            self.assertNotEqual(p.returncode, 0, name)
            self.assertIn(message, p.stdout + p.stderr, name)

    def test_static_tissue(self):
        atoms, loops, _ = self.run_example("static_tissue", "tissue.toml", "in.static", ["-o", "tissue.data"])
        self.assertEqual(loops, [("1000", str(atoms))])

    def test_colony(self):
        # 160 s of the cycle: the founder and its daughter divide again (3 divisions by then).
        atoms, loops, log = self.run_example(
            "colony", "colony.toml", "in.colony",
            ["--state", "prep/checkpoint/state.ckpt", "--pad", "2e-4", "-o", "colony.data"],
            prepare=["run", "colony.toml", "--out", "prep", "--threads", "1"], extra=["-var", "steps", "160000"])
        self.assertEqual(loops[-1][0], "160000")
        last = re.findall(r"^\s*160000\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s*$", log, re.M)
        self.assertTrue(last, log[-2000:])
        end_atoms, cells, divisions, inserted = map(int, last[-1])
        self.assertEqual(end_atoms, atoms + inserted)  # nothing lost, nothing made twice
        self.assertEqual(cells, 1 + divisions)
        self.assertGreaterEqual(divisions, 3)

    def test_creep(self):
        # Shortened as tests/cli/test_creep.py: 300 elements, 30 s of preparation, 1 + 3 + 2 s at 1e-3 s.
        short = ["--set", "cell_types.cell.elements=300", "--set", "stages.grow.duration=20",
                 "--set", "stages.relax.duration=10", "--set", "output.frames=false"]
        _, loops, log = self.run_example(
            "creep", "prep/scenario.toml", "in.creep",
            ["--state", "prep/checkpoint/state.ckpt", "-o", "creep.data"],
            prepare=["run", "creep.toml", "--out", "prep", "--threads", "1"] + short,
            extra=["-var", "start", "30000", "-var", "dt", "1e-3", "-var", "tag_steps", "1000",
                   "-var", "load_steps", "3000", "-var", "recover_steps", "2000", "-var", "layer", "2e-6"])
        self.assertEqual([n for n, _ in loops], ["1000", "3000", "2000"])
        strain = {int(step): float(e) for step, e in
                  re.findall(r"^\s*(\d+)\s+\S+\s+\S+\s+(\S+)\s+\S+\s+\S+\s*$", log, re.M)}
        load1, load2, load3, end = strain[32000], strain[33000], strain[34000], strain[36000]
        self.assertGreater(load3, 0.005)                       # it creeps under the load ...
        self.assertGreater(load2 - load1, load3 - load2)       # ... at a falling rate
        self.assertLess(end, 0.5 * load3)                      # and recovers without it

    def test_juxtacrine(self):
        # 2 s of native equilibration, 200 min of held signaling: a pattern grows from the contacts alone.
        atoms, loops, log = self.run_example(
            "juxtacrine", "juxtacrine.toml", "in.juxtacrine",
            ["--state", "prep/checkpoint/state.ckpt", "-o", "juxtacrine.data"],
            prepare=["run", "juxtacrine.toml", "--out", "prep", "--threads", "1",
                     "--set", "stages.equilibrate.duration=2"], extra=["-var", "steps", "2000"])
        self.assertEqual(loops, [("2000", str(atoms))])
        rows = {int(s): (float(t), float(i)) for s, t, i in
                re.findall(r"^\s*(\d+)\s+(\S+)\s+(\S+)\s+\S+\s*$", log, re.M)}
        self.assertEqual(rows[2000][0], 200.0)   # signaling minutes: one RK4 step of 0.1 min per step
        self.assertLess(rows[0][1], 1e-6)        # uniform at the start
        self.assertGreater(rows[2000][1], 100.0)  # a pattern after 200 min

    def test_migration(self):
        # 100 s of the example's migration after its 5 s native relaxation: 199 events, every one in
        # flight with its copy and its removal, the centroid where the events put it.
        atoms, loops, log = self.run_example(
            "migration", "migration.toml", "in.migration",
            ["--state", "prep/checkpoint/state.ckpt", "-o", "migration.data"],
            prepare=["run", "migration.toml", "--out", "prep", "--threads", "1"], extra=["-var", "steps", "100000"])
        self.assertEqual(loops, [("100000", str(atoms + 2))])  # the events of the last T_p = 1 s in flight
        rows = re.findall(r"^\s*100000\s+(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$", log, re.M)
        self.assertTrue(rows, log[-2000:])
        _, events, net, path, predicted = map(float, rows[-1])
        self.assertEqual(events, 199)
        self.assertGreater(net, 15e-6)  # natively 26-31 um in 100 s (migration_2d, seeds 1-4)
        self.assertLess(abs(net - predicted), 0.05 * predicted)
        self.assertGreater(net / path, 0.8)  # directed

    def test_circling(self):
        # 300 s after the native adhesion: with the quiescent cell remodeling its membrane (Fig. 14b)
        # the cells stay together (centroids at most 26.5 um apart natively over 6 seeds); without
        # (Fig. 14a) they part.
        distances = {}
        for remodel in ("yes", "no"):
            atoms, loops, log = self.run_example(
                "circling", "circling.toml", "in.circling",
                ["--state", "prep/checkpoint/state.ckpt", "-o", "circling.data"],
                prepare=["run", "circling.toml", "--out", "prep", "--threads", "1"], extra=["-var", "remodel", remodel])
            self.assertEqual(loops[-1][0], "300000")
            rows = re.findall(r"^\s*(\d+)\s+\d+\s+(\S+)\s+(\S+)\s+(\S+)\s*$", log, re.M)
            self.assertEqual(rows[-1][:3], ("300000", "599", "599" if remodel == "yes" else "0"))
            distances[remodel] = [float(d) for _, _, _, d in rows]
        self.assertLess(max(distances["yes"]), 30e-6)
        self.assertGreater(distances["no"][-1], 35e-6)

    def test_migration_speed_matches_native(self):
        # The same cell migrating 100 s natively (scenarios/migration_2d.toml) and under LAMMPS (the
        # example, 1 rank), 6 seeds each: the mean net displacements agree within 3 standard errors.
        work = tempfile.mkdtemp(prefix="sempp-lammps-migration-speed-")
        self.addCleanup(shutil.rmtree, work, True)
        env = dict(os.environ, OMP_NUM_THREADS="1")
        native, lammps = [], []
        for seed in range(1, 7):
            out = os.path.join(work, f"native{seed}")
            subprocess.run([SEMPP, "run", os.path.join(SOURCE, "scenarios", "migration_2d.toml"), "--out", out,
                            "--threads", "1", "--set", f"system.seed={seed}", "--set", "stages.migrate.duration=100",
                            "--set", "output.frames=false"], capture_output=True, check=True, env=env)
            with open(os.path.join(out, "cells.csv")) as fh:
                native.append(float(list(csv.DictReader(fh))[-1]["net_displacement"]))
            run = self.prepared_example("migration", "migration.toml", "migration.data", [f"system.seed={seed}"])
            with open(os.path.join(run, "in.migration")) as fh:
                script = fh.read().replace("migration.toml", "prep/scenario.toml")
            with open(os.path.join(run, "in.seed"), "w") as fh:
                fh.write(script)
            p = subprocess.run([SEMPP_LAMMPS, "-in", "in.seed", "-var", "steps", "100000", "-log", "none"], cwd=run,
                               text=True, capture_output=True, env=env)
            self.assertEqual(p.returncode, 0, p.stdout[-2000:] + p.stderr[-2000:])
            lammps.append(float(re.findall(r"^\s*100000\s+\d+\s+\S+\s+(\S+)", p.stdout, re.M)[-1]))
        error = math.sqrt(statistics.variance(native) / len(native) + statistics.variance(lammps) / len(lammps))
        print(f"\nnet displacement in 100 s (um): native {[round(x * 1e6, 1) for x in native]}, "
              f"LAMMPS {[round(x * 1e6, 1) for x in lammps]}, standard error of the difference {error * 1e6:.2f}")
        self.assertLess(abs(statistics.mean(native) - statistics.mean(lammps)), 3.0 * error)

    def test_signaling_errors(self):
        # The juxtacrine example's tissue with the signaling fixes set up wrongly: each run stops at
        # once with a message that says what to change.
        work = self.prepared_example("juxtacrine", "juxtacrine.toml", "juxtacrine.data",
                                     ["stages.equilibrate.duration=0.5"])
        with open(os.path.join(work, "in.juxtacrine")) as fh:
            script = fh.read()
        membrane = re.search(r"^fix +membrane .*$", script, re.M).group(0)
        signal = re.search(r"^fix +signal .*$", script, re.M).group(0)
        without = script.replace(membrane, "")
        cases = {
            "no membrane fix": (without.replace("f_membrane[1] ", ""),
                                "has several elements and none flagged membrane: define fix sem/membrane"),
            "membrane after signaling": (without.replace(signal, signal + "\n" + membrane),
                                         "define fix sem/membrane before this fix"),
            "short ghost cutoff": (script.replace("neighbor        5e-7 bin", "neighbor        5e-7 bin\ncomm_modify cutoff 1e-7")
                                   .replace("pair_style      sem juxtacrine.toml\npair_coeff      * *\n", ""),
                                   "set comm_modify cutoff to at least"),
        }
        self.expect_stops(work, cases)

    def test_cell_fix_errors(self):
        # The circling example set up wrongly: each run stops at once with what to change.
        work = self.prepared_example("circling", "circling.toml", "circling.data", ["stages.adhere.duration=0.1"])
        with open(os.path.join(work, "in.circling")) as fh:
            script = fh.read()
        membrane = re.search(r"^fix +membrane .*$", script, re.M).group(0)
        cases = {
            "no fix sem/ramp": (script.replace("fix             ramp all sem/ramp\n", ""), "needs fix sem/ramp"),
            "no fix sem/membrane": (script.replace(membrane, "").replace(" f_membrane[1]", ""),
                                    "needs the membrane flags: define fix sem/membrane"),
            "3D domain": (script.replace("dimension       2", "dimension       3").replace("boundary        s s p",
                                                                                         "boundary        s s s"),
                          "the scenario is 2D"),
        }
        self.expect_stops(work, cases)


if __name__ == "__main__":
    SEMPP, SEMPP_LAMMPS, SOURCE = sys.argv[1:4]
    unittest.main(argv=[sys.argv[0]], verbosity=2)

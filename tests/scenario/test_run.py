#!/usr/bin/env python3
"""`sempp run`, `sempp check` and scenario files end to end (issue: Scenario files).

usage: test_run.py SEMPP_BINARY SOURCE_DIR
"""
import json
import os
import pty
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
import unittest

SEMPP = None
SOURCE = None

QUICK = None  # scenarios/quickstart.toml


def seconds(value):
    """A time of a scenario file in seconds: a number, or a string with a unit ("0.1 min")."""
    if not isinstance(value, str):
        return float(value)
    number, unit = value.split()
    return float(number) * {"s": 1.0, "ms": 1e-3, "us": 1e-6, "min": 60.0, "h": 3600.0}[unit]
SHORT = ["--set", "stages.grow.duration=2", "--set", "stages.adhere.duration=1",
         "--set", "output.checkpoint_interval=0.5", "--set", "output.frame_interval=0.5"]


def sempp(*args, check=True, **kw):
    p = subprocess.run([SEMPP, *args], text=True, capture_output=True, **kw)
    if check and p.returncode != 0:
        raise AssertionError(f"sempp {' '.join(args)} failed ({p.returncode}):\n{p.stderr}")
    return p


def slurp(path, mode="rb"):
    with open(path, mode) as fh:
        return fh.read()


def read_csv(path):
    with open(path) as fh:
        lines = fh.read().splitlines()
    header = lines[0].split(",")
    return header, [dict(zip(header, map(float, line.split(",")))) for line in lines[1:]]


class Base(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sempp-test-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def out(self, name="run"):
        return os.path.join(self.tmp, name)

    def write(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as fh:
            fh.write(text)
        return path


class Outputs(Base):
    def test_quickstart_writes_manifest_frames_tables_checkpoint(self):
        d = self.out()
        p = sempp("run", QUICK, "--out", d, *SHORT)
        self.assertEqual(p.stderr, "", "no progress output when stderr is not a terminal")
        m = json.loads(slurp(os.path.join(d, "manifest.json"), "r"))
        for key in ("sempp_version", "scenario", "seed", "threads", "started", "finished", "stages", "wall_seconds"):
            self.assertIn(key, m)
        self.assertEqual(m["status"], "finished")
        self.assertEqual([s["name"] for s in m["stages"]], ["grow", "adhere"])
        self.assertEqual([s["steps"] for s in m["stages"]], [2000, 1000])
        self.assertTrue(all(s["steps_per_second"] > 0 for s in m["stages"]))
        header, rows = read_csv(os.path.join(d, "observables.csv"))
        self.assertEqual(header[:5], ["time", "stage", "cells", "elements", "mean_rg"])
        self.assertAlmostEqual(rows[-1]["time"], 3.0)
        self.assertEqual(rows[0]["elements"], 2)
        # Growth over the (shortened) grow stage, T = 2 s: one element per cell every T/N = 2/150 s;
        # before t = 0.5 s, 37 events (the 38th is due at 0.5067 s).
        half = [r for r in rows if abs(r["time"] - 0.5) < 1e-9][0]
        self.assertEqual(half["elements"], 2 * 38)
        self.assertEqual(rows[-1]["elements"], 2 * 150)
        cheader, crows = read_csv(os.path.join(d, "cells.csv"))
        self.assertEqual(cheader, ["time", "cell", "type", "elements", "x", "y", "rg", "phi_sum"])
        self.assertEqual(len(crows), 2 * len(rows))
        frames = sorted(f for f in os.listdir(os.path.join(d, "frames")) if f.endswith(".vtp"))
        self.assertEqual(len(frames), 7)  # t = 0, 0.5, ..., 3
        self.assertTrue(os.path.exists(os.path.join(d, "checkpoint", "state.ckpt")))
        pheader, prows = read_csv(os.path.join(d, "performance.csv"))
        self.assertEqual(pheader, ["process", "step", "time", "elements", "wall_seconds", "steps_per_second",
                                   "resident_bytes", "peak_resident_bytes", "neighbour_list_bytes"])
        self.assertEqual([(r["time"], r["elements"]) for r in prows], [(r["time"], r["elements"]) for r in rows])
        self.assertTrue(all(r["process"] == 0 for r in prows))
        self.assertTrue(all(0 < r["resident_bytes"] <= r["peak_resident_bytes"] for r in prows))
        self.assertTrue(all(r["neighbour_list_bytes"] > 0 and r["steps_per_second"] >= 0 for r in prows))
        self.assertTrue(all(b["step"] > a["step"] and b["wall_seconds"] > a["wall_seconds"] and b["steps_per_second"] > 0
                            for a, b in zip(prows, prows[1:])))

    def test_frames_parse_with_vtk_and_hold_every_element(self):
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
        d = self.out()
        sempp("run", QUICK, "--out", d, *SHORT)
        _, rows = read_csv(os.path.join(d, "observables.csv"))
        elements_at = {round(r["time"], 9): int(r["elements"]) for r in rows}
        reader = vtk.vtkXMLPolyDataReader()
        pvd = slurp(os.path.join(d, "frames", "trajectory.pvd"), "r")
        entries = [line for line in pvd.splitlines() if "<DataSet" in line]
        self.assertEqual(len(entries), 7)
        for line in entries:
            t = float(line.split('timestep="')[1].split('"')[0])
            f = line.split('file="')[1].split('"')[0]
            reader.SetFileName(os.path.join(d, "frames", f))
            reader.Update()
            pd = reader.GetOutput()
            self.assertEqual(pd.GetNumberOfPoints(), elements_at[round(t, 9)], f)
            self.assertEqual(pd.GetNumberOfVerts(), pd.GetNumberOfPoints())
            self.assertAlmostEqual(pd.GetFieldData().GetArray("TimeValue").GetValue(0), t)
            names = {pd.GetPointData().GetArrayName(k) for k in range(pd.GetPointData().GetNumberOfArrays())}
            self.assertTrue({"id", "cell", "type", "kind", "phi", "radius"} <= names, names)
            ids = vtk_to_numpy(pd.GetPointData().GetArray("id"))
            self.assertEqual(len(set(ids.tolist())), len(ids))

    def test_resolved_scenario_round_trips_through_manifest(self):
        a, b = self.out("a"), self.out("b")
        sempp("run", QUICK, "--out", a, *SHORT, "--set", "system.seed=5")
        resolved = os.path.join(a, "scenario.toml")
        sempp("run", resolved, "--out", b)
        ma = json.loads(slurp(os.path.join(a, "manifest.json"), "r"))
        mb = json.loads(slurp(os.path.join(b, "manifest.json"), "r"))
        self.assertEqual(ma["scenario"], mb["scenario"])
        self.assertEqual(ma["scenario"]["system"]["seed"], 5)
        self.assertEqual(ma["scenario"]["cell_types"]["cell"]["radius"], 10e-6)  # "10 um" in SI
        with open(resolved, "rb") as fh:
            self.assertEqual(tomllib.load(fh)["stages"][0]["duration"], 2.0)
        # Same resolved scenario, same seed: the same run.
        self.assertEqual(slurp(os.path.join(a, "observables.csv")), slurp(os.path.join(b, "observables.csv")))

    def test_thread_count_does_not_change_the_run(self):
        a, b = self.out("a"), self.out("b")
        sempp("run", QUICK, "--out", a, *SHORT, "--threads", "1")
        sempp("run", QUICK, "--out", b, *SHORT, "--threads", "2")
        for f in ("observables.csv", "cells.csv", "checkpoint/state.ckpt"):
            self.assertEqual(slurp(os.path.join(a, f)), slurp(os.path.join(b, f)), f)

    def test_progress_line_on_a_terminal(self):
        master, slave = pty.openpty()
        p = subprocess.run([SEMPP, "run", QUICK, "--out", self.out(), *SHORT, "--set", "stages.adhere.duration=20"],
                           stdout=subprocess.DEVNULL, stderr=slave)
        os.close(slave)
        text = b""
        try:
            while True:
                chunk = os.read(master, 65536)
                if not chunk:
                    break
                text += chunk
        except OSError:
            pass
        os.close(master)
        self.assertEqual(p.returncode, 0)
        text = text.decode()
        self.assertIn("[2/2 adhere]", text)
        self.assertIn("steps/s", text)
        self.assertIn("ETA", text)
        self.assertIn("done:", text)

    def test_progress_lines_in_a_log_and_the_summary(self):
        long = [*SHORT, "--set", "stages.adhere.duration=40", "--threads", "1"]
        p = sempp("run", QUICK, "--out", self.out("log"), *long, "--progress", "0.2")
        lines = p.stderr.splitlines()
        self.assertGreaterEqual(len(lines), 2, p.stderr)  # one line every 0.2 s of a run over a second
        for line in lines:
            self.assertRegex(line, r"^\[[12]/2 (grow|adhere)\] t = .* s of .* s \| [0-9.]+ % of the run \| \d+ cells, "
                                   r"\d+ elements \| .* element-steps/s \| ETA ")
        self.assertNotIn("\r", p.stderr)
        self.assertRegex(p.stdout, r"^sempp: run finished \(\d+s, 42000 steps, .* element-steps/s, \d+ frames, "
                                   r"[0-9.]+ MB written, 0 warnings\), output in ")
        q = sempp("run", QUICK, "--out", self.out("quiet"), *long, "--progress", "0.2", "--quiet")
        self.assertEqual(q.stderr, "")
        self.assertEqual(q.stdout, f"sempp: run finished, output in {self.out('quiet')}\n")

    def test_existing_run_needs_force_or_resume(self):
        d = self.out()
        sempp("run", QUICK, "--out", d, *SHORT)
        p = sempp("run", QUICK, "--out", d, *SHORT, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("already holds a run: use --resume", p.stderr)
        sempp("run", QUICK, "--out", d, *SHORT, "--force")
        p = sempp("run", QUICK, "--out", d, *SHORT, "--set", "system.seed=9", "--resume", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("cannot resume: the scenario", p.stderr)


class Anatomy(Base):
    def test_anatomy_fields_reach_frames_and_tables(self):
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
        d = self.out()
        sempp("run", os.path.join(SOURCE, "scenarios", "cell_anatomy_3d.toml"), "--out", d,
              "--set", "cell_types.cell.elements=150", "--set", "stages.grow.duration=3",
              "--set", "stages.relax.duration=0.5", "--set", "stages.nucleus.duration=1",
              "--set", "processes.nucleus.ramp=0.5", "--set", "stages.anatomy.duration=0.2",
              "--set", "output.frame_interval=0.2")
        header, rows = read_csv(os.path.join(d, "observables.csv"))
        for c in ("nuclei", "membrane_fraction", "mean_density_int", "mean_density_ext", "mean_elongation"):
            self.assertIn(c, header)
        self.assertEqual(rows[-1]["nuclei"], 1)
        self.assertEqual(rows[-1]["elements"], 150 - 15 + 1)  # 10 % removed, one nucleus
        self.assertTrue(0.3 < rows[-1]["membrane_fraction"] < 1.0)
        self.assertGreater(rows[-1]["mean_elongation"], 1.0)
        cheader, crows = read_csv(os.path.join(d, "cells.csv"))
        self.assertEqual(cheader[-5:], ["membrane", "px", "py", "pz", "elongation"])
        self.assertAlmostEqual(crows[-1]["px"] ** 2 + crows[-1]["py"] ** 2 + crows[-1]["pz"] ** 2, 1.0)
        frames = sorted(f for f in os.listdir(os.path.join(d, "frames")) if f.endswith(".vtp"))
        r = vtk.vtkXMLPolyDataReader()
        r.SetFileName(os.path.join(d, "frames", frames[-1]))
        r.Update()
        pd = r.GetOutput().GetPointData()
        arrays = {pd.GetArrayName(k): vtk_to_numpy(pd.GetArray(k)) for k in range(pd.GetNumberOfArrays())}
        for name in ("membrane", "normal", "polar_distance", "density_int", "density_ext"):
            self.assertIn(name, arrays)
        self.assertEqual(arrays["normal"].shape[1], 3)
        self.assertEqual(int(arrays["membrane"].sum()), int(crows[-1]["membrane"]))
        self.assertEqual(int((arrays["kind"] == 1).sum()), 1)


class StageSettings(Base):
    TWO_BALLS = ('[system]\ndimension = 2\ntemperature = 0.0\n[cell_types.cell]\nelements = 40\n'
                 '[[cells]]\ncenter = ["-25 um", "0 um"]\njitter = 0.2\n'
                 '[[cells]]\ncenter = ["25 um", "0 um"]\njitter = 0.2\n'
                 '[output]\nframe_interval = 0.0\n')

    def frame_positions(self, d, k):
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
        r = vtk.vtkXMLPolyDataReader()
        r.SetFileName(os.path.join(d, "frames", f"frame_{k:06d}.vtp"))
        r.Update()
        pd = r.GetOutput()
        ids = vtk_to_numpy(pd.GetPointData().GetArray("id"))
        x = vtk_to_numpy(pd.GetPoints().GetData())
        return {int(i): tuple(p) for i, p in zip(ids, x)}

    def test_freeze_constraint_holds_its_slab_during_its_stage(self):
        f = self.write("c.toml", self.TWO_BALLS + '[constraints.left]\naxis = "x"\nmin = -1.0\nmax = 0.0\n'
                       '[[stages]]\nname = "held"\nduration = 0.5\ndt = 1e-3\nconstraints = ["left"]\n'
                       '[[stages]]\nname = "free"\nduration = 0.5\ndt = 1e-3\n')
        d = self.out()
        sempp("run", f, "--out", d)
        start, held, free = (self.frame_positions(d, k) for k in (0, 1, 2))
        left = [i for i, p in start.items() if p[0] <= 0.0]
        right = [i for i, p in start.items() if p[0] > 0.0]
        self.assertEqual(len(left), 40)
        self.assertTrue(all(held[i] == start[i] for i in left), "frozen elements moved")
        self.assertTrue(any(held[i] != start[i] for i in right), "free elements did not relax")
        self.assertTrue(any(free[i] != held[i] for i in left), "the constraint outlived its stage")

    def test_switching_pair_forces_off(self):
        base = self.TWO_BALLS + '[[stages]]\nname = "s"\nduration = 0.2\ndt = 1e-3\n'
        d_off, d_on = self.out("off"), self.out("on")
        sempp("run", self.write("off.toml", base + "intra_cell_forces = false\n"), "--out", d_off)
        sempp("run", self.write("on.toml", base), "--out", d_on)
        self.assertEqual(self.frame_positions(d_off, 0), self.frame_positions(d_off, 1))  # no force, no noise
        self.assertNotEqual(self.frame_positions(d_on, 0), self.frame_positions(d_on, 1))


class Resume(Base):
    LONG = SHORT + ["--set", "stages.adhere.duration=40", "--set", "output.checkpoint_interval=1"]

    def full_and_started(self, threads):
        """An uninterrupted run, and the same run started in the background on `threads` (to cut)."""
        full, cut = self.out("full"), self.out("cut")
        sempp("run", QUICK, "--out", full, *self.LONG, "--threads", "1")
        proc = subprocess.Popen([SEMPP, "run", QUICK, "--out", cut, *self.LONG, "--threads", threads],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return full, cut, proc

    def test_resume_after_sigkill_is_bit_identical(self):
        full, cut, proc = self.full_and_started(threads="2")
        ckpt = os.path.join(cut, "checkpoint", "state.ckpt")
        deadline = time.time() + 60
        while time.time() < deadline:  # wait until the run is in the adhere stage with checkpoints behind it
            if os.path.exists(ckpt) and os.path.exists(os.path.join(cut, "observables.csv")):
                rows = slurp(os.path.join(cut, "observables.csv"), "r").splitlines()
                if len(rows) > 2 and float(rows[-1].split(",")[0]) > 6.0:
                    break
            time.sleep(0.01)
        self.assertIsNone(proc.poll(), "the run finished before it could be killed")
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        m = json.loads(slurp(os.path.join(cut, "manifest.json"), "r"))
        self.assertEqual(m["status"], "running")  # killed mid-run
        sempp("run", QUICK, "--out", cut, *self.LONG, "--resume", "--threads", "2")
        for f in ("observables.csv", "cells.csv", "checkpoint/state.ckpt", "frames/trajectory.pvd"):
            self.assertEqual(slurp(os.path.join(full, f)), slurp(os.path.join(cut, f)), f)
        last = sorted(f for f in os.listdir(os.path.join(full, "frames")) if f.endswith(".vtp"))[-1]
        self.assertEqual(slurp(os.path.join(full, "frames", last)),
                         slurp(os.path.join(cut, "frames", last)))
        self.assertIn("resumed", json.loads(slurp(os.path.join(cut, "manifest.json"), "r")))
        # performance.csv is not cut back: the killed process's rows, then the resumed one's from
        # the checkpoint on, to the same last step as the uninterrupted run.
        _, done = read_csv(os.path.join(full, "performance.csv"))
        _, rows = read_csv(os.path.join(cut, "performance.csv"))
        self.assertEqual(sorted({r["process"] for r in rows}), [0, 1])
        resumed = [r for r in rows if r["process"] == 1]
        self.assertEqual(resumed[-1]["step"], done[-1]["step"])
        self.assertEqual([r["step"] for r in resumed], [r["step"] for r in done if r["step"] >= resumed[0]["step"]])

    def test_full_disk_stops_cleanly_and_resume_completes(self):
        full, cut = self.out("full"), self.out("cut")
        dense = self.LONG + ["--set", "output.observable_interval=0.05"]
        sempp("run", QUICK, "--out", full, *dense)
        # A file-size limit makes writes fail as on a full disk: cells.csv crosses it mid-run, while
        # frames (23 kB) and checkpoints (36 kB) stay below it.
        limit = 60_000

        def cap():
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
        p = subprocess.run([SEMPP, "run", QUICK, "--out", cut, *dense], text=True, capture_output=True,
                           preexec_fn=cap)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("cannot write", p.stderr)
        self.assertIn("File too large", p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1)
        m = json.loads(slurp(os.path.join(cut, "manifest.json"), "r"))
        self.assertEqual(m["status"], "failed")
        self.assertFalse(any(f.endswith(".tmp") for f in os.listdir(os.path.join(cut, "checkpoint"))))
        sempp("run", QUICK, "--out", cut, *dense, "--resume")
        for f in ("observables.csv", "cells.csv", "checkpoint/state.ckpt"):
            self.assertEqual(slurp(os.path.join(full, f)), slurp(os.path.join(cut, f)), f)

    def test_a_damaged_checkpoint_falls_back_to_the_previous_one(self):
        full, cut, proc = self.full_and_started(threads="1")
        previous = os.path.join(cut, "checkpoint", "state.previous.ckpt")
        while not os.path.exists(previous) and proc.poll() is None:  # two checkpoints written
            time.sleep(0.01)
        self.assertIsNone(proc.poll(), "the run ended before it could be stopped")
        proc.send_signal(signal.SIGINT)
        proc.wait()
        newest = os.path.join(cut, "checkpoint", "state.ckpt")
        data = bytearray(slurp(newest))
        data[len(data) // 2] ^= 0xFF
        with open(newest, "wb") as fh:
            fh.write(data)
        p = sempp("run", QUICK, "--out", cut, *self.LONG, "--resume", check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("checksum mismatch", p.stderr)
        self.assertIn(f"the checkpoint before it, {previous}, is kept: --resume --previous-checkpoint continues from it",
                      p.stderr)
        sempp("run", QUICK, "--out", cut, *self.LONG, "--resume", "--previous-checkpoint", "--threads", "1")
        for f in ("observables.csv", "cells.csv", "checkpoint/state.ckpt", "frames/trajectory.pvd"):
            self.assertEqual(slurp(os.path.join(full, f)), slurp(os.path.join(cut, f)), f)
        self.assertTrue(os.path.exists(os.path.join(cut, "checkpoint", "state.damaged.ckpt")))

    def test_corrupted_checkpoint_is_rejected(self):
        d = self.out()
        sempp("run", QUICK, "--out", d, *SHORT)
        ckpt = os.path.join(d, "checkpoint", "state.ckpt")
        data = bytearray(slurp(ckpt))
        data[len(data) // 2] ^= 0xFF
        with open(ckpt, "wb") as fh:
            fh.write(data)
        p = sempp("run", QUICK, "--out", d, *SHORT, "--resume", check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("checksum mismatch", p.stderr)
        with open(ckpt, "wb") as fh:
            fh.write(data[:100])
        p = sempp("run", QUICK, "--out", d, *SHORT, "--resume", check=False)
        self.assertIn("not a usable checkpoint", p.stderr)

    def test_initial_state_from_another_runs_checkpoint(self):
        a = self.out("grown")
        sempp("run", QUICK, "--out", a, *SHORT)
        text = slurp(QUICK, "r").split("[[cells]]")[0]  # the same types, no cells of its own
        text += ('[initial]\ncheckpoint = "grown/checkpoint/state.ckpt"\n'
                 '[[stages]]\nname = "more"\nduration = 0.5\ndt = 1e-3\n')
        f = self.write("continue.toml", text)
        b = self.out("continued")
        sempp("run", f, "--out", b)
        _, rows = read_csv(os.path.join(b, "observables.csv"))
        _, before = read_csv(os.path.join(a, "observables.csv"))
        self.assertEqual(rows[0]["elements"], before[-1]["elements"])
        self.assertEqual(rows[0]["time"], 0.0)


class OneWriter(Base):
    """One writer per output directory: a second `run`, `--resume` or `--force` on a directory being
    written stops at once and leaves the running one intact; a killed writer leaves no stale lock."""
    LONG = ["--threads", "1", "--set", "stages.grow.duration=20", "--set", "stages.adhere.duration=20",
            "--set", "output.checkpoint_interval=0.5"]

    def start(self, d, output=subprocess.PIPE):
        proc = subprocess.Popen([SEMPP, "run", QUICK, "--out", d, *self.LONG], text=True, stdout=output,
                                stderr=output)
        self.wait_for_lock(d, proc)
        return proc

    def wait_for_lock(self, d, proc):
        lock = os.path.join(d, ".sempp-lock")
        for _ in range(3000):  # until the process holds the directory's lock (60 s at most)
            if os.path.exists(lock) and slurp(lock, "r").startswith(f"pid {proc.pid} "):
                return
            time.sleep(0.02)
        self.fail(f"pid {proc.pid} did not lock {d}")

    def test_second_writer_stops_and_the_first_finishes_intact(self):
        d = self.out("race")
        first = self.start(d)
        try:
            time.sleep(1.0)  # its tables exist and grow
            for extra in (["--resume"], ["--force"], []):
                p = sempp("run", QUICK, "--out", d, *self.LONG, *extra, check=False)
                self.assertEqual(p.returncode, 2, (extra, p.stderr))
                self.assertIn(f"{d} is being written by pid {first.pid} (started ", p.stderr, extra)
        finally:
            _, err = first.communicate(timeout=300)
        self.assertEqual(first.returncode, 0, err)
        for f in ("observables.csv", "cells.csv"):
            self.assertNotIn(b"\0", slurp(os.path.join(d, f)), f)
        self.assertEqual(json.loads(slurp(os.path.join(d, "manifest.json"), "r"))["status"], "finished")
        # Released when the writer ended: a run can take the directory over.
        sempp("run", QUICK, "--out", d, *SHORT, "--force")

    def test_a_killed_writer_leaves_no_stale_lock(self):
        d = self.out("killed")
        first = self.start(d, subprocess.DEVNULL)
        for _ in range(600):  # until it has written a checkpoint
            if os.path.exists(os.path.join(d, "checkpoint", "state.ckpt")):
                break
            time.sleep(0.05)
        first.send_signal(signal.SIGKILL)
        first.wait()
        p = sempp("run", QUICK, "--out", d, *self.LONG, "--resume", check=False)
        self.assertNotIn("is being written", p.stderr)
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_an_ensemble_directory_has_one_writer(self):
        d = self.out("ensemble")
        first = subprocess.Popen([SEMPP, "ensemble", QUICK, "--out", d, "--replicas", "2", "--jobs", "1",
                                  *self.LONG[2:]], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                 start_new_session=True)  # its runs too are stopped at the end
        try:
            self.wait_for_lock(d, first)
            p = sempp("ensemble", QUICK, "--out", d, "--replicas", "2", "--resume", check=False)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn(f"{d} is being written by pid {first.pid}", p.stderr)
        finally:
            first.send_signal(signal.SIGTERM)  # forwarded to its runs, which stop with a checkpoint
            first.wait()


class Interrupt(Base):
    """SIGINT and SIGTERM stop a run at a step it resumes exactly from: exit 130 / 143, a checkpoint,
    frames/interrupted.vtp, the manifest's status "interrupted"; --resume then gives the files of an
    uninterrupted run. An ensemble forwards the signal to its runs and marks them."""
    LONG = Resume.LONG

    def wait_until(self, d, proc, t):
        """Until the run's observables reach time t (s)."""
        path = os.path.join(d, "observables.csv")
        for _ in range(6000):
            if os.path.exists(path):
                rows = slurp(path, "r").splitlines()
                if len(rows) > 2 and float(rows[-1].split(",")[0]) > t:
                    return
            self.assertIsNone(proc.poll(), "the run ended before it could be stopped")
            time.sleep(0.01)
        self.fail(f"{d} did not reach t = {t} s")

    def test_interrupted_run_resumes_to_the_uninterrupted_files(self):
        full = self.out("full")
        sempp("run", QUICK, "--out", full, *self.LONG, "--threads", "1")
        for sig, code in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
            cut = self.out(f"cut{code}")
            proc = subprocess.Popen([SEMPP, "run", QUICK, "--out", cut, *self.LONG, "--threads", "1"],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            self.wait_until(cut, proc, 6.0)
            proc.send_signal(sig)
            _, err = proc.communicate(timeout=60)
            self.assertEqual(proc.returncode, code, err)
            self.assertIn("interrupted at t = ", err)
            m = json.loads(slurp(os.path.join(cut, "manifest.json"), "r"))
            self.assertEqual(m["status"], "interrupted")
            self.assertTrue(m["interruptions"][-1]["exact_resume"], m["interruptions"])
            self.assertTrue(os.path.exists(os.path.join(cut, "frames", "interrupted.vtp")))
            sempp("run", QUICK, "--out", cut, *self.LONG, "--resume", "--threads", "1")
            for f in ("observables.csv", "cells.csv", "checkpoint/state.ckpt", "frames/trajectory.pvd"):
                self.assertEqual(slurp(os.path.join(full, f)), slurp(os.path.join(cut, f)), (sig, f))
            self.assertEqual(sorted(os.listdir(os.path.join(full, "frames"))),
                             sorted(os.listdir(os.path.join(cut, "frames"))))
            last = sorted(f for f in os.listdir(os.path.join(full, "frames")) if f.endswith(".vtp"))[-1]
            self.assertEqual(slurp(os.path.join(full, "frames", last)), slurp(os.path.join(cut, "frames", last)))
            self.assertEqual(json.loads(slurp(os.path.join(cut, "manifest.json"), "r"))["status"], "finished")

    def test_an_ensemble_forwards_the_signal_and_resumes(self):
        d = self.out("ensemble")
        args = ["ensemble", QUICK, "--out", d, "--replicas", "3", "--jobs", "2", *self.LONG]
        proc = subprocess.Popen([SEMPP, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.wait_until(os.path.join(d, "runs", "base", "r0"), proc, 6.0)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
        self.assertEqual(proc.returncode, 130, err)
        self.assertIn("ensemble interrupted", err)
        runs = json.loads(slurp(os.path.join(d, "ensemble.json"), "r"))["runs"]
        self.assertEqual([r["status"] for r in runs], ["interrupted", "interrupted", "pending"])
        for r in runs[:2]:
            m = json.loads(slurp(os.path.join(d, r["dir"], "manifest.json"), "r"))
            self.assertEqual(m["status"], "interrupted")
        sempp(*args, "--resume")
        runs = json.loads(slurp(os.path.join(d, "ensemble.json"), "r"))["runs"]
        self.assertEqual([r["status"] for r in runs], ["finished"] * 3)


class LammpsData(Base):
    def atoms(self, path):
        """{atom id: (molecule, type, x, y, z)} and {atom id: (phi, state, radius)} of a data file
        (the ramp columns that follow are checked in tests/lammps)."""
        lines = slurp(path, "r").splitlines()
        atoms_at, props_at = lines.index("Atoms # molecular"), lines.index("Properties")
        atoms = {int(l.split()[0]): tuple(map(float, l.split()[1:])) for l in lines[atoms_at + 2:props_at - 1]}
        props = {int(l.split()[0]): tuple(map(float, l.split()[1:4])) for l in lines[props_at + 2:] if l.strip()}
        count = int(next(l for l in lines if l.endswith(" atoms")).split()[0])
        return count, atoms, props

    def test_initial_state_and_checkpoint_become_data_files(self):
        data = os.path.join(self.tmp, "initial.data")
        p = sempp("lammps-data", QUICK, "-o", data)
        count, atoms, props = self.atoms(data)
        self.assertEqual(count, len(atoms))
        self.assertEqual(set(atoms), set(props))
        self.assertIn(f"{count} elements written", p.stdout)
        run = self.out()
        sempp("run", QUICK, "--out", run, *SHORT)
        data = os.path.join(self.tmp, "end.data")
        sempp("lammps-data", QUICK, "--state", os.path.join(run, "checkpoint", "state.ckpt"), "-o", data)
        count, atoms, props = self.atoms(data)
        _, rows = read_csv(os.path.join(run, "observables.csv"))
        self.assertEqual(count, rows[-1]["elements"])           # the grown state, not the initial one
        self.assertEqual(len({a[0] for a in atoms.values()}), int(rows[-1]["cells"]))  # molecules = cells
        self.assertTrue(all(0.0 < p[0] <= 1.0 and p[2] == 0.0 for p in props.values()))
        p = sempp("lammps-data", QUICK, "--state", os.path.join(self.tmp, "missing.ckpt"), "-o", data, check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("missing.ckpt", p.stderr)


class BadInput(Base):
    BASE = ('[system]\ndimension = 2\n[cell_types.cell]\nelements = 20\n[[cells]]\ncenter = [0.0, 0.0]\n'
            '[[stages]]\nname = "relax"\nduration = 0.01\ndt = 1e-3\n')

    def expect_error(self, text, *needles, args=(), code=2):
        f = self.write("case.toml", text)
        p = sempp("check", f, *args, check=False)
        self.assertEqual(p.returncode, code, p.stderr)
        for n in needles:
            self.assertIn(n, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        # `run` refuses the same input before any simulation work: no output directory appears.
        out = self.out("never")
        p = sempp("run", f, "--out", out, *args, check=False)
        self.assertEqual(p.returncode, code)
        self.assertFalse(os.path.exists(out))

    def test_base_case_is_valid(self):
        f = self.write("case.toml", self.BASE)
        p = sempp("check", f)
        self.assertIn("valid 2D scenario", p.stdout)
        self.assertIn("r_eq =", p.stdout)
        self.assertIn("stability bound", p.stdout)

    def test_toml_syntax_error_has_line_and_column(self):
        self.expect_error(self.BASE + "[stages\n", "case.toml:11:8:", "TOML syntax error")

    def test_unknown_key_suggests_the_closest(self):
        self.expect_error(self.BASE.replace("elements = 20", "elemnts = 20"), "case.toml:4:",
                          "cell_types.cell.elemnts: unknown key", 'did you mean "elements"?')
        self.expect_error(self.BASE + "[outptu]\nframes = true\n", "outptu: unknown key", 'did you mean "output"?')

    def test_wrong_type(self):
        self.expect_error(self.BASE.replace("elements = 20", 'elements = "many"'),
                          "cell_types.cell.elements: expected an integer")
        self.expect_error(self.BASE.replace("center = [0.0, 0.0]", "center = 0.0"),
                          "cells[0].center: expected an array")

    def test_out_of_range_names_the_allowed_range(self):
        self.expect_error(self.BASE.replace("elements = 20", "elements = 0"),
                          "case.toml:4:12: cell_types.cell.elements: must be >= 1 (got 0)")
        self.expect_error(self.BASE.replace("dt = 1e-3", "dt = -1e-3"), "stages[0].dt: must be > 0 (got -0.001)")
        self.expect_error(self.BASE.replace("[cell_types.cell]", "[cell_types.cell]\nalpha = 20"),
                          "cell_types.cell.alpha: must be < 2 e^rho")
        self.expect_error(self.BASE.replace("[cell_types.cell]", '[cell_types.cell]\nradius = "3 s"'),
                          'cell_types.cell.radius: unit "s" does not fit this key; use m, mm, um')

    def test_missing_required_key(self):
        self.expect_error(self.BASE.replace("dt = 1e-3\n", ""), "stages[0].dt: missing required key")
        self.expect_error(self.BASE.replace("dimension = 2\n", ""), "system.dimension: missing required key")
        self.expect_error(self.BASE.split("[[stages]]")[0], "stages: at least one stage")

    def test_cross_references(self):
        self.expect_error(self.BASE.replace("center = [0.0, 0.0]", 'center = [0.0, 0.0]\ntype = "cel"'),
                          'cells[0].type: no cell type "cel"; did you mean "cell"?')
        self.expect_error(self.BASE.replace("center = [0.0, 0.0]", "center = [0.0, 0.0, 0.0]"),
                          "cells[0].center: needs 2 values")
        self.expect_error(self.BASE + '[walls.w]\naxis = "z"\nposition = 0.0\nside = "above"\n',
                          "walls.w.axis: axis z does not exist in 2D")

    def test_periodic_box_smaller_than_the_interaction_range(self):
        self.expect_error(self.BASE.replace("dimension = 2", 'dimension = 2\nboundary = ["periodic", "open"]\n'
                                            'box_lo = ["-5 um", "-5 um"]\nbox_hi = ["5 um", "5 um"]'),
                          "periodic box length along axis x")

    def test_cells_behind_a_wall(self):
        wall = '[walls.floor]\naxis = "y"\nposition = "2 um"\nside = "above"\n'
        self.expect_error(self.BASE + wall, "walls.floor:", "elements are on the wrong side of the wall",
                          'when stage "relax" starts')

    def test_wall_shapes_need_their_own_keys(self):
        self.expect_error(self.BASE + '[walls.w]\naxis = "y"\nside = "above"\n',
                          "walls.w.position: required for a plane wall")
        self.expect_error(self.BASE + '[walls.w]\nshape = "cylinder"\naxis = "y"\ncenter = [0.0, 0.0]\nradius = "9 um"\n',
                          "walls.w.shape: a cylinder wall needs a 3D system")
        ball = self.BASE.replace("dimension = 2", "dimension = 3").replace("center = [0.0, 0.0]", "center = [0.0, 0.0, 0.0]")
        self.expect_error(ball + '[walls.w]\nshape = "cylinder"\naxis = "z"\ncenter = [0.0, 0.0, 0.0]\nposition = 1.0\nradius = "9 um"\n',
                          "walls.w.position: not used by a cylinder wall")
        self.expect_error(ball + '[walls.w]\nshape = "cylinder"\naxis = "z"\ncenter = ["30 um", 0.0, 0.0]\nradius = "9 um"\n',
                          "walls.w:", "elements are on the wrong side of the wall (outside the cylinder of radius 9e-06 m)")

    def test_creep_settings_are_checked(self):
        ball = self.BASE.replace("dimension = 2", "dimension = 3").replace("center = [0.0, 0.0]", "center = [0.0, 0.0, 0.0]")
        creep = ball.replace('dt = 1e-3\n', 'dt = 1e-3\nprocesses = ["creep"]\n')
        self.expect_error(creep, 'processes.creep.loaded_stages: no stage named "load" runs the creep process')
        self.expect_error(creep + '[processes.creep]\nloaded_stages = ["relax"]\nrule = "force"\n',
                          'processes.creep.force: required with rule = "force"')
        self.expect_error(creep.replace("dimension = 3", "dimension = 2").replace("[0.0, 0.0, 0.0]", "[0.0, 0.0]") +
                          '[processes.creep]\nloaded_stages = ["relax"]\n', "processes.creep.axis: axis z does not exist in 2D")

    def test_remodeling_processes_need_their_companions(self):
        migrate = self.BASE.replace('dt = 1e-3\n', 'dt = 1e-3\nprocesses = ["migration"]\n')
        self.expect_error(migrate, 'stages.relax.processes: "migration" needs "polarity" in the same stage')
        remodel = self.BASE.replace('dt = 1e-3\n', 'dt = 1e-3\nprocesses = ["remodeling"]\n')
        self.expect_error(remodel, 'stages.relax.processes: "remodeling" needs "density" in the same stage')
        both = self.BASE.replace('dt = 1e-3\n', 'dt = 1e-3\nprocesses = ["density", "remodeling"]\n')
        self.expect_error(both + '[processes.remodeling]\npreset = "external"\nmetric = "d"\n',
                          "processes.remodeling.metric: not with `preset`")
        self.expect_error(both + '[processes.remodeling]\nwhere = "membrane"\n',
                          '"remodeling" needs "membrane" in the same stage')

    def test_bad_overrides(self):
        self.expect_error(self.BASE, "--set stages.grow.dt: no entry \"grow\" in stages (entries: relax)",
                          args=("--set", "stages.grow.dt=1e-4"))
        self.expect_error(self.BASE, "system.dimenson: unknown key", args=("--set", "system.dimenson=3"))
        self.expect_error(self.BASE, "stages[0].dt: must be > 0", args=("--set", "stages.relax.dt=0"))
        # An error about an overridden value names the --set, not a line of the file.
        p = sempp("check", self.write("case.toml", self.BASE), "--set", "stages.relax.dt=0", check=False)
        self.assertTrue(p.stderr.startswith("sempp: error: --set stages.relax.dt=0: stages[0].dt:"), p.stderr)
        p = sempp("check", self.write("case.toml", self.BASE), "--set", "system.seed=many", check=False)
        self.assertIn("--set system.seed=many: system.seed: expected an integer", p.stderr)

    def test_messages_that_used_to_mislead(self):
        p = sempp("check", self.tmp, check=False)  # a directory given as the scenario
        self.assertEqual(p.returncode, 2)
        self.assertIn(f"{self.tmp}: a directory, not a scenario file", p.stderr)
        a = sempp("params", "--dim", "3", "--radius", "10um", "--elements", "1000", "--stiffness", "5 mN/m",
                  "--viscosity", "5e-3", "--json")
        b = sempp("params", "--dim", "3", "--radius", "1e-5", "--elements", "1000", "--stiffness", "5e-3",
                  "--viscosity", "5e-3", "--json")
        self.assertEqual(a.stdout, b.stdout)
        p = sempp("params", "--dim", "3", "--radius", "10 parsec", "--elements", "1000", "--stiffness", "5e-3",
                  "--viscosity", "5e-3", check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn('unit "parsec" does not fit this key; use m', p.stderr)
        # A refused --resume names the keys that differ.
        f = self.write("case.toml", self.BASE)
        sempp("run", f, "--out", self.out("r"))
        p = sempp("run", f, "--out", self.out("r"), "--resume", "--set", "stages.relax.dt=5e-4", "--seed", "3",
                  check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("differs from the one that wrote", p.stderr)
        self.assertTrue(p.stderr.rstrip().endswith(" in stages[0].dt, system.seed"), p.stderr)

    def test_a_huge_temperature_is_blamed_on_the_noise(self):
        f = self.write("hot.toml", self.BASE.replace("dimension = 2\n", "dimension = 2\ntemperature = 1e13\n"))
        p = sempp("run", f, "--out", self.out("hot"), check=False)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("is too large for the noise there: its rms step sqrt(2 d D dt) = ", p.stderr)
        self.assertIn("lower the temperature or diffusion, or dt", p.stderr)

    def test_a_polarity_direction_along_z_in_2d_is_named(self):
        polar = self.BASE + 'processes = ["polarity"]\n[processes.polarity]\nmode = "imposed"\ndirection = [0.0, 0.0, 1.0]\n'
        self.expect_error(polar, "processes.polarity.direction: [0, 0, 1] has no x or y component, and a 2D system drops z")

    def test_a_tiny_dt_is_refused_not_run_forever(self):
        self.expect_error(self.BASE, "--set stages.relax.dt=1e-30: stages[0].dt: gives 1e+28 steps",
                          "dt is far too small", args=("--set", "stages.relax.dt=1e-30"))

    def test_command_line_numbers(self):
        f = self.write("case.toml", self.BASE)
        for args, needle in ((["--seed", "-1"], "--seed"), (["--threads", "-1"], "--threads must be >= 0"),
                             (["--threads", "1000"], "--threads 1000: this process may use")):
            p = sempp("run", f, "--out", self.out("never"), *args, check=False)
            self.assertNotEqual(p.returncode, 0, args)
            self.assertIn(needle, p.stderr, args)
            self.assertNotIn("base.toml", p.stderr)
            self.assertFalse(os.path.exists(self.out("never")))
        p = sempp("ensemble", f, "--out", self.out("never"), "--jobs", "1000", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--jobs 1000: this process may use", p.stderr)
        sempp("run", f, "--out", self.out("all"), "--threads", "0")  # 0: every usable CPU, as for --jobs
        self.assertEqual(json.loads(slurp(os.path.join(self.out("all"), "manifest.json"), "r"))["threads"],
                         len(os.sched_getaffinity(0)))

    def test_accepted_but_wrong_inputs_are_refused(self):
        grow = self.BASE.replace("center = [0.0, 0.0]\n", 'center = [0.0, 0.0]\nshape = "grow"\n')
        self.expect_error(grow, 'cells[0].shape: "grow" starts the cell as one element', 'no stage runs "growth"')
        cycle = self.BASE + 'processes = ["cell_cycle"]\n'
        self.expect_error(cycle, 'stages.relax.processes: "cell_cycle" divides nuclei, and cell 0 (type cell) has none')
        # A 3D state as the initial state of a 2D scenario (it would be flattened).
        three = self.write("three.toml", self.BASE.replace("dimension = 2", "dimension = 3")
                           .replace("center = [0.0, 0.0]", "center = [0.0, 0.0, 0.0]"))
        sempp("run", three, "--out", self.out("three"))
        ckpt = os.path.join(self.out("three"), "checkpoint", "state.ckpt")
        self.expect_error(self.BASE + f'[initial]\ncheckpoint = "{ckpt}"\n',
                          "holds a 3D state and this scenario is 2D")

    def test_memory_beyond_the_limit_is_refused_before_allocating(self):
        big = self.BASE.replace("[[cells]]\ncenter = [0.0, 0.0]\n",
                                '[[lattices]]\ntype = "cell"\nkind = "hexagonal"\ncount = [3000, 3000]\nspacing = "20 um"\n')
        f = self.write("big.toml", big)
        for command in (["check", f], ["run", f, "--out", self.out("never")]):
            p = subprocess.run(["prlimit", "--as=2000000000", SEMPP, *command], text=True, capture_output=True)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("the run needs about", p.stderr)
            self.assertIn("this process can take 2.0 GB", p.stderr)
            self.assertIn("use fewer or smaller cells", p.stderr)
        self.assertFalse(os.path.exists(self.out("never")))
        p = sempp("check", self.write("case.toml", self.BASE))
        self.assertIn("peak memory (estimate, docs/hardening.md): ", p.stdout)

    def test_unwritable_output_directory(self):
        f = self.write("case.toml", self.BASE)
        blocker = self.write("file", "not a directory")
        p = sempp("run", f, "--out", os.path.join(blocker, "run"), check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("cannot create output directory", p.stderr)


class Docs(unittest.TestCase):
    def test_scenario_docs_match_the_schema(self):
        text = slurp(os.path.join(SOURCE, "docs", "scenarios.md"), "r")
        begin, end = "<!-- BEGIN GENERATED: sempp schema -->\n", "<!-- END GENERATED -->"
        generated = text.split(begin)[1].split(end)[0]
        self.assertEqual(generated, sempp("schema").stdout,
                         "docs/scenarios.md is stale: run tools/update-scenario-docs")


class EveryScenario(Base):
    def test_every_scenario_file_runs_shortened(self):
        folder = os.path.join(SOURCE, "scenarios")
        files = sorted(f for f in os.listdir(folder) if f.endswith(".toml"))
        self.assertIn("quickstart.toml", files)
        for name in files:
            with open(os.path.join(folder, name), "rb") as fh:
                doc = tomllib.load(fh)
            args = []
            for i, st in enumerate(doc.get("stages", [])):
                # 20 steps a stage; a growth stage gets 2000 and grows 100 elements (one insertion
                # every 20 steps, as gentle as a real run), a cell that later stages can act on
                # (the creep test tags its top and bottom layers).
                growth = "growth" in st.get("processes", [])
                args += ["--set", f"stages.{i}.duration={(2000 if growth else 20) * seconds(st['dt'])}"]
                if growth:
                    args += ["--set", "processes.growth.target=100"]
            with self.subTest(scenario=name):
                sempp("check", os.path.join(folder, name), *args)
                sempp("run", os.path.join(folder, name), "--out", self.out(name), *args)


if __name__ == "__main__":
    SEMPP, SOURCE = sys.argv[1], sys.argv[2]
    QUICK = os.path.join(SOURCE, "scenarios", "quickstart.toml")
    unittest.main(argv=[sys.argv[0]], verbosity=2)

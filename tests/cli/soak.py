#!/usr/bin/env python3
"""Soak test (docs/hardening.md): a 2D colony killed and resumed for half an hour.

scenarios/colony_2d.toml (one cell proliferating into a colony; the proliferation stage lengthened
so that it never ends) runs on one thread for SEMPP_SOAK_MINUTES of wall time, writing a checkpoint
every 2 s of simulated time. It is SIGKILLed after random lifetimes (drawn from a seeded RNG and
printed) and continued each time with `sempp run --resume` (from scratch when it was killed before
its first checkpoint). When the time is up, it is stopped after its next checkpoint: that
checkpoint is the soak's final state. An uninterrupted run of the same scenario is then taken to
the same step. Checked:

- exact resume: the two checkpoints at that step are the same bytes (state, metadata with the
  table offsets and the frame list, checksum), and so are observables.csv and cells.csv up to it
  and every frame it lists;
- memory per element stays flat: at every checkpoint the resident set of the running sempp
  (VmRSS, from the row of performance.csv that sempp writes just before the checkpoint) less the
  bytes its neighbour lists hold (same row) less the fixed part (that difference in the
  uninterrupted run at its first checkpoint, when the colony is one cell of about 100 elements),
  per live element. For each run (the killed one across its processes, and the uninterrupted one)
  the median over the last 10 % of its wall time must be at most 5 % above the median over its
  warm-up window (20-30 % of its wall time), and the colony must have grown in between. Judged
  when SEMPP_SOAK_MINUTES >= 5 (shorter runs hold too few elements for a per-element figure);
  otherwise, or with SEMPP_SOAK_MEMORY=report, only reported. The lists are counted apart because
  their rows have one stride for all elements, set by the longest row, which grows as the colony's
  centre compacts: list bytes per element follow the density, not the run's age (docs/hardening.md).
  Both figures, with and without the lists, are printed.

usage: soak.py SEMPP_BINARY SOURCE_DIR
environment:
  SEMPP_SOAK_MINUTES  wall time of the killed run (default 30; 2 for a smoke run)
  SEMPP_SOAK_SEED     seed of the kill schedule (default 1)
  SEMPP_SOAK_MEMORY   judge | report (default: judge from 5 minutes on)
  SEMPP_SOAK_DIR      where the two runs go (default: a temporary directory, removed after a pass)
  SEMPP_SOAK_KEEP=1   keep the runs after a pass
"""
import json
import os
import random
import resource
import shutil
import signal
import statistics
import struct
import subprocess
import sys
import tempfile
import time
import unittest
import zlib

SEMPP = None
SOURCE = None

CHECKPOINT_INTERVAL = 2.0  # s of simulated time; a multiple of the scenario's observable interval (1 s)
OVERRIDES = ["--set", "stages.proliferate.duration=3600", "--set", f"output.checkpoint_interval={CHECKPOINT_INTERVAL}"]
POLL = 0.02  # s between looks at a run's checkpoint
LIFETIME = (0.02, 0.08)  # a process lives this fraction of the soak's wall time before its SIGKILL
TOLERANCE = 0.05  # memory per element: largest growth after warm-up
WARM_UP = (0.2, 0.3)  # window of a run's wall time whose median is the warm-up figure
END = 0.9  # the last 10 % of it give the end figure


def env_float(name, default):
    text = os.environ.get(name, "")
    return float(text) if text else default


def parse_checkpoint(data):
    """(metadata dict, simulation state bytes) of a checkpoint file (io/checkpoint.hpp)."""
    if data[:8] != b"SEMPPCKP" or zlib.crc32(data[:-4]) != struct.unpack("<I", data[-4:])[0]:
        raise ValueError("not a complete checkpoint")
    at = 12
    n = struct.unpack_from("<Q", data, at)[0]
    meta = json.loads(data[at + 8:at + 8 + n])
    at += 8 + n
    n = struct.unpack_from("<Q", data, at)[0]
    return meta, data[at + 8:at + 8 + n]


def state_step(state):
    """Global step index of a simulation state (Simulation::save_state): after the magic, the
    version and the cell type names."""
    at = 12
    for _ in range(struct.unpack_from("<Q", state, at)[0]):
        at += 8 + struct.unpack_from("<Q", state, at + 8)[0]
    return struct.unpack_from("<Q", state, at + 8)[0]


def cpu_seconds(pid):
    """User + system CPU time of a running process (None once it is gone)."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            fields = fh.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return None


def performance_row(directory, step):
    """The last row of a run's performance.csv at `step` (sempp writes it before that step's
    checkpoint), as a dict of numbers, or None."""
    found = None
    with open(os.path.join(directory, "performance.csv")) as fh:
        header = fh.readline().strip().split(",")
        for line in fh:
            values = line.strip().split(",")
            if len(values) == len(header) and int(values[1]) == step:
                found = dict(zip(header, map(float, values)))
    return found


class Run:
    """One output directory of `sempp run`, started and restarted as processes, watched through
    its checkpoint: each new checkpoint is read at once (it is replaced atomically), with the
    memory sempp recorded at that step."""

    def __init__(self, name, directory, clock_start):
        self.name, self.dir, self.t0 = name, directory, clock_start
        self.ckpt = os.path.join(directory, "checkpoint", "state.ckpt")
        self.proc, self.seen, self.samples, self.processes = None, None, [], 0
        self.log = open(os.path.join(os.path.dirname(directory), name + ".log"), "ab")

    def start(self, resume):
        scenario = os.path.join(SOURCE, "scenarios", "colony_2d.toml")
        args = [SEMPP, "run", scenario, "--out", self.dir, "--threads", "1", *OVERRIDES]
        args += ["--resume"] if resume else ["--force"]
        self.log.write(f"--- {' '.join(args)}\n".encode())
        self.log.flush()
        env = dict(os.environ, OMP_NUM_THREADS="1")
        self.proc = subprocess.Popen(args, stdout=self.log, stderr=self.log, env=env)
        self.processes += 1
        self.proc_start = time.monotonic()

    def has_checkpoint(self):
        return os.path.exists(self.ckpt)

    def poll(self):
        """The new checkpoint since the last call, as a dict, or None."""
        try:
            st = os.stat(self.ckpt)
        except FileNotFoundError:
            return None
        key = (st.st_ino, st.st_mtime_ns, st.st_size)
        if key == self.seen:
            return None
        with open(self.ckpt, "rb") as fh:
            data = fh.read()
        self.seen = key
        meta, state = parse_checkpoint(data)
        with open(os.path.join(self.dir, "observables.csv"), "rb") as fh:
            table = fh.read(meta["observables_bytes"]).decode().splitlines()
        row = dict(zip(table[0].split(","), table[-1].split(",")))
        info = {"wall": time.monotonic() - self.t0, "step": state_step(state), "time": float(row["time"]),
                "cells": int(float(row["cells"])), "elements": int(float(row["elements"])), "data": data}
        perf = performance_row(self.dir, info["step"])
        if perf is None:
            raise AssertionError(f"{self.name}: no row of performance.csv at the checkpoint's step {info['step']}")
        info.update(rss_kib=perf["resident_bytes"] / 1024.0, hwm_kib=perf["peak_resident_bytes"] / 1024.0,
                    list_kib=perf["neighbour_list_bytes"] / 1024.0, process=self.processes)
        self.samples.append({k: v for k, v in info.items() if k != "data"})
        return info

    def kill(self):
        self.last_cpu = cpu_seconds(self.proc.pid)
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait()

    def close(self):
        if self.proc and self.proc.poll() is None:
            self.kill()
        self.log.close()


def memory_figures(samples, fixed_kib, duration):
    """Medians of the per-element resident set over the warm-up window and the end of a run: net
    (less the fixed part and the neighbour lists; judged), with the lists, and the lists alone."""
    def window(lo, hi):
        rows = [s for s in samples if lo * duration <= s["wall"] <= hi * duration]
        if len(rows) < 3:
            return None
        def median(f):
            return statistics.median(f(s) * 1024.0 / s["elements"] for s in rows)
        return {"samples": len(rows),
                "elements": statistics.median(s["elements"] for s in rows),
                "net_bytes": median(lambda s: s["rss_kib"] - s["list_kib"] - fixed_kib),
                "with_lists_bytes": median(lambda s: s["rss_kib"] - fixed_kib),
                "list_bytes": median(lambda s: s["list_kib"]),
                "rss_bytes": median(lambda s: s["rss_kib"]),
                "rss_mib": statistics.median(s["rss_kib"] / 1024.0 for s in rows)}
    warm, end = window(*WARM_UP), window(END, 1.0)
    out = {"warm_up": warm, "end": end}
    if warm and end:
        out["growth"] = end["net_bytes"] / warm["net_bytes"] - 1.0
        out["growth_with_lists"] = end["with_lists_bytes"] / warm["with_lists_bytes"] - 1.0
        out["colony_grew"] = end["elements"] > warm["elements"]
    return out


def describe(name, m):
    if not (m["warm_up"] and m["end"]):
        return f"{name}: too few checkpoints for the memory windows"
    w, e = m["warm_up"], m["end"]
    def part(x):
        return (f"{x['net_bytes']:.0f} B/element net, {x['list_bytes']:.0f} B lists, {x['with_lists_bytes']:.0f} B "
                f"net with lists, {x['rss_bytes']:.0f} B raw ({x['rss_mib']:.1f} MiB, {x['elements']:.0f} elements, "
                f"{x['samples']} checkpoints)")
    return (f"{name}: warm-up {part(w)}; end {part(e)}: net {100 * m['growth']:+.1f} %, "
            f"with lists {100 * m['growth_with_lists']:+.1f} %")


class Soak(unittest.TestCase):
    def setUp(self):
        self.minutes = env_float("SEMPP_SOAK_MINUTES", 30.0)
        self.seed = int(env_float("SEMPP_SOAK_SEED", 1))
        mode = os.environ.get("SEMPP_SOAK_MEMORY", "") or ("judge" if self.minutes >= 5 else "report")
        self.assertIn(mode, ("judge", "report"), "SEMPP_SOAK_MEMORY")
        self.judge_memory = mode == "judge"
        base = os.environ.get("SEMPP_SOAK_DIR", "")
        if base:
            os.makedirs(base, exist_ok=True)
        self.tmp = tempfile.mkdtemp(prefix="sempp-soak-", dir=base or None)
        self.runs = []

    def tearDown(self):
        for r in self.runs:
            r.close()
        if getattr(self, "passed", False) and os.environ.get("SEMPP_SOAK_KEEP", "") != "1":
            shutil.rmtree(self.tmp, ignore_errors=True)
        else:
            print(f"runs kept in {self.tmp}")

    def say(self, text):
        print(text, flush=True)

    def test_killed_and_resumed_colony_matches_an_uninterrupted_run(self):
        budget = 60.0 * self.minutes
        rng = random.Random(self.seed)
        lifetimes, total = [], 0.0
        while total < budget:
            lifetimes.append(rng.uniform(*LIFETIME) * budget)
            total += lifetimes[-1]
        self.say(f"soak: {self.minutes:g} min, kill schedule (seed {self.seed}): process lifetimes "
                 + ", ".join(f"{t:.1f}" for t in lifetimes) + " s; runs in " + self.tmp)

        def cpu():  # user + system time of the finished child processes (the sempp runs)
            r = resource.getrusage(resource.RUSAGE_CHILDREN)
            return r.ru_utime + r.ru_stime

        # The killed run.
        cpu0 = cpu()
        t0 = time.monotonic()
        cut = Run("killed", os.path.join(self.tmp, "killed"), t0)
        self.runs.append(cut)
        deadline = t0 + budget
        kills, fresh_starts, final, first = [], 0, None, None
        last = None
        for k, life in enumerate(lifetimes + [float("inf")]):
            resume = cut.has_checkpoint()
            fresh_starts += 0 if resume else 1
            cut.start(resume)
            finishing = False
            while True:
                c = cut.poll()
                if c:
                    first = first or c
                    last = c
                    if finishing:
                        break
                now = time.monotonic()
                if cut.proc.poll() is not None:
                    self.fail(f"the killed run's process {cut.processes} exited by itself (status {cut.proc.returncode}); "
                              f"see {cut.log.name}")
                if now >= deadline and not finishing:
                    finishing = True  # stop after the next checkpoint
                if not finishing and now - cut.proc_start >= life:
                    break
                time.sleep(POLL)
            cut.kill()
            if finishing:
                break
            at = time.monotonic() - t0
            where = (f"last checkpoint t = {last['time']:g} s (step {last['step']}), {last['elements']} elements, "
                     f"{last['cells']} cells" if last else "before the first checkpoint")
            lived = time.monotonic() - cut.proc_start
            kills.append({"wall": at, "lifetime": life, "lived": lived, "cpu": cut.last_cpu,
                          "resumes_from": last and last["time"]})
            self.say(f"kill {len(kills):3d} at {at:7.1f} s ({lived:6.1f} s into process {cut.processes}, "
                     f"{cut.last_cpu or 0:6.1f} s of CPU): {where}")
        with open(cut.ckpt, "rb") as fh:
            final_bytes = fh.read()
        final_meta, final_state = parse_checkpoint(final_bytes)
        final_step = state_step(final_state)
        final = cut.poll() or last
        self.assertEqual(final["step"], final_step)
        killed_wall, killed_cpu = time.monotonic() - t0, cpu() - cpu0
        self.say(f"killed run: {killed_wall:.1f} s ({killed_cpu:.1f} s of CPU), {len(kills)} SIGKILLs, {cut.processes - fresh_starts} resumes, "
                 f"{fresh_starts} fresh start(s), stopped after its checkpoint at t = {final['time']:g} s "
                 f"(step {final_step}): {first['elements']} -> {final['elements']} elements, "
                 f"{first['cells']} -> {final['cells']} cells")

        # The uninterrupted run, to the same step.
        t1 = time.monotonic()
        ref = Run("uninterrupted", os.path.join(self.tmp, "uninterrupted"), t1)
        self.runs.append(ref)
        ref.start(False)
        reference = None
        while reference is None:
            c = ref.poll()
            if c and c["step"] == final_step:
                reference = c
            elif c and c["step"] > final_step:
                self.fail(f"missed the uninterrupted run's checkpoint at step {final_step} (saw {c['step']})")
            elif ref.proc.poll() is not None:
                self.fail(f"the uninterrupted run exited (status {ref.proc.returncode}); see {ref.log.name}")
            else:
                time.sleep(POLL)
        ref.kill()  # past the comparison point: its checkpoints up to here are an uninterrupted run's
        ref_wall, ref_cpu = time.monotonic() - t1, cpu() - cpu0 - killed_cpu
        self.say(f"uninterrupted run: {ref_wall:.1f} s ({ref_cpu:.1f} s of CPU) to step {final_step}")

        # Exact resume.
        def prefix(run, name, size):
            with open(os.path.join(run.dir, name), "rb") as fh:
                return fh.read(size)
        same = final_bytes == reference["data"]
        tables = {name: prefix(cut, name, final_meta[key]) == prefix(ref, name, final_meta[key])
                  for name, key in (("observables.csv", "observables_bytes"), ("cells.csv", "cells_bytes"))}
        frames = [f["file"] for f in final_meta["frames"]]
        bad_frames = [f for f in frames if prefix(cut, os.path.join("frames", f), None) != prefix(ref, os.path.join("frames", f), None)]
        if not same:
            a, b = final_bytes, reference["data"]
            at = next((i for i in range(min(len(a), len(b))) if a[i] != b[i]), min(len(a), len(b)))
            self.say(f"checkpoints differ: {len(a)} vs {len(b)} bytes, first difference at byte {at}")
        self.say(f"final state: checkpoint {len(final_bytes)} bytes {'identical' if same else 'DIFFERENT'}; "
                 + ", ".join(f"{n} {'identical' if ok else 'DIFFERENT'}" for n, ok in tables.items())
                 + f"; {len(frames) - len(bad_frames)} of {len(frames)} frames identical")

        # Memory per element.
        fixed = ref.samples[0]["rss_kib"] - ref.samples[0]["list_kib"]
        mem = {"killed": memory_figures(cut.samples, fixed, killed_wall),
               "uninterrupted": memory_figures(ref.samples, fixed, ref_wall)}
        self.say(f"memory: fixed part {fixed / 1024:.1f} MiB (uninterrupted run at t = {ref.samples[0]['time']:g} s, "
                 f"{ref.samples[0]['elements']} elements)")
        for name, m in mem.items():
            self.say("memory, " + describe(name, m))
        summary = {"minutes": self.minutes, "seed": self.seed, "lifetimes": lifetimes, "kills": kills,
                   "killed_wall_s": killed_wall, "uninterrupted_wall_s": ref_wall,
                   "killed_cpu_s": killed_cpu, "uninterrupted_cpu_s": ref_cpu, "processes": cut.processes,
                   "fresh_starts": fresh_starts, "final_step": final_step, "final_time": final["time"],
                   "elements": [first["elements"], final["elements"]], "cells": [first["cells"], final["cells"]],
                   "identical": {"checkpoint": same, **tables, "frames": not bad_frames}, "fixed_kib": fixed,
                   "memory": mem, "samples": {"killed": cut.samples, "uninterrupted": ref.samples}}
        with open(os.path.join(self.tmp, "soak.json"), "w") as fh:
            json.dump(summary, fh, indent=1)

        self.assertTrue(same, "the killed run's final checkpoint differs from the uninterrupted run's")
        for name, ok in tables.items():
            self.assertTrue(ok, f"{name} differs up to the final checkpoint")
        self.assertEqual(bad_frames, [], "frames differ")
        if not self.judge_memory:  # a short run (or a sanitizer build's) may end before the colony grows
            self.say("memory: reported, not judged (SEMPP_SOAK_MEMORY=report or under 5 minutes)")
            self.passed = True
            return
        self.assertGreater(final["elements"], first["elements"], "the colony did not grow")
        for name, m in mem.items():
            self.assertIsNotNone(m.get("growth"), f"{name}: too few checkpoints in the memory windows")
            self.assertTrue(m["colony_grew"], f"{name}: the colony did not grow after warm-up")
            self.assertLessEqual(m["growth"], TOLERANCE, f"{name}: memory per element grew after warm-up")
        self.say("verdict: pass")
        self.passed = True


if __name__ == "__main__":
    SEMPP, SOURCE = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0]], verbosity=2)

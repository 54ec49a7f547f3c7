#!/usr/bin/env python3
"""Numerical guards through `sempp check` and `sempp run` (docs/hardening.md): a huge
time step refused with its numbers, a large one warned, the step-displacement guard stopping a run
with a final frame, a NaN in a crafted checkpoint rejected, coincident fully polymerized elements
warned while growth insertions at a parent's position are not.

usage: test_guards.py SEMPP_BINARY SOURCE_DIR
"""
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib

SEMPP = None
SOURCE = None

ONE_CELL = ('[system]\ndimension = 2\n[cell_types.cell]\nelements = 20\n[[cells]]\ncenter = [0.0, 0.0]\n'
            '[[stages]]\nname = "relax"\nduration = DURATION\ndt = DT\n')


def sempp(*args, check=True):
    p = subprocess.run([SEMPP, *args], text=True, capture_output=True)
    if check and p.returncode != 0:
        raise AssertionError(f"sempp {' '.join(args)} failed ({p.returncode}):\n{p.stderr}")
    return p


def slurp(path, mode="r"):
    with open(path, mode) as fh:
        return fh.read()


def manifest(d):
    with open(os.path.join(d, "manifest.json")) as fh:
        return json.load(fh)


class Base(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sempp-guards-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def write(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as fh:
            fh.write(text)
        return path

    def one_cell(self, dt, duration):
        return self.write("cell.toml", ONE_CELL.replace("DURATION", repr(duration)).replace("DT", repr(dt)))

    def limits(self):
        """(close-packed estimate, isolated-pair limit) in s, as `sempp check` prints them."""
        out = sempp("check", self.one_cell(1e-3, 0.01)).stdout
        m = re.search(r"dt < (\S+) s for close-packed elements .* diverges above (\S+) s \(refused\)", out)
        self.assertIsNotNone(m, out)
        return float(m.group(1)), float(m.group(2))


class TimeStep(Base):
    def test_huge_time_step_is_refused_with_the_numbers(self):
        packed, pair = self.limits()
        f = self.one_cell(1.0, 10.0)
        for cmd in (["check", f], ["run", f, "--out", os.path.join(self.tmp, "never")]):
            p = sempp(*cmd, check=False)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("stages.relax.dt = 1 s is far above the stable time step", p.stderr)
            self.assertIn(f"diverges for dt > 2 / (k (1/eta_a + 1/eta_b)) = {pair!r} s", p.stderr)
            self.assertIn(f"close-packed elements is {packed!r} s", p.stderr)
            self.assertIn("k = |dF/dr|(r_eq) =", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "never")))

    def test_held_stage_is_not_judged(self):
        text = ONE_CELL.replace("DURATION", "0.01").replace("DT", "1e-3")
        text += '[[stages]]\nname = "wait"\nduration = 10.0\ndt = 1.0\nmechanics = false\n'
        d = os.path.join(self.tmp, "held")
        p = sempp("run", self.write("held.toml", text), "--out", d)
        self.assertNotIn("warning", p.stderr)
        self.assertEqual(manifest(d)["warnings"], [])

    def test_large_step_warns_then_the_step_guard_stops_with_a_final_frame(self):
        packed, pair = self.limits()
        dt = 0.8 * pair  # above the estimate, below the refusal
        self.assertGreater(dt, packed)
        f = self.one_cell(dt, 300 * dt)
        d = os.path.join(self.tmp, "run")
        p = sempp("run", f, "--out", d, check=False)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("warning: stages.relax.dt", p.stderr)
        self.assertIn("above the estimated stable time step", p.stderr)
        m = re.search(r"error: element (\d+) of cell 0 moved (\S+) m \((\S+) r_eq\) in step (\d+) .*"
                      r"system.max_step_displacement.*; final frame: (\S+)$", p.stderr.strip().splitlines()[-1])
        self.assertIsNotNone(m, p.stderr)
        self.assertGreater(float(m.group(3)), 0.5)  # the default limit, 0.5 r_eq
        frame = m.group(5)
        self.assertTrue(os.path.isfile(frame), frame)
        self.assertIn(b"<VTKFile", slurp(frame, "rb")[:200])
        self.assertIn(os.path.basename(frame), slurp(os.path.join(d, "frames", "trajectory.pvd")))
        got = manifest(d)
        self.assertEqual(got["status"], "failed")
        self.assertIn("final frame", json.dumps(got))
        self.assertEqual(len(got["warnings"]), 1)
        # The same run without the guard goes on to the end: it is the guard that stopped it.
        free = os.path.join(self.tmp, "unguarded")
        sempp("run", f, "--out", free, "--set", "system.max_step_displacement=0")
        self.assertEqual(manifest(free)["status"], "finished")


def checkpoint_parts(data):
    """(version, metadata json, state bytes) of a checkpoint, after checking its CRC."""
    assert data[:8] == b"SEMPPCKP"
    assert zlib.crc32(data[:-4]) == struct.unpack("<I", data[-4:])[0]
    version = struct.unpack_from("<I", data, 8)[0]
    at = 12
    n = struct.unpack_from("<Q", data, at)[0]
    meta = data[at + 8:at + 8 + n]
    at += 8 + n
    n = struct.unpack_from("<Q", data, at)[0]
    state = data[at + 8:at + 8 + n]
    assert at + 8 + n == len(data) - 4
    return version, meta, state


def checkpoint_of(version, meta, state):
    body = b"SEMPPCKP" + struct.pack("<I", version) + struct.pack("<Q", len(meta)) + meta
    body += struct.pack("<Q", len(state)) + state
    return body + struct.pack("<I", zlib.crc32(body))


class CraftedCheckpoint(Base):
    # One element that nothing moves (no noise, no partner): its position is known to the bit.
    STILL = ('[system]\ndimension = 2\ntemperature = 0.0\n[cell_types.cell]\nelements = 20\n'
             '[[cells]]\ncenter = ["-9.5 um", "3 um"]\nshape = "element"\n'
             '[[stages]]\nname = "a"\nduration = 0.5\ndt = 1e-3\n[output]\ncheckpoint_interval = 0.1\n')

    def test_nan_position_in_a_checkpoint_with_a_valid_checksum_is_rejected(self):
        f = self.write("still.toml", self.STILL)
        d = os.path.join(self.tmp, "run")
        sempp("run", f, "--out", d)
        ckpt = os.path.join(d, "checkpoint", "state.ckpt")
        with open(ckpt, "rb") as fh:
            data = fh.read()
        version, meta, state = checkpoint_parts(data)
        position = struct.pack("<dd", -9.5e-6, 3e-6)
        self.assertEqual(state.count(position), 1)
        poisoned = state.replace(position, struct.pack("<dd", float("nan"), 3e-6))
        with open(ckpt, "wb") as fh:
            fh.write(checkpoint_of(version, meta, poisoned))
        # As the start of another run ([initial] checkpoint) and as a run to resume.
        other = self.write("other.toml", self.STILL.split("[[cells]]")[0] + f'[initial]\ncheckpoint = "{ckpt}"\n'
                           '[[stages]]\nname = "b"\nduration = 0.1\ndt = 1e-3\n')
        for args in (["run", other, "--out", os.path.join(self.tmp, "never")],
                     ["run", f, "--out", d, "--resume"]):
            p = sempp(*args, check=False)
            self.assertNotEqual(p.returncode, 0, p.stderr)
            self.assertIn("simulation state: element 0 (slot 0, cell 0): non-finite position", p.stderr)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "never")))
        # Unpoisoned, the same bytes load: the rejection is the guard's, not the crafting's.
        with open(ckpt, "wb") as fh:
            fh.write(checkpoint_of(version, meta, state))
        sempp("run", other, "--out", os.path.join(self.tmp, "fine"))

    def test_newer_format_version_is_rejected_by_number(self):
        d = os.path.join(self.tmp, "run")
        f = self.write("still.toml", self.STILL)
        sempp("run", f, "--out", d)
        ckpt = os.path.join(d, "checkpoint", "state.ckpt")
        with open(ckpt, "rb") as fh:
            version, meta, state = checkpoint_parts(fh.read())
        with open(ckpt, "wb") as fh:
            fh.write(checkpoint_of(version + 1, meta, state))
        p = sempp("run", f, "--out", d, "--resume", check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn(f"format version {version + 1}, this sempp reads version {version}", p.stderr)


class Coincident(Base):
    TWO = ('[system]\ndimension = 2\ntemperature = 0.0\n[cell_types.cell]\nelements = 20\n'
           '[[cells]]\ncenter = [0.0, 0.0]\nshape = "element"\n[[cells]]\ncenter = [0.0, 0.0]\nshape = "element"\n'
           '[[stages]]\nname = "a"\nduration = 0.01\ndt = 1e-3\n')

    def test_two_fully_polymerized_elements_at_one_position_are_warned(self):
        f = self.write("two.toml", self.TWO)
        expected = ("warning: 1 pair(s) of fully polymerized elements share a position in the initial state, "
                    "e.g. element 0 of cell 0 and element 1 of cell 1 at (0, 0, 0) m")
        self.assertIn(expected, sempp("check", f).stderr)
        d = os.path.join(self.tmp, "run")
        self.assertIn(expected, sempp("run", f, "--out", d).stderr)
        self.assertEqual(len(manifest(d)["warnings"]), 1)

    def test_growth_insertions_at_the_parents_position_are_not_warned(self):
        quick = os.path.join(SOURCE, "scenarios", "quickstart.toml")
        d = os.path.join(self.tmp, "grown")
        # Growth inserts copies at their parents' exact positions all through the grow stage.
        p = sempp("run", quick, "--out", d, "--set", "stages.grow.duration=1.5", "--set", "stages.adhere.duration=0.1",
                  "--set", "output.checkpoint_interval=0.4")
        self.assertEqual(p.stderr, "")
        self.assertEqual(manifest(d)["warnings"], [])
        # Its checkpoint, taken mid-growth, starts another run: the completed ramps are not warned either.
        text = slurp(quick).split("[[cells]]")[0]
        text += (f'[initial]\ncheckpoint = "{d}/checkpoint/state.ckpt"\n'
                 '[[stages]]\nname = "more"\nduration = 0.1\ndt = 1e-3\n')
        p = sempp("run", self.write("more.toml", text), "--out", os.path.join(self.tmp, "more"))
        self.assertNotIn("warning", p.stderr)


if __name__ == "__main__":
    SEMPP, SOURCE = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0]], verbosity=2)

#!/usr/bin/env python3
"""Command-line contract of `sempp --version`, `sempp params` and `sempp forces` (issue: Engine core).

usage: test_cli_physics.py SEMPP_BINARY REFERENCE_DIR
"""
import csv
import json
import math
import subprocess
import sys
import unittest

SEMPP = None
REFERENCE = None


def run(*args):
    return subprocess.run([SEMPP, *args], text=True, capture_output=True)


class Version(unittest.TestCase):
    def test_version(self):
        p = run("--version")
        self.assertEqual(p.returncode, 0)
        self.assertRegex(p.stdout.strip(), r"^sempp \d+\.\d+\.\d+$")


class Params(unittest.TestCase):
    ARGS = ["params", "--dim", "3", "--radius", "10e-6", "--elements", "1000", "--stiffness", "5e-3",
            "--viscosity", "5e-3"]

    def test_json_has_exactly_the_four_keys(self):
        p = run(*self.ARGS, "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        values = json.loads(p.stdout)
        self.assertEqual(set(values), {"r_eq", "eta", "kappa", "u0"})
        # Eq. 6 computed here independently.
        r_eq = 2 * 10e-6 * (math.pi / (3 * math.sqrt(2)) / 1000) ** (1 / 3)
        kappa = 5e-3 * 1000 ** (-1 / 3) * (1 - 0.75 * 1000 ** (-1 / 3))
        self.assertAlmostEqual(values["r_eq"] / r_eq, 1, places=12)
        self.assertAlmostEqual(values["eta"] / 5e-6, 1, places=12)
        self.assertAlmostEqual(values["kappa"] / kappa, 1, places=12)
        self.assertAlmostEqual(values["u0"] / (kappa * r_eq**2 / 8 / 4), 1, places=12)

    def test_text_output_names_units(self):
        p = run(*self.ARGS)
        self.assertEqual(p.returncode, 0)
        for line in ("r_eq", "eta", "kappa", "u0"):
            self.assertIn(line, p.stdout)
        self.assertIn(" J", p.stdout)

    def test_rho_and_lambda(self):
        p = run(*self.ARGS, "--rho", "3", "--lambda", "0.5", "--json")
        v = json.loads(p.stdout)
        kappa = 5e-3 * 0.1 * (1 - 0.05)
        self.assertAlmostEqual(v["u0"] / (kappa * v["r_eq"] ** 2 / 72), 1, places=12)

    def test_bad_input_one_line_error_nonzero_exit(self):
        cases = {
            ("--elements", "0"): "elements must be >= 1",
            ("--radius", "-1"): "radius must be > 0",
            ("--stiffness", "-5"): "stiffness must be > 0",
            ("--viscosity", "0"): "viscosity must be > 0",
            ("--rho", "0"): "rho must be > 0",
            ("--dim", "4"): "dimension must be 2 or 3",
        }
        for (key, value), message in cases.items():
            args = list(self.ARGS)
            if key in args:
                args[args.index(key) + 1] = value
            else:
                args += [key, value]
            p = run(*args)
            self.assertNotEqual(p.returncode, 0, key)
            self.assertIn(message, p.stderr, key)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)


class Forces(unittest.TestCase):
    def table(self, *args):
        p = run("forces", *args)
        self.assertEqual(p.returncode, 0, p.stderr)
        rows = list(csv.reader(p.stdout.splitlines()))
        self.assertEqual(rows[0], ["r", "force"])
        return [(float(r), float(f)) for r, f in rows[1:]]

    def reference(self, law, alpha, rho, phi):
        out = {}
        with open(f"{REFERENCE}/reference_forces.csv") as fh:
            for row in csv.DictReader(fh):
                if (row["law"], float(row["alpha"]), float(row["rho"]), float(row["phi"])) == (law, alpha, rho, phi) \
                        and float(row["u0"]) == 1 and float(row["req"]) == 1:
                    out[float(row["r"])] = float(row["force"])
        self.assertTrue(out, (law, alpha, rho, phi))
        return out

    def check(self, args, law, alpha, rho, phi):
        ref = self.reference(law, alpha, rho, phi)
        rows = self.table(*args, "--from", "0", "--to", "3", "--points", "61")
        self.assertEqual(len(rows), 61)
        for r, f in rows:
            key = round(r, 10)
            if key in ref:
                self.assertLessEqual(abs(f - ref[key]), 1e-11 * (abs(ref[key]) + 10), (args, r))

    def test_laws_match_reference(self):
        self.check(["--law", "m", "--alpha", "4"], "m", 4, 2, 1)
        self.check(["--law", "m", "--alpha", "1", "--rho", "3"], "m", 1, 3, 1)
        self.check(["--law", "p1", "--phi", "0.5"], "p1", 2, 2, 0.5)
        self.check(["--law", "p2", "--phi", "0.9"], "p2", 2, 2, 0.9)
        self.check(["--law", "nucleus", "--phi", "0.7", "--rnuc", "2.5", "--rmin", "0.5"], "nucleus", 2, 2, 0.7)

    def test_defaults_and_sign(self):
        rows = self.table()
        self.assertEqual(rows[0][0], 0.0)
        self.assertAlmostEqual(rows[-1][0], 2.5)
        self.assertGreater(dict(rows)[0.5], 0)  # repulsive inside r_eq
        self.assertLess(dict(rows)[1.5], 0)

    def test_bad_input(self):
        cases = {
            ("--alpha", "15"): "alpha must be in (0, 2 e^rho)",
            ("--alpha", "0"): "alpha must be in (0, 2 e^rho)",
            ("--rho", "-1"): "rho must be > 0",
            ("--law", "p1", "--phi", "-0.1"): "phi must be >= 0",
            ("--law", "nucleus", "--rmin", "1.5"): "rmin must be in (0, r_eq)",
            ("--law", "m", "--phi", "0.5"): "phi applies to the laws p1, p2 and nucleus",
        }
        for args, message in cases.items():
            p = run("forces", *args)
            self.assertNotEqual(p.returncode, 0, args)
            self.assertIn(message, p.stderr, args)


if __name__ == "__main__":
    SEMPP, REFERENCE = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0]], verbosity=2)

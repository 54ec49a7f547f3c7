#!/usr/bin/env python3
"""Figure scripts: each writes its PNG and the CSV of the series it plotted; the CSV must equal the
run's own output (`sempp forces` tables, observables.csv, cells.csv).

usage: test_figures.py SEMPP_BINARY SOURCE_DIR
"""
import csv
import io
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import unittest

SEMPP = SOURCE = None
PYTHON = sys.executable


def read_csv(path):
    with open(path) as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def is_png(path):
    with open(path, "rb") as fh:
        return fh.read(8) == b"\x89PNG\r\n\x1a\n" and os.path.getsize(path) > 5000


class ForceCurves(unittest.TestCase):
    def test_figures_3_5_8_plot_exactly_the_force_tables(self):
        out = tempfile.mkdtemp()
        try:
            subprocess.run([PYTHON, os.path.join(SOURCE, "tools", "figures", "force_curves.py"), "--sempp", SEMPP,
                            "--out", out], check=True, capture_output=True)
            cases = {
                "fig3_alpha": {f"alpha={a}": ["--law", "m", "--alpha", str(a), "--from", "0", "--to", "2.5",
                                              "--points", "251"] for a in range(1, 7)},
                "fig5_phi": {f"{law} phi={p}": ["--law", law, "--phi", p, "--from", "0", "--to", "2.5", "--points", "251"]
                             for law in ("p1", "p2") for p in ("1", "0.5", "0.1")},
                "fig8_nucleus": {f"nucleus phi={p}": ["--law", "nucleus", "--phi", p, "--rnuc", "2.5", "--rmin", "0.5",
                                                      "--from", "0", "--to", "4", "--points", "401"]
                                 for p in ("1", "0.7", "0.4")},
            }
            for name, curves in cases.items():
                self.assertTrue(is_png(os.path.join(out, name + ".png")), name)
                header, rows = read_csv(os.path.join(out, name + ".csv"))
                for curve, args in curves.items():
                    table = subprocess.run([SEMPP, "forces", *args], check=True, text=True, capture_output=True).stdout
                    expected = [line.split(",")[1] for line in table.strip().splitlines()[1:]]
                    k = header.index(curve)
                    self.assertEqual([r[k] for r in rows], expected, f"{name}: {curve}")
        finally:
            shutil.rmtree(out, ignore_errors=True)


class Plot(unittest.TestCase):
    SHORT = ["--set", "stages.grow.duration=1", "--set", "stages.adhere.duration=0.5",
             "--set", "output.observable_interval=0.1"]

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.runs = []
        for seed in (1, 2, 3):
            d = os.path.join(cls.tmp, f"run{seed}")
            subprocess.run([SEMPP, "run", os.path.join(SOURCE, "scenarios", "quickstart.toml"), "--out", d,
                            "--seed", str(seed), *cls.SHORT], check=True, capture_output=True)
            cls.runs.append(d)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def plot(self, *args):
        p = subprocess.run([PYTHON, os.path.join(SOURCE, "tools", "plot.py"), *args], text=True, capture_output=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        return p.stdout.strip()

    def test_one_run_plots_its_observables(self):
        png = self.plot(self.runs[0], "--y", "elements,mean_rg")
        self.assertTrue(is_png(png))
        header, rows = read_csv(os.path.splitext(png)[0] + ".csv")
        oh, orows = read_csv(os.path.join(self.runs[0], "observables.csv"))
        self.assertEqual(header, ["time", "elements", "mean_rg"])
        for name in header:
            self.assertEqual([float(r[header.index(name)]) for r in rows], [float(r[oh.index(name)]) for r in orows])

    def test_ensemble_mean_and_standard_deviation(self):
        png = self.plot(*self.runs, "--y", "mean_rg", "--out", os.path.join(self.tmp, "ensemble.png"))
        self.assertTrue(is_png(png))
        header, rows = read_csv(os.path.join(self.tmp, "ensemble.csv"))
        self.assertEqual(header, ["time", "mean_rg_mean", "mean_rg_sd"])
        per_run = []
        for r in self.runs:
            oh, orows = read_csv(os.path.join(r, "observables.csv"))
            per_run.append([float(x[oh.index("mean_rg")]) for x in orows])
        for i, row in enumerate(rows):
            values = [run[i] for run in per_run]
            self.assertAlmostEqual(float(row[1]), statistics.mean(values), delta=1e-12 * abs(statistics.mean(values)) + 1e-30)
            self.assertAlmostEqual(float(row[2]), statistics.stdev(values), delta=1e-9 * statistics.mean(values))
        self.assertGreater(max(float(r[2]) for r in rows), 0.0)  # the seeds differ

    def test_cells_column_one_line_per_cell(self):
        png = self.plot(self.runs[0], "--cells", "rg")
        self.assertTrue(is_png(png))
        header, rows = read_csv(os.path.splitext(png)[0] + ".csv")
        ch, crows = read_csv(os.path.join(self.runs[0], "cells.csv"))
        self.assertEqual(header, ["time", "cell", "rg"])
        self.assertEqual([[float(v) for v in r] for r in rows],
                         [[float(r[ch.index(c)]) for c in header] for r in crows])

    def test_bad_column_is_named(self):
        p = subprocess.run([PYTHON, os.path.join(SOURCE, "tools", "plot.py"), self.runs[0], "--y", "nope"],
                           text=True, capture_output=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn('no column "nope"', p.stderr)


class RenderCase(unittest.TestCase):
    """`sempp render` on the run a subclass's setUpClass writes to cls.run_dir (in cls.tmp)."""
    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def render(self, *args, ok=True):
        p = subprocess.run([SEMPP, "render", self.run_dir, *args], text=True, capture_output=True)
        self.assertEqual(p.returncode == 0, ok, p.stderr)
        return p


class Render(RenderCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.run_dir = os.path.join(cls.tmp, "run")
        subprocess.run([SEMPP, "run", os.path.join(SOURCE, "scenarios", "quickstart.toml"), "--out", cls.run_dir,
                        *Plot.SHORT, "--set", "output.frame_interval=0.5"], check=True, capture_output=True)


    def png_size(self, path):
        with open(path, "rb") as fh:
            head = fh.read(24)
        return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")

    def test_one_frame_of_the_requested_size(self):
        out = os.path.join(self.tmp, "one.png")
        self.render("--frame", "0", "--size", "320x240", "--out", out)
        self.assertTrue(os.path.exists(out))
        self.assertEqual(self.png_size(out), (320, 240))
        self.render("--color", "phi", "--out", out)  # the last frame by default
        self.assertEqual(self.png_size(out), (1024, 1024))

    def test_all_frames_numbered(self):
        d = os.path.join(self.tmp, "all")
        p = self.render("--all", "--size", "200x200", "--out", d)
        frames = sorted(f for f in os.listdir(d) if f.endswith(".png"))
        self.assertEqual(frames, [f"frame_{k:06d}.png" for k in range(4)])  # t = 0, 0.5, 1, 1.5
        self.assertIn("4 frames", p.stdout)
        if shutil.which("ffmpeg"):
            self.assertTrue(os.path.getsize(os.path.join(d, "movie.mp4")) > 0)

    def test_bad_requests_are_explained(self):
        self.assertIn("needs the polarity process", self.render("--color", "polarity", ok=False).stderr)
        self.assertIn("--size expects WIDTHxHEIGHT", self.render("--size", "big", ok=False).stderr)
        self.assertIn("--frame must be in [0, 3]", self.render("--frame", "9", ok=False).stderr)
        p = subprocess.run([SEMPP, "render", self.tmp], text=True, capture_output=True)
        self.assertIn("holds no frames", p.stderr)
        # Sections cut 3D frames only: refused on this 2D run, under both names.
        self.assertIn("--section cuts 3D frames; this run is 2D", self.render("--section", "z=0", ok=False).stderr)
        self.assertIn("--slab cuts 3D frames; this run is 2D", self.render("--slab", "-1e-6,1e-6", ok=False).stderr)


class Render3D(RenderCase):
    """`sempp render` on a short migration_3d run (a substrate wall, polarity): views, formats,
    sections, the movie message."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.run_dir = os.path.join(cls.tmp, "run")
        subprocess.run([SEMPP, "run", os.path.join(SOURCE, "scenarios", "migration_3d.toml"), "--out", cls.run_dir,
                        "--set", "stages.spread.duration=0.4", "--set", "stages.migrate.duration=0.2",
                        "--set", "output.frame_interval=0.2"], check=True, capture_output=True)


    def test_views_and_formats(self):
        for view in ("top", "bottom", "front", "back", "left", "right", "iso"):
            out = os.path.join(self.tmp, view + ".png")
            self.render("--view", view, "--size", "200x160", "--out", out)
            self.assertTrue(is_png(out), view)
        out = os.path.join(self.tmp, "camera.png")
        self.render("--azimuth", "30", "--elevation", "10", "--perspective", "--zoom", "1.5", "--center", "0,0,-5e-6",
                    "--color", "polarity", "--out", out)
        self.assertTrue(is_png(out))
        for fmt, head in (("pdf", b"%PDF"), ("svg", b"<?xml")):
            out = os.path.join(self.tmp, "frame." + fmt)
            self.render("--section", "y=0:4e-6", "--out", out)  # the format from the extension
            with open(out, "rb") as fh:
                self.assertEqual(fh.read(len(head)), head, fmt)

    def test_all_frames_and_the_movie_message(self):
        d = os.path.join(self.tmp, "all")
        p = self.render("--all", "--size", "120x120", "--view", "front", "--out", d)
        self.assertEqual(sorted(f for f in os.listdir(d) if f.endswith(".png")),
                         [f"frame_{k:06d}.png" for k in range(4)])
        if shutil.which("ffmpeg"):
            self.assertTrue(os.path.getsize(os.path.join(d, "movie.mp4")) > 0)
        else:
            self.assertIn("apt install ffmpeg", p.stderr)

    def test_bad_requests_are_explained(self):
        self.assertIn("--section expects AXIS=VALUE", self.render("--section", "w=1", ok=False).stderr)
        self.assertIn("--center expects X,Y,Z", self.render("--center", "1,2", ok=False).stderr)
        self.assertIn("needs the cell-cycle process", self.render("--color", "phase", ok=False).stderr)
        self.assertIn("--slab is the old name of --section",
                      self.render("--slab", "0,1e-6", "--section", "z=0", ok=False).stderr)



class RemodelingFigures(unittest.TestCase):
    """Figs. 12-14: the CSV beside each PNG holds the run's own cells.csv and observables.csv values."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        for name, short in (("migration_2d", ["stages.relax.duration=1", "stages.migrate.duration=5"]),
                            ("circling_a", ["stages.adhere.duration=1", "stages.migrate.duration=3"]),
                            ("circling_b", ["stages.adhere.duration=1", "stages.migrate.duration=3"]),
                            ("circling_c", ["stages.adhere.duration=1", "stages.migrate.duration=3"])):
            sets = [x for s in short for x in ("--set", s)]
            subprocess.run([SEMPP, "run", os.path.join(SOURCE, "scenarios", name + ".toml"), "--out",
                            os.path.join(cls.tmp, name), *sets], check=True, capture_output=True)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def figure(self, *args):
        p = subprocess.run([PYTHON, os.path.join(SOURCE, "tools", "figures", "remodeling.py"), *args], text=True,
                           capture_output=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        png = p.stdout.strip()
        self.assertTrue(is_png(png), png)
        return read_csv(os.path.splitext(png)[0] + ".csv")

    def test_migration_figure_plots_the_cells_table(self):
        run = os.path.join(self.tmp, "migration_2d")
        header, rows = self.figure("migration", run)
        _, cells = read_csv(os.path.join(run, "cells.csv"))
        ch = read_csv(os.path.join(run, "cells.csv"))[0]
        migrate = [r for r in cells if float(r[ch.index("time")]) >= 1.0]  # the migration stage, from t = 1 s
        self.assertEqual(len(rows), len(migrate))
        for got, want in zip(rows, migrate):
            self.assertAlmostEqual(float(got[header.index("net_um")]), float(want[ch.index("net_displacement")]) * 1e6)
            self.assertAlmostEqual(float(got[header.index("predicted_um")]),
                                   float(want[ch.index("predicted_displacement")]) * 1e6)
        self.assertGreater(float(rows[-1][header.index("net_um")]), 0.0)

    def test_circling_figure_plots_the_pair_observables(self):
        runs = [os.path.join(self.tmp, f"circling_{v}") for v in "abc"]
        header, rows = self.figure("circling", *runs, "--out", os.path.join(self.tmp, "fig14.png"))
        for v, run in zip("abc", runs):
            oh, obs = read_csv(os.path.join(run, "observables.csv"))
            migrate = [r for r in obs if float(r[oh.index("time")]) >= 1.0]
            got = [r[header.index(f"{v}_distance_um")] for r in rows if r[header.index(f"{v}_distance_um")] != ""]
            self.assertEqual(len(got), len(migrate), v)
            for g, w in zip(got, migrate):
                self.assertAlmostEqual(float(g), float(w[oh.index("pair_distance")]) * 1e6, msg=v)


class ColonyFigure(unittest.TestCase):
    def test_colony_figure_plots_the_observables_and_a_branching_expectation(self):
        tmp = tempfile.mkdtemp()
        try:
            run = os.path.join(tmp, "colony")
            sets = ["cell_types.cell.elements=40", "stages.nucleus.duration=2", "stages.proliferate.duration=40",
                    "processes.cell_cycle.mean=[2.0, 6.0, 3.0, 1.0]", "processes.cell_cycle.sd=[0.5, 0.5, 0.3, 0.1]"]
            subprocess.run([SEMPP, "run", os.path.join(SOURCE, "scenarios", "colony_2d.toml"), "--out", run,
                            *[x for s in sets for x in ("--set", s)]], check=True, capture_output=True)
            p = subprocess.run([PYTHON, os.path.join(SOURCE, "tools", "figures", "colony.py"), run, "--runs", "300"],
                               text=True, capture_output=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            png = p.stdout.strip()
            self.assertTrue(is_png(png), png)
            header, rows = read_csv(os.path.splitext(png)[0] + ".csv")
            oh, obs = read_csv(os.path.join(run, "observables.csv"))
            cycle = [r for r in obs if float(r[oh.index("time")]) >= 2.0]
            self.assertEqual([float(r[header.index("cells")]) for r in rows],
                             [float(r[oh.index("cells")]) for r in cycle])
            self.assertGreater(float(rows[-1][header.index("cells")]), 2.0)  # it divided
            expected = [float(r[header.index("expected_cells")]) for r in rows]
            self.assertEqual(expected[0], 1.0)
            self.assertTrue(all(b >= a for a, b in zip(expected, expected[1:])))  # the expectation only grows
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_creep_figure_reads_the_summary_and_fits_the_power_law(self):
        # A synthetic summary: unloaded 1 s, loaded 7 s with strain = J0 sigma t^0.24, then 4 s of
        # recovery to 40 % of the end-of-load strain; rows every 0.01 s.
        tmp = tempfile.mkdtemp()
        try:
            path = os.path.join(tmp, "summary.csv")
            with open(path, "w", newline="") as fh:
                w = csv.writer(fh)
                w.writerow(["processes.creep.stress", "replicas", "time", "strain_mean", "strain_sd",
                            "stress_mean", "stress_sd", "ruptured_mean", "ruptured_sd"])  # as sempp ensemble writes it
                for sigma in ("6.59", "15"):
                    sg = float(sigma)
                    for k in range(1201):
                        t = 0.01 * k
                        if t <= 1.0:
                            strain, stress = float("nan"), 0.0
                        elif t <= 8.0 + 1e-9:
                            strain, stress = 1e-3 * sg * (t - 1.0) ** 0.24, sg
                        else:
                            strain, stress = 0.4 * 1e-3 * sg * 7.0 ** 0.24, 0.0
                        w.writerow([sigma, 1, t, strain, 0, stress, 0, 0, 0])
            png = os.path.join(tmp, "creep.png")
            p = subprocess.run([PYTHON, os.path.join(SOURCE, "tools", "figures", "creep.py"), png,
                                "processes.creep.stress", path + "=synthetic"], text=True, capture_output=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertTrue(is_png(png), png)
            table = [line.split("|")[1:-1] for line in p.stdout.splitlines() if line.startswith("| synthetic")]
            self.assertEqual(len(table), 2)
            for cells, sigma in zip(table, (6.59, 15.0)):
                self.assertAlmostEqual(float(cells[3]), 1e-3 * sigma * 7.0 ** 0.24, places=4)  # end of load
                self.assertAlmostEqual(float(cells[4]), 1e-3 * 7.0 ** 0.24, places=3)          # compliance
                self.assertAlmostEqual(float(cells[5]), 0.4, places=3)                         # residual
                self.assertAlmostEqual(float(cells[6]), 0.24, places=3)                        # exponent t < 1 s
                self.assertAlmostEqual(float(cells[7]), 0.24, places=3)                        # exponent t > 1 s
                self.assertEqual(cells[9].strip(), "creep")
            header, rows = read_csv(os.path.splitext(png)[0] + ".csv")
            self.assertIn("synthetic_15_strain", header)
            self.assertEqual(float(rows[0][header.index("synthetic_15_time")]), 0.0)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    SEMPP, SOURCE = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0]], verbosity=2)

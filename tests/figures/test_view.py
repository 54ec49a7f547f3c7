#!/usr/bin/env python3
"""`sempp view` end to end: the page of a short migration_3d run, opened in headless Chromium
(software WebGL: SwiftShader) by a `#frame=K` URL and screenshotted; the pixels are checked against
the frames' own positions (read with VTK): every element centre is drawn, nothing far from the
elements is, two frames give two pictures, a section removes what lies beyond it. And the command's
options and messages (--every, --frames, the size line, a missing libjs-three).

Chromium (Debian `chromium`, scripts/install-deps) is required: without it the test fails, unless
SEMPP_SKIP_BROWSER_TESTS=1 is set, and then its browser checks are skipped, saying so.

usage: test_view.py SEMPP_BINARY SOURCE_DIR
"""
import base64
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
import zlib

import numpy as np
from PIL import Image
import vtk
from vtk.util.numpy_support import vtk_to_numpy

SEMPP = SOURCE = None
SIZE = (640, 480)  # browser window, CSS pixels = device pixels in headless Chromium
MARGIN = 1.05      # the page's camera fits the box's corners with this margin (view_template.html)


def chromium():
    for name in (os.environ.get("SEMPP_CHROMIUM"), "chromium", "chromium-browser"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def page_data(html_path):
    with open(html_path, encoding="utf-8") as fh:
        text = fh.read()
    m = re.search(r'<script type="application/json" id="data">(.*?)</script>', text, re.S)
    return json.loads(m.group(1))


def frame_radii(data, k):
    """The radii (um) of page frame k, from its block (for the largest sphere only)."""
    f = data["frames"][k]
    raw = zlib.decompress(base64.b64decode(f["data"]))
    for name, kind, offset, count in f["arrays"]:
        if name == "radius":
            return np.frombuffer(raw, dtype="<f4", count=count, offset=offset)
    raise AssertionError("no radius array")


def read_vtp(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    out = r.GetOutput()
    points = vtk_to_numpy(out.GetPoints().GetData()) * 1e6  # um
    kind = vtk_to_numpy(out.GetPointData().GetArray("kind"))
    return points, kind


def read_ids(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    data = r.GetOutput().GetPointData()
    return vtk_to_numpy(data.GetArray("id")), vtk_to_numpy(data.GetArray("cell"))


def frame_files(run_dir):
    with open(os.path.join(run_dir, "frames", "trajectory.pvd")) as fh:
        names = re.findall(r'file="([^"]+)"', fh.read())
    return [os.path.join(run_dir, "frames", n) for n in names]


TMP = RUN_DIR = PAGE = MADE = None


def setUpModule():
    """One short migration_3d run (a cell on a substrate wall; 5 frames, 0.2 s apart) and its page."""
    global TMP, RUN_DIR, PAGE, MADE
    TMP = tempfile.mkdtemp()
    RUN_DIR = os.path.join(TMP, "run")
    subprocess.run([SEMPP, "run", os.path.join(SOURCE, "scenarios", "migration_3d.toml"), "--out", RUN_DIR,
                    "--set", "stages.spread.duration=0.4", "--set", "stages.migrate.duration=0.4",
                    "--set", "output.frame_interval=0.2"], check=True, capture_output=True)
    PAGE = os.path.join(TMP, "run.html")
    MADE = subprocess.run([SEMPP, "view", RUN_DIR, "-o", PAGE], text=True, capture_output=True)


def tearDownModule():
    shutil.rmtree(TMP, ignore_errors=True)


class ViewCommand(unittest.TestCase):
    """The command alone (no browser)."""

    @classmethod
    def setUpClass(cls):
        cls.tmp, cls.run_dir, cls.page, cls.made = TMP, RUN_DIR, PAGE, MADE

    def view(self, *args, ok=True, env=None):
        p = subprocess.run([SEMPP, "view", self.run_dir, *args], text=True, capture_output=True, env=env)
        self.assertEqual(p.returncode == 0, ok, p.stderr)
        return p

    def test_page_holds_every_frame_and_says_its_size(self):
        self.assertEqual(self.made.returncode, 0, self.made.stderr)
        self.assertRegex(self.made.stdout, r"run\.html: \d+\.\d\d MB, 5 of 5 frames")
        data = page_data(self.page)
        self.assertEqual(data["dimension"], 3)
        self.assertEqual([f["index"] for f in data["frames"]], [0, 1, 2, 3, 4])
        self.assertEqual({c["name"] for c in data["colorings"]}, {"cell", "polarity", "phi"})
        self.assertEqual(len(data["walls"]), 1)  # the substrate
        with open(self.page, encoding="utf-8") as fh:
            self.assertIn("THREE.OrbitControls", fh.read())  # Debian's three.js and OrbitControls inlined

    def test_every_and_frames(self):
        out = os.path.join(self.tmp, "every.html")
        self.assertIn("3 of 5 frames", self.view("--every", "2", "-o", out).stdout)
        self.assertEqual([f["index"] for f in page_data(out)["frames"]], [0, 2, 4])
        self.view("--frames", "1:3", "--every", "2", "-o", out)
        self.assertEqual([f["index"] for f in page_data(out)["frames"]], [1, 3])
        self.view("--frames", "-1", "-o", out)
        self.assertEqual([f["index"] for f in page_data(out)["frames"]], [4])

    def test_bad_requests_are_explained(self):
        self.assertIn("--frames expects A:B", self.view("--frames", "3:1", ok=False).stderr)
        self.assertIn("--every must be a positive", self.view("--every", "0", ok=False).stderr)
        self.assertIn("needs the cell-cycle process", self.view("--color", "phase", ok=False).stderr)
        env = dict(os.environ, SEMPP_THREE_DIR=os.path.join(self.tmp, "nowhere"))
        self.assertIn("Install Debian's libjs-three", self.view(ok=False, env=env).stderr)


class ViewInBrowser(unittest.TestCase):
    """Screenshots of the page in headless Chromium, checked pixel by pixel."""

    @classmethod
    def setUpClass(cls):
        cls.browser = chromium()
        if not cls.browser:
            message = ("chromium is not installed: the browser test of sempp view needs it "
                       "(sudo apt install chromium, or scripts/install-deps)")
            if os.environ.get("SEMPP_SKIP_BROWSER_TESTS") == "1":
                raise unittest.SkipTest(message + "; skipped as SEMPP_SKIP_BROWSER_TESTS=1 allows")
            raise AssertionError(message + "; set SEMPP_SKIP_BROWSER_TESTS=1 to skip it")
        if MADE.returncode != 0:
            raise AssertionError("sempp view failed: " + MADE.stderr)
        cls.tmp, cls.run_dir, cls.page = TMP, RUN_DIR, PAGE
        cls.data = page_data(cls.page)
        cls.files = frame_files(cls.run_dir)
        cls.last = len(cls.data["frames"]) - 1

    def browse(self, fragment, mode="screenshot"):
        """Loads page#fragment; returns the screenshot (H x W x 3) or, mode "dom", the DOM."""
        png = os.path.join(self.tmp, "shot.png")
        if os.path.exists(png):
            os.remove(png)
        args = [self.browser, "--headless", "--no-sandbox", "--disable-gpu-sandbox", "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader", "--hide-scrollbars", "--no-first-run", "--disable-extensions",
                "--disable-dev-shm-usage",
                "--user-data-dir=" + os.path.join(self.tmp, "profile"), "--enable-logging=stderr",
                f"--window-size={SIZE[0]},{SIZE[1]}", "--virtual-time-budget=20000"]
        args += ["--dump-dom"] if mode == "dom" else ["--screenshot=" + png]
        p = subprocess.run(args + ["file://" + self.page + "#" + fragment], text=True, capture_output=True,
                           timeout=120)
        self.assertNotIn("Uncaught", p.stderr, "a script error in the page")
        if mode == "dom":
            return p.stdout
        self.assertTrue(os.path.exists(png), p.stderr[-2000:])
        return np.asarray(Image.open(png).convert("RGB")).astype(int)

    def projection(self, view, size=SIZE):
        """World (um) -> pixel of the page's camera for `view` (top: x right, y up; front: x right,
        z up) in a viewport of `size`; and the pixels per um."""
        lo, hi = np.array(self.data["box"]["lo"]), np.array(self.data["box"]["hi"])
        c = 0.5 * (lo + hi)
        u, v = (0, 1) if view == "top" else (0, 2)
        half = MARGIN * max(0.5 * (hi[v] - lo[v]), 0.5 * (hi[u] - lo[u]) * size[1] / size[0])
        s = size[1] / (2 * half)
        return lambda p: (size[0] / 2 + (p[:, u] - c[u]) * s, size[1] / 2 - (p[:, v] - c[v]) * s), s

    def expected(self, k, view, keep=None):
        """Run frame k seen by the page's camera: the element centres' pixels (x, y), the pixels
        near an element (within its sphere's radius + 2 px of its centre: where it may be drawn)
        and the core of the spheres (within radius - 2 px: where it must be)."""
        points, kind = read_vtp(self.files[self.data["frames"][k]["index"]])
        radii = frame_radii(self.data, k)  # um, in the frame's order
        if keep is not None:
            chosen = keep(points)
            points, radii = points[chosen], radii[chosen]
        project, s = self.projection(view)
        px, py = project(points)
        inside = (px >= 0) & (px < SIZE[0]) & (py >= 0) & (py < SIZE[1])
        self.assertTrue(inside.all(), "the camera frames every element")
        yy, xx = np.mgrid[0:SIZE[1], 0:SIZE[0]]
        near = np.zeros((SIZE[1], SIZE[0]), bool)
        core = np.zeros((SIZE[1], SIZE[0]), bool)
        for x, y, r in zip(px, py, radii * s):
            x0, x1 = int(max(0, x - r - 2)), int(min(SIZE[0], x + r + 3))
            y0, y1 = int(max(0, y - r - 2)), int(min(SIZE[1], y + r + 3))
            d2 = (xx[y0:y1, x0:x1] + 0.5 - x) ** 2 + (yy[y0:y1, x0:x1] + 0.5 - y) ** 2
            near[y0:y1, x0:x1] |= d2 <= (r + 2) ** 2
            core[y0:y1, x0:x1] |= d2 <= max(r - 2, 0) ** 2
        return px.astype(int), py.astype(int), near, core

    def check_frame(self, image, k, view, keep=None):
        """Run frame k drawn where its elements are, and nothing else (the background is white)."""
        px, py, near, core = self.expected(k, view, keep)
        drawn = (image < 235).any(axis=2)
        self.assertGreater(drawn[py, px].mean(), 0.99, f"frame {k}, {view}: element centres drawn")
        self.assertGreater(drawn[core].mean(), 0.995, f"frame {k}, {view}: the spheres' discs drawn")
        self.assertGreater((~near).mean(), 0.3, "a far region to check")
        self.assertLess((drawn & ~near).sum(), 20, f"frame {k}, {view}: pixels drawn far from every element")
        return drawn

    def test_page_loads_and_draws(self):
        image = self.browse("")  # the first frame, iso view, walls, the panel
        self.assertGreater((image < 235).any(axis=2).mean(), 0.02)

    def test_elements_where_the_frames_put_them(self):
        first = self.check_frame(self.browse("frame=0&view=top&walls=0&panel=0"), 0, "top")
        last = self.check_frame(self.browse(f"frame={self.last}&view=top&walls=0&panel=0"), self.last, "top")
        # Two frames, two pictures: each picture has pixels far from the other frame's elements.
        self.assertGreater((first != last).mean(), 0.005)
        self.assertGreater((first & ~self.expected(self.last, "top")[2]).sum(), 200, "frame 0 is not the last")
        self.assertGreater((last & ~self.expected(0, "top")[2]).sum(), 200, "the last frame is not frame 0")
        self.check_frame(self.browse(f"frame={self.last}&view=front&walls=0&panel=0"), self.last, "front")

    def test_hover_names_the_element_under_the_pointer(self):
        k = self.last
        path = self.files[self.data["frames"][k]["index"]]
        points, kind = read_vtp(path)
        ids, cells = read_ids(path)
        radii = frame_radii(self.data, k)
        fragment = f"frame={k}&view=top&walls=0&panel=0"
        # Without a screenshot the viewport is the window less the (headless) browser's bars.
        dom = self.browse(fragment, "dom")
        self.assertIn(f"frame {k} drawn", re.search(r"<title>(.*?)</title>", dom).group(1))
        self.assertIn('id="error" class="box"></div>', dom)  # no error shown
        size = tuple(int(v) for v in re.search(r'data-viewport="(\d+)x(\d+)"', dom).groups())
        project, s = self.projection("top", size)
        lo, hi = np.array(self.data["box"]["lo"]), np.array(self.data["box"]["hi"])
        c = 0.5 * (lo + hi)
        px, py = project(points)
        for i in (int(np.argmax(points[:, 2])), int(np.argmin(points[:, 0]))):  # the topmost, the leftmost
            x, y = int(round(px[i])), int(round(py[i]))
            wx, wy = c[0] + (x - size[0] / 2) / s, c[1] - (y - size[1] / 2) / s  # the pointer's ray, from +z
            d2 = (points[:, 0] - wx) ** 2 + (points[:, 1] - wy) ** 2
            top = np.where(d2 <= radii ** 2, points[:, 2] + np.sqrt(np.maximum(radii ** 2 - d2, 0)), -np.inf)
            j = int(np.argmax(top))
            dom = self.browse(fragment + f"&pick={x},{y}", mode="dom")
            hover = re.search(r'<div id="hover"[^>]*>(.*?)</div>', dom).group(1)
            self.assertIn(f"element {ids[j]} \u00b7 cell {cells[j]}", hover)

    def test_section_plane(self):
        lo, hi = self.data["box"]["lo"], self.data["box"]["hi"]
        cx = 0.5 * (lo[0] + hi[0])
        image = self.browse(f"frame=-1&view=top&walls=0&panel=0&section=x:{cx}:0")  # x <= cx kept
        self.check_frame(image, self.last, "top", keep=lambda p: p[:, 0] <= cx)


if __name__ == "__main__":
    SEMPP, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    unittest.main(argv=sys.argv[:1], verbosity=2)

#!/usr/bin/env python3
"""Figures 3, 5 and 8 of the paper: the SEM++ force laws, tabulated by `sempp forces`.

  tools/figures/force_curves.py [--sempp BUILD/sempp] [--out DIR]

fig3_alpha.png:   F_m for alpha = 1 ... 6 (rho = 2, u0 = 1), Eq. 8 with the corrected Eq. 9
fig5_phi.png:     F_p1 (left) and F_p2 (right) for phi = 1, 0.9, ..., 0.1, Eqs. 12 and 14
fig8_nucleus.png: F_nuc for phi = 1, 0.7, 0.4 (solid) and the SCE law F_p1 (dashed), Eq. 15
Each PNG comes with a CSV of the plotted series (r, then one column per curve).
"""
import argparse
import csv
import io
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from figure_io import save  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
R_RANGE = ["--from", "0", "--to", "2.5", "--points", "251"]


def table(sempp, *args):
    out = subprocess.run([sempp, "forces", *args], check=True, text=True, capture_output=True).stdout
    rows = list(csv.reader(io.StringIO(out)))[1:]
    return [float(r) for r, _ in rows], [float(f) for _, f in rows], [f for _, f in rows]



def colors(n):
    return [plt.cm.viridis(k / max(1, n - 1)) for k in range(n)]


def fig3(sempp, out):
    fig, ax = plt.subplots(figsize=(6, 4))
    columns = []
    for alpha, c in zip(range(1, 7), colors(6)):
        r, f, text = table(sempp, "--law", "m", "--alpha", str(alpha), *R_RANGE)
        columns = columns or [("r", [repr(x) for x in r])]
        columns.append((f"alpha={alpha}", text))
        ax.plot(r, f, color=c, label=f"alpha = {alpha}")
    ax.set_ylim(-40, 60)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("r / r_eq")
    ax.set_ylabel("F r_eq / u0 (positive: repulsive)")
    ax.set_title("Fig. 3: F_m for alpha = 1 ... 6 (rho = 2)")
    ax.legend(fontsize=8)
    save(os.path.join(out, "fig3_alpha.png"), fig, columns)


def fig5(sempp, out):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    columns = []
    phis = ["1", "0.9", "0.8", "0.7", "0.6", "0.5", "0.4", "0.3", "0.2", "0.1"]
    for ax, law, name in zip(axes, ("p1", "p2"), ("F_p1 (insertion, Eq. 12)", "F_p2 (removal, Eq. 14)")):
        for phi, c in zip(phis, colors(len(phis))[::-1]):
            r, f, text = table(sempp, "--law", law, "--phi", phi, *R_RANGE)
            columns = columns or [("r", [repr(x) for x in r])]
            columns.append((f"{law} phi={phi}", text))
            ax.plot(r, f, color=c, label=f"phi = {phi}")
        ax.axhline(0, color="k", lw=0.5)
        ax.set_title(name)
        ax.set_xlabel("r / r_eq")
        ax.set_ylim(-40, 60)
    axes[0].set_ylabel("F r_eq / u0")
    axes[1].legend(fontsize=7)
    save(os.path.join(out, "fig5_phi.png"), fig, columns)


def fig8(sempp, out):
    fig, ax = plt.subplots(figsize=(6, 4))
    nucleus = ["--rnuc", "2.5", "--rmin", "0.5", "--from", "0", "--to", "4", "--points", "401"]
    sce = ["--from", "0", "--to", "4", "--points", "401"]
    columns = []
    for phi, c in zip(("1", "0.7", "0.4"), colors(3)[::-1]):
        r, f, text = table(sempp, "--law", "nucleus", "--phi", phi, *nucleus)
        _, g, text_sce = table(sempp, "--law", "p1", "--phi", phi, *sce)
        columns = columns or [("r", [repr(x) for x in r])]
        columns += [(f"nucleus phi={phi}", text), (f"sce phi={phi}", text_sce)]
        ax.plot(r, f, color=c, label=f"nucleus, phi = {phi}")
        ax.plot(r, g, color=c, ls="--", lw=1, label=f"SCE, phi = {phi}")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_ylim(-40, 70)
    ax.set_xlabel("r / r_eq (R_nuc = 2.5 r_eq, r_min = 0.5 r_eq)")
    ax.set_ylabel("F r_eq / u0")
    ax.set_title("Fig. 8: nucleus force (solid) and SCE force (dashed)")
    ax.legend(fontsize=7)
    save(os.path.join(out, "fig8_nucleus.png"), fig, columns)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sempp", default=os.path.join(ROOT, "build", "release", "sempp"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "figures"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for make in (fig3, fig5, fig8):
        make(a.sempp, a.out)
    print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

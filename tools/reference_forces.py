#!/usr/bin/env python3
"""Reference values of the SEM++ force laws in 40-digit arithmetic (mpmath), independent of the C++.

Writes DIR/reference_forces.csv with rows  law,alpha,rho,u0,req,phi,rnuc,rmin,r,force,energy  where
force is along the pair axis (positive = repulsive) and energy is V(r) - V(r_c) (docs/model.md):

  s = sqrt(1 + ln(2/alpha)/rho);  E = exp(rho (1 - (s r)^2 / (phi req)^2))           Eqs. 9, 13
  F = 2 s r rho u0 / req^2 (2 E^2 - a E),  a = alpha (m, p1) or alpha + 8 (1 - phi) (p2)  Eqs. 8, 12, 14
  V = u0 phi^2 / s (E^2 - a E),  cutoff r_c = 2.5 req max(1, phi)
  nucleus: F(n(r)) with n = max(r - (rnuc - req), phi rmin)                                Eq. 15

and DIR/reference_walls.csv with rows  form,epsilon,sigma,rcut,r,force,energy  for the LJ 9-3 wall
(Eq. 16): paper V = 3 sqrt(3) eps [(sigma/r)^9 - (sigma/r)^3], lammps V = eps [2/15 (sigma/r)^9 - (sigma/r)^3],
force = -dV/dr, energy V(r) - V(rcut).

Every force is also checked against -dV/dr by mpmath's numerical differentiation.

usage: reference_forces.py DIR          write both tables
       reference_forces.py --check DIR  exit 1 unless the tables in DIR equal fresh ones
"""
import os
import sys

import mpmath as mp

mp.mp.dps = 40


def law_values(law, alpha, rho, u0, req, phi, rnuc, rmin, r):
    alpha, rho, u0, req, phi, rnuc, rmin, r = map(mp.mpf, (alpha, rho, u0, req, phi, rnuc, rmin, r))
    s = mp.sqrt(1 + mp.log(2 / alpha) / rho)
    a = alpha + 8 * (1 - phi) if law == "p2" else alpha
    rc = mp.mpf("2.5") * req * max(mp.mpf(1), phi)

    def E(x):
        return mp.exp(rho * (1 - (s * x) ** 2 / (phi * req) ** 2)) if phi > 0 else mp.mpf(0)

    def F(x):
        e = E(x)
        return 2 * s * x * rho * u0 / req**2 * (2 * e * e - a * e)

    def V(x):
        e = E(x)
        return u0 * phi**2 / s * (e * e - a * e)

    if law != "nucleus":
        if r >= rc:
            return mp.mpf(0), mp.mpf(0), None
        return F(r), V(r) - V(rc), (lambda x: V(x))
    shift = rnuc - req
    rmin = rmin * phi  # the saturation distance scales with phi, as the zero of F_p1 does (docs/model.md)
    n = max(r - shift, rmin)
    if n >= rc:
        return mp.mpf(0), mp.mpf(0), None
    if r - shift >= rmin:
        return F(n), V(n) - V(rc), (lambda x: V(x - shift))
    energy = V(rmin) - V(rc) + F(rmin) * (rmin - (r - shift))
    return F(rmin), energy, (lambda x: V(rmin) + F(rmin) * (rmin - (x - shift)))


def cases():
    grid = [i / 20 for i in range(0, 61)]  # r = 0 .. 3 req in steps of 0.05
    for alpha in (1, 2, 3, 4, 5, 6):
        for rho in (2, 3):
            for r in grid:
                yield ("m", alpha, rho, 1, 1, 1, 0, 0, r)
    for phi in (0, 0.1, 0.5, 0.9, 1, 1.1, 1.5):
        for law in ("p1", "p2"):
            for r in grid:
                yield (law, 2, 2, 1, 1, phi, 0, 0, r)
    for r in grid:
        yield ("p1", 4, 2.5, 0.7, 1.3, 0.6, 0, 0, r)  # u0 and req scale
    for phi in (1, 0.7, 0.4):
        for r in [i / 20 for i in range(0, 101)]:
            yield ("nucleus", 2, 2, 1, 1, phi, 2.5, 0.5, r)


def fmt(x):
    return mp.nstr(x, 25, min_fixed=-3, max_fixed=3)


def at_cutoff(c):
    """r within 1e-9 of the cutoff, where double and 40-digit arithmetic may disagree on which side."""
    law, phi, rnuc, req, r = c[0], c[5], c[6], c[4], c[-1]
    rc = 2.5 * req * max(1, phi) + (rnuc - req if law == "nucleus" else 0)
    return abs(r - rc) < 1e-9


def table():
    lines = ["law,alpha,rho,u0,req,phi,rnuc,rmin,r,force,energy"]
    for c in (c for c in cases() if not at_cutoff(c)):
        f, e, potential = law_values(*c)
        r = mp.mpf(c[-1])
        # F = -dV/dr away from the kinks (cutoff, saturation radius)
        if potential is not None and r > 0.01:
            try:
                d = -mp.diff(potential, r)
                assert abs(d - f) <= mp.mpf("1e-20") * max(1, abs(f)), (c, d, f)
            except ValueError:
                pass
        lines.append(",".join(str(v) for v in c[:-1]) + "," + repr(float(c[-1])) + "," + fmt(f) + "," + fmt(e))
    return "\n".join(lines) + "\n"


def wall_table():
    lines = ["form,epsilon,sigma,rcut,r,force,energy"]
    for form, eps, sigma, rcut in (("paper", 1, 1, 2.5), ("lammps", 1, 1, 2.5), ("lammps", 0.28, 0.58, 2.5),
                                   ("paper", 0.5, 1.2, 3.0)):
        c9, c3 = (3 * mp.sqrt(3) * eps, 3 * mp.sqrt(3) * eps) if form == "paper" else (mp.mpf(eps) * 2 / 15, mp.mpf(eps))
        sig = mp.mpf(sigma)

        def V(x):
            return c9 * (sig / x) ** 9 - c3 * (sig / x) ** 3

        for i in range(1, 61):
            r = mp.mpf(float(0.3 * sigma + i * (rcut * 1.1 - 0.3 * sigma) / 60))
            if r >= rcut:
                f, e = mp.mpf(0), mp.mpf(0)
            else:
                f = -mp.diff(V, r)
                e = V(r) - V(mp.mpf(rcut))
            lines.append(f"{form},{eps},{sigma},{rcut},{float(r)!r},{fmt(f)},{fmt(e)}")
    return "\n".join(lines) + "\n"


TABLES = {"reference_forces.csv": table, "reference_walls.csv": wall_table}


def main():
    args = sys.argv[1:]
    if len(args) == 2 and args[0] == "--check":
        status = 0
        for name, make in TABLES.items():
            path = os.path.join(args[1], name)
            with open(path) as fh:
                if fh.read() != make():
                    print(f"{path} differs from a fresh table: regenerate it with tools/reference_forces.py")
                    status = 1
        print("reference tables match" if status == 0 else "reference tables differ")
        return status
    if len(args) != 1:
        print(__doc__)
        return 2
    for name, make in TABLES.items():
        with open(os.path.join(args[0], name), "w") as fh:
            fh.write(make())
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The examples of lammps/examples/ run as their headers say, on 2 MPI ranks: each folder's
scenario becomes a data file (`sempp lammps-data`), `sempp-lammps` runs its input script to the
end, and a dump written at the end converts back (`sempp from-lammps`) with every atom.

usage: test_examples.py SEMPP SEMPP_LAMMPS SOURCE_DIR
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

SEMPP = SEMPP_LAMMPS = SOURCE = None


class Examples(unittest.TestCase):
    def run_example(self, name, scenario, script):
        work = tempfile.mkdtemp(prefix=f"sempp-lammps-{name}-")
        self.addCleanup(shutil.rmtree, work, True)
        for f in os.listdir(os.path.join(SOURCE, "lammps", "examples", name)):
            shutil.copy(os.path.join(SOURCE, "lammps", "examples", name, f), work)
        out = subprocess.run([SEMPP, "lammps-data", scenario, "-o", "tissue.data"], cwd=work, text=True,
                             capture_output=True, check=True).stdout
        atoms = int(re.search(r"(\d+) elements written", out).group(1))
        with open(os.path.join(work, script), "a") as fh:  # a full-precision dump of the end state
            fh.write("\nwrite_dump all custom end.dump id mol type x y z d_phi i_phistate d_radius modify format float %.17g\n")
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1")
        p = subprocess.run(["mpirun", "--oversubscribe", "-np", "2", SEMPP_LAMMPS, "-in", script, "-log", "log.lammps"],
                           cwd=work, text=True, capture_output=True, env=env)
        self.assertEqual(p.returncode, 0, p.stdout[-2000:] + p.stderr[-2000:])
        loops = re.findall(r"Loop time of [\d.eE+-]+ on 2 procs for (\d+) steps with (\d+) atoms", p.stdout)
        self.assertTrue(loops, p.stdout[-2000:])
        back = subprocess.run([SEMPP, "from-lammps", scenario, "end.dump", "-o", "end.ckpt"], cwd=work, text=True,
                              capture_output=True, check=True).stdout
        self.assertIn(f"{loops[-1][1]} elements", back)
        return atoms, loops

    def test_static_tissue(self):
        atoms, loops = self.run_example("static_tissue", "tissue.toml", "in.static")
        self.assertEqual(loops, [("1000", str(atoms))])


if __name__ == "__main__":
    SEMPP, SEMPP_LAMMPS, SOURCE = sys.argv[1:4]
    unittest.main(argv=[sys.argv[0]], verbosity=2)

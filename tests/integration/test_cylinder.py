"""Flow past a circular cylinder at Re = 100 on an O-grid (128 x 63 cells, far field at 20 D)
with PISO and 4 correctors, BDF2, Courant number 0.5: the Strouhal number within 2 % of
Williamson's 0.164, mean drag and lift amplitude in the published ranges
(shared/reference/cfd.md). About five minutes on one core."""
import json
import os
import subprocess
import unittest

import harness as h


class Cylinder(unittest.TestCase):
    def test_strouhal_number_with_piso_and_four_correctors(self):
        argv = [os.path.join(h.BIN, "partita_cylinder"), "--around", "128", "--radial", "64", "--outer-radius", "20",
                "--first-spacing", "0.01", "--dt", "0.00625", "--t-end", "150", "--time", "bdf2", "--correctors", "4"]
        out = subprocess.run(argv, capture_output=True, text=True, timeout=1200)
        self.assertEqual(out.returncode, 0, out.stderr)
        r = json.loads(out.stdout.strip().splitlines()[-1])
        print(r)
        self.assertTrue(r["stable"])
        self.assertLess(abs(r["strouhal"] / 0.164 - 1), 0.02, r)
        self.assertGreater(r["cd_mean"], 1.30)
        self.assertLess(r["cd_mean"], 1.40)
        self.assertGreater(r["cl_amplitude"], 0.28)
        self.assertLess(r["cl_amplitude"], 0.38)
        self.assertLess(r["max_courant"], 0.6)


if __name__ == "__main__":
    unittest.main(verbosity=2)

"""Restart files: a run continued from the restart folder of step 40 reproduces the
uninterrupted history bit for bit (implicit IQN-ILS coupling, with reuse of past steps)."""
import os
import shutil
import unittest

import harness as h


class Restart(unittest.TestCase):
    def test_restarted_run_continues_bit_for_bit(self):
        tmp = h.workdir("restart")
        case = h.write_case(tmp, h.oscillator_case(
            time={"dt": 0.01, "steps": 100}, run={"checkpoint_every": 40},
            coupling={"predictor": "linear", "acceleration": {"method": "iqn-ils", "reuse": 3}}))
        full, cont = os.path.join(tmp, "full"), os.path.join(tmp, "continued")
        with h.Netns() as ns:
            self.assertEqual(h.run(case, full, ns=ns).returncode, 0)
            restart_dir = os.path.join(full, "restart", "step-000040")
            self.assertTrue(os.path.isfile(os.path.join(restart_dir, "structure.state")))
            result = h.run(case, cont, "--restart", restart_dir, ns=ns)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        with open(os.path.join(full, "monitors.csv")) as f:
            full_rows = f.read().splitlines()
        with open(os.path.join(cont, "monitors.csv")) as f:
            cont_rows = f.read().splitlines()
        self.assertEqual(cont_rows[0], full_rows[0])           # same columns
        self.assertEqual(cont_rows[1].split(",")[0], "41")     # continues after step 40
        self.assertEqual(cont_rows[1:], full_rows[42:])        # rows of steps 41..100, bit for bit

    def test_restart_folder_of_another_node_is_rejected(self):
        tmp = h.workdir("restart-bad")
        case = h.write_case(tmp, h.oscillator_case(time={"dt": 0.01, "steps": 30}, run={"checkpoint_every": 10}))
        full = os.path.join(tmp, "full")
        with h.Netns() as ns:
            self.assertEqual(h.run(case, full, ns=ns).returncode, 0)
            folder = os.path.join(full, "restart", "step-000010")
            shutil.copy(os.path.join(folder, "structure.state"), os.path.join(folder, "fluid.state"))
            result = h.run(case, os.path.join(tmp, "bad"), "--restart", folder, ns=ns)
        self.assertEqual(result.returncode, 1)
        self.assertIn("belongs to node 'structure', not 'fluid'", h.log(os.path.join(tmp, "bad"), "coordinator"))


if __name__ == "__main__":
    unittest.main(verbosity=2)

"""Restart files: a run continued from the restart folder of step 40 reproduces the
uninterrupted history bit for bit (implicit IQN-ILS coupling, with reuse of past steps)."""
import os
import shutil
import unittest

import harness as h


class Restart(unittest.TestCase):
    def checkpointed_run(self, prefix, ns):
        """A finished oscillator run of 30 steps checkpointed every 10: (its work folder,
        case file, restart folder of step 10)."""
        tmp = h.workdir(prefix)
        case = h.write_case(tmp, h.oscillator_case(time={"dt": 0.01, "steps": 30}, run={"checkpoint_every": 10}))
        full = os.path.join(tmp, "full")
        self.assertEqual(h.run(case, full, ns=ns).returncode, 0)
        return tmp, case, os.path.join(full, "restart", "step-000010")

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

    def test_runs_continue_in_legs_and_a_restart_keeps_the_time_step(self):
        # The last step is checkpointed too, so a case of 30 steps continues to 50 from the
        # folder of step 30, into another output or into its own; a restart with another
        # time step is refused naming both values.
        tmp = h.workdir("restart-legs")
        leg1 = h.oscillator_case(time={"dt": 0.01, "steps": 30}, run={"checkpoint_every": 20})  # 20, and the last
        whole = h.oscillator_case(time={"dt": 0.01, "steps": 50}, run={"checkpoint_every": 10})
        first, second, ref = (os.path.join(tmp, n) for n in ("first", "second", "whole"))
        with h.Netns() as ns:
            self.assertEqual(h.run(h.write_case(tmp, leg1, "leg1.yaml"), first, ns=ns).returncode, 0)
            folder = os.path.join(first, "restart", "step-000030")
            self.assertTrue(os.path.isfile(os.path.join(folder, "coordinator.state")))
            case2 = h.write_case(tmp, whole, "whole.yaml")
            r = h.run(case2, second, "--restart", folder, ns=ns)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertEqual(h.run(case2, ref, ns=ns).returncode, 0)
            other = h.oscillator_case(time={"dt": 0.02, "steps": 50})
            bad = os.path.join(tmp, "bad-dt")
            r = h.run(h.write_case(tmp, other, "other.yaml"), bad, "--restart", folder, ns=ns)
            self.assertEqual(r.returncode, 1)
            self.assertIn("its steps were of 0.01 s, the case's time.dt is 0.02 s", h.log(bad, "coordinator"))
            # Allowed, it goes on from t = 0.3 in steps of 0.02 (BDF2 nodes take one
            # backward-Euler step: FlowCheckpoint.AStepOfAnotherSizeAfterARestoreIsBackwardEuler).
            r = h.run(h.write_case(tmp, other, "other.yaml"), bad, "--restart", folder, "--allow-changed", "time.dt", ns=ns)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertIn("with time.dt 0.02 s in place of its 0.01 s (allowed)", h.log(bad, "coordinator"))
            times = h.column(h.read_csv(os.path.join(bad, "monitors.csv")), "time")
            self.assertAlmostEqual(times[0], 0.32, places=12)  # step 31
            self.assertAlmostEqual(times[-1], 0.70, places=12)  # step 50
            with open(os.path.join(first, "monitors.csv")) as f:
                self.assertEqual(len(f.read().splitlines()), 32)  # the first leg's history kept: header, steps 0..30
            # Into the run's own output, from step 20 (as after a crash past it): the rows
            # of steps 0..20 stay, those of 21..30 are computed again, the rest appended.
            r = h.run(case2, first, "--restart", os.path.join(first, "restart", "step-000020"), ns=ns)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(ref, "monitors.csv")) as f:
            whole_rows = f.read().splitlines()
        with open(os.path.join(second, "monitors.csv")) as f:
            second_rows = f.read().splitlines()
        self.assertEqual(second_rows[1].split(",")[0], "31")
        self.assertEqual(second_rows[1:], whole_rows[32:])  # steps 31..50 as in one run of 50, bit for bit
        for name in ("monitors.csv", "iterations.csv"):
            with open(os.path.join(first, name)) as f, open(os.path.join(ref, name)) as g:
                self.assertEqual(f.read(), g.read(), name)  # one history of 50 steps, bit for bit
        timings = h.read_csv(os.path.join(first, "timings.csv"))
        self.assertEqual([int(r["step"]) for r in timings], list(range(51)))
        self.assertIn("kept the 21 row(s) of steps up to 20", h.log(first, "coordinator"))

    def test_a_damaged_state_file_is_refused_naming_it(self):
        # One bit flipped in the structure node's restart file, then (the node's file
        # restored) one digit of the coordinator's: each restart is refused by its checksum.
        with h.Netns() as ns:
            tmp, case, folder = self.checkpointed_run("restart-damaged", ns)
            node_file = os.path.join(folder, "structure.state")
            with open(node_file, "rb") as f:
                good = f.read()
            damaged = bytearray(good)
            damaged[len(damaged) // 2] ^= 0x10
            with open(node_file, "wb") as f:
                f.write(bytes(damaged))
            bad_node = os.path.join(tmp, "bad-node")
            r1 = h.run(case, bad_node, "--restart", folder, ns=ns)
            with open(node_file, "wb") as f:
                f.write(good)
            state = os.path.join(folder, "coordinator.state")
            with open(state) as f:
                text = f.read()
            with open(state, "w") as f:
                f.write(text.replace("step 10", "step 11", 1))
            bad_coordinator = os.path.join(tmp, "bad-coordinator")
            r2 = h.run(case, bad_coordinator, "--restart", folder, ns=ns)
        self.assertEqual(r1.returncode, 1)
        self.assertIn("structure.state: checksum mismatch", h.log(bad_node, "coordinator"))
        self.assertEqual(r2.returncode, 1)
        self.assertIn("coordinator.state: checksum mismatch", r2.stdout + r2.stderr + h.log(bad_coordinator, "coordinator"))

    def test_a_restart_refuses_changed_case_keys_unless_allowed(self):
        # The state of step 10 was computed with the structure's mass 0.5 and IQN-ILS
        # reuse 0: a restart with other values is refused naming both keys and values;
        # --allow-changed for each lets it continue, and more steps never need it.
        with h.Netns() as ns:
            tmp, _, folder = self.checkpointed_run("restart-case", ns)
            self.assertTrue(os.path.isfile(os.path.join(folder, "case.yaml")))
            changed = h.oscillator_case(time={"dt": 0.01, "steps": 40},
                                        coupling={"acceleration": {"method": "iqn-ils", "omega": 0.5, "reuse": 2}},
                                        nodes={"structure": {**h.OSCILLATORS["nodes"]["structure"], "mass": 0.6}})
            case = h.write_case(tmp, changed, "changed.yaml")
            refused = os.path.join(tmp, "refused")
            r1 = h.run(case, refused, "--restart", folder, ns=ns)
            allowed = os.path.join(tmp, "allowed")
            r2 = h.run(case, allowed, "--restart", folder, "--allow-changed", "nodes.structure.mass",
                       "--allow-changed", "coupling.acceleration", ns=ns)
        self.assertEqual(r1.returncode, 1)
        log = h.log(refused, "coordinator")
        self.assertIn("changes keys that the saved state was computed with", log)
        self.assertIn("coupling.acceleration.reuse: 0 -> 2", log)
        self.assertIn("nodes.structure.mass: 0.5 -> 0.6", log)
        self.assertNotIn("time.steps", log)
        self.assertFalse(os.path.exists(os.path.join(refused, "monitors.csv")) and
                         len(h.read_csv(os.path.join(refused, "monitors.csv"))) > 0)  # no step ran
        self.assertEqual(r2.returncode, 0, r2.stdout + r2.stderr)
        rows = h.read_csv(os.path.join(allowed, "monitors.csv"))
        self.assertEqual([int(r["step"]) for r in rows], list(range(11, 41)))

    def test_restart_folder_of_another_node_is_rejected(self):
        with h.Netns() as ns:
            tmp, case, folder = self.checkpointed_run("restart-bad", ns)
            shutil.copy(os.path.join(folder, "structure.state"), os.path.join(folder, "fluid.state"))
            result = h.run(case, os.path.join(tmp, "bad"), "--restart", folder, ns=ns)
        self.assertEqual(result.returncode, 1)
        self.assertIn("belongs to node 'structure', not 'fluid'", h.log(os.path.join(tmp, "bad"), "coordinator"))


if __name__ == "__main__":
    unittest.main(verbosity=2)

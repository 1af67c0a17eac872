"""Cases derived from others (docs/case-file.md): `base:` files merged by the launcher,
`--set KEY=VALUE` for one run, `postprocess` commands after a run; the derived case the
processes read; bad derivations named before anything starts."""
import os
import subprocess
import unittest

import yaml

import harness as h


def steps_recorded(out):
    return len(h.read_csv(os.path.join(out, "monitors.csv"))) - 1


class CaseDerivation(unittest.TestCase):
    def setUp(self):
        self.tmp = h.workdir("derive")
        self.base = h.write_case(self.tmp, h.oscillator_case(time={"dt": 0.01, "steps": 20}), "base.yaml")

    def test_base_case_merges_mappings_and_replaces_values(self):
        with open(os.path.join(self.tmp, "derived.yaml"), "w") as f:
            f.write("base: base.yaml\ntime: {steps: 7}\nnodes:\n  structure: {mass: 0.25}\n")
        out = os.path.join(self.tmp, "run")
        with h.Netns() as ns:
            r = h.run(os.path.join(self.tmp, "derived.yaml"), out, ns=ns)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(steps_recorded(out), 7)
        with open(os.path.join(out, "case.yaml")) as f:
            merged = yaml.safe_load(f)
        self.assertEqual(merged["time"], {"dt": 0.01, "steps": 7})              # merged key by key
        self.assertEqual(merged["nodes"]["structure"]["mass"], 0.25)            # replaced
        self.assertEqual(merged["nodes"]["structure"]["stiffness"], 25.0)       # kept from the base
        self.assertEqual(merged["case_directory"], self.tmp)

    def test_set_changes_one_key_and_postprocess_runs_after_the_run(self):
        out = os.path.join(self.tmp, "run")
        marker = os.path.join(self.tmp, "post.txt")
        script = os.path.join(self.tmp, "post.sh")
        with open(script, "w") as f:
            f.write(f"#!/bin/sh\necho \"$1\" > {marker}\n")
        os.chmod(script, 0o755)
        with h.Netns() as ns:
            r = h.run(self.base, out, "--set", "time.steps=5", "--set", f"postprocess=[{script}]",
                      "--set", "nodes.fluid.mass=2.0", ns=ns)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(steps_recorded(out), 5)
        with open(os.path.join(out, "case.yaml")) as f:
            self.assertEqual(yaml.safe_load(f)["nodes"]["fluid"]["mass"], 2.0)
        with open(marker) as f:
            self.assertEqual(f.read().strip(), out)  # the output directory as its last argument

    def test_bad_derivations_are_named(self):
        out = os.path.join(self.tmp, "run")
        r = h.run(self.base, out, "--set", "time.steps.count=3")
        self.assertEqual(r.returncode, 2)
        self.assertIn("'time.steps' in", r.stderr)
        r = h.run(self.base, out, "--set", "timesteps")
        self.assertEqual(r.returncode, 2)
        self.assertIn("expected KEY=VALUE", r.stderr)
        loop = os.path.join(self.tmp, "loop.yaml")
        with open(loop, "w") as f:
            f.write("base: loop.yaml\n")
        r = h.run(loop, out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("includes itself", r.stderr)
        with open(os.path.join(self.tmp, "a.yaml"), "w") as f:
            f.write("base: b.yaml\n")
        with open(os.path.join(self.tmp, "b.yaml"), "w") as f:
            f.write("base: a.yaml\n")
        r = h.run(os.path.join(self.tmp, "a.yaml"), out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("includes itself", r.stderr)
        r = h.run(self.base, out, "--set", "postprocess=scripts/agard_plots")
        self.assertEqual(r.returncode, 2)
        self.assertIn("key 'postprocess'", r.stderr)
        # A node handed a derived case directly (not through the launcher) says what to do.
        derived = os.path.join(self.tmp, "derived.yaml")
        with open(derived, "w") as f:
            f.write("base: base.yaml\n")
        r = subprocess.run([os.path.join(h.BIN, "oscillator_node"), "--case", derived, "--instance", "fluid",
                            "--run-id", "x", "--check"], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("merged by the launcher", r.stdout + r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)

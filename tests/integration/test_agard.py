"""The AGARD 445.6 wing through all four nodes (cases/agard445/, docs/agard.md): the
README's default case, shortened, against a stored reference of the same case; lift and
deflection linear in the angle of attack; the outputs a person looks at.

Regenerate the reference after an intended change of the numerics:
  /usr/bin/python3 tests/integration/test_agard.py --write-reference
"""
import copy
import csv
import os
import sys
import unittest

import numpy as np
import yaml

import harness as h

CASE = os.path.join(h.ROOT, "cases", "agard445", "aoa1.yaml")
EQUILIBRIUM = os.path.join(h.ROOT, "cases", "agard445", "aoa1_equilibrium.yaml")
REFERENCE = os.path.join(h.ROOT, "tests", "reference", "agard445_coarse_aoa1_short.csv")
STEPS = 40
COLUMNS = ["fluid.cl", "fluid.cd", "fluid.lift", "structure.tip_deflection", "structure.tip_twist"]
# The run is deterministic here (bitwise repeatable); the tolerance leaves room for another
# compiler's floating-point contractions: relative to the largest |value| of each history.
TOLERANCE = 1e-6

with open(CASE) as f:
    BASE = yaml.safe_load(f)


def shortened(angle=None, steps=STEPS):
    case = copy.deepcopy(BASE)
    case["time"]["steps"] = steps
    case["nodes"]["fluid"]["output"]["vtk_every"] = 0
    if angle is not None:
        case["nodes"]["fluid"]["free_stream"]["angle_of_attack"] = angle
    return case


def run(case, name):
    tmp = h.workdir(f"agard-{name}")
    out = os.path.join(tmp, "run")
    with h.Netns() as ns:
        r = h.run(h.write_case(tmp, case), out, ns=ns, timeout=600)
    if r.returncode != 0:
        raise AssertionError(r.stdout + r.stderr)
    return out, h.read_csv(os.path.join(out, "monitors.csv"))


class Agard(unittest.TestCase):
    def test_shortened_default_case_matches_its_stored_reference(self):
        out, rows = run(shortened(), "reference")
        with open(REFERENCE) as f:
            ref = list(csv.DictReader(f))
        self.assertEqual(len(ref), len(rows))
        for name in COLUMNS:
            got, want = h.column(rows, name), np.array([float(r[name]) for r in ref])
            # Each value to TOLERANCE of itself (the start-up spike would hide the later C_L
            # in a scale taken over the history); values near zero to 1e-12 of the largest.
            allowed = TOLERANCE * np.abs(want) + 1e-12 * np.abs(want).max()
            self.assertTrue(np.all(np.abs(got - want) <= allowed), name)
        # Physics the reference must also show: 1 degree lifts the wing and bends it up, the
        # flow stays divergence-free, the grid stays healthy.
        self.assertGreater(h.column(rows, "fluid.cl")[-1], 0.02)
        self.assertGreater(h.column(rows, "structure.tip_deflection")[-1], 0.0)
        self.assertLess(h.column(rows, "fluid.continuity")[1:].max(), 1e-8)
        self.assertGreater(h.column(rows, "mesh.min_volume_ratio").min(), 0.99)
        # The spanwise history holds every beam node once per recorded step.
        with open(os.path.join(out, "structure_span.csv")) as f:
            span = list(csv.DictReader(f))
        every = BASE["nodes"]["structure"]["output"]["span_every"]
        self.assertEqual(len(span), (STEPS // every + 1) * (BASE["nodes"]["structure"]["beam"]["elements"] + 1))

    def test_lift_and_deflection_are_proportional_to_the_angle_of_attack(self):
        # The linear range: 0.5, 1 and 2 degrees, 40 steps (8 ms) after the impulsive start.
        # Measured: C_L / alpha 0.04467, 0.04520, 0.04554 per degree (the slope grows by 1.2 %
        # and 0.8 %), tip deflection / alpha within 0.5 % (and C_L at 0 degrees, measured once,
        # below 3e-5: the numerical asymmetry of the grid and solvers is no offset).
        # At 3 and 5 degrees the thin section's leading edge separates: docs/agard.md.
        results = {}
        for angle in (0.5, 1.0, 2.0):
            _, rows = run(shortened(angle), f"aoa{angle:g}")
            results[angle] = (h.column(rows, "fluid.cl")[-1], h.column(rows, "structure.tip_deflection")[-1])
        cl1, tip1 = results[1.0]
        for angle in (0.5, 2.0):
            cl, tip = results[angle]
            # Symmetric section: C_L(0) = 0, so C_L and the deflection (linear structure,
            # small motion) scale with the angle.
            self.assertAlmostEqual(cl / cl1, angle, delta=0.02 * angle, msg=f"C_L at {angle} deg")
            self.assertAlmostEqual(tip / tip1, angle, delta=0.01 * angle, msg=f"tip deflection at {angle} deg")

    def test_equilibrium_case_settles_on_a_state_independent_of_the_time_step(self):
        # The grid study's case (docs/agard.md "Grid convergence") on the xcoarse grid: large
        # SIMPLE steps must end in static aeroelastic equilibrium, settled, and - the
        # time-step-independent interpolation's point - on the same state for dt 0.02 and
        # 0.04 s. Measured: tip deflection 0.236046 / 0.236077 mm (1.3e-4 apart, the slow
        # tail of the start), residual of the means 1.4e-6 / 1.7e-6.
        with open(EQUILIBRIUM) as f:
            case = yaml.safe_load(f)
        case["base"] = CASE
        case["postprocess"] = []
        case["nodes"]["mesh"] = {"grid": {"level": "xcoarse"}}  # both: the base's shared &grid is not shared here
        case["nodes"]["fluid"]["grid"] = {"level": "xcoarse"}
        case["nodes"]["fluid"]["output"]["vtk_every"] = 0
        ends = {}
        for dt, steps in ((0.02, 100), (0.04, 50)):
            case["time"] = {"dt": dt, "steps": steps}
            _, rows = run(case, f"equilibrium-{dt:g}")
            tip = h.column(rows, "structure.tip_deflection")
            time = h.column(rows, "time")
            late = tip[time >= time[-1] - 0.5 - 1e-9]
            self.assertLess((late.max() - late.min()) / tip[-1], 2e-4, f"dt {dt}: not settled")
            self.assertLess(h.column(rows, "structure.static_residual_mean")[-1], 1e-4, f"dt {dt}")
            ends[dt] = (tip[-1], h.column(rows, "fluid.cl")[-1])
        self.assertAlmostEqual(ends[0.04][0] / ends[0.02][0], 1.0, delta=5e-4)
        self.assertAlmostEqual(ends[0.04][1] / ends[0.02][1], 1.0, delta=5e-4)
        self.assertGreater(ends[0.02][0], 0.0)

    def test_plots_are_written_from_a_run_started_from_a_steady_flow(self):
        case = shortened(steps=10)
        case["nodes"]["fluid"]["initial"] = {"steady_iterations": 30}
        case["nodes"]["fluid"]["output"]["vtk_every"] = 5
        out, rows = run(case, "plots")
        # ParaView series of the flow and of the wall surfaces, steps 0, 5, 10.
        for series in ("flow.pvd", "wall.pvd"):
            with open(os.path.join(out, "fluid", series)) as f:
                self.assertEqual(f.read().count("<DataSet "), 3, series)
        self.assertTrue(os.path.exists(os.path.join(out, "fluid", "wall-step-000010", "block-2.vts")))
        # Step 0 is the SIMPLE solution around the undeformed wing, not the uniform flow.
        self.assertIn("initial steady flow: 30 SIMPLE iterations", h.log(out, "fluid"))
        self.assertGreater(h.column(rows, "fluid.cl")[0], 0.01)
        r = h.subprocess.run([sys.executable, os.path.join(h.ROOT, "scripts", "agard_plots"), out],
                             capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        for name in ("history.csv", "tip.png", "coefficients.png", "span.png", "stations.png", "span.csv"):
            self.assertGreater(os.path.getsize(os.path.join(out, "plots", name)), 100, name)
        with open(os.path.join(out, "plots", "history.csv")) as f:
            self.assertEqual(len(list(csv.DictReader(f))), 11)


def write_reference():
    _, rows = run(shortened(), "write-reference")
    with open(REFERENCE, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["step", "time"] + COLUMNS)
        for r in rows:
            w.writerow([r["step"], r["time"]] + [r[c] for c in COLUMNS])
    print(f"wrote {REFERENCE}")


if __name__ == "__main__":
    if "--write-reference" in sys.argv:
        write_reference()
    else:
        unittest.main(verbosity=2)

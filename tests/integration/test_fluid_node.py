"""The fluid node in the coupled process graph: Navier-Stokes on the mesh node's moving
wing grid, loads through the interface node to the beam and displacements back
(cases/wing_navier_stokes_chain.yaml); restart files and implicit-coupling iterations
(checkpoint/restore of the flow on a moving grid); a bad case named before anything runs."""
import copy
import json
import os
import re
import subprocess
import unittest

import numpy as np
import yaml

import harness as h

with open(os.path.join(h.ROOT, "cases", "wing_navier_stokes_chain.yaml")) as f:
    BASE = yaml.safe_load(f)


def cavity_case(dt, steps, vtk_every):
    """cases/cavity.yaml with another time step, step count and VTK interval."""
    with open(os.path.join(h.ROOT, "cases", "cavity.yaml")) as f:
        case = yaml.safe_load(f)
    case["time"] = {"dt": dt, "steps": steps}
    case["nodes"]["fluid"]["output"]["vtk_every"] = vtk_every
    return case


class FluidNode(unittest.TestCase):
    def test_chain_lifts_and_bends_the_wing_and_restarts_bit_for_bit(self):
        tmp = h.workdir("fluid-chain")
        case = copy.deepcopy(BASE)
        case["time"]["steps"] = 60
        case["run"]["checkpoint_every"] = 30
        path = h.write_case(tmp, case)
        full, cont = os.path.join(tmp, "full"), os.path.join(tmp, "continued")
        with h.Netns() as ns:
            r = h.run(path, full, ns=ns)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            r = h.run(path, cont, "--restart", os.path.join(full, "restart", "step-000030"), ns=ns)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        rows = h.read_csv(os.path.join(full, "monitors.csv"))
        cl, tip = h.column(rows, "fluid.cl"), h.column(rows, "structure.tip_deflection")
        self.assertGreater(cl[-1], 0.02)          # 2 degrees: positive lift ...
        self.assertGreater(tip[-1], 0.0)          # ... bends the wing up
        self.assertLess(h.column(rows, "fluid.continuity")[1:].max(), 1e-8)
        self.assertLess(h.column(rows, "fluid.courant").max(), 2.0)
        self.assertGreater(h.column(rows, "mesh.min_volume_ratio").min(), 0.5)
        # The continued run repeats steps 31..60 bit for bit (moving grid, GCL volumes and
        # all restored from the restart files): monitors.csv byte for byte, since the
        # wall-clock monitors (*_seconds) go to timings.csv.
        with open(os.path.join(full, "monitors.csv")) as f, open(os.path.join(cont, "monitors.csv")) as g:
            full_lines, cont_lines = f.read().splitlines(), g.read().splitlines()
        self.assertEqual(cont_lines[1].split(",")[0], "31")
        self.assertEqual(cont_lines, full_lines[:1] + full_lines[32:])
        self.assertNotIn("_seconds", full_lines[0])
        timings = h.read_csv(os.path.join(full, "timings.csv"))
        self.assertGreater(h.column(timings, "fluid.flow_seconds").min(), 0.0)
        self.assertIn("mesh.deform_seconds", timings[0])

    def test_implicit_coupling_iterates_the_flow_to_convergence(self):
        tmp = h.workdir("fluid-implicit")
        case = copy.deepcopy(BASE)
        case["time"]["steps"] = 8
        case["coupling"] = {"scheme": "implicit", "order": BASE["coupling"]["order"], "predictor": "linear",
                            "acceleration": {"method": "iqn-ils", "omega": 0.5},
                            "convergence": {"fields": ["StructuralDisplacement/wing_beam"], "relative": 1e-8,
                                            "max_iterations": 25, "on_max_iterations": "fail"}}
        out = os.path.join(tmp, "run")
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        rows = h.read_csv(os.path.join(out, "monitors.csv"))
        iterations = h.column(rows, "iterations")[1:]
        self.assertTrue(np.all(iterations >= 2) and np.all(iterations < 25), iterations)

    def test_a_patch_that_does_not_exist_is_named(self):
        tmp = h.workdir("fluid-bad")
        case = copy.deepcopy(BASE)
        case["nodes"]["fluid"]["patches"]["farfeld"] = {"velocity": [1, 0, 0]}
        out = os.path.join(tmp, "run")
        r = h.run(h.write_case(tmp, case), out)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no patch named 'farfeld'", r.stdout + r.stderr)

    def test_the_time_step_is_chosen_by_the_flows_courant_number(self):
        # time.dt: {courant: 1.5}: the launcher asks the fluid node for its limits and runs
        # with the dt that gives Courant number 1.5 at the initial flow - which the fluid
        # node itself then reports at step 0.
        tmp = h.workdir("fluid-dt")
        case = copy.deepcopy(BASE)
        case["time"] = {"dt": {"courant": 1.5}, "steps": 2}
        out = os.path.join(tmp, "run")
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertRegex(r.stdout, r"time.dt = [0-9.e-]+ \(Courant number 1.5 at the initial flow of 'fluid', in block")
        with open(os.path.join(out, "case.yaml")) as f:
            dt = yaml.safe_load(f)["time"]["dt"]
        limits = subprocess.run([os.path.join(h.BIN, "fluid_node"), "--case", os.path.join(out, "case.yaml"),
                                 "--run-id", "x", "--instance", "fluid", "--check", "--stable-time-step"],
                                capture_output=True, text=True, check=True)
        courant_dt = json.loads(limits.stdout.strip().splitlines()[-1])["courant_dt"]
        self.assertAlmostEqual(dt, 1.5 * courant_dt, delta=1e-12 * dt)
        with open(os.path.join(out, "logs", "fluid.log")) as f:
            self.assertIn("gives Courant number 1.5 at the initial flow", f.read())
        # With a diffusion target the smaller of the two steps wins (here the wall cells').
        case["time"]["dt"] = {"courant": 1.5, "diffusion": 0.5}
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        diffusion_dt = json.loads(limits.stdout.strip().splitlines()[-1])["diffusion_dt"]
        with open(os.path.join(out, "case.yaml")) as f:
            self.assertAlmostEqual(yaml.safe_load(f)["time"]["dt"], min(1.5 * courant_dt, 0.5 * diffusion_dt),
                                   delta=1e-12 * dt)
        self.assertIn("time.dt", r.stdout)
        # A flow at rest sets no Courant number: named before anything starts.
        with open(os.path.join(h.ROOT, "cases", "cavity.yaml")) as f:
            cavity = yaml.safe_load(f)
        cavity["time"]["dt"] = {"courant": 1.0}
        r = h.run(h.write_case(tmp, cavity, "cavity.yaml"), os.path.join(tmp, "cavity"))
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("the initial flow is at rest", r.stdout + r.stderr)
        cavity["time"]["dt"] = {"courant": 1.0, "cfl": 2}
        r = h.run(h.write_case(tmp, cavity, "cavity.yaml"), os.path.join(tmp, "cavity"))
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("key 'time.dt'", r.stderr)

    def test_a_diverging_flow_stops_naming_the_cell(self):
        # The cavity at 50 times its time step: PISO's Courant number passes courant_stop in
        # the first step, and the run stops there with the cell, not with garbage later.
        case = cavity_case(dt=1.0, steps=5, vtk_every=0)
        tmp = h.workdir("fluid-diverging")
        out = os.path.join(tmp, "run")
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertNotEqual(r.returncode, 0)
        text = r.stdout + r.stderr
        self.assertRegex(text, r"Courant number [0-9.]+ at step 1 in block 1 cell \(\d+, \d+, 1\) exceeds courant_stop 10")
        rows = h.read_csv(os.path.join(out, "monitors.csv"))
        self.assertEqual(len(rows), 1)  # the initial state only: nothing published from the failed step
        self.assertNotIn("non_orthogonal_correctors", text)  # an orthogonal grid: the time step it is
        # The same on the cavity skewed 45 degrees with no non-orthogonal correctors: the
        # message also names the cell where it diverged, its non-orthogonality, and the
        # correctors (issue 19: PISO diverged on a 47-degree grid whatever the time step).
        case["nodes"]["fluid"]["grid"]["skew"] = 45.0
        case["nodes"]["fluid"]["flow"]["non_orthogonal_correctors"] = 0
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertNotEqual(r.returncode, 0)
        text = r.stdout + r.stderr
        self.assertRegex(text, r"exceeds courant_stop 10.*where it diverged, in block 1 cell \(\d+, \d+, 1\), the worst "
                               r"non-orthogonality is 45 degrees .*try flow.non_orthogonal_correctors: 1")
        with open(os.path.join(out, "logs", "fluid.log")) as f:
            self.assertRegex(f.read(), r"0 non-orthogonal correctors; worst non-orthogonality 45\.0 degrees \(the face of block 1 cell")
        # Left to the grid, the correctors are 1 on it (the log says why); this step is too
        # large for any, and the message says so.
        del case["nodes"]["fluid"]["flow"]["non_orthogonal_correctors"]
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertNotEqual(r.returncode, 0)
        text = r.stdout + r.stderr
        self.assertRegex(text, r"exceeds courant_stop 10.*reduce time.dt.*worst non-orthogonality is 45 degrees with 1 "
                               r"non-orthogonal corrector: a smaller time step, or flow.non_orthogonal_correctors: 2, may help")
        with open(os.path.join(out, "logs", "fluid.log")) as f:
            self.assertRegex(f.read(), r"1 non-orthogonal corrector \(chosen from the grid's non-orthogonality: 1 from 30 degrees on\)")

    def test_a_long_steady_start_outlasts_the_step_timeout_and_shows_progress(self):
        # initial.steady_iterations runs inside step 0, longer than run.step_timeout (1 s):
        # step 0 has its own deadline (run.start_timeout, an hour by default), and the node's
        # log shows the iterations every 5 s.
        case = cavity_case(dt=0.01, steps=2, vtk_every=0)
        case["run"] = {"step_timeout": 1}
        case["nodes"]["fluid"]["initial"] = {"steady_iterations": 1500, "steady_tolerance": 1e-30}
        tmp = h.workdir("fluid-steady-start")
        out = os.path.join(tmp, "run")
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        log = h.log(out, "fluid")
        took = float(re.search(r"initial steady flow: 1500 SIMPLE iterations.* in ([0-9.]+) s", log).group(1))
        self.assertGreater(took, 1.0)
        if took >= 5.5:  # a progress line every 5 s
            self.assertRegex(log, r"steady start: \d+ of at most 1500 \(residuals momentum")

    def test_a_lid_velocity_given_as_an_expression_runs_as_the_constant(self):
        # The node path of boundary profiles (set at each step's time): the cavity's lid as
        # the expressions "1", "0", "0" repeats the constant lid's run bit for bit, and a lid
        # that speeds up with t does not.
        case = cavity_case(dt=0.02, steps=20, vtk_every=0)
        tmp = h.workdir("fluid-profile")
        runs = {}
        with h.Netns() as ns:
            for name, lid in [("constant", [1.0, 0.0, 0.0]), ("expression", {"expression": ["1", "0", "0"]}),
                              ("ramp", {"expression": ["min(1, 2*t)", "0", "0"]})]:
                c = copy.deepcopy(case)
                c["nodes"]["fluid"]["patches"]["lid"]["velocity"] = lid
                out = os.path.join(tmp, name)
                r = h.run(h.write_case(tmp, c, name + ".yaml"), out, ns=ns)
                self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
                runs[name] = h.read_csv(os.path.join(out, "monitors.csv"))
        self.assertEqual(runs["expression"], runs["constant"])
        self.assertNotEqual(runs["ramp"][5], runs["constant"][5])
        self.assertEqual(len(runs["ramp"]), 21)

    def test_vtk_output_holds_point_values_too(self):
        # Each point's value is the mean of the block's cells around it (issue 19: the VTK
        # series had cell values only): on the 32 x 32 cavity an interior point of the
        # one-cell-thick grid is the mean of its four cells, a corner point its one cell's.
        case = cavity_case(dt=0.02, steps=5, vtk_every=5)
        tmp = h.workdir("fluid-vtk-points")
        out = os.path.join(tmp, "run")
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(out, "fluid", "step-000005", "block-1.vts"), "rb") as f:
            data = f.read()
        head, _, raw = data.partition(b'<AppendedData encoding="raw">')
        raw = raw[raw.index(b"_") + 1:]

        def arrays(section):
            found = {}
            for m in re.finditer(rb'Name="(\w+)" NumberOfComponents="(\d)" format="appended" offset="(\d+)"', section):
                (size,) = np.frombuffer(raw, "<u8", 1, int(m.group(3)))
                found[m.group(1).decode()] = np.frombuffer(raw, "<f8", int(size) // 8, int(m.group(3)) + 8)
            return found
        point_part, _, cell_part = head.partition(b"<CellData>")
        points, cells = arrays(point_part), arrays(cell_part)
        p_point = points["pressure"].reshape(2, 33, 33)  # k, j, i
        p_cell = cells["pressure"].reshape(32, 32)       # j, i
        self.assertAlmostEqual(p_point[0, 10, 10], p_cell[9:11, 9:11].mean(), places=12)
        self.assertAlmostEqual(p_point[1, 0, 0], p_cell[0, 0], places=12)
        self.assertEqual(points["velocity"].size, 3 * 2 * 33 * 33)

    def test_force_groups_split_the_walls(self):
        # The lid-driven cavity with the coefficients on the lid alone (reference.patches)
        # and force groups: one per side wall and one of all three. Each group is the sum of
        # its walls, the coefficients are the lid's, and a patch that is not a wall is named.
        with open(os.path.join(h.ROOT, "cases", "cavity.yaml")) as f:
            case = yaml.safe_load(f)
        case["time"]["steps"] = 200
        fluid = case["nodes"]["fluid"]
        fluid["output"]["vtk_every"] = 0
        fluid["reference"]["patches"] = ["lid"]
        fluid["force_groups"] = {"lid": ["lid"], "box": ["left", "right", "bottom"], "left": ["left"],
                                 "right": ["right"], "bottom": ["bottom"]}
        tmp = h.workdir("fluid-force-groups")
        out = os.path.join(tmp, "run")
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns, timeout=300)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            bad = copy.deepcopy(case)
            bad["nodes"]["fluid"]["force_groups"] = {"box": ["left", "symmetry"]}
            rb = h.run(h.write_case(tmp, bad, "bad.yaml"), os.path.join(tmp, "bad"), ns=ns)
        self.assertEqual(rb.returncode, 2, rb.stdout + rb.stderr)
        self.assertIn("key 'nodes.fluid.force_groups.box': 'symmetry' is not a wall patch", rb.stderr)
        last = h.read_csv(os.path.join(out, "monitors.csv"))[-1]
        self.assertGreater(abs(float(last["fluid.drag_lid"])), 1e-4)  # the lid drags the fluid along
        for q in ("lift", "drag", "moment", "cl", "cd", "cm"):
            self.assertEqual(float(last[f"fluid.{q}"]), float(last[f"fluid.{q}_lid"]), q)
            parts = sum(float(last[f"fluid.{q}_{w}"]) for w in ("left", "right", "bottom"))
            self.assertAlmostEqual(float(last[f"fluid.{q}_box"]), parts, delta=1e-12 * max(abs(parts), 1e-30), msg=q)
            self.assertNotEqual(float(last[f"fluid.{q}_left"]), 0.0, q)

if __name__ == "__main__":
    unittest.main(verbosity=2)

"""The fluid node with the compressible model (flow.model: compressible): the Sod shock
tube of cases/sod.yaml run as a node, its final state (the VTK series) against the
published exact Sod values (../shared/reference/cfd.md); a restart repeats the run bit for
bit; the rigid AGARD wing case runs a few steps; bad free-stream and condition keys are
named before anything runs."""
import copy
import os
import re
import struct
import unittest

import numpy as np
import yaml

import harness as h

with open(os.path.join(h.ROOT, "cases", "sod.yaml")) as f:
    SOD = yaml.safe_load(f)


def read_vts_cells(path):
    """The cell arrays of one of our .vts files (raw appended data, UInt64 headers)."""
    with open(path, "rb") as f:
        data = f.read()
    head, _, raw = data.partition(b"<AppendedData encoding=\"raw\">")
    raw = raw[raw.index(b"_") + 1:]
    arrays = {}
    for m in re.finditer(rb'Name="(\w+)" NumberOfComponents="(\d)" format="appended" offset="(\d+)"', head):
        name, comps, off = m.group(1).decode(), int(m.group(2)), int(m.group(3))
        (size,) = struct.unpack_from("<Q", raw, off)
        arrays[name] = np.frombuffer(raw, "<f8", size // 8, off + 8).reshape(-1, comps) if comps > 1 else \
            np.frombuffer(raw, "<f8", size // 8, off + 8)
    return arrays


def crossing(x, f, level, a, b):
    for i in range(len(x) - 1):
        if x[i] >= a and x[i + 1] <= b and (f[i] - level) * (f[i + 1] - level) <= 0 and f[i] != f[i + 1]:
            return x[i] + (level - f[i]) / (f[i + 1] - f[i]) * (x[i + 1] - x[i])
    return float("nan")


class CompressibleNode(unittest.TestCase):
    def test_sod_tube_as_a_node_matches_the_exact_solution_and_restarts_bit_for_bit(self):
        tmp = h.workdir("gas-sod")
        case = copy.deepcopy(SOD)
        case["run"] = dict(case.get("run", {}), checkpoint_every=70)
        case["nodes"]["fluid"]["output"]["vtk_every"] = 140
        path = h.write_case(tmp, case)
        full, cont = os.path.join(tmp, "full"), os.path.join(tmp, "continued")
        with h.Netns() as ns:
            r = h.run(path, full, ns=ns)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            r = h.run(path, cont, "--restart", os.path.join(full, "restart", "step-000070"), ns=ns)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        rows = h.read_csv(os.path.join(full, "monitors.csv"))
        self.assertLess(h.column(rows, "fluid.outer_iterations").max(), 50)  # every step converged
        cells = read_vts_cells(os.path.join(full, "fluid", "step-000140", "block-1.vts"))
        x = (np.arange(200) + 0.5) / 200
        p, rho, u = cells["pressure"], cells["density"], cells["velocity"][:, 0]
        # cfd.md: p* 0.30313, u* 0.92745, rho*_L 0.42632, rho*_R 0.26557; contact 0.6855,
        # shock 0.8504 at t = 0.2.
        star = (x > 0.72) & (x < 0.82)
        self.assertAlmostEqual(p[star].mean(), 0.30313, delta=0.01 * 0.30313)
        self.assertAlmostEqual(u[star].mean(), 0.92745, delta=0.01 * 0.92745)
        self.assertAlmostEqual(rho[star].mean(), 0.26557, delta=0.02 * 0.26557)
        self.assertAlmostEqual(rho[(x > 0.52) & (x < 0.64)].mean(), 0.42632, delta=0.02 * 0.42632)
        shock = crossing(x, p, 0.5 * (0.30313 + 0.1), 0.7, 1.0)
        self.assertLess(abs(shock - 0.8504) * 200, 2.0)
        # The continued run repeats steps 71..140 bit for bit.
        again = h.read_csv(os.path.join(cont, "monitors.csv"))
        keep = [k for k in rows[0] if not k.endswith("_seconds")]
        self.assertEqual([[a[k] for k in keep] for a in again], [[a[k] for k in keep] for a in rows[71:]])

    def test_the_rigid_agard_wing_case_runs(self):
        with open(os.path.join(h.ROOT, "cases", "agard445", "rigid_m096.yaml")) as f:
            case = yaml.safe_load(f)
        case["time"] = {"dt": 0.0002, "steps": 10}
        case["nodes"]["fluid"]["grid"]["level"] = "xcoarse"
        case["nodes"]["fluid"]["output"]["vtk_every"] = 0
        tmp = h.workdir("gas-wing")
        out = os.path.join(tmp, "run")
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        rows = h.read_csv(os.path.join(out, "monitors.csv"))
        cl = h.column(rows, "fluid.cl")
        self.assertGreater(cl[-1], 0.03)  # 1 degree nose-up lifts
        self.assertLess(cl[-1], 0.15)
        self.assertGreater(h.column(rows, "fluid.max_mach")[-1], 0.96)  # the flow accelerates over the wing

    def test_bad_compressible_keys_are_named(self):
        tmp = h.workdir("gas-bad")
        for change, message in [
                (lambda f: f.update(free_stream={"mach": 0.96, "density": 0.06}), "free_stream.pressure"),
                (lambda f: f["patches"].update(left={"condition": "wal"}), "unknown compressible boundary condition 'wal'"),
                (lambda f: f["flow"].update(time_scheme="bdf2", gcl="first-order-implicit"), "GCL scheme must be of the time")]:
            case = copy.deepcopy(SOD)
            case["nodes"]["fluid"].setdefault("patches", {})
            change(case["nodes"]["fluid"])
            r = h.run(h.write_case(tmp, case), os.path.join(tmp, "run"))
            self.assertNotEqual(r.returncode, 0)
            self.assertIn(message, r.stdout + r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)

"""The mesh node inside the coupled process graph (cases/wing_mesh_chain.yaml): it owns
the wing's volume grid, announces the wall patches, receives their displacements from the
interface node and publishes the deformed grid every step and coupling iteration."""
import copy
import os
import unittest

import numpy as np
import yaml

import harness as h

with open(os.path.join(h.ROOT, "cases", "wing_mesh_chain.yaml")) as f:
    BASE = yaml.safe_load(f)


def read_plot3d(path):
    """Binary whole-grid Plot3D as written by partita (int32 counts, float64 planes)."""
    raw = open(path, "rb").read()
    n = int(np.frombuffer(raw, np.int32, 1)[0])
    dims = np.frombuffer(raw, np.int32, 3 * n, 4).reshape(n, 3)
    data = np.frombuffer(raw, np.float64, offset=4 + 12 * n)
    blocks, at = [], 0
    for ni, nj, nk in dims:
        count = ni * nj * nk
        xyz = data[at:at + 3 * count].reshape(3, nk, nj, ni)  # x, y, z planes, i fastest
        blocks.append(xyz)
        at += 3 * count
    assert at == data.size, path
    return blocks


class MeshChain(unittest.TestCase):
    def test_grid_follows_the_beam_through_the_chain(self):
        tmp = h.workdir("mesh-chain")
        case = copy.deepcopy(BASE)
        case["time"]["steps"] = 120
        out = os.path.join(tmp, "run")
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        mesh_dir = os.path.join(out, "mesh")
        ref, final = read_plot3d(os.path.join(mesh_dir, "reference.xyz")), read_plot3d(os.path.join(mesh_dir, "final.xyz"))
        with open(os.path.join(mesh_dir, "reference.yaml")) as f:
            conn = yaml.safe_load(f)
        walls = [(b, blk["name"]) for b, blk in enumerate(conn["blocks"]) if blk["faces"]["j-min"].startswith("wall")]
        self.assertEqual(len(walls), 2, conn)
        rows = h.read_csv(os.path.join(out, "monitors.csv"))
        w_tip = float(rows[-1]["structure.tip_deflection"])
        twist = float(rows[-1]["structure.tip_twist"])
        self.assertGreater(abs(w_tip), 1e-3)
        # Rigid links: at the beam's tip node every tip-section wall point (x, z) turns by
        # the twist about the elastic axis x_ea = 0.2 and moves by the deflection:
        # dz = w + z (cos t - 1) - (x - x_ea) sin t (interface_node's rigid link).
        x, z, dz = [], [], []
        for b, _ in walls:
            x.extend(ref[b][0, -1, 0, :])
            z.extend(ref[b][2, -1, 0, :])
            dz.extend(final[b][2, -1, 0, :] - ref[b][2, -1, 0, :])
        x, z, dz = np.array(x), np.array(z), np.array(dz)
        expected = w_tip + z * (np.cos(twist) - 1) - (x - 0.2) * np.sin(twist)
        self.assertLess(np.max(np.abs(dz - expected)), 1e-9 * abs(w_tip), (dz, expected))
        # The grid moved as a whole: the points next to the wall tip moved almost as the wall,
        # the far field moved less (decay), and every cell kept a positive volume.
        for b, _ in walls:
            near = final[b][2, -1, 1, :] - ref[b][2, -1, 1, :]
            np.testing.assert_allclose(near, final[b][2, -1, 0, :] - ref[b][2, -1, 0, :], rtol=0.05, atol=1e-3 * abs(w_tip))
        ratio = h.column(rows, "mesh.min_volume_ratio")
        self.assertGreater(ratio.min(), 0.9)
        self.assertLess(h.column(rows, "mesh.wall_distance_change").max(), 0.01)
        # The ParaView series: a .pvd listing .vtm files that exist.
        with open(os.path.join(mesh_dir, "grid.pvd")) as f:
            pvd = f.read()
        self.assertIn("step-000100.vtm", pvd)
        self.assertTrue(os.path.exists(os.path.join(mesh_dir, "step-000100", "block-8.vts")))

    def test_a_grid_failing_the_quality_limit_is_never_published(self):
        tmp = h.workdir("mesh-reject")
        case = copy.deepcopy(BASE)
        case["time"]["steps"] = 60
        case["nodes"]["mesh"]["quality"] = {"min_volume_ratio": 0.999999}
        out = os.path.join(tmp, "run")
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertNotEqual(r.returncode, 0)
        text = h.log(out, "mesh") + h.log(out, "coordinator")
        self.assertIn("deformed grid rejected: block", text)
        self.assertRegex(text, r"cell \(\d+, \d+, \d+\)")
        self.assertNotIn("finished:", h.log(out, "coordinator"))


if __name__ == "__main__":
    unittest.main()

"""A cylinder in a channel, Schäfer & Turek (1996), on the project's own twelve-block
channel-cylinder grid (4 983 cells, worst non-orthogonality 41 degrees) — the kind of grid
a user brings (issue 19): no flow setting tuned. Published bands (Schäfer & Turek 1996,
the benchmark results' lower and upper bounds): 2D-1 (Re 20) C_D 5.57-5.59, C_L
0.0104-0.0110; 2D-2 (Re 100) C_D max 3.22-3.24, C_L max 0.99-1.01, St 0.295-0.305. The
coarse grid's own errors on 2D-2 (docs/fluid.md, scripts/channel_cylinder) set the
tolerances there. About five minutes."""
import os
import unittest

import yaml

import harness as h

CASES = os.path.join(h.ROOT, "cases")


def shedding(rows, settle):
    """Strouhal number from the lift's upward zero crossings after `settle`, and the
    largest drag and lift coefficients over those periods."""
    t, cd, cl = h.column(rows, "time"), h.column(rows, "fluid.cd_cylinder"), h.column(rows, "fluid.cl_cylinder")
    up = [t[k - 1] + (t[k] - t[k - 1]) * -cl[k - 1] / (cl[k] - cl[k - 1])
          for k in range(1, len(t)) if t[k] > settle and cl[k - 1] < 0 <= cl[k]]
    window = t >= up[0]
    return {"st": 0.1 * (len(up) - 1) / (up[-1] - up[0]), "cd_max": cd[window].max(), "cl_max": cl[window].max(),
            "periods": len(up) - 1}


class ChannelCylinder(unittest.TestCase):
    def test_steady_flow_at_re_20_from_default_simple_kept_by_default_piso(self):
        # cases/channel_cylinder_steady.yaml: the SIMPLE steady start at its default
        # relaxation, then 20 PISO steps at the defaults (non-orthogonal correctors chosen
        # from the grid). A group of every wall ("*") is the sum of the cylinder's and the
        # channel's.
        tmp = h.workdir("channel-steady")
        with open(os.path.join(CASES, "channel_cylinder_steady.yaml")) as f:
            case = yaml.safe_load(f)
        case["base"] = os.path.join(CASES, "channel_cylinder.yaml")
        case["nodes"]["fluid"]["force_groups"] = {"cylinder": ["cylinder-*"], "channel": ["bottom-*", "top-*"], "all": ["*"]}
        out = os.path.join(tmp, "run")
        with h.Netns() as ns:
            r = h.run(h.write_case(tmp, case), out, ns=ns)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        log = h.log(out, "fluid")
        self.assertRegex(log, r"1 non-orthogonal corrector \(chosen from the grid's non-orthogonality")
        self.assertRegex(log, r"initial steady flow: \d+ SIMPLE iterations, residuals momentum [0-9.e-]+ pressure [0-9.e-]+ in")
        rows = h.read_csv(os.path.join(out, "monitors.csv"))
        cd, cl = h.column(rows, "fluid.cd_cylinder"), h.column(rows, "fluid.cl_cylinder")
        print(f"2D-1: C_D {cd[0]:.4f} (5.57-5.59), C_L {cl[0]:.5f} (0.0104-0.0110); after 20 PISO steps {cd[-1]:.6f}")
        self.assertLess(abs(cd[0] / 5.58 - 1), 0.004)  # measured -0.2 %
        self.assertGreater(cl[0], 0.0100)
        self.assertLess(cl[0], 0.0115)
        self.assertLess(abs(cd[-1] - cd[0]), 1e-4 * cd[0])  # PISO keeps the steady flow
        for force in ("lift", "drag"):
            total = h.column(rows, f"fluid.{force}_all")
            parts = h.column(rows, f"fluid.{force}_cylinder") + h.column(rows, f"fluid.{force}_channel")
            self.assertLess(abs(total - parts).max(), 1e-12 * abs(total).max())

    def run_shedding(self, name, sets, t_end):
        tmp = h.workdir(f"channel-{name}")
        out = os.path.join(tmp, "run")
        extra = []
        for s in sets + [f"time.steps={round(t_end / 0.002)}"]:
            extra += ["--set", s]
        with h.Netns() as ns:
            r = h.run(os.path.join(CASES, "channel_cylinder.yaml"), out, *extra, ns=ns, timeout=900)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        return h.read_csv(os.path.join(out, "monitors.csv"))

    def test_periodic_shedding_at_re_100_as_the_case_runs_it(self):
        # cases/channel_cylinder.yaml as it is (BDF2, SIMPLEC iterated each step, Δt 0.002),
        # to t = 5.2: periodic from t = 4. This grid's errors to t = 6.4 (docs/fluid.md):
        # St -1.8 %, C_D max +1.1 %, C_L max +4.4 %.
        s = shedding(self.run_shedding("simplec", [], 5.2), 4.0)
        print(f"2D-2, SIMPLEC: St {s['st']:.4f} (0.295-0.305), C_D max {s['cd_max']:.4f} (3.22-3.24), "
              f"C_L max {s['cl_max']:.4f} (0.99-1.01), {s['periods']} periods")
        self.assertGreaterEqual(s["periods"], 3)
        self.assertLess(abs(s["st"] / 0.30 - 1), 0.035)
        self.assertLess(abs(s["cd_max"] / 3.23 - 1), 0.025)
        self.assertLess(abs(s["cl_max"] / 1.00 - 1), 0.08)

    def test_default_piso_sheds_without_tuning(self):
        # The same with the flow settings left to their defaults (PISO, 4 correctors,
        # backward Euler, correctors chosen from the grid): stable and periodic (measured to
        # t = 8: St -5.0 %, C_D max +1.1 %, C_L max +9.1 %; its first-order time error, and
        # backward Euler's, take their share: docs/fluid.md).
        s = shedding(self.run_shedding("piso", ["nodes.fluid.flow={density: 1.0, viscosity: 0.001}"], 4.6), 3.6)
        print(f"2D-2, default PISO: St {s['st']:.4f}, C_D max {s['cd_max']:.4f}, C_L max {s['cl_max']:.4f}, {s['periods']} periods")
        self.assertGreaterEqual(s["periods"], 2)
        self.assertLess(abs(s["st"] / 0.30 - 1), 0.07)
        self.assertLess(abs(s["cd_max"] / 3.23 - 1), 0.03)
        self.assertLess(abs(s["cl_max"] / 1.00 - 1), 0.15)


if __name__ == "__main__":
    unittest.main(verbosity=2)

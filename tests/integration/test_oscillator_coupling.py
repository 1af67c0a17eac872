"""Coupled oscillators through separate processes over DDS, against the monolithic
solution of the same discrete equations and against the exact solution."""
import math
import os
import unittest

import numpy as np

import harness as h


def coupled_history(rows):
    return np.column_stack([h.column(rows, "fluid.x"), h.column(rows, "structure.x")])


class ImplicitCoupling(unittest.TestCase):
    def run_case(self, ns, tmp, name, **sections):
        case = h.oscillator_case(**sections)
        out = os.path.join(tmp, name)
        result = h.run(h.write_case(tmp, case, f"{name}.yaml"), out, ns=ns)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        return case, out

    def test_implicit_matches_monolithic_and_acceleration_saves_iterations(self):
        tmp = h.workdir("implicit")
        totals = {}
        with h.Netns() as ns:
            for method, omega in [("constant", 0.5), ("aitken", 0.5), ("iqn-ils", 0.5)]:
                case, out = self.run_case(ns, tmp, method,
                                          coupling={"acceleration": {"method": method, "omega": omega}})
                rows = h.read_csv(os.path.join(out, "monitors.csv"))
                self.assertEqual(len(rows), case["time"]["steps"] + 1)
                reference = h.monolithic_newmark(case)
                error = np.max(np.abs(coupled_history(rows) - reference))
                print(f"{method}: max |partitioned - monolithic| = {error:.3e}")
                self.assertLess(error, 1e-10, method)
                totals[method] = int(h.column(rows, "iterations")[1:].sum())
        print("coupling iterations over 100 steps:", totals)
        self.assertLess(totals["aitken"], totals["constant"])
        self.assertLess(totals["iqn-ils"], totals["constant"])

    def test_iqn_ils_reuse_of_past_steps_saves_iterations(self):
        tmp = h.workdir("reuse")
        totals = {}
        with h.Netns() as ns:
            for reuse in (0, 4):
                case, out = self.run_case(ns, tmp, f"reuse{reuse}", coupling={
                    "predictor": "linear",
                    "acceleration": {"method": "iqn-ils", "omega": 0.5, "reuse": reuse}})
                rows = h.read_csv(os.path.join(out, "monitors.csv"))
                self.assertLess(np.max(np.abs(coupled_history(rows) - h.monolithic_newmark(case))), 1e-10)
                totals[reuse] = int(h.column(rows, "iterations")[1:].sum())
        print("IQN-ILS iterations over 100 steps, reuse 0 vs 4:", totals)
        self.assertLess(totals[4], totals[0])


class ExplicitCoupling(unittest.TestCase):
    def errors(self, predictor):
        tmp = h.workdir(f"explicit-{predictor}")
        errors = []
        with h.Netns() as ns:
            for dt in (0.004, 0.002, 0.001, 0.0005):
                steps = int(round(0.5 / dt))
                case = h.oscillator_case(time={"dt": dt, "steps": steps},
                                         coupling={"scheme": "serial-explicit", "predictor": predictor})
                out = os.path.join(tmp, f"dt{dt}")
                result = h.run(h.write_case(tmp, case, f"dt{dt}.yaml"), out, ns=ns)
                self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
                rows = h.read_csv(os.path.join(out, "monitors.csv"))
                self.assertTrue(all(r["iterations"] == "1" for r in rows))
                exact = h.exact_solution(case, h.column(rows, "time"))
                errors.append(np.max(np.abs(coupled_history(rows) - exact)))
        orders = [math.log2(errors[i] / errors[i + 1]) for i in range(len(errors) - 1)]
        print(f"serial-explicit, predictor {predictor}: errors {['%.3e' % e for e in errors]}, "
              f"observed orders {['%.2f' % o for o in orders]}")
        return orders

    def test_staggered_scheme_is_first_order(self):
        for order in self.errors("none"):
            self.assertGreater(order, 0.85)
            self.assertLess(order, 1.25)

    def test_linear_predictor_makes_it_second_order(self):
        for order in self.errors("linear"):
            self.assertGreater(order, 1.8)
            self.assertLess(order, 2.3)


if __name__ == "__main__":
    unittest.main(verbosity=2)

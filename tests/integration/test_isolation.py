"""Runs are reproducible bit for bit, parallel runs do not see each other, the default
DDS profile keeps traffic on loopback, and Ctrl-C tears every process down."""
import os
import re
import signal
import subprocess
import time
import unittest

import harness as h


def history_bytes(output):
    with open(os.path.join(output, "monitors.csv"), "rb") as a, open(os.path.join(output, "iterations.csv"), "rb") as b:
        return a.read(), b.read()


CASE_A = h.oscillator_case(time={"dt": 0.01, "steps": 300})
CASE_B = h.oscillator_case(time={"dt": 0.01, "steps": 300},
                           coupling={"acceleration": {"method": "aitken"}},
                           nodes={"structure": {**h.OSCILLATORS["nodes"]["structure"], "mass": 0.8}})


class Isolation(unittest.TestCase):
    def test_two_runs_of_a_case_give_bitwise_identical_histories(self):
        tmp = h.workdir("repro")
        case = h.write_case(tmp, CASE_A)
        with h.Netns() as ns:
            for name in ("first", "second"):
                result = h.run(case, os.path.join(tmp, name), ns=ns)
                self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        first, second = history_bytes(os.path.join(tmp, "first")), history_bytes(os.path.join(tmp, "second"))
        self.assertGreater(len(first[0]), 1000)
        self.assertEqual(first, second)

    def test_parallel_runs_on_one_domain_match_the_runs_alone(self):
        tmp = h.workdir("parallel")
        a, b = h.write_case(tmp, CASE_A, "a.yaml"), h.write_case(tmp, CASE_B, "b.yaml")
        # Force one DDS domain so that only the run partitions keep the runs apart.
        with h.Netns() as ns:
            for case, name in ((a, "a-alone"), (b, "b-alone")):
                self.assertEqual(h.run(case, os.path.join(tmp, name), "--domain", "42", ns=ns).returncode, 0)
            pa = h.start(a, os.path.join(tmp, "a-parallel"), "--domain", "42", ns=ns)
            pb = h.start(b, os.path.join(tmp, "b-parallel"), "--domain", "42", ns=ns)
            self.assertEqual(pa.wait(timeout=120), 0, pa.text())
            self.assertEqual(pb.wait(timeout=120), 0, pb.text())
        self.assertEqual(history_bytes(os.path.join(tmp, "a-alone")), history_bytes(os.path.join(tmp, "a-parallel")))
        self.assertEqual(history_bytes(os.path.join(tmp, "b-alone")), history_bytes(os.path.join(tmp, "b-parallel")))
        self.assertNotEqual(history_bytes(os.path.join(tmp, "a-alone")), history_bytes(os.path.join(tmp, "b-alone")))

    def test_default_profile_binds_loopback_only_and_ctrl_c_stops_everything(self):
        # Deliberately outside a private namespace: on a host with external interfaces
        # the default profile itself must keep every socket on 127.0.0.1.
        tmp = h.workdir("loopback")
        case = h.write_case(tmp, h.oscillator_case(time={"dt": 0.001, "steps": 200000}))
        out = os.path.join(tmp, "out")
        proc = h.start(case, out)
        try:
            h.wait_for_rows(out, 20, proc)
            pids = h.processes(out)["pids"]
            sockets = subprocess.run(["ss", "-uanp"], capture_output=True, text=True, check=True).stdout
            ours = [line for line in sockets.splitlines()
                    if any(f"pid={pid}," in line for pid in pids.values())]
            self.assertGreaterEqual(len(ours), len(pids), sockets)
            for line in ours:
                local = line.split()[3]
                self.assertTrue(re.match(r"127\.0\.0\.1:\d+$", local), f"socket not on loopback: {line}")
        finally:
            proc.send_signal(signal.SIGINT)
            started = time.time()
            code = proc.wait(timeout=30)
        self.assertEqual(code, 130)
        self.assertLess(time.time() - started, 10)
        for name, pid in pids.items():
            self.assertFalse(h.alive(pid), f"{name} (pid {pid}) survived Ctrl-C")


if __name__ == "__main__":
    unittest.main(verbosity=2)

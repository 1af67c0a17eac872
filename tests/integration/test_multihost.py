"""A run split over two network namespaces joined by a veth pair (two 'machines')
gives the same history as the run on one machine."""
import os
import subprocess
import time
import unittest

import harness as h


class VethPair:
    """Two namespaces joined by veth, addresses on a private /30; removed afterwards."""

    def __init__(self):
        tag = f"{os.getpid() % 10000}"
        self.a, self.b = f"partita-ma{tag}", f"partita-mb{tag}"
        self.addr_a, self.addr_b = "10.254.77.1", "10.254.77.2"

    def __enter__(self):
        sh = lambda *c: subprocess.run(list(c), check=True)
        sh("ip", "netns", "add", self.a)
        sh("ip", "netns", "add", self.b)
        sh("ip", "link", "add", f"va{os.getpid() % 10000}", "netns", self.a, "type", "veth",
           "peer", "name", f"vb{os.getpid() % 10000}", "netns", self.b)
        for ns, dev, addr in ((self.a, f"va{os.getpid() % 10000}", self.addr_a),
                              (self.b, f"vb{os.getpid() % 10000}", self.addr_b)):
            sh("ip", "-n", ns, "link", "set", "lo", "up")
            sh("ip", "-n", ns, "addr", "add", f"{addr}/30", "dev", dev)
            sh("ip", "-n", ns, "link", "set", dev, "up")
        # Fast DDS drops a whitelisted interface that has no carrier yet: wait for it.
        deadline = time.time() + 10
        for ns, dev in ((self.a, f"va{os.getpid() % 10000}"), (self.b, f"vb{os.getpid() % 10000}")):
            while "LOWER_UP" not in subprocess.run(["ip", "-n", ns, "link", "show", "dev", dev],
                                                   capture_output=True, text=True).stdout:
                if time.time() > deadline:
                    raise AssertionError(f"veth {dev} in {ns} did not come up")
                time.sleep(0.05)
        return self

    def __exit__(self, *exc):
        for ns in (self.a, self.b):
            for pid in subprocess.run(["ip", "netns", "pids", ns], capture_output=True, text=True).stdout.split():
                try:
                    os.kill(int(pid), 9)
                except ProcessLookupError:
                    pass
            subprocess.run(["ip", "netns", "del", ns], check=False)  # deletes the veth pair too
        return False


@unittest.skipUnless(h.IS_ROOT, "creating network namespaces needs root (CI runs as root)")
class TwoMachines(unittest.TestCase):
    def test_split_run_matches_local_run(self):
        tmp = h.workdir("multihost")
        case = h.write_case(tmp, h.oscillator_case(time={"dt": 0.01, "steps": 200}))
        with h.Netns() as ns:
            local = h.run(case, os.path.join(tmp, "local"), ns=ns)
        self.assertEqual(local.returncode, 0, local.stdout + local.stderr)
        run_id = f"multihost-{os.getpid()}"
        with VethPair() as net:
            here = h.start(case, os.path.join(tmp, "machine-a"), "--run-id", run_id, "--only", "coordinator,fluid",
                           "--host-address", net.addr_a, "--peers", net.addr_b,
                           ns=type("ns", (), {"prefix": ["ip", "netns", "exec", net.a]})())
            there = h.start(case, os.path.join(tmp, "machine-b"), "--run-id", run_id, "--only", "structure",
                            "--host-address", net.addr_b, "--peers", net.addr_a,
                            ns=type("ns", (), {"prefix": ["ip", "netns", "exec", net.b]})())
            self.assertEqual(here.wait(timeout=120), 0, here.text())
            self.assertEqual(there.wait(timeout=60), 0, there.text())
        structure_log = h.log(os.path.join(tmp, "machine-b"), "structure")
        self.assertIn("stopped by the coordinator", structure_log)
        for name in ("monitors.csv", "iterations.csv"):
            with open(os.path.join(tmp, "local", name), "rb") as a, \
                    open(os.path.join(tmp, "machine-a", name), "rb") as b:
                self.assertEqual(a.read(), b.read(), name)


if __name__ == "__main__":
    unittest.main(verbosity=2)

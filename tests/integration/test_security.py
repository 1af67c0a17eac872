"""DDS Security (`partita keys`, `partita run --secure`): a run whose processes hold
identities of the run's CA works as a plain one, bit for bit; a participant without an
identity, or with one of another CA in a run node's name, cannot even match a reader of
the run — it can neither command nor eavesdrop — and the run ends normally. The
shared-memory segments every local user can read (/dev/shm, mode 0644) carry a plain
run's samples in clear, the run id among them, and a secure run's only encrypted."""
import os
import stat
import sys
import subprocess
import unittest

import harness as h

INTRUDER = os.path.join(h.BIN, "inject_control")


def segments_holding(marker):
    """The Fast DDS shared-memory segments in /dev/shm whose bytes contain `marker`."""
    found = []
    for name in os.listdir("/dev/shm"):
        if not name.startswith("fastrtps_") or name.endswith("_el"):
            continue
        try:
            with open(os.path.join("/dev/shm", name), "rb") as f:
                if marker in f.read():
                    found.append(name)
        except OSError:  # a segment that went away while listed
            pass
    return found


def keys(folder, *args):
    r = subprocess.run([sys.executable, h.PARTITA, "keys", folder, *args], capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise AssertionError(r.stdout + r.stderr)
    return r.stdout


class Security(unittest.TestCase):
    def test_a_secure_run_matches_the_plain_one_and_keeps_intruders_out(self):
        tmp = h.workdir("secure")
        # Long enough (about 20 s on an idle machine, 0.002 s a step) to outlast the two
        # intruders' 4-s waits: at 4 000 steps a clean-clone CI saw it end before them.
        case = h.write_case(tmp, h.oscillator_case(time={"dt": 0.001, "steps": 10000}))
        site, other = os.path.join(tmp, "keys"), os.path.join(tmp, "other-keys")
        said = keys(site, "--case", case)
        self.assertIn("coordinator, fluid, structure", said)
        self.assertEqual(stat.S_IMODE(os.stat(os.path.join(site, "ca_key.pem")).st_mode), 0o600)
        self.assertEqual(stat.S_IMODE(os.stat(os.path.join(site, "fluid_key.pem")).st_mode), 0o600)
        keys(other, "fluid")  # a certificate in a run node's name, from another CA
        plain, secure = os.path.join(tmp, "plain"), os.path.join(tmp, "secure")
        run_id, plain_id = f"secure-{os.getpid()}", f"plain-{os.getpid()}"
        with h.Netns() as ns:
            proc = h.start(case, plain, "--run-id", plain_id, ns=ns)
            h.wait_for_rows(plain, 50, proc)
            # the check can see clear text: the plain run's samples carry its run id
            self.assertTrue(segments_holding(plain_id.encode()), "no segment holds the plain run's id")
            proc.wait(timeout=300)
            self.assertEqual(proc.returncode, 0, proc.text()[-3000:])
            proc = h.start(case, secure, "--secure", site, "--run-id", run_id, ns=ns)
            h.wait_for_rows(secure, 50, proc)
            tries = {"no identity": [],
                     "another CA's 'fluid'": ["--dds-profile", os.path.join(other, "fluid.xml"),
                                              "--dds-profile-name", "partita_secure"]}
            for what, profile in tries.items():
                r = subprocess.run(ns.prefix + [INTRUDER, "--run-id", run_id, "--kind", "stop", "--wait", "4"] + profile,
                                   capture_output=True, text=True, timeout=60)
                self.assertEqual(r.returncode, 1, f"{what}: {r.stdout + r.stderr}")
                self.assertIn("no reader in run", r.stdout + r.stderr, what)
            self.assertEqual(segments_holding(run_id.encode()), [], "the secure run's id readable in /dev/shm")
            self.assertIsNone(proc.poll(), "the secure run ended early:\n" + proc.text()[-2000:])
            proc.wait(timeout=300)
        self.assertEqual(proc.returncode, 0, proc.text()[-3000:])
        with open(os.path.join(plain, "monitors.csv")) as f, open(os.path.join(secure, "monitors.csv")) as g:
            self.assertEqual(g.read(), f.read())  # encryption changes nothing that is computed

    def test_a_process_without_an_identity_is_named(self):
        tmp = h.workdir("secure-missing")
        case = h.write_case(tmp, h.oscillator_case())
        site = os.path.join(tmp, "keys")
        keys(site, "coordinator", "fluid")
        r = h.run(case, os.path.join(tmp, "out"), "--secure", site)
        self.assertEqual(r.returncode, 2)
        self.assertIn(f"--secure {site}: no identity for 'structure' there (create it with: scripts/partita keys {site} "
                      "structure)", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)

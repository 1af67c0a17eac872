"""Running a peer or a Partita program for a benchmark: wall time and peak memory of the
whole process tree (the MPI ranks under mpirun count together)."""
import os
import shutil
import subprocess
import sys
import threading
import time


def tree_rss_kib(pid):
    """Resident memory of a process and all its descendants (the MPI ranks under mpirun)."""
    children = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    stat = f.read()
                children.setdefault(int(stat[stat.rindex(")") + 2:].split()[1]), []).append(int(d))
            except (OSError, ValueError, IndexError):
                pass
    total, stack = 0, [pid]
    while stack:
        p = stack.pop()
        try:
            with open(f"/proc/{p}/status") as f:
                total += next((int(l.split()[1]) for l in f if l.startswith("VmRSS:")), 0)
        except OSError:
            pass
        stack.extend(children.get(p, []))
    return total


def run_measured(argv, log, cwd=None, env=None, who="benchmark"):
    """Run a process to a log; return (wall seconds, peak resident MiB, its output). The peak
    is the larger of the kernel's (the largest single process) and the process tree's sum
    sampled every 0.2 s (what two MPI ranks hold together). A failure stops the script with
    `who`, the command and the log's end."""
    with open(log, "w") as out:
        t0 = time.monotonic()
        p = subprocess.Popen(argv, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT, text=True)
        peak = [0]
        done = threading.Event()

        def sample():  # not p.poll(): it would reap the child before os.wait4 below
            while not done.wait(0.2):
                peak[0] = max(peak[0], tree_rss_kib(p.pid))

        sampler = threading.Thread(target=sample, daemon=True)
        sampler.start()
        _, status, usage = os.wait4(p.pid, 0)
        done.set()
        p.returncode = os.waitstatus_to_exitcode(status)
        wall = time.monotonic() - t0
        sampler.join()
    with open(log) as f:
        text = f.read()
    if p.returncode != 0:
        sys.exit(f"{who}: {' '.join(argv)} failed (log {log}):\n{text[-3000:]}")
    return wall, max(usage.ru_maxrss, peak[0]) / 1024.0, text


def foam_decomposition(procs):
    """system/decomposeParDict's body for `procs` OpenFOAM ranks. Debian's OpenFOAM 1912
    ships scotch and metis as stubs only: a geometric split into slabs in z."""
    return f"numberOfSubdomains {procs}; method simple; simpleCoeffs {{ n (1 1 {procs}); delta 0.001; }}\n"


def foam_parallel(application, procs, who="benchmark"):
    """The command that runs an OpenFOAM application on `procs` MPI ranks (after decomposePar)."""
    if shutil.which("mpirun") is None:
        sys.exit(f"{who}: {procs} ranks need mpirun (Debian's openmpi-bin)")
    return ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(procs), application, "-parallel"]

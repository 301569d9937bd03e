#!/usr/bin/env python3
"""`flurry farm slurm --sweep` on a real single-node Slurm (tests/farm/slurm_cluster.py): a sweep
of 1 scene x 2 methods x 2 dts x 2 seeds is 8 array tasks of `flurry bench accuracy`, gathered
after them into sweep.csv (one row a run, scene and seed in front) and sweep.png; then
`flurry farm status` says all done.

    sweep_test.py FLURRY_BINARY SOURCE_DIR
"""
import csv
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from slurm_cluster import cluster_or_skip  # noqa: E402

flurry, source = sys.argv[1], sys.argv[2]
# Seconds the whole sweep may take through Slurm: 8 runs of about 0.3 s each, 2 at a time, the
# gather and its chart; measured about 10 s here.
SWEEP_S = 60
METHODS, DTS, SEEDS = ["symplectic_euler", "rk4"], [0.01, 0.005], [1, 2]


def check(condition, message, out=None):
    if condition:
        return
    print("FAILED: " + message)
    logs = os.path.join(out, "logs") if out else None
    for name in sorted(os.listdir(logs)) if logs and os.path.isdir(logs) else []:
        with open(os.path.join(logs, name), errors="replace") as f:
            print(f"--- {name}:\n{f.read()[-2000:]}")
    sys.exit(1)


def main():
    with cluster_or_skip() as cluster, tempfile.TemporaryDirectory() as work:
        os.chmod(work, 0o755)
        sweep = os.path.join(work, "sweep.toml")
        with open(sweep, "w") as f:
            f.write(f'scenes = ["{source}/scenes/oscillator.toml"]\n'
                    f"methods = {METHODS!r}\ndts = {DTS!r}\nseeds = {SEEDS!r}\nuntil = 1.0\n"
                    .replace("'", '"'))
        out = os.path.join(work, "out")
        plan = subprocess.run([flurry, "farm", "slurm", "--sweep", sweep, "-o", out,
                               "--throttle", "2"], capture_output=True, text=True)
        check(plan.returncode == 0, f"farm slurm --sweep: {plan.stderr}")
        command = plan.stdout.strip().splitlines()[-1]
        start = time.monotonic()
        cluster.shell(command, cwd=work)
        cluster.wait_idle(SWEEP_S)
        print(f"sweep through Slurm: {time.monotonic() - start:.1f} s")
        check(os.path.exists(os.path.join(out, "sweep.csv")), "no sweep.csv", out)
        with open(os.path.join(out, "sweep.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        runs = sorted((r["scene"], r["method"], float(r["dt"]), int(r["seed"])) for r in rows)
        want = sorted(("oscillator", m, dt, s) for m in METHODS for dt in DTS for s in SEEDS)
        check(runs == want, f"sweep.csv's runs {runs}, not {want}", out)
        check(all(r["blew_up"] == "0" and float(r["error_final"]) >= 0 for r in rows),
              "a run blew up or has no error", out)
        check(os.path.getsize(os.path.join(out, "sweep.png")) > 0, "no sweep.png", out)
        status = subprocess.run([flurry, "farm", "status", out], capture_output=True, text=True)
        check(status.returncode == 0, f"farm status exits {status.returncode}:\n{status.stdout}")
        print("PASSED: 8 runs gathered into sweep.csv and sweep.png; status all done")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""IPOPT's solve time (solution.json's summary.solve_time_s) of one task through two or more
`jumpopt` binaries, in turns so that a busy machine slows them alike: for comparing builds
(e.g. the libraries with and without -fPIC, docs/python.md "Build time").

    python3 bench/cli_solve_time.py --rounds 40 OLD/apps/jumpopt/jumpopt build/apps/jumpopt/jumpopt
"""

import argparse
import json
import os
import statistics
import subprocess
import tempfile

TASK = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "tasks",
                    "single_leg_max_height.yaml")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binaries", nargs="+", help="jumpopt executables")
    parser.add_argument("--rounds", type=int, default=40)
    parser.add_argument("--task", default=TASK)
    parser.add_argument("--knots", default="60")
    args = parser.parse_args()
    times = {exe: [] for exe in args.binaries}
    with tempfile.TemporaryDirectory() as out:
        for _ in range(args.rounds):
            for exe in args.binaries:
                subprocess.run([exe, "solve", args.task, "--knots", args.knots, "--no-report",
                                "--no-verify", "-o", out], capture_output=True, check=True)
                with open(os.path.join(out, "solution.json")) as f:
                    times[exe].append(json.load(f)["summary"]["solve_time_s"])
    for exe, t in times.items():
        print(f"median {1e3 * statistics.median(t):7.1f} ms  min {1e3 * min(t):7.1f} ms  {exe}")


if __name__ == "__main__":
    main()

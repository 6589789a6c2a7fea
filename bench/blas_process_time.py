#!/usr/bin/env python3
"""Whole `jumpopt solve` processes (--no-verify --no-report) under three BLAS set-ups, in turns so
that a busy machine slows them alike: the reference BLAS only (JUMPOPT_OPENBLAS empty), the
default (OpenBLAS for MUMPS's large products, src/solve/ipopt/blas_dispatch.cpp) and OpenBLAS for
every product (Debian's openblas-serial folder first on LD_LIBRARY_PATH, as if it were the
system's libblas.so.3). Prints the medians of the process's wall and CPU time (user + system),
IPOPT's solve time, the iterations and the objective (bench/README.md, "BLAS").

    python3 bench/blas_process_time.py build/apps/jumpopt/jumpopt 5 examples/tasks/single_leg_max_height.yaml
"""
import json, os, resource, statistics, subprocess, sys, tempfile, time

OPENBLAS_DIR = "/usr/lib/x86_64-linux-gnu/openblas-serial"
SETUPS = {
    "reference": {"JUMPOPT_OPENBLAS": ""},
    "default": {},
    "openblas-all": {"JUMPOPT_OPENBLAS": "", "LD_LIBRARY_PATH": OPENBLAS_DIR},
}


def main():
    exe, rounds, tasks = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    for task in tasks:
        runs = {name: [] for name in SETUPS}
        with tempfile.TemporaryDirectory() as out:
            for _ in range(rounds):
                for name, extra in SETUPS.items():
                    env = dict(os.environ, **extra)
                    before = resource.getrusage(resource.RUSAGE_CHILDREN)
                    start = time.perf_counter()
                    subprocess.run([exe, "solve", task, "--no-report", "--no-verify", "-o", out],
                                   env=env, capture_output=True, check=True)
                    wall = time.perf_counter() - start
                    after = resource.getrusage(resource.RUSAGE_CHILDREN)
                    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
                    with open(os.path.join(out, "solution.json")) as f:
                        s = json.load(f)["summary"]
                    runs[name].append((wall, cpu, s["solve_time_s"], s["iterations"], s["objective"]))
        for name, r in runs.items():
            median = lambda i: 1e3 * statistics.median(x[i] for x in r)
            print(f"{os.path.basename(task):32s} {name:12s} wall {median(0):8.1f} ms  CPU "
                  f"{median(1):8.1f} ms  solve {median(2):8.1f} ms  iterations "
                  f"{sorted(set(x[3] for x in r))}  objective {r[0][4]:.9g}", flush=True)


if __name__ == "__main__":
    main()

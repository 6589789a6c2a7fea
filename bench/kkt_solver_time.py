#!/usr/bin/env python3
"""MUMPS against the knot KKT solver (docs/kkt.md) on whole `jumpopt solve` processes, in turns
so that a busy machine slows them alike: JUMPOPT_LINEAR_SOLVER=mumps, then =knot, for every task,
R rounds. Prints per task and solver the medians of IPOPT's CPU time without function
evaluations (`--print-level 5`'s "Total CPU secs in IPOPT (w/o function evaluations)") and of the
process's CPU time (user + system), the iterations, the status, the objective and whether the knot
solve fell back to MUMPS (docs/kkt.md, "Measured").

    python3 bench/kkt_solver_time.py build/apps/jumpopt/jumpopt 3 \\
        examples/tasks/single_leg_max_height.yaml:15 examples/tasks/biped_vertical_flat.yaml

A task given as FILE:N is solved with `--knots N`.
"""
import json, os, re, resource, statistics, subprocess, sys, tempfile

SOLVERS = ("mumps", "knot")
IPOPT_CPU = re.compile(r"Total CPU secs in IPOPT \(w/o function evaluations\)\s*=\s*([0-9.eE+-]+)")


def run(exe, task, knots, solver, out):
    command = [exe, "solve", task, "--no-report", "--no-verify", "--print-level", "5", "-o", out]
    if knots:
        command += ["--knots", knots]
    env = dict(os.environ, JUMPOPT_LINEAR_SOLVER=solver)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(command, env=env, capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    # A solve that fell back to MUMPS prints IPOPT's summary twice: the sum is what it cost.
    ipopt_cpu = sum(float(x) for x in IPOPT_CPU.findall(done.stdout))
    with open(os.path.join(out, "solution.json")) as f:
        summary = json.load(f)["summary"]
    fallback = "solved again with MUMPS" in summary.get("message", "")
    return ipopt_cpu, cpu, summary["iterations"], summary["status"], summary["objective"], fallback


def main():
    exe, rounds, tasks = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    for spec in tasks:
        task, _, knots = spec.partition(":")
        runs = {name: [] for name in SOLVERS}
        with tempfile.TemporaryDirectory() as out:
            for _ in range(rounds):
                for name in SOLVERS:
                    runs[name].append(run(exe, task, knots, name, out))
        for name, r in runs.items():
            median = lambda i: 1e3 * statistics.median(x[i] for x in r)
            print(f"{os.path.basename(task):32s} N={knots or '-':4s} {name:6s} IPOPT CPU "
                  f"{median(0):9.1f} ms  process CPU {median(1):9.1f} ms  iterations "
                  f"{sorted(set(x[2] for x in r))}  status {sorted(set(x[3] for x in r))}  "
                  f"objective {r[0][4]:.9g}  fallback {any(x[5] for x in r)}", flush=True)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Runs two Google Benchmark programs in turns, ROUNDS times each, on one filter, so that a busy
machine slows them alike (for example bench_solve of a build before and after a change). Prints
per benchmark the median CPU and real time of each and, for solves, the IPOPT iterations (the
"iterations" counter replaces Google Benchmark's own in the JSON) and the CPU time per iteration.

    python3 bench/compare_bench_builds.py OLD/bench/bench_solve build/bench/bench_solve REGEX 3
"""
import json, statistics, subprocess, sys, tempfile
before, after, flt, rounds = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
runs = {before: [], after: []}
for _ in range(rounds):
    for exe in (before, after):
        with tempfile.NamedTemporaryFile(suffix=".json") as f:
            subprocess.run([exe, f"--benchmark_filter={flt}", f"--benchmark_out={f.name}",
                            "--benchmark_out_format=json"], capture_output=True, check=True)
            runs[exe].append(json.load(open(f.name))["benchmarks"])
for name in [b["name"] for b in runs[before][0]]:
    cells = [f"{name:40s}"]
    for exe in (before, after):
        bs = [b for r in runs[exe] for b in r if b["name"] == name]
        cpu = statistics.median(b["cpu_time"] for b in bs)
        real = statistics.median(b["real_time"] for b in bs)
        cell = f"CPU {cpu:9.3f} real {real:9.3f} {bs[0]['time_unit']}"
        if "ms_per_iteration" in bs[0]:
            its = sorted(set(int(b["iterations"]) for b in bs))
            cell += f" it {its} CPU/it {cpu / its[0]:.3f}"
        cells.append(cell)
    print(" | ".join(cells), flush=True)

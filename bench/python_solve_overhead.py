#!/usr/bin/env python3
"""What a Python call adds to a solve: jumpopt.solve on the paper's max-height task (N = 15,
verified), timed whole from Python, against the library's study::solveVerified timed in C++
inside the same call (Result._solve_seconds). The difference of each pair is the Python
overhead: the task handle, the options from the keyword arguments (study::optionsFor
included), the GIL release and the Result object. Pairs cancel the solve's own variation,
which on a busy machine is far larger than the overhead. For reference it also times the C++
calls alone (study::optionsFor + study::solveVerified, as the README's C++ example), in turns
with the Python calls.

    PYTHONPATH=build/python python3 bench/python_solve_overhead.py [--rounds 30]
"""

import argparse
import os
import statistics
import time

import jumpopt
from jumpopt import _jumpopt

TASK = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "tasks",
                    "single_leg_max_height.yaml")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=30, help="solves of each kind")
    args = parser.parse_args()
    task = jumpopt.Task.load(TASK)
    jumpopt.solve(task)  # warm up: first-call costs (libraries, caches) are not the overhead
    whole, inner, cpp_alone = [], [], []
    for _ in range(args.rounds):
        start = time.perf_counter()
        result = jumpopt.solve(task)
        whole.append(time.perf_counter() - start)
        inner.append(result._solve_seconds)
        cpp_alone.extend(_jumpopt._time_solves(task._handle, 1))
    overhead = [w - i for w, i in zip(whole, inner)]
    solve = statistics.median(inner)
    print(f"task            {task.name}, N = {task.knots}, verified, {args.rounds} rounds")
    print(f"jumpopt.solve   median {1e3 * statistics.median(whole):.3f} ms")
    print(f"  of it solving median {1e3 * solve:.3f} ms (study::solveVerified, timed in C++)")
    print(f"  overhead      median {1e3 * statistics.median(overhead):.3f} ms, max "
          f"{1e3 * max(overhead):.3f} ms = {100 * statistics.median(overhead) / solve:.3f} % "
          f"(max {100 * max(overhead) / solve:.3f} %) of the solve")
    print(f"C++ calls alone median {1e3 * statistics.median(cpp_alone):.3f} ms")


if __name__ == "__main__":
    main()

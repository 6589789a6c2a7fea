#!/usr/bin/env python3
"""The paper's Fig. 8 from Python: the least energy of a jump and its cost of transport eta
against the jump height (Sec. IV-C), a sweep of the minimum-energy task over goal_height.

    python3 examples/python/fig8_energy_eta.py                 # the paper's range, N = 60
    python3 examples/python/fig8_energy_eta.py --knots 15 --values 0.4:0.8:0.2 -o fig8.png

Each point is warm-started from its neighbour; the sweep's files go to --sweep-dir (resumable:
run the same command again after Ctrl-C).
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy  # noqa: E402

import jumpopt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TASK = os.path.join(HERE, "..", "tasks", "single_leg_min_energy.yaml")


def grid(text):
    """START:STOP:STEP (STOP included) as values."""
    start, stop, step = (float(v) for v in text.split(":"))
    return numpy.round(numpy.arange(start, stop + step / 2, step), 12)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--values", default="0.30:1.05:0.025", help="goal heights START:STOP:STEP [m]")
    parser.add_argument("--knots", type=int, help="N (default: the task's, 60)")
    parser.add_argument("--sweep-dir", default="out/python_fig8", help="the sweep's folder")
    parser.add_argument("-o", "--output", default="out/python_fig8/fig8.png", help="the figure")
    args = parser.parse_args()

    task = jumpopt.Task.load(TASK)
    if args.knots:
        task.set("knots", args.knots)
    heights = grid(args.values)
    rows = jumpopt.sweep(task, "goal_height", heights, output=args.sweep_dir, resume=True,
                         progress=lambda p: print(f"[{p['done']}/{p['total']}] h = {p['value']:.3f} m: "
                                                  f"{p['status']}, E = {p['energy']:.3f} J", flush=True))
    solved = [r for r in rows if r["status"] == "solved"]
    h = numpy.array([r["value"] for r in solved])
    energy = numpy.array([r["energy"] for r in solved])
    simulated = numpy.array([r["simulated_energy"] for r in solved])
    eta = numpy.array([r["eta"] for r in solved])

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6, 6))
    top.plot(h, energy, "o-", label="NLP, eq. (13)")
    top.plot(h, simulated, "x--", label="simulated")
    top.set_ylabel("least energy [J]")
    top.legend()
    bottom.plot(h, eta, "o-")
    bottom.set_xlabel("jump height h [m]")
    bottom.set_ylabel("cost of transport η [-]")
    fig.suptitle(f"Fig. 8: minimum-energy jumps, N = {task.knots}")
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    fig.savefig(args.output, dpi=120)
    best = solved[int(numpy.nanargmin(eta))] if solved else None
    print(f"{len(solved)} of {len(rows)} points solved; figure {args.output}")
    if best:
        print(f"least eta {best['eta']:.4f} at h = {best['value']:.3f} m")


if __name__ == "__main__":
    main()

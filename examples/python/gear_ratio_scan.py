#!/usr/bin/env python3
"""A design study from Python: how high the paper's leg jumps (Sec. IV-B, the max-height task)
with another gear ratio. A higher gear ratio gives more joint torque and less joint speed
(eq. 17); the scan finds where the trade-off peaks.

    python3 examples/python/gear_ratio_scan.py                        # gamma = 12 ... 36
    python3 examples/python/gear_ratio_scan.py --ratios 16,24,32 -o gear.png
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import jumpopt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TASK = os.path.join(HERE, "..", "tasks", "single_leg_max_height.yaml")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ratios", default="12,16,20,24,28,32,36", help="gear ratios V1,V2,...")
    parser.add_argument("-o", "--output", default="out/python_gear_ratio.png", help="the figure")
    args = parser.parse_args()

    ratios = [float(v) for v in args.ratios.split(",")]
    predicted, simulated = [], []
    print(f"{'gamma':>6} {'status':>8} {'h_max NLP':>10} {'simulated':>10} {'T [ms]':>7}")
    for ratio in ratios:
        task = jumpopt.Task.load(TASK)
        task.set("gear_ratio", ratio)  # every motor's; its motor-side limits stay
        result = jumpopt.solve(task)
        s = result.summary
        predicted.append(s["h_max_predicted"])
        simulated.append(s["h_max_simulated"])
        print(f"{ratio:6.1f} {result.status:>8} {s['h_max_predicted']:10.4f} "
              f"{s['h_max_simulated'] or float('nan'):10.4f} {1000 * s['T']:7.1f}")

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(ratios, predicted, "o-", label="NLP")
    ax.plot(ratios, simulated, "x--", label="simulated")
    ax.set_xlabel("gear ratio γ [-]")
    ax.set_ylabel("h_max [m] (body, eq. 11)")
    ax.legend()
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    fig.savefig(args.output, dpi=120)
    best = max(range(len(ratios)), key=lambda i: predicted[i])
    print(f"highest jump {predicted[best]:.4f} m at gamma = {ratios[best]:g}; figure {args.output}")


if __name__ == "__main__":
    main()

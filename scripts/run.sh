#!/usr/bin/env bash
# Sets up the machine, builds jumpopt (Release, in build/) and runs the main job: the paper's
# single-DOF leg maximum-height jump (Sec. IV-B): the global search of the maximum-torque jump
# over the foot position p and the initial body height z[1] (the paper's Fig. 7), the simulated
# jump at the paper's optimum p = 7.75 cm, z[1] = 3 cm, and the trajectory optimizer's solution
# (`jumpopt solve`) with its open-loop verification and its HTML report.
# Results go to out/ (OUT overrides it).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${OUT:-out}

bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DJUMPOPT_BUILD_IPOPT=ON
cmake --build build -j "${JOBS:-2}" --target jumpopt
jumpopt=build/apps/jumpopt/jumpopt

echo "== the robot"
"${jumpopt}" model describe robots/single_dof_leg.yaml
echo
echo "== global search of the maximum-torque jump (paper Fig. 7), eq. (11) body height"
"${jumpopt}" search robots/single_dof_leg.yaml --metric body -o "${out}/search"
echo
echo "== the jump at the paper's optimum, simulated to the apex"
"${jumpopt}" simulate robots/single_dof_leg.yaml --p 0.0775 --z1 0.03 --until apex -o "${out}/jump"
echo
echo "== the optimized jump (paper Sec. IV-B): the NLP on IPOPT, verified by simulation"
# The paper's task file is N = 15; N = 60 brings the NLP's prediction within 0.2 % of what the
# simulator gives (N = 15: 3.2 %), for half a second of solving.
"${jumpopt}" solve examples/tasks/single_leg_max_height.yaml --knots 60 -o "${out}/solve"
echo
echo "results: ${out}/search/, ${out}/jump/, ${out}/solve/ (solution.json, knots.csv, torque.csv, simulation.*)"
echo "report of the paper's max-height jump (open in a browser): $(realpath "${out}/solve/report.html")"

#!/usr/bin/env bash
# Sets up the machine, builds jumpopt (Release, in build/) and runs the main job: the paper's
# single-DOF leg maximum-height jump (Sec. IV-B). Until the trajectory optimizer lands, the main
# job is what verifies it: the global search of the maximum-torque jump over the foot position p
# and the initial body height z[1] (the paper's Fig. 7), then the full simulation of the jump at
# the paper's optimum p = 7.75 cm, z[1] = 3 cm, through take-off to the apex.
# Results go to out/ (OUT overrides it).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${OUT:-out}

bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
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
echo "results: ${out}/search/search.csv, ${out}/search/search.json, ${out}/jump/simulation.csv, ${out}/jump/simulation.json"
echo "report of the paper's max-height jump (open in a browser): $(realpath "${out}/jump/report.html")"

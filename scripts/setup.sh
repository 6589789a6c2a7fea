#!/usr/bin/env bash
# Installs the Debian 12 packages jumpopt needs to build, test and run. Idempotent: installs only
# what is missing (and runs apt-get update only then), non-interactive, quiet unless it fails.
# Needs root, or sudo.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  clang-format                   # the test command checks the formatting (.clang-format)
  clang lld                      # the fuzz harnesses (fuzz/): libFuzzer is clang's
  libeigen3-dev libboost-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  coinor-libipopt-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib  # python/, its tests
  liburdfdom-dev libtinyxml2-dev  # URDF import (urdfdom) and export (tinyxml2)
  gnuplot-nox fonts-dejavu-core  # the report's figures (jumpopt report), and their font
  chromium                       # the report tests render the HTML page headless
  libmujoco-dev libqhull-dev  # jumpopt::mujoco: MJCF export, `jumpopt validate`
  libmatio-dev python3-scipy  # jumpopt::mat: --mat (.mat results), and their scipy loadmat test
  slurm-wlm munge             # tests/slurm: scripts/slurm/ on a single-node cluster
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "${package}" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("${package}")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup.sh: all ${#packages[@]} Debian packages are installed"
  exit 0
fi

if [[ ${EUID} -eq 0 ]]; then
  as_root=()
elif command -v sudo >/dev/null; then
  as_root=(sudo)
else
  echo "setup.sh: missing packages (${missing[*]}) and neither root nor sudo" >&2
  exit 1
fi

echo "setup.sh: installing ${missing[*]}"
log=$(mktemp)
trap 'rm -f "${log}"' EXIT
export DEBIAN_FRONTEND=noninteractive
if ! { "${as_root[@]}" apt-get update -q &&
       "${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"; } \
     >"${log}" 2>&1 </dev/null; then
  cat "${log}" >&2
  echo "setup.sh: apt-get failed (output above)" >&2
  exit 1
fi
echo "setup.sh: done"

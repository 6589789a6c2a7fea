# Source it from the repository: `source scripts/python_env.sh`. Installs the Debian packages
# (scripts/setup.sh), builds the Python package into build/python (Release; BUILD overrides the
# folder, JOBS the parallelism) and exports PYTHONPATH so that Debian's python3 imports jumpopt:
#
#   source scripts/python_env.sh && python3 -c "import jumpopt; print(jumpopt.__file__)"
#
# No pip, no download: the package is this build tree's (an installed one lives under
# PREFIX/lib/python3.X/site-packages after `cmake --install build --prefix PREFIX`).
# Sourced, it must not end the caller's shell: errors return instead of exiting.
jumpopt_python_env() {
  local root build
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd) || return 1
  build=${BUILD:-${root}/build}
  bash "${root}/scripts/setup.sh" || return 1
  cmake -S "${root}" -B "${build}" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DJUMPOPT_BUILD_PYTHON=ON -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null || return 1
  cmake --build "${build}" -j "${JOBS:-2}" --target jumpopt_python || return 1
  export PYTHONPATH="${build}/python${PYTHONPATH:+:${PYTHONPATH}}"
  echo "python_env.sh: PYTHONPATH=${PYTHONPATH}"
  if [[ "$(command -v python3)" != /usr/bin/python3 ]]; then
    echo "python_env.sh: note: python3 here is $(command -v python3); the package is built for" \
         "/usr/bin/python3 (Debian's, with NumPy)" >&2
  fi
}
jumpopt_python_env

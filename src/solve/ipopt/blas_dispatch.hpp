#pragma once
/// @file
/// Which BLAS serves MUMPS's matrix products (dgemm_): the system's libblas.so.3 for small
/// products, OpenBLAS, loaded on the first large one, for the rest. Internal to the IPOPT
/// adapter; blas_dispatch.cpp says why and how.

#include <cstdint>

namespace jumpopt::blas_dispatch {

/// Products of at least this many multiply-adds (m n k) go to OpenBLAS when it is installed.
/// No example task of the single leg or the two-DOF leg has one (their largest are 2.6e4 to
/// 8.8e4), so they never load OpenBLAS and keep the reference BLAS's results bit for bit (the
/// figures of docs/ and the tests were measured with it); at 1e4 the quadruped would gain 31 %
/// instead of 14 %, but every task would load OpenBLAS. The biped and the quadruped send 45 % and
/// 75 % of their dgemm work (bench/README.md, "BLAS").
inline constexpr double kLargeProduct = 1e5;

/// The file loaded when the environment does not name one: Debian's libopenblas0-serial
/// (scripts/setup.sh installs it and keeps the system's alternative on the reference BLAS).
inline constexpr const char* kDefaultOpenBlas =
    "/usr/lib/x86_64-linux-gnu/openblas-serial/libopenblas.so.0";

/// The environment variable that names another OpenBLAS file, or switches it off when empty.
inline constexpr const char* kEnvironmentVariable = "JUMPOPT_OPENBLAS";

/// dgemm_ calls served in this process so far, by where they went.
struct Counts {
  std::int64_t reference = 0;
  std::int64_t openblas = 0;
  bool openblas_loaded = false;
};
Counts counts();

}  // namespace jumpopt::blas_dispatch

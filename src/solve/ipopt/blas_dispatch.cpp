#include "blas_dispatch.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>

// MUMPS spends most of its time in dgemm_ on the robots with many joints: 37 % of the
// quadruped's Hermite–Simpson solve under `perf` with Debian's reference BLAS, whose dgemm is a
// plain triple loop. OpenBLAS's is several times faster on those products, but loading the
// library (35 MB) costs a few milliseconds in every process, which the paper's N = 15 solve
// (about 20 ms) notices, and its other rounding sends the gait along another path (72 IPOPT
// iterations instead of 63). Installed as the system's libblas.so.3 it would cost both in every
// jumpopt process, and change the BLAS of every other program on the machine.
//
// So this file defines dgemm_ in the program itself. MUMPS calls dgemm_ through its procedure
// linkage table and a definition in the executable takes precedence over libblas.so.3's (ELF
// symbol interposition, as for Ipopt::CpuTime in ipopt_process.cpp; src/solve/ipopt/
// CMakeLists.txt makes the linker keep and export it). Products below kLargeProduct go to the
// next dgemm_ in the search order (the system's libblas.so.3, whichever BLAS that is); the first
// larger one loads OpenBLAS with dlopen, and the larger ones go there from then on. A program
// whose problems are small never loads it, and a machine without it keeps the reference BLAS.
// Results differ from the reference BLAS's only by rounding (both compute the same products).
//
// The threshold is by size, not by problem, so one solve may use both libraries; each product is
// computed by one of them whole, so every product is still a correctly computed matrix product.

namespace {

/// BLAS's dgemm with the two hidden string lengths gfortran passes after the arguments.
using Dgemm = void(const char*, const char*, const int*, const int*, const int*, const double*,
                   const double*, const int*, const double*, const int*, const double*, double*,
                   const int*, std::size_t, std::size_t);

struct Dispatch {
  std::atomic<bool> openblas_loaded{false};
  std::atomic<std::int64_t> reference_calls{0};
  std::atomic<std::int64_t> openblas_calls{0};
};

Dispatch& dispatch() {
  static Dispatch d;
  return d;
}

/// The dgemm_ after the program's own: the system's libblas.so.3. Every program that links
/// MUMPS has one, so a missing one is a broken installation.
Dgemm* referenceDgemm() {
  static Dgemm* const next = reinterpret_cast<Dgemm*>(dlsym(RTLD_NEXT, "dgemm_"));
  if (next == nullptr) std::abort();
  return next;
}

/// OpenBLAS's dgemm_, loaded on first use; null when it is switched off or not installed (then
/// every product stays on the reference BLAS, as before this file existed).
Dgemm* openblasDgemm() {
  static Dgemm* const fast = [] {
    const char* named = std::getenv(jumpopt::blas_dispatch::kEnvironmentVariable);
    const char* path = named != nullptr ? named : jumpopt::blas_dispatch::kDefaultOpenBlas;
    if (*path == '\0') return static_cast<Dgemm*>(nullptr);
    // RTLD_LOCAL: OpenBLAS's symbols stay out of the global scope, so that nothing else in the
    // process (LAPACK, MUMPS's other BLAS calls) changes library.
    void* library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (library == nullptr) return static_cast<Dgemm*>(nullptr);
    return reinterpret_cast<Dgemm*>(dlsym(library, "dgemm_"));
  }();
  return fast;
}

}  // namespace

namespace jumpopt::blas_dispatch {

Counts counts() {
  Dispatch& d = dispatch();
  return {d.reference_calls.load(), d.openblas_calls.load(), d.openblas_loaded.load()};
}

}  // namespace jumpopt::blas_dispatch

extern "C" void dgemm_(const char* transa, const char* transb, const int* m, const int* n,
                       const int* k, const double* alpha, const double* a, const int* lda,
                       const double* b, const int* ldb, const double* beta, double* c,
                       const int* ldc, std::size_t transa_length, std::size_t transb_length) {
  Dispatch& d = dispatch();
  const double products = static_cast<double>(*m) * static_cast<double>(*n) * *k;
  Dgemm* target = nullptr;
  if (products >= jumpopt::blas_dispatch::kLargeProduct) {
    target = openblasDgemm();
    if (target != nullptr) {
      d.openblas_loaded.store(true, std::memory_order_relaxed);
      d.openblas_calls.fetch_add(1, std::memory_order_relaxed);
    }
  }
  if (target == nullptr) {
    target = referenceDgemm();
    d.reference_calls.fetch_add(1, std::memory_order_relaxed);
  }
  target(transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc, transa_length,
         transb_length);
}

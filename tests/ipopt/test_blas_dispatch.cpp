// The program's dgemm_ (src/solve/ipopt/blas_dispatch.cpp): it is the one MUMPS finds, small
// products stay on the system's BLAS, large ones go to OpenBLAS when it is installed, and both
// compute the product.
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "blas_dispatch.hpp"

extern "C" void dgemm_(const char* transa, const char* transb, const int* m, const int* n,
                       const int* k, const double* alpha, const double* a, const int* lda,
                       const double* b, const int* ldb, const double* beta, double* c,
                       const int* ldc, std::size_t transa_length, std::size_t transb_length);

namespace {

using namespace jumpopt;

/// C = A B for square matrices of side `side` (column-major, A(i, j) = i + 2j mod 7 - 3 and
/// B(i, j) = i - j mod 5 - 2) through dgemm_, and the largest difference from the plain triple
/// loop. The entries are small whole numbers, so every product and sum is exact in double in
/// any order: both BLAS libraries must give the loop's result exactly.
double largestErrorOfAProduct(int side) {
  const std::size_t count = static_cast<std::size_t>(side) * side;
  std::vector<double> a(count), b(count), c(count, 0.0);
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      a[i + j * side] = (i + 2 * j) % 7 - 3;
      b[i + j * side] = (i + 5 * side - j) % 5 - 2;
    }
  const double one = 1.0, zero = 0.0;
  dgemm_("N", "N", &side, &side, &side, &one, a.data(), &side, b.data(), &side, &zero, c.data(),
         &side, 1, 1);
  double largest = 0.0;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      double expected = 0.0;
      for (int l = 0; l < side; ++l) expected += a[i + l * side] * b[l + j * side];
      largest = std::max(largest, std::abs(c[i + j * side] - expected));
    }
  return largest;
}

// A program that links MUMPS has the system's BLAS loaded behind its own dgemm_; this test does
// not link MUMPS, so it loads libblas.so.3 itself, before any dgemm_ call looks for it.
const bool kSystemBlasLoaded = dlopen("libblas.so.3", RTLD_NOW | RTLD_GLOBAL) != nullptr;

bool openblasExpected() {
  const char* named = std::getenv(blas_dispatch::kEnvironmentVariable);
  if (named != nullptr) return *named != '\0' && std::filesystem::exists(named);
  return std::filesystem::exists(blas_dispatch::kDefaultOpenBlas);
}

// What MUMPS's procedure linkage table resolves dgemm_ to: the first definition in the global
// scope, which must be the program's (else MUMPS bypasses the dispatch silently).
TEST(BlasDispatch, TheProgramsDgemmIsTheOneSharedLibrariesFind) {
  ASSERT_TRUE(kSystemBlasLoaded) << dlerror();
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "dgemm_"), reinterpret_cast<void*>(&dgemm_));
  EXPECT_NE(dlsym(RTLD_NEXT, "dgemm_"), nullptr) << "no system BLAS behind it";
}

TEST(BlasDispatch, SmallProductsStayOnTheSystemBlas) {
  const blas_dispatch::Counts before = blas_dispatch::counts();
  EXPECT_EQ(largestErrorOfAProduct(8), 0.0);  // 512 multiply-adds
  const blas_dispatch::Counts after = blas_dispatch::counts();
  EXPECT_EQ(after.reference, before.reference + 1);
  EXPECT_EQ(after.openblas, before.openblas);
}

TEST(BlasDispatch, LargeProductsGoToOpenBlasWhenItIsInstalled) {
  const int side = 64;  // 262 144 multiply-adds, above kLargeProduct
  static_assert(64.0 * 64.0 * 64.0 >= blas_dispatch::kLargeProduct);
  const blas_dispatch::Counts before = blas_dispatch::counts();
  EXPECT_EQ(largestErrorOfAProduct(side), 0.0);
  const blas_dispatch::Counts after = blas_dispatch::counts();
  if (openblasExpected()) {
    EXPECT_EQ(after.openblas, before.openblas + 1);
    EXPECT_TRUE(after.openblas_loaded);
  } else {
    EXPECT_EQ(after.reference, before.reference + 1);
    EXPECT_FALSE(after.openblas_loaded);
  }
}

}  // namespace

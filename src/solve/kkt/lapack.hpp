#pragma once
/// @file
/// The few LAPACK and BLAS routines the block factorization calls, declared by hand: Debian's
/// liblapack-dev installs no C header for the Fortran interface (LAPACKE is another package).
/// Every argument is passed by address, matrices are column-major, integers are 32-bit (the
/// reference LAPACK's default, and IPOPT's ipfint).

extern "C" {
/// Bunch–Kaufman factorization of a symmetric matrix (1×1 and 2×2 pivots).
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work,
             const int* lwork, int* info);
/// Solve with the factor of dsytrf_.
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info);
/// C = alpha op(A) op(B) + beta C.
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
            const double* beta, double* c, const int* ldc);
/// y = alpha op(A) x + beta y.
void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
            const int* lda, const double* x, const int* incx, const double* beta, double* y,
            const int* incy);
}

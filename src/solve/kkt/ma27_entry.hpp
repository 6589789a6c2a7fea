#pragma once
/// @file
/// The knot solver (block_ldlt.hpp) behind HSL MA27's four Fortran entry points, with MA27's
/// arguments and the meaning IPOPT 3.11's Ma27TSolverInterface gives them, so that IPOPT's HSL
/// loader can be handed these functions (LSL_setMA27, HSLLoader.h) and IPOPT then runs with
/// `linear_solver ma27` on this solver. Only what that interface reads is served:
/// - analyse (ma27ad): INFO(1) = 0, INFO(5) = the reals the factor needs in A (the entries only:
///   the factor lives in C++ objects), INFO(6) = the integers it needs in IW; NSTEPS = 1. The
///   analysis is kept in a registry under an id written into IKEEP.
/// - factor (ma27bd): CNTL(1) is the pivot tolerance u. INFO(1) = 0, or 3 with INFO(2) = the rank
///   for a singular matrix, or -3 with INFO(2) = the LIW needed; INFO(15) = the number of
///   negative eigenvalues (IPOPT's inertia check); INFO(12), INFO(13) (compressions) = 0;
///   MAXFRT = 1. The id is copied into IW, where the solve finds it.
/// - solve (ma27cd): RHS is overwritten by the solution.
/// IPOPT never frees what MA27 keeps in its arrays, so the registry keeps the 16 analyses used
/// last and drops older ones: a process that solves many problems does not grow. (Solves with
/// IPOPT run one at a time in this library, ipopt_solver.cpp; the registry is locked anyway.)

#include "block_ldlt.hpp"

extern "C" {
void jumpopt_kkt_ma27id(int* icntl, double* cntl);
void jumpopt_kkt_ma27ad(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw,
                        int* ikeep, int* iw1, int* nsteps, int* iflag, int* icntl, double* cntl,
                        int* info, double* ops);
void jumpopt_kkt_ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la,
                        int* iw, int* liw, int* ikeep, int* nsteps, int* maxfrt, int* iw1,
                        int* icntl, double* cntl, int* info);
void jumpopt_kkt_ma27cd(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt,
                        double* rhs, int* iw1, int* nsteps, int* icntl, double* cntl);
}

namespace jumpopt::kkt {

/// Statistics of the last factorization through jumpopt_kkt_ma27bd (for tests and benchmarks).
struct Ma27Statistics {
  int factorizations = 0;  ///< since the process started
  int delayed_pivots = 0;  ///< in the last one
  int largest_front = 0;   ///< in the last one
  int blocks = 0;          ///< of the last one's analysis
  int border = 0;          ///< of the last one's analysis
};
Ma27Statistics lastMa27Statistics();

}  // namespace jumpopt::kkt

#pragma once
// Sparse matrices in face addressing (diagonal per cell, one upper and one lower
// coefficient per interior face) and the Krylov solvers the flow solver uses on them:
// conjugate gradients with diagonal-based incomplete Cholesky (DIC) for the symmetric
// pressure equation, BiCGStab with diagonal-based incomplete LU (DILU) for momentum.
#include <string>
#include <vector>

namespace partita::fluid {

struct LduMatrix {
  const std::vector<int>* owner = nullptr;      // face -> row of upper / column of lower
  const std::vector<int>* neighbour = nullptr;
  std::vector<double> diag, upper, lower;       // A[o][n] = upper[f], A[n][o] = lower[f]
  void resize(std::size_t cells, std::size_t faces);
  void zero();
  void multiply(const std::vector<double>& x, std::vector<double>& y) const;
  // b - A x
  void residual(const std::vector<double>& x, const std::vector<double>& b, std::vector<double>& r) const;
};

struct SolveResult {
  int iterations = 0;
  double initial_residual = 0, final_residual = 0;  // normalized as OpenFOAM does (|b - Ax| / scale)
  bool converged = false;
};

struct SolverControl {
  double tolerance = 1e-8;      // absolute, on the normalized residual
  double relative = 0.0;        // stop when final/initial is below this
  int max_iterations = 1000;
};

// Normalization: sum |b - Ax| / (sum |Ax - A xavg| + |b - A xavg| + tiny), the OpenFOAM
// convention, so that tolerances mean the same on any grid.
SolveResult solve_pcg_dic(const LduMatrix& A, std::vector<double>& x, const std::vector<double>& b, const SolverControl& c);
SolveResult solve_bicgstab_dilu(const LduMatrix& A, std::vector<double>& x, const std::vector<double>& b,
                                const SolverControl& c);

}  // namespace partita::fluid

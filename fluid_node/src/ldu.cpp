#include "partita/fluid/ldu.hpp"

#include <cmath>
#include <numeric>

namespace partita::fluid {

void LduMatrix::resize(std::size_t cells, std::size_t faces) {
  diag.assign(cells, 0.0);
  upper.assign(faces, 0.0);
  lower.assign(faces, 0.0);
}

void LduMatrix::zero() {
  std::fill(diag.begin(), diag.end(), 0.0);
  std::fill(upper.begin(), upper.end(), 0.0);
  std::fill(lower.begin(), lower.end(), 0.0);
}

void LduMatrix::multiply(const std::vector<double>& x, std::vector<double>& y) const {
  const auto& o = *owner;
  const auto& n = *neighbour;
  y.resize(diag.size());
  if (cell_faces) {
    const std::size_t N = diag.size();
#pragma omp parallel for schedule(static) if (N >= kParallelCells)
    for (std::size_t c = 0; c < N; ++c) {
      double s = diag[c] * x[c];
      cell_faces->for_faces(
          c, [&](std::size_t f) { s += lower[f] * x[static_cast<std::size_t>(o[f])]; },
          [&](std::size_t f) { s += upper[f] * x[static_cast<std::size_t>(n[f])]; });
      y[c] = s;
    }
    return;
  }
  for (std::size_t c = 0; c < diag.size(); ++c) y[c] = diag[c] * x[c];
  for (std::size_t f = 0; f < upper.size(); ++f) {
    y[static_cast<std::size_t>(o[f])] += upper[f] * x[static_cast<std::size_t>(n[f])];
    y[static_cast<std::size_t>(n[f])] += lower[f] * x[static_cast<std::size_t>(o[f])];
  }
}

void LduMatrix::residual(const std::vector<double>& x, const std::vector<double>& b, std::vector<double>& r) const {
  multiply(x, r);
  for (std::size_t c = 0; c < r.size(); ++c) r[c] = b[c] - r[c];
}

namespace {
double sum_abs(const std::vector<double>& v) {
  double s = 0;
  for (const double x : v) s += std::abs(x);
  return s;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

double normalization(const LduMatrix& A, const std::vector<double>& x, const std::vector<double>& b,
                     const std::vector<double>& Ax) {
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  thread_local std::vector<double> ones, Am;  // kept between calls: no allocation per solve
  ones.assign(x.size(), mean);
  A.multiply(ones, Am);
  double s = 0;
  for (std::size_t c = 0; c < x.size(); ++c) s += std::abs(Ax[c] - Am[c]) + std::abs(b[c] - Am[c]);
  return s + 1e-20;
}

// Reciprocal diagonal of the incomplete factorization that keeps the diagonal only:
// rD_n -= lower_f upper_f / rD_o in face order (owner < neighbour, sorted by owner).
const std::vector<double>& incomplete_diagonal(const LduMatrix& A) {
  thread_local std::vector<double> rD;
  rD = A.diag;
  const auto& o = *A.owner;
  const auto& n = *A.neighbour;
  for (std::size_t f = 0; f < A.upper.size(); ++f)
    rD[static_cast<std::size_t>(n[f])] -= A.lower[f] * A.upper[f] / rD[static_cast<std::size_t>(o[f])];
  for (auto& d : rD) d = 1.0 / d;
  return rD;
}

// w = (L D^-1 + I)... : forward and backward sweeps of the DIC/DILU preconditioner.
void precondition(const LduMatrix& A, const std::vector<double>& rD, const std::vector<double>& r, std::vector<double>& w) {
  const auto& o = *A.owner;
  const auto& n = *A.neighbour;
  const std::size_t nf = A.upper.size();
  for (std::size_t c = 0; c < r.size(); ++c) w[c] = rD[c] * r[c];
  for (std::size_t f = 0; f < nf; ++f) {
    const auto on = static_cast<std::size_t>(o[f]), nn = static_cast<std::size_t>(n[f]);
    w[nn] -= rD[nn] * A.lower[f] * w[on];
  }
  for (std::size_t f = nf; f-- > 0;) {
    const auto on = static_cast<std::size_t>(o[f]), nn = static_cast<std::size_t>(n[f]);
    w[on] -= rD[on] * A.upper[f] * w[nn];
  }
}
// Residual r = b - A x, its normalization and the initial SolveResult.
SolveResult start(const LduMatrix& A, const std::vector<double>& x, const std::vector<double>& b, std::vector<double>& r,
                  double& scale) {
  thread_local std::vector<double> Ax;
  A.multiply(x, Ax);
  r.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) r[i] = b[i] - Ax[i];
  scale = normalization(A, x, b, Ax);
  SolveResult res;
  res.initial_residual = res.final_residual = sum_abs(r) / scale;
  return res;
}
}  // namespace

SolveResult solve_pcg_dic(const LduMatrix& A, std::vector<double>& x, const std::vector<double>& b, const SolverControl& c) {
  const std::size_t N = x.size();
  thread_local std::vector<double> r, w, p, q;
  w.resize(N);
  p.assign(N, 0.0);
  q.resize(N);
  double scale = 1;
  SolveResult res = start(A, x, b, r, scale);
  if (res.initial_residual < c.tolerance) return res.converged = true, res;
  const auto& rD = incomplete_diagonal(A);
  double rho_old = 1.0;
  for (res.iterations = 1; res.iterations <= c.max_iterations; ++res.iterations) {
    precondition(A, rD, r, w);
    const double rho = dot(w, r);
    const double beta = res.iterations == 1 ? 0.0 : rho / rho_old;
    for (std::size_t i = 0; i < N; ++i) p[i] = w[i] + beta * p[i];
    A.multiply(p, q);
    const double alpha = rho / dot(p, q);
    for (std::size_t i = 0; i < N; ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
    rho_old = rho;
    res.final_residual = sum_abs(r) / scale;
    if (res.final_residual < c.tolerance || res.final_residual < c.relative * res.initial_residual) {
      res.converged = true;
      return res;
    }
  }
  res.iterations = c.max_iterations;
  return res;
}

SolveResult solve_bicgstab_dilu(const LduMatrix& A, std::vector<double>& x, const std::vector<double>& b,
                                const SolverControl& c) {
  const std::size_t N = x.size();
  thread_local std::vector<double> r, r0, p, v, y, s, z, t;
  p.assign(N, 0.0);
  v.assign(N, 0.0);
  y.resize(N);
  s.resize(N);
  z.resize(N);
  t.resize(N);
  double scale = 1;
  SolveResult res = start(A, x, b, r, scale);
  if (res.initial_residual < c.tolerance) return res.converged = true, res;
  const auto& rD = incomplete_diagonal(A);
  r0 = r;
  double rho = 1, alpha = 1, omega = 1;
  for (res.iterations = 1; res.iterations <= c.max_iterations; ++res.iterations) {
    const double rho_new = dot(r0, r);
    if (rho_new == 0.0) break;
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
    for (std::size_t i = 0; i < N; ++i) p[i] = r[i] + beta * (p[i] - omega * v[i]);
    precondition(A, rD, p, y);
    A.multiply(y, v);
    alpha = rho / dot(r0, v);
    for (std::size_t i = 0; i < N; ++i) s[i] = r[i] - alpha * v[i];
    if (sum_abs(s) / scale < c.tolerance) {
      for (std::size_t i = 0; i < N; ++i) x[i] += alpha * y[i];
      res.final_residual = sum_abs(s) / scale;
      res.converged = true;
      return res;
    }
    precondition(A, rD, s, z);
    A.multiply(z, t);
    const double tt = dot(t, t);
    omega = tt > 0 ? dot(t, s) / tt : 0.0;
    for (std::size_t i = 0; i < N; ++i) {
      x[i] += alpha * y[i] + omega * z[i];
      r[i] = s[i] - omega * t[i];
    }
    res.final_residual = sum_abs(r) / scale;
    if (res.final_residual < c.tolerance || res.final_residual < c.relative * res.initial_residual) {
      res.converged = true;
      return res;
    }
    if (omega == 0.0) break;
  }
  res.iterations = std::min(res.iterations, c.max_iterations);
  return res;
}

}  // namespace partita::fluid

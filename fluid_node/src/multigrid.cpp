#include "partita/fluid/multigrid.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace partita::fluid {
namespace {
// Reductions over fixed chunks, summed in chunk order: the same for any number of threads.
constexpr std::size_t kChunk = 4096;
// Loops over fewer rows run on one thread: on the coarse levels waking the other threads
// costs more than the work, and spinning threads take the core from other processes.
constexpr int kParallelRows = 16384;
template <typename F>
double chunked_sum(std::size_t n, F term) {
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<double> part(chunks, 0.0);
#pragma omp parallel for schedule(static) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    double s = 0;
    for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) s += term(i);
    part[c] = s;
  }
  double total = 0;
  for (const double p : part) total += p;
  return total;
}
double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return chunked_sum(a.size(), [&](std::size_t i) { return a[i] * b[i]; });
}
double sum_abs(const std::vector<double>& v) {
  return chunked_sum(v.size(), [&](std::size_t i) { return std::abs(v[i]); });
}
constexpr int kBlockCells = 32768;  // smaller blocks weaken the smoother (33 instead of 29 CG iterations at 2048)
constexpr int kCoarsest = 48;
// Piecewise-constant prolongation under-corrects smooth errors; a fixed over-correction
// (the same every cycle, so the preconditioner stays symmetric) restores most of it.
constexpr double kCorrectionScale = 1.8;  // measured: 56 -> 27 CG iterations per step, 3-D cavity 48^3

// Pairs every cell with its unpaired neighbour of largest |coefficient| (or joins the
// group of its strongest paired neighbour); returns cell -> group.
std::vector<int> pair_cells(int n, const std::vector<int>& row, const std::vector<int>& col, const std::vector<double>& val) {
  std::vector<int> group(static_cast<std::size_t>(n), -1);
  int ng = 0;
  for (int i = 0; i < n; ++i) {
    if (group[static_cast<std::size_t>(i)] >= 0) continue;
    int best = -1, joined = -1;
    double wbest = -1, wjoin = -1;
    for (int k = row[static_cast<std::size_t>(i)]; k < row[static_cast<std::size_t>(i) + 1]; ++k) {
      const int j = col[static_cast<std::size_t>(k)];
      const double w = std::abs(val[static_cast<std::size_t>(k)]);
      if (group[static_cast<std::size_t>(j)] < 0 && w > wbest) wbest = w, best = j;
      if (group[static_cast<std::size_t>(j)] >= 0 && w > wjoin) wjoin = w, joined = j;
    }
    if (best >= 0) {
      group[static_cast<std::size_t>(i)] = group[static_cast<std::size_t>(best)] = ng++;
    } else if (joined >= 0) {
      group[static_cast<std::size_t>(i)] = group[static_cast<std::size_t>(joined)];
    } else {
      group[static_cast<std::size_t>(i)] = ng++;
    }
  }
  return group;
}
}  // namespace

int Multigrid::blocks_of(int n) { return std::max(1, n / kBlockCells); }

// y = A x on a level (rows in parallel).
void Multigrid::multiply(const Level& L, const std::vector<double>& x, std::vector<double>& y) {
  y.resize(static_cast<std::size_t>(L.n));
#pragma omp parallel for schedule(static) if (L.n >= kParallelRows)
  for (int i = 0; i < L.n; ++i) {
    double s = L.diag[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)];
    for (int k = L.row[static_cast<std::size_t>(i)]; k < L.row[static_cast<std::size_t>(i) + 1]; ++k)
      s += L.val[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(L.col[static_cast<std::size_t>(k)])];
    y[static_cast<std::size_t>(i)] = s;
  }
}

void Multigrid::residual(const Level& L, const std::vector<double>& x, const std::vector<double>& b, std::vector<double>& r) {
  multiply(L, x, r);
#pragma omp parallel for schedule(static) if (L.n >= kParallelRows)
  for (int i = 0; i < L.n; ++i) r[static_cast<std::size_t>(i)] = b[static_cast<std::size_t>(i)] - r[static_cast<std::size_t>(i)];
}

// The coarse level's pattern for `group` (ng coarse cells), and F.to_coarse.
Multigrid::Level Multigrid::coarse_pattern(Level& F, const std::vector<int>& group, int ng) {
  Level C;
  C.n = ng;
  std::vector<std::vector<int>> cols(static_cast<std::size_t>(ng));
  for (int i = 0; i < F.n; ++i) {
    const int I = group[static_cast<std::size_t>(i)];
    for (int k = F.row[static_cast<std::size_t>(i)]; k < F.row[static_cast<std::size_t>(i) + 1]; ++k) {
      const int J = group[static_cast<std::size_t>(F.col[static_cast<std::size_t>(k)])];
      if (J != I) cols[static_cast<std::size_t>(I)].push_back(J);
    }
  }
  C.row.assign(static_cast<std::size_t>(ng) + 1, 0);
  for (int I = 0; I < ng; ++I) {
    auto& c = cols[static_cast<std::size_t>(I)];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    C.row[static_cast<std::size_t>(I) + 1] = C.row[static_cast<std::size_t>(I)] + static_cast<int>(c.size());
    C.col.insert(C.col.end(), c.begin(), c.end());
  }
  C.val.assign(C.col.size(), 0.0);
  C.diag.assign(static_cast<std::size_t>(ng), 0.0);
  F.to_coarse.assign(F.col.size(), 0);
  for (int i = 0; i < F.n; ++i) {
    const int I = group[static_cast<std::size_t>(i)];
    for (int k = F.row[static_cast<std::size_t>(i)]; k < F.row[static_cast<std::size_t>(i) + 1]; ++k) {
      const int J = group[static_cast<std::size_t>(F.col[static_cast<std::size_t>(k)])];
      if (J == I) {
        F.to_coarse[static_cast<std::size_t>(k)] = -1 - I;
      } else {
        const auto b = C.col.begin() + C.row[static_cast<std::size_t>(I)];
        const auto e = C.col.begin() + C.row[static_cast<std::size_t>(I) + 1];
        F.to_coarse[static_cast<std::size_t>(k)] = static_cast<int>(std::lower_bound(b, e, J) - C.col.begin());
      }
    }
  }
  return C;
}

// Coarse coefficients: sums of the fine ones (diagonal, and connections inside a group).
void Multigrid::scatter_values(const Level& F, const std::vector<int>& group, Level& C) {
  std::fill(C.val.begin(), C.val.end(), 0.0);
  std::fill(C.diag.begin(), C.diag.end(), 0.0);
  for (int i = 0; i < F.n; ++i) {
    C.diag[static_cast<std::size_t>(group[static_cast<std::size_t>(i)])] += F.diag[static_cast<std::size_t>(i)];
    for (int k = F.row[static_cast<std::size_t>(i)]; k < F.row[static_cast<std::size_t>(i) + 1]; ++k) {
      const int t = F.to_coarse[static_cast<std::size_t>(k)];
      if (t < 0) {
        C.diag[static_cast<std::size_t>(-1 - t)] += F.val[static_cast<std::size_t>(k)];
      } else {
        C.val[static_cast<std::size_t>(t)] += F.val[static_cast<std::size_t>(k)];
      }
    }
  }
}

void Multigrid::build(const LduMatrix& A, const std::vector<double>* weights) {
  levels_.clear();
  cells_ = A.diag.size();
  faces_ = A.upper.size();
  const auto& o = *A.owner;
  const auto& nb = *A.neighbour;
  // Level 0 in CSR.
  Level L0;
  L0.n = static_cast<int>(cells_);
  std::vector<int> count(cells_ + 1, 0);
  for (std::size_t f = 0; f < faces_; ++f) {
    ++count[static_cast<std::size_t>(o[f]) + 1];
    ++count[static_cast<std::size_t>(nb[f]) + 1];
  }
  std::partial_sum(count.begin(), count.end(), count.begin());
  L0.row = count;
  L0.col.assign(2 * faces_, 0);
  L0.val.assign(2 * faces_, 0.0);
  face_upper_.assign(faces_, 0);
  face_lower_.assign(faces_, 0);
  std::vector<int> fill(L0.row.begin(), L0.row.end() - 1);
  for (std::size_t f = 0; f < faces_; ++f) {
    const auto a = static_cast<std::size_t>(o[f]), b = static_cast<std::size_t>(nb[f]);
    face_upper_[f] = fill[a];
    L0.col[static_cast<std::size_t>(fill[a]++)] = static_cast<int>(b);
    face_lower_[f] = fill[b];
    L0.col[static_cast<std::size_t>(fill[b]++)] = static_cast<int>(a);
  }
  levels_.push_back(std::move(L0));
  // Agglomerate on a hierarchy of weights (the given ones, or the coefficients), summed
  // level to level as the coefficients will be; the coefficients come in at the end.
  update_values(A);
  if (weights)
    for (std::size_t f = 0; f < faces_; ++f)
      levels_[0].val[static_cast<std::size_t>(face_upper_[f])] = levels_[0].val[static_cast<std::size_t>(face_lower_[f])] =
          (*weights)[f];
  // Coarsen until small: each level pairs cells along their strongest connection twice
  // (about 4 fine cells per coarse cell).
  while (levels_.back().n > kCoarsest) {
    Level& F = levels_.back();
    std::vector<int> first = pair_cells(F.n, F.row, F.col, F.val);
    int n1 = 1 + *std::max_element(first.begin(), first.end());
    if (n1 >= F.n) break;  // nothing to agglomerate
    Level mid = coarse_pattern(F, first, n1);
    scatter_values(F, first, mid);
    const std::vector<int> second = pair_cells(mid.n, mid.row, mid.col, mid.val);
    F.group.resize(first.size());
    for (std::size_t i = 0; i < first.size(); ++i) F.group[i] = second[static_cast<std::size_t>(first[i])];
    const int ng = 1 + *std::max_element(F.group.begin(), F.group.end());
    Level C = coarse_pattern(F, F.group, ng);
    scatter_values(F, F.group, C);
    levels_.push_back(std::move(C));
  }
  update_values(A);
  for (auto& L : levels_) {
    L.r.assign(static_cast<std::size_t>(L.n), 0.0);
    L.x.assign(static_cast<std::size_t>(L.n), 0.0);
    L.b.assign(static_cast<std::size_t>(L.n), 0.0);
  }
}

void Multigrid::update_values(const LduMatrix& A) {
  Level& L0 = levels_[0];
  L0.diag = A.diag;
  for (std::size_t f = 0; f < faces_; ++f) {
    L0.val[static_cast<std::size_t>(face_upper_[f])] = A.upper[f];
    L0.val[static_cast<std::size_t>(face_lower_[f])] = A.lower[f];
  }
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l) scatter_values(levels_[l], levels_[l].group, levels_[l + 1]);
}

void Multigrid::gauss_seidel(Level& L, bool forward) {
  // Block Gauss-Seidel over a fixed number of contiguous blocks (by level size only): within
  // a block the latest values, across blocks the values from before the sweep. The blocks
  // run in parallel and the result is the same for any number of threads.
  const int nb = blocks_of(L.n);
  std::vector<double>& before = L.r;
  if (nb > 1) before = L.x;
#pragma omp parallel for schedule(static) if (nb > 1)
  for (int blk = 0; blk < nb; ++blk) {
    const int lo = static_cast<int>(static_cast<long>(blk) * L.n / nb), hi = static_cast<int>(static_cast<long>(blk + 1) * L.n / nb);
    auto row = [&](int i) {
      double s = L.b[static_cast<std::size_t>(i)];
      for (int k = L.row[static_cast<std::size_t>(i)]; k < L.row[static_cast<std::size_t>(i) + 1]; ++k) {
        const int j = L.col[static_cast<std::size_t>(k)];
        s -= L.val[static_cast<std::size_t>(k)] * (nb == 1 || (j >= lo && j < hi) ? L.x : before)[static_cast<std::size_t>(j)];
      }
      L.x[static_cast<std::size_t>(i)] = s / L.diag[static_cast<std::size_t>(i)];
    };
    if (forward) {
      for (int i = lo; i < hi; ++i) row(i);
    } else {
      for (int i = hi - 1; i >= lo; --i) row(i);
    }
  }
}

// x = M^-1 b on `level` with x starting at zero (b, x in the level's work vectors).
void Multigrid::vcycle(std::size_t l) {
  Level& L = levels_[l];
  std::fill(L.x.begin(), L.x.end(), 0.0);
  if (l + 1 == levels_.size()) {
    for (int s = 0; s < 20; ++s) {
      gauss_seidel(L, true);
      gauss_seidel(L, false);
    }
    return;
  }
  gauss_seidel(L, true);
  Level& C = levels_[l + 1];
  residual(L, L.x, L.b, L.r);
  std::fill(C.b.begin(), C.b.end(), 0.0);
  for (int i = 0; i < L.n; ++i) C.b[static_cast<std::size_t>(L.group[static_cast<std::size_t>(i)])] += L.r[static_cast<std::size_t>(i)];
  vcycle(l + 1);
  const double scale = kCorrectionScale;
#pragma omp parallel for schedule(static) if (L.n >= kParallelRows)
  for (int i = 0; i < L.n; ++i) L.x[static_cast<std::size_t>(i)] += scale * C.x[static_cast<std::size_t>(L.group[static_cast<std::size_t>(i)])];
  gauss_seidel(L, false);
}

SolveResult Multigrid::solve(const LduMatrix& A, std::vector<double>& x, const std::vector<double>& b, const SolverControl& c,
                             const std::vector<double>* weights, bool same_values) {
  if (levels_.empty() || A.diag.size() != cells_ || A.upper.size() != faces_)
    build(A, weights);
  else if (!same_values)
    update_values(A);
  const std::size_t N = x.size();
  auto& r = r_;
  auto& p = p_;
  auto& q = q_;
  auto& Ax = Ax_;
  r.resize(N);
  p.assign(N, 0.0);
  q.resize(N);
  A.multiply(x, Ax);
  for (std::size_t i = 0; i < N; ++i) r[i] = b[i] - Ax[i];
  // Normalization as the other solvers (ldu.cpp).
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(N);
  auto& ones = ones_;
  auto& Am = Am_;
  ones.assign(N, mean);
  A.multiply(ones, Am);
  double scale = 1e-20;
  for (std::size_t i = 0; i < N; ++i) scale += std::abs(Ax[i] - Am[i]) + std::abs(b[i] - Am[i]);
  SolveResult res;
  res.initial_residual = res.final_residual = sum_abs(r) / scale;
  if (res.initial_residual < c.tolerance) return res.converged = true, res;
  Level& L0 = levels_[0];
  double rho_old = 1.0;
  for (res.iterations = 1; res.iterations <= c.max_iterations; ++res.iterations) {
    L0.b = r;
    vcycle(0);
    const std::vector<double>& w = L0.x;
    const double rho = dot(w, r);
    const double beta = res.iterations == 1 ? 0.0 : rho / rho_old;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < N; ++i) p[i] = w[i] + beta * p[i];
    multiply(L0, p, q);
    const double alpha = rho / dot(p, q);
#pragma omp parallel for schedule(static)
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

}  // namespace partita::fluid

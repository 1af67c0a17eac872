#pragma once
// Fixed-point acceleration of the implicit coupling iteration x = H(x), where x is the
// feedback (lagged) field and H one pass through all solvers. With r_k = H(x_k) - x_k:
//   constant:  x_{k+1} = x_k + omega r_k
//   Aitken:    omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2
//              (Irons & Tuck; Kuettler & Wall 2008), omega_0 given at every step
//   IQN-ILS:   x_{k+1} = H(x_k) + W c,  c = argmin |V c + r_k|   (Degroote et al. 2009)
//              V, W: differences of residuals and of H outputs, newest first, with the
//              columns of the last `reuse` steps kept and near-dependent columns filtered.
// IQN-ILS on the residual is Anderson mixing with mixing parameter one.
#include <Eigen/Dense>

#include <deque>
#include <memory>
#include <string>

#include "partita/coupling/state_io.hpp"

namespace partita {

struct AccelerationOptions {
  std::string method = "constant";  // none | constant | aitken | iqn-ils
  double omega = 0.5;               // constant factor, or the first one of each step
  int reuse = 0;                    // IQN-ILS: past steps whose columns are kept
  int max_columns = 100;            // IQN-ILS: cap on the number of columns
  double filter = 1e-6;             // IQN-ILS: drop a column whose new direction is below filter*|column|
};

class Accelerator {
 public:
  virtual ~Accelerator() = default;
  // x: the value used in iteration k; y: H(x). Returns the value for iteration k+1.
  virtual Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& y) = 0;
  // Called when the step is accepted; the next call to next() starts a new step.
  virtual void end_step() = 0;
  // Everything the accelerator remembers (for restart files).
  virtual void save(StateWriter& out) const = 0;
  virtual void load(StateReader& in) = 0;
};

std::unique_ptr<Accelerator> make_accelerator(const AccelerationOptions& options);

// Extrapolation of the feedback field to the new step from its accepted values at the
// last steps (newest first): order 0 constant, 1 linear (error O(dt^2)), 2 quadratic.
// Falls back to lower order while fewer values are known.
Eigen::VectorXd extrapolate(const std::deque<Eigen::VectorXd>& newest_first, int order);

}  // namespace partita

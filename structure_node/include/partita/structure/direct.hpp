#pragma once
// Direct integration of the full FE system M q'' + C q' + K q = T^T F(t), no modal
// truncation, by SUNDIALS IDA (variable-order BDF) on the residual form
//   [q' - v ; M v' + C v + K q - T^T F(t)] = 0,   y = (q0, v0, q1, v1, ...),
// with a banded direct linear solver (the interleaved FE system is banded). Within a
// coupled step the load varies linearly between its values at t_n and t_{n+1}. IDA is
// re-initialised at every step from (q, v), so the whole integrator state is (q, v, F_n)
// and checkpoint/restore for implicit coupling is exact.
#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <memory>
#include <vector>

#include "partita/structure/linear_structure.hpp"

namespace partita::structure {

struct DirectOptions {
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-12;
  int max_order = 5;  // BDF order limit; orders 1 and 2 are A-stable (step over undamped high modes)
  double rayleigh_mass = 0.0, rayleigh_stiffness = 0.0;  // C = a M + b K
};

class DirectIntegrator {
 public:
  DirectIntegrator(const LinearStructure& s, const DirectOptions& o);
  ~DirectIntegrator();
  DirectIntegrator(const DirectIntegrator&) = delete;
  DirectIntegrator& operator=(const DirectIntegrator&) = delete;

  void initialize(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const Eigen::VectorXd& point_loads, double t0);
  void step(const Eigen::VectorXd& point_loads, double dt);
  Eigen::VectorXd point_displacements() const { return T_ * q_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  std::vector<double> state() const;
  void set_state(const std::vector<double>& s);
  long last_step_internal_steps() const { return internal_steps_; }

  // Used by the IDA residual callback.
  void residual(double t, const double* y, const double* yp, double* r) const;

 private:
  Eigen::SparseMatrix<double> M_, C_, K_;
  Eigen::SparseMatrix<double> T_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> M_factor_;
  DirectOptions o_;
  Eigen::VectorXd q_, v_, R0_, R1_;
  double t_ = 0.0, t_start_ = 0.0, dt_ = 0.0;
  long internal_steps_ = 0;
  struct Ida;
  std::unique_ptr<Ida> ida_;
};

}  // namespace partita::structure

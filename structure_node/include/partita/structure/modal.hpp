#pragma once
// Modal models and their time integration (seed eqs 3-43 ... 3-46, 3-88 ... 3-94).
#include <Eigen/Dense>

#include <string>
#include <vector>

#include "partita/structure/linear_structure.hpp"

namespace partita::structure {

// Damping: modal ratios zeta_i (one value for all modes, or one per mode), or Rayleigh
// C = a M + b K, whose modal ratios are zeta_i = a/(2 omega_i) + b omega_i / 2.
struct Damping {
  std::vector<double> modal_ratios;  // empty: none
  double rayleigh_mass = 0.0, rayleigh_stiffness = 0.0;
  Eigen::VectorXd ratios(const Eigen::VectorXd& omega) const;
};

// z_i'' + 2 zeta_i omega_i z_i' + omega_i^2 z_i = phi_i^T F / mu_i, with phi_i the mode
// shape at the structural points (6 values per point) and mu_i its generalized mass.
struct ModalModel {
  std::string description;
  Eigen::VectorXd omega;           // rad/s
  Eigen::VectorXd generalized_mass;
  Eigen::VectorXd zeta;
  Eigen::MatrixXd shapes;          // (6 * points) x modes
  Eigen::MatrixXd dof_shapes;      // DOFs x modes when derived from a LinearStructure (mass-normalized)
  std::vector<long> point_ids;
  std::vector<Eigen::Vector3d> points;
  std::array<unsigned char, 6> active_dofs{};
  int tip_point = 0;
  Eigen::Vector3d twist_axis = Eigen::Vector3d::UnitY();
  int modes() const { return static_cast<int>(omega.size()); }
};

// Generalized symmetric eigenproblem K phi = omega^2 M phi (Eigen), the lowest `modes`
// modes, mass-normalized (Phi^T M Phi = I).
ModalModel modal_analysis(const LinearStructure& s, int modes, const Damping& damping);

// A text file a person can read, and the input format of the modal-file structure model
// (docs/structure.md): frequencies, generalized masses, damping and shapes at the points.
void write_modal_file(const ModalModel& m, const std::string& path);
ModalModel read_modal_file(const std::string& path, const Damping& damping_override, bool override_damping);
// Legacy VTK polydata (ParaView): the points as a polyline, one vector array per mode.
void write_modes_vtk(const ModalModel& m, const std::string& path);

struct NewmarkParameters {
  double alpha = 0.25;  // the seed's alpha (beta in most texts)
  double delta = 0.5;   // the seed's delta (gamma)
};

// Newmark's method on the decoupled modal equations. State: z, z', z'' and the modal load
// of the last step, all restored on ITERATE.
class ModalIntegrator {
 public:
  ModalIntegrator(const ModalModel& model, NewmarkParameters p) : model_(model), p_(p) {}
  void initialize(const Eigen::VectorXd& z0, const Eigen::VectorXd& zd0, const Eigen::VectorXd& modal_load);
  void step(const Eigen::VectorXd& modal_load, double dt);
  Eigen::VectorXd modal_load(const Eigen::VectorXd& point_loads) const;  // phi^T F / mu
  Eigen::VectorXd point_displacements() const { return model_.shapes * z_; }
  const Eigen::VectorXd& z() const { return z_; }
  const Eigen::VectorXd& zd() const { return zd_; }
  const Eigen::VectorXd& zdd() const { return zdd_; }
  std::vector<double> state() const;
  void set_state(const std::vector<double>& s);

 private:
  const ModalModel& model_;
  NewmarkParameters p_;
  Eigen::VectorXd z_, zd_, zdd_, load_;
};

}  // namespace partita::structure

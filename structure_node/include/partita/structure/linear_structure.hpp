#pragma once
// Linear structural models M q'' + C q' + K q = T^T F(t) in their own DOFs q, with the
// operator T that turns q into the translations and rotations (6 per point) of the
// structural points the contract exchanges. Loads F (forces and moments at the points)
// enter as T^T F, so the virtual work of the loads is the same on both sides.
#include <Eigen/Dense>

#include <array>
#include <string>
#include <vector>

namespace partita::structure {

struct LinearStructure {
  std::string description;
  Eigen::MatrixXd M, K;  // mass and stiffness, symmetric, constrained DOFs removed
  Eigen::MatrixXd T;     // (6 * points) x DOFs
  std::vector<long> point_ids;
  std::vector<Eigen::Vector3d> points;
  std::array<unsigned char, 6> active_dofs{};  // which of ux..rz the model moves
  int tip_point = 0;                           // point whose deflection/twist are monitored
  Eigen::Vector3d twist_axis = Eigen::Vector3d::UnitY();
  int dofs() const { return static_cast<int>(M.rows()); }
  int point_count() const { return static_cast<int>(points.size()); }
};

// Spanwise property table, linear between stations (s = distance from the root along
// the elastic axis).
struct SpanwiseTable {
  std::vector<double> stations;
  std::vector<double> values;
  double at(double s) const;
};

// Bernoulli-Euler bending-torsion beam along a straight elastic axis, clamped at the root
// (seed chapter 3, eqs 3-40 ... 3-42; METHOD.md section 6). DOFs per node: w (along the
// global z, positive up), w' = dw/ds, and the twist theta about the axis direction e
// (right-hand rule; with e along +y and x downstream, positive theta is nose-up).
// Sections are rigid: a point at chordwise offset x aft of the elastic axis moves by
// w - x theta, so the kinetic energy is 1/2 Int (m w'^2 - 2 S w' theta' + I_alpha theta'^2) ds,
// S = m x_alpha (x_alpha: centre of mass aft of the elastic axis).
struct BeamProperties {
  double length = 1.0;
  int elements = 10;
  Eigen::Vector3d root = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();  // in the x-y plane
  SpanwiseTable EI, GJ, mass, inertia, offset;      // N m^2, N m^2, kg/m, kg m, m
  // Torsion mass of the linear elements: "consistent" (I h/6 [2 1; 1 2], eigenvalue error
  // O(h^2), 2.6 % on the third torsion mode with 10 elements) or "mixed", the average of
  // consistent and lumped (I h/12 [5 1; 1 5]), whose O(h^2) errors cancel, leaving O(h^4).
  std::string torsion_mass = "mixed";
};

LinearStructure build_beam(const BeamProperties& beam);

// The 2-DOF pitch-plunge typical section: plunge h (z, positive up) and pitch alpha about
// the axis e at the elastic axis (nose-up positive), one structural point at the elastic
// axis. M = [[m, -S], [-S, I_alpha]], K = diag(k_h, k_alpha).
struct TypicalSection {
  double mass = 1.0, static_unbalance = 0.0, inertia = 1.0, k_h = 1.0, k_alpha = 1.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
};

LinearStructure build_typical_section(const TypicalSection& section);

}  // namespace partita::structure

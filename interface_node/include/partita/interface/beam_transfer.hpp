#pragma once
// The seed's load and displacement transfer for beam structures (METHOD.md section 7;
// seed chapter 4 'Coupling and Interfacing Procedure', eqs 3-95, 3-96).
//
// Loads: an intermediate QUAD4 grid covers each wetted-surface patch's planform
// (`chordwise` x `spanwise` elements, spanwise strips of equal width); the CFD pressure is
// interpolated bilinearly to its nodes, each element carries F = -(p - p_inf) * scale * A n
// (A n its outward area vector), and each element force becomes consistent beam nodal
// loads at its centroid: the Hermite shape functions for the bending DOFs (w, w'), the
// linear ones for the twist (torque about the elastic axis) and for the in-plane force.
// So the total force, the torque about the elastic axis and the bending moment about the
// root are the same on both sides to round-off.
//
// Displacements: w and theta interpolated linearly along the span between beam nodes;
// every CFD point on a rigid link perpendicular to the elastic axis:
//   x1 = x0 cos(theta) + z0 sin(theta),  z1 = z0 cos(theta) - x0 sin(theta) + w
// (x0 chordwise along e x z, z0 vertical, relative to the elastic axis).
#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <vector>

#include "partita/interface/surface.hpp"

namespace partita::interface {

struct BeamAxis {
  Eigen::Vector3d root = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();  // in the x-y plane
  std::vector<double> stations;                      // s of the structural nodes, root first
};

struct QuadGrid {
  int chordwise = 60, spanwise = 40;
  double free_stream_pressure = 0.0;  // p_inf [Pa], subtracted
  double pressure_scale = 1.0;        // dimensional scaling of the CFD pressure
};

enum class Side { Upper, Lower };

class BeamTransfer {
 public:
  BeamTransfer(const std::vector<Patch>& patches, const std::vector<Side>& sides, const BeamAxis& beam,
               const QuadGrid& grid);
  // Point pressures of each patch -> forces and moments (6 per structural node).
  Eigen::VectorXd loads(const std::vector<Eigen::VectorXd>& pressures) const;
  // Translations and rotations (6 per structural node) -> displacements (3 per point) of each patch.
  std::vector<Eigen::VectorXd> displacements(const Eigen::VectorXd& nodal) const;

  struct Resultant {
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    double torque = 0.0;          // about the elastic axis
    double bending_moment = 0.0;  // of F_z about the root, lever arm s
  };
  Resultant aero_resultant(const std::vector<Eigen::VectorXd>& pressures) const;  // from the QUAD4 elements
  Resultant structural_resultant(const Eigen::VectorXd& loads) const;            // from nodal loads
  int nodes() const { return static_cast<int>(beam_.stations.size()); }

 private:
  struct Element {
    int patch;
    Eigen::Vector3d area;      // outward area vector
    Eigen::Vector3d centroid;
    int node_rows[4];          // rows of its four QUAD4 nodes in the patch's node matrix
  };
  std::vector<Patch> patches_;
  BeamAxis beam_;
  Eigen::Vector3d e_, chord_;
  QuadGrid grid_;
  std::vector<Eigen::SparseMatrix<double>> node_interp_;  // per patch: QUAD4 nodes <- CFD points
  std::vector<Element> elements_;
  int element_of(double s, double& xi) const;
};

}  // namespace partita::interface

#pragma once
// General mappings between any structural point cloud and the CFD surface points:
// displacements map consistently, u_a = H u_s (each translation component), and loads map
// conservatively with the transpose, F_s = H^T F_a, so F_a . (H u_s) = (H^T F_a) . u_s:
// both sides do the same virtual work.
//   nearest-neighbour: H_ai = 1 for the structural point nearest to a;
//   radial basis functions with a linear polynomial (Beckert & Wendland 2001):
//     u(x) = sum_i c_i phi(|x - x_i|) + b0 + b . x, with sum c_i = 0 and sum c_i x_i = 0,
//     thin-plate spline phi = r^2 ln r, or Wendland's C2 phi = (1 - r/R)^4_+ (4 r/R + 1).
//   A linear polynomial reproduces rigid translations and (small) rigid rotations exactly.
//   Clouds that span fewer than three directions (a plate, a line) keep the polynomial in
//   the directions they span.
#include <Eigen/Dense>

#include <string>
#include <vector>

namespace partita::interface {

enum class Kernel { NearestNeighbour, ThinPlateSpline, Wendland };

class PointMapping {
 public:
  PointMapping(const std::vector<Eigen::Vector3d>& structure, const std::vector<Eigen::Vector3d>& surface,
               Kernel kernel, double support_radius = 0.0);
  // Per point 3 translation components.
  Eigen::VectorXd displacements(const Eigen::VectorXd& structural_translations) const;
  Eigen::VectorXd loads(const Eigen::VectorXd& surface_forces) const;
  const Eigen::MatrixXd& matrix() const { return H_; }

 private:
  Eigen::MatrixXd H_;  // surface points x structural points
};

}  // namespace partita::interface

#pragma once
// Boundary conditions of the compressible solver: each outer iteration, every boundary
// face's state (velocity, pressure, temperature, density, total enthalpy, mass flux) from
// its condition and the current interior, and how the face enters the pressure
// correction (FaceFlow).
#include <string>
#include <vector>

#include "partita/fluid/compressible/gas_fields.hpp"
#include "partita/fluid/fv_mesh.hpp"
#include "partita/fluid/grid_motion.hpp"

namespace partita::fluid {

class GasBoundary {
 public:
  // Checks every patch has what its condition needs; errors name the patch.
  GasBoundary(const FvMesh& mesh, const GasSettings& settings);
  // Walls move with the grid (motion's boundary velocities); mass fluxes are relative to it.
  void update(const FvMesh& mesh, const GasFields& fields, const GridMotion& motion, GasBoundaryState& state) const;
  GasCondition condition(std::size_t patch) const { return conditions_[patch]; }
  // Values per face of a patch (face order), in place of its one value (a profile of the
  // case file); the condition stays. Errors name the patch and the face's centre.
  void set_face_values(const FvMesh& mesh, std::size_t patch, std::vector<GasPatchValue> values);

 private:
  Gas gas_;  // a copy: a copied solver's boundary must not read the original's settings
  std::vector<GasCondition> conditions_;  // per patch, Default resolved
  std::vector<GasPatchValue> values_;     // per patch
  std::vector<std::vector<GasPatchValue>> face_values_;  // per patch: per face, or empty (values_)
  std::vector<char> no_slip_;             // per patch
  mutable std::vector<Eigen::Vector3d> gp_, gT_;  // work: cell gradients of p and T
  mutable std::vector<double> p_face_, T_face_;    // work: p and T carried to the faces
};

}  // namespace partita::fluid

#pragma once
// Incompressible laminar flow on moving multi-block structured grids (seed chapter 3;
// METHOD.md §1-4) as the compressible solver's constant-density case: the same
// momentum equation (convection upwind, hybrid, central or bounded second order as a
// deferred correction; diffusion with the non-orthogonal cross terms deferred, the seed's
// q_ij), the same pressure correction (psi = 0: a symmetric Laplacian), the same momentum
// interpolation (Rhie-Chow or the time-step-independent variant, seed eq. 3-67), the
// same boundary conditions and GCL schemes (METHOD.md §4). SIMPLE iterates each step to
// convergence with under-relaxation; PISO is one outer iteration with several
// correctors (Issa 1985).
#include <Eigen/Dense>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "partita/fluid/compressible/gas_solver.hpp"
#include "partita/fluid/discretization.hpp"
#include "partita/fluid/fv_mesh.hpp"
#include "partita/fluid/grid_motion.hpp"
#include "partita/fluid/ldu.hpp"
#include "partita/grid/grid.hpp"

namespace partita::fluid {

enum class Algorithm { Simple, Piso };
enum class PressureSolver { Pcg, Multigrid };  // PCG with DIC, or with the AMG V-cycle (the correction is symmetric)
// The pressure on a wall face for forces and published pressures: the wall cell's own
// (OpenFOAM's zero-gradient wall), or carried along the wall to the face centre by the
// cell gradient, bounded by the cell's neighbours (zero normal gradient, as at the
// compressible model's no-slip walls).
enum class WallPressure { Cell, Tangential };

// Boundary data of one patch: the velocity of a lid, inlet or far field, the pressure of
// an outlet or far field. Walls move with the grid.
struct PatchValue {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double pressure = 0.0;
};

struct FlowSettings {
  double density = 1.0, viscosity = 0.01;  // rho [kg/m^3], dynamic viscosity mu [Pa s]
  Algorithm algorithm = Algorithm::Simple;
  int piso_correctors = 4;
  int outer_iterations = 100;          // SIMPLE iterations per time step (at most)
  double outer_tolerance = 1e-6;       // on the normalized momentum residual and mass imbalance (StepStats)
  double relax_velocity = 0.7, relax_pressure = 0.3;  // SIMPLE only
  bool consistent = false;             // SIMPLEC (Van Doormaal & Raithby): use relax_pressure 1
  Convection convection = Convection::VanLeer;
  Interpolation interpolation = Interpolation::TimeStepIndependent;
  Gcl gcl = Gcl::FirstOrderImplicit;
  int non_orthogonal_correctors = 0;   // extra pressure solves per corrector; -1: from the grid (below)
  WallPressure wall_pressure = WallPressure::Tangential;
  SolverControl momentum_solver{1e-12, 0.01, 200};
  PressureSolver pressure_method = PressureSolver::Multigrid;
  int threads = 1;  // OpenMP threads of the linear solvers, the momentum assembly and the cell and face loops; results do not depend on it
  SolverControl pressure_solver{1e-10, 0.01, 2000};  // of the pressure correction; the last PISO corrector ignores `relative`
  // By patch name, or by kind ("far-field", "inlet", ...) for every patch of that kind
  // without an entry of its own.
  std::map<std::string, PatchValue> patches;
};

// Non-orthogonal correctors for a grid whose worst face is `worst_degrees` off
// orthogonal: 0 below kSkewedGrid, 1 from it on. Without them the pressure correction
// leaves out the skew part of its face fluxes, and PISO diverged on a 47-degree grid
// whatever the time step while one corrector cured it (issue 19).
constexpr double kSkewedGrid = 30.0;
int non_orthogonal_correctors_for(double worst_degrees);

struct StepStats {
  int iterations = 0;                    // SIMPLE outer iterations, or 1 for PISO
  // Of the last outer iteration, before its solves: the momentum equations' normalized
  // residual, and the mass imbalance of the predicted face fluxes, sum |imbalance| / sum
  // (rho J / dt + sum |m|) (the compressible solver's continuity measure).
  double momentum_residual = 0, pressure_residual = 0;
  double continuity_error = 0;           // sum |div(flux)| / sum |flux| after the step
  double courant = 0;                    // largest cell Courant number
  std::size_t courant_cell = 0;          // where it is
  int pressure_iterations = 0;           // linear-solver iterations over the step
  bool converged = false;
};

// The incompressible flow solver: the compressible GasSolver's equations of a constant
// density (Gas::incompressible) — the same momentum, pressure-correction, boundary and
// GCL units, with psi = 0 and no energy equation — behind the incompressible API and
// settings (SIMPLE outer iterations or PISO correctors; pressure relative to a reference).
class FlowSolver {
 public:
  FlowSolver(const grid::Grid& grid, FlowSettings settings);

  void set_uniform(const Eigen::Vector3d& velocity, double pressure);
  // The velocity of each face of an inlet, lid or far-field patch (in face order), in
  // place of the patch's one value from the next step on (a profile of the case file).
  void set_patch_velocity(const std::string& patch, std::vector<Eigen::Vector3d> per_face);
  // Initial velocity from a function of the cell centre (fluxes interpolated from it).
  void set_velocity(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& field);
  // One time step of size dt. With new_grid the grid moves to it during the step.
  StepStats step(double dt, const grid::Grid* new_grid = nullptr);
  // Steady SIMPLE (no time derivative) until the residuals fall below tolerance.
  // `each`, if given, sees every iteration's residuals (progress reports).
  StepStats solve_steady(int max_iterations, double tolerance, const std::function<void(const StepStats&)>& each = {});

  const FvMesh& mesh() const { return gas_.mesh(); }
  const FlowSettings& settings() const { return settings_; }
  Eigen::Vector3d velocity(std::size_t cell) const { return gas_.velocity(cell); }
  double pressure(std::size_t cell) const { return gas_.fields().p[cell]; }
  const std::vector<double>& pressure() const { return gas_.fields().p; }
  const std::vector<double>& flux() const { return gas_.fields().vflux; }  // volume flux u . S of the interior faces
  const std::vector<double>& volumes() const { return gas_.volumes(); }
  // Pressure and viscous force of the fluid on a patch [N] (p is the static pressure, not
  // divided by the density; viscosity is the dynamic viscosity).
  Eigen::Vector3d patch_force(const std::string& patch) const;
  std::vector<Eigen::Vector3d> face_forces(const std::string& patch) const;  // per face, face order
  // Largest cell diffusion number nu dt sum_f |S|^2/(S.d) / V (METHOD.md §9).
  double diffusion_number(double dt) const;
  // Largest cell Courant number 0.5 dt sum_f |F_f| / J of the current fluxes.
  double courant_number(double dt, std::size_t* where = nullptr) const { return gas_.courant_number(dt, false, where); }
  // Pressure at the faces of a patch, in face order (at walls and lids: wall_pressure's).
  std::vector<double> patch_pressure(const std::string& patch) const;

  // Where a diverged step went wrong: the first cell whose velocity or pressure is not
  // finite, else the fastest one.
  std::size_t divergence_cell() const;

  std::vector<std::uint8_t> save_state() const { return gas_.save_state(); }
  void restore_state(const std::vector<std::uint8_t>& state) { gas_.restore_state(state); }

 private:
  StepStats stats(const GasStepStats& s) const;
  double continuity_error() const;

  FlowSettings settings_;
  GasSolver gas_;
};

}  // namespace partita::fluid

#pragma once
// Pressure-based compressible flow at all speeds (seed §3 after Shyy & Braaten 1988;
// METHOD.md §3): continuity, momentum and total-enthalpy energy of an ideal gas on
// multi-block structured grids, cell-centred and collocated. Each time step (backward
// Euler or BDF2) iterates momentum, pressure correction(s) and energy to convergence, so
// the step is set by the physics, not by a Courant number; one outer iteration with
// several correctors is PISO. Of a constant density (Gas::incompressible) the same
// equations are incompressible flow: the FlowSolver is that case.
#include <Eigen/Dense>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "partita/fluid/compressible/equations.hpp"
#include "partita/fluid/compressible/gas_boundary.hpp"
#include "partita/fluid/compressible/gas_fields.hpp"
#include "partita/fluid/fv_mesh.hpp"
#include "partita/grid/grid.hpp"

namespace partita::fluid {

struct GasStepStats {
  int iterations = 0;  // outer iterations
  double momentum_residual = 0, energy_residual = 0, continuity = 0;  // of the last outer iteration, before its solves
  int pressure_iterations = 0;  // linear-solver iterations over the step
  double courant = 0, acoustic_courant = 0;  // largest cell (|u| dt / dx) and ((|u| + c) dt / dx)
  std::size_t courant_cell = 0;
  bool converged = false;
};

struct GasCellState {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double pressure = 0, temperature = 0;
};

class GasSolver {
 public:
  GasSolver(const grid::Grid& grid, GasSettings settings);

  void set_uniform(const Eigen::Vector3d& velocity, double pressure, double temperature);
  // Initial state from a function of the cell centre, or of the cell's index (face fluxes
  // interpolated from it).
  void set_state(const std::function<GasCellState(const Eigen::Vector3d&)>& field);
  void set_cells(const std::function<GasCellState(std::size_t)>& field);
  // One time step of size dt; with new_grid the grid moves to it during the step.
  GasStepStats step(double dt, const grid::Grid* new_grid = nullptr);
  // The values of each face of a patch (face order) in place of its one value, from the
  // next outer iteration on (a profile of the case file).
  void set_patch_values(const std::string& patch, std::vector<GasPatchValue> per_face);
  // A pseudo-step of a steady start in local pseudo-time: backward Euler with each cell's
  // own dt, at the acoustic Courant number `courant` of that cell, on the grid at rest. It
  // is not a time step: the first time step after it starts a new history (backward Euler).
  GasStepStats local_pseudo_step(double courant);
  // Steady: no time derivative, SIMPLE with the settings' relaxation until the residuals
  // fall below tolerance; `each`, if given, sees every iteration's residuals.
  GasStepStats solve_steady(int max_iterations, double tolerance, const std::function<void(const GasStepStats&)>& each = {});

  const FvMesh& mesh() const { return mesh_; }
  const Patch& patch(const std::string& name) const;  // throws naming it if there is none
  const GasFields& fields() const { return now_; }
  const std::vector<double>& volumes() const { return motion_.J; }  // the GCL's cell volumes
  const GasSettings& settings() const { return settings_; }
  // A run's phases may iterate differently (pseudo-steps, then converged time steps).
  void set_outer_iterations(int max_iterations, double tolerance) {
    settings_.outer_iterations = max_iterations;
    settings_.outer_tolerance = tolerance;
  }
  void set_non_orthogonal_correctors(int n) {
    if (n < 0) throw std::runtime_error("flow solver: non-orthogonal correctors must not be negative");
    settings_.non_orthogonal_correctors = n;
  }
  Eigen::Vector3d velocity(std::size_t cell) const { return now_.velocity(cell); }
  double mach(std::size_t cell) const;
  // Static pressure [Pa] at the faces of a patch, face order; the pressure and viscous
  // force of the gas on it [N].
  std::vector<double> patch_pressure(const std::string& patch) const;
  Eigen::Vector3d patch_force(const std::string& patch) const;
  // Per face, in face order, with the pressure taken relative to reference_pressure.
  std::vector<Eigen::Vector3d> face_forces(const std::string& patch, double reference_pressure = 0.0) const;
  // Largest cell Courant number: 0.5 dt sum_f |U_f| / V, with c |S| added when acoustic.
  double courant_number(double dt, bool acoustic, std::size_t* where = nullptr) const;
  // Each cell's Courant number per second of dt (the sum above without dt).
  std::vector<double> courant_rates(bool acoustic) const;

  // The time-integration state: three levels of every field, the GCL's volumes and what
  // its second-order schemes reach back to, the boundary faces' last pressure and
  // temperature, and the grid. A restored step repeats the original bit for bit.
  std::vector<std::uint8_t> save_state() const;
  void restore_state(const std::vector<std::uint8_t>& state);

 private:
  GasStepStats iterate(int max_outer, double tolerance, bool simple, const std::function<void(const GasStepStats&)>& each = {});
  template <typename Self>
  static auto checkpoint_vectors(Self& s) {
    std::vector<decltype(&s.now_.p)> v;
    for (auto* level : {&s.now_, &s.old_, &s.old2_}) {
      for (auto& c : level->u) v.push_back(&c);
      for (auto* x : {&level->p, &level->T, &level->rho, &level->H, &level->mflux, &level->bmflux, &level->vflux, &level->bvflux})
        v.push_back(x);
    }
    for (auto* x : {&s.motion_.J, &s.motion_.J_old, &s.motion_.J_old2, &s.motion_.half_old, &s.motion_.bhalf_old, &s.bstate_.p,
                    &s.bstate_.T})
      v.push_back(x);
    return v;
  }
  std::vector<double> wave_sums(bool acoustic) const;  // sum_f (|U_f| + c |S_f|) per cell, relative to the grid
  void refresh_boundary();
  void start_boundary();  // the initial fields' boundary state and fluxes, from scratch
  void extrapolate_start();

  void move_grid(double dt, const grid::Grid& grid);

  FvMesh mesh_;
  GasSettings settings_;
  GridMotion motion_;
  GasBoundary boundary_;
  GasBoundaryState bstate_;
  GasFields now_, old_, old2_, prev_;
  TimeDerivative time_;
  MomentumEquation momentum_;
  PressureCorrection pressure_;
  EnergyEquation energy_;
  std::size_t steps_ = 0;
  // A step of the same size before this one (a restart may change dt: then one backward-Euler step).
  bool history(double dt) const { return steps_ > 0 && (last_dt_ == 0 || last_dt_ == dt); }
  double last_dt_ = 0;  // of the step before (0: none known): BDF2 and the GCL reach back only over equal steps
  bool fresh_ = true;   // the state is set_state's, no solve since: profiles rebuild its boundary state
};

}  // namespace partita::fluid

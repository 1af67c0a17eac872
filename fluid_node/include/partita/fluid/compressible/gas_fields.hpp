#pragma once
// What the flow solver's equations share: its settings, the cell and face fields
// of one time level, the boundary-face state the conditions produce each outer iteration,
// and the time derivative's coefficients.
#include <Eigen/Dense>

#include <array>
#include <map>
#include <string>
#include <vector>

#include "partita/fluid/compressible/gas.hpp"
#include "partita/fluid/discretization.hpp"
#include "partita/fluid/grid_motion.hpp"
#include "partita/fluid/ldu.hpp"

namespace partita::fluid {

// Boundary conditions of the compressible solver. `Default` takes it from the grid's
// patch kind: wall -> adiabatic no-slip wall (slip when inviscid), slip and symmetry ->
// slip wall, far-field -> characteristic far field, inlet -> total-pressure inlet,
// outlet -> static-pressure outlet, lid -> adiabatic wall moving with `velocity`.
enum class GasCondition {
  Default,
  FarField,         // Riemann invariants choose in/outflow and sub/supersonic: velocity, pressure, temperature of the free stream
  TotalInlet,       // total pressure, total temperature, flow along `velocity` (or the inward normal if zero)
  SupersonicInlet,  // velocity, pressure and temperature all given
  VelocityInlet,    // velocity and temperature given, pressure from inside (subsonic)
  StaticOutlet,     // static pressure given; extrapolated wherever the outflow is supersonic
  SlipWall,
  AdiabaticWall,    // no-slip (moving with `velocity` for a lid)
  IsothermalWall,   // no-slip at `temperature`
};
const char* gas_condition_name(GasCondition c);
GasCondition gas_condition_from_name(const std::string& name);  // throws listing the names

struct GasPatchValue {
  GasCondition condition = GasCondition::Default;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double pressure = 0.0, temperature = 0.0;  // static, or total for a total-pressure inlet
};

enum class TimeScheme { BackwardEuler, Bdf2 };

struct GasSettings {
  Gas gas;
  bool inviscid = false;  // Euler equations: no viscous stress, no conduction, walls slip
  // Each time step: up to outer_iterations of (momentum, `correctors` pressure corrections,
  // energy) until the residuals fall below outer_tolerance. SIMPLE: many outer iterations,
  // one corrector, under-relaxation; PISO: one outer iteration, several correctors.
  int outer_iterations = 30, correctors = 1;
  double outer_tolerance = 1e-6;
  double relax_velocity = 0.8, relax_pressure = 1.0, relax_energy = 0.9;  // only with outer_iterations > 1
  // The momentum's deferred (van Leer) correction, relaxed between outer iterations: 0.7
  // and above left the wing's steps unconverged, 0.3-0.5 converge (docs/fluid.md).
  double relax_deferred = 0.4;
  bool extrapolate = true;      // BDF2 steps start from 2 q^n - q^{n-1}
  // SIMPLEC: the pressure correction with V / (a_P - sum |a_nb|), which needs no pressure
  // relaxation (with plain SIMPLE, relax_pressure about 0.3). On the nozzle it marches at
  // acoustic Courant numbers of 100-500 where SIMPLE diverged above 20.
  bool consistent = true;
  Convection convection = Convection::VanLeer;  // of momentum, energy and the face density: Upwind or VanLeer (any, of a constant density)
  Interpolation interpolation = Interpolation::TimeStepIndependent;
  TimeScheme time_scheme = TimeScheme::BackwardEuler;
  // Moving grids: the GCL scheme (METHOD.md §4); a first-order one with backward Euler, a
  // second-order one with BDF2 (the constructor checks).
  Gcl gcl = Gcl::FirstOrderImplicit;
  SolverControl momentum_solver{1e-14, 1e-3, 200}, energy_solver{1e-14, 1e-3, 200}, pressure_solver{1e-14, 1e-4, 1000};
  // PISO (one outer iteration): the last corrector's pressure solve to the absolute
  // tolerance, ignoring `relative`, so that the step ends with continuity met.
  bool final_corrector_absolute = false;
  // Extra pressure-correction solves per correction with the non-orthogonal part of the
  // flux correction explicit (pressure_correction.cpp).
  int non_orthogonal_correctors = 0;
  // The pressure correction's linear solver: BiCGStab preconditioned by DILU, or by the
  // algebraic multigrid V-cycle (multigrid.hpp).
  enum class PressureMethod { Dilu, Multigrid } pressure_method = PressureMethod::Dilu;
  int threads = 1;
  // By patch name, or by kind ("far-field", "inlet", ...) for every patch of that kind
  // without an entry of its own.
  std::map<std::string, GasPatchValue> patches;
};

// Cell fields and face fluxes of one time level.
struct GasFields {
  std::array<std::vector<double>, 3> u;
  std::vector<double> p, T, rho, H;   // static pressure [Pa], temperature [K], density, total enthalpy h + |u|^2/2
  std::vector<double> mflux, bmflux;  // mass flux through interior / boundary faces [kg/s], along the face area
  std::vector<double> vflux, bvflux;  // volume flux u_f . S of the momentum interpolation [m^3/s]
  void resize(std::size_t cells, std::size_t faces, std::size_t boundary_faces);
  Eigen::Vector3d velocity(std::size_t c) const { return {u[0][c], u[1][c], u[2][c]}; }
};

// How a boundary face enters the pressure-correction equation.
enum class FaceFlow {
  Closed,         // walls: no mass flux
  Inflow,         // mass flux given by the condition (with its derivative in the cell pressure)
  FixedPressure,  // static pressure given: the flux follows from the momentum interpolation
  Extrapolated,   // supersonic outflow: everything from inside, the flux convects the pressure out
};

// The state each boundary face holds during an outer iteration.
struct GasBoundaryState {
  std::vector<FaceFlow> flow;
  std::vector<char> no_slip, fixed_temperature;  // viscous wall shear; isothermal wall
  std::vector<double> p, T, rho, H, mflux, dmflux_dp;
  std::array<std::vector<double>, 3> u;
  void resize(std::size_t boundary_faces);
};

// d(q)/dt = (a0 q^{n+1} + a1 q^n + a2 q^{n-1}) / dt: backward Euler (1, -1, 0) or BDF2
// (3/2, -2, 1/2); steady runs have none. Local pseudo-time steps give each cell its own dt
// (local_dt, per cell; empty: dt everywhere).
struct TimeDerivative {
  bool steady = true;
  double dt = 1.0, a0 = 0.0, a1 = 0.0, a2 = 0.0;
  std::vector<double> local_dt;
  double dt_of(std::size_t cell) const { return local_dt.empty() ? dt : local_dt[cell]; }
};

}  // namespace partita::fluid

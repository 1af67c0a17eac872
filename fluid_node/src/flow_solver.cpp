#include "partita/fluid/flow_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace partita::fluid {
namespace {
using grid::Boundary;

// The compressible solver's settings of the incompressible ones: a constant density, the
// outer iterations (SIMPLE) or correctors (PISO), and BDF2 with a second-order GCL.
GasSettings constant_density_settings(const FlowSettings& f) {
  GasSettings g;
  g.gas = Gas::incompressible(f.density, f.viscosity);
  const bool piso = f.algorithm == Algorithm::Piso;
  g.outer_iterations = piso ? 1 : f.outer_iterations;
  g.correctors = piso ? f.piso_correctors : 1;
  g.outer_tolerance = f.outer_tolerance;
  g.relax_velocity = f.relax_velocity;
  g.relax_pressure = f.relax_pressure;
  // The deferred correction taken whole each outer iteration, as the incompressible
  // solver always did (the relaxed form is the transonic wing's, docs/fluid.md).
  g.relax_deferred = 1.0;
  g.extrapolate = false;  // PISO's one outer iteration starts from q^n
  g.consistent = f.consistent;
  g.convection = f.convection;
  g.interpolation = f.interpolation;
  g.gcl = f.gcl;
  g.time_scheme = f.gcl == Gcl::SecondOrderImplicit || f.gcl == Gcl::SecondOrderAveraged ? TimeScheme::Bdf2 : TimeScheme::BackwardEuler;
  g.momentum_solver = f.momentum_solver;
  g.pressure_solver = f.pressure_solver;
  g.final_corrector_absolute = true;
  g.pressure_method = f.pressure_method == PressureSolver::Multigrid ? GasSettings::PressureMethod::Multigrid : GasSettings::PressureMethod::Dilu;
  g.threads = f.threads;
  g.non_orthogonal_correctors = std::max(f.non_orthogonal_correctors, 0);  // -1 is resolved from the grid below
  for (const auto& [name, v] : f.patches) g.patches[name] = GasPatchValue{GasCondition::Default, v.velocity, v.pressure, 0.0};
  return g;
}

const FlowSettings& checked(const FlowSettings& s) {
  if (!(s.density > 0 && s.viscosity > 0)) throw std::runtime_error("flow solver: density and viscosity must be positive");
  if (s.threads < 1) throw std::runtime_error("flow solver: threads must be at least 1");
  if (s.non_orthogonal_correctors < -1)
    throw std::runtime_error("flow solver: non_orthogonal_correctors must be -1 (from the grid) or more");
  return s;
}

}  // namespace

int non_orthogonal_correctors_for(double worst_degrees) { return worst_degrees >= kSkewedGrid ? 1 : 0; }

FlowSolver::FlowSolver(const grid::Grid& grid, FlowSettings settings)
    : settings_(checked(settings)), gas_(grid, constant_density_settings(settings_)) {
  if (settings_.non_orthogonal_correctors == -1)
    settings_.non_orthogonal_correctors = non_orthogonal_correctors_for(gas_.mesh().worst_non_orthogonality());
  gas_.set_non_orthogonal_correctors(settings_.non_orthogonal_correctors);
  set_uniform(Eigen::Vector3d::Zero(), 0.0);  // at rest until told otherwise
}

void FlowSolver::set_uniform(const Eigen::Vector3d& v, double p) { gas_.set_uniform(v, p, 0.0); }

void FlowSolver::set_velocity(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& field) {
  const std::vector<double> p = gas_.fields().p;  // the pressure stays
  gas_.set_cells([&](std::size_t c) { return GasCellState{field(mesh().centre[c]), p[c], 0.0}; });
}

void FlowSolver::set_patch_velocity(const std::string& name, std::vector<Eigen::Vector3d> per_face) {
  const Patch& p = gas_.patch(name);
  if (per_face.size() != p.size)
    throw std::runtime_error(fmt::format("flow solver: patch '{}' has {} faces, {} velocities given", name, p.size, per_face.size()));
  auto it = settings_.patches.find(name);
  if (it == settings_.patches.end()) it = settings_.patches.find(grid::boundary_name(p.kind));
  const double pressure = it == settings_.patches.end() ? 0.0 : it->second.pressure;
  std::vector<GasPatchValue> values(per_face.size());
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = GasPatchValue{GasCondition::Default, per_face[i], pressure, 0.0};
  gas_.set_patch_values(name, std::move(values));
}

StepStats FlowSolver::stats(const GasStepStats& g) const {
  StepStats s;
  s.iterations = g.iterations;
  s.momentum_residual = g.momentum_residual;
  s.pressure_residual = g.continuity;
  s.pressure_iterations = g.pressure_iterations;
  s.converged = g.converged || settings_.algorithm == Algorithm::Piso;
  s.continuity_error = continuity_error();
  s.courant = g.courant;  // (0 for a steady solve)
  s.courant_cell = g.courant_cell;
  return s;
}

StepStats FlowSolver::step(double dt, const grid::Grid* new_grid) { return stats(gas_.step(dt, new_grid)); }

StepStats FlowSolver::solve_steady(int max_iterations, double tolerance, const std::function<void(const StepStats&)>& each) {
  const GasStepStats g = gas_.solve_steady(max_iterations, tolerance, [&](const GasStepStats& it) {
    if (!each) return;
    StepStats s;
    s.iterations = it.iterations;
    s.momentum_residual = it.momentum_residual;
    s.pressure_residual = it.continuity;
    each(s);
  });
  return stats(g);
}

std::size_t FlowSolver::divergence_cell() const {
  std::size_t fastest = 0;
  double top = -1;
  for (std::size_t c = 0; c < mesh().cells(); ++c) {
    const double speed = velocity(c).norm();
    if (!std::isfinite(speed) || !std::isfinite(pressure(c))) return c;
    if (speed > top) top = speed, fastest = c;
  }
  return fastest;
}

double FlowSolver::continuity_error() const {
  const FvMesh& m = mesh();
  const GasFields& q = gas_.fields();
  std::vector<double> div(m.cells(), 0.0);
  double total = 0;
  for (std::size_t f = 0; f < m.faces(); ++f) {
    div[static_cast<std::size_t>(m.owner[f])] += q.vflux[f];
    div[static_cast<std::size_t>(m.neighbour[f])] -= q.vflux[f];
    total += std::abs(q.vflux[f]);
  }
  for (std::size_t f = 0; f < m.boundary_faces(); ++f) {
    div[static_cast<std::size_t>(m.boundary_owner[f])] += q.bvflux[f];
    total += std::abs(q.bvflux[f]);
  }
  double s = 0;
  for (const double d : div) s += std::abs(d);
  return s / (total + 1e-300);
}

std::vector<double> FlowSolver::patch_pressure(const std::string& name) const {
  const Patch& p = gas_.patch(name);
  std::vector<double> out = gas_.patch_pressure(name);
  const bool wall = p.kind == Boundary::Wall || p.kind == Boundary::Lid;
  if (wall && settings_.wall_pressure == WallPressure::Cell)
    for (std::size_t f = p.start; f < p.start + p.size; ++f) out[f - p.start] = pressure(static_cast<std::size_t>(mesh().boundary_owner[f]));
  return out;
}

std::vector<Eigen::Vector3d> FlowSolver::face_forces(const std::string& name) const {
  const Patch& p = gas_.patch(name);
  std::vector<Eigen::Vector3d> out = gas_.face_forces(name);
  const bool wall = p.kind == Boundary::Wall || p.kind == Boundary::Lid;
  if (!wall || settings_.wall_pressure != WallPressure::Cell) return out;
  // The pressure part with the wall cell's own pressure instead of the face's.
  const std::vector<double> faces = gas_.patch_pressure(name);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::size_t f = p.start + i;
    out[i] += (pressure(static_cast<std::size_t>(mesh().boundary_owner[f])) - faces[i]) * mesh().boundary_area[f];
  }
  return out;
}

Eigen::Vector3d FlowSolver::patch_force(const std::string& name) const {
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  for (const auto& f : face_forces(name)) F += f;
  return F;
}

double FlowSolver::diffusion_number(double dt) const {
  const FvMesh& m = mesh();
  std::vector<double> sum(m.cells(), 0.0);
  for (std::size_t f = 0; f < m.faces(); ++f) {
    const double k = orthogonal_coefficient(m.area[f], m.delta[f]);
    sum[static_cast<std::size_t>(m.owner[f])] += k;
    sum[static_cast<std::size_t>(m.neighbour[f])] += k;
  }
  double d = 0;
  for (std::size_t c = 0; c < sum.size(); ++c) d = std::max(d, settings_.viscosity / settings_.density * dt * sum[c] / m.volume[c]);
  return d;
}

}  // namespace partita::fluid

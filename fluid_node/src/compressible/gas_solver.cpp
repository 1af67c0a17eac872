#include "partita/fluid/compressible/gas_solver.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "partita/coupling/state_io.hpp"
#include "partita/fluid/discretization.hpp"

namespace partita::fluid {

GasSolver::GasSolver(const grid::Grid& grid, GasSettings settings)
    : mesh_(grid),
      settings_(std::move(settings)),
      motion_(mesh_, settings_.gcl),
      boundary_(mesh_, settings_),
      pressure_(mesh_.orthogonal_coefficients()) {
  settings_.gas.check();
  if (settings_.threads < 1) throw std::runtime_error("compressible flow solver: threads must be at least 1");
  if (settings_.outer_iterations < 1 || settings_.correctors < 1)
    throw std::runtime_error("compressible flow solver: outer iterations and correctors must be at least 1");
  if (!settings_.gas.incompressible() && settings_.convection != Convection::Upwind && settings_.convection != Convection::VanLeer)
    throw std::runtime_error("compressible flow solver: convection must be upwind or van Leer");
  if (settings_.non_orthogonal_correctors < 0) throw std::runtime_error("flow solver: non-orthogonal correctors must not be negative");
  if (settings_.gcl != Gcl::NewGridVolume && motion_.second_order() != (settings_.time_scheme == TimeScheme::Bdf2))
    throw std::runtime_error("compressible flow solver: the GCL scheme must be of the time scheme's order (a first-order one with "
                             "backward Euler, a second-order one with BDF2)");
  now_.resize(mesh_.cells(), mesh_.faces(), mesh_.boundary_faces());
  old_ = old2_ = prev_ = now_;
}

void GasSolver::set_uniform(const Eigen::Vector3d& v, double p, double T) {
  set_state([&](const Eigen::Vector3d&) { return GasCellState{v, p, T}; });
}

void GasSolver::set_state(const std::function<GasCellState(const Eigen::Vector3d&)>& field) {
  set_cells([&](std::size_t c) { return field(mesh_.centre[c]); });
}

void GasSolver::set_cells(const std::function<GasCellState(std::size_t)>& field) {
  const Gas& gas = settings_.gas;
  for (std::size_t c = 0; c < mesh_.cells(); ++c) {
    const GasCellState s = field(c);
    if (!gas.incompressible() && !(s.pressure > 0 && s.temperature > 0))
      throw std::runtime_error(fmt::format("compressible flow solver: initial state in {}: pressure and temperature must be positive",
                                           mesh_.describe_cell(c)));
    for (int q = 0; q < 3; ++q) now_.u[static_cast<std::size_t>(q)][c] = s.velocity(q);
    now_.p[c] = s.pressure;
    now_.T[c] = s.temperature;
    now_.rho[c] = gas.density(s.pressure, s.temperature);
    now_.H[c] = gas.cp() * s.temperature + 0.5 * s.velocity.squaredNorm();
  }
  for (std::size_t f = 0; f < mesh_.faces(); ++f) {
    const auto o = static_cast<std::size_t>(mesh_.owner[f]), n = static_cast<std::size_t>(mesh_.neighbour[f]);
    const double w = mesh_.weight[f];
    now_.vflux[f] = (w * now_.velocity(o) + (1 - w) * now_.velocity(n)).dot(mesh_.area[f]);
    now_.mflux[f] = (now_.vflux[f] >= 0 ? now_.rho[o] : now_.rho[n]) * now_.vflux[f];
  }
  start_boundary();
  steps_ = 0;
  fresh_ = true;
}

void GasSolver::start_boundary() {
  // The boundary state of the initial fields, from scratch (p and T at the faces taken
  // from the cells), and the boundary fluxes it gives.
  bstate_.p.clear();
  bstate_.T.clear();
  refresh_boundary();
  for (std::size_t f = 0; f < mesh_.boundary_faces(); ++f) {
    const auto P = static_cast<std::size_t>(mesh_.boundary_owner[f]);
    const bool closed = bstate_.flow[f] == FaceFlow::Closed;
    now_.bvflux[f] = closed ? 0.0 : now_.velocity(P).dot(mesh_.boundary_area[f]);
    now_.bmflux[f] = bstate_.flow[f] == FaceFlow::Inflow ? bstate_.mflux[f] : now_.rho[P] * now_.bvflux[f];
  }
  old_ = old2_ = prev_ = now_;
}

void GasSolver::set_patch_values(const std::string& name, std::vector<GasPatchValue> per_face) {
  const Patch& p = patch(name);
  boundary_.set_face_values(mesh_, static_cast<std::size_t>(&p - mesh_.patches.data()), std::move(per_face));
  // Before any solve the initial boundary state is built again with them, as
  // set_state built it with the patch's stand-in value; after one (a step, a steady start) the outer iterations take
  // them up (a refresh here would change a restarted run's state: the boundary update
  // starts from the last one's face values).
  if (fresh_) start_boundary();
}

void GasSolver::refresh_boundary() { boundary_.update(mesh_, now_, motion_, bstate_); }

void GasSolver::move_grid(double dt, const grid::Grid& grid) {
  motion_.move(mesh_, grid, dt, motion_.second_order() && history(dt));
  // Every level's face volume fluxes carried to the new face areas with its own velocity,
  // u_f . (S^{n+1} - S^n), so that the momentum interpolation compares fluxes of one
  // geometry (the level before last was carried to S^n in the step before).
  for (GasFields* level : {&now_, &old_, &old2_}) {
    parallel_for(mesh_.faces(), [&](std::size_t f) {
      const auto o = static_cast<std::size_t>(mesh_.owner[f]), n = static_cast<std::size_t>(mesh_.neighbour[f]);
      const double w = mesh_.weight[f];
      level->vflux[f] += (w * level->velocity(o) + (1 - w) * level->velocity(n)).dot(mesh_.area[f] - motion_.area_before[f]);
    });
    for (std::size_t f = 0; f < mesh_.boundary_faces(); ++f)
      level->bvflux[f] += level->velocity(static_cast<std::size_t>(mesh_.boundary_owner[f]))
                              .dot(mesh_.boundary_area[f] - motion_.barea_before[f]);
  }
}

GasStepStats GasSolver::iterate(int max_outer, double tolerance, bool simple, const std::function<void(const GasStepStats&)>& each) {
  // SIMPLE or PISO inside the step (seed Figure 3-3, eqs 3-68 ... 3-79): momentum with
  // the current pressure, pressure correction(s) with the density change, energy; then
  // again until the residuals fall below the tolerance.
  const double au = simple ? settings_.relax_velocity : 1.0, ap = simple ? settings_.relax_pressure : 1.0,
               ae = simple ? settings_.relax_energy : 1.0;
  const GasLevels levels{now_, old_, old2_, prev_, bstate_, time_, motion_};
  fresh_ = false;
  GasStepStats s;
  CorrectionResult last;
  for (s.iterations = 1; s.iterations <= max_outer; ++s.iterations) {
    prev_ = now_;
    refresh_boundary();
    momentum_.assemble(mesh_, settings_, levels, au, s.iterations == 1);
    s.momentum_residual = momentum_.solve(mesh_, settings_, now_, bstate_.p);
    for (int k = 0; k < settings_.correctors; ++k) {
      momentum_.update_hbya(mesh_, now_);
      const auto r = pressure_.correct(mesh_, settings_, levels, momentum_, ap, au, !simple && k + 1 == settings_.correctors);
      if (k == 0) s.continuity = r.continuity;
      last = r;
      s.pressure_iterations += r.iterations;
      refresh_boundary();
    }
    if (!settings_.gas.incompressible()) s.energy_residual = energy_.solve(mesh_, settings_, levels, ae);
    if (each) each(s);
    if (std::max({s.momentum_residual, s.energy_residual, s.continuity}) < tolerance) {
      s.converged = true;
      break;
    }
  }
  s.iterations = std::min(s.iterations, max_outer);
  if (last.clipped > 0)
    throw std::runtime_error(fmt::format("compressible flow solver: pressure {:g} Pa in {} at the end of the step ({} cells held): "
                                         "the step diverged; reduce the time step or the relaxation factors",
                                         last.clipped_value, mesh_.describe_cell(last.clipped_cell), last.clipped));
  if (energy_.clipped() > 0)
    throw std::runtime_error(fmt::format("compressible flow solver: temperature {:g} K in {} at the end of the step ({} cells held): "
                                         "the step diverged; reduce the time step or the relaxation factors",
                                         energy_.clipped_value(), mesh_.describe_cell(energy_.clipped_cell()), energy_.clipped()));
  refresh_boundary();
  return s;
}

GasStepStats GasSolver::step(double dt, const grid::Grid* new_grid) {
  if (!(dt > 0)) throw std::runtime_error("compressible flow solver: time step must be positive");
  omp_set_num_threads(settings_.threads);
  std::swap(old2_, old_);
  old_ = now_;
  motion_.shift();
  if (new_grid)
    move_grid(dt, *new_grid);
  else
    motion_.rest(mesh_);
  const bool bdf2 = settings_.time_scheme == TimeScheme::Bdf2 && history(dt);
  last_dt_ = dt;
  time_ = bdf2 ? TimeDerivative{false, dt, 1.5, -2.0, 0.5, {}} : TimeDerivative{false, dt, 1.0, -1.0, 0.0, {}};
  if (!bdf2) old2_ = old_;
  if (bdf2 && settings_.extrapolate) extrapolate_start();
  GasStepStats s = iterate(settings_.outer_iterations, settings_.outer_tolerance, settings_.outer_iterations > 1);
  ++steps_;
  s.courant = courant_number(dt, false, &s.courant_cell);
  s.acoustic_courant = settings_.gas.incompressible() ? std::numeric_limits<double>::infinity() : courant_number(dt, true);
  return s;
}

void GasSolver::extrapolate_start() {
  // The step starts from q^n + (q^n - q^{n-1}), second order in dt, rather than from q^n:
  // the outer iterations then begin an order of dt closer to the answer. Where the
  // extrapolation would more than halve p, T or rho (a shock passing), the cell keeps q^n.
  const std::size_t N = mesh_.cells();
  parallel_for(N, [&](std::size_t c) {
    auto ahead = [&](const std::vector<double>& a, const std::vector<double>& b) { return 2 * a[c] - b[c]; };
    const double p = ahead(old_.p, old2_.p), T = ahead(old_.T, old2_.T), rho = ahead(old_.rho, old2_.rho);
    if (!(p > 0.5 * old_.p[c] && T > 0.5 * old_.T[c] && rho > 0.5 * old_.rho[c])) return;
    now_.p[c] = p, now_.T[c] = T, now_.rho[c] = rho, now_.H[c] = ahead(old_.H, old2_.H);
    for (std::size_t k = 0; k < 3; ++k) now_.u[k][c] = ahead(old_.u[k], old2_.u[k]);
  });
  for (auto flux : {&GasFields::mflux, &GasFields::vflux, &GasFields::bmflux, &GasFields::bvflux}) {
    auto& x = now_.*flux;
    const auto& a = old_.*flux;
    const auto& b = old2_.*flux;
    parallel_for(x.size(), [&](std::size_t f) { x[f] = 2 * a[f] - b[f]; });
  }
}

GasStepStats GasSolver::solve_steady(int max_iterations, double tolerance, const std::function<void(const GasStepStats&)>& each) {
  omp_set_num_threads(settings_.threads);
  time_ = TimeDerivative{};
  old_ = old2_ = now_;
  return iterate(max_iterations, tolerance, true, each);
}

double GasSolver::mach(std::size_t c) const { return now_.velocity(c).norm() / settings_.gas.sound_speed(now_.T[c]); }

GasStepStats GasSolver::local_pseudo_step(double courant) {
  if (!(courant > 0)) throw std::runtime_error("compressible flow solver: the local pseudo-step's Courant number must be positive");
  omp_set_num_threads(settings_.threads);
  old_ = now_;
  old2_ = old_;
  motion_.shift();
  motion_.rest(mesh_);
  // Each cell's dt from its own Courant rate, so that large far-field cells step as far in
  // their pseudo-time as the small ones next to the wall (a uniform dt set by the smallest
  // cell leaves the far field at Courant numbers of order one).
  const std::vector<double> rate = courant_rates(true);
  time_ = TimeDerivative{false, 0.0, 1.0, -1.0, 0.0, {}};
  time_.local_dt.resize(rate.size());
  for (std::size_t c = 0; c < rate.size(); ++c) time_.local_dt[c] = courant / rate[c];
  GasStepStats s = iterate(settings_.outer_iterations, settings_.outer_tolerance, settings_.outer_iterations > 1);
  time_.local_dt.clear();
  s.courant = 0.0;
  s.acoustic_courant = courant;
  steps_ = 0;  // no history: the next time step is backward Euler
  return s;
}

std::vector<double> GasSolver::courant_rates(bool acoustic) const {
  std::vector<double> out = wave_sums(acoustic);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] *= 0.5 / motion_.J[i];
  return out;
}

std::vector<double> GasSolver::wave_sums(bool acoustic) const {
  std::vector<double> out(mesh_.cells(), 0.0);
  auto add = [&](std::size_t c, double U, const Eigen::Vector3d& S) {  // U relative to the grid
    return std::abs(U) + (acoustic ? settings_.gas.sound_speed(now_.T[c]) * S.norm() : 0.0);
  };
  gather_faces(
      mesh_, out,
      [&](std::size_t f, double& x) {
        x += add(static_cast<std::size_t>(mesh_.neighbour[f]), now_.vflux[f] - motion_.flux[f], mesh_.area[f]);
      },
      [&](std::size_t f, double& x) { x += add(static_cast<std::size_t>(mesh_.owner[f]), now_.vflux[f] - motion_.flux[f], mesh_.area[f]); });
  for (std::size_t f = 0; f < mesh_.boundary_faces(); ++f) {
    const auto P = static_cast<std::size_t>(mesh_.boundary_owner[f]);
    out[P] += add(P, now_.bvflux[f] - motion_.bflux[f], mesh_.boundary_area[f]);
  }
  return out;
}

double GasSolver::courant_number(double dt, bool acoustic, std::size_t* where) const {
  const std::vector<double> out = wave_sums(acoustic);
  double c = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double ci = 0.5 * out[i] * dt / motion_.J[i];
    if (ci > c || !std::isfinite(ci)) {  // a diverged cell is the answer, and where it is
      c = ci;
      if (where) *where = i;
      if (!std::isfinite(ci)) break;
    }
  }
  return c;
}

const Patch& GasSolver::patch(const std::string& name) const {
  const auto it = std::find_if(mesh_.patches.begin(), mesh_.patches.end(), [&](const Patch& p) { return p.name == name; });
  if (it == mesh_.patches.end()) throw std::runtime_error(fmt::format("flow solver: no patch '{}'", name));
  return *it;
}

std::vector<double> GasSolver::patch_pressure(const std::string& name) const {
  const Patch& p = patch(name);
  return {bstate_.p.begin() + static_cast<std::ptrdiff_t>(p.start), bstate_.p.begin() + static_cast<std::ptrdiff_t>(p.start + p.size)};
}

std::vector<Eigen::Vector3d> GasSolver::face_forces(const std::string& name, double reference_pressure) const {
  const Patch& p = patch(name);
  std::vector<Eigen::Vector3d> out;
  for (std::size_t f = p.start; f < p.start + p.size; ++f) {
    const auto P = static_cast<std::size_t>(mesh_.boundary_owner[f]);
    const Eigen::Vector3d& S = mesh_.boundary_area[f];
    Eigen::Vector3d F = (bstate_.p[f] - reference_pressure) * S;
    if (bstate_.no_slip[f] && !settings_.inviscid) {  // the shear dragging the wall
      const double dn = (mesh_.boundary_centre[f] - mesh_.centre[P]).dot(S) / S.norm();
      const Eigen::Vector3d du = now_.velocity(P) - Eigen::Vector3d(bstate_.u[0][f], bstate_.u[1][f], bstate_.u[2][f]);
      const Eigen::Vector3d n = S.normalized();
      F += settings_.gas.viscosity(bstate_.T[f]) * (du - du.dot(n) * n) / dn * S.norm();
    }
    out.push_back(F);
  }
  return out;
}

Eigen::Vector3d GasSolver::patch_force(const std::string& name) const {
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  for (const auto& f : face_forces(name)) F += f;
  return F;
}

std::vector<std::uint8_t> GasSolver::save_state() const {
  StateWriter w;
  w.u64(steps_);
  for (const auto* v : checkpoint_vectors(*this)) w.vector(Eigen::Map<const Eigen::VectorXd>(v->data(), static_cast<Eigen::Index>(v->size())));
  for (const auto* pts : {&motion_.points_old2, &mesh_.points})
    w.vector(Eigen::Map<const Eigen::VectorXd>((*pts)[0].data(), static_cast<Eigen::Index>(3 * pts->size())));
  w.f64(last_dt_);
  return w.data();
}

void GasSolver::restore_state(const std::vector<std::uint8_t>& bytes) {
  StateReader r(bytes, "compressible flow solver checkpoint");
  steps_ = r.u64();
  if (bstate_.p.size() != mesh_.boundary_faces()) refresh_boundary();  // sized, before its p and T are read
  for (auto* v : checkpoint_vectors(*this)) {
    const Eigen::VectorXd x = r.vector();
    if (static_cast<std::size_t>(x.size()) != v->size()) throw std::runtime_error("compressible flow solver checkpoint: wrong size");
    std::copy(x.data(), x.data() + x.size(), v->begin());
  }
  std::vector<Eigen::Vector3d> pts(mesh_.points.size());
  for (auto* target : {&motion_.points_old2, &pts}) {
    const Eigen::VectorXd x = r.vector();
    if (static_cast<std::size_t>(x.size()) != 3 * target->size()) throw std::runtime_error("compressible flow solver checkpoint: wrong size");
    for (std::size_t i = 0; i < target->size(); ++i) (*target)[i] = x.segment<3>(static_cast<Eigen::Index>(3 * i));
  }
  last_dt_ = r.at_end() ? 0.0 : r.f64();  // (absent in checkpoints before it was kept)
  if (!r.at_end()) throw std::runtime_error("compressible flow solver checkpoint: wrong size");
  if (pts != mesh_.points) mesh_.update_geometry(pts);
  fresh_ = false;
  // The rest of the boundary state follows from these at the next step's first update.
}

}  // namespace partita::fluid

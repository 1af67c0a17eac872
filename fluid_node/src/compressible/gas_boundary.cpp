#include "partita/fluid/compressible/gas_boundary.hpp"
#include "partita/fluid/discretization.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace partita::fluid {
namespace {
using grid::Boundary;

struct NamedCondition {
  GasCondition condition;
  const char* name;
};
constexpr NamedCondition kConditions[] = {
    {GasCondition::Default, "default"},
    {GasCondition::FarField, "far-field"},
    {GasCondition::TotalInlet, "total-inlet"},
    {GasCondition::SupersonicInlet, "supersonic-inlet"},
    {GasCondition::VelocityInlet, "velocity-inlet"},
    {GasCondition::StaticOutlet, "static-outlet"},
    {GasCondition::SlipWall, "slip-wall"},
    {GasCondition::AdiabaticWall, "adiabatic-wall"},
    {GasCondition::IsothermalWall, "isothermal-wall"},
};

GasCondition resolve(Boundary kind, GasCondition given, bool inviscid, bool incompressible, const std::string& patch) {
  if (incompressible && (given == GasCondition::TotalInlet || given == GasCondition::SupersonicInlet))
    throw std::runtime_error(fmt::format("flow solver: patch '{}': condition {} needs a compressible gas (of a constant density: "
                                         "velocity-inlet)",
                                         patch, gas_condition_name(given)));
  if (given != GasCondition::Default) {
    if (inviscid && (given == GasCondition::AdiabaticWall || given == GasCondition::IsothermalWall))
      return GasCondition::SlipWall;
    return given;
  }
  switch (kind) {
    case Boundary::Wall:
    case Boundary::Lid:
      return inviscid ? GasCondition::SlipWall : GasCondition::AdiabaticWall;
    case Boundary::Slip:
    case Boundary::Symmetry:
      return GasCondition::SlipWall;
    case Boundary::FarField:
      return GasCondition::FarField;
    case Boundary::Inlet:
      return incompressible ? GasCondition::VelocityInlet : GasCondition::TotalInlet;
    case Boundary::Outlet:
      return GasCondition::StaticOutlet;
    default:
      throw std::runtime_error(fmt::format("compressible flow solver: patch '{}': condition {} not supported", patch,
                                           grid::boundary_name(kind)));
  }
}

bool needs_value(GasCondition c) { return c != GasCondition::SlipWall && c != GasCondition::AdiabaticWall; }
}  // namespace

const char* gas_condition_name(GasCondition c) {
  for (const auto& n : kConditions)
    if (n.condition == c) return n.name;
  return "?";
}

GasCondition gas_condition_from_name(const std::string& name) {
  std::string all;
  for (const auto& n : kConditions) {
    if (name == n.name) return n.condition;
    all += (all.empty() ? "" : ", ") + std::string(n.name);
  }
  throw std::runtime_error(fmt::format("unknown compressible boundary condition '{}' (one of {})", name, all));
}

void GasFields::resize(std::size_t N, std::size_t F, std::size_t B) {
  for (auto& c : u) c.assign(N, 0.0);
  p.assign(N, 0.0);
  T.assign(N, 0.0);
  rho.assign(N, 0.0);
  H.assign(N, 0.0);
  mflux.assign(F, 0.0);
  vflux.assign(F, 0.0);
  bmflux.assign(B, 0.0);
  bvflux.assign(B, 0.0);
}

void GasBoundaryState::resize(std::size_t B) {
  flow.assign(B, FaceFlow::Closed);
  no_slip.assign(B, 0);
  fixed_temperature.assign(B, 0);
  for (auto* v : {&p, &T, &rho, &H, &mflux, &dmflux_dp}) v->assign(B, 0.0);
  for (auto& c : u) c.assign(B, 0.0);
}

GasBoundary::GasBoundary(const FvMesh& mesh, const GasSettings& settings) : gas_(settings.gas) {
  for (const auto& patch : mesh.patches) {
    auto it = settings.patches.find(patch.name);
    if (it == settings.patches.end()) it = settings.patches.find(grid::boundary_name(patch.kind));
    const bool given = it != settings.patches.end();
    const GasPatchValue value = given ? it->second : GasPatchValue{};
    const bool incompressible = settings.gas.incompressible();
    const GasCondition c = resolve(patch.kind, value.condition, settings.inviscid, incompressible, patch.name);
    // Of a constant density an outlet's pressure defaults to 0 (pressures are relative).
    const bool needed = incompressible ? c != GasCondition::StaticOutlet && (needs_value(c) || patch.kind == Boundary::Lid)
                                       : needs_value(c) || patch.kind == Boundary::Lid;
    if (needed && !given)
      throw std::runtime_error(incompressible ? fmt::format("flow solver: patch '{}' ({}) needs a velocity", patch.name,
                                                            grid::boundary_name(patch.kind))
                                              : fmt::format("compressible flow solver: patch '{}' ({}) needs its values", patch.name,
                                                            gas_condition_name(c)));
    // Of a constant density the pressure is relative and the temperature unused.
    if (!incompressible && needs_value(c) && c != GasCondition::StaticOutlet && !(value.temperature > 0))
      throw std::runtime_error(fmt::format("compressible flow solver: patch '{}' ({}): temperature must be positive",
                                           patch.name, gas_condition_name(c)));
    if (!incompressible &&
        (c == GasCondition::FarField || c == GasCondition::TotalInlet || c == GasCondition::SupersonicInlet ||
         c == GasCondition::StaticOutlet) &&
        !(value.pressure > 0))
      throw std::runtime_error(fmt::format("compressible flow solver: patch '{}' ({}): pressure must be positive",
                                           patch.name, gas_condition_name(c)));
    conditions_.push_back(c);
    values_.push_back(value);
    no_slip_.push_back(c == GasCondition::AdiabaticWall || c == GasCondition::IsothermalWall ? 1 : 0);
  }
  for (const auto& [name, value] : settings.patches)
    if (std::none_of(mesh.patches.begin(), mesh.patches.end(),
                     [&](const Patch& p) { return p.name == name || name == grid::boundary_name(p.kind); }))
      throw std::runtime_error(fmt::format("compressible flow solver: no patch named '{}' (nor of that kind) in the grid", name));
  face_values_.resize(mesh.patches.size());
}

void GasBoundary::set_face_values(const FvMesh& mesh, std::size_t pi, std::vector<GasPatchValue> values) {
  const Patch& patch = mesh.patches.at(pi);
  if (values.size() != patch.size)
    throw std::runtime_error(fmt::format("compressible flow solver: patch '{}' has {} faces, {} values given", patch.name, patch.size,
                                         values.size()));
  const GasCondition c = conditions_[pi];
  for (std::size_t i = 0; i < values.size(); ++i) {
    const Eigen::Vector3d& x = mesh.boundary_centre[patch.start + i];
    const bool needs_p = c == GasCondition::FarField || c == GasCondition::TotalInlet || c == GasCondition::SupersonicInlet ||
                         c == GasCondition::StaticOutlet;
    const bool needs_T = needs_value(c) && c != GasCondition::StaticOutlet;
    if (!gas_.incompressible() && ((needs_p && !(values[i].pressure > 0)) || (needs_T && !(values[i].temperature > 0))))
      throw std::runtime_error(fmt::format("compressible flow solver: patch '{}' ({}) at ({:g}, {:g}, {:g}): pressure {:g} and "
                                           "temperature {:g} of its profile must be positive",
                                           patch.name, gas_condition_name(c), x.x(), x.y(), x.z(), values[i].pressure,
                                           values[i].temperature));
    values[i].condition = c;
  }
  face_values_[pi] = std::move(values);
}

void GasBoundary::update(const FvMesh& mesh, const GasFields& q, const GridMotion& motion, GasBoundaryState& b) const {
  const Gas& gas = gas_;
  const double g = gas.gamma, cp = gas.cp();
  const std::size_t B = mesh.boundary_faces();
  // Pressure and temperature carried from the cell centre to the face centre by the cell
  // gradient (taken with the face values of the last update): linear extrapolation,
  // second order, except at no-slip walls, where only the part along the face is carried
  // (zero normal gradient, the boundary layer's). On a 30-degree skewed shock tube, p_b =
  // p_P put the waves 5 to 11 cells off; on the bump, zero normal gradient at slip walls
  // made the entropy error first order (mean order 1.68, 1.54 against 2.20, 2.29).
  // (Of a constant density the temperature is not needed.)
  const bool temperature = !gas.incompressible();
  auto& p_face = p_face_;
  auto& T_face = T_face_;
  p_face.resize(B);
  T_face.resize(B);
  for (std::size_t f = 0; f < B; ++f) {
    const auto P = static_cast<std::size_t>(mesh.boundary_owner[f]);
    p_face[f] = b.p.size() == B ? b.p[f] : q.p[P];
    T_face[f] = b.T.size() == B ? b.T[f] : q.T[P];
  }
  gauss_gradient(mesh, q.p, p_face, gp_);
  if (temperature) gauss_gradient(mesh, q.T, T_face, gT_);
  for (std::size_t f = 0; f < B; ++f) {
    const auto P = static_cast<std::size_t>(mesh.boundary_owner[f]);
    const Eigen::Vector3d n = mesh.boundary_area[f].normalized();
    Eigen::Vector3d d = mesh.boundary_centre[f] - mesh.centre[P];
    if (no_slip_[static_cast<std::size_t>(mesh.boundary_patch[f])]) d -= d.dot(n) * n;
    // Bounded by the cell and its neighbours (as Barth and Jespersen bound a
    // reconstruction), so that a jump next to the wall is not extrapolated past its ends:
    // unbounded, the skewed shock tube's outer iterations stalled in the first steps.
    auto bounded = [&](const std::vector<double>& phi, const Eigen::Vector3d& grad) {
      double lo = phi[P], hi = phi[P];
      mesh.cell_faces.for_faces(
          P, [&](std::size_t k) { const double v = phi[static_cast<std::size_t>(mesh.owner[k])]; lo = std::min(lo, v), hi = std::max(hi, v); },
          [&](std::size_t k) { const double v = phi[static_cast<std::size_t>(mesh.neighbour[k])]; lo = std::min(lo, v), hi = std::max(hi, v); });
      return std::clamp(phi[P] + grad.dot(d), lo, hi);
    };
    p_face[f] = bounded(q.p, gp_[P]);
    T_face[f] = temperature ? bounded(q.T, gT_[P]) : q.T[P];
  }
  const std::vector<double>& extrapolated_p = p_face;
  const std::vector<double>& extrapolated_T = T_face;
  b.resize(B);
  for (std::size_t pi = 0; pi < mesh.patches.size(); ++pi) {
    const Patch& patch = mesh.patches[pi];
    const GasCondition condition = conditions_[pi];
    for (std::size_t f = patch.start; f < patch.start + patch.size; ++f) {
      const GasPatchValue& v = face_values_[pi].empty() ? values_[pi] : face_values_[pi][f - patch.start];
      const auto P = static_cast<std::size_t>(mesh.boundary_owner[f]);
      const Eigen::Vector3d& S = mesh.boundary_area[f];
      const Eigen::Vector3d n = S.normalized();
      const Eigen::Vector3d uP = q.velocity(P);
      // Start from the interior (zero gradient), then impose what the condition fixes.
      Eigen::Vector3d ub = uP;
      double pb = extrapolated_p[f], Tb = extrapolated_T[f];
      FaceFlow flow = FaceFlow::Closed;
      double dm_dp = 0.0;
      switch (condition) {
        case GasCondition::SlipWall:  // the gas's tangential velocity, the wall's normal one
          ub = uP - uP.dot(n) * n + motion.bvelocity[f].dot(n) * n;
          break;
        case GasCondition::AdiabaticWall:  // with the grid, and a lid sliding along itself
          ub = motion.bvelocity[f] + v.velocity - v.velocity.dot(n) * n;
          b.no_slip[f] = 1;
          break;
        case GasCondition::IsothermalWall:
          ub = motion.bvelocity[f] + v.velocity - v.velocity.dot(n) * n;
          Tb = v.temperature;
          b.no_slip[f] = 1;
          b.fixed_temperature[f] = 1;
          break;
        case GasCondition::SupersonicInlet:
          ub = v.velocity;
          pb = v.pressure;
          Tb = v.temperature;
          flow = FaceFlow::Inflow;
          break;
        case GasCondition::VelocityInlet:
          ub = v.velocity;
          Tb = v.temperature;
          flow = FaceFlow::Inflow;
          dm_dp = gas.psi(Tb) * ub.dot(S);  // rho_b = p_P / (R T_b)
          break;
        case GasCondition::TotalInlet: {
          // Isentropic expansion from the total state to the static pressure inside:
          // (p0/p)^((g-1)/g) = 1 + (g-1)/2 M^2 = T0/T (subsonic inflow).
          const Eigen::Vector3d dir = v.velocity.norm() > 0 ? Eigen::Vector3d(v.velocity.normalized()) : Eigen::Vector3d(-n);
          auto mass_flux = [&](double p, Eigen::Vector3d* u_out, double* T_out) {
            const double ratio = std::max(v.pressure / p, 1.0);
            const double m2 = 2.0 / (g - 1.0) * (std::pow(ratio, (g - 1.0) / g) - 1.0);
            const double T = v.temperature / (1.0 + 0.5 * (g - 1.0) * m2);
            const Eigen::Vector3d u = std::sqrt(m2) * gas.sound_speed(T) * dir;
            if (u_out) *u_out = u, *T_out = T;
            return gas.density(p, T) * u.dot(S);
          };
          pb = std::min(pb, v.pressure);
          const double m = mass_flux(pb, &ub, &Tb);
          const double h = 1e-6 * v.pressure;
          dm_dp = (mass_flux(pb + h, nullptr, nullptr) - mass_flux(pb - h, nullptr, nullptr)) / (2 * h);
          if (pb + h > v.pressure) dm_dp = (m - mass_flux(pb - h, nullptr, nullptr)) / h;
          flow = FaceFlow::Inflow;
          break;
        }
        case GasCondition::StaticOutlet: {
          const double un = uP.dot(n);
          if (un >= gas.sound_speed(q.T[P])) {
            flow = FaceFlow::Extrapolated;
          } else {
            pb = v.pressure;
            flow = FaceFlow::FixedPressure;
            if (un < 0) Tb = v.temperature > 0 ? v.temperature : q.T[P];  // backflow
          }
          break;
        }
        case GasCondition::FarField: {
          if (gas.incompressible()) {  // no waves to choose by: the free stream's direction decides
            if (v.velocity.dot(S) < 0) {
              ub = v.velocity;
              flow = FaceFlow::Inflow;
            } else {
              pb = v.pressure;
              flow = FaceFlow::FixedPressure;
            }
            break;
          }
          // Riemann invariants of the face-normal 1-D problem: R+ = u_n + 2c/(g-1) leaves,
          // R- = u_n - 2c/(g-1) enters; at a supersonic face both come from one side.
          const double cP = gas.sound_speed(q.T[P]), cI = gas.sound_speed(v.temperature);
          const double unP = uP.dot(n), unI = v.velocity.dot(n);
          if (unI <= -cI) {  // supersonic inflow: the free stream
            ub = v.velocity;
            pb = v.pressure;
            Tb = v.temperature;
            flow = FaceFlow::Inflow;
          } else if (unP >= cP) {  // supersonic outflow: the interior
            flow = FaceFlow::Extrapolated;
          } else {
            const double Rp = unP + 2 * cP / (g - 1), Rm = unI - 2 * cI / (g - 1);
            const double un = 0.5 * (Rp + Rm), c = 0.25 * (g - 1) * (Rp - Rm);
            const bool inflow = un < 0;
            // Entropy p / rho^g and tangential velocity from the upstream side, blended
            // linearly across |u_n| < 2 % of c: on a boundary the flow runs along, the face
            // would otherwise flip between inflow and outflow from one outer iteration to
            // the next (a two-cycle that stalled the steps' convergence; docs/fluid.md).
            const double w = std::clamp(0.5 + un / (0.04 * c), 0.0, 1.0);  // 1: outflow, the interior's
            const double s = (1 - w) * v.pressure / std::pow(gas.density(v.pressure, v.temperature), g) +
                             w * q.p[P] / std::pow(q.rho[P], g);
            const Eigen::Vector3d ut = (1 - w) * (v.velocity - unI * n) + w * (uP - unP * n);
            const double rho = std::pow(c * c / (g * s), 1.0 / (g - 1));
            pb = rho * c * c / g;
            Tb = pb / (rho * gas.R);
            ub = ut + un * n;
            flow = inflow ? FaceFlow::Inflow : FaceFlow::FixedPressure;
          }
          break;
        }
        case GasCondition::Default:
          break;
      }
      if (!gas.incompressible() && (!(pb > 0) || !(Tb > 0)))
        throw std::runtime_error(fmt::format("compressible flow solver: patch '{}' face next to {}: non-positive {} ({:g})",
                                             patch.name, mesh.describe_cell(P), pb > 0 ? "temperature" : "pressure",
                                             pb > 0 ? Tb : pb));
      b.flow[f] = flow;
      b.p[f] = pb;
      b.T[f] = Tb;
      b.rho[f] = gas.density(pb, Tb);
      for (int c = 0; c < 3; ++c) b.u[c][f] = ub(c);
      b.H[f] = cp * Tb + 0.5 * ub.squaredNorm();
      b.mflux[f] = flow == FaceFlow::Inflow ? b.rho[f] * (ub.dot(S) - motion.bflux[f]) : 0.0;
      b.dmflux_dp[f] = dm_dp;
    }
  }
}

}  // namespace partita::fluid

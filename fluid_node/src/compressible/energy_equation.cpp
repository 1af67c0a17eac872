#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "partita/fluid/compressible/equations.hpp"
#include "partita/fluid/discretization.hpp"

namespace partita::fluid {

double EnergyEquation::solve(const FvMesh& mesh, const GasSettings& s, const GasLevels& q, double relax) {
  // Total enthalpy (seed eq. 3-14): d(rho H J)/dt - d(p J)/dt + sum m_f H_f
  //   = div(k/c_p grad h) + div(tau . u), h = H - |u|^2/2,
  // i.e. the conservation of the total energy rho E = rho H - p, assembled less H times
  // the continuity residual (which vanishes as the outer iterations converge).
  const std::size_t N = mesh.cells(), F = mesh.faces(), B = mesh.boundary_faces();
  GasFields& now = q.now;
  const GasBoundaryState& bs = q.boundary;
  const double cp = s.gas.cp();
  reset_matrix(mesh, A_);
  face_viscosity(mesh, s, now, mu_);
  gamma_.resize(mu_.size());
  parallel_for(mu_.size(), [&](std::size_t f) { gamma_[f] = mu_[f] / s.gas.prandtl; });  // k / c_p
  add_upwind_convection_diffusion(mesh, now.mflux, gamma_, A_, ConvectionForm::Convective);
  gauss_gradient(mesh, now.H, bs.H, gH_);
  source_.assign(N, 0.0);
  add_deferred_corrections(mesh, now.mflux, gamma_, now.H, gH_, s.convection, source_);
  K_.resize(N);
  parallel_for(N, [&](std::size_t c) { K_[c] = 0.5 * now.velocity(c).squaredNorm(); });
  if (!s.inviscid) {
    // The conduction of h, not H: minus the diffusion of the kinetic energy K; and the
    // work of the viscous stress, (tau_f u_f) . S.
    Kb_.resize(B);
    for (std::size_t f = 0; f < B; ++f) Kb_[f] = 0.5 * (bs.u[0][f] * bs.u[0][f] + bs.u[1][f] * bs.u[1][f] + bs.u[2][f] * bs.u[2][f]);
    gauss_gradient(mesh, K_, Kb_, gK_);
    for (int c = 0; c < 3; ++c)
      gauss_gradient(mesh, now.u[static_cast<std::size_t>(c)], bs.u[static_cast<std::size_t>(c)], gu_[static_cast<std::size_t>(c)]);
    face_.resize(F);
    parallel_for(F, [&](std::size_t f) {
      const auto o = static_cast<std::size_t>(mesh.owner[f]), n = static_cast<std::size_t>(mesh.neighbour[f]);
      const Eigen::Vector3d& S = mesh.area[f];
      const Eigen::Vector3d& d = mesh.delta[f];
      const double k = orthogonal_coefficient(S, d);
      const double conductionK = gamma_[f] * (k * (K_[n] - K_[o]) + (S - k * d).dot(interpolate(mesh, gK_, f)));
      Eigen::Matrix3d G;
      Eigen::Vector3d uf;
      for (int c = 0; c < 3; ++c) {
        G.row(c) = interpolate(mesh, gu_[static_cast<std::size_t>(c)], f).transpose();
        uf(c) = interpolate(mesh, now.u[static_cast<std::size_t>(c)], f);
      }
      const double work = (face_stress(mu_[f], G) * uf).dot(S);
      face_[f] = work - conductionK;
    });
    gather_faces(
        mesh, source_, [&](std::size_t f, double& x) { x -= face_[f]; }, [&](std::size_t f, double& x) { x += face_[f]; });
  }
  for (std::size_t f = 0; f < B; ++f) {
    const auto P = static_cast<std::size_t>(mesh.boundary_owner[f]);
    const double inflow = std::max(-now.bmflux[f], 0.0);  // convective form: inflow faces only
    A_.diag[P] += inflow;
    source_[P] += inflow * bs.H[f];
    if (bs.fixed_temperature[f] && !s.inviscid) {
      const Eigen::Vector3d& S = mesh.boundary_area[f];
      const double D = s.gas.viscosity(bs.T[f]) / s.gas.prandtl * orthogonal_coefficient(S, mesh.boundary_centre[f] - mesh.centre[P]);
      A_.diag[P] += D;
      source_[P] += D * (bs.H[f] - (Kb_[f] - K_[P]));
    }
  }
  if (!q.time.steady) {
    const GridMotion& g = q.motion;
    parallel_for(N, [&](std::size_t c) {
      // d(rho H J)/dt less H d(rho J)/dt, as for momentum.
      const double dt = q.time.dt_of(c);
      A_.diag[c] -= (q.time.a1 * q.old.rho[c] * g.J_old[c] + q.time.a2 * q.old2.rho[c] * g.J_old2[c]) / dt;
      source_[c] -= (q.time.a1 * q.old.rho[c] * q.old.H[c] * g.J_old[c] + q.time.a2 * q.old2.rho[c] * q.old2.H[c] * g.J_old2[c]) / dt;
      source_[c] += (q.time.a0 * now.p[c] * g.J[c] + q.time.a1 * q.old.p[c] * g.J_old[c] + q.time.a2 * q.old2.p[c] * g.J_old2[c]) / dt;
    });
    // The work of the moving faces, sum p_f G_f (the total energy flux through a face
    // moving with the grid is rho E (u - x') + p u = rho H (u - x') + p x').
    gather_faces(
        mesh, source_,
        [&](std::size_t f, double& x) {
          if (g.flux[f] != 0.0) x += interpolate(mesh, now.p, f) * g.flux[f];
        },
        [&](std::size_t f, double& x) {
          if (g.flux[f] != 0.0) x -= interpolate(mesh, now.p, f) * g.flux[f];
        });
    for (std::size_t f = 0; f < B; ++f) source_[static_cast<std::size_t>(mesh.boundary_owner[f])] -= bs.p[f] * g.bflux[f];
  }
  if (relax < 1.0)
    parallel_for(N, [&](std::size_t c) {
      const double d0 = A_.diag[c];
      A_.diag[c] = d0 / relax;
      source_[c] += (1 - relax) / relax * d0 * now.H[c];
    });
  // The convergence measure: sum |b - A H| over sum a_P times the range of H or the largest
  // kinetic energy (OpenFOAM's normalization is round-off over round-off where H is nearly
  // uniform, as in steady inviscid flow, so the outer iterations never ended there).
  double h_lo = now.H[0], h_hi = now.H[0], k_max = 0, diag_sum = 0;
  for (std::size_t c = 0; c < N; ++c) {
    h_lo = std::min(h_lo, now.H[c]), h_hi = std::max(h_hi, now.H[c]), k_max = std::max(k_max, K_[c]);
    diag_sum += std::abs(A_.diag[c]);
  }
  const auto r = solve_bicgstab_dilu(A_, now.H, source_, s.energy_solver);
  if (!std::isfinite(r.final_residual))
    throw std::runtime_error("compressible flow solver diverged (energy residual is not finite): reduce the time step");
  // An outer iteration's T may fall below a fifth of the last iteration's (a strong wave
  // in a large step): it is held there, and the solver stops if the step ends so.
  clipped_ = 0;
  for (std::size_t c = 0; c < N; ++c) {
    double T = (now.H[c] - K_[c]) / cp;
    if (!std::isfinite(T))
      throw std::runtime_error(fmt::format("compressible flow solver: temperature not finite in {} (the step diverged: reduce the "
                                           "time step or the relaxation factors)",
                                           mesh.describe_cell(c)));
    const double floor = 0.2 * q.prev.T[c];
    if (T < floor) {
      if (clipped_++ == 0) clipped_cell_ = c, clipped_value_ = T;
      T = floor;
      now.H[c] = cp * T + K_[c];
    }
    now.T[c] = T;
    now.rho[c] = s.gas.density(now.p[c], T);
  }
  return r.initial_sum / (diag_sum * std::max({h_hi - h_lo, k_max, 1e-12 * std::abs(h_hi)}) + 1e-300);
}

}  // namespace partita::fluid

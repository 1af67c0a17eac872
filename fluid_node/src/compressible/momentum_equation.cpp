#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "partita/fluid/compressible/equations.hpp"
#include "partita/fluid/discretization.hpp"

namespace partita::fluid {

void face_viscosity(const FvMesh& mesh, const GasSettings& s, const GasFields& q, std::vector<double>& mu) {
  if (s.inviscid) {
    mu.clear();
    return;
  }
  mu.resize(mesh.faces());
  parallel_for(mesh.faces(), [&](std::size_t f) { mu[f] = s.gas.viscosity(interpolate(mesh, q.T, f)); });
}

Eigen::Matrix3d face_stress(double mu, const Eigen::Matrix3d& G) {
  return mu * (G + G.transpose() - 2.0 / 3.0 * G.trace() * Eigen::Matrix3d::Identity());
}

void MomentumEquation::assemble(const FvMesh& mesh, const GasSettings& s, const GasLevels& q, double relax, bool fresh) {
  const std::size_t N = mesh.cells(), F = mesh.faces();
  const GasFields& u = q.now;
  ++assemblies_;
  reset_matrix(mesh, A_);
  face_viscosity(mesh, s, u, mu_face_);
  add_upwind_convection_diffusion(mesh, u.mflux, mu_face_, A_, ConvectionForm::Convective);
  for (int c = 0; c < 3; ++c) {
    const auto k = static_cast<std::size_t>(c);
    gauss_gradient(mesh, u.u[k], q.boundary.u[k], grad_[k]);
    source_[k].assign(N, 0.0);
    add_deferred_corrections(mesh, u.mflux, mu_face_, u.u[k], grad_[k], s.convection, source_[k]);
    // The deferred correction itself under-relaxed between outer iterations: where the
    // limiter's kink sits at a cell, the bare fixed-point map overshoots (a two-cycle of the
    // momentum residual); averaging with the last correction contracts it again, and the
    // converged step is unchanged.
    if (fresh) {  // assigned, not blended: a restored step repeats bit for bit
      deferred_[k] = source_[k];
      continue;
    }
    parallel_for(N, [&](std::size_t i) {
      deferred_[k][i] += s.relax_deferred * (source_[k][i] - deferred_[k][i]);
      source_[k][i] = deferred_[k][i];
    });
  }
  // The rest of the Newtonian stress, mu (grad u^T - 2/3 div u I) . S, explicit. Of a
  // constant density and viscosity it is mu grad(div u) / 3, zero by continuity: left out,
  // as incompressible solvers do (its face loop was a tenth of a PISO step).
  const bool full_stress = !s.inviscid && !(s.gas.incompressible() && s.gas.law == ViscosityLaw::Constant);
  if (full_stress) {
    stress_.resize(F);
    parallel_for(F, [&](std::size_t f) {
      Eigen::Matrix3d G;
      for (int c = 0; c < 3; ++c) G.row(c) = interpolate(mesh, grad_[static_cast<std::size_t>(c)], f).transpose();
      stress_[f] = mu_face_[f] * (G.transpose() - 2.0 / 3.0 * G.trace() * Eigen::Matrix3d::Identity()) * mesh.area[f];
    });
    for (int c = 0; c < 3; ++c)
      gather_faces(
          mesh, source_[static_cast<std::size_t>(c)], [&](std::size_t f, double& x) { x -= stress_[f](c); },
          [&](std::size_t f, double& x) { x += stress_[f](c); });
  }
  for (std::size_t f = 0; f < mesh.boundary_faces(); ++f) {
    const auto P = static_cast<std::size_t>(mesh.boundary_owner[f]);
    const double inflow = std::max(-u.bmflux[f], 0.0);  // convective form: inflow faces only
    A_.diag[P] += inflow;
    for (int c = 0; c < 3; ++c) source_[static_cast<std::size_t>(c)][P] += inflow * q.boundary.u[static_cast<std::size_t>(c)][f];
    if (s.inviscid) continue;
    const Eigen::Vector3d& S = mesh.boundary_area[f];
    const double mu = s.gas.viscosity(q.boundary.T[f]);
    // Viscous stress from the face's velocity at walls and where it is given (inflow: a
    // parabolic inlet profile otherwise left its first cells 4 % off the parabola).
    if (q.boundary.no_slip[f] || q.boundary.flow[f] == FaceFlow::Inflow) {
      const double D = mu * orthogonal_coefficient(S, mesh.boundary_centre[f] - mesh.centre[P]);
      A_.diag[P] += D;
      for (int c = 0; c < 3; ++c) source_[static_cast<std::size_t>(c)][P] += D * q.boundary.u[static_cast<std::size_t>(c)][f];
    }
    // And the rest of the stress, mu (grad u^T - 2/3 div u I) . S, as on the interior faces,
    // from the cell's gradient, on every face but a slip wall's (no shear there). Left
    // out, a cell at an inlet or outlet of a sheared flow kept the interior face's
    // mu du/dy |S| unbalanced, a transverse force (a parabolic channel's end cells 2-4 %
    // off the parabola); with it an outlet is du/dn = 0 as in the incompressible
    // solver's Laplacian form.
    if (full_stress && (q.boundary.flow[f] != FaceFlow::Closed || q.boundary.no_slip[f])) {
      Eigen::Matrix3d G;
      for (int c = 0; c < 3; ++c) G.row(c) = grad_[static_cast<std::size_t>(c)][P].transpose();
      const Eigen::Vector3d rest = mu * (G.transpose() - 2.0 / 3.0 * G.trace() * Eigen::Matrix3d::Identity()) * S;
      for (int c = 0; c < 3; ++c) source_[static_cast<std::size_t>(c)][P] += rest(c);
    }
  }
  // Time derivative of rho J u (METHOD.md §1, eq. 3-57's rho J / dt), backward Euler or BDF2,
  // less u_P d(rho J)/dt as the convection is less u_P sum m: (a1 rho^n (u^n - u) + a2
  // rho^{n-1} (u^{n-1} - u)) J / dt, so a_P holds the old densities only.
  c1_.assign(N, 0.0);
  c2_.assign(N, 0.0);
  cr_.assign(N, 0.0);
  if (!q.time.steady) {
    parallel_for(N, [&](std::size_t c) {
      const double dt = q.time.dt_of(c);
      c1_[c] = -q.time.a1 * q.old.rho[c] * q.motion.J_old[c] / dt;
      c2_[c] = -q.time.a2 * q.old2.rho[c] * q.motion.J_old2[c] / dt;
      A_.diag[c] += c1_[c] + c2_[c];
      for (int k = 0; k < 3; ++k)
        source_[static_cast<std::size_t>(k)][c] += c1_[c] * q.old.u[static_cast<std::size_t>(k)][c] + c2_[c] * q.old2.u[static_cast<std::size_t>(k)][c];
    });
  }
  if (relax < 1.0)
    parallel_for(N, [&](std::size_t c) {
      const double d0 = A_.diag[c];
      A_.diag[c] = d0 / relax;
      cr_[c] = (1 - relax) * A_.diag[c];
      for (int k = 0; k < 3; ++k) source_[static_cast<std::size_t>(k)][c] += cr_[c] * q.prev.u[static_cast<std::size_t>(k)][c];
    });
  rAU_.resize(N);
  parallel_for(N, [&](std::size_t c) { rAU_[c] = mesh.volume[c] / A_.diag[c]; });
}

double MomentumEquation::solve(const FvMesh& mesh, const GasSettings& s, GasFields& now, const std::vector<double>& pb) {
  gauss_gradient(mesh, now.p, pb, gp_);
  // One residual for the vector: the components' residual sums over their scales summed, so
  // that a component at rest (whose own normalized residual is round-off over round-off)
  // does not decide convergence.
  double sum = 0, scale = 0;
  for (int c = 0; c < 3; ++c) {
    b_.resize(mesh.cells());
    parallel_for(b_.size(), [&](std::size_t i) { b_[i] = source_[static_cast<std::size_t>(c)][i] - mesh.volume[i] * gp_[i](c); });
    const auto r = solve_bicgstab_dilu(A_, now.u[static_cast<std::size_t>(c)], b_, s.momentum_solver);
    if (!std::isfinite(r.final_residual))
      throw std::runtime_error("compressible flow solver diverged (momentum residual is not finite): reduce the time step");
    sum += r.initial_sum;
    scale += r.scale;
  }
  return sum / scale;
}

void MomentumEquation::update_hbya(const FvMesh& mesh, const GasFields& now) {
  const std::size_t N = mesh.cells();
  for (int q = 0; q < 3; ++q) {
    auto& h = hbya_[static_cast<std::size_t>(q)];
    const auto& u = now.u[static_cast<std::size_t>(q)];
    h.resize(N);
    parallel_for(N, [&](std::size_t c) {
      double s = source_[static_cast<std::size_t>(q)][c];
      mesh.cell_faces.for_faces(
          c, [&](std::size_t f) { s -= A_.lower[f] * u[static_cast<std::size_t>(mesh.owner[f])]; },
          [&](std::size_t f) { s -= A_.upper[f] * u[static_cast<std::size_t>(mesh.neighbour[f])]; });
      h[c] = s / A_.diag[c];
    });
  }
}

}  // namespace partita::fluid

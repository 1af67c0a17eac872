#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "partita/fluid/compressible/equations.hpp"
#include "partita/fluid/discretization.hpp"

namespace partita::fluid {

CorrectionResult PressureCorrection::correct(const FvMesh& mesh, const GasSettings& s, const GasLevels& q,
                                             const MomentumEquation& momentum, double relax_pressure, double relax_velocity,
                                             bool last) {
  const std::size_t N = mesh.cells(), F = mesh.faces(), B = mesh.boundary_faces();
  GasFields& now = q.now;
  const GasBoundaryState& bs = q.boundary;
  const LduMatrix& A = momentum.matrix();
  const auto& hbya = momentum.hbya();
  const auto& rAU = momentum.rAU();
  const bool bounded = s.convection == Convection::VanLeer;
  const bool tsi = s.interpolation == Interpolation::TimeStepIndependent;
  const bool incompressible = s.gas.incompressible();
  gauss_gradient(mesh, now.p, bs.p, gp_);
  // SIMPLEC (Van Doormaal & Raithby 1984): the correction's coefficient V / (a_P - sum
  // |a_nb|) instead of V / a_P, so the pressure needs no under-relaxation. U* is the same.
  const bool simplec = s.consistent && relax_velocity < 1.0;
  rAt_.resize(N);
  diag_t_.resize(N);
  diag_t_ = A.diag;
  if (simplec)
    gather_faces(
        mesh, diag_t_, [&](std::size_t f, double& d) { d += A.lower[f]; }, [&](std::size_t f, double& d) { d += A.upper[f]; });
  parallel_for(N, [&](std::size_t c) { rAt_[c] = mesh.volume[c] / diag_t_[c]; });
  // Face volume fluxes U* by momentum interpolation with the current pressure (METHOD.md
  // §2): Rhie-Chow, or the time-step-independent variant (seed eq. 3-67) in which the
  // old-level and relaxation parts of H are replaced on the face by the same coefficients
  // times the old face fluxes, over the face-averaged a_P.
  if (tsi)
    for (int c = 0; c < 3; ++c) {
      auto& r = rest_[static_cast<std::size_t>(c)];
      r.resize(N);
      const auto k = static_cast<std::size_t>(c);
      parallel_for(N, [&](std::size_t i) {
        r[i] = A.diag[i] * hbya[k][i] - momentum.c_old()[i] * q.old.u[k][i] - momentum.c_old2()[i] * q.old2.u[k][i] -
               momentum.c_relax()[i] * q.prev.u[k][i];
      });
    }
  // Relative to the grid: F = U - G drives the mass flux and its upwinding.
  const GridMotion& g = q.motion;
  U_.resize(F);
  D_.resize(F);
  rAtf_.resize(F);
  parallel_for(F, [&](std::size_t f) {
    const auto o = static_cast<std::size_t>(mesh.owner[f]), n = static_cast<std::size_t>(mesh.neighbour[f]);
    const Eigen::Vector3d& S = mesh.area[f];
    const Eigen::Vector3d& d = mesh.delta[f];
    const double k = orthogonal_coefficient(S, d);
    double U, rAUf, rAtf;
    if (tsi) {
      Eigen::Vector3d h;
      for (int c = 0; c < 3; ++c) h(c) = interpolate(mesh, rest_[static_cast<std::size_t>(c)], f);
      const double af = interpolate(mesh, A.diag, f);
      U = (h.dot(S) + interpolate(mesh, momentum.c_old(), f) * q.old.vflux[f] +
           interpolate(mesh, momentum.c_old2(), f) * q.old2.vflux[f] + interpolate(mesh, momentum.c_relax(), f) * q.prev.vflux[f]) /
          af;
      rAUf = interpolate(mesh, mesh.volume, f) / af;
      rAtf = simplec ? interpolate(mesh, mesh.volume, f) / interpolate(mesh, diag_t_, f) : rAUf;
    } else {
      Eigen::Vector3d h;
      for (int c = 0; c < 3; ++c) h(c) = interpolate(mesh, hbya[static_cast<std::size_t>(c)], f);
      U = h.dot(S);
      rAUf = interpolate(mesh, rAU, f);
      rAtf = interpolate(mesh, rAt_, f);
    }
    U -= rAUf * (k * (now.p[n] - now.p[o]) + (S - k * d).dot(interpolate(mesh, gp_, f)));
    U_[f] = U;
    U_[f] -= g.flux[f];
    D_[f] = rAtf * k;
    rAtf_[f] = rAtf;
  });
  bU_.assign(B, 0.0);
  bD_.assign(B, 0.0);
  for (std::size_t f = 0; f < B; ++f) {
    const auto P = static_cast<std::size_t>(mesh.boundary_owner[f]);
    const Eigen::Vector3d& S = mesh.boundary_area[f];
    switch (bs.flow[f]) {
      case FaceFlow::Closed:
        bU_[f] = g.bflux[f];  // the wall moves with the grid
        break;
      case FaceFlow::Inflow:
        bU_[f] = Eigen::Vector3d(bs.u[0][f], bs.u[1][f], bs.u[2][f]).dot(S);
        break;
      case FaceFlow::FixedPressure: {
        // The face's whole pressure gradient (the difference along d, the cell gradient's
        // skew part) and, with the time-step-independent interpolation, its form on the
        // interior faces with the owner's coefficients: the converged flux then depends on
        // neither the relaxation nor dt (with HbyA it kept rAU times the gradient's error).
        const Eigen::Vector3d d = mesh.boundary_centre[f] - mesh.centre[P];
        const double k = orthogonal_coefficient(S, d);
        const double dp = k * (bs.p[f] - now.p[P]) + (S - k * d).dot(gp_[P]);
        if (tsi)
          bU_[f] = (Eigen::Vector3d(rest_[0][P], rest_[1][P], rest_[2][P]).dot(S) + momentum.c_old()[P] * q.old.bvflux[f] +
                    momentum.c_old2()[P] * q.old2.bvflux[f] + momentum.c_relax()[P] * q.prev.bvflux[f] - mesh.volume[P] * dp) /
                   A.diag[P];
        else
          bU_[f] = Eigen::Vector3d(hbya[0][P], hbya[1][P], hbya[2][P]).dot(S) - rAU[P] * dp;
        bD_[f] = rAt_[P] * k;
        break;
      }
      case FaceFlow::Extrapolated:
        bU_[f] = now.velocity(P).dot(S);
        break;
    }
    bU_[f] -= g.bflux[f];
  }
  // Face densities, upwind with the bounded second-order correction.
  rhof_.resize(F);
  if (incompressible) {
    std::fill(rhof_.begin(), rhof_.end(), s.gas.constant_density);
  } else {
    gauss_gradient(mesh, now.rho, bs.rho, grho_);
    parallel_for(F, [&](std::size_t f) {
      const auto o = static_cast<std::size_t>(mesh.owner[f]), n = static_cast<std::size_t>(mesh.neighbour[f]);
      const bool from_owner = U_[f] >= 0;
      const std::size_t C = from_owner ? o : n, Dn = from_owner ? n : o;
      const Eigen::Vector3d dCD = from_owner ? mesh.delta[f] : Eigen::Vector3d(-mesh.delta[f]);
      rhof_[f] = now.rho[C] + (bounded ? van_leer_correction(now.rho[C], now.rho[Dn], grho_[C], dCD) : 0.0);
    });
  }
  brho_.resize(B);
  for (std::size_t f = 0; f < B; ++f) {
    const auto P = static_cast<std::size_t>(mesh.boundary_owner[f]);
    brho_[f] = (bs.flow[f] == FaceFlow::Inflow || (bs.flow[f] == FaceFlow::FixedPressure && bU_[f] < 0)) ? bs.rho[f] : now.rho[P];
  }
  // Mass imbalance of the predicted fluxes: d(rho J)/dt + sum m*.
  rhs_.assign(N, 0.0);
  auto& scale = scale_;
  scale.assign(N, 0.0);
  gather_faces(
      mesh, rhs_, [&](std::size_t f, double& r) { r += rhof_[f] * U_[f]; }, [&](std::size_t f, double& r) { r -= rhof_[f] * U_[f]; });
  auto add_abs = [&](std::size_t f, double& a) { a += std::abs(rhof_[f] * U_[f]); };
  gather_faces(mesh, scale, add_abs, add_abs);
  for (std::size_t f = 0; f < B; ++f) {
    const auto P = static_cast<std::size_t>(mesh.boundary_owner[f]);
    const double m = bs.flow[f] == FaceFlow::Inflow ? bs.mflux[f] : brho_[f] * bU_[f];
    rhs_[P] -= m;
    scale[P] += std::abs(m);
  }
  if (!q.time.steady)
    parallel_for(N, [&](std::size_t c) {
      const double dt = q.time.dt_of(c);
      rhs_[c] -= (q.time.a0 * now.rho[c] * g.J[c] + q.time.a1 * q.old.rho[c] * g.J_old[c] + q.time.a2 * q.old2.rho[c] * g.J_old2[c]) / dt;
      scale[c] += q.time.a0 * now.rho[c] * g.J[c] / dt;
    });
  CorrectionResult result;
  double imbalance = 0, total = 0;
  for (std::size_t c = 0; c < N; ++c) imbalance += std::abs(rhs_[c]), total += scale[c];
  result.continuity = imbalance / (total + 1e-300);
  // The p' equation: d(psi p')/dt J + sum_f [psi_up U* p'_up - rho_f D_f (p'_N - p'_P)] = -imbalance.
  // Convection of p' (the density change) and diffusion (the velocity change): elliptic
  // at low Mach numbers, hyperbolic at high ones.
  auto psi = [&](std::size_t c) { return s.gas.psi(now.T[c]); };
  // Of a constant density the matrix depends on the momentum matrix alone: PISO's
  // correctors after the first reuse it, and the multigrid's coarse levels, as they are.
  const bool same_matrix = incompressible && matrix_of_ == momentum.assemblies();
  matrix_of_ = momentum.assemblies();
  if (!same_matrix) {
    reset_matrix(mesh, L_);
    parallel_for(F, [&](std::size_t f) {
      const double Dr = rhof_[f] * D_[f];
      L_.upper[f] -= Dr;
      L_.lower[f] -= Dr;
      if (U_[f] >= 0)
        L_.lower[f] -= psi(static_cast<std::size_t>(mesh.owner[f])) * U_[f];
      else
        L_.upper[f] += psi(static_cast<std::size_t>(mesh.neighbour[f])) * U_[f];
    });
    gather_faces(
        mesh, L_.diag,
        [&](std::size_t f, double& a) {
          a += rhof_[f] * D_[f];
          if (U_[f] < 0) a -= psi(static_cast<std::size_t>(mesh.neighbour[f])) * U_[f];
        },
        [&](std::size_t f, double& a) {
          a += rhof_[f] * D_[f];
          if (U_[f] >= 0) a += psi(static_cast<std::size_t>(mesh.owner[f])) * U_[f];
        });
    for (std::size_t f = 0; f < B; ++f) {
      const auto P = static_cast<std::size_t>(mesh.boundary_owner[f]);
      switch (bs.flow[f]) {
        case FaceFlow::Closed:
          break;
        case FaceFlow::Inflow:
          L_.diag[P] += bs.dmflux_dp[f];
          break;
        case FaceFlow::FixedPressure:
          L_.diag[P] += brho_[f] * bD_[f] + std::max(bU_[f], 0.0) * psi(P);
          break;
        case FaceFlow::Extrapolated:
          L_.diag[P] += psi(P) * bU_[f];
          break;
      }
    }
    if (!q.time.steady) parallel_for(N, [&](std::size_t c) { L_.diag[c] += q.time.a0 * psi(c) * g.J[c] / q.time.dt_of(c); });
    // A constant density makes the p' equation a symmetric Laplacian (psi = 0), and in a
    // closed domain a singular one: its level is then held at cell 0 (p'_0 -> 0).
    L_.symmetric = incompressible;
    if (incompressible && std::none_of(bs.flow.begin(), bs.flow.end(), [](FaceFlow x) {
          return x == FaceFlow::FixedPressure || x == FaceFlow::Extrapolated;
        }))
      L_.diag[0] *= 2.0;
  }
  SolverControl control = s.pressure_solver;
  if (last && s.final_corrector_absolute) control.relative = 0.0;
  bool reuse = same_matrix;  // the non-orthogonal correctors' solves share the matrix too
  auto solve = [&](std::vector<double>& x, const std::vector<double>& b) {
    const bool mg = s.pressure_method == GasSettings::PressureMethod::Multigrid;
    const std::vector<double>* w = weights_.empty() ? nullptr : &weights_;
    return incompressible ? (mg ? multigrid_.solve(L_, x, b, control, w, std::exchange(reuse, true)) : solve_pcg_dic(L_, x, b, control))
                          : (mg ? multigrid_.solve_bicgstab(L_, x, b, control, w) : solve_bicgstab_dilu(L_, x, b, control));
  };
  pc_.assign(N, 0.0);
  SolveResult r = solve(pc_, rhs_);
  result.iterations = r.iterations;
  // Non-orthogonal correctors: the p' equation holds the orthogonal part of the flux
  // correction only; each corrector adds the rest, R_f (S - k d) . grad p'_f, explicitly
  // from the last p' and solves again. Without it PISO diverged on a 47-degree grid
  // whatever the time step (issue 19).
  nonorth_.assign(F, 0.0);
  for (int pass = 0; pass < s.non_orthogonal_correctors && std::isfinite(r.final_residual); ++pass) {
    pb_.resize(B);
    for (std::size_t f = 0; f < B; ++f)
      pb_[f] = bs.flow[f] == FaceFlow::FixedPressure ? 0.0 : pc_[static_cast<std::size_t>(mesh.boundary_owner[f])];
    gauss_gradient(mesh, pc_, pb_, gpc_);
    parallel_for(F, [&](std::size_t f) {
      const Eigen::Vector3d& S = mesh.area[f];
      const Eigen::Vector3d& d = mesh.delta[f];
      nonorth_[f] = rAtf_[f] * (S - orthogonal_coefficient(S, d) * d).dot(interpolate(mesh, gpc_, f));
    });
    b_ = rhs_;  // plus the outflow the explicit part adds: rho_f R_f (S - k d) . grad p'
    gather_faces(
        mesh, b_, [&](std::size_t f, double& x) { x -= rhof_[f] * nonorth_[f]; }, [&](std::size_t f, double& x) { x += rhof_[f] * nonorth_[f]; });
    r = solve(pc_, b_);
    result.iterations += r.iterations;
  }
  if (!std::isfinite(r.final_residual))
    throw std::runtime_error("flow solver diverged (pressure-correction residual is not finite): reduce the time step");
  // Corrections: the mass fluxes exactly as in the p' equation (so continuity holds to the
  // solver's tolerance), the volume fluxes by their pressure part.
  parallel_for(F, [&](std::size_t f) {
    const auto o = static_cast<std::size_t>(mesh.owner[f]), n = static_cast<std::size_t>(mesh.neighbour[f]);
    const double dp = pc_[n] - pc_[o];
    const double up = U_[f] >= 0 ? psi(o) * pc_[o] : psi(n) * pc_[n];
    now.mflux[f] = rhof_[f] * (U_[f] - D_[f] * dp - nonorth_[f]) + up * U_[f];
    now.vflux[f] = U_[f] + g.flux[f] - D_[f] * dp - nonorth_[f];  // absolute
  });
  for (std::size_t f = 0; f < B; ++f) {
    const auto P = static_cast<std::size_t>(mesh.boundary_owner[f]);
    switch (bs.flow[f]) {
      case FaceFlow::Closed:
        now.bmflux[f] = 0.0;
        now.bvflux[f] = g.bflux[f];
        break;
      case FaceFlow::Inflow:
        now.bmflux[f] = bs.mflux[f] + bs.dmflux_dp[f] * pc_[P];
        now.bvflux[f] = bU_[f] + g.bflux[f];
        break;
      case FaceFlow::FixedPressure: {
        const double F_b = bU_[f] + bD_[f] * pc_[P];  // relative
        now.bmflux[f] = brho_[f] * F_b + (bU_[f] > 0 ? psi(P) * pc_[P] * bU_[f] : 0.0);
        now.bvflux[f] = F_b + g.bflux[f];
        break;
      }
      case FaceFlow::Extrapolated:
        now.bmflux[f] = (brho_[f] + psi(P) * pc_[P]) * bU_[f];
        now.bvflux[f] = bU_[f] + g.bflux[f];
        break;
    }
  }
  // As for the temperature: a pressure below a fifth of its value is held there, and the
  // solver stops if the step ends so (a gas's; an incompressible fluid's is only relative).
  result.clipped = 0;
  for (std::size_t c = 0; c < N; ++c) {
    if (!std::isfinite(pc_[c]))
      throw std::runtime_error(fmt::format("compressible flow solver: pressure correction not finite in {}", mesh.describe_cell(c)));
    const double p = now.p[c] + relax_pressure * pc_[c];
    if (!incompressible && p < 0.2 * now.p[c]) {
      if (result.clipped++ == 0) result.clipped_cell = c, result.clipped_value = p;
      pc_[c] = -0.8 * now.p[c] / relax_pressure;
    }
    now.p[c] += relax_pressure * pc_[c];
  }
  // Velocities from the corrected pressure: u = HbyA - (V/a_P) grad p* - R grad(p - p*),
  // R = V/a_P, or SIMPLEC's V/(a_P - sum |a_nb|).
  for (int k = 0; k < 3; ++k)
    parallel_for(N, [&](std::size_t c) { now.u[static_cast<std::size_t>(k)][c] = hbya[static_cast<std::size_t>(k)][c] - rAU[c] * gp_[c](k); });
  pb_.resize(B);
  for (std::size_t f = 0; f < B; ++f)
    pb_[f] = bs.flow[f] == FaceFlow::FixedPressure ? 0.0 : relax_pressure * pc_[static_cast<std::size_t>(mesh.boundary_owner[f])];
  parallel_for(N, [&](std::size_t c) { pc_[c] *= relax_pressure; });
  gauss_gradient(mesh, pc_, pb_, gp_);
  for (int k = 0; k < 3; ++k) parallel_for(N, [&](std::size_t c) { now.u[static_cast<std::size_t>(k)][c] -= rAt_[c] * gp_[c](k); });
  parallel_for(N, [&](std::size_t c) { now.rho[c] = s.gas.density(now.p[c], now.T[c]); });
  return result;
}

}  // namespace partita::fluid

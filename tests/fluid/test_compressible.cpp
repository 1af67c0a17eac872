// Compressible flow solver against exact solutions (issue 16).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "partita/fluid/compressible/gas_solver.hpp"
#include "partita/mesh/generators.hpp"
#include "riemann.hpp"

namespace partita::fluid {
namespace {
using mesh::Boundary;
using testing::ExactRiemann;
using testing::Primitive;

TEST(ExactRiemann, ReproducesThePublishedSodSolution) {
  // ../shared/reference/cfd.md: p* 0.30313, u* 0.92745, rho*_L 0.42632, rho*_R 0.26557,
  // shock speed 1.75216; at t = 0.2 from x0 = 0.5: head 0.2634, tail 0.4859, contact
  // 0.6855, shock 0.8504.
  const ExactRiemann r({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  EXPECT_NEAR(r.p_star(), 0.30313, 1e-5);
  EXPECT_NEAR(r.u_star(), 0.92745, 1e-5);
  EXPECT_NEAR(r.rho_star_left(), 0.42632, 1e-5);
  EXPECT_NEAR(r.rho_star_right(), 0.26557, 1e-5);
  EXPECT_NEAR(r.right_shock_speed(), 1.75216, 1e-5);
  EXPECT_NEAR(0.5 + 0.2 * r.left_head_speed(), 0.2634, 1e-4);
  EXPECT_NEAR(0.5 + 0.2 * r.left_tail_speed(), 0.4859, 1e-4);
  EXPECT_NEAR(0.5 + 0.2 * r.u_star(), 0.6855, 1e-4);
  EXPECT_NEAR(0.5 + 0.2 * r.right_shock_speed(), 0.8504, 1e-4);
}

// The Sod shock tube on a row of cells (closed by slip walls the waves do not reach by
// t = 0.2), optionally skewed: x += y tan(skew) on a tube several cells high.
struct ShockTube {
  std::vector<double> x, rho, u, p;  // along the tube, at the cell centres (x unskewed)
  double dx = 0;
  int steps = 0, outer = 0;
  double max_outer = 0;
};

ShockTube sod(int n, double skew_degrees, int cells_high, double courant, GasSettings s) {
  mesh::BoxSpec box;
  box.points = {n + 1, cells_high + 1, 2};
  box.lengths = {1.0, 0.02 * cells_high, 0.02};
  box.skew_degrees = skew_degrees;
  box.faces = {{{Boundary::Slip, ""}, {Boundary::Slip, ""}, {Boundary::Slip, ""}, {Boundary::Slip, ""}, {Boundary::Slip, ""},
                {Boundary::Slip, ""}}};
  s.gas.R = 1.0;  // T = p / rho
  s.inviscid = true;
  GasSolver solver(mesh::box_grid(box), s);
  const double shear = std::tan(skew_degrees * M_PI / 180.0);
  solver.set_state([&](const Eigen::Vector3d& c) {
    const double x = c.x() - c.y() * shear;
    return x < 0.5 ? GasCellState{Eigen::Vector3d::Zero(), 1.0, 1.0} : GasCellState{Eigen::Vector3d::Zero(), 0.1, 0.8};
  });
  ShockTube t;
  t.dx = 1.0 / n;
  // Time step from the fastest wave (the shock, 1.75) at the given Courant number.
  const double dt = courant * t.dx / 1.75216;
  const int steps = static_cast<int>(std::ceil(0.2 / dt - 1e-9));
  for (int k = 0; k < steps; ++k) {
    const auto st = solver.step(0.2 / steps);
    EXPECT_TRUE(st.converged) << "step " << k << ": " << st.iterations << " outer iterations, residuals " << st.momentum_residual
                              << " " << st.continuity << " " << st.energy_residual;
    t.outer += st.iterations;
    t.max_outer = std::max(t.max_outer, static_cast<double>(st.iterations));
  }
  t.steps = steps;
  const auto& m = solver.mesh();
  const auto& q = solver.fields();
  for (std::size_t c = 0; c < m.cells(); ++c) {
    if (m.centre[c].y() > 0.02) continue;  // the bottom row
    t.x.push_back(m.centre[c].x() - m.centre[c].y() * shear);
    t.rho.push_back(q.rho[c]);
    t.u.push_back(q.u[0][c]);
    t.p.push_back(q.p[c]);
  }
  return t;
}

struct SodErrors {
  double rho = 0, u = 0, p = 0;  // L1 over the tube
  double shock = 0, contact = 0, expansion = 0;  // position error of each wave's midpoint, in cells
};

// Where a monotone stretch of f between x in [a, b] crosses `level` (linear between centres).
double crossing(const std::vector<double>& x, const std::vector<double>& f, double level, double a, double b) {
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    if (x[i] >= a && x[i + 1] <= b && (f[i] - level) * (f[i + 1] - level) <= 0 && f[i] != f[i + 1])
      return x[i] + (level - f[i]) / (f[i + 1] - f[i]) * (x[i + 1] - x[i]);
  return NAN;
}

SodErrors sod_errors(const ShockTube& t) {
  const ExactRiemann r({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  SodErrors e;
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    const Primitive w = r.sample((t.x[i] - 0.5) / 0.2);
    e.rho += std::abs(t.rho[i] - w.rho) * t.dx;
    e.u += std::abs(t.u[i] - w.u) * t.dx;
    e.p += std::abs(t.p[i] - w.p) * t.dx;
  }
  // Wave positions: the shock where p is halfway between p* and p_R, the contact where rho
  // is halfway between rho*_L and rho*_R, the expansion where u is u*/2 (exact: inside the fan).
  const double shock = 0.5 + 0.2 * r.right_shock_speed(), contact = 0.5 + 0.2 * r.u_star();
  const double xs = crossing(t.x, t.p, 0.5 * (r.p_star() + 0.1), contact + 0.02, 1.0);
  const double xc = crossing(t.x, t.rho, 0.5 * (r.rho_star_left() + r.rho_star_right()), 0.55, shock - 0.02);
  const double fan = crossing(t.x, t.u, 0.5 * r.u_star(), 0.0, 0.55);
  // Exact: u = 2/(g+1) (c_L + s) = u*/2 at s = (g+1)/4 u* - c_L.
  const double xe = 0.5 + 0.2 * ((1.4 + 1) / 4 * r.u_star() - std::sqrt(1.4));
  e.shock = std::abs(xs - shock) / t.dx;
  e.contact = std::abs(xc - contact) / t.dx;
  e.expansion = std::abs(fan - xe) / t.dx;
  return e;
}

GasSettings shock_tube_settings() {
  GasSettings s;
  s.outer_iterations = 50;
  s.outer_tolerance = 1e-6;
  s.relax_velocity = 0.8;
  s.relax_pressure = 0.5;
  s.relax_energy = 0.9;
  return s;
}

TEST(SodShockTube, MatchesTheExactRiemannSolutionAndConvergesWithRefinement) {
  std::vector<SodErrors> errors;
  for (int n : {100, 200, 400}) {
    const ShockTube t = sod(n, 0.0, 1, 0.5, shock_tube_settings());
    const SodErrors e = sod_errors(t);
    std::printf("Sod, %d cells, %d steps (%.1f outer iterations per step, at most %.0f): L1 rho %.5f u %.5f p %.5f; "
                "positions (cells) shock %.2f contact %.2f expansion %.2f\n",
                n, t.steps, static_cast<double>(t.outer) / t.steps, t.max_outer, e.rho, e.u, e.p, e.shock, e.contact,
                e.expansion);
    EXPECT_LT(e.shock, 2.0) << n;
    EXPECT_LT(e.contact, 2.0) << n;
    EXPECT_LT(e.expansion, 2.0) << n;
    errors.push_back(e);
  }
  for (std::size_t k = 1; k < errors.size(); ++k) {
    EXPECT_LT(errors[k].rho, 0.8 * errors[k - 1].rho);
    EXPECT_LT(errors[k].u, 0.8 * errors[k - 1].u);
    EXPECT_LT(errors[k].p, 0.8 * errors[k - 1].p);
  }
}

}  // namespace
}  // namespace partita::fluid

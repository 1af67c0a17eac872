// Flow-solver verification against published and exact solutions (issue 5).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <numeric>

#include "cavity.hpp"

#ifndef PARTITA_REFERENCE_DIR
#error "PARTITA_REFERENCE_DIR must point at tests/reference"
#endif

namespace partita::fluid {
namespace {
using namespace testing;
using grid::Boundary;

FlowSettings simplec(FlowSettings s) {
  s.consistent = true;
  s.relax_velocity = 0.9;
  s.relax_pressure = 1.0;
  return s;
}

// u(x = 0.5, y) at Ghia's y and v(x, y = 0.5) at Ghia's x, from a solution.
std::vector<double> centreline_samples(const FlowSolver& s, int n, const GhiaTable& g) {
  GhiaTable probe = g;
  std::vector<double> out;
  for (std::size_t k = 0; k < g.u_vertical.size() + g.v_horizontal.size(); ++k) {
    GhiaTable one;
    const bool is_u = k < g.u_vertical.size();
    // A one-point table whose reference value is 0: the "error" is the sampled value.
    if (is_u) {
      one.u_vertical = {{g.u_vertical[k].first, 0.0}};
    } else {
      one.v_horizontal = {{g.v_horizontal[k - g.u_vertical.size()].first, 0.0}};
    }
    const auto e = compare_with_ghia(s, n, one);
    out.push_back(is_u ? e.u_error : e.v_error);
  }
  return out;
}

TEST(Cavity, Re100SteadyMatchesGhiaAndConvergesWithRefinement) {
  const auto ghia = read_ghia(std::string(PARTITA_REFERENCE_DIR) + "/ghia1982-cavity-re100.csv");
  std::vector<std::vector<double>> samples;
  for (int n : {16, 32, 64}) {
    FlowSolver s(cavity_grid(n), simplec(cavity_settings()));
    const auto t0 = std::chrono::steady_clock::now();
    const auto st = s.solve_steady(6000, 1e-7);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto e = compare_with_ghia(s, n, ghia);
    std::printf("cavity %dx%d: %d SIMPLEC iterations (%.1f s); |u - Ghia| max %.4f rms %.4f; |v - Ghia| max %.4f rms %.4f\n",
                n, n, st.iterations, secs, e.u_error, e.u_rms, e.v_error, e.v_rms);
    EXPECT_TRUE(st.converged) << n;
    EXPECT_LT(st.continuity_error, 1e-8);
    if (n == 64) {
      EXPECT_LT(e.u_error, 0.01);
      EXPECT_LT(e.v_error, 0.01);
    }
    samples.push_back(centreline_samples(s, n, ghia));
  }
  // Self-convergence: the change between successive grids shrinks (second order: about 4x).
  auto change = [&](std::size_t a, std::size_t b) {
    double m = 0;
    for (std::size_t k = 0; k < samples[a].size(); ++k) m = std::max(m, std::abs(samples[a][k] - samples[b][k]));
    return m;
  };
  const double c1 = change(0, 1), c2 = change(1, 2);
  std::printf("largest change of the centreline samples: 16->32 %.4f, 32->64 %.4f (ratio %.2f)\n", c1, c2, c1 / c2);
  EXPECT_GT(c1 / c2, 2.5);
}

// Plane Poiseuille flow: fully developed u = 6 U y (1 - y) / H^2 far from the inlet.
// `consistent`: SIMPLEC at 0.9 / 1 and the non-orthogonal correctors left to the grid.
double poiseuille_error(double skew, int blocks, int ny, bool consistent = false, std::vector<double>* u = nullptr) {
  grid::BoxSpec box;
  box.points = {6 * ny + 1, ny + 1, 2};
  box.lengths = {6.0, 1.0, 0.1};
  box.skew_degrees = skew;
  box.blocks = {blocks, 1, 1};
  box.faces = {{{Boundary::Inlet, "in"}, {Boundary::Outlet, "out"}, {Boundary::Wall, "bottom"}, {Boundary::Wall, "top"},
                {Boundary::Symmetry, ""}, {Boundary::Symmetry, ""}}};
  FlowSettings s;
  s.viscosity = 0.1;  // Re = 10: developed after about one channel height
  s.relax_velocity = 0.7;
  s.relax_pressure = 0.3;
  s.non_orthogonal_correctors = 1;
  if (consistent) s = simplec(s), s.non_orthogonal_correctors = -1;
  s.patches["in"] = {Eigen::Vector3d(1, 0, 0), 0.0};
  const auto grid = grid::box_grid(box);
  FlowSolver f(grid, s);
  if (consistent) {
    EXPECT_EQ(f.settings().non_orthogonal_correctors, skew >= kSkewedGrid ? 1 : 0);
  }
  const auto st = f.solve_steady(4000, 1e-7);
  if (u)  // up to one height before the outlet, whose face fluxes depend on the relaxation (docs/fluid.md)
    for (std::size_t c = 0; c < f.mesh().cells(); ++c)
      if (f.mesh().centre[c].x() - f.mesh().centre[c].y() * std::tan(skew * M_PI / 180.0) < 5.0) u->push_back(f.velocity(c).x());
  EXPECT_TRUE(st.converged) << "skew " << skew << " blocks " << blocks << ": " << st.iterations << " iterations";
  const auto& m = f.mesh();
  const double shear = std::tan(skew * M_PI / 180.0);
  double err = 0;
  for (std::size_t c = 0; c < m.cells(); ++c) {
    const double x = m.centre[c].x() - m.centre[c].y() * shear, y = m.centre[c].y();
    if (std::abs(x - 3.0) < 1.0 / ny) err = std::max(err, std::abs(f.velocity(c).x() - 6 * y * (1 - y)) / 1.5);
  }
  return err;
}

TEST(Poiseuille, ParabolicProfileOnASkewedGridAndAcrossABlockInterface) {
  // 40 cells across: the 0.1 % (20 cells give about 0.25 %: second order), and a
  // 30-degree skew or a block interface adds nothing measurable.
  const double straight = poiseuille_error(0.0, 1, 40), skewed = poiseuille_error(30.0, 1, 40),
               two_blocks = poiseuille_error(30.0, 2, 40);
  std::printf("Poiseuille, 40 cells across: largest error / u_max: orthogonal %.5f, skewed 30 deg %.5f, skewed, two blocks %.5f\n",
              straight, skewed, two_blocks);
  EXPECT_LT(straight, 1e-3);
  EXPECT_LT(skewed, 1e-3);
  EXPECT_LT(std::abs(skewed - straight), 2e-4);
  EXPECT_NEAR(two_blocks, skewed, 1e-9);  // the interface costs nothing
}

TEST(Poiseuille, SimplecOnAGridSkewed45DegreesConvergesToTheExactProfileAndToSimplesSolution) {
  // SIMPLEC at 0.9 / 1 diverged on skewed grids whatever the corrector count until its
  // face flux took the skew part of grad p too (issue 19). At 45 degrees it converges to
  // the exact profile (SIMPLE at 0.7 / 0.3 does not settle there: docs/fluid.md, grid
  // quality); at 30 degrees, where both converge, they give one field: SIMPLEC solves the
  // same discrete equations (but for the outlet cells, whose boundary flux is not
  // interpolated independently of the relaxation factors: 3.5e-4 there, 3e-6 elsewhere).
  const double e45 = poiseuille_error(45.0, 1, 20, true);
  std::vector<double> simple, consistent;
  const double e_simple = poiseuille_error(30.0, 1, 20, false, &simple), e_simplec = poiseuille_error(30.0, 1, 20, true, &consistent);
  double gap = 0;
  for (std::size_t c = 0; c < simple.size(); ++c) gap = std::max(gap, std::abs(simple[c] - consistent[c]));
  std::printf("Poiseuille, 20 cells across, largest error / u_max: SIMPLEC skewed 45 deg %.5f; skewed 30 deg SIMPLE %.5f, SIMPLEC "
              "%.5f, largest |u_SIMPLE - u_SIMPLEC| %.2e\n",
              e45, e_simple, e_simplec, gap);
  EXPECT_LT(e45, 4e-3);
  EXPECT_LT(e_simplec, 4e-3);
  EXPECT_LT(gap, 2e-5);
}

TEST(Poiseuille, WallPressureCarriedAlongTheWallIsTheExactLinearPressure) {
  // Developed plane Poiseuille flow has dp/dx = -12 mu U / H^2 across the whole height, so
  // the exact wall pressure at a face centre is the wall cell's plus dp/dx times their x
  // distance. On a grid skewed 30 degrees the wall cell's centre sits y_P tan 30 downstream
  // of its face: the cell's own value misses by that, the one carried along the wall does
  // not. (Carried the whole way, through the wall-normal part of a gradient whose wall face
  // holds the cell's value, it missed by 6.5e-3, a third of the offset: not offered.)
  grid::BoxSpec box;
  const int ny = 20;
  box.points = {6 * ny + 1, ny + 1, 2};
  box.lengths = {6.0, 1.0, 0.1};
  box.skew_degrees = 30.0;
  box.faces = {{{Boundary::Inlet, "in"}, {Boundary::Outlet, "out"}, {Boundary::Wall, "bottom"}, {Boundary::Wall, "top"},
                {Boundary::Symmetry, ""}, {Boundary::Symmetry, ""}}};
  std::map<WallPressure, double> worst;
  for (const WallPressure w : {WallPressure::Cell, WallPressure::Tangential}) {
    FlowSettings s;
    s.viscosity = 0.1;
    s.non_orthogonal_correctors = -1;
    s.wall_pressure = w;
    s.patches["in"] = {Eigen::Vector3d(1, 0, 0), 0.0};
    FlowSolver f(grid::box_grid(box), s);
    ASSERT_TRUE(f.solve_steady(4000, 1e-8).converged);
    const double dpdx = -12 * s.viscosity * 1.0 / 1.0;
    const auto& m = f.mesh();
    const auto p = f.patch_pressure("bottom");
    const auto patch = *std::find_if(m.patches.begin(), m.patches.end(), [](const Patch& q) { return q.name == "bottom"; });
    for (std::size_t k = 0; k < patch.size; ++k) {
      const std::size_t face = patch.start + k, P = static_cast<std::size_t>(m.boundary_owner[face]);
      if (m.boundary_centre[face].x() < 2.0 || m.boundary_centre[face].x() > 4.0) continue;  // developed, away from the outlet
      const double exact = f.pressure(P) + dpdx * (m.boundary_centre[face].x() - m.centre[P].x());
      worst[w] = std::max(worst[w], std::abs(p[k] - exact));
    }
  }
  const double offset = 12 * 0.1 * 0.5 / ny * std::tan(M_PI / 6);  // |dp/dx| y_P tan 30
  std::printf("wall pressure against the exact one, largest error: cell %.2e (|dp/dx| y_P tan 30 = %.2e), tangential %.2e\n",
              worst[WallPressure::Cell], offset, worst[WallPressure::Tangential]);
  EXPECT_NEAR(worst[WallPressure::Cell], offset, 0.05 * offset);
  EXPECT_LT(worst[WallPressure::Tangential], 0.02 * offset);
}

// The 2-D Taylor-Green vortex on a doubly periodic box (one cell thick, symmetry in z):
// u = sin x cos y F, v = -cos x sin y F, p = rho/4 (cos 2x + cos 2y) F^2, F = exp(-2 nu t),
// an exact Navier-Stokes solution. Returns the largest velocity error / F and the largest
// pressure error (both fields' means removed) / (rho F^2 / 2) at t = 1.
struct TaylorGreenError {
  double velocity = 0, pressure = 0, continuity = 0;
};
TaylorGreenError taylor_green(int n, double skew, std::array<int, 3> blocks, double thickness = 0.1) {
  // A skewed box (x += y tan phi) is periodic in y by (L_y tan phi, L_y): the vortex fits
  // when L_y = 2 pi m with m tan phi an integer (m = 2, tan phi = 0.5).
  const double shear = std::tan(skew * M_PI / 180.0);
  const int m = skew == 0.0 ? 1 : 2;
  grid::BoxSpec box;
  box.points = {n + 1, m * n + 1, 2};
  box.lengths = {2 * M_PI, 2 * M_PI * m, thickness};
  box.skew_degrees = skew;
  box.blocks = blocks;
  box.faces = {{{Boundary::Periodic, ""}, {Boundary::Periodic, ""}, {Boundary::Periodic, ""}, {Boundary::Periodic, ""},
                {Boundary::Symmetry, ""}, {Boundary::Symmetry, ""}}};
  EXPECT_NEAR(m * shear, std::round(m * shear), 1e-12) << "the skewed box is not periodic for the vortex";
  FlowSettings s;
  s.density = 1.0;
  s.viscosity = 0.1;
  s.algorithm = Algorithm::Piso;
  s.convection = Convection::Central;  // second order: the field is smooth and Re = 10
  s.non_orthogonal_correctors = skew == 0.0 ? 0 : 1;
  s.pressure_solver.tolerance = 1e-12;
  FlowSolver f(grid::box_grid(box), s);
  f.set_velocity([](const Eigen::Vector3d& x) { return Eigen::Vector3d(std::sin(x.x()) * std::cos(x.y()), -std::cos(x.x()) * std::sin(x.y()), 0); });
  const double dt = 0.005;
  StepStats st;
  for (int k = 0; k < 200; ++k) st = f.step(dt);
  const double F = std::exp(-2 * s.viscosity / s.density * 1.0);
  const auto& mesh = f.mesh();
  std::vector<double> pe(mesh.cells());
  TaylorGreenError e;
  for (std::size_t c = 0; c < mesh.cells(); ++c) {
    const Eigen::Vector3d& x = mesh.centre[c];
    const Eigen::Vector3d exact(std::sin(x.x()) * std::cos(x.y()) * F, -std::cos(x.x()) * std::sin(x.y()) * F, 0);
    e.velocity = std::max(e.velocity, (f.velocity(c) - exact).norm() / F);
    pe[c] = f.pressure(c) - s.density / 4 * (std::cos(2 * x.x()) + std::cos(2 * x.y())) * F * F;
  }
  const double mean = std::accumulate(pe.begin(), pe.end(), 0.0) / static_cast<double>(pe.size());
  for (const double d : pe) e.pressure = std::max(e.pressure, std::abs(d - mean) / (0.5 * s.density * F * F));
  e.continuity = st.continuity_error;
  return e;
}

TEST(TaylorGreen, PeriodicVortexDecaysAsTheExactSolutionWithSecondOrderConvergence) {
  // Orders from 32 to 64 cells: on 16 the time-step-independent interpolation's
  // pressure-smoothing term (its V / a_P of the steady operator) still dominates the
  // error. The one-cell layer's thickness must not matter: the old incompressible solver's
  // slip faces added mu |S|^2/(S.d) to a_P, which damped that term by a factor the
  // thickness set (16^2: 2.7e-3 at 0.1, 3.3e-2 at 1).
  const double skew = std::atan(0.5) * 180 / M_PI;
  const auto coarse = taylor_green(16, 0.0, {1, 1, 1}), fine = taylor_green(32, 0.0, {1, 1, 1}), finest = taylor_green(64, 0.0, {1, 1, 1});
  const auto thick = taylor_green(16, 0.0, {1, 1, 1}, 1.0);
  const auto skewed_coarse = taylor_green(16, skew, {1, 1, 1}), skewed = taylor_green(32, skew, {1, 1, 1});
  const auto split = taylor_green(32, 0.0, {2, 2, 1});
  std::printf("Taylor-Green vortex at t = 1 (nu = 0.1, PISO, central), largest |u - exact| / F and |p - exact| / (rho F^2 / 2):\n"
              "  orthogonal 16^2 %.2e / %.2e, 32^2 %.2e / %.2e, 64^2 %.2e / %.2e (ratios 32 -> 64 %.2f / %.2f)\n"
              "  16^2 ten times as thick %.2e / %.2e\n"
              "  skewed 26.6 deg 16 x 32 %.2e / %.2e, 32 x 64 %.2e / %.2e (ratios %.2f / %.2f)\n"
              "  32^2 on 2 x 2 blocks %.2e / %.2e\n",
              coarse.velocity, coarse.pressure, fine.velocity, fine.pressure, finest.velocity, finest.pressure,
              fine.velocity / finest.velocity, fine.pressure / finest.pressure, thick.velocity, thick.pressure, skewed_coarse.velocity,
              skewed_coarse.pressure, skewed.velocity, skewed.pressure, skewed_coarse.velocity / skewed.velocity,
              skewed_coarse.pressure / skewed.pressure, split.velocity, split.pressure);
  EXPECT_LT(finest.velocity, 1e-3);
  EXPECT_LT(finest.pressure, 1e-2);
  EXPECT_GT(fine.velocity / finest.velocity, 3.5);  // second order in space
  EXPECT_GT(fine.pressure / finest.pressure, 2.8);
  EXPECT_NEAR(thick.velocity, coarse.velocity, 1e-6 * coarse.velocity);
  EXPECT_NEAR(thick.pressure, coarse.pressure, 1e-6 * coarse.pressure);
  EXPECT_LT(skewed.velocity, 2e-2);  // across skewed periodic faces: still second order
  EXPECT_GT(skewed_coarse.velocity / skewed.velocity, 3.5);
  EXPECT_GT(skewed_coarse.pressure / skewed.pressure, 2.5);  // measured 2.80: the skewed pressure is not yet asymptotic at 16 x 32
  EXPECT_NEAR(split.velocity, fine.velocity, 1e-9);  // periodic pairs across blocks cost nothing
  EXPECT_NEAR(split.pressure, fine.pressure, 1e-8);
  for (const auto& e : {coarse, fine, finest, skewed_coarse, skewed, split}) EXPECT_LT(e.continuity, 1e-9);
}

// The Taylor-Green vortex (16 x 16, nu = 0.1) on a grid whose interior points oscillate in
// time; the velocity at t = 0.5 of a run of the given number of steps, SIMPLE iterated to
// convergence in every step.
std::vector<double> taylor_green_on_a_moving_grid(int steps, Gcl gcl) {
  grid::BoxSpec box;
  box.points = {17, 17, 2};
  box.lengths = {2 * M_PI, 2 * M_PI, 0.1};
  box.faces = {{{Boundary::Periodic, ""}, {Boundary::Periodic, ""}, {Boundary::Periodic, ""}, {Boundary::Periodic, ""},
                {Boundary::Symmetry, ""}, {Boundary::Symmetry, ""}}};
  const grid::Grid ref = grid::box_grid(box);
  auto grid_at = [&](double t) {
    grid::Grid g = ref;
    for (auto& b : g.blocks)
      for (auto& p : b.points) {
        const double s = 0.1 * std::sin(2 * M_PI * t / 0.4) * std::sin(p.x()) * std::sin(p.y());
        p += Eigen::Vector3d(s, 0.5 * s, 0);
      }
    return g;
  };
  FlowSettings s;
  s.viscosity = 0.1;
  s.gcl = gcl;  // the second-order schemes bring BDF2
  s.convection = Convection::Central;
  s.outer_iterations = 400;
  s.outer_tolerance = 1e-11;
  s.relax_velocity = 0.9;
  s.relax_pressure = 1.0;
  s.consistent = true;
  s.pressure_solver = s.momentum_solver = {1e-15, 0.0, 2000};
  FlowSolver f(ref, s);
  f.set_velocity([](const Eigen::Vector3d& x) { return Eigen::Vector3d(std::sin(x.x()) * std::cos(x.y()), -std::cos(x.x()) * std::sin(x.y()), 0); });
  const double dt = 0.5 / steps;
  for (int n = 1; n <= steps; ++n) {
    const grid::Grid g = grid_at(n * dt);
    EXPECT_TRUE(f.step(dt, &g).converged) << steps << " steps, step " << n;
  }
  std::vector<double> u;
  for (std::size_t c = 0; c < f.mesh().cells(); ++c) u.push_back(f.velocity(c).x()), u.push_back(f.velocity(c).y());
  return u;
}

TEST(TimeOrder, Bdf2WithTheSecondOrderGclIsSecondOrderOnAMovingGrid) {
  // Self-convergence in dt on the same grid: differences between runs of 10, 20, 40, 80 steps.
  std::vector<double> finest;
  for (const Gcl gcl : {Gcl::FirstOrderImplicit, Gcl::SecondOrderImplicit}) {
    std::vector<std::vector<double>> runs;
    for (const int steps : {10, 20, 40, 80}) runs.push_back(taylor_green_on_a_moving_grid(steps, gcl));
    std::vector<double> d;
    for (std::size_t k = 0; k + 1 < runs.size(); ++k) {
      double e = 0;
      for (std::size_t i = 0; i < runs[k].size(); ++i) e = std::max(e, std::abs(runs[k][i] - runs[k + 1][i]));
      d.push_back(e);
    }
    const double order1 = std::log2(d[0] / d[1]), order2 = std::log2(d[1] / d[2]);
    std::printf("Taylor-Green on a moving grid, %s: differences %.3e %.3e %.3e; observed order %.2f, %.2f\n",
                gcl == Gcl::SecondOrderImplicit ? "BDF2 + second-order GCL" : "backward Euler + first-order GCL", d[0], d[1], d[2],
                order1, order2);
    finest.push_back(d[2]);
    if (gcl == Gcl::SecondOrderImplicit) {
      EXPECT_GT(order2, 1.8);
    } else {
      EXPECT_NEAR(order2, 1.0, 0.2);
    }
  }
  EXPECT_LT(finest[1], 0.2 * finest[0]);
}

// The steady cavity by iterated SIMPLE in time: from the steady state reached with
// dt = 1, continue with dt = 0.1 and 0.01. The time-step-independent interpolation keeps
// that state (its fixed point does not depend on dt); Rhie-Chow's original moves to a
// dt-dependent one.
TEST(Cavity, TimeStepIndependentInterpolationGivesTheSamePressureForAnyTimeStep) {
  const int n = 16;
  for (auto interpolation : {Interpolation::TimeStepIndependent, Interpolation::RhieChow}) {
    FlowSettings s = cavity_settings();
    s.interpolation = interpolation;
    s.outer_iterations = 500;
    s.outer_tolerance = 1e-11;
    s.pressure_solver.tolerance = s.momentum_solver.tolerance = 1e-14;  // below the outer tolerance
    FlowSolver f(cavity_grid(n), s);
    for (int k = 0; k < 200; ++k) f.step(1.0);
    const std::vector<double> p1 = f.pressure();
    auto centred = [](std::vector<double> p) {
      const double mean = std::accumulate(p.begin(), p.end(), 0.0) / static_cast<double>(p.size());
      for (auto& x : p) x -= mean;
      return p;
    };
    double deviation[2] = {0, 0};
    int idx = 0;
    for (double dt : {0.1, 0.01}) {
      FlowSolver g = f;
      for (int k = 0; k < 20; ++k) g.step(dt);
      const auto a = centred(p1), b = centred(g.pressure());
      for (std::size_t c = 0; c < a.size(); ++c) deviation[idx] = std::max(deviation[idx], std::abs(a[c] - b[c]));
      ++idx;
    }
    const bool tsi = interpolation == Interpolation::TimeStepIndependent;
    std::printf("%s: largest pressure change from the dt = 1 steady state: dt = 0.1 %.2e, dt = 0.01 %.2e\n",
                tsi ? "time-step-independent" : "original Rhie-Chow", deviation[0], deviation[1]);
    if (tsi) {
      EXPECT_LT(std::max(deviation[0], deviation[1]), 1e-6);
    } else {
      EXPECT_GT(deviation[1], 1e-2);
    }
  }
}


// The same unsteady problem (cavity from rest to t = 2, Re = 100, backward Euler) by
// PISO with 4 correctors and by SIMPLE iterated to convergence in every step. PISO
// linearizes the convecting flux and splits pressure from velocity, so the two differ by
// O(dt): the difference must shrink with dt like that, at a fraction of SIMPLE's cost.
TEST(Cavity, PisoAgreesWithIteratedSimpleAsTheTimeStepShrinks) {
  const int n = 16;
  double previous = 0;
  for (double dt : {0.05, 0.025, 0.0125}) {
    const int steps = static_cast<int>(std::lround(2.0 / dt));
    FlowSettings piso = cavity_settings();
    piso.algorithm = Algorithm::Piso;
    FlowSettings simple = cavity_settings();
    simple.algorithm = Algorithm::Simple;
    simple.outer_iterations = 400;
    simple.outer_tolerance = 1e-9;
    FlowSolver a(cavity_grid(n), piso), b(cavity_grid(n), simple);
    double ta = 0, tb = 0, diff = 0;
    int outer = 0;
    for (int k = 0; k < steps; ++k) {
      auto t0 = std::chrono::steady_clock::now();
      a.step(dt);
      auto t1 = std::chrono::steady_clock::now();
      const auto st = b.step(dt);
      auto t2 = std::chrono::steady_clock::now();
      ASSERT_TRUE(st.converged) << "SIMPLE step " << k;
      outer += st.iterations;
      ta += std::chrono::duration<double>(t1 - t0).count();
      tb += std::chrono::duration<double>(t2 - t1).count();
    }
    for (std::size_t c = 0; c < a.mesh().cells(); ++c) diff = std::max(diff, (a.velocity(c) - b.velocity(c)).norm());
    std::printf("cavity %dx%d to t = 2 with dt %.4f: max |u_PISO - u_SIMPLE| = %.2e; per step PISO %.2f ms, "
                "SIMPLE %.2f ms (%.1f outer iterations): SIMPLE / PISO = %.1f\n",
                n, n, dt, diff, 1e3 * ta / steps, 1e3 * tb / steps, static_cast<double>(outer) / steps, tb / ta);
    if (previous > 0) {
      EXPECT_GT(previous / diff, 1.6) << "dt " << dt;
    }
    previous = diff;
  }
  EXPECT_LT(previous, 0.02);
}

// The seed's 2-D channel test of the GCL schemes (its Figures 4-25 to 4-27, Table 4-1):
// a 15 x 1 channel at Re = 100 (151 x 11 points), the steady developing flow, then the
// grid's x-lines pulled towards the centre by a different amount every step while SIMPLE
// converges each step. The "exact" solution is the steady flow on the same grid at rest;
// the error norm is the RMS of u - u_steady over the cells, per step and scheme.
TEST(Channel, SeedGclTestErrorNormsPerScheme) {
  auto grid_at = [](double c) {
    grid::BoxSpec box;
    box.points = {151, 11, 2};
    box.lengths = {15.0, 1.0, 0.1};
    box.faces = {{{Boundary::Inlet, "in"}, {Boundary::Outlet, "out"}, {Boundary::Wall, "bottom"}, {Boundary::Wall, "top"},
                  {Boundary::Symmetry, ""}, {Boundary::Symmetry, ""}}};
    grid::Grid g = grid::box_grid(box);
    for (auto& p : g.blocks[0].points) {
      const double xi = p.x() / 15.0;
      p.x() = 15.0 * (xi - c * std::sin(2 * M_PI * xi) / (2 * M_PI));  // clustered towards the centre
    }
    return g;
  };
  FlowSettings base;
  base.viscosity = 0.01;
  base.patches["in"] = {Eigen::Vector3d(1, 0, 0), 0.0};
  base.relax_velocity = 0.7;
  base.relax_pressure = 0.3;
  base.outer_iterations = 2000;
  base.outer_tolerance = 1e-8;
  const double clustering[3] = {0.05, 0.1, 0.075};  // the grid at steps 1, 2, 3 (grid speeds up to 0.24 U)
  std::printf("step  1st-order implicit  1st-order averaged  2nd-order implicit  2nd-order averaged  no GCL\n");
  double norms[3][5];
  int col = 0;
  for (auto scheme : {Gcl::FirstOrderImplicit, Gcl::FirstOrderAveraged, Gcl::SecondOrderImplicit, Gcl::SecondOrderAveraged,
                      Gcl::NewGridVolume}) {
    FlowSettings s = base;
    s.gcl = scheme;
    FlowSolver f(grid_at(0.0), s);
    ASSERT_TRUE(f.solve_steady(20000, 1e-8).converged);
    for (int k = 0; k < 3; ++k) {
      const grid::Grid g = grid_at(clustering[k]);
      const auto st = f.step(1.0, &g);
      ASSERT_TRUE(st.converged) << "step " << k + 1;
      FlowSolver steady(g, base);
      ASSERT_TRUE(steady.solve_steady(20000, 1e-8).converged);
      double sum = 0;
      for (std::size_t c = 0; c < f.mesh().cells(); ++c) sum += (f.velocity(c) - steady.velocity(c)).squaredNorm();
      norms[k][col] = std::sqrt(sum / static_cast<double>(f.mesh().cells()));
    }
    ++col;
  }
  for (int k = 0; k < 3; ++k) {
    std::printf("%d     %.4f              %.4f              %.4f              %.4f              %.4f\n", k + 1, norms[k][0],
                norms[k][1], norms[k][2], norms[k][3], norms[k][4]);
    for (int c = 0; c < 4; ++c) EXPECT_LT(norms[k][c], 0.1);
  }
}

}  // namespace
}  // namespace partita::fluid

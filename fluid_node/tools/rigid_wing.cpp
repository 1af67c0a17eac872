// partita_rigid_wing: steady inviscid (Euler) flow around the rigid AGARD 445.6 wing on
// the mesh node's O-H grid with the compressible solver, marched in pseudo-time: prints
// the lift coefficient as it settles, then C_L, C_D, C_M and the pressure coefficient at
// three span stations, and the cost per step (docs/fluid.md).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "partita/fluid/compressible/gas_solver.hpp"
#include "partita/mesh/generators.hpp"

int main(int argc, char** argv) {
  using namespace partita;
  CLI::App app{"Rigid AGARD 445.6 wing in Euler flow: steady C_L and C_p"};
  std::string level = "xcoarse", cp_file;
  double mach = 0.96, alpha = 1.0, density = 0.0634, sound_speed = 324.0, courant = 50.0, tolerance = 1e-5;
  int steps = 400, outer = 5, threads = 1;
  app.add_option("--level", level, "grid level: xcoarse, coarse, medium, fine")->check(CLI::IsMember({"xcoarse", "coarse", "medium", "fine"}))->capture_default_str();
  app.add_option("--mach", mach, "free-stream Mach number")->capture_default_str();
  app.add_option("--alpha", alpha, "angle of attack [deg]")->capture_default_str();
  app.add_option("--density", density, "free-stream density [kg/m^3] (Yates' test point)")->capture_default_str();
  app.add_option("--sound-speed", sound_speed, "free-stream speed of sound [m/s]")->capture_default_str();
  app.add_option("--courant", courant, "acoustic Courant number of the pseudo-steps in the smallest cell")->capture_default_str();
  app.add_option("--steps", steps, "pseudo-steps at most")->capture_default_str();
  app.add_option("--outer", outer, "outer iterations per pseudo-step")->capture_default_str();
  app.add_option("--tolerance", tolerance, "stop when C_L changes less than this per 10 steps")->capture_default_str();
  app.add_option("--threads", threads, "threads")->capture_default_str();
  app.add_option("--cp", cp_file, "write the wall pressure coefficient (x/c, y/s, z, cp, patch) to this CSV");
  CLI11_PARSE(app, argc, argv);
  mesh::WingSpec w;
  if (level == "xcoarse") {
    w.chord_points = 16, w.near_points = 8, w.far_points = 5, w.span_points = 11, w.beyond_points = 4;
    w.first_spacing = 0.004;
  } else if (level == "coarse") {
    w.chord_points = 31, w.near_points = 15, w.far_points = 9, w.span_points = 21, w.beyond_points = 7;
  } else if (level == "medium") {
    w.chord_points = 61, w.near_points = 33, w.far_points = 17, w.span_points = 41, w.beyond_points = 13;
    w.first_spacing = 0.001;
  } else {
    w.chord_points = 101, w.near_points = 39, w.far_points = 19, w.span_points = 61, w.beyond_points = 13;
    w.first_spacing = 0.0005;
  }
  const mesh::Grid grid = mesh::swept_wing_grid(w);
  fluid::GasSettings s;
  s.inviscid = true;
  s.outer_iterations = outer;
  s.threads = threads;
  const double gamma = s.gas.gamma, T = sound_speed * sound_speed / (gamma * s.gas.R), p = density * s.gas.R * T, U = mach * sound_speed;
  const double a = alpha * M_PI / 180.0;
  const Eigen::Vector3d u(U * std::cos(a), 0.0, U * std::sin(a));
  s.patches["far-field"] = {fluid::GasCondition::FarField, u, p, T};
  fluid::GasSolver solver(grid, s);
  solver.set_uniform(u, p, T);
  const auto& m = solver.mesh();
  double smallest = 1e300;
  for (std::size_t c = 0; c < m.cells(); ++c) smallest = std::min(smallest, std::cbrt(m.volume[c]));
  // The smallest cell's size is its thinnest side: volume over the largest face.
  const double dt = courant * solver.courant_number(1.0, true) > 0 ? courant / solver.courant_number(1.0, true) : 1e-5;
  std::printf("AGARD 445.6 rigid, Euler, %s grid: %zu cells; M %.3f, alpha %.2f deg, rho %.4f, p %.1f Pa, T %.2f K, U %.1f m/s; "
              "pseudo-step %.3g s (acoustic Courant %.0f)\n",
              level.c_str(), m.cells(), mach, alpha, density, p, T, U, dt, courant);
  const double q = 0.5 * density * U * U, area = 0.3532, chord = 0.5587;
  const Eigen::Vector3d lift_dir(-std::sin(a), 0, std::cos(a)), drag_dir(std::cos(a), 0, std::sin(a));
  double cl = 0, cd = 0, cm = 0, cl_before = 1e300;
  const auto t0 = std::chrono::steady_clock::now();
  int n = 0;
  for (n = 1; n <= steps; ++n) {
    const auto st = solver.step(dt);
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    double M = 0;
    for (const char* patch : {"upper", "lower"}) {
      const auto pressures = solver.patch_pressure(patch);
      const auto& P = *std::find_if(m.patches.begin(), m.patches.end(), [&](const fluid::Patch& x) { return x.name == patch; });
      for (std::size_t f = 0; f < P.size; ++f) {
        const Eigen::Vector3d force = (pressures[f] - p) * m.boundary_area[P.start + f];
        F += force;
        M += (m.boundary_centre[P.start + f] - Eigen::Vector3d(0.27935, 0, 0)).cross(force).y();
      }
    }
    cl = F.dot(lift_dir) / (q * area), cd = F.dot(drag_dir) / (q * area), cm = M / (q * area * chord);
    if (n % 10 == 0) {
      std::printf("step %4d: C_L %.5f C_D %.5f C_M %.5f; outer %d, residuals %.1e %.1e %.1e; largest Mach %.3f\n", n, cl, cd, cm,
                  st.iterations, st.momentum_residual, st.continuity, st.energy_residual,
                  [&] { double mx = 0; for (std::size_t c = 0; c < m.cells(); ++c) mx = std::max(mx, solver.mach(c)); return mx; }());
      std::fflush(stdout);
      if (std::abs(cl - cl_before) < tolerance) break;
      cl_before = cl;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("C_L %.5f C_D %.5f C_M %.5f after %d pseudo-steps, %.3f s per step\n", cl, cd, cm, std::min(n, steps), secs / std::min(n, steps));
  if (!cp_file.empty()) {
    std::ofstream out(cp_file);
    out << "x,y,z,cp,patch\n";
    for (const char* patch : {"upper", "lower"}) {
      const auto pressures = solver.patch_pressure(patch);
      const auto& P = *std::find_if(m.patches.begin(), m.patches.end(), [&](const fluid::Patch& x) { return x.name == patch; });
      for (std::size_t f = 0; f < P.size; ++f) {
        const Eigen::Vector3d& x = m.boundary_centre[P.start + f];
        out << fmt::format("{:.6f},{:.6f},{:.6f},{:.6f},{}\n", x.x(), x.y(), x.z(), (pressures[f] - p) / q, patch);
      }
    }
  }
  (void)smallest;
  return 0;
}

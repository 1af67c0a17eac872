#include "partita/fluid/fluid_node_solver.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "partita/coupling/dds_session.hpp"
#include "partita/coupling/state_io.hpp"
#include "partita/mesh/generators.hpp"

namespace partita::fluid {
namespace {
Eigen::Vector3d vector3(const CaseNode& n, const std::string& key, const Eigen::Vector3d& fallback) {
  if (!n.has(key)) return fallback;
  const auto v = n.get_double_list(key);
  if (v.size() != 3) n.fail(key, "needs three values [x, y, z]");
  return {v[0], v[1], v[2]};
}

SolverControl solver_control(const CaseNode& n, const std::string& key, SolverControl c) {
  if (!n.has(key)) return c;
  const CaseNode s = n.child(key);
  s.reject_unknown_keys({"tolerance", "relative", "max_iterations"});
  c.tolerance = s.get_double("tolerance", c.tolerance);
  c.relative = s.get_double("relative", c.relative);
  c.max_iterations = static_cast<int>(s.get_int("max_iterations", c.max_iterations));
  if (!(c.tolerance > 0) || c.relative < 0 || c.max_iterations < 1) n.fail(key, "needs tolerance > 0, relative >= 0, max_iterations >= 1");
  return c;
}
}  // namespace

FlowSettings read_flow_settings(const CaseNode& section) {
  FlowSettings s;
  const CaseNode f = section.optional_child("flow");
  f.reject_unknown_keys({"density", "viscosity", "algorithm", "correctors", "outer_iterations", "outer_tolerance",
                         "relax_velocity", "relax_pressure", "consistent", "convection", "interpolation", "gcl",
                         "non_orthogonal_correctors", "momentum_solver", "pressure_solver", "pressure_method", "threads"});
  s.density = f.get_double("density", s.density);
  s.viscosity = f.get_double("viscosity", s.viscosity);
  if (!(s.density > 0)) f.fail("density", "must be positive");
  if (!(s.viscosity > 0)) f.fail("viscosity", "must be positive (dynamic viscosity, Pa s)");
  s.algorithm = f.get_choice("algorithm", {"piso", "simple"}, "piso") == "piso" ? Algorithm::Piso : Algorithm::Simple;
  s.piso_correctors = static_cast<int>(f.get_int("correctors", s.piso_correctors));
  if (s.piso_correctors < 1) f.fail("correctors", "at least 1");
  s.outer_iterations = static_cast<int>(f.get_int("outer_iterations", s.outer_iterations));
  if (s.outer_iterations < 1) f.fail("outer_iterations", "at least 1");
  s.outer_tolerance = f.get_double("outer_tolerance", s.outer_tolerance);
  s.relax_velocity = f.get_double("relax_velocity", s.relax_velocity);
  s.relax_pressure = f.get_double("relax_pressure", s.relax_pressure);
  if (!(s.relax_velocity > 0 && s.relax_velocity <= 1)) f.fail("relax_velocity", "must be in (0, 1]");
  if (!(s.relax_pressure > 0 && s.relax_pressure <= 1)) f.fail("relax_pressure", "must be in (0, 1]");
  s.consistent = f.get_bool("consistent", false);
  const auto conv = f.get_choice("convection", {"upwind", "hybrid", "van-leer", "central"}, "van-leer");
  s.convection = conv == "upwind"   ? Convection::Upwind
                 : conv == "hybrid" ? Convection::Hybrid
                 : conv == "central" ? Convection::Central
                                     : Convection::VanLeer;
  s.interpolation = f.get_choice("interpolation", {"time-step-independent", "rhie-chow"}, "time-step-independent") ==
                            "rhie-chow"
                        ? Interpolation::RhieChow
                        : Interpolation::TimeStepIndependent;
  const auto gcl = f.get_choice("gcl", {"first-order-implicit", "first-order-averaged", "second-order-implicit",
                                        "second-order-averaged", "none"},
                                "first-order-implicit");
  s.gcl = gcl == "first-order-implicit"    ? Gcl::FirstOrderImplicit
          : gcl == "first-order-averaged"  ? Gcl::FirstOrderAveraged
          : gcl == "second-order-implicit" ? Gcl::SecondOrderImplicit
          : gcl == "second-order-averaged" ? Gcl::SecondOrderAveraged
                                           : Gcl::NewGridVolume;
  s.non_orthogonal_correctors = static_cast<int>(f.get_int("non_orthogonal_correctors", 0));
  s.momentum_solver = solver_control(f, "momentum_solver", s.momentum_solver);
  s.pressure_solver = solver_control(f, "pressure_solver", s.pressure_solver);
  s.threads = static_cast<int>(f.get_int("threads", 1));
  if (s.threads < 1) f.fail("threads", "at least 1");
  s.pressure_method = f.get_choice("pressure_method", {"multigrid", "pcg"}, "multigrid") == "pcg" ? PressureSolver::Pcg
                                                                                             : PressureSolver::Multigrid;
  const CaseNode p = section.optional_child("patches");
  for (const auto& name : p.keys()) {
    const CaseNode one = p.child(name);
    one.reject_unknown_keys({"velocity", "pressure"});
    s.patches[name] = {vector3(one, "velocity", Eigen::Vector3d::Zero()), one.get_double("pressure", 0.0)};
  }
  return s;
}

FluidNodeSolver::FluidNodeSolver(const CaseNode& n, const std::string& instance, const std::string& output_dir) {
  n.reject_unknown_keys({"executable", "role", "host", "grid", "surface_mesh", "volume_mesh", "flow", "patches", "initial",
                         "free_stream_pressure", "free_stream", "reference", "courant_limit", "courant_stop", "output"});
  grid_ = mesh::grid_from_case(n.child("grid"));
  surface_mesh_ = n.get_string("surface_mesh", "wing");
  volume_mesh_ = n.get_string("volume_mesh", "");
  announce_surface_ = volume_mesh_.empty();  // with a mesh node, the mesh node announces the surface
  free_stream_pressure_ = n.get_double("free_stream_pressure", 0.0);
  FlowSettings settings = read_flow_settings(n);
  // free_stream: speed and angle of attack (about +y, nose-up: V = U (cos a, 0, sin a)) set the
  // far field, the initial flow and the coefficients' directions unless given explicitly.
  const CaseNode fs = n.optional_child("free_stream");
  fs.reject_unknown_keys({"speed", "angle_of_attack"});
  Eigen::Vector3d free_stream = Eigen::Vector3d::Zero();
  if (n.has("free_stream")) {
    const double speed = fs.get_double("speed"), alpha = fs.get_double("angle_of_attack", 0.0) * M_PI / 180.0;
    if (!(speed > 0)) fs.fail("speed", "must be positive");
    if (!(std::abs(alpha) < M_PI / 2)) fs.fail("angle_of_attack", "must be between -90 and 90 degrees");
    free_stream = speed * Eigen::Vector3d(std::cos(alpha), 0.0, std::sin(alpha));
    if (!settings.patches.count("far-field")) settings.patches["far-field"] = {free_stream, 0.0};
    reference_velocity_ = speed;
    lift_direction_ = Eigen::Vector3d(-std::sin(alpha), 0.0, std::cos(alpha));
    drag_direction_ = Eigen::Vector3d(std::cos(alpha), 0.0, std::sin(alpha));
  }
  density_ = settings.density;
  courant_limit_ = n.get_double("courant_limit", settings.algorithm == Algorithm::Piso ? 2.0 : 0.0);
  // Past this the flow is taken to be diverging and the step fails, naming the cell (PISO
  // grew from Courant 2.6 to 100 within 25 steps on the medium AGARD grid).
  courant_stop_ = n.get_double("courant_stop", settings.algorithm == Algorithm::Piso ? 10.0 : 0.0);
  if (courant_limit_ < 0) n.fail("courant_limit", "must not be negative (0: never warn)");
  if (courant_stop_ < 0) n.fail("courant_stop", "must not be negative (0: never stop)");
  try {
    flow_ = std::make_unique<FlowSolver>(grid_, settings);
  } catch (const std::exception& e) {
    throw ConfigError(fmt::format("{}: {}: {}", n.file(), n.path(), e.what()));
  }
  const CaseNode init = n.optional_child("initial");
  init.reject_unknown_keys({"velocity", "pressure", "steady_iterations", "steady_tolerance"});
  flow_->set_uniform(vector3(init, "velocity", free_stream), init.get_double("pressure", 0.0));
  steady_iterations_ = static_cast<int>(init.get_int("steady_iterations", 0));
  steady_tolerance_ = init.get_double("steady_tolerance", 1e-6);
  if (steady_iterations_ < 0) init.fail("steady_iterations", "must not be negative (0: start from the uniform flow)");
  if (!(steady_tolerance_ > 0)) init.fail("steady_tolerance", "must be positive");
  const CaseNode ref = n.optional_child("reference");
  ref.reject_unknown_keys({"velocity", "area", "length", "lift_direction", "drag_direction", "moment_centre", "moment_axis"});
  reference_velocity_ = ref.get_double("velocity", n.has("free_stream") ? reference_velocity_ : 1.0);
  reference_area_ = ref.get_double("area", 1.0);
  reference_length_ = ref.get_double("length", 1.0);
  if (!(reference_velocity_ > 0 && reference_area_ > 0 && reference_length_ > 0))
    ref.fail("velocity", "reference velocity, area and length must be positive");
  lift_direction_ = vector3(ref, "lift_direction", lift_direction_).normalized();
  drag_direction_ = vector3(ref, "drag_direction", drag_direction_).normalized();
  moment_centre_ = vector3(ref, "moment_centre", moment_centre_);
  moment_axis_ = vector3(ref, "moment_axis", moment_axis_).normalized();
  for (const auto& p : flow_->mesh().patches)
    if (p.kind == mesh::Boundary::Wall || p.kind == mesh::Boundary::Lid) walls_.push_back(&p);
  const CaseNode o = n.optional_child("output");
  o.reject_unknown_keys({"vtk_every"});
  vtk_every_ = static_cast<int>(o.get_int("vtk_every", 0));
  if (vtk_every_ < 0) o.fail("vtk_every", "must not be negative (0: no VTK series)");
  if (!output_dir.empty()) {
    output_dir_ = (std::filesystem::path(output_dir) / instance).string();
    std::filesystem::create_directories(output_dir_);
    if (vtk_every_ > 0) {
      series_ = std::make_unique<mesh::PvdSeries>(output_dir_ + "/flow.pvd");
      wall_series_ = std::make_unique<mesh::PvdSeries>(output_dir_ + "/wall.pvd");
    }
  }
  spdlog::info("{}: {} cells, {} interior faces, {} wall patches; {}", instance, flow_->mesh().cells(), flow_->mesh().faces(),
               walls_.size(),
               settings.algorithm == Algorithm::Piso
                   ? fmt::format("PISO with {} correctors", settings.piso_correctors)
                   : fmt::format("SIMPLE with up to {} outer iterations a step", settings.outer_iterations));
}

std::vector<Stage> FluidNodeSolver::stages() const {
  Stage s{"flow", {}, {}};
  if (!volume_mesh_.empty())
    for (std::size_t b = 0; b < grid_.blocks.size(); ++b)
      s.inputs.push_back({topics::kVolumeMesh, fmt::format("{}/block-{}", volume_mesh_, b + 1),
                          static_cast<std::uint32_t>(grid_.blocks[b].points.size()), 3});
  for (const auto* p : walls_)
    s.outputs.push_back({topics::kSurfacePressure, surface_mesh_ + "/" + p->name,
                         static_cast<std::uint32_t>((p->ni + 1) * (p->nj + 1)), 1});
  return {s};
}

std::vector<contract::SurfaceMesh> FluidNodeSolver::surface_meshes() const {
  if (!announce_surface_) return {};
  contract::SurfaceMesh m;
  m.mesh_id(surface_mesh_);
  for (const auto* p : walls_) {
    contract::SurfacePatch patch;
    patch.name(p->name);
    patch.ni(static_cast<std::uint32_t>(p->ni + 1));
    patch.nj(static_cast<std::uint32_t>(p->nj + 1));
    const auto& block = grid_.blocks[static_cast<std::size_t>(p->block)];
    for (const auto idx : mesh::face_point_indices(block, p->face))
      for (int c = 0; c < 3; ++c) patch.xyz().push_back(block.points[idx](c));
    m.patches().push_back(patch);
  }
  return {m};
}

FluidNodeSolver::StableTimeStep FluidNodeSolver::stable_time_step() const {
  // Both numbers are linear in dt: their values at dt = 1 are the inverse time steps.
  const FlowSolver& f = *flow_;
  if (steady_iterations_ > 0)
    throw ConfigError("initial.steady_iterations: the flow the run starts from is computed at step 0, so no time step can "
                      "be chosen from it beforehand: give time.dt as a number");
  StableTimeStep t;
  std::size_t where = 0;
  const double c = f.courant_number(1.0, &where), d = f.diffusion_number(1.0);
  if (!(c > 0))
    throw ConfigError("the initial flow is at rest, so it sets no Courant number: give time.dt as a number (or a "
                      "free_stream or initial.velocity)");
  t.courant_dt = 1.0 / c;
  t.diffusion_dt = d > 0 ? 1.0 / d : INFINITY;
  t.courant_cell = f.mesh().describe_cell(where);
  return t;
}

std::vector<double> FluidNodeSolver::point_pressure(const Patch& p) const {
  const auto faces = flow_->patch_pressure(p.name);
  const int ni = p.ni + 1;
  std::vector<double> sum(static_cast<std::size_t>(ni * (p.nj + 1)), 0.0), count(sum.size(), 0.0);
  for (int q = 0; q < p.nj; ++q)
    for (int a = 0; a < p.ni; ++a) {
      const double v = faces[static_cast<std::size_t>(q * p.ni + a)];
      for (int dq = 0; dq < 2; ++dq)
        for (int da = 0; da < 2; ++da) {
          const auto k = static_cast<std::size_t>((q + dq) * ni + a + da);
          sum[k] += v;
          count[k] += 1.0;
        }
    }
  for (std::size_t k = 0; k < sum.size(); ++k) sum[k] = sum[k] / count[k] + free_stream_pressure_;
  return sum;
}

void FluidNodeSolver::compute(const std::string&, const StepInfo& step, const FieldSet& inputs, FieldSet& outputs,
                              Monitors& monitors) {
  const auto start = std::chrono::steady_clock::now();
  StepStats st;
  if (step.step == 0 && steady_iterations_ > 0 && !started_steady_) {
    // Start from the steady flow around the undeformed body (SIMPLE, no time derivative)
    // instead of an impulsive start: only the aeroelastic transient remains to be computed.
    const auto t0 = std::chrono::steady_clock::now();
    const StepStats s = flow_->solve_steady(steady_iterations_, steady_tolerance_);
    spdlog::info("fluid: initial steady flow: {} SIMPLE iterations, residuals momentum {:.3g} pressure {:.3g}{} in {:.1f} s",
                 s.iterations, s.momentum_residual, s.pressure_residual, s.converged ? "" : " (not converged)",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    started_steady_ = true;
  }
  if (step.step == 0 && step.dt > 0) {
    // Time-step advice (METHOD.md §9): the case's dt against the Courant and diffusion limits.
    const double c = flow_->courant_number(step.dt), d = flow_->diffusion_number(step.dt);
    spdlog::info("fluid: dt {:.4g} gives Courant number {:.3g} at the initial flow and diffusion number {:.3g}; Courant 1 "
                 "needs dt {:.4g}, diffusion number 1 needs dt {:.4g}",
                 step.dt, c, d, c > 0 ? step.dt / c : INFINITY, d > 0 ? step.dt / d : INFINITY);
    if (courant_limit_ > 0 && c > courant_limit_)
      spdlog::warn("fluid: the initial Courant number {:.3g} already exceeds {}: PISO needs CFL = O(1)", c, courant_limit_);
  }
  if (step.step > 0) {
    if (!volume_mesh_.empty()) {
      mesh::Grid moved = grid_;
      for (std::size_t b = 0; b < moved.blocks.size(); ++b) {
        const auto& xyz = inputs.get(topics::kVolumeMesh, fmt::format("{}/block-{}", volume_mesh_, b + 1));
        auto& pts = moved.blocks[b].points;
        for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
      }
      st = flow_->step(step.dt, &moved);
    } else {
      st = flow_->step(step.dt);
    }
    if (courant_stop_ > 0 && !(st.courant <= courant_stop_))
      throw std::runtime_error(fmt::format(
          "fluid: Courant number {:.3g} at step {} in {} exceeds courant_stop {}: the flow is diverging (PISO needs "
          "CFL = O(1)); reduce time.dt (below {:.3g} for Courant 1 at this flow)",
          st.courant, step.step, flow_->mesh().describe_cell(st.courant_cell), courant_stop_, step.dt / st.courant));
    if (courant_limit_ > 0 && st.courant > courant_limit_ && !warned_courant_) {
      spdlog::warn("fluid: Courant number {:.2f} at step {} exceeds {} — PISO is not reliable past CFL = O(1) (seed "
                   "§3; METHOD.md §9): reduce time.dt",
                   st.courant, step.step, courant_limit_);
      warned_courant_ = true;
    }
  }
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  double moment = 0;
  for (const auto* p : walls_) {
    outputs.set(topics::kSurfacePressure, surface_mesh_ + "/" + p->name, point_pressure(*p));
    const auto forces = flow_->face_forces(p->name);
    const auto& m = flow_->mesh();
    for (std::size_t f = 0; f < forces.size(); ++f) {
      force += forces[f];
      moment += (m.boundary_centre[p->start + f] - moment_centre_).cross(forces[f]).dot(moment_axis_);
    }
  }
  const double q = 0.5 * density_ * reference_velocity_ * reference_velocity_;  // dynamic pressure of the coefficients
  monitors.add("lift", force.dot(lift_direction_));
  monitors.add("drag", force.dot(drag_direction_));
  monitors.add("moment", moment);
  monitors.add("cl", force.dot(lift_direction_) / (q * reference_area_));
  monitors.add("cd", force.dot(drag_direction_) / (q * reference_area_));
  monitors.add("cm", moment / (q * reference_area_ * reference_length_));
  monitors.add("courant", st.courant);
  monitors.add("diffusion_number", step.step > 0 ? flow_->diffusion_number(step.dt) : 0.0);
  monitors.add("momentum_residual", st.momentum_residual);
  monitors.add("pressure_residual", st.pressure_residual);
  monitors.add("continuity", st.continuity_error);
  monitors.add("outer_iterations", st.iterations);
  monitors.add("flow_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  if (series_ && step.step % static_cast<std::uint32_t>(vtk_every_) == 0) {
    const auto& m = flow_->mesh();
    mesh::Grid now = grid_;
    std::size_t at = 0;
    for (auto& b : now.blocks)
      for (auto& p : b.points) p = m.points[at++];
    std::vector<std::vector<mesh::VtkField>> cells(now.blocks.size());
    std::size_t cell = 0;
    for (std::size_t b = 0; b < now.blocks.size(); ++b) {
      mesh::VtkField u{"velocity", 3, {}}, p{"pressure", 1, {}};
      for (std::size_t c = 0; c < now.blocks[b].cell_count(); ++c, ++cell) {
        const Eigen::Vector3d v = flow_->velocity(cell);
        u.values.insert(u.values.end(), {v.x(), v.y(), v.z()});
        p.values.push_back(flow_->pressure(cell) + free_stream_pressure_);
      }
      cells[b] = {std::move(u), std::move(p)};
    }
    const std::string stem = fmt::format("step-{:06d}", step.step);
    mesh::write_vtm(output_dir_, stem, now, {}, cells);
    series_->add(step.time, stem + ".vtm");
    // The wall patches alone, as surfaces with the published point pressure: the deforming
    // wing in ParaView without slicing the volume.
    mesh::Grid wall;
    std::vector<std::vector<mesh::VtkField>> wall_fields;
    for (const auto* p : walls_) {
      mesh::Block s;
      s.ni = p->ni + 1, s.nj = p->nj + 1, s.nk = 1, s.name = p->name;
      const auto& b = now.blocks[static_cast<std::size_t>(p->block)];
      for (const auto idx : mesh::face_point_indices(b, p->face)) s.points.push_back(b.points[idx]);
      wall.blocks.push_back(std::move(s));
      wall_fields.push_back({mesh::VtkField{"pressure", 1, point_pressure(*p)}});
    }
    mesh::write_vtm(output_dir_, "wall-" + stem, wall, wall_fields);
    wall_series_->add(step.time, "wall-" + stem + ".vtm");
  }
}

std::vector<std::uint8_t> FluidNodeSolver::save_state() const { return flow_->save_state(); }
void FluidNodeSolver::restore_state(const std::vector<std::uint8_t>& state) { flow_->restore_state(state); }

}  // namespace partita::fluid

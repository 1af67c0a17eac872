#include "partita/fluid/fluid_node_solver.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <algorithm>
#include <filesystem>
#include <map>

#include "partita/coupling/topics.hpp"
#include "partita/coupling/state_io.hpp"
#include "partita/grid/generators.hpp"

namespace partita::fluid {
namespace {

std::vector<grid::VtkField> point_fields(const grid::Block& b, const std::vector<grid::VtkField>& cells) {
  // Each point the mean of the block's cells around it (up to eight), as ParaView's
  // cell-to-point filter does per block: for contours and smooth colouring.
  const int ci = b.ni - 1, cj = b.nj - 1, ck = b.nk - 1;
  std::vector<grid::VtkField> out;
  for (const auto& f : cells) {
    grid::VtkField p{f.name, f.components, std::vector<double>(b.points.size() * static_cast<std::size_t>(f.components), 0.0)};
    const auto C = static_cast<std::size_t>(f.components);
    for (int k = 0; k < b.nk; ++k)
      for (int j = 0; j < b.nj; ++j)
        for (int i = 0; i < b.ni; ++i) {
          const std::size_t at = b.index(i, j, k) * C;
          int count = 0;
          for (int kk = std::max(k - 1, 0); kk <= std::min(k, ck - 1); ++kk)
            for (int jj = std::max(j - 1, 0); jj <= std::min(j, cj - 1); ++jj)
              for (int ii = std::max(i - 1, 0); ii <= std::min(i, ci - 1); ++ii, ++count) {
                const auto c = static_cast<std::size_t>((kk * cj + jj) * ci + ii) * C;
                for (std::size_t q = 0; q < C; ++q) p.values[at + q] += f.values[c + q];
              }
          for (std::size_t q = 0; q < C; ++q) p.values[at + q] /= count;
        }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace


FluidNodeSolver::FluidNodeSolver(const CaseNode& n, const std::string& instance, const std::string& output_dir) {
  n.reject_unknown_keys({"executable", "role", "host", "grid", "surface_mesh", "volume_mesh", "flow", "patches", "initial",
                         "free_stream_pressure", "free_stream", "reference", "force_groups", "courant_limit",
                         "courant_stop", "output"});
  grid_ = grid::grid_from_case(n.child("grid"));
  surface_mesh_ = n.get_string("surface_mesh", "wing");
  volume_mesh_ = n.get_string("volume_mesh", "");
  announce_surface_ = volume_mesh_.empty();  // with a mesh node, the mesh node announces the surface
  // The model reads flow, patches, free_stream and initial (flow_models.cpp).
  FreeStream fs;
  flow_ = make_flow_model(n, grid_, fs);
  if (fs.given) {
    reference_velocity_ = fs.speed;
    lift_direction_ = Eigen::Vector3d(-std::sin(fs.alpha), 0.0, std::cos(fs.alpha));
    drag_direction_ = Eigen::Vector3d(std::cos(fs.alpha), 0.0, std::sin(fs.alpha));
  }
  density_ = flow_->reference_density();
  const auto [limit, stop] = flow_->courant_defaults();
  courant_limit_ = n.get_double("courant_limit", limit);
  // Past this the flow is taken to be diverging and the step fails, naming the cell.
  courant_stop_ = n.get_double("courant_stop", stop);
  if (courant_limit_ < 0) n.fail("courant_limit", "must not be negative (0: never warn)");
  if (courant_stop_ < 0) n.fail("courant_stop", "must not be negative (0: never stop)");
  const CaseNode ref = n.optional_child("reference");
  ref.reject_unknown_keys(
      {"velocity", "area", "length", "lift_direction", "drag_direction", "moment_centre", "moment_axis", "patches"});
  reference_velocity_ = ref.get_double("velocity", fs.given ? reference_velocity_ : 1.0);
  reference_area_ = ref.get_double("area", 1.0);
  reference_length_ = ref.get_double("length", 1.0);
  if (!(reference_velocity_ > 0 && reference_area_ > 0 && reference_length_ > 0))
    ref.fail("velocity", "reference velocity, area and length must be positive");
  lift_direction_ = vector3_key(ref, "lift_direction", lift_direction_).normalized();
  drag_direction_ = vector3_key(ref, "drag_direction", drag_direction_).normalized();
  moment_centre_ = vector3_key(ref, "moment_centre", moment_centre_);
  moment_axis_ = vector3_key(ref, "moment_axis", moment_axis_).normalized();
  for (const auto& p : flow_->mesh().patches)
    if (p.kind == grid::Boundary::Wall || p.kind == grid::Boundary::Lid) walls_.push_back(&p);
  // Which walls a force belongs to: by name, so that a channel's walls need not count as the
  // body's; a name ending in * stands for every wall patch it begins ("cylinder-*").
  auto wall_set = [&](const CaseNode& where, const std::string& key, const std::vector<std::string>& names) {
    std::vector<const Patch*> set;
    for (const auto& name : names) {
      const bool prefix = !name.empty() && name.back() == '*';
      const std::string stem = prefix ? name.substr(0, name.size() - 1) : name;
      std::vector<const Patch*> matched;
      for (const auto* w : walls_)
        if (prefix ? w->name.rfind(stem, 0) == 0 : w->name == name) matched.push_back(w);
      if (matched.empty()) {
        std::string all;
        for (const auto* w : walls_) all += (all.empty() ? "" : ", ") + w->name;
        where.fail(key, fmt::format("'{}' {} wall patch of this grid (its walls: {})", name, prefix ? "matches no" : "is not a", all));
      }
      for (const auto* w : matched) {
        if (std::find(set.begin(), set.end(), w) != set.end()) where.fail(key, fmt::format("'{}' is named twice", w->name));
        set.push_back(w);
      }
    }
    if (set.empty()) where.fail(key, "name at least one wall patch");
    return set;
  };
  force_sets_.push_back({"", ref.has("patches") ? wall_set(ref, "patches", ref.get_string_list("patches")) : walls_});
  const CaseNode groups = n.optional_child("force_groups");
  for (const auto& g : groups.keys()) {
    if (g.empty() || g.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != std::string::npos)
      groups.fail(g, "a force group's name is letters, digits and _ (it becomes part of monitor names)");
    force_sets_.push_back({"_" + g, wall_set(groups, g, groups.get_string_list(g))});
  }
  const CaseNode o = n.optional_child("output");
  o.reject_unknown_keys({"vtk_every"});
  vtk_every_ = static_cast<int>(o.get_int("vtk_every", 0));
  if (vtk_every_ < 0) o.fail("vtk_every", "must not be negative (0: no VTK series)");
  if (!output_dir.empty()) {
    output_dir_ = (std::filesystem::path(output_dir) / instance).string();
    std::filesystem::create_directories(output_dir_);
    if (vtk_every_ > 0) {
      series_ = std::make_unique<grid::PvdSeries>(output_dir_ + "/flow.pvd");
      wall_series_ = std::make_unique<grid::PvdSeries>(output_dir_ + "/wall.pvd");
    }
  }
  std::size_t skewed = 0;
  const double skew = flow_->mesh().worst_non_orthogonality(&skewed);
  spdlog::info("{}: {} cells, {} interior faces, {} wall patches; {}; worst non-orthogonality {:.1f} degrees{}", instance,
               flow_->mesh().cells(), flow_->mesh().faces(), walls_.size(), flow_->describe(), skew,
               flow_->mesh().faces() == 0 ? ""
                                          : fmt::format(" (the face of {})", flow_->mesh().describe_cell(
                                                                                static_cast<std::size_t>(flow_->mesh().owner[skewed]))));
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
    for (const auto idx : grid::face_point_indices(block, p->face))
      for (int c = 0; c < 3; ++c) patch.xyz().push_back(block.points[idx](c));
    m.patches().push_back(patch);
  }
  return {m};
}

FluidNodeSolver::StableTimeStep FluidNodeSolver::stable_time_step() const {
  // Both numbers are linear in dt: their values at dt = 1 are the inverse time steps.
  const FlowModel& f = *flow_;
  if (f.computes_starting_solution())
    throw ConfigError("initial: the flow the run starts from is computed at step 0 (steady_iterations or pseudo_steps), so no "
                      "time step can be chosen from it beforehand: give time.dt as a number");
  StableTimeStep t;
  std::size_t where = 0;
  const double c = f.courant_number(1.0, &where), d = f.diffusion_number(1.0);  // (the compressible model has no diffusion limit)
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
  for (std::size_t k = 0; k < sum.size(); ++k) sum[k] /= count[k];
  return sum;
}

ModelStep FluidNodeSolver::step_flow(double dt, const grid::Grid* grid) {
  try {
    return flow_->step(dt, grid);
  } catch (const std::runtime_error& e) {  // a diverged step: what else the model suggests
    const std::string hint = flow_->divergence_hint();
    if (hint.empty()) throw;
    throw std::runtime_error(e.what() + hint);
  }
}

void FluidNodeSolver::compute(const std::string&, const StepInfo& step, const FieldSet& inputs, FieldSet& outputs,
                              Monitors& monitors) {
  const auto start = std::chrono::steady_clock::now();
  ModelStep st;
  flow_->set_time(step.time);
  if (step.step == 0 && !started_steady_) {
    std::string report;
    if (flow_->start_steady(report)) spdlog::info("fluid: initial steady flow: {}", report);
    started_steady_ = true;
  }
  if (step.step == 0 && step.dt > 0) {
    // Time-step advice (METHOD.md §9): the case's dt against the Courant and diffusion limits.
    const double c = flow_->courant_number(step.dt, nullptr), d = flow_->diffusion_number(step.dt);
    spdlog::info("fluid: dt {:.4g} gives Courant number {:.3g} at the initial flow and diffusion number {:.3g}; Courant 1 "
                 "needs dt {:.4g}, diffusion number 1 needs dt {:.4g}",
                 step.dt, c, d, c > 0 ? step.dt / c : INFINITY, d > 0 ? step.dt / d : INFINITY);
    if (courant_limit_ > 0 && c > courant_limit_)
      spdlog::warn("fluid: the initial Courant number {:.3g} already exceeds {}: PISO needs CFL = O(1)", c, courant_limit_);
  }
  if (step.step > 0) {
    if (!volume_mesh_.empty()) {
      grid::Grid moved = grid_;
      for (std::size_t b = 0; b < moved.blocks.size(); ++b) {
        const auto& xyz = inputs.get(topics::kVolumeMesh, fmt::format("{}/block-{}", volume_mesh_, b + 1));
        auto& pts = moved.blocks[b].points;
        for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
      }
      st = step_flow(step.dt, &moved);
    } else {
      st = step_flow(step.dt, nullptr);
    }
    if (courant_stop_ > 0 && !(st.courant <= courant_stop_))
      throw std::runtime_error(fmt::format(
          "fluid: Courant number {:.3g} at step {} in {} exceeds courant_stop {}: the flow is diverging (PISO needs "
          "CFL = O(1)); reduce time.dt (below {:.3g} for Courant 1 at this flow){}",
          st.courant, step.step, flow_->mesh().describe_cell(st.courant_cell), courant_stop_, step.dt / st.courant,
          flow_->divergence_hint()));
    if (courant_limit_ > 0 && st.courant > courant_limit_ && !warned_courant_) {
      spdlog::warn("fluid: Courant number {:.2f} at step {} exceeds {} — PISO is not reliable past CFL = O(1) (seed "
                   "§3; METHOD.md §9): reduce time.dt",
                   st.courant, step.step, courant_limit_);
      warned_courant_ = true;
    }
  }
  std::map<const Patch*, std::pair<Eigen::Vector3d, double>> patch_force;  // force and moment of each wall
  for (const auto* p : walls_) {
    outputs.set(topics::kSurfacePressure, surface_mesh_ + "/" + p->name, point_pressure(*p));
    const auto forces = flow_->face_forces(p->name);
    const auto& m = flow_->mesh();
    auto& [force, moment] = patch_force[p];
    force.setZero();
    moment = 0.0;
    for (std::size_t f = 0; f < forces.size(); ++f) {
      force += forces[f];
      moment += (m.boundary_centre[p->start + f] - moment_centre_).cross(forces[f]).dot(moment_axis_);
    }
  }
  const double q = 0.5 * density_ * reference_velocity_ * reference_velocity_;  // dynamic pressure of the coefficients
  for (const auto& set : force_sets_) {
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    double moment = 0;
    for (const auto* p : set.patches) {
      force += patch_force[p].first;
      moment += patch_force[p].second;
    }
    monitors.add("lift" + set.suffix, force.dot(lift_direction_));
    monitors.add("drag" + set.suffix, force.dot(drag_direction_));
    monitors.add("moment" + set.suffix, moment);
    monitors.add("cl" + set.suffix, force.dot(lift_direction_) / (q * reference_area_));
    monitors.add("cd" + set.suffix, force.dot(drag_direction_) / (q * reference_area_));
    monitors.add("cm" + set.suffix, moment / (q * reference_area_ * reference_length_));
  }
  monitors.add("courant", st.courant);
  if (step.step == 0) {  // the model's monitors exist from the first step on, 0 until it steps
    for (const auto& name : flow_->monitor_names()) monitors.add(name, 0.0);
  } else {
    for (const auto& [name, value] : st.monitors) monitors.add(name, value);
  }
  monitors.add("outer_iterations", st.iterations);
  monitors.add("flow_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  if (series_ && step.step % static_cast<std::uint32_t>(vtk_every_) == 0) {
    const auto& m = flow_->mesh();
    grid::Grid now = grid_;
    std::size_t at = 0;
    for (auto& b : now.blocks)
      for (auto& p : b.points) p = m.points[at++];
    std::vector<std::vector<grid::VtkField>> cells(now.blocks.size()), points(now.blocks.size());
    std::size_t cell = 0;
    for (std::size_t b = 0; b < now.blocks.size(); ++b) {
      cells[b] = flow_->cell_fields(cell, now.blocks[b].cell_count());
      points[b] = point_fields(now.blocks[b], cells[b]);
      cell += now.blocks[b].cell_count();
    }
    const std::string stem = fmt::format("step-{:06d}", step.step);
    grid::write_vtm(output_dir_, stem, now, points, cells);
    series_->add(step.time, stem + ".vtm");
    // The wall patches alone, as surfaces with the published point pressure: the deforming
    // wing in ParaView without slicing the volume.
    grid::Grid wall;
    std::vector<std::vector<grid::VtkField>> wall_fields;
    for (const auto* p : walls_) {
      grid::Block s;
      s.ni = p->ni + 1, s.nj = p->nj + 1, s.nk = 1, s.name = p->name;
      const auto& b = now.blocks[static_cast<std::size_t>(p->block)];
      for (const auto idx : grid::face_point_indices(b, p->face)) s.points.push_back(b.points[idx]);
      wall.blocks.push_back(std::move(s));
      wall_fields.push_back({grid::VtkField{"pressure", 1, point_pressure(*p)}});
    }
    grid::write_vtm(output_dir_, "wall-" + stem, wall, wall_fields);
    wall_series_->add(step.time, "wall-" + stem + ".vtm");
  }
}

std::vector<std::uint8_t> FluidNodeSolver::save_state() const { return flow_->save_state(); }
void FluidNodeSolver::restore_state(const std::vector<std::uint8_t>& state) { flow_->restore_state(state); }

}  // namespace partita::fluid

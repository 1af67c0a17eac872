// The fluid node's flow models as the case file builds them (make_flow_model): keys that
// choose the time scheme, boundary profiles, and errors that name the key.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "partita/fluid/flow_model.hpp"
#include "partita/fluid/patch_profile.hpp"
#include "partita/grid/generators.hpp"

namespace partita::fluid {
namespace {

// A lid-driven cavity, 12 x 12 x 1 cells, with the given flow keys, stepped three times.
std::vector<double> cavity_steps(const std::string& flow) {
  const YAML::Node node = YAML::Load("{flow: {model: incompressible, viscosity: 0.01" + (flow.empty() ? "" : ", " + flow) +
                                     "}, patches: {lid: {velocity: [1, 0, 0]}}}");
  const CaseNode section("case.yaml", "nodes.fluid", node);
  grid::BoxSpec box;
  box.points = {13, 13, 2};
  for (auto& f : box.faces) f = {grid::Boundary::Wall, ""};
  box.faces[3] = {grid::Boundary::Lid, "lid"};
  FreeStream fs;
  auto model = make_flow_model(section, grid::box_grid(box), fs);
  for (int n = 0; n < 3; ++n) model->step(0.05, nullptr);
  std::vector<double> u;
  for (const auto& f : model->cell_fields(0, model->mesh().cells())) u.insert(u.end(), f.values.begin(), f.values.end());
  return u;
}

TEST(FlowModels, TimeSchemeBdf2IsTheSecondOrderScheme) {
  // time_scheme: bdf2 on a fixed grid is what gcl: second-order-implicit chose before (the
  // incompressible solver's BDF2 follows its GCL's order); euler is not.
  const auto bdf2 = cavity_steps("time_scheme: bdf2");
  EXPECT_EQ(bdf2, cavity_steps("gcl: second-order-implicit"));
  EXPECT_EQ(bdf2, cavity_steps("time_scheme: bdf2, gcl: second-order-averaged"));
  const auto euler = cavity_steps("time_scheme: euler");
  EXPECT_EQ(euler, cavity_steps(""));
  EXPECT_NE(bdf2, euler);
}

TEST(FlowModels, ATimeSchemeAndAGclOfAnotherOrderAreRefusedNamingTheKey) {
  for (const std::string flow : {"time_scheme: bdf2, gcl: first-order-implicit", "time_scheme: euler, gcl: second-order-averaged",
                                 "time_scheme: bdf2, gcl: none", "time_scheme: bdf3"}) {
    try {
      cavity_steps(flow);
      ADD_FAILURE() << flow << " was accepted";
    } catch (const std::exception& e) {
      const std::string what = e.what();
      const std::string key = flow == "time_scheme: bdf3" ? "nodes.fluid.flow.time_scheme" : "nodes.fluid.flow.gcl";
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
  }
}


// Plane Poiseuille flow: a channel 4 long and 1 high between walls (symmetry planes in z),
// the inlet velocity given as `inlet` (a profile), a fixed-pressure outlet; the steady
// solution by SIMPLE iterations.
struct Channel {
  std::unique_ptr<FlowModel> model;
  std::vector<double> u, p;  // per cell
};
Channel poiseuille(const std::string& inlet) {
  const YAML::Node node = YAML::Load("{flow: {model: incompressible, viscosity: 0.05, algorithm: simple, relax_velocity: 0.7, "
                                     "relax_pressure: 0.3}, patches: {inlet: {velocity: " + inlet + "}, outlet: {pressure: 0}}, "
                                     "initial: {steady_iterations: 3000, steady_tolerance: 1e-10}}");
  const CaseNode section("case.yaml", "nodes.fluid", node);
  grid::BoxSpec box;
  box.points = {41, 21, 2};
  box.lengths = {4.0, 1.0, 0.1};
  box.faces = {{{grid::Boundary::Inlet, "inlet"}, {grid::Boundary::Outlet, "outlet"}, {grid::Boundary::Wall, "bottom"},
                {grid::Boundary::Wall, "top"}, {grid::Boundary::Symmetry, ""}, {grid::Boundary::Symmetry, ""}}};
  FreeStream fs;
  Channel c{make_flow_model(section, grid::box_grid(box), fs), {}, {}};
  c.model->set_time(0.0);
  std::string report;
  c.model->start_steady(report);
  for (const auto& f : c.model->cell_fields(0, c.model->mesh().cells())) {
    if (f.name == "velocity")
      for (std::size_t i = 0; i < f.values.size(); i += 3) c.u.push_back(f.values[i]);
    if (f.name == "pressure") c.p = f.values;
  }
  return c;
}

TEST(PatchProfiles, ParabolicInflowGivesPlanePoiseuilleFlow) {
  // u = 6 U y (1 - y), U = 1 (mean): fully developed at once, so every column of cells
  // keeps the parabola and the pressure falls at dp/dx = -12 mu U / H^2 = -0.6 (White,
  // Viscous Fluid Flow, eq. 3-42). A table of the same parabola at 11 rows, linear between
  // them, gives nearly the same flow.
  const Channel c = poiseuille("{expression: [\"6*y*(1-y)\", \"0\", \"0\"]}");
  const FvMesh& m = c.model->mesh();
  double worst = 0, slope = 0;
  int n = 0;
  for (std::size_t i = 0; i < m.cells(); ++i) {
    const Eigen::Vector3d& x = m.centre[i];
    const double exact = 6 * x.y() * (1 - x.y());
    // The cell average of the parabola over its height h = 0.05 is the centre value less h^2/2 U.
    worst = std::max(worst, std::abs(c.u[i] - (exact - 0.05 * 0.05 / 2)));
  }
  // dp/dx from the cells at x = 1.05 and x = 2.95 (away from the inlet and outlet faces).
  double p1 = 0, p2 = 0;
  for (std::size_t i = 0; i < m.cells(); ++i) {
    if (std::abs(m.centre[i].x() - 1.05) < 1e-9) p1 += c.p[i], ++n;
    if (std::abs(m.centre[i].x() - 2.95) < 1e-9) p2 += c.p[i];
  }
  slope = (p2 - p1) / n / 1.9;
  std::printf("Poiseuille channel 40 x 20 cells, parabolic inlet: largest |u - u_exact| %.2e; dp/dx %.5f (exact -0.6)\n", worst, slope);
  EXPECT_LT(worst, 0.01);
  EXPECT_NEAR(slope, -0.6, 0.006);
  std::string rows;
  for (int k = 0; k <= 10; ++k) rows += fmt::format("{}[{}, {}, 0, 0]", k ? ", " : "", 0.1 * k, 6 * 0.1 * k * (1 - 0.1 * k));
  const Channel t = poiseuille("{along: y, table: [" + rows + "]}");
  double difference = 0;
  for (std::size_t i = 0; i < m.cells(); ++i) difference = std::max(difference, std::abs(t.u[i] - c.u[i]));
  std::printf("the same from an 11-row table: largest velocity difference %.2e\n", difference);
  EXPECT_LT(difference, 0.03);  // linear between rows 0.1 apart: the parabola's chord error is at most 6 * 0.1^2 / 8
  EXPECT_GT(difference, 0.0);
}

TEST(PatchProfiles, ValuesPerFaceFromAFileRunAsTheExpressionTheyWereWrittenFrom) {
  // The parabola at the inlet's 20 face centres (x = 0, z = 0.05), one row each, in an
  // order of their own: the same flow as the expression (to round-off: the file's y is
  // (j + 1/2) / 20, the expression sees the computed face centre). A file whose rows
  // are not at the faces (another grid) is refused naming the face.
  const std::string dir = ::testing::TempDir();
  const std::string good = dir + "/partita_inlet_faces.csv", bad = dir + "/partita_inlet_other.csv";
  {
    std::FILE* f = std::fopen(good.c_str(), "w");
    std::FILE* g = std::fopen(bad.c_str(), "w");
    std::fprintf(f, "x,y,z,u,v,w\n");
    for (int j = 19; j >= 0; --j) {
      const double y = (j + 0.5) / 20;
      std::fprintf(f, "0,%.17g,0.05,%.17g,0,0\n", y, 6 * y * (1 - y));
      std::fprintf(g, "0,%.17g,0.05,1,0,0\n", (j + 0.25) / 20);
    }
    std::fclose(f);
    std::fclose(g);
  }
  const Channel e = poiseuille("{expression: [\"6*y*(1-y)\", \"0\", \"0\"]}");
  const Channel c = poiseuille("{faces: " + good + "}");
  ASSERT_EQ(c.u.size(), e.u.size());
  double du = 0, dp = 0;
  for (std::size_t i = 0; i < c.u.size(); ++i) du = std::max(du, std::abs(c.u[i] - e.u[i])), dp = std::max(dp, std::abs(c.p[i] - e.p[i]));
  EXPECT_LT(du, 1e-10);  // input round-off carried through 3000 SIMPLE iterations
  EXPECT_LT(dp, 1e-9);
  try {
    poiseuille("{faces: " + bad + "}");
    ADD_FAILURE() << "a file for other faces was accepted";
  } catch (const std::exception& ex) {
    const std::string what = ex.what();
    EXPECT_NE(what.find("nodes.fluid.patches.inlet.velocity"), std::string::npos) << what;
    EXPECT_NE(what.find("no row at face 1 (centre (0, 0.025, 0.05))"), std::string::npos) << what;
  }
}

TEST(PatchProfiles, ExpressionsSeeTimeAndTablesInterpolate) {
  const YAML::Node node = YAML::Load(
      "{a: {velocity: {expression: [\"sin(2*pi*t)*y\", \"x+z\", \"0\"]}}, "
      "b: {velocity: {along: x, table: [[0, 1, 2, 3], [2, 3, 2, 1]]}}}");
  const CaseNode n("case.yaml", "nodes.fluid.patches", node);
  const PatchProfile a = PatchProfile::read(n.child("a"), "velocity", 3), b = PatchProfile::read(n.child("b"), "velocity", 3);
  EXPECT_TRUE(a.varies_in_time());
  EXPECT_FALSE(b.varies_in_time());
  EXPECT_EQ(a.vector_at({1, 2, 3}, 0.25), Eigen::Vector3d(2, 4, 0));
  EXPECT_NEAR(a.vector_at({1, 2, 3}, 0.5).x(), 0.0, 1e-15);
  EXPECT_EQ(b.vector_at({0.5, 9, 9}, 0), Eigen::Vector3d(1.5, 2, 2.5));
  EXPECT_EQ(b.vector_at({5, 0, 0}, 0), Eigen::Vector3d(3, 2, 1));  // beyond the table: its end row
}

TEST(PatchProfiles, BadProfilesNameTheKey) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"{expression: [\"6*q\", \"0\", \"0\"]}", "Unexpected token \"q\""},
      {"{expression: [\"1\", \"0\"]}", "needs 3 expressions"},
      {"{along: y, table: [[0, 1, 0, 0], [0, 2, 0, 0]]}", "the coordinates must increase"},
      {"{table: [[0, 1, 0, 0], [1, 2, 0, 0]]}", "give the coordinate the table runs along"},
      {"{along: y, table: [[0, 1, 0], [1, 2, 0]]}", "row 1 has 3 numbers"},
      {"{along: y, file: missing.csv}", "cannot read"},
      {"{faces: missing.csv}", "cannot read"},
      {"{faces: missing.csv, along: y}", "give values per face or a table, not both"},
      {"[1, 0]", "needs 3 values"}};
  for (const auto& [text, message] : bad) {
    const CaseNode n("case.yaml", "nodes.fluid.patches.inlet", YAML::Load("{velocity: " + text + "}"));
    try {
      PatchProfile::read(n, "velocity", 3);
      ADD_FAILURE() << text << " was accepted";
    } catch (const std::exception& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("nodes.fluid.patches.inlet.velocity"), std::string::npos) << what;
      EXPECT_NE(what.find(message), std::string::npos) << what;
    }
  }
}

// A straight channel 2 long and 1 high, 20 x 10 cells, one deep, slip walls, inlet and outlet.
grid::Grid gas_channel_grid() {
  grid::BoxSpec box;
  box.points = {21, 11, 2};
  box.lengths = {2.0, 1.0, 0.1};
  box.faces = {{{grid::Boundary::Inlet, "inlet"}, {grid::Boundary::Outlet, "outlet"}, {grid::Boundary::Slip, ""},
                {grid::Boundary::Slip, ""}, {grid::Boundary::Slip, ""}, {grid::Boundary::Slip, ""}}};
  return grid::box_grid(box);
}

// Inviscid flow along a straight channel from a total-pressure inlet at p0 = 1e5 Pa with
// the total temperature T0(y) = 300 (1 + 0.2 y) to a static outlet at 0.9 p0: parallel
// flow with a uniform static pressure, so every streamline has the Mach number of
// p/p0 = 0.9, M = sqrt(5 ((1/0.9)^(2/7) - 1)) = 0.3910 (Anderson, Modern Compressible Flow,
// eq. 3.30), T = T0(y) / (1 + M^2/5) and u = M sqrt(gamma R T). The steady start's pseudo-
// steps take `initial_keys` besides; returns the largest relative errors of T and u in the
// downstream half.
std::pair<double, double> channel_with_total_temperature_profile(const std::string& initial_keys) {
  const YAML::Node node = YAML::Load(
      "{flow: {model: compressible, inviscid: true, outer_iterations: 20}, "
      "patches: {inlet: {condition: total-inlet, velocity: [1, 0, 0], pressure: 1.0e5, temperature: {expression: \"300*(1+0.2*y)\"}}, "
      "outlet: {condition: static-outlet, pressure: 9.0e4}}, "
      "initial: {velocity: [0, 0, 0], pressure: 9.0e4, temperature: 300, pseudo_outer: 20" + initial_keys + "}}");
  const CaseNode section("case.yaml", "nodes.fluid", node);
  FreeStream fs;
  auto model = make_flow_model(section, gas_channel_grid(), fs);
  model->set_time(0.0);
  std::string report;
  model->start_steady(report);
  std::vector<double> T, u;
  for (const auto& f : model->cell_fields(0, model->mesh().cells())) {
    if (f.name == "temperature") T = f.values;
    if (f.name == "velocity")
      for (std::size_t i = 0; i < f.values.size(); i += 3) u.push_back(f.values[i]);
  }
  const double M = std::sqrt(5 * (std::pow(1 / 0.9, 2.0 / 7.0) - 1));
  double worst_T = 0, worst_u = 0;
  for (std::size_t c = 0; c < model->mesh().cells(); ++c) {
    const Eigen::Vector3d& x = model->mesh().centre[c];
    if (x.x() < 1.0) continue;  // the downstream half
    const double T_exact = 300 * (1 + 0.2 * x.y()) / (1 + M * M / 5);
    worst_T = std::max(worst_T, std::abs(T[c] / T_exact - 1));
    worst_u = std::max(worst_u, std::abs(u[c] / (M * std::sqrt(1.4 * 287.05 * T_exact)) - 1));
  }
  std::printf("channel with T0(y): %s; largest |T/T_exact - 1| %.2e, |u/u_exact - 1| %.2e\n", report.c_str(), worst_T, worst_u);
  return {worst_T, worst_u};
}

TEST(PatchProfiles, TotalTemperatureProfileInAChannelKeepsTheMachNumber) {
  const auto [worst_T, worst_u] = channel_with_total_temperature_profile(", pseudo_steps: 400, pseudo_courant: 50");
  EXPECT_LT(worst_T, 0.005);
  EXPECT_LT(worst_u, 0.005);
}

TEST(FlowModels, LocalPseudoTimeStartGivesTheExactChannelFlow) {
  // The same steady start in local pseudo-time (`initial.pseudo_time_step: local`), in a
  // quarter of the pseudo-steps.
  const auto [worst_T, worst_u] =
      channel_with_total_temperature_profile(", pseudo_steps: 100, pseudo_courant: 20, pseudo_time_step: local");
  EXPECT_LT(worst_T, 0.005);
  EXPECT_LT(worst_u, 0.005);
  try {
    channel_with_total_temperature_profile(", pseudo_steps: 1, pseudo_time_step: cell");
    ADD_FAILURE() << "pseudo_time_step: cell was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("nodes.fluid.initial.pseudo_time_step"), std::string::npos) << e.what();
  }
}

// The channel of TotalTemperatureProfileInAChannelKeepsTheMachNumber with the inlet's total
// temperature given as `T0`, started from rest, without a steady start.
std::unique_ptr<FlowModel> gas_channel(const std::string& T0) {
  const YAML::Node node = YAML::Load(
      "{flow: {model: compressible, inviscid: true, outer_iterations: 5}, "
      "patches: {inlet: {condition: total-inlet, velocity: [1, 0, 0], pressure: 1.0e5, temperature: " + T0 + "}, "
      "outlet: {condition: static-outlet, pressure: 9.0e4}}, initial: {velocity: [0, 0, 0], pressure: 9.0e4, temperature: 300}}");
  FreeStream fs;
  return make_flow_model(CaseNode("case.yaml", "nodes.fluid", node), gas_channel_grid(), fs);
}
std::vector<double> all_fields(const FlowModel& m) {
  std::vector<double> v;
  for (const auto& f : m.cell_fields(0, m.mesh().cells())) v.insert(v.end(), f.values.begin(), f.values.end());
  return v;
}

TEST(PatchProfiles, CompressibleProfilesRunAsTheConstantAndRestartBitForBit) {
  // An expression that is the constant gives the constant's run bit for bit (the initial
  // boundary state is rebuilt with the faces' values), and a run restarted from a
  // checkpoint with a profile that varies over the inlet repeats the uninterrupted one.
  const double dt = 1e-3;
  auto run = [&](FlowModel& m, int from, int to) {
    for (int n = from; n <= to; ++n) {
      m.set_time(n * dt);
      m.step(dt, nullptr);
    }
  };
  auto constant = gas_channel("300"), expression = gas_channel("{expression: \"300\"}");
  run(*constant, 1, 4);
  run(*expression, 1, 4);
  EXPECT_EQ(all_fields(*expression), all_fields(*constant));
  const std::string varying = "{expression: \"300*(1+0.2*y)\"}";
  auto whole = gas_channel(varying);
  run(*whole, 1, 2);
  const auto saved = whole->save_state();
  run(*whole, 3, 5);
  auto restarted = gas_channel(varying);
  restarted->restore_state(saved);
  run(*restarted, 3, 5);
  EXPECT_EQ(all_fields(*restarted), all_fields(*whole));
  EXPECT_NE(all_fields(*whole), all_fields(*constant));
}

}  // namespace
}  // namespace partita::fluid

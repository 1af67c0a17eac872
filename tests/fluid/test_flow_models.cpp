// The fluid node's flow models as the case file builds them (make_flow_model): keys that
// choose the time scheme, boundary profiles, and errors that name the key.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <string>
#include <vector>

#include "partita/fluid/flow_model.hpp"
#include "partita/fluid/patch_profile.hpp"
#include "partita/mesh/generators.hpp"

namespace partita::fluid {
namespace {

// A lid-driven cavity, 12 x 12 x 1 cells, with the given flow keys, stepped three times.
std::vector<double> cavity_steps(const std::string& flow) {
  const YAML::Node node = YAML::Load("{flow: {model: incompressible, viscosity: 0.01" + (flow.empty() ? "" : ", " + flow) +
                                     "}, patches: {lid: {velocity: [1, 0, 0]}}}");
  const CaseNode section("case.yaml", "nodes.fluid", node);
  mesh::BoxSpec box;
  box.points = {13, 13, 2};
  for (auto& f : box.faces) f = {mesh::Boundary::Wall, ""};
  box.faces[3] = {mesh::Boundary::Lid, "lid"};
  FreeStream fs;
  auto model = make_flow_model(section, mesh::box_grid(box), fs);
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
  mesh::BoxSpec box;
  box.points = {41, 21, 2};
  box.lengths = {4.0, 1.0, 0.1};
  box.faces = {{{mesh::Boundary::Inlet, "inlet"}, {mesh::Boundary::Outlet, "outlet"}, {mesh::Boundary::Wall, "bottom"},
                {mesh::Boundary::Wall, "top"}, {mesh::Boundary::Symmetry, ""}, {mesh::Boundary::Symmetry, ""}}};
  FreeStream fs;
  Channel c{make_flow_model(section, mesh::box_grid(box), fs), {}, {}};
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

}  // namespace
}  // namespace partita::fluid

// The fluid node's flow models as the case file builds them (make_flow_model): keys that
// choose the time scheme, and errors that name the key.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "partita/fluid/flow_model.hpp"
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

}  // namespace
}  // namespace partita::fluid

// The structure node's case section: valid models build, bad input names the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "partita/structure/structure_solver.hpp"

namespace partita::structure {
namespace {

CaseNode section(const std::string& name, const std::string& yaml) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << "nodes:\n  structure:\n" << yaml;
  return CaseNode::load(path.string()).child("nodes").child("structure");
}

std::string error_of(const CaseNode& n) {
  try {
    StructureSolver s(n, "structure", "");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kBeam = R"(    executable: structure_node
    model: beam
    modes: 4
    beam: {length: 1.0, elements: 4, EI: 10, GJ: 5, mass: 2, inertia: 0.1, offset: 0.01}
)";

TEST(StructureCase, BeamBuildsAndAnnouncesItsPoints) {
  StructureSolver s(section("partita_sc_ok.yaml", kBeam), "structure", "");
  ASSERT_EQ(s.stages().size(), 1u);
  EXPECT_EQ(s.stages()[0].inputs[0].count, 5u);
  EXPECT_EQ(s.modal_model().modes(), 4);
  const auto meshes = s.structural_meshes();
  ASSERT_EQ(meshes.size(), 1u);
  EXPECT_EQ(meshes[0].xyz().size(), 15u);
}

TEST(StructureCase, BadValuesNameTheirKey) {
  EXPECT_NE(error_of(section("partita_sc_1.yaml", R"(    model: beam
    beam: {length: 1.0, elements: 0, EI: 10, GJ: 5, mass: 2, inertia: 0.1}
)")).find("key 'nodes.structure.beam.elements': must be at least 1"),
            std::string::npos);
  EXPECT_NE(error_of(section("partita_sc_2.yaml", R"(    model: beam
    beam: {length: 1.0, EI: 10, GJ: 5, mass: 2, inertia: 0.1, offset: 0.5}
)")).find("makes the section mass matrix singular"),
            std::string::npos);
  EXPECT_NE(error_of(section("partita_sc_3.yaml", R"(    model: beam
    modes: 99
    beam: {length: 1.0, elements: 2, EI: 10, GJ: 5, mass: 2, inertia: 0.1}
)")).find("key 'nodes.structure.modes': must be between 1 and the model's 6 DOFs"),
            std::string::npos);
  EXPECT_NE(error_of(section("partita_sc_4.yaml", R"(    model: modal-file
    solver: direct
    modal_file: none.txt
)")).find("a modal-file model can only be integrated modally"),
            std::string::npos);
  EXPECT_NE(error_of(section("partita_sc_5.yaml", R"(    model: beam
    beam: {length: 1.0, EI: [10, 20], stations: [0, 1], GJ: 5, mass: 2, inertia: 0.1, offset: [0, 0, 0]}
)")).find("key 'nodes.structure.beam.offset': 3 values for 2 stations"),
            std::string::npos);
  EXPECT_NE(error_of(section("partita_sc_7.yaml", R"(    model: beam
    modes: 4
    damping: {modal: [0.01, 0.02]}
    beam: {length: 1.0, EI: 10, GJ: 5, mass: 2, inertia: 0.1}
)")).find("2 modal ratios given for 4 modes"),
            std::string::npos);
  EXPECT_NE(error_of(section("partita_sc_8.yaml", R"(    model: beam
    damping: {rayleigh_stiffness: -1.0e-4}
    beam: {length: 1.0, EI: 10, GJ: 5, mass: 2, inertia: 0.1}
)")).find("key 'nodes.structure.damping.rayleigh_stiffness': must not be negative"),
            std::string::npos);
  EXPECT_NE(error_of(section("partita_sc_6.yaml", R"(    model: beam
    solver: direct
    damping: {modal: 0.02}
    beam: {length: 1.0, EI: 10, GJ: 5, mass: 2, inertia: 0.1}
)")).find("the direct solver takes Rayleigh damping"),
            std::string::npos);
}

}  // namespace
}  // namespace partita::structure

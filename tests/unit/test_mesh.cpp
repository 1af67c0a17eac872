// Multi-block grid model: Plot3D I/O, cell volumes, inverted-cell checks, interfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include <yaml-cpp/yaml.h>

#include "partita/coupling/case_file.hpp"
#include "partita/grid/generators.hpp"
#include "partita/grid/grid.hpp"
#include "partita/grid/vtk.hpp"

namespace partita::grid {
namespace {

Block box(int ni, int nj, int nk, double x0, double x1) {
  Block b{ni, nj, nk, {}, {}, {}};
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const double s = static_cast<double>(i) / (ni - 1);
        b.points.emplace_back(x0 + (x1 - x0) * s * s, 2.0 * j / (nj - 1), 0.5 * std::pow(static_cast<double>(k) / (nk - 1), 1.5));
      }
  return b;
}

std::string temp(const std::string& name) { return (std::filesystem::temp_directory_path() / name).string(); }

TEST(Grid, CellVolumesSumToTheBoxVolume) {
  Grid g{{box(7, 5, 4, 0.0, 3.0)}, {}};
  double total = 0;
  const auto& b = g.blocks[0];
  for (int k = 0; k + 1 < b.nk; ++k)
    for (int j = 0; j + 1 < b.nj; ++j)
      for (int i = 0; i + 1 < b.ni; ++i) total += cell_volume(b, i, j, k);
  EXPECT_NEAR(total, 3.0 * 2.0 * 0.5, 1e-13);
  EXPECT_GT(grid_quality(g).min_volume, 0.0);
}

TEST(Grid, Plot3dRoundTripIsExact) {
  Grid g{{box(4, 3, 2, 0.0, 1.0), box(3, 3, 3, 1.0, 1.7)}, {}};
  g.blocks[1].points[5] += Eigen::Vector3d(1e-17, 1.0 / 3.0, -2e-300);
  for (auto format : {Plot3dFormat::Ascii, Plot3dFormat::Binary}) {
    const std::string path = temp(format == Plot3dFormat::Ascii ? "partita_grid.x.txt" : "partita_grid.x");
    write_plot3d(g, path, format);
    const Grid r = read_plot3d(path, format);
    ASSERT_EQ(r.blocks.size(), 2u);
    for (std::size_t b = 0; b < 2; ++b) {
      EXPECT_EQ(r.blocks[b].ni, g.blocks[b].ni);
      EXPECT_EQ(r.blocks[b].points, g.blocks[b].points);
    }
  }
}

TEST(Grid, MalformedPlot3dFilesGiveClearErrors) {
  auto expect = [](const std::string& path, Plot3dFormat f, const std::string& text) {
    try {
      read_plot3d(path, f);
      FAIL() << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  const std::string a = temp("partita_bad.txt");
  std::ofstream(a) << "1\n2 2 2\n0 1 0 1 0 1 0 1\n0 0 1 1 0 0 1 1\n0 0 0 0 1 1 abc\n";
  expect(a, Plot3dFormat::Ascii, "block 1: expected 24 coordinates");
  std::ofstream(a) << "1\n2 1 2\n";
  expect(a, Plot3dFormat::Ascii, "block 1: dimensions 2 x 1 x 2");
  std::ofstream(a) << "1\n2 2 2\n0 1 0 1 0 1 0 nan\n";
  expect(a, Plot3dFormat::Ascii, "has text at point 8");
  Grid g{{box(3, 3, 3, 0, 1)}, {}};
  const std::string b = temp("partita_bad.x");
  g.blocks[0].points[4].y() = std::nan("");
  write_plot3d(g, b, Plot3dFormat::Binary);
  expect(b, Plot3dFormat::Binary, "block 1: coordinate y of point 5 is not finite");
  g.blocks[0].points[4].y() = 0.5;
  write_plot3d(g, b, Plot3dFormat::Binary);
  std::filesystem::resize_file(b, std::filesystem::file_size(b) - 8);
  expect(b, Plot3dFormat::Binary, "block 1: truncated at coordinate z of point 27");
  expect(temp("partita_missing.x"), Plot3dFormat::Binary, "cannot open");
  // Dimensions the file cannot hold are refused before anything is allocated for them (a
  // fuzzer's 2 GiB block from a 30-byte file), and so are ones whose product would overflow.
  std::ofstream(a) << "1\n1000 1000 400\n0 1 0 1\n";
  expect(a, Plot3dFormat::Ascii, "block 1: dimensions 1000 x 1000 x 400 need at least 2400000000 bytes");
  std::ofstream(a) << "1\n4000000000 4000000000 4000000000\n";
  expect(a, Plot3dFormat::Ascii, "each must be at least 2, at most 500000000 points a block");
}

TEST(Grid, AnInvertedCellIsNamed) {
  Grid g{{box(4, 4, 4, 0, 1), box(5, 4, 3, 1, 2)}, {}};
  for (int k = 0; k < 3; ++k)  // push the i = 2 plane of block 2 beyond i = 3: those cells turn inside out
    for (int j = 0; j < 4; ++j) g.blocks[1].at(2, j, k).x() = g.blocks[1].at(3, j, k).x() + 0.1;
  try {
    check_volumes(g);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("block 2 cell ("), std::string::npos) << e.what();
  }
  EXPECT_LT(grid_quality(g).min_volume, 0.0);
  EXPECT_EQ(grid_quality(g).min_block, 1);
}

TEST(Grid, PointMatchedInterfacesAreFound) {
  Grid g{{box(5, 4, 3, 0.0, 1.0)}, {}};
  // A second block continuing the first in i (same j, k distribution): its i-min face is
  // the first block's i-max face.
  Block second{3, 4, 3, {}, {}, {}};
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i) second.points.push_back(g.blocks[0].at(4, j, k) + Eigen::Vector3d(0.5 * i, 0, 0));
  g.blocks.push_back(second);
  const auto found = find_interfaces(g, 1e-12);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].a, 0);
  EXPECT_EQ(found[0].face_a, 1);
  EXPECT_EQ(found[0].b, 1);
  EXPECT_EQ(found[0].face_b, 0);
}


// The wing generator's named levels (docs/agard.md's grid table): the cell counts of the
// grid study, and keys given beside a level override it.
TEST(Grid, WingLevelsHaveTheDocumentedCellCounts) {
  auto cells = [](const std::string& yaml) {
    const Grid g = grid_from_case(CaseNode("levels.yaml", "grid", YAML::Load(yaml)));
    std::size_t n = 0;
    for (const auto& b : g.blocks) n += static_cast<std::size_t>((b.ni - 1) * (b.nj - 1) * (b.nk - 1));
    return n;
  };
  EXPECT_EQ(cells("{generator: wing, level: xcoarse}"), 4290u);
  EXPECT_EQ(cells("{generator: wing, level: coarse}"), 34320u);
  EXPECT_EQ(cells("{generator: wing, level: xcoarse}"),
            cells("{generator: wing, chord_points: 16, near_points: 8, far_points: 5, span_points: 11, beyond_points: 4}"));
  EXPECT_EQ(cells("{generator: wing, level: coarse, span_points: 11}"),
            cells("{generator: wing, chord_points: 31, near_points: 15, far_points: 9, span_points: 11, beyond_points: 7}"));
}

// The sharp-trailing-edge NACA 0012 of Vassberg & Jameson (J. Aircraft 47(4), 2010): the
// standard thickness polynomial (Abbott & von Doenhoff eq. 6.2) carried to its zero at
// x = 1.0089304 and rescaled to unit chord: thickness 0.1200345 / 1.0089304 at
// x = 0.2998279 / 1.0089304, leading-edge radius 1.1019 t^2 / 1.0089304.
TEST(Grid, NacaFourDigitSectionHasTheSharpEdgedGeometry) {
  std::vector<double> x, z;
  naca_four_digit(0.12, 2001, x, z);
  ASSERT_EQ(x.size(), 2001u);
  EXPECT_EQ(x.front(), 0.0);
  EXPECT_EQ(x.back(), 1.0);
  EXPECT_EQ(z.back(), 0.0);
  const auto peak = std::max_element(z.begin(), z.end()) - z.begin();
  const double end = 1.0089304115;
  EXPECT_NEAR(2 * z[static_cast<std::size_t>(peak)], 0.1200345462 / end, 2e-6);
  EXPECT_NEAR(x[static_cast<std::size_t>(peak)], 0.2998278780 / end, 2e-3);
  // z ~ sqrt(2 r x) near the leading edge
  EXPECT_NEAR(z[1] * z[1] / (2 * x[1]), 1.1019 * 0.0144 / end, 2e-4);
  // The closing slope dz/dx = -0.1418768821 per side (an included angle of 16.150 degrees).
  const std::size_t n = x.size() - 1;
  EXPECT_NEAR((z[n] - z[n - 1]) / (x[n] - x[n - 1]), -0.1418768821, 1e-5);
  EXPECT_THROW(naca_four_digit(0.0, 100, x, z), std::runtime_error);
}

// The aerofoil grid: four blocks between two symmetry planes, the wall patches on the
// section's ordinates, the far field at its radius, and every cell positive.
TEST(Grid, ChannelCylinderGridFillsTheChannelAroundTheCylinder) {
  // Schäfer & Turek's geometry: the cells' volumes sum to the channel's less the cylinder's
  // polygon (4 x quarter sides on the circle), the wall points lie on the circle, all twelve
  // blocks are joined point by point, and the faces are the documented patches.
  const Grid g = grid_from_case(CaseNode("channel.yaml", "grid", YAML::Load("{generator: channel-cylinder, quarter: 8, radial: 6, downstream: 20}")));
  ASSERT_EQ(g.blocks.size(), 12u);
  double total = 0;
  std::map<std::string, int> kinds;
  for (const auto& b : g.blocks) {
    for (int k = 0; k + 1 < b.nk; ++k)
      for (int j = 0; j + 1 < b.nj; ++j)
        for (int i = 0; i + 1 < b.ni; ++i) total += cell_volume(b, i, j, k);
    for (const auto& face : b.faces) kinds[face.kind == Boundary::Wall ? face.patch : boundary_name(face.kind)]++;
    if (b.faces[2].kind == Boundary::Wall && b.faces[2].patch.rfind("cylinder-", 0) == 0) {
      for (int i = 0; i < b.ni; ++i) {
        EXPECT_NEAR((b.at(i, 0, 0) - Eigen::Vector3d(0.2, 0.2, 0)).norm(), 0.05, 1e-15) << b.name;
      }
    }
  }
  const double polygon = 0.5 * 32 * 0.05 * 0.05 * std::sin(2 * M_PI / 32);
  EXPECT_NEAR(total, (2.2 * 0.41 - polygon) * 0.1, 1e-12);
  EXPECT_EQ(g.interfaces.size(), 16u);  // 8 among the H blocks, 4 between them and the O, 4 inside it
  EXPECT_EQ(kinds["inlet"], 3);
  EXPECT_EQ(kinds["outlet"], 3);
  EXPECT_EQ(kinds["symmetry"], 24);
  for (const char* wall : {"bottom-1", "bottom-2", "bottom-3", "top-1", "top-2", "top-3", "cylinder-1", "cylinder-4"}) EXPECT_EQ(kinds[wall], 1) << wall;
  EXPECT_THROW(grid_from_case(CaseNode("channel.yaml", "grid", YAML::Load("{generator: channel-cylinder, box: 0.25}"))), ConfigError);
}

TEST(Grid, AirfoilGridLiesOnTheSectionBetweenSymmetryPlanes) {
  const Grid g = grid_from_case(CaseNode("airfoil.yaml", "grid", YAML::Load(
      "{generator: airfoil, chord: 2.0, depth: 0.05, section: {naca: '0012'}, chord_points: 33, near_points: 9, far_points: 5, "
      "far_field: 20}")));
  ASSERT_EQ(g.blocks.size(), 4u);
  std::vector<double> x, z;
  naca_four_digit(0.12, 201, x, z);
  int walls = 0;
  for (const auto& b : g.blocks) {
    EXPECT_EQ(b.nk, 2);
    EXPECT_EQ(b.faces[4].kind, Boundary::Symmetry);
    EXPECT_EQ(b.faces[5].kind, Boundary::Symmetry);
    for (int i = 0; i < b.ni; ++i) {
      EXPECT_NEAR(b.at(i, 0, 1).y(), 0.05, 1e-15);
      if (b.faces[2].kind == Boundary::Wall) {  // on the section within the table's interpolation
        const Eigen::Vector3d w = b.at(i, 0, 0);
        const auto it = std::lower_bound(x.begin(), x.end(), w.x() / 2.0);
        const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::max<long>(1, it - x.begin())), x.size() - 1);
        const double zt = z[k - 1] + (z[k] - z[k - 1]) * (w.x() / 2.0 - x[k - 1]) / (x[k] - x[k - 1]);
        EXPECT_NEAR(std::abs(w.z()) / 2.0, zt, 2e-4) << b.name << " i " << i;
      }
      if (b.faces[3].kind == Boundary::FarField) {
        EXPECT_NEAR((b.at(i, b.nj - 1, 0) - Eigen::Vector3d(1.0, 0, 0)).norm(), 40.0, 1e-9);
      }
    }
    walls += b.faces[2].kind == Boundary::Wall;
  }
  EXPECT_EQ(walls, 2);
  EXPECT_NO_THROW(check_volumes(g));
  EXPECT_THROW(grid_from_case(CaseNode("airfoil.yaml", "grid", YAML::Load("{generator: airfoil, section: {naca: '2412'}}"))),
               ConfigError);
  EXPECT_THROW(grid_from_case(CaseNode("airfoil.yaml", "grid", YAML::Load("{generator: airfoil, trailing_edge_blend: 2}"))),
               ConfigError);
}

TEST(Grid, ConnectivityFileRoundTripAndErrors) {
  WingSpec spec;
  spec.chord_points = 9;
  spec.near_points = 5;
  spec.far_points = 4;
  spec.span_points = 9;
  spec.beyond_points = 4;
  spec.tip_pinch = 0.05;
  const Grid g = swept_wing_grid(spec);
  const std::string xyz = temp("partita_conn.xyz"), yaml = temp("partita_conn.yaml");
  write_plot3d(g, xyz, Plot3dFormat::Binary);
  write_connectivity(g, yaml);
  Grid back = read_plot3d(xyz, Plot3dFormat::Binary);
  read_connectivity(back, yaml, default_tolerance(back));
  ASSERT_EQ(back.interfaces.size(), g.interfaces.size());
  for (std::size_t i = 0; i < g.interfaces.size(); ++i) {
    EXPECT_EQ(back.interfaces[i].a, g.interfaces[i].a);
    EXPECT_EQ(back.interfaces[i].face_b, g.interfaces[i].face_b);
    EXPECT_EQ(back.interfaces[i].map, g.interfaces[i].map);
  }
  for (std::size_t b = 0; b < g.blocks.size(); ++b) {
    EXPECT_EQ(back.blocks[b].name, g.blocks[b].name);
    for (int f = 0; f < kFaces; ++f) {
      EXPECT_EQ(back.blocks[b].faces[static_cast<std::size_t>(f)].kind, g.blocks[b].faces[static_cast<std::size_t>(f)].kind);
      EXPECT_EQ(back.blocks[b].faces[static_cast<std::size_t>(f)].patch, g.blocks[b].faces[static_cast<std::size_t>(f)].patch);
    }
  }
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    std::ofstream(yaml) << text;
    Grid h = read_plot3d(xyz, Plot3dFormat::Binary);
    try {
      read_connectivity(h, yaml, default_tolerance(h));
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(yaml), std::string::npos) << e.what();
    }
  };
  expect_error("blocks: []\n", "lists 0 blocks, the grid has 8");
  std::string eight;
  for (int b = 0; b < 8; ++b) eight += "  - {faces: {i-min: far-field}}\n";
  expect_error("blocks:\n" + eight, "has no boundary condition");
  expect_error("blocks:\n  - {faces: {i-side: wall:x}}\n" + eight.substr(eight.find('\n') + 1), "'i-side' is not a face");
  expect_error("blocks:\n  - {faces: {i-min: porous}}\n" + eight.substr(eight.find('\n') + 1), "unknown boundary condition 'porous'");
  expect_error("blocks:\n" + eight + "interfaces:\n  - {a: 1, face_a: j-min, b: 2, face_b: j-max}\n",
               "declared joined but their points do not coincide");
  std::filesystem::remove(xyz);
  std::filesystem::remove(yaml);
}

TEST(Grid, SingleBlockPlot3dAndVtkHoldTheSamePoints) {
  const Block b = box(5, 4, 3, 0.0, 2.0);
  for (auto format : {Plot3dFormat::Ascii, Plot3dFormat::Binary}) {
    const std::string path = temp("partita_block.xyz");
    write_plot3d_block(b, path, format);
    const Block back = read_plot3d_block(path, format);
    EXPECT_EQ(back.points, b.points);
    std::filesystem::remove(path);
  }
  // The .vts carries the points raw-appended after an 8-byte length: read them back.
  const std::string vts = temp("partita_block.vts");
  std::vector<double> field(b.cell_count(), 0.0);
  for (std::size_t c = 0; c < field.size(); ++c) field[c] = static_cast<double>(c);
  write_vts(vts, b, {}, {{"cell_number", 1, field}});
  std::ifstream in(vts, std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(all.find("WholeExtent=\"0 4 0 3 0 2\""), std::string::npos);
  const std::size_t data = all.find("<AppendedData encoding=\"raw\">\n_") + 31;
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, all.data() + data, 8);  // the cell field first
  ASSERT_EQ(bytes, 8 * field.size());
  std::memcpy(&bytes, all.data() + data + 8 + bytes, 8);
  ASSERT_EQ(bytes, 24 * b.points.size());
  std::vector<double> xyz(3 * b.points.size());
  std::memcpy(xyz.data(), all.data() + data + 16 + 8 * field.size(), bytes);
  for (std::size_t p = 0; p < b.points.size(); ++p) EXPECT_EQ(Eigen::Vector3d(xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2]), b.points[p]);
  EXPECT_THROW(write_vts(vts, b, {{"short", 1, {1.0}}}), std::runtime_error);
  std::filesystem::remove(vts);
}

}  // namespace
}  // namespace partita::grid

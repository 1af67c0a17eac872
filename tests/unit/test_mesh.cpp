// Multi-block grid model: Plot3D I/O, cell volumes, inverted-cell checks, interfaces.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "partita/mesh/grid.hpp"

namespace partita::mesh {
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

}  // namespace
}  // namespace partita::mesh

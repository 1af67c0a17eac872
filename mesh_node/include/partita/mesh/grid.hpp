#pragma once
// Multi-block structured grids (shared by mesh_node and, later, fluid_node): blocks of
// ni x nj x nk points, i fastest; Plot3D multi-block I/O; cell volumes and the checks that
// keep a collapsed or inverted cell from ever reaching the flow solver; point-matched
// block-to-block interfaces found from the coordinates.
#include <Eigen/Dense>

#include <array>
#include <string>
#include <vector>

namespace partita::mesh {

struct Block {
  int ni = 0, nj = 0, nk = 0;
  std::vector<Eigen::Vector3d> points;  // ni * nj * nk, i fastest, then j, then k
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>((k * nj + j) * ni + i);
  }
  const Eigen::Vector3d& at(int i, int j, int k) const { return points[index(i, j, k)]; }
  Eigen::Vector3d& at(int i, int j, int k) { return points[index(i, j, k)]; }
};

struct Grid {
  std::vector<Block> blocks;
};

// Plot3D multi-block whole grid: "ascii" (text) or "binary" (native little-endian int32
// block count and dimensions, then float64 x, y, z planes per block, no record markers).
enum class Plot3dFormat { Ascii, Binary };
void write_plot3d(const Grid& grid, const std::string& path, Plot3dFormat format);
// Errors name the file and what is wrong (counts, truncation, non-finite coordinates).
Grid read_plot3d(const std::string& path, Plot3dFormat format);

// Volume of the hexahedral cell (i, j, k) .. (i+1, j+1, k+1), by its decomposition into
// six tetrahedra along the main diagonal (exact for planar faces, consistent otherwise).
double cell_volume(const Block& b, int i, int j, int k);

struct Quality {
  double min_volume = 0, max_volume = 0;
  int min_block = -1, min_i = -1, min_j = -1, min_k = -1;
};
Quality grid_quality(const Grid& grid);
// Throws, naming block and cell, if any cell volume is not positive.
void check_volumes(const Grid& grid, double relative_floor = 0.0);

// A point-matched interface: face `face_a` of block `a` coincides point by point with
// face `face_b` of block `b` (faces 0..5: i-min, i-max, j-min, j-max, k-min, k-max).
struct Interface {
  int a = 0, face_a = 0, b = 0, face_b = 0;
};
std::vector<Interface> find_interfaces(const Grid& grid, double tolerance);

}  // namespace partita::mesh

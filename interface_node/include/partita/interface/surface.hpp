#pragma once
// CFD wetted-surface patches (structured i x j point grids, i fastest) and the bilinear
// interpolation of point values inside them, each patch treated as a 2-D parameter plane:
// its projection on the x-y (planform) plane (METHOD.md section 7; seed eqs 3-95, 3-96).
#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <string>
#include <vector>

namespace partita::interface {

struct Patch {
  std::string name;
  int ni = 0, nj = 0;
  std::vector<Eigen::Vector3d> points;  // ni * nj, i fastest
  const Eigen::Vector3d& at(int i, int j) const { return points[static_cast<std::size_t>(j * ni + i)]; }
};

// Where a planform point falls: patch cell (i, j) and its local coordinates (s, t) in
// [0,1]^2, with the four bilinear weights of the cell's corners (i,j), (i+1,j), (i,j+1), (i+1,j+1).
struct CellLocation {
  int i = 0, j = 0;
  double s = 0, t = 0;
};

// Finds the cell of `patch` whose planform projection contains (x, y), by a uniform bucket
// grid over the cells' bounding boxes and Newton's method on the inverse bilinear map.
class PlanformLocator {
 public:
  explicit PlanformLocator(const Patch& patch);
  // Throws a clear error (naming the patch and the point) when no cell contains it.
  CellLocation locate(double x, double y) const;
  bool try_locate(double x, double y, CellLocation& out) const;

 private:
  const Patch& patch_;
  Eigen::Vector2d lo_, hi_;
  int bx_ = 1, by_ = 1;
  std::vector<std::vector<int>> buckets_;  // cell indices j*(ni-1)+i per bucket
};

// Sparse interpolation matrix from the patch's point values to the targets (row per target).
Eigen::SparseMatrix<double> bilinear_matrix(const Patch& patch, const std::vector<CellLocation>& targets);

}  // namespace partita::interface

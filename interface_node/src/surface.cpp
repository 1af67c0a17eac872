#include "partita/interface/surface.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace partita::interface {

PlanformLocator::PlanformLocator(const Patch& p) : patch_(p) {
  if (p.ni < 2 || p.nj < 2 || static_cast<int>(p.points.size()) != p.ni * p.nj)
    throw std::invalid_argument(fmt::format("patch '{}': {} points for a {} x {} grid (need at least 2 x 2)", p.name,
                                            p.points.size(), p.ni, p.nj));
  lo_ = hi_ = p.points[0].head<2>();
  for (const auto& q : p.points) {
    lo_ = lo_.cwiseMin(q.head<2>());
    hi_ = hi_.cwiseMax(q.head<2>());
  }
  const int cells = (p.ni - 1) * (p.nj - 1);
  const int side = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(cells))));
  bx_ = by_ = side;
  buckets_.assign(static_cast<std::size_t>(bx_ * by_), {});
  const Eigen::Vector2d span = (hi_ - lo_).cwiseMax(1e-300);
  for (int j = 0; j + 1 < p.nj; ++j)
    for (int i = 0; i + 1 < p.ni; ++i) {
      Eigen::Vector2d a = p.at(i, j).head<2>(), b = a;
      for (const auto* q : {&p.at(i + 1, j), &p.at(i, j + 1), &p.at(i + 1, j + 1)}) {
        a = a.cwiseMin(q->head<2>());
        b = b.cwiseMax(q->head<2>());
      }
      const double area = std::abs((p.at(i + 1, j + 1) - p.at(i, j)).head<2>().x() *
                                       (p.at(i, j + 1) - p.at(i + 1, j)).head<2>().y() -
                                   (p.at(i + 1, j + 1) - p.at(i, j)).head<2>().y() *
                                       (p.at(i, j + 1) - p.at(i + 1, j)).head<2>().x());
      if (!(area > 1e-14 * span.x() * span.y() / cells))
        throw std::invalid_argument(fmt::format("patch '{}': cell ({}, {}) is degenerate in the planform plane", p.name, i, j));
      const int x0 = std::clamp(static_cast<int>((a.x() - lo_.x()) / span.x() * bx_), 0, bx_ - 1);
      const int x1 = std::clamp(static_cast<int>((b.x() - lo_.x()) / span.x() * bx_), 0, bx_ - 1);
      const int y0 = std::clamp(static_cast<int>((a.y() - lo_.y()) / span.y() * by_), 0, by_ - 1);
      const int y1 = std::clamp(static_cast<int>((b.y() - lo_.y()) / span.y() * by_), 0, by_ - 1);
      for (int yy = y0; yy <= y1; ++yy)
        for (int xx = x0; xx <= x1; ++xx) buckets_[static_cast<std::size_t>(yy * bx_ + xx)].push_back(j * (p.ni - 1) + i);
    }
}

namespace {
// Inverse of the bilinear map of one cell in the plane by Newton's method.
bool inverse_bilinear(const Eigen::Vector2d& p00, const Eigen::Vector2d& p10, const Eigen::Vector2d& p01,
                      const Eigen::Vector2d& p11, const Eigen::Vector2d& x, double& s, double& t) {
  s = t = 0.5;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d f = (1 - s) * (1 - t) * p00 + s * (1 - t) * p10 + (1 - s) * t * p01 + s * t * p11 - x;
    Eigen::Matrix2d J;
    J.col(0) = (1 - t) * (p10 - p00) + t * (p11 - p01);
    J.col(1) = (1 - s) * (p01 - p00) + s * (p11 - p10);
    const Eigen::Vector2d d = J.partialPivLu().solve(f);
    s -= d.x();
    t -= d.y();
    if (d.cwiseAbs().maxCoeff() < 1e-14) break;
  }
  const double tol = 1e-10;
  return s >= -tol && s <= 1 + tol && t >= -tol && t <= 1 + tol;
}
}  // namespace

bool PlanformLocator::try_locate(double x, double y, CellLocation& out) const {
  const Eigen::Vector2d span = (hi_ - lo_).cwiseMax(1e-300);
  const double fx = (x - lo_.x()) / span.x(), fy = (y - lo_.y()) / span.y();
  if (fx < -1e-9 || fx > 1 + 1e-9 || fy < -1e-9 || fy > 1 + 1e-9) return false;
  const int xx = std::clamp(static_cast<int>(fx * bx_), 0, bx_ - 1), yy = std::clamp(static_cast<int>(fy * by_), 0, by_ - 1);
  const Eigen::Vector2d target(x, y);
  for (int c : buckets_[static_cast<std::size_t>(yy * bx_ + xx)]) {
    const int i = c % (patch_.ni - 1), j = c / (patch_.ni - 1);
    double s, t;
    if (inverse_bilinear(patch_.at(i, j).head<2>(), patch_.at(i + 1, j).head<2>(), patch_.at(i, j + 1).head<2>(),
                         patch_.at(i + 1, j + 1).head<2>(), target, s, t)) {
      out = {i, j, std::clamp(s, 0.0, 1.0), std::clamp(t, 0.0, 1.0)};
      return true;
    }
  }
  return false;
}

CellLocation PlanformLocator::locate(double x, double y) const {
  CellLocation c;
  if (!try_locate(x, y, c))
    throw std::invalid_argument(fmt::format(
        "point ({:.6g}, {:.6g}) lies outside the planform of CFD patch '{}' (x in [{:.6g}, {:.6g}], y in [{:.6g}, {:.6g}])",
        x, y, patch_.name, lo_.x(), hi_.x(), lo_.y(), hi_.y()));
  return c;
}

Eigen::SparseMatrix<double> bilinear_matrix(const Patch& p, const std::vector<CellLocation>& targets) {
  std::vector<Eigen::Triplet<double>> w;
  w.reserve(4 * targets.size());
  for (std::size_t r = 0; r < targets.size(); ++r) {
    const auto& c = targets[r];
    const int row = static_cast<int>(r);
    w.emplace_back(row, c.j * p.ni + c.i, (1 - c.s) * (1 - c.t));
    w.emplace_back(row, c.j * p.ni + c.i + 1, c.s * (1 - c.t));
    w.emplace_back(row, (c.j + 1) * p.ni + c.i, (1 - c.s) * c.t);
    w.emplace_back(row, (c.j + 1) * p.ni + c.i + 1, c.s * c.t);
  }
  Eigen::SparseMatrix<double> H(static_cast<int>(targets.size()), p.ni * p.nj);
  H.setFromTriplets(w.begin(), w.end());
  return H;
}

}  // namespace partita::interface

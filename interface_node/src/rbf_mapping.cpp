#include "partita/interface/rbf_mapping.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace partita::interface {
namespace {

double phi(Kernel k, double r, double R) {
  switch (k) {
    case Kernel::ThinPlateSpline: return r > 0 ? r * r * std::log(r) : 0.0;
    case Kernel::Wendland: {
      const double q = r / R;
      return q >= 1 ? 0.0 : std::pow(1 - q, 4) * (4 * q + 1);
    }
    default: return 0.0;
  }
}

}  // namespace

PointMapping::PointMapping(const std::vector<Eigen::Vector3d>& xs, const std::vector<Eigen::Vector3d>& xa, Kernel kernel,
                           double R) {
  const auto ns = static_cast<Eigen::Index>(xs.size()), na = static_cast<Eigen::Index>(xa.size());
  if (ns == 0) throw std::invalid_argument("mapping: the structural cloud is empty");
  // Duplicate structural points make the interpolation singular: name them.
  double extent = 0;
  for (const auto& p : xs) extent = std::max(extent, (p - xs[0]).norm());
  for (Eigen::Index i = 0; i < ns; ++i)
    for (Eigen::Index j = i + 1; j < ns; ++j)
      if ((xs[static_cast<std::size_t>(i)] - xs[static_cast<std::size_t>(j)]).norm() <= 1e-12 * std::max(extent, 1e-300))
        throw std::invalid_argument(fmt::format("mapping: structural points {} and {} coincide", i + 1, j + 1));
  H_ = Eigen::MatrixXd::Zero(na, ns);
  if (kernel == Kernel::NearestNeighbour) {
    for (Eigen::Index a = 0; a < na; ++a) {
      Eigen::Index best = 0;
      double d = INFINITY;
      for (Eigen::Index i = 0; i < ns; ++i) {
        const double di = (xa[static_cast<std::size_t>(a)] - xs[static_cast<std::size_t>(i)]).squaredNorm();
        if (di < d) d = di, best = i;
      }
      H_(a, best) = 1.0;
    }
    return;
  }
  if (kernel == Kernel::Wendland && !(R > 0)) throw std::invalid_argument("mapping: Wendland kernel needs a support radius > 0");
  // Polynomial in the directions the cloud spans (principal axes of its spread).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : xs) mean += p / static_cast<double>(ns);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : xs) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(cov);
  std::vector<Eigen::Vector3d> dirs;
  for (int k = 0; k < 3; ++k)
    if (pca.eigenvalues()(k) > 1e-10 * pca.eigenvalues().maxCoeff()) dirs.push_back(pca.eigenvectors().col(k));
  const auto np = static_cast<Eigen::Index>(1 + dirs.size());
  if (ns < np) throw std::invalid_argument("mapping: too few structural points for the linear polynomial");
  auto poly = [&](const Eigen::Vector3d& x) {
    Eigen::VectorXd v(np);
    v(0) = 1.0;
    for (std::size_t k = 0; k < dirs.size(); ++k) v(static_cast<Eigen::Index>(k) + 1) = (x - mean).dot(dirs[k]);
    return v;
  };
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(ns + np, ns + np);
  for (Eigen::Index i = 0; i < ns; ++i) {
    for (Eigen::Index j = 0; j < ns; ++j)
      A(i, j) = phi(kernel, (xs[static_cast<std::size_t>(i)] - xs[static_cast<std::size_t>(j)]).norm(), R);
    const Eigen::VectorXd p = poly(xs[static_cast<std::size_t>(i)]);
    A.block(i, ns, 1, np) = p.transpose();
    A.block(ns, i, np, 1) = p;
  }
  Eigen::MatrixXd B(na, ns + np);
  for (Eigen::Index a = 0; a < na; ++a) {
    for (Eigen::Index i = 0; i < ns; ++i)
      B(a, i) = phi(kernel, (xa[static_cast<std::size_t>(a)] - xs[static_cast<std::size_t>(i)]).norm(), R);
    B.block(a, ns, 1, np) = poly(xa[static_cast<std::size_t>(a)]).transpose();
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (lu.rank() < A.rows())
    throw std::invalid_argument("mapping: the RBF system is singular (points coincide or the support radius is too small)");
  // H = B A^{-1} restricted to the structural values (the polynomial rows are zero on input).
  const Eigen::MatrixXd Ainv_cols = lu.solve(Eigen::MatrixXd::Identity(ns + np, ns + np)).leftCols(ns);
  H_ = B * Ainv_cols;
}

Eigen::VectorXd PointMapping::displacements(const Eigen::VectorXd& us) const {
  if (us.size() != 3 * H_.cols())
    throw std::invalid_argument(fmt::format("mapping: {} values for {} structural points", us.size(), H_.cols()));
  const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> U(us.data(), 3, H_.cols());
  Eigen::Matrix<double, 3, Eigen::Dynamic> out = U * H_.transpose();
  return Eigen::Map<Eigen::VectorXd>(out.data(), out.size());
}

Eigen::VectorXd PointMapping::loads(const Eigen::VectorXd& fa) const {
  if (fa.size() != 3 * H_.rows())
    throw std::invalid_argument(fmt::format("mapping: {} values for {} surface points", fa.size(), H_.rows()));
  const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> F(fa.data(), 3, H_.rows());
  Eigen::Matrix<double, 3, Eigen::Dynamic> out = F * H_;
  return Eigen::Map<Eigen::VectorXd>(out.data(), out.size());
}

}  // namespace partita::interface

#include "partita/structure/linear_structure.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace partita::structure {

double SpanwiseTable::at(double s) const {
  if (stations.empty() || stations.size() != values.size())
    throw std::invalid_argument("spanwise table: stations and values must be non-empty and of equal length");
  if (s <= stations.front()) return values.front();
  for (std::size_t i = 1; i < stations.size(); ++i)
    if (s <= stations[i]) {
      const double f = (s - stations[i - 1]) / (stations[i] - stations[i - 1]);
      return values[i - 1] + f * (values[i] - values[i - 1]);
    }
  return values.back();
}

namespace {

// Element matrices on [w1, w1', theta1, w2, w2', theta2] for constant section properties.
void beam_element(double h, double EI, double GJ, double m, double Ia, double S, bool mixed_torsion_mass,
                  Eigen::Matrix<double, 6, 6>& Ke, Eigen::Matrix<double, 6, 6>& Me) {
  const int wb[4] = {0, 1, 3, 4};  // bending DOFs
  const int tb[2] = {2, 5};        // torsion DOFs
  Eigen::Matrix4d kb, mb;
  kb << 12, 6 * h, -12, 6 * h, 6 * h, 4 * h * h, -6 * h, 2 * h * h, -12, -6 * h, 12, -6 * h, 6 * h, 2 * h * h, -6 * h,
      4 * h * h;
  kb *= EI / (h * h * h);
  mb << 156, 22 * h, 54, -13 * h, 22 * h, 4 * h * h, 13 * h, -3 * h * h, 54, 13 * h, 156, -22 * h, -13 * h, -3 * h * h,
      -22 * h, 4 * h * h;
  mb *= m * h / 420.0;  // consistent mass of the Hermite cubic
  Ke.setZero();
  Me.setZero();
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      Ke(wb[a], wb[b]) = kb(a, b);
      Me(wb[a], wb[b]) = mb(a, b);
    }
  Ke(2, 2) = Ke(5, 5) = GJ / h;
  Ke(2, 5) = Ke(5, 2) = -GJ / h;
  if (mixed_torsion_mass) {  // (consistent + lumped) / 2
    Me(2, 2) = Me(5, 5) = 5.0 * Ia * h / 12.0;
    Me(2, 5) = Me(5, 2) = Ia * h / 12.0;
  } else {  // consistent mass of linear torsion
    Me(2, 2) = Me(5, 5) = Ia * h / 3.0;
    Me(2, 5) = Me(5, 2) = Ia * h / 6.0;
  }
  // Inertial coupling -S Int N_w^T N_theta ds: cubic x linear, exact with 3 Gauss points.
  const double gx[3] = {0.5 - 0.5 * std::sqrt(0.6), 0.5, 0.5 + 0.5 * std::sqrt(0.6)};
  const double gw[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  for (int g = 0; g < 3; ++g) {
    const double x = gx[g];
    const double Nw[4] = {1 - 3 * x * x + 2 * x * x * x, h * (x - 2 * x * x + x * x * x), 3 * x * x - 2 * x * x * x,
                          h * (-x * x + x * x * x)};
    const double Nt[2] = {1 - x, x};
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 2; ++b) {
        const double v = -S * Nw[a] * Nt[b] * gw[g] * h;
        Me(wb[a], tb[b]) += v;
        Me(tb[b], wb[a]) += v;
      }
  }
}

}  // namespace

LinearStructure build_beam(const BeamProperties& b) {
  if (b.elements < 1) throw std::invalid_argument("beam: at least one element");
  if (!(b.length > 0.0)) throw std::invalid_argument("beam: length must be positive");
  if (b.torsion_mass != "mixed" && b.torsion_mass != "consistent")
    throw std::invalid_argument("beam: torsion_mass must be 'mixed' or 'consistent'");
  if (std::abs(b.axis.z()) > 1e-12 * b.axis.norm() || b.axis.norm() == 0.0)
    throw std::invalid_argument("beam: the elastic axis must lie in the x-y plane (bending is along z)");
  const Eigen::Vector3d e = b.axis.normalized();
  const Eigen::Vector3d slope_axis = e.cross(Eigen::Vector3d::UnitZ());  // rotation vector of w' = 1
  const int n = b.elements;
  const int ndof = 3 * n;  // node 0 is clamped
  LinearStructure s;
  s.description = fmt::format("Bernoulli-Euler bending-torsion beam, {} elements, length {} m", n, b.length);
  s.M = Eigen::MatrixXd::Zero(ndof, ndof);
  s.K = Eigen::MatrixXd::Zero(ndof, ndof);
  const double h = b.length / n;
  for (int el = 0; el < n; ++el) {
    const double mid = (el + 0.5) * h;
    const double EI = b.EI.at(mid), GJ = b.GJ.at(mid), m = b.mass.at(mid), Ia = b.inertia.at(mid);
    const double S = m * b.offset.at(mid);
    if (!(EI > 0 && GJ > 0 && m > 0 && Ia > 0))
      throw std::invalid_argument(
          fmt::format("beam element {}: EI, GJ, mass and inertia must be positive (got {}, {}, {}, {})", el + 1, EI,
                      GJ, m, Ia));
    if (S * S >= m * Ia)
      throw std::invalid_argument(fmt::format(
          "beam element {}: offset {} m makes the section mass matrix singular (need x_alpha^2 < I_alpha/m)", el + 1,
          b.offset.at(mid)));
    Eigen::Matrix<double, 6, 6> Ke, Me;
    beam_element(h, EI, GJ, m, Ia, S, b.torsion_mass == "mixed", Ke, Me);
    for (int a = 0; a < 6; ++a)
      for (int c = 0; c < 6; ++c) {
        const int ga = 3 * (el + a / 3) + a % 3 - 3, gc = 3 * (el + c / 3) + c % 3 - 3;  // global, clamped shift
        if (ga < 0 || gc < 0) continue;
        s.K(ga, gc) += Ke(a, c);
        s.M(ga, gc) += Me(a, c);
      }
  }
  s.T = Eigen::MatrixXd::Zero(6 * (n + 1), ndof);
  for (int i = 0; i <= n; ++i) {
    s.point_ids.push_back(i + 1);
    s.points.push_back(b.root + e * (i * h));
    if (i == 0) continue;
    const int w = 3 * (i - 1), ws = w + 1, th = w + 2;
    s.T(6 * i + 2, w) = 1.0;
    for (int k = 0; k < 3; ++k) {
      s.T(6 * i + 3 + k, th) = e(k);
      s.T(6 * i + 3 + k, ws) = slope_axis(k);
    }
  }
  s.active_dofs = {0, 0, 1, static_cast<unsigned char>(e.x() != 0.0 || slope_axis.x() != 0.0),
                   static_cast<unsigned char>(e.y() != 0.0 || slope_axis.y() != 0.0), 0};
  s.tip_point = n;
  s.twist_axis = e;
  return s;
}

LinearStructure build_typical_section(const TypicalSection& t) {
  if (!(t.mass > 0 && t.inertia > 0 && t.k_h > 0 && t.k_alpha > 0))
    throw std::invalid_argument("typical section: mass, inertia, k_h and k_alpha must be positive");
  if (t.static_unbalance * t.static_unbalance >= t.mass * t.inertia)
    throw std::invalid_argument("typical section: static_unbalance^2 must be below mass * inertia");
  const Eigen::Vector3d e = t.axis.normalized();
  LinearStructure s;
  s.description = "pitch-plunge typical section";
  s.M.resize(2, 2);
  s.M << t.mass, -t.static_unbalance, -t.static_unbalance, t.inertia;
  s.K = Eigen::Vector2d(t.k_h, t.k_alpha).asDiagonal();
  s.T = Eigen::MatrixXd::Zero(6, 2);
  s.T(2, 0) = 1.0;
  for (int k = 0; k < 3; ++k) s.T(3 + k, 1) = e(k);
  s.point_ids = {1};
  s.points = {t.position};
  s.active_dofs = {0, 0, 1, static_cast<unsigned char>(e.x() != 0.0), static_cast<unsigned char>(e.y() != 0.0),
                   static_cast<unsigned char>(e.z() != 0.0)};
  s.tip_point = 0;
  s.twist_axis = e;
  return s;
}

}  // namespace partita::structure

#include "partita/interface/beam_transfer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace partita::interface {
namespace {

// x of a patch boundary column (i fixed) at planform y, along its polyline in j.
double edge_x(const Patch& p, int i, double y) {
  // Round-off can put the root or tip station a hair outside the edge's y range.
  const double ya = p.at(i, 0).y(), yb = p.at(i, p.nj - 1).y();
  const double tol = 1e-9 * std::max(std::abs(yb - ya), 1e-300);
  if (y < std::min(ya, yb) - tol || y > std::max(ya, yb) + tol)
    throw std::invalid_argument(fmt::format("patch '{}': no boundary point at y = {:.6g}", p.name, y));
  y = std::clamp(y, std::min(ya, yb), std::max(ya, yb));
  for (int j = 0; j + 1 < p.nj; ++j) {
    const double y0 = p.at(i, j).y(), y1 = p.at(i, j + 1).y();
    if ((y - y0) * (y - y1) <= 0 && y0 != y1) {
      const double f = (y - y0) / (y1 - y0);
      return p.at(i, j).x() + f * (p.at(i, j + 1).x() - p.at(i, j).x());
    }
  }
  throw std::invalid_argument(fmt::format("patch '{}': no boundary point at y = {:.6g}", p.name, y));
}

}  // namespace

BeamTransfer::BeamTransfer(const std::vector<Patch>& patches, const std::vector<Side>& sides, const BeamAxis& beam,
                           const QuadGrid& grid)
    : patches_(patches), beam_(beam), grid_(grid) {
  if (patches.size() != sides.size()) throw std::invalid_argument("beam transfer: one side per patch");
  if (beam.stations.size() < 2) throw std::invalid_argument("beam transfer: the beam needs at least two nodes");
  for (std::size_t k = 1; k < beam.stations.size(); ++k)
    if (!(beam.stations[k] > beam.stations[k - 1]))
      throw std::invalid_argument(fmt::format("beam transfer: structural nodes {} and {} coincide or are out of order "
                                              "along the elastic axis", k, k + 1));
  if (std::abs(beam.axis.z()) > 1e-12 * beam.axis.norm()) throw std::invalid_argument("beam transfer: axis must lie in x-y");
  if (grid.chordwise < 1 || grid.spanwise < 1) throw std::invalid_argument("beam transfer: QUAD4 grid needs elements");
  e_ = beam.axis.normalized();
  chord_ = e_.cross(Eigen::Vector3d::UnitZ());
  for (std::size_t pi = 0; pi < patches_.size(); ++pi) {
    const Patch& p = patches_[pi];
    const PlanformLocator locator(p);
    // Spanwise extent: the patch's root and tip rows (j = 0 and nj - 1), by mean y.
    double y_root = 0, y_tip = 0;
    for (int i = 0; i < p.ni; ++i) {
      y_root += p.at(i, 0).y() / p.ni;
      y_tip += p.at(i, p.nj - 1).y() / p.ni;
    }
    const int nc = grid.chordwise, ns = grid.spanwise;
    std::vector<CellLocation> nodes;
    nodes.reserve(static_cast<std::size_t>((nc + 1) * (ns + 1)));
    for (int b = 0; b <= ns; ++b) {
      const double y = y_root + (y_tip - y_root) * b / ns;
      const double x_a = edge_x(p, 0, y), x_b = edge_x(p, p.ni - 1, y);
      for (int a = 0; a <= nc; ++a) nodes.push_back(locator.locate(x_a + (x_b - x_a) * a / nc, y));
    }
    node_interp_.push_back(bilinear_matrix(p, nodes));
    // QUAD4 node positions on the actual surface (same weights on the coordinates).
    Eigen::MatrixXd xyz(p.ni * p.nj, 3);
    for (int k = 0; k < p.ni * p.nj; ++k) xyz.row(k) = p.points[static_cast<std::size_t>(k)].transpose();
    const Eigen::MatrixXd q = node_interp_.back() * xyz;
    const double sign = sides[pi] == Side::Upper ? 1.0 : -1.0;
    for (int b = 0; b < ns; ++b)
      for (int a = 0; a < nc; ++a) {
        Element el;
        el.patch = static_cast<int>(pi);
        el.node_rows[0] = b * (nc + 1) + a;
        el.node_rows[1] = b * (nc + 1) + a + 1;
        el.node_rows[2] = (b + 1) * (nc + 1) + a + 1;
        el.node_rows[3] = (b + 1) * (nc + 1) + a;
        Eigen::Vector3d c[4];
        for (int k = 0; k < 4; ++k) c[k] = q.row(el.node_rows[k]).transpose();
        el.area = 0.5 * (c[2] - c[0]).cross(c[3] - c[1]);
        if (el.area.z() * sign < 0) el.area = -el.area;  // outward: up on the upper surface
        el.centroid = 0.25 * (c[0] + c[1] + c[2] + c[3]);
        if (el.area.norm() == 0.0)
          throw std::invalid_argument(fmt::format("patch '{}': QUAD4 element ({}, {}) has no area", p.name, a, b));
        elements_.push_back(el);
      }
  }
}

// Beam element holding the spanwise coordinate s and the local coordinate xi in it. Points
// of a swept or tapered surface can project before the root or beyond the tip node; they
// belong to the first or last element with xi outside [0, 1], i.e. the element's shape
// functions extended, so that linear fields stay exact on both transfers.
int BeamTransfer::element_of(double s, double& xi) const {
  const auto& st = beam_.stations;
  int k = static_cast<int>(std::upper_bound(st.begin(), st.end(), s) - st.begin()) - 1;
  k = std::clamp(k, 0, static_cast<int>(st.size()) - 2);
  xi = (s - st[static_cast<std::size_t>(k)]) / (st[static_cast<std::size_t>(k) + 1] - st[static_cast<std::size_t>(k)]);
  return k;
}

Eigen::VectorXd BeamTransfer::loads(const std::vector<Eigen::VectorXd>& pressures) const {
  if (pressures.size() != patches_.size()) throw std::invalid_argument("beam transfer: one pressure field per patch");
  std::vector<Eigen::VectorXd> at_nodes;
  for (std::size_t p = 0; p < patches_.size(); ++p) {
    if (pressures[p].size() != patches_[p].ni * patches_[p].nj)
      throw std::invalid_argument(fmt::format("patch '{}': {} pressures for {} points", patches_[p].name,
                                              pressures[p].size(), patches_[p].ni * patches_[p].nj));
    at_nodes.push_back(node_interp_[p] * pressures[p]);
  }
  Eigen::VectorXd out = Eigen::VectorXd::Zero(6 * nodes());
  for (const auto& el : elements_) {
    const auto& pn = at_nodes[static_cast<std::size_t>(el.patch)];
    const double p = 0.25 * (pn(el.node_rows[0]) + pn(el.node_rows[1]) + pn(el.node_rows[2]) + pn(el.node_rows[3]));
    const Eigen::Vector3d F = -(p - grid_.free_stream_pressure) * grid_.pressure_scale * el.area;
    const double s = (el.centroid - beam_.root).dot(e_);
    double xi;
    const int k = element_of(s, xi);
    const double L = beam_.stations[static_cast<std::size_t>(k) + 1] - beam_.stations[static_cast<std::size_t>(k)];
    const Eigen::Vector3d arm = el.centroid - (beam_.root + s * e_);
    const double torque = arm.cross(F).dot(e_);
    // Hermite cubics at xi (bending), linear (twist, in-plane force).
    const double N1 = 1 - 3 * xi * xi + 2 * xi * xi * xi, N2 = L * (xi - 2 * xi * xi + xi * xi * xi);
    const double N3 = 3 * xi * xi - 2 * xi * xi * xi, N4 = L * (-xi * xi + xi * xi * xi);
    const Eigen::Vector3d inplane(F.x(), F.y(), 0.0);
    const int a = 6 * k, b = 6 * (k + 1);
    out.segment<3>(a) += (1 - xi) * inplane;
    out.segment<3>(b) += xi * inplane;
    out(a + 2) += N1 * F.z();
    out(b + 2) += N3 * F.z();
    // Slope loads are moments about e x z (the rotation axis of w'), torques about e.
    out.segment<3>(a + 3) += N2 * F.z() * chord_ + (1 - xi) * torque * e_;
    out.segment<3>(b + 3) += N4 * F.z() * chord_ + xi * torque * e_;
  }
  return out;
}

std::vector<Eigen::VectorXd> BeamTransfer::displacements(const Eigen::VectorXd& u) const {
  if (u.size() != 6 * nodes())
    throw std::invalid_argument(fmt::format("beam transfer: {} displacement values for {} structural nodes", u.size(), nodes()));
  std::vector<Eigen::VectorXd> out;
  for (const auto& p : patches_) {
    Eigen::VectorXd d(3 * p.ni * p.nj);
    for (int k = 0; k < p.ni * p.nj; ++k) {
      const Eigen::Vector3d& P = p.points[static_cast<std::size_t>(k)];
      const double s = (P - beam_.root).dot(e_);
      double xi;
      const int n = element_of(s, xi);
      const double w = (1 - xi) * u(6 * n + 2) + xi * u(6 * (n + 1) + 2);
      const double th = (1 - xi) * u.segment<3>(6 * n + 3).dot(e_) + xi * u.segment<3>(6 * (n + 1) + 3).dot(e_);
      const Eigen::Vector3d rel = P - (beam_.root + s * e_);
      const double x0 = rel.dot(chord_), z0 = rel.z();
      const double x1 = x0 * std::cos(th) + z0 * std::sin(th), z1 = z0 * std::cos(th) - x0 * std::sin(th) + w;
      d.segment<3>(3 * k) = (x1 - x0) * chord_ + (z1 - z0) * Eigen::Vector3d::UnitZ();
    }
    out.push_back(d);
  }
  return out;
}

BeamTransfer::Resultant BeamTransfer::aero_resultant(const std::vector<Eigen::VectorXd>& pressures) const {
  Resultant r;
  std::vector<Eigen::VectorXd> at_nodes;
  for (std::size_t p = 0; p < patches_.size(); ++p) at_nodes.push_back(node_interp_[p] * pressures[p]);
  for (const auto& el : elements_) {
    const auto& pn = at_nodes[static_cast<std::size_t>(el.patch)];
    const double p = 0.25 * (pn(el.node_rows[0]) + pn(el.node_rows[1]) + pn(el.node_rows[2]) + pn(el.node_rows[3]));
    const Eigen::Vector3d F = -(p - grid_.free_stream_pressure) * grid_.pressure_scale * el.area;
    const double s = (el.centroid - beam_.root).dot(e_);
    r.force += F;
    r.torque += (el.centroid - (beam_.root + s * e_)).cross(F).dot(e_);
    r.bending_moment += s * F.z();
  }
  return r;
}

BeamTransfer::Resultant BeamTransfer::structural_resultant(const Eigen::VectorXd& f) const {
  Resultant r;
  for (int k = 0; k < nodes(); ++k) {
    r.force += f.segment<3>(6 * k);
    r.torque += f.segment<3>(6 * k + 3).dot(e_);
    r.bending_moment += beam_.stations[static_cast<std::size_t>(k)] * f(6 * k + 2) + f.segment<3>(6 * k + 3).dot(chord_);
  }
  return r;
}

}  // namespace partita::interface

#include "partita/structure/modal.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace partita::structure {

Eigen::VectorXd Damping::ratios(const Eigen::VectorXd& omega) const {
  Eigen::VectorXd z(omega.size());
  if (modal_ratios.size() > 1 && modal_ratios.size() != static_cast<std::size_t>(omega.size()))
    throw std::invalid_argument(fmt::format("damping: {} modal ratios given for {} modes (give one, or one per mode)",
                                            modal_ratios.size(), omega.size()));
  for (Eigen::Index i = 0; i < omega.size(); ++i) {
    double modal = 0.0;
    if (modal_ratios.size() == 1) modal = modal_ratios[0];
    else if (!modal_ratios.empty()) {
      if (static_cast<std::size_t>(i) >= modal_ratios.size())
        throw std::invalid_argument(fmt::format("damping: {} modal ratios given for {} modes", modal_ratios.size(),
                                                omega.size()));
      modal = modal_ratios[static_cast<std::size_t>(i)];
    }
    z(i) = modal + rayleigh_mass / (2.0 * omega(i)) + rayleigh_stiffness * omega(i) / 2.0;
  }
  return z;
}

ModalModel modal_analysis(const LinearStructure& s, int modes, const Damping& damping) {
  if (modes < 1 || modes > s.dofs())
    throw std::invalid_argument(fmt::format("modal analysis: {} modes requested, the model has {} DOFs", modes, s.dofs()));
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(s.K, s.M, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (eig.info() != Eigen::Success)
    throw std::runtime_error("modal analysis failed: the mass matrix is not positive definite");
  ModalModel m;
  m.description = s.description;
  const Eigen::VectorXd w2 = eig.eigenvalues().head(modes);
  if (w2.minCoeff() <= 0.0) throw std::runtime_error("modal analysis: a mode has zero or negative stiffness");
  m.omega = w2.cwiseSqrt();
  m.dof_shapes = eig.eigenvectors().leftCols(modes);  // Eigen normalizes to Phi^T M Phi = I
  // Sign convention: the largest tip entry of each shape positive, for readable files.
  for (int i = 0; i < modes; ++i) {
    const Eigen::VectorXd tip = s.T.middleRows(6 * s.tip_point, 6) * m.dof_shapes.col(i);
    Eigen::Index k;
    tip.cwiseAbs().maxCoeff(&k);
    if (tip(k) < 0) m.dof_shapes.col(i) *= -1.0;
  }
  m.generalized_mass = Eigen::VectorXd::Ones(modes);
  m.zeta = damping.ratios(m.omega);
  m.shapes = s.T * m.dof_shapes;
  m.point_ids = s.point_ids;
  m.points = s.points;
  m.active_dofs = s.active_dofs;
  m.tip_point = s.tip_point;
  m.twist_axis = s.twist_axis;
  return m;
}

void write_modal_file(const ModalModel& m, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << "# Partita modal model, version 1 (docs/structure.md)\n";
  f << "# " << m.description << "\n";
  f << fmt::format("points {}\n# id x y z\n", m.points.size());
  for (std::size_t p = 0; p < m.points.size(); ++p)
    f << fmt::format("{} {:.17g} {:.17g} {:.17g}\n", m.point_ids[p], m.points[p].x(), m.points[p].y(),
                     m.points[p].z());
  f << fmt::format("tip {} axis {:.17g} {:.17g} {:.17g}\n", m.point_ids[static_cast<std::size_t>(m.tip_point)],
                   m.twist_axis.x(), m.twist_axis.y(), m.twist_axis.z());
  f << fmt::format("modes {}\n", m.modes());
  for (int i = 0; i < m.modes(); ++i) {
    f << fmt::format("mode {} frequency_hz {:.17g} generalized_mass {:.17g} damping {:.17g}\n", i + 1,
                     m.omega(i) / (2.0 * M_PI), m.generalized_mass(i), m.zeta(i));
    f << "# id ux uy uz rx ry rz\n";
    for (std::size_t p = 0; p < m.points.size(); ++p) {
      f << m.point_ids[p];
      for (int k = 0; k < 6; ++k) f << fmt::format(" {:.17g}", m.shapes(static_cast<Eigen::Index>(6 * p) + k, i));
      f << "\n";
    }
  }
}

namespace {
// Reads non-comment lines, keeping line numbers for messages.
struct LineReader {
  std::ifstream in;
  std::string path;
  int line = 0;
  std::istringstream next(const std::string& what) {
    std::string text;
    while (std::getline(in, text)) {
      ++line;
      const auto first = text.find_first_not_of(" \t\r");
      if (first == std::string::npos || text[first] == '#') continue;
      return std::istringstream(text);
    }
    throw std::runtime_error(fmt::format("{}: ended early, expected {}", path, what));
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error(fmt::format("{}:{}: {}", path, line, problem));
  }
};
}  // namespace

ModalModel read_modal_file(const std::string& path, const Damping& damping_override, bool override_damping) {
  LineReader r{std::ifstream(path), path};
  if (!r.in) throw std::runtime_error(fmt::format("{}: cannot open modal file", path));
  ModalModel m;
  m.description = "modal model from " + path;
  std::string key;
  std::size_t count = 0;
  auto s = r.next("'points N'");
  if (!(s >> key >> count) || key != "points" || count == 0) r.fail("expected 'points N' with N > 0");
  for (std::size_t p = 0; p < count; ++p) {
    auto l = r.next("a point line 'id x y z'");
    long id;
    Eigen::Vector3d x;
    if (!(l >> id >> x.x() >> x.y() >> x.z())) r.fail("expected a point line 'id x y z'");
    for (long other : m.point_ids)
      if (other == id) r.fail(fmt::format("point id {} appears twice", id));
    m.point_ids.push_back(id);
    m.points.push_back(x);
  }
  s = r.next("'tip ID axis ex ey ez'");
  long tip;
  std::string axis_key;
  if (!(s >> key >> tip >> axis_key >> m.twist_axis.x() >> m.twist_axis.y() >> m.twist_axis.z()) || key != "tip" ||
      axis_key != "axis" || m.twist_axis.norm() == 0.0)
    r.fail("expected 'tip ID axis ex ey ez'");
  m.twist_axis.normalize();
  m.tip_point = -1;
  for (std::size_t p = 0; p < m.point_ids.size(); ++p)
    if (m.point_ids[p] == tip) m.tip_point = static_cast<int>(p);
  if (m.tip_point < 0) r.fail(fmt::format("tip point {} is not among the points", tip));
  std::size_t modes = 0;
  s = r.next("'modes N'");
  if (!(s >> key >> modes) || key != "modes" || modes == 0) r.fail("expected 'modes N' with N > 0");
  m.omega.resize(static_cast<Eigen::Index>(modes));
  m.generalized_mass.resize(static_cast<Eigen::Index>(modes));
  m.zeta.resize(static_cast<Eigen::Index>(modes));
  m.shapes = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(6 * count), static_cast<Eigen::Index>(modes));
  for (std::size_t i = 0; i < modes; ++i) {
    auto h = r.next("a mode header");
    std::size_t number;
    std::string kf, km, kd;
    double f, mu, zeta;
    if (!(h >> key >> number >> kf >> f >> km >> mu >> kd >> zeta) || key != "mode" || kf != "frequency_hz" ||
        km != "generalized_mass" || kd != "damping")
      r.fail("expected 'mode N frequency_hz F generalized_mass MU damping ZETA'");
    if (number != i + 1) r.fail(fmt::format("mode {} where mode {} was expected", number, i + 1));
    if (!(f > 0.0) || !(mu > 0.0) || zeta < 0.0)
      r.fail("frequency and generalized mass must be positive, damping not negative");
    const auto ei = static_cast<Eigen::Index>(i);
    m.omega(ei) = 2.0 * M_PI * f;
    m.generalized_mass(ei) = mu;
    m.zeta(ei) = zeta;
    for (std::size_t p = 0; p < count; ++p) {
      auto l = r.next("a shape line 'id ux uy uz rx ry rz'");
      long id;
      if (!(l >> id) || id != m.point_ids[p])
        r.fail(fmt::format("mode {}: expected the shape of point {} here", i + 1, m.point_ids[p]));
      for (int k = 0; k < 6; ++k) {
        double v;
        if (!(l >> v) || !std::isfinite(v)) r.fail(fmt::format("mode {} point {}: six finite values expected", i + 1, id));
        m.shapes(static_cast<Eigen::Index>(6 * p) + k, ei) = v;
      }
    }
  }
  for (int k = 0; k < 6; ++k) {
    bool any = false;
    for (Eigen::Index row = k; row < m.shapes.rows(); row += 6) any = any || (m.shapes.row(row).cwiseAbs().maxCoeff() > 0);
    m.active_dofs[static_cast<std::size_t>(k)] = any ? 1 : 0;
  }
  if (override_damping) m.zeta = damping_override.ratios(m.omega);
  return m;
}

void write_modes_vtk(const ModalModel& m, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  const std::size_t n = m.points.size();
  f << "# vtk DataFile Version 3.0\nPartita mode shapes: " << m.description << "\nASCII\nDATASET POLYDATA\n";
  f << "POINTS " << n << " double\n";
  for (const auto& p : m.points) f << fmt::format("{:.17g} {:.17g} {:.17g}\n", p.x(), p.y(), p.z());
  f << "LINES 1 " << n + 1 << "\n" << n;
  for (std::size_t i = 0; i < n; ++i) f << " " << i;
  f << "\nPOINT_DATA " << n << "\n";
  for (int i = 0; i < m.modes(); ++i) {
    f << fmt::format("VECTORS mode_{}_{:.4f}Hz_translation double\n", i + 1, m.omega(i) / (2 * M_PI));
    for (std::size_t p = 0; p < n; ++p)
      f << fmt::format("{:.17g} {:.17g} {:.17g}\n", m.shapes(static_cast<Eigen::Index>(6 * p), i),
                       m.shapes(static_cast<Eigen::Index>(6 * p) + 1, i), m.shapes(static_cast<Eigen::Index>(6 * p) + 2, i));
    f << fmt::format("VECTORS mode_{}_rotation double\n", i + 1);
    for (std::size_t p = 0; p < n; ++p)
      f << fmt::format("{:.17g} {:.17g} {:.17g}\n", m.shapes(static_cast<Eigen::Index>(6 * p) + 3, i),
                       m.shapes(static_cast<Eigen::Index>(6 * p) + 4, i), m.shapes(static_cast<Eigen::Index>(6 * p) + 5, i));
  }
}

Eigen::VectorXd ModalIntegrator::modal_load(const Eigen::VectorXd& F) const {
  return (model_.shapes.transpose() * F).cwiseQuotient(model_.generalized_mass);
}

void ModalIntegrator::initialize(const Eigen::VectorXd& z0, const Eigen::VectorXd& zd0, const Eigen::VectorXd& f0) {
  const auto& w = model_.omega;
  z_ = z0;
  zd_ = zd0;
  load_ = f0;
  // z'' from the equation of motion at t0.
  zdd_ = f0 - 2.0 * model_.zeta.cwiseProduct(w).cwiseProduct(zd_) - w.cwiseProduct(w).cwiseProduct(z_);
}

void ModalIntegrator::step(const Eigen::VectorXd& f, double dt) {
  // Newmark (METHOD.md section 6): solve the equation of motion at n+1 for z''_{n+1}.
  const double a = p_.alpha, d = p_.delta;
  for (Eigen::Index i = 0; i < z_.size(); ++i) {
    const double w = model_.omega(i), c = 2.0 * model_.zeta(i) * w, k = w * w;
    const double lhs = 1.0 + d * dt * c + a * dt * dt * k;
    const double rhs = f(i) - c * (zd_(i) + (1.0 - d) * dt * zdd_(i)) -
                       k * (z_(i) + dt * zd_(i) + (0.5 - a) * dt * dt * zdd_(i));
    const double zdd_new = rhs / lhs;
    z_(i) += dt * zd_(i) + dt * dt * ((0.5 - a) * zdd_(i) + a * zdd_new);
    zd_(i) += dt * ((1.0 - d) * zdd_(i) + d * zdd_new);
    zdd_(i) = zdd_new;
  }
  load_ = f;
}

std::vector<double> ModalIntegrator::state() const {
  std::vector<double> s;
  for (const auto* v : {&z_, &zd_, &zdd_, &load_}) s.insert(s.end(), v->data(), v->data() + v->size());
  return s;
}

void ModalIntegrator::set_state(const std::vector<double>& s) {
  const auto n = model_.omega.size();
  if (s.size() != static_cast<std::size_t>(4 * n)) throw std::runtime_error("modal integrator: state of the wrong size");
  Eigen::VectorXd* v[4] = {&z_, &zd_, &zdd_, &load_};
  for (int j = 0; j < 4; ++j) *v[j] = Eigen::Map<const Eigen::VectorXd>(s.data() + j * n, n);
}

}  // namespace partita::structure

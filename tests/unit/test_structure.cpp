// The structure library against exact solutions (seed chapter 3 and 4, METHOD.md section 6).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "partita/structure/direct.hpp"
#include "partita/structure/linear_structure.hpp"
#include "partita/structure/modal.hpp"

namespace partita::structure {
namespace {

constexpr double kL = 2.0, kEI = 3.0, kGJ = 5.0, kM = 1.5, kIa = 0.02;

BeamProperties uniform_beam(int elements, double offset = 0.0, const std::string& torsion_mass = "mixed") {
  BeamProperties b;
  b.torsion_mass = torsion_mass;
  b.length = kL;
  b.elements = elements;
  b.EI = {{0.0}, {kEI}};
  b.GJ = {{0.0}, {kGJ}};
  b.mass = {{0.0}, {kM}};
  b.inertia = {{0.0}, {kIa}};
  b.offset = {{0.0}, {offset}};
  return b;
}

// Splits uncoupled modes into bending and torsion frequencies by their shapes.
void split_modes(const LinearStructure& s, const ModalModel& m, std::vector<double>& bending,
                 std::vector<double>& torsion) {
  for (int i = 0; i < m.modes(); ++i) {
    double w = 0, t = 0;
    for (int d = 0; d < s.dofs(); d += 3) {
      w += std::abs(m.dof_shapes(d, i));
      t += std::abs(m.dof_shapes(d + 2, i));
    }
    (w > t ? bending : torsion).push_back(m.omega(i));
  }
}

const double kBetaL[3] = {1.87510407, 4.69409113, 7.85475744};
double exact_bending(int n) { return kBetaL[n] * kBetaL[n] * std::sqrt(kEI / (kM * std::pow(kL, 4))); }
double exact_torsion(int n) { return (2 * n + 1) * M_PI / (2 * kL) * std::sqrt(kGJ / kIa); }

TEST(Beam, UniformCantileverFrequenciesWithTenElements) {
  const LinearStructure s = build_beam(uniform_beam(10));
  const ModalModel m = modal_analysis(s, s.dofs(), {});
  std::vector<double> bending, torsion;
  split_modes(s, m, bending, torsion);
  ASSERT_GE(bending.size(), 3u);
  ASSERT_GE(torsion.size(), 3u);
  for (int n = 0; n < 3; ++n) {
    EXPECT_NEAR(bending[n] / exact_bending(n), 1.0, 0.005) << "bending mode " << n + 1;
    EXPECT_NEAR(torsion[n] / exact_torsion(n), 1.0, 0.005) << "torsion mode " << n + 1;
  }
  // The orthonormality the modal equations rely on.
  EXPECT_LT((m.dof_shapes.transpose() * s.M * m.dof_shapes - Eigen::MatrixXd::Identity(m.modes(), m.modes()))
                .cwiseAbs()
                .maxCoeff(),
            1e-10);
}

TEST(Beam, FrequencyErrorConvergesAtTheElementsOrder) {
  // Hermite cubics: eigenvalue error O(h^4). Linear torsion: O(h^2) with the consistent
  // mass, O(h^4) with the mixed one.
  double previous_b = 0, previous_t = 0, previous_c = 0;
  for (int n : {4, 8, 16}) {
    const LinearStructure s = build_beam(uniform_beam(n)), c = build_beam(uniform_beam(n, 0.0, "consistent"));
    const ModalModel m = modal_analysis(s, s.dofs(), {}), mc = modal_analysis(c, c.dofs(), {});
    std::vector<double> bending, torsion, bending_c, torsion_c;
    split_modes(s, m, bending, torsion);
    split_modes(c, mc, bending_c, torsion_c);
    const double eb = bending[1] / exact_bending(1) - 1.0, et = std::abs(torsion[1] / exact_torsion(1) - 1.0);
    const double ec = torsion_c[1] / exact_torsion(1) - 1.0;
    EXPECT_GT(ec, 0.0) << "the consistent mass gives upper bounds";
    if (previous_b != 0.0) {
      EXPECT_NEAR(std::log2(previous_b / eb), 4.0, 0.3) << n << " elements";
      EXPECT_NEAR(std::log2(previous_t / et), 4.0, 0.3) << n << " elements";
      EXPECT_NEAR(std::log2(previous_c / ec), 2.0, 0.1) << n << " elements";
    }
    previous_b = eb;
    previous_t = et;
    previous_c = ec;
  }
}

TEST(Beam, StaticTipDeflectionIsExact) {
  const double P = 7.0;
  for (int n : {1, 3, 10}) {
    const LinearStructure s = build_beam(uniform_beam(n));
    Eigen::VectorXd F = Eigen::VectorXd::Zero(6 * s.point_count());
    F(6 * s.tip_point + 2) = P;
    const Eigen::VectorXd q = s.K.ldlt().solve(s.T.transpose() * F);
    const Eigen::VectorXd u = s.T * q;
    EXPECT_NEAR(u(6 * s.tip_point + 2) / (P * std::pow(kL, 3) / (3 * kEI)), 1.0, 1e-10) << n << " elements";
  }
}

TEST(Beam, SweptAxisTwistAndSlopeRotateAboutTheRightAxes) {
  BeamProperties b = uniform_beam(4);
  b.axis = Eigen::Vector3d(1, 1, 0);  // 45 degrees of sweep
  const LinearStructure s = build_beam(b);
  const Eigen::Vector3d e = Eigen::Vector3d(1, 1, 0).normalized();
  EXPECT_NEAR((s.points.back() - e * kL).norm(), 0.0, 1e-14);
  // Unit twist at the tip node: rotation vector along e; unit slope: along e x z.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(s.dofs());
  q(s.dofs() - 1) = 1.0;
  EXPECT_NEAR(((s.T * q).segment<3>(6 * s.tip_point + 3) - e).norm(), 0.0, 1e-14);
  q.setZero();
  q(s.dofs() - 2) = 1.0;
  EXPECT_NEAR(((s.T * q).segment<3>(6 * s.tip_point + 3) - e.cross(Eigen::Vector3d::UnitZ())).norm(), 0.0, 1e-14);
}

TEST(Beam, InertialCouplingLowersTheCoupledFrequenciesAsInTheTypicalSection) {
  // Rigid-section check: with x_alpha != 0 the mass matrix couples w and theta; the
  // section's mass matrix integrates to [[m L, -S L], [-S L, I L]] for rigid motion.
  const LinearStructure s = build_beam(uniform_beam(6, 0.05));
  // Kinetic energy of a uniform velocity w' = 1 and theta' = 1 (not admissible at the
  // clamp, but the quadratic form is exact on the interior nodes' shape functions):
  Eigen::VectorXd wv = Eigen::VectorXd::Zero(s.dofs()), tv = Eigen::VectorXd::Zero(s.dofs());
  for (int d = 0; d < s.dofs(); d += 3) {
    wv(d) = 1.0;
    tv(d + 2) = 1.0;
  }
  const double coupling = wv.dot(s.M * tv);
  EXPECT_LT(coupling, 0.0);  // -S Int N_w N_theta
  const LinearStructure plain = build_beam(uniform_beam(6, 0.0));
  EXPECT_NEAR(wv.dot(plain.M * tv), 0.0, 1e-15);
  const ModalModel a = modal_analysis(s, 4, {}), b = modal_analysis(plain, 4, {});
  EXPECT_LT(a.omega(0), b.omega(0));  // coupling lowers the fundamental
}

TEST(TypicalSection, FrequenciesSolveTheTwoByTwoProblem) {
  TypicalSection t{2.0, 0.3, 0.5, 800.0, 300.0};
  const LinearStructure s = build_typical_section(t);
  const ModalModel m = modal_analysis(s, 2, {});
  // det(K - w^2 M) = 0: (kh - w2 m)(ka - w2 I) - w2^2 S^2 = 0.
  const double A = t.mass * t.inertia - t.static_unbalance * t.static_unbalance;
  const double B = -(t.k_h * t.inertia + t.k_alpha * t.mass), C = t.k_h * t.k_alpha;
  const double w2a = (-B - std::sqrt(B * B - 4 * A * C)) / (2 * A), w2b = (-B + std::sqrt(B * B - 4 * A * C)) / (2 * A);
  EXPECT_NEAR(m.omega(0), std::sqrt(w2a), 1e-10);
  EXPECT_NEAR(m.omega(1), std::sqrt(w2b), 1e-10);
}

// One retained mode under a suddenly applied tip load.
struct StepLoad {
  LinearStructure s = build_beam(uniform_beam(10));
  Eigen::VectorXd F = Eigen::VectorXd::Zero(6 * 11);
  StepLoad() { F(6 * 10 + 2) = 2.0; }
};

TEST(ModalNewmark, SuddenLoadOscillatesBetweenZeroAndTwiceTheStaticDeflection) {
  StepLoad c;
  const ModalModel m = modal_analysis(c.s, 1, {});
  const double T = 2 * M_PI / m.omega(0), dt = T / 100;
  ModalIntegrator integ(m, {});
  integ.initialize(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), integ.modal_load(Eigen::VectorXd::Zero(c.F.size())));
  const double f = integ.modal_load(c.F)(0);
  const double x_static = m.shapes(6 * 10 + 2, 0) * f / (m.omega(0) * m.omega(0));
  double lo_first = 1e9, hi_first = -1e9, lo_last = 1e9, hi_last = -1e9;
  const int steps = 5000;
  for (int i = 1; i <= steps; ++i) {
    integ.step(integ.modal_load(c.F), dt);
    const double x = integ.point_displacements()(6 * 10 + 2);
    if (i <= 100) lo_first = std::min(lo_first, x), hi_first = std::max(hi_first, x);
    if (i > steps - 100) lo_last = std::min(lo_last, x), hi_last = std::max(hi_last, x);
  }
  EXPECT_NEAR(hi_first / (2 * x_static), 1.0, 1e-3);
  EXPECT_NEAR(lo_first / x_static, 0.0, 1e-3);
  EXPECT_NEAR(hi_last, hi_first, 1e-3 * x_static);  // no decay after 50 periods
  EXPECT_NEAR(lo_last, lo_first, 1e-3 * x_static);

  Damping d;
  d.modal_ratios = {0.05};
  const ModalModel md = modal_analysis(c.s, 1, d);
  ModalIntegrator damped(md, {});
  damped.initialize(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), damped.modal_load(c.F));
  for (int i = 0; i < steps; ++i) damped.step(damped.modal_load(c.F), dt);
  EXPECT_NEAR(damped.point_displacements()(6 * 10 + 2) / x_static, 1.0, 1e-6);
}

TEST(ModalNewmark, PeriodElongationMatchesAverageAccelerationTheory) {
  // Average acceleration: no amplitude decay; the discrete frequency obeys
  // tan(w_h dt / 2) = w dt / 2, so the period grows for dt/T > 0.01.
  StepLoad c;
  const ModalModel m = modal_analysis(c.s, 1, {});
  const double w = m.omega(0), T = 2 * M_PI / w;
  for (double ratio : {0.05, 0.1}) {
    const double dt = ratio * T;
    ModalIntegrator integ(m, {});
    Eigen::VectorXd z0(1);
    z0 << 1.0;
    integ.initialize(z0, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
    std::vector<double> crossings;
    double previous = 1.0, energy_drift = 0.0;
    const double e0 = 0.5 * w * w;  // 1/2 z'^2 + 1/2 w^2 z^2 at z = 1, z' = 0
    for (int i = 1; i <= 4000; ++i) {
      integ.step(Eigen::VectorXd::Zero(1), dt);
      const double x = integ.z()(0);
      const double e = 0.5 * integ.zd()(0) * integ.zd()(0) + 0.5 * w * w * x * x;
      energy_drift = std::max(energy_drift, std::abs(e / e0 - 1.0));
      if (previous > 0 && x <= 0) crossings.push_back((i - 1 + previous / (previous - x)) * dt);
      previous = x;
    }
    const double measured = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
    const double theory = 2 * M_PI / ((2 / dt) * std::atan(w * dt / 2));
    EXPECT_NEAR(measured / theory, 1.0, 2e-3) << "dt/T = " << ratio;
    EXPECT_GT(measured / T, 1.0 + 0.3 * (theory / T - 1.0)) << "the elongation is really there";
    EXPECT_LT(energy_drift, 1e-12) << "no amplitude decay";
  }
}

TEST(ModalNewmark, UndampedFreeVibrationConservesEnergy) {
  const LinearStructure s = build_beam(uniform_beam(10));
  const ModalModel m = modal_analysis(s, s.dofs(), {});
  ModalIntegrator integ(m, {});
  Eigen::VectorXd z0 = Eigen::VectorXd::LinSpaced(m.modes(), 1.0, 0.1), zd0 = Eigen::VectorXd::Constant(m.modes(), 0.5);
  integ.initialize(z0, zd0, Eigen::VectorXd::Zero(m.modes()));
  auto energy = [&] {
    const Eigen::VectorXd q = m.dof_shapes * integ.z(), v = m.dof_shapes * integ.zd();
    return 0.5 * v.dot(s.M * v) + 0.5 * q.dot(s.K * q);
  };
  const double e0 = energy();
  for (int i = 0; i < 10000; ++i) integ.step(Eigen::VectorXd::Zero(m.modes()), 1e-3);
  EXPECT_NEAR(energy() / e0, 1.0, 1e-10);
}

TEST(DirectIntegrator, AgreesWithTheModalSolutionOfTheLoadedBeam) {
  // All modes retained: both integrate the same system; compare with the exact modal
  // response to a step load, z_i = f_i / w_i^2 (1 - cos w_i t).
  const LinearStructure s = build_beam(uniform_beam(5));
  const ModalModel m = modal_analysis(s, s.dofs(), {});
  Eigen::VectorXd F = Eigen::VectorXd::Zero(6 * s.point_count());
  F(6 * s.tip_point + 2) = 1.0;
  F(6 * s.tip_point + 4) = 0.3;  // a twisting moment too
  const double T1 = 2 * M_PI / m.omega(0), dt = T1 / 400;
  DirectIntegrator direct(s, {});
  direct.initialize(Eigen::VectorXd::Zero(s.dofs()), Eigen::VectorXd::Zero(s.dofs()), F, 0.0);
  ModalIntegrator modal(m, {});
  const Eigen::VectorXd f = modal.modal_load(F);
  modal.initialize(Eigen::VectorXd::Zero(m.modes()), Eigen::VectorXd::Zero(m.modes()), f);
  const int tip = 6 * s.tip_point + 2;
  const double x_static = (s.T * s.K.ldlt().solve(s.T.transpose() * F))(tip);
  double err_direct = 0, err_modal = 0, diff = 0, newmark_bound = 0;
  for (int i = 1; i <= 400; ++i) {
    direct.step(F, dt);
    modal.step(f, dt);
    const double t = i * dt;
    Eigen::VectorXd z(m.modes());
    for (int k = 0; k < m.modes(); ++k) z(k) = f(k) / (m.omega(k) * m.omega(k)) * (1 - std::cos(m.omega(k) * t));
    const double exact = (m.shapes * z)(tip);
    // Newmark's phase error per mode, |cos(w_h t) - cos(w t)| <= |w_h - w| t, with
    // tan(w_h dt / 2) = w dt / 2 (average acceleration).
    double bound = 0;
    for (int k = 0; k < m.modes(); ++k) {
      const double wh = 2 / dt * std::atan(m.omega(k) * dt / 2);
      bound += std::abs(m.shapes(tip, k) * f(k)) / (m.omega(k) * m.omega(k)) * std::min(2.0, std::abs(wh - m.omega(k)) * t);
    }
    newmark_bound = std::max(newmark_bound, bound);
    err_direct = std::max(err_direct, std::abs(direct.point_displacements()(tip) - exact));
    err_modal = std::max(err_modal, std::abs(modal.point_displacements()(tip) - exact));
    diff = std::max(diff, std::abs(direct.point_displacements()(tip) - modal.point_displacements()(tip)));
  }
  std::printf("step load, 5 elements, all %d modes: |direct - exact| %.2e, |Newmark - exact| %.2e (bound %.2e),"
              " |direct - Newmark| %.2e, static tip %.3e\n", m.modes(), err_direct, err_modal, newmark_bound, diff,
              x_static);
  EXPECT_LT(err_direct, 1e-6 * x_static);
  EXPECT_LT(err_modal, newmark_bound);
  EXPECT_LT(diff, newmark_bound + 1e-6 * x_static);
}

TEST(ModalFile, ReproducesTheBeamFromItsOwnModes) {
  const LinearStructure s = build_beam(uniform_beam(8, 0.03));
  Damping d;
  d.modal_ratios = {0.02};
  const ModalModel m = modal_analysis(s, 6, d);
  const std::string path = (std::filesystem::temp_directory_path() / "partita_modes_test.txt").string();
  write_modal_file(m, path);
  const ModalModel r = read_modal_file(path, {}, false);
  ASSERT_EQ(r.modes(), 6);
  EXPECT_LT((r.omega - m.omega).cwiseAbs().maxCoeff(), 1e-12 * m.omega.maxCoeff());
  EXPECT_EQ(r.zeta, m.zeta);
  EXPECT_EQ(r.shapes, m.shapes);
  Eigen::VectorXd F = Eigen::VectorXd::Random(6 * s.point_count());
  ModalIntegrator a(m, {}), b(r, {});
  a.initialize(Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6), a.modal_load(F));
  b.initialize(Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6), b.modal_load(F));
  for (int i = 0; i < 500; ++i) {
    a.step(a.modal_load(F), 1e-3);
    b.step(b.modal_load(F), 1e-3);
  }
  EXPECT_LT((a.point_displacements() - b.point_displacements()).cwiseAbs().maxCoeff(),
            1e-12 * a.point_displacements().cwiseAbs().maxCoeff());
}

TEST(ModalFile, ErrorsNameTheFileAndLine) {
  const std::string path = (std::filesystem::temp_directory_path() / "partita_modes_bad.txt").string();
  {
    std::ofstream f(path);
    f << "points 2\n1 0 0 0\n2 0 1 0\ntip 2 axis 0 1 0\nmodes 1\nmode 1 frequency_hz 3 generalized_mass 1 damping 0\n"
         "1 0 0 0 0 0 0\n3 0 0 1 0 0 0\n";
  }
  try {
    read_modal_file(path, {}, false);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ":8: mode 1: expected the shape of point 2 here");
  }
}

}  // namespace
}  // namespace partita::structure

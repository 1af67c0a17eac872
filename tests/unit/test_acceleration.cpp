// Fixed-point accelerators on affine maps H(x) = A x + b, whose fixed point is known.
#include <gtest/gtest.h>

#include "partita/coupling/acceleration.hpp"

namespace partita {
namespace {

struct AffineMap {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) const { return A * x + b; }
  Eigen::VectorXd fixed_point() const {
    return (Eigen::MatrixXd::Identity(A.rows(), A.cols()) - A).partialPivLu().solve(b);
  }
};

AffineMap random_map(int n, double spectral_scale, unsigned seed) {
  std::srand(seed);
  AffineMap m{Eigen::MatrixXd::Random(n, n), Eigen::VectorXd::Random(n)};
  // Scale so that plain iteration diverges (spectral radius > 1) for spectral_scale > 1.
  const double radius = m.A.eigenvalues().cwiseAbs().maxCoeff();
  m.A *= spectral_scale / radius;
  return m;
}

// Iterations until |H(x) - x| <= tol, starting from zero.
int iterate(Accelerator& acc, const AffineMap& H, double tol, Eigen::VectorXd* solution = nullptr) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(H.b.size());
  for (int k = 1; k <= 1000; ++k) {
    const Eigen::VectorXd y = H(x);
    if ((y - x).norm() <= tol) {
      if (solution) *solution = x;
      return k;
    }
    x = acc.next(x, y);
  }
  return 1000;
}

TEST(ConstantRelaxation, ContractsAtTheRateOfTheRelaxedMap) {
  // Scalar H(x) = a x + b: the relaxed error shrinks by |1 - omega (1 - a)| per iteration.
  AffineMap H{Eigen::MatrixXd::Constant(1, 1, -0.5), Eigen::VectorXd::Constant(1, 3.0)};
  auto acc = make_accelerator({"constant", 0.5, 0, 100, 1e-10});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  const double xs = H.fixed_point()(0);
  for (int k = 0; k < 10; ++k) {
    const double before = std::abs(x(0) - xs);
    x = acc->next(x, H(x));
    EXPECT_NEAR(std::abs(x(0) - xs) / before, 0.25, 1e-12);
  }
}

TEST(AitkenRelaxation, SolvesAScalarAffineMapInTwoUpdates) {
  AffineMap H{Eigen::MatrixXd::Constant(1, 1, -3.0), Eigen::VectorXd::Constant(1, 2.0)};  // diverges unrelaxed
  auto acc = make_accelerator({"aitken", 0.1, 0, 100, 1e-10});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  x = acc->next(x, H(x));
  x = acc->next(x, H(x));
  EXPECT_NEAR(x(0), H.fixed_point()(0), 1e-14);
}

TEST(InterfaceQuasiNewton, ConvergesOnADivergentLinearProblemInAtMostNPlusOneIterations) {
  const int n = 12;
  const AffineMap H = random_map(n, 1.8, 7);
  auto acc = make_accelerator({"iqn-ils", 0.1, 0, 100, 1e-12});
  Eigen::VectorXd x;
  const int k = iterate(*acc, H, 1e-9, &x);
  EXPECT_LE(k, n + 2);
  EXPECT_LT((x - H.fixed_point()).norm(), 1e-8);
  auto plain = make_accelerator({"constant", 1.0, 0, 100, 1e-10});
  EXPECT_EQ(iterate(*plain, H, 1e-9), 1000) << "the plain iteration should diverge";
}

TEST(InterfaceQuasiNewton, ReusingPastStepsSavesIterations) {
  const int n = 20;
  AffineMap H = random_map(n, 0.9, 3);
  auto fresh = make_accelerator({"iqn-ils", 0.5, 0, 100, 1e-12});
  auto reuse = make_accelerator({"iqn-ils", 0.5, 3, 100, 1e-12});
  iterate(*fresh, H, 1e-10);
  iterate(*reuse, H, 1e-10);
  fresh->end_step();
  reuse->end_step();
  H.b = Eigen::VectorXd::Random(n);  // the next "time step": same Jacobian, new right-hand side
  const int without = iterate(*fresh, H, 1e-10);
  const int with = iterate(*reuse, H, 1e-10);
  EXPECT_LT(with, without);
  EXPECT_LE(with, 3);
}

TEST(InterfaceQuasiNewton, FilterDropsRepeatedColumnsInsteadOfProducingNaN) {
  auto acc = make_accelerator({"iqn-ils", 0.5, 0, 100, 1e-8});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3), y = Eigen::VectorXd::Ones(3);
  Eigen::VectorXd first = acc->next(x, y);
  // Same pair twice: the new column is zero and must be filtered.
  Eigen::VectorXd second = acc->next(first, y);
  Eigen::VectorXd third = acc->next(first, y);
  EXPECT_TRUE(second.allFinite());
  EXPECT_TRUE(third.allFinite());
}

TEST(Extrapolation, IsExactForPolynomialsOfItsOrder) {
  auto f = [](double t, int order) {
    Eigen::VectorXd v(2);
    v << 1.0 + 2.0 * t + (order == 2 ? 0.5 * t * t : 0.0), -3.0 * t;
    return v;
  };
  std::deque<Eigen::VectorXd> h{f(3, 1), f(2, 1), f(1, 1)};
  EXPECT_LT((extrapolate(h, 1) - f(4, 1)).norm(), 1e-14);
  std::deque<Eigen::VectorXd> q{f(3, 2), f(2, 2), f(1, 2)};
  EXPECT_LT((extrapolate(q, 2) - f(4, 2)).norm(), 1e-13);
  EXPECT_GT((extrapolate(q, 1) - f(4, 2)).norm(), 0.1);   // linear misses the curvature
  std::deque<Eigen::VectorXd> one{f(3, 1)};
  EXPECT_EQ(extrapolate(one, 2), f(3, 1));                // falls back to the last value
  EXPECT_THROW(extrapolate({}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace partita

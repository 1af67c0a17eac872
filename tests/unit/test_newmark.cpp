// The oscillator example's Newmark integrator (average acceleration, METHOD.md section 6).
#include <gtest/gtest.h>

#include <cmath>

#include "oscillator.hpp"

namespace partita::oscillator {
namespace {

TEST(Newmark, AverageAccelerationConservesTheEnergyOfFreeVibration) {
  const double m = 2.0, k = 50.0, dt = 0.05;
  NewmarkState s{0.3, -1.0, 0.0};
  s.a = -k * s.x / m;
  const double e0 = 0.5 * m * s.v * s.v + 0.5 * k * s.x * s.x;
  for (int i = 0; i < 1000; ++i) s = newmark_step(s, m, 0.0, k, 0.0, dt);
  EXPECT_NEAR(0.5 * m * s.v * s.v + 0.5 * k * s.x * s.x, e0, 1e-12 * e0);
}

TEST(Newmark, ConvergesAtSecondOrderToTheExactSolution) {
  // Period 1 s; end at T = 1.25 s, where the phase error shows (at whole periods it cancels).
  const double m = 1.0, k = 4.0 * M_PI * M_PI, T = 1.25;
  double previous = 0.0;
  for (int n : {50, 100, 200, 400}) {
    const double dt = T / n;
    NewmarkState s{1.0, 0.0, -k};
    for (int i = 0; i < n; ++i) s = newmark_step(s, m, 0.0, k, 0.0, dt);
    const double error = std::abs(s.x - std::cos(2.0 * M_PI * T));
    if (previous > 0.0) {
      EXPECT_NEAR(std::log2(previous / error), 2.0, 0.05);
    }
    previous = error;
  }
}

TEST(Newmark, SuddenLoadOscillatesBetweenZeroAndTwiceTheStaticDeflection) {
  // The seed's check (Figures 4-36/4-37): undamped, a step load F gives 0 <= x <= 2F/k;
  // with damping the response settles on the static value F/k.
  const double m = 1.0, k = 100.0, F = 3.0, dt = 0.001;
  NewmarkState s{0.0, 0.0, F / m};
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 5000; ++i) {
    s = newmark_step(s, m, 0.0, k, F, dt);
    lo = std::min(lo, s.x);
    hi = std::max(hi, s.x);
  }
  EXPECT_NEAR(lo, 0.0, 1e-3 * F / k);
  EXPECT_NEAR(hi, 2.0 * F / k, 1e-3 * F / k);
  NewmarkState d{0.0, 0.0, F / m};
  const double c = 2.0 * 0.05 * std::sqrt(k * m);  // 5 % of critical damping
  for (int i = 0; i < 40000; ++i) d = newmark_step(d, m, c, k, F, dt);
  EXPECT_NEAR(d.x, F / k, 1e-6 * F / k);
}

}  // namespace
}  // namespace partita::oscillator

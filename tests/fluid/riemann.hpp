#pragma once
// The exact solution of the Riemann problem of the 1-D Euler equations for an ideal gas
// (Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", 3rd ed. 2009, §4.2-4.5):
// the star pressure from Newton's method on f_L(p) + f_R(p) + u_R - u_L = 0, and the
// self-similar solution sampled at (x - x0) / t. The reference for the shock-tube tests;
// its own test compares it with the published Sod values (../shared/reference/cfd.md).
#include <cmath>

namespace partita::fluid::testing {

struct Primitive {
  double rho = 0, u = 0, p = 0;
};

class ExactRiemann {
 public:
  ExactRiemann(Primitive left, Primitive right, double gamma) : L_(left), R_(right), g_(gamma) {
    cL_ = std::sqrt(g_ * L_.p / L_.rho);
    cR_ = std::sqrt(g_ * R_.p / R_.rho);
    double p = std::max(1e-8, 0.5 * (L_.p + R_.p));  // Toro eq. 4.47 (arithmetic mean)
    for (int k = 0; k < 100; ++k) {
      double fL, dL, fR, dR;
      f(p, L_, cL_, fL, dL);
      f(p, R_, cR_, fR, dR);
      const double next = std::max(1e-12, p - (fL + fR + R_.u - L_.u) / (dL + dR));
      const bool done = std::abs(next - p) < 1e-14 * (next + p);
      p = next;
      if (done) break;
    }
    p_star_ = p;
    double fL, dL, fR, dR;
    f(p, L_, cL_, fL, dL);
    f(p, R_, cR_, fR, dR);
    u_star_ = 0.5 * (L_.u + R_.u) + 0.5 * (fR - fL);  // Toro eq. 4.9
  }
  double p_star() const { return p_star_; }
  double u_star() const { return u_star_; }
  double rho_star_left() const { return star_density(L_); }
  double rho_star_right() const { return star_density(R_); }
  // Right shock speed (Toro eq. 4.59), valid when p* > p_R.
  double right_shock_speed() const {
    return R_.u + cR_ * std::sqrt((g_ + 1) / (2 * g_) * p_star_ / R_.p + (g_ - 1) / (2 * g_));
  }
  // Left rarefaction head and tail speeds (Toro eq. 4.55), valid when p* < p_L.
  double left_head_speed() const { return L_.u - cL_; }
  double left_tail_speed() const { return u_star_ - cL_ * std::pow(p_star_ / L_.p, (g_ - 1) / (2 * g_)); }

  // The solution at speed s = (x - x0) / t (Toro §4.5, Figure 4.14 flow chart).
  Primitive sample(double s) const {
    const double G = (g_ - 1) / (g_ + 1);
    if (s <= u_star_) {
      if (p_star_ > L_.p) {  // left shock
        const double sL = L_.u - cL_ * std::sqrt((g_ + 1) / (2 * g_) * p_star_ / L_.p + (g_ - 1) / (2 * g_));
        return s <= sL ? L_ : Primitive{star_density(L_), u_star_, p_star_};
      }
      if (s <= left_head_speed()) return L_;
      if (s >= left_tail_speed()) return {star_density(L_), u_star_, p_star_};
      const double c = 2 / (g_ + 1) * (cL_ + (g_ - 1) / 2 * (L_.u - s));  // Toro eq. 4.56
      const double u = 2 / (g_ + 1) * (cL_ + (g_ - 1) / 2 * L_.u + s);
      const double rho = L_.rho * std::pow(c / cL_, 2 / (g_ - 1));
      return {rho, u, L_.p * std::pow(c / cL_, 2 * g_ / (g_ - 1))};
    }
    if (p_star_ > R_.p) {  // right shock
      return s >= right_shock_speed() ? R_ : Primitive{star_density(R_), u_star_, p_star_};
    }
    const double head = R_.u + cR_, tail = u_star_ + cR_ * std::pow(p_star_ / R_.p, (g_ - 1) / (2 * g_));
    if (s >= head) return R_;
    if (s <= tail) return {star_density(R_), u_star_, p_star_};
    const double c = 2 / (g_ + 1) * (cR_ - (g_ - 1) / 2 * (R_.u - s));
    const double u = 2 / (g_ + 1) * (-cR_ + (g_ - 1) / 2 * R_.u + s);
    (void)G;
    return {R_.rho * std::pow(c / cR_, 2 / (g_ - 1)), u, R_.p * std::pow(c / cR_, 2 * g_ / (g_ - 1))};
  }

 private:
  // Toro eqs 4.6, 4.7 and their derivatives (4.37).
  void f(double p, const Primitive& K, double c, double& value, double& derivative) const {
    if (p > K.p) {
      const double A = 2 / ((g_ + 1) * K.rho), B = (g_ - 1) / (g_ + 1) * K.p;
      const double q = std::sqrt(A / (p + B));
      value = (p - K.p) * q;
      derivative = q * (1 - 0.5 * (p - K.p) / (B + p));
    } else {
      value = 2 * c / (g_ - 1) * (std::pow(p / K.p, (g_ - 1) / (2 * g_)) - 1);
      derivative = 1 / (K.rho * c) * std::pow(p / K.p, -(g_ + 1) / (2 * g_));
    }
  }
  double star_density(const Primitive& K) const {
    const double G = (g_ - 1) / (g_ + 1), r = p_star_ / K.p;
    if (p_star_ > K.p) return K.rho * (r + G) / (G * r + 1);  // Toro eq. 4.50
    return K.rho * std::pow(r, 1 / g_);                          // eq. 4.53
  }
  Primitive L_, R_;
  double g_, cL_ = 0, cR_ = 0, p_star_ = 0, u_star_ = 0;
};

}  // namespace partita::fluid::testing

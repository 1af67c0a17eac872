#include "partita/aero/strip_aero.hpp"

#include <fmt/format.h>

#include <cmath>
#include "partita/coupling/state_io.hpp"

namespace partita::aero {
namespace {
constexpr double kA1 = 0.165, kB1 = 0.0455, kA2 = 0.335, kB2 = 0.3;  // R. T. Jones (1938)
}

AeroParameters read_aero_parameters(const CaseNode& n) {
  n.reject_unknown_keys({"executable", "role", "model", "aerodynamics", "density", "speed", "dynamic_pressure", "mach",
                         "piston_mach", "mesh_id", "points", "axis", "strips", "semichord", "elastic_axis", "span"});
  AeroParameters p;
  p.model = n.get_choice("model", {"strip-theory", "piston-theory", "piston-surface"}, "strip-theory");
  p.aerodynamics = n.get_choice("aerodynamics", {"unsteady", "quasi-steady"}, "unsteady");
  p.density = n.get_double("density");
  if (!(p.density > 0)) n.fail("density", "must be positive");
  if (n.has("speed") == n.has("dynamic_pressure")) n.fail("speed", "give exactly one of speed and dynamic_pressure");
  if (n.has("dynamic_pressure") && n.get_double("dynamic_pressure") < 0) n.fail("dynamic_pressure", "must not be negative");
  p.speed = n.has("speed") ? n.get_double("speed") : std::sqrt(2.0 * n.get_double("dynamic_pressure") / p.density);
  if (p.speed < 0) n.fail("speed", "must not be negative");
  p.mach = n.get_double("mach", 2.0);
  if (p.model == "piston-theory" && !(p.mach > 1.0)) n.fail("mach", "piston theory needs supersonic flow (mach > 1)");
  p.prandtl_glauert_piston = n.get_choice("piston_mach", {"M", "sqrt(M^2-1)"}, "M") == "sqrt(M^2-1)";
  p.mesh_id = n.get_string("mesh_id", "structure");
  p.points = static_cast<int>(n.get_int("points", 1));
  if (p.points < 1) n.fail("points", "must be at least 1");
  if (n.has("axis")) {
    const auto a = n.get_double_list("axis");
    if (a.size() != 3) n.fail("axis", "expected [x, y, z]");
    p.axis = Eigen::Vector3d(a[0], a[1], a[2]).normalized();
  }
  // Strips: one per structural point listed, or the same section on every point but the
  // first (a clamped root) with tributary widths from the span.
  const std::vector<double> semichord = n.get_double_list("semichord");  // [b] or [b_root, b_tip]
  if (semichord.empty() || semichord.size() > 2) n.fail("semichord", "one value, or [root, tip]");
  const double a = n.get_double("elastic_axis", 0.0);
  if (p.points == 1) {
    p.strips.push_back({0, semichord[0], a, n.get_double("span", 1.0)});
  } else {
    const double span = n.get_double("span");
    const int intervals = p.points - 1;
    for (int i = 1; i <= intervals; ++i) {
      const double eta = static_cast<double>(i) / intervals;
      const double b = semichord.size() == 2 ? semichord[0] + eta * (semichord[1] - semichord[0]) : semichord[0];
      const double width = span / intervals * (i == intervals ? 0.5 : 1.0);  // tributary length
      p.strips.push_back({i, b, a, width});
    }
  }
  for (const auto& s : p.strips)
    if (!(s.semichord > 0)) n.fail("semichord", "must be positive");
  return p;
}

StripAerodynamics::StripAerodynamics(AeroParameters p) : p_(std::move(p)), state_(p_.strips.size()) {}

std::vector<Stage> StripAerodynamics::stages() const {
  const auto count = static_cast<std::uint32_t>(p_.points);
  return {Stage{"aerodynamics",
                {FieldSpecification{topics::kStructuralDisplacement, p_.mesh_id, count, 6}},
                {FieldSpecification{topics::kStructuralLoads, p_.mesh_id, count, 6}}}};
}

StripLoads StripAerodynamics::loads(const Strip& s, double, double alpha, double hd, double ad, double hdd, double add,
                                    double w_eff) const {
  const double rho = p_.density, U = p_.speed, b = s.semichord, a = s.elastic_axis;
  StripLoads out;
  if (p_.model == "piston-theory") {
    const double M = p_.prandtl_glauert_piston ? std::sqrt(p_.mach * p_.mach - 1.0) : p_.mach;
    out.lift = 4.0 * rho * U * b / M * (U * alpha - hd - a * b * ad);
    out.moment = 4.0 * rho * U * b * b / M * (a * (U * alpha - hd) - b * (1.0 / 3.0 + a * a) * ad);
    return out;
  }
  const double pi_rho_b2 = M_PI * rho * b * b;
  out.lift = pi_rho_b2 * (-hdd + U * ad - b * a * add) + 2.0 * M_PI * rho * U * b * w_eff;
  out.moment = pi_rho_b2 * (-b * a * hdd - U * b * (0.5 - a) * ad - b * b * (0.125 + a * a) * add) +
               2.0 * M_PI * rho * U * b * b * (a + 0.5) * w_eff;
  return out;
}

void StripAerodynamics::compute(const std::string&, const StepInfo& step, const FieldSet& inputs, FieldSet& outputs,
                                Monitors& monitors) {
  const bool have = inputs.has(topics::kStructuralDisplacement, p_.mesh_id);  // absent at step 0
  const std::vector<double>* u = have ? &inputs.get(topics::kStructuralDisplacement, p_.mesh_id) : nullptr;
  std::vector<double> out(static_cast<std::size_t>(6 * p_.points), 0.0);
  if (step.step == 0) {
    state_.assign(p_.strips.size(), StripState{});
    levels_ = 0;
  }
  const double dt = step.dt;
  double total_lift = 0.0, total_moment = 0.0;
  for (std::size_t i = 0; i < p_.strips.size(); ++i) {
    const Strip& s = p_.strips[i];
    StripState& st = state_[i];
    const auto base = static_cast<std::size_t>(6 * s.point);
    const double h = u ? (*u)[base + 2] : 0.0;
    const double alpha = u ? Eigen::Vector3d((*u)[base + 3], (*u)[base + 4], (*u)[base + 5]).dot(p_.axis) : 0.0;
    // Backward differences of order up to two over the accepted levels.
    double hd = 0, ad = 0, hdd = 0, add = 0;
    if (step.step > 0 && levels_ >= 1) {  // no level yet: the motion's history is unknown
      if (levels_ >= 2) {
        hd = (3 * h - 4 * st.h[0] + st.h[1]) / (2 * dt);
        ad = (3 * alpha - 4 * st.alpha[0] + st.alpha[1]) / (2 * dt);
      } else {
        hd = (h - st.h[0]) / dt;
        ad = (alpha - st.alpha[0]) / dt;
      }
      if (levels_ >= 3) {
        hdd = (2 * h - 5 * st.h[0] + 4 * st.h[1] - st.h[2]) / (dt * dt);
        add = (2 * alpha - 5 * st.alpha[0] + 4 * st.alpha[1] - st.alpha[2]) / (dt * dt);
      } else if (levels_ >= 2) {
        hdd = (h - 2 * st.h[0] + st.h[1]) / (dt * dt);
        add = (alpha - 2 * st.alpha[0] + st.alpha[1]) / (dt * dt);
      }
    }
    const double U = p_.speed, b = s.semichord;
    const double w = U * alpha - hd + b * (0.5 - s.elastic_axis) * ad;
    double w_eff = w;
    if (p_.aerodynamics == "unsteady" && p_.model == "strip-theory" && U > 0.0) {
      // Trapezoidal rule on x_i' = -beta_i x_i + w (A-stable, second order).
      double x1 = st.x1, x2 = st.x2;
      if (step.step > 0) {
        const double be1 = kB1 * U / b, be2 = kB2 * U / b;
        x1 = ((1 - 0.5 * be1 * dt) * st.x1 + 0.5 * dt * (st.w + w)) / (1 + 0.5 * be1 * dt);
        x2 = ((1 - 0.5 * be2 * dt) * st.x2 + 0.5 * dt * (st.w + w)) / (1 + 0.5 * be2 * dt);
      }
      w_eff = (1 - kA1 - kA2) * w + (U / b) * (kA1 * kB1 * x1 + kA2 * kB2 * x2);
      st.x1 = x1;
      st.x2 = x2;
    }
    const StripLoads l = loads(s, h, alpha, hd, ad, hdd, add, w_eff);
    out[base + 2] = l.lift * s.width;
    for (int k = 0; k < 3; ++k) out[base + 3 + static_cast<std::size_t>(k)] = l.moment * s.width * p_.axis(k);
    total_lift += l.lift * s.width;
    total_moment += l.moment * s.width;
    // Shift the history: this level becomes the newest accepted one (ITERATE restores).
    st.h[2] = st.h[1];
    st.h[1] = st.h[0];
    st.h[0] = h;
    st.alpha[2] = st.alpha[1];
    st.alpha[1] = st.alpha[0];
    st.alpha[0] = alpha;
    st.w = w;
  }
  // Step 0 without its feedback input says nothing about the motion: it is no level.
  if (step.step > 0 || have) levels_ = std::min(levels_ + 1, 3);
  outputs.set(topics::kStructuralLoads, p_.mesh_id, out);
  monitors.add("lift", total_lift);
  monitors.add("moment", total_moment);
}

std::vector<std::uint8_t> StripAerodynamics::save_state() const {
  StateWriter w;
  w.u64(static_cast<std::uint64_t>(levels_));
  for (const auto& s : state_)
    for (double v : {s.h[0], s.h[1], s.h[2], s.alpha[0], s.alpha[1], s.alpha[2], s.x1, s.x2, s.w}) w.f64(v);
  return w.data();
}

void StripAerodynamics::restore_state(const std::vector<std::uint8_t>& bytes) {
  StateReader r(bytes, "strip aerodynamics checkpoint");
  levels_ = static_cast<int>(r.u64());
  for (auto& s : state_)
    for (double* v : {&s.h[0], &s.h[1], &s.h[2], &s.alpha[0], &s.alpha[1], &s.alpha[2], &s.x1, &s.x2, &s.w}) *v = r.f64();
  if (!r.at_end()) throw std::runtime_error("strip aerodynamics: checkpoint of the wrong size");
}

}  // namespace partita::aero

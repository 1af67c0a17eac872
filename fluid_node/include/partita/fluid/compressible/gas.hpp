#pragma once
// The thermodynamic and transport model of a calorically perfect ideal gas: p = rho R T,
// h = c_p T, c_p = gamma R / (gamma - 1); viscosity constant or by Sutherland's law;
// conductivity from a constant Prandtl number (seed eq. 3-14's diffusion of h).
// A constant density instead (incompressible flow) is the same equations' limit M -> 0:
// psi = d rho / d p = 0, the speed of sound infinite, and no energy equation, the
// pressure then only continuity's Lagrange multiplier (METHOD.md §3).
#include <cmath>
#include <limits>
#include <stdexcept>

namespace partita::fluid {

enum class ViscosityLaw { Constant, Sutherland };

struct Gas {
  double gamma = 1.4, R = 287.05, prandtl = 0.72;  // air by default
  ViscosityLaw law = ViscosityLaw::Constant;
  double viscosity_ref = 1.716e-5;                  // mu [Pa s], or Sutherland's mu at T_ref
  double sutherland_T_ref = 273.15, sutherland_S = 110.4;  // [K] (air)
  double constant_density = 0.0;  // > 0: an incompressible fluid of this density [kg/m^3]

  static Gas incompressible(double density, double viscosity) {
    Gas g;
    g.constant_density = density;
    g.viscosity_ref = viscosity;
    return g;
  }
  bool incompressible() const { return constant_density > 0; }
  double cp() const { return gamma * R / (gamma - 1.0); }
  double psi(double T) const { return incompressible() ? 0.0 : 1.0 / (R * T); }  // d rho / d p at constant T
  double density(double p, double T) const { return incompressible() ? constant_density : p / (R * T); }
  double sound_speed(double T) const { return incompressible() ? std::numeric_limits<double>::infinity() : std::sqrt(gamma * R * T); }
  double viscosity(double T) const {
    if (law == ViscosityLaw::Constant) return viscosity_ref;
    // mu = mu_ref (T / T_ref)^{3/2} (T_ref + S) / (T + S)
    return viscosity_ref * std::pow(T / sutherland_T_ref, 1.5) * (sutherland_T_ref + sutherland_S) / (T + sutherland_S);
  }
  double conductivity(double T) const { return viscosity(T) * cp() / prandtl; }
  void check() const {
    if (!(gamma > 1.0) || !(R > 0) || !(prandtl > 0) || !(viscosity_ref >= 0))
      throw std::runtime_error("gas: gamma must exceed 1 and R, the Prandtl number and the viscosity must be positive");
    if (constant_density < 0) throw std::runtime_error("gas: a constant density must be positive");
  }
};

}  // namespace partita::fluid

#pragma once
// The compressible solver's transport equations, each assembling its own matrix from the
// shared discretization pieces (discretization.hpp) over one set of fields:
//  - MomentumEquation: rho u with the mass fluxes, the Gauss pressure gradient, the full
//    Newtonian stress (seed eqs 3-11 ... 3-13);
//  - PressureCorrection: continuity with the density change rho' = psi p' convected in
//    the mass flux (Shyy & Braaten 1988; METHOD.md §3), which corrects p, u, rho and the
//    face mass fluxes;
//  - EnergyEquation: total enthalpy H = h + |u|^2/2 with the pressure work, Fourier
//    conduction and the viscous work (seed eq. 3-14).
#include <array>
#include <utility>
#include <vector>

#include "partita/fluid/compressible/gas_fields.hpp"
#include "partita/fluid/fv_mesh.hpp"
#include "partita/fluid/grid_motion.hpp"
#include "partita/fluid/ldu.hpp"
#include "partita/fluid/multigrid.hpp"

namespace partita::fluid {

// The levels an equation reads: the current iterate, the two before it in time, and the
// previous outer iteration (under-relaxation, and the momentum interpolation's part of it).
struct GasLevels {
  GasFields& now;
  const GasFields& old;
  const GasFields& old2;
  const GasFields& prev;
  const GasBoundaryState& boundary;
  const TimeDerivative& time;
  const GridMotion& motion;  // J^{n+1}, J^n, J^{n-1} and the grid fluxes G
};

class MomentumEquation {
 public:
  // Assembles a_P u_P - sum a_nb u_nb = b (one matrix for the three components) with the
  // velocity under-relaxed by `relax` (1: none); the deferred correction taken whole when
  // `fresh` (a step's first outer iteration), else relaxed by s.relax_deferred.
  void assemble(const FvMesh& mesh, const GasSettings& s, const GasLevels& q, double relax, bool fresh);
  // Solves with the current pressure gradient; returns the largest initial residual.
  double solve(const FvMesh& mesh, const GasSettings& s, GasFields& now, const std::vector<double>& pb);
  // HbyA = (b - sum a_nb u_nb) / a_P of the current velocity (no pressure gradient).
  void update_hbya(const FvMesh& mesh, const GasFields& now);

  const LduMatrix& matrix() const { return A_; }
  // Counts the assemblies: equal counts, the same matrix (PISO's correctors share one).
  std::size_t assemblies() const { return assemblies_; }
  const std::array<std::vector<double>, 3>& hbya() const { return hbya_; }
  const std::vector<double>& rAU() const { return rAU_; }  // V / a_P
  // The parts of a_P HbyA that hold the old time levels and the relaxation: coefficient
  // times u^n, u^{n-1}, u^prev (the time-step-independent interpolation replaces them on
  // the faces by the same coefficients times the old face fluxes).
  const std::vector<double>& c_old() const { return c1_; }
  const std::vector<double>& c_old2() const { return c2_; }
  const std::vector<double>& c_relax() const { return cr_; }

 private:
  LduMatrix A_;
  std::array<std::vector<double>, 3> source_, hbya_, deferred_;
  std::vector<double> rAU_, c1_, c2_, cr_, b_;
  std::array<std::vector<Eigen::Vector3d>, 3> grad_;
  std::vector<Eigen::Vector3d> gp_, stress_;  // stress_: the explicit part of the viscous stress per face
  std::vector<double> mu_face_;
  std::size_t assemblies_ = 0;
};

struct CorrectionResult {
  double continuity = 0;  // sum |mass imbalance| / sum (rho J / dt + sum |m|) before the correction
  int iterations = 0;
  std::size_t clipped = 0, clipped_cell = 0;  // cells whose pressure was held at a fifth of its value
  double clipped_value = 0;
};

class PressureCorrection {
 public:
  // The multigrid's agglomeration pairs cells by these weights (per interior face), given
  // once from the grid the solver was made on, so that its hierarchy does not depend on the
  // grid's motion or on which matrix came first: a restarted run repeats the original.
  explicit PressureCorrection(std::vector<double> agglomeration_weights = {}) : weights_(std::move(agglomeration_weights)) {}
  // One correction: face fluxes from the momentum interpolation with the current p, the
  // mass imbalance, the p' equation, and the corrected p (relaxed by `relax`), u, rho and
  // face mass fluxes.
  // `last`: the last corrector of a PISO step (settings' final_corrector_absolute).
  CorrectionResult correct(const FvMesh& mesh, const GasSettings& s, const GasLevels& q, const MomentumEquation& momentum,
                           double relax_pressure, double relax_velocity, bool last = false);

 private:
  LduMatrix L_;
  Multigrid multigrid_;
  std::size_t matrix_of_ = 0;  // the momentum assembly L_ was built from (0: none)
  std::vector<double> weights_;
  std::vector<double> U_, bU_, rhof_, brho_, D_, bD_, rhs_, pc_, pb_, rAt_, rAtf_, diag_t_, scale_, nonorth_, b_;
  std::vector<Eigen::Vector3d> gp_, grho_, gpc_;
  std::array<std::vector<double>, 3> rest_;
};

class EnergyEquation {
 public:
  // Assembles and solves for H (under-relaxed by `relax`), then T = (H - |u|^2/2) / c_p
  // and rho = p / (R T).
  double solve(const FvMesh& mesh, const GasSettings& s, const GasLevels& q, double relax);
  // Cells whose temperature the last solve held at a fifth of the previous iteration's.
  std::size_t clipped() const { return clipped_; }
  std::size_t clipped_cell() const { return clipped_cell_; }
  double clipped_value() const { return clipped_value_; }

 private:
  std::size_t clipped_ = 0, clipped_cell_ = 0;
  double clipped_value_ = 0;
  LduMatrix A_;
  std::vector<double> source_, gamma_, mu_, K_, Kb_, face_;  // face_: viscous work less conduction of K per face
  std::vector<Eigen::Vector3d> gH_, gK_;
  std::array<std::vector<Eigen::Vector3d>, 3> gu_;
};

// Shared by the momentum and energy equations: the face viscosity mu(T_f) (empty when
// inviscid) and the deviatoric stress tau = mu (grad u + grad u^T - 2/3 div u I) on face f
// from the interpolated velocity gradients.
void face_viscosity(const FvMesh& mesh, const GasSettings& s, const GasFields& q, std::vector<double>& mu);
Eigen::Matrix3d face_stress(double mu, const Eigen::Matrix3d& grad_u);  // grad_u(i, j) = d u_i / d x_j

}  // namespace partita::fluid

#pragma once
// Pressure-based finite-volume solver for incompressible laminar flow on moving
// multi-block structured grids (seed chapter 3; METHOD.md §1-4):
//  - collocated cell-centred unknowns u, v, w, p; volume fluxes on the faces;
//  - convection: first-order upwind, hybrid, or bounded second order (van Leer TVD as a
//    deferred correction on upwind); diffusion with the non-orthogonal cross terms as a
//    deferred correction (the seed's q_ij, i != j, in the source);
//  - SIMPLE (steady, or iterated inside each backward-Euler step with under-relaxation)
//    and PISO with any number of correctors (Issa 1985);
//  - face fluxes by momentum interpolation: Rhie-Chow, or the time-step-independent
//    variant (METHOD.md §2, seed eq. 3-67), which also removes the dependence on the
//    velocity under-relaxation factor;
//  - moving grids: cell volumes J advanced by the geometric conservation law with the
//    seed's four schemes (METHOD.md §4), or taken from the new grid (no GCL, for tests).
#include <Eigen/Dense>

#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "partita/fluid/discretization.hpp"
#include "partita/fluid/fv_mesh.hpp"
#include "partita/fluid/grid_motion.hpp"
#include "partita/fluid/ldu.hpp"
#include "partita/fluid/multigrid.hpp"
#include "partita/grid/grid.hpp"

namespace partita::fluid {

enum class Algorithm { Simple, Piso };
enum class PressureSolver { Pcg, Multigrid };  // PCG with DIC, or with the AMG V-cycle
// The pressure on a wall face for forces and published pressures: the wall cell's own
// (OpenFOAM's zero-gradient wall), or carried along the wall to the face centre by the
// cell gradient, bounded by the cell's neighbours (zero normal gradient, as at the
// compressible model's no-slip walls).
enum class WallPressure { Cell, Tangential };

// Boundary data of one patch: the velocity of a lid, inlet or far field, the pressure of
// an outlet or far field. Walls move with the grid.
struct PatchValue {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double pressure = 0.0;
};

struct FlowSettings {
  double density = 1.0, viscosity = 0.01;  // rho [kg/m^3], dynamic viscosity mu [Pa s]
  Algorithm algorithm = Algorithm::Simple;
  int piso_correctors = 4;
  int outer_iterations = 100;          // SIMPLE iterations per time step (at most)
  double outer_tolerance = 1e-6;       // on the normalized momentum and pressure residuals
  double relax_velocity = 0.7, relax_pressure = 0.3;  // SIMPLE only
  bool consistent = false;             // SIMPLEC (Van Doormaal & Raithby): use relax_pressure 1
  Convection convection = Convection::VanLeer;
  Interpolation interpolation = Interpolation::TimeStepIndependent;
  Gcl gcl = Gcl::FirstOrderImplicit;
  int non_orthogonal_correctors = 0;   // extra pressure solves per corrector; -1: from the grid (below)
  WallPressure wall_pressure = WallPressure::Tangential;
  SolverControl momentum_solver{1e-12, 0.01, 200};
  PressureSolver pressure_method = PressureSolver::Multigrid;
  int threads = 1;  // OpenMP threads of the linear solvers, the momentum assembly and the cell and face loops; results do not depend on it
  SolverControl pressure_solver{1e-10, 0.01, 2000};  // the last PISO corrector ignores `relative`
  // By patch name, or by kind ("far-field", "inlet", ...) for every patch of that kind
  // without an entry of its own.
  std::map<std::string, PatchValue> patches;
};

// Non-orthogonal correctors for a grid whose worst face is `worst_degrees` off
// orthogonal: 0 below kSkewedGrid, 1 from it on. Without them the pressure correction
// leaves out the skew part of its face fluxes, and PISO diverged on a 47-degree grid
// whatever the time step while one corrector cured it (issue 19).
constexpr double kSkewedGrid = 30.0;
int non_orthogonal_correctors_for(double worst_degrees);

struct StepStats {
  int iterations = 0;                    // SIMPLE outer iterations, or 1 for PISO
  double momentum_residual = 0, pressure_residual = 0;  // initial normalized residuals of the last iteration
  double continuity_error = 0;           // sum |div(flux)| / sum |flux| after the step
  double courant = 0;                    // largest cell Courant number
  std::size_t courant_cell = 0;          // where it is
  int pressure_iterations = 0;           // linear-solver iterations over the step
  bool converged = false;
};

class FlowSolver {
 public:
  FlowSolver(const grid::Grid& grid, FlowSettings settings);

  void set_uniform(const Eigen::Vector3d& velocity, double pressure);
  // The velocity of each face of an inlet, lid or far-field patch (in face order), in
  // place of the patch's one value from the next step on (a profile of the case file).
  void set_patch_velocity(const std::string& patch, std::vector<Eigen::Vector3d> per_face);
  // Initial velocity from a function of the cell centre (fluxes interpolated from it).
  void set_velocity(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& field);
  // One time step of size dt. With new_grid the grid moves to it during the step.
  StepStats step(double dt, const grid::Grid* new_grid = nullptr);
  // Steady SIMPLE (no time derivative) until the residuals fall below tolerance.
  // `each`, if given, sees every iteration's residuals (progress reports).
  StepStats solve_steady(int max_iterations, double tolerance, const std::function<void(const StepStats&)>& each = {});

  const FvMesh& mesh() const { return mesh_; }
  const FlowSettings& settings() const { return settings_; }
  Eigen::Vector3d velocity(std::size_t cell) const { return {u_[0][cell], u_[1][cell], u_[2][cell]}; }
  double pressure(std::size_t cell) const { return p_[cell]; }
  const std::vector<double>& pressure() const { return p_; }
  const std::vector<double>& flux() const { return flux_; }
  const std::vector<double>& volumes() const { return motion_.J; }
  // Pressure and viscous force of the fluid on a patch [N] (p is the static pressure, not
  // divided by the density; viscosity is the dynamic viscosity).
  Eigen::Vector3d patch_force(const std::string& patch) const;
  std::vector<Eigen::Vector3d> face_forces(const std::string& patch) const;  // per face, face order
  // Largest cell diffusion number nu dt sum_f |S|^2/(S.d) / V (METHOD.md §9).
  double diffusion_number(double dt) const;
  // Largest cell Courant number 0.5 dt sum_f |F_f| / J of the current fluxes.
  double courant_number(double dt, std::size_t* where = nullptr) const { return courant(dt, where); }
  // Pressure at the faces of a patch, in face order (at walls and lids: wall_pressure's).
  std::vector<double> patch_pressure(const std::string& patch) const;

  // Where a diverged step went wrong: the first cell whose velocity or pressure is not
  // finite, else the fastest one.
  std::size_t divergence_cell() const;

  std::vector<std::uint8_t> save_state() const;
  void restore_state(const std::vector<std::uint8_t>& state);

 private:
  std::map<std::size_t, std::vector<Eigen::Vector3d>> face_velocity_;  // set_patch_velocity's, by patch index
  // The time-integration state a checkpoint holds, for both save_state (const) and
  // restore_state: the current and previous levels (the one before is shifted in from
  // them at the next step), and what BDF2 and the second-order GCL schemes keep of the
  // step before: the previous face areas, the grid before, the half-step grid fluxes.
  template <typename Self>
  static auto checkpoint_fields(Self& s) {
    return std::vector{&s.u_[0],        &s.u_[1],           &s.u_[2],  &s.u_old_[0], &s.u_old_[1],
                       &s.u_old_[2],     &s.p_,              &s.motion_.J, &s.motion_.J_old, &s.flux_,
                       &s.flux_old_,     &s.bflux_,          &s.motion_.half_old, &s.motion_.bhalf_old};
  }
  template <typename Self>
  static auto checkpoint_vectors(Self& s) {
    return std::vector{&s.area_old_, &s.motion_.points_old2};
  }
  void move_grid(double dt, const grid::Grid& grid);
  void update_boundary_values();
  void gradient(const std::vector<double>& phi, const std::vector<double>& boundary, std::vector<Eigen::Vector3d>& g) const;
  void assemble_momentum(double dt, bool relax);
  double solve_momentum();
  void refresh_slip_sources();
  // One pressure solution from the current momentum matrix; corrects flux, u and p.
  double correct_pressure(double dt, bool relax, int& linear_iterations, bool final = false);
  void assemble_pressure_matrix(const std::vector<double>& rA, const std::vector<double>& rAf);
  void compute_hbya();
  double continuity_error() const;
  double courant(double dt, std::size_t* where = nullptr) const;
  bool transient() const { return !steady_; }
  bool second_order() const { return motion_.second_order(); }

  FvMesh mesh_;
  FlowSettings settings_;
  GridMotion motion_;  // grid fluxes and the GCL volumes J
  bool steady_ = false;
  std::size_t steps_ = 0;
  // Fields (cells) and their previous time levels.
  std::array<std::vector<double>, 3> u_, u_old_, u_old2_, u_prev_, hbya_;
  std::vector<double> p_, p_prev_;
  // Face fluxes: absolute volume flux u.S (interior and boundary), grid flux G.
  std::vector<double> flux_, flux_old_, flux_old2_, flux_prev_, bflux_;
  std::vector<Eigen::Vector3d> area_old_, area_old2_;
  // Boundary values per boundary face.
  std::array<std::vector<double>, 3> ub_;
  std::vector<double> pb_;
  std::vector<char> fixed_pressure_;    // boundary face has a prescribed pressure (outlet)
  // Momentum system: shared matrix, sources without / with the pressure gradient.
  LduMatrix A_;
  Multigrid multigrid_;  // the pressure hierarchy, built at the first solve
  std::vector<double> agglomeration_weights_;  // what it pairs cells by: fixed at construction
  // Work arrays of the pressure correction and momentum solve, kept between calls.
  struct Work {
    std::vector<double> phi, rAUf, c1, c2, cr, rA, rAf, rowsum, bphi, coef, rhs, bcoef, p_new, phi_star, b;
    std::vector<Eigen::Vector3d> gradient;
    std::array<std::vector<double>, 3> rest;
    LduMatrix laplacian;
  } work_;
  std::array<std::vector<double>, 3> source_;
  std::vector<double> rAU_;  // V / a_P
  // Symmetry and slip faces of the assembled momentum system: their coefficient and the
  // boundary velocity the source holds (refresh_slip_sources).
  std::vector<std::size_t> slip_faces_;
  std::vector<double> slip_coefficient_;
  std::array<std::vector<double>, 3> slip_velocity_;
  double time_coefficient_ = 0, time_coefficient_old_ = 0;  // rho J^n / dt weights of the levels n, n-1
  bool have_old2_ = false;
  double last_dt_ = 0;  // of the step before (0: none known): BDF2 and the GCL reach back only over equal steps
  bool pressure_matrix_current_ = false;  // work_.laplacian belongs to the current momentum matrix
  // The grid moved in this step or the last: old fluxes are carried to the new face areas.
  bool grid_moved_ = false;
  bool moved_last_step_ = false;
};

}  // namespace partita::fluid

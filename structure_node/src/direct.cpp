#include "partita/structure/direct.hpp"

#include <fmt/format.h>
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <stdexcept>

namespace partita::structure {

struct DirectIntegrator::Ida {
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr, yp = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  ~Ida() {
    if (mem) IDAFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (yp) N_VDestroy(yp);
    if (ctx) SUNContext_Free(&ctx);
  }
};

namespace {
int ida_residual(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* user) {
  static_cast<const DirectIntegrator*>(user)->residual(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp),
                                                       N_VGetArrayPointer(r));
  return 0;
}
void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(fmt::format("SUNDIALS IDA: {} failed (flag {})", what, flag));
}
}  // namespace

DirectIntegrator::DirectIntegrator(const LinearStructure& s, const DirectOptions& o)
    : M_(s.M.sparseView()), K_(s.K.sparseView()), T_(s.T.sparseView()), o_(o) {
  C_ = o.rayleigh_mass * M_ + o.rayleigh_stiffness * K_;
  M_factor_.compute(M_);
  if (M_factor_.info() != Eigen::Success) throw std::runtime_error("direct integrator: mass matrix not positive definite");
  const int n = s.dofs();
  // Half-bandwidth of the FE matrices in DOFs, then of the interleaved (q, v) system.
  int b = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      if (s.M(k, j) != 0.0 || s.K(k, j) != 0.0) b = std::max(b, std::abs(k - j));
  const sunindextype N = 2 * n, band = 2 * b + 1;
  ida_ = std::make_unique<Ida>();
  check(SUNContext_Create(nullptr, &ida_->ctx), "SUNContext_Create");
  ida_->y = N_VNew_Serial(N, ida_->ctx);
  ida_->yp = N_VNew_Serial(N, ida_->ctx);
  N_VConst(0.0, ida_->y);
  N_VConst(0.0, ida_->yp);
  ida_->mem = IDACreate(ida_->ctx);
  if (!ida_->mem) throw std::runtime_error("SUNDIALS IDA: IDACreate failed");
  check(IDAInit(ida_->mem, ida_residual, 0.0, ida_->y, ida_->yp), "IDAInit");
  check(IDASStolerances(ida_->mem, o.relative_tolerance, o.absolute_tolerance), "IDASStolerances");
  check(IDASetUserData(ida_->mem, this), "IDASetUserData");
  ida_->A = SUNBandMatrix(N, band, band, ida_->ctx);
  ida_->LS = SUNLinSol_Band(ida_->y, ida_->A, ida_->ctx);
  check(IDASetLinearSolver(ida_->mem, ida_->LS, ida_->A), "IDASetLinearSolver");
  check(IDASetMaxNumSteps(ida_->mem, 1000000), "IDASetMaxNumSteps");
  check(IDASetMaxOrd(ida_->mem, o.max_order), "IDASetMaxOrd");
  q_ = v_ = Eigen::VectorXd::Zero(n);
}

DirectIntegrator::~DirectIntegrator() = default;

void DirectIntegrator::residual(double t, const double* y, const double* yp, double* r) const {
  const auto n = q_.size();
  Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<2>> q(y, n), v(y + 1, n), qp(yp, n), vp(yp + 1, n);
  Eigen::Map<Eigen::VectorXd, 0, Eigen::InnerStride<2>> rq(r, n), rv(r + 1, n);
  const double f = dt_ > 0.0 ? (t - t_start_) / dt_ : 0.0;
  rq = qp - v;
  rv = M_ * vp + C_ * v + K_ * q - (R0_ + f * (R1_ - R0_));
}

void DirectIntegrator::initialize(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const Eigen::VectorXd& F,
                                  double t0) {
  q_ = q0;
  v_ = v0;
  R0_ = R1_ = T_.transpose() * F;
  t_ = t0;
}

void DirectIntegrator::step(const Eigen::VectorXd& F, double dt) {
  const auto n = q_.size();
  R1_ = T_.transpose() * F;
  t_start_ = t_;
  dt_ = dt;
  double* y = N_VGetArrayPointer(ida_->y);
  double* yp = N_VGetArrayPointer(ida_->yp);
  // Consistent start: q' = v, v' = M^{-1}(R_n - C v - K q).
  const Eigen::VectorXd a = M_factor_.solve(R0_ - C_ * v_ - K_ * q_);
  for (Eigen::Index i = 0; i < n; ++i) {
    y[2 * i] = q_(i);
    y[2 * i + 1] = v_(i);
    yp[2 * i] = v_(i);
    yp[2 * i + 1] = a(i);
  }
  check(IDAReInit(ida_->mem, t_start_, ida_->y, ida_->yp), "IDAReInit");
  check(IDASetStopTime(ida_->mem, t_start_ + dt), "IDASetStopTime");
  double t_reached = t_start_;
  check(IDASolve(ida_->mem, t_start_ + dt, &t_reached, ida_->y, ida_->yp, IDA_NORMAL), "IDASolve");
  long steps = 0;
  IDAGetNumSteps(ida_->mem, &steps);
  internal_steps_ = steps;
  for (Eigen::Index i = 0; i < n; ++i) {
    q_(i) = y[2 * i];
    v_(i) = y[2 * i + 1];
  }
  t_ = t_start_ + dt;
  R0_ = R1_;
}

std::vector<double> DirectIntegrator::state() const {
  std::vector<double> s{t_};
  for (const auto* v : {&q_, &v_, &R0_}) s.insert(s.end(), v->data(), v->data() + v->size());
  return s;
}

void DirectIntegrator::set_state(const std::vector<double>& s) {
  const auto n = q_.size();
  if (s.size() != static_cast<std::size_t>(1 + 3 * n)) throw std::runtime_error("direct integrator: state of the wrong size");
  t_ = s[0];
  q_ = Eigen::Map<const Eigen::VectorXd>(s.data() + 1, n);
  v_ = Eigen::Map<const Eigen::VectorXd>(s.data() + 1 + n, n);
  R0_ = Eigen::Map<const Eigen::VectorXd>(s.data() + 1 + 2 * n, n);
}

}  // namespace partita::structure

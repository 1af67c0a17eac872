#include "partita/coupling/acceleration.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace partita {
namespace {

class NoAcceleration final : public Accelerator {
 public:
  Eigen::VectorXd next(const Eigen::VectorXd&, const Eigen::VectorXd& y) override { return y; }
  void end_step() override {}
  void save(StateWriter&) const override {}
  void load(StateReader&) override {}
};

class ConstantRelaxation final : public Accelerator {
 public:
  explicit ConstantRelaxation(double omega) : omega_(omega) {}
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& y) override {
    return x + omega_ * (y - x);
  }
  void end_step() override {}
  void save(StateWriter&) const override {}
  void load(StateReader&) override {}

 private:
  double omega_;
};

class AitkenRelaxation final : public Accelerator {
 public:
  explicit AitkenRelaxation(double omega0) : omega0_(omega0), omega_(omega0) {}
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& y) override {
    const Eigen::VectorXd r = y - x;
    if (have_previous_) {
      const Eigen::VectorXd dr = r - previous_r_;
      const double denom = dr.squaredNorm();
      if (denom > 0.0) omega_ = -omega_ * previous_r_.dot(dr) / denom;
    } else {
      omega_ = omega0_;
    }
    previous_r_ = r;
    have_previous_ = true;
    return x + omega_ * r;
  }
  void end_step() override { have_previous_ = false; }
  void save(StateWriter& out) const override {
    out.f64(omega_);
    out.u64(have_previous_);
    out.vector(previous_r_);
  }
  void load(StateReader& in) override {
    omega_ = in.f64();
    have_previous_ = in.u64() != 0;
    previous_r_ = in.vector();
  }

 private:
  double omega0_;
  double omega_;
  bool have_previous_ = false;
  Eigen::VectorXd previous_r_;
};

class InterfaceQuasiNewton final : public Accelerator {
 public:
  explicit InterfaceQuasiNewton(const AccelerationOptions& o) : options_(o) {}

  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& y) override {
    const Eigen::VectorXd r = y - x;
    if (have_previous_) {
      current_.push_front({r - previous_r_, y - previous_y_});
    }
    previous_r_ = r;
    previous_y_ = y;
    have_previous_ = true;

    // Columns newest first: this step's, then those of the kept past steps.
    std::vector<const Column*> columns;
    for (const auto& c : current_) columns.push_back(&c);
    for (const auto& step : past_)
      for (const auto& c : step) columns.push_back(&c);
    if (static_cast<int>(columns.size()) > options_.max_columns) columns.resize(options_.max_columns);
    if (columns.empty()) return x + options_.omega * r;

    // Modified Gram-Schmidt on V (newest first); a column whose component orthogonal to
    // the kept ones is below filter*|column| adds nothing and is dropped (QR1 filter).
    const Eigen::Index n = r.size();
    std::vector<Eigen::VectorXd> q;
    std::vector<const Column*> kept;
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(columns.size()),
                                              static_cast<Eigen::Index>(columns.size()));
    for (const Column* c : columns) {
      Eigen::VectorXd v = c->dr;
      const double original = v.norm();
      std::vector<double> coeff;
      for (const auto& qi : q) {
        const double h = qi.dot(v);
        v -= h * qi;
        coeff.push_back(h);
      }
      const double rest = v.norm();
      if (original == 0.0 || rest < options_.filter * original) continue;
      const Eigen::Index j = static_cast<Eigen::Index>(q.size());
      for (Eigen::Index i = 0; i < j; ++i) R(i, j) = coeff[static_cast<std::size_t>(i)];
      R(j, j) = rest;
      q.push_back(v / rest);
      kept.push_back(c);
    }
    if (kept.empty()) return x + options_.omega * r;
    const Eigen::Index m = static_cast<Eigen::Index>(kept.size());
    // Solve R c = -Q^T r.
    Eigen::VectorXd rhs(m);
    for (Eigen::Index i = 0; i < m; ++i) rhs(i) = -q[static_cast<std::size_t>(i)].dot(r);
    const Eigen::VectorXd c =
        R.topLeftCorner(m, m).triangularView<Eigen::Upper>().solve(rhs);
    Eigen::VectorXd out = y;
    for (Eigen::Index i = 0; i < m; ++i) out += c(i) * kept[static_cast<std::size_t>(i)]->dw;
    (void)n;
    return out;
  }

  void end_step() override {
    if (options_.reuse > 0 && !current_.empty()) {
      past_.push_front(std::move(current_));
      while (static_cast<int>(past_.size()) > options_.reuse) past_.pop_back();
    }
    current_.clear();
    have_previous_ = false;
  }

  void save(StateWriter& out) const override {
    auto put = [&out](const std::deque<Column>& cols) {
      out.u64(cols.size());
      for (const auto& c : cols) {
        out.vector(c.dr);
        out.vector(c.dw);
      }
    };
    put(current_);
    out.u64(past_.size());
    for (const auto& step : past_) put(step);
    out.u64(have_previous_);
    out.vector(previous_r_);
    out.vector(previous_y_);
  }
  void load(StateReader& in) override {
    auto get = [&in]() {
      std::deque<Column> cols(static_cast<std::size_t>(in.u64()));
      for (auto& c : cols) {
        c.dr = in.vector();
        c.dw = in.vector();
      }
      return cols;
    };
    current_ = get();
    past_.resize(static_cast<std::size_t>(in.u64()));
    for (auto& step : past_) step = get();
    have_previous_ = in.u64() != 0;
    previous_r_ = in.vector();
    previous_y_ = in.vector();
  }

 private:
  struct Column {
    Eigen::VectorXd dr;  // difference of residuals
    Eigen::VectorXd dw;  // difference of H outputs
  };
  AccelerationOptions options_;
  std::deque<Column> current_;
  std::deque<std::deque<Column>> past_;
  bool have_previous_ = false;
  Eigen::VectorXd previous_r_, previous_y_;
};

}  // namespace

std::unique_ptr<Accelerator> make_accelerator(const AccelerationOptions& o) {
  if (o.method == "none") return std::make_unique<NoAcceleration>();
  if (o.method == "constant") return std::make_unique<ConstantRelaxation>(o.omega);
  if (o.method == "aitken") return std::make_unique<AitkenRelaxation>(o.omega);
  if (o.method == "iqn-ils") return std::make_unique<InterfaceQuasiNewton>(o);
  throw std::invalid_argument("unknown acceleration method '" + o.method + "'");
}

Eigen::VectorXd extrapolate(const std::deque<Eigen::VectorXd>& h, int order) {
  if (h.empty()) throw std::invalid_argument("extrapolate: no accepted value yet");
  const int usable = std::min<int>(order, static_cast<int>(h.size()) - 1);
  switch (usable) {
    case 1: return 2.0 * h[0] - h[1];
    case 2: return 3.0 * h[0] - 3.0 * h[1] + h[2];
    default: return h[0];
  }
}

}  // namespace partita

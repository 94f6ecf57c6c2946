#include "flow/anderson.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "pamg/error.hpp"

namespace pamg::mps::flow {

Anderson::Anderson(std::size_t n, const AndersonParams& p, std::vector<double> weight)
    : n_(n), p_(p), w_(std::move(weight)) {
  if (n == 0) throw Error("anderson: the state is empty");
  if (p.depth < 1) throw Error("anderson: depth must be at least 1, got " + std::to_string(p.depth));
  if (!(p.condition_limit > 1.0)) throw Error("anderson: condition_limit must exceed 1");
  if (!(p.restart_growth > 1.0)) throw Error("anderson: restart_growth must exceed 1");
  if (w_.empty()) w_.assign(n, 1.0);
  if (w_.size() != n)
    throw Error("anderson: " + std::to_string(w_.size()) + " weights for a state of " + std::to_string(n));
  for (double w : w_)
    if (!(w > 0.0) || !std::isfinite(w)) throw Error("anderson: the weights must be positive and finite");
}

std::vector<double> Anderson::next(const std::vector<double>& x, const std::vector<double>& g) {
  if (x.size() != n_ || g.size() != n_)
    throw Error("anderson: next() got states of " + std::to_string(x.size()) + " and " + std::to_string(g.size()) +
                " entries, expected " + std::to_string(n_));
  std::vector<double> f(n_);
  double ff = 0.0;
  for (std::size_t i = 0; i < n_; ++i) f[i] = w_[i] * (g[i] - x[i]), ff += f[i] * f[i];
  residual_ = std::sqrt(ff);
  if (!std::isfinite(residual_)) throw Error("anderson: the residual is not finite");
  if (!f_prev_.empty()) {
    std::vector<double> df(n_), dg(n_);
    for (std::size_t i = 0; i < n_; ++i) df[i] = f[i] - f_prev_[i], dg[i] = g[i] - g_prev_[i];
    df_.push_back(std::move(df));
    dg_.push_back(std::move(dg));
    if (static_cast<int>(df_.size()) > p_.depth) df_.pop_front(), dg_.pop_front();
  }
  f_prev_ = f;
  g_prev_ = g;
  if (best_ == 0.0 || residual_ < best_) best_ = residual_;
  if (residual_ > p_.restart_growth * best_) {
    // The window led the iterates away: start again from the plain step.
    df_.clear(), dg_.clear();
    ++restarts_;
    best_ = residual_;
    return g;
  }
  const Eigen::Map<const Eigen::VectorXd> fv(f.data(), static_cast<Eigen::Index>(n_));
  while (!df_.empty()) {
    const auto k = static_cast<Eigen::Index>(df_.size());
    Eigen::MatrixXd a(static_cast<Eigen::Index>(n_), k);
    for (Eigen::Index j = 0; j < k; ++j)
      a.col(j) = Eigen::Map<const Eigen::VectorXd>(df_[static_cast<std::size_t>(j)].data(), a.rows());
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
    const Eigen::VectorXd d = qr.matrixQR().diagonal().cwiseAbs().head(k);
    // The diagonal's spread bounds the condition from below: a column nearly in the span of
    // the others (or zero) gives a tiny |R_jj| and a step of huge coefficients.
    if (!(d.minCoeff() > 0.0) || d.maxCoeff() / d.minCoeff() > p_.condition_limit) {
      df_.pop_front(), dg_.pop_front();
      ++dropped_;
      continue;
    }
    const Eigen::VectorXd gamma = qr.solve(fv);
    std::vector<double> out = g;
    for (Eigen::Index j = 0; j < k; ++j) {
      const auto& dg = dg_[static_cast<std::size_t>(j)];
      for (std::size_t i = 0; i < n_; ++i) out[i] -= gamma[j] * dg[i];
    }
    return out;
  }
  return g;
}

}  // namespace pamg::mps::flow

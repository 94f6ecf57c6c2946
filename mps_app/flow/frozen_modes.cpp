#include "flow/frozen_modes.hpp"

#include <algorithm>
#include <complex>
#include <numeric>
#include <string>

#include "pamg/error.hpp"

namespace pamg::mps::flow {

template <int D>
FrozenModes frozen_modes(FlowSolver<D>& solver, const std::vector<Vec<D>>& layout, const std::vector<double>& weight,
                         const std::vector<double>& start, int steps) {
  const std::size_t n = weight.size();
  if (n != (D + 1) * layout.size() || start.size() != n || steps < 1)
    throw Error("flow: frozen_modes got " + std::to_string(weight.size()) + " weights and " +
                std::to_string(start.size()) + " start values for " + std::to_string(layout.size()) +
                " particles, " + std::to_string(steps) + " steps");
  const auto N = static_cast<Eigen::Index>(n);
  // step(s) in weighted coordinates.
  auto step = [&](const Eigen::VectorXd& y) {
    std::vector<double> s(n);
    for (std::size_t i = 0; i < n; ++i) s[i] = y[static_cast<Eigen::Index>(i)] / weight[i];
    set_frozen_state<D>(solver, layout, s);
    frozen_step<D>(solver, layout);
    const auto g = frozen_state<D>(solver);
    Eigen::VectorXd r(N);
    for (std::size_t i = 0; i < n; ++i) r[static_cast<Eigen::Index>(i)] = g[i] * weight[i];
    return r;
  };
  const Eigen::VectorXd c = step(Eigen::VectorXd::Zero(N));
  const double scale = c.norm() > 0.0 ? c.norm() : 1.0;
  std::vector<Eigen::VectorXd> V;
  V.reserve(static_cast<std::size_t>(steps) + 1);
  V.push_back(Eigen::Map<const Eigen::VectorXd>(start.data(), N));
  if (!(V[0].norm() > 0.0)) throw Error("flow: frozen_modes' start vector is zero");
  V[0].normalize();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(steps + 1, steps);
  int m = 0;
  for (; m < steps; ++m) {
    Eigen::VectorXd w = (step(scale * V[static_cast<std::size_t>(m)]) - c) / scale;
    for (int pass = 0; pass < 2; ++pass)
      for (int i = 0; i <= m; ++i) {
        const double h = V[static_cast<std::size_t>(i)].dot(w);
        H(i, m) += h;
        w -= h * V[static_cast<std::size_t>(i)];
      }
    H(m + 1, m) = w.norm();
    if (H(m + 1, m) < 1e-12 * H.col(m).norm()) {  // an invariant subspace: the pairs are exact
      ++m;
      break;
    }
    V.push_back(w / H(m + 1, m));
  }
  FrozenModes r;
  r.steps = m;
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(H.topLeftCorner(m, m));
  const Eigen::VectorXcd lambda = eig.eigenvalues();
  const Eigen::MatrixXcd Y = eig.eigenvectors();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(m));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return std::abs(lambda[a]) > std::abs(lambda[b]); });
  r.values.resize(m);
  r.residuals.resize(m);
  r.vectors = Eigen::MatrixXcd::Zero(N, m);
  for (int k = 0; k < m; ++k) {
    const auto j = order[static_cast<std::size_t>(k)];
    Eigen::VectorXcd y = Y.col(j);
    y /= y.norm();
    r.values[k] = lambda[j];
    r.residuals[k] = std::abs(H(m, m - 1)) * std::abs(y[m - 1]);
    for (int i = 0; i < m; ++i) r.vectors.col(k) += y[i] * V[static_cast<std::size_t>(i)].cast<std::complex<double>>();
    const double norm = r.vectors.col(k).norm();
    if (norm > 0.0) r.vectors.col(k) /= norm;
  }
  return r;
}

ModePlace mode_place(int dim, const Eigen::VectorXcd& x, const std::vector<double>& distance,
                     const std::vector<double>& limits) {
  const auto per = static_cast<std::size_t>(dim + 1);
  if (static_cast<std::size_t>(x.size()) != per * distance.size())
    throw Error("flow: mode_place got " + std::to_string(x.size()) + " entries for " +
                std::to_string(distance.size()) + " particles");
  ModePlace r;
  r.within.assign(limits.size(), 0.0);
  double total = 0.0, best = -1.0;
  for (std::size_t i = 0; i < distance.size(); ++i) {
    double share = 0.0;
    for (std::size_t k = 0; k < per; ++k) share += std::norm(x[static_cast<Eigen::Index>(per * i + k)]);
    const double p = std::norm(x[static_cast<Eigen::Index>(per * i + per - 1)]);
    total += share;
    r.pressure += p;
    for (std::size_t l = 0; l < limits.size(); ++l)
      if (distance[i] <= limits[l]) r.within[l] += share;
    if (share > best) best = share, r.largest = i;
  }
  if (total > 0.0) {
    r.pressure /= total;
    for (auto& w : r.within) w /= total;
  }
  return r;
}

template FrozenModes frozen_modes<2>(FlowSolver<2>&, const std::vector<Vec<2>>&, const std::vector<double>&,
                                     const std::vector<double>&, int);
template FrozenModes frozen_modes<3>(FlowSolver<3>&, const std::vector<Vec<3>>&, const std::vector<double>&,
                                     const std::vector<double>&, int);

}  // namespace pamg::mps::flow

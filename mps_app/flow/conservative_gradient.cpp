#include "flow/conservative_gradient.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "flow/conservative_preconditioner.hpp"

#include "pamg/error.hpp"
#include "pamg/particles/lsmps.hpp"

namespace pamg::mps::flow {

namespace pp = pamg::particles;

std::string_view to_string(PressureForce f) { return f == PressureForce::conservative ? "conservative" : "lsmps"; }

PressureForce pressure_force_from(std::string_view name, std::string_view what) {
  if (name == "lsmps") return PressureForce::lsmps;
  if (name == "conservative") return PressureForce::conservative;
  throw Error(std::string(what) + " = '" + std::string(name) + "' is not one of lsmps, conservative");
}

namespace {

template <int D>
constexpr int conditions() { return moment_conditions<D>(); }

template <int D>
using Phi = MomentRow<D>;

template <int D>
Phi<D> phi(const pp::Vec<D>& r) { return moment_row<D>(r); }

// What the conditions ask: no first moment, the identity as second moment.
template <int D>
Phi<D> target() {
  Phi<D> t = Phi<D>::Zero();
  int k = D;
  for (int a = 0; a < D; ++a)
    for (int b = a; b < D; ++b) t[k++] = a == b ? 1.0 : 0.0;
  return t;
}

}  // namespace

template <int D>
ConservativeGradient<D> conservative_gradient(const pp::NeighborList& nbr, std::span<const pp::Vec<D>> all, index_t n,
                                              std::span<const pp::Vec<D>> gradient, double re, double l0,
                                              bool two_level) {
  const auto t0 = std::chrono::steady_clock::now();
  constexpr int K = conditions<D>();
  if (gradient.size() != static_cast<std::size_t>(nbr.size()) || static_cast<std::size_t>(nbr.rows) != all.size() ||
      n > nbr.rows)
    throw Error("conservative gradient: the coefficients, positions and neighbour list do not match");
  if (!(re > 0.0) || !(l0 > 0.0)) throw Error("conservative gradient: radius and spacing must be positive");
  const auto nnz = static_cast<std::size_t>(nbr.size());
  const auto un = static_cast<std::size_t>(n);
  ConservativeGradient<D> out;
  // The partner entry of each liquid pair (i in row j), -1 for a mirror or a one-sided pair.
  std::vector<offset_t> partner(nnz, -1);
  std::vector<double> a0(nnz, 0.0), s(nnz, 0.0);
  std::vector<pp::Vec<D>> r(nnz);  // (x_j - x_i) / l0
  for (index_t i = 0; i < n; ++i)
    for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) {
      const auto sq = static_cast<std::size_t>(q);
      const index_t j = nbr.col[sq];
      const pp::Vec<D> d = all[static_cast<std::size_t>(j)] - all[static_cast<std::size_t>(i)];
      r[sq] = d / l0;
      s[sq] = pp::lsmps_weight(d.norm(), re);
      if (j < n) {
        const auto row = nbr.of(j);
        const auto it = std::lower_bound(row.begin(), row.end(), i);
        if (it != row.end() && *it == i) partner[sq] = nbr.row_ptr[j] + (it - row.begin());
      }
    }
  for (index_t i = 0; i < n; ++i)
    for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) {
      const auto sq = static_cast<std::size_t>(q);
      const double rr = r[sq].squaredNorm();
      // g in 1/l0 times r in l0: the weight in 1/l0^2.
      const double own = l0 * gradient[sq].dot(r[sq]) / rr;
      if (partner[sq] < 0) {
        a0[sq] = own;
        ++(nbr.col[sq] < n ? out.one_sided : out.wall_terms);
      } else if (nbr.col[sq] > i) {
        const auto sp = static_cast<std::size_t>(partner[sq]);
        a0[sq] = a0[sp] = 0.5 * (own + l0 * gradient[sp].dot(r[sp]) / rr);
        ++out.pairs;
      }
    }

  // Minimise sum_q (a_q - a0_q)^2 / s_q over the pairs under C a = t: a = a0 + S C^T lambda,
  // (C S C^T) lambda = t - C a0. delta_q = s_q (phi_q . lambda_i + phi_q' . lambda_j).
  using Block = Eigen::Matrix<double, K, K>;
  const auto delta = [&](const Eigen::VectorXd& lambda, std::size_t i, std::size_t q) {
    double d = phi<D>(r[q]).dot(lambda.template segment<K>(static_cast<Eigen::Index>(K * i)));
    if (partner[q] >= 0) {
      const auto p = static_cast<std::size_t>(partner[q]);
      d += phi<D>(r[p]).dot(lambda.template segment<K>(static_cast<Eigen::Index>(K * nbr.col[q])));
    }
    return s[q] * d;
  };
  const auto apply = [&](const Eigen::VectorXd& lambda, Eigen::VectorXd& y) {
#pragma omp parallel for schedule(static)
    for (index_t i = 0; i < n; ++i) {
      Phi<D> acc = Phi<D>::Zero();
      for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) {
        const auto sq = static_cast<std::size_t>(q);
        acc += delta(lambda, static_cast<std::size_t>(i), sq) * phi<D>(r[sq]);
      }
      y.template segment<K>(static_cast<Eigen::Index>(K * i)) = acc;
    }
  };
  const Eigen::Index size = static_cast<Eigen::Index>(K * un);
  Eigen::VectorXd b(size), lambda = Eigen::VectorXd::Zero(size);
  std::vector<Block> inverse(un);
  for (std::size_t i = 0; i < un; ++i) {
    Phi<D> c = Phi<D>::Zero();
    Block m = Block::Zero();
    for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) {
      const auto sq = static_cast<std::size_t>(q);
      const Phi<D> f = phi<D>(r[sq]);
      c += a0[sq] * f;
      m += s[sq] * f * f.transpose();
    }
    b.template segment<K>(static_cast<Eigen::Index>(K * i)) = target<D>() - c;
    m.diagonal().array() += 1e-12 * (m.trace() + 1e-300);
    inverse[i] = m.completeOrthogonalDecomposition().pseudoInverse();
  }
  // Block-Jacobi, plus (two_level) the coarse solve on aggregates (flow/conservative_preconditioner.hpp).
  std::unique_ptr<MomentCoarseSpace<D>> coarse;
  if (two_level && n > 0) {
    std::vector<pp::Vec<D>> y(un);
    for (std::size_t i = 0; i < un; ++i) y[i] = all[i] / l0;
    // Cubes of 4 l0 (~45 particles): 389 iterations at 8.6x10^3 against 293 / 227 with 3 / 2.5 l0,
    // whose coarse factor takes as long again / 3.5 times the whole solve (session 16, weights16).
    coarse = std::make_unique<MomentCoarseSpace<D>>(nbr, n, y, r, s, partner, 4.0);
    out.coarse_bytes = coarse->memory_bytes();
    out.aggregates = coarse->aggregates();
  }
  const auto precondition = [&](const Eigen::VectorXd& x, Eigen::VectorXd& z) {
#pragma omp parallel for schedule(static)
    for (index_t i = 0; i < n; ++i) {
      const auto at = static_cast<Eigen::Index>(K * i);
      z.template segment<K>(at) = inverse[static_cast<std::size_t>(i)] * x.template segment<K>(at);
    }
    if (coarse)
      coarse->add_correction({x.data(), static_cast<std::size_t>(x.size())},
                             {z.data(), static_cast<std::size_t>(z.size())});
  };
  // Preconditioned conjugate gradients to 1e-12 of |b|, beta in the flexible form
  // z_new . (r_new - r_old) / (z_old . r_old) with r_new - r_old = -alpha w (the same for a fixed
  // preconditioner, robust to its rounding).
  Eigen::VectorXd res = b, z(size), dir(size), w(size);
  precondition(res, z);
  dir = z;
  double rz = res.dot(z);
  const double bnorm = b.norm(), stop = 1e-12 * bnorm;
  const int limit = 50000;
  while (res.norm() > stop && out.iterations < limit) {
    apply(dir, w);
    const double alpha = rz / dir.dot(w);
    lambda += alpha * dir;
    res -= alpha * w;
    precondition(res, z);
    const double beta = -alpha * z.dot(w) / rz;
    rz = res.dot(z);
    dir = z + beta * dir;
    ++out.iterations;
  }

  out.pair.assign(nnz, pp::Vec<D>::Zero());
  double c2 = 0.0, a2 = 0.0;
  for (index_t i = 0; i < n; ++i) {
    for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) {
      const auto sq = static_cast<std::size_t>(q);
      if (partner[sq] >= 0 && nbr.col[sq] < i) continue;  // set from the partner's row, the same value
      const double d = delta(lambda, static_cast<std::size_t>(i), sq), a = a0[sq] + d;
      out.pair[sq] = (a / l0) * r[sq];
      if (partner[sq] >= 0) out.pair[static_cast<std::size_t>(partner[sq])] = -out.pair[sq];
      c2 += d * d;
      a2 += a0[sq] * a0[sq];
    }
  }
  for (index_t i = 0; i < n; ++i) {
    Phi<D> cond = -target<D>();
    for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) {
      const auto sq = static_cast<std::size_t>(q);
      // a_q from the stored pair term: pair = (a / l0) r, so a = l0 pair.r / |r|^2.
      cond += (l0 * out.pair[sq].dot(r[sq]) / r[sq].squaredNorm()) * phi<D>(r[sq]);
    }
    out.residual = std::max(out.residual, cond.cwiseAbs().maxCoeff());
  }
  out.correction = a2 > 0.0 ? std::sqrt(c2 / a2) : 0.0;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!(out.residual < 1e-8))
    throw Error("conservative gradient: the rows' linear-consistency conditions are met only to " +
                std::to_string(out.residual) + " after " + std::to_string(out.iterations) +
                " iterations (a row without enough neighbours?)");
  return out;
}

template <int D>
void apply_conservative_gradient(const pp::NeighborList& nbr, const ConservativeGradient<D>& g, index_t n,
                                 std::span<const double> p, std::span<pp::Vec<D>> out) {
  if (g.pair.size() != static_cast<std::size_t>(nbr.size()) || p.size() != static_cast<std::size_t>(nbr.rows) ||
      out.size() != p.size())
    throw Error("conservative gradient: the weights or fields do not match the neighbour list");
#pragma omp parallel for schedule(static)
  for (index_t i = 0; i < nbr.rows; ++i) {
    pp::Vec<D> v = pp::Vec<D>::Zero();
    if (i < n)
      for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q)
        v += (p[static_cast<std::size_t>(nbr.col[static_cast<std::size_t>(q)])] + p[static_cast<std::size_t>(i)]) *
             g.pair[static_cast<std::size_t>(q)];
    out[static_cast<std::size_t>(i)] = v;
  }
}

template ConservativeGradient<2> conservative_gradient<2>(const pp::NeighborList&, std::span<const pp::Vec<2>>, index_t,
                                                          std::span<const pp::Vec<2>>, double, double, bool);
template ConservativeGradient<3> conservative_gradient<3>(const pp::NeighborList&, std::span<const pp::Vec<3>>, index_t,
                                                          std::span<const pp::Vec<3>>, double, double, bool);
template void apply_conservative_gradient<2>(const pp::NeighborList&, const ConservativeGradient<2>&, index_t,
                                             std::span<const double>, std::span<pp::Vec<2>>);
template void apply_conservative_gradient<3>(const pp::NeighborList&, const ConservativeGradient<3>&, index_t,
                                             std::span<const double>, std::span<pp::Vec<3>>);

}  // namespace pamg::mps::flow

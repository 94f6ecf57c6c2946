#include "flow/conservative_preconditioner.hpp"

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <unordered_map>

#include "pamg/error.hpp"

namespace pamg::mps::flow {

namespace pp = pamg::particles;

template <int D>
typename MomentCoarseSpace<D>::Basis MomentCoarseSpace<D>::basis(std::size_t i) const {
  Basis p = Basis::Zero();
  for (int a = 0; a < D; ++a) {
    p(a, a) = 1.0;                                                    // mu constant
    for (int b = 0; b < D; ++b) p(a, D + a * D + b) = offset_[i][b];  // mu linear
  }
  for (int k = D; k < K; ++k) p(k, D * D + k) = 1.0;  // nu constant
  return p;
}

template <int D>
MomentCoarseSpace<D>::MomentCoarseSpace(const pp::NeighborList& nbr, index_t n, std::span<const pp::Vec<D>> y,
                                        std::span<const pp::Vec<D>> r, std::span<const double> s,
                                        std::span<const offset_t> partner, double aggregate)
    : n_(n) {
  const auto nnz = static_cast<std::size_t>(nbr.size()), un = static_cast<std::size_t>(n);
  if (r.size() != nnz || s.size() != nnz || partner.size() != nnz || y.size() < un || n > nbr.rows || n <= 0 ||
      !(aggregate > 0.0))
    throw Error("conservative weights' coarse space: the pairs, weights, positions and neighbour list do not match");
  // Aggregates: the cubes of side `aggregate` (l0) the particles fall in.
  std::map<std::array<long long, D>, index_t> cube;
  of_.resize(un);
  for (std::size_t i = 0; i < un; ++i) {
    std::array<long long, D> key;
    for (int a = 0; a < D; ++a) key[static_cast<std::size_t>(a)] = static_cast<long long>(std::floor(y[i][a] / aggregate));
    const auto [it, added] = cube.try_emplace(key, static_cast<index_t>(cube.size()));
    of_[i] = it->second;
  }
  aggregates_ = static_cast<int>(cube.size());
  std::vector<pp::Vec<D>> centre(static_cast<std::size_t>(aggregates_), pp::Vec<D>::Zero());
  std::vector<double> count(centre.size(), 0.0);
  for (std::size_t i = 0; i < un; ++i) {
    centre[static_cast<std::size_t>(of_[i])] += y[i];
    count[static_cast<std::size_t>(of_[i])] += 1.0;
  }
  offset_.resize(un);
  for (std::size_t i = 0; i < un; ++i) {
    const auto g = static_cast<std::size_t>(of_[i]);
    offset_[i] = y[i] - centre[g] / count[g];
  }
  // P^T A P = sum over liquid pairs of s c c^T (c = P_i^T phi_q + P_j^T phi_q', placed in the
  // two aggregates) plus s u u^T over the wall terms and one-sided pairs, in M x M blocks.
  using Block = Eigen::Matrix<double, M, M>;
  using Coarse = Eigen::Matrix<double, M, 1>;
  std::vector<std::unordered_map<index_t, Block>> blocks(static_cast<std::size_t>(aggregates_));
  const auto add = [&](index_t g, index_t h, const Coarse& u, const Coarse& v, double w) {
    auto [it, added] = blocks[static_cast<std::size_t>(g)].try_emplace(h, Block::Zero());
    it->second.noalias() += w * u * v.transpose();
  };
  for (index_t i = 0; i < n; ++i) {
    const Basis pi = basis(static_cast<std::size_t>(i));
    for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) {
      const auto sq = static_cast<std::size_t>(q);
      const index_t j = nbr.col[sq];
      const Coarse u = pi.transpose() * moment_row<D>(r[sq]);
      const index_t g = of_[static_cast<std::size_t>(i)];
      if (partner[sq] < 0) {
        add(g, g, u, u, s[sq]);
        continue;
      }
      if (j < i) continue;  // the pair once, from its lower row
      const Coarse v = basis(static_cast<std::size_t>(j)).transpose() *
                       moment_row<D>(r[static_cast<std::size_t>(partner[sq])]);
      const index_t h = of_[static_cast<std::size_t>(j)];
      if (g == h) {
        add(g, g, u + v, u + v, s[sq]);
      } else {
        add(g, g, u, u, s[sq]);
        add(h, h, v, v, s[sq]);
        add(g, h, u, v, s[sq]);
        add(h, g, v, u, s[sq]);
      }
    }
  }
  std::vector<Eigen::Triplet<double>> triplets;
  double trace = 0.0;
  for (int g = 0; g < aggregates_; ++g)
    for (const auto& [h, b] : blocks[static_cast<std::size_t>(g)]) {
      if (h == g) trace += b.trace();
      for (int a = 0; a < M; ++a)
        for (int c = 0; c < M; ++c)
          if (b(a, c) != 0.0) triplets.emplace_back(M * g + a, M * h + c, b(a, c));
    }
  blocks.clear();
  // A tiny shift keeps an aggregate of fewer than D + 1 independent points (its linear modes
  // dependent) factorisable; such a direction's right-hand side is zero anyway (P^T x).
  const int size = M * aggregates_;
  const double shift = 1e-10 * trace / size;
  for (int k = 0; k < size; ++k) triplets.emplace_back(k, k, shift);
  Eigen::SparseMatrix<double> a(size, size);
  a.setFromTriplets(triplets.begin(), triplets.end());
  nonzeros_ = static_cast<double>(a.nonZeros());
  factor_.compute(a);
  if (factor_.info() != Eigen::Success)
    throw Error("conservative weights' coarse space: the coarse matrix (" + std::to_string(size) +
                " unknowns) could not be factorised");
  nonzeros_ += static_cast<double>(factor_.matrixL().nestedExpression().nonZeros());
  coarse_.resize(size);
}

template <int D>
void MomentCoarseSpace<D>::add_correction(std::span<const double> x, std::span<double> z) {
  const auto un = static_cast<std::size_t>(n_);
  if (x.size() != K * un || z.size() != x.size())
    throw Error("conservative weights' coarse space: the residual does not hold " + std::to_string(K) +
                " conditions a row");
  coarse_.setZero();
  for (std::size_t i = 0; i < un; ++i) {
    const Eigen::Map<const MomentRow<D>> xi(x.data() + K * i);
    coarse_.template segment<M>(M * of_[i]) += basis(i).transpose() * xi;
  }
  const Eigen::VectorXd e = factor_.solve(coarse_);
  for (std::size_t i = 0; i < un; ++i) {
    Eigen::Map<MomentRow<D>> zi(z.data() + K * i);
    zi += basis(i) * e.template segment<M>(M * of_[i]);
  }
}

template <int D>
double MomentCoarseSpace<D>::memory_bytes() const {
  return 12.0 * nonzeros_ + static_cast<double>(of_.size()) * (4.0 + 8.0 * D);
}

template class MomentCoarseSpace<2>;
template class MomentCoarseSpace<3>;

}  // namespace pamg::mps::flow

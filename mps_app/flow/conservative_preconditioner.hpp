#pragma once
// The preconditioner of the conservative weights' multipliers (flow/conservative_gradient.cpp).
// The normal equations (C S C^T) lambda = t - C a0 couple the rows through their pairs: a liquid
// pair's weight moves by delta_q = s_q (r_q . (mu_i - mu_j) + m_q : (nu_i + nu_j)), mu the first
// moments' multipliers, nu the second's, m_q = r_q r_q^T. A smooth mu with nu = sym(grad mu) / 2
// makes delta_q vanish to third order in r_q, so these modes have an energy of fourth order
// (a biharmonic's): block-Jacobi alone needs iterations that grow fast with the layout's width
// (912 at 8.5x10^3, 2954 at 3x10^4: session 16), and a multigrid on mu alone (a graph Laplacian)
// does not reach them (607 at 8.5x10^3, session 16, weights16). Here block-Jacobi on each row's
// K x K block plus, added, an exact coarse solve on aggregates (cubes of `aggregate` l0) with
// those modes as coarse space: per aggregate mu linear (D + D^2) and nu constant (D(D+1)/2),
// whose coarse matrix P^T A P is summed pair by pair and factorised once (sparse LDL^T): 389 /
// 651 iterations at 8.6x10^3 / 3.0x10^4 (the iterations still grow, as the width^1.2).
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <span>
#include <vector>

#include "pamg/particles/neighbors.hpp"

namespace pamg::mps::flow {

// A row's conditions on a pair's weight, r in l0: the first moment r (D) and the second r r^T
// (its D(D+1)/2 distinct entries).
template <int D>
constexpr int moment_conditions() { return D + D * (D + 1) / 2; }

template <int D>
using MomentRow = Eigen::Matrix<double, moment_conditions<D>(), 1>;

template <int D>
MomentRow<D> moment_row(const particles::Vec<D>& r) {
  MomentRow<D> f;
  int k = 0;
  for (int a = 0; a < D; ++a) f[k++] = r[a];
  for (int a = 0; a < D; ++a)
    for (int b = a; b < D; ++b) f[k++] = r[a] * r[b];
  return f;
}

template <int D>
class MomentCoarseSpace {
 public:
  static constexpr int K = moment_conditions<D>();
  static constexpr int M = D + D * D + D * (D + 1) / 2;  // coarse unknowns per aggregate
  // y: the liquid positions in l0 (first n used); nbr: rows i < n; r[q] = (x_j - x_i) / l0,
  // s[q] the kernel weight, partner[q] the entry of i in row j (two-sided liquid pair) or -1.
  MomentCoarseSpace(const particles::NeighborList& nbr, index_t n, std::span<const particles::Vec<D>> y,
                    std::span<const particles::Vec<D>> r, std::span<const double> s,
                    std::span<const offset_t> partner, double aggregate = 4.0);
  // z += P (P^T A P)^{-1} P^T x (x and z of K entries a row).
  void add_correction(std::span<const double> x, std::span<double> z);
  int aggregates() const { return aggregates_; }
  double memory_bytes() const;

 private:
  using Basis = Eigen::Matrix<double, K, M>;
  Basis basis(std::size_t i) const;  // P_i: row i's K multipliers from its aggregate's M
  index_t n_ = 0;
  int aggregates_ = 0;
  std::vector<index_t> of_;                 // particle -> aggregate
  std::vector<particles::Vec<D>> offset_;   // y_i - the aggregate's centre
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor_;
  Eigen::VectorXd coarse_;
  double nonzeros_ = 0.0;
};

}  // namespace pamg::mps::flow

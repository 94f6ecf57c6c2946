#pragma once
// Quality-controlled pairwise aggregation (Napov & Notay 2012, "An algebraic multigrid method
// with guaranteed convergence rate", SIAM J. Sci. Comput. 34(2), A1079-A1109; the pairing of
// Notay's AGMG). A pair {i, j} is formed only when its quality mu({i, j}) is below kappa_bar;
// mu bounds the two-grid condition number contributed by that aggregate, so rejecting bad
// pairs (across a weak anisotropic coupling, against a strong convection) keeps the
// hierarchy's convergence independent of the problem size where plain pairing drifts.
#include <span>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/csr.hpp"
#include "pamg/params.hpp"

namespace pamg {

// The quality of the pair {i, j} from the entries of the symmetric part of the matrix:
// a_ii, a_jj, a_ij and the row sums t_i = a_ii - s_i, s_i = -sum_{k != i} a_ik (for the second
// pass: the sums over the members of each pair of the level's row sums, so that couplings to
// rows left out of aggregation count as in the fine matrix); a negative t counts as zero.
// Infinity for a pair whose local matrix is not positive definite (never formed).
double pair_quality(double a_ii, double a_jj, double a_ij, double t_i, double t_j);

// t_i = sum_j (a_ij + a_ji) / 2: the row sums of the symmetric part of A.
std::vector<double> symmetric_row_sums(const CsrView& a, bool symmetric);

// The sums of `values` over the members of each aggregate (length agg.count).
std::vector<double> aggregate_sums(const Aggregates& agg, std::span<const double> values);

// The exact quality mu(G) of an aggregate of m rows (the definition above, any m, the pair
// formula for m = 2): a_g is A_G (m x m, row-major: the symmetric part on G with the couplings
// leaving G moved onto the diagonal), d the diagonal of the matrix on G, t the row sums.
// Infinity when A_G is not positive definite off the constant. Meant for the few rows of one
// aggregate (dense, O(m^3)).
double aggregate_quality(std::span<const double> a_g, std::span<const double> d,
                         std::span<const double> t);

// What a later pass needs to test the union of two aggregates exactly
// (AggregationParams::exact_quality, AGMG's check of its aggregates of 4): the level's
// symmetric part, diagonal and row sums, and the level's rows that make up each row of the
// matrix being paired (members[members_ptr[c] .. members_ptr[c + 1]) for row c).
struct QualityLevel {
  CsrView s;
  std::span<const double> diag;
  std::span<const double> row_sums;
  std::span<const index_t> members_ptr;
  std::span<const index_t> members;
};

// mu of the aggregate made of the level rows `rows` (distinct), from the level's entries.
double level_aggregate_quality(const QualityLevel& level, std::span<const index_t> rows);

// The level data of exact_quality for one level: built from the level matrix before its first
// pass; level(passes) composes the passes made so far into the members of each row of the
// matrix the next pass pairs.
class ExactQuality {
 public:
  ExactQuality(const CsrView& a, bool symmetric, std::span<const double> row_sums);
  QualityLevel level(std::span<const Aggregates> passes);

 private:
  CsrMatrix sym_;  // the symmetric part when A is not symmetric
  CsrView s_;
  std::vector<double> diag_, row_sums_;
  std::vector<index_t> members_ptr_, members_;
};

// One pass of quality pairing on A (a level matrix, or the pair matrix of the first pass):
// rows in their natural order, each unmarked row i is paired with the unmarked neighbour j of
// smallest mu({i, j}) when that is below p.quality_bound, else it stays a singleton.
// row_sums: t of the rows of A as above (symmetric_row_sums for a level's first pass).
// exclude_dominant, symmetric and p.block_rows as for pairwise_aggregation: dominant rows stay
// out; pairs never cross a block of p.block_rows rows, and blocks pair in parallel with the
// same aggregates at any thread count.
// level (a later pass with AggregationParams::exact_quality): each candidate j is judged by the
// exact mu of the union of i's and j's level rows instead of the pair formula on A.
Aggregates quality_aggregation(const CsrView& a, const AggregationParams& p, bool exclude_dominant,
                               bool symmetric, std::span<const double> row_sums,
                               const QualityLevel* level = nullptr);

// quality_aggregation(a, p, exclude_dominant, true, symmetric_row_sums(a, true)) for a symmetric
// A, with row_sums = symmetric_row_sums(a, true) made by the pass's own scan of the rows (one
// pass over A fewer: about one fine SpMV on the seed's matrix). The same aggregates and sums.
Aggregates quality_aggregation_with_sums(const CsrView& a, const AggregationParams& p,
                                         bool exclude_dominant, std::vector<double>& row_sums);

}  // namespace pamg

#pragma once
// The numbering of a coarse level (docs/solver.md, "Session 11: the coarse numbering").
//
// The pairing numbers each level's aggregates in the order of their first fine row. The coarse
// matrices are then read by the K-cycle's sweeps and products far more often than their size
// suggests (level 1 twice per application, level 4 sixteen times), so the order of their rows
// and columns decides how their gathers of x hit the cache. These functions give a level
// another order and apply it to the coarse matrix and to the aggregates that define it, so that
// the hierarchy stays the same operator up to a permutation of every coarse level.
#include <span>
#include <string_view>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/csr.hpp"
#include "pamg/params.hpp"

namespace pamg {

std::string_view to_string(CoarseNumbering k);
// Throws pamg::Error listing the accepted names ("first-row", "centroid", "rcm").
CoarseNumbering parse_coarse_numbering(std::string_view s);

// new_to_old[r] = the row of a that becomes row r. CoarseNumbering::first_row: the identity.
// CoarseNumbering::rcm: reverse Cuthill-McKee on a's pattern (each connected component from a
// pseudo-peripheral row, neighbours in increasing degree), so that a row's columns lie close to
// it. The pattern must be symmetric for the bandwidth argument (not for correctness).
// CoarseNumbering::centroid needs the level's aggregates and is centroid_order's.
std::vector<index_t> coarse_order(const CsrView& a, CoarseNumbering kind);

// The aggregates of agg (fine row -> coarse row, the composition of a level's passes) in the
// order of the mean index of their fine rows, ties by their number: new_to_old.
std::vector<index_t> centroid_order(const Aggregates& agg);

// P A P^T with P the permutation new_to_old (row r of the result is row new_to_old[r] of a,
// column new_to_old[c] becomes c), columns sorted in every row. Throws pamg::Error when
// new_to_old is not a permutation of a's rows or a is not square.
CsrMatrix permute_symmetric(const CsrView& a, std::span<const index_t> new_to_old);

// Aggregate numbers c of pass become old_to_new[c] (rows outside every aggregate stay -1), where
// old_to_new is the inverse of new_to_old.
void renumber_aggregates(Aggregates& pass, std::span<const index_t> new_to_old);

// The hierarchy's hook: the order of kind for the coarse matrix that passes lead to, applied to
// it and to the last pass's aggregate numbers.
void number_coarse_level(CoarseNumbering kind, std::vector<Aggregates>& passes, CsrMatrix& coarse);

// Locality of a matrix's gathers, for pamg-bench coarse-locality: the mean |i - j| over the
// off-diagonal entries, and per entry the 64-byte lines of a double x that a row touches for the
// first time within the row (1 = every entry its own line; 8 consecutive columns share one).
struct GatherLocality {
  double mean_offset = 0;
  double lines_per_entry = 0;
  double far_fraction = 0;  // entries with |i - j| > 4096 (x beyond a 32 KB window of double)
};
GatherLocality gather_locality(const CsrView& a);

}  // namespace pamg

#pragma once
// Pairwise aggregation (Notay 2010, "An aggregation-based algebraic multigrid method", ETNA 37;
// Napov & Notay 2012, SISC 34) and the Galerkin coarse matrix of piecewise-constant prolongation.
#include <cstdint>
#include <span>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/params.hpp"

namespace pamg {

// aggregate[i] = coarse index of fine row i, or -1 for a row left out of aggregation (strongly
// diagonally dominant rows: the smoother alone handles them).
struct Aggregates {
  std::vector<index_t> aggregate;
  index_t count = 0;  // number of coarse rows
};

// One pass of pairwise matching: strong couplings from the symmetrised negative off-diagonal
// entries (so non-symmetric matrices work), rows taken in order of fewest unmarked strongly
// coupled neighbours, each paired with its strongest unmarked negative coupling.
// exclude_dominant: apply the diagonal-dominance test (first pass on a level only).
// symmetric: the caller knows A is symmetric (skips forming (A + A^T)/2); a Galerkin matrix of a
// symmetric matrix is symmetric, so the hierarchy tests once.
Aggregates pairwise_aggregation(const CsrView& a, const AggregationParams& p,
                                bool exclude_dominant, bool symmetric);

// The block size Hierarchy::build pairs a coarse level's pass of `rows` rows in: block_rows,
// except where block_rows would cut it into fewer than three blocks and it is large enough for
// a parallel pass (more than detail::kParallelRows rows, parallel.hpp): there a quarter of the
// rows, at least 16 384 (never more than block_rows), so that the coarse levels pair in four
// blocks on two threads instead of one or two. The finest level keeps block_rows (at 10^5 rows
// four blocks there changed 8 of the suite's 24 iteration counts, session 13). It depends on
// the rows and block_rows alone, never on the thread count. block_rows <= 0: returned as it is.
index_t pairing_block_rows(index_t rows, index_t block_rows);

// The row blocks of the parallel pairing (AggregationParams::block_rows): starts[b] is the first
// row of block b, starts.back() = rows. block_rows = 0 or >= rows: one block. Otherwise each cut
// is placed within block_rows / 4 of its multiple of block_rows where the fewest entries of S
// (a matrix of symmetric pattern, the one paired) couple rows before it to rows after it,
// nearest the multiple among equals: a natural grid ordering is then cut between grid lines or
// planes, and each block pairs as a subdomain would, without a seam through its aggregates.
std::vector<index_t> pairing_block_starts(const CsrView& s, index_t block_rows);

// The symmetric part (A + A^T)/2, rows sorted by column.
CsrMatrix symmetric_part(const CsrView& a);

// An FNV-1a hash of the aggregate numbers and the count: compares the aggregates of two builds
// or thread counts without keeping them (tests/amg/test_pairing_identity.cpp,
// pamg-bench-pairing).
std::uint64_t aggregates_hash(const Aggregates& a);

// Composes two levels of aggregation: result[i] = second[first[i]].
Aggregates compose(const Aggregates& first, const Aggregates& second);

// A_c = P^T A P with P the piecewise-constant prolongation of the aggregates: each coarse entry
// is the sum of the fine entries between two aggregates; excluded rows and columns drop out.
CsrMatrix galerkin(const CsrView& a, const Aggregates& agg);

}  // namespace pamg

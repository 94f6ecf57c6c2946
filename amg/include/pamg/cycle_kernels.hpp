#pragma once
// The fused kernels of the K-cycle (kcycle.cpp): each replaces a sequence of passes over a level
// by one. Public so that tests can hold each against the sequence it replaces
// (tests/amg/test_cycle_kernels.cpp); docs/solver.md, "Cost of one K-cycle", has the measurements.
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/huge_vector.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/vector_ops.hpp"

namespace pamg {

// The residual after the first forward sweep, restricted, as one product.
// A forward Gauss-Seidel sweep from x = 0 solves (D + L) x = b, L the entries whose column the
// sweep relaxes before their row; so afterwards b - A x = -U x, U the entries relaxed after their
// row (a later row of the same block, or a block later in the sweep: the order of sb.blocks), and
// the restricted residual is rc = -(P^T U) x. P^T U has one row per aggregate, the later
// entries of its rows (columns not merged: see restricted_upper): on the seed's MPS matrix 46 %
// of A's entries, read once in place of A (the residual), of the fine residual vector written
// and gathered again (the restriction).
// Storage of the restricted upper parts: detail::HugeVector (huge_vector.hpp); building the
// arrays (48 MB at 10^6 rows) in 4 kB pages cost more than filling them: 0.14 s against 4 ms.

struct RestrictedUpper {
  index_t rows = 0, cols = 0;  // aggregates x fine rows
  detail::HugeVector<offset_t> row_ptr;
  detail::HugeVector<index_t> col;
  detail::HugeVector<double> val;    // the aggregate's rows' entries of -U, in member order
  detail::HugeVector<float> val32;  // the values in single precision (then val is empty)
  // Compact columns (restricted_upper with compact_columns, when every one fits): entry e of
  // row c has column base[c] + col16[e], and col is empty. 2 bytes an entry instead of 4: on
  // the seed 14 MB less to fault in at level 0 and to read in every restricted residual.
  detail::HugeVector<std::int16_t> col16;
  detail::HugeVector<index_t> base;  // per row, its first aggregate member (col16 only)
  offset_t nnz() const { return row_ptr.empty() ? 0 : row_ptr.back(); }
  index_t column(offset_t e, index_t c) const {  // entry e's column, e in row c
    return col16.empty() ? col[e] : base[c] + col16[e];
  }
  double bytes() const;  // one pass over it: values, columns, row pointers (and bases)
};
// val32: the level's values in single precision (the sweeps read them), or empty (double).
// members_ptr/members: the aggregates' fine rows (Level::members_ptr, Level::members).
// first_ranges (2 a.rows entries, or empty): also writes first_sweep_ranges(a, sb) there, from
// the same pass over the columns. compact_columns: col16 and base in place of col when every
// column lies within 2^15 - 1 of its aggregate's first member (the K-cycle's choice; the same
// entries, values and products bitwise).
RestrictedUpper restricted_upper(const CsrView& a, std::span<const float> val32,
                                 const SmootherBlocks& sb, std::span<const index_t> members_ptr,
                                 std::span<const index_t> members,
                                 std::span<std::uint32_t> first_ranges = {},
                                 bool compact_columns = false);
// The parts of a K-cycle that follow the levels' patterns, handed from one cycle to the next
// across a remap (KCycle::release_parts, Hierarchy::remap, KCycle's constructor): a time step
// changes the fine pattern a little, so the colouring of the smoother's blocks mostly still
// separates every coupled pair of blocks and is kept, and the restricted upper parts are written
// in the remap's values pass (galerkin_values.cpp), which reads each aggregate's rows in the
// order restricted_upper() does, instead of a count pass and a copy pass of their own; their
// arrays keep their capacity (no new pages).
struct KCycleParts {
  std::vector<SmootherBlocks> blocks;  // per level; block_rows 0: to be coloured anew
  std::vector<RestrictedUpper> upper;  // per level: storage, and the part where upper_built
  std::vector<char> upper_built;       // upper[k] is restricted_upper() of level k as it is now
  // Per level: storage, and where upper_built the first sweep's ranges (first_sweep_ranges) of
  // level k as it is now, from the same values pass: the cycle's construction then does not
  // read the level again for them (17 % of a dam-break remap, docs/solver.md, session 11).
  std::vector<detail::HugeVector<std::uint32_t>> first_ranges;
  // Per level: the line smoother was on and level k had no lines (find_lines kept none, or
  // the cycle before inherited that). The next cycle keeps the decision, as the remap keeps
  // the aggregates, instead of searching again: on the dam break's MPS rows the search never
  // keeps a line and was 92 % of the cycle's construction after a remap, a third of the remap
  // (docs/solver.md, session 12). A full setup decides afresh.
  std::vector<char> lines_absent;
};

// rc = -(P^T U) x: the restricted b - A x after the forward sweep from zero that produced x.
void restrict_after_forward_sweep(const RestrictedUpper& ru, std::span<const double> x,
                                  std::span<double> rc);

// x_i += c1 v_a + c2 d_a with a = aggregate[i] (rows outside every aggregate, a = -1, keep x_i;
// d empty: x_i += c1 v_a): the piecewise-constant prolongation of the coarse correction
// c1 v + c2 d added to x without forming the correction as a coarse vector. Bitwise equal to
// ec = c1 v + c2 d followed by x_i += ec_a.
void prolongate_add(std::span<const index_t> aggregate, double c1, std::span<const double> v,
                    double c2, std::span<const double> d, std::span<double> x);

// y = A x (values from val32 when not empty, else a.val), then out[p] = pairs[p].x . pairs[p].y
// summed in the fixed chunks of dots(); the pairs may read y. The product and the inner products
// that follow it in one pass (each chunk's y is still in cache): bitwise equal to the product
// followed by dots(). At most 8 pairs, each of a.rows entries.
void spmv_dots(const CsrView& a, std::span<const float> val32, std::span<const double> x,
               std::span<double> y, std::initializer_list<DotPair> pairs, double* out);

}  // namespace pamg

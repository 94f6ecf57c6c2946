#pragma once
// The values-only passes of Hierarchy::remap (hierarchy_remap.cpp): from one time step to the
// next the aggregates stay and, mostly, so does the coarse matrices' pattern; then a step needs
// neither galerkin()'s symbolic work (new arrays, a sort per coarse row) nor a separate pass for
// the float copies and 1/a_ii.
#include <cstdint>
#include <span>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/csr.hpp"
#include "pamg/cycle_kernels.hpp"

namespace pamg::detail {

// What one pass over a level found.
struct ValuesPass {
  bool pattern_tried = true;      // coarse was a pattern of as many rows as aggregates
  bool pattern_held = true;       // coarse's pattern was P^T A P's: its values are new
  index_t rows_changed = 0;       // the coarse rows whose pattern was not (when tried)
  bool positive_diagonal = true;  // every held coarse row's diagonal > 0 (when tried)
  bool fits_float = true;         // every value of the fine level is 0 or a normal float
  // With blocks and upper given: the blocks' colouring still separates every pair of blocks the
  // fine level couples, and upper is restricted_upper(a, val32, blocks, members) (built when
  // the colouring held and the values fit the precision of val32).
  bool blocks_held = false;
  bool upper_built = false;
  // With check: every row of the fine level passed validate()'s checks of its entries (columns
  // in range and increasing, values finite, a positive diagonal). When not, everything the pass
  // wrote is garbage, and the caller restores what it overwrote and throws validate()'s message.
  bool rows_valid = true;
};

// What level 0's pass needs to read the fine rows in their natural order (0..n-1) instead of
// aggregate by aggregate (galerkin_values_natural.cpp; on the dam break's matrix 1.3 ms less of
// a 3 ms pass, docs/history/solver-log.md "Session 15: ... (order15)"): made by a pass in
// aggregate order on these aggregates, for the next one. The dam break's fine pattern holds from
// step to step in nearly every row, so that the positions stay right; each one is checked as it
// is used (a stale one costs a search in its coarse row), the upper part's by each row's count.
struct NaturalLayout {
  index_t rows = -1;         // the fine rows it was made for; -1: none (Hierarchy::remap clears
  index_t coarse_rows = -1;  // it when the aggregates change)
  bool fused = false;        // the restricted upper part was made too (ustart, ucount, urp)
  bool single = false;       // ... in single precision
  std::vector<std::int32_t> pos;  // per fine entry: its term's position in coarse.val, or -1
  std::vector<offset_t> ustart;   // per fine row: its first entry in the restricted upper part
  std::vector<index_t> ucount;    // ... and how many it has
  std::vector<offset_t> urp;      // the upper part's row pointers
  void clear() { rows = coarse_rows = -1; }
};

// One pass over the fine level `a`, aggregate by aggregate (members_ptr/members: Level's, of
// `aggregate`): for every row its 1/a_ii into inv_diag (a.rows entries) and, unless val32 is
// empty, its values in single precision into val32 (a.nnz() entries); with try_pattern, the
// Galerkin sums P^T A P written in place into coarse's values when coarse's pattern is theirs
// (no entry missing, none left without a contribution: galerkin()'s pattern exactly), each sum in
// galerkin()'s order (fine row, then fine column), so the values are galerkin()'s bitwise. Row by
// row: changed (one entry per coarse row) says 1 where a row's pattern did not hold, and there
// coarse's values are garbage: the caller rebuilds those rows (patch_rows, galerkin_patch.hpp).
// Not tried (coarse not of nc rows, or changed not of nc entries): the caller builds coarse with
// galerkin().
// blocks, upper (both or neither; with try_pattern only): the smoother's blocks of the last
// K-cycle and the storage of the restricted upper part (KCycleParts), which the same loop fills
// in restricted_upper()'s order, so that it is restricted_upper()'s bitwise; the entries that
// cross blocks are checked against the colouring on the way. ranges (with blocks and upper, or
// null): resized to 2 a.rows and filled with first_sweep_ranges(a, *blocks) from the same test
// of each entry (valid where upper_built).
// check (with try_pattern, coarse of nc rows and changed of nc entries: the caller makes sure;
// and after validate_pointers(a)): the pass also validates each row's entries as it reads them
// (ValuesPass::rows_valid), so that a matrix handed over is read once, not once to validate and
// once for its values (Hierarchy::remap).
// natural (with check only, else ignored): the layout of the natural order. When it was made for
// this level (rows, coarse rows, upper part), the pass reads the rows in natural order, the same
// sums in the same order (each coarse entry from its member rows in increasing order, as the
// members are, then by column), so everything written is what the aggregate order writes; when
// it was not, or a row's upper count differs from the layout's, the pass runs in aggregate order
// and (serial, every coarse row held) makes the layout for the next call.
ValuesPass galerkin_values(const CsrView& a, std::span<const index_t> aggregate,
                           std::span<const index_t> members_ptr, std::span<const index_t> members,
                           bool try_pattern, CsrMatrix& coarse, std::span<unsigned char> changed,
                           std::span<float> val32, std::span<double> inv_diag,
                           const SmootherBlocks* blocks = nullptr,
                           RestrictedUpper* upper = nullptr,
                           HugeVector<std::uint32_t>* ranges = nullptr, bool check = false,
                           NaturalLayout* natural = nullptr);

// The same for a level without a coarser one (the coarsest): 1/a_ii and the float copy; returns
// whether every value fits a float.
bool level_values(const CsrView& a, std::span<float> val32, std::span<double> inv_diag);

// Level::members_ptr/members of agg: the rows of each aggregate, in increasing order.
void aggregate_members(const Aggregates& agg, std::vector<index_t>& ptr,
                       std::vector<index_t>& members);

}  // namespace pamg::detail

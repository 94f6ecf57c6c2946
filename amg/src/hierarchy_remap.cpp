// Hierarchy::remap: the aggregates of the last setup carried over to a matrix whose rows moved,
// appeared or disappeared (particles crossing the free surface of a dam break), so that a time
// step pays the Galerkin sums and the coarse factorisation but not the pairing.
#include <algorithm>
#include <memory>
#include <string>
#include <utility>

#include "galerkin_patch.hpp"
#include "galerkin_values.hpp"
#include "hierarchy_detail.hpp"
#include "large_arrays.hpp"
#include "matrix_survey.hpp"
#include "pamg/cycle_kernels.hpp"
#include "pamg/error.hpp"
#include "pamg/hierarchy.hpp"

namespace pamg {
namespace {

// Throws naming the first entry of old_row that is out of range or continues an old row a
// second time.
void check_map(std::span<const index_t> old_row, index_t rows, index_t old_rows) {
  if (old_row.size() != static_cast<std::size_t>(rows))
    throw Error("remap: the matrix has " + std::to_string(rows) + " rows but the row map has " +
                std::to_string(old_row.size()) + " entries (one per row: the old row or -1)");
  std::vector<index_t> seen(static_cast<std::size_t>(old_rows), -1);
  for (index_t i = 0; i < rows; ++i) {
    const index_t o = old_row[i];
    if (o < -1 || o >= old_rows)
      throw Error("remap: old_row[" + std::to_string(i) + "] = " + std::to_string(o) +
                  " is not -1 (a new row) nor one of the " + std::to_string(old_rows) +
                  " rows of the previous matrix");
    if (o < 0) continue;
    if (seen[o] >= 0)
      throw Error("remap: rows " + std::to_string(seen[o]) + " and " + std::to_string(i) +
                  " both continue old row " + std::to_string(o));
    seen[o] = i;
  }
}

// The aggregation of one level carried over: agg[i] from the old aggregate of old_row[i]; new
// rows join the aggregate of their strongest negative coupling (within the strength threshold of
// the setup) that already has one, else start their own; aggregates left empty are dropped and
// the rest renumbered in their old order, new ones after. next_old[c] = the old coarse row that
// coarse row c continues, or -1.
Aggregates carry(const CsrView& a, std::span<const index_t> old_row, const Aggregates& old,
                 const AggregationParams& p, std::vector<index_t>& next_old) {
  const index_t n = a.rows;
  constexpr index_t kUnset = -2;
  std::vector<index_t> agg(static_cast<std::size_t>(n));
  for (index_t i = 0; i < n; ++i) agg[i] = old_row[i] >= 0 ? old.aggregate[old_row[i]] : kUnset;
  index_t count = old.count;
  for (index_t i = 0; i < n; ++i) {
    if (agg[i] != kUnset) continue;
    double diag = 0, off = 0, most_negative = 0;
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      if (a.col[k] == i) {
        diag += a.val[k];
      } else {
        off += std::abs(a.val[k]);
        most_negative = std::min(most_negative, a.val[k]);
      }
    }
    // The setup's rule: strongly diagonally dominant rows stay out of aggregation.
    if (diag >= p.diagonal_dominance * off) {
      agg[i] = -1;
      continue;
    }
    index_t best = -1;
    double best_val = p.strength * most_negative;  // strong: a_ij <= beta min_k a_ik
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const index_t j = a.col[k];
      if (j != i && agg[j] >= 0 && a.val[k] <= best_val) {
        best_val = a.val[k];
        best = agg[j];
      }
    }
    agg[i] = best >= 0 ? best : count++;
  }
  // Drop the empty aggregates.
  std::vector<index_t> renumber(static_cast<std::size_t>(count), -1);
  for (index_t c : agg)
    if (c >= 0) renumber[c] = 0;
  next_old.clear();
  for (index_t c = 0; c < count; ++c)
    if (renumber[c] == 0) {
      renumber[c] = static_cast<index_t>(next_old.size());
      next_old.push_back(c < old.count ? c : -1);
    }
  Aggregates out;
  out.count = static_cast<index_t>(next_old.size());
  out.aggregate = std::move(agg);
  for (index_t& c : out.aggregate)
    if (c >= 0) c = renumber[c];
  return out;
}

// What the values pass left of level k's cycle parts: its colouring where it still holds, else
// none (coloured anew); its restricted upper part where built.
void mark_parts(KCycleParts& parts, int k, const detail::ValuesPass& pass) {
  const auto level = static_cast<std::size_t>(k);
  if (parts.upper_built.size() <= level) parts.upper_built.resize(level + 1, 0);
  parts.upper_built[level] = pass.upper_built;
  if (level < parts.blocks.size() && !pass.blocks_held) parts.blocks[level].block_rows = 0;
}

}  // namespace

bool Hierarchy::remap(const CsrView& a, std::span<const index_t> old_row, bool keep_coarse_factor,
                      KCycleParts* parts) {
  bool taken = false;
  return remap_matrix(a, old_row, keep_coarse_factor, parts, nullptr, taken);
}

bool Hierarchy::remap(CsrMatrix&& a, std::span<const index_t> old_row, bool keep_coarse_factor,
                      KCycleParts* parts) {
  bool taken = false;
  const bool ok = remap_matrix(a.view(), old_row, keep_coarse_factor, parts, &a, taken);
  if (!ok && taken) a = std::move(levels_[0].a);  // the caller's again, for its new setup
  return ok;
}

bool Hierarchy::remap_matrix(const CsrView& a, std::span<const index_t> old_row,
                             bool keep_coarse_factor, KCycleParts* parts, CsrMatrix* owned,
                             bool& taken) {
  const index_t old_rows = levels_[0].a.rows;
  check_map(old_row, a.rows, old_rows);
  std::vector<SetupPhase> profile;
  detail::PhaseTimer timer(profile);
  bool same_rows = a.rows == old_rows;  // this level's rows are the old ones, in order
  for (index_t i = 0; same_rows && i < a.rows; ++i) same_rows = old_row[i] == i;
  Level& fine = levels_[0];
  if (!same_rows && natural_ != nullptr) natural_->clear();  // level 0's aggregates change
  // Validates A; the symmetry test only when HierarchyParams::symmetry leaves it to us (the
  // dam break says symmetric: its PPE is by construction). Without the test, A is validated
  // into the spare matrix in the same pass (detail::validate_into), swapped in below: one read
  // of A where validate() and the copy were two (the dam break at 2e4 particles: 0.7 + 0.4 ms
  // of a 6.3 ms remap, docs/solver.md "Session 11"). A handed over needs no copy, and on the
  // old rows and aggregates not even that read: level 0's values pass checks each row
  // (`checked`), the new matrix taken only after it (docs/history/solver-log.md, "Session 15:
  // the dam break's reuse step").
  const bool given = params_.symmetry != Symmetry::automatic;
  const bool checked = owned != nullptr && given && same_rows && num_levels() > 1 &&
                       levels_[1].a.rows == fine.to_coarse.count &&
                       static_cast<index_t>(fine.members_ptr.size()) == fine.to_coarse.count + 1;
  bool symmetric = params_.symmetry == Symmetry::symmetric;
  if (checked) detail::validate_pointers(a);  // the rows' entries: in the values pass
  else if (owned != nullptr && given) validate(a);
  else if (given) detail::validate_into(a, spare_);
  else symmetric = checked_symmetry(a, false);
  timer.done(checked ? "validate_pointers" : "validate", -1);  // the profile tells which
  // Only now the hierarchy changes: a bad map or matrix above leaves it as it was. Copied into
  // the old arrays: no new pages while the matrix does not grow.
  auto take = [&] {
    fine.a = std::move(*owned);
    taken = true;
    symmetric_ = symmetric;
  };
  if (checked) {
    // Taken after level 0's pass below.
  } else if (owned != nullptr) {
    take();
  } else if (given) {
    std::swap(fine.a, spare_);  // the old matrix's arrays take the next remap's
  } else {
    fine.a.rows = a.rows;
    fine.a.cols = a.cols;
    detail::copy_large(fine.a.row_ptr, a.row_ptr);
    detail::copy_large(fine.a.col, a.col);
    detail::copy_large(fine.a.val, a.val);
  }
  if (!checked) symmetric_ = symmetric;
  timer.done("copy", -1);
  const index_t coarsest_rows = levels_.back().a.rows;  // before the remap
  const bool single = params_.single_precision_cycle;
  std::vector<index_t> map(old_row.begin(), old_row.end()), next;
  std::vector<unsigned char> changed;
  coarse_spare_.resize(static_cast<std::size_t>(num_levels()));
  // Per level: the aggregates carried over (unless the rows are the old ones: then they are),
  // the last step's coarse pattern renumbered as the coarse rows were, then one pass over the
  // level for its float copy, 1/a_ii and the coarse values in place on that pattern; the coarse
  // rows whose pattern changed are then rebuilt alone (galerkin_patch.hpp).
  auto natural_layout = [&] {
    if (natural_ == nullptr) natural_ = std::make_shared<detail::NaturalLayout>();
    return natural_.get();
  };
  auto values = [&](Level& l, const CsrView& m) {
    l.inv_diag.resize(static_cast<std::size_t>(m.rows));
    l.val32.resize(single ? static_cast<std::size_t>(m.nnz()) : 0);
  };
  for (int k = 0; k + 1 < num_levels(); ++k) {
    Level& l = levels_[k];
    Level& c = levels_[k + 1];
    CsrMatrix& spare = coarse_spare_[static_cast<std::size_t>(k) + 1];
    const bool check = checked && k == 0;  // A is not level 0's yet: it is read from the caller's
    CsrView view = check ? a : l.a.view();
    bool try_pattern = same_rows;
    if (!same_rows) {
      // The composed aggregates as one pass: a single Galerkin sum instead of one per pass.
      Aggregates agg = carry(view, map, l.to_coarse, params_.aggregation, next);
      if (agg.count == 0) return false;
      l.passes.assign(1, agg);
      l.to_coarse = std::move(agg);
      detail::aggregate_members(l.to_coarse, l.members_ptr, l.members);
      same_rows = static_cast<index_t>(next.size()) == c.a.rows;
      for (std::size_t q = 0; same_rows && q < next.size(); ++q)
        same_rows = next[q] == static_cast<index_t>(q);
      map.swap(next);
      try_pattern = same_rows || detail::renumber_pattern(map, c.a, spare);
      timer.done("remap", k);
    }
    // A refused by the checked pass must find level 0's values and level 1's as they were:
    // level 1's are kept aside (a swap, no copy); level 0's 1/a_ii and float copy are remade
    // from the old matrix, bitwise the same (the same formulas as every pass that makes them).
    const bool had_val32 = !l.val32.empty();
    if (check) {
      coarse_values_spare_.resize(c.a.val.size());
      std::swap(c.a.val, coarse_values_spare_);
    }
    values(l, view);
    // The last cycle's blocks and restricted upper part of this level, when it had both.
    const bool fuse = parts != nullptr && k < static_cast<int>(parts->blocks.size()) &&
                      k < static_cast<int>(parts->upper.size());
    if (fuse && parts->first_ranges.size() <= static_cast<std::size_t>(k))
      parts->first_ranges.resize(static_cast<std::size_t>(k) + 1);
    changed.resize(static_cast<std::size_t>(l.to_coarse.count));
    const detail::ValuesPass pass = detail::galerkin_values(
        view, l.to_coarse.aggregate, l.members_ptr, l.members, try_pattern, c.a, changed,
        l.val32, l.inv_diag, fuse ? &parts->blocks[k] : nullptr,
        fuse ? &parts->upper[k] : nullptr, fuse ? &parts->first_ranges[k] : nullptr, check,
        check ? natural_layout() : nullptr);
    if (check) {
      if (!pass.rows_valid) {
        std::swap(c.a.val, coarse_values_spare_);
        values(l, l.a.view());
        if (!detail::level_values(l.a.view(), l.val32, l.inv_diag) || !had_val32) l.val32.clear();
        validate(a);  // throws its message for the first bad row
        throw Error("remap: the values pass refused a matrix that validate() accepts");
      }
      take();
      view = l.a.view();  // the same arrays, now the hierarchy's
    }
    if (!pass.fits_float) l.val32.clear();
    if (parts != nullptr) mark_parts(*parts, k, pass);
    // The profile tells which: values on the kept pattern, some rows rebuilt, or a new pattern.
    const char* phase = "galerkin_values";
    if (pass.pattern_tried) {
      if (!pass.positive_diagonal) return false;
      if (!pass.pattern_held) {
        phase = "galerkin_patch";
        if (!detail::patch_rows(view, l.to_coarse.aggregate, l.members_ptr, l.members, changed,
                                c.a, spare))
          return false;
      }
    } else {
      phase = "galerkin";
      c.a = galerkin(view, l.to_coarse);
      if (!detail::has_positive_diagonal(c.a)) return false;
    }
    timer.done(phase, k);
  }
  Level& last = levels_.back();
  if (parts != nullptr) mark_parts(*parts, num_levels() - 1, detail::ValuesPass{});
  values(last, last.a.view());
  if (!detail::level_values(last.a.view(), last.val32, last.inv_diag)) last.val32.clear();
  timer.done("finish", num_levels() - 1);
  // The coarsest rows are the old ones (none added or removed): its factorisation may stay.
  const bool same_coarsest = num_levels() > 1 && same_rows && coarsest_rows == last.a.rows;
  if (coarse_ && !(keep_coarse_factor && same_coarsest))
    coarse_ = std::make_unique<DirectSolver>(last.a.view());
  timer.done("coarse_factor", num_levels() - 1);
  update_info();
  info_.setup_profile = std::move(profile);
  return true;
}

}  // namespace pamg

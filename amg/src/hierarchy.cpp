#include "pamg/hierarchy.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "hierarchy_detail.hpp"
#include "large_arrays.hpp"
#include "level_values_row.hpp"
#include "matrix_survey.hpp"
#include "pamg/coarse_numbering.hpp"
#include "pamg/error.hpp"
#include "pamg/quality_aggregation.hpp"
#include "parallel.hpp"

namespace pamg {

void Hierarchy::check_params(const HierarchyParams& p) {
  if (p.aggregation.passes < 1) throw Error("hierarchy: aggregation passes must be >= 1");
  if (p.max_levels < 1) throw Error("hierarchy: max_levels must be >= 1");
  if (p.coarse_size < 1 || p.coarse_nonzeros < 1)
    throw Error("hierarchy: coarse_size and coarse_nonzeros must be >= 1");
}

bool Hierarchy::checked_symmetry(const CsrView& a, bool validated, std::optional<bool> tested,
                                 detail::FinestValues* values) const {
  switch (params_.symmetry) {
    case Symmetry::symmetric:
    case Symmetry::nonsymmetric:
      if (!validated) validate(a);
      return params_.symmetry == Symmetry::symmetric;
    case Symmetry::automatic: break;
  }
  if (tested) {
    if (!validated) validate(a);
    return *tested;
  }
  if (validated) return is_symmetric(a);
  // Validation, test and (with values) level 0's 1/a_ii and float copy in one pass.
  return detail::survey_matrix(a, true, values).symmetric;
}

Hierarchy::Hierarchy(const CsrView& a, const HierarchyParams& p, bool validated,
                     std::optional<bool> tested_symmetry, detail::FinestValues* finest)
    : params_(p) {
  check_params(p);
  std::vector<SetupPhase> profile;
  detail::PhaseTimer timer(profile);
  detail::FinestValues own;  // made by this validation's survey, when it makes one
  own.single = p.single_precision_cycle;
  if (finest == nullptr || !finest->ready) finest = &own;
  symmetric_ = checked_symmetry(a, validated, tested_symmetry, &own);
  timer.done("validate", -1);  // with the symmetry test when both were needed
  levels_.emplace_back();
  levels_[0].a = copy(a);
  timer.done("copy", -1);
  build(profile, finest);
}

Hierarchy::Hierarchy(CsrMatrix&& a, const HierarchyParams& p, bool validated,
                     std::optional<bool> tested_symmetry, detail::FinestValues* finest)
    : params_(p) {
  levels_.emplace_back();
  levels_[0].a = std::move(a);  // first, so that A is consumed whatever is thrown below
  check_params(p);
  std::vector<SetupPhase> profile;
  detail::PhaseTimer timer(profile);
  detail::FinestValues own;
  own.single = p.single_precision_cycle;
  if (finest == nullptr || !finest->ready) finest = &own;
  symmetric_ = checked_symmetry(levels_[0].a.view(), validated, tested_symmetry, &own);
  timer.done("validate", -1);  // with the symmetry test when both were needed
  build(profile, finest);
}

void Hierarchy::build(std::vector<SetupPhase>& profile, detail::FinestValues* finest) {
  const HierarchyParams& p = params_;
  detail::PhaseTimer timer(profile);
  // Aggregate level by level until the coarse size is reached or coarsening stalls.
  auto too_big = [&](const CsrMatrix& m) {
    return m.rows > p.coarse_size || m.nnz() > p.coarse_nonzeros;
  };
  // Quality pairing until a pass of it coarsens by less than quality_min_ratio; from that pass
  // on, every pass of every level pairs plainly: on MPS 3D (33 entries per row) the quality
  // passes coarsen by 1.31-1.35 on every level, so trying each level again only costs a wasted
  // quality pass per level (docs/solver.md, "Choice by size and kind").
  bool quality = p.aggregation.kind == AggregationKind::quality;
  while (num_levels() < p.max_levels && too_big(levels_.back().a)) {
    const int k = num_levels() - 1;
    Level& fine = levels_.back();
    CsrMatrix current;  // the pair matrix between two passes
    CsrView view = fine.a.view();
    std::vector<Aggregates> passes;
    // Quality pairing: the row sums of the level's symmetric part, summed over the pairs for
    // the next pass (so that couplings to rows left out still count, as in the fine matrix).
    // Of a symmetric level, made by the first pass's scan of the rows (no pass of their own).
    std::vector<double> row_sums;
    const bool exact_level = quality && p.aggregation.exact_quality && p.aggregation.passes > 1;
    const bool sums_in_pass = quality && symmetric_ && !exact_level;
    if (quality && !sums_in_pass) row_sums = symmetric_row_sums(view, symmetric_);
    std::optional<ExactQuality> exact;  // AggregationParams::exact_quality: the level's entries
    if (exact_level) exact.emplace(view, symmetric_, row_sums);
    for (int pass = 0; pass < p.aggregation.passes; ++pass) {
      // A coarse level's pass in four blocks where block_rows would give it fewer than three
      // (pairing_block_rows: by its rows, never the thread count), so that two threads share it.
      AggregationParams agg = p.aggregation;
      if (k > 0) agg.block_rows = pairing_block_rows(view.rows, agg.block_rows);
      if (quality) {
        QualityLevel level;
        if (exact && pass > 0) level = exact->level(passes);
        passes.push_back(pass == 0 && sums_in_pass
                             ? quality_aggregation_with_sums(view, agg, true, row_sums)
                             : quality_aggregation(view, agg, pass == 0, symmetric_, row_sums,
                                                   exact && pass > 0 ? &level : nullptr));
        // A later exact pass that pairs little is the check at work (lines of 4 rejected).
        if (!(exact && pass > 0) &&
            passes.back().count * p.aggregation.quality_min_ratio > view.rows) {
          // Shown in the setup profile (pamg-solve -v) under its own name.
          timer.done("quality_too_few_pairs", k);
          passes.back() = pairwise_aggregation(view, agg, pass == 0, symmetric_);
          quality = false;
        } else if (pass + 1 < p.aggregation.passes) {
          row_sums = aggregate_sums(passes.back(), row_sums);
        }
      } else {
        passes.push_back(pairwise_aggregation(view, agg, pass == 0, symmetric_));
      }
      timer.done("aggregation", k);
      current = galerkin(view, passes.back());
      timer.done("galerkin", k);
      view = current.view();
      if (current.rows == 0) break;
    }
    if (current.rows == 0 || fine.a.rows < p.min_coarsening * current.rows ||
        !detail::has_positive_diagonal(current))
      break;
    // The coarse level in the order of CoarseNumbering (the aggregates' numbers follow it, so
    // refresh and remap, which recompute the Galerkin sums from the passes, keep the order).
    if (p.coarse_numbering != CoarseNumbering::first_row) {
      number_coarse_level(p.coarse_numbering, passes, current);
      timer.done("coarse_numbering", k);
    }
    fine.passes = std::move(passes);
    levels_.emplace_back();
    levels_.back().a = std::move(current);
  }
  for (int k = 0; k < num_levels(); ++k) {
    // Level 0's values from the survey when it made them for this precision (session 13: the
    // survey reads every entry anyway; 1/a_ii and the float copy were a second pass over A).
    if (k == 0 && finest != nullptr && finest->ready &&
        finest->single == p.single_precision_cycle) {
      levels_[0].inv_diag = std::move(finest->inv_diag);
      levels_[0].val32 = std::move(finest->val32);
      finish_aggregates(levels_[0]);
    } else {
      finish_level(levels_[k]);
    }
    timer.done("finish", k);
  }
  // The coarsest level is factorised, unless it is the finest level left unaggregated because
  // aggregation found nothing to pair (then Gauss-Seidel alone is the preconditioner).
  if (num_levels() > 1 || levels_[0].a.rows <= p.coarse_size)
    coarse_ = std::make_unique<DirectSolver>(levels_.back().a.view());
  timer.done("coarse_factor", num_levels() - 1);
  update_info();
  info_.setup_profile = std::move(profile);
}

void Hierarchy::finish_level(Level& l) {
  finish_values(l);
  finish_aggregates(l);
}

void Hierarchy::finish_values(Level& l) {
  const CsrMatrix& a = l.a;
  detail::assign_large(l.inv_diag, a.rows, 0.0);
  // 1/a_ii and the float copy in one pass over the entries (two passes before: 0.5-1 fine
  // SpMV-equivalents more on the seed's 10^6 matrix). The float copy only where every entry is
  // a normal float (detail::level_row_values).
  const bool single = params_.single_precision_cycle;
  l.val32.clear();
  if (single) detail::assign_large(l.val32, a.val.size(), 0.0f);
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const double* val = a.val.data();
  double* inv = l.inv_diag.data();
  float* v32 = single ? l.val32.data() : nullptr;
  bool fits = true;
#pragma omp parallel for schedule(static) reduction(&& : fits) if (a.rows > detail::kParallelRows)
  for (index_t i = 0; i < a.rows; ++i)
    fits = detail::level_row_values(rp, col, val, i, inv, v32) && fits;
  if (!fits) l.val32.clear();
}

void Hierarchy::finish_aggregates(Level& l) {
  const CsrMatrix& a = l.a;
  if (l.passes.empty()) return;
  // Composed from the first two passes directly (no copy of the first: 4 MB at 10^6 rows).
  Aggregates agg = l.passes.size() == 1 ? l.passes[0] : compose(l.passes[0], l.passes[1]);
  for (std::size_t p = 2; p < l.passes.size(); ++p) agg = compose(agg, l.passes[p]);
  l.to_coarse = std::move(agg);
  const index_t nc = l.to_coarse.count;
  l.members_ptr.assign(static_cast<std::size_t>(nc) + 1, 0);
  for (index_t c : l.to_coarse.aggregate)
    if (c >= 0) ++l.members_ptr[c + 1];
  for (index_t c = 0; c < nc; ++c) l.members_ptr[c + 1] += l.members_ptr[c];
  detail::assign_large(l.members, l.members_ptr[nc], index_t{0});
  std::vector<index_t> next(l.members_ptr.begin(), l.members_ptr.end() - 1);
  for (index_t i = 0; i < a.rows; ++i)
    if (l.to_coarse.aggregate[i] >= 0) l.members[next[l.to_coarse.aggregate[i]]++] = i;
}

void Hierarchy::refresh(const CsrView& a) {
  if (a.rows != levels_[0].a.rows || a.cols != levels_[0].a.cols)
    throw Error("refresh: the matrix is " + std::to_string(a.rows) + " x " +
                std::to_string(a.cols) + " but the hierarchy was built for " +
                std::to_string(levels_[0].a.rows) + " x " + std::to_string(levels_[0].a.cols));
  if (!refresh_values(a, checked_symmetry(a, false)))
    throw Error("refresh: a coarse matrix lost its positive diagonal; build a new hierarchy for "
                "this matrix");
}

bool Hierarchy::refresh_values(const CsrView& a, bool symmetric, bool keep_coarse_factor) {
  std::vector<SetupPhase> profile;
  detail::PhaseTimer timer(profile);
  levels_[0].a = copy(a);
  symmetric_ = symmetric;
  timer.done("copy", -1);
  // The same passes as the setup, so that refresh and a fresh setup compute the same sums.
  for (int k = 0; k + 1 < num_levels(); ++k) {
    CsrMatrix current;
    CsrView view = levels_[k].a.view();
    for (const Aggregates& pass : levels_[k].passes) {
      current = galerkin(view, pass);
      view = current.view();
    }
    timer.done("galerkin", k);
    if (!detail::has_positive_diagonal(current)) return false;
    levels_[k + 1].a = std::move(current);
  }
  for (int k = 0; k < num_levels(); ++k) {
    levels_[k].inv_diag.clear();
    finish_level(levels_[k]);
    timer.done("finish", k);
  }
  if (coarse_ && !(keep_coarse_factor && num_levels() > 1))
    coarse_ = std::make_unique<DirectSolver>(levels_.back().a.view());
  timer.done("coarse_factor", num_levels() - 1);
  update_info();
  info_.setup_profile = std::move(profile);
  return true;
}

void Hierarchy::update_info() {
  info_ = {};
  double rows = 0, nnz = 0;
  for (const Level& l : levels_) {
    LevelInfo li;
    li.rows = l.a.rows;
    li.nnz = l.a.nnz();
    li.memory_bytes = l.a.memory_bytes() + l.inv_diag.size() * sizeof(double) +
                      l.val32.size() * sizeof(float) +
                      l.to_coarse.aggregate.size() * sizeof(index_t) +
                      (l.members.size() + l.members_ptr.size()) * sizeof(index_t);
    for (const Aggregates& p : l.passes) li.memory_bytes += p.aggregate.size() * sizeof(index_t);
    info_.levels.push_back(li);
    rows += static_cast<double>(li.rows);
    nnz += static_cast<double>(li.nnz);
    info_.memory_bytes += li.memory_bytes;
  }
  info_.grid_complexity = rows / static_cast<double>(levels_[0].a.rows);
  info_.operator_complexity = nnz / static_cast<double>(levels_[0].a.nnz());
  if (coarse_) info_.memory_bytes += coarse_->memory_bytes();
  info_.memory_bytes += spare_.memory_bytes();  // remap's spare finest matrix
  info_.memory_bytes += coarse_values_spare_.size() * sizeof(double);  // level 1 values, kept
}

}  // namespace pamg

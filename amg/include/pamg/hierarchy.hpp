#pragma once
// The multigrid hierarchy: matrices, aggregates and smoother blocks of every level, and the
// direct factorisation of the coarsest. Building it is the "setup"; refresh() recomputes the
// coarse values for a new matrix on the same aggregates, remap() carries the aggregates over to
// a matrix whose rows were renumbered, added or removed (time stepping).
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/csr.hpp"
#include "pamg/direct.hpp"
#include "pamg/params.hpp"
#include "pamg/report.hpp"

namespace pamg {

struct KCycleParts;  // cycle_kernels.hpp
namespace detail {
struct FinestValues;   // private (amg/src/level_values_row.hpp)
struct NaturalLayout;  // private (amg/src/galerkin_values.hpp)
}

struct Level {
  CsrMatrix a;
  std::vector<double> inv_diag;      // 1 / a_ii, for the Gauss-Seidel sweeps
  std::vector<float> val32;          // a.val in single precision (single_precision_cycle), or empty
  std::vector<Aggregates> passes;    // the pairwise passes that lead to the next level
  Aggregates to_coarse;              // their composition: row -> next level's row (or -1)
  std::vector<index_t> members_ptr;  // coarse row I holds fine rows members[members_ptr[I]..)
  std::vector<index_t> members;
};

class Hierarchy {
 public:
  // validated: the caller has already run validate(a) with the default requirements (one
  // validation per entry point: pamg::Solver checks A before its equilibration), else A is
  // validated here. Symmetry: HierarchyParams::symmetry; when automatic, tested_symmetry (the
  // caller's is_symmetric(a), e.g. pamg::Solver's, found in its validation pass) or tested here,
  // in one pass with the validation when both are needed.
  // finest (pamg::Solver's, private): the finest level's 1/a_ii and float copy, made by the
  // caller's survey of exactly this A; taken over (moved from) when ready, instead of a pass.
  Hierarchy(const CsrView& a, const HierarchyParams& p, bool validated = false,
            std::optional<bool> tested_symmetry = std::nullopt,
            detail::FinestValues* finest = nullptr);
  // Takes A over as the finest level (Hierarchy h(std::move(a), p)): no copy of the largest
  // matrix, so a caller that does not need A back saves its size at the setup's peak. A is
  // consumed even when the constructor throws (it is validated after the move).
  Hierarchy(CsrMatrix&& a, const HierarchyParams& p, bool validated = false,
            std::optional<bool> tested_symmetry = std::nullopt,
            detail::FinestValues* finest = nullptr);
  // Same aggregates, new values: A must have the size of the matrix of the setup.
  void refresh(const CsrView& a);
  // A matrix whose rows continue those of the last setup, refresh or remap, renumbered, with
  // some added and some removed: old_row[i] = the row of that matrix that row i continues, or -1
  // for a new row (the length of old_row is a.rows). Kept rows stay in their aggregates, removed
  // rows leave theirs (an aggregate left empty disappears), a new row joins the aggregate of its
  // strongest negatively coupled neighbour that has one, or starts a new aggregate that later
  // new rows may join; then the same on every coarser level with the coarse rows, the coarse
  // values recomputed on the way down. The number of levels stays. An identity map onto a matrix
  // of the same size keeps every aggregate, as refresh() does, but sums each coarse level in one
  // pass over the composed aggregates, on the last coarse pattern (renumbered with the coarse
  // rows) where it still holds, the coarse rows whose pattern changed rebuilt alone: galerkin()
  // on Level::to_coarse bit for bit, a fresh setup's to rounding (galerkin_values.hpp,
  // galerkin_patch.hpp).
  // Throws pamg::Error for a bad map or matrix (the hierarchy is then unchanged). Returns false when a carried coarse matrix lost its positive diagonal or a
  // coarse level its last row: the hierarchy is then unusable until a new setup.
  // keep_coarse_factor: when the coarsest level keeps its rows (the same count, none added or
  // removed, on a hierarchy of two levels or more), its old factorisation stays as the coarse
  // solve of the new values (ReuseParams::keep_coarse_factor).
  // parts (optional: pamg::Solver passes the last K-cycle's, KCycle::release_parts): the values
  // pass of each level also builds the level's restricted upper part for the next cycle, on the
  // last cycle's smoother colouring where that still separates every coupled pair of blocks
  // (cycle_kernels.hpp, KCycleParts).
  bool remap(const CsrView& a, std::span<const index_t> old_row, bool keep_coarse_factor = false,
             KCycleParts* parts = nullptr);
  // The same, taking A over as the finest level (h.remap(std::move(a), old_row)): no copy of A
  // and, when the symmetry is given (HierarchyParams::symmetry) and the rows are the old ones in
  // order, no separate validation either: level 0's values pass checks each row as it reads it
  // and, for a bad matrix, restores what it overwrote before throwing validate()'s message.
  // A is taken only when this returns true; when it returns false or throws, A is the caller's
  // as it came (for a new setup, or for its error).
  bool remap(CsrMatrix&& a, std::span<const index_t> old_row, bool keep_coarse_factor = false,
             KCycleParts* parts = nullptr);

  int num_levels() const { return static_cast<int>(levels_.size()); }
  const Level& level(int k) const { return levels_[k]; }
  // The factorised coarsest level; absent only when the finest level could not be coarsened and
  // is too large to factorise (then the cycle is symmetric Gauss-Seidel alone).
  bool has_coarse_solver() const { return coarse_ != nullptr; }
  DirectSolver& coarse_solver() { return *coarse_; }
  bool symmetric() const { return symmetric_; }
  const HierarchyInfo& info() const { return info_; }

 private:
  static void check_params(const HierarchyParams& p);
  // Validates the finest matrix (unless validated) and returns its symmetry: the caller's word
  // (HierarchyParams::symmetry), else `tested`, else tested here (one pass with the validation).
  // values (optional): filled by that pass when it is a survey (detail::survey_matrix).
  bool checked_symmetry(const CsrView& a, bool validated, std::optional<bool> tested = {},
                        detail::FinestValues* values = nullptr) const;
  // Everything after the finest level is in place: aggregation, Galerkin, coarse factorisation.
  // finest: level 0's values when already made (ready), else made by finish_level.
  void build(std::vector<SetupPhase>& profile, detail::FinestValues* finest = nullptr);
  void finish_level(Level& l);
  void finish_values(Level& l);      // inv_diag and val32
  void finish_aggregates(Level& l);  // to_coarse, members_ptr, members
  void update_info();
  // false: a coarse diagonal lost (refresh throws). keep_coarse_factor as in remap().
  // symmetric: checked_symmetry(a, ...) of the validated A.
  bool refresh_values(const CsrView& a, bool symmetric, bool keep_coarse_factor = false);
  // Both remap()s: owned is the matrix a views when handed over (taken: it became level 0).
  bool remap_matrix(const CsrView& a, std::span<const index_t> old_row, bool keep_coarse_factor,
                    KCycleParts* parts, CsrMatrix* owned, bool& taken);

  HierarchyParams params_;
  std::vector<Level> levels_;
  // remap(): the finest matrix of the step before last, whose arrays the next remap validates
  // the new matrix into (one pass for the checks and the copy) before swapping it in.
  CsrMatrix spare_;
  // remap(): per coarse level, the arrays its renumbered or mended pattern is built into before
  // being swapped in (galerkin_patch.hpp): no new pages while the level does not grow.
  std::vector<CsrMatrix> coarse_spare_;
  // remap() of a matrix handed over: level 1's values before level 0's checked pass overwrote
  // them, swapped back when the new matrix is refused (the hierarchy is then as it was).
  std::vector<double> coarse_values_spare_;
  // remap() of a matrix handed over: what level 0's values pass needs to read the rows in their
  // natural order (galerkin_values.hpp, NaturalLayout), made by the pass before; cleared when
  // level 0's aggregates change.
  std::shared_ptr<detail::NaturalLayout> natural_;
  std::unique_ptr<DirectSolver> coarse_;
  bool symmetric_ = false;
  HierarchyInfo info_;
};

}  // namespace pamg

#pragma once
// The K-cycle preconditioner (Notay & Vassilevski 2008, NLAA 15): Gauss-Seidel smoothing
// (forward before, backward after) and a coarse correction accelerated by up to two inner
// FCG/GCR iterations, the second only when the first leaves ||r_1|| > t ||r_0||.
#include <cstdint>
#include <span>
#include <vector>

#include "pamg/hierarchy.hpp"
#include "pamg/huge_vector.hpp"
#include "pamg/params.hpp"
#include "pamg/preconditioner.hpp"

namespace pamg {

// Multicolour block Gauss-Seidel: rows are cut into fixed blocks of block_rows, the blocks
// coloured so that no two coupled blocks share a colour; a sweep visits the colours in turn and
// the blocks of one colour in parallel. Every row reads the latest values of its neighbours, so
// the sweep is plain Gauss-Seidel in a permuted order, and the blocks are set by the matrix
// alone: the result does not depend on the number of threads.
// Lines of strong couplings for the line smoother (line_smoother.cpp): within each block the
// rows are cut into units, a line of rows coupled one to the next by their dominant entries
// (anisotropic diffusion: the strong direction) or a single row; a sweep solves each unit's
// tridiagonal part exactly, the units in turn (block Gauss-Seidel). Empty: point Gauss-Seidel.
struct SmootherLines {
  std::vector<index_t> order;       // rows in sweep order: a permutation within each block
  std::vector<index_t> unit_ptr;    // unit u: order[unit_ptr[u] .. unit_ptr[u+1])
  std::vector<index_t> block_unit;  // units of block b: [block_unit[b], block_unit[b+1])
  // Per position, the LU factors of the unit's tridiagonal part (Thomas algorithm): the entry
  // to the previous row of the unit, the inverse pivot, and the entry to the next row over the
  // pivot (the back substitution's multiplier).
  std::vector<double> sub, inv_denom, upper;
  mutable std::vector<double> scratch;          // per position, the forward elimination
  bool empty() const { return order.empty(); }
};

struct SmootherBlocks {
  index_t block_rows = 0;
  std::vector<index_t> color_ptr;  // blocks of colour c: blocks[color_ptr[c] .. color_ptr[c+1])
  std::vector<index_t> blocks;
  SmootherLines lines;  // with lines, the sweeps below are line Gauss-Seidel
  bool has_lines() const { return !lines.empty(); }
};
SmootherBlocks color_blocks(const CsrView& a, int block_rows);
// Finds the lines of a (docs/solver.md, "The line smoother") and keeps them in sb when at least
// min_fraction of the rows lie in lines of two rows or more; returns whether it kept them.
// float_values: the sweeps will read a's values in single precision (the factors are then those
// of the rounded values).
bool find_lines(const CsrView& a, SmootherBlocks& sb, double min_fraction = 0.5,
                bool float_values = false);

// x += sweeps of Gauss-Seidel for A x = b; backward visits the rows in exactly reverse order, so
// forward then backward is a symmetric Gauss-Seidel step.
void gauss_seidel_forward(const CsrView& a, std::span<const double> inv_diag,
                          std::span<const double> b, std::span<double> x,
                          const SmootherBlocks& blocks);
void gauss_seidel_backward(const CsrView& a, std::span<const double> inv_diag,
                           std::span<const double> b, std::span<double> x,
                           const SmootherBlocks& blocks);
// The same sweeps reading the values from val32 (a's values in single precision; the structure
// is a's; empty: a's double values; another size than a's entries: pamg::Error); sums and x in
// double.
void gauss_seidel_forward(const CsrView& a, std::span<const float> val32,
                          std::span<const double> inv_diag, std::span<const double> b,
                          std::span<double> x, const SmootherBlocks& blocks);
void gauss_seidel_backward(const CsrView& a, std::span<const float> val32,
                           std::span<const double> inv_diag, std::span<const double> b,
                           std::span<double> x, const SmootherBlocks& blocks);

// The first forward sweep of a cycle starts from x = 0: a row's sum then needs only its entries
// whose columns the sweep relaxes before the row (the rest multiply zeros). Per row i, the range
// [rp_i + ranges[2i], rp_i + ranges[2i+1]) of its entries holding all of those (with the
// columns in order, about half of the row); empty for blocks with lines (not used there).
detail::HugeVector<std::uint32_t> first_sweep_ranges(const CsrView& a, const SmootherBlocks& sb);
// The forward sweep from x = 0 (x must be zero on entry) reading only those ranges: bitwise
// gauss_seidel_forward from zero. val32 empty: a's double values.
void gauss_seidel_forward_from_zero(const CsrView& a, std::span<const float> val32,
                                    std::span<const double> inv_diag, std::span<const double> b,
                                    std::span<double> x, const SmootherBlocks& blocks,
                                    std::span<const std::uint32_t> ranges);

struct RestrictedUpper;  // cycle_kernels.hpp
struct KCycleParts;      // cycle_kernels.hpp

class KCycle final : public Preconditioner {
 public:
  // Keeps a reference to the hierarchy, which must outlive the cycle; the cycle derives
  // operators from its levels (the restricted upper parts below), so a hierarchy whose values
  // change (refresh, remap) needs a new cycle, as pamg::Solver does.
  KCycle(Hierarchy& h, const CycleParams& p);
  // The same with the parts a remap kept or built (cycle_kernels.hpp): a level whose blocks are
  // kept is not coloured again, a level whose restricted upper part was built takes it as it is,
  // a level the last cycle had no lines on is not searched for lines (KCycleParts::lines_absent).
  KCycle(Hierarchy& h, const CycleParams& p, KCycleParts&& parts);
  // The colouring and the restricted upper parts' storage, for the next remap; the cycle is
  // then unusable (Solver::remap replaces it).
  KCycleParts release_parts();
  ~KCycle() override;
  void apply(std::span<const double> r, std::span<double> z) override;
  // Linear only with CycleParams::fixed_coefficients: otherwise the inner iterations' coefficients
  // follow each input.
  bool is_linear() const override { return p_.fixed_coefficients; }

  // The fused passes (docs/solver.md, "Cost of one K-cycle"): the residual after the first
  // forward sweep restricted in one product with P^T U (cycle_kernels.hpp), the coarse
  // correction's combination added during the prolongation, the inner products of the inner
  // iterations summed in the products that precede them. On by default; off gives the cycle
  // as it was before them (kept to measure against: pamg-bench cycle-cost, and for the tests;
  // PAMG_UNFUSED_CYCLE=1 in the environment makes it the default of every new cycle).
  // The two agree to rounding (the restricted residual is summed in another order).
  void set_fused(bool on) { fused_ = on; }
  bool fused() const { return fused_; }
  // The fused path's first forward sweep of each visit on its row ranges (first_sweep_ranges:
  // bitwise the full sweep); off, over whole rows, as before them (kept to measure against in
  // pamg-bench cycle-cost).
  void set_first_sweep_ranges(bool on) { first_sweep_ranges_on_ = on; }

  // What the cycle did per level since construction or reset_counts(): the passes over the
  // level's matrix and the vector traffic of its loops by a model (each vector or index entry
  // read or written once: 8 bytes a double, 4 an index; gathers of neighbours from cache; no
  // write-allocate), so that bytes = matrix_passes x matrix bytes + restricted_passes x
  // restricted_bytes(k) + vector_bytes. The coarsest level's direct solve is not counted.
  struct LevelCount {
    long long visits = 0;             // cycles entered at this level
    long long matrix_passes = 0;      // sweeps, residuals and products over the level's matrix
    long long restricted_passes = 0;  // products with the level's restricted upper part
    long long first_sweep_passes = 0;  // forward sweeps from zero on the first-sweep ranges
    double vector_bytes = 0;
  };
  const std::vector<LevelCount>& counts() const { return counts_; }
  void reset_counts();
  // One pass over level k's restricted upper part (0 when it has none).
  double restricted_bytes(int k) const;
  // One forward sweep from zero on level k's first-sweep ranges: the entries in the ranges
  // (values, columns), the row pointers and the ranges (0 when the level has none).
  double first_sweep_bytes(int k) const;
  // What the cycle stores beside the hierarchy at level k: the restricted upper part and the
  // first-sweep ranges.
  double memory_bytes(int k) const;
  // The construction's phases (colouring, lines, restricted upper parts, first-sweep ranges,
  // training) per level, timed as HierarchyInfo::setup_profile times the hierarchy's.
  const std::vector<SetupPhase>& build_profile() const { return build_profile_; }

 private:
  struct Work {
    // Not initialised: each is written before it is read. r, the residual of this level, only
    // when the unfused path needs it (allocated then: the fused cycle never touches 8 MB of it
    // at 10^6 rows).
    detail::HugeBuffer<double> r;
    detail::HugeBuffer<double> rc, ec, v, w, d, q;  // sized by the next level
  };
  // The coarse correction as c1 v + c2 d (d empty: c1 v), not yet formed.
  struct Correction {
    double c1 = 1.0;
    std::span<const double> v;
    double c2 = 0.0;
    std::span<const double> d;
  };
  void cycle(int k, std::span<const double> r, std::span<double> x);
  // The level's sweeps, residual and product, in single precision where the level has val32.
  // from_zero: x is zero on entry (the first forward sweep of a visit).
  void smooth(int k, bool forward, std::span<const double> b, std::span<double> x,
              bool from_zero = false);
  void level_residual(int k, std::span<const double> b, std::span<const double> x,
                      std::span<double> r) const;
  void level_spmv(int k, std::span<const double> x, std::span<double> y) const;
  Correction coarse_correction(int k, std::span<const double> rc, std::span<double> ec);
  void restrict_residual(int k, std::span<const double> r, std::span<const double> x);
  void prolongate(int k, const Correction& e, std::span<double> x);

  // CycleParams::fixed_coefficients: level k's coarse correction as found by the training
  // application (steps 0: not trained; 1: a1 v; 2: c1 v + c2 d, d = B (rc - a1 A v)).
  struct FixedCorrection {
    int steps = 0;
    double a1 = 1.0, c1 = 0.0, c2 = 0.0;
  };
  // The training application: one cycle on a pseudo-random vector records each level's
  // coefficients at its first visit.
  void train();
  Correction fixed_correction(int k, std::span<const double> rc);
  // Records what the adaptive correction chose at level k when training (else no-op).
  Correction record(int k, const Correction& e, double a1, int steps);

  Hierarchy& h_;
  CycleParams p_;
  bool use_fcg_ = true;
  bool fused_ = true;
  bool first_sweep_ranges_on_ = true;
  std::vector<Work> work_;
  std::vector<bool> inner_iterations_;  // per level: accelerate the correction from level k+1
  std::vector<SmootherBlocks> blocks_;  // per level
  std::vector<RestrictedUpper> upper_;  // per level with a next one, when pre_smooth == 1
  // Per level without lines, first_sweep_ranges() for the first forward sweep of each visit
  // (fused path only), and the entries they hold.
  std::vector<detail::HugeVector<std::uint32_t>> first_ranges_;
  std::vector<offset_t> first_range_entries_;
  std::vector<LevelCount> counts_;
  std::vector<FixedCorrection> fixed_;  // per level, with CycleParams::fixed_coefficients
  bool training_ = false;
  bool constant_kernel_ = false;     // the coarsest matrix is symmetric with zero row sums
  detail::HugeVector<double> coarse_rhs_;  // its right-hand side projected off the constants
  std::vector<SetupPhase> build_profile_;
};

}  // namespace pamg

// The values-only passes of Hierarchy::remap (galerkin_values.hpp).
#include "galerkin_values.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "galerkin_values_natural.hpp"
#include "galerkin_values_rows.hpp"
#include "level_values_row.hpp"
#include "pamg/vector_ops.hpp"
#include "parallel.hpp"
#include "sweep_order.hpp"

namespace pamg::detail {
namespace {

// The calling thread's markers: where[J] = the position of coarse column J in the current row.
// Never reset: an entry is believed only when it points into the current row at column J, so
// stale ones (an earlier row or call) are harmless.
std::vector<offset_t>& where_array(index_t n) {
  thread_local std::vector<offset_t> where;
  if (where.size() < static_cast<std::size_t>(n)) where.resize(static_cast<std::size_t>(n), -1);
  return where;
}

}  // namespace

bool level_values(const CsrView& a, std::span<float> val32, std::span<double> inv_diag) {
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const double* val = a.val.data();
  float* v32 = val32.empty() ? nullptr : val32.data();
  double* inv = inv_diag.data();
  bool fits = true;
#pragma omp parallel for schedule(static) reduction(&& : fits) if (a.rows > kParallelRows)
  for (index_t i = 0; i < a.rows; ++i) fits = level_row_values(rp, col, val, i, inv, v32) && fits;
  return fits;
}

namespace {

// Where a thread writes its restricted upper entries: the first thread (the first aggregates
// under a static schedule) into the result itself, the others into their own arrays, copied
// after their place is known.
struct UpperArrays {
  HugeVector<index_t> col;
  HugeVector<float> val32;
  HugeVector<double> val;
};

UpperArrays& thread_upper() {
  thread_local UpperArrays u;
  return u;
}

// galerkin_values with check a constant: the unchecked pass compiles as it did before the
// checks were added (with a runtime flag it was about 6 % slower in one remap-profile run).
template <bool check>
ValuesPass values_pass(const CsrView& a, std::span<const index_t> aggregate,
                       std::span<const index_t> members_ptr, std::span<const index_t> members,
                       bool try_pattern, CsrMatrix& coarse, std::span<unsigned char> changed,
                       std::span<float> val32, std::span<double> inv_diag,
                       const SmootherBlocks* blocks, RestrictedUpper* upper,
                       HugeVector<std::uint32_t>* ranges, NaturalLayout* natural) {
  ValuesPass out;
  const index_t nc = static_cast<index_t>(members_ptr.size()) - 1;
  if (!try_pattern || coarse.rows != nc || changed.size() != static_cast<std::size_t>(nc)) {
    out.pattern_held = out.pattern_tried = false;
    if constexpr (check) {  // not the caller's case (it makes sure), but never an unchecked read
      for (index_t i = 0; i < a.rows && out.rows_valid; ++i)
        out.rows_valid = row_entries_valid(a, i);
      if (!out.rows_valid) return out;
    }
    out.fits_float = level_values(a, val32, inv_diag);
    return out;
  }
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const double* val = a.val.data();
  const index_t* agg = aggregate.data();
  unsigned char* row_changed = changed.data();
  float* v32 = val32.empty() ? nullptr : val32.data();
  double* inv = inv_diag.data();
  const offset_t* crp = coarse.row_ptr.data();
  const index_t* ccol = coarse.col.data();
  double* cval = coarse.val.data();
  BlockOrder order;
  const bool fuse = blocks != nullptr && upper != nullptr && block_order(*blocks, a.rows, order);
  const bool single = v32 != nullptr;
  // The natural order and the layout it needs: serial (as the region below at this size).
  const bool serial = nc <= kParallelRows || omp_get_max_threads() == 1;
  NaturalLayout* layout = check && natural != nullptr && serial &&
                                  coarse.nnz() <= std::numeric_limits<std::int32_t>::max()
                              ? natural
                              : nullptr;
  if (layout != nullptr && layout->rows == a.rows && layout->coarse_rows == nc &&
      layout->pos.size() == static_cast<std::size_t>(a.nnz()) && layout->fused == fuse &&
      layout->single == single) {
    if (fuse && ranges != nullptr) ranges->resize(2 * static_cast<std::size_t>(a.rows));
    if (natural_values_pass(a, aggregate.data(), coarse, changed.data(), v32, inv_diag.data(),
                            fuse ? &order : nullptr, fuse ? upper : nullptr,
                            fuse && ranges != nullptr ? ranges->data() : nullptr, *layout, out))
      return out;
  }
  // Made again by this pass, for the next.
  std::int32_t* rec_pos = nullptr;
  offset_t* rec_start = nullptr;
  index_t* rec_count = nullptr;
  if (layout != nullptr) {
    layout->clear();
    layout->pos.assign(static_cast<std::size_t>(a.nnz()), -1);
    layout->ustart.assign(static_cast<std::size_t>(a.rows), 0);
    layout->ucount.assign(static_cast<std::size_t>(a.rows), 0);
    rec_pos = layout->pos.data();
    rec_start = layout->ustart.data();
    rec_count = layout->ucount.data();
  }
  if (fuse) {
    // Cleared, not freed: the last step's capacity (with n/16 headroom) takes this step's.
    const std::size_t keep = upper->col.size() + upper->col.size() / 16;
    upper->col.clear();
    upper->col.reserve(keep);
    upper->val32.clear();
    upper->val.clear();
    (single ? upper->val32.reserve(keep) : upper->val.reserve(keep));
    upper->rows = nc;
    upper->cols = a.cols;
    upper->row_ptr.assign(static_cast<std::size_t>(nc) + 1, 0);
  }
  // Resized, not reallocated, while the level keeps its size: no new pages.
  if (fuse && ranges != nullptr) ranges->resize(2 * static_cast<std::size_t>(a.rows));
  std::uint32_t* fr = fuse && ranges != nullptr ? ranges->data() : nullptr;
  const index_t br = order.br;
  const index_t* rank = order.rank.data();
  const index_t* color = order.color.data();
  offset_t* urp = fuse ? upper->row_ptr.data() : nullptr;
  bool fits = true, positive = true, colours = true, valid = true;
  index_t rows_changed = 0;
  [[maybe_unused]] const auto cols = static_cast<std::uint32_t>(a.cols);
  // The fine rows left out of every aggregate: their float copy and 1/a_ii only (and the
  // colouring's test: their entries couple blocks too).
#pragma omp parallel for schedule(static) reduction(&& : fits, colours, valid) \
    if (a.rows > kParallelRows)
  for (index_t i = 0; i < a.rows; ++i)
    if (agg[i] < 0) {
      if constexpr (check) {
        if (!row_entries_valid(a, i)) {
          valid = false;
          continue;
        }
      }
      fits = level_row_values(rp, col, val, i, inv, v32) && fits;
      if (fuse) colours = row_keeps_colours(rp, col, i, order, fr) && colours;
    }
#pragma omp parallel reduction(&& : fits, positive, colours, valid) reduction(+ : rows_changed) \
    if (nc > kParallelRows)
  {
    std::vector<offset_t>& where_vec = where_array(nc);
    offset_t* where = where_vec.data();
    std::vector<unsigned char> hit;
    const bool first_thread = omp_get_thread_num() == 0;
    UpperArrays& own = thread_upper();
    if (fuse && !first_thread) own.col.clear(), own.val32.clear(), own.val.clear();
    HugeVector<index_t>& ucol = fuse && first_thread ? upper->col : own.col;
    HugeVector<float>& uval32 = fuse && first_thread ? upper->val32 : own.val32;
    HugeVector<double>& uval = fuse && first_thread ? upper->val : own.val;
    index_t first_row = -1;  // this thread's first aggregate
#pragma omp for schedule(static)
    for (index_t ic = 0; ic < nc; ++ic) {
      if (first_row < 0) first_row = ic;
      const offset_t cs = crp[ic], ce = crp[ic + 1];
      // Row by row: a row whose pattern changed is rebuilt after the pass (patch_rows); the
      // others keep theirs, with the values summed here.
      bool held = true;
      hit.assign(static_cast<std::size_t>(ce - cs), 0);
      for (offset_t p = cs; p < ce; ++p) where[ccol[p]] = p, cval[p] = 0.0;
      const std::size_t upper_start = ucol.size();
      for (index_t m = members_ptr[ic]; m < members_ptr[ic + 1]; ++m) {
        const index_t i = members[m];
        // level_row_values' work, the sums and the restricted upper part in one loop over the row.
        inv[i] = 0.0;
        bool row_fits = true;
        const index_t bi = fuse ? i / br : 0, lo = bi * br;
        FirstRange range(rp[i]);  // the first sweep's (first_sweep_ranges)
        // check: the columns first (a bad one must index nothing below), in a loop of their
        // own over the row that the one below then finds in cache; the values' finiteness in
        // the float test (when there is one, else below) and the diagonal's sign at the diagonal.
        [[maybe_unused]] bool positive_diag = false, finite = true;
        [[maybe_unused]] const std::size_t row_upper = ucol.size();
        if constexpr (check) {
          if (!columns_valid(rp, col, i, cols)) {
            valid = false;
            continue;
          }
        }
        for (offset_t k = rp[i]; k < rp[i + 1]; ++k) {
          const index_t j = col[k];
          const double v = val[k];
          if constexpr (check)
            if (v32 == nullptr) finite &= std::abs(v) <= std::numeric_limits<double>::max();
          if (v32 != nullptr) {
            const double av = std::abs(v);
            row_fits &= (av == 0.0) | ((av >= 1e-30) & (av <= 1e30));  // no branches
            v32[k] = static_cast<float>(v);
          }
          if (j == i) {
            inv[i] = 1.0 / v;
            if constexpr (check) positive_diag = v > 0;  // its only diagonal: columns increase
            // restricted_upper()'s diagonal entry: the rounding of a_ii in single precision.
            if (fuse && single) {
              if (const double d = v - static_cast<double>(static_cast<float>(v)); d != 0) {
                ucol.push_back(i);
                uval32.push_back(static_cast<float>(d));
              }
            }
          } else if (fuse) {  // relaxed after row i: later in its block, or a later block
            if (relaxed_after(i, j, lo, br, bi, rank, color, colours)) {
              ucol.push_back(j);
              (single ? uval32.push_back(-static_cast<float>(v)) : uval.push_back(-v));
            } else {
              range.add(k);
            }
          }
          const index_t jc = agg[j];
          if (jc < 0 || !held) continue;
          const offset_t p = where[jc];
          if (p < cs || p >= ce || ccol[p] != jc) {  // a coarse entry the pattern lacks
            held = false;
            continue;
          }
          // Zeroed at the row's start: 0 + v is galerkin()'s first term v (its value; a -0.0
          // becomes +0.0). No branch on the first term: which entry a term starts is not
          // predictable, and the mispredictions were a large part of the pass.
          cval[p] += v;
          hit[p - cs] = 1;
          if constexpr (check)
            if (rec_pos != nullptr) rec_pos[k] = static_cast<std::int32_t>(p);
        }
        if constexpr (check) {
          if (rec_start != nullptr) {
            rec_start[i] = static_cast<offset_t>(row_upper);
            rec_count[i] = static_cast<index_t>(ucol.size() - row_upper);
          }
        }
        fits = fits && row_fits;
        if constexpr (check) valid = valid && finite && positive_diag;
        if (fr != nullptr) range.store(fr, i);
      }
      if (fuse) urp[ic + 1] = static_cast<offset_t>(ucol.size() - upper_start);
      if (held) {
        offset_t touched = 0;
        for (offset_t p = cs; p < ce; ++p) touched += hit[p - cs];
        held = touched == ce - cs;  // else an entry without a term: galerkin() would not make it
      }
      row_changed[ic] = held ? 0 : 1;
      if (!held) {
        ++rows_changed;
        continue;
      }
      bool diag = false;
      for (offset_t p = cs; p < ce; ++p)
        if (ccol[p] == ic) diag = cval[p] > 0;
      positive = positive && diag;
    }
    if (fuse) {
#pragma omp single
      {
        for (index_t ic = 0; ic < nc; ++ic) urp[ic + 1] += urp[ic];
        const auto total = static_cast<std::size_t>(urp[nc]);
        upper->col.resize(total);
        (single ? upper->val32.resize(total) : upper->val.resize(total));
      }
      if (!first_thread && first_row >= 0) {
        const offset_t at = urp[first_row];
        std::copy(own.col.begin(), own.col.end(), upper->col.begin() + at);
        if (single)
          std::copy(own.val32.begin(), own.val32.end(), upper->val32.begin() + at);
        else
          std::copy(own.val.begin(), own.val.end(), upper->val.begin() + at);
      }
    }
  }
  out.pattern_held = rows_changed == 0;
  out.rows_changed = rows_changed;
  out.positive_diagonal = positive;
  out.fits_float = fits;
  out.blocks_held = fuse && colours;
  out.upper_built = out.blocks_held && fits;
  // A value that is not finite fails the float test too: then (and only then) the values are
  // checked exactly (a float test fails for large finite values as well).
  out.rows_valid = valid && (fits || !check || v32 == nullptr || all_finite(a.val));
  if (layout != nullptr && out.pattern_held && out.rows_valid && (!fuse || out.upper_built)) {
    layout->rows = a.rows;
    layout->coarse_rows = nc;
    layout->fused = fuse;
    layout->single = single;
    if (fuse) layout->urp.assign(upper->row_ptr.begin(), upper->row_ptr.end());
  }
  return out;
}

}  // namespace

ValuesPass galerkin_values(const CsrView& a, std::span<const index_t> aggregate,
                           std::span<const index_t> members_ptr, std::span<const index_t> members,
                           bool try_pattern, CsrMatrix& coarse, std::span<unsigned char> changed,
                           std::span<float> val32, std::span<double> inv_diag,
                           const SmootherBlocks* blocks, RestrictedUpper* upper,
                           HugeVector<std::uint32_t>* ranges, bool check,
                           NaturalLayout* natural) {
  return check ? values_pass<true>(a, aggregate, members_ptr, members, try_pattern, coarse,
                                   changed, val32, inv_diag, blocks, upper, ranges, natural)
               : values_pass<false>(a, aggregate, members_ptr, members, try_pattern, coarse,
                                    changed, val32, inv_diag, blocks, upper, ranges, nullptr);
}

void aggregate_members(const Aggregates& agg, std::vector<index_t>& ptr,
                       std::vector<index_t>& members) {
  const index_t nc = agg.count;
  ptr.assign(static_cast<std::size_t>(nc) + 1, 0);
  for (index_t c : agg.aggregate)
    if (c >= 0) ++ptr[c + 1];
  for (index_t c = 0; c < nc; ++c) ptr[c + 1] += ptr[c];
  members.resize(static_cast<std::size_t>(ptr[nc]));
  std::vector<index_t> next(ptr.begin(), ptr.end() - 1);
  for (std::size_t i = 0; i < agg.aggregate.size(); ++i)
    if (agg.aggregate[i] >= 0) members[next[agg.aggregate[i]]++] = static_cast<index_t>(i);
}

}  // namespace pamg::detail

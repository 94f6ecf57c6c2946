// Level 0's values pass with the fine rows in their natural order (galerkin_values.hpp,
// NaturalLayout): the rows streamed 0..n-1, each entry's term added at the coarse position the
// last step found for it. The same work as the pass in aggregate order (galerkin_values.cpp),
// without its per-aggregate markers and with the rows read as they lie in memory: on the dam
// break's matrix the aggregate order's per-aggregate bookkeeping and out-of-order rows were half
// of the pass (docs/history/solver-log.md, "Session 14: ... (dam14)").
#include "galerkin_values_natural.hpp"

#include <algorithm>
#include <limits>

#include "galerkin_values_rows.hpp"
#include "level_values_row.hpp"
#include "pamg/vector_ops.hpp"

namespace pamg::detail {

bool natural_values_pass(const CsrView& a, const index_t* agg, CsrMatrix& coarse,
                         unsigned char* row_changed, float* v32, double* inv,
                         const BlockOrder* order, RestrictedUpper* upper, std::uint32_t* fr,
                         NaturalLayout& layout, ValuesPass& out) {
  const index_t n = a.rows, nc = coarse.rows;
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const double* val = a.val.data();
  const offset_t* crp = coarse.row_ptr.data();
  const index_t* ccol = coarse.col.data();
  double* cval = coarse.val.data();
  std::int32_t* pos = layout.pos.data();
  const bool fuse = order != nullptr, single = v32 != nullptr;
  // Zeroed first: 0 + v is the first term v, as in the aggregate order.
  std::fill(coarse.val.begin(), coarse.val.end(), 0.0);
  thread_local std::vector<unsigned char> hit;  // coarse entries that received a term
  hit.assign(coarse.val.size(), 0);
  std::fill(row_changed, row_changed + nc, static_cast<unsigned char>(0));
  index_t* ucol = nullptr;
  float* uval32 = nullptr;
  double* uval = nullptr;
  if (fuse) {
    const auto total = static_cast<std::size_t>(layout.urp.back());
    upper->rows = nc;
    upper->cols = a.cols;
    upper->row_ptr.assign(layout.urp.begin(), layout.urp.end());
    upper->col.resize(total);
    ucol = upper->col.data();
    if (single) {
      upper->val.clear();
      upper->val32.resize(total);
      uval32 = upper->val32.data();
    } else {
      upper->val32.clear();
      upper->val.resize(total);
      uval = upper->val.data();
    }
  }
  const index_t br = fuse ? order->br : 1;
  const index_t* rank = fuse ? order->rank.data() : nullptr;
  const index_t* color = fuse ? order->color.data() : nullptr;
  const auto cols = static_cast<std::uint32_t>(a.cols);
  bool fits = true, colours = true, valid = true, layout_held = true;
  for (index_t i = 0; i < n; ++i) {
    const index_t ic = agg[i];
    if (ic < 0) {  // out of every aggregate: as the aggregate order's first loop
      if (!row_entries_valid(a, i)) {
        valid = false;
        continue;
      }
      fits = level_row_values(rp, col, val, i, inv, v32) && fits;
      if (fuse) colours = row_keeps_colours(rp, col, i, *order, fr) && colours;
      continue;
    }
    if (!columns_valid(rp, col, i, cols)) {  // before any column indexes agg, rank or pos
      valid = false;
      continue;
    }
    const offset_t cs = crp[ic], ce = crp[ic + 1];
    inv[i] = 0.0;
    bool row_fits = true, positive_diag = false, finite = true;
    const index_t bi = i / br, lo = bi * br;
    FirstRange range(rp[i]);
    offset_t u = fuse ? layout.ustart[i] : 0;
    const offset_t u_end = fuse ? u + layout.ucount[i] : 0;
    for (offset_t k = rp[i]; k < rp[i + 1]; ++k) {
      const index_t j = col[k];
      const double v = val[k];
      if (single) {
        const double av = std::abs(v);
        row_fits &= (av == 0.0) | ((av >= 1e-30) & (av <= 1e30));
        v32[k] = static_cast<float>(v);
      } else {
        finite &= std::abs(v) <= std::numeric_limits<double>::max();
      }
      if (j == i) {
        inv[i] = 1.0 / v;
        positive_diag = v > 0;
        if (fuse && single) {
          if (const double d = v - static_cast<double>(static_cast<float>(v)); d != 0) {
            if (u < u_end) ucol[u] = i, uval32[u] = static_cast<float>(d);
            ++u;
          }
        }
      } else if (fuse) {
        if (relaxed_after(i, j, lo, br, bi, rank, color, colours)) {
          if (u < u_end) {
            ucol[u] = j;
            (single ? uval32[u] = -static_cast<float>(v) : uval[u] = -v);
          }
          ++u;
        } else {
          range.add(k);
        }
      }
      const index_t jc = agg[j];
      if (jc < 0) continue;
      offset_t p = pos[k];
      if (p < cs || p >= ce || ccol[p] != jc) {  // a row whose pattern moved: search its row
        const index_t* f = std::lower_bound(ccol + cs, ccol + ce, jc);
        if (f == ccol + ce || *f != jc) {  // a coarse entry the pattern lacks
          row_changed[ic] = 1;
          continue;
        }
        p = f - ccol;
        pos[k] = static_cast<std::int32_t>(p);
      }
      cval[p] += v;
      hit[p] = 1;
    }
    layout_held = layout_held && u == u_end;
    fits = fits && row_fits;
    valid = valid && finite && positive_diag;
    if (fr != nullptr) range.store(fr, i);
  }
  if (!valid) {  // the caller restores and throws: nothing else matters
    out.rows_valid = false;
    return true;
  }
  if (fuse && !layout_held) return false;  // the upper part's layout moved: aggregate order
  index_t rows_changed = 0;
  bool positive = true;
  for (index_t ic = 0; ic < nc; ++ic) {
    bool held = row_changed[ic] == 0, diag = false;
    for (offset_t p = crp[ic]; p < crp[ic + 1] && held; ++p) {
      held = hit[p] != 0;  // else an entry without a term: galerkin() would not make it
      if (ccol[p] == ic) diag = cval[p] > 0;
    }
    row_changed[ic] = held ? 0 : 1;
    if (!held) {
      ++rows_changed;
      continue;
    }
    positive = positive && diag;
  }
  // The rows rebuilt after this pass (patch_rows) move every later coarse position: the next
  // pass runs in aggregate order and makes the layout again, rather than search for each one.
  if (rows_changed > 0) layout.clear();
  out.pattern_held = rows_changed == 0;
  out.rows_changed = rows_changed;
  out.positive_diagonal = positive;
  out.fits_float = fits;
  out.blocks_held = fuse && colours;
  out.upper_built = out.blocks_held && fits;
  out.rows_valid = fits || !single || all_finite(a.val);
  return true;
}

}  // namespace pamg::detail

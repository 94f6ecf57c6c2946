// The coarse pattern renumbered and mended row by row (galerkin_patch.hpp).
#include "galerkin_patch.hpp"

#include <algorithm>
#include <utility>

namespace pamg::detail {

bool renumber_pattern(std::span<const index_t> old_row, CsrMatrix& coarse, CsrMatrix& spare) {
  const index_t old_rows = coarse.rows;
  const auto nc = static_cast<index_t>(old_row.size());
  std::vector<index_t> to_new(static_cast<std::size_t>(old_rows), -1);
  index_t last = -1;
  for (index_t c = 0; c < nc; ++c) {
    const index_t o = old_row[c];
    if (o < 0) continue;
    if (o <= last || o >= old_rows) return false;
    to_new[o] = c;
    last = o;
  }
  spare.rows = spare.cols = nc;
  spare.row_ptr.resize(static_cast<std::size_t>(nc) + 1);
  spare.row_ptr[0] = 0;
  spare.col.clear();  // cleared, not freed: the last step's arrays take this step's
  for (index_t c = 0; c < nc; ++c) {
    if (const index_t o = old_row[c]; o >= 0)
      for (offset_t p = coarse.row_ptr[o]; p < coarse.row_ptr[o + 1]; ++p)
        if (const index_t j = to_new[coarse.col[p]]; j >= 0) spare.col.push_back(j);
    spare.row_ptr[c + 1] = static_cast<offset_t>(spare.col.size());
  }
  spare.val.resize(spare.col.size());
  std::swap(coarse, spare);
  return true;
}

bool patch_rows(const CsrView& a, std::span<const index_t> aggregate,
                std::span<const index_t> members_ptr, std::span<const index_t> members,
                std::span<const unsigned char> changed, CsrMatrix& coarse, CsrMatrix& spare) {
  const index_t nc = coarse.rows;
  // where[J]: the position of coarse column J in the row being built; believed only when it
  // points into that row at column J, so it is never reset.
  std::vector<offset_t> where(static_cast<std::size_t>(nc), -1);
  std::vector<std::pair<index_t, double>> sorted;
  spare.rows = spare.cols = nc;
  spare.row_ptr.resize(static_cast<std::size_t>(nc) + 1);
  spare.row_ptr[0] = 0;
  spare.col.clear();
  spare.val.clear();
  bool positive = true;
  for (index_t ic = 0; ic < nc; ++ic) {
    const offset_t cs = coarse.row_ptr[ic], ce = coarse.row_ptr[ic + 1];
    if (!changed[ic]) {
      spare.col.insert(spare.col.end(), coarse.col.begin() + cs, coarse.col.begin() + ce);
      spare.val.insert(spare.val.end(), coarse.val.begin() + cs, coarse.val.begin() + ce);
      spare.row_ptr[ic + 1] = static_cast<offset_t>(spare.col.size());
      continue;
    }
    const auto start = static_cast<offset_t>(spare.col.size());
    for (index_t m = members_ptr[ic]; m < members_ptr[ic + 1]; ++m) {
      const index_t i = members[m];
      for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
        const index_t jc = aggregate[a.col[k]];
        if (jc < 0) continue;
        const offset_t p = where[jc];
        if (p >= start && p < static_cast<offset_t>(spare.col.size()) && spare.col[p] == jc) {
          spare.val[p] += a.val[k];
        } else {
          where[jc] = static_cast<offset_t>(spare.col.size());
          spare.col.push_back(jc);
          spare.val.push_back(0.0 + a.val[k]);  // galerkin()'s first term (a -0.0 becomes +0.0)
        }
      }
    }
    // galerkin()'s order: by column (one entry per column, so any sort gives the same row).
    const auto end = static_cast<offset_t>(spare.col.size());
    sorted.clear();
    for (offset_t p = start; p < end; ++p) sorted.emplace_back(spare.col[p], spare.val[p]);
    std::sort(sorted.begin(), sorted.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    bool diag = false;
    for (offset_t p = start; p < end; ++p) {
      spare.col[p] = sorted[p - start].first;
      spare.val[p] = sorted[p - start].second;
      if (spare.col[p] == ic) diag = spare.val[p] > 0;
    }
    positive = positive && diag;
    spare.row_ptr[ic + 1] = end;
  }
  std::swap(coarse, spare);
  return positive;
}

}  // namespace pamg::detail

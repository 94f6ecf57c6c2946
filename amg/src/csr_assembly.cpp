#include "csr_assembly.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

#include "parallel.hpp"

namespace pamg::detail {

CsrAssembler::CsrAssembler(index_t rows, index_t cols, bool mirror, std::uint64_t expected_entries)
    : mirror_(mirror) {
  m_.rows = rows;
  m_.cols = cols;
  m_.row_ptr.assign(static_cast<std::size_t>(rows) + 1, 0);
  m_.col.reserve(expected_entries);  // capacity only: pages are touched as entries arrive
  m_.val.reserve(expected_entries);
  advise_huge_pages(m_.col.data(), m_.col.capacity() * sizeof(index_t));
  advise_huge_pages(m_.val.data(), m_.val.capacity() * sizeof(double));
  if (mirror_) keep_rows();
}

void CsrAssembler::keep_rows() {
  row_ordered_ = false;
  row_.reserve(m_.col.capacity());
  advise_huge_pages(row_.data(), row_.capacity() * sizeof(index_t));
  // The entries so far came in row order: their rows are the counts, run-length decoded.
  for (index_t i = 0; i < m_.rows; ++i) row_.insert(row_.end(), static_cast<std::size_t>(m_.row_ptr[i + 1]), i);
}

void CsrAssembler::append(std::span<const index_t> row, std::span<const index_t> col,
                          std::span<const double> val) {
  if (row_ordered_) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (row[k] < last_row_) {
        // Count what came before this entry in row order, then keep rows from here on.
        m_.col.insert(m_.col.end(), col.begin(), col.begin() + static_cast<std::ptrdiff_t>(k));
        m_.val.insert(m_.val.end(), val.begin(), val.begin() + static_cast<std::ptrdiff_t>(k));
        keep_rows();
        append(row.subspan(k), col.subspan(k), val.subspan(k));
        return;
      }
      last_row_ = row[k];
      ++m_.row_ptr[row[k] + 1];
    }
  } else {
    row_.insert(row_.end(), row.begin(), row.end());
    for (std::size_t k = 0; k < row.size(); ++k) {
      ++m_.row_ptr[row[k] + 1];
      if (mirror_ && row[k] != col[k]) ++m_.row_ptr[col[k] + 1];
    }
  }
  m_.col.insert(m_.col.end(), col.begin(), col.end());
  m_.val.insert(m_.val.end(), val.begin(), val.end());
}

CsrMatrix CsrAssembler::finish() {
  CsrMatrix m = std::move(m_);
  for (index_t i = 0; i < m.rows; ++i) m.row_ptr[i + 1] += m.row_ptr[i];
  if (!row_ordered_) {
    // Fill pass with row_ptr[i] as row i's cursor: afterwards row_ptr[i] is where row i + 1
    // starts, and one shift restores the offsets (no second array of rows + 1 offsets).
    std::vector<index_t> col;
    std::vector<double> val;
    col.reserve(static_cast<std::size_t>(m.row_ptr[m.rows]));
    val.reserve(col.capacity());
    advise_huge_pages(col.data(), col.capacity() * sizeof(index_t));
    advise_huge_pages(val.data(), val.capacity() * sizeof(double));
    col.resize(col.capacity());
    val.resize(val.capacity());
    auto put = [&](index_t i, index_t j, double v) {
      const offset_t pos = m.row_ptr[i]++;
      col[pos] = j;
      val[pos] = v;
    };
    for (std::size_t k = 0; k < row_.size(); ++k) {
      put(row_[k], m.col[k], m.val[k]);
      if (mirror_ && row_[k] != m.col[k]) put(m.col[k], row_[k], m.val[k]);
    }
    row_ = {};  // give the coordinate arrays back before sorting
    m.col = std::move(col);
    m.val = std::move(val);
    for (index_t i = m.rows; i > 0; --i) m.row_ptr[i] = m.row_ptr[i - 1];
    m.row_ptr[0] = 0;
  }
  sort_and_merge_rows(m);
  return m;
}

void sort_and_merge_rows(CsrMatrix& m) {
  const index_t rows = m.rows;
  bool any_merged = false;
#pragma omp parallel if (rows > kParallelRows)
  {
    std::vector<std::pair<index_t, double>> buf;
#pragma omp for schedule(dynamic, 4096) reduction(|| : any_merged)
    for (index_t i = 0; i < rows; ++i) {
      const offset_t b = m.row_ptr[i], e = m.row_ptr[i + 1];
      bool sorted = true;
      for (offset_t k = b + 1; k < e && sorted; ++k) sorted = m.col[k - 1] < m.col[k];
      if (sorted) continue;
      buf.clear();
      for (offset_t k = b; k < e; ++k) buf.emplace_back(m.col[k], m.val[k]);
      std::stable_sort(buf.begin(), buf.end(),
                       [](const auto& x, const auto& y) { return x.first < y.first; });
      offset_t out = b;
      for (std::size_t k = 0; k < buf.size(); ++k) {
        if (k > 0 && buf[k].first == buf[k - 1].first) {
          m.val[out - 1] += buf[k].second;
          continue;
        }
        m.col[out] = buf[k].first;
        m.val[out] = buf[k].second;
        ++out;
      }
      if (out < e) {
        any_merged = true;
        m.col[out] = -1;  // marks where the shortened row ends (columns are never negative)
      }
    }
  }
  if (!any_merged) return;
  // Close the gaps: a row ends early where its marker stands.
  offset_t pos = 0, b = 0;
  for (index_t i = 0; i < rows; ++i) {
    const offset_t e = m.row_ptr[i + 1];
    offset_t end = b;
    while (end < e && m.col[end] >= 0) ++end;
    for (offset_t k = b; k < end; ++k, ++pos) {
      m.col[pos] = m.col[k];
      m.val[pos] = m.val[k];
    }
    m.row_ptr[i + 1] = pos;
    b = e;
  }
  m.col.resize(static_cast<std::size_t>(pos));
  m.val.resize(static_cast<std::size_t>(pos));
}

}  // namespace pamg::detail

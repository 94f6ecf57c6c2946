#include "pamg/csr.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "large_arrays.hpp"
#include "pamg/error.hpp"
#include "parallel.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pamg {
namespace {

using detail::kParallelRows;

std::string row_msg(index_t i, const std::string& what) {
  return "CSR matrix, row " + std::to_string(i) + ": " + what;
}

}  // namespace

void validate(const CsrView& a, const CsrRequirements& need) {
  if (a.rows < 0 || a.cols < 0) throw Error("CSR matrix: negative dimensions");
  if (a.rows == 0) throw Error("CSR matrix: no rows (empty system)");
  if (need.square && a.rows != a.cols)
    throw Error("CSR matrix: not square (" + std::to_string(a.rows) + " x " +
                std::to_string(a.cols) + ")");
  if (a.row_ptr.size() != static_cast<std::size_t>(a.rows) + 1)
    throw Error("CSR matrix: row pointer has " + std::to_string(a.row_ptr.size()) +
                " entries, expected rows + 1 = " +
                std::to_string(static_cast<long long>(a.rows) + 1));  // no wrap at 2^31 - 1
  if (a.row_ptr[0] != 0) throw Error("CSR matrix: row pointer does not start at 0");
  const offset_t nnz = a.row_ptr[a.rows];
  if (nnz < 0 || a.col.size() != static_cast<std::size_t>(nnz) ||
      a.val.size() != static_cast<std::size_t>(nnz))
    throw Error("CSR matrix: row pointer ends at " + std::to_string(nnz) + " but there are " +
                std::to_string(a.col.size()) + " column indices and " +
                std::to_string(a.val.size()) + " values");
  // Rows are independent: check them in parallel, report the first bad row.
  index_t first_bad = a.rows;
#pragma omp parallel for schedule(static) reduction(min : first_bad) if (a.rows > kParallelRows)
  for (index_t i = 0; i < a.rows; ++i) {
    const offset_t b = a.row_ptr[i], e = a.row_ptr[i + 1];
    // 0 <= b as well: a negative start with b <= e would read before the arrays (found by
    // fuzz_csr; the row before it, which decreases, is reported only after this loop).
    bool ok = 0 <= b && b <= e && e <= nnz;
    bool diag_ok = !need.positive_diagonal;
    for (offset_t k = b; ok && k < e; ++k) {
      const index_t j = a.col[k];
      if (j < 0 || j >= a.cols || !std::isfinite(a.val[k]) || (k > b && j <= a.col[k - 1]))
        ok = false;
      if (j == i && a.val[k] > 0) diag_ok = true;
    }
    if (need.no_empty_rows && b == e) ok = false;
    if (!ok || !diag_ok) first_bad = std::min(first_bad, i);
  }
  if (first_bad == a.rows) return;
  // Describe the first problem of that row, serially.
  const index_t i = first_bad;
  const offset_t b = a.row_ptr[i], e = a.row_ptr[i + 1];
  if (b < 0 || b > e || e > nnz)
    throw Error(row_msg(i, "row pointer " + std::to_string(b) + ".." + std::to_string(e) +
                               " is negative, decreases or exceeds nnz = " + std::to_string(nnz)));
  if (need.no_empty_rows && b == e) throw Error(row_msg(i, "empty row"));
  bool has_diag = false;
  for (offset_t k = b; k < e; ++k) {
    const index_t j = a.col[k];
    if (j < 0 || j >= a.cols)
      throw Error(row_msg(i, "column index " + std::to_string(j) + " out of range [0, " +
                                 std::to_string(a.cols) + ")"));
    if (!std::isfinite(a.val[k]))
      throw Error(row_msg(i, "non-finite value (" + std::to_string(a.val[k]) + ") in column " +
                                 std::to_string(j)));
    if (k > b && j == a.col[k - 1])
      throw Error(row_msg(i, "column " + std::to_string(j) +
                                 " appears twice (use sort_rows with Duplicates::sum to add them)"));
    if (k > b && j < a.col[k - 1])
      throw Error(row_msg(i, "columns not sorted (" + std::to_string(a.col[k - 1]) + " before " +
                                 std::to_string(j) + "; use sort_rows)"));
    if (j == i) {
      has_diag = true;
      if (need.positive_diagonal && !(a.val[k] > 0))
        throw Error(row_msg(i, "diagonal entry " + std::to_string(a.val[k]) +
                                   " is not positive (pamg expects a positive diagonal, e.g. "
                                   "-Laplacian, not Laplacian)"));
    }
  }
  if (need.positive_diagonal && !has_diag) throw Error(row_msg(i, "missing diagonal entry"));
  throw Error(row_msg(i, "invalid"));
}

CsrMatrix from_triplets(index_t rows, index_t cols, std::span<const index_t> row_index,
                        std::span<const index_t> col_index, std::span<const double> values,
                        Duplicates duplicates) {
  if (rows < 0 || cols < 0) throw Error("triplets: negative dimensions");
  if (row_index.size() != col_index.size() || row_index.size() != values.size())
    throw Error("triplets: " + std::to_string(row_index.size()) + " row indices, " +
                std::to_string(col_index.size()) + " column indices, " +
                std::to_string(values.size()) + " values");
  CsrMatrix m;
  m.rows = rows;
  m.cols = cols;
  m.row_ptr.assign(static_cast<std::size_t>(rows) + 1, 0);
  for (std::size_t k = 0; k < row_index.size(); ++k) {
    if (row_index[k] < 0 || row_index[k] >= rows || col_index[k] < 0 || col_index[k] >= cols)
      throw Error("triplets: entry " + std::to_string(k) + " at (" + std::to_string(row_index[k]) +
                  ", " + std::to_string(col_index[k]) + ") outside the " + std::to_string(rows) +
                  " x " + std::to_string(cols) + " matrix");
    ++m.row_ptr[row_index[k] + 1];
  }
  std::partial_sum(m.row_ptr.begin(), m.row_ptr.end(), m.row_ptr.begin());
  m.col.resize(row_index.size());
  m.val.resize(row_index.size());
  std::vector<offset_t> next(m.row_ptr.begin(), m.row_ptr.end() - 1);
  for (std::size_t k = 0; k < row_index.size(); ++k) {
    const offset_t pos = next[row_index[k]]++;
    m.col[pos] = col_index[k];
    m.val[pos] = values[k];
  }
  return sort_rows(m.view(), duplicates);
}

CsrMatrix sort_rows(const CsrView& a, Duplicates duplicates) {
  CsrMatrix m;
  m.rows = a.rows;
  m.cols = a.cols;
  m.row_ptr.assign(static_cast<std::size_t>(a.rows) + 1, 0);
  m.col.resize(a.col.size());
  m.val.resize(a.val.size());
  // Sort each row into place, then compact out the merged duplicates.
  std::vector<offset_t> kept(static_cast<std::size_t>(a.rows), 0);
  index_t dup_row = -1;
  index_t dup_col = -1;
#pragma omp parallel if (a.rows > kParallelRows)
  {
    std::vector<std::pair<index_t, double>> buf;
#pragma omp for schedule(dynamic, 1024)
    for (index_t i = 0; i < a.rows; ++i) {
      const offset_t b = a.row_ptr[i], e = a.row_ptr[i + 1];
      buf.clear();
      for (offset_t k = b; k < e; ++k) buf.emplace_back(a.col[k], a.val[k]);
      std::stable_sort(buf.begin(), buf.end(),
                       [](const auto& x, const auto& y) { return x.first < y.first; });
      offset_t out = b;
      for (std::size_t k = 0; k < buf.size(); ++k) {
        if (k > 0 && buf[k].first == buf[k - 1].first) {
          if (duplicates == Duplicates::reject) {
#pragma omp critical(pamg_dup)
            if (dup_row < 0 || i < dup_row) {
              dup_row = i;
              dup_col = buf[k].first;
            }
          }
          m.val[out - 1] += buf[k].second;
          continue;
        }
        m.col[out] = buf[k].first;
        m.val[out] = buf[k].second;
        ++out;
      }
      kept[i] = out - b;
    }
  }
  if (dup_row >= 0)
    throw Error("CSR matrix, row " + std::to_string(dup_row) + ": column " +
                std::to_string(dup_col) + " appears twice");
  // Compact.
  offset_t pos = 0;
  for (index_t i = 0; i < a.rows; ++i) {
    const offset_t b = a.row_ptr[i];
    for (offset_t k = 0; k < kept[i]; ++k) {
      m.col[pos + k] = m.col[b + k];
      m.val[pos + k] = m.val[b + k];
    }
    pos += kept[i];
    m.row_ptr[i + 1] = pos;
  }
  m.col.resize(pos);
  m.val.resize(pos);
  return m;
}

CsrMatrix copy(const CsrView& a) {
  CsrMatrix m;
  m.rows = a.rows;
  m.cols = a.cols;
  detail::copy_large(m.row_ptr, a.row_ptr);
  detail::copy_large(m.col, a.col);
  detail::copy_large(m.val, a.val);
  return m;
}

void spmv(const CsrView& a, std::span<const double> x, std::span<double> y) {
  const offset_t* rp = a.row_ptr.data();
  const index_t* c = a.col.data();
  const double* v = a.val.data();
  const double* xp = x.data();
#pragma omp parallel for schedule(static) if (a.rows > kParallelRows)
  for (index_t i = 0; i < a.rows; ++i) {
    double s = 0.0;
    for (offset_t k = rp[i]; k < rp[i + 1]; ++k) s += v[k] * xp[c[k]];
    y[i] = s;
  }
}

void residual(const CsrView& a, std::span<const double> b, std::span<const double> x,
              std::span<double> r) {
  const offset_t* rp = a.row_ptr.data();
  const index_t* c = a.col.data();
  const double* v = a.val.data();
  const double* xp = x.data();
#pragma omp parallel for schedule(static) if (a.rows > kParallelRows)
  for (index_t i = 0; i < a.rows; ++i) {
    double s = b[i];
    for (offset_t k = rp[i]; k < rp[i + 1]; ++k) s -= v[k] * xp[c[k]];
    r[i] = s;
  }
}

CsrMatrix transpose(const CsrView& a) {
  CsrMatrix t;
  t.rows = a.cols;
  t.cols = a.rows;
  t.row_ptr.assign(static_cast<std::size_t>(a.cols) + 1, 0);
  const offset_t nnz = a.nnz();
  for (offset_t k = 0; k < nnz; ++k) ++t.row_ptr[a.col[k] + 1];
  std::partial_sum(t.row_ptr.begin(), t.row_ptr.end(), t.row_ptr.begin());
  t.col.resize(nnz);
  t.val.resize(nnz);
  std::vector<offset_t> next(t.row_ptr.begin(), t.row_ptr.end() - 1);
  // Rows in increasing order keep the transposed rows sorted.
  for (index_t i = 0; i < a.rows; ++i)
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const offset_t pos = next[a.col[k]]++;
      t.col[pos] = i;
      t.val[pos] = a.val[k];
    }
  return t;
}

bool is_symmetric(const CsrView& a, double rel_tol) {
  if (a.rows != a.cols) return false;
  // One pass, no transposed copy. Rows are split into one contiguous range per thread. Row i's
  // upper entries (i, j), j > i, are met in increasing i; so, within a range, the mirrors (j, i)
  // in row j are met in the order row j stores them: a cursor per row walks its lower entries
  // (from the first with a column in the range) and must meet exactly i each time. At the end
  // every cursor must stand on the first entry with a column >= j: no lower entry was left
  // without its mirror. Pairs across two ranges (few for a local ordering) are looked up by
  // binary search and counted against the lower entries across ranges: equal counts, each
  // found mirror distinct, so none is missing. The answer does not depend on the split.
  const index_t n = a.rows;
  std::vector<offset_t> cursor(static_cast<std::size_t>(n));
  auto close = [&](offset_t x, offset_t y) {
    return std::abs(a.val[x] - a.val[y]) <= rel_tol * std::max(std::abs(a.val[x]), std::abs(a.val[y]));
  };
  bool sym = true;
  offset_t cross_upper = 0, cross_lower = 0;
#pragma omp parallel reduction(&& : sym) reduction(+ : cross_upper, cross_lower) if (n > kParallelRows)
  {
    index_t lo = 0, hi = n;
#ifdef _OPENMP
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    lo = static_cast<index_t>(static_cast<long long>(n) * t / nt);
    hi = static_cast<index_t>(static_cast<long long>(n) * (t + 1) / nt);
#endif
    const index_t* col = a.col.data();
    for (index_t j = lo; j < hi; ++j) {
      const offset_t b = a.row_ptr[j], e = a.row_ptr[j + 1];
      offset_t k = b;
      while (k < e && col[k] < lo) ++k;
      cross_lower += k - b;
      cursor[j] = k;
    }
    for (index_t i = lo; i < hi && sym; ++i) {
      offset_t k = a.row_ptr[i + 1];
      const offset_t b = a.row_ptr[i];
      while (k > b && col[k - 1] > i) --k;  // first upper entry
      for (; k < a.row_ptr[i + 1]; ++k) {
        const index_t j = col[k];
        offset_t m;
        if (j < hi) {
          m = cursor[j]++;
          if (m >= a.row_ptr[j + 1] || col[m] != i) {
            sym = false;
            break;
          }
        } else {
          const index_t* f = std::lower_bound(col + a.row_ptr[j], col + a.row_ptr[j + 1], i);
          if (f == col + a.row_ptr[j + 1] || *f != i) {
            sym = false;
            break;
          }
          m = f - col;
          ++cross_upper;
        }
        if (!close(k, m)) {
          sym = false;
          break;
        }
      }
    }
    for (index_t j = lo; j < hi && sym; ++j) {
      const offset_t m = cursor[j];
      if (m < a.row_ptr[j + 1] && col[m] < j) sym = false;  // a lower entry without its mirror
    }
  }
  return sym && cross_upper == cross_lower;
}

}  // namespace pamg

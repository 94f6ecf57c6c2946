// The checks of a CSR matrix: validate(), is_symmetric() (pamg/csr.hpp) and the setup's survey,
// which does both and the equilibration test's ranges in one pass (matrix_survey.hpp).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "large_arrays.hpp"
#include "level_values_row.hpp"
#include "matrix_survey.hpp"
#include "pamg/csr.hpp"
#include "pamg/error.hpp"
#include "pamg/huge_vector.hpp"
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

// What can be checked without reading the rows: afterwards row_ptr, col and val have the sizes
// rows + 1, nnz and nnz (a row's own pointers may still be wrong).
void check_shape(const CsrView& a, const CsrRequirements& need) {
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
}

// Whether row i is well formed under need. With Stats, also its diagonal value and its largest
// |a_ij| (diag, big; meaningful when the row is well formed) and, with v32, its values as
// floats and whether they all fit (level_row_values' rule) in the same loop.
template <bool Stats>
bool row_ok(const CsrView& a, const CsrRequirements& need, index_t i, offset_t nnz,
            double& diag, double& big, float* v32 = nullptr, bool* fits = nullptr) {
  const offset_t b = a.row_ptr[i], e = a.row_ptr[i + 1];
  // 0 <= b as well: a negative start with b <= e would read before the arrays (found by
  // fuzz_csr; the row before it, which decreases, is reported only after the loop).
  bool ok = 0 <= b && b <= e && e <= nnz;
  bool diag_ok = !need.positive_diagonal;
  for (offset_t k = b; ok && k < e; ++k) {
    const index_t j = a.col[k];
    const double v = a.val[k];
    if (j < 0 || j >= a.cols || !std::isfinite(v) || (k > b && j <= a.col[k - 1])) ok = false;
    if (j == i && v > 0) diag_ok = true;
    if constexpr (Stats) {
      if (j == i) diag = v;
      big = std::max(big, std::abs(v));
      if (v32 != nullptr) {
        *fits &= detail::fits_float(v);
        v32[k] = static_cast<float>(v);
      }
    }
  }
  if (need.no_empty_rows && b == e) ok = false;
  return ok && diag_ok;
}

// The first problem of a row that row_ok refused, described serially.
[[noreturn]] void throw_row_problem(const CsrView& a, const CsrRequirements& need, index_t i) {
  const offset_t nnz = a.row_ptr[a.rows];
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

// The survey's pass: with Check, validation (default requirements) and the ranges of
// MatrixSurvey; with test_symmetry, the symmetry test of is_symmetric (described there). Without
// Check the matrix must be valid; with it, rows are walked for symmetry only once validated, and
// row pointers of rows not yet validated are clamped into [0, nnz], so that a bad matrix is
// reported, never read outside its arrays. With Check and inv (v32 optional), each validated
// row's 1/a_ii and float copy as Hierarchy::finish_level makes them, while the row is in cache
// (fits: every value fits a float). Returns the first bad row (a.rows when none).
// Clamp false: every row's pointers are known to lie in order within [0, nnz]
// (pointers_in_order), so rows not yet validated are read without clamping.
template <bool Check, bool Clamp = true>
index_t survey_pass(const CsrView& a, bool test_symmetry, double rel_tol,
                    detail::MatrixSurvey& out, double* inv = nullptr, float* v32 = nullptr,
                    bool* fits_float = nullptr) {
  const index_t n = a.rows;
  const offset_t nnz = a.row_ptr[n];
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const double* val = a.val.data();
  auto begin_of = [&](index_t j) { return Clamp ? std::clamp<offset_t>(rp[j], 0, nnz) : rp[j]; };
  auto end_of = [&](index_t j) {
    return Clamp ? std::clamp<offset_t>(rp[j + 1], begin_of(j), nnz) : rp[j + 1];
  };
  auto close = [&](offset_t x, offset_t y) {  // equal values (the common case) first
    const double u = val[x], w = val[y];
    return u == w || std::abs(u - w) <= rel_tol * std::max(std::abs(u), std::abs(w));
  };
  // Every cursor is set before it is read: no zero fill, and huge pages (an 8 MB std::vector at
  // 10^6 rows took 1 954 page faults, the solver_checks phase's all).
  const detail::HugeBuffer<offset_t> cursor(test_symmetry ? static_cast<std::size_t>(n) : 0);
  const CsrRequirements need{};
  index_t first_bad = n;
  double diag_lo = out.diag_lo, diag_hi = out.diag_hi, row_lo = out.row_lo, row_hi = out.row_hi;
  bool sym = test_symmetry;
  offset_t cross_upper = 0, cross_lower = 0;
  bool fits = true;
#pragma omp parallel reduction(min : first_bad, diag_lo, row_lo) reduction(max : diag_hi, row_hi) \
    reduction(&& : sym, fits) reduction(+ : cross_upper, cross_lower) if (n > kParallelRows)
  {
    sym = test_symmetry;  // a reduction's private copy starts at true, not at the shared value
    index_t lo = 0, hi = n;
#ifdef _OPENMP
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    lo = static_cast<index_t>(static_cast<long long>(n) * t / nt);
    hi = static_cast<index_t>(static_cast<long long>(n) * (t + 1) / nt);
#endif
    if (sym)
      for (index_t j = lo; j < hi; ++j) {
        const offset_t b = begin_of(j), e = end_of(j);
        offset_t k = b;
        while (k < e && col[k] < lo) ++k;
        cross_lower += k - b;
        cursor[j] = k;
      }
    for (index_t i = lo; i < hi; ++i) {
      if constexpr (Check) {
        double d = 0.0, big = 0.0;
        // The float copy in the validation's loop; 1/a_ii below (as level_row_values).
        if (!row_ok<true>(a, need, i, nnz, d, big, v32, &fits)) {
          first_bad = std::min(first_bad, i);
          sym = false;
          break;  // the pass is lost: the rows after it need no check
        }
        diag_lo = std::min(diag_lo, d);
        diag_hi = std::max(diag_hi, d);
        row_lo = std::min(row_lo, big);
        row_hi = std::max(row_hi, big);
        if (inv != nullptr) inv[i] = 1.0 / d;  // the row's diagonal, present and positive
      }
      if (!sym) {
        if constexpr (Check) continue;
        else break;
      }
      const offset_t b = rp[i], e = rp[i + 1];
      offset_t k = e;
      while (k > b && col[k - 1] > i) --k;  // first upper entry
      for (; k < e; ++k) {
        const index_t j = col[k];
        offset_t m;
        if (j < hi) {
          m = cursor[j]++;
          if (m >= end_of(j) || col[m] != i) {
            sym = false;
            break;
          }
        } else {  // a pair across two ranges: binary search in row j
          offset_t l = begin_of(j), r = end_of(j);
          while (l < r) {
            const offset_t mid = l + (r - l) / 2;
            if (col[mid] < i) l = mid + 1;
            else r = mid;
          }
          if (l == end_of(j) || col[l] != i) {
            sym = false;
            break;
          }
          m = l;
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
      if (m < end_of(j) && col[m] < j) sym = false;  // a lower entry without its mirror
    }
  }
  out.diag_lo = diag_lo;
  out.diag_hi = diag_hi;
  out.row_lo = row_lo;
  out.row_hi = row_hi;
  out.symmetry_tested = test_symmetry;
  out.symmetric = test_symmetry && sym && cross_upper == cross_lower;
  if (fits_float != nullptr) *fits_float = fits;
  return first_bad;
}

// Whether every row's pointers lie in order within [0, nnz] (one read of the row pointers,
// about 1 ms at 10^6 rows): then the survey's symmetry walk reads rows ahead of the validation
// without clamping their pointers (about 2 of the survey's 7 SpMV-equivalents were its
// per-entry bounds; session 16).
bool pointers_in_order(const CsrView& a) {
  const offset_t nnz = a.row_ptr[a.rows];
  bool ok = 0 <= nnz;
  for (index_t i = 0; i < a.rows; ++i)
    ok &= (0 <= a.row_ptr[i]) & (a.row_ptr[i] <= a.row_ptr[i + 1]);
  return ok;
}

}  // namespace

void validate(const CsrView& a, const CsrRequirements& need) {
  check_shape(a, need);
  const offset_t nnz = a.row_ptr[a.rows];
  // Rows are independent: check them in parallel, report the first bad row.
  index_t first_bad = a.rows;
#pragma omp parallel for schedule(static) reduction(min : first_bad) if (a.rows > kParallelRows)
  for (index_t i = 0; i < a.rows; ++i) {
    double unused_d = 0, unused_big = 0;
    if (!row_ok<false>(a, need, i, nnz, unused_d, unused_big)) first_bad = std::min(first_bad, i);
  }
  if (first_bad < a.rows) throw_row_problem(a, need, first_bad);
}

namespace detail {

void validate_pointers(const CsrView& a) {
  check_shape(a, CsrRequirements{});
  const offset_t nnz = a.row_ptr[a.rows];
  bool ok = true;
  for (index_t i = 0; i < a.rows; ++i)  // 8 bytes a row: a few µs at 2e4 rows
    ok &= (0 <= a.row_ptr[i]) & (a.row_ptr[i] <= a.row_ptr[i + 1]) & (a.row_ptr[i + 1] <= nnz);
  if (!ok) validate(a);  // throws for the first bad row, whatever its problem
}

}  // namespace detail

bool is_symmetric(const CsrView& a, double rel_tol) {
  if (a.rows != a.cols) return false;
  if (a.rows == 0) return true;
  // One pass, no transposed copy. Rows are split into one contiguous range per thread. Row i's
  // upper entries (i, j), j > i, are met in increasing i; so, within a range, the mirrors (j, i)
  // in row j are met in the order row j stores them: a cursor per row walks its lower entries
  // (from the first with a column in the range) and must meet exactly i each time. At the end
  // every cursor must stand on the first entry with a column >= j: no lower entry was left
  // without its mirror. Pairs across two ranges (few for a local ordering) are looked up by
  // binary search and counted against the lower entries across ranges: equal counts, each
  // found mirror distinct, so none is missing. The answer does not depend on the split.
  detail::MatrixSurvey s;
  if (a.row_ptr.size() == static_cast<std::size_t>(a.rows) + 1 && pointers_in_order(a))
    survey_pass<false, false>(a, true, rel_tol, s);
  else
    survey_pass<false>(a, true, rel_tol, s);
  return s.symmetric;
}

namespace detail {

void validate_into(const CsrView& a, CsrMatrix& out) {
  const CsrRequirements need{};
  check_shape(a, need);
  const offset_t nnz = a.row_ptr[a.rows];
  out.rows = a.rows;
  out.cols = a.cols;
  detail::resize_large(out.row_ptr, static_cast<std::size_t>(a.rows) + 1);
  detail::resize_large(out.col, static_cast<std::size_t>(nnz));
  detail::resize_large(out.val, static_cast<std::size_t>(nnz));
  out.row_ptr[0] = 0;
  offset_t* rp = out.row_ptr.data();
  index_t* col = out.col.data();
  double* val = out.val.data();
  index_t first_bad = a.rows;
#pragma omp parallel for schedule(static) reduction(min : first_bad) if (a.rows > kParallelRows)
  for (index_t i = 0; i < a.rows; ++i) {
    double unused_d = 0, unused_big = 0;
    if (!row_ok<false>(a, need, i, nnz, unused_d, unused_big)) {
      first_bad = std::min(first_bad, i);
      continue;  // its pointers may lie outside the arrays: nothing copied
    }
    const offset_t b = a.row_ptr[i], e = a.row_ptr[i + 1];
    rp[i + 1] = e;
    std::copy(a.col.data() + b, a.col.data() + e, col + b);
    std::copy(a.val.data() + b, a.val.data() + e, val + b);
  }
  if (first_bad < a.rows) throw_row_problem(a, need, first_bad);
}

MatrixSurvey survey_matrix(const CsrView& a, bool test_symmetry, FinestValues* values) {
  const CsrRequirements need{};
  check_shape(a, need);
  MatrixSurvey s;
  double* inv = nullptr;
  float* v32 = nullptr;
  if (values != nullptr) {
    values->ready = false;
    resize_large(values->inv_diag, static_cast<std::size_t>(a.rows));
    values->val32.clear();
    if (values->single) resize_large(values->val32, a.val.size());
    inv = values->inv_diag.data();
    v32 = values->single ? values->val32.data() : nullptr;
  }
  bool fits = true;
  const index_t first_bad =
      pointers_in_order(a) ? survey_pass<true, false>(a, test_symmetry, 1e-12, s, inv, v32, &fits)
                           : survey_pass<true>(a, test_symmetry, 1e-12, s, inv, v32, &fits);
  if (first_bad < a.rows) throw_row_problem(a, need, first_bad);
  if (values != nullptr) {
    if (!fits) values->val32.clear();
    values->ready = true;
  }
  return s;
}

}  // namespace detail
}  // namespace pamg

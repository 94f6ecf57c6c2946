#pragma once
// CSR assembly for the file readers. Entries arrive in file order, piece by piece. While their
// rows never decrease (files written row by row, as pamg, PETSc and most tools write them),
// columns and values go straight into what becomes the CSR's arrays and the rows are only
// counted: the peak is the CSR itself. At the first row that goes back (column-major files)
// or for a symmetric file (mirrored entries), the rows are kept too and a count pass + fill
// pass builds the CSR at the end, the coordinate arrays freed right after: the peak is then
// the CSR plus 16 bytes per stored entry, never two CSRs plus the text.
#include <cstdint>
#include <span>
#include <vector>

#include "large_arrays.hpp"  // advise_huge_pages: a 10^7-row CSR in 4 kB pages is a million faults
#include "pamg/csr.hpp"

namespace pamg::detail {

class CsrAssembler {
 public:
  // expected_entries: a capacity hint (the size line's count, bounded by what the file's length
  // could hold); mirror: every off-diagonal (i, j) also stands for (j, i).
  CsrAssembler(index_t rows, index_t cols, bool mirror, std::uint64_t expected_entries);

  // 0-based indices, already checked against the size.
  void append(std::span<const index_t> row, std::span<const index_t> col, std::span<const double> val);
  // The sorted CSR; repeated entries are summed in file order (a mirrored entry right after its
  // original), as from_triplets does.
  CsrMatrix finish();

 private:
  void keep_rows();  // leaves the row-ordered fast path

  CsrMatrix m_;                 // row_ptr[i + 1] counts row i until finish()
  std::vector<index_t> row_;    // rows of the entries, once off the fast path
  bool mirror_;
  bool row_ordered_ = true;
  index_t last_row_ = 0;
};


// In place: sorts every row by column (stable) and sums repeated columns in their order, then
// closes the gaps those leave. Rows already strictly sorted, the common case, are only read.
void sort_and_merge_rows(CsrMatrix& m);

}  // namespace pamg::detail

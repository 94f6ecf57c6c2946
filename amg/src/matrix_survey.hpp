#pragma once
// Private: the setup's checks of the finest matrix in one pass (matrix_checks.cpp). Before,
// pamg::Solver read the matrix three times before the hierarchy touched it: validate(), the
// equilibration test (the diagonal's range, serial) and the symmetry test, about 7 fine-level
// SpMV-equivalents on the seed's 10^6 matrix (docs/solver.md, "Setup profile"); the survey reads
// each row once for all three.
#include <limits>

#include "level_values_row.hpp"
#include "pamg/csr.hpp"

namespace pamg::detail {

struct MatrixSurvey {
  // Over all rows: the diagonal's range and that of the rows' largest |a_ij| (the equilibration
  // test, detail::choose_equilibration).
  double diag_lo = std::numeric_limits<double>::infinity(), diag_hi = 0.0;
  double row_lo = std::numeric_limits<double>::infinity(), row_hi = 0.0;
  bool symmetry_tested = false;
  bool symmetric = false;  // is_symmetric(a), when symmetry_tested
};

// validate(a) with the default requirements (throws its messages), the ranges above and, when
// test_symmetry, is_symmetric(a) -- the same answers as the three separate passes. With values,
// also a's 1/a_ii and (values->single) float copy, those of Hierarchy::finish_level bitwise, in
// the same pass (values->ready afterwards; its arrays are reused when large enough).
MatrixSurvey survey_matrix(const CsrView& a, bool test_symmetry, FinestValues* values = nullptr);

// validate(a) with the default requirements (throws its messages) and out = a, in one pass over
// the rows (each row copied while it is in cache from its checks): Hierarchy::remap validates
// into a spare matrix and swaps it in, where it read A once to validate and again to copy it.
// out's arrays are reused (no new pages while they are large enough); when it throws, out holds
// part of a and part of what it held.
void validate_into(const CsrView& a, CsrMatrix& out);

// The part of validate(a) (default requirements) that reads no row: the sizes, and every row's
// pointers in order within the arrays (throws validate's message, for the first bad row of any
// kind, when they are not). Afterwards the rows can be read safely; their entries are checked by
// the reader (galerkin_values with check, Hierarchy::remap of a matrix handed over).
void validate_pointers(const CsrView& a);

}  // namespace pamg::detail

#pragma once
// Private: a level's 1/a_ii and single-precision copy (Level::inv_diag, Level::val32), row by
// row, for the two passes that make them: Hierarchy::finish_level's own pass over a level, and
// the finest level's from within the setup's survey (matrix_checks.cpp), which reads every
// entry already (session 13: one pass over the 10^6 seed matrix less).
#include <cmath>
#include <vector>

#include "pamg/csr.hpp"

namespace pamg::detail {

// Whether v is 0 or a normal float far from the float range's ends: a level keeps its float
// copy (val32) only when every value is.
inline bool fits_float(double v) {
  const double m = std::abs(v);
  return m == 0.0 || (m >= 1e-30 && m <= 1e30);
}

// Row i's 1/a_ii into inv[i] (0 when the row has no diagonal entry) and, unless v32 is null, its
// values as floats into v32; false when a value is neither 0 nor a normal float: then the level
// keeps the double cycle rather than overflowing or flushing entries to zero.
inline bool level_row_values(const offset_t* rp, const index_t* col, const double* val, index_t i,
                             double* inv, float* v32) {
  bool fits = true;
  inv[i] = 0.0;
  for (offset_t k = rp[i]; k < rp[i + 1]; ++k) {
    if (col[k] == i) inv[i] = 1.0 / val[k];
    if (v32 != nullptr) {
      fits &= fits_float(val[k]);
      v32[k] = static_cast<float>(val[k]);
    }
  }
  return fits;
}

// The finest level's inv_diag and val32 made before the hierarchy exists (survey_matrix), for
// the matrix that becomes level 0 unchanged (not when it is equilibrated). ready: both were
// made; val32 is empty when not asked for or when a value does not fit a float (as finish_level).
struct FinestValues {
  std::vector<double> inv_diag;
  std::vector<float> val32;
  bool single = false;  // val32 was asked for (HierarchyParams::single_precision_cycle)
  bool ready = false;
};

}  // namespace pamg::detail

#pragma once
// Private: level 0's values pass in the fine rows' natural order (galerkin_values.hpp,
// NaturalLayout), called by galerkin_values() with check when the layout was made for the level.
#include <cstdint>

#include "galerkin_values.hpp"
#include "galerkin_values_rows.hpp"

namespace pamg::detail {

// The checked pass (galerkin_values' check) over a's rows 0..n-1 on layout (made for a's rows,
// coarse's rows and, with order, the upper part): writes what the aggregate order writes and
// fills `out` (row_changed: coarse.rows entries). order, upper (both or neither): the fused
// restricted upper part, written at each row's place in the layout; fr: the first sweep ranges
// (2 a.rows entries) or null. Positions that moved are searched for and kept in layout.pos.
// False when a row's count of upper entries is not the layout's: then everything written is
// to be rewritten by the pass in aggregate order.
bool natural_values_pass(const CsrView& a, const index_t* agg, CsrMatrix& coarse,
                         unsigned char* row_changed, float* v32, double* inv,
                         const BlockOrder* order, RestrictedUpper* upper, std::uint32_t* fr,
                         NaturalLayout& layout, ValuesPass& out);

}  // namespace pamg::detail

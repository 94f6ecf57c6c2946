#pragma once
// The line Gauss-Seidel sweep (line_smoother.cpp), called by the sweeps of smoother.cpp when the
// blocks carry lines.
#include <span>

#include "pamg/cycle_kernels.hpp"
#include "pamg/kcycle.hpp"

namespace pamg::detail {

void line_sweep(const CsrView& a, const double* val, std::span<const double> b,
                std::span<double> x, const SmootherBlocks& sb, bool forward);
void line_sweep(const CsrView& a, const float* val, std::span<const double> b,
                std::span<double> x, const SmootherBlocks& sb, bool forward);

// The restricted upper part (cycle_kernels.hpp) of a level swept by lines, for the fused
// residual after one forward line sweep from zero: b - A x is then minus the couplings to the
// rows swept later, other than those of the row's own line (solved with it), and without the
// rounding term of the diagonal (the line factors are those of the values the sweep reads).
// Empty (row_ptr empty: the cycle forms the residual) unless every block sweeps its rows in
// their own order (lines along the rows' numbering: anisotropy in the fastest index).
RestrictedUpper line_restricted_upper(const CsrView& a, std::span<const float> val32,
                                      const SmootherBlocks& sb,
                                      std::span<const index_t> members_ptr,
                                      std::span<const index_t> members);

}  // namespace pamg::detail

#pragma once
// The closed volume's PPE with its null space handled by a projection (session 14,
// FlowParams::consistent_source). Without a free surface the all-Neumann PPE A0 phi = f is
// singular: it has a solution only when f is orthogonal to A0's left null vector w, and the
// discrete source (div u* of LSMPS, the wall terms) is not. The pressure's constant is fixed at
// one anchor particle whose row is replaced by phi_a = value; whatever part of f is not in the
// range then leaves through that row as a point sink: a pressure step at the anchor and a jet
// into it, which the incremental step keeping theta p^n adds up to step / (1 - theta)
// (docs/tank.md, session 13). Here the source is shifted by a constant, f - c 1 (the non-anchor
// rows), with c chosen so that the anchor's own PDE row holds too: then every row of A0 holds,
// the pinned row only picks the constant, and where the anchor sits no longer matters. By
// linearity this takes a second solve with the same matrix (one setup): phi_1 of the source 1,
//   c = r_a(phi_f) / r_a(phi_1),  phi = phi_f - c phi_1,
// r_a the anchor's PDE residual (its rhs minus its row of A0 applied to the solution).
#include <span>
#include <vector>

#include "flow/implicit_operator.hpp"
#include "pamg/backend.hpp"
#include "pamg/particles/neighbors.hpp"

namespace pamg::mps::flow {

// The anchor row a of the all-Neumann matrix assemble_implicit(nbr, coef, fluid, images, 1, 0)
// would build, applied to x, subtracted from f_a + its mirrors' constants (add_image_constants
// with scale 1 and mirror values b): the residual of that row.
double anchor_residual(const particles::NeighborList& nbr, std::span<const double> coef, index_t fluid,
                       std::span<const AffineImage> images, std::span<const double> b, index_t anchor, double f_anchor,
                       std::span<const double> x);

// The pinned particle of a closed volume's PPE: the one fixed row, or particle 0 when none is
// (the solver's fallback pin); throws pamg::Error for more than one (the shift needs one pin).
index_t consistent_anchor(std::span<const std::uint8_t> fixed);

// After the pinned system's solve (sol = phi_f, ppe set up with its matrix): the unit source's
// solve with the same setup, then sol -= c phi_1; returns c and adds that solve's iterations.
// Throws pamg::Error (naming the step) when it does not converge or leaves no residual.
double make_source_consistent(Backend& ppe, const particles::NeighborList& nbr, std::span<const double> coef,
                              index_t fluid, std::span<const AffineImage> images, std::span<const double> b,
                              std::span<const std::uint8_t> fixed, index_t anchor, double f_anchor,
                              std::span<double> sol, int& iterations, long long step);

}  // namespace pamg::mps::flow

#pragma once
// A pressure gradient whose pair terms are antisymmetric and central (FlowParams::pressure_force
// = conservative; issue 10, docs/history/tank-log.md, session 16). The LSMPS gradient
// (G p)_i = sum_j g_ij (p_j - p_i) has g_ji != -g_ij and g_ij not along r_ij = x_j - x_i, so the
// liquid's pressure pairs make force and torque of their own and the walls' terms are not the
// liquid's total. Here
//   (G p)_i = sum_j a_ij r_ij (p_i + p_j),   a_ij = a_ji (one scalar per pair),
// so the pair forces -V a_ij r_ij (p_i + p_j) on i and on j are equal and opposite and along the
// line of the pair: the liquid pairs add no force and no moment, and what the mirrors' terms add
// up to is the whole liquid's. A mirror's a_im is its row's own (the wall's term has no partner).
// The a are the smallest correction (weighted by the kernel (1 - r/re)^2) of the LSMPS weights'
// central, symmetrised part a0_ij = (g_ij - g_ji).r_ij / (2 |r_ij|^2) that makes every row exact
// for a linear pressure: sum_j a_ij r_ij = 0 (a constant p gives no force) and
// sum_j a_ij r_ij r_ij^T = I (a linear p its gradient), D + D(D+1)/2 conditions a row. The
// correction solves the rows' conditions together (they share the pairs): a Lagrange multiplier
// per row and condition, by conjugate gradients on the normal equations, matrix-free, with the
// rows' diagonal blocks and a coarse solve on aggregates as preconditioner
// (flow/conservative_preconditioner.hpp); the construction of Chiu, Wang, Hu &
// Jameson 2012 for conservative meshless schemes, with central pairs. Liquid pairs seen from one
// side only (line of sight) are counted and treated as a mirror's.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "pamg/particles/neighbors.hpp"

namespace pamg::mps::flow {

enum class PressureForce : std::uint8_t {
  lsmps,         // the LSMPS difference form (the default: the step as before, bit for bit)
  conservative,  // the central antisymmetric pair form above
};
std::string_view to_string(PressureForce f);
// "lsmps", "conservative"; pamg::Error naming `what` and the choices otherwise.
PressureForce pressure_force_from(std::string_view name, std::string_view what);

template <int D>
struct ConservativeGradient {
  std::vector<particles::Vec<D>> pair;  // per neighbour entry q (nbr.col): a_ij r_ij (zero in rows >= n)
  int iterations = 0;                   // conjugate-gradient iterations of the correction
  int aggregates = 0;                   // of the preconditioner's coarse space (0: block-Jacobi alone)
  double coarse_bytes = 0.0;            // the coarse matrix and its factor while the solve ran
  double seconds = 0.0;                 // wall time of the whole construction
  double residual = 0.0;                // largest violation of a row's conditions (in l0 units)
  double correction = 0.0;              // rms of a - a0 over rms of a0, the pairs
  long long pairs = 0, wall_terms = 0, one_sided = 0;
};

// all: the liquid particles (first n) then the mirrors; nbr: their visible neighbours (rows >= n
// empty); gradient: the LSMPS coefficients on nbr; re the radius, l0 the spacing; two_level: the
// aggregates' coarse solve beside block-Jacobi (flow/conservative_preconditioner.hpp; false:
// block-Jacobi alone, session 16's first form). Throws pamg::Error when the conditions cannot be
// met to 1e-8 (a row without enough neighbours).
template <int D>
ConservativeGradient<D> conservative_gradient(const particles::NeighborList& nbr,
                                              std::span<const particles::Vec<D>> all, index_t n,
                                              std::span<const particles::Vec<D>> gradient, double re, double l0,
                                              bool two_level = true);

// out_i = sum_j a_ij r_ij (p_j + p_i) over the rows i < n (zero beyond); p and out over `all`.
template <int D>
void apply_conservative_gradient(const particles::NeighborList& nbr, const ConservativeGradient<D>& g, index_t n,
                                 std::span<const double> p, std::span<particles::Vec<D>> out);

}  // namespace pamg::mps::flow

#pragma once
// The stability of Xu shifting at the hybrid's large time steps. Xu et al.'s displacement
// dr_i = alpha rbar_i^2 sum_j r_ij / |r_ij|^3 with alpha = beta U_max dt is a relaxation step
// on the particle layout; with the hybrid's Courant number 1 (U_max dt = l0) and LSMPS radius
// 3.1 l0 (rbar ~ 2 l0) the default beta = 0.04 overshoots the stiffest lattice perturbation
// (the layout's checkerboard is not damped but flipped and grown): the shift then saturates at
// its 0.2 l0 cap every step, and its concentration correction c += dr . grad c, whose error is
// -dr^2/2 c'' per step, becomes an anti-diffusion stronger than D (docs/mixing.md, "Why the
// hybrid under-mixed"). The gain measured here bounds the coefficient.
namespace pamg::mps::hybrid {

// The gain g of one shift on the stiffest alternating perturbation of a square lattice of
// spacing l0 (neighbours within re_in_l0 l0): a displacement e s_i (s_i = +-1 in a column,
// row or checkerboard pattern, along x) gets the shift -g e s_i. alpha_over_l0 = beta U_max dt
// / l0 (= beta times the Courant number). g is linear in alpha; g < 1 damps without overshoot,
// g > 2 is unstable.
double xu_shift_gain(double alpha_over_l0, double re_in_l0);

// beta, reduced where needed so that the gain is at most max_gain at this Courant number.
double stable_shift_beta(double beta, double courant, double re_in_l0, double max_gain = 0.5);

}  // namespace pamg::mps::hybrid

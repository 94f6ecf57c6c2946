#include "hybrid/shift_stability.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pamg/error.hpp"

namespace pamg::mps::hybrid {

double xu_shift_gain(double alpha_over_l0, double re_in_l0) {
  if (!(alpha_over_l0 >= 0.0) || !(re_in_l0 > 1.0))
    throw Error("hybrid: xu_shift_gain needs alpha >= 0 and re > 1 l0");
  // The centre particle's shift, linearised in the perturbation: the neighbours are those of
  // the unperturbed lattice, and each pair's force r/|r|^3 is differentiated along x.
  const int reach = static_cast<int>(std::ceil(re_in_l0));
  double gain = 0.0;
  for (int mode = 0; mode < 3; ++mode) {
    double rbar = 0.0, dsum = 0.0;  // dsum: d(sum_j r_0j,x / |r_0j|^3) / de
    int n = 0;
    for (int j = -reach; j <= reach; ++j)
      for (int i = -reach; i <= reach; ++i) {
        const double d = std::hypot(i, j);
        if ((i == 0 && j == 0) || d >= re_in_l0) continue;
        rbar += d;
        ++n;
        const int s = mode == 0 ? (i % 2 ? -1 : 1) : mode == 1 ? (j % 2 ? -1 : 1)
                                                            : ((i + j) % 2 ? -1 : 1);
        // r = x_0 - x_j = (-i, -j) + e (1 - s) e_x: d(r_x/|r|^3)/dr_x = 1/d^3 - 3 r_x^2/d^5.
        const double rx = -i;
        dsum += (1.0 - s) * (1.0 / (d * d * d) - 3.0 * rx * rx / (d * d * d * d * d));
      }
    rbar /= n;
    gain = std::max(gain, -alpha_over_l0 * rbar * rbar * dsum);
  }
  return gain;
}

double stable_shift_beta(double beta, double courant, double re_in_l0, double max_gain) {
  if (beta <= 0.0) return beta;
  const double g = xu_shift_gain(beta * courant, re_in_l0);
  return g > max_gain ? beta * max_gain / g : beta;
}

}  // namespace pamg::mps::hybrid

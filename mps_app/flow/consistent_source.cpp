#include "flow/consistent_source.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "pamg/error.hpp"

namespace pamg::mps::flow {

double anchor_residual(const particles::NeighborList& nbr, std::span<const double> coef, index_t fluid,
                       std::span<const AffineImage> images, std::span<const double> b, index_t anchor, double f_anchor,
                       std::span<const double> x) {
  // assemble_implicit's row: diagonal sum of c, off-diagonal -c (an image's folded onto its
  // source with its factor); add_image_constants adds c b for an image.
  const double xa = x[static_cast<std::size_t>(anchor)];
  double r = f_anchor;
  for (offset_t q = nbr.row_ptr[anchor]; q < nbr.row_ptr[anchor + 1]; ++q) {
    const index_t j = nbr.col[static_cast<std::size_t>(q)];
    const double c = coef[static_cast<std::size_t>(q)];
    if (j < fluid) {
      r -= c * (xa - x[static_cast<std::size_t>(j)]);
    } else {
      const auto m = static_cast<std::size_t>(j - fluid);
      r -= c * (xa - images[m].factor * x[static_cast<std::size_t>(images[m].source)]);
      r += c * b[m];
    }
  }
  return r;
}

index_t consistent_anchor(std::span<const std::uint8_t> fixed) {
  const auto pinned = std::count(fixed.begin(), fixed.end(), std::uint8_t{1});
  if (pinned > 1)
    throw Error("flow: consistent_source needs one pinned particle (a closed volume), got " + std::to_string(pinned));
  return pinned == 1 ? static_cast<index_t>(std::find(fixed.begin(), fixed.end(), std::uint8_t{1}) - fixed.begin()) : 0;
}

double make_source_consistent(Backend& ppe, const particles::NeighborList& nbr, std::span<const double> coef,
                              index_t fluid, std::span<const AffineImage> images, std::span<const double> b,
                              std::span<const std::uint8_t> fixed, index_t anchor, double f_anchor,
                              std::span<double> sol, int& iterations, long long step) {
  // The unit source in the PDE rows, 0 at the pin.
  const auto un = static_cast<std::size_t>(fluid);
  std::vector<double> one(un, 0.0), sol_one(un, 0.0);
  for (std::size_t i = 0; i < un; ++i) one[i] = fixed[i] ? 0.0 : 1.0;
  const auto rep = ppe.solve(one, sol_one);
  if (!rep.converged)
    throw Error("flow: the consistent source's unit solve did not converge at step " + std::to_string(step) +
                ": relative residual " + std::to_string(rep.relative_residual));
  iterations += rep.iterations;
  const double r_f = anchor_residual(nbr, coef, fluid, images, b, anchor, f_anchor, sol);
  const double r_one = anchor_residual(nbr, coef, fluid, images, std::vector<double>(b.size(), 0.0), anchor, 1.0, sol_one);
  if (!(std::abs(r_one) > 0.0))
    throw Error("flow: consistent_source: the unit source leaves no residual at the pinned particle " +
                std::to_string(anchor) + " at step " + std::to_string(step) + " (its row has no neighbours?)");
  const double c = r_f / r_one;
  for (std::size_t i = 0; i < un; ++i) sol[i] -= c * sol_one[i];
  return c;
}

}  // namespace pamg::mps::flow

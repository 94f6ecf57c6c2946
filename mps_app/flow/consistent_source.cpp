#include "flow/consistent_source.hpp"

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

}  // namespace pamg::mps::flow

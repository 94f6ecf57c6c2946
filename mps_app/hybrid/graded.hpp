#pragma once
// Variable particle resolution for the hybrid (docs/mixing.md, "Graded particles"). At high Pe
// only a thin layer around the dividing streamline between the two streams carries gradients;
// the flow is steady and laminar, so that layer's streamlines are the inlet's middle ones. The
// particles are seeded in lanes (streamlines at the inlet) whose spacing is l_min within a band
// around the middle and grows by a fixed ratio per lane to l_max towards the walls. Each
// particle keeps the spacing of its lane: the flow is incompressible, so the area it stands for,
// l^2, does not change along its path. Its LSMPS radius and shift are scaled by it.
#include <functional>
#include <span>
#include <vector>

#include "hybrid/flow.hpp"
#include "pamg/particles/neighbors.hpp"

namespace pamg::mps::hybrid {

using Vec2g = particles::Vec<2>;

struct Lane {
  double y = 0.0;  // height at the inlet
  double l = 0.0;  // spacing across and along the lane
};

// The lanes across [0, w], symmetric about w/2 (the dividing line lies between two lanes).
// l_min >= l_max: the uniform lanes (m + 1/2) l_max of the uniform hybrid. Else lanes of
// spacing l_min cover |y - w/2| < band (at least one each side), then each lane is `grading`
// times the previous one up to l_max; the lanes of spacing l_max are stretched to end at the
// walls (or, when the graded lanes already reach them, all lanes are scaled to fit).
std::vector<Lane> inlet_lanes(double w, double l_max, double l_min, double band, double grading);

// The stream function of the grid flow on the grid's nodes (psi_y = u, psi_x = -v, psi = 0 on
// the bottom wall at the inlet), bilinear inside a cell; beyond the grid in x, the profile of
// the end column.
class StreamFunction {
 public:
  explicit StreamFunction(const FlowField& flow);
  double operator()(const Vec2g& p) const;

 private:
  const ChannelGrid* g_;
  std::vector<double> psi_;  // (nx + 1) * (ny + 1)
};

// A particle's target spacing from the streamline it is on: the lanes' spacings interpolated in
// psi (the lanes' psi at the inlet).
class LaneSpacing {
 public:
  LaneSpacing(const std::vector<Lane>& lanes, const StreamFunction& psi);
  double at(double psi) const;

 private:
  std::vector<double> psi_, l_;
};

// The starting particles over the channel (x >= 0) and the outlet buffer: square lattices of
// spacings l_max 2^{-k/2} down to l_min, each point kept on the lattice whose spacing is
// nearest its target spacing (in ratio). Points and their target spacings are appended.
void graded_lattice(const ChannelGrid& g, const LaneSpacing& spacing, const StreamFunction& psi,
                    double l_max, double l_min, double x_end, std::vector<Vec2g>& x,
                    std::vector<double>& l);

// The lane-keeping start: on each lane the particles that its seeding would have made, had it
// run forever. Lane m emits a particle every l_m / u_m at (x_first_m, y_m) (the seeding's
// phase), so the start is the lane's streamline traced forward from there with Heun steps of
// dt_trace in `vel` (`move` applies a displacement, walls), a particle written (linearly
// between two trace points) at every multiple of l_m / u_m, until the trace reaches x_end.
// Unlike graded_lattice, whose lattices of other spacings overlap at the grading and cross the
// lanes, every particle then sits on its own lane with the along-lane spacing the flow gives it,
// which a shift along the flow keeps (docs/mixing.md, "Pe 1e6: a lane-keeping start").
// Appends the points, their spacing l_m and their lane's index.
void lane_start(std::span<const Lane> lanes, std::span<const double> lane_u,
                std::span<const double> x_first, double x_end, double dt_trace,
                const std::function<void(std::span<const Vec2g>, std::span<Vec2g>)>& vel,
                const std::function<void(Vec2g&, const Vec2g&)>& move, std::vector<Vec2g>& x,
                std::vector<double>& l, std::vector<int>& lane_of);

// Each shift projected on the flow direction at its particle, d <- (d . u) u / |u|^2 (zero
// where u = 0): the shift then moves a particle only along its lane (the steady streamline),
// never across the layer, so its first-order concentration correction c += d . grad c, which
// lowered M on graded lanes (docs/mixing.md), has nothing to correct there.
// keep_across (in [0, 1]): the share of the component across the flow that is kept (0: along
// the lane only).
void project_on_flow(std::span<Vec2g> d, std::span<const Vec2g> u, double keep_across = 0.0);
// As above, with the share kept depending on the particle's concentration: keep_across inside
// the mixing layer (c = 0.5), keep_far outside it (c = 0 or 1), blended by w = (1 - 4 c (1 - c))^2.
// Where c is uniform the shift's correction c += d . grad c is nil, so the cross-flow shift
// keeps the layout there without moving particles across the layer (docs/mixing.md, session 9).
void project_on_flow(std::span<Vec2g> d, std::span<const Vec2g> u, std::span<const double> c,
                     double keep_across, double keep_far);

// Neighbours within a radius per particle (a gather: j is a neighbour of i when
// |x_j - x_i| < radius[i]), for the first `rows` points of x (the others, e.g. mirrors, get
// empty rows). One cell list for all radii: the points are binned once, in cells of the
// smallest radius, and each target scans the cells its own radius reaches (a coarse target
// scans more, smaller cells: about 4/pi of its candidates are inside, against 9/pi for the
// 3 x 3 cells of its own radius). Rows sorted by j, as NeighborSearch's. (It replaced one
// cell list per group of radii, which binned every point again per group: 58-62 % of the
// graded run; docs/mixing.md, "Cost of the hybrid".)
class GradedSearch {
 public:
  particles::NeighborList build(std::span<const Vec2g> x, std::span<const double> radius,
                                std::size_t rows);

 private:
  void bin(std::span<const Vec2g> x, double cell);

  double cell_ = 0.0;
  Vec2g origin_;
  long dims_[2] = {1, 1};
  std::vector<long> cell_of_;
  std::vector<offset_t> cell_start_;
  std::vector<index_t> sorted_;
  std::vector<std::vector<index_t>> buffers_;  // per thread, reused between steps
};

}  // namespace pamg::mps::hybrid

#pragma once
// What the blades do to the liquid next to them, measured per step (ring.csv of `pamg-mps tank`):
// how many particles are in the band the blades sweep, how many sit inside a solid (a blade
// swept over them, or a step carried them in), and how many crossed a blade's mid-plane within
// its span (a blade thinner than a step's travel can pass over a particle, which then sits on the
// blade's other side).
#include <array>
#include <vector>

#include "tank/geometry.hpp"
#include "tank/scene.hpp"

namespace pamg::mps::tank {

// The band the blades sweep: rd - L/2 < r < rd + L/2 (D/4..D/2 for the standard proportions),
// |z - C| < h/2; grown by `margin` on every side (a band 1.5-2 l0 tall has its lattice layers at
// its edges, so its count jumps with every small drift: a margin of l0 counts the liquid
// around the blades instead).
struct SweptBand {
  double r_in = 0.0, r_out = 0.0, z_lo = 0.0, z_hi = 0.0;
  int blades = 6;
  double thickness = 0.0;  // of a blade
  double hub_radius = 0.0, hub_height = 0.0, disk_radius = 0.0, disk_thickness = 0.0, blade_h = 0.0;
  std::array<double, 2> blade_r{};  // the blades' radial extent
  explicit SweptBand(const Scene& s, double margin = 0.0);
  bool inside(const pp::Vec<3>& x) const;
  long count(const std::vector<pp::Vec<3>>& x) const;
  // Its volume less the solids' share (disk, blades; with a margin also the hub's), over l0^3:
  // a uniform liquid's count.
  double uniform_count(double l0) const;
  // Which side of its nearest blade's mid-plane x is on at impeller angle `angle` (+1 ahead in
  // the sense of rotation, -1 behind), 0 outside the band or more than half a pitch away.
  int side(const pp::Vec<3>& x, double angle) const;
};

// Particles of x inside a solid of g (clearance < 0).
long count_in_solids(const TankGeometry& g, const std::vector<pp::Vec<3>>& x);

// Particles whose side of a blade changed between (before, angle_before) and (after, angle_after).
long count_crossings(const SweptBand& band, const std::vector<pp::Vec<3>>& before, double angle_before,
                     const std::vector<pp::Vec<3>>& after, double angle_after);

}  // namespace pamg::mps::tank

#include "tank/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pamg::mps::tank {

SweptBand::SweptBand(const Scene& s, double margin) {
  const double D = s.D(), rd = 0.5 * s.disk_diameter * D, L = s.blade_length * D, h = s.blade_height * D;
  const double c = s.clearance * s.T();
  r_in = std::max(0.0, rd - 0.5 * L - margin);
  r_out = rd + 0.5 * L + margin;
  z_lo = c - 0.5 * h - margin;
  z_hi = c + 0.5 * h + margin;
  hub_radius = 0.5 * s.hub_diameter * D;
  hub_height = s.hub_height * D;
  disk_radius = rd;
  disk_thickness = s.disk_thickness * D;
  blade_r = {rd - 0.5 * L, rd + 0.5 * L};
  blade_h = h;
  blades = s.blades;
  thickness = s.blade_thickness * D;
}

bool SweptBand::inside(const pp::Vec<3>& x) const {
  const double r = std::hypot(x[0], x[1]);
  return r > r_in && r < r_out && x[2] > z_lo && x[2] < z_hi;
}

long SweptBand::count(const std::vector<pp::Vec<3>>& x) const {
  long n = 0;
  for (const auto& p : x) n += inside(p);
  return n;
}

double SweptBand::uniform_count(double l0) const {
  const double pi = std::numbers::pi;
  const double band = pi * (r_out * r_out - r_in * r_in) * (z_hi - z_lo);
  // The solids inside the band (all of them lie within its height): disk and hub as annuli
  // clipped to [r_in, r_out], the blades whole (they span the band's height and radii).
  auto annulus = [&](double r1, double r2) {
    const double a = std::clamp(r1, r_in, r_out), b = std::clamp(r2, r_in, r_out);
    return pi * (b * b - a * a);
  };
  const double hub_z = std::min(hub_height, z_hi - z_lo);
  const double disk = annulus(hub_radius, disk_radius) * disk_thickness;
  const double hub = annulus(0.0, hub_radius) * hub_z;
  const double blade_volume = blades * (std::min(blade_r[1], r_out) - std::max(blade_r[0], r_in)) * blade_h * thickness;
  return (band - disk - hub - blade_volume) / (l0 * l0 * l0);
}

int SweptBand::side(const pp::Vec<3>& x, double angle) const {
  if (!inside(x)) return 0;
  const double pitch = 2.0 * std::numbers::pi / blades;
  double rel = std::atan2(x[1], x[0]) - angle;
  rel -= pitch * std::round(rel / pitch);  // to the nearest blade: (-pitch/2, pitch/2]
  return rel > 0.0 ? 1 : -1;
}

long count_in_solids(const TankGeometry& g, const std::vector<pp::Vec<3>>& x) {
  long n = 0;
  for (const auto& p : x) n += g.clearance(p) < 0.0;
  return n;
}

long count_crossings(const SweptBand& band, const std::vector<pp::Vec<3>>& before, double angle_before,
                     const std::vector<pp::Vec<3>>& after, double angle_after) {
  long n = 0;
  const double pitch = 2.0 * std::numbers::pi / band.blades;
  for (std::size_t i = 0; i < before.size() && i < after.size(); ++i) {
    const int a = band.side(before[i], angle_before), b = band.side(after[i], angle_after);
    if (a == 0 || b == 0 || a == b) continue;
    // A change of side near the blade, not across the half-pitch line between two blades.
    double rel = std::atan2(after[i][1], after[i][0]) - angle_after;
    rel -= pitch * std::round(rel / pitch);
    if (std::abs(rel) < 0.25 * pitch) ++n;
  }
  return n;
}

}  // namespace pamg::mps::tank

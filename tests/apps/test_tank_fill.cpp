// The wall-conforming fill of the quasi-static run (tank/fill.hpp, docs/tank.md session 10):
// its first liquid row is near every wall face (the lattice fill left 1.16 l0 over the disk at
// 3e4, where the frozen march's slow mode sat), no two particles nearly coincide, and the
// liquid's volume per particle stays l0^3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>

#include "pamg/error.hpp"
#include "tank/fill.hpp"
#include "tank/run.hpp"

namespace tank = pamg::mps::tank;

namespace {

// The face groups: part name plus which way the face looks (up, down, side).
std::map<std::string, double> gaps_by_face(const tank::TankGeometry& g, const std::vector<Eigen::Vector3d>& x,
                                           double l0, const std::string& part) {
  std::vector<pamg::index_t> only;
  for (const auto& p : g.parts)
    if (p.name == part)
      for (pamg::index_t q = p.first; q < p.last; ++q) only.push_back(q);
  const auto gaps = tank::first_row_gaps(g, x, l0, nullptr, only);
  std::map<std::string, double> worst;
  for (pamg::index_t q = 0; q < g.walls.size(); ++q) {
    const double nz = g.walls.normal(q)[2];
    std::string name = g.part_of(q).name;
    if (name.rfind("baffle", 0) == 0) name = "baffles";
    if (name.rfind("blade", 0) == 0) name = "blades";
    name += nz > 0.5 ? " up" : nz < -0.5 ? " down" : " side";
    const double gq = gaps[static_cast<std::size_t>(q)];
    if (gq < 0.0) continue;
    auto [it, fresh] = worst.emplace(name, gq);
    if (!fresh) it->second = std::max(it->second, gq);
  }
  return worst;
}

// The liquid's volume: the 48-gon prism less the baffles and the impeller's solids (as
// TankGeometry.LiquidFillHasTheLiquidVolume; the hub and shaft are under 1e-3 of it).
double liquid_volume(const tank::Scene& s) {
  const double prism = 0.5 * s.tank_sides * 0.25 * std::sin(2 * std::numbers::pi / s.tank_sides) * s.H();
  const double D = s.D();
  const double solids = s.baffles * s.baffle_width * s.baffle_thickness * s.H() +
                        0.5 * s.disk_sides * std::pow(s.disk_diameter * D / 2, 2) *
                            std::sin(2 * std::numbers::pi / s.disk_sides) * s.disk_thickness * D +
                        s.blades * s.blade_length * D * s.blade_thickness * D * s.blade_height * D;
  return prism - solids;
}


struct Filled {
  std::map<std::string, double> gaps;  // largest first-row gap per face group, in l0
  double min_distance = 0.0;           // in l0
  double volume_per_particle = 0.0;    // in l0^3
};

// part: only that part's faces (all when empty).
Filled fill(int particles, bool conforming, const std::string& part = "") {
  tank::Scene s;
  s.particles = particles;
  tank::FillRule rule = tank::quasi_static_fill(s);
  rule.conforming = conforming;
  tank::TankState st;
  tank::prepare(s, st, 0.0, rule);
  const double l0 = st.spacing;
  Filled f{gaps_by_face(st.geometry, st.position, l0, part), tank::min_distance(st.position, l0),
           liquid_volume(s) / static_cast<double>(st.position.size()) / std::pow(l0, 3)};
  std::printf("%d particles, %s fill: %zu liquid, min distance %.3f l0, volume per particle %.4f l0^3\n", particles,
              conforming ? "conforming" : "lattice", st.position.size(), f.min_distance, f.volume_per_particle);
  for (const auto& [name, gap] : f.gaps) std::printf("  %-12s %.3f l0\n", name.c_str(), gap);
  return f;
}

}  // namespace

// At 8.5e3 (l0 = 0.045 m): every horizontal face (bottom, lid, the disk's faces, the blades' and
// hub's caps) has its first row within 0.6 l0 (l0/2 by construction), every face within 1.1 l0
// (the worst: a blade's tip face and the shaft, 1.06), no two particles closer than the rule's
// 0.6 l0, and the liquid's volume per particle within 3 % of l0^3. The lattice fill fails the
// first and last (the void over the disk, 1.05 l0; 1.14 l0^3 per particle).
TEST(TankFill, ConformingFillLeavesNoVoidBesideAnyWall) {
  const Filled f = fill(8500, true);
  for (const auto& [name, gap] : f.gaps) {
    const bool horizontal = name.find(" side") == std::string::npos;
    EXPECT_LT(gap, horizontal ? 0.6 : 1.1) << name;
    EXPECT_GE(gap, 0.49) << name;  // nothing nearer than the clearance
  }
  EXPECT_LT(f.gaps.at("disk side"), 0.9);
  EXPECT_LT(f.gaps.at("tank side"), 0.9);
  EXPECT_LT(f.gaps.at("baffles side"), 0.9);
  EXPECT_GE(f.min_distance, 0.6 - 1e-9);
  EXPECT_NEAR(f.volume_per_particle, 1.0, 0.03);
  const Filled old = fill(8500, false);
  EXPECT_GT(old.gaps.at("disk up"), 1.0);
  EXPECT_GT(std::abs(old.volume_per_particle - 1.0), 0.03);
}

// At 3e4 the lattice plane z = 0.341 m lies 0.16 l0 above the disk's upper face: the lattice fill
// leaves its first row 1.16 l0 from it (the slow mode's plane, docs/tank.md session 9); the
// conforming one 0.5 l0 above and below the disk.
TEST(TankFill, ConformingFillPutsTheFirstRowOverTheDiskAtHalfASpacing) {
  const Filled f = fill(30000, true, "disk"), old = fill(30000, false, "disk");
  EXPECT_LT(f.gaps.at("disk up"), 0.6);
  EXPECT_LT(f.gaps.at("disk down"), 0.6);
  EXPECT_LT(f.gaps.at("disk side"), 0.95);
  EXPECT_GT(old.gaps.at("disk up"), 1.1);
  EXPECT_GE(f.min_distance, 0.6 - 1e-9);
  EXPECT_NEAR(f.volume_per_particle, 1.0, 0.03);
}

TEST(TankFill, RefusesABadSpacing) {
  tank::TankGeometry g;
  tank::build_tank(tank::Scene{}, g);
  tank::FillRule r;
  r.conforming = true;
  EXPECT_THROW(tank::fill_tank(g, 0.0, r), pamg::Error);
}

namespace {
// Particles within 1 l0 of a blade's faces (in front or behind, over the face's span and height;
// the impeller at angle 0), as scripts/tank_blade_zone.py counts them.
int on_blade_faces(const tank::Scene& s, const std::vector<Eigen::Vector3d>& x, double l0) {
  const double D = s.D(), rd = 0.375 * D, L = s.blade_length * D, hb = s.blade_height * D;
  const double half = 0.5 * s.blade_thickness * D, c = s.clearance * s.tank_diameter;
  int n = 0;
  for (const auto& p : x) {
    const double phi = std::atan2(p[1], p[0]), sector = 2 * std::numbers::pi / s.blades;
    const double a = phi - std::round(phi / sector) * sector, r = std::hypot(p[0], p[1]);
    const double along = r * std::cos(a), w = std::abs(r * std::sin(a));
    if (std::abs(p[2] - c) < 0.5 * hb && std::abs(along - rd) < 0.5 * L && w > half && w < half + l0) ++n;
  }
  return n;
}
}  // namespace

// particles.fill (session 14, blade14): the moving run keeps the lattice (offset 0.5) unless the
// scene asks for the conforming rule. At 8.5e3 the blades are 1.5 l0 tall with the disk across
// their middle, and the lattice's one plane inside their height lies 0.05 l0 over the disk: it
// leaves 4 particles on the 12 blade faces (a uniform liquid: ~33), the conforming rule 44.
TEST(TankFill, MovingRunFillKeyChoosesTheConformingRule) {
  tank::Scene s;
  s.particles = 8500;
  const tank::FillRule lattice = tank::moving_fill(s);
  EXPECT_FALSE(lattice.conforming);
  EXPECT_EQ(lattice.offset, 0.5);
  s.fill = "conforming";
  const tank::FillRule conforming = tank::moving_fill(s);
  EXPECT_TRUE(conforming.conforming);
  EXPECT_EQ(conforming.offset, s.qs_lattice_offset);
  s.qs_fill = "lattice";  // the quasi-static key does not choose the moving run's rule
  EXPECT_TRUE(tank::moving_fill(s).conforming);
  tank::TankState a, b;
  tank::prepare(s, a, 0.0, lattice);
  tank::prepare(s, b, 0.0, conforming);
  const int bare = on_blade_faces(s, a.position, a.spacing), filled = on_blade_faces(s, b.position, b.spacing);
  std::printf("particles within 1 l0 of the blade faces: lattice %d, conforming %d\n", bare, filled);
  EXPECT_LT(bare, 10);
  EXPECT_GT(filled, 25);
}

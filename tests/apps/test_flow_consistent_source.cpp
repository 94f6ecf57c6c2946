// FlowParams::consistent_source (session 14, flow/consistent_source.hpp): in a closed volume the
// PPE's source is shifted so that the all-Neumann system is consistent; the pinned particle then
// fixes only the pressure's constant. Without it the remainder leaves through the pinned
// particle as a point sink, so where the pin sits changes the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "flow/projection.hpp"
#include "pamg/error.hpp"

namespace pf = pamg::mps::flow;
namespace pp = pamg::particles;

namespace {
// One step of a swirl in the closed unit box on a jittered 12 x 12 lattice (the jitter makes
// the discrete divergence's sum nonzero), pinned at particle `pin`; the pressure less its mean.
struct Stepped {
  std::vector<double> p;
  double shift = 0.0;
};

Stepped step_pinned_at(std::size_t pin, bool consistent) {
  const int m = 12;
  const double l0 = 1.0 / m, pi = std::acos(-1.0);
  pp::Walls<2> walls;
  pp::add_box<2>(walls, {{0, 0}, {1, 1}}, true);
  std::vector<pf::Vec<2>> x, u;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const double jx = 0.15 * std::sin(1.7 * i + 2.3 * j), jy = 0.15 * std::cos(2.9 * i - 1.1 * j);
      const double px = (i + 0.5 + jx) * l0, py = (j + 0.5 + jy) * l0;
      x.emplace_back(px, py);
      u.emplace_back(std::sin(pi * px) * std::cos(pi * py), -std::cos(pi * px) * std::sin(pi * py));
    }
  pf::FlowParams<2> fp;
  fp.spacing = l0;
  fp.rho = 1.0;
  fp.nu = 1.0 / 6.0;
  fp.dt = 0.01;
  fp.free_surface = false;
  fp.consistent_source = consistent;
  pf::FlowSolver<2> s(walls, fp, x, u);
  std::vector<std::uint8_t> outlet(x.size(), 0);
  outlet[pin] = 1;
  s.set_pressure_outlet(outlet);
  const auto info = s.step();
  Stepped r{s.pressures(), info.source_shift};
  double mean = 0.0;
  for (double v : r.p) mean += v / static_cast<double>(r.p.size());
  for (double& v : r.p) v -= mean;
  return r;
}

double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}
}  // namespace

TEST(FlowConsistentSource, WherethePinSitsNoLongerMatters) {
  const Stepped a = step_pinned_at(13, true), b = step_pinned_at(100, true);
  double scale = 0.0;
  for (double v : a.p) scale = std::max(scale, std::abs(v));
  ASSERT_GT(scale, 0.0);
  EXPECT_NE(a.shift, 0.0);  // the jittered lattice's source was not consistent
  const double with = largest_difference(a.p, b.p);
  EXPECT_LT(with, 1e-5 * scale);
  // The same two pins without the shift: each leaves its own sink in the field.
  const Stepped c = step_pinned_at(13, false), d = step_pinned_at(100, false);
  EXPECT_EQ(c.shift, 0.0);
  EXPECT_GT(largest_difference(c.p, d.p), 100.0 * with);
}

TEST(FlowConsistentSource, TwoPinnedParticlesAreRefused) {
  const int m = 6;
  const double l0 = 1.0 / m;
  pp::Walls<2> walls;
  pp::add_box<2>(walls, {{0, 0}, {1, 1}}, true);
  std::vector<pf::Vec<2>> x, u;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) x.emplace_back((i + 0.5) * l0, (j + 0.5) * l0), u.emplace_back(0.0, 0.0);
  pf::FlowParams<2> fp;
  fp.spacing = l0;
  fp.dt = 0.01;
  fp.nu = 0.1;
  fp.free_surface = false;
  fp.consistent_source = true;
  pf::FlowSolver<2> s(walls, fp, x, u);
  std::vector<std::uint8_t> outlet(x.size(), 0);
  outlet[0] = outlet[5] = 1;
  s.set_pressure_outlet(outlet);
  try {
    s.step();
    FAIL() << "two pins were accepted";
  } catch (const pamg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("consistent_source"), std::string::npos) << e.what();
  }
}

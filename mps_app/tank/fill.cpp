#include "tank/fill.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <utility>

#include "pamg/error.hpp"

namespace pamg::mps::tank {

namespace {

using V3 = Eigen::Vector3d;

// Points hashed on a cubic grid of cell h: which of them lie within r of a point (r <= h).
class PointHash {
 public:
  explicit PointHash(double h) : h_(h) {}
  void add(const V3& x) {
    cells_[key(cell(x[0]), cell(x[1]), cell(x[2]))].push_back(x);
  }
  // Whether a point lies within r of x.
  bool any_within(const V3& x, double r) const {
    const long cx = cell(x[0]), cy = cell(x[1]), cz = cell(x[2]);
    for (long i = cx - 1; i <= cx + 1; ++i)
      for (long j = cy - 1; j <= cy + 1; ++j)
        for (long k = cz - 1; k <= cz + 1; ++k) {
          const auto it = cells_.find(key(i, j, k));
          if (it == cells_.end()) continue;
          for (const V3& y : it->second)
            if ((y - x).squaredNorm() < r * r) return true;
        }
    return false;
  }
  // Every point in the cells the box [lo, hi] touches.
  template <class F>
  void for_each_in_box(const V3& lo, const V3& hi, F&& f) const {
    for (long i = cell(lo[0]); i <= cell(hi[0]); ++i)
      for (long j = cell(lo[1]); j <= cell(hi[1]); ++j)
        for (long k = cell(lo[2]); k <= cell(hi[2]); ++k) {
          const auto it = cells_.find(key(i, j, k));
          if (it != cells_.end())
            for (const V3& y : it->second) f(y);
        }
  }

 private:
  long cell(double v) const { return static_cast<long>(std::floor(v / h_)); }
  static long long key(long i, long j, long k) {
    return ((static_cast<long long>(i) + (1 << 20)) << 42) ^ ((static_cast<long long>(j) + (1 << 20)) << 21) ^
           (static_cast<long long>(k) + (1 << 20));
  }
  double h_;
  std::unordered_map<long long, std::vector<V3>> cells_;
};

// A solid over the column (x, y): its z-range [z0, z1] (a solid without horizontal faces ends
// at the tank's height) and the column's distance from its footprint (negative inside).
struct Over {
  double z0, z1, lateral;
};
// The solids whose footprint lies within `reach` of the column, sorted by z0.
std::vector<Over> solids_over(const TankGeometry& g, double x, double y, double reach) {
  std::vector<Over> b;
  const Eigen::Matrix3d back = Eigen::AngleAxisd(-g.impeller_angle, V3::UnitZ()).toRotationMatrix();
  for (const auto& s : g.solids) {
    const V3 p = s.body == g.impeller_body ? V3(back * V3(x, y, 0.0)) : V3(x, y, 0.0);
    Over o{0.0, g.height, -std::numeric_limits<double>::infinity()};
    for (std::size_t k = 0; k < s.normal.size(); ++k) {
      const V3& n = s.normal[k];
      if (n[2] < -0.5) o.z0 = -s.offset[k];
      else if (n[2] > 0.5) o.z1 = s.offset[k];
      else o.lateral = std::max(o.lateral, n.dot(p) - s.offset[k]);
    }
    if (o.lateral < reach) b.push_back(o);
  }
  std::sort(b.begin(), b.end(), [](const Over& u, const Over& v) { return u.z0 < v.z0; });
  return b;
}

// The column's signed distance from the tank's side facets (positive inside).
double inside_tank(const TankGeometry& g, double x, double y) {
  const auto& tank = g.parts.front();
  const V3 p(x, y, 0.5 * g.height);
  double d = std::numeric_limits<double>::infinity();
  for (index_t q = tank.first; q < tank.last; ++q) {
    const V3 n = g.walls.normal(q);
    if (std::abs(n[2]) > 0.5) continue;  // bottom, top
    d = std::min(d, n.dot(p - g.walls.vertex(q, 0)));
  }
  return d;
}

std::vector<pp::Vec<3>> fill_conforming(const TankGeometry& g, double l0, const FillRule& r) {
  const int nr = static_cast<int>(std::ceil(g.tank_radius / l0)) + 1;
  const double c = r.clearance * l0;
  std::vector<V3> placed;
  for (int j = -nr; j < nr; ++j)
    for (int i = -nr; i < nr; ++i) {
      const double x = (i + r.offset) * l0, y = (j + r.offset) * l0;
      if (inside_tank(g, x, y) <= -c) continue;
      // The liquid intervals along the column: [0, H] less the z-ranges of the solids within
      // `clearance` of it (beside a solid, the column's particles then start l0/2 above and
      // below its horizontal faces, as over it).
      double a = 0.0;
      auto place = [&](double b) {
        const int n = static_cast<int>(std::lround((b - a) / l0));
        for (int k = 0; k < n; ++k) placed.emplace_back(x, y, a + (k + 0.5) * (b - a) / n);
      };
      for (const auto& o : solids_over(g, x, y, c)) {
        if (o.z0 > a) place(o.z0);
        a = std::max(a, o.z1);
        // Beside a vertical face (within `clearance` of it, either side), candidates spaced
        // about l0 over the solid's height (one for a plate thinner than l0, the disk), to be
        // moved out to the face's first row below.
        if (o.lateral > -c) {
          const int n = std::max(1, static_cast<int>(std::lround((o.z1 - o.z0) / l0)));
          for (int k = 0; k < n; ++k) placed.emplace_back(x, y, o.z0 + (k + 0.5) * (o.z1 - o.z0) / n);
        }
      }
      if (a < g.height) place(g.height);
    }
  // Kept as placed: the particles at least `clearance` from every wall. The others, nearest
  // the wall last, are moved out along the wall's normal to `clearance` (or up to 0.9 l0, in
  // steps of 0.1 l0, and up to l0/2 along the wall) and kept at the first place where they are
  // clear of every wall and far enough from every particle kept so far.
  std::vector<V3> kept;
  std::vector<std::pair<double, V3>> near;
  kept.reserve(placed.size());
  for (const V3& p : placed) {
    const double d = g.clearance(p);
    if (d >= c) kept.push_back(p);
    else if (d > -c) near.emplace_back(d, p);
  }
  std::stable_sort(near.begin(), near.end(), [](const auto& u, const auto& v) { return u.first > v.first; });
  const double s = r.min_spacing * l0;
  PointHash hash(s + 0.1 * l0);
  for (const V3& p : kept) hash.add(p);
  for (const auto& [d, p] : near) {
    // Out to `clearance`, or as far as the first row may lie (0.9 l0), or up to l0/2 along the
    // wall, where that crowds.
    V3 n;
    g.clearance(p, n);
    const V3 t1 = (std::abs(n[2]) < 0.9 ? V3(n.cross(V3::UnitZ())) : V3(n.cross(V3::UnitX()))).normalized(),
             t2 = n.cross(t1);
    static const int slides[9][2] = {{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}, {2, 0}, {-2, 0}, {0, 2}, {0, -2}};
    bool done = false;
    for (double target = c; target <= std::max(c, 0.9 * l0) + 1e-12 && !done; target += 0.1 * l0)
      for (const auto& sl : slides) {
        // A particle moved only along the normal, as a row is, keeps min_spacing; one moved
        // further or along the wall fills a hole and keeps min_spacing + 0.1 l0.
        const bool row = target == c && sl[0] == 0 && sl[1] == 0;
        const V3 q = g.push_out(p + 0.25 * l0 * (sl[0] * t1 + sl[1] * t2), target);
        if (g.clearance(q) < (1.0 - 1e-9) * c || hash.any_within(q, row ? s : s + 0.1 * l0)) continue;
        hash.add(q);
        kept.push_back(q);
        done = true;
        break;
      }
  }
  return kept;
}

}  // namespace

FillRule quasi_static_fill(const Scene& s) {
  FillRule r;
  r.offset = s.qs_lattice_offset;
  r.conforming = s.qs_fill == "conforming";
  r.min_spacing = s.qs_fill_min_spacing;
  return r;
}

FillRule moving_fill(const Scene& s) {
  if (s.fill != "conforming") return FillRule{};
  FillRule r = quasi_static_fill(s);
  r.conforming = true;
  return r;
}

std::vector<pp::Vec<3>> fill_tank(const TankGeometry& g, double l0, const FillRule& r) {
  if (!(l0 > 0.0)) throw Error("tank: fill_tank needs a positive spacing");
  if (!r.conforming) return fill_liquid(g, l0, r.clearance * l0, r.offset);
  return fill_conforming(g, l0, r);
}

std::vector<double> first_row_gaps(const TankGeometry& g, const std::vector<pp::Vec<3>>& x, double l0,
                                   std::vector<pp::Vec<3>>* where, const std::vector<index_t>& only) {
  PointHash hash(l0);
  for (const auto& p : x) hash.add(p);
  const double step = 0.25 * l0, window = 0.75 * l0, reach = 3.0 * l0;
  std::vector<double> gaps(static_cast<std::size_t>(g.walls.size()), -1.0);
  if (where) where->assign(gaps.size(), V3::Zero());
  for (index_t q = 0; q < g.walls.size(); ++q) {
    if (!only.empty() && std::find(only.begin(), only.end(), q) == only.end()) continue;
    const V3 n = g.walls.normal(q), v0 = g.walls.vertex(q, 0);
    const int nv = static_cast<int>(g.walls.polygon(q).size());
    double worst = -1.0;
    for (int t = 1; t + 1 < nv; ++t) {  // the fan's triangles
      const V3 e1 = g.walls.vertex(q, t) - v0, e2 = g.walls.vertex(q, t + 1) - v0;
      const int m = std::max(1, static_cast<int>(std::ceil(std::max(e1.norm(), e2.norm()) / step)));
      for (int a = 0; a <= m; ++a)
        for (int b = 0; a + b <= m; ++b) {
          const V3 w = v0 + (a * e1 + b * e2) / m;
          if (g.clearance(w + l0 * n) < (1.0 - 1e-9) * l0) continue;  // a corner or a covered part
          double nearest = reach;
          const V3 lo = w.cwiseMin(w + reach * n) - V3::Constant(window), hi = w.cwiseMax(w + reach * n) + V3::Constant(window);
          hash.for_each_in_box(lo, hi, [&](const V3& y) {
            const V3 e = y - w;
            const double along = e.dot(n);
            if (along > 0.0 && along < nearest && (e - along * n).norm() <= window) nearest = along;
          });
          if (nearest / l0 > worst && where) (*where)[static_cast<std::size_t>(q)] = w;
          worst = std::max(worst, nearest / l0);
        }
    }
    gaps[static_cast<std::size_t>(q)] = worst;
  }
  return gaps;
}

double min_distance(const std::vector<pp::Vec<3>>& x, double l0) {
  PointHash hash(l0);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : x) {
    hash.for_each_in_box(p - V3::Constant(l0), p + V3::Constant(l0),
                         [&](const V3& y) { best = std::min(best, (y - p).norm()); });
    hash.add(p);
  }
  return best / l0;
}

}  // namespace pamg::mps::tank

#include "flow/wall_stress.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "pamg/error.hpp"
#include "pamg/particles/neighbors.hpp"
#include "pamg/particles/polygon_index.hpp"

namespace pamg::mps::flow {

namespace pp = pamg::particles;

namespace {

template <int D>
struct Point {
  pp::Vec<D> x;
  double area;
  index_t polygon;
};

using V3 = Eigen::Vector3d;

// Centroid points of triangle (a, b, c) cut by halving its longest edge until every edge is
// shorter than h: exact for linear fields, about 2 area / h^2 points whatever the shape (a
// tall, thin cylinder facet included).
void triangle_points(const V3& a, const V3& b, const V3& c, double h, index_t q, std::vector<Point<3>>& out) {
  const double ab = (b - a).squaredNorm(), bc = (c - b).squaredNorm(), ca = (a - c).squaredNorm();
  const double longest = std::max({ab, bc, ca});
  if (longest <= h * h) {
    out.push_back({(a + b + c) / 3.0, 0.5 * (b - a).cross(c - a).norm(), q});
    return;
  }
  if (longest == ab) {
    const V3 m = 0.5 * (a + b);
    triangle_points(a, m, c, h, q, out);
    triangle_points(m, b, c, h, q, out);
  } else if (longest == bc) {
    const V3 m = 0.5 * (b + c);
    triangle_points(a, b, m, h, q, out);
    triangle_points(a, m, c, h, q, out);
  } else {
    const V3 m = 0.5 * (c + a);
    triangle_points(a, b, m, h, q, out);
    triangle_points(m, b, c, h, q, out);
  }
}

// Quadrature points of polygon q. 3D: a fan of triangles from vertex 0, each cut as above.
// 2D: the segment in equal pieces no longer than h, the midpoint of each.
template <int D>
void quadrature(const pp::Walls<D>& walls, index_t q, double h, std::vector<Point<D>>& out) {
  if constexpr (D == 3) {
    const auto& poly = walls.polygon(q);
    const V3 a = walls.vertex(q, 0);
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)
      triangle_points(a, walls.vertex(q, static_cast<int>(k)), walls.vertex(q, static_cast<int>(k + 1)), h, q, out);
  } else {
    const pp::Vec<2> a = walls.vertex(q, 0), b = walls.vertex(q, 1);
    const double len = (b - a).norm();
    const int m = std::max(1, static_cast<int>(std::ceil(len / h)));
    for (int k = 0; k < m; ++k) out.push_back({a + ((k + 0.5) / m) * (b - a), len / m, q});
  }
}

// Basis sizes: velocity [s, quadratic terms of s], pressure [1, s, quadratic terms of s]
// (s = d / radius). The pressure's quadratic terms: the fit extrapolates from one side of the
// wall, and a linear fit there is biased by the field's curvature over the fit radius, to
// first order in (radius / R) on a body of radius R: on a dipole p = cos(theta) / r around a
// cylinder the linear fit gave -10 % of the pressure force at 8 particles across, -3.6 % at 16
// (tests/apps/test_cylinder.cpp, WallStress.CurvedFieldsConverge...).
template <int D>
constexpr int kVelocityBasis = D + D * (D + 1) / 2;
template <int D>
constexpr int kPressureBasis = 1 + kVelocityBasis<D>;

template <int D>
Eigen::Matrix<double, kVelocityBasis<D>, 1> velocity_basis(const pp::Vec<D>& s) {
  Eigen::Matrix<double, kVelocityBasis<D>, 1> b;
  int k = 0;
  for (int a = 0; a < D; ++a) b[k++] = s[a];
  for (int a = 0; a < D; ++a)
    for (int c = a; c < D; ++c) b[k++] = s[a] * s[c];
  return b;
}

// The weighted sums of the fits at wall point q (normal n) over the candidate particles.
template <int D>
struct Fit {
  Eigen::Matrix<double, kPressureBasis<D>, kPressureBasis<D>> mp;
  Eigen::Matrix<double, kPressureBasis<D>, 1> bp;
  Eigen::Matrix<double, kVelocityBasis<D>, kVelocityBasis<D>> mv;
  Eigen::Matrix<double, kVelocityBasis<D>, D> bv;
  int count = 0;
  double nearest = 0.0;  // the nearest visible particle's pressure, at distance
  double nearest_distance = 0.0;
};

template <int D, class Range>
Fit<D> accumulate(const pp::Vec<D>& q, const pp::Vec<D>& n, const pp::Vec<D>& uw, const Range& candidates,
                  std::span<const pp::Vec<D>> x, std::span<const pp::Vec<D>> u, std::span<const double> p,
                  const pp::PolygonIndex<D>& index, double rs, double lift, bool velocity) {
  Fit<D> f;
  f.mp.setZero();
  f.bp.setZero();
  f.mv.setZero();
  f.bv.setZero();
  f.nearest_distance = rs;
  const pp::Vec<D> xw = q + lift * n;
  for (index_t j : candidates) {
    const auto sj = static_cast<std::size_t>(j);
    const pp::Vec<D> d = x[sj] - q;
    if (n.dot(d) <= lift) continue;  // behind or on the wall
    const double r = d.norm();
    if (r >= rs) continue;
    if (!index.visible(xw, x[sj])) continue;
    const double w = (1.0 - r / rs) * (1.0 - r / rs);
    const pp::Vec<D> s = d / rs;
    const auto bvj = velocity_basis<D>(s);
    Eigen::Matrix<double, kPressureBasis<D>, 1> bpj;
    bpj[0] = 1.0;
    bpj.template tail<kVelocityBasis<D>>() = bvj;
    f.mp += w * bpj * bpj.transpose();
    f.bp += w * bpj * p[sj];
    if (velocity) {
      f.mv += w * bvj * bvj.transpose();
      f.bv += w * bvj * (u[sj] - uw).transpose();
    }
    if (r < f.nearest_distance) f.nearest_distance = r, f.nearest = p[sj];
    ++f.count;
  }
  return f;
}

// The wall pressure of fit f by the chosen reading (lp: the quadratic fit's factorisation).
template <int D, class Ldlt>
double wall_value(const Fit<D>& f, const Ldlt& lp, PressureFit how) {
  if (how == PressureFit::nearest) return f.nearest;
  if (how == PressureFit::linear) {
    const Eigen::Matrix<double, D + 1, D + 1> m = f.mp.template topLeftCorner<D + 1, D + 1>();
    return m.ldlt().solve(f.bp.template head<D + 1>())[0];
  }
  return lp.solve(f.bp)[0];
}

template <int D>
void check(std::span<const pp::Vec<D>> x, std::size_t nu, std::size_t np, const WallStressOptions<D>& o) {
  if (nu != x.size() || np != x.size())
    throw Error("flow: wall_stress: " + std::to_string(x.size()) + " positions, " + std::to_string(nu) +
                " velocities, " + std::to_string(np) + " pressures");
  if (!(o.radius > 0.0) || !(o.spacing > 0.0)) throw Error("flow: wall_stress needs a positive radius and spacing");
  if (!(o.density > 0.0) || !(o.viscosity >= 0.0)) throw Error("flow: wall_stress needs density > 0, viscosity >= 0");
}

template <int D>
double moment(const pp::Vec<D>& arm, const pp::Vec<D>& f, const V3& e) {
  if constexpr (D == 2) return arm[0] * f[1] - arm[1] * f[0];
  else return arm.cross(f).dot(e);
}

}  // namespace

template <int D>
WallStress<D> wall_stress(const pp::Walls<D>& walls, std::span<const index_t> polygons,
                          std::span<const pp::Vec<D>> x, std::span<const pp::Vec<D>> u, std::span<const double> p,
                          const WallStressOptions<D>& o) {
  check<D>(x, u.size(), p.size(), o);
  std::vector<Point<D>> pts;
  for (index_t q : polygons) {
    if (q < 0 || q >= walls.size())
      throw Error("flow: wall_stress: polygon " + std::to_string(q) + " out of range (" +
                  std::to_string(walls.size()) + ")");
    quadrature<D>(walls, q, o.spacing, pts);
  }
  WallStress<D> t;
  if (pts.empty() || x.empty()) return t;
  const V3 e = o.axis.normalized();
  const double mu = o.density * o.viscosity, rs = o.radius;
  const double lift = 1e-9 * o.radius;  // the point just off the wall, on the liquid's side
  pp::PolygonIndex<D> index(walls, o.radius);
  std::vector<pp::Vec<D>> targets;
  targets.reserve(pts.size());
  for (const auto& q : pts) targets.push_back(q.x);
  pp::NeighborSearch<D> search(o.radius);
  pp::NeighborList nbr;
  search.query(x, targets, nbr);

  std::vector<pp::Vec<D>> fp_pt(pts.size(), pp::Vec<D>::Zero()), fv_pt(pts.size(), pp::Vec<D>::Zero());
  std::vector<std::uint8_t> state(pts.size(), 0);  // 0 used, 1 skipped, 2 dry
  const auto n_pts = static_cast<long>(pts.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (long k = 0; k < n_pts; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    const Point<D>& q = pts[sk];
    const pp::Vec<D> n = walls.normal(q.polygon);
    if (o.wetted && !o.wetted(pp::Vec<D>(q.x + lift * n))) {
      state[sk] = 2;
      continue;
    }
    const pp::Vec<D> uw = walls.velocity_at(q.polygon, q.x);
    const auto f = accumulate<D>(q.x, n, uw, nbr.of(static_cast<index_t>(k)), x, u, p, index, rs, lift, true);
    if (f.count < o.min_points) {
      state[sk] = 1;
      continue;
    }
    const Eigen::LDLT<decltype(f.mp)> lp(f.mp);
    const Eigen::LDLT<decltype(f.mv)> lv(f.mv);
    if (lp.info() != Eigen::Success || lv.info() != Eigen::Success || lv.rcond() < 1e-12 || lp.rcond() < 1e-12) {
      state[sk] = 1;
      continue;
    }
    const double pw = wall_value<D>(f, lp, o.pressure_fit);
    const Eigen::Matrix<double, kVelocityBasis<D>, D> c = lv.solve(f.bv);
    // grad u: G(i, k) = du_i/dx_k = c(k, i) / rs.
    const Eigen::Matrix<double, D, D> g = c.template topRows<D>().transpose() / rs;
    fp_pt[sk] = -pw * n * q.area;
    fv_pt[sk] = mu * (g + g.transpose()) * n * q.area;
  }
  // Summed in order: the result does not depend on the threads.
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Point<D>& q = pts[k];
    if (state[k] == 2) {
      t.dry_area += q.area;
    } else if (state[k] == 1) {
      t.skipped_area += q.area;
    } else {
      const pp::Vec<D> arm = q.x - o.centre;
      t.pressure_force += fp_pt[k];
      t.viscous_force += fv_pt[k];
      t.pressure_torque += moment<D>(arm, fp_pt[k], e);
      t.viscous_torque += moment<D>(arm, fv_pt[k], e);
      t.area += q.area;
      ++t.points;
    }
  }
  t.force = t.pressure_force + t.viscous_force;
  t.torque = t.pressure_torque + t.viscous_torque;
  return t;
}

template <int D>
bool wall_pressure(const pp::Walls<D>& walls, const pp::Vec<D>& point, const pp::Vec<D>& normal,
                   std::span<const pp::Vec<D>> x, std::span<const double> p, const WallStressOptions<D>& o,
                   double& pressure) {
  check<D>(x, x.size(), p.size(), o);
  if (!(normal.norm() > 0.0)) throw Error("flow: wall_pressure needs a nonzero normal");
  pp::PolygonIndex<D> index(walls, o.radius);
  std::vector<index_t> near;
  for (std::size_t j = 0; j < x.size(); ++j)
    if ((x[j] - point).squaredNorm() < o.radius * o.radius) near.push_back(static_cast<index_t>(j));
  const auto f = accumulate<D>(point, pp::Vec<D>(normal.normalized()), pp::Vec<D>::Zero(), near, x, {}, p, index, o.radius,
                               1e-9 * o.radius, false);
  if (f.count < o.min_points) return false;
  const Eigen::LDLT<decltype(f.mp)> lp(f.mp);
  if (lp.info() != Eigen::Success || lp.rcond() < 1e-12) return false;
  pressure = wall_value<D>(f, lp, o.pressure_fit);
  return true;
}

#define PAMG_INSTANTIATE(D)                                                                                       \
  template WallStress<D> wall_stress<D>(const pp::Walls<D>&, std::span<const index_t>, std::span<const pp::Vec<D>>, \
                                        std::span<const pp::Vec<D>>, std::span<const double>,                       \
                                        const WallStressOptions<D>&);                                              \
  template bool wall_pressure<D>(const pp::Walls<D>&, const pp::Vec<D>&, const pp::Vec<D>&,                       \
                                 std::span<const pp::Vec<D>>,                                                     \
                                 std::span<const double>, const WallStressOptions<D>&, double&);
PAMG_INSTANTIATE(2)
PAMG_INSTANTIATE(3)
#undef PAMG_INSTANTIATE

}  // namespace pamg::mps::flow

// The discrete wall force (flow/wall_force.hpp, tank/discrete_wall_force.hpp):
//  - its parts add up to the step's operators (-V G p and V mu L u*, mirrors included), computed
//    here by the library's own gradient and Laplacian;
//  - a constant pressure in a closed box: the difference form gives the walls no pressure term
//    at all, the symmetric form gives each face p0 A n;
//  - the tank's impeller on its own layout with p = cos 3 dphi (known blade-face torque) and a
//    rigid rotation: the routes' values are printed (docs/history/tank-log.md, session 15), the
//    balance of the parts asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "flow/frozen.hpp"
#include "flow/wall_force.hpp"
#include "pamg/error.hpp"
#include "tank/discrete_wall_force.hpp"
#include "tank/fill.hpp"
#include "tank_manufactured.hpp"

namespace flow = pamg::mps::flow;
namespace pp = pamg::particles;
using V3 = Eigen::Vector3d;

namespace {

constexpr double kL0 = 0.1;

flow::FlowParams<3> box_params() {
  flow::FlowParams<3> fp;
  fp.spacing = kL0;
  fp.rho = 1000.0;
  fp.nu = 1e-3;
  fp.dt = 1e-3;
  fp.free_surface = false;
  fp.wall_pressure = flow::WallPressure::hydrostatic;
  return fp;
}

// The unit box [0, 1]^3 (walls facing in) filled with a lattice l0/2 from its walls, jittered.
std::vector<V3> box_lattice(double jitter) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-jitter * kL0, jitter * kL0);
  std::vector<V3> x;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k)
        x.emplace_back((i + 0.5) * kL0 + d(rng), (j + 0.5) * kL0 + d(rng), (k + 0.5) * kL0 + d(rng));
  return x;
}

pp::Walls<3> unit_box() {
  pp::Walls<3> walls;
  pp::add_box<3>(walls, pp::Box<3>{V3::Zero(), V3::Ones()}, true);
  return walls;
}

}  // namespace

TEST(WallForce, ThePartsAddUpToTheStepsGradientAndLaplacian) {
  const auto walls = unit_box();
  const auto fp = box_params();
  const auto x = box_lattice(0.2);
  std::vector<V3> u(x.size());
  std::vector<double> p(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const V3& q = x[i];
    p[i] = 3.0 + q[0] * q[0] - 2.0 * q[1] * q[2];
    u[i] = V3(q[1] * q[1], q[0] * q[2], 1.0 - q[0]);
  }
  const double volume = kL0 * kL0 * kL0;
  const auto split = flow::wall_force_split(walls, fp, x, u, {}, p, volume);
  ASSERT_EQ(split.guarded, 0);  // the Laplacian below is the unguarded one

  // The same operators through the library: mirrors, Neumann pressures, no-slip velocities.
  const double re = fp.radius * kL0;
  pp::MirrorWalls<3> mw(walls, re);
  const auto mirrors = mw.generate(x);
  std::vector<V3> all;
  pp::NeighborList nbr;
  pp::NeighborSearch<3> search(re);
  mw.neighbors(x, mirrors, search, all, nbr);
  ASSERT_EQ(split.mirrors, static_cast<long long>(mirrors.size()));
  std::vector<pp::Role> roles(all.size(), pp::Role::image);
  std::fill(roles.begin(), roles.begin() + static_cast<long>(x.size()), pp::Role::unknown);
  pp::LsmpsParams lp;
  lp.re = re;
  lp.ill_conditioned = pp::IllConditioned::pseudo_inverse;
  const auto c = pp::lsmps_coefficients<3>(all, nbr, lp, roles);
  std::vector<double> pall(all.size());
  std::copy(p.begin(), p.end(), pall.begin());
  pp::mirror_pressures<3>(mirrors, x, p, fp.rho, fp.gravity, std::span<double>(pall).subspan(x.size()));
  std::vector<V3> grad(all.size());
  pp::lsmps_gradient<3>(nbr, c, pall, grad);
  std::vector<V3> um(mirrors.size());
  pp::mirror_velocities<3>(walls, mirrors, u, pp::VelocityBc::no_slip, um);
  std::vector<V3> lap(all.size(), V3::Zero());
  for (int k = 0; k < 3; ++k) {
    std::vector<double> comp(all.size()), out(all.size());
    for (std::size_t i = 0; i < all.size(); ++i) comp[i] = i < x.size() ? u[i][k] : um[i - x.size()][k];
    pp::lsmps_laplacian<3>(nbr, c, comp, out);
    for (std::size_t i = 0; i < x.size(); ++i) lap[i][k] = out[i];
  }
  const double mu = fp.rho * fp.nu;
  V3 total = V3::Zero(), symmetric = V3::Zero();
  double wall_share = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const V3 gp = -volume * grad[i], lu = volume * mu * lap[i];
    EXPECT_LT((split.wall_pressure[i] + split.liquid_pressure[i] - gp).norm(), 1e-12 * (1.0 + gp.norm())) << i;
    EXPECT_LT((split.wall_viscous[i] + split.liquid_viscous[i] - lu).norm(), 1e-12 * (1.0 + lu.norm())) << i;
    total += gp;
    wall_share += split.wall_pressure[i].norm();
  }
  EXPECT_GT(wall_share, 0.0);  // the mirrors carry something (p varies along the walls)
  for (const auto& f : split.polygon_symmetric) symmetric += f.pressure_force;
  symmetric += split.liquid_symmetric.pressure_force + split.self_symmetric.pressure_force;
  EXPECT_LT((symmetric - total).norm(), 1e-10 * (1.0 + total.norm()));
  // The difference form's polygon terms are the mirrors' per-particle terms, shared out.
  V3 polygons = V3::Zero(), mirrors_sum = V3::Zero();
  for (const auto& f : split.polygon) polygons += f.pressure_force + f.viscous_force;
  for (std::size_t i = 0; i < x.size(); ++i) mirrors_sum += split.wall_pressure[i] + split.wall_viscous[i];
  EXPECT_LT((polygons - mirrors_sum).norm(), 1e-12 * (1.0 + mirrors_sum.norm()));
}

TEST(WallForce, AConstantPressurePushesEachFaceWithItsAreaInTheSymmetricFormOnly) {
  const auto walls = unit_box();
  const auto fp = box_params();
  const auto x = box_lattice(0.0);
  const double p0 = 7.0;
  const std::vector<V3> u(x.size(), V3::Zero());
  const std::vector<double> p(x.size(), p0);
  const auto split = flow::wall_force_split(walls, fp, x, u, {}, p, kL0 * kL0 * kL0);
  ASSERT_EQ(split.polygon.size(), 6u);
  for (pamg::index_t q = 0; q < 6; ++q) {
    const auto& f = split.polygon[static_cast<std::size_t>(q)];
    EXPECT_EQ(f.pressure_force.norm(), 0.0) << q;  // p_m = p_s: no term at all
    // The face (area 1) pushes the liquid along its normal (into the liquid) with p0 A: exact
    // but for the box's corners, where no mirror is made through three faces (mirrors.hpp), so
    // the lattice behind them is not complete (measured 0.08 % short).
    const V3 expected = p0 * walls.normal(q);
    const V3 got = split.polygon_symmetric[static_cast<std::size_t>(q)].pressure_force;
    EXPECT_LT((got - expected).norm(), 1e-3 * p0) << q << ": " << got.transpose();
    EXPECT_LT((got - expected).cross(walls.normal(q)).norm(), 1e-12 * p0) << q;  // no tangential part
  }
  // The faces' forces cancel (a closed box), and the self terms vanish where the lattice is whole.
  V3 sum = V3::Zero();
  for (const auto& f : split.polygon_symmetric) sum += f.pressure_force;
  EXPECT_LT(sum.norm(), 1e-12 * p0);
  std::printf("box: face force %.6f of p0 A; self terms %.3g p0\n",
              split.polygon_symmetric[0].pressure_force.norm() / p0, split.self_symmetric.pressure_force.norm() / p0);
}

// Session 16, FlowParams::pressure_force = conservative (flow/conservative_gradient.hpp): on the
// jittered box the liquid pairs of the step's pressure gradient add no force and no moment and the
// self terms vanish, so the faces' terms are the whole liquid's (LSMPS's pairs make a moment); a
// constant pressure gives each face p0 A n to 1 % (the rows' share of a face moves with the
// jitter) and no net force.
TEST(WallForce, TheConservativeFormsFacesCarryTheLiquidsWholePressureForce) {
  const auto walls = unit_box();
  auto fp = box_params();
  const auto x = box_lattice(0.2);
  const std::vector<V3> u(x.size(), V3::Zero());
  std::vector<double> p(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) p[i] = 3.0 + x[i][0] * x[i][0] - 2.0 * x[i][1] * x[i][2];
  const double volume = kL0 * kL0 * kL0;
  const auto lsmps = flow::wall_force_split(walls, fp, x, u, {}, p, volume);
  fp.pressure_force = flow::PressureForce::conservative;
  const auto cons = flow::wall_force_split(walls, fp, x, u, {}, p, volume);
  double faces = 0.0;
  for (const auto& f : cons.polygon_symmetric) faces += f.pressure_force.norm();
  const double moment = cons.liquid_symmetric.pressure_moment.norm() / faces;
  const double moment_lsmps = lsmps.liquid_symmetric.pressure_moment.norm() / faces;
  std::printf("jittered box, p = 3 + x^2 - 2yz, by the faces' |F|: liquid pairs force %.1e moment %.1e (lsmps %.1e / "
              "%.3e), self terms %.1e (lsmps %.3e)\n", cons.liquid_symmetric.pressure_force.norm() / faces, moment,
              lsmps.liquid_symmetric.pressure_force.norm() / faces, moment_lsmps,
              cons.self_symmetric.pressure_force.norm() / faces, lsmps.self_symmetric.pressure_force.norm() / faces);
  EXPECT_LT(cons.liquid_symmetric.pressure_force.norm(), 1e-13 * faces);
  EXPECT_LT(moment, 1e-13);
  EXPECT_LT(cons.self_symmetric.pressure_force.norm(), 1e-9 * faces);
  EXPECT_GT(moment_lsmps, 1e-4);
  // The step's own weights on this layout (a frozen step made them) give the same split without
  // solving again; weights of another stencil are refused.
  {
    auto frozen = fp;
    frozen.incremental = true;
    flow::FlowSolver<3> solver(walls, frozen, x, u);
    std::vector<std::uint8_t> reference(x.size(), 0);
    reference[x.size() / 2] = 1;  // the closed box's one pressure reference
    solver.set_pressure_outlet(reference);
    EXPECT_GT(flow::frozen_step<3>(solver, x).step.conservative_iterations, 0);
    const auto& pairs = solver.conservative_weights().pair;
    const auto reused = flow::wall_force_split(walls, fp, x, u, {}, p, volume, pairs);
    for (std::size_t q = 0; q < cons.polygon_symmetric.size(); ++q)
      EXPECT_NEAR((reused.polygon_symmetric[q].pressure_force - cons.polygon_symmetric[q].pressure_force).norm(), 0.0,
                  1e-12 * faces) << q;
    EXPECT_NEAR((reused.liquid_symmetric.pressure_moment - cons.liquid_symmetric.pressure_moment).norm(), 0.0,
                1e-12 * faces);
    const std::vector<V3> short_pairs(pairs.begin(), pairs.end() - 1);
    EXPECT_THROW(flow::wall_force_split(walls, fp, x, u, {}, p, volume, short_pairs), pamg::Error);
  }

  const double p0 = 7.0;
  const auto constant = flow::wall_force_split(walls, fp, x, u, {}, std::vector<double>(x.size(), p0), volume);
  V3 sum = V3::Zero();
  double worst = 0.0;
  for (pamg::index_t q = 0; q < 6; ++q) {
    const V3 got = constant.polygon_symmetric[static_cast<std::size_t>(q)].pressure_force;
    worst = std::max(worst, (got - p0 * walls.normal(q)).norm() / p0);
    sum += got;
  }
  std::printf("jittered box, constant p0: worst face |F - p0 A n| / p0 A %.2e, net force %.1e p0\n", worst, sum.norm() / p0);
  EXPECT_LT(worst, 2e-2);  // measured 1.06e-2: the jitter moves what each face's rows take
  EXPECT_LT(sum.norm(), 1e-9 * p0);
}

TEST(WallForce, OnTheTanksLayoutTheMomentsBalanceAndTheBladeFacesReadTheKnownTorque) {
  namespace tank = pamg::mps::tank;
  tank::Scene s;
  s.particles = 8500;
  tank::TankState st;
  tank::prepare(s, st, 0.0, tank::quasi_static_fill(s));
  tank_manufactured::manufactured(st, s.omega());  // u = omega x r, p = cos 3 dphi
  const double exact = tank_manufactured::exact_blade_torque(st.geometry);
  const auto fp = tank::frozen_flow_params(s, st);
  const auto t = tank::wall_force_torque(st, fp, {});
  // The parts' moments add up to the particles' (the residue is the field's momentum defect: not
  // zero here, the field is not a flow).
  double parts_p = 0.0, parts_sym = 0.0;
  for (const auto& [name, pv] : t.parts) parts_p += pv.first;
  for (const auto& [name, v] : t.parts_symmetric) parts_sym += v;
  EXPECT_NEAR(parts_p, t.drive_pressure, 1e-12 * (1.0 + std::abs(t.drive_pressure)));
  EXPECT_NEAR(parts_sym, t.drive_pressure_symmetric, 1e-12 * (1.0 + std::abs(t.drive_pressure_symmetric)));
  // Both forms are one operator: the same moment summed over walls, liquid pairs and self terms.
  const double diff_total = t.drive_pressure - t.tank_pressure + t.liquid_pressure;
  const double sym_total = t.drive_pressure_symmetric - t.tank_pressure_symmetric + t.liquid_symmetric + t.self_symmetric;
  EXPECT_NEAR(diff_total, sym_total, 1e-9 * std::abs(exact));
  // The drive is the liquid's torque with its sign turned: the blade faces' pressure on the liquid
  // is minus that on the blades.
  const double blade_faces = t.parts_symmetric.front().second;
  std::printf("blade faces' pressure torque: symmetric form %.5f = %.3f of the exact %.5f (the impeller %.3f); "
              "difference form %.5f; rigid rotation: viscous drive %.4g (blade faces %.4g, hub %.4g, shaft %.4g)\n",
              -blade_faces, -blade_faces / exact, exact, -t.drive_pressure_symmetric / exact,
              -t.parts.front().second.first, t.drive_viscous, t.parts[0].second.second, t.parts[4].second.second,
              t.parts[5].second.second);
  EXPECT_GT(-blade_faces / exact, 0.5);  // the right sign and order (the value: the log)
  // The continuum's Laplacian-form torque of that rotation on the impeller's liquid, by part:
  // -mu omega times the integral of x_h . n_h over the part's faces (-2 mu omega V for a closed
  // body; the overlapping parts' hidden faces counted too), against the split's.
  const double mu_omega = s.density * s.kinematic_viscosity() * s.omega();
  const auto polygons_by_part = tank::impeller_part_polygons(st.geometry);
  double continuum = 0.0;
  for (std::size_t k = 0; k < polygons_by_part.size(); ++k) {
    double xn = 0.0;
    for (pamg::index_t q : polygons_by_part[k].second) {
      const auto& w = st.geometry.walls;
      const auto corners = static_cast<pamg::index_t>(w.polygon(q).size());
      V3 n = w.normal(q), centre = V3::Zero(), area = V3::Zero();
      for (pamg::index_t v = 0; v < corners; ++v) {
        centre += w.vertex(q, v) / static_cast<double>(corners);
        area += 0.5 * w.vertex(q, v).cross(w.vertex(q, (v + 1) % corners));
      }
      n[2] = 0.0, centre[2] = 0.0;
      xn += area.norm() * centre.dot(n);  // x . n is constant on a vertical plane
    }
    continuum += -mu_omega * xn;
    std::printf("rigid rotation, %-11s: the split's viscous %.4g N m, the continuum's mu du/dn %.4g N m\n",
                polygons_by_part[k].first.c_str(), t.parts[k].second.second, -mu_omega * xn);
  }
  std::printf("rigid rotation, impeller: the split's %.4g N m (moments at the wall %.4g), the continuum's %.4g N m\n",
              t.drive_viscous, t.drive_viscous_at_wall, continuum);
  // A rigid rotation with the impeller has no stress: the Laplacian form's traction mu du/dn gives
  // it a viscous torque (printed above), the impeller's frame none.
  EXPECT_GT(std::abs(t.drive_viscous), 1.0);
  EXPECT_LT(std::abs(t.drive_viscous_frame), 1e-9 * std::abs(t.drive_viscous));
}

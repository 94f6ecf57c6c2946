#include "flow/wall_force.hpp"

#include <array>
#include <Eigen/Dense>
#include <string>

#include "flow/keep_rows.hpp"
#include "flow/ppe_rows.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::flow {

namespace pp = pamg::particles;

void ForceAndMoment::add(const ForceAndMoment& o, double share) {
  pressure_force += share * o.pressure_force;
  viscous_force += share * o.viscous_force;
  pressure_moment += share * o.pressure_moment;
  viscous_moment += share * o.viscous_moment;
}

double axial_moment(const Vec<3>& force, const Vec<3>& moment, const Vec<3>& centre, const Vec<3>& axis) {
  return (moment - centre.cross(force)).dot(axis.normalized());
}

WallForceSplit wall_force_split(const pp::Walls<3>& walls, const FlowParams<3>& P, std::span<const Vec<3>> x,
                                std::span<const Vec<3>> u, std::span<const Vec<3>> ustar_in,
                                std::span<const double> p, double volume,
                                std::span<const Vec<3>> step_pairs) {
  const auto un = x.size();
  if (u.size() != un || p.size() != un || (!ustar_in.empty() && ustar_in.size() != un))
    throw Error("wall force: " + std::to_string(un) + " positions but " + std::to_string(u.size()) +
                " velocities, " + std::to_string(ustar_in.size()) + " predicted velocities and " +
                std::to_string(p.size()) + " pressures");
  if (P.free_surface) throw Error("wall force: only a closed domain (FlowParams::free_surface false) is split");
  if (!(volume > 0.0) || !(P.spacing > 0.0)) throw Error("wall force: the volume and the spacing must be positive");
  const std::span<const Vec<3>> ustar = ustar_in.empty() ? u : ustar_in;
  const auto n = static_cast<index_t>(un);
  const double l0 = P.spacing, re = P.radius * l0, mu = P.rho * P.nu;

  // The step's stencil (flow/projection.cpp, steps 1-2 and its guard).
  pp::MirrorWalls<3> mw(walls, re);
  mw.set_line_of_sight(P.line_of_sight);
  std::vector<pp::Mirror<3>> mirrors;
  mw.generate(x, mirrors);
  std::vector<Vec<3>> all;
  pp::NeighborList nbr;
  pp::NeighborSearch<3> search(re);
  mw.neighbors(x, mirrors, search, all, nbr);
  std::vector<pp::Role> roles(all.size(), pp::Role::image);
  std::fill(roles.begin(), roles.begin() + n, pp::Role::unknown);
  pp::LsmpsParams lp;
  lp.re = re;
  lp.ill_conditioned = pp::IllConditioned::pseudo_inverse;
  auto c = pp::lsmps_coefficients<3>(all, nbr, lp, roles);  // its Laplacian guarded in place (memory)
  // The step's pressure gradient (FlowParams::pressure_force): the conservative pair weights take
  // g's place in the pressure terms (flow/conservative_gradient.hpp), LSMPS's stay in the closure.
  // The step's weights when given (the same layout, walls and radius: the same stencil).
  std::vector<Vec<3>> conservative_pairs;
  const bool conservative = P.pressure_force == PressureForce::conservative;
  if (conservative && !step_pairs.empty() && step_pairs.size() != static_cast<std::size_t>(nbr.size()))
    throw Error("wall force: the step's conservative weights hold " + std::to_string(step_pairs.size()) +
                " entries, the layout's stencil " + std::to_string(nbr.size()));
  if (conservative && step_pairs.empty())
    conservative_pairs = conservative_gradient<3>(nbr, all, n, c.gradient, re, l0).pair;
  const std::span<const Vec<3>> pressure_g =
      !conservative ? std::span<const Vec<3>>(c.gradient)
                    : (step_pairs.empty() ? std::span<const Vec<3>>(conservative_pairs) : step_pairs);
  double n0 = 0.0, lambda0 = 0.0;
  lattice_moments<3>(l0, re, n0, lambda0);
  std::vector<AffineImage> neumann(mirrors.size());
  for (std::size_t m = 0; m < mirrors.size(); ++m) neumann[m] = {mirrors[m].source, 1.0};
  std::vector<double>& lap = c.laplacian;
  // No particle is fixed here: the closed tank's one pressure reference sits in the bulk, where
  // no row is guarded either way.
  const std::vector<std::uint8_t> fixed(un, 0);
  WallForceSplit r;
  r.guarded = static_cast<long long>(
      guard_ppe_rows<3>(nbr, lap, n, neumann, fixed, all, re, n0, lambda0, P.ppe_guard, P.dt * P.nu, P.ppe_guard_ratio)
          .size());
  r.mirrors = static_cast<long long>(mirrors.size());

  // Mirror pressures: p_s + w_s c_m (the header).
  std::vector<double> pall(all.size());
  std::copy(p.begin(), p.end(), pall.begin());
  pp::mirror_pressures<3>(mirrors, x, p, P.rho, P.gravity, std::span<double>(pall).subspan(un));
  std::vector<double> constant(mirrors.size());
  for (std::size_t m = 0; m < mirrors.size(); ++m) constant[m] = pall[un + m] - p[static_cast<std::size_t>(mirrors[m].source)];
  if (P.wall_pressure == WallPressure::viscous && P.nu > 0.0 && P.wall_bc == pp::VelocityBc::no_slip) {
    const auto closure = P.incremental ? u : ustar;  // p^n's closure takes u^n, the plain step's u*
    std::vector<Vec<3>> um(mirrors.size());
    pp::mirror_velocities<3>(walls, mirrors, closure, P.wall_bc, um);
    const auto gv = viscous_wall_gradient<3>(nbr, c, mirrors, closure, um, mu);
    for (std::size_t m = 0; m < mirrors.size(); ++m) {
      const auto s = static_cast<std::size_t>(mirrors[m].source);
      constant[m] += gv[s].dot(mirrors[m].position - x[s]);
    }
  }
  std::vector<double> keep;
  if (P.incremental)
    keep = pressure_keep_field<3>(walls, mirrors, std::vector<Vec<3>>(x.begin(), x.end()), P.pressure_keep_rows,
                                  P.pressure_keep, P.pressure_keep_distance * l0);
  for (std::size_t m = 0; m < mirrors.size(); ++m) {
    const auto s = static_cast<std::size_t>(mirrors[m].source);
    const double theta = keep.empty() ? P.pressure_keep : keep[s];
    const double w = !P.incremental || P.consistent_increment ? 1.0 : theta;
    pall[un + m] = p[s] + w * constant[m];
  }
  std::vector<Vec<3>> um(mirrors.size());
  pp::mirror_velocities<3>(walls, mirrors, ustar, P.wall_bc, um);

  r.polygon.assign(static_cast<std::size_t>(walls.size()), ForceAndMoment{});
  r.polygon_symmetric = r.polygon_unit = r.polygon_rigid = r.polygon_at_wall = r.polygon_rigid_at_wall = r.polygon;
  r.wall_pressure.assign(un, Vec<3>::Zero());
  r.wall_viscous.assign(un, Vec<3>::Zero());
  r.liquid_pressure.assign(un, Vec<3>::Zero());
  r.liquid_viscous.assign(un, Vec<3>::Zero());
  // A mirror seen through several polygons (face of face, edge, vertex) gives each the part of a
  // term along its normal: F = sum_k a_k n_k by least squares, polygon k takes a_k n_k, the rest
  // (normal to them all) is shared equally. At a box's corner that is the term's component on
  // each face, so each face gets p0 A n of a constant pressure (not half of a diagonal force).
  struct Share {
    index_t polygon;
    Eigen::Matrix3d take;  // of a term F, polygon's part take F; they add up to the identity
  };
  std::vector<std::vector<Share>> shares(mirrors.size());
  std::array<index_t, 2> buffer{};
  for (std::size_t m = 0; m < mirrors.size(); ++m) {
    const auto through = mw.through(mirrors[m], buffer);
    if (through.empty()) throw Error("wall force: a mirror is seen through no polygon");
    const auto k = static_cast<Eigen::Index>(through.size());
    if (k == 1) {
      shares[m].push_back({through[0], Eigen::Matrix3d::Identity()});
      continue;
    }
    Eigen::Matrix<double, 3, Eigen::Dynamic> normals(3, k);
    for (Eigen::Index a = 0; a < k; ++a) normals.col(a) = walls.normal(through[static_cast<std::size_t>(a)]);
    const Eigen::MatrixXd pinv = normals.completeOrthogonalDecomposition().pseudoInverse();  // k x 3
    const Eigen::Matrix3d rest = (Eigen::Matrix3d::Identity() - normals * pinv) / static_cast<double>(k);
    for (Eigen::Index a = 0; a < k; ++a)
      shares[m].push_back({through[static_cast<std::size_t>(a)], normals.col(a) * pinv.row(a) + rest});
  }
  for (index_t i = 0; i < n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    Vec<3> gsum = Vec<3>::Zero(), liquid_sym = Vec<3>::Zero();
    for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) {
      const auto sq = static_cast<std::size_t>(q);
      const auto j = static_cast<std::size_t>(nbr.col[sq]);
      const Vec<3>& gij = pressure_g[sq];
      gsum += gij;
      const Vec<3> fp = -volume * (pall[j] - p[si]) * gij, fs = -volume * (pall[j] + p[si]) * gij;
      const Vec<3> fv = volume * mu * lap[sq] * ((j < un ? ustar[j] : um[j - un]) - ustar[si]);
      if (j < un) {
        r.liquid_pressure[si] += fp;
        r.liquid_viscous[si] += fv;
        liquid_sym += fs;
        continue;
      }
      r.wall_pressure[si] += fp;
      r.wall_viscous[si] += fv;
      const Vec<3> fu = -2.0 * volume * gij;
      const pp::Mirror<3>& mj = mirrors[j - un];
      const auto& body = walls.motion(mj.body);
      const Vec<3> fr = volume * mu * lap[sq] *
                        (2.0 * body.velocity_at(mj.wall_point) - body.velocity_at(x[static_cast<std::size_t>(mj.source)]) -
                         body.velocity_at(x[si]));
      for (const Share& sh : shares[j - un]) {
        const auto q = static_cast<std::size_t>(sh.polygon);
        const Vec<3> a = sh.take * fp, b = sh.take * fv, d = sh.take * fs, e = sh.take * fu;
        r.polygon[q].add({a, b, x[si].cross(a), x[si].cross(b)});
        r.polygon_symmetric[q].add({d, Vec<3>::Zero(), x[si].cross(d), Vec<3>::Zero()});
        r.polygon_unit[q].add({e, Vec<3>::Zero(), x[si].cross(e), Vec<3>::Zero()});
        const Vec<3> h = sh.take * fr;
        r.polygon_rigid[q].add({Vec<3>::Zero(), h, Vec<3>::Zero(), x[si].cross(h)});
        const Vec<3> nq = walls.normal(sh.polygon);
        const Vec<3> xw = x[si] - (x[si] - walls.vertex(sh.polygon, 0)).dot(nq) * nq;
        r.polygon_at_wall[q].add({d, b, xw.cross(d), xw.cross(b)});
        r.polygon_rigid_at_wall[q].add({Vec<3>::Zero(), h, Vec<3>::Zero(), xw.cross(h)});
      }
    }
    const Vec<3> self = 2.0 * volume * p[si] * gsum;
    r.liquid_symmetric.add({liquid_sym, Vec<3>::Zero(), x[si].cross(liquid_sym), Vec<3>::Zero()});
    r.self_symmetric.add({self, Vec<3>::Zero(), x[si].cross(self), Vec<3>::Zero()});
    const ForceAndMoment liquid{r.liquid_pressure[si], r.liquid_viscous[si], x[si].cross(r.liquid_pressure[si]),
                                x[si].cross(r.liquid_viscous[si])};
    r.liquid.add(liquid);
    const Vec<3> g = P.rho * volume * P.gravity;
    r.gravity_force += g;
    r.gravity_moment += x[si].cross(g);
  }
  return r;
}

}  // namespace pamg::mps::flow

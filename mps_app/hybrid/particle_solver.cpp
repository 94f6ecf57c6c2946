#include "hybrid/particle_solver.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/resources.hpp"
#include "flow/memory.hpp"
#include "hybrid/checkpoint.hpp"
#include "hybrid/graded.hpp"
#include "hybrid/random_walk.hpp"
#include "hybrid/shift_stability.hpp"
#include "pamg/error.hpp"
#include "pamg/particles/neighbors.hpp"
#include "pamg/particles/shifting.hpp"

namespace pamg::mps::hybrid {

namespace pp = pamg::particles;

// The start: c of the inlet stream the particle came from, found by tracing it back along
// the (divergence-free, Pollock) grid velocity to the inlet: the unmixed advected state, so
// that one transit of the fluid near the interface builds the diffusive layer (1/2 when the
// trace does not reach the inlet, e.g. in a corner eddy).
double unmixed_concentration(const FlowField& flow, const Vec2& start) {
  const auto& g = *flow.grid;
  const double h = g.h(), w = g.params().width;
  double x = start[0], y = start[1];
  for (int s = 0; s < 200000; ++s) {
    double u1, v1, u2, v2;
    pollock_velocity(flow, x, y, u1, v1);
    const double sp = std::max(std::hypot(u1, v1), 1e-3);
    const double dt = 0.2 * h / sp;
    pollock_velocity(flow, x - dt * u1, y - dt * v1, u2, v2);
    reflect_move(g, x, y, -0.5 * dt * (u1 + u2), -0.5 * dt * (v1 + v2), false);
    if (x < 0.0) return inlet_concentration(y, w);
  }
  return 0.5;
}

HybridResult run_hybrid(const FlowField& flow, const HybridRunParams& p, HybridCheckpoints* ck) {
  const auto t0 = std::chrono::steady_clock::now();
  auto mark = t0;
  // Adds the time since the last mark to a phase (the phases tile the run).
  auto charge = [&mark](double& phase) {
    const auto now = std::chrono::steady_clock::now();
    phase += std::chrono::duration<double>(now - mark).count();
    mark = now;
  };
  const auto& hy = p.hybrid;
  const auto& g = *flow.grid;
  const double w = g.params().width, L = g.length(), diff = 1.0 / p.peclet;
  const double l0 = w / hy.particles_per_width, re = hy.re * l0;
  const double buffer = std::ceil(hy.re + 1.0) * l0;
  // Graded particles (hybrid/graded.hpp): lanes of l_min around the inlet's middle, l0 beyond.
  const bool graded = hy.fine_particles_per_width > hy.particles_per_width;
  const double l_min = graded ? w / hy.fine_particles_per_width : l0;
  const double layer = std::sqrt(diff * g.path_length());  // the outlet's sqrt(D T)
  const std::vector<Lane> lanes = inlet_lanes(w, l0, l_min, hy.fine_band * layer, hy.grading);
  const MlsGridVelocity vel(flow, hy.velocity_table);
  HybridResult res;
  res.l0 = l0;
  res.l_min = l_min;
  res.lanes = static_cast<int>(lanes.size());
  res.dt = hy.courant * std::max(l0, g.h()) / vel.max_speed();
  const double dt = res.dt;
  const double transit = g.path_length();  // U = 1
  const double t_start = hy.flow_throughs * transit, t_end = t_start + hy.sample_throughs * transit;
  const long long steps = static_cast<long long>(std::ceil(t_end / dt));
  res.steps = static_cast<double>(steps);
  res.diffusion_number = diff * dt / (l_min * l_min);

  // The lattice over the channel and both buffers.
  std::vector<Vec2> x;
  std::vector<double> c, ls;  // ls: each particle's spacing
  const int nxl = static_cast<int>(std::floor((L + 2 * buffer) / l0));
  const int nyl = static_cast<int>(std::round(g.height() / l0));
  double per_length = 0.0;  // graded: particles per unit length of the bounding box, over w
  for (const auto& ln : lanes) per_length += 1.0 / ln.l;
  const long long lattice = graded ? static_cast<long long>(std::ceil((L + 2 * buffer) * g.height() / w * per_length))
                                   : static_cast<long long>(nxl) * nyl;
  // Before the particles are made (each is traced back to the inlet): their expected peak, from
  // the lattice over the channel's bounding box (an upper bound of the count), on top of what the
  // flow solve holds now (the implicit diffusion's system, if the diffusion number makes it
  // implicit; docs/mixing.md), refused when the machine cannot hold it.
  const bool implicit = res.diffusion_number > hy.implicit_threshold;
  const flow::FlowMemoryEstimate memory =
      flow::estimate_flow_memory(2, lattice, hy.re, hy.solver, 1, implicit ? 1 : 0);
  if (memory.known) {
    const double bytes = memory.bytes - memory.base + static_cast<double>(peak_rss_bytes());
    if (p.progress)
      std::fprintf(stderr, "hybrid: expected peak memory %.3f GB (the flow's %.3f GB so far; %s)\n",
                   bytes / 1e9, peak_rss_bytes() / 1e9, memory.detail.c_str());
    require_memory(bytes, "the hybrid with up to " + std::to_string(lattice) + " particles (" +
                              memory.detail + ")");
  }
  auto move = [&](Vec2& q, const Vec2& d) {
    const Vec2 start = q;
    if (q[0] < 0.0 || q[0] >= L) {
      q += d;
      q[1] = std::clamp(q[1], 1e-9 * l0, w - 1e-9 * l0);
      if (q[0] >= 0.0 && q[0] < L && !g.fluid_at(q[0], q[1])) q = start;
      return;
    }
    double a = q[0], b = q[1];
    reflect_move(g, a, b, d[0], d[1], false);
    q = Vec2(a, b);
    const bool ok = (q[0] < 0.0 || q[0] >= L) ? (q[1] > 0.0 && q[1] < w) : g.fluid_at(q[0], q[1]);
    if (!ok) {
      q = start;
      ++res.wall_corrections;
    }
  };
  const bool fill = !(ck && ck->resuming());  // a resume reads its particles
  if (fill && !graded)
    for (int m = 0; m < nyl; ++m)
      for (int k = 0; k < nxl; ++k) {
        const Vec2 q((k + 0.5) * l0 - buffer, (m + 0.5) * l0);
        const bool in = (q[0] < 0.0 || q[0] >= L) ? q[1] < w : g.fluid_at(q[0], q[1]);
        if (!in) continue;
        x.push_back(q);
        c.push_back(q[0] < 0.0 ? inlet_concentration(q[1], w) : unmixed_concentration(flow, q));
      }
  if (fill && graded && hy.lane_start) {
    // Every lane's particles as its seeding would have left them (graded.hpp): no lattice.
    std::vector<double> lane_u, first;
    for (const auto& ln : lanes) {
      lane_u.push_back(inlet_velocity(flow.inlet, ln.y, w));
      first.push_back(0.5 * ln.l - buffer);
    }
    std::vector<int> lane_of;
    lane_start(lanes, lane_u, first, L + buffer, 0.25 * dt,
               [&](std::span<const Vec2> q, std::span<Vec2> u) { vel(q, u); }, move, x, ls, lane_of);
    for (int m : lane_of) c.push_back(inlet_concentration(lanes[m].y, w));
    res.wall_corrections = 0;  // the trace's are not the run's
  }
  if (fill && graded && !hy.lane_start) {
    // The inlet buffer in lanes, the rest on lattices of the target spacing (from psi).
    for (const auto& ln : lanes)
      for (double xq = 0.5 * ln.l - buffer; xq < 0.0; xq += ln.l) {
        x.emplace_back(xq, ln.y);
        ls.push_back(ln.l);
        c.push_back(inlet_concentration(ln.y, w));
      }
    const StreamFunction psi(flow);
    const LaneSpacing spacing(lanes, psi);
    const std::size_t first = x.size();
    graded_lattice(g, spacing, psi, l0, l_min, L + buffer, x, ls);
    for (std::size_t i = first; i < x.size(); ++i) c.push_back(unmixed_concentration(flow, x[i]));
  }
  if (fill && !graded) ls.assign(x.size(), l0);
  // Seeding rows (lanes): the upstream-most particle of each, moving with the inlet profile.
  const int rows = static_cast<int>(lanes.size());
  std::vector<double> newest(rows), row_u(rows);
  for (int m = 0; m < rows; ++m) {
    newest[m] = 0.5 * lanes[m].l - buffer;
    row_u[m] = inlet_velocity(flow.inlet, lanes[m].y, w);
  }

  // Xu's coefficient, bounded so that one shift does not overshoot the lattice (shift_stability).
  // Its gain depends on the step in l0, u_max dt / l0.
  res.shift_beta = stable_shift_beta(hy.shift_beta, hy.courant * (std::max(l0, g.h()) / l0), hy.re);
  // Graded: the step is u_max dt / l in each particle's own spacing, so its coefficient is
  // bounded at its own l (the gain is linear in beta): beta_i = min(beta, 0.5 / (C_i g(1))).
  const double gain1 = xu_shift_gain(1.0, hy.re);
  auto shift_factor = [&](double li) {
    if (!graded || res.shift_beta <= 0.0) return 1.0;
    const double ci = hy.courant * std::max(l0, g.h()) / li;
    return std::min(hy.shift_beta, 0.5 / (ci * gain1)) / res.shift_beta;
  };
  // The mixedness sum c (1 - c) over the channel's particles: its change by the diffusion and
  // by the shift's correction, and the shifts' mean square, accumulated over the run.
  auto mixedness = [&](const std::vector<double>& cc) {
    double q = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i][0] >= 0.0 && x[i][0] < L)
        q += graded ? (ls[i] * ls[i]) / (l0 * l0) * cc[i] * (1.0 - cc[i]) : cc[i] * (1.0 - cc[i]);
    return q;
  };
  ShiftTotals shift;
  LsmpsDiffusion diffusion(diff, l_min, hy.re, hy.implicit_threshold, hy.solver, hy.tolerance);
  DiffusionStats dstats;
  pp::NeighborSearch<2> search(re);
  GradedSearch graded_search;
  std::vector<double> radius, spacing_all;  // over the mirrored set (graded)
  OutletSamples samples, slab, slab_grid;
  std::vector<Vec2> xs, us;
  std::vector<double> cs, vs;
  const double window = (t_end - t_start) / hy.batches;
  long long particle_sum = 0;
  std::vector<Vec2> x_old, grad;
  // Checkpoints (hybrid/checkpoint.hpp): a resumed run restores these and continues.
  const HybridLoop loop{x, c, ls, newest, samples, slab, slab_grid, shift, particle_sum, res.wall_corrections, dstats, dt};
  auto& ph = res.phases;
  for (long long s = ck ? ck->begin(loop) : 0; s < steps; ++s) {
    charge(ph.start);  // the start, and a checkpoint's writing, are charged to the start
    const double t = (s + 1) * dt;
    x_old = x;
    heun_step(x, dt, vel, move);
    charge(ph.advect);
    // Samples at the outlet plane, then removal and seeding.
    std::size_t keep = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x_old[i][0] < L && x[i][0] >= L && t > t_start) {
        const double f = (L - x_old[i][0]) / (x[i][0] - x_old[i][0]);
        const int batch = std::min(static_cast<int>((t - t_start) / window), hy.batches - 1);
        // A crossing stands for its particle's area (l / l0)^2 (1 when uniform).
        samples.add(x_old[i][1] + f * (x[i][1] - x_old[i][1]), c[i], batch,
                    graded ? (ls[i] * ls[i]) / (l0 * l0) : 1.0);
      }
      if (x[i][0] >= L + buffer) continue;
      x[keep] = x[i];
      c[keep] = c[i];
      ls[keep] = ls[i];
      ++keep;
    }
    x.resize(keep);
    c.resize(keep);
    ls.resize(keep);
    for (int m = 0; m < rows; ++m) {
      const double lm = lanes[m].l;
      newest[m] += row_u[m] * dt;
      while (newest[m] - lm >= -buffer) {
        newest[m] -= lm;
        x.emplace_back(newest[m], lanes[m].y);
        c.push_back(inlet_concentration(lanes[m].y, w));
        ls.push_back(lm);
      }
    }
    if (s % 50 == 0) {  // keep neighbours close in memory
      const auto perm = pp::spatial_order<2>(x);
      x = pp::permuted(x, perm);
      c = pp::permuted(c, perm);
      ls = pp::permuted(ls, perm);
    }
    // Diffusion over the mirrored set, with the gradient for the shift's correction.
    std::vector<pp::Role> roles(x.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      roles[i] = (x[i][0] < 0.0 || x[i][0] > L + re) ? pp::Role::dirichlet : pp::Role::unknown;
    charge(ph.bookkeeping);
    const MirroredSet ms = mirror_walls(g, x, roles, re);
    if (graded) {  // each particle's radius re l and spacing; a mirror's are its source's
      radius.resize(ms.x.size());
      spacing_all.resize(ms.x.size());
      for (std::size_t i = 0; i < ms.x.size(); ++i) {
        const auto src = i < x.size() ? i : static_cast<std::size_t>(ms.image_of[i]);
        spacing_all[i] = ls[src];
        radius[i] = hy.re * ls[src];
      }
    }
    const auto nbr = line_of_sight(
        g, ms, graded ? graded_search.build(ms.x, radius, x.size()) : search.build(ms.x));
    charge(ph.neighbours);
    const double q0 = mixedness(c);
    diffusion.step(ms, nbr, dt, c, dstats, &grad, graded ? std::span<const double>(radius)
                                                         : std::span<const double>());
    const double q1 = mixedness(c);
    // An unstable explicit step (seen on graded lanes without shifting at Pe 1e6, where the
    // layout degrades; docs/mixing.md) is an error, not a silent M = 1.
    if (!std::isfinite(q1))
      throw Error("hybrid: the diffusion step went unstable at step " + std::to_string(s + 1) +
                  " (the concentration is no longer finite); the particle layout needs shifting");
    for (std::size_t i = 0; i < c.size(); ++i)
      if (!(c[i] > -0.5 && c[i] < 1.5))
        throw Error("hybrid: the diffusion step went unstable at step " + std::to_string(s + 1) +
                    ": c = " + std::to_string(c[i]) + " at (" + std::to_string(x[i][0]) + ", " +
                    std::to_string(x[i][1]) + "); the particle layout needs shifting");
    shift.by_diffusion += q1 - q0;
    charge(ph.diffusion);
    if (res.shift_beta > 0.0) {
      pp::XuShiftParams sp;
      sp.beta = res.shift_beta;
      sp.u_max = vel.max_speed();
      sp.dt = dt;
      if (graded) sp.spacing = spacing_all;
      auto dr = pp::shift_xu<2>(ms.x, nbr, sp);
      if (graded && hy.shift_along_flow) {  // along the lane only (graded.hpp)
        us.resize(x.size());
        vel(std::span<const Vec2>(x), us);
        if (hy.shift_across_far >= 0.0)  // the cross-flow share by the distance from the layer
          project_on_flow(std::span<Vec2>(dr.data(), x.size()), us, c, hy.shift_across,
                          hy.shift_across_far);
        else
          project_on_flow(std::span<Vec2>(dr.data(), x.size()), us, hy.shift_across);
      }
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (x[i][0] < 0.0 || x[i][0] >= L) continue;
        if (graded && hy.shift_uniform_only) {  // only where every neighbour has i's spacing
          bool uniform = true;
          for (index_t j : nbr.of(static_cast<index_t>(i))) uniform = uniform && spacing_all[j] == ls[i];
          if (!uniform) continue;
        }
        Vec2 d = graded ? shift_factor(ls[i]) * dr[i] : dr[i];
        const double len = d.norm(), cap = 0.2 * ls[i];
        if (len > cap) d *= cap / len;
        const Vec2 q = x[i] + d;
        if (q[0] < 0.0 || q[0] >= L || !g.fluid_at(q[0], q[1])) continue;
        x[i] = q;
        shift.shift_sq += graded ? d.squaredNorm() * (l0 * l0) / (ls[i] * ls[i]) : d.squaredNorm();
        ++shift.shifted;
        if (roles[i] == pp::Role::unknown) c[i] = std::clamp(c[i] + d.dot(grad[i]), 0.0, 1.0);
      }
      shift.by_shift += mixedness(c) - q1;
    }
    charge(ph.shift);
    if (t > t_start) {
      const int batch = std::min(static_cast<int>((t - t_start) / window), hy.batches - 1);
      // The slab's particles, weighted by the flux u_x l0 each carries (equal volumes).
      // (Graded: times its area (l / l0)^2.)
      xs.clear();
      cs.clear();
      vs.clear();
      for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i][0] >= L - l0 && x[i][0] < L) {
          xs.push_back(x[i]);
          cs.push_back(c[i]);
          vs.push_back(graded ? (ls[i] * ls[i]) / (l0 * l0) : 1.0);
        }
      us.resize(xs.size());
      vel(xs, us);
      for (std::size_t k = 0; k < xs.size(); ++k) {
        slab.add(xs[k][1], cs[k], batch, graded ? vs[k] * std::max(us[k][0], 0.0) : std::max(us[k][0], 0.0));
        slab_grid.add(xs[k][1], cs[k], batch);
      }
    }
    particle_sum += static_cast<long long>(x.size());
    charge(ph.sampling);
    if (p.progress && (s + 1) % 500 == 0)
      std::fprintf(stderr, "  hybrid step %lld/%lld: %zu particles, %zu samples\n", s + 1, steps,
                   x.size(), samples.y.size());
    if (ck) ck->after_step(s + 1, steps, loop);  // may throw StoppedBySignal
  }
  res.implicit = dstats.implicit;
  res.solves = dstats.solves;
  res.fallbacks = dstats.fallbacks;
  res.shift_rms = shift.shifted > 0 ? std::sqrt(shift.shift_sq / shift.shifted) / l0 : 0.0;
  res.shift_to_diffusion = shift.by_diffusion != 0.0 ? shift.by_shift / shift.by_diffusion : 0.0;
  res.mean_particles = steps > 0 ? particle_sum / steps : 0;
  res.particle_steps = static_cast<double>(particle_sum);
  // The grid's outflow per bin (the outlet faces are rows of the bottom band).
  OutletProfile faces;
  for (int j = 0; j < g.inlet_rows(); ++j) {
    faces.y.push_back((j + 0.5) * g.h());
    faces.weight.push_back(flow.u_at(g.nx(), j) * g.h());
    faces.c.push_back(0.0);
  }
  const auto flux_bins = rebin_profile(faces, g.h(), 0.0, w, p.bins);
  std::vector<double> bin_flux(p.bins, 0.0);
  for (std::size_t k = 0; k < flux_bins.y.size(); ++k)
    bin_flux[std::clamp(static_cast<int>(flux_bins.y[k] / w * p.bins), 0, p.bins - 1)] =
        flux_bins.weight[k];
  res.measures = measure_samples(slab, 0.0, w, p.bins, hy.batches);
  res.outlet = bin_samples(slab, 0.0, w, p.bins);
  res.slab_grid_flux = measure_samples(slab_grid, 0.0, w, p.bins, hy.batches, &bin_flux);
  res.crossings = measure_samples(samples, 0.0, w, p.bins, hy.batches);
  res.slab = std::move(slab);
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i][0] >= 0.0 && x[i][0] < L) res.field.push_back({x[i][0], x[i][1], c[i]});
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace pamg::mps::hybrid

#include "hybrid/random_walk.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "hybrid/checkpoint.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::hybrid {

WalkerRng::WalkerRng(std::uint64_t seed, std::uint64_t stream)
    : state_(seed * 0x9E3779B97F4A7C15ULL ^ (stream + 0x632BE59BD9B4E019ULL) * 0xBF58476D1CE4E5B9ULL) {}

double WalkerRng::uniform() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
}

double WalkerRng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform()));
  const double a = 2.0 * std::numbers::pi * uniform();
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

void pollock_velocity(const FlowField& f, double x, double y, double& u, double& v) {
  const auto& g = *f.grid;
  const double h = g.h();
  const int i = static_cast<int>(std::floor(x / h)), j = static_cast<int>(std::floor(y / h));
  if (!g.fluid(i, j)) {
    u = v = 0.0;
    return;
  }
  const double sx = x / h - i, sy = y / h - j;
  u = f.u_at(i, j) + sx * (f.u_at(i + 1, j) - f.u_at(i, j));
  v = f.v_at(i, j) + sy * (f.v_at(i, j + 1) - f.v_at(i, j));
}

void reflect_move(const ChannelGrid& g, double& x, double& y, double dx, double dy,
                  bool inlet_reflects) {
  const double h = g.h();
  // x first: a solid cell (or x < 0, the inlet plane) across a vertical face reflects.
  const int jc = static_cast<int>(std::floor(y / h));
  double nx = x + dx;
  const int i0 = static_cast<int>(std::floor(x / h)), i1 = static_cast<int>(std::floor(nx / h));
  if (i1 != i0 && ((nx < 0.0 && inlet_reflects) || (nx >= 0.0 && nx < g.length() && !g.fluid(i1, jc)))) {
    const double face = (i1 > i0 ? i1 : i0) * h;
    nx = 2.0 * face - nx;
  }
  x = nx;
  const int ic = std::min(static_cast<int>(std::floor(x / h)), g.nx() - 1);
  double ny = y + dy;
  const int j0 = static_cast<int>(std::floor(y / h)), j1 = static_cast<int>(std::floor(ny / h));
  if (j1 != j0 && !g.fluid(ic, j1)) {
    const double face = (j1 > j0 ? j1 : j0) * h;
    ny = 2.0 * face - ny;
  }
  y = ny;
}

bool walker_step(const FlowField& flow, double dt, double sd, WalkerRng& rng, double& x, double& y,
                 double& y_cross) {
  const auto& g = *flow.grid;
  const double L = g.length();
  double u1, v1, u2, v2;
  pollock_velocity(flow, x, y, u1, v1);
  const double ex = sd * rng.normal(), ey = sd * rng.normal();
  double xp = x, yp = y;
  reflect_move(g, xp, yp, u1 * dt + ex, v1 * dt + ey);
  if (xp >= L) xp = L - 1e-12;  // the predictor only samples the velocity
  pollock_velocity(flow, xp, yp, u2, v2);
  const double ox = x, oy = y;
  reflect_move(g, x, y, 0.5 * (u1 + u2) * dt + ex, 0.5 * (v1 + v2) * dt + ey);
  if (x < L) return false;
  // The crossing height by linear interpolation along the step.
  const double f = (L - ox) / (x - ox);
  y_cross = oy + f * (y - oy);
  return true;
}

RandomWalkResult run_random_walk(const FlowField& flow, const RandomWalkParams& p, HybridCheckpoints* ck) {
  if (!(p.peclet > 0.0 && std::isfinite(p.peclet))) throw Error("hybrid mc: peclet must be positive");
  if (p.walkers < p.batches || p.batches < 1) throw Error("hybrid mc: walkers must be >= batches >= 1");
  if (!(p.courant > 0.0 && p.courant <= 0.5)) throw Error("hybrid mc: courant must be in (0, 0.5]");
  const auto t0 = std::chrono::steady_clock::now();
  const auto& g = *flow.grid;
  const double h = g.h(), w = g.params().width, diff = 1.0 / p.peclet;
  double umax = 0.0;
  for (double u : flow.u) umax = std::max(umax, std::abs(u));
  for (double v : flow.v) umax = std::max(umax, std::abs(v));
  // The step: a Courant number on the advection, and a diffusive jump well below a cell.
  double dt = p.courant * h / umax;
  dt = std::min(dt, (0.25 * h) * (0.25 * h) / (2.0 * diff));
  const double sd = std::sqrt(2.0 * diff * dt);
  const long long max_steps = static_cast<long long>(p.max_time_factor * g.path_length() / dt);
  // The inflow's flux per inlet row: walkers start in row j with that probability, uniformly
  // inside the row (the interpolated u is constant across a cell).
  std::vector<double> cdf;
  for (int j = 0; j < g.inlet_rows(); ++j) cdf.push_back((cdf.empty() ? 0.0 : cdf.back()) + flow.u_at(0, j));
  RandomWalkResult res;
  res.dt = dt;
  std::vector<double> ys(p.walkers, 0.0), cs(p.walkers, -1.0);
  long long steps = 0, lost = 0;
  const std::size_t ncell = static_cast<std::size_t>(g.nx()) * g.ny();
  std::vector<double> visits(ncell, 0.0), visits_c(ncell, 0.0);
  const WalkLoop loop{ys, cs, visits, visits_c, steps, lost};  // hybrid/checkpoint.hpp
  const long long block = ck ? ck->walker_block() : p.walkers;
  for (long long k0 = ck ? ck->begin(loop, p.walkers) : 0; k0 < p.walkers; k0 += block) {
  const long long k1 = std::min(p.walkers, k0 + block);
#pragma omp parallel reduction(+ : steps, lost)
  {
  std::vector<double> my_visits(ncell, 0.0), my_c(ncell, 0.0);
#pragma omp for schedule(dynamic, 256)
  for (long long k = k0; k < k1; ++k) {
    WalkerRng rng(p.seed, static_cast<std::uint64_t>(k));
    const double pick = rng.uniform() * cdf.back();
    const int row = static_cast<int>(std::lower_bound(cdf.begin(), cdf.end(), pick) - cdf.begin());
    double x = 1e-9 * h, y = (row + rng.uniform()) * h;
    const double c = inlet_concentration(y, w);
    long long s = 0;
    for (; s < max_steps; ++s) {
      {
        const auto cellk = static_cast<std::size_t>(std::floor(y / h)) * g.nx() +
                           static_cast<std::size_t>(std::floor(x / h));
        my_visits[cellk] += 1.0;
        my_c[cellk] += c;
      }
      if (walker_step(flow, dt, sd, rng, x, y, ys[k])) {
        cs[k] = c;
        break;
      }
    }
    steps += s + 1;
    if (cs[k] < 0.0) ++lost;
  }
#pragma omp critical
  for (std::size_t q = 0; q < ncell; ++q) {
    visits[q] += my_visits[q];
    visits_c[q] += my_c[q];
  }
  }
  if (ck) ck->after_walkers(k1, p.walkers, loop);  // may throw StoppedBySignal
  }
  res.field.assign(ncell, std::nan(""));
  for (std::size_t q = 0; q < ncell; ++q)
    if (visits[q] > 0.0) res.field[q] = visits_c[q] / visits[q];
  res.steps = steps;
  res.lost = lost;
  for (long long k = 0; k < p.walkers; ++k)
    if (cs[k] >= 0.0) res.samples.add(ys[k], cs[k], static_cast<int>(k % p.batches));
  res.measures = measure_samples(res.samples, 0.0, w, p.bins, p.batches);
  res.outlet = bin_samples(res.samples, 0.0, w, p.bins);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace pamg::mps::hybrid

#include "hybrid/thin_layer.hpp"

#include <omp.h>

#include <cmath>
#include <numbers>

#include "hybrid/random_walk.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::hybrid {

StreamlineTrace trace_streamline(const FlowField& flow, const StreamFunction& psi,
                                 const TraceVelocity& vel, const TraceMove& move, Vec2g start,
                                 double dt, long long max_steps) {
  if (!(dt > 0.0)) throw Error("hybrid thin layer: the trace step must be positive");
  const double L = flow.grid->length();
  StreamlineTrace t;
  t.psi_in = psi(start);
  Vec2g x = start, u1, u2;
  for (; t.steps < max_steps; ++t.steps) {
    vel(x, u1);
    Vec2g xp = x;
    move(xp, u1 * dt);
    if (xp[0] >= L) xp[0] = L - 1e-12;  // the predictor only samples the velocity
    vel(xp, u2);
    const Vec2g old = x;
    move(x, (u1 + u2) * (0.5 * dt));
    Vec2g u3;
    vel(Vec2g(std::min(x[0], L - 1e-12), x[1]), u3);
    const double f = x[0] >= L ? (L - old[0]) / (x[0] - old[0]) : 1.0;
    t.speed_sq += f * dt * 0.5 * (u1.squaredNorm() + u3.squaredNorm());
    t.time += f * dt;
    t.length += f * (x - old).norm();
    if (x[0] >= L) {
      t.reached = true;
      t.y_out = old[1] + f * (x[1] - old[1]);
      t.psi_out = psi(Vec2g(L, t.y_out));
      ++t.steps;
      break;
    }
  }
  return t;
}

double thin_layer_mixing_index(double diffusivity, double speed_sq, double flow_rate) {
  const double s = std::sqrt(2.0 * diffusivity * speed_sq);
  const double seg = 1.0 - 4.0 * s / (std::sqrt(std::numbers::pi) * flow_rate);
  if (!(seg > 0.0)) throw Error("hybrid thin layer: the layer is not thin (s = " + std::to_string(s) + ")");
  return 1.0 - std::sqrt(seg);
}

WalkerSpread walker_spread(const FlowField& flow, const StreamFunction& psi, double peclet,
                           double dt, long long walkers, Vec2g start, std::uint64_t seed) {
  if (walkers < 2) throw Error("hybrid thin layer: need at least 2 walkers");
  const auto& g = *flow.grid;
  const double sd = std::sqrt(2.0 * dt / peclet), L = g.length();
  const long long max_steps = static_cast<long long>(200.0 * g.path_length() / dt);
  double s1 = 0.0, s2 = 0.0, s4 = 0.0, st = 0.0;
  long long crossed = 0;
  const double centre = psi(start);
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : s1, s2, s4, st, crossed)
  for (long long k = 0; k < walkers; ++k) {
    WalkerRng rng(seed, static_cast<std::uint64_t>(k));
    double x = start[0], y = start[1], yc = 0.0;
    for (long long s = 0; s < max_steps; ++s)
      if (walker_step(flow, dt, sd, rng, x, y, yc)) {
        const double d = psi(Vec2g(L, yc)) - centre;
        s1 += d;
        s2 += d * d;
        s4 += d * d * d * d;
        st += (s + 1) * dt;
        ++crossed;
        break;
      }
  }
  WalkerSpread r;
  r.walkers = walkers;
  r.crossed = crossed;
  const double n = static_cast<double>(crossed);
  r.mean_psi = centre + s1 / n;
  // Central moments about the start's psi (the drift is tiny; its square is subtracted).
  const double m = s1 / n;
  r.var_psi = s2 / n - m * m;
  r.var_error = std::sqrt(std::max(s4 / n - (s2 / n) * (s2 / n), 0.0) / n);
  r.mean_time = st / n;
  return r;
}

namespace {
// The height at the inlet x = 0 where psi (piecewise linear in y there) takes the value target.
double inlet_height(const StreamFunction& psi, double w, double target) {
  double a = 0.0, b = w;
  for (int it = 0; it < 80; ++it) {
    const double m = 0.5 * (a + b);
    (psi(Vec2g(0.0, m)) < target ? a : b) = m;
  }
  return 0.5 * (a + b);
}

// M from per-batch bin counts (n, sum of c) over bins of width dpsi.
double band_index(const std::vector<double>& n, const std::vector<double>& sc, double dpsi,
                  double Q, double* deficit) {
  double d = 0.0;
  for (std::size_t b = 0; b < n.size(); ++b)
    if (n[b] > 1.0) {
      const double c = sc[b] / n[b];
      d += dpsi * c * (1.0 - c) * n[b] / (n[b] - 1.0);
    }
  if (deficit) *deficit = d;
  return 1.0 - std::sqrt(1.0 - 4.0 * d / Q);
}
}  // namespace

BandMixing band_mixing(const FlowField& flow, const StreamFunction& psi, double peclet, double dt,
                       long long walkers, double band, int bins, int batches, std::uint64_t seed) {
  if (walkers < batches || batches < 2 || bins < 1 || !(band > 0.0))
    throw Error("hybrid band mixing: need walkers >= batches >= 2, bins >= 1, band > 0");
  const auto& g = *flow.grid;
  const double w = g.params().width, h = g.h(), L = g.length();
  const double Q = psi(Vec2g(0.0, w)) - psi(Vec2g(0.0, 0.0)), mid = psi(Vec2g(0.0, 0.5 * w));
  const double lo = mid - band, dpsi = 2.0 * band / bins;
  const double sd = std::sqrt(2.0 * dt / peclet);
  const long long max_steps = static_cast<long long>(200.0 * g.path_length() / dt);
  const std::size_t nb = static_cast<std::size_t>(bins) * batches;
  std::vector<double> n(nb, 0.0), sc(nb, 0.0);
  long long crossed = 0, escaped = 0;
#pragma omp parallel reduction(+ : crossed, escaped)
  {
    std::vector<double> my_n(nb, 0.0), my_c(nb, 0.0);
#pragma omp for schedule(dynamic, 256)
    for (long long k = 0; k < walkers; ++k) {
      WalkerRng rng(seed, static_cast<std::uint64_t>(k));
      const double target = lo + 2.0 * band * rng.uniform();
      double x = 1e-9 * h, y = inlet_height(psi, w, target), yc = 0.0;
      const double c = target > mid ? 1.0 : 0.0;
      for (long long s = 0; s < max_steps; ++s)
        if (walker_step(flow, dt, sd, rng, x, y, yc)) {
          ++crossed;
          const double q = (psi(Vec2g(L, yc)) - lo) / dpsi;
          if (q < 0.0 || q >= bins) {
            ++escaped;
            break;
          }
          const std::size_t b = static_cast<std::size_t>(k % batches) * bins + static_cast<std::size_t>(q);
          my_n[b] += 1.0;
          my_c[b] += c;
          break;
        }
    }
#pragma omp critical
    for (std::size_t b = 0; b < nb; ++b) {
      n[b] += my_n[b];
      sc[b] += my_c[b];
    }
  }
  BandMixing r;
  r.walkers = walkers;
  r.crossed = crossed;
  r.escaped = static_cast<double>(escaped);
  // The whole run on its bins, and the batches (each its own estimate) for the standard error.
  std::vector<double> tn(bins, 0.0), tc(bins, 0.0);
  for (int a = 0; a < batches; ++a)
    for (int b = 0; b < bins; ++b) {
      tn[b] += n[static_cast<std::size_t>(a) * bins + b];
      tc[b] += sc[static_cast<std::size_t>(a) * bins + b];
    }
  r.mixing_index = band_index(tn, tc, dpsi, Q, &r.deficit);
  double s1 = 0.0, s2 = 0.0;
  for (int a = 0; a < batches; ++a) {
    const std::vector<double> bn(n.begin() + static_cast<long>(a) * bins, n.begin() + static_cast<long>(a + 1) * bins);
    const std::vector<double> bc(sc.begin() + static_cast<long>(a) * bins, sc.begin() + static_cast<long>(a + 1) * bins);
    const double m = band_index(bn, bc, dpsi, Q, nullptr);
    s1 += m;
    s2 += m * m;
  }
  const double mean = s1 / batches;
  r.error = std::sqrt(std::max(s2 / batches - mean * mean, 0.0) / (batches - 1));
  return r;
}

}  // namespace pamg::mps::hybrid

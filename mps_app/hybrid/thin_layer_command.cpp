// pamg-mps hybrid-thin-layer: the thin-layer check of docs/mixing.md ("Session 15"). The flow of
// a scene, then (1) D = 0 traces of the dividing streamline in MC's Pollock velocity and in the
// hybrid's MLS velocity at their own steps and finer, with the thin-layer M at each Pe;
// (2) walkers started on the dividing streamline with MC's step at each Courant number, whose
// outlet spread in psi measures MC's effective I (its time-step error) with few walkers.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "common/checkpoint_file.hpp"
#include "hybrid/checkpoint.hpp"
#include "hybrid/commands.hpp"
#include "hybrid/particle_ops.hpp"
#include "hybrid/random_walk.hpp"
#include "hybrid/run.hpp"
#include "hybrid/thin_layer.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::hybrid {

namespace {
struct ThinOptions {
  std::string scene;
  std::vector<double> pe{1e4, 1e5, 1e6};
  std::vector<double> courant{0.25, 0.125, 0.0625};
  long long walkers = 100000;
  double walker_pe = 1e6;
  std::string out = "thin_layer.csv";
  long long band_walkers = 0;   // > 0: the band rows (band_mixing) per Courant number
  double band = 0.03;
  int band_bins = 200;
  std::string band_out = "thin_layer_band.csv";
  int threads = 0;
};

int run_thin(const ThinOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  SceneRecipe recipe{o.scene.empty() ? "" : read_text_file(o.scene), o.scene, "mc", o.pe.front(), 0, 0, 0};
  const Scene s = make_scene(recipe);
  const ChannelGrid grid(s.channel, s.resolution);
  const FlowField flow = solve_flow(grid, s.flow, false);
  const StreamFunction psi(flow);
  const double w = grid.params().width, h = grid.h();
  const double Q = psi(Vec2g(0.0, w)) - psi(Vec2g(0.0, 0.0));
  const Vec2g start(1e-9 * h, 0.5 * w);
  double umax = 0.0;  // MC's step: its courant h / u_max of the MAC faces
  for (double u : flow.u) umax = std::max(umax, std::abs(u));
  for (double v : flow.v) umax = std::max(umax, std::abs(v));
  const MlsGridVelocity mls(flow, s.hybrid.velocity_table), mls_direct(flow, 0);
  const double l0 = w / s.hybrid.particles_per_width;
  const double dt_hybrid = s.hybrid.courant * std::max(l0, h) / mls.max_speed();
  TraceVelocity pollock = [&](const Vec2g& x, Vec2g& u) { pollock_velocity(flow, x[0], x[1], u[0], u[1]); };
  auto by_mls = [](const MlsGridVelocity& m) {
    return TraceVelocity([&m](const Vec2g& x, Vec2g& u) { m(std::span<const Vec2g>(&x, 1), std::span<Vec2g>(&u, 1)); });
  };
  TraceMove move = [&](Vec2g& x, const Vec2g& d) {
    double a = x[0], b = x[1];
    reflect_move(grid, a, b, d[0], d[1], false);
    x = Vec2g(a, b);
  };
  std::ofstream f(o.out);
  if (!f) throw Error("hybrid-thin-layer: cannot write " + o.out);
  f << "kind,velocity,step,dt,walkers,time,speed_sq,speed_sq_error,length,y_out,psi_in,psi_out";
  for (double pe : o.pe) f << ",M_thin_pe_" << pe;
  f << "\n";
  f.precision(10);
  auto row = [&](const char* kind, const char* v, const std::string& step, double dt, long long n,
                 double time, double I, double I_err, double len, double y_out, double pin, double pout) {
    f << kind << ',' << v << ',' << step << ',' << dt << ',' << n << ',' << time << ',' << I << ','
      << I_err << ',' << len << ',' << y_out << ',' << pin << ',' << pout;
    for (double pe : o.pe) f << ',' << thin_layer_mixing_index(1.0 / pe, I, Q);
    f << "\n" << std::flush;
    std::printf("%-7s %-10s %-14s dt %.3e  T %.5f  I %.5f +- %.1e  y_out %.6f  psi %.6f -> %.6f  M(1e6) %.6f\n",
                kind, v, step.c_str(), dt, time, I, I_err, y_out, pin, pout,
                thin_layer_mixing_index(1e-6, I, Q));
  };
  const double dt_mc = s.mc.courant * h / umax;
  struct Case { const char* v; const TraceVelocity* vel; std::string step; double dt; };
  const TraceVelocity vm = by_mls(mls), vd = by_mls(mls_direct);
  const std::vector<Case> cases{
      {"pollock", &pollock, "mc", dt_mc},          {"pollock", &pollock, "mc/4", dt_mc / 4},
      {"pollock", &pollock, "mc/64", dt_mc / 64},  {"mls", &vm, "hybrid", dt_hybrid},
      {"mls", &vm, "hybrid/4", dt_hybrid / 4},     {"mls", &vm, "hybrid/64", dt_hybrid / 64},
      {"mls_direct", &vd, "hybrid/16", dt_hybrid / 16}};
  for (const auto& c : cases) {
    const StreamlineTrace t = trace_streamline(flow, psi, *c.vel, move, start, c.dt);
    if (!t.reached) throw Error("hybrid-thin-layer: the trace did not reach the outlet");
    row("trace", c.v, c.step, c.dt, 0, t.time, t.speed_sq, 0.0, t.length, t.y_out, t.psi_in, t.psi_out);
  }
  if (o.band_walkers > 0) {
    std::ofstream fb(o.band_out);
    if (!fb) throw Error("hybrid-thin-layer: cannot write " + o.band_out);
    fb.precision(10);
    fb << "pe,courant,dt,walkers,crossed,escaped,band,bins,mixing_index,mixing_index_error,deficit\n";
    for (double cr : o.courant) {
      const double dt = std::min(cr * h / umax, (0.25 * h) * (0.25 * h) * o.walker_pe / 2.0);
      const BandMixing b = band_mixing(flow, psi, o.walker_pe, dt, o.band_walkers, o.band, o.band_bins);
      fb << o.walker_pe << ',' << cr << ',' << dt << ',' << b.walkers << ',' << b.crossed << ','
         << b.escaped << ',' << o.band << ',' << o.band_bins << ',' << b.mixing_index << ','
         << b.error << ',' << b.deficit << "\n" << std::flush;
      std::printf("band    courant %-8g dt %.3e  walkers %lld (crossed %lld, outside the bins %.0f)  M %.6f +- %.6f\n",
                  cr, dt, b.walkers, b.crossed, b.escaped, b.mixing_index, b.error);
    }
    return 0;
  }
  for (double cr : o.courant) {
    const double dt = std::min(cr * h / umax, (0.25 * h) * (0.25 * h) * o.walker_pe / 2.0);
    const WalkerSpread r = walker_spread(flow, psi, o.walker_pe, dt, o.walkers, start);
    if (r.crossed < r.walkers) std::fprintf(stderr, "hybrid-thin-layer: %lld walkers lost\n", r.walkers - r.crossed);
    // s^2 = 2 D I: the walkers' effective I.
    const double D = 1.0 / o.walker_pe;
    std::ostringstream step;
    step << "courant " << cr;
    row("walkers", "pollock", step.str(), dt, r.crossed, r.mean_time, r.var_psi / (2 * D),
        r.var_error / (2 * D), 0.0, 0.0, psi(start), r.mean_psi);
  }
  return 0;
}
}  // namespace

void add_thin_layer_command(CLI::App& app) {
  auto o = std::make_shared<ThinOptions>();
  auto* sub = app.add_subcommand(
      "hybrid-thin-layer",
      "The thin-layer check of the mixing study (docs/mixing.md, Session 15): D = 0 traces of the\n"
      "dividing streamline in MC's (Pollock) and the hybrid's (MLS) velocity, the thin-layer\n"
      "mixing index M = 1 - sqrt(1 - 4 sqrt(2 D I) / (sqrt(pi) Q)), I = int |u|^2 dt, and\n"
      "walkers started on the dividing streamline (their outlet spread in psi = 2 D I) per MC\n"
      "Courant number. One CSV.");
  sub->add_option("--scene", o->scene, "TOML scene file")->check(CLI::ExistingFile);
  sub->add_option("--pe", o->pe, "Peclet numbers of the thin-layer M columns")->delimiter(',');
  sub->add_option("--courant", o->courant, "MC Courant numbers of the walker rows")->delimiter(',');
  sub->add_option("--walkers", o->walkers, "walkers per Courant number")->check(CLI::Range(2LL, 1000000000LL));
  sub->add_option("--walker-pe", o->walker_pe, "Peclet number of the walkers")->check(CLI::PositiveNumber);
  sub->add_option("--out", o->out, "CSV file")->capture_default_str();
  sub->add_option("--band-walkers", o->band_walkers,
                  "> 0: instead of the walker rows, M by walkers started in a band around the dividing "
                  "streamline, per Courant number, into --band-out")->check(CLI::Range(10LL, 1000000000LL));
  sub->add_option("--band", o->band, "half-width of the band in psi")->check(CLI::PositiveNumber);
  sub->add_option("--band-bins", o->band_bins, "outlet bins in psi over the band")->check(CLI::Range(1, 1000000));
  sub->add_option("--band-out", o->band_out, "CSV of the band rows")->capture_default_str();
  sub->add_option("--threads", o->threads, "OpenMP threads")->check(CLI::PositiveNumber);
  sub->callback([o] {
    if (const int rc = run_thin(*o); rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace pamg::mps::hybrid

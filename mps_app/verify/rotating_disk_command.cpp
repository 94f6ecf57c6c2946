// `pamg-mps verify rotating-disk [--resolution K...] [--sphere] [--moving] --out DIR`: a thin disk
// (or a sphere) turning in liquid against the exact Stokes field and torque
// (verify/rotating_disk.hpp); rotating_disk.csv and summary.json.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "verify/commands.hpp"
#include "verify/rotating_disk.hpp"

namespace pamg::mps::verify {

namespace {

struct Options {
  std::string out;
  std::vector<double> resolution{3.0};
  RotatingDiskParams p;
  bool projected = false;
};

int run(const Options& o) {
  std::filesystem::create_directories(o.out);
  const std::string csv = o.out + "/rotating_disk.csv";
  std::ofstream f(csv);
  const auto& p = o.p;
  f << "# pamg-mps verify rotating-disk: " << (p.sphere ? "sphere" : p.broadside ? "thin disk about a diameter" : "thin disk") << ", thickness " << p.thickness
    << " l0, " << p.sides << " sides, R_out " << p.outer << " a, Re " << p.reynolds << ", dt " << p.dt
    << " a^2/nu x " << p.steps << ", " << (p.moving ? "moving" : "frozen") << " particles, shifting " << p.shifting
    << (p.incremental ? ", incremental pressure, kept fraction " + std::to_string(p.pressure_keep) : std::string())
    << (p.consistent_increment ? ", consistent increment mirrors" : "")
    << (p.stabilisation > 0.0 ? ", stabilisation " + std::to_string(p.stabilisation) + " l0^2/mu" +
                                    (p.stabilisation_interior ? " (rows without wall mirrors)" : "") +
                                    (p.stabilisation_difference ? " (L - D G) p" : " L p")
                              : std::string())
    << (p.dt_l0 > 0.0 ? ", dt " + std::to_string(p.dt_l0) + " l0^2/nu (overrides the a^2/nu value)" : std::string()) << (p.hydrostatic_wall ? ", hydrostatic wall pressure" : "") << ", threads " << omp_get_max_threads() << "\n";
  f << "a_over_l0,particles,prescribed,mirrors,torque_exact,torque_exact_pressure,torque,torque_pressure,torque_rim,"
       "torque_fit_exact,torque_fit_exact_pressure,torque_shell_1_5a,torque_shell_2a,torque_shell_exact_1_5a,torque_shell_exact_2a,"
       "ratio_flow,ratio_fit_exact,max_ratio,field_error,max_change,inside,"
       "band0_measured,band0_exact,band1_measured,band1_exact,band2_measured,band2_exact,band3_measured,band3_exact,"
       "seconds,pressure_keep,growth\n";
  nlohmann::json summary;
  summary["case"] = p.sphere ? "rotating-sphere" : p.broadside ? "rotating-disk-broadside" : "rotating-disk";
  for (double k : o.resolution) {
    RotatingDiskParams q = p;
    q.resolution = k;
    const auto r = run_rotating_disk(q);
    f << k << ',' << r.particles << ',' << r.prescribed << ',' << r.mirrors << ',' << r.torque_exact << ','
      << r.torque_exact_pressure << ',' << r.torque_flow << ',' << r.torque_flow_pressure << ',' << r.torque_rim << ','
      << r.torque_fit_exact << ',' << r.torque_fit_exact_pressure << ',' << r.torque_shells[0] << ','
      << r.torque_shells[1] << ',' << r.torque_shells_exact[0] << ',' << r.torque_shells_exact[1] << ','
      << r.torque_flow / r.torque_exact << ',' << r.torque_fit_exact / r.torque_exact << ',' << r.max_ratio << ','
      << r.field_error << ',' << r.max_change << ',' << r.inside;
    for (const auto& b : r.bands) f << ',' << b.measured << ',' << b.exact;
    f << ',' << r.seconds << ',' << p.pressure_keep << ',' << r.growth << '\n';
    {  // the march step by step: the torques' approach to the fixed point, growth, residual
      char name[64];
      std::snprintf(name, sizeof name, "/history_a%g.csv", k);
      std::ofstream h(o.out + name);
      h << "step,pressure_keep,stabilisation,shell_1_5a,shell_2a,wall,max_change,growth,residual\n";
      for (const auto& s : r.history)
        h << s.step << ',' << s.pressure_keep << ',' << s.stabilisation << ',' << s.shell[0] << ',' << s.shell[1]
          << ',' << s.wall << ',' << s.max_change << ',' << s.growth << ',' << s.residual << '\n';
    }
    std::printf("a/l0 %.3g: %lld particles (%lld prescribed), torque / exact %.4f (pressure part %.3g, rim %.3g), "
                "fit on the exact field %.4f; max u_phi/(Omega r) %.3f, field error %.4f Omega a, last change %.2e, "
                "%lld inside the body, %.1f s\n",
                k, r.particles, r.prescribed, r.torque_flow / r.torque_exact, r.torque_flow_pressure / r.torque_exact,
                r.torque_rim / r.torque_exact, r.torque_fit_exact / r.torque_exact, r.max_ratio, r.field_error,
                r.max_change, r.inside, r.seconds);
    std::printf("    dt %.4g a^2/nu, %d steps, growth of the last change %.4f, residual %.3g%s\n", r.dt * r.mu,
                r.steps, r.growth, r.residual, r.converged ? " (residual tolerance met)" : "");  // rho = a = 1
    std::printf("    exact pressure part %.3g; fit on the exact field: pressure part %.4f; torque through the "
                "spheres R = 1.5 a, 2 a (interior fits) / exact: %.4f, %.4f (on the exact field %.4f, %.4f)\n",
                r.torque_exact_pressure / r.torque_exact, r.torque_fit_exact_pressure / r.torque_exact,
                r.torque_shells[0] / r.torque_exact, r.torque_shells[1] / r.torque_exact,
                r.torque_shells_exact[0] / r.torque_exact, r.torque_shells_exact[1] / r.torque_exact);
    for (const auto& b : r.bands)
      std::printf("    band %.2f-%.2f: %5lld particles, u_phi/(Omega r) %.4f, exact %.4f, rms error %.4f Omega a\n",
                  b.from, b.to, b.count, b.measured, b.exact, b.rms);
    nlohmann::json row = {{"a_over_l0", k},           {"particles", r.particles},
                          {"torque_ratio", r.torque_flow / r.torque_exact},
                          {"pressure_ratio", r.torque_flow_pressure / r.torque_exact},
                          {"exact_pressure_ratio", r.torque_exact_pressure / r.torque_exact},
                          {"shell_ratio_1_5a", r.torque_shells[0] / r.torque_exact},
                          {"shell_ratio_2a", r.torque_shells[1] / r.torque_exact},
                          {"fit_ratio_exact_field", r.torque_fit_exact / r.torque_exact},
                          {"max_ratio", r.max_ratio}, {"field_error", r.field_error}, {"inside", r.inside},
                          {"pressure_keep", p.pressure_keep}, {"consistent_increment", p.consistent_increment},
                          {"stabilisation", p.stabilisation}, {"stabilisation_interior", p.stabilisation_interior},
                          {"stabilisation_difference", p.stabilisation_difference},
                          {"dt", r.dt}, {"steps", r.steps}, {"max_change", r.max_change}, {"growth", r.growth},
                          {"anderson_depth", p.anderson_depth}, {"residual_tolerance", p.residual_tolerance},
                          {"residual", r.residual}, {"converged", r.converged},
                          {"anderson_restarts", r.anderson_restarts}, {"anderson_dropped", r.anderson_dropped},
                          {"start_steps", p.start_steps}, {"start_pressure_keep", p.start_pressure_keep},
                          {"start_stabilisation", p.start_stabilisation}};
    summary["runs"].push_back(row);
  }
  std::ofstream(o.out + "/summary.json") << summary.dump(2) << '\n';
  std::printf("wrote %s\n", csv.c_str());
  return 0;
}

}  // namespace

void add_rotating_disk_command(CLI::App& verify) {
  auto o = std::make_shared<Options>();
  auto* c = verify.add_subcommand("rotating-disk", "a thin disk (or a sphere) turning in liquid against Stokes's field and torque");
  c->add_option("--out", o->out, "output directory")->required();
  c->add_option("--resolution", o->resolution, "a / l0 (one run each)")->check(CLI::Range(1.0, 40.0));
  c->add_flag("--sphere", o->p.sphere, "a sphere instead of the disk");
  c->add_flag("--incremental", o->p.incremental, "the flow solver's incremental pressure correction");
  c->add_option("--pressure-keep", o->p.pressure_keep,
                 "kept pressure fraction theta of the incremental step (FlowParams::pressure_keep; < 1 needs --incremental)")
      ->check(CLI::Range(0.0, 1.0));
  c->add_flag("--consistent-increment", o->p.consistent_increment,
              "the increment's mirrors carry (1 - theta) of p^n's wall closure (needs --incremental)");
  c->add_option("--stabilisation", o->p.stabilisation,
                 "pressure stabilisation epsilon in l0^2 / mu: div u = epsilon (L p) at the fixed point (needs --incremental)")
      ->check(CLI::Range(0.0, 999.0));
  c->add_flag("--stabilisation-interior", o->p.stabilisation_interior,
              "the stabilisation only in rows that see no wall mirror");
  c->add_flag("--stabilisation-difference", o->p.stabilisation_difference,
              "the stabilisation as epsilon (L - D G) p instead of epsilon L p");
  c->add_option("--dt-l0", o->p.dt_l0, "time step in l0^2 / nu (overrides --dt; the tank's unit)")->check(CLI::Range(1e-6, 1e6));
  c->add_option("--anderson", o->p.anderson_depth,
                 "Anderson acceleration of the frozen march, this depth (flow/anderson.hpp; needs --incremental)")
      ->check(CLI::Range(1, 200));
  c->add_option("--residual-tolerance", o->p.residual_tolerance,
                 "stop when the weighted |step(s) - s| fell below this fraction of the first step's")
      ->check(CLI::Range(1e-15, 0.999));
  c->add_option("--start-steps", o->p.start_steps,
                 "continuation: the first N steps with --start-pressure-keep / --start-stabilisation, then the run's values")
      ->check(CLI::Range(1, 100000));
  c->add_option("--start-pressure-keep", o->p.start_pressure_keep, "theta of the first --start-steps steps")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--start-stabilisation", o->p.start_stabilisation, "epsilon of the first --start-steps steps (l0^2 / mu)")
      ->check(CLI::Range(0.0, 999.0));
  c->add_flag("--hydrostatic-wall", o->p.hydrostatic_wall,
              "mirror pressures p_m = p_s (the flow solver's hydrostatic wall condition) instead of the viscous one");
  c->add_flag("--broadside", o->p.broadside, "the disk turning about a diameter (its faces push the liquid)");
  c->add_option("--thickness", o->p.thickness, "disk thickness in l0")->check(CLI::Range(0.01, 10.0));
  c->add_option("--sides", o->p.sides, "rim facets (sphere: meridians)")->check(CLI::Range(6, 1024));
  c->add_option("--outer", o->p.outer, "R_out / a (exact field prescribed beyond)")->check(CLI::Range(1.2, 20.0));
  c->add_option("--reynolds", o->p.reynolds, "Omega a^2 / nu")->check(CLI::Range(1e-6, 1.0));
  c->add_option("--dt", o->p.dt, "time step in a^2 / nu")->check(CLI::Range(1e-6, 1e6));
  c->add_option("--steps", o->p.steps, "steps")->check(CLI::Range(1, 100000));
  c->add_flag("--moving", o->p.moving, "particles move with the flow and the polygons turn (else: a fixed layout)");
  c->add_flag("--from-rest", o->p.from_rest, "start with the liquid inside R_out at rest");
  c->add_option("--shifting", o->p.shifting, "Xu shifting coefficient")->check(CLI::Range(0.0, 1.0));
  c->add_option("--shifting-limit", o->p.shifting_limit, "largest shift a step (l0; 0: none)")->check(CLI::Range(0.0, 1.0));
  c->add_option("--clearance", o->p.clearance, "particles at least this far from the body (l0)")->check(CLI::Range(0.0, 2.0));
  c->add_option("--radius", o->p.radius, "operator radius re / l0")->check(CLI::Range(2.0, 6.0));
  c->add_option("--fit-radius", o->p.fit_radius, "wall-stress fit radius / l0")->check(CLI::Range(1.5, 6.0));
  c->add_flag("--stress-from-projected", o->projected, "torque from the projected u instead of u*");
  c->add_option("--backend", o->p.backend, "linear solver backend");
  c->callback([o] {
    o->p.stress_from_predicted = !o->projected;
    const int rc = run(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace pamg::mps::verify

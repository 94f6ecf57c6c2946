#include "pamg/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "equilibration.hpp"
#include "hierarchy_detail.hpp"
#include "matrix_survey.hpp"
#include "pamg/cycle_kernels.hpp"
#include "pamg/direct.hpp"
#include "pamg/error.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/krylov.hpp"

namespace pamg {

namespace {
double seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}
}  // namespace

struct Solver::Impl {
  Params params;
  CsrMatrix a;                           // the matrix, unless the hierarchy holds it (always
                                         // kept when equilibrated: the caller's residual)
  detail::Equilibrium eq;                // Params::equilibration, resolved
  CsrMatrix scaled;                      // the equilibrated matrix, unless the hierarchy holds it
  std::unique_ptr<Hierarchy> hierarchy;  // PA-AMG only
  std::unique_ptr<Preconditioner> precond;
  HierarchyInfo info;
  double setup_seconds = 0;
  // The Krylov method's vectors, kept from one solve to the next (time stepping solves every
  // step with one solver): allocated and first touched by the first solve only.
  KrylovWorkspace krylov_ws;

  // What the preconditioner and the Krylov method work on.
  CsrView inner() const {
    if (hierarchy) return hierarchy->level(0).a.view();
    return eq.active() ? scaled.view() : a.view();
  }
  // The caller's matrix.
  CsrView matrix() const { return eq.active() ? a.view() : inner(); }

  // KrylovMethod::automatic around the K-cycle: FCG for a symmetric matrix, measured faster than
  // BiCGSTAB on 9 of the 10 symmetric suite families at 10^5 (CPU time; 2.2x on the random
  // layout), 1 % slower on 2D Poisson; for a non-symmetric matrix BiCGSTAB around the cycle with
  // fixed coefficients (resolve_cycle): on convection-diffusion 20 iterations against GCR(10)'s
  // 37, 0.87x the CPU time; on LSMPS 1.06x (docs/solver.md, "Choice by size and kind").
  // BiCGSTAB for the one-level preconditioners.
  KrylovMethod automatic_method() const {
    if (!hierarchy) return KrylovMethod::bicgstab;
    return hierarchy->symmetric() ? KrylovMethod::fcg : KrylovMethod::bicgstab;
  }

  // The hierarchy's info and what the cycle built on it: the restricted upper parts (P^T U)
  // of the fused residual, a fifth to a half of the level matrices' bytes (docs/solver.md),
  // and the first sweep's row ranges (8 bytes a row).
  void collect_info() {
    info = hierarchy->info();
    auto* cycle = dynamic_cast<KCycle*>(precond.get());
    if (cycle == nullptr) return;
    for (int k = 0; k < hierarchy->num_levels(); ++k) {  // a single level has its sweep ranges
      const auto bytes = static_cast<std::size_t>(cycle->memory_bytes(k));
      info.levels[k].memory_bytes += bytes;
      info.memory_bytes += bytes;
    }
  }

  void single_level_info() {
    info = {};
    const CsrView v = matrix();
    const std::size_t bytes = a.memory_bytes() + scaled.memory_bytes();
    info.levels.push_back({v.rows, v.nnz(), bytes});
    info.memory_bytes = bytes;
    if (auto* d = dynamic_cast<DirectSolver*>(precond.get())) info.memory_bytes += d->memory_bytes();
  }

  // CycleParams::line_smoother unset: on under the automatic method for a symmetric matrix
  // (docs/solver.md, "The line smoother": on eps = 1e-3 at 10^5 rows FCG 30 -> 15 iterations),
  // where the flexible method absorbs the change of the smoother; off elsewhere. Under the
  // automatic method a non-symmetric matrix gets the fixed-coefficient cycle that its BiCGSTAB
  // (automatic_method) needs: a linear preconditioner.
  CycleParams resolve_cycle(const Hierarchy& h) const {
    CycleParams c = params.cycle;
    const bool automatic = params.krylov.method == KrylovMethod::automatic;
    if (!c.line_smoother) c.line_smoother = automatic && h.symmetric();
    if (automatic && !h.symmetric()) c.fixed_coefficients = true;
    return c;
  }

  // AggregationKind::automatic: quality pairing for a symmetric matrix under the automatic
  // (flexible) method, quality pairing with the exact check for a non-symmetric matrix of at
  // most kAutoExactQualityRowNonzeros per row under it (session 11), plain pairing elsewhere. Measured in the suite at 10^5 rows, 1 thread,
  // CPU time (docs/solver.md, "Choice by size and kind"): under FCG quality pairing was faster
  // on 7 of the 10 symmetric families (1.12x in geometric mean; 1.9x on 3D Poisson) and slower
  // on both non-symmetric ones; under BiCGSTAB it lost on 6 of the 12 (1.7x on aniso-1e-2).
  // Where its passes coarsen by less than AggregationParams::quality_min_ratio (MPS 3D: 1.31-1.35)
  // the hierarchy pairs plainly from there on (Hierarchy::build).
  // The symmetry found here is handed to the hierarchy, which then does not test it again.
  // tested: the symmetry of m when already tested (in/out).
  HierarchyParams resolve_aggregation(const CsrView& m, bool& validated,
                                      std::optional<bool>& tested) const {
    HierarchyParams hp = params.hierarchy;
    if (hp.aggregation.kind != AggregationKind::automatic) return hp;
    hp.aggregation.kind = AggregationKind::pairwise;
    if (params.krylov.method != KrylovMethod::automatic) return hp;
    if (hp.symmetry == Symmetry::automatic) {
      if (!tested) {
        if (!validated) validate(m);  // the test reads the structure
        validated = true;
        tested = is_symmetric(m);
      }
      hp.symmetry = *tested ? Symmetry::symmetric : Symmetry::nonsymmetric;
    }
    if (hp.symmetry == Symmetry::symmetric) {
      hp.aggregation.kind = AggregationKind::quality;
    } else if (m.rows > 0 && static_cast<double>(m.nnz()) <=
                                 kAutoExactQualityRowNonzeros * static_cast<double>(m.rows)) {
      // Session 11: the exact check wins under the fixed-coefficient BiCGSTAB on narrow rows
      // (convection-diffusion: 0.71-0.76x the CPU time), loses on wide ones (params.hpp).
      hp.aggregation.kind = AggregationKind::quality;
      hp.aggregation.exact_quality = true;
    }
    return hp;
  }

  // PrecondKind::automatic: below the measured crossover one-level BiCGSTAB beats the setup of
  // any hierarchy (docs/solver-scaling.md: 1.66e3 rows at 1 thread, 2.03e3 at 2).
  // An unpreconditioned solve that does not converge (a small but badly conditioned matrix: the
  // suite's coefficient jumps at 1521 rows stopped at 500 iterations) sets up PA-AMG and solves
  // again (solve below); the matrices of later setups then go to PA-AMG directly.
  void resolve_preconditioner(const CsrView& m) {
    if (params.preconditioner == PrecondKind::automatic) auto_precond = true;
    if (auto_precond)
      params.preconditioner =
          m.rows < kAutoPrecondRows && !auto_fell_back ? PrecondKind::none : PrecondKind::pa_amg;
  }
  bool auto_precond = false;    // Params::preconditioner was automatic
  bool auto_fell_back = false;  // ... and an unpreconditioned solve did not converge

  // One solve with the current preconditioner, the automatic method resolved.
  SolveReport solve_once(std::span<const double> b, std::span<double> x) {
    SolveReport report;
    report.setup_seconds = setup_seconds;
    report.hierarchy = info;
    KrylovParams kp = params.krylov;
    if (kp.method == KrylovMethod::automatic) kp.method = automatic_method();
    if (eq.active())
      detail::equilibrated_solve(matrix(), inner(), eq, *precond, b, x, kp, report, params.verbosity);
    else
      krylov_solve(matrix(), *precond, b, x, kp, report, params.verbosity, krylov_ws);
    return report;
  }

  // verbosity >= 1: the setup's (or remap's) time, levels and profile on stderr.
  void print_setup(const char* what) const {
    if (params.verbosity < 1) return;
    std::fprintf(stderr, "pamg: %s %.4f s, %zu levels, operator complexity %.3f%s%s\n", what,
                 setup_seconds, info.levels.size(), info.operator_complexity,
                 eq.active() ? ", equilibrated: " : "",
                 eq.active() ? std::string(to_string(eq.kind)).c_str() : "");
    for (std::size_t k = 0; k < info.levels.size(); ++k)
      std::fprintf(stderr, "pamg:   level %zu  rows %lld  nnz %lld  memory %.1f MB\n", k,
                   info.levels[k].rows, info.levels[k].nnz, info.levels[k].memory_bytes / 1e6);
    for (const SetupPhase& ph : info.setup_profile)
      std::fprintf(stderr, "pamg:   %s %-13s level %2d  %.4f s  CPU %.4f s  %lld page faults\n",
                   what, ph.name.c_str(), ph.level, ph.seconds, ph.cpu_seconds, ph.page_faults);
  }

  // owned: the matrix m views, when the caller handed it over (then no copy is made here).
  void setup(const CsrView& m_in, CsrMatrix* owned_in = nullptr) {
    const auto start = std::chrono::steady_clock::now();
    const long long faults_start = detail::page_faults();
    const double cpu_start = detail::process_cpu_seconds();
    resolve_preconditioner(m_in);
    // Equilibration: the caller's matrix is kept in `a`, the preconditioner is built from the
    // scaled copy, which takes the place of the caller's matrix below.
    eq = {};
    scaled = CsrMatrix{};
    // One pass over A for its validation, the equilibration test and, when the hierarchy would
    // test it, the symmetry (handed to the hierarchy below unless A is scaled).
    std::optional<bool> tested;
    // For PA-AMG the same pass makes the finest level's 1/a_ii and float copy (Level::inv_diag,
    // val32), which the hierarchy takes over unless A is scaled (then they are not its values).
    detail::FinestValues finest;
    finest.single = params.hierarchy.single_precision_cycle;
    const bool amg = params.preconditioner == PrecondKind::pa_amg;
    if (params.equilibration != Equilibration::none) {
      const detail::MatrixSurvey survey = detail::survey_matrix(
          m_in, amg && params.hierarchy.symmetry == Symmetry::automatic, amg ? &finest : nullptr);
      eq = detail::choose_equilibration(m_in, survey, params.equilibration,
                                        params.equilibration_range);
      if (survey.symmetry_tested && !eq.active()) tested = survey.symmetric;
      if (eq.active()) finest = {};  // the scaled matrix's are made by the hierarchy
    }
    // Validated above and not scaled: the hierarchy need not check it again.
    bool validated = params.equilibration != Equilibration::none;
    CsrView m = m_in;
    CsrMatrix* owned = owned_in;
    if (eq.active()) {
      a = owned_in ? std::move(*owned_in) : copy(m_in);
      scaled = detail::scale_matrix(a.view(), eq);
      m = scaled.view();
      owned = &scaled;
      validated = false;  // scaling can push entries out of range
    }
    auto keep = [&] {
      if (eq.active()) return;  // `scaled` is the matrix kept, `a` the caller's
      a = owned ? std::move(*owned) : copy(m);
    };
    switch (params.preconditioner) {
      case PrecondKind::automatic:  // resolved above
      case PrecondKind::pa_amg: {
        // The setup profile (pamg-solve -v, pamg-bench setup-profile) includes this function's
        // own passes: the validation and equilibration before the hierarchy, and the K-cycle's
        // construction after it (the smoother's colouring, the restricted upper parts).
        const HierarchyParams hp = resolve_aggregation(m, validated, tested);
        const auto before = std::chrono::steady_clock::now();
        const long long faults_before = detail::page_faults();
        const double cpu_before = detail::process_cpu_seconds();
        // A handed over becomes the finest level itself: no copy of the largest matrix.
        hierarchy = owned ? std::make_unique<Hierarchy>(std::move(*owned), hp, validated, tested,
                                                        &finest)
                          : std::make_unique<Hierarchy>(m, hp, validated, tested, &finest);
        auto cycle = std::make_unique<KCycle>(*hierarchy, resolve_cycle(*hierarchy));
        const std::vector<SetupPhase> cycle_profile = cycle->build_profile();
        precond = std::move(cycle);
        collect_info();
        info.setup_profile.insert(
            info.setup_profile.begin(),
            {"solver_checks", -1, seconds(before - start), faults_before - faults_start,
             cpu_before - cpu_start});
        // The cycle's construction, phase by phase (KCycle::build_profile).
        info.setup_profile.insert(info.setup_profile.end(), cycle_profile.begin(),
                                  cycle_profile.end());
        if (eq.active()) info.memory_bytes += a.memory_bytes();
        break;
      }
      case PrecondKind::none:
        if (!validated) validate(m);
        keep();
        precond = std::make_unique<IdentityPreconditioner>();
        single_level_info();
        break;
      case PrecondKind::direct:
        if (!validated) validate(m);
        keep();
        precond = std::make_unique<DirectSolver>(inner());
        single_level_info();
        break;
    }
    setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    print_setup("setup");
  }

  // Solver::remap; owned: the matrix a views when handed over (then the hierarchy, or a new
  // setup, takes it: no copy).
  bool remap(const CsrView& a, std::span<const index_t> old_row, CsrMatrix* owned) {
    // Nothing to carry over, or a hierarchy of the equilibrated matrix, whose scaling would
    // change with the new diagonal: a full setup. (Equilibration::automatic is decided at full
    // setups.)
    if (!hierarchy || eq.active()) {
      setup(a, owned);
      return false;
    }
    const auto start = std::chrono::steady_clock::now();
    // The last cycle's colouring and restricted upper parts: the remap's values pass builds the
    // new parts in them (KCycleParts), the cycle then takes them as they are.
    KCycleParts parts;
    if (auto* cycle = dynamic_cast<KCycle*>(precond.get())) parts = cycle->release_parts();
    precond.reset();
    bool remapped = false;
    try {
      const bool keep = params.reuse.keep_coarse_factor;
      remapped = owned ? hierarchy->remap(std::move(*owned), old_row, keep, &parts)
                       : hierarchy->remap(a, old_row, keep, &parts);
    } catch (...) {  // a bad map or matrix: the hierarchy is as it was, and so is a new cycle
      precond = std::make_unique<KCycle>(*hierarchy, resolve_cycle(*hierarchy));
      throw;
    }
    if (!remapped) {
      // The carried aggregates do not fit this matrix: a new setup, timed as the whole cost.
      // (A matrix handed over is the caller's again: Hierarchy::remap took it only on success.)
      precond.reset();
      hierarchy.reset();
      if (owned) setup(owned->view(), owned);
      else setup(a);
      setup_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return false;
    }
    // The cycle's construction in the remap's profile too (as in a setup's).
    auto cycle = std::make_unique<KCycle>(*hierarchy, resolve_cycle(*hierarchy), std::move(parts));
    const std::vector<SetupPhase> cycle_profile = cycle->build_profile();
    precond = std::move(cycle);
    collect_info();  // the hierarchy's profile, then the cycle's
    info.setup_profile.insert(info.setup_profile.end(), cycle_profile.begin(),
                              cycle_profile.end());
    setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    print_setup("remap");
    return true;
  }
};

Solver::Solver(const CsrView& a, const Params& params) : impl_(std::make_unique<Impl>()) {
  impl_->params = params;
  impl_->setup(a);
}

Solver::Solver(CsrMatrix&& a, const Params& params) : impl_(std::make_unique<Impl>()) {
  impl_->params = params;
  CsrMatrix owned = std::move(a);
  impl_->setup(owned.view(), &owned);
}

Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

void Solver::refresh(const CsrView& a) {
  Impl& s = *impl_;
  if (!s.hierarchy) {  // nothing to keep: rebuild (validates the new matrix)
    const CsrView old = s.matrix();
    if (a.rows != old.rows) throw Error("refresh: the matrix changed size");
    s.setup(a);
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  if (s.eq.active()) {  // the same kind of scaling, its factors from the new diagonal
    if (a.rows != s.a.rows) throw Error("refresh: the matrix changed size");
    validate(a);
    s.a = copy(a);
    detail::update_factors(s.eq, a);
    s.hierarchy->refresh(detail::scale_matrix(a, s.eq).view());
  } else {
    s.hierarchy->refresh(a);
  }
  // The cycle keeps per-level workspace sized by the hierarchy, which refresh does not change.
  s.precond = std::make_unique<KCycle>(*s.hierarchy, s.resolve_cycle(*s.hierarchy));
  s.collect_info();
  if (s.eq.active()) s.info.memory_bytes += s.a.memory_bytes();
  s.setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool Solver::remap(const CsrView& a, std::span<const index_t> old_row) {
  return impl_->remap(a, old_row, nullptr);
}

bool Solver::remap(CsrMatrix&& a, std::span<const index_t> old_row) {
  return impl_->remap(a.view(), old_row, &a);
}

SolveReport Solver::solve(std::span<const double> b, std::span<double> x) {
  Impl& s = *impl_;
  const bool may_fall_back = s.auto_precond && s.params.preconditioner == PrecondKind::none;
  std::vector<double> x0;
  if (may_fall_back) x0.assign(x.begin(), x.end());
  SolveReport report = s.solve_once(b, x);
  if (may_fall_back && !report.converged) {
    if (s.params.verbosity >= 1)
      std::fprintf(stderr, "pamg: %s; --precond auto sets up PA-AMG and solves again\n",
                   report.summary().c_str());
    const double first = report.solve_seconds;
    s.auto_fell_back = true;
    CsrMatrix m = std::move(s.a);  // the caller's matrix (kept by the one-level setup)
    // The guess back before the setup: a setup that throws (a singular coarse factor) is a
    // refused solve, which leaves the caller's x as it came (fuzz_csr, crash-e4dd3fa0).
    std::copy(x0.begin(), x0.end(), x.begin());
    s.setup(m.view(), &m);
    report = s.solve_once(b, x);
    report.solve_seconds += first;  // the failed attempt is part of the solve's cost
  }
  if (s.params.verbosity >= 1) std::fprintf(stderr, "pamg: %s\n", report.summary().c_str());
  return report;
}

const Params& Solver::params() const { return impl_->params; }
Params& Solver::mutable_params() { return impl_->params; }
const HierarchyInfo& Solver::hierarchy_info() const { return impl_->info; }
double Solver::setup_seconds() const { return impl_->setup_seconds; }
Preconditioner& Solver::preconditioner() { return *impl_->precond; }
CsrView Solver::matrix() const { return impl_->matrix(); }
Equilibration Solver::equilibration() const { return impl_->eq.kind; }

}  // namespace pamg

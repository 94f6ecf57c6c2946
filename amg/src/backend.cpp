// The backend registry: our solver in three configurations and, when built with hypre, the
// BoomerAMG backends. Every backend times its own setup and solve with the same clock and
// recomputes the final residual with the same formula, so that the comparison is like for like.
#include "pamg/backend.hpp"

#include <charconv>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "backend_detail.hpp"
#include "pamg/error.hpp"
#include "pamg/solver.hpp"
#include "pamg/vector_ops.hpp"

#ifdef PAMG_HAVE_HYPRE
#include "hypre_backend.hpp"
#endif

namespace pamg {

namespace detail {

double recomputed_relative_residual(const CsrView& a, std::span<const double> b,
                                    std::span<const double> x) {
  std::vector<double> r(b.size());
  residual(a, b, x, r);
  const double nb = norm2(b);
  const double nr = norm2(r);
  return nb > 0.0 ? nr / nb : nr;
}

void check_solve_args(std::string_view backend, bool ready, const CsrView& a,
                      std::span<const double> b, std::span<const double> x) {
  if (!ready) throw Error("backend " + std::string(backend) + ": solve() called before setup()");
  if (b.size() != static_cast<std::size_t>(a.rows) || x.size() != static_cast<std::size_t>(a.cols))
    throw Error("backend " + std::string(backend) + ": the matrix is " + std::to_string(a.rows) +
                " x " + std::to_string(a.cols) + " but b has " + std::to_string(b.size()) +
                " entries and x has " + std::to_string(x.size()));
  if (!all_finite(b) || !all_finite(x))
    throw Error("backend " + std::string(backend) + ": b or the initial guess x holds NaN or Inf");
}

}  // namespace detail

namespace {

// pamg::Solver with the preconditioner fixed by the backend's name; the rest of the params
// (tolerance, Krylov method, hierarchy knobs, reuse between time steps) come from the caller.
class PamgBackend final : public Backend {
 public:
  PamgBackend(std::string name, Params params, PrecondKind kind)
      : name_(std::move(name)), params_(std::move(params)) {
    params_.preconditioner = kind;
    const ReuseParams& r = params_.reuse;
    if (!(r.rebuild_ratio >= 1.0) || !(r.max_changed_rows >= 0.0) || r.max_updates < 0)
      throw Error("backend " + name_ + ": reuse needs rebuild_ratio >= 1 (got " +
                  std::to_string(r.rebuild_ratio) + "), max_changed_rows >= 0 (got " +
                  std::to_string(r.max_changed_rows) + ") and max_updates >= 0 (got " +
                  std::to_string(r.max_updates) + ")");
  }

  std::string_view name() const override { return name_; }

  void setup(const CsrView& a) override {
    solver_.reset();  // free the old hierarchy before building the new one: peak memory
    detail::Stopwatch clock;
    solver_ = std::make_unique<Solver>(a, params_);
    full_setup_done(clock, a.rows);
  }

  void setup(CsrMatrix&& a) override {
    solver_.reset();
    detail::Stopwatch clock;
    const index_t rows = a.rows;
    solver_ = std::make_unique<Solver>(std::move(a), params_);
    full_setup_done(clock, rows);
  }

  void update(const CsrView& a, std::span<const index_t> old_row) override {
    if (!reuse_now(a.rows, old_row)) return setup(a);
    detail::Stopwatch clock;
    reused_ = solver_->remap(a, old_row);
    updated(clock, a.rows);
  }

  void update(CsrMatrix&& a, std::span<const index_t> old_row) override {
    if (!reuse_now(a.rows, old_row)) return setup(std::move(a));
    const index_t rows = a.rows;
    detail::Stopwatch clock;
    reused_ = solver_->remap(std::move(a), old_row);
    updated(clock, rows);
  }

  SolveReport solve(std::span<const double> b, std::span<double> x) override {
    const CsrView a = solver_ ? solver_->matrix() : CsrView{};
    detail::check_solve_args(name_, solver_ != nullptr, a, b, x);
    detail::Stopwatch clock;
    SolveReport report = solver_->solve(b, x);
    report.solve_seconds = clock.seconds();
    report.solve_cpu_seconds = clock.cpu_seconds();
    report.setup_seconds = setup_seconds_;
    report.setup_cpu_seconds = setup_cpu_seconds_;
    report.setup_reused = reused_;
    report.hierarchy = solver_->hierarchy_info();
    // report.relative_residual is already ||b - A x|| / ||b|| recomputed from the returned x on
    // the caller's matrix (krylov_solve, or the equilibrated solve's true residual): a second
    // pass over A (and an 8 MB vector at 10^6 rows) would only repeat it.
    // The yardstick of the reuse: the first solve after a full setup.
    if (!reused_ && baseline_iterations_ < 0) baseline_iterations_ = report.iterations;
    if (reused_ && report.iterations > params_.reuse.rebuild_ratio * baseline_iterations_)
      rebuild_pending_ = true;
    return report;
  }

 private:
  // update(): whether the rules of ReuseParams let this matrix of `rows` rows carry the
  // aggregates over (counting its rows added and removed).
  bool reuse_now(index_t rows, std::span<const index_t> old_row) {
    const ReuseParams& r = params_.reuse;
    if (!r.enabled || !solver_ || rebuild_pending_ ||
        (r.max_updates > 0 && updates_ >= r.max_updates))
      return false;
    if (old_row.size() == static_cast<std::size_t>(rows)) {  // else remap says what is wrong
      long long kept = 0;
      for (index_t o : old_row) kept += o >= 0;
      changed_rows_ += (rows - kept) + (solver_->matrix().rows - kept);
    }
    return static_cast<double>(changed_rows_) <=
           r.max_changed_rows * static_cast<double>(full_rows_);
  }

  // After Solver::remap (reused_ its answer).
  void updated(const detail::Stopwatch& clock, index_t rows) {
    if (!reused_) return full_setup_done(clock, rows);  // the solver set up afresh
    setup_seconds_ = clock.seconds();
    setup_cpu_seconds_ = clock.cpu_seconds();
    ++updates_;
  }

  void full_setup_done(const detail::Stopwatch& clock, index_t rows) {
    setup_seconds_ = clock.seconds();
    setup_cpu_seconds_ = clock.cpu_seconds();
    reused_ = rebuild_pending_ = false;
    baseline_iterations_ = -1;
    full_rows_ = rows;
    changed_rows_ = 0;
    updates_ = 0;
  }

  std::string name_;
  Params params_;
  std::unique_ptr<Solver> solver_;
  double setup_seconds_ = 0.0, setup_cpu_seconds_ = 0.0;
  // The reuse state since the last full setup.
  bool reused_ = false;           // the last setup carried the aggregates over
  bool rebuild_pending_ = false;  // a solve on carried aggregates was too slow: next is full
  int baseline_iterations_ = -1;  // of the first solve after the full setup
  index_t full_rows_ = 0;
  long long changed_rows_ = 0;    // rows added plus removed since
  int updates_ = 0;
};

const std::vector<std::string>& known_names() {
  static const std::vector<std::string> names = {
      "pa-amg", "none", "direct", "auto",
#ifdef PAMG_HAVE_HYPRE
      "boomeramg", "boomeramg-default",
#endif
  };
  return names;
}

[[noreturn]] void unknown(std::string_view name) {
  std::string msg = "unknown solver backend '" + std::string(name) + "'; known backends:";
  for (const auto& n : known_names()) msg += " " + n;
#ifdef PAMG_HAVE_HYPRE
  msg += " (and boomeramg:<strong threshold>, e.g. boomeramg:0.5 for 3D)";
#else
  msg += " (the boomeramg backends need a build with hypre)";
#endif
  throw Error(msg);
}

#ifdef PAMG_HAVE_HYPRE
// "boomeramg:0.5" -> 0.5; nullopt when the name has no suffix.
std::optional<double> strong_threshold_suffix(std::string_view name) {
  constexpr std::string_view prefix = "boomeramg:";
  if (!name.starts_with(prefix)) return std::nullopt;
  const std::string_view s = name.substr(prefix.size());
  double theta = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), theta);
  if (s.empty() || ec != std::errc{} || end != s.data() + s.size() || !(theta > 0.0 && theta < 1.0))
    throw Error("backend '" + std::string(name) +
                "': the strong threshold after 'boomeramg:' must be a number in (0, 1)");
  return theta;
}
#endif

}  // namespace

std::vector<std::string> backend_names() { return known_names(); }

std::unique_ptr<Backend> make_backend(std::string_view name, const Params& params) {
  if (name == "pa-amg")
    return std::make_unique<PamgBackend>(std::string(name), params, PrecondKind::pa_amg);
  if (name == "none")
    return std::make_unique<PamgBackend>(std::string(name), params, PrecondKind::none);
  if (name == "direct")
    return std::make_unique<PamgBackend>(std::string(name), params, PrecondKind::direct);
  if (name == "auto")
    return std::make_unique<PamgBackend>(std::string(name), params, PrecondKind::automatic);
#ifdef PAMG_HAVE_HYPRE
  if (name == "boomeramg")
    return detail::make_boomeramg_backend(std::string(name), {}, params);
  if (name == "boomeramg-default")
    return detail::make_boomeramg_backend(std::string(name), {.comparison_settings = false},
                                          params);
  if (const auto theta = strong_threshold_suffix(name))
    return detail::make_boomeramg_backend(std::string(name), {.strong_threshold = *theta},
                                          params);
#endif
  unknown(name);
}

}  // namespace pamg

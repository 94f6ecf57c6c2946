// pamg-bench poisson-scaling: option parsing, the solver names of the study and the small
// numbers it reports (poisson_scaling_study.hpp).
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "pamg/error.hpp"
#include "poisson_scaling_study.hpp"
#include "scaling_support.hpp"

namespace pamg::bench::poisson_scaling {
namespace {

// One number of a comma-separated option, or NaN when the item is not a number at all.
double parse_number(const std::string& item) {
  std::size_t pos = 0;
  double v = 0;
  try {
    v = std::stod(item, &pos);
  } catch (const std::exception&) {
    return std::nan("");
  }
  return pos == item.size() ? v : std::nan("");
}

}  // namespace

std::string g6(double v) { return std::isnan(v) ? "" : fmt::format("{:.6g}", v); }

std::vector<long long> parse_sizes(const std::string& s, const char* what) {
  std::vector<long long> out;
  for (const auto& item : split_list(s)) {
    const double v = parse_number(item);
    if (!(v >= 4) || v > 2e8)
      throw Error(std::string(what) + ": '" + item + "' is not a size in [4, 2e8]");
    out.push_back(std::llround(v));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<double> parse_doubles(const std::string& s, const char* what) {
  std::vector<double> out;
  for (const auto& item : split_list(s)) {
    const double v = parse_number(item);
    if (!(v > 0 && v < 1))
      throw Error(std::string(what) + ": '" + item + "' is not a tolerance in (0, 1)");
    out.push_back(v);
  }
  return out;
}

std::unique_ptr<Backend> make_solver(const std::string& name, const Options& o, double tol) {
  Params p;
  p.krylov.tolerance = tol;
  p.krylov.max_iterations = o.max_iterations;
  p.verbosity = o.verbosity;
  // pa-amg, none, direct, BoomerAMG: BiCGSTAB, as measured in docs/solver-scaling.md (the
  // library's default before session 11; `auto` picks FCG around PA-AMG for symmetric A).
  p.krylov.method = KrylovMethod::bicgstab;
  if (name == "pa-amg-fcg" || name == "pa-amg-gcr") {
    p.krylov.method = name == "pa-amg-fcg" ? KrylovMethod::fcg : KrylovMethod::gcr;
    return make_backend("pa-amg", p);
  }
  if (name == "none" || name == "eigen-ilut") {
    // Unpreconditioned BiCGSTAB on 10^6 unknowns stays above its early best residual for more
    // than the default 50 iterations (the library stops it for stagnation after 55): the
    // one-level methods get a window as long as their cap, i.e. no stagnation test.
    p.krylov.max_iterations = o.max_iterations_one_level;
    p.krylov.stagnation_window = o.max_iterations_one_level;
  }
  if (name == "eigen-ilut") return make_eigen_ilut_backend(p);
  return make_backend(name, p);
}

double rel_diff(std::span<const double> x, std::span<const double> ref) {
  if (ref.empty() || ref.size() != x.size()) return nan_v;
  double e = 0, r = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    e += (x[i] - ref[i]) * (x[i] - ref[i]);
    r += ref[i] * ref[i];
  }
  return r > 0 ? std::sqrt(e / r) : std::sqrt(e);
}

double load1() {
  std::ifstream in("/proc/loadavg");
  double l = nan_v;
  in >> l;
  return l;
}

bool nearest_to_one_of(long long n, const std::vector<long long>& sizes,
                       const std::vector<long long>& targets) {
  for (long long t : targets) {
    long long best = sizes.front();
    for (long long s : sizes)
      if (std::abs(std::log(double(s) / double(t))) < std::abs(std::log(double(best) / double(t))))
        best = s;
    if (best == n && std::abs(std::log(double(n) / double(t))) <= std::log(1.5)) return true;
  }
  return false;
}

}  // namespace pamg::bench::poisson_scaling

// The K-cycle with fixed coefficients (CycleParams::fixed_coefficients): the training
// application and the trained coarse correction (kcycle.hpp).
#include <cmath>
#include <cstdint>

#include "pamg/huge_vector.hpp"
#include "pamg/kcycle.hpp"

namespace pamg {

// The coefficients that the adaptive cycle finds depend on its input: a smooth one (b = 1, the
// first residual of many solves) asks for large over-corrections that amplify rough inputs
// (trained on b = 1, BiCGSTAB diverged on anisotropic diffusion at 4 * 10^5 rows). A
// pseudo-random vector has every part of the spectrum; the same at any thread count.
void KCycle::train() {
  const std::size_t n = h_.level(0).a.rows;
  detail::HugeVector<double> t(n), z(n);
  std::uint64_t s = 0x9E3779B97F4A7C15ULL;
  for (double& v : t) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    v = static_cast<double>(s >> 11) * 0x1.0p-53 - 0.5;
  }
  training_ = true;
  cycle(0, t, z);
  training_ = false;
  reset_counts();  // the counts describe the applications, not the training
}

// Keeps the first correction chosen at level k while training. Two steps give
// ec = p(B A) B rc with p(l) = (c1 + c2) - c2 a1 l, which must stay positive on the spectrum
// of B A, (0, 1] for a convergent cycle: else (or for a non-finite coefficient) one step.
KCycle::Correction KCycle::record(int k, const Correction& e, double a1, int steps) {
  if (!training_ || fixed_[k].steps != 0) return e;
  FixedCorrection& f = fixed_[k];
  const double sum = e.c1 + e.c2;
  if (steps == 2 && std::isfinite(sum) && std::isfinite(a1) && sum > 0 && sum - e.c2 * a1 > 0) {
    f = {2, a1, e.c1, e.c2};
  } else {
    f.steps = 1;
    f.a1 = std::isfinite(a1) && a1 > 0 ? a1 : 1.0;
  }
  return e;
}

// The trained correction: v = B rc, and for two steps d = B (rc - a1 A v); no inner products.
KCycle::Correction KCycle::fixed_correction(int k, std::span<const double> rc) {
  const int c = k + 1;
  Work& w = work_[k];
  const FixedCorrection& f = fixed_[k];
  cycle(c, rc, w.v);
  if (f.steps < 2) return {f.a1, w.v, 0.0, {}};
  LevelCount& cnt = counts_[c];
  ++cnt.matrix_passes;
  level_spmv(c, w.v, w.w);
  const std::span<double> r1 = w.q;
  for (std::size_t i = 0; i < r1.size(); ++i) r1[i] = rc[i] - f.a1 * w.w[i];
  cnt.vector_bytes += 40.0 * static_cast<double>(rc.size());  // v, w; rc, w, r1
  cycle(c, r1, w.d);
  return {f.c1, w.v, f.c2, w.d};
}

}  // namespace pamg

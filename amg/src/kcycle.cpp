#include "pamg/kcycle.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "hierarchy_detail.hpp"
#include "line_sweep.hpp"
#include "pamg/cycle_kernels.hpp"
#include "pamg/error.hpp"
#include "pamg/vector_ops.hpp"
#include "parallel.hpp"

namespace pamg {

KCycle::KCycle(Hierarchy& h, const CycleParams& p) : KCycle(h, p, KCycleParts{}) {}

KCycle::KCycle(Hierarchy& h, const CycleParams& p, KCycleParts&& parts) : h_(h), p_(p) {
  if (p.pre_smooth < 0 || p.post_smooth < 0) throw Error("K-cycle: negative smoothing steps");
  if (p.pre_smooth + p.post_smooth == 0 && h.num_levels() > 1)
    throw Error("K-cycle: at least one smoothing step is needed");
  // The Galerkin projection (FCG for SPD) measured better than GCR on both the symmetric and the
  // convection-diffusion test problems, so "automatic" takes it for every matrix.
  use_fcg_ = p.inner != InnerKrylov::gcr;
  // Hidden switch for measurements through the whole stack (pamg-bench suite, pamg-solve): the
  // cycle before its passes were fused. Not a tuning knob: both give the same iterations.
  if (const char* e = std::getenv("PAMG_UNFUSED_CYCLE"); e != nullptr && e[0] == '1') fused_ = false;
  const int levels = h.num_levels();
  work_.resize(levels);
  upper_.resize(levels);
  counts_.resize(levels);
  inner_iterations_.assign(levels, false);
  first_ranges_.resize(levels);
  first_range_entries_.assign(levels, 0);
  detail::PhaseTimer timer(build_profile_);
  if (levels > 1 && h.has_coarse_solver() && h.symmetric()) {
    const CsrMatrix& c = h.level(levels - 1).a;
    bool zero_sums = true;
    for (index_t i = 0; i < c.rows && zero_sums; ++i) {
      double sum = 0, diag = 0;
      for (offset_t q = c.row_ptr[i]; q < c.row_ptr[i + 1]; ++q) {
        sum += c.val[q];
        if (c.col[q] == i) diag = c.val[q];
      }
      zero_sums = std::abs(sum) <= 1e-10 * std::abs(diag);
    }
    constant_kernel_ = zero_sums;
    if (constant_kernel_) coarse_rhs_.resize(c.rows);
  }
  timer.done("cycle_kernel", levels - 1);
  for (int k = 0; k < levels; ++k) {
    Work& w = work_[k];
    // A colouring the remap kept (KCycleParts: it checked that it still separates the blocks).
    const index_t rows = h.level(k).a.rows, br = p.smoother_block_rows;
    const bool kept = k < static_cast<int>(parts.blocks.size()) &&
                      parts.blocks[k].block_rows == br && !parts.blocks[k].has_lines() &&
                      static_cast<index_t>(parts.blocks[k].blocks.size()) == (rows + br - 1) / br;
    blocks_.push_back(kept ? std::move(parts.blocks[k]) : color_blocks(h.level(k).a.view(), br));
    timer.done("cycle_colour", k);
    const bool no_lines = k < static_cast<int>(parts.lines_absent.size()) && parts.lines_absent[k];
    if (p.line_smoother.value_or(false) && !no_lines) {  // no_lines: decided (KCycleParts)
      find_lines(h.level(k).a.view(), blocks_.back(), 0.5, !h.level(k).val32.empty());
      timer.done("cycle_lines", k);
    }
    if (k + 1 < levels) {
      const std::size_t nc = h.level(k + 1).a.rows;
      for (auto* v : {&w.rc, &w.ec, &w.v, &w.w, &w.d, &w.q}) *v = detail::HugeBuffer<double>(nc);
      // Two recursive calls per visit cost sum_k 2^k nnz_k: bounded only where the operator
      // shrinks fast enough. Elsewhere one call (a V-cycle step), as in AGMG.
      const double ratio = static_cast<double>(h.level(k).a.nnz()) /
                           static_cast<double>(std::max<offset_t>(h.level(k + 1).a.nnz(), 1));
      inner_iterations_[k] = k + 2 < levels && ratio >= p.kcycle_work_ratio;
      // The fused restricted residual follows one forward sweep from zero (cycle_kernels.hpp).
      // A line sweep solves the couplings along its lines too: its own restricted upper part.
      if (p.pre_smooth == 1 && !blocks_[k].has_lines()) {
        const Level& l = h.level(k);
        // Built by the remap's values pass on these blocks (KCycleParts), or here.
        if (kept && k < static_cast<int>(parts.upper_built.size()) && parts.upper_built[k]) {
          upper_[k] = std::move(parts.upper[k]);
          // The values pass wrote the first sweep's ranges beside it (KCycleParts).
          if (k < static_cast<int>(parts.first_ranges.size()) &&
              parts.first_ranges[k].size() == 2 * static_cast<std::size_t>(l.a.rows))
            first_ranges_[k] = std::move(parts.first_ranges[k]);
        } else {  // with the first sweep's ranges from the same pass
          // In the last cycle's storage, when a remap handed it over (no new pages).
          if (k < static_cast<int>(parts.first_ranges.size()))
            first_ranges_[k] = std::move(parts.first_ranges[k]);
          first_ranges_[k].resize(2 * static_cast<std::size_t>(l.a.rows));
          upper_[k] = restricted_upper(l.a.view(), l.val32, blocks_[k], l.members_ptr, l.members,
                                       first_ranges_[k], true);
        }
      } else if (p.pre_smooth == 1) {  // lines: fused where they run in the rows' order
        const Level& l = h.level(k);
        upper_[k] =
            detail::line_restricted_upper(l.a.view(), l.val32, blocks_[k], l.members_ptr, l.members);
      }
      timer.done("cycle_upper", k);
    }
  }
  // The first sweep's ranges where the restricted upper part did not bring them (lines have
  // none: their sweep solves each line whole).
  for (int k = 0; k < levels; ++k) {
    if (p.pre_smooth == 0 || (k + 1 == levels && h.has_coarse_solver()) || blocks_[k].has_lines())
      continue;
    if (first_ranges_[k].empty()) first_ranges_[k] = first_sweep_ranges(h.level(k).a.view(), blocks_[k]);
    const std::uint32_t* fr = first_ranges_[k].data();
    offset_t entries = 0;
    for (std::size_t i = 0; i < first_ranges_[k].size(); i += 2) entries += fr[i + 1] - fr[i];
    first_range_entries_[k] = entries;
    timer.done("cycle_ranges", k);
  }
  fixed_.assign(levels, {});
  if (p.fixed_coefficients) {
    train();
    timer.done("cycle_train", -1);
  }
}

KCycle::~KCycle() = default;

KCycleParts KCycle::release_parts() {
  KCycleParts parts;
  parts.blocks = std::move(blocks_);
  parts.upper = std::move(upper_);
  parts.upper_built.assign(parts.upper.size(), 0);
  // The remap's values pass writes full columns (galerkin_values.cpp) into storage of the
  // upper parts' size: compact columns become that capacity (untouched, no pages).
  for (RestrictedUpper& u : parts.upper) {
    if (u.col16.empty()) continue;
    u.col.resize(u.col16.size());
    u.col16 = {};
    u.base = {};
  }
  parts.first_ranges = std::move(first_ranges_);  // storage: rewritten before it is taken back
  parts.lines_absent.assign(parts.blocks.size(), 0);
  if (p_.line_smoother.value_or(false))
    for (std::size_t k = 0; k < parts.blocks.size(); ++k)
      parts.lines_absent[k] = !parts.blocks[k].has_lines();
  return parts;
}

void KCycle::reset_counts() { counts_.assign(counts_.size(), LevelCount{}); }

double KCycle::restricted_bytes(int k) const { return upper_[k].bytes(); }

double KCycle::first_sweep_bytes(int k) const {
  if (first_ranges_[k].empty()) return 0;
  const Level& l = h_.level(k);
  const double vb = l.val32.empty() ? sizeof(double) : sizeof(float);
  return static_cast<double>(first_range_entries_[k]) * (vb + sizeof(index_t)) +
         static_cast<double>(l.a.rows) * (sizeof(offset_t) + 2 * sizeof(std::uint32_t));
}

double KCycle::memory_bytes(int k) const {
  return restricted_bytes(k) +
         static_cast<double>(first_ranges_[k].size() * sizeof(std::uint32_t));
}

void KCycle::apply(std::span<const double> r, std::span<double> z) {
  if (r.size() != static_cast<std::size_t>(h_.level(0).a.rows) || z.size() != r.size())
    throw Error("K-cycle: vector size does not match the matrix");
  cycle(0, r, z);
}

namespace {
// y = b - A x (Residual) or y = A x, reading A's values as V.
template <bool Residual, class V>
void product(const CsrView& a, const V* val, const double* b, std::span<const double> x,
             std::span<double> y) {
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const double* xp = x.data();
#pragma omp parallel for schedule(static) if (a.rows > detail::kParallelRows)
  for (index_t i = 0; i < a.rows; ++i) {
    double s = 0.0;
    for (offset_t k = rp[i]; k < rp[i + 1]; ++k) s += static_cast<double>(val[k]) * xp[col[k]];
    y[i] = Residual ? b[i] - s : s;
  }
}
}  // namespace

void KCycle::smooth(int k, bool forward, std::span<const double> b, std::span<double> x,
                    bool from_zero) {
  const Level& l = h_.level(k);
  counts_[k].vector_bytes += 32.0 * static_cast<double>(x.size());  // b, 1/a_ii, x in and out
  if (from_zero && fused_ && first_sweep_ranges_on_ && !first_ranges_[k].empty()) {
    ++counts_[k].first_sweep_passes;
    gauss_seidel_forward_from_zero(l.a.view(), l.val32, l.inv_diag, b, x, blocks_[k],
                                   first_ranges_[k]);
    return;
  }
  ++counts_[k].matrix_passes;
  if (l.val32.empty()) {
    if (forward)
      gauss_seidel_forward(l.a.view(), l.inv_diag, b, x, blocks_[k]);
    else
      gauss_seidel_backward(l.a.view(), l.inv_diag, b, x, blocks_[k]);
  } else if (forward) {
    gauss_seidel_forward(l.a.view(), l.val32, l.inv_diag, b, x, blocks_[k]);
  } else {
    gauss_seidel_backward(l.a.view(), l.val32, l.inv_diag, b, x, blocks_[k]);
  }
}

void KCycle::level_residual(int k, std::span<const double> b, std::span<const double> x,
                            std::span<double> r) const {
  const Level& l = h_.level(k);
  if (l.val32.empty())
    residual(l.a.view(), b, x, r);
  else
    product<true>(l.a.view(), l.val32.data(), b.data(), x, r);
}

void KCycle::level_spmv(int k, std::span<const double> x, std::span<double> y) const {
  const Level& l = h_.level(k);
  if (l.val32.empty())
    spmv(l.a.view(), x, y);
  else
    product<false>(l.a.view(), l.val32.data(), nullptr, x, y);
}

// One application of the preconditioner at level k: x = B_k r, from a zero initial guess.
void KCycle::cycle(int k, std::span<const double> r, std::span<double> x) {
  Work& w = work_[k];
  const int last = h_.num_levels() - 1;
  ++counts_[k].visits;
  if (k == last && h_.has_coarse_solver()) {
    if (!constant_kernel_) {
      h_.coarse_solver().apply(r, x);
      return;
    }
    // A symmetric coarsest matrix whose rows sum to zero (pure Neumann) is singular with the
    // constants as kernel, and its factorisation amplifies the rounding-level constant part of
    // r into an arbitrary constant of x (measured: 10-100x the rest of the correction, and the
    // solve's convergence then hangs on rounding luck). Solve in the complement of the kernel.
    auto& rr = coarse_rhs_;
    double mean = 0;
    for (double v : r) mean += v;
    mean /= static_cast<double>(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) rr[i] = r[i] - mean;
    h_.coarse_solver().apply(rr, x);
    mean = 0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(x.size());
    for (double& v : x) v -= mean;
    return;
  }
  fill(x, 0.0);
  counts_[k].vector_bytes += 8.0 * static_cast<double>(x.size());
  if (k == last) {  // a single level that could not be coarsened: symmetric Gauss-Seidel
    smooth(k, true, r, x, true);
    smooth(k, false, r, x);
    return;
  }
  for (int s = 0; s < p_.pre_smooth; ++s) smooth(k, true, r, x, s == 0);
  restrict_residual(k, r, x);
  const Correction e = coarse_correction(k, w.rc, w.ec);
  prolongate(k, e, x);
  for (int s = 0; s < p_.post_smooth; ++s) smooth(k, false, r, x);
}

// rc = P^T (r - A x).
void KCycle::restrict_residual(int k, std::span<const double> r, std::span<const double> x) {
  const Level& l = h_.level(k);
  Work& w = work_[k];
  LevelCount& cnt = counts_[k];
  const double n = static_cast<double>(x.size()), nc = static_cast<double>(w.rc.size());
  if (fused_ && !upper_[k].row_ptr.empty()) {  // x is one forward sweep from zero
    restrict_after_forward_sweep(upper_[k], x, w.rc);
    ++cnt.restricted_passes;
    cnt.vector_bytes += 8.0 * n + 8.0 * nc;  // x, rc
    return;
  }
  // The residual is formed in row order first: summing it aggregate by aggregate straight from
  // A (no stored residual) measured 2x slower, as the rows of an aggregate are not contiguous.
  if (w.r.size() != x.size()) w.r = detail::HugeBuffer<double>(x.size());
  level_residual(k, r, x, w.r);
  ++cnt.matrix_passes;
  cnt.vector_bytes += 24.0 * n;  // b, x, r
  const index_t ncoarse = l.to_coarse.count;
  const index_t* mp = l.members_ptr.data();
  const index_t* mem = l.members.data();
#pragma omp parallel for schedule(static) if (ncoarse > detail::kParallelRows)
  for (index_t c = 0; c < ncoarse; ++c) {
    double s = 0;
    for (index_t m = mp[c]; m < mp[c + 1]; ++m) s += w.r[mem[m]];
    w.rc[c] = s;
  }
  cnt.vector_bytes += 12.0 * n + 12.0 * nc;  // r and members; rc and members_ptr
}

// x += P e, e = c1 v + c2 d.
void KCycle::prolongate(int k, const Correction& e, std::span<double> x) {
  const Level& l = h_.level(k);
  Work& w = work_[k];
  LevelCount& cnt = counts_[k];
  const double n = static_cast<double>(x.size()), nc = static_cast<double>(w.ec.size());
  if (fused_) {
    prolongate_add(l.to_coarse.aggregate, e.c1, e.v, e.c2, e.d, x);
    cnt.vector_bytes += 20.0 * n + (e.d.empty() ? 8.0 : 16.0) * nc;  // aggregate, x; v (, d)
    return;
  }
  // Form the correction as a coarse vector, then add it.
  if (e.v.data() != w.ec.data()) {
    if (!e.d.empty()) {
      for (std::size_t i = 0; i < w.ec.size(); ++i) w.ec[i] = e.c1 * e.v[i] + e.c2 * e.d[i];
      cnt.vector_bytes += 24.0 * nc;
    } else if (e.c1 == 1.0) {
      copy(e.v, w.ec);
      cnt.vector_bytes += 16.0 * nc;
    } else {
      for (std::size_t i = 0; i < w.ec.size(); ++i) w.ec[i] = e.c1 * e.v[i];
      cnt.vector_bytes += 16.0 * nc;
    }
  }
  // Prolongate: piecewise constant.
  const index_t* agg = l.to_coarse.aggregate.data();
  const double* ec = w.ec.data();
  const index_t rows = l.a.rows;
#pragma omp parallel for schedule(static) if (rows > detail::kParallelRows)
  for (index_t i = 0; i < rows; ++i)
    if (agg[i] >= 0) x[i] += ec[agg[i]];
  cnt.vector_bytes += 20.0 * n + 8.0 * nc;  // aggregate, x; ec
}

// ec ~ A_{k+1}^{-1} rc: one application of the next level's cycle, accelerated by a second one
// through a two-step FCG or GCR minimisation when the first leaves ||r_1|| > t ||rc||
// (Notay & Vassilevski 2008, Algorithm 2.1). Returned as the combination c1 v + c2 d, which
// the prolongation adds; ec is the plain correction's storage.
KCycle::Correction KCycle::coarse_correction(int k, std::span<const double> rc,
                                             std::span<double> ec) {
  const int c = k + 1;
  Work& w = work_[k];
  if (!inner_iterations_[k]) {
    cycle(c, rc, ec);
    return {1.0, ec, 0.0, {}};
  }
  if (p_.fixed_coefficients && !training_) return fixed_correction(k, rc);
  const Level& lc = h_.level(c);
  LevelCount& cnt = counts_[c];
  const double nc = static_cast<double>(rc.size());
  cycle(c, rc, w.v);
  // First step: ec = a1 v with a1 from the A-norm (FCG) or residual-norm (GCR) minimisation.
  const std::span<const double> t1 = use_fcg_ ? std::span<const double>(w.v) : w.w;
  double d1[3];  // ||rc||^2, t1 . w, t1 . rc
  ++cnt.matrix_passes;
  if (fused_) {  // w = A v and the inner products in one pass
    spmv_dots(lc.a.view(), lc.val32, w.v, w.w, {{rc, rc}, {t1, w.w}, {t1, rc}}, d1);
    cnt.vector_bytes += 24.0 * nc;  // v, w, rc
  } else {
    level_spmv(c, w.v, w.w);
    dots({{rc, rc}, {t1, w.w}, {t1, rc}}, d1);
    cnt.vector_bytes += 16.0 * nc + (use_fcg_ ? 24.0 : 16.0) * nc;
  }
  const double rc_norm = std::sqrt(d1[0]), denom1 = d1[1];
  if (!(denom1 > 0) || !std::isfinite(denom1))  // degenerate: plain
    return record(k, {1.0, w.v, 0.0, {}}, 1.0, 1);
  const double a1 = d1[2] / denom1;
  std::span<double> r1 = w.q;  // r1 = rc - a1 w, until q = A d overwrites it
  double r1_norm;
  if (fused_) {
    r1_norm = std::sqrt(xpay_norm2(rc, -a1, w.w, r1));
    cnt.vector_bytes += 24.0 * nc;
  } else {
    for (std::size_t i = 0; i < r1.size(); ++i) r1[i] = rc[i] - a1 * w.w[i];
    r1_norm = norm2(r1);
    cnt.vector_bytes += 32.0 * nc;
  }
  if (r1_norm <= p_.kcycle_threshold * rc_norm) return record(k, {a1, w.v, 0.0, {}}, a1, 1);
  // Second step: d = B r1; ec = c1 v + c2 d with the residual rc - A ec orthogonal to
  // {v, d} (Galerkin: FCG for a symmetric A) or to {A v, A d} (minimal residual: GCR).
  cycle(c, r1, w.d);
  const std::span<const double> tv = use_fcg_ ? std::span<const double>(w.v) : w.w;
  const std::span<const double> td = use_fcg_ ? std::span<const double>(w.d) : w.q;
  double g[6];
  ++cnt.matrix_passes;
  if (fused_) {  // q = A d (r1 is no longer needed) and the inner products in one pass
    spmv_dots(lc.a.view(), lc.val32, w.d, w.q,
              {{tv, w.w}, {tv, w.q}, {td, w.w}, {td, w.q}, {tv, rc}, {td, rc}}, g);
    cnt.vector_bytes += 16.0 * nc + (use_fcg_ ? 24.0 : 16.0) * nc;
  } else {
    level_spmv(c, w.d, w.q);
    dots({{tv, w.w}, {tv, w.q}, {td, w.w}, {td, w.q}, {tv, rc}, {td, rc}}, g);
    cnt.vector_bytes += 16.0 * nc + (use_fcg_ ? 40.0 : 24.0) * nc;
  }
  const double g11 = g[0], g12 = g[1], g21 = g[2], g22 = g[3], f1 = g[4], f2 = g[5];
  const double det = g11 * g22 - g12 * g21;
  if (!(std::abs(det) > 1e-14 * std::abs(g11 * g22)) || !std::isfinite(det))
    return record(k, {a1, w.v, 0.0, {}}, a1, 1);
  const double c1 = (f1 * g22 - g12 * f2) / det, c2 = (g11 * f2 - g21 * f1) / det;
  return record(k, {c1, w.v, c2, w.d}, a1, 2);
}

}  // namespace pamg

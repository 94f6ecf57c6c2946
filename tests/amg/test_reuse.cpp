// Reuse between time steps: Hierarchy::remap carries the aggregates over to a matrix whose rows
// were renumbered, added and removed (a free surface that moves), and the PA-AMG backend's
// update() decides between that and a full setup (pamg::ReuseParams).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/backend.hpp"
#include "pamg/csr.hpp"
#include "pamg/cycle_kernels.hpp"
#include "pamg/direct.hpp"
#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/krylov.hpp"
#include "reuse_fixtures.hpp"

using pamg::index_t;
using namespace pamg::testing;  // reuse_fixtures.hpp: column(), changed_pattern(), the checks

// The remap sums each coarse entry in one pass over the composed aggregates (galerkin_values.cpp)
// where the setup sums pass by pass: the same pattern, the values of a one-pass galerkin() on
// the same aggregates bitwise, a fresh setup's to rounding, and its iterations.
TEST(Reuse, IdentityRemapIsTheFreshSetupToRounding) {
  const Column c = column(70, 70, 0.0);
  pamg::Hierarchy h(c.a.view(), small_coarse());
  ASSERT_GE(h.num_levels(), 3);
  std::vector<index_t> identity(c.a.rows);
  std::iota(identity.begin(), identity.end(), 0);
  pamg::CsrMatrix scaled = c.a;
  for (double& v : scaled.val) v *= 1.7;
  ASSERT_TRUE(h.remap(scaled.view(), identity));
  pamg::Hierarchy fresh(scaled.view(), small_coarse());
  ASSERT_EQ(h.num_levels(), fresh.num_levels());
  for (int k = 0; k < h.num_levels(); ++k) {
    const pamg::CsrMatrix& a = h.level(k).a;
    EXPECT_EQ(a.row_ptr, fresh.level(k).a.row_ptr) << "level " << k;
    EXPECT_EQ(a.col, fresh.level(k).a.col) << "level " << k;
    ASSERT_EQ(a.val.size(), fresh.level(k).a.val.size());
    double worst = 0.0;
    for (index_t i = 0; i < a.rows; ++i)
      for (pamg::offset_t q = a.row_ptr[i]; q < a.row_ptr[i + 1]; ++q)
        worst = std::max(worst, std::abs(a.val[q] - fresh.level(k).a.val[q]) /
                                    (1.0 / h.level(k).inv_diag[i]));
    EXPECT_LE(worst, 1e-14) << "level " << k;
  }
  expect_one_pass_galerkin(h);
  EXPECT_EQ(kcycle_iterations(h), kcycle_iterations(fresh));
}

// A coupling between the first and the last row (far apart: their aggregates were not coupled)
// gives the coarse levels an entry their kept pattern lacks, and taking it away again leaves one
// without a term: both times the rows concerned are rebuilt (galerkin_patch.hpp), and the
// values are galerkin()'s.
TEST(Reuse, RemapBuildsTheCoarsePatternAnewWhereItChanged) {
  const Column c = column(70, 70, 0.0);
  pamg::Hierarchy h(c.a.view(), small_coarse());
  std::vector<index_t> identity(c.a.rows);
  std::iota(identity.begin(), identity.end(), 0);
  ASSERT_TRUE(h.remap(c.a.view(), identity));
  expect_one_pass_galerkin(h);
  EXPECT_EQ(phases(h, "galerkin"), 0) << "an unchanged matrix keeps every coarse pattern";
  const index_t n = c.a.rows;
  pamg::CsrMatrix linked;
  linked.rows = linked.cols = n;
  linked.row_ptr.assign(1, 0);
  for (index_t i = 0; i < n; ++i) {
    std::vector<std::pair<index_t, double>> e;
    for (pamg::offset_t q = c.a.row_ptr[i]; q < c.a.row_ptr[i + 1]; ++q)
      e.emplace_back(c.a.col[q], c.a.val[q] + (c.a.col[q] == i && (i == 0 || i == n - 1) ? 0.5 : 0.0));
    if (i == 0) e.emplace_back(n - 1, -0.5);
    if (i == n - 1) e.insert(e.begin(), {0, -0.5});
    for (auto [j, v] : e) {
      linked.col.push_back(j);
      linked.val.push_back(v);
    }
    linked.row_ptr.push_back(static_cast<pamg::offset_t>(linked.col.size()));
  }
  pamg::validate(linked.view());
  ASSERT_TRUE(h.remap(linked.view(), identity));
  expect_one_pass_galerkin(h);
  EXPECT_GE(phases(h, "galerkin_patch"), 1);
  EXPECT_EQ(phases(h, "galerkin"), 0) << "the changed rows are rebuilt, not the level";
  ASSERT_TRUE(h.remap(c.a.view(), identity));
  expect_one_pass_galerkin(h);
  EXPECT_GE(phases(h, "galerkin_patch"), 1);
  EXPECT_EQ(phases(h, "galerkin"), 0);
  pamg::Hierarchy fresh(c.a.view(), small_coarse());
  EXPECT_EQ(kcycle_iterations(h), kcycle_iterations(fresh));
}

TEST(Reuse, BackendUpdateOnAnUnchangedMatrixSolvesAsAFreshSetup) {
  const Column c = column(70, 70, 0.0);
  pamg::Params p;
  p.reuse.enabled = true;
  auto reuse = pamg::make_backend("pa-amg", p);
  auto fresh = pamg::make_backend("pa-amg", p);
  reuse->setup(c.a.view());
  std::vector<double> b(c.a.rows, 1.0), x1(c.a.rows, 0.0), x2(c.a.rows, 0.0);
  const pamg::SolveReport first = reuse->solve(b, x1);
  EXPECT_FALSE(first.setup_reused);
  std::vector<index_t> identity(c.a.rows);
  std::iota(identity.begin(), identity.end(), 0);
  reuse->update(c.a.view(), identity);
  std::fill(x1.begin(), x1.end(), 0.0);
  const pamg::SolveReport again = reuse->solve(b, x1);
  fresh->setup(c.a.view());
  const pamg::SolveReport ref = fresh->solve(b, x2);
  EXPECT_TRUE(again.setup_reused);
  EXPECT_EQ(again.iterations, ref.iterations);
  EXPECT_EQ(x1, x2);
}

TEST(Reuse, RemapKeepsTheAggregatesOfKeptRowsAndPlacesNewOnes) {
  const Column c0 = column(80, 80, 0.0);
  const Column c1 = column(80, 80, 0.3, true);  // the surface moved, the rows renumbered
  const std::vector<index_t> map = row_map(c0, c1);
  const long long kept = std::count_if(map.begin(), map.end(), [](index_t o) { return o >= 0; });
  ASSERT_LT(kept, c1.a.rows);  // rows were added...
  ASSERT_LT(kept, c0.a.rows);  // ...and removed
  pamg::Hierarchy h(c0.a.view(), small_coarse());
  const std::vector<index_t> before = h.level(0).to_coarse.aggregate;
  ASSERT_TRUE(h.remap(c1.a.view(), map));
  expect_one_pass_galerkin(h);
  const std::vector<index_t>& after = h.level(0).to_coarse.aggregate;
  ASSERT_EQ(after.size(), static_cast<std::size_t>(c1.a.rows));
  // Two kept rows share a new aggregate exactly when they shared an old one.
  std::map<index_t, index_t> old_to_new;
  for (index_t r = 0; r < c1.a.rows; ++r) {
    if (map[r] < 0) continue;
    const auto [it, inserted] = old_to_new.emplace(before[map[r]], after[r]);
    EXPECT_EQ(it->second, after[r]) << "row " << r << " left the aggregate of its old row";
  }
  std::map<index_t, index_t> new_to_old;
  for (const auto& [o, n] : old_to_new) EXPECT_TRUE(new_to_old.emplace(n, o).second);
  // Every row is in an aggregate (none of these rows is strongly diagonally dominant), and
  // every aggregate has a member.
  std::vector<int> members(h.level(0).to_coarse.count, 0);
  for (index_t g : after) {
    ASSERT_GE(g, 0);
    ++members[g];
  }
  EXPECT_EQ(std::count(members.begin(), members.end(), 0), 0);
  EXPECT_EQ(h.level(1).a.rows, h.level(0).to_coarse.count);
  // The carried hierarchy solves about as well as a fresh one: within 1.5 times its
  // iterations (the default ReuseParams::rebuild_ratio).
  pamg::Hierarchy fresh(c1.a.view(), small_coarse());
  EXPECT_LE(kcycle_iterations(h), 1.5 * kcycle_iterations(fresh));
}

TEST(Reuse, BadRowMapsAreRejectedAndLeaveTheHierarchyUsable) {
  const Column c0 = column(40, 40, 0.0);
  const Column c1 = column(40, 40, 0.5);
  pamg::Hierarchy h(c0.a.view(), small_coarse());
  const int iterations = kcycle_iterations(h);
  std::vector<index_t> map = row_map(c0, c1);
  auto message = [&](const std::vector<index_t>& m) {
    try {
      (void)h.remap(c1.a.view(), m);
    } catch (const pamg::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::vector<index_t> shorter(map.begin(), map.end() - 1);
  EXPECT_NE(message(shorter).find("entries"), std::string::npos) << message(shorter);
  std::vector<index_t> outside = map;
  outside[3] = c0.a.rows;
  EXPECT_NE(message(outside).find("old_row[3]"), std::string::npos) << message(outside);
  outside[3] = -2;
  EXPECT_NE(message(outside).find("old_row[3]"), std::string::npos) << message(outside);
  std::vector<index_t> twice = map;
  twice[5] = twice[4] = 7;
  EXPECT_NE(message(twice).find("both continue old row 7"), std::string::npos) << message(twice);
  EXPECT_EQ(h.level(0).a.rows, c0.a.rows);
  EXPECT_EQ(kcycle_iterations(h), iterations);
  // Through the backend the same errors, and the parameters are checked at creation.
  pamg::Params p;
  p.reuse.enabled = true;
  auto backend = pamg::make_backend("pa-amg", p);
  backend->setup(c0.a.view());
  EXPECT_THROW(backend->update(c1.a.view(), twice), pamg::Error);
  p.reuse.rebuild_ratio = 0.5;
  EXPECT_THROW((void)pamg::make_backend("pa-amg", p), pamg::Error);
}

TEST(Reuse, SlowSolvesAndLargeChangesBringAFullSetup) {
  // Aggregates of a problem strongly coupled in x, carried to one strongly coupled in y: the
  // pairs lie across the strong direction and the solve slows down past 1.5 times.
  const pamg::CsrMatrix ax = pamg::gallery::poisson2d(100, 100, 1e-2);
  pamg::CsrMatrix ay = ax;
  // Transpose the grid's roles: the same pattern with the x and y couplings swapped.
  for (index_t i = 0; i < ay.rows; ++i)
    for (pamg::offset_t k = ay.row_ptr[i]; k < ay.row_ptr[i + 1]; ++k) {
      const index_t d = std::abs(ay.col[k] - i);
      if (d == 1) ay.val[k] = -1e-2;
      if (d == 100) ay.val[k] = -1.0;
    }
  pamg::Params p;
  p.reuse.enabled = true;
  // BiCGSTAB on plain pairs, the case's method: under `auto` (the default since session 11) FCG
  // with the line smoother solves on the carried aggregates fast (11 iterations, 14 on ax).
  p.krylov.method = pamg::KrylovMethod::bicgstab;
  auto backend = pamg::make_backend("pa-amg", p);
  std::vector<double> b(ax.rows, 1.0), x(ax.rows, 0.0);
  std::vector<index_t> identity(ax.rows);
  std::iota(identity.begin(), identity.end(), 0);
  backend->setup(ax.view());
  const int base = backend->solve(b, x).iterations;
  backend->update(ay.view(), identity);
  std::fill(x.begin(), x.end(), 0.0);
  const pamg::SolveReport slow = backend->solve(b, x);
  ASSERT_TRUE(slow.setup_reused);
  ASSERT_GT(slow.iterations, 1.5 * base) << "the case does not slow the solve down";
  backend->update(ay.view(), identity);  // the bound was passed: a full setup
  std::fill(x.begin(), x.end(), 0.0);
  const pamg::SolveReport rebuilt = backend->solve(b, x);
  EXPECT_FALSE(rebuilt.setup_reused);
  EXPECT_LT(rebuilt.iterations, slow.iterations);

  // More than max_changed_rows of the rows new: a full setup although the solve was fast.
  const Column c0 = column(60, 60, 0.0);
  const Column c1 = column(60, 60, 3.0);
  const std::vector<index_t> map = row_map(c0, c1);
  const long long added = std::count(map.begin(), map.end(), -1);
  p.reuse.max_changed_rows = 0.5 * static_cast<double>(added) / static_cast<double>(c0.a.rows);
  auto strict = pamg::make_backend("pa-amg", p);
  strict->setup(c0.a.view());
  std::vector<double> b0(c0.a.rows, 1.0), x0(c0.a.rows, 0.0);
  (void)strict->solve(b0, x0);
  strict->update(c1.a.view(), map);
  std::vector<double> b1(c1.a.rows, 1.0), x1(c1.a.rows, 0.0);
  EXPECT_FALSE(strict->solve(b1, x1).setup_reused);
  // Reuse off (the default): update is a full setup.
  auto plain = pamg::make_backend("pa-amg");
  plain->setup(c0.a.view());
  plain->update(c1.a.view(), map);
  EXPECT_FALSE(plain->solve(b1, x1).setup_reused);
}

TEST(Reuse, KeptCoarseFactorisationStaysWhileTheCoarsestRowsDo) {
  const Column c = column(70, 70, 0.0);
  pamg::Hierarchy h(c.a.view(), small_coarse());
  ASSERT_GE(h.num_levels(), 2);
  const pamg::DirectSolver* before = &h.coarse_solver();
  std::vector<index_t> identity(c.a.rows);
  std::iota(identity.begin(), identity.end(), 0);
  pamg::CsrMatrix scaled = c.a;
  for (double& v : scaled.val) v *= 1.1;
  ASSERT_TRUE(h.remap(scaled.view(), identity, true));
  EXPECT_EQ(&h.coarse_solver(), before) << "the coarsest rows did not change: kept";
  const int kept = kcycle_iterations(h);  // an inexact coarse solve, still converging
  pamg::Hierarchy fresh(scaled.view(), small_coarse());
  EXPECT_LE(kept, 1.5 * kcycle_iterations(fresh));
  ASSERT_TRUE(h.remap(scaled.view(), identity, false));
  EXPECT_NE(&h.coarse_solver(), before) << "not asked to keep: factorised again";
  // Half the rows removed reach the coarsest level: it is factorised again.
  const Column moved = column(70, 35, 0.0);  // the upper part of the column gone
  before = &h.coarse_solver();
  const index_t coarsest = h.level(h.num_levels() - 1).a.rows;
  ASSERT_TRUE(h.remap(moved.a.view(), row_map(c, moved), true));
  ASSERT_NE(h.level(h.num_levels() - 1).a.rows, coarsest) << "the case should change them";
  EXPECT_NE(&h.coarse_solver(), before);
  EXPECT_LE(kcycle_iterations(h), 1.5 * kcycle_iterations(fresh) + 2);
}

// Above the parallel threshold (a coarse level of more than 50 000 rows) the values pass runs
// on several threads: at 1 and 2 threads the remapped levels are galerkin()'s bitwise, and the
// fine level's restricted upper part restricted_upper()'s.
TEST(Reuse, ValuesPassIsTheSameAtOneAndTwoThreads) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(480, 480, 0.3, 11);
  pamg::CsrMatrix scaled = a;
  for (std::size_t q = 0; q < scaled.val.size(); ++q) scaled.val[q] *= 1.0 + 1e-3 * (q % 7);
  std::vector<index_t> identity(a.rows);
  std::iota(identity.begin(), identity.end(), 0);
  const int saved = omp_get_max_threads();
  std::vector<pamg::CsrMatrix> coarse[2];
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    pamg::Hierarchy h(a.view(), pamg::HierarchyParams{});
    ASSERT_GT(h.level(1).a.rows, 50000);
    // With the K-cycle's parts: the fine level's restricted upper part is written by both
    // threads, each its aggregates, and is restricted_upper()'s.
    pamg::KCycle cycle(h, {});
    pamg::KCycleParts parts = cycle.release_parts();
    ASSERT_TRUE(h.remap(scaled.view(), identity, false, &parts));
    EXPECT_EQ(phases(h, "galerkin"), 0);
    expect_one_pass_galerkin(h);
    ASSERT_TRUE(parts.upper_built[0]) << t << " threads";
    const pamg::Level& l = h.level(0);
    const pamg::RestrictedUpper fresh =
        pamg::restricted_upper(l.a.view(), l.val32, parts.blocks[0], l.members_ptr, l.members);
    EXPECT_EQ(parts.upper[0].row_ptr, fresh.row_ptr) << t << " threads";
    EXPECT_EQ(parts.upper[0].col, fresh.col) << t << " threads";
    EXPECT_EQ(parts.upper[0].val32, fresh.val32) << t << " threads";
    for (int k = 1; k < h.num_levels(); ++k) coarse[t - 1].push_back(h.level(k).a);
  }
  omp_set_num_threads(saved);
  ASSERT_EQ(coarse[0].size(), coarse[1].size());
  for (std::size_t k = 0; k < coarse[0].size(); ++k) {
    EXPECT_EQ(coarse[0][k].col, coarse[1][k].col) << "level " << k + 1;
    EXPECT_EQ(coarse[0][k].val, coarse[1][k].val) << "level " << k + 1;
  }
}


// The remap's values pass builds each level's restricted upper part for the next K-cycle
// (KCycleParts) on the last cycle's colouring: on a fine pattern that changed it is the part
// restricted_upper() builds from the remapped level, and where a new coupling joins two blocks
// of one colour the colouring is given up and the cycle colours and builds anew.
TEST(Reuse, FusedRestrictedUpperIsTheFreshOneOnAChangedPattern) {
  const Column c = column(70, 70, 0.0);
  pamg::CycleParams cp;
  cp.smoother_block_rows = 256;  // 13 blocks: entries that cross blocks, two colours
  pamg::Hierarchy h(c.a.view(), small_coarse());
  ASSERT_GE(h.num_levels(), 3);
  pamg::KCycle first(h, cp);
  pamg::KCycleParts parts = first.release_parts();
  std::vector<index_t> identity(c.a.rows);
  std::iota(identity.begin(), identity.end(), 0);
  const pamg::CsrMatrix m = changed_pattern(c.a);
  ASSERT_NE(m.col, c.a.col);
  ASSERT_TRUE(h.remap(m.view(), identity, false, &parts));
  const pamg::SmootherBlocks fresh_blocks = pamg::color_blocks(h.level(0).a.view(), 256);
  int built = 0;
  for (int k = 0; k + 1 < h.num_levels(); ++k) {
    const pamg::Level& l = h.level(k);
    ASSERT_GT(parts.upper_built.size(), static_cast<std::size_t>(k));
    if (!parts.upper_built[k]) continue;
    ++built;
    const pamg::RestrictedUpper fresh =
        pamg::restricted_upper(l.a.view(), l.val32, parts.blocks[k], l.members_ptr, l.members);
    const pamg::RestrictedUpper& fused = parts.upper[k];
    EXPECT_EQ(fused.rows, fresh.rows) << "level " << k;
    EXPECT_EQ(fused.cols, fresh.cols) << "level " << k;
    EXPECT_EQ(fused.row_ptr, fresh.row_ptr) << "level " << k;
    EXPECT_EQ(fused.col, fresh.col) << "level " << k;
    EXPECT_EQ(fused.val32, fresh.val32) << "level " << k;
    EXPECT_EQ(fused.val, fresh.val) << "level " << k;
  }
  ASSERT_TRUE(parts.upper_built[0]);  // the fine level's, whose pattern changed
  EXPECT_GE(built, 2);
  // Kept here, the colouring is the one a new cycle finds; so the cycle built on the parts is
  // the fresh cycle, iteration for iteration.
  EXPECT_EQ(parts.blocks[0].blocks, fresh_blocks.blocks);
  EXPECT_EQ(parts.blocks[0].color_ptr, fresh_blocks.color_ptr);
  const pamg::CsrView a = h.level(0).a.view();
  auto iterations = [&](pamg::KCycle& cycle) {
    std::vector<double> b(a.rows, 1.0), x(a.rows, 0.0);
    pamg::SolveReport rep;
    pamg::krylov_solve(a, cycle, b, x, {}, rep, 0);
    EXPECT_TRUE(rep.converged);
    return rep.iterations;
  };
  pamg::KCycle from_parts(h, cp, std::move(parts));
  pamg::KCycle fresh_cycle(h, cp);
  EXPECT_EQ(iterations(from_parts), iterations(fresh_cycle));

  // A coupling from block 0 to block 2 (both colour 0 in the chain of blocks): the colouring no
  // longer separates them, and the pass says so.
  pamg::KCycleParts again = from_parts.release_parts();
  ASSERT_EQ(again.blocks[0].color_ptr.size(), 3u);
  pamg::CsrMatrix far = m;
  {
    std::vector<std::map<index_t, double>> rows(far.rows);
    for (index_t i = 0; i < far.rows; ++i)
      for (pamg::offset_t q = far.row_ptr[i]; q < far.row_ptr[i + 1]; ++q)
        rows[i][far.col[q]] = far.val[q];
    rows[0][600] = rows[600][0] = -0.25;
    rows[0][0] += 0.25, rows[600][600] += 0.25;
    far.col.clear(), far.val.clear(), far.row_ptr.assign(1, 0);
    for (const auto& r : rows) {
      for (auto [j, v] : r) far.col.push_back(j), far.val.push_back(v);
      far.row_ptr.push_back(static_cast<pamg::offset_t>(far.col.size()));
    }
  }
  ASSERT_TRUE(h.remap(far.view(), identity, false, &again));
  EXPECT_FALSE(again.upper_built[0]);
  EXPECT_EQ(again.blocks[0].block_rows, 0);  // to be coloured anew
  pamg::KCycle recoloured(h, cp, std::move(again));
  pamg::KCycle fresh_far(h, cp);
  EXPECT_EQ(iterations(recoloured), iterations(fresh_far));
}

// Memory reuse (issue 12, docs/solver.md "Memory reuse"): the Krylov workspace kept between
// solves and its uninitialised work vectors. Reuse must not change a single bit of a solve:
// every test compares against a solve with fresh memory.
#include <gtest/gtest.h>

#include <vector>

#include "pamg/gallery.hpp"
#include "pamg/huge_vector.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/krylov.hpp"
#include "pamg/solver.hpp"

namespace {

// Every method, with one workspace across solves (dirty vectors from the method before), gives
// bitwise the solve of a fresh workspace, from a zero and from a non-zero initial guess.
TEST(MemoryReuse, WorkspaceSolvesAreBitwiseFreshSolves) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(60, 60);
  pamg::Hierarchy h(a.view(), pamg::HierarchyParams{});
  pamg::KCycle cycle(h, pamg::CycleParams{});
  std::vector<double> b(a.rows);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = 1.0 + 0.001 * static_cast<double>(i % 7);
  pamg::KrylovWorkspace ws;
  for (int round = 0; round < 2; ++round) {
    for (auto m : {pamg::KrylovMethod::bicgstab, pamg::KrylovMethod::cg, pamg::KrylovMethod::fcg,
                   pamg::KrylovMethod::gcr}) {
      for (double guess : {0.0, 0.25}) {
        pamg::KrylovParams p;
        p.method = m;
        std::vector<double> x_fresh(a.rows, guess), x_reused(a.rows, guess);
        pamg::SolveReport fresh, reused;
        pamg::krylov_solve(a.view(), cycle, b, x_fresh, p, fresh);
        pamg::krylov_solve(a.view(), cycle, b, x_reused, p, reused, 0, ws);
        EXPECT_EQ(fresh.iterations, reused.iterations) << pamg::to_string(m);
        EXPECT_EQ(fresh.residual_history, reused.residual_history) << pamg::to_string(m);
        EXPECT_EQ(x_fresh, x_reused) << pamg::to_string(m) << " guess " << guess;
        EXPECT_TRUE(reused.converged) << reused.summary();
      }
    }
  }
  EXPECT_GE(ws.bytes(), 7 * a.rows * sizeof(double));  // BiCGSTAB's 7 vectors at least
}

// A failed solve hands back the initial guess, with or without its saved copy (a zero guess is
// not copied): a divergent case built on an indefinite matrix for CG.
TEST(MemoryReuse, FailedSolveRestoresTheGuess) {
  pamg::CsrMatrix a = pamg::gallery::poisson2d(20, 20);
  for (pamg::index_t i = 0; i < a.rows; ++i)
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      if (a.col[k] == i && i % 2 == 0) a.val[k] = -a.val[k];  // indefinite
  std::vector<double> b(a.rows, 1.0);
  pamg::IdentityPreconditioner id;
  pamg::KrylovWorkspace ws;
  for (double guess : {0.0, 0.5}) {
    pamg::KrylovParams p;
    p.method = pamg::KrylovMethod::cg;
    p.max_iterations = 3;
    std::vector<double> x(a.rows, guess), x2(a.rows, guess);
    pamg::SolveReport r, r2;
    pamg::krylov_solve(a.view(), id, b, x, p, r);
    pamg::krylov_solve(a.view(), id, b, x2, p, r2, 0, ws);
    EXPECT_FALSE(r2.converged);
    EXPECT_EQ(r.reason, r2.reason);
    EXPECT_EQ(r.relative_residual, r2.relative_residual);
    EXPECT_EQ(x, x2);
  }
}

// pamg::Solver keeps its workspace: a second solve with the same solver is bitwise the first.
TEST(MemoryReuse, SolverRepeatsItsSolveBitwise) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(80, 80);
  pamg::Solver s(a.view());
  std::vector<double> b(a.rows, 1.0), x1(a.rows, 0.0), x2(a.rows, 0.0);
  const pamg::SolveReport r1 = s.solve(b, x1);
  const pamg::SolveReport r2 = s.solve(b, x2);
  EXPECT_TRUE(r1.converged);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ(x1, x2);
  s.refresh(a.view());  // a new cycle on the same workspace
  std::vector<double> x3(a.rows, 0.0);
  const pamg::SolveReport r3 = s.solve(b, x3);
  EXPECT_EQ(r1.iterations, r3.iterations);
  EXPECT_EQ(x1, x3);
}

// Time stepping changes n a little at every step: a workspace keeps its capacity, so a solve of
// a few rows fewer or more (within the headroom) draws no new memory.
TEST(MemoryReuse, WorkspaceKeepsItsCapacityWhenTheSizeChangesALittle) {
  pamg::KrylovWorkspace ws;
  const auto first = ws.vector(0, 1000);
  EXPECT_EQ(first.size(), 1000u);
  const std::size_t bytes = ws.bytes();
  EXPECT_GE(bytes, 1000 * sizeof(double));
  EXPECT_EQ(ws.vector(0, 990).size(), 990u);
  EXPECT_EQ(ws.vector(0, 1010).size(), 1010u);
  EXPECT_EQ(ws.vector(0, 1010).data(), first.data());
  EXPECT_EQ(ws.bytes(), bytes);
  EXPECT_EQ(ws.vector(0, 4000).size(), 4000u);  // past the headroom: a larger buffer
  EXPECT_GE(ws.bytes(), 4000 * sizeof(double));
}

}  // namespace

// HugeVector's growth without a value default-initialises (huge_vector.hpp): no pass that the
// first real write repeats. Growing back into capacity that held 7s leaves the 7s (a
// std::vector's value-initialisation writes 0s, and then this test fails; the standard calls
// the grown values indeterminate, and what is read here is the bytes left in the storage);
// growth with a value, push_back and the sized constructor with a value write what they are given.
TEST(MemoryReuse, HugeVectorGrowsWithoutAFill) {
  const std::size_t n = std::size_t{1} << 20;  // 8 MB of doubles: huge_page_alloc's large path
  pamg::detail::HugeVector<double> v(n, 7.0);
  const double* data = v.data();
  v.clear();
  v.resize(n);
  ASSERT_EQ(v.data(), data);  // the same storage: no reallocation in between
  std::size_t sevens = 0;
  for (double x : v) sevens += x == 7.0 ? 1 : 0;
  EXPECT_EQ(sevens, n);
  v.clear();
  v.resize(n, 0.0);
  for (std::size_t i = 0; i < n; i += 4099) ASSERT_EQ(v[i], 0.0) << i;
  v.push_back(2.5);
  EXPECT_EQ(v.back(), 2.5);
  const pamg::detail::HugeVector<int> w(5, 3);
  EXPECT_EQ(std::vector<int>(w.begin(), w.end()), std::vector<int>(5, 3));
}

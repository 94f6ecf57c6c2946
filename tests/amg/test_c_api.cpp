// The C interface seen from C++: codes, messages and the per-call tolerance. The C compiler's
// view is tested in tests/c_api.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "pamg/gallery.hpp"
#include "pamg/pamg.h"
#include "pamg/solver.hpp"

namespace {

struct Handle {
  pamg_solver* s;
  ~Handle() { pamg_solver_destroy(s); }
};

Handle create(const pamg::CsrMatrix& a) {
  return {pamg_solver_create(a.rows, a.row_ptr.data(), a.col.data(), a.val.data())};
}

TEST(CApi, SolvesAndHonoursTheToleranceOfEachCall) {
  // Above the coarse size, so that there is a real hierarchy and tolerance changes the count.
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(100, 100);
  const Handle h = create(a);
  ASSERT_NE(h.s, nullptr) << pamg_last_error();
  EXPECT_STREQ(pamg_last_error(), "");
  const std::vector<double> b(static_cast<std::size_t>(a.rows), 1.0);

  std::vector<double> x(b.size(), 0.0);
  int loose_it = -1, tight_it = -1;
  double loose_res = -1, tight_res = -1;
  EXPECT_EQ(pamg_solver_solve(h.s, b.data(), x.data(), 1e-3, 100, &loose_it, &loose_res), 0);
  std::fill(x.begin(), x.end(), 0.0);
  EXPECT_EQ(pamg_solver_solve(h.s, b.data(), x.data(), 1e-10, 100, &tight_it, &tight_res), 0);
  EXPECT_LE(loose_res, 1e-3);
  EXPECT_LE(tight_res, 1e-10);
  EXPECT_LT(loose_it, tight_it);
}

TEST(CApi, NotConvergedReturnsOne) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(40, 40);
  const Handle h = create(a);
  const std::vector<double> b(static_cast<std::size_t>(a.rows), 1.0);
  std::vector<double> x(b.size(), 0.0);
  int it = -1;
  EXPECT_EQ(pamg_solver_solve(h.s, b.data(), x.data(), 1e-14, 1, &it, nullptr), 1);
  EXPECT_EQ(it, 1);
}

TEST(CApi, BadArgumentsGiveNegativeCodesAndMessages) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(5, 5);
  EXPECT_EQ(pamg_solver_create(0, a.row_ptr.data(), a.col.data(), a.val.data()), nullptr);
  EXPECT_NE(std::string(pamg_last_error()).find("n = 0"), std::string::npos) << pamg_last_error();
  EXPECT_EQ(pamg_solver_create(int64_t{1} << 33, a.row_ptr.data(), a.col.data(), a.val.data()),
            nullptr);
  EXPECT_NE(std::string(pamg_last_error()).find("32-bit"), std::string::npos);
  EXPECT_EQ(pamg_solver_create(a.rows, nullptr, a.col.data(), a.val.data()), nullptr);
  EXPECT_NE(std::string(pamg_last_error()).find("row_ptr is NULL"), std::string::npos);

  std::vector<int32_t> bad_col = a.col;
  bad_col[3] = a.rows + 7;
  EXPECT_EQ(pamg_solver_create(a.rows, a.row_ptr.data(), bad_col.data(), a.val.data()), nullptr);
  EXPECT_STRNE(pamg_last_error(), "");

  const Handle h = create(a);
  ASSERT_NE(h.s, nullptr);
  std::vector<double> b(static_cast<std::size_t>(a.rows), 1.0), x(b.size(), 0.0);
  EXPECT_LT(pamg_solver_solve(nullptr, b.data(), x.data(), 1e-8, 10, nullptr, nullptr), 0);
  EXPECT_LT(pamg_solver_solve(h.s, nullptr, x.data(), 1e-8, 10, nullptr, nullptr), 0);
  EXPECT_LT(pamg_solver_solve(h.s, b.data(), x.data(), -1.0, 10, nullptr, nullptr), 0);
  EXPECT_LT(pamg_solver_solve(h.s, b.data(), x.data(), 1e-8, -5, nullptr, nullptr), 0);
  b[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_LT(pamg_solver_solve(h.s, b.data(), x.data(), 1e-8, 10, nullptr, nullptr), 0);
  EXPECT_NE(std::string(pamg_last_error()).find("NaN"), std::string::npos);
  pamg_solver_destroy(nullptr);  // a no-op, like free(NULL)
}

// What the C caller gets is pamg::Solver with the library's defaults (`auto`) and, after the
// setter, with the exact quality check: the same iterations and x as the C++ solve.
std::pair<int, std::vector<double>> cpp_solve(const pamg::CsrMatrix& a, const pamg::Params& p,
                                              double tol) {
  pamg::Params q = p;
  q.krylov.tolerance = tol;
  pamg::Solver s(a.view(), q);
  std::vector<double> b(static_cast<std::size_t>(a.rows), 1.0), x(b.size(), 0.0);
  const pamg::SolveReport r = s.solve(b, x);
  EXPECT_TRUE(r.converged) << r.summary();
  return {r.iterations, x};
}

std::pair<int, std::vector<double>> c_solve(pamg_solver* s, std::size_t n, double tol) {
  std::vector<double> b(n, 1.0), x(n, 0.0);
  int it = -1;
  EXPECT_EQ(pamg_solver_solve(s, b.data(), x.data(), tol, 500, &it, nullptr), 0) << pamg_last_error();
  return {it, x};
}

TEST(CApi, DefaultsAndTheExactQualitySetterAreTheCppSolvers) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(90, 90, 1e-3);  // where the check matters
  const std::size_t n = static_cast<std::size_t>(a.rows);
  const double tol = 1e-8;
  const Handle h = create(a);
  ASSERT_NE(h.s, nullptr) << pamg_last_error();
  pamg::Params p;  // the defaults: auto
  const auto by_default = cpp_solve(a, p, tol);
  EXPECT_EQ(c_solve(h.s, n, tol), by_default);

  ASSERT_EQ(pamg_solver_set_exact_quality(h.s, 1, 6.5), 0) << pamg_last_error();
  p.hierarchy.aggregation.kind = pamg::AggregationKind::quality;
  p.hierarchy.aggregation.exact_quality = true;
  p.hierarchy.aggregation.quality_bound = 6.5;
  const auto exact = cpp_solve(a, p, tol);
  EXPECT_NE(exact.second, by_default.second);  // the check changes the aggregates here
  EXPECT_EQ(c_solve(h.s, n, tol), exact);

  // 0 keeps the bound set before; off returns to the defaults' solve.
  ASSERT_EQ(pamg_solver_set_exact_quality(h.s, 1, 0.0), 0) << pamg_last_error();
  EXPECT_EQ(c_solve(h.s, n, tol), exact);
  ASSERT_EQ(pamg_solver_set_exact_quality(h.s, 0, 10.0), 0) << pamg_last_error();
  EXPECT_EQ(c_solve(h.s, n, tol), by_default);

  // Bad arguments: a negative code, a message naming the argument, the solver unchanged.
  EXPECT_EQ(pamg_solver_set_exact_quality(h.s, 2, 0.0), -1);
  EXPECT_NE(std::string(pamg_last_error()).find("exact = 2"), std::string::npos) << pamg_last_error();
  EXPECT_EQ(pamg_solver_set_exact_quality(h.s, 1, 0.5), -1);
  EXPECT_NE(std::string(pamg_last_error()).find("quality_bound"), std::string::npos);
  EXPECT_EQ(pamg_solver_set_exact_quality(h.s, 1, std::numeric_limits<double>::quiet_NaN()), -1);
  EXPECT_EQ(pamg_solver_set_exact_quality(nullptr, 1, 6.5), -1);
  EXPECT_EQ(c_solve(h.s, n, tol), by_default);
}

TEST(CApi, LastErrorIsPerThread) {
  EXPECT_EQ(pamg_solver_create(-1, nullptr, nullptr, nullptr), nullptr);
  std::string other = "unset";
  std::thread([&] { other = pamg_last_error(); }).join();
  EXPECT_EQ(other, "");
  EXPECT_STRNE(pamg_last_error(), "");
}

}  // namespace

// The setup's passes that were cut or rewritten for speed (docs/solver.md, "Setup profile"):
// the one-pass symmetry test against a definition by transposition, at 1 and 2 threads; the
// caller's symmetry honoured without a test; one validation per entry point.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/solver.hpp"

namespace {

// By definition: A == A^T entry by entry (pattern and values, to the same relative tolerance).
bool symmetric_by_transpose(const pamg::CsrMatrix& a, double rel_tol = 1e-12) {
  const pamg::CsrMatrix t = pamg::transpose(a.view());
  if (t.row_ptr != a.row_ptr || t.col != a.col) return false;
  for (std::size_t k = 0; k < a.val.size(); ++k)
    if (std::abs(a.val[k] - t.val[k]) > rel_tol * std::max(std::abs(a.val[k]), std::abs(t.val[k])))
      return false;
  return true;
}

// A symmetric random matrix past the parallel bound (so that two threads split it), with
// couplings both near the diagonal and far across the row ranges of the threads.
pamg::CsrMatrix random_symmetric(pamg::index_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<pamg::index_t> far(0, n - 1), near(-40, 40);
  std::vector<pamg::index_t> ri, ci;
  std::vector<double> v;
  for (pamg::index_t i = 0; i < n; ++i) {
    ri.push_back(i), ci.push_back(i), v.push_back(10.0);
    for (int e = 0; e < 3; ++e) {
      const pamg::index_t j = e == 0 ? far(rng) : std::clamp<pamg::index_t>(i + near(rng), 0, n - 1);
      if (j == i) continue;
      const double w = -1.0 - 0.001 * e;
      ri.push_back(i), ci.push_back(j), v.push_back(w);
      ri.push_back(j), ci.push_back(i), v.push_back(w);
    }
  }
  return pamg::from_triplets(n, n, ri, ci, v, pamg::Duplicates::sum);
}

// The one-pass test agrees with the definition at 1 and 2 threads.
void expect_agrees(const pamg::CsrMatrix& a) {
  const bool want = symmetric_by_transpose(a);
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    EXPECT_EQ(pamg::is_symmetric(a.view()), want) << threads << " threads";
  }
  omp_set_num_threads(1);
}

}  // namespace

TEST(SetupPasses, SymmetryTestMatchesTheDefinition) {
  const pamg::index_t n = 60000;  // past kParallelRows: two ranges at 2 threads
  const pamg::CsrMatrix s = random_symmetric(n, 3);
  ASSERT_TRUE(symmetric_by_transpose(s));
  expect_agrees(s);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    // One entry changed: its value, or dropped from the pattern (below or above the diagonal,
    // near or far across the threads' ranges).
    pamg::CsrMatrix m = s;
    std::uniform_int_distribution<pamg::offset_t> pick(0, m.nnz() - 1);
    pamg::offset_t k = pick(rng);
    pamg::index_t row = static_cast<pamg::index_t>(
        std::upper_bound(m.row_ptr.begin(), m.row_ptr.end(), k) - m.row_ptr.begin() - 1);
    if (m.col[k] == row) continue;
    if (trial % 2 == 0) {
      m.val[k] *= 1.0 + 1e-9;
    } else {
      std::vector<pamg::index_t> ri, ci;
      std::vector<double> v;
      for (pamg::index_t i = 0; i < n; ++i)
        for (pamg::offset_t q = m.row_ptr[i]; q < m.row_ptr[i + 1]; ++q)
          if (q != k) ri.push_back(i), ci.push_back(m.col[q]), v.push_back(m.val[q]);
      m = pamg::from_triplets(n, n, ri, ci, v);
    }
    ASSERT_FALSE(symmetric_by_transpose(m));
    expect_agrees(m);
  }
  // Differences below the tolerance still count as symmetric; non-square never does.
  pamg::CsrMatrix r = s;
  r.val[r.row_ptr[7] + 1] *= 1.0 + 1e-14;
  expect_agrees(r);
  EXPECT_TRUE(pamg::is_symmetric(r.view()));
  const pamg::CsrMatrix small = pamg::gallery::convection_diffusion2d(30, 30, 10.0);
  expect_agrees(small);
}

TEST(SetupPasses, CallersSymmetryIsTakenWithoutATest) {
  // The same matrix declared three ways: the flag decides, the test is not run (its phase in
  // the profile takes no pass over A, and automatic finds what the definition says).
  const pamg::CsrMatrix c = pamg::gallery::convection_diffusion2d(40, 40, 20.0);
  pamg::HierarchyParams p;
  EXPECT_FALSE(pamg::Hierarchy(c.view(), p).symmetric());
  p.symmetry = pamg::Symmetry::symmetric;
  EXPECT_TRUE(pamg::Hierarchy(c.view(), p).symmetric());
  const pamg::CsrMatrix s = pamg::gallery::poisson2d(80, 80);
  p.symmetry = pamg::Symmetry::automatic;
  EXPECT_TRUE(pamg::Hierarchy(s.view(), p).symmetric());
  p.symmetry = pamg::Symmetry::nonsymmetric;
  pamg::Hierarchy h(s.view(), p);
  EXPECT_FALSE(h.symmetric());
  // Declared non-symmetric, a symmetric matrix still solves (pairing on (A + A^T)/2 = A, GCR).
  EXPECT_GE(h.num_levels(), 2);
  // The names of the setting, for command lines.
  EXPECT_EQ(pamg::parse_symmetry("nonsymmetric"), pamg::Symmetry::nonsymmetric);
  EXPECT_EQ(pamg::to_string(pamg::Symmetry::automatic), "auto");
  EXPECT_THROW(pamg::parse_symmetry("yes"), pamg::Error);
}

TEST(SetupPasses, SolverValidatesOnceAndStillRejectsBadInput) {
  // The solver validates before its equilibration and tells the hierarchy so: the hierarchy's
  // own validation phase is then empty, and a bad matrix is still refused with its reason.
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(30, 30);
  pamg::Params params;
  params.preconditioner = pamg::PrecondKind::pa_amg;  // 900 rows: `auto` would not set it up
  // The fastest of five setups: an empty phase can still be charged a descheduling of a few ms on
  // a loaded machine (session 15's sanitizer stage read 3.7 ms once), never five times in a row.
  double validate_seconds = 1e9;
  for (int round = 0; round < 5; ++round) {
    pamg::Solver s(a.view(), params);
    bool found = false;
    for (const auto& ph : s.hierarchy_info().setup_profile)
      if (ph.name == "validate") {
        found = true;
        EXPECT_GE(ph.seconds, 0.0);
        validate_seconds = std::min(validate_seconds, ph.seconds);
      }
    EXPECT_TRUE(found);
  }
  EXPECT_LT(validate_seconds, 1e-4);  // a phase with no pass in it
  pamg::CsrMatrix bad = a;
  bad.val[bad.row_ptr[5]] = std::nan("");
  for (auto eq : {pamg::Equilibration::automatic, pamg::Equilibration::none}) {
    params.equilibration = eq;
    EXPECT_THROW(pamg::Solver(bad.view(), params), pamg::Error);
  }
}

namespace {

// The message of the exception f throws ("" when none).
template <class F>
std::string thrown(F&& f) {
  try {
    f();
  } catch (const pamg::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SetupPasses, OnePassChecksAgreeWithTheSeparateOnes) {
  // A hierarchy handed an unvalidated matrix validates it and tests its symmetry in one pass
  // (detail::survey_matrix): the same answer as is_symmetric, the same error as validate, at 1
  // and 2 threads, including corrupt row pointers (which the symmetry walk must not follow).
  const pamg::index_t n = 60000;
  const pamg::CsrMatrix s = random_symmetric(n, 5);
  pamg::HierarchyParams p;
  p.max_levels = 1;  // the checks only
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 6; ++trial) {
    pamg::CsrMatrix m = s;
    if (trial > 0) m.val[std::uniform_int_distribution<pamg::offset_t>(0, m.nnz() - 1)(rng)] *= 1.001;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      EXPECT_EQ(pamg::Hierarchy(m.view(), p).symmetric(), symmetric_by_transpose(m))
          << "trial " << trial << ", " << threads << " threads";
    }
  }
  // Corruptions near the start and in the second thread's range.
  using Corrupt = void (*)(pamg::CsrMatrix&, pamg::index_t);
  const std::vector<Corrupt> corruptions = {
      [](pamg::CsrMatrix& m, pamg::index_t i) { m.val[m.row_ptr[i] + 1] = std::nan(""); },
      [](pamg::CsrMatrix& m, pamg::index_t i) { std::swap(m.col[m.row_ptr[i]], m.col[m.row_ptr[i] + 1]); },
      [](pamg::CsrMatrix& m, pamg::index_t i) { m.col[m.row_ptr[i] + 1] = m.col[m.row_ptr[i]]; },
      [](pamg::CsrMatrix& m, pamg::index_t i) { m.col[m.row_ptr[i + 1] - 1] = m.cols + 5; },
      [](pamg::CsrMatrix& m, pamg::index_t i) {
        for (pamg::offset_t k = m.row_ptr[i]; k < m.row_ptr[i + 1]; ++k)
          if (m.col[k] == i) m.val[k] = -1.0;
      },
      [](pamg::CsrMatrix& m, pamg::index_t i) { m.row_ptr[i + 1] = m.row_ptr[i] - 3; },
      [](pamg::CsrMatrix& m, pamg::index_t i) { m.row_ptr[i + 1] = m.nnz() + 1000; },
      [](pamg::CsrMatrix& m, pamg::index_t i) { m.row_ptr[i + 1] = -7; },
  };
  for (std::size_t c = 0; c < corruptions.size(); ++c)
    for (pamg::index_t row : {pamg::index_t{3}, pamg::index_t{n / 2 + 11}, n - 2}) {
      pamg::CsrMatrix m = s;
      corruptions[c](m, row);
      const std::string want = thrown([&] { pamg::validate(m.view()); });
      ASSERT_FALSE(want.empty()) << "corruption " << c << " at row " << row;
      for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        EXPECT_EQ(thrown([&] { pamg::Hierarchy(m.view(), p); }), want)
            << "corruption " << c << " at row " << row << ", " << threads << " threads";
        EXPECT_EQ(thrown([&] { pamg::Solver(m.view(), pamg::Params{}); }), want)
            << "corruption " << c << " at row " << row << ", " << threads << " threads";
      }
    }
  omp_set_num_threads(1);
}

namespace {

// Level 0's 1/a_ii and float copy bitwise (two empty float copies are equal).
void expect_same_finest_values(const pamg::Hierarchy& got, const pamg::Hierarchy& want,
                               const std::string& what) {
  const pamg::Level& g = got.level(0);
  const pamg::Level& w = want.level(0);
  ASSERT_EQ(g.inv_diag.size(), w.inv_diag.size()) << what;
  // memcmp only on non-empty arrays: an empty vector's data() may be null (UBSan refuses it).
  const std::size_t inv_bytes = w.inv_diag.size() * sizeof(double);
  if (inv_bytes > 0) {  // braces: EXPECT_EQ is an if/else inside (-Wdangling-else)
    EXPECT_EQ(std::memcmp(g.inv_diag.data(), w.inv_diag.data(), inv_bytes), 0) << what;
  }
  ASSERT_EQ(g.val32.size(), w.val32.size()) << what;
  if (!w.val32.empty()) {
    EXPECT_EQ(std::memcmp(g.val32.data(), w.val32.data(), w.val32.size() * sizeof(float)), 0)
        << what;
  }
}

}  // namespace

TEST(SetupPasses, SurveyMakesTheFinestValuesOfFinishLevel) {
  // Unvalidated, of unknown symmetry, the hierarchy's one survey pass also makes level 0's
  // 1/a_ii and float copy; told that A is validated it tests the symmetry alone and makes them
  // in finish_level's own pass. Both bitwise the same, at 1 and 2 threads: symmetric and not,
  // single and double precision, and with an entry that no float holds (then no float copy).
  pamg::CsrMatrix tiny = random_symmetric(60000, 9);
  for (pamg::offset_t k = tiny.row_ptr[45000];; ++k)  // the second thread's rows
    if (tiny.col[k] != 45000) {
      tiny.val[k] = -1e-35;  // a denormal as a float
      break;
    }
  struct Case {
    std::string name;
    pamg::CsrMatrix a;
    bool single;
    bool float_copy;  // the expected outcome
  };
  std::vector<Case> cases;
  cases.push_back({"symmetric", random_symmetric(60000, 7), true, true});
  cases.push_back({"symmetric, double cycle", random_symmetric(60000, 7), false, false});
  cases.push_back({"convection-diffusion", pamg::gallery::convection_diffusion2d(250, 250, 30.0),
                   true, true});
  cases.push_back({"an entry below float's range", std::move(tiny), true, false});
  for (const Case& c : cases)
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      pamg::HierarchyParams p;
      p.single_precision_cycle = c.single;
      const pamg::Hierarchy surveyed(c.a.view(), p);
      const pamg::Hierarchy finished(c.a.view(), p, /*validated=*/true);
      const std::string what = c.name + ", " + std::to_string(threads) + " threads";
      EXPECT_EQ(surveyed.level(0).val32.empty(), !c.float_copy) << what;
      EXPECT_EQ(surveyed.level(0).inv_diag.size(), static_cast<std::size_t>(c.a.rows)) << what;
      expect_same_finest_values(surveyed, finished, what);
      pamg::CsrMatrix moved = c.a;  // the hand-over constructor's survey too
      expect_same_finest_values(pamg::Hierarchy(std::move(moved), p), finished, what + ", moved");
    }
  omp_set_num_threads(1);
}

TEST(SetupPasses, SolverWithTheSurveysFinestValuesSolvesBitwiseTheSame) {
  // pamg::Solver hands its survey's level-0 values to the hierarchy (equilibration automatic,
  // not scaled); with equilibration none there is no survey and finish_level makes them. The
  // solves are the same bitwise: iterations, residual and x.
  const pamg::CsrMatrix a = random_symmetric(60000, 13);
  std::vector<double> b(a.rows, 1.0);
  std::vector<std::vector<double>> x;
  std::vector<pamg::SolveReport> reports;
  for (auto eq : {pamg::Equilibration::automatic, pamg::Equilibration::none}) {
    pamg::Params params;
    params.preconditioner = pamg::PrecondKind::pa_amg;
    params.equilibration = eq;
    pamg::Solver s(a.view(), params);
    ASSERT_EQ(s.equilibration(), pamg::Equilibration::none);  // a unit-scale diagonal
    x.emplace_back(a.rows, 0.0);
    reports.push_back(s.solve(b, x.back()));
  }
  ASSERT_TRUE(reports[0].converged);
  EXPECT_EQ(reports[0].iterations, reports[1].iterations);
  EXPECT_EQ(reports[0].relative_residual, reports[1].relative_residual);
  EXPECT_EQ(std::memcmp(x[0].data(), x[1].data(), x[0].size() * sizeof(double)), 0);
}

TEST(SetupPasses, SolverSolvesBitwiseTheSameAtOneAndTwoThreads) {
  // The survey's level-0 values (1/a_ii, float copy) made by one thread and by two, then the
  // whole setup and solve: the same bitwise at 1 and 2 threads, iterations, residual and x (the
  // results may not depend on the thread count; session 14 weighed making the values at 2
  // threads in finish_level instead, which must give the same).
  const pamg::CsrMatrix a = random_symmetric(60000, 17);
  std::vector<double> b(a.rows, 1.0);
  std::vector<std::vector<double>> x;
  std::vector<pamg::SolveReport> reports;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    pamg::Params params;
    params.preconditioner = pamg::PrecondKind::pa_amg;
    pamg::Solver s(a.view(), params);
    x.emplace_back(a.rows, 0.0);
    reports.push_back(s.solve(b, x.back()));
  }
  omp_set_num_threads(1);
  ASSERT_TRUE(reports[0].converged);
  EXPECT_EQ(reports[0].iterations, reports[1].iterations);
  EXPECT_EQ(reports[0].relative_residual, reports[1].relative_residual);
  EXPECT_EQ(std::memcmp(x[0].data(), x[1].data(), x[0].size() * sizeof(double)), 0);
}

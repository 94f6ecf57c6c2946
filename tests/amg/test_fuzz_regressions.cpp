// Inputs the fuzzers (tests/fuzz, scripts/fuzz.sh) found to crash, hang or misbehave, each
// kept here as a test before its fix. The sanitizer build of CI (-DPAMG_SANITIZE=ON) runs
// these too, where an out-of-bounds read is a failure even when it happens not to crash.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/error.hpp"
#include "pamg/io.hpp"
#include "pamg/pamg.h"

namespace {

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;  // kilobytes on Linux
}

// fuzz_csr, crash-796383b0: validate() checked each row's bounds as b <= e <= nnz, so a
// negative interior row pointer (row 1 starts at -4) let it read col[-4] and val[-4] before
// the row that decreases was reported (ASan/UBSan: pointer overflow in csr.cpp).
TEST(FuzzRegressions, NegativeInteriorRowPointerIsRejectedWithoutReadingOutside) {
  const std::vector<pamg::offset_t> row_ptr = {0, -4, 2};
  const std::vector<pamg::index_t> col = {0, 1};
  const std::vector<double> val = {1.0, 1.0};
  const pamg::CsrView a{2, 2, row_ptr, col, val};
  try {
    pamg::validate(a);
    FAIL() << "no error";
  } catch (const pamg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("row pointer"), std::string::npos) << e.what();
  }
  // The same through the C API: NULL and a message.
  EXPECT_EQ(pamg_solver_create(2, row_ptr.data(), col.data(), val.data()), nullptr);
  EXPECT_NE(std::string(pamg_last_error()).find("row pointer"), std::string::npos);
}

// fuzz_matrix_market, timeout-b2315bb8: an array-format vector whose size line announces
// 1 629 356 593 rows in a 70-byte file made read_matrix_market_vector allocate 13 GB of zeros
// before reading a value (a timeout under the fuzzer, an out-of-memory kill for a user). A
// file that cannot hold the values it announces is now refused before the allocation.
TEST(FuzzRegressions, ArrayVectorAnnouncingMoreValuesThanTheFileHoldsFailsFast) {
  const std::string text =
      "%%MatrixMarket matrix array real general\n01629356593 1\n1.0\n-2.5\n3e-3\n1";
  std::istringstream in(text);
  // Peak resident memory, not time (a timed unit test fails on a loaded machine: 2 s under
  // the sanitizers at load average 9): filling the 13 GB the size line announces would raise it.
  const long peak_kb_before = peak_rss_kb();
  try {
    (void)pamg::read_matrix_market_vector(in, "huge.mtx");
    FAIL() << "no error";
  } catch (const pamg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("huge.mtx"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1629356593"), std::string::npos) << e.what();
  }
  // No 13 GB to fill (the fix is a check before the allocation): the peak grows < 256 MB.
  EXPECT_LT(peak_rss_kb() - peak_kb_before, 256L * 1024);
}

// fuzz_csr, crash-e4dd3fa0: under the default `auto` a 4-row system is first solved without a
// preconditioner; that solve did not converge, so `auto` set PA-AMG up, whose direct coarse
// factor found the matrix singular and threw after x held the first attempt's values. A refused
// solve must leave the caller's x as it came.
TEST(FuzzRegressions, AutoFallBackThatThrowsLeavesTheGuessAlone) {
  const std::vector<std::int64_t> row_ptr = {0, 2, 4, 6, 9};
  const std::vector<std::int32_t> col = {0, 2, 1, 3, 1, 2, 0, 1, 3};
  const std::vector<double> val = {2.776985168457017,      -2.746295124783846e+297,
                                   1.6053787403853489e+308, 3.9999384629084744,
                                   4.8227536965699903e+279, 2.0,
                                   3.055091450261135,       -1.7896519829723065e+308,
                                   1.1178532390539983e+307};
  const std::vector<double> b = {-2.8392161631116677, -2.8381342869178923, 2.0803934971964758e-301,
                                 -3.2498112078755943};
  pamg_solver* s = pamg_solver_create(4, row_ptr.data(), col.data(), val.data());
  ASSERT_NE(s, nullptr) << pamg_last_error();
  std::vector<double> x(4, 0.0);
  int iterations = -1;
  double rel = -1.0;
  const int rc = pamg_solver_solve(s, b.data(), x.data(), 1e-7, 47, &iterations, &rel);
  EXPECT_LT(rc, 0) << "the singular coarse factor is refused";
  EXPECT_NE(std::string(pamg_last_error()).find("singular"), std::string::npos)
      << pamg_last_error();
  for (double v : x) EXPECT_EQ(v, 0.0);
  pamg_solver_destroy(s);
}

}  // namespace

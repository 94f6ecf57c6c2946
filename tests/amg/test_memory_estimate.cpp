// pamg::estimate_solve_memory: the model's terms, so that a change of what the solver holds
// (here: a moved-in A becomes the hierarchy's finest level, Hierarchy(CsrMatrix&&)) shows in it.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "pamg/memory.hpp"

namespace {

pamg::MatrixFileInfo ten_million_rows() {
  pamg::MatrixFileInfo f;
  f.format = pamg::FileFormat::petsc_binary;
  f.rows = f.cols = 9998244;  // the 10^7 MPS matrix
  f.nonzeros = f.stored_entries = 131565172;
  return f;
}

TEST(MemoryEstimate, MovedMatrixIsNotCountedBesideTheHierarchy) {
  const pamg::MatrixFileInfo f = ten_million_rows();
  const pamg::MemoryEstimate moved = pamg::estimate_solve_memory(f, "pa-amg", 1, true);
  const pamg::MemoryEstimate kept = pamg::estimate_solve_memory(f, "pa-amg", 1, false);
  ASSERT_TRUE(moved.known && kept.known);
  // The cycle's restricted upper parts are in the model (4.3 bytes per nonzero, measured).
  EXPECT_NE(moved.basis.find("P^T U"), std::string::npos);
  const std::uint64_t csr = 8ull * (9998244 + 1) + 12ull * 131565172;
  EXPECT_NEAR(static_cast<double>(moved.matrix_bytes), static_cast<double>(csr), 1.0);
  // Kept by the caller, A sits beside the hierarchy in the setup and in the solve.
  EXPECT_NEAR(static_cast<double>(kept.setup_bytes - moved.setup_bytes), static_cast<double>(csr), 1.0);
  EXPECT_NEAR(static_cast<double>(kept.solve_bytes - moved.solve_bytes), static_cast<double>(csr), 1.0);
  // Moved in, the peak of a 10^7 run (hierarchy + workspace or + the Krylov vectors) is below
  // CSR + hierarchy (1.659 + 2.975 GB measured, docs/io.md, before the cycle's P^T U was
  // counted; with it, 4.3 bytes per nonzero more with compact columns); kept, it is above.
  const double csr_and_hierarchy = 4.634e9 + 4.3 * 131565172;
  EXPECT_LT(moved.peak_bytes, csr_and_hierarchy);
  EXPECT_GT(kept.peak_bytes, csr_and_hierarchy);
}

TEST(MemoryEstimate, DirectHasNoModel) {
  const pamg::MemoryEstimate e = pamg::estimate_solve_memory(ten_million_rows(), "direct", 1);
  EXPECT_FALSE(e.known);
  EXPECT_GT(e.read_bytes, e.matrix_bytes);
}

}  // namespace

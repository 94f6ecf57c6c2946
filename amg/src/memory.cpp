// The memory model of a pamg-solve run (docs/solver-scaling.md, "Memory before a run").
#include "pamg/memory.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

namespace pamg {
namespace {

// Measured with `pamg-solve --json` (memory_bytes and peak_rss_bytes, 1 thread, this commit's
// library) on three pamg-gen matrices: 2D MPS re 2.1 l0 at 10^6 rows (13.1 nonzeros per row),
// 2D re 3.1 l0 at 4x10^5 (30.4 per row), 3D re 2.1 l0 at 3x10^5 (33.6 per row).
// PA-AMG hierarchy bytes = 19.5 per nonzero + 45 per row: within -2 % .. +5 % of the three
// (the finest level's A at 12 + 4 bytes per nonzero with its single-precision values,
// the coarse levels at operator complexity 1.16-1.25, inverse diagonals and aggregates).
constexpr double hierarchy_per_nonzero = 19.5;
constexpr double hierarchy_per_row = 45.0;
// The K-cycle's restricted upper parts (P^T U, the fused residual's operators, built with the
// cycle and held beside the hierarchy): 5.5 bytes per nonzero of A on the seed's 10^6 MPS matrix
// with 4-byte columns (72.0 MB: memory_bytes 297.6 -> 369.6 MB), 4.9 and 5.1 on the 5-point and
// 7-point Poisson matrices at 10^6 (24.5 and 35.1 MB). With compact 2-byte columns (session 16,
// where every column fits, as on pamg-gen's orders) the seed's memory_bytes fell 380.9 -> 365.0
// MB: 4.3 bytes per nonzero (the Poisson matrices not measured again).
constexpr double cycle_restricted_per_nonzero = 4.3;
// The setup's workspace above A + the hierarchy (matching, Galerkin sums): 7.2-8.8 bytes per
// nonzero on the three.
constexpr double setup_workspace_per_nonzero = 8.5;
// BiCGSTAB's vectors, b, x and the K-cycle's per-level vectors, in doubles per row. 14 until
// the solve shared its residual vector with the method, stopped copying a zero initial guess and
// the fused cycle stopped allocating the finest residual: 3 fewer (peak_rss_bytes of the seed's
// 10^6 `pamg-solve --precond auto` 511 -> 487 MB, docs/solver.md "Memory reuse").
constexpr double solve_vectors_per_row = 11.0;
// hypre's BoomerAMG (its ParCSR copy of A and its hierarchy) above our CSR, which the backend
// keeps: 11.3 bytes per nonzero + 286 per row fit the two 2D matrices.
constexpr double boomeramg_per_nonzero = 12.0;
constexpr double boomeramg_per_row = 290.0;
// The process itself: libraries, OpenMP and MPI start-up.
constexpr double process_base_bytes = 30e6;

std::uint64_t meminfo(const char* key) {
  std::ifstream in("/proc/meminfo");
  std::string k, unit;
  std::uint64_t kb = 0;
  while (in >> k >> kb >> unit)
    if (k == key) return kb * 1024;
  return 0;
}

}  // namespace

MemoryEstimate estimate_solve_memory(const MatrixFileInfo& file, std::string_view backend,
                                     int threads, bool move_matrix) {
  MemoryEstimate e;
  const double n = static_cast<double>(file.rows), nnz = static_cast<double>(file.nonzeros);
  const double csr = 8.0 * (n + 1) + 12.0 * nnz;
  e.matrix_bytes = static_cast<std::uint64_t>(csr);
  // Reading: the CSR, the coordinate chunks (16 bytes per stored entry) and the text blocks
  // (16 MB per thread, twice over while a block is cut); PETSc binary reads into the CSR.
  const double blocks = 2.0 * 16.0 * 1048576.0 * std::max(threads, 1);
  const double read = file.format == FileFormat::petsc_binary
                          ? csr + 2.0 * 1048576.0
                          : csr + 16.0 * static_cast<double>(file.stored_entries) + blocks;
  e.read_bytes = static_cast<std::uint64_t>(read);
  e.read_bytes += static_cast<std::uint64_t>(process_base_bytes);
  const double vectors = 8.0 * solve_vectors_per_row * n;
  double setup = 0, solve = 0;
  if (backend == "pa-amg" || backend == "auto") {  // auto: PA-AMG from 1700 rows, less below
    const double hierarchy = (hierarchy_per_nonzero + cycle_restricted_per_nonzero) * nnz +
                             hierarchy_per_row * n;
    // Moved in, A becomes the hierarchy's finest level (Hierarchy(CsrMatrix&&)): no CSR beside
    // it; otherwise the caller's A and the hierarchy's copy coexist.
    setup = (move_matrix ? 0.0 : csr) + hierarchy + setup_workspace_per_nonzero * nnz;
    solve = hierarchy + vectors + (move_matrix ? 0.0 : csr);
    e.basis = "PA-AMG hierarchy 19.5 B/nonzero + 45 B/row, the cycle's P^T U 4.3 B/nonzero, setup "
              "workspace 8.5 B/nonzero (measured)";
  } else if (backend == "none") {
    setup = csr;
    solve = csr + vectors;
    e.basis = "unpreconditioned: the matrix and the Krylov vectors";
  } else if (backend.starts_with("boomeramg")) {
    setup = csr + boomeramg_per_nonzero * nnz + boomeramg_per_row * n;
    solve = setup + vectors;
    e.basis = "BoomerAMG 12 B/nonzero + 290 B/row beside the CSR (measured)";
  } else {
    e.basis = "no memory model for backend '" + std::string(backend) + "' (a factorisation's fill-in is not known beforehand)";
    return e;
  }
  e.known = true;
  e.setup_bytes = static_cast<std::uint64_t>(setup + process_base_bytes);
  e.solve_bytes = static_cast<std::uint64_t>(solve + process_base_bytes);
  e.peak_bytes = std::max({e.read_bytes, e.setup_bytes, e.solve_bytes});
  return e;
}

std::uint64_t total_memory_bytes() { return meminfo("MemTotal:"); }
std::uint64_t available_memory_bytes() { return meminfo("MemAvailable:"); }

std::uint64_t peak_resident_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  return 0;
}

}  // namespace pamg

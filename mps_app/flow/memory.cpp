#include "flow/memory.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "pamg/error.hpp"
#include "pamg/memory.hpp"

namespace pamg::mps::flow {

FlowMemoryEstimate estimate_flow_memory(int dimension, long long particles, double radius,
                                        const std::string& backend, int threads, int systems,
                                        bool conservative_weights) {
  if (dimension != 2 && dimension != 3)
    throw Error("estimate_flow_memory: dimension must be 2 or 3");
  if (particles < 0 || !(radius > 0.0) || systems < 0)
    throw Error("estimate_flow_memory: needs particles >= 0, radius > 0 and systems >= 0");
  FlowMemoryEstimate f;
  // Neighbours within re of a particle on a lattice of spacing l0, itself included: the row
  // length of both implicit matrices (mirrors fold onto their fluid source's column).
  const double neighbours = dimension == 2
                                ? std::numbers::pi * radius * radius + 1.0
                                : 4.0 / 3.0 * std::numbers::pi * radius * radius * radius + 1.0;
  const double n = static_cast<double>(particles);
  MatrixFileInfo system;
  system.format = FileFormat::petsc_binary;  // nothing is read from a file
  system.rows = static_cast<index_t>(particles);
  system.cols = system.rows;
  system.nonzeros = static_cast<std::int64_t>(neighbours * n);
  system.stored_entries = system.nonzeros;
  const MemoryEstimate one = estimate_solve_memory(system, backend, threads, /*move_matrix=*/true);
  if (!one.known) {
    f.detail = one.basis;
    return f;
  }
  // The model's process base (libraries, runtimes): its estimate of an empty system.
  const double process =
      static_cast<double>(estimate_solve_memory(MatrixFileInfo{.format = FileFormat::petsc_binary},
                                                backend, threads, true)
                              .solve_bytes);
  // The solver keeps its backends (flow: viscous and pressure) with their hierarchies between
  // steps, and a setup builds its new hierarchy and workspace while the old one is still held.
  const double held = static_cast<double>(one.solve_bytes) - process;
  const double solvers =
      systems == 0 ? 0.0 : systems * held + (static_cast<double>(one.setup_bytes) - process);
  // The particles: the implicit systems' assembly (flow::assemble_implicit: both CSR matrices
  // and their mirror-folded rows), the LSMPS coefficients, the neighbour lists, the step's
  // vectors and the mirrors. Measured with heaptrack in `pamg-mps tank --quasi-static` at 8.6x10^3
  // particles (session 12, docs/history/tank-log.md): 4.9 + 4.2 + 1.5 + 1.4 + 0.5 KB per particle
  // = 12.5 KB live at the first step's peak, i.e. 600 bytes per particle and 95 per neighbour (the
  // previous 35 per neighbour left the estimate 25-35 % under the peaks at 3x10^4 to 2x10^5). The
  // application's own base (13-17 MB of resident set after the fill, measured) is within the
  // model's process base, so nothing is added for it.
  const double per_neighbour = 95.0, per_particle = 600.0, application = 0.0;
  const double particle_bytes = n * (per_particle + per_neighbour * neighbours);
  // A whole run's peak is above its first step's: the allocator keeps freed blocks of the steps'
  // rebuilt structures (at 3x10^4, 2 threads: 538 MB after the first step, 816 MB at the end of
  // three angles; 1.15 after 12 steps at 8.6x10^3 on 1 thread). 1.4 bounds every whole
  // quasi-static run measured, 8.6x10^3 to 2x10^5 (estimate / peak 1.25-1.53; test_flow_memory.cpp).
  const double retention = 1.4;
  // The conservative pressure weights (flow/conservative_gradient.cpp), on top of the step's
  // peak: their solve holds per neighbour entry r_ij (D doubles), the kernel weight, a0 and the
  // partner (48 B in 3D) and keeps the pair term a_ij r_ij (24 B); per particle K = 9 conditions
  // (5 in 2D): the row's K x K inverse block and six vectors of K (CG), 9 * 15 * 8 ~ 1.1 KB, and
  // the preconditioner's coarse matrix and factor (flow/conservative_preconditioner.hpp;
  // printed by the frozen run: 34 MB at 8.6x10^3, 172 MB at 3.0x10^4, 1.39 GB at 1.2x10^5: 3.95,
  // 5.69 and 11.6 KB a particle, the factor's fill growing faster than the particles: n^0.41
  // through the ends, above the middle). Made once per frozen layout, not retained over steps
  // (no factor).
  const int conditions = dimension + dimension * (dimension + 1) / 2;
  const double coarse_per_particle = n > 0.0 ? 3950.0 * std::pow(n / 8608.0, 0.41) : 0.0;
  const double weights_bytes =
      conservative_weights ? n * (neighbours * (8.0 * (dimension + 3) + 8.0 * dimension) +
                                  8.0 * conditions * (conditions + 6) + coarse_per_particle)
                           : 0.0;
  f.base = process + application;
  f.bytes = f.base + retention * (solvers + particle_bytes) + weights_bytes;
  f.known = true;
  char buf[360];
  std::snprintf(buf, sizeof buf,
                "%.0f neighbours per particle; particles %.3g GB, %d %s solvers %.3g GB (%s), both x %.1f for "
                "what the allocator keeps over a run",
                neighbours, particle_bytes / 1e9, systems, backend.c_str(), solvers / 1e9,
                one.basis.c_str(), retention);
  f.detail = buf;
  if (conservative_weights) {
    std::snprintf(buf, sizeof buf, "; the conservative pressure weights %.3g GB", weights_bytes / 1e9);
    f.detail += buf;
  }
  return f;
}

}  // namespace pamg::mps::flow

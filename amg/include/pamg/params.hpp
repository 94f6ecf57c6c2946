#pragma once
// Every knob of the solver, with its default written beside it. Enums convert to and from
// strings (to_string / parse_*) so that command lines and scene files never carry magic integers.
#include <optional>
#include <string>
#include <string_view>

namespace pamg {

// Outer Krylov method. automatic ("auto", the default since session 11): chosen by
// pamg::Solver from the matrix and the preconditioner (docs/solver.md, "Choice by size and
// kind"); BiCGSTAB elsewhere (a krylov_solve called directly).
enum class KrylovMethod { bicgstab, cg, fcg, gcr, automatic };
// Preconditioner of the outer method. automatic ("auto", the default since session 11):
// unpreconditioned below kAutoPrecondRows rows, PA-AMG from there (the crossover of
// docs/solver-scaling.md).
enum class PrecondKind { pa_amg, none, direct, automatic };
inline constexpr long long kAutoPrecondRows = 1700;
// AggregationKind::automatic under KrylovMethod::automatic, non-symmetric matrix: quality
// pairing with the exact check (AggregationParams::exact_quality) when the matrix has at most
// this many nonzeros per row on average (grid stencils: convection-diffusion's 5 took 0.71-0.76x
// the CPU time of plain pairing at 10^5 and 4 * 10^5 rows), plain pairing above (the particle
// matrices: LSMPS 2D's 30 and the tank's 108 per row, where the quality pass costs setup time
// for the same iterations: 1.18-1.23x the CPU time on LSMPS, 1.4-2x the setup on the tank's
// systems; docs/solver.md, "Session 11").
inline constexpr double kAutoExactQualityRowNonzeros = 10.0;
// Inner accelerator of the K-cycle: FCG assumes an SPD matrix, GCR works for any.
enum class InnerKrylov { automatic, fcg, gcr };
// How rows are paired: pairwise (Notay 2010: strongest negative coupling, in order of fewest
// unmarked strong neighbours) or quality (Napov & Notay 2012: the neighbour of smallest pair
// quality mu, and a pair only when mu < quality_bound; docs/solver.md, "Aggregation").
// automatic ("auto", the default): chosen by pamg::Solver where it was measured faster: quality
// for a symmetric matrix under KrylovMethod::automatic (FCG), quality with the exact check for a
// non-symmetric one of narrow rows under it (kAutoExactQualityRowNonzeros), pairwise everywhere
// else (docs/solver.md, "Choice by size and kind", "Session 11"); a Hierarchy built directly
// takes it as pairwise.
enum class AggregationKind { pairwise, quality, automatic };
// Diagonal equilibration by pamg::Solver: the hierarchy and the Krylov method work on a scaled
// matrix, while x, b and the reported residual stay the caller's (docs/solver.md, "Failure
// modes"). symmetric: D A D, d_i = 1/sqrt(a_ii), which keeps a symmetric matrix symmetric;
// rows: each row divided by its diagonal; none: the matrix as given; automatic: none unless the
// diagonal's dynamic range max a_ii / min a_ii and that of the rows' largest entries both
// exceed Params::equilibration_range (rows scaled, not one tiny diagonal), then symmetric for a
// symmetric matrix and rows otherwise.
enum class Equilibration { automatic, none, symmetric, rows };
// Whether A equals its transpose in pattern and values. automatic ("auto"): the hierarchy tests
// it once per setup (one pass over A); symmetric / nonsymmetric: the caller's word, not tested
// (a non-symmetric matrix declared symmetric gets FCG where it needs GCR and pairs on A instead
// of (A + A^T)/2).
enum class Symmetry { automatic, symmetric, nonsymmetric };
// The numbering of each coarse level (pamg/coarse_numbering.hpp): first_row ("first-row"), the
// aggregates in the order of their first fine row, as the pairing numbers them; centroid, in the
// order of the mean index of their fine rows; rcm, reverse Cuthill-McKee on the coarse matrix
// (docs/solver.md, "Session 11: the coarse numbering").
enum class CoarseNumbering { first_row, centroid, rcm };

std::string_view to_string(KrylovMethod m);
std::string_view to_string(PrecondKind p);
std::string_view to_string(InnerKrylov k);
std::string_view to_string(AggregationKind k);
std::string_view to_string(Equilibration e);
std::string_view to_string(Symmetry s);
// Throw pamg::Error listing the accepted names when the string is not one of them.
KrylovMethod parse_krylov(std::string_view s);
PrecondKind parse_precond(std::string_view s);
InnerKrylov parse_inner_krylov(std::string_view s);
AggregationKind parse_aggregation(std::string_view s);
Equilibration parse_equilibration(std::string_view s);
Symmetry parse_symmetry(std::string_view s);

// Double pairwise aggregation (Notay 2010; Napov & Notay 2012).
struct AggregationParams {
  AggregationKind kind = AggregationKind::automatic;
  double quality_bound = 10.0;     // kappa_bar of the quality pairing (AGMG's default)
  double quality_min_ratio = 1.5;  // a quality pass coarsening rows by less than this is redone
                                   // by plain pairing, and so is every later pass and level: on
                                   // LSMPS hardly any pair meets the bound (1.01), on MPS 3D a
                                   // third of the rows (1.31-1.35 on every level: 8 levels,
                                   // operator complexity 1.94); the other suite families
                                   // coarsen by >= 1.79 (docs/solver.md, "Choice by size and kind")
  bool exact_quality = false;      // quality pairing, passes after the first: a union of two
                                   // aggregates only when its exact mu(G) (from the level's own
                                   // entries, AGMG's check of its aggregates of 4) is below
                                   // quality_bound, and no fallback to plain pairing; false:
                                   // the pair formula on the pair matrix, which accepts lines
                                   // of 4 (mu 6.83; docs/solver.md, "BiCGSTAB flatness")
  double strength = 0.25;          // beta: j is a strong neighbour of i if -a_ij >= beta max_k(-a_ik)
  double diagonal_dominance = 5.0;  // rows with a_ii >= this * sum_j |a_ij| stay out of aggregation
  int passes = 2;                  // pairwise passes per level (2 = double pairwise, aggregates <= 4)
  int block_rows = 65536;          // > 0: rows pair only inside blocks of about this many rows
                                   // (cut where the fewest couplings cross, within a quarter of
                                   // it), which pair in parallel: the same aggregates at any
                                   // thread count; 0: one block, the sequential pairing
};

struct HierarchyParams {
  AggregationParams aggregation;
  Symmetry symmetry = Symmetry::automatic;  // of the finest matrix; coarse levels inherit it
  int coarse_size = 2000;        // stop coarsening when a level has at most this many rows...
  long long coarse_nonzeros = 20000;  // ...and at most this many nonzeros: a wide stencil (MPS at
                                      // re = 3.1 l0: 29 per row) makes the factorisation of 2000
                                      // rows cost more than the rest of a 7000-row setup
  int max_levels = 30;           // including the finest
  bool single_precision_cycle = true;  // the K-cycle reads float copies of the level matrices:
                                       // a third fewer bytes per sweep on matrices that stream
                                       // from memory; the outer Krylov method stays in double
  double min_coarsening = 1.5;   // stop when n_fine / n_coarse falls below this (stalled)
  CoarseNumbering coarse_numbering = CoarseNumbering::first_row;
};

struct CycleParams {
  int pre_smooth = 1;               // forward Gauss-Seidel sweeps before the coarse correction
  int post_smooth = 1;              // backward Gauss-Seidel sweeps after it
  int smoother_block_rows = 16384;  // rows per block of the parallel block Gauss-Seidel: set by the
                                    // problem, never by the thread count, so that results do not
                                    // change with OMP_NUM_THREADS
  double kcycle_threshold = 0.25;   // t: a second inner iteration when ||r_1|| > t ||r_0||
  double kcycle_work_ratio = 2.0;   // inner iterations only where nnz(A_k)/nnz(A_k+1) >= this,
                                    // which bounds the work of the cycle on deep levels
  InnerKrylov inner = InnerKrylov::automatic;  // FCG when the matrix is symmetric, else GCR
  // Line Gauss-Seidel on the levels where most rows couple strongly to at most two others
  // (anisotropy; docs/solver.md, "The line smoother"), point Gauss-Seidel elsewhere. Unset:
  // on under KrylovMethod::automatic for a symmetric matrix (pamg::Solver), off otherwise
  // (a KCycle built directly: off): fewer iterations at every size, but not flat in n.
  std::optional<bool> line_smoother;
  bool fixed_coefficients = false;  // the inner iterations' coefficients (and whether the second
                                    // is taken) fixed per level once, from one application to a
                                    // pseudo-random vector when the cycle is built: the cycle is
                                    // then a fixed linear operator, which BiCGSTAB and CG assume
                                    // (the adaptive K-cycle is not; docs/solver.md, "Fixed
                                    // coefficients"). false: the adaptive cycle, except that
                                    // pamg::Solver fixes them for a non-symmetric matrix under
                                    // KrylovMethod::automatic (its BiCGSTAB needs a linear cycle)
};

struct KrylovParams {
  KrylovMethod method = KrylovMethod::automatic;  // bicgstab before session 11
  double tolerance = 1e-8;     // on ||b - A x|| / ||b||
  int max_iterations = 500;
  int restart = 30;            // GCR restart length
  int stagnation_window = 0;   // > 0: also give up when the best residual has not improved for
                               // this many iterations. Off by default: the residual of BiCGSTAB
                               // can plateau for hundreds of iterations and then converge; the
                               // default stagnation test watches the iterate instead (krylov.cpp)
};

// Time stepping through Backend::update: keep the aggregates of the last full setup while the
// matrix changes little, recompute only the coarse values on them, and set up afresh when the
// solves slow down. Off by default: Backend::update is then Backend::setup.
struct ReuseParams {
  bool enabled = false;
  double rebuild_ratio = 1.5;        // full setup at the next update once a solve on kept
                                     // aggregates takes more than this times the iterations of
                                     // the first solve after the last full setup
  double max_changed_rows = 0.1;     // full setup when the rows added plus removed since the last
                                     // full setup exceed this fraction of its rows
  int max_updates = 0;               // > 0: full setup after this many updates at the latest
  bool keep_coarse_factor = false;   // keep the coarsest level's factorisation while its rows
                                     // stay the same (its values do change: the coarse solve
                                     // becomes inexact); for small problems, where factorising
                                     // the coarsest level is most of the setup
};

struct Params {
  PrecondKind preconditioner = PrecondKind::automatic;  // pa_amg before session 11
  HierarchyParams hierarchy;
  CycleParams cycle;
  KrylovParams krylov;
  Equilibration equilibration = Equilibration::automatic;
  double equilibration_range = 1e20;  // automatic scales when max a_ii / min a_ii exceeds this
                                      // (and so does the range of the rows' largest entries):
                                      // far beyond physical coefficient jumps (so no ordinary
                                      // problem changes), well before rows scaled by 10^+-150
                                      // overflow the K-cycle's inner products
  ReuseParams reuse;
  int verbosity = 0;  // 0 silent, 1 setup summary and final report on stderr, 2 every iteration
};

}  // namespace pamg

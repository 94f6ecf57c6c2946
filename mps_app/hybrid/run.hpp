#pragma once
// One concentration solve on a solved flow, by any of the four methods, with the common
// outlet measure; and its output: summary.json, outlet_profile.csv, field.csv.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "hybrid/scene.hpp"

namespace pamg::mps::hybrid {

struct CaseResult {
  Method method = Method::fvm;
  double pe = 0.0;
  MixingMeasures measures;
  OutletProfile outlet;               // on the common outlet bins
  double seconds = 0.0;               // the concentration solve (the flow is shared), wall clock
  double cpu_seconds = 0.0;           // the same in the process's CPU time (all threads)
  long long particles_or_cells = 0;   // cells (fvm, fvm2), walkers (mc), particles (hybrid)
  std::vector<std::pair<std::string, double>> details;  // solver iterations, steps, ...
  std::vector<std::array<double, 3>> field;             // x, y, c for the picture
  OutletSamples samples;  // the outlet samples of hybrid (its slab) and mc (empty for fvm)
};

// The partitions of the bin sweep in summary.json's details (mixing_index_bins_N, its _error
// and noise_floor_bins_N): the convergence of the binned measure in the bin count.
inline const std::vector<int> kSweepBins{100, 200, 400, 800, 1600, 3200, 6400};

class HybridCheckpoints;  // hybrid/checkpoint.hpp: for the methods that march (hybrid, mc)

CaseResult run_case(const Scene& s, Method m, const FlowField& flow, bool progress = false,
                    HybridCheckpoints* checkpoints = nullptr);

// Writes summary.json (with the flow's report), outlet_profile.csv and field.csv into dir
// (created). Throws pamg::Error when it cannot.
void write_case(const std::string& dir, const Scene& s, const FlowField& flow, const CaseResult& r);

}  // namespace pamg::mps::hybrid

#pragma once
// Mixing measures at the outlet (REFERENCE.md): flow-weighted mean c = int u c dy / int u dy,
// variance sigma^2 = int u (c - cbar)^2 dy / int u dy, intensity of segregation
// I = sigma^2 / sigma0^2 with sigma0^2 = cbar (1 - cbar), mixing index M = 1 - sigma / sigma0.
//
// A grid method gives the profile directly (flux and c per outlet face). Particle methods give
// samples: each particle or walker that crosses the outlet carries a concentration (0 or 1 for
// a walker) and stands for an equal share of the flux, so crossings are flux-weighted by
// construction. Samples are binned across the outlet; the finite number per bin inflates the
// binned variance by the noise floor sum_k w_k s_k^2 / n_k, which is reported and subtracted.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace pamg::mps::hybrid {

struct OutletProfile {
  std::vector<double> y;       // bin or face centre
  std::vector<double> weight;  // flux through the bin (any common unit)
  std::vector<double> c;       // flux-weighted mean concentration
  std::vector<double> c_error; // standard error of c (0 for a grid method)
  std::vector<long long> count;  // samples in the bin (0 for a grid method)
};

struct MixingMeasures {
  double mean = 0.0;          // cbar
  double variance = 0.0;      // sigma^2, noise floor subtracted
  double segregation = 0.0;   // I
  double mixing_index = 0.0;  // M
  double mixing_index_error = 0.0;  // standard error of M (batches); 0 for a grid method
  double noise_floor = 0.0;   // sigma of the finite number per bin (0 for a grid method)
  long long samples = 0;
};

// From a profile (grid method, or binned samples with the noise floor subtracted).
MixingMeasures measure_profile(const OutletProfile& p);

// Samples crossing the outlet: height, concentration, a batch label (a walker group, or a
// time window) used for the standard error, and a weight: 1 for a crossing (it stands for an
// equal share of the flux), the normal velocity for a particle sampled in a slab before the
// outlet (a particle of equal volume carries the flux u l0 across the slab).
struct OutletSamples {
  std::vector<double> y, c, w;
  std::vector<int> batch;
  void add(double yy, double cc, int b, double ww = 1.0) {
    y.push_back(yy);
    c.push_back(cc);
    batch.push_back(b);
    w.push_back(ww);
  }
};

// Bins [y0, y1] into `bins` equal bins. Each bin's c is the weighted mean of its samples and
// its weight the sum of their weights (the count for crossings), or bin_flux[k] when given (the
// grid's outflow through the bin: biased when the samples cover the bins unevenly, as particle
// rows do; docs/mixing.md).
OutletProfile bin_samples(const OutletSamples& s, double y0, double y1, int bins,
                          int only_batch = -1, const std::vector<double>* bin_flux = nullptr);

// The measures of the binned samples, with mixing_index_error = the standard deviation of M
// over the batches / sqrt(batches).
MixingMeasures measure_samples(const OutletSamples& s, double y0, double y1, int bins, int batches,
                               const std::vector<double>* bin_flux = nullptr);

// Unbinned: every sample a point value of c (a hybrid particle; not a walker, whose 0/1 would
// read as unmixed), weighted by w: cbar = sum w c / sum w, sigma^2 = sum w (c - cbar)^2 / sum w,
// the continuous flow-weighted integral of REFERENCE.md evaluated at the samples, no partition
// and no noise floor. mixing_index_error from the batches as in measure_samples.
MixingMeasures measure_points(const OutletSamples& s, int batches);

// M on each of the partitions `bins` (the convergence of the binned measure in the bin count).
struct BinnedMixing {
  int bins = 0;
  MixingMeasures measures;
};
std::vector<BinnedMixing> bin_sweep(const OutletSamples& s, double y0, double y1,
                                    const std::vector<int>& bins, int batches);

// The samples as raw binary: n (int64), then y, c, w (n doubles each), batch (n int32).
// Throws pamg::Error when the file cannot be written.
void write_samples_binary(const std::string& path, const OutletSamples& s);

// A grid profile (per outlet face: centre y, flux, c; faces of equal width) averaged onto
// `bins` equal bins of [y0, y1] by overlap, flux-weighted: the common outlet partition.
OutletProfile rebin_profile(const OutletProfile& faces, double face_width, double y0, double y1,
                            int bins);

// Writes y, weight, c, c_error, count. Throws pamg::Error when the file cannot be written.
void write_profile_csv(const std::string& path, const OutletProfile& p);

}  // namespace pamg::mps::hybrid

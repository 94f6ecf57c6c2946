#include "hybrid/mixing.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "pamg/error.hpp"

namespace pamg::mps::hybrid {

MixingMeasures measure_profile(const OutletProfile& p) {
  MixingMeasures m;
  double wsum = 0.0, cw = 0.0, floor2 = 0.0;
  for (std::size_t k = 0; k < p.c.size(); ++k) {
    wsum += p.weight[k];
    cw += p.weight[k] * p.c[k];
    m.samples += p.count.empty() ? 0 : p.count[k];
  }
  if (!(wsum > 0.0)) throw Error("hybrid: the outlet profile carries no flux");
  m.mean = cw / wsum;
  double var = 0.0;
  for (std::size_t k = 0; k < p.c.size(); ++k) {
    const double d = p.c[k] - m.mean;
    var += p.weight[k] * d * d;
    floor2 += p.weight[k] * p.c_error[k] * p.c_error[k];
  }
  var /= wsum;
  floor2 /= wsum;
  m.noise_floor = std::sqrt(floor2);
  m.variance = std::max(var - floor2, 0.0);
  const double s0 = m.mean * (1.0 - m.mean);
  m.segregation = s0 > 0.0 ? m.variance / s0 : 0.0;
  m.mixing_index = 1.0 - std::sqrt(m.segregation);
  return m;
}

OutletProfile bin_samples(const OutletSamples& s, double y0, double y1, int bins, int only_batch,
                          const std::vector<double>* bin_flux) {
  if (bins < 1 || !(y1 > y0)) throw Error("hybrid: bad outlet bins");
  OutletProfile p;
  std::vector<double> sumw(bins, 0.0), sumw2(bins, 0.0), sum(bins, 0.0), sum2(bins, 0.0);
  std::vector<long long> n(bins, 0);
  const double dy = (y1 - y0) / bins;
  for (std::size_t q = 0; q < s.y.size(); ++q) {
    if (only_batch >= 0 && s.batch[q] != only_batch) continue;
    const int k = std::clamp(static_cast<int>((s.y[q] - y0) / dy), 0, bins - 1);
    const double wq = s.w.empty() ? 1.0 : s.w[q];
    sumw[k] += wq;
    sumw2[k] += wq * wq;
    sum[k] += wq * s.c[q];
    sum2[k] += wq * s.c[q] * s.c[q];
    ++n[k];
  }
  for (int k = 0; k < bins; ++k) {
    if (n[k] == 0 || !(sumw[k] > 0.0)) continue;
    const double mean = sum[k] / sumw[k];
    // Weighted variance within the bin; the standard error of its mean is s / sqrt(n_eff),
    // n_eff = (sum w)^2 / sum w^2 (the count for equal weights).
    const double neff = sumw[k] * sumw[k] / sumw2[k];
    const double s2 = neff > 1.0 ? std::max(sum2[k] / sumw[k] - mean * mean, 0.0) * neff / (neff - 1.0) : 0.0;
    p.y.push_back(y0 + (k + 0.5) * dy);
    p.weight.push_back(bin_flux ? (*bin_flux)[k] : sumw[k]);
    p.c.push_back(mean);
    p.c_error.push_back(neff > 1.0 ? std::sqrt(s2 / neff) : 0.0);
    p.count.push_back(n[k]);
  }
  return p;
}

MixingMeasures measure_samples(const OutletSamples& s, double y0, double y1, int bins, int batches,
                               const std::vector<double>* bin_flux) {
  if (s.y.empty()) throw Error("hybrid: no samples crossed the outlet");
  MixingMeasures m = measure_profile(bin_samples(s, y0, y1, bins, -1, bin_flux));
  if (batches > 1) {
    // Each batch holds 1/batches of the samples, so its bins hold fewer: its noise floor is
    // larger, and subtracted likewise.
    double sum = 0.0, sum2 = 0.0;
    int used = 0;
    for (int b = 0; b < batches; ++b) {
      const auto pb = bin_samples(s, y0, y1, bins, b, bin_flux);
      if (pb.c.empty()) continue;
      const double mb = measure_profile(pb).mixing_index;
      sum += mb;
      sum2 += mb * mb;
      ++used;
    }
    if (used > 1) {
      const double mean = sum / used;
      const double var = std::max(sum2 - used * mean * mean, 0.0) / (used - 1);
      m.mixing_index_error = std::sqrt(var / used);
    }
  }
  return m;
}

namespace {
// M of the samples taken as point values (only_batch < 0: all of them).
double point_mixing(const OutletSamples& s, int only_batch, MixingMeasures* out) {
  double wsum = 0.0, cw = 0.0;
  long long n = 0;
  for (std::size_t q = 0; q < s.y.size(); ++q) {
    if (only_batch >= 0 && s.batch[q] != only_batch) continue;
    const double wq = s.w.empty() ? 1.0 : s.w[q];
    wsum += wq;
    cw += wq * s.c[q];
    ++n;
  }
  if (!(wsum > 0.0)) return std::nan("");
  const double mean = cw / wsum;
  double var = 0.0;
  for (std::size_t q = 0; q < s.y.size(); ++q) {
    if (only_batch >= 0 && s.batch[q] != only_batch) continue;
    const double d = s.c[q] - mean;
    var += (s.w.empty() ? 1.0 : s.w[q]) * d * d;
  }
  var /= wsum;
  const double s0 = mean * (1.0 - mean);
  const double seg = s0 > 0.0 ? var / s0 : 0.0;
  if (out) {
    out->mean = mean;
    out->variance = var;
    out->segregation = seg;
    out->samples = n;
  }
  return 1.0 - std::sqrt(seg);
}
}  // namespace

MixingMeasures measure_points(const OutletSamples& s, int batches) {
  if (s.y.empty()) throw Error("hybrid: no samples crossed the outlet");
  MixingMeasures m;
  m.mixing_index = point_mixing(s, -1, &m);
  if (!std::isfinite(m.mixing_index)) throw Error("hybrid: the outlet samples carry no flux");
  double sum = 0.0, sum2 = 0.0;
  int used = 0;
  for (int b = 0; b < batches && batches > 1; ++b) {
    const double mb = point_mixing(s, b, nullptr);
    if (!std::isfinite(mb)) continue;
    sum += mb;
    sum2 += mb * mb;
    ++used;
  }
  if (used > 1) {
    const double mean = sum / used;
    m.mixing_index_error = std::sqrt(std::max(sum2 - used * mean * mean, 0.0) / (used - 1) / used);
  }
  return m;
}

std::vector<BinnedMixing> bin_sweep(const OutletSamples& s, double y0, double y1,
                                    const std::vector<int>& bins, int batches) {
  std::vector<BinnedMixing> out;
  for (int b : bins) out.push_back({b, measure_samples(s, y0, y1, b, batches)});
  return out;
}

void write_samples_binary(const std::string& path, const OutletSamples& s) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error("hybrid: cannot write " + path);
  const auto n = static_cast<std::int64_t>(s.y.size());
  std::vector<double> w = s.w;
  w.resize(s.y.size(), 1.0);
  f.write(reinterpret_cast<const char*>(&n), sizeof n);
  for (const std::vector<double>* v : {&s.y, &s.c, static_cast<const std::vector<double>*>(&w)})
    f.write(reinterpret_cast<const char*>(v->data()), static_cast<std::streamsize>(n * sizeof(double)));
  std::vector<std::int32_t> b(s.batch.begin(), s.batch.end());
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(n * sizeof(std::int32_t)));
  if (!f) throw Error("hybrid: writing " + path + " failed");
}

OutletProfile rebin_profile(const OutletProfile& faces, double face_width, double y0, double y1,
                            int bins) {
  if (bins < 1 || !(y1 > y0) || !(face_width > 0.0)) throw Error("hybrid: bad outlet bins");
  const double dy = (y1 - y0) / bins;
  OutletProfile p;
  for (int k = 0; k < bins; ++k) {
    const double a = y0 + k * dy, b = a + dy;
    double wsum = 0.0, cw = 0.0;
    for (std::size_t f = 0; f < faces.c.size(); ++f) {
      const double lo = faces.y[f] - 0.5 * face_width, hi = faces.y[f] + 0.5 * face_width;
      const double overlap = std::max(0.0, std::min(b, hi) - std::max(a, lo));
      const double wf = faces.weight[f] * overlap / face_width;  // flux uniform across a face
      wsum += wf;
      cw += wf * faces.c[f];
    }
    if (wsum <= 0.0) continue;
    p.y.push_back(a + 0.5 * dy);
    p.weight.push_back(wsum);
    p.c.push_back(cw / wsum);
    p.c_error.push_back(0.0);
    p.count.push_back(0);
  }
  return p;
}

void write_profile_csv(const std::string& path, const OutletProfile& p) {
  std::ofstream f(path);
  if (!f) throw Error("hybrid: cannot write " + path);
  f << "y,weight,c,c_error,count\n";
  f.precision(10);
  for (std::size_t k = 0; k < p.c.size(); ++k)
    f << p.y[k] << ',' << p.weight[k] << ',' << p.c[k] << ',' << p.c_error[k] << ','
      << (p.count.empty() ? 0 : p.count[k]) << '\n';
  if (!f) throw Error("hybrid: writing " + path + " failed");
}

}  // namespace pamg::mps::hybrid

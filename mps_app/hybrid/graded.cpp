#include "hybrid/graded.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <string>

#include <omp.h>

#include "pamg/error.hpp"

namespace pamg::mps::hybrid {

namespace pp = pamg::particles;

std::vector<Lane> inlet_lanes(double w, double l_max, double l_min, double band, double grading) {
  std::vector<Lane> lanes;
  if (!(l_max > 0.0) || !(l_min > 0.0) || !(grading > 1.0))
    throw Error("hybrid: inlet_lanes needs l_max, l_min > 0 and grading > 1");
  if (l_min >= l_max) {
    const int rows = static_cast<int>(std::lround(w / l_max));
    for (int m = 0; m < rows; ++m) lanes.push_back({(m + 0.5) * l_max, l_max});
    return lanes;
  }
  // The upper half, from the middle up: spacings, then edges.
  const double half = 0.5 * w;
  std::vector<double> s;
  double e = 0.0;
  while (e < std::min(band, half) || s.empty()) {
    s.push_back(l_min);
    e += l_min;
  }
  while (e < half && s.back() < l_max) {
    s.push_back(std::min(l_max, s.back() * grading));
    e += s.back();
  }
  if (e < half) {  // lanes of about l_max fill the rest; a sliver widens the last lane instead
    const double rest = half - e;
    if (rest < 0.5 * l_max) {
      s.back() += rest;
    } else {
      const int n = std::max(1, static_cast<int>(std::lround(rest / l_max)));
      for (int k = 0; k < n; ++k) s.push_back(rest / n);
    }
  } else {
    const double f = half / e;
    for (double& v : s) v *= f;
  }
  std::vector<Lane> upper;
  double edge = half;
  for (double v : s) {
    upper.push_back({edge + 0.5 * v, v});
    edge += v;
  }
  for (auto it = upper.rbegin(); it != upper.rend(); ++it) lanes.push_back({w - it->y, it->l});
  lanes.insert(lanes.end(), upper.begin(), upper.end());
  return lanes;
}

StreamFunction::StreamFunction(const FlowField& flow) : g_(flow.grid) {
  const auto& g = *g_;
  const int nx = g.nx(), ny = g.ny();
  const double h = g.h();
  const double unset = std::numeric_limits<double>::quiet_NaN();
  psi_.assign(static_cast<std::size_t>(nx + 1) * (ny + 1), unset);
  auto at = [&](int i, int j) -> double& { return psi_[static_cast<std::size_t>(j) * (nx + 1) + i]; };
  // Breadth first over the nodes, across the faces that are not inside the solid (the flow is
  // divergence-free to round-off, so the path does not matter).
  std::deque<std::pair<int, int>> queue{{0, 0}};
  at(0, 0) = 0.0;
  while (!queue.empty()) {
    const auto [i, j] = queue.front();
    queue.pop_front();
    const double p = at(i, j);
    auto visit = [&](int a, int b, double value) {
      if (a < 0 || b < 0 || a > nx || b > ny || !std::isnan(at(a, b))) return;
      at(a, b) = value;
      queue.emplace_back(a, b);
    };
    // Vertical edges cross u faces (i, j) / (i, j - 1); horizontal ones v faces (i, j) / (i - 1, j).
    if (j < ny && flow.u_kind[static_cast<std::size_t>(j) * (nx + 1) + i] != FaceKind::solid)
      visit(i, j + 1, p + flow.u_at(i, j) * h);
    if (j > 0 && flow.u_kind[static_cast<std::size_t>(j - 1) * (nx + 1) + i] != FaceKind::solid)
      visit(i, j - 1, p - flow.u_at(i, j - 1) * h);
    if (i < nx && flow.v_kind[static_cast<std::size_t>(j) * nx + i] != FaceKind::solid)
      visit(i + 1, j, p - flow.v_at(i, j) * h);
    if (i > 0 && flow.v_kind[static_cast<std::size_t>(j) * nx + i - 1] != FaceKind::solid)
      visit(i - 1, j, p + flow.v_at(i - 1, j) * h);
  }
  for (double& v : psi_)
    if (std::isnan(v)) v = 0.0;  // nodes inside the solid: never read
}

double StreamFunction::operator()(const Vec2g& p) const {
  const auto& g = *g_;
  const int nx = g.nx(), ny = g.ny();
  const double h = g.h();
  const double x = std::clamp(p[0], 0.0, g.length()), y = std::clamp(p[1], 0.0, g.height());
  const int i = std::min(static_cast<int>(x / h), nx - 1), j = std::min(static_cast<int>(y / h), ny - 1);
  const double a = x / h - i, b = y / h - j;
  auto at = [&](int ii, int jj) { return psi_[static_cast<std::size_t>(jj) * (nx + 1) + ii]; };
  return (1 - a) * (1 - b) * at(i, j) + a * (1 - b) * at(i + 1, j) + (1 - a) * b * at(i, j + 1) +
         a * b * at(i + 1, j + 1);
}

LaneSpacing::LaneSpacing(const std::vector<Lane>& lanes, const StreamFunction& psi) {
  for (const auto& ln : lanes) {
    psi_.push_back(psi(Vec2g(0.0, ln.y)));
    l_.push_back(ln.l);
  }
  for (std::size_t k = 1; k < psi_.size(); ++k)
    if (!(psi_[k] > psi_[k - 1])) throw Error("hybrid: the inlet's stream function is not increasing");
}

double LaneSpacing::at(double psi) const {
  if (psi <= psi_.front()) return l_.front();
  if (psi >= psi_.back()) return l_.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(psi_.begin(), psi_.end(), psi) - psi_.begin());
  const double t = (psi - psi_[k - 1]) / (psi_[k] - psi_[k - 1]);
  return (1 - t) * l_[k - 1] + t * l_[k];
}

void graded_lattice(const ChannelGrid& g, const LaneSpacing& spacing, const StreamFunction& psi,
                    double l_max, double l_min, double x_end, std::vector<Vec2g>& x,
                    std::vector<double>& l) {
  const double L = g.length(), w = g.params().width, r = std::sqrt(2.0);
  std::vector<double> levels{l_max};
  while (levels.back() > l_min * 1.0001) levels.push_back(std::max(l_min, levels.back() / r));
  // The level nearest a target spacing in ratio (each point belongs to exactly one level).
  auto nearest = [&](double t) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < levels.size(); ++k)
      if (std::abs(std::log(t / levels[k])) < std::abs(std::log(t / levels[best]))) best = k;
    return best;
  };
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const double s = levels[k];
    const int na = static_cast<int>(std::floor(x_end / s)), nb = static_cast<int>(std::round(g.height() / s));
    for (int b = 0; b < nb; ++b)
      for (int a = 0; a < na; ++a) {
        const Vec2g q((a + 0.5) * s, (b + 0.5) * s);
        const bool in = q[0] >= L ? q[1] < w : g.fluid_at(q[0], q[1]);
        if (!in) continue;
        const double t = spacing.at(psi(q));
        if (nearest(t) != k) continue;
        x.push_back(q);
        l.push_back(t);
      }
  }
}

void lane_start(std::span<const Lane> lanes, std::span<const double> lane_u,
                std::span<const double> x_first, double x_end, double dt_trace,
                const std::function<void(std::span<const Vec2g>, std::span<Vec2g>)>& vel,
                const std::function<void(Vec2g&, const Vec2g&)>& move, std::vector<Vec2g>& x,
                std::vector<double>& l, std::vector<int>& lane_of) {
  const std::size_t n = lanes.size();
  if (lane_u.size() != n || x_first.size() != n)
    throw Error("hybrid: lane_start needs a velocity and a first position per lane");
  if (!(dt_trace > 0.0)) throw Error("hybrid: lane_start needs a positive trace step");
  for (std::size_t m = 0; m < n; ++m)
    if (!(lane_u[m] > 0.0))
      throw Error("hybrid: lane_start: lane " + std::to_string(m) + " at y = " +
                  std::to_string(lanes[m].y) + " has no inflow");
  // All lanes' heads traced together (one velocity batch per step); a head leaves the batch at
  // x_end, or after a bound of steps (a head caught where the flow stalls).
  std::vector<std::size_t> active(n);
  // Per step the active heads (h), their velocity (a), the Euler trial point and its velocity (b).
  std::vector<Vec2g> head(n), h(n), a(n), trial(n), b(n);
  std::vector<long long> k(n, 0);  // the next particle's index on each lane
  for (std::size_t m = 0; m < n; ++m) {
    active[m] = m;
    head[m] = Vec2g(x_first[m], lanes[m].y);
  }
  const long long max_steps = 10000000LL / static_cast<long long>(std::max<std::size_t>(n, 1)) + 100000;
  double t = 0.0;
  for (long long s = 0; s < max_steps && !active.empty(); ++s) {
    const std::size_t na = active.size();
    for (std::size_t q = 0; q < na; ++q) h[q] = head[active[q]];
    vel(std::span<const Vec2g>(h.data(), na), std::span<Vec2g>(a.data(), na));
    for (std::size_t q = 0; q < na; ++q) trial[q] = h[q] + dt_trace * a[q];
    vel(std::span<const Vec2g>(trial.data(), na), std::span<Vec2g>(b.data(), na));
    std::size_t keep = 0;
    for (std::size_t q = 0; q < na; ++q) {
      const std::size_t m = active[q];
      Vec2g next = h[q];
      move(next, 0.5 * dt_trace * (a[q] + b[q]));
      const double tau = lanes[m].l / lane_u[m];
      // Every emission time k tau in [t, t + dt_trace): between the two trace points.
      for (double te = k[m] * tau; te < t + dt_trace; te = (++k[m]) * tau) {
        const Vec2g p = h[q] + ((te - t) / dt_trace) * (next - h[q]);
        if (p[0] >= x_end) break;
        x.push_back(p);
        l.push_back(lanes[m].l);
        lane_of.push_back(static_cast<int>(m));
      }
      head[m] = next;
      if (next[0] < x_end) active[keep++] = m;
    }
    active.resize(keep);
    t += dt_trace;
  }
}

namespace {
// d's part along u plus `keep` of the part across it (zero along where u = 0).
Vec2g project_one(const Vec2g& d, const Vec2g& u, double keep) {
  const double u2 = u.squaredNorm();
  const Vec2g along = u2 > 0.0 ? Vec2g(d.dot(u) / u2 * u) : Vec2g(Vec2g::Zero());
  return along + keep * (d - along);
}
}  // namespace

void project_on_flow(std::span<Vec2g> d, std::span<const Vec2g> u, double keep_across) {
  if (d.size() > u.size()) throw Error("hybrid: project_on_flow needs a velocity per shift");
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = project_one(d[i], u[i], keep_across);
}

void project_on_flow(std::span<Vec2g> d, std::span<const Vec2g> u, std::span<const double> c,
                     double keep_across, double keep_far) {
  if (d.size() > u.size() || d.size() > c.size())
    throw Error("hybrid: project_on_flow needs a velocity and a concentration per shift");
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double ci = std::clamp(c[i], 0.0, 1.0), q = 1.0 - 4.0 * ci * (1.0 - ci);
    d[i] = project_one(d[i], u[i], keep_across + (keep_far - keep_across) * q * q);
  }
}

// Counting sort of the points by cell (as NeighborSearch's bin); the cell count is capped so
// that a sparse layout keeps memory O(n) (the cells grow by 1.25 until it fits).
void GradedSearch::bin(std::span<const Vec2g> x, double cell) {
  const std::size_t n = x.size();
  Vec2g lo = x[0], hi = x[0];
  for (const auto& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double cap = std::max(8.0 * static_cast<double>(n), 65536.0);
  cell_ = cell;
  for (;;) {
    const double cells = (std::floor((hi[0] - lo[0]) / cell_) + 1.0) * (std::floor((hi[1] - lo[1]) / cell_) + 1.0);
    if (cells <= cap) break;
    cell_ *= 1.25;
  }
  origin_ = lo;
  for (int k = 0; k < 2; ++k) dims_[k] = static_cast<long>(std::floor((hi[k] - lo[k]) / cell_)) + 1;
  const long total = dims_[0] * dims_[1];
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const long a = std::clamp(static_cast<long>((x[i][0] - origin_[0]) / cell_), 0L, dims_[0] - 1);
    const long b = std::clamp(static_cast<long>((x[i][1] - origin_[1]) / cell_), 0L, dims_[1] - 1);
    cell_of_[i] = b * dims_[0] + a;
  }
  cell_start_.assign(static_cast<std::size_t>(total) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (long c = 0; c < total; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  std::vector<offset_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = static_cast<index_t>(i);
}

pp::NeighborList GradedSearch::build(std::span<const Vec2g> x, std::span<const double> radius,
                                     std::size_t rows) {
  if (radius.size() < rows) throw Error("hybrid: GradedSearch needs a radius per row");
  pp::NeighborList out;
  out.rows = out.cols = static_cast<index_t>(x.size());
  out.row_ptr.assign(x.size() + 1, 0);
  if (rows == 0) return out;
  double rmin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < rows; ++i) {
    if (!(radius[i] > 0.0) || !std::isfinite(radius[i]))
      throw Error("hybrid: GradedSearch: radius " + std::to_string(radius[i]) + " of point " +
                  std::to_string(i) + " is not positive and finite");
    rmin = std::min(rmin, radius[i]);
  }
  bin(x, rmin);
  // Each thread collects a contiguous block of rows in its own buffer, then copies it to its
  // place once the offsets are known (rows do not depend on the thread count).
#pragma omp parallel
  {
    const int nt = omp_get_num_threads(), id = omp_get_thread_num();
#pragma omp single
    if (buffers_.size() < static_cast<std::size_t>(nt)) buffers_.resize(nt);
    const std::size_t b = rows * id / nt, e = rows * (id + 1) / nt;
    auto& local = buffers_[id];
    local.clear();
    for (std::size_t i = b; i < e; ++i) {
      const std::size_t first = local.size();
      const double r = radius[i], r2 = r * r;
      const Vec2g xi = x[i];
      long c0[2], c1[2];
      for (int k = 0; k < 2; ++k) {
        c0[k] = std::max(0L, static_cast<long>(std::floor((xi[k] - r - origin_[k]) / cell_)));
        c1[k] = std::min(dims_[k] - 1, static_cast<long>(std::floor((xi[k] + r - origin_[k]) / cell_)));
      }
      for (long yb = c0[1]; yb <= c1[1]; ++yb) {  // the cells of one x-run are one range
        const offset_t q0 = cell_start_[yb * dims_[0] + c0[0]], q1 = cell_start_[yb * dims_[0] + c1[0] + 1];
        std::size_t end = local.size();
        local.resize(end + static_cast<std::size_t>(q1 - q0));
        for (offset_t q = q0; q < q1; ++q) {
          const index_t j = sorted_[q];
          local[end] = j;
          end += ((x[j] - xi).squaredNorm() < r2 && static_cast<std::size_t>(j) != i) ? 1 : 0;
        }
        local.resize(end);
      }
      std::sort(local.begin() + static_cast<std::ptrdiff_t>(first), local.end());
      out.row_ptr[i + 1] = static_cast<offset_t>(local.size() - first);
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < x.size(); ++i) out.row_ptr[i + 1] += out.row_ptr[i];
      out.col.resize(static_cast<std::size_t>(out.row_ptr.back()));
    }
    std::copy(local.begin(), local.end(), out.col.begin() + out.row_ptr[b]);
  }
  return out;
}

}  // namespace pamg::mps::hybrid

#include "tank/torque.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "pamg/error.hpp"

namespace pamg::mps::tank {

// The stress integration itself is flow::wall_stress (2D and 3D; the cylinder's drag uses it
// too): this keeps the tank's names and its torque-only result.
Torque wall_torque(const pp::Walls<3>& walls, std::span<const index_t> polygons, std::span<const pp::Vec<3>> x,
                   std::span<const pp::Vec<3>> u, std::span<const double> p, const TorqueOptions& o) {
  const auto s = flow::wall_stress<3>(walls, polygons, x, u, p, o);
  Torque t;
  t.pressure = s.pressure_torque;
  t.viscous = s.viscous_torque;
  t.total = s.torque;
  t.area = s.area;
  t.skipped_area = s.skipped_area;
  t.dry_area = s.dry_area;
  t.points = s.points;
  return t;
}

double power(double speed, double drive_torque) { return 2.0 * std::numbers::pi * speed * drive_torque; }

double power_number(double power, double density, double speed, double diameter) {
  return power / (density * std::pow(speed, 3) * std::pow(diameter, 5));
}

SteadyTorque::SteadyTorque(double tolerance, double window) : tolerance_(tolerance), window_(window) {
  if (!(tolerance > 0.0)) throw Error("tank: the steady-torque tolerance must be positive");
  if (!(window > 0.0 && window <= 1.0)) throw Error("tank: the steady-torque window must be in (0, 1] revolution");
}

void SteadyTorque::add(double revolutions, double torque) {
  if (!rev_.empty() && !(revolutions > rev_.back()))
    throw Error("tank: SteadyTorque::add needs increasing revolutions");
  rev_.push_back(revolutions);
  torque_.push_back(torque);
}

double SteadyTorque::mean(double from, double to) const {
  double sum = 0.0;
  long n = 0;
  for (std::size_t k = 0; k < rev_.size(); ++k)
    if (rev_[k] > from && rev_[k] <= to) sum += torque_[k], ++n;
  return n > 0 ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

double SteadyTorque::change() const {
  const double inf = std::numeric_limits<double>::infinity();
  if (rev_.empty() || rev_.back() - rev_.front() < 1.0 + window_ - 1e-9) return inf;
  const double end = rev_.back();
  const double now = mean(end - window_, end), before = mean(end - 1.0 - window_, end - 1.0);
  if (!std::isfinite(now) || !std::isfinite(before)) return inf;
  if (now == 0.0) return before == 0.0 ? 0.0 : inf;
  return std::abs(now - before) / std::abs(now);
}

}  // namespace pamg::mps::tank

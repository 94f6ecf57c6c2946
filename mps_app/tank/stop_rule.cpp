#include "tank/stop_rule.hpp"

#include <cmath>
#include <cstdio>

namespace pamg::mps::tank {

namespace {
std::string format(const char* fmt, double a, double b, double c, double d) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}
}  // namespace

StopDecision quasi_static_stop(const Scene& s, int n, double torque_change, double residual) {
  const bool anderson = s.qs_acceleration == "anderson";
  const bool residual_ok = residual < s.qs_residual_tolerance;
  const bool torque_ok = anderson || torque_change < s.qs_tolerance;  // NaN and inf fail
  StopDecision d;
  d.converged = n >= s.qs_min_steps && residual_ok && torque_ok;
  d.last = d.converged || n >= s.qs_max_steps;
  const std::string numbers =
      anderson ? format("residual %.3g (residual_tolerance %.3g)", residual, s.qs_residual_tolerance, 0, 0)
               : format("torque change over 10 steps %.3g (tolerance %.3g), residual %.3g (residual_tolerance %.3g)",
                        torque_change, s.qs_tolerance, residual, s.qs_residual_tolerance);
  if (d.converged)
    d.reason = (anderson ? "converged: " : "converged, torque and residual within their tolerances: ") + numbers;
  else if (d.last)
    d.reason = "max_steps reached, not converged: " + numbers;
  return d;
}

}  // namespace pamg::mps::tank

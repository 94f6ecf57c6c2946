#pragma once
// The moving run's second route to the drive torque (session 13): the frozen run's control
// cylinders (tank/control_torque.hpp) with what a liquid in motion adds. For the liquid inside
// r < R the angular momentum balance about z is
//   drive = control.drive + convective + dL/dt,
// control.drive the stress route (- integral r sigma_{theta r} dS plus the bottom and lid inside
// R), convective = integral rho r u_theta u_r dS the angular momentum the flow carries out
// through r = R (zero in Stokes flow, not at Re = 1), L the liquid's angular momentum inside R.
// Over a period of a periodic flow dL/dt averages to zero, so the mean of control.drive +
// convective over a revolution is the mean drive torque, with no value on the thin plates.
#include <vector>

#include "tank/control_torque.hpp"

namespace pamg::mps::tank {

struct MovingControl {
  ControlTorque stress;
  double convective = 0.0;        // N m: the shell mean of rho r u_theta u_r times 2 pi R H
  double angular_momentum = 0.0;  // kg m^2/s: sum of rho l0^3 r u_theta over the particles at r < R
};

// At the two radii of control_radii(s), from the state's liquid (walls where they are now).
std::vector<MovingControl> moving_control(const Scene& s, const TankState& state);

}  // namespace pamg::mps::tank

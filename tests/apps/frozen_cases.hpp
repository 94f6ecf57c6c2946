#pragma once
// The 2D frozen-march cases of the stabilised-step tests (test_anderson.cpp,
// test_consistent_increment.cpp): a closed box round a turning 12-gon (the smallest stirred
// vessel), circular Couette flow between 48-gons (a smooth case with an exact Stokes solution),
// and the step's Jacobian built column by column from the step itself.
#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <vector>

#include "flow/frozen.hpp"
#include "pamg/particles/walls.hpp"

namespace frozen_cases {

namespace flow = pamg::mps::flow;

// The frozen incremental Stokes step of the 2D cases below: unit density and viscosity, a
// closed vessel, dt given in units of l0^2 / nu.
inline flow::FlowParams<2> frozen_stokes_params(double l0, double dt) {
  flow::FlowParams<2> fp;
  fp.spacing = l0;
  fp.rho = 1.0;
  fp.nu = 1.0;
  fp.dt = dt * l0 * l0;
  fp.free_surface = false;
  fp.incremental = true;
  return fp;
}

struct StirredBox {
  pamg::particles::Walls<2> walls;
  std::vector<flow::Vec<2>> x;
  flow::FlowParams<2> fp;
  std::vector<std::uint8_t> reference;
  std::vector<double> weight;  // velocities by the rim speed U, pressures by mu U / l0
  StirredBox(int m, double dt) {
    namespace pp = pamg::particles;
    const double l0 = 1.0 / m;
    pp::add_box<2>(walls, {{0, 0}, {1, 1}}, true);
    pp::RigidMotion<2> spin;
    spin.centre = flow::Vec<2>(0.5, 0.5);
    spin.omega = 1.0;
    const int body = walls.add_body(spin);
    pp::add_cylinder<2>(walls, spin.centre, 0.2, 12, false, body);
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        const flow::Vec<2> p((i + 0.5) * l0, (j + 0.5) * l0);
        if ((p - spin.centre).norm() > 0.2 + 0.5 * l0) x.push_back(p);
      }
    fp = frozen_stokes_params(l0, dt);
    reference.assign(x.size(), 0);
    reference[x.size() - 1] = 1;  // the corner farthest from the first particle
    const double U = 0.2;
    weight.assign(3 * x.size(), 1.0 / U);
    for (std::size_t i = 2; i < weight.size(); i += 3) weight[i] = l0 / (fp.rho * fp.nu * U);
  }
  flow::FlowSolver<2> solver() const {
    flow::FlowSolver<2> s(walls, fp, x, std::vector<flow::Vec<2>>(x.size(), flow::Vec<2>::Zero()));
    s.set_pressure_outlet(reference);
    return s;
  }
};


struct Couette {
  static constexpr double r1 = 0.2, r2 = 0.45;
  pamg::particles::Walls<2> walls;
  std::vector<flow::Vec<2>> x;
  flow::FlowParams<2> fp;
  std::vector<std::uint8_t> reference;
  std::vector<double> weight;
  Couette(int m, double dt, double theta) {
    namespace pp = pamg::particles;
    const double l0 = 1.0 / m;
    const flow::Vec<2> centre(0.5, 0.5);
    pp::add_cylinder<2>(walls, centre, r2, 48, true);
    pp::RigidMotion<2> spin;
    spin.centre = centre;
    spin.omega = 1.0;
    const int body = walls.add_body(spin);
    pp::add_cylinder<2>(walls, centre, r1, 48, false, body);
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        const flow::Vec<2> p((i + 0.5) * l0, (j + 0.5) * l0);
        const double r = (p - centre).norm();
        if (r > r1 + 0.5 * l0 && r < r2 - 0.5 * l0) x.push_back(p);
      }
    fp = frozen_stokes_params(l0, dt);
    fp.pressure_keep = theta;
    reference.assign(x.size(), 0);
    reference[0] = 1;
    weight.assign(3 * x.size(), 1.0);
  }
  flow::FlowSolver<2> solver() const {
    flow::FlowSolver<2> s(walls, fp, x, std::vector<flow::Vec<2>>(x.size(), flow::Vec<2>::Zero()));
    s.set_pressure_outlet(reference);
    return s;
  }
  // rms of (u - exact) over the particles, by the rim speed omega r1.
  double error(const Eigen::VectorXd& s) const {
    const double a = -r1 * r1 / (r2 * r2 - r1 * r1), b = r1 * r1 * r2 * r2 / (r2 * r2 - r1 * r1);
    double e2 = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const flow::Vec<2> d = x[i] - flow::Vec<2>(0.5, 0.5);
      const double r = d.norm(), ut = a * r + b / r;
      const flow::Vec<2> exact(-d.y() / r * ut, d.x() / r * ut);
      const auto k = static_cast<Eigen::Index>(3 * i);
      e2 += (flow::Vec<2>(s[k], s[k + 1]) - exact).squaredNorm();
    }
    return std::sqrt(e2 / static_cast<double>(x.size())) / r1;
  }
};

// The step's Jacobian J and its constant c (the step is affine on the frozen layout), in the
// weighted coordinates, built column by column from the step itself.
struct BoxJacobian {
  Eigen::MatrixXd J;
  Eigen::VectorXd c;
};
template <class Box>
BoxJacobian jacobian(const Box& box) {
  const std::size_t n = box.weight.size();
  auto s = box.solver();
  auto step = [&](const std::vector<double>& w) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = w[i] / box.weight[i];
    flow::set_frozen_state<2>(s, box.x, x);
    flow::frozen_step<2>(s, box.x);
    auto g = flow::frozen_state<2>(s);
    for (std::size_t i = 0; i < n; ++i) g[i] *= box.weight[i];
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(n)));
  };
  BoxJacobian r;
  r.c = step(std::vector<double>(n, 0.0));
  r.J.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<double> e(n, 0.0);
    e[k] = 1.0;
    r.J.col(static_cast<Eigen::Index>(k)) = step(e) - r.c;
  }
  return r;
}

// The stabilised step on the box (test_anderson.cpp, StabilisedStep...): J's eigenvalues above 1,
// the largest |lambda|, cond(I - J), the fixed point's mid-gap swirl (mean u_theta over
// 0.3 < r < 0.4, by the rim speed), the plain march's at step 50, and its error after 300.
struct BoxSpectrum {
  int above = 0;
  double largest = 0.0, cond = 0.0, swirl = 0.0, plateau = 0.0, plain_error = 0.0;
};
inline double mid_gap_swirl(const StirredBox& box, const Eigen::VectorXd& s) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < box.x.size(); ++i) {
    const flow::Vec<2> d = box.x[i] - flow::Vec<2>(0.5, 0.5);
    const double r = d.norm();
    if (r < 0.3 || r > 0.4) continue;
    const auto k = static_cast<Eigen::Index>(3 * i);
    sum += (-d.y() * s[k] + d.x() * s[k + 1]) / r;  // weighted: u / U already
    ++count;
  }
  return sum / count;
}
inline BoxSpectrum spectrum(const StirredBox& box) {
  const auto [J, c] = jacobian(box);
  const auto n = J.rows();
  BoxSpectrum r;
  const Eigen::VectorXcd eig = J.eigenvalues();
  for (Eigen::Index i = 0; i < n; ++i) r.above += std::abs(eig[i]) > 1.0;
  r.largest = eig.cwiseAbs().maxCoeff();
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n) - J;
  const Eigen::VectorXd sv = M.jacobiSvd().singularValues();
  r.cond = sv.maxCoeff() / sv.minCoeff();
  const Eigen::VectorXd fixed = M.partialPivLu().solve(c);
  r.swirl = mid_gap_swirl(box, fixed);
  Eigen::VectorXd plain = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < 300; ++k) {
    plain = J * plain + c;
    if (k == 49) r.plateau = mid_gap_swirl(box, plain);
  }
  r.plain_error = (plain - fixed).norm() / fixed.norm();
  return r;
}

inline BoxSpectrum spectrum(double theta, int m = 10, bool consistent = false) {
  StirredBox box(m, 1.6);
  box.fp.pressure_keep = theta;
  box.fp.consistent_increment = consistent;
  return spectrum(box);
}

}  // namespace frozen_cases

#include "tank/quasi_static_modes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>

#include "flow/keep_rows.hpp"
#include "pamg/error.hpp"
#include "pamg/particles/mirrors.hpp"

namespace pamg::mps::tank {

double write_quasi_static_modes(const Scene& s, const TankState& st, flow::FlowSolver<3>& solver,
                                const std::vector<pp::Vec<3>>& layout, const std::vector<double>& weight,
                                const std::vector<double>& start, int angle_index, const std::string& out,
                                bool progress) {
  std::vector<double> y(start.size());
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = start[i] * weight[i];
  const auto modes = flow::frozen_modes<3>(solver, layout, weight, y, s.qs_modes);
  // Distances (in l0) from the particles' own mirrors, as the solver makes them.
  const pp::MirrorWalls<3> mw(st.geometry.walls, s.radius * st.spacing);
  const auto mirrors = mw.generate(layout);
  auto impeller = flow::wall_distance<3>(st.geometry.walls, mirrors, layout, true);
  auto any = flow::wall_distance<3>(st.geometry.walls, mirrors, layout, false);
  for (auto& d : impeller) d /= st.spacing;
  for (auto& d : any) d /= st.spacing;
  const std::vector<double> limits{1.0, 2.0, 3.0, s.radius};
  char name[64];
  std::snprintf(name, sizeof name, "/modes_angle_%02d.csv", angle_index);
  std::ofstream csv(out + name);
  if (!csv) throw Error("tank: cannot write '" + out + name + "'");
  csv.precision(8);
  csv << "rank,re,im,abs,residual,pressure_share,impeller_1l0,impeller_2l0,impeller_3l0,impeller_radius,"
         "wall_1l0,wall_2l0,wall_3l0,wall_radius,largest_r,largest_z,largest_impeller_l0\n";
  for (int k = 0; k < modes.steps; ++k) {
    const auto at_imp = flow::mode_place(3, modes.vectors.col(k), impeller, limits);
    const auto at_any = flow::mode_place(3, modes.vectors.col(k), any, limits);
    const auto& xl = layout[at_imp.largest];
    csv << k << ',' << modes.values[k].real() << ',' << modes.values[k].imag() << ',' << std::abs(modes.values[k])
        << ',' << modes.residuals[k] << ',' << at_imp.pressure;
    for (double w : at_imp.within) csv << ',' << w;
    for (double w : at_any.within) csv << ',' << w;
    csv << ',' << xl.head<2>().norm() << ',' << xl[2] << ',' << impeller[at_imp.largest] << '\n';
    if (progress && k < 8)
      std::fprintf(stderr, "tank quasi-static modes: %d  lambda %.5f %+.5fi (|%.5f|, residual %.2e)  pressure %.3f  "
                   "within 1/2/3/%.1f l0 of the impeller %.3f %.3f %.3f %.3f, of any wall %.3f %.3f %.3f %.3f\n", k,
                   modes.values[k].real(), modes.values[k].imag(), std::abs(modes.values[k]), modes.residuals[k],
                   at_imp.pressure, s.radius, at_imp.within[0], at_imp.within[1], at_imp.within[2], at_imp.within[3],
                   at_any.within[0], at_any.within[1], at_any.within[2], at_any.within[3]);
  }
  if (modes.steps > 0) {
    // The largest pair's particles of largest share.
    const Eigen::VectorXcd x = modes.vectors.col(0);
    std::vector<double> share(layout.size()), pshare(layout.size());
    for (std::size_t i = 0; i < layout.size(); ++i) {
      for (int c = 0; c < 4; ++c) share[i] += std::norm(x[static_cast<Eigen::Index>(4 * i + c)]);
      pshare[i] = std::norm(x[static_cast<Eigen::Index>(4 * i + 3)]);
    }
    std::vector<std::size_t> order(layout.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    const std::size_t top = std::min<std::size_t>(500, order.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(top), order.end(),
                      [&](auto a, auto b) { return share[a] > share[b]; });
    std::snprintf(name, sizeof name, "/mode_top_angle_%02d.csv", angle_index);
    std::ofstream top_csv(out + name);
    top_csv.precision(6);
    top_csv << "x,y,z,share,pressure_share,impeller_l0,wall_l0\n";
    for (std::size_t q = 0; q < top; ++q) {
      const auto i = order[q];
      top_csv << layout[i][0] << ',' << layout[i][1] << ',' << layout[i][2] << ',' << share[i] << ',' << pshare[i]
              << ',' << impeller[i] << ',' << any[i] << '\n';
    }
  }
  return modes.steps > 0 ? std::abs(modes.values[0]) : 0.0;
}

}  // namespace pamg::mps::tank

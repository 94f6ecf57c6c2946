#pragma once
// The standard stirred tank as convex polygons (REFERENCE.md proportions through tank::Scene):
// body 0 = the tank (cylinder of `tank_sides` facets, flat bottom, flat top) and its baffles;
// body 1 = the impeller (disk, hub, shaft, blades), rotating at omega = 2 pi N about the z axis.
// Normals point into the liquid. The solids (baffles, disk, hub, shaft, blades) are also kept
// as sets of half-spaces, which is what filling the liquid with particles needs.
//
// Baffles reach from the bottom to the top; their faces on the bottom, the top and the wall
// are left out (no liquid sees them), so a baffle is 3 polygons. The shaft starts at the disk's
// mid-plane inside the hub and ends at the top, without caps.
#include <string>
#include <vector>

#include "pamg/particles/walls.hpp"
#include "tank/scene.hpp"

namespace pamg::mps::tank {

namespace pp = pamg::particles;

// A convex solid: x is inside when normal_k . x < offset_k for every k (outward normals).
struct ConvexSolid {
  std::string name;
  int body = 0;
  std::vector<Eigen::Vector3d> normal;
  std::vector<double> offset;
  // max_k (n_k . x - d_k): negative inside; outside, a lower bound of the distance to the solid.
  double signed_distance(const Eigen::Vector3d& x) const;
};

// A named run of polygons [first, last) of one body.
struct Part {
  std::string name;
  index_t first = 0;
  index_t last = 0;
  int body = 0;
};

struct TankGeometry {
  pp::Walls<3> walls;
  int impeller_body = 1;
  index_t top_polygon = -1;      // the lid (or the slip plane)
  std::vector<Part> parts;       // tank, baffle 0.., disk, hub, shaft, blade 0..
  std::vector<ConvexSolid> solids;  // in the frame of their body at angle 0
  double tank_radius = 0.0;      // of the circle through the facets' vertices
  double height = 0.0;           // H
  double impeller_angle = 0.0;   // how far the impeller has turned (rad)

  // Polygons the torque acts on: every polygon of the impeller body (disk, hub, shaft, blades).
  std::vector<index_t> impeller_polygons() const;
  // Turns the impeller (and any other moving body) by its motion over dt.
  void advance(double dt);
  // Signed distance of x to the nearest wall: positive in the liquid. Tank side: the distance
  // to the nearest facet plane; solids: ConvexSolid::signed_distance in the body's current frame.
  double clearance(const Eigen::Vector3d& x) const;
  // The same, with the direction that increases it fastest (the limiting plane's normal, into
  // the liquid).
  double clearance(const Eigen::Vector3d& x, Eigen::Vector3d& direction) const;
  // x moved along those directions until it is at least `min` from every wall (a few passes:
  // a particle that a blade swept into, or that crossed a wall in a step, is put back in the
  // liquid). Returns x itself when it already is.
  Eigen::Vector3d push_out(const Eigen::Vector3d& x, double min) const;
  // The part a polygon belongs to.
  const Part& part_of(index_t polygon) const;

  // A geometry that has handed out references (MirrorWalls keeps a pointer to `walls`) must
  // not move; TankGeometry is built in place by build_tank and kept where it is.
  TankGeometry() = default;
  TankGeometry(const TankGeometry&) = delete;
  TankGeometry& operator=(const TankGeometry&) = delete;
};

// Builds the tank of a validated scene into g (which must be freshly constructed).
void build_tank(const Scene& s, TankGeometry& g);

// Liquid particles on a cubic lattice of spacing l0 (cell centres, the lattice centred on the
// axis), kept where they are at least min_clearance from every wall.
// offset: the lattice's x and y planes at (i + offset) l0. At 0.5 (the moving run's) the baffles'
// mid-planes x = 0, y = 0 fall between two planes, whose particles sit 0.33 l0 from the faces at
// 3e4 and are removed by the clearance: the liquid's first row is then 1.33 l0 from a baffle and
// 2.7 l0 from its mirrors. At 0 the mid-planes are lattice planes (their particles inside the
// plate), and the first row sits (1 - thickness/2) from each face (docs/tank.md, session 9).
std::vector<pp::Vec<3>> fill_liquid(const TankGeometry& g, double l0, double min_clearance, double offset = 0.5);

// OBJ of the polygons, one `o` object per body (tank, impeller), read back by read_obj<3>.
void write_obj(const std::string& path, const pp::Walls<3>& walls);

}  // namespace pamg::mps::tank

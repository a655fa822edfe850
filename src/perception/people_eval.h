// People-map evaluation on a seeded tour of a simulator world (people_map_eval tool, the
// perception_sim_test case, docs/perception.md): the robot (camera 1.0 m high, level) turns on
// the spot at stations across the floor, 10 deg per frame, 0.5 s per frame; colour + SGBM
// depth feed PeopleMap with the true camera pose and the world's true grid as the static map.
// Groups = the standing people linked by < 1.5 m, at their mean position.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "perception/people_map.h"
#include "perception/stereo_depth.h"

namespace sigma {
namespace perception {

struct PeopleEvalOptions {
  std::string world;
  std::vector<Eigen::Vector2d> stations;  // empty: a 3 x 3 lattice over the floor's inner half
  int headings = 36;                      // frames per station
  unsigned seed = 0;
  bool stereo = true;
  PeopleMapParams params;
  std::string grid_out;                   // if set: the final P_p as a PGM here
};

struct PeopleEvalResult {
  int frames = 0, groups = 0, clusters = 0, clusters_on_obstacles = 0;
  double max_group_error_m = 0, mean_group_error_m = 0;
  double ms_per_update = 0;
  std::vector<Eigen::Vector2d> group_positions, cluster_positions;
  std::string json(const PeopleEvalOptions& o) const;
};

PeopleEvalResult evaluatePeopleMap(const PeopleEvalOptions& o);

}  // namespace perception
}  // namespace sigma

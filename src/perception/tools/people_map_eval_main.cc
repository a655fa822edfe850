// people_map_eval: builds the people map on a seeded tour of a simulator world and prints one
// JSON line (groups, clusters, the largest group-to-cluster distance, clusters on obstacles,
// ms per update; perception/people_eval.h).
//   rosrun sigma_robot people_map_eval --world reception [--seed S] [--headings 36]
//       [--true-depth] [--out people_map.pgm] [--max-range M] [--merge-distance M] [--smooth M]
//       [--cluster-threshold P]
#include <cstdlib>
#include <iostream>
#include <string>

#include <ros/package.h>

#include "common/cli_args.h"
#include "perception/people_eval.h"

int main(int argc, char** argv) {
  sigma::perception::PeopleEvalOptions o;
  std::string world = "reception";
  try {
    for (sigma::ArgCursor a(argc, argv); a.next();) {
      const std::string f = a.flag();
      if (f == "--world") world = a.value();
      else if (f == "--seed") o.seed = static_cast<unsigned>(std::stoul(a.value()));
      else if (f == "--headings") o.headings = std::stoi(a.value());
      else if (f == "--true-depth") o.stereo = false;
      else if (f == "--out") o.grid_out = a.value();
      else if (f == "--max-range") o.params.max_range = std::stod(a.value());
      else if (f == "--merge-distance") o.params.merge_distance = std::stod(a.value());
      else if (f == "--smooth") o.params.smooth_sigma = std::stod(a.value());
      else if (f == "--cluster-threshold") o.params.cluster_threshold = std::stod(a.value());
      else throw std::invalid_argument("unknown option " + f);
    }
    if (world.find('/') == std::string::npos && world.find(".yaml") == std::string::npos)
      world = ros::package::getPath("sigma_robot") + "/worlds/" + world + ".yaml";
    o.world = world;
    std::cout << sigma::perception::evaluatePeopleMap(o).json(o) << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "people_map_eval: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

// random_path: a seeded random test path through a simulator world (sim/random_path.h):
// random goals with 0.6 m clearance, A* on the world's true free space (through doors, along
// corridors), some goals near walls (turns in place facing them), written in the waypoint
// format of worlds/paths/ for sim_record --path.
//
//   rosrun sigma_robot random_path --world office --seed 3 --length 50 --out path.csv
//       [--clearance 0.6] [--robot-radius 0.3] [--near-wall 0.9] [--near-wall-share 0.4]
//
// One JSON line on stdout: {"world","seed","waypoints","length_m","goals","near_wall_goals",
// "door_crossings","out"}.
#include <cstdio>
#include <string>

#include <ros/package.h>

#include "common/cli_args.h"
#include "sim/random_path.h"

namespace {

const char* kUsage =
    "usage: random_path --world NAME|FILE.yaml --out PATH.csv [--seed 0] [--length 50]\n"
    "       [--clearance 0.6] [--robot-radius 0.3] [--near-wall 0.9] [--near-wall-share 0.4]\n"
    "NAME resolves to <sigma_robot>/worlds/NAME.yaml.\n";

std::string resolveWorld(const std::string& w) {
  if (w.find('/') != std::string::npos || (w.size() > 5 && w.substr(w.size() - 5) == ".yaml"))
    return w;
  const std::string pkg = ros::package::getPath("sigma_robot");
  if (pkg.empty()) throw std::runtime_error("cannot find package sigma_robot to resolve world '" + w + "'");
  return pkg + "/worlds/" + w + ".yaml";
}

}  // namespace

int main(int argc, char** argv) {
  std::string world, out;
  sigma::sim::RandomPathParams p;
  try {
    for (sigma::ArgCursor args(argc, argv); args.next();) {
      const std::string a = args.flag();
      auto value = [&] { return args.value(); };
      if (a == "--world") world = value();
      else if (a == "--out") out = value();
      else if (a == "--seed") p.seed = static_cast<unsigned>(std::stoul(value()));
      else if (a == "--length") p.length = std::stod(value());
      else if (a == "--clearance") p.clearance = std::stod(value());
      else if (a == "--robot-radius") p.robot_radius = std::stod(value());
      else if (a == "--near-wall") p.near_wall = std::stod(value());
      else if (a == "--near-wall-share") p.near_wall_share = std::stod(value());
      else if (a == "-h" || a == "--help") { std::fputs(kUsage, stdout); return 0; }
      else throw std::invalid_argument("unknown argument " + a);
    }
    if (world.empty() || out.empty()) throw std::invalid_argument("--world and --out are required");
    if (!(p.length > 0) || !(p.clearance >= p.robot_radius) || !(p.robot_radius > 0))
      throw std::invalid_argument("need --length > 0 and --clearance >= --robot-radius > 0");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "random_path: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    const sigma::sim::World w = sigma::sim::loadWorld(resolveWorld(world));
    const sigma::sim::RandomPath path = sigma::sim::randomPath(w, p);
    sigma::sim::writePathCsv(path, "Random path (random_path): world " + w.name + ", seed " +
                                       std::to_string(p.seed) + ", clearance " +
                                       std::to_string(p.clearance).substr(0, 4) + " m.", out);
    std::printf("{\"world\":\"%s\",\"seed\":%u,\"waypoints\":%zu,\"length_m\":%.2f,\"goals\":%zu,"
                "\"near_wall_goals\":%d,\"door_crossings\":%d,\"out\":\"%s\"}\n",
                w.name.c_str(), p.seed, path.waypoints.size(), path.length, path.goals.size() - 1,
                path.near_wall_goals, path.door_crossings, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "random_path: %s\n", e.what());
    return 1;
  }
  return 0;
}

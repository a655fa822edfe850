// sim_snapshot: renders one stereo view of a world to PNG files (for looking at worlds and
// for the docs).  sim_snapshot WORLD.yaml X Y YAW_DEG OUT_PREFIX [WxH] [TILT_DEG] [T]
// writes OUT_PREFIX_left.png, _right.png and _depth.png (depth scaled: 255 = 10 m).
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "sim/sim_robot.h"

int main(int argc, char** argv) {
  using namespace sigma::sim;
  if (argc < 6) {
    std::fprintf(stderr, "usage: sim_snapshot WORLD.yaml X Y YAW_DEG OUT_PREFIX [WxH] [TILT_DEG] [T]\n");
    return 2;
  }
  try {
    const World world = loadWorld(argv[1]);
    int w = 320, h = 240;
    if (argc > 6 && std::sscanf(argv[6], "%dx%d", &w, &h) != 2) throw std::runtime_error("bad WxH");
    const sigma::StereoCamera cam = sigma::StereoCamera::fromFov(w, h, 66 * M_PI / 180, 0.12);
    SimRobot robot(world, cam,
                   Eigen::Vector3d(std::stod(argv[2]), std::stod(argv[3]),
                                   std::stod(argv[4]) * M_PI / 180));
    if (argc > 7) {
      robot.setTilt(std::stod(argv[7]) * M_PI / 180);
    }
    if (argc > 8) robot.step(std::stod(argv[8]) - robot.time());
    cv::Mat l, r, d, d8;
    robot.render(&l, &r, &d);
    d.convertTo(d8, CV_8UC1, 25.5);
    const std::string p = argv[5];
    cv::imwrite(p + "_left.png", l);
    cv::imwrite(p + "_right.png", r);
    cv::imwrite(p + "_depth.png", d8);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_snapshot: %s\n", e.what());
    return 1;
  }
  return 0;
}
